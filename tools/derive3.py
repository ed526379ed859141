"""Derivation of the 3rd-order polynomial coefficients (``core/order3/polynomials.py``) with sympy.

Each step-1 family fixes the reached limits; the final velocity and acceleration are met by
construction (the other durations follow from them, as ``order3/step1.py`` computes them), so
the final position is a function of one duration ``t`` (``x`` for ACC0_ACC1), and ``K (P - pd)``
is a polynomial in it:

* NONE (jerks +J, -J, +J; ``t`` the middle one), K = 48 J^3 t;
* ACC0 (``aM`` reached first; ``t`` the ramp down), K = 24 J^2 aM;
* ACC1 (``am`` reached second; ``t`` the first ramp up), K = 24 J^2 am;
* ACC0_ACC1 (both; ``x`` the first plateau), K = 24 J^2 am.

Step 2, a given duration ``T`` without plateaus (UDUD: jerks +J, -J, +J, -J, durations
``x, y, S1 - x, S2 - y`` with ``S1, S2 = (T +- (af - a0) / J) / 2``): the velocity equation is
linear in ``y`` (:func:`y_udud` solves it), and the position equation with that ``y``, times
``K = A^2`` (``A`` the coefficient of ``y``), is a cubic in ``x``.

    python tools/derive3.py            # print each family's coefficients (highest first)

``tests/test_derive3.py`` derives them again and compares them, as expressions, with what the
committed functions compute when called with sympy symbols: equal exactly (``expand`` of the
difference is 0).
"""

from __future__ import annotations

import sympy as sy

pd, v0, a0, vf, af, J, aM, am, t, x, y, T = sy.symbols("pd v0 a0 vf af J aM am t x y T",
                                                       real=True)


def final_state(segments):
    """(p, v, a) after segments of (duration, jerk) from (0, v0, a0), exactly."""
    p, v, a = sy.Integer(0), v0, a0
    for d, j in segments:
        p, v, a = (p + d * v + d**2 * a / 2 + d**3 * j / 6, v + d * a + d**2 * j / 2, a + d * j)
    return p, v, a


def uddu(durations):
    """The seven UDDU segments (jerks J, 0, -J, 0, -J, 0, J) of the given durations."""
    return list(zip(durations, (J, 0, -J, 0, -J, 0, J), strict=True))


def coefficients(expr, var, degree):
    """The coefficients of the polynomial ``expr`` in ``var``, highest first (``degree`` + 1)."""
    poly = sy.Poly(sy.expand(expr), var)
    assert poly.degree() <= degree, (poly.degree(), degree)
    c = poly.all_coeffs()
    return [sy.Integer(0)] * (degree + 1 - len(c)) + c


def family_none():
    h = (a0**2 - af**2) / (2 * J) + vf - v0
    h0 = h / (2 * J * t)
    p, v, a = final_state(uddu((h0 + t / 2 - a0 / J, 0, t, 0, 0, 0, -h0 + t / 2 + af / J)))
    assert sy.simplify(v - vf) == 0 and sy.simplify(a - af) == 0
    return coefficients(sy.cancel(48 * J**3 * t * (p - pd)), t, 4)


def family_acc0():
    t1 = (-4 * J * aM * t + 2 * J * (J * t * t - v0 + vf) + a0**2 - af**2) / (2 * J * aM)
    p, v, a = final_state(uddu(((aM - a0) / J, t1, t, 0, 0, 0, (af - aM) / J + t)))
    assert sy.simplify(v - vf) == 0 and sy.simplify(a - af) == 0
    return coefficients(sy.cancel(24 * J**2 * aM * (p - pd)), t, 4)


def family_acc1():
    t5 = (-J * (J * t * t + 2 * a0 * t + v0 - vf) - a0**2 / 2 - af**2 / 2 + am**2) / (J * am)
    p, v, a = final_state(uddu((t, 0, (a0 - am) / J + t, 0, 0, t5, (af - am) / J)))
    assert sy.simplify(v - vf) == 0 and sy.simplify(a - af) == 0
    return coefficients(sy.cancel(24 * J**2 * am * (p - pd)), t, 4)


def family_acc0acc1():
    yy = (-J * (aM * x + v0 - vf) + a0**2 / 2 - aM**2 - af**2 / 2 + am**2) / (J * am)
    p, v, a = final_state(uddu(((aM - a0) / J, x, aM / J, 0, -am / J, yy, (af - am) / J)))
    assert sy.simplify(v - vf) == 0 and sy.simplify(a - af) == 0
    return coefficients(sy.cancel(24 * J**2 * am * (p - pd)), x, 2)


def udud_parts():
    """(A, B) of the UDUD velocity equation A y + B = 0 (A, B free of y)."""
    s1 = (T + (af - a0) / J) / 2
    s2 = (T - (af - a0) / J) / 2
    segs = [(x, J), (y, -J), (s1 - x, J), (s2 - y, -J)]
    p, v, a = final_state(segs)
    assert sy.simplify(a - af) == 0
    lin = sy.Poly(sy.expand(v - vf), y)
    assert lin.degree() == 1
    A, B = lin.all_coeffs()
    return A, B, p


def y_udud():
    """(A, B) of y = -B / A, the committed ``y_udud_T``'s expression."""
    A, B, _ = udud_parts()
    return A, B


def family_udud():
    A, B, p = udud_parts()
    c = sy.Poly(sy.expand(p - pd), y).all_coeffs()[::-1]  # (p - pd) = sum c_k y^k
    assert len(c) <= 3 or all(sy.expand(ck) == 0 for ck in c[3:])  # no y^3 (or higher)
    c += [sy.Integer(0)] * (3 - len(c))
    # A^2 (p - pd) at y = -B / A, written out (polynomial: no division)
    return coefficients(A**2 * c[0] - A * B * c[1] + B**2 * c[2], x, 3)


FAMILIES = {
    "poly_none": (family_none, (pd, v0, a0, vf, af, J)),
    "poly_acc0": (family_acc0, (pd, v0, a0, vf, af, J, aM)),
    "poly_acc1": (family_acc1, (pd, v0, a0, vf, af, J, am)),
    "poly_acc0acc1": (family_acc0acc1, (pd, v0, a0, vf, af, J, aM, am)),
    "poly_udud_T": (family_udud, (pd, v0, a0, vf, af, J, T)),
}


def main() -> None:
    for name, (fam, args) in FAMILIES.items():
        print(f"{name}{tuple(str(a) for a in args)}:")
        for c in fam():
            print("   ", sy.factor(c))
    A, B = y_udud()
    print("y_udud_T: -B / A with A =", sy.factor(A), " B =", sy.factor(B))


if __name__ == "__main__":
    main()
