"""3rd-order (jerk-limited) state-to-state profiles of one joint (numpy only).

3rd order (jerk-limited): any start state ``(q0, v0, a0)`` to any target ``(q1, v1, a1)`` with
``|v1| <= vmax``, ``|a1| <= amax`` (and a target that does not force a velocity overshoot),
under ``|v| <= vmax``, ``|a| <= amax``, ``|j| <= jmax``; the same minimum duration as Ruckig
(to ~1e-14 relative in the tests):

* Step 1 (minimum duration): a braking pre-phase brings an out-of-limit start state back
  (Ruckig's rule); then every candidate of the UDDU family (jerk +J, 0, -J, 0, -J, 0, +J;
  J = +-jmax) is solved for each combination of reached limits by closed forms or by the real
  roots of a quartic / quadratic (Ferrari / companion matrix, at most :data:`NEWTON_MAX_ITER`
  polishing steps); every candidate is integrated exactly and kept if it reaches the target
  and holds the limits. The fastest is time-optimal; the set of valid ones gives the blocked
  intervals (:class:`Block`, Ruckig's rule). A structure without a velocity plateau is not
  solved where a bound on its displacement (``_Problem.no_cruise_possible``) shows that no
  root could pass the check, nor where its quartic (the final position error times a known
  factor) keeps one sign beyond the accepted error over the durations its acceleration
  limits allow (``_Problem.root_window``: Bernstein coefficients on that interval).
* Step 2 (a given duration): one-parameter families (cruise at a lower velocity, UDUD without
  plateaus, step-1 profiles under lowered limits) with bracketed, iteration-bounded searches
  (:data:`BISECT_MAX_ITER`); the cruise velocity is the unique valid root of the displacement
  error, found by a safeguarded Newton iteration (the grid search only where that fails).
  Completeness is empirical: a duration no family covers raises an
  :class:`~scurve_ptp.InvalidInputError` naming ``duration``, never a wrong profile.
* Time synchronisation of n joints (:func:`sync_duration`): the earliest duration outside
  every joint's blocked intervals. A joint whose every candidate is shorter than another
  joint's minimum (:meth:`Axis3.duration_bound`: closed forms, no polynomial) can neither be
  the slowest nor block that duration: its candidates are not enumerated at all
  (``Axis3(..., solve=False)``; step 2 needs only its problem).


The result is a :class:`~.state_profile.StateProfile` with ``order=3``. :class:`Axis3` (step 1 of
one axis) and :func:`plan_duration3` (step 2) are the building blocks :mod:`.state4` and
:mod:`.state_to_state` use.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as val
from ..errors import BlockedDurationError, InvalidInputError
from .state_profile import StateProfile

EPS = 2.220446049250313e-16
_sqrt = math.sqrt
_BRAKE_EPS = 2.2e-14  # small overshoot of the brake pre-phase (Ruckig uses the same)
_P_PREC = 1e-8  # acceptance of a candidate: final position error
_V_PREC = 1e-8  # final velocity error
_A_PREC = 1e-10  # final acceleration error
_END_REL = 1e-12  # ... or relative to the move's scale, when larger (see end_tolerances)
LIM_REL = 5e-13  # relative tolerance on the limits (output held to 1e-12)
LIM_ABS = 0.0  # no absolute floor: the tolerance is relative
NEWTON_MAX_ITER = 4  # polishing steps on a polynomial root (fixed bound)
BISECT_MAX_ITER = 200  # bracketed searches: hard bound on iterations


# ---------------------------------------------------------------------------------------
# exact integration
def integ3(t, p, v, a, j):
    return (p + t * (v + t * (a * 0.5 + t * j / 6.0)), v + t * (a + t * j * 0.5), a + t * j)


# ---------------------------------------------------------------------------------------
# polynomial roots (real), bounded work
def _real_roots(coeffs, scale, lo=None):
    """Real roots of the polynomial ``coeffs`` (highest degree first).

    Companion-matrix eigenvalues (LAPACK, bounded), nearly-real roots kept (imag part small
    against ``scale``), then at most NEWTON_MAX_ITER Newton steps each, a step only kept if it
    reduces |p|. ``lo``: roots below it (before polishing) are dropped (a caller that needs
    a root >= 0 passes a small negative margin: a polish moves a root by far less).
    """
    if len(coeffs) == 5:
        # the quartics of step 1: the same as the general path below, without the list
        c0, c1, c2, c3, c4 = c = (float(coeffs[0]), float(coeffs[1]), float(coeffs[2]),
                                  float(coeffs[3]), float(coeffs[4]))
        e4, e1, e2, e3, e0 = abs(c0), abs(c1), abs(c2), abs(c3), abs(c4)
        mag = max(e4, e1, e2, e3, e0)
        if mag == 0.0 or not math.isfinite(mag):
            return []
        if e4 <= 1e-14 * mag:
            c = list(c)
        else:
            return _quartic_polished(c, scale, lo)
    elif len(coeffs) == 3:
        # the quadratics of step 1 (ACC0_ACC1): the general path below, written out
        a, b, cc = float(coeffs[0]), float(coeffs[1]), float(coeffs[2])
        mag = max(abs(a), abs(b), abs(cc))
        if mag == 0.0 or not math.isfinite(mag):
            return []
        if abs(a) > 1e-14 * mag:
            return _quadratic_polished(a, b, cc, lo)
        c = [a, b, cc]
    else:
        c = list(map(float, coeffs))
    # strip (numerically) vanishing leading coefficients
    mag = max(map(abs, c)) if c else 0.0
    if mag == 0.0 or not math.isfinite(mag):
        return []
    while len(c) > 1 and abs(c[0]) <= 1e-14 * mag:
        c.pop(0)
    n = len(c) - 1
    if n < 1:
        return []
    if n == 4:
        return _quartic_polished(c, scale, lo)
    if n == 2:
        return _quadratic_polished(c[0], c[1], c[2], lo)
    if n == 1:
        r = [-c[1] / c[0]]
    else:
        r = _eig_roots(c, scale)
    out = []
    dc = [c[i] * (n - i) for i in range(n)]
    for x in r:
        if lo is not None and x < lo:
            continue
        px = _horner(c, x)
        for _ in range(NEWTON_MAX_ITER):
            d = _horner(dc, x)
            if d == 0.0 or px == 0.0:
                break
            xn = x - px / d
            pn = _horner(c, xn)
            if abs(pn) < abs(px):
                x, px = xn, pn
            else:
                break
        out.append(x)
    return out


def _quadratic_polished(a, b, cc, lo):
    """The real roots of a x^2 + b x + cc (a not vanishing) for :func:`_real_roots`,
    polished by Newton as there."""
    disc = b * b - 4 * a * cc
    if disc < 0:
        if disc > -1e-12 * (b * b + abs(4 * a * cc)):
            disc = 0.0
        else:
            return []
    qq = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    r = (qq / a, cc / qq) if qq != 0.0 else (0.0,)
    out = []
    a2 = a * 2
    for x in r:
        if lo is not None and x < lo:
            continue
        px = (a * x + b) * x + cc
        for _ in range(NEWTON_MAX_ITER):
            d = a2 * x + b
            if d == 0.0 or px == 0.0:
                break
            xn = x - px / d
            pn = (a * xn + b) * xn + cc
            if abs(pn) < abs(px):
                x, px = xn, pn
            else:
                break
        out.append(x)
    return out


def _quartic_polished(c, scale, lo):
    """The real roots of the quartic ``c`` (5 floats, leading one not vanishing) for
    :func:`_real_roots`: Ferrari's (eigenvalues where it is not trusted or a residual is
    too large), polished."""
    c0, c1, c2, c3, c4 = c
    d0, d1, d2 = 4.0 * c0, 3.0 * c1, 2.0 * c2
    e4, e1, e2, e3, e0 = abs(c0), abs(c1), abs(c2), abs(c3), abs(c4)
    fr = _ferrari(c)
    if fr is None:
        r, verify = _eig_roots(c, scale), False
    else:
        r, verify = fr
    while True:
        out = []
        for x in r:
            px = (((c0 * x + c1) * x + c2) * x + c3) * x + c4
            if verify:
                # every root's relative residual at most 1e-9, else the eigenvalues
                ax = abs(x)
                if abs(px) > 1e-9 * ((((e4 * ax + e1) * ax + e2) * ax + e3) * ax + e0):
                    break
            if lo is not None and x < lo:
                continue
            for _ in range(NEWTON_MAX_ITER):
                d = ((d0 * x + d1) * x + d2) * x + c3
                if d == 0.0 or px == 0.0:
                    break
                xn = x - px / d
                pn = (((c0 * xn + c1) * xn + c2) * xn + c3) * xn + c4
                if abs(pn) < abs(px):
                    x, px = xn, pn
                else:
                    break
            out.append(x)
        else:
            return out
        r, verify = _eig_roots(c, scale), False


def _eig_roots(c, scale):
    """Nearly-real roots via the companion-matrix eigenvalues (LAPACK, bounded work)."""
    z = np.roots(c)
    return [float(x.real) for x in z if abs(x.imag) <= 1e-5 * max(scale, abs(x.real))]


def _ferrari(c):
    """Ferrari's real roots of the quartic ``c`` (5 coefficients) and whether they still
    need the residual check (not for a biquadratic); None where the closed form is not
    trusted (a quadratic factor or the resolvent near a double root).
    (The resolvent's largest real root: closed form and two Newton steps.)"""
    a4, c1, c2, c3, c4 = c
    b, cc, d, e = c1 / a4, c2 / a4, c3 / a4, c4 / a4
    # depress x = y - b/4: y^4 + p y^2 + q y + r
    b2 = b * b
    p = cc - 3.0 * b2 / 8.0
    q = d - b * cc / 2.0 + b2 * b / 8.0
    r = e - b * d / 4.0 + b2 * cc / 16.0 - 3.0 * b2 * b2 / 256.0
    sh = -b / 4.0
    mag = abs(p) + math.sqrt(abs(r)) + abs(q) ** (2.0 / 3.0) + 1e-300
    if abs(q) <= 1e-14 * mag**1.5:
        # biquadratic
        disc = p * p - 4.0 * r
        if disc < -1e-10 * p * p:
            return [], False
        if disc < 1e-3 * (p * p + abs(4 * r)):
            return None
        sq = math.sqrt(max(disc, 0.0))
        out = []
        for z in ((-p + sq) / 2.0, (-p - sq) / 2.0):
            if z >= 0.0:
                w = math.sqrt(z)
                out += [sh + w, sh - w]
        return out, False
    # resolvent: 8m^3 + 8p m^2 + (2p^2 - 8r) m - q^2 = 0, root m > 0: the largest real root
    # of m^3 + B m^2 + C m + D (closed form + 2 Newton steps; None near a double root)
    B_, C_, D_ = p, (p * p / 4.0 - r), -q * q / 8.0
    pp = C_ - B_ * B_ / 3.0
    qc = 2.0 * B_ * B_ * B_ / 27.0 - B_ * C_ / 3.0 + D_
    q4, p27 = qc * qc / 4.0, pp * pp * pp / 27.0
    disc = q4 + p27
    if abs(disc) <= 1e-6 * (q4 + abs(p27)):
        return None
    if disc > 0.0:
        sq = math.sqrt(disc)
        u = -qc / 2.0 + (sq if qc <= 0 else -sq)
        cu = math.copysign(abs(u) ** (1.0 / 3.0), u)
        y = cu - pp / (3.0 * cu) if cu != 0.0 else 0.0
    elif pp < 0.0:
        m = 2.0 * math.sqrt(-pp / 3.0)
        arg = 3.0 * qc / (pp * m)
        arg = min(1.0, max(-1.0, arg))
        y = m * math.cos(math.acos(arg) / 3.0)
    else:
        y = 0.0
    m = y - B_ / 3.0
    for _ in range(2):
        f = ((m + B_) * m + C_) * m + D_
        df = (3.0 * m + 2.0 * B_) * m + C_
        if df == 0.0:
            break
        m -= f / df
    if not (m > 1e-6 * mag):
        return None
    s2m = math.sqrt(2.0 * m)
    # y^2 + sg*s2m*y + (p/2 + m - sg*q/(2 s2m)) = 0 for sg = +1, -1
    BB = s2m * s2m
    pm = p / 2.0 + m
    h = q / (2.0 * s2m)
    out = []
    C = pm - h
    disc = BB - 4.0 * C
    if abs(disc) <= 1e-3 * (BB + abs(4.0 * C)):
        return None
    if disc >= 0.0:
        qq = -0.5 * (s2m + math.sqrt(disc))
        out.append(sh + qq)
        if qq != 0.0:
            out.append(sh + C / qq)
    C = pm + h
    disc = BB - 4.0 * C
    if abs(disc) <= 1e-3 * (BB + abs(4.0 * C)):
        return None
    if disc >= 0.0:
        qq = 0.5 * (s2m + math.sqrt(disc))
        out.append(sh + qq)
        if qq != 0.0:
            out.append(sh + C / qq)
    return out, True


def _horner(c, x):
    s = 0.0
    for ci in c:
        s = s * x + ci
    return s


# ---------------------------------------------------------------------------------------
# polynomial coefficients (derived with sympy, derive/derive3.py)
def _poly_none(pd, v0, a0, vf, af, J):
    J2 = J**2
    J4 = J**4
    a02 = a0**2
    a03 = a0**3
    af2 = af**2
    af3 = af**3
    return (
        12 * J4,
        0.0,
        24 * J2 * (2 * J * v0 + 2 * J * vf - a02 - af2),
        -16 * J * (3 * J2 * pd + 3 * J * a0 * v0 - 3 * J * af * vf - a03 + af3),
        -3 * (2 * J * v0 - 2 * J * vf - a02 + af2) ** 2,
    )


def _poly_acc0(pd, v0, a0, vf, af, J, aM):
    J2 = J**2
    J3 = J**3
    J4 = J**4
    a02 = a0**2
    a03 = a0**3
    a04 = a0**4
    aM2 = aM**2
    af2 = af**2
    af3 = af**3
    af4 = af**4
    v02 = v0**2
    vf2 = vf**2
    return (
        12 * J4,
        -24 * J3 * aM,
        12 * J2 * (2 * J * vf + aM2 - af2),
        0.0,
        -24 * J2 * aM * pd
        - 12 * J2 * v02
        + 12 * J2 * vf2
        + 12 * J * a02 * v0
        - 24 * J * a0 * aM * v0
        + 12 * J * aM2 * v0
        - 12 * J * aM2 * vf
        + 24 * J * aM * af * vf
        - 12 * J * af2 * vf
        - 3 * a04
        + 8 * a03 * aM
        - 6 * a02 * aM2
        + 6 * aM2 * af2
        - 8 * aM * af3
        + 3 * af4,
    )


def _poly_acc1(pd, v0, a0, vf, af, J, am):
    J2 = J**2
    J3 = J**3
    J4 = J**4
    a02 = a0**2
    a03 = a0**3
    a04 = a0**4
    af2 = af**2
    af3 = af**3
    af4 = af**4
    am2 = am**2
    v02 = v0**2
    vf2 = vf**2
    return (
        -12 * J4,
        -24 * J3 * (2 * a0 - am),
        -12 * J2 * (2 * J * v0 + 5 * a02 - 6 * a0 * am + am2),
        -24 * J * (a0 - am) * (2 * J * v0 + a02 - a0 * am),
        -24 * J2 * am * pd
        - 12 * J2 * v02
        + 12 * J2 * vf2
        - 12 * J * a02 * v0
        + 24 * J * a0 * am * v0
        - 12 * J * af2 * vf
        + 24 * J * af * am * vf
        - 12 * J * am2 * v0
        - 12 * J * am2 * vf
        - 3 * a04
        + 8 * a03 * am
        - 6 * a02 * am2
        + 3 * af4
        - 8 * af3 * am
        + 6 * af2 * am2,
    )


def _poly_acc0acc1(pd, v0, a0, vf, af, J, aM, am):
    J2 = J**2
    a02 = a0**2
    a03 = a0**3
    a04 = a0**4
    aM2 = aM**2
    aM3 = aM**3
    aM4 = aM**4
    af2 = af**2
    af3 = af**3
    af4 = af**4
    am2 = am**2
    v02 = v0**2
    vf2 = vf**2
    return (
        -12 * J2 * aM * (aM - am),
        -12 * J * (aM - am) * (2 * J * v0 - a02 + 2 * aM2 - aM * am),
        -24 * J2 * am * pd
        - 12 * J2 * v02
        + 12 * J2 * vf2
        + 12 * J * a02 * v0
        - 24 * J * a0 * am * v0
        - 24 * J * aM2 * v0
        + 48 * J * aM * am * v0
        - 12 * J * af2 * vf
        + 24 * J * af * am * vf
        - 12 * J * am2 * v0
        - 12 * J * am2 * vf
        - 3 * a04
        + 8 * a03 * am
        + 12 * a02 * aM2
        - 24 * a02 * aM * am
        + 6 * a02 * am2
        - 12 * aM4
        + 24 * aM3 * am
        - 12 * aM2 * am2
        + 3 * af4
        - 8 * af3 * am
        + 6 * af2 * am2,
    )


# ---------------------------------------------------------------------------------------
# candidate profiles: 7 durations, jerks UDDU (J, 0, -J, 0, -J, 0, J)
_VEL, _ACC0, _ACC1 = 1, 2, 4  # bit flags of the reached limits


def _half_in(d0, d1, d2, v0, a0, J):
    """Position after (d0, +J), (d1, 0), (d2, -J) from (0, v0, a0) (integ3 written out)."""
    p = 0.0 + d0 * (v0 + d0 * (a0 * 0.5 + d0 * J / 6.0))
    v = v0 + d0 * (a0 + d0 * J * 0.5)
    a = a0 + d0 * J
    p, v = p + d1 * (v + d1 * (a * 0.5 + d1 * 0.0 / 6.0)), v + d1 * (a + d1 * 0.0 * 0.5)
    return p + d2 * (v + d2 * (a * 0.5 + d2 * -J / 6.0))


def _half_out(d0, d1, d2, vM, J):
    """Position after (d0, -J), (d1, 0), (d2, +J) from (0, vM, 0) (integ3 written out)."""
    q = 0.0 + d0 * (vM + d0 * (0.0 * 0.5 + d0 * -J / 6.0))
    w = vM + d0 * (0.0 + d0 * -J * 0.5)
    b = 0.0 + d0 * -J
    q, w = q + d1 * (w + d1 * (b * 0.5 + d1 * 0.0 / 6.0)), w + d1 * (b + d1 * 0.0 * 0.5)
    return q + d2 * (w + d2 * (b * 0.5 + d2 * J / 6.0))


def _tent(v0, A, v1, B, vc, T):
    """Integral over [0, T] of max(0, min(vc, v0 + A t, v1 + B (T - t))) (A, B > 0)."""
    if T <= 0.0 or vc <= 0.0:
        return 0.0
    # where both lines are positive
    ta = -v0 / A if v0 < 0.0 else 0.0
    tb = T + v1 / B if v1 < 0.0 else T
    if not (ta < tb):
        return 0.0
    tx = (v1 + B * T - v0) / (A + B)  # the lines cross
    tx = ta if tx < ta else (tb if tx > tb else tx)
    l1a, l1x = v0 + A * ta, v0 + A * tx
    l2x, l2b = v1 + B * (T - tx), v1 + B * (T - tb)
    area = 0.5 * (l1a + l1x) * (tx - ta) + 0.5 * (l2x + l2b) * (tb - tx)
    # minus the part above vc
    tc1 = (vc - v0) / A
    tc2 = T - (vc - v1) / B
    tc1 = ta if tc1 < ta else tc1
    tc2 = tb if tc2 > tb else tc2
    if tc1 < tc2:
        ty = (v1 + B * T - v0) / (A + B)
        ty = tc1 if ty < tc1 else (tc2 if ty > tc2 else ty)
        e1a, e1y = v0 + A * tc1 - vc, v0 + A * ty - vc
        e2y, e2b = v1 + B * (T - ty) - vc, v1 + B * (T - tc2) - vc
        area -= 0.5 * (e1a + e1y) * (ty - tc1) + 0.5 * (e2y + e2b) * (tc2 - ty)
    return area


def _one_sign_beyond(c, lo, hi, theta):
    """True when the quartic ``c`` (5 coefficients, highest first) keeps one sign on
    [lo, hi] with |value| > theta there: its Bernstein coefficients on the interval (its
    values there are convex combinations of them) all beyond +-theta, theta raised by 1e-9
    of the magnitude of its terms (far above the rounding of this computation)."""
    c0, c1, c2, c3, c4 = c
    # Taylor coefficients at lo (synthetic division): g(s) = f(lo + s)
    b1 = c1 + lo * c0
    b2 = c2 + lo * b1
    b3 = c3 + lo * b2
    g0 = c4 + lo * b3
    b1 += lo * c0
    b2 += lo * b1
    g1 = b3 + lo * b2
    b1 += lo * c0
    g2 = b2 + lo * b1
    g3 = b1 + lo * c0
    w = hi - lo
    f1 = g1 * w
    w2 = w * w
    f2 = g2 * w2
    f3 = g3 * w2 * w
    f4 = c0 * w2 * w2
    # the Bernstein coefficients of g(w x), x in [0, 1]
    x = abs(lo) if abs(lo) > abs(hi) else abs(hi)
    theta += 1e-9 * ((((abs(c0) * x + abs(c1)) * x + abs(c2)) * x + abs(c3)) * x + abs(c4))
    if g0 > theta:
        return (g0 + 0.25 * f1 > theta and g0 + 0.5 * f1 + f2 / 6.0 > theta
                and g0 + 0.75 * f1 + 0.5 * f2 + 0.25 * f3 > theta
                and g0 + f1 + f2 + f3 + f4 > theta)
    if g0 < -theta:
        return (g0 + 0.25 * f1 < -theta and g0 + 0.5 * f1 + f2 / 6.0 < -theta
                and g0 + 0.75 * f1 + 0.5 * f2 + 0.25 * f3 < -theta
                and g0 + f1 + f2 + f3 + f4 < -theta)
    return False


# Which roots of the plateau-free quartics check() can accept (see _Problem.root_window).
# On each family (the final velocity and acceleration met by construction) the quartic is
# K (P(t) - pd), P the final position: K = 48 J^3 t (NONE), 24 J^2 aM (ACC0), 24 J^2 am
# (ACC1). check() bounds the accelerations at the knots, so an acceptable root lies in an
# interval [lo, hi]; where the quartic keeps one sign there with |value| > |K| tol, every
# point of it misses pd by more than the position error check() accepts: no root (neither
# an exact one nor a nearly-real one of the eigenvalue fall-back) would be kept.
def _no_root_none(c, H, win):
    """NONE (jerks +J, -J, +J; t the middle one): the peak acceleration
    aP = H / (2 t) + jm t / 2 <= ahi and the trough aP - jm t >= alo (mirrored frame, H
    the mirrored h of fam_none_acc): t between the roots of jm t^2 - 2 ahi t + H and of
    jm t^2 + 2 alo t - H."""
    jm, ahi, alo, _, _, _, _, _, tol = win
    d1 = ahi * ahi - jm * H
    d2 = alo * alo + jm * H
    if d1 < 0.0 or d2 < 0.0:
        return True
    r1, r2 = math.sqrt(d1), math.sqrt(d2)
    lo = max((ahi - r1) / jm, (-alo - r2) / jm, 0.0)
    hi = min((ahi + r1) / jm, (r2 - alo) / jm)
    if lo > hi:
        return True
    return _one_sign_beyond(c, lo, hi, 48.0 * jm * jm * jm * hi * tol)


def _no_root_acc0(c, win):
    """ACC0 (t: the ramp down from aM): t6 = (af - aM) / J + t >= 0 and the acceleration
    after it, aM - jm t >= alo (mirrored frame)."""
    jm, ahi, alo, a0, af, aM, am, dt, tol = win
    lo = (aM - af) / jm - dt
    return _one_sign_beyond(c, lo if lo > 0.0 else 0.0, (aM - alo) / jm,
                            24.0 * jm * jm * aM * tol)


def _no_root_acc1(c, win):
    """ACC1 (t: the first ramp up from a0): the acceleration after it a0 + jm t <= ahi and
    the ramp down to am, t2 = (a0 - am) / J + t >= 0 (mirrored frame)."""
    jm, ahi, alo, a0, af, aM, am, dt, tol = win
    lo = (am - a0) / jm - dt
    return _one_sign_beyond(c, lo if lo > 0.0 else 0.0, (ahi - a0) / jm,
                            -24.0 * jm * jm * am * tol)


class _Cand:
    __slots__ = ("t", "j", "p", "v", "a", "dur", "dirn", "lim")

    def __init__(self, t, j, p, v, a, dirn, lim, dur=None):
        self.t, self.j, self.p, self.v, self.a = t, j, p, v, a
        self.dur = math.fsum(t) if dur is None else dur  # dur: fsum(t) when known
        self.dirn, self.lim = dirn, lim


_ALL_POSSIBLE = (True, True, True, True)
_NONE_POSSIBLE = (False, False, False, False)


class _Problem:
    """One step-1 problem (after braking): relative target pd, boundary v/a, limits."""

    def __init__(self, pd, v0, a0, vf, af, vmax, amax, jmax, vdn=None, adn=None):
        self.pd, self.v0, self.a0, self.vf, self.af = pd, v0, a0, vf, af
        # upper limits vmax, amax; lower limits -vdn, -adn (default symmetric)
        self.vmax, self.amax, self.jmax = vmax, amax, jmax
        self.vdn = vmax if vdn is None else vdn
        self.adn = amax if adn is None else adn
        vtol = LIM_REL * vmax  # (max(LIM_ABS, LIM_REL * vmax), written out)
        self.vtol = vtol if vtol > LIM_ABS else LIM_ABS
        atol = LIM_REL * amax
        self.atol = atol if atol > LIM_ABS else LIM_ABS
        self.ptol = _P_PREC
        self.cands: list[_Cand] = []
        self._tol2 = None  # cached by root_window
        self._dk = None  # cached by _cruise_D
        # the scales of end_tolerances
        # (max(vmax, vdn, |v0|, |vf|) and max(amax, adn, |a0|, |af|), written out)
        m = self.vdn if self.vdn > vmax else vmax
        x = abs(v0)
        m = x if x > m else m
        x = abs(vf)
        self._vs = x if x > m else m
        m = self.adn if self.adn > amax else amax
        x = abs(a0)
        m = x if x > m else m
        x = abs(af)
        self._as = x if x > m else m

    # -- validation of a candidate ----------------------------------------------------
    def check(self, t, J, lim, up):
        """Integrate the UDDU candidate ``t`` (7 durations) and keep it if valid.

        (The seven segments written out: jerks J, 0, -J, 0, -J, 0, J, a zero one where its
        duration is 0; the reached limits set exactly after segments 0, 2, 4.)"""
        t0, t1, t2, t3, t4, t5, t6 = t
        # also rejects NaN
        if not (t0 >= 0.0 and t1 >= 0.0 and t2 >= 0.0 and t3 >= 0.0 and t4 >= 0.0
                and t5 >= 0.0 and t6 >= 0.0):
            return False
        if lim & _VEL and t3 < EPS:
            return False
        if lim & _ACC0 and t1 < EPS:
            return False
        if lim & _ACC1 and t5 < EPS:
            return False
        j0 = J if t0 > 0 else 0.0
        j2 = -J if t2 > 0 else 0.0
        j4 = -J if t4 > 0 else 0.0
        j6 = J if t6 > 0 else 0.0
        if up:
            aM, am, vM = self.amax, -self.adn, self.vmax
        else:
            aM, am, vM = -self.adn, self.amax, -self.vdn
        atl = 1e-9 * max(self.amax, self.adn)
        vhi, vlo = self.vmax + self.vtol, -self.vdn - self.vtol
        ahi, alo = self.amax + self.atol, -self.adn - self.atol
        p, v, a = 0.0, self.v0, self.a0
        v_, a_ = v, a
        # a start velocity beyond the limit (left by the brake pre-phase, as Ruckig's) is
        # only required to come back inside by the end of segment 2
        vout = not (vlo <= v <= vhi)
        # segment 0
        vp, ap = v, a
        p, v, a = (
            p + t0 * (v + t0 * (a * 0.5 + t0 * j0 / 6.0)),
            v + t0 * (a + t0 * j0 * 0.5),
            a + t0 * j0,
        )
        if lim & _ACC0:
            if abs(a - aM) > atl:
                return False
            a = aM
        if not (alo <= a <= ahi):
            return False
        if not vout:
            if not (vlo <= v <= vhi):
                return False
            if j0 != 0.0 and ap * a < 0.0:
                vz = vp - ap * ap / (2.0 * j0)
                if not (vlo <= vz <= vhi):
                    return False
        p0, v0, a0 = p, v, a
        # segment 1
        p, v = p + t1 * (v + t1 * (a * 0.5)), v + t1 * a  # a unchanged (checked)
        if not vout:
            if not (vlo <= v <= vhi):
                return False
        p1, v1, a1 = p, v, a
        # segment 2
        vp, ap = v, a
        p, v, a = (
            p + t2 * (v + t2 * (a * 0.5 + t2 * j2 / 6.0)),
            v + t2 * (a + t2 * j2 * 0.5),
            a + t2 * j2,
        )
        if lim & _VEL:
            if abs(a) > atl or abs(v - vM) > 1e-9 * max(1.0, abs(vM)):
                return False
            a = 0.0
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j2 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j2)
            if not (vlo <= vz <= vhi):
                return False
        p2, v2, a2 = p, v, a
        # segment 3
        p, v = p + t3 * (v + t3 * (a * 0.5)), v + t3 * a  # a unchanged (checked)
        if not (vlo <= v <= vhi):
            return False
        p3, v3, a3 = p, v, a
        # segment 4
        vp, ap = v, a
        p, v, a = (
            p + t4 * (v + t4 * (a * 0.5 + t4 * j4 / 6.0)),
            v + t4 * (a + t4 * j4 * 0.5),
            a + t4 * j4,
        )
        if lim & _ACC1:
            if abs(a - am) > atl:
                return False
            a = am
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j4 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j4)
            if not (vlo <= vz <= vhi):
                return False
        p4, v4, a4 = p, v, a
        # segment 5
        p, v = p + t5 * (v + t5 * (a * 0.5)), v + t5 * a  # a unchanged (checked)
        if not (vlo <= v <= vhi):
            return False
        p5, v5, a5 = p, v, a
        # segment 6
        vp, ap = v, a
        p, v, a = (
            p + t6 * (v + t6 * (a * 0.5 + t6 * j6 / 6.0)),
            v + t6 * (a + t6 * j6 * 0.5),
            a + t6 * j6,
        )
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j6 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j6)
            if not (vlo <= vz <= vhi):
                return False
        p6, v6, a6 = p, v, a
        dur = math.fsum(t)
        ptol, vtol, atol = self.end_tolerances(dur)
        if abs(p - self.pd) >= ptol or abs(v - self.vf) >= vtol or abs(a - self.af) >= atol:
            return False
        self.cands.append(
            _Cand(
                tuple(t),
                (j0, 0.0, j2, 0.0, j4, 0.0, j6),
                (0.0, p0, p1, p2, p3, p4, p5, p6),
                (v_, v0, v1, v2, v3, v4, v5, v6),
                (a_, a0, a1, a2, a3, a4, a5, a6),
                1 if up else -1,
                lim,
                dur,
            )
        )
        return True

    def end_tolerances(self, duration):
        """Accepted final errors (q, v, a) of a candidate of this duration: Ruckig's absolute
        1e-8 / 1e-8 / 1e-10, or :data:`_END_REL` of the scale the integration works at when
        that is larger (a long move at a high speed: positions of 1e8 cannot be met to 1e-8)."""
        vs, as_ = self._vs, self._as
        return (max(self.ptol, _END_REL * (abs(self.pd) + vs * duration)),
                max(_V_PREC, _END_REL * (vs + as_ * duration)),
                max(_A_PREC, _END_REL * as_))

    def _dir(self, up):
        """Signed (J, aM, am, vM) of a direction (up: +jmax first)."""
        if up:
            return self.jmax, self.amax, -self.adn, self.vmax
        return -self.jmax, -self.adn, self.amax, -self.vdn

    # -- profile families ---------------------------------------------------------------
    def fam_vel(self, up):
        """Cruise at +-vmax: the two halves are closed-form velocity transitions."""
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if up:
            J, aM, am, vM = self.jmax, self.amax, -self.adn, self.vmax
        else:
            J, aM, am, vM = -self.jmax, -self.adn, self.amax, -self.vdn
        jm, atl = self.jmax, self.atol
        # first half (v0, a0) -> (vM, 0): with a hold at aM (A) or without (N); an N half
        # whose peak acceleration (the knot after segment 0, up to rounding) is beyond the
        # limit is one check() rejects: left out
        t1 = (a0 * a0 * 0.5 - aM * aM - J * (v0 - vM)) / (aM * J)
        x0, x2 = (aM - a0) / J, aM / J
        okA0 = not (min(x0, t1, x2) < 0.0)
        okN0 = False
        r = a0 * a0 / (2 * J * J) + (vM - v0) / J
        if r >= 0.0:
            ta = math.sqrt(r)
            if not (jm * ta > abs(aM) * (1.0 + 1e-9) + atl):
                n0 = ta - a0 / J
                okN0 = not (min(n0, 0.0, ta) < 0.0)
        if not (okA0 or okN0):
            return False
        # second half (vM, 0) -> (vf, af)
        t5 = -(af * af * 0.5 - am * am - J * (vf - vM)) / (am * J)
        y0 = -am / J
        y2 = y0 + af / J
        okA1 = not (min(y0, t5, y2) < 0.0)
        okN1 = False
        r = af * af / (2 * J * J) + (vM - vf) / J
        if r >= 0.0:
            tb = math.sqrt(r)
            if not (jm * tb > abs(am) * (1.0 + 1e-9) + atl):
                n2 = tb + af / J
                okN1 = not (min(tb, 0.0, n2) < 0.0)
        if not (okA1 or okN1):
            return False
        pd = self.pd
        # Ruckig's order: ACC0_ACC1_VEL, ACC1_VEL, ACC0_VEL, VEL (each half's position
        # computed once)
        pA0 = pN0 = None
        if okA1:
            qA1 = _half_out(y0, t5, y2, vM, J)
            if okA0:
                pA0 = _half_in(x0, t1, x2, v0, a0, J)
                t3 = (pd - pA0 - qA1) / vM
                if t3 >= EPS and self.check(  # (check() rejects VEL with t3 < EPS)
                        (x0, t1, x2, t3, y0, t5, y2), J, _VEL | _ACC0 | _ACC1, up):
                    return True
            if okN0:
                pN0 = _half_in(n0, 0.0, ta, v0, a0, J)
                t3 = (pd - pN0 - qA1) / vM
                if t3 >= EPS and self.check((n0, 0.0, ta, t3, y0, t5, y2), J, _VEL | _ACC1, up):
                    return True
        if okN1:
            qN1 = _half_out(tb, 0.0, n2, vM, J)
            if okA0:
                if pA0 is None:
                    pA0 = _half_in(x0, t1, x2, v0, a0, J)
                t3 = (pd - pA0 - qN1) / vM
                if t3 >= EPS and self.check((x0, t1, x2, t3, tb, 0.0, n2), J, _VEL | _ACC0, up):
                    return True
            if okN0:
                if pN0 is None:
                    pN0 = _half_in(n0, 0.0, ta, v0, a0, J)
                t3 = (pd - pN0 - qN1) / vM
                if t3 >= EPS and self.check((n0, 0.0, ta, t3, tb, 0.0, n2), J, _VEL, up):
                    return True
        return False

    def fam_acc0acc1(self, up):
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        if up:
            J, aM, am = self.jmax, self.amax, -self.adn
        else:
            J, aM, am = -self.jmax, -self.adn, self.amax
        c = _poly_acc0acc1(pd, v0, a0, vf, af, J, aM, am)
        found = False
        for x in _real_roots(c, abs(aM / J), -1e-3 * abs(aM / J)):
            y = (-J * (aM * x + v0 - vf) + 0.5 * a0 * a0 - aM * aM - 0.5 * af * af + am * am) / (
                J * am
            )
            t = ((aM - a0) / J, x, aM / J, 0.0, -am / J, y, (af - am) / J)
            found |= self.check(t, J, _ACC0 | _ACC1, up)
        return found

    def fam_none_acc(self, up, allow=(True, True, True)):
        """NONE, ACC0 and ACC1 (those ``allow`` lets through, see no_cruise_possible); a
        quartic :meth:`root_window` shows to have no acceptable root is not solved."""
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        if up:
            J, aM, am = self.jmax, self.amax, -self.adn
        else:
            J, aM, am = -self.jmax, -self.adn, self.amax
        tsc = abs(aM / J)
        lo = -1e-3 * tsc  # every root here is a duration (>= 0): far negative ones dropped
        found = False
        win = self.root_window(up)
        # NONE: t = duration of the (merged) middle segment
        h = (a0 * a0 - af * af) / (2 * J) + vf - v0
        if allow[0]:
            c = _poly_none(pd, v0, a0, vf, af, J)
            if win is None or not _no_root_none(c, h if up else -h, win):
                for t in _real_roots(c, tsc, lo):
                    if not (t > 0.0):
                        continue
                    h0 = h / (2 * J * t)
                    tt = (h0 + t / 2 - a0 / J, 0.0, t, 0.0, 0.0, 0.0, -h0 + t / 2 + af / J)
                    found |= self.check(tt, J, 0, up)
        # ACC0
        if allow[1]:
            c = _poly_acc0(pd, v0, a0, vf, af, J, aM)
            if win is None or not _no_root_acc0(c, win):
                for t in _real_roots(c, tsc, lo):
                    t1 = (
                        0.5
                        * (-4 * J * aM * t + 2 * J * (J * t * t - v0 + vf) + a0 * a0 - af * af)
                        / (J * aM)
                    )
                    tt = ((aM - a0) / J, t1, t, 0.0, 0.0, 0.0, (af - aM) / J + t)
                    found |= self.check(tt, J, _ACC0, up)
        # ACC1
        if allow[2]:
            c = _poly_acc1(pd, v0, a0, vf, af, J, am)
            if win is None or not _no_root_acc1(c, win):
                for t in _real_roots(c, tsc, lo):
                    t5 = (
                        -J * (J * t * t + 2 * a0 * t + v0 - vf)
                        - 0.5 * a0 * a0
                        - 0.5 * af * af
                        + am * am
                    ) / (J * am)
                    tt = (t, 0.0, (a0 - am) / J + t, 0.0, 0.0, t5, (af - am) / J)
                    found |= self.check(tt, J, _ACC1, up)
        return found

    def root_window(self, up):
        """What bounds the durations of an acceptable NONE / ACC0 / ACC1 candidate of this
        direction, for the :func:`_no_root_none` family of tests: ``(jm, ahi, alo, a0, af,
        aM, am, dt, tol)`` in the mirrored frame (direction up: +jm first), the acceleration
        limits widened by 1e-6 of the limit (far beyond check()'s tolerances and rounding),
        ``dt`` the same margin in time, ``tol`` twice the largest final position error
        check() accepts; None (no test) where a start velocity or a boundary acceleration is
        outside the limits (the duration bound of :meth:`no_cruise_pair` needs them inside).
        """
        vtl, atl = self.vtol, self.atol
        vhi, vlo = self.vmax + vtl, -self.vdn - vtl
        ahi, alo = self.amax + atl, -self.adn - atl
        v0, a0, af = self.v0, self.a0, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        jm = self.jmax
        tol = self._tol2
        if tol is None:
            # the largest duration of such a candidate (see no_cruise_pair)
            vlim = max(vhi, -vlo)
            t_e = 5.0 * (ahi - alo) / jm + 2.0 * (2.0 * vlim + abs(v0) + abs(self.vf)) / min(
                self.amax, self.adn)
            tol = self._tol2 = 2.0 * self.end_tolerances(t_e)[0]
        da = 1e-6 * max(self.amax, self.adn)
        dt = 1e-6 * (self.amax + self.adn) / jm
        if up:
            return (jm, ahi + da, alo - da, a0, af, self.amax, -self.adn, dt, tol)
        return (jm, da - alo, -ahi - da, -a0, -af, self.adn, -self.amax, dt, tol)

    def fam_fallbacks(self, up):
        """Degenerate structures (numerical edge cases: zero-length phases)."""
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        J, aM, am, vM = self._dir(up)
        s = 1.0 if up else -1.0
        r = (a0 * a0 + af * af) / 2 + J * (vf - v0)
        if r >= 0:
            h0 = s * math.sqrt(r)
            if self.check(((h0 - a0) / J, 0.0, (h0 - af) / J, 0.0, 0.0, 0.0, 0.0), J, 0, up):
                return True
        if self.check(((af - a0) / J, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), J, 0, up):
            return True
        if 2 * a0 * J != 0.0:  # (a0 != 0, and the product not below the float range)
            t = (
                0.0,
                (af * af - a0 * a0 + 2 * J * (vf - v0)) / (2 * a0 * J),
                (a0 - af) / J,
                0.0,
                0.0,
                0.0,
                0.0,
            )
            if self.check(t, J, _ACC0, up):
                return True
        t = (
            (aM - a0) / J,
            (a0 * a0 + af * af - 2 * aM * aM + 2 * J * (vf - v0)) / (2 * aM * J),
            (aM - af) / J,
            0.0,
            0.0,
            0.0,
            0.0,
        )
        if self.check(t, J, _ACC0, up):
            return True
        tm = (aM - am) / J
        t = (
            (aM - a0) / J,
            (a0 * a0 - af * af) / (2 * aM * J) + (vf - v0 + J * tm * tm) / aM - 2 * tm,
            tm,
            0.0,
            0.0,
            0.0,
            (af - am) / J,
        )
        if self.check(t, J, _ACC0, up):
            return True
        # cruise at vM entered with a ramp down only / first ramp skipped
        r = af * af / (2 * J * J) + (vM - vf) / J
        if r >= 0.0:
            h1 = math.sqrt(r)
            for first in ((-a0 / J, 0.0, 0.0), (0.0, 0.0, a0 / J)):
                if self.check_cruise(first, (h1, 0.0, h1 + af / J), J, vM, up, _VEL):
                    return True
        t5 = -(af * af * 0.5 - am * am + J * (vM - vf)) / (am * J)
        if self.check_cruise(
            (0.0, 0.0, a0 / J), (-am / J, t5, -am / J + af / J), J, vM, up, _VEL | _ACC1
        ):
            return True
        return False

    def check_cruise(self, h1, h2, J, vM, up, lim):
        t3 = self._cruise_t3(h1, h2, J, vM)
        return self.check((h1[0], h1[1], h1[2], t3, h2[0], h2[1], h2[2]), J, lim, up)

    def _cruise_t3(self, h1, h2, J, vM):
        """The cruise at vM between the halves h1 (jerks J, 0, -J from the start state) and
        h2 (-J, 0, J to the target) that fills the displacement."""
        p, v, a = integ3(h1[0], 0.0, self.v0, self.a0, J)
        p, v, a = integ3(h1[1], p, v, a, 0.0)
        p, v, a = integ3(h1[2], p, v, a, -J)
        q, w, b = integ3(h2[0], 0.0, vM, 0.0, -J)
        q, w, b = integ3(h2[1], q, w, b, 0.0)
        q, w, b = integ3(h2[2], q, w, b, J)
        return (self.pd - p - q) / vM

    def solve_all(self):
        """All structures of both directions (no early exits), then the fallbacks."""
        for u in (True, False):
            self.fam_none_acc(u)
            self.fam_acc0acc1(u)
            self.fam_vel(u)
        if not self.cands:
            for u in (True, False):
                if self.fam_fallbacks(u):
                    break
        return self.cands

    def no_cruise_possible(self, up):
        """Which candidates without a velocity plateau of this direction can pass
        :meth:`check`: (NONE, ACC0, ACC1, ACC0_ACC1) as booleans; for a False one every root
        would be rejected, so its polynomial need not be solved (a cheap, conservative
        bound: True when unsure).

        Such a candidate holds |v| <= vlim at every knot and velocity extremum, so
        |pd| <= vlim * duration (+ the end tolerance). Its duration is bounded by its
        structure: the jerk phases by the acceleration range they cross (between checked
        knots), the hold at aM (ACC0) by the velocity at its end (a knot, <= vlim), the hold
        at am (ACC1) by the velocity at its start (a knot), which the last ramp ties to vf."""
        return self.no_cruise_pair((up,))[0]

    def no_cruise_pair(self, dirs=(True, False)):
        """:meth:`no_cruise_possible` of each direction in ``dirs`` (the part they share
        computed once)."""
        core = self._no_cruise(dirs)
        if core is None:
            return tuple(_ALL_POSSIBLE for _ in dirs)
        return tuple(ok for ok, _ in core)

    def _no_cruise(self, dirs, verdicts=True):
        """Per direction in ``dirs``: (the verdict of :meth:`no_cruise_possible` or None
        without ``verdicts``, the bound on the duration of a plateau-free candidate of that
        direction: the largest of the structures' bounds); None where a start velocity or a
        boundary acceleration is outside the limits (no bound)."""
        vtl, atl = self.vtol, self.atol
        vhi, vlo = self.vmax + vtl, -self.vdn - vtl
        ahi, alo = self.amax + atl, -self.adn - atl
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        J = self.jmax
        vlim = max(vhi, -vlo)
        # the end state is met to the end tolerances only (at most those of this duration)
        tsc = (ahi - alo) / J  # (the same in both directions)
        t_e = 5.0 * tsc + 2.0 * (2.0 * vlim + abs(v0) + abs(vf)) / min(self.amax, self.adn)
        ptl, vte, ate = self.end_tolerances(t_e)
        if verdicts:
            apd = abs(self.pd) - 2.0 * ptl
            lim = apd / (vlim * (1.0 + 1e-6))
            # sharper: the velocity also ramps from v0 and to vf at a bounded acceleration
            # (a <= ahi, >= alo at every knot, linear between; the rounding-level
            # corrections of reached limits allowed for), so |pd| <= the area under
            # min(vlim, v0 + ahi t, vf + |alo| (Tb - t)) (or its mirror for pd < 0),
            # clipped at 0
            e = 2e-9 * max(self.amax, self.adn)
            if self.pd >= 0.0:
                args = (v0, ahi + e, vf + 2.0 * vte, e - alo, vhi)
            else:
                args = (-v0, e - alo, 2.0 * vte - vf, ahi + e, -vlo)
        out: list = []
        for up in dirs:
            if up:
                a0_, af_, v0_, vf_ = a0, af, v0, vf
                aM, am = self.amax, -self.adn
                ahi_, alo_, vhi_ = ahi, alo, vhi
            else:  # mirrored: v -> -v, a -> -a
                a0_, af_, v0_, vf_ = -a0, -af, -v0, -vf
                aM, am = self.adn, -self.amax
                ahi_, alo_, vhi_ = -alo, -ahi, -vlo
            base = (ahi_ - a0_) / J + tsc + (af_ + 2.0 * ate - alo_) / J
            t1 = (vhi_ - v0_ - (aM * aM - a0_ * a0_) / (2.0 * J)) / aM
            afe = abs(af_) + 2.0 * ate
            vc = vf_ - 2.0 * vte - (afe * afe - am * am) / (2.0 * J)
            t5 = (vhi_ - vc) / -am
            t1 = t1 if t1 > 0.0 else 0.0
            t5 = t5 if t5 > 0.0 else 0.0
            tb3 = base + t1 + t5
            if not verdicts:
                out.append((None, tb3))
                continue
            if not (lim <= tb3):
                out.append((_NONE_POSSIBLE, tb3))
                continue
            # (the area grows with Tb: NONE's is the smallest, ACC0_ACC1's the largest)
            if lim <= base and _tent(*args, base) * (1.0 + 1e-6) >= apd:
                out.append((_ALL_POSSIBLE, tb3))
                continue
            if _tent(*args, tb3) * (1.0 + 1e-6) < apd:
                out.append((_NONE_POSSIBLE, tb3))
                continue
            tb1, tb2 = base + t1, base + t5
            out.append(((
                False,
                lim <= tb1 and _tent(*args, tb1) * (1.0 + 1e-6) >= apd,
                lim <= tb2 and _tent(*args, tb2) * (1.0 + 1e-6) >= apd,
                True,
            ), tb3))
        return out

    def duration_bound(self):
        """An upper bound [s] on the duration of every candidate :meth:`solve` can keep
        (any family, the degenerate fall-backs too), or None where a start velocity or a
        boundary acceleration is outside the limits.

        A candidate without a velocity plateau: its structure's bound (the jerk phases by
        the acceleration range they cross, the holds by the velocity range; see
        :meth:`no_cruise_possible`). A candidate with a cruise at +-vmax: its halves are
        closed forms and the cruise fills the displacement (:meth:`_cruise_bound`; with
        symmetric limits :meth:`_cruise_bound_fast`, the same to 1e-9)."""
        bound = self._plateau_free_bound()
        if bound is None:
            return None
        if self.vdn == self.vmax and self.adn == self.amax:
            return self._cruise_bound_fast(bound)
        d = self._cruise_bound()
        return d if d > bound else bound

    def _plateau_free_bound(self):
        """The larger of the two directions' plateau-free duration bounds of
        :meth:`_no_cruise` (0 at least), or None outside the limits: the same expressions,
        written out for :meth:`duration_bound`."""
        vtl, atl = self.vtol, self.atol
        vmax, vdn, amax, adn, J = self.vmax, self.vdn, self.amax, self.adn, self.jmax
        vhi, vlo = vmax + vtl, -vdn - vtl
        ahi, alo = amax + atl, -adn - atl
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        vlim = -vlo if -vlo > vhi else vhi  # max(vhi, -vlo)
        tsc = (ahi - alo) / J
        t_e = 5.0 * tsc + 2.0 * (2.0 * vlim + abs(v0) + abs(vf)) / (
            adn if adn < amax else amax)
        as_ = self._as
        vte = _END_REL * (self._vs + as_ * t_e)  # end_tolerances(t_e)[1:]
        vte = vte if vte > _V_PREC else _V_PREC
        ate = _END_REL * as_
        ate = ate if ate > _A_PREC else _A_PREC
        J2 = 2.0 * J
        out = 0.0
        for a0_, af_, v0_, vf_, aM, am, ahi_, alo_, vhi_ in (
                (a0, af, v0, vf, amax, -adn, ahi, alo, vhi),
                (-a0, -af, -v0, -vf, adn, -amax, -alo, -ahi, -vlo)):
            base = (ahi_ - a0_) / J + tsc + (af_ + 2.0 * ate - alo_) / J
            t1 = (vhi_ - v0_ - (aM * aM - a0_ * a0_) / J2) / aM
            afe = abs(af_) + 2.0 * ate
            t5 = (vhi_ - (vf_ - 2.0 * vte - (afe * afe - am * am) / J2)) / -am
            tb3 = base + (t1 if t1 > 0.0 else 0.0) + (t5 if t5 > 0.0 else 0.0)
            if tb3 > out:
                out = tb3
        return out

    def _cruise_bound_fast(self, floor=0.0):
        """:meth:`_cruise_bound` from the family-A displacement error (symmetric limits), or
        ``floor`` if that is larger: fam_vel's halves that check() can accept are the
        time-optimal transitions to and from vM that :func:`_cruise_D` integrates (a half
        with the other first jerk would pass vM; the variants with and without the hold
        that both hold the limits, to check()'s tolerance, differ in duration and
        displacement at second order), and a cruise at vM filling the displacement makes a
        duration of T - D(vM, T) / vM for any T, here 0 (one that check() rejects for a
        cruise below EPS, counted too, is shorter than its halves). Raised by 1e-9 of its
        terms for those second-order and rounding differences; where a fall-back's first
        ramp ends at +-vmax, :meth:`_cruise_bound` itself.

        The direction against pd is computed only where a coarse bound does not keep it
        below the rest: each transition lasts at most Tk = (2 amax + |a|) / jmax +
        (|vM - v| + a^2 / (2 jmax)) / amax (ramps, and a hold of the velocity change left),
        its velocity times sign(vM) is at least mk = sign(vM) v - a^2 / (2 jmax), so its
        displacement times sign(vM) at least min(0, Tk mk), and T1 + T2 + (pd - p1 - p2) / vM
        at most T1 + T2 + (sign(vM) pd - min(0, T1 m1) - min(0, T2 m2)) / vmax."""
        pd, vmax, jm = self.pd, self.vmax, self.jmax
        v0, a0 = self.v0, self.a0
        r0 = a0 * a0 / (2.0 * jm)
        e = 4e-9 * (vmax if vmax > 1.0 else 1.0)
        if abs(abs(v0 + r0) - vmax) <= e or abs(abs(v0 - r0) - vmax) <= e:
            d = self._cruise_bound()  # (the fall-backs' ramp may end at vM)
            return d if d > floor else floor
        vM = vmax if pd >= 0.0 else -vmax
        u = -_cruise_D(self, vM, 0.0)[0] / vM
        u += 1e-9 * (abs(u) + abs(pd / vM))
        out = u if u > floor else floor
        vM = -vM
        ub, mag = self._coarse_cruise(vM)
        if ub + 1e-8 * mag < out:
            return out
        u = -_cruise_D(self, vM, 0.0)[0] / vM
        u += 1e-9 * (abs(u) + abs(pd / vM))
        return u if u > out else out

    def _coarse_cruise(self, vM):
        """(An upper bound on T1 + T2 + (pd - p1 - p2) / vM for the time-optimal transitions
        to and from a cruise at vM = +-vmax, the magnitude of its terms): see
        :meth:`_cruise_bound_fast` (symmetric limits)."""
        pd, vmax, jm, amax = self.pd, self.vmax, self.jmax, self.amax
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        r0 = a0 * a0 / (2.0 * jm)
        rf = af * af / (2.0 * jm)
        t1 = (2.0 * amax + abs(a0)) / jm + (abs(vM - v0) + r0) / amax
        t2 = (2.0 * amax + abs(af)) / jm + (abs(vM - vf) + rf) / amax
        if vM > 0.0:
            m1, m2, spd = v0 - r0, vf - rf, pd
        else:
            m1, m2, spd = -v0 - r0, -vf - rf, -pd
        e1 = t1 * m1 if m1 < 0.0 else 0.0
        e2 = t2 * m2 if m2 < 0.0 else 0.0
        return t1 + t2 + (spd - e1 - e2) / vmax, t1 + t2 + (abs(pd) - e1 - e2) / vmax

    def _cruise_bound(self):
        """The longest duration (0 if none) of the structures with a cruise at +-vmax that
        check() could accept (halves with durations >= 0, a cruise >= EPS), both
        directions: fam_vel's four and the fall-backs'."""
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        jm, atl = self.jmax, self.atol
        out = 0.0
        for J, aM, am, vM in ((jm, self.amax, -self.adn, self.vmax),
                              (-jm, -self.adn, self.amax, -self.vdn)):
            # fam_vel's halves: (v0, a0) -> (vM, 0) with a hold at aM (A) or without (N)
            h1 = []  # the halves: (duration, displacement)
            h2 = []
            t1 = (a0 * a0 * 0.5 - aM * aM - J * (v0 - vM)) / (aM * J)
            x0, x2 = (aM - a0) / J, aM / J
            if not (min(x0, t1, x2) < 0.0):
                a = aM
                v = v0 + x0 * (a0 + x0 * J * 0.5)
                p = x0 * (v0 + x0 * (a0 * 0.5 + x0 * J / 6.0)) + t1 * (v + t1 * a * 0.5)
                v += t1 * a
                p += x2 * (v + x2 * (a * 0.5 - x2 * J / 6.0))
                h1.append((x0 + t1 + x2, p))
            r = a0 * a0 / (2 * J * J) + (vM - v0) / J
            if r >= 0.0:
                ta = math.sqrt(r)
                n0 = ta - a0 / J
                if not (jm * ta > abs(aM) * (1.0 + 1e-9) + atl) and not (min(n0, 0.0, ta) < 0.0):
                    a = a0 + n0 * J
                    v = v0 + n0 * (a0 + n0 * J * 0.5)
                    p = n0 * (v0 + n0 * (a0 * 0.5 + n0 * J / 6.0)) + ta * (
                        v + ta * (a * 0.5 - ta * J / 6.0))
                    h1.append((n0 + ta, p))
            # (vM, 0) -> (vf, af)
            t5 = -(af * af * 0.5 - am * am - J * (vf - vM)) / (am * J)
            y0 = -am / J
            y2 = y0 + af / J
            okA1 = not (min(y0, t5, y2) < 0.0)
            if okA1:
                a = -y0 * J
                v = vM - y0 * y0 * J * 0.5
                q = y0 * (vM - y0 * y0 * J / 6.0) + t5 * (v + t5 * a * 0.5)
                v += t5 * a
                q += y2 * (v + y2 * (a * 0.5 + y2 * J / 6.0))
                qA1 = q
                h2.append((y0 + t5 + y2, q))
            r = af * af / (2 * J * J) + (vM - vf) / J
            tb = math.sqrt(r) if r >= 0.0 else -1.0
            n2 = tb + af / J
            okN1 = tb >= 0.0 and not (min(tb, 0.0, n2) < 0.0)
            if okN1:
                # (fam_vel leaves out the one beyond the acceleration limit, the fall-backs
                # not)
                a = -tb * J
                v = vM - tb * tb * J * 0.5
                q = tb * (vM - tb * tb * J / 6.0) + n2 * (v + n2 * (a * 0.5 + n2 * J / 6.0))
                qN1 = q
                h2.append((tb + n2, q))
            for d1, p in h1:
                for d2, q in h2:
                    t3 = (pd - p - q) / vM
                    if t3 >= EPS and d1 + t3 + d2 > out:
                        out = d1 + t3 + d2
            # the fall-backs' cruises (fam_fallbacks, check_cruise): a first ramp only, which
            # check() keeps only where it ends at vM (to 1e-9; here to twice that)
            vt = 2e-9 * max(1.0, abs(vM))
            for d, jk, then_a1 in ((-a0 / J, J, False), (a0 / J, -J, True)):
                if not (d >= 0.0 and abs(v0 + d * (a0 + d * jk * 0.5) - vM) <= vt):
                    continue
                p = d * (v0 + d * (a0 * 0.5 + d * jk / 6.0))
                if okN1:
                    t3 = (pd - p - qN1) / vM
                    if t3 >= EPS and d + tb + n2 + t3 > out:
                        out = d + tb + n2 + t3
                if then_a1 and okA1:
                    t3 = (pd - p - qA1) / vM
                    if t3 >= EPS and d + y0 + t5 + y2 + t3 > out:
                        out = d + y0 + t5 + y2 + t3
        return out

    def solve(self):
        """Run the enumeration (same order and early exits as Ruckig's step 1)."""
        vf, af, pd = self.vf, self.af, self.pd
        if abs(vf) < EPS and abs(af) < EPS:
            up = pd >= 0
            if abs(self.v0) < EPS and abs(self.a0) < EPS and abs(pd) < EPS:
                self.fam_none_acc(up)
            else:
                for u in (up, not up):
                    if self.fam_vel(u):
                        break
                    ok = self.no_cruise_possible(u)
                    if (ok[0] or ok[1] or ok[2]) and self.fam_none_acc(u, ok):
                        break
                    if ok[3] and self.fam_acc0acc1(u):
                        break
        else:
            ok_up, ok_dn = self.no_cruise_pair()
            if ok_up[0] or ok_up[1] or ok_up[2]:
                self.fam_none_acc(True, ok_up)
            if ok_dn[0] or ok_dn[1] or ok_dn[2]:
                self.fam_none_acc(False, ok_dn)
            if ok_up[3]:
                self.fam_acc0acc1(True)
            if ok_dn[3]:
                self.fam_acc0acc1(False)
            self.fam_vel(True)
            self.fam_vel(False)
        if not self.cands:
            for u in (True, False):
                if self.fam_fallbacks(u):
                    break
        return self.cands


# ---------------------------------------------------------------------------------------
# braking pre-phase (same decisions as Ruckig's BrakeProfile)
def _v_at_t(v0, a0, j, t):
    return v0 + t * (a0 + j * t / 2)


def _v_at_a_zero(v0, a0, j):
    return v0 + (a0 * a0) / (2 * j)


def _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jMax):
    t_to_a_min = (a0 - aMin) / jMax
    t_to_v_max = a0 / jMax + math.sqrt(max(a0 * a0 + 2 * jMax * (v0 - vMax), 0.0)) / abs(jMax)
    t_to_v_min = a0 / jMax + math.sqrt(max(a0 * a0 / 2 + jMax * (v0 - vMin), 0.0)) / abs(jMax)
    t_min_to_v_max = min(t_to_v_max, t_to_v_min)
    if t_to_a_min < t_min_to_v_max:
        v_at_a_min = _v_at_t(v0, a0, -jMax, t_to_a_min)
        t_to_v_max_with_constant = -(v_at_a_min - vMax) / aMin
        t_to_v_min_with_constant = aMin / (2 * jMax) - (v_at_a_min - vMin) / aMin
        return (
            max(t_to_a_min - _BRAKE_EPS, 0.0),
            max(min(t_to_v_max_with_constant, t_to_v_min_with_constant), 0.0),
        ), -jMax
    return (max(t_min_to_v_max - _BRAKE_EPS, 0.0), 0.0), -jMax


def _acceleration_brake(v0, a0, vMax, vMin, aMax, aMin, jMax):
    t_to_a_max = (a0 - aMax) / jMax
    t_to_a_zero = a0 / jMax
    v_at_a_max = _v_at_t(v0, a0, -jMax, t_to_a_max)
    v_at_a_zero = _v_at_t(v0, a0, -jMax, t_to_a_zero)
    if (v_at_a_zero > vMax and jMax > 0) or (v_at_a_zero < vMax and jMax < 0):
        return _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jMax)
    if (v_at_a_max < vMin and jMax > 0) or (v_at_a_max > vMin and jMax < 0):
        t_to_v_min = -(v_at_a_max - vMin) / aMax
        t_to_v_max = -aMax / (2 * jMax) - (v_at_a_max - vMax) / aMax
        return (t_to_a_max + _BRAKE_EPS, max(min(t_to_v_min, t_to_v_max - _BRAKE_EPS), 0.0)), -jMax
    return (t_to_a_max + _BRAKE_EPS, 0.0), -jMax


def _brake(v0, a0, vmax, amax, jmax):
    """Brake pre-phase: ((t0, t1), jerk of segment 0); segment 1 has zero jerk."""
    vMax, vMin, aMax, aMin = vmax, -vmax, amax, -amax
    if a0 > aMax:
        return _acceleration_brake(v0, a0, vMax, vMin, aMax, aMin, jmax)
    if a0 < aMin:
        return _acceleration_brake(v0, a0, vMin, vMax, aMin, aMax, -jmax)
    if (v0 > vMax and _v_at_a_zero(v0, a0, -jmax) > vMin) or (
        a0 > 0 and _v_at_a_zero(v0, a0, jmax) > vMax
    ):
        return _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jmax)
    if (v0 < vMin and _v_at_a_zero(v0, a0, jmax) < vMax) or (
        a0 < 0 and _v_at_a_zero(v0, a0, -jmax) < vMin
    ):
        return _velocity_brake(v0, a0, vMin, vMax, aMin, aMax, -jmax)
    return (0.0, 0.0), 0.0

def _build(
    q0, v0, a0, q1, v1, a1, brake, durs, jerks, limits=(), kind="", direction=0, states=None
):
    """Profile from the brake segments and the main segments (zero durations dropped;
    ``jerks`` None: ``durs`` holds the (duration, jerk) pairs).

    ``states``: optional exact states ``(p, v, a)`` of the main part, three sequences with the
    state after segment k at index k + 1 (p relative to the start of the main part; as the
    candidate check made them: reached limits exact)."""
    fsum = math.fsum
    t, q, v, a, j = [0.0], [q0], [v0], [a0], []
    ts = []  # the durations so far: knot times by compensated summation

    def run(segs, p, vv, aa):  # the knots of segments of duration > 0, integrated exactly
        for d, jk in segs:
            if d > 0.0:
                j.append(jk)
                p, vv, aa = (
                    p + d * (vv + d * (aa * 0.5 + d * jk / 6.0)),
                    vv + d * (aa + d * jk * 0.5),
                    aa + d * jk,
                )
                ts.append(d)
                t.append(fsum(ts))
                q.append(q0 + p)
                v.append(vv)
                a.append(aa)
        return p, vv, aa

    p, vv, aa = run(brake, 0.0, v0, a0)
    nb = len(j)
    if states is None:
        p, vv, aa = run(durs if jerks is None else zip(durs, jerks, strict=False), p, vv, aa)
    else:
        sp, sv, sa = states
        for i, d in enumerate(durs):
            if d > 0.0:
                j.append(jerks[i])
                ts.append(d)
                t.append(fsum(ts))
                q.append(q0 + (p + sp[i + 1]))
                v.append(sv[i + 1])
                a.append(sa[i + 1])
    return _knot_profile(t, q, v, a, j, nb, q1, v1, a1, limits, kind, direction)


def _knot_profile(t, q, v, a, j, nb, q1, v1, a1, limits, kind, direction):
    """The profile of the knot lists t, q, v, a (K + 1 each) and the segments' jerks j (K;
    the first nb the brake's): the last knot set to the target exactly, the knots' v and a
    rounded onto a limit they exceed by rounding only (lists reused)."""
    K = len(j)
    if K:
        q[K], v[K], a[K] = q1, v1, a1
    # exact limit values on constant segments (remove rounding beyond the limits)
    if limits:
        for arr, lim in ((v, limits[0]), (a, limits[1])):
            part = arr[nb:] if nb else arr
            if max(part) <= lim and min(part) >= -lim:
                continue
            hi = lim + max(LIM_ABS, LIM_REL * lim)
            for k in range(nb, K + 1):
                x = arr[k]
                if lim < abs(x) <= hi:
                    arr[k] = lim if x > 0.0 else -lim
    j.append(0.0)
    t += q
    t += v
    t += a
    t += j
    return StateProfile.from_rows(t, K, 3, nb, tuple(limits), kind, direction)


_LIM_NAMES = {
    0: "NONE",
    _VEL: "VEL",
    _ACC0: "ACC0",
    _ACC1: "ACC1",
    _ACC0 | _ACC1: "ACC0_ACC1",
    _VEL | _ACC0: "ACC0_VEL",
    _VEL | _ACC1: "ACC1_VEL",
    _VEL | _ACC0 | _ACC1: "ACC0_ACC1_VEL",
}


# ---------------------------------------------------------------------------------------
# blocks
@dataclass(frozen=True)
class Interval:
    """Open interval (left, right) of durations that cannot be reached."""

    left: float
    right: float


@dataclass
class Block:
    """Reachable durations of one axis: [t_min, inf) minus up to two open intervals."""

    t_min: float
    blocked: list = field(default_factory=list)  # list of Interval
    _profiles: dict = field(default_factory=dict, repr=False)  # duration -> _Cand

    def is_blocked(self, T: float) -> bool:
        if T < self.t_min:
            return True
        return any(b.left < T < b.right for b in self.blocked)

    def interval_of(self, T: float):
        if T < self.t_min:
            return (0.0, self.t_min)
        for b in self.blocked:
            if b.left < T < b.right:
                return (b.left, b.right)
        return None


def _block_from_cands(cands, tb):
    """Ruckig's rule: 1 profile -> [tmin, inf); 3 -> min + one interval between the other
    two; 5 -> two intervals; 2 -> an interval between them; duplicates removed."""
    if len(cands) == 1:  # (the common case: what the general rule below gives)
        blk = Block(t_min=cands[0].dur + tb)
        blk._profiles[blk.t_min] = cands[0]
        return blk
    cs = sorted(cands, key=lambda c: c.dur)
    # remove numerical duplicates (same duration within a few ulp, or same structure)
    uniq = []
    for c in cs:
        if uniq and abs(c.dur - uniq[-1].dur) <= 1e-12 * max(1.0, c.dur):
            continue
        uniq.append(c)
    cs = uniq
    n = len(cs)
    if n == 0:
        return None
    blk = Block(t_min=cs[0].dur + tb)
    blk._profiles[blk.t_min] = cs[0]
    if n == 1:
        return blk
    if n == 2:
        blk.blocked.append(Interval(cs[0].dur + tb, cs[1].dur + tb))
        blk._profiles[cs[1].dur + tb] = cs[1]
        return blk
    rest = cs[1:]
    if len(rest) % 2 == 1:
        # an even number of candidates beyond the minimum is expected; drop the largest
        rest = rest[:-1]
    for k in range(0, min(len(rest), 4), 2):
        lo, hi = rest[k], rest[k + 1]
        blk.blocked.append(Interval(lo.dur + tb, hi.dur + tb))
        blk._profiles[hi.dur + tb] = hi
    return blk


# ---------------------------------------------------------------------------------------
# public API
def _unsolved(argument, value, detail):
    return InvalidInputError(argument, value, "a state the solver can plan", detail=detail)


def check_target(v1, a1, vmax, amax, jmax):
    """Refuse a target outside the limits or one that forces a velocity overshoot (as Ruckig)."""
    if abs(v1) > vmax:
        raise InvalidInputError("v1", v1, f"|v1| <= vmax = {vmax!r}")
    if abs(a1) > amax:
        raise InvalidInputError("a1", a1, f"|a1| <= amax = {amax!r}")
    if a1 < 0 and _v_at_a_zero(v1, a1, jmax) > vmax:
        raise InvalidInputError(
            "a1",
            a1,
            "v1 + a1^2 / (2 jmax) <= vmax for a1 < 0",
            detail=f"with v1 = {v1!r} the target forces a velocity above vmax = {vmax!r} "
            "before it is reached",
        )
    if a1 > 0 and _v_at_a_zero(v1, a1, -jmax) < -vmax:
        raise InvalidInputError(
            "a1",
            a1,
            "v1 - a1^2 / (2 jmax) >= -vmax for a1 > 0",
            detail=f"with v1 = {v1!r} the target forces a velocity below -vmax = {-vmax!r} "
            "before it is reached",
        )


def _target_inside(v1, a1, vmax, amax, jmax):
    """Whether :func:`check_target` accepts (v1, a1): its conditions in one expression (the
    fast path of validated floats; check_target names what fails)."""
    return (abs(v1) <= vmax and abs(a1) <= amax
            and not (a1 < 0 and v1 + (a1 * a1) / (2 * jmax) > vmax)
            and not (a1 > 0 and v1 + (a1 * a1) / (2 * -jmax) < -vmax))


def _check_inputs(q0, v0, a0, q1, v1, a1, vmax, amax, jmax):
    if (type(q0) is float and type(v0) is float and type(a0) is float and type(q1) is float
            and type(v1) is float and type(a1) is float and type(vmax) is float
            and type(amax) is float and type(jmax) is float
            and math.isfinite(q0 + v0 + a0 + q1 + v1 + a1)
            and 0.0 < vmax < math.inf and 0.0 < amax < math.inf and 0.0 < jmax < math.inf):
        # plain finite floats: what the checks below return unchanged
        if not _target_inside(v1, a1, vmax, amax, jmax):
            check_target(v1, a1, vmax, amax, jmax)  # (raises)
        return q0, v0, a0, q1, v1, a1, vmax, amax, jmax
    vals = [
        val.as_float(name, x)
        for name, x in (("q0", q0), ("v0", v0), ("a0", a0), ("q1", q1), ("v1", v1), ("a1", a1))
    ]
    vals += [
        val.positive_float(name, x) for name, x in (("vmax", vmax), ("amax", amax), ("jmax", jmax))
    ]
    check_target(vals[4], vals[5], vals[6], vals[7], vals[8])
    return vals


class Axis3:
    """Step 1 of one axis: brake, candidates, block.

    With ``solve=False`` only the brake and the problem after it; :meth:`solve` enumerates
    the candidates when they are needed (``block`` is None until then), and
    :meth:`below` tells without them whether a duration lies above every candidate.
    ``checked``: the arguments are floats already validated (finite, the limits > 0), only
    the target is checked against the limits."""

    def __init__(self, q0, v0, a0, q1, v1, a1, vmax, amax, jmax, solve=True, checked=False):
        if not checked:
            q0, v0, a0, q1, v1, a1, vmax, amax, jmax = _check_inputs(
                q0, v0, a0, q1, v1, a1, vmax, amax, jmax
            )
        elif not _target_inside(v1, a1, vmax, amax, jmax):
            check_target(v1, a1, vmax, amax, jmax)  # (raises)
        self.start = (q0, v0, a0)
        self.target = (q1, v1, a1)
        self.lims = (vmax, amax, jmax)
        if (-vmax <= v0 <= vmax and -amax <= a0 <= amax
                and not (a0 > 0 and v0 + (a0 * a0) / (2 * jmax) > vmax)
                and not (a0 < 0 and v0 + (a0 * a0) / (2 * -jmax) < -vmax)):
            tb0 = tb1 = jb = 0.0  # inside the limits: what _brake decides, written out
        else:
            (tb0, tb1), jb = _brake(v0, a0, vmax, amax, jmax)
        brake = []
        p, v, a = 0.0, v0, a0
        if tb0 > 0.0 or tb1 > 0.0:
            brake.append((tb0, jb))
            p, v, a = integ3(tb0, p, v, a, jb)
            if tb1 > 0.0:
                brake.append((tb1, 0.0))
                p, v, a = integ3(tb1, p, v, a, 0.0)
        self.brake = brake
        self.tb = math.fsum([d for d, _ in brake]) if brake else 0.0
        self.s = (p, v, a)  # state after braking, position relative to q0
        self.prob = _Problem((q1 - q0) - p, v, a, v1, a1, vmax, amax, jmax)
        self.block: Block | None = None
        self._bound: float | None = -1.0  # duration_bound, once computed
        if solve:
            self.solve()

    def solve(self) -> Block:
        """The candidates and their :class:`Block` (enumerated once)."""
        if self.block is None:
            blk = _block_from_cands(self.prob.solve(), self.tb)
            if blk is None:
                raise _unsolved("q1", self.target[0], "no valid profile found (numerical "
                                "failure); please report the input")
            self.block = blk
        return self.block

    def duration_bound(self) -> float | None:
        """An upper bound [s] on the duration of every candidate, brake included
        (:meth:`_Problem.duration_bound`; None: no bound)."""
        if self._bound is not None and self._bound < 0.0:
            d = self.prob.duration_bound()
            self._bound = None if d is None else self.tb + d
        return self._bound

    def duration_estimate(self) -> float:
        """A rough guess [s] of the minimum duration, to order joints by (no bound): the
        brake, then a cruise at vmax reached and left at amax with infinite jerk, plus one
        jerk ramp."""
        pr = self.prob
        vm, am = pr.vmax, pr.amax
        vc = vm if pr.pd >= 0.0 else -vm
        e0, ef = vc - pr.v0, vc - pr.vf
        return self.tb + abs(pr.pd) / vm + (e0 * e0 + ef * ef) / (2.0 * am * vm) + am / pr.jmax

    def below(self, T: float) -> bool:
        """Whether every candidate is shorter than T [s], by more than the tolerances of
        :func:`plan_duration3` (then T is reachable, in no blocked interval and no
        candidate's duration): known from :meth:`duration_bound`, without solving."""
        b = self._bound
        if b is not None and b < 0.0:
            b = self.duration_bound()
        return b is not None and b < T * (1.0 - 1e-11) - 1e-11

    def profile_of(self, c: _Cand) -> StateProfile:
        q0, v0, a0 = self.start
        q1, v1, a1 = self.target
        return _build(
            q0,
            v0,
            a0,
            q1,
            v1,
            a1,
            self.brake,
            c.t,
            c.j,
            self.lims,
            kind=f"UDDU/{_LIM_NAMES[c.lim]}",
            direction=c.dirn,
            states=(c.p, c.v, c.a),
        )


def block3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax) -> Block:
    """Minimum duration and blocked intervals of one axis (durations include the brake)."""
    return Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax).solve()


def plan3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, duration: float | None = None) -> StateProfile:
    """Time-optimal (or, with ``duration``, exactly that long) 3rd-order profile of one axis."""
    ax = Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax)
    if duration is None:
        blk = ax.solve()
        return ax.profile_of(blk._profiles[blk.t_min])
    return plan_duration3(ax, val.as_float("duration", duration))


# ---------------------------------------------------------------------------------------
# fixed duration (step 2)
def _vel_transition(vs, as_, ve, ae, amax, jmax):
    """Time-optimal velocity transition (vs, as) -> (ve, ae) under amax, jmax.

    Returns [(duration, jerk), ...] (at most 3 phases: jerk, hold, jerk) or None.
    """
    if as_ == ae:
        sig = 1.0 if ve >= vs else -1.0
    else:
        sd = 1.0 if ae > as_ else -1.0
        v_direct = vs + (ae * ae - as_ * as_) / (2.0 * sd * jmax)
        sig = 1.0 if ve >= v_direct else -1.0
    J = sig * jmax
    r = J * (ve - vs) + 0.5 * (as_ * as_ + ae * ae)
    if r < 0.0:
        if r > -1e-12 * (as_ * as_ + ae * ae + abs(J * (ve - vs))):
            r = 0.0
        else:
            return None
    A = sig * math.sqrt(r)
    if abs(A) <= amax:
        return [((A - as_) / J, J), (0.0, 0.0), ((A - ae) / J, -J)]
    A = sig * amax
    t0 = (A - as_) / J
    t2 = (A - ae) / J
    th = (ve - vs - (A * A - as_ * as_) / (2 * J) - (A * A - ae * ae) / (2 * J)) / A
    return [(t0, J), (th, 0.0), (t2, -J)]


def _run(segs, p, v, a):
    tt = 0.0
    for d, jk in segs:
        p, v, a = integ3(d, p, v, a, jk)
        tt += d
    return tt, p, v, a


def _cruise_eval(prob, Vc):
    """Family A: time-optimal transition to (Vc, 0), cruise, transition to the target."""
    h1 = _vel_transition(prob.v0, prob.a0, Vc, 0.0, prob.amax, prob.jmax)
    h2 = _vel_transition(Vc, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    if h1 is None or h2 is None:
        return None
    if min(h1[0][0], h1[1][0], h1[2][0]) < 0.0 or min(h2[0][0], h2[1][0], h2[2][0]) < 0.0:
        return None
    T1, p1, _, _ = _run(h1, 0.0, prob.v0, prob.a0)
    T2, p2, _, _ = _run(h2, 0.0, Vc, 0.0)
    t3 = (prob.pd - p1 - p2) / Vc
    return T1 + T2 + t3, t3, h1, h2


def _advance(segs, p, v, a, entered, vlim, alim, rec):
    """The exact state (p, v, a, entered) after constant-jerk segments [(d, jerk)] with
    |a| <= alim held at every end and |v| <= vlim at every end and extremum once inside
    (``entered``: a start outside the velocity limit may brake back in), or None where a
    limit is exceeded or a duration is negative (a duration of 0 changes nothing and is
    passed over). ``rec``: None, or lists (ds, t, p, v, a, jerk) that get each segment's
    duration and its end knot. The jerks are not checked."""
    for d, jk in segs:
        if not (d > 0.0):
            if d == 0.0:
                continue
            return None
        a2 = a + d * jk
        if abs(a2) > alim:
            return None
        v2 = v + d * (a + d * jk * 0.5)
        if entered:
            if abs(v2) > vlim:
                return None
            if jk != 0.0 and a * a2 < 0.0 and abs(v - a * a / (2 * jk)) > vlim:
                return None
        elif abs(v2) <= vlim:
            entered = True
        p, v, a = p + d * (v + d * (a * 0.5 + d * jk / 6.0)), v2, a2
        if rec is not None:
            ds, kt, kp, kv, ka, kj = rec
            ds.append(d)
            kt.append(math.fsum(ds))
            kp.append(p)
            kv.append(v)
            ka.append(a)
            kj.append(jk)
    return p, v, a, entered


def _validate_segments(prob, segs):
    """Exact integration + limit / target check of a general segment list (after brake)."""
    jlim = prob.jmax * (1 + 1e-12)
    if not all(abs(jk) <= jlim for _, jk in segs):  # (a NaN jerk too)
        return False
    vlim = prob.vmax + prob.vtol
    r = _advance(segs, 0.0, prob.v0, prob.a0, not (abs(prob.v0) > vlim), vlim,
                 prob.amax + prob.atol, None)
    if r is None:
        return False
    p, v, a, _ = r
    ptol, vtol, atol = prob.end_tolerances(math.fsum(d for d, _ in segs))
    return abs(p - prob.pd) < ptol and abs(v - prob.vf) < vtol and abs(a - prob.af) < atol


def _bisect(f, lo, hi, flo, fhi):
    """Bracketed root of f on [lo, hi] (f(lo), f(hi) of opposite signs); at most
    BISECT_MAX_ITER halvings (floating point exhausts far earlier: <= ~1100 for any
    double interval, ~60 for a positive one)."""
    for _ in range(BISECT_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        fm = f(mid)
        if fm is None:
            return None
        if (fm < 0.0) == (flo < 0.0):
            lo, flo = mid, fm
        else:
            hi, fhi = mid, fm
    return lo if abs(flo) <= abs(fhi) else hi


def illinois(f, lo, hi, flo, fhi, ftol):
    """Bracketed root (Illinois regula falsi with a bisection safeguard): at most
    BISECT_MAX_ITER evaluations; stops when |f| <= ftol or the bracket is one ulp wide."""
    side = 0
    for it in range(BISECT_MAX_ITER):
        if flo == fhi:
            x = 0.5 * (lo + hi)
        else:
            x = hi - fhi * (hi - lo) / (fhi - flo)
        # safeguard: every third step, or outside the bracket, bisect
        if it % 3 == 2 or not (min(lo, hi) < x < max(lo, hi)):
            x = 0.5 * (lo + hi)
        if x == lo or x == hi:
            break
        fx = f(x)
        if fx is None:
            return None
        if abs(fx) <= ftol:
            return x
        if (fx < 0.0) == (fhi < 0.0):
            hi, fhi = x, fx
            if side == -1:
                flo *= 0.5
            side = -1
        else:
            lo, flo = x, fx
            if side == 1:
                fhi *= 0.5
            side = 1
    return lo if abs(flo) <= abs(fhi) else hi


_N_GRID = 96
_GRID_COARSE = np.concatenate([np.geomspace(1e-9, 1e-2, 4), np.linspace(0.03, 1.0, 12)])
_GRID_FINE = np.concatenate([np.geomspace(1e-9, 1e-2, 12), np.linspace(0.02, 1.0, _N_GRID - 12)])


def _cruise_solve(prob, T, knots=None):
    """Find Vc with T(Vc) = T in family A; returns the segment list or None. The bracketed
    root of :func:`_cruise_D` first; the grid search only when that gives no valid profile.
    (``knots``: see :func:`_cruise_finish`, from the first.)"""
    segs = _cruise_fast(prob, T, knots)
    if segs is not None:
        return segs
    return _cruise_solve_grid(prob, T, _GRID_FINE)


def _vel_transition_vec(vs, as_, ve, ae, amax, jmax):
    """Vectorised _vel_transition: durations (t0, th, t2) and jerk sign arrays (NaN: none)."""
    vs, ve = np.broadcast_arrays(np.asarray(vs, float), np.asarray(ve, float))
    if as_ == ae:
        sig = np.where(ve >= vs, 1.0, -1.0)
    else:
        sd = 1.0 if ae > as_ else -1.0
        v_direct = vs + (ae * ae - as_ * as_) / (2.0 * sd * jmax)
        sig = np.where(ve >= v_direct, 1.0, -1.0)
    J = sig * jmax
    r = J * (ve - vs) + 0.5 * (as_ * as_ + ae * ae)
    r = np.where((r < 0.0) & (r > -1e-12 * (as_ * as_ + ae * ae + np.abs(J * (ve - vs)))), 0.0, r)
    with np.errstate(invalid="ignore", divide="ignore"):
        A = sig * np.sqrt(r)
        over = np.abs(A) > amax
        A = np.where(over, sig * amax, A)
        t0 = (A - as_) / J
        t2 = (A - ae) / J
        th = np.where(
            over, (ve - vs - (A * A - as_ * as_) / (2 * J) - (A * A - ae * ae) / (2 * J)) / A, 0.0
        )
    return t0, th, t2, J


def _cruise_grid_vec(prob, Vc):
    """T(Vc) - and validity - of family A on an array of cruise velocities."""
    t0, t1, t2, J1 = _vel_transition_vec(prob.v0, prob.a0, Vc, 0.0, prob.amax, prob.jmax)
    t4, t5, t6, J2 = _vel_transition_vec(Vc, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    with np.errstate(invalid="ignore", divide="ignore"):
        p, v, a = integ3(t0, 0.0, prob.v0, prob.a0, J1)
        p, v, a = integ3(t1, p, v, a, 0.0)
        p, v, a = integ3(t2, p, v, a, -J1)
        q, w, b = integ3(t4, 0.0, Vc, 0.0, J2)
        q, w, b = integ3(t5, q, w, b, 0.0)
        q, w, b = integ3(t6, q, w, b, -J2)
        t3 = (prob.pd - p - q) / Vc
        Tt = t0 + t1 + t2 + t3 + t4 + t5 + t6
        ok = (
            np.minimum(
                np.minimum(np.minimum(t0, t1), np.minimum(t2, t3)),
                np.minimum(np.minimum(t4, t5), t6),
            )
            >= 0.0
        ) & np.isfinite(Tt)
    return Tt, ok


def _cruise_finish(prob, T, x, knots=None):
    """The validated segments of family A at cruise velocity x and total duration T (the
    cruise takes what the transitions leave), or None (:func:`_cruise_eval` and
    :func:`_validate_segments` in one: the first transition's integration by :func:`_advance`
    is the validation's; a segment of duration 0 changes nothing there and is passed over,
    as in :func:`_build`). ``knots``: a list that gets, on success, the knot lists of the
    segments of duration > 0 as _build integrates them from the start state (t, relative
    positions, v, a; the jerks)."""
    v0, a0 = prob.v0, prob.a0
    h1 = _vel_transition(v0, a0, x, 0.0, prob.amax, prob.jmax)
    h2 = _vel_transition(x, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    if h1 is None or h2 is None:
        return None
    s0, s1, s2 = h1
    s4, s5, s6 = h2
    d0, d1, d2 = s0[0], s1[0], s2[0]
    d4, j4 = s4
    d5, j5 = s5
    d6, j6 = s6
    if min(d0, d1, d2) < 0.0 or min(d4, d5, d6) < 0.0:
        return None
    vlim = prob.vmax + prob.vtol
    alim = prob.amax + prob.atol
    # (the jerks are +-jmax or 0: _validate_segments' jerk test cannot fail here)
    fsum = math.fsum
    p, v, a = 0.0, v0, a0
    entered = not (abs(v) > vlim)
    rec = ds, kt, kp, kv, ka, kj = [], [0.0], [0.0], [v0], [a0], []
    r = _advance(h1, p, v, a, entered, vlim, alim, rec)
    if r is None:
        return None
    p, v, a, entered = r
    # the second transition's displacement (from (0, x, 0)): with the first one's, the sign
    # of the cruise they leave
    q = 0.0 + d4 * (x + d4 * (0.0 * 0.5 + d4 * j4 / 6.0))
    w, b = x + d4 * (0.0 + d4 * j4 * 0.5), 0.0 + d4 * j4
    q, w, b = (q + d5 * (w + d5 * (b * 0.5 + d5 * j5 / 6.0)), w + d5 * (b + d5 * j5 * 0.5),
               b + d5 * j5)
    q += d6 * (w + d6 * (b * 0.5 + d6 * j6 / 6.0))
    if (prob.pd - p - q) / x < 0.0:
        return None
    # make the total exactly T by the cruise duration
    t3 = T - fsum((d0, d1, d2, d4, d5, d6))
    if t3 < 0.0:
        return None
    segs = [s0, s1, s2, (t3, 0.0), s4, s5, s6]
    r = _advance(segs[3:], p, v, a, entered, vlim, alim, rec)
    if r is None:
        return None
    p, v, a, entered = r
    ptol, vtol, atol = prob.end_tolerances(fsum(ds))
    if abs(p - prob.pd) < ptol and abs(v - prob.vf) < vtol and abs(a - prob.af) < atol:
        if knots is not None:
            knots.append((kt, kp, kv, ka, kj))
        return segs
    return None


def _cruise_valid(prob, x):
    r = _cruise_eval(prob, x)
    if r is None or not (r[1] >= 0.0):
        return None
    if min(d for d, _ in r[2]) < 0.0 or min(d for d, _ in r[3]) < 0.0:
        return None
    return r[0]


def _cruise_solve_grid(prob, T, g):
    vmax = prob.vmax

    def f(x):
        r = _cruise_eval(prob, x)
        return None if r is None else r[0] - T

    # grid in Vc on both signs: geometric near 0 (where t3 -> infinity), uniform elsewhere
    edges = []
    for sgn in (1.0, -1.0):
        xa = sgn * vmax * g
        Tt, ok = _cruise_grid_vec(prob, xa)
        xs = xa.tolist()
        vals = [float(x) - T if o else None for x, o in zip(Tt.tolist(), ok.tolist(), strict=False)]
        for k in range(len(xs) - 1):
            fa, fb = vals[k], vals[k + 1]
            if (fa is None) != (fb is None):
                edges.append((xs[k], xs[k + 1], fa, fb))
            if fa is None or fb is None:
                continue
            if fa == 0.0 or (fa < 0.0) != (fb < 0.0) or fb == 0.0:
                x = (
                    xs[k]
                    if fa == 0.0
                    else (
                        xs[k + 1]
                        if fb == 0.0
                        else illinois(f, xs[k], xs[k + 1], fa, fb, 1e-15 * T)
                    )
                )
                if x is None:
                    continue
                segs = _cruise_finish(prob, T, x)
                if segs is not None:
                    return segs
    # second pass: the family's domain ends between two grid points (e.g. t3 -> 0): find the
    # end by bisection on validity, then bracket between it and the valid grid point
    for xa_, xb_, fa, fb in edges:
        good, bad, fg = (xa_, xb_, fa) if fa is not None else (xb_, xa_, fb)
        fe = fg
        xe = good
        for _ in range(60):
            m = 0.5 * (good + bad)
            if m == good or m == bad:
                break
            tm = _cruise_valid(prob, m)
            if tm is None:
                bad = m
            else:
                good, fe, xe = m, tm - T, m
        if xe == (xa_ if fa is not None else xb_) or (fe < 0.0) == (fg < 0.0):
            continue
        x0 = xa_ if fa is not None else xb_
        x = illinois(f, x0, xe, fg, fe, 1e-15 * T)
        if x is None:
            continue
        segs = _cruise_finish(prob, T, x)
        if segs is not None:
            return segs
    return None


def _cruise_D(prob, Vc, T):
    """Displacement error of family A at cruise velocity ``Vc`` and total duration ``T``:
    p1 + p2 + Vc (T - T1 - T2) - pd (T1, p1: the time-optimal transition (v0, a0) -> (Vc, 0);
    T2, p2: (Vc, 0) -> (vf, af)), and its derivative in Vc. Smooth in Vc (no 1/Vc), its sign
    is that of Vc (T - T(Vc)).

    The derivative is the integral of dv(t)/dVc over the fixed duration: t3 on the cruise
    and half the ramp next to it on each transition (the ramp from a = 0, or to it, is the
    only part of a transition whose velocity at a fixed time moves with Vc, by 2 s dA/dVc,
    with or without an acceleration hold): D' = t3 + tr1 / 2 + tr2 / 2 > 0 wherever the
    profile is valid (t3 >= 0), so the valid root is unique."""
    jmax, amax = prob.jmax, prob.amax
    v0, a0 = prob.v0, prob.a0
    vf, af = prob.vf, prob.af
    k = prob._dk
    if k is None:
        # what does not depend on Vc: where each transition's first jerk changes sign, and
        # a^2 / 2 of its boundary
        k = prob._dk = (
            v0 if a0 == 0.0 else (
                v0 - a0 * a0 / (2.0 * jmax) if a0 < 0.0 else v0 + a0 * a0 / (2.0 * jmax)),
            0.5 * a0 * a0,
            af * af / (2.0 * jmax) if af != 0.0 else 0.0,
            0.5 * af * af,
        )
    v_sw, h0, d_sw, hf = k
    # transition 1: (v0, a0) -> (Vc, 0)
    J = jmax if Vc >= v_sw else -jmax
    r = J * (Vc - v0) + h0
    A = _sqrt(r) if r > 0.0 else 0.0
    if J < 0.0:
        A = -A
    if -amax <= A <= amax:
        t0 = (A - a0) / J
        t2 = A / J
        # p over (t0, +J), (t2, -J)
        v1 = v0 + t0 * (a0 + 0.5 * t0 * J)
        p = t0 * (v0 + t0 * (0.5 * a0 + t0 * J / 6.0)) + t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T1 = t0 + t2
    else:
        A = amax if J > 0.0 else -amax
        t0 = (A - a0) / J
        t2 = A / J
        th = (Vc - v0 - (A * A - a0 * a0) / (2.0 * J) - A * A / (2.0 * J)) / A
        v1 = v0 + t0 * (a0 + 0.5 * t0 * J)
        p = t0 * (v0 + t0 * (0.5 * a0 + t0 * J / 6.0)) + th * (v1 + 0.5 * th * A)
        v1 += th * A
        p += t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T1 = t0 + th + t2
    ramps = t2
    # transition 2: (Vc, 0) -> (vf, af)
    if af == 0.0:
        J = jmax if vf >= Vc else -jmax
    elif af > 0.0:
        J = jmax if vf >= Vc + d_sw else -jmax
    else:
        J = jmax if vf >= Vc - d_sw else -jmax
    r = J * (vf - Vc) + hf
    A = _sqrt(r) if r > 0.0 else 0.0
    if J < 0.0:
        A = -A
    if -amax <= A <= amax:
        t0 = A / J
        t2 = (A - af) / J
        v1 = Vc + 0.5 * t0 * A
        p += t0 * (Vc + t0 * t0 * J / 6.0) + t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T2 = t0 + t2
        ramps += t0
    else:
        A = amax if J > 0.0 else -amax
        t0 = A / J
        t2 = (A - af) / J
        th = (vf - Vc - A * A / (2.0 * J) - (A * A - af * af) / (2.0 * J)) / A
        v1 = Vc + 0.5 * t0 * A
        p += t0 * (Vc + t0 * t0 * J / 6.0) + th * (v1 + 0.5 * th * A)
        v1 += th * A
        p += t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T2 = t0 + th + t2
        ramps += t0
    t3 = T - T1 - T2
    return p + Vc * t3 - prob.pd, t3 + 0.5 * ramps


def _cruise_root(prob, T, lo, hi, dlo, dhi):
    """Root of _cruise_D in [lo, hi] (dlo, dhi of opposite signs): Newton steps on D with
    its derivative, kept inside the shrinking bracket (a bisection where a step leaves it or
    shrinks it too little); at most BISECT_MAX_ITER evaluations."""
    tol = 1e-16 * (abs(prob.pd) + prob.vmax * T)
    if dlo > 0.0:
        lo, hi, dlo, dhi = hi, lo, dhi, dlo  # D(lo) < 0 < D(hi)
    x = hi - dhi * (hi - lo) / (dhi - dlo)  # regula falsi start
    s1 = s2 = abs(hi - lo)  # the last two step lengths
    for _ in range(BISECT_MAX_ITER):
        dx, ddx = _cruise_D(prob, x, T)
        if abs(dx) <= tol:
            return x
        if dx < 0.0:
            lo = x
        else:
            hi = x
        xn = x - dx / ddx if ddx > 0.0 else lo
        # outside the bracket, or not converging (a step over half the one before last):
        # bisect
        if not (min(lo, hi) < xn < max(lo, hi)) or abs(xn - x) > 0.5 * s2:
            xn = 0.5 * (lo + hi)
        elif abs(xn - x) <= 1e-9 * abs(x):
            # a Newton step this small: the next one would be below rounding (quadratic
            # convergence on the smooth piece), so xn is the root to double precision
            return xn
        s2, s1 = s1, abs(xn - x)
        if xn == x or xn == lo or xn == hi:
            break
        x = xn
    return x


def _cruise_newton0(prob, T, sgn, d0, dd0):
    """Root of _cruise_D on the side ``sgn`` of Vc = 0: Newton from 0 while the iterates keep
    the sign of D(0) (at most NEWTON_MAX_ITER steps, each inside (0, sgn vmax) and not
    longer than the one before); at the first sign change (or when a step is refused) the
    bracketed :func:`_cruise_root` takes over, bracketed by +-vmax if needed. None when D
    has the sign of D(0) at sgn vmax too (no bracket on this side)."""
    vmax = prob.vmax
    tol = 1e-16 * (abs(prob.pd) + vmax * T)
    x, dx, ddx = 0.0, d0, dd0
    s_prev = vmax
    for _ in range(NEWTON_MAX_ITER):
        if not (ddx > 0.0):
            break
        xn = x - dx / ddx
        step = abs(xn - x)
        if not (0.0 < xn * sgn < vmax) or step > s_prev:
            break
        if step <= 1e-9 * abs(x):
            return xn  # converged (see _cruise_root)
        dn, ddn = _cruise_D(prob, xn, T)
        if abs(dn) <= tol:
            return xn
        if (dn < 0.0) != (d0 < 0.0):
            return _cruise_root(prob, T, x, xn, dx, dn)
        x, dx, ddx, s_prev = xn, dn, ddn, step
    xe = sgn * vmax
    de = _cruise_D(prob, xe, T)[0]
    if de == 0.0:
        return xe
    if (de < 0.0) == (d0 < 0.0):
        return None
    return _cruise_root(prob, T, x, xe, dx, de)


def _cruise_fast(prob, T, knots=None):
    """Family A through the unique valid root of _cruise_D: bracketed between Vc = 0 and
    +-vmax (the side the sign of D(0) points to first); None when that bracket does not give
    a valid profile (the grid search then decides)."""
    vmax = prob.vmax
    d0, dd0 = _cruise_D(prob, 0.0, T)
    if d0 == 0.0:
        return None
    order = (1.0, -1.0) if d0 < 0.0 else (-1.0, 1.0)
    for sgn in order:
        x = _cruise_newton0(prob, T, sgn, d0, dd0)
        if x is None:
            continue
        if not (abs(x) >= 1e-9 * vmax):
            return None
        segs = _cruise_finish(prob, T, x, knots)
        if segs is not None:
            return segs
    return None


_FAMILY_SCALES = {
    # name: exponents (e_vup, e_vdown, e_aup, e_adown, e_j): the limits are scaled by
    # 2^(e x), x <= 0
    "reduced-jerk": (0.0, 0.0, 0.0, 0.0, 1.0),
    "reduced-acceleration": (0.0, 0.0, 1.0, 1.0, 0.0),
    "reduced-lower-acceleration": (0.0, 0.0, 0.0, 1.0, 0.0),
    "reduced-upper-acceleration": (0.0, 0.0, 1.0, 0.0, 0.0),
    "reduced-jerk+acceleration": (0.0, 0.0, 1.0, 1.0, 1.0),
    "reduced-upper-velocity": (1.0, 0.0, 0.0, 0.0, 0.0),
    "reduced-lower-velocity": (0.0, 1.0, 0.0, 0.0, 0.0),
    "time-scaled-limits": (1.0, 1.0, 2.0, 2.0, 3.0),
}
_X_GRID = (
    -0.01,
    -0.03,
    -0.06,
    -0.1,
    -0.15,
    -0.2,
    -0.3,
    -0.4,
    -0.55,
    -0.75,
    -1.0,
    -1.4,
    -2.0,
    -3.0,
    -4.5,
    -6.5,
    -9.0,
    -13.0,
    -20.0,
    -30.0,
)


def _family_cands(prob, x, ex):
    """Step-1 candidates under the lowered limits of family ``ex`` at parameter x, one per
    structure (direction, reached limits): {key: candidate}."""
    evu, evd, eau, ead, ej = ex
    vu, vd = prob.vmax * 2.0 ** (evu * x), prob.vdn * 2.0 ** (evd * x)
    au, ad = prob.amax * 2.0 ** (eau * x), prob.adn * 2.0 ** (ead * x)
    if not (-vd <= prob.vf <= vu and -ad <= prob.af <= au):
        return {}
    p = _Problem(
        prob.pd,
        prob.v0,
        prob.a0,
        prob.vf,
        prob.af,
        vu,
        au,
        prob.jmax * 2.0 ** (ej * x),
        vdn=vd,
        adn=ad,
    )
    p.vtol, p.atol = prob.vtol, prob.atol
    out = {}
    # structures: (direction, reached limits, rank by duration among equal structures)
    cs = sorted(p.solve_all(), key=lambda c: c.dur)
    for c in cs:
        r = 0
        while (c.dirn, c.lim, r) in out:
            if abs(out[(c.dirn, c.lim, r)].dur - c.dur) <= 1e-12 * max(1.0, c.dur):
                break
            r += 1
        out.setdefault((c.dirn, c.lim, r), c)
        if "min" not in out:
            out["min"] = c
    return out


def _structure_at_duration(prob, T, ex, k, x_lo, x_hi, f_lo, f_hi):
    """Structure ``k`` of :func:`_family_cands` bisected (bracketed, bounded) between x_lo
    and x_hi, where its duration minus T changes sign (f_lo, f_hi), to duration T: its
    validated segments, or None."""

    def f(xx):
        cc = _family_cands(prob, xx, ex).get(k)
        return None if cc is None else cc.dur - T

    xr = _bisect(f, x_lo, x_hi, f_lo, f_hi)
    if xr is None:
        return None
    cc = _family_cands(prob, xr, ex).get(k)
    if cc is None or abs(cc.dur - T) > 1e-12 * max(1.0, T):
        return None
    segs = [(d, jk) for d, jk in zip(cc.t, cc.j, strict=False)]
    return segs if _validate_segments(prob, segs) else None


def _limit_family_solve(prob, T, ex):
    """Family: step-1 profiles (each structure followed separately) under lowered limits
    (scaled by 2^(e x), x <= 0); x found by a bracketed bisection so that the duration of one
    structure is T. Segments or None."""
    prev = _family_cands(prob, 0.0, ex)
    x_prev = 0.0
    if not prev or min(c.dur for c in prev.values()) > T:
        return None
    for x in _X_GRID:
        cur = _family_cands(prob, x, ex)
        keys = sorted(cur, key=lambda k: k != "min")  # the fastest one first
        for k in keys:
            c = cur[k]
            cp = prev.get(k)
            if cp is None:
                continue
            fa, fb = cp.dur - T, c.dur - T
            if (fa < 0.0) == (fb < 0.0) and fa != 0.0 and fb != 0.0:
                continue

            segs = _structure_at_duration(prob, T, ex, k, x, x_prev, fb, fa)
            if segs is not None:
                return segs
        # structures that ended between x_prev and x: follow each to its end (bisection on
        # existence) and look for the duration there
        for k, cp in prev.items():
            if k in cur or k == "min":
                continue
            a_, b_ = x_prev, x
            c_end = cp
            for _ in range(60):
                m = 0.5 * (a_ + b_)
                cm = _family_cands(prob, m, ex).get(k)
                if cm is None:
                    b_ = m
                else:
                    a_, c_end = m, cm
            fa, fb = cp.dur - T, c_end.dur - T
            if a_ == x_prev or (fa < 0.0) == (fb < 0.0):
                continue

            segs = _structure_at_duration(prob, T, ex, k, a_, x_prev, fb, fa)
            if segs is not None:
                return segs
        if not cur:
            return None
        prev, x_prev = cur, x
        if min(c.dur for c in cur.values()) > T + 10.0 * T:
            break
    return None


def _poly_udud_T(pd, v0, a0, vf, af, J, T):
    """Cubic (highest first) in x = t0 of the fixed-duration UDUD profile without plateaus
    (jerks +J, -J, +J, -J; durations x, y, S1 - x, S2 - y); derived with sympy,
    derive/derive_udud.py (resultant of the velocity and position equations in y)."""
    c0 = (
        (1 / 2)
        * J
        * (
            J**2 * T**2
            + 2 * J * T * a0
            + 2 * J * T * af
            + 4 * J * v0
            - 4 * J * vf
            - a0**2
            + 2 * a0 * af
            - af**2
        )
    )
    c1 = (1 / 12) * (
        -9 * J**3 * T**3
        - 9 * J**2 * T**2 * a0
        - 27 * J**2 * T**2 * af
        - 12 * J**2 * T * v0
        + 60 * J**2 * T * vf
        - 48 * J**2 * pd
        + 15 * J * T * a0**2
        - 18 * J * T * a0 * af
        + 3 * J * T * af**2
        + 12 * J * a0 * v0
        - 12 * J * a0 * vf
        - 12 * J * af * v0
        + 12 * J * af * vf
        - 5 * a0**3
        + 15 * a0**2 * af
        - 15 * a0 * af**2
        + 5 * af**3
    )
    c2 = (
        -1
        / 48
        * (
            -15 * J**4 * T**4
            + 12 * J**3 * T**3 * a0
            - 60 * J**3 * T**3 * af
            + 48 * J**3 * T**2 * v0
            + 144 * J**3 * T**2 * vf
            - 192 * J**3 * T * pd
            + 30 * J**2 * T**2 * a0**2
            + 36 * J**2 * T**2 * a0 * af
            - 18 * J**2 * T**2 * af**2
            - 192 * J**2 * T * a0 * vf
            + 96 * J**2 * T * af * v0
            + 96 * J**2 * T * af * vf
            + 192 * J**2 * a0 * pd
            - 192 * J**2 * af * pd
            + 48 * J**2 * v0**2
            - 96 * J**2 * v0 * vf
            + 48 * J**2 * vf**2
            - 20 * J * T * a0**3
            + 60 * J * T * a0**2 * af
            - 60 * J * T * a0 * af**2
            + 20 * J * T * af**3
            + 5 * a0**4
            - 20 * a0**3 * af
            + 30 * a0**2 * af**2
            - 20 * a0 * af**3
            + 5 * af**4
        )
        / J
    )
    c3 = (
        -1
        / 96
        * (-J * T + a0 - af)
        * (
            -3 * J**4 * T**4
            + 12 * J**3 * T**3 * a0
            - 12 * J**3 * T**3 * af
            + 48 * J**3 * T**2 * v0
            + 48 * J**3 * T**2 * vf
            - 96 * J**3 * T * pd
            + 6 * J**2 * T**2 * a0**2
            + 36 * J**2 * T**2 * a0 * af
            + 6 * J**2 * T**2 * af**2
            - 96 * J**2 * T * a0 * vf
            + 96 * J**2 * T * af * v0
            + 96 * J**2 * a0 * pd
            - 96 * J**2 * af * pd
            + 48 * J**2 * v0**2
            - 96 * J**2 * v0 * vf
            + 48 * J**2 * vf**2
            - 4 * J * T * a0**3
            + 12 * J * T * a0**2 * af
            - 12 * J * T * a0 * af**2
            + 4 * J * T * af**3
            + a0**4
            - 4 * a0**3 * af
            + 6 * a0**2 * af**2
            - 4 * a0 * af**3
            + af**4
        )
        / J**2
    )
    return (c0, c1, c2, c3)


def _y_udud_T(v0, a0, vf, af, J, T, x):
    """y = t2 from the (linear in y) velocity equation."""
    A = -J * T + 2 * J * x + a0 - af
    B = (
        (1 / 4) * J * T**2
        + (1 / 2) * T * a0
        + (1 / 2) * T * af
        + v0
        - vf
        - 1 / 4 * a0**2 / J
        + (1 / 2) * a0 * af / J
        - 1 / 4 * af**2 / J
    )
    return -B / A


def _udud_solve(prob, T):
    """Fixed duration T with the four-phase UDUD profile (no plateaus), both directions:
    a cubic in t0 (closed-form coefficients), t2 from the velocity equation."""
    for J in (prob.jmax, -prob.jmax):
        S1 = (T + (prob.af - prob.a0) / J) / 2
        S2 = (T - (prob.af - prob.a0) / J) / 2
        if S1 < 0.0 or S2 < 0.0:
            continue
        c = _poly_udud_T(prob.pd, prob.v0, prob.a0, prob.vf, prob.af, J, T)
        for x in _real_roots(c, max(T, 1e-300)):
            if not (0.0 <= x <= S1):
                continue
            try:
                y = _y_udud_T(prob.v0, prob.a0, prob.vf, prob.af, J, T, x)
            except ZeroDivisionError:
                continue
            if not (0.0 <= y <= S2):
                continue
            segs = [(x, J), (y, -J), (S1 - x, J), (S2 - y, -J)]
            if _validate_segments(prob, segs):
                return segs
    return None


def plan_duration3(ax, T, index=None):
    blk = ax.block
    if blk is None and not ax.below(T):
        blk = ax.solve()
    if blk is not None:  # (else T lies above every candidate: reachable, none of them)
        tol = 1e-12 * max(1.0, T)
        iv = blk.interval_of(T)
        if iv is not None and not (abs(T - blk.t_min) <= tol):
            raise BlockedDurationError(
                T, blk.t_min, [(b.left, b.right) for b in blk.blocked], iv, index
            )
        # a step-1 candidate of (nearly) that duration
        for d, c in blk._profiles.items():
            if abs(d - T) <= tol:
                return ax.profile_of(c)
    Tm = T - ax.tb
    pr = ax.prob
    if pr.pd == 0.0 and pr.v0 == 0.0 and pr.a0 == 0.0 and pr.vf == 0.0 and pr.af == 0.0:
        # at rest on the target: stand still
        q0, v0, a0 = ax.start
        q1, v1, a1 = ax.target
        return _build(q0, v0, a0, q1, v1, a1, ax.brake, [Tm], [0.0], ax.lims, kind="stand-still")
    kn: list | None = None if ax.brake else []  # (with a brake _build integrates after it)
    segs = _cruise_fast(pr, Tm, kn)  # (_cruise_solve, written out)
    if segs is None:
        segs = _cruise_solve_grid(pr, Tm, _GRID_FINE)
    kind = "cruise"
    if kn:
        # the knots the cruise's validation integrated, as _build would
        t, ps, v, a, j = kn[0]
        q0 = ax.start[0]
        q1, v1, a1 = ax.target
        q = [q0]
        q += [q0 + x for x in ps[1:]]
        return _knot_profile(t, q, v, a, j, 0, q1, v1, a1, ax.lims, kind, 0)
    overflow = False
    try:
        if segs is None:
            segs = _udud_solve(ax.prob, Tm)
            kind = "UDUD/NONE"
        if segs is None:
            for kind, ex in _FAMILY_SCALES.items():  # noqa: B007 (kind is used after the loop)
                segs = _limit_family_solve(ax.prob, Tm, ex)
                if segs is not None:
                    break
    except OverflowError:  # powers of a duration this long leave the float range
        segs, overflow = None, True
    if segs is None:
        blk = ax.solve()
        raise InvalidInputError(
            "duration",
            T,
            f"a duration >= {blk.t_min!r} s outside the blocked intervals",
            detail="too long for the fixed-duration search in floating point (its polynomials "
            "overflow)" if overflow else "reachable, but no profile of this duration was found: "
            "a shape not covered yet by the fixed-duration search; please report the input",
        )
    q0, v0, a0 = ax.start
    q1, v1, a1 = ax.target
    return _build(
        q0,
        v0,
        a0,
        q1,
        v1,
        a1,
        ax.brake,
        segs,
        None,
        ax.lims,
        kind=kind,
        direction=0,
    )


# ---------------------------------------------------------------------------------------
# time synchronisation of several axes
def sync_duration(blocks: Sequence[Block]) -> float:
    """Earliest duration reachable by every axis (outside every blocked interval)."""
    lower = max([b.t_min for b in blocks])
    if not any([b.blocked for b in blocks]):
        return lower  # (what the search below gives without blocked intervals)
    cands = [b.t_min for b in blocks] + [iv.right for b in blocks for iv in b.blocked]
    for T in sorted(cands):
        if T < lower:
            continue
        if not any(b.is_blocked(T) for b in blocks):
            return T
    raise AssertionError("no common duration")  # cannot happen: the largest right end is free
