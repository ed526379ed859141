"""The polynomial coefficients of the 3rd-order profile families, derived with sympy by
``tools/derive3.py`` (which documents each family's factor K; ``tests/test_derive3.py`` derives
them again and compares them with these, as expressions).
"""

from __future__ import annotations


def poly_none(pd, v0, a0, vf, af, J):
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


def poly_acc0(pd, v0, a0, vf, af, J, aM):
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


def poly_acc1(pd, v0, a0, vf, af, J, am):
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


def poly_acc0acc1(pd, v0, a0, vf, af, J, aM, am):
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


def poly_udud_T(pd, v0, a0, vf, af, J, T):
    """Cubic (highest first) in x = t0 of the fixed-duration UDUD profile without plateaus
    (jerks +J, -J, +J, -J; durations x, y, S1 - x, S2 - y); derived with sympy,
    ``tools/derive3.py`` (the position equation at the y of the velocity equation, times
    A^2)."""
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


def y_udud_T(v0, a0, vf, af, J, T, x):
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
