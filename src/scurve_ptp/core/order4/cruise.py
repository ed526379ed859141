"""The snap cruise: time-optimal (v, a, j) transitions into and out of a cruise at a
velocity (at +-vmax for the minimum, lower for a given duration).
"""

from __future__ import annotations

import math

from ...errors import InvalidInputError
from ..order3 import Axis3
from .profile_check import integ4, r4_check

CRUISE_GRID = 20


def cruise4_ok(st, tg, lims, segs):
    q0, v0, a0, j0 = st
    q1, v1, a1 = tg
    vmax, amax, jmax, smax = lims
    end = r4_check(q0, v0, a0, j0, segs, vmax, amax, jmax, smax)
    if end is None:
        return False
    scale = max(1.0, abs(q1), abs(q0))
    return (
        abs(end[0] - q1) <= 1e-9 * scale
        and abs(end[1] - v1) <= 1e-9 * max(1.0, vmax)
        and abs(end[2] - a1) <= 1e-9 * max(1.0, amax)
        and abs(end[3]) <= 1e-9 * max(1.0, jmax)
    )


def _snap_transition(v0, a0, j0, v1, a1, amax, jmax, smax):
    """(duration, snap) list of the time-optimal (v, a, j) transition, or None."""
    try:
        ax = Axis3(v0, a0, j0, v1, a1, 0.0, amax, jmax, smax)
    except InvalidInputError:
        return None
    if ax.brake:
        return None
    c = ax.block._profiles[ax.block.t_min]
    return [(d, sn) for d, sn in zip(c.t, c.j, strict=False) if d > 0.0]


def cruise4_eval(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, Vc):
    h1 = _snap_transition(v0, a0, j0, Vc, 0.0, amax, jmax, smax)
    h2 = _snap_transition(Vc, 0.0, 0.0, v1, a1, amax, jmax, smax)
    if h1 is None or h2 is None:
        return None
    qa, va, aa, ja = q0, v0, a0, j0
    for d, sn in h1:
        qa, va, aa, ja = integ4(d, qa, va, aa, ja, sn)
    qb, vb, ab, jb = 0.0, Vc, 0.0, 0.0
    for d, sn in h2:
        qb, vb, ab, jb = integ4(d, qb, vb, ab, jb, sn)
    t3 = (q1 - qa - qb) / Vc
    if not (t3 >= 0.0):
        return None
    segs = h1 + [(t3, 0.0)] + h2
    T = math.fsum(d for d, _ in segs)
    return T, segs, t3
