"""A 4th-order profile's pieces checked: exact integration, the extrema of a segment,
the limit violations of a snap-arc plan, the knots a checked plan becomes; the target and
input checks.
"""

from __future__ import annotations

import math

import numpy as np

from ... import _validate as val
from ...errors import InvalidInputError
from ..order3 import LIM_ABS, LIM_REL, check_target
from ..state_profile import StateProfile


def integ4(t, q, v, a, j, sn):
    return (
        q + t * (v + t * (a / 2 + t * (j / 6 + t * sn / 24))),
        v + t * (a + t * (j / 2 + t * sn / 6)),
        a + t * (j + t * sn / 2),
        j + t * sn,
    )


def _extremum_times(a, j, sn):
    """Where a and v may have an interior extremum on a segment of constant snap ``sn`` that
    starts with acceleration ``a`` and jerk ``j`` (times not yet limited to the segment):
    ``(ta, tv)``, ta where j(t) = 0, tv where a(t) = a + j t + sn t^2 / 2 = 0."""
    if sn == 0.0:
        return [], ([-a / j] if j != 0.0 else [])
    disc = j * j - 2.0 * sn * a
    if disc < 0.0:
        return [-j / sn], []
    r = math.sqrt(disc)
    return [-j / sn], [(-j + r) / sn, (-j - r) / sn]


def prefix_ok(q, v, a, j, sn, d, vmax, amax):
    """Limits along a constant-snap segment (exact extremes)."""
    tolv = max(LIM_ABS, LIM_REL * vmax)
    tola = max(LIM_ABS, LIM_REL * amax)
    ta, tv = _extremum_times(a, j, sn)
    for t in [0.0, d, *ta, *tv]:
        if 0.0 <= t <= d:
            _, vv, aa, _ = integ4(t, q, v, a, j, sn)
            if abs(vv) > vmax + tolv or abs(aa) > amax + tola:
                return False
    return True


def r4_check(q0, v0, a0, j0, segs, vmax, amax, jmax, smax):
    """Exact integration of a (duration, snap) list; limits checked at the exact extremes.
    Returns the end state or None."""
    tolj = max(LIM_ABS, LIM_REL * jmax)
    q, v, a, j = q0, v0, a0, j0
    for d, sn in segs:
        if not prefix_ok(q, v, a, j, sn, d, vmax, amax):
            return None
        q, v, a, j = integ4(d, q, v, a, j, sn)
        if abs(j) > jmax + tolj:
            return None
    return q, v, a, j


def profile4_from_segs(q0, v0, a0, j0, q1, v1, a1, segs, limits, kind, T=None):
    segs = [(d, sn) for d, sn in segs if d > 0.0]
    K = len(segs)
    t, q, v, a, j = (np.empty(K + 1) for _ in range(5))
    u = np.empty(K)
    t[0], q[0], v[0], a[0], j[0] = 0.0, q0, v0, a0, j0
    qq, vv, aa, jj = q0, v0, a0, j0
    acc = []
    for i, (d, sn) in enumerate(segs):
        qq, vv, aa, jj = integ4(d, qq, vv, aa, jj, sn)
        acc.append(d)
        t[i + 1] = math.fsum(acc)
        q[i + 1], v[i + 1], a[i + 1], j[i + 1] = qq, vv, aa, jj
        u[i] = sn
    q[K], v[K], a[K], j[K] = q1, v1, a1, 0.0
    if T is not None and K:
        t[K] = T
    return StateProfile(
        t=t,
        q=q,
        v=v,
        a=a,
        j=j,
        u=u,
        order=4,
        n_brake=0,
        limits=tuple(limits),
        kind=kind,
        direction=0,
    )


def violations(st, arcs, lims):
    """Per violated component, largest excess first: (arc index, component, time in the arc,
    sign) of the largest relative limit excess of v (1), a (2) or j (3) along the arcs; []
    when the limits hold."""
    vmax, amax, jmax, _ = lims
    worst = {}
    x = st
    for k, (u, t, _) in enumerate(arcs):
        q, v, a, j = x
        ta, tv = _extremum_times(a, j, u)
        cand = [(0.0, 3), (t, 3), (0.0, 2), (t, 2), (0.0, 1), (t, 1)]
        cand += [(tt, 2) for tt in ta] + [(tt, 1) for tt in tv]
        for tau, c in cand:
            if not (0.0 <= tau <= t):
                continue
            y = integ4(tau, q, v, a, j, u)
            lim = (vmax, amax, jmax)[c - 1]
            ex = abs(y[c]) / lim - 1.0
            if ex > 1e-12 and (c not in worst or ex > worst[c][0]):
                worst[c] = (ex, k, c, tau, math.copysign(1.0, y[c]))
        x = integ4(t, q, v, a, j, u)
    return [w[1:] for w in sorted(worst.values(), reverse=True)]


def worst_violation(st, arcs, lims):
    """The largest of :func:`violations`, or None when the limits hold."""
    ws = violations(st, arcs, lims)
    return ws[0] if ws else None


def state_after(st, arcs):
    x = st
    for u, t, _ in arcs:
        x = integ4(t, *x, u)
    return x


def plan_peaks(st, arcs):
    """Largest |v|, |a|, |j| along the arcs (exact extremes)."""
    out = [0.0, 0.0, 0.0]
    x = st
    for u, t, _ in arcs:
        q, v, a, j = x
        ta, tv = _extremum_times(a, j, u)
        for tau in [0.0, t, *ta, *tv]:
            if 0.0 <= tau <= t:
                y = integ4(tau, q, v, a, j, u)
                for c in range(3):
                    out[c] = max(out[c], abs(y[c + 1]))
        x = integ4(t, q, v, a, j, u)
    return out


def post_brake_ok(p):
    """After the brake of ``p``: |a|, |j| within their limits at the exact extremes, and a
    velocity still beyond vmax only shrinking until it is inside, then inside."""
    vmax, amax, jmax = p.limits[:3]
    tv, ta, tj = (1 + 1e-9) * vmax, (1 + 1e-9) * amax, (1 + 1e-9) * jmax
    inside, last = False, math.inf
    for k in range(p.n_brake, len(p.u)):
        x = (p.q[k], p.v[k], p.a[k], p.j[k])
        sn, d = p.u[k], p.t[k + 1] - p.t[k]
        ea, ev = _extremum_times(x[2], x[3], sn)
        for t in sorted(t for t in [0.0, d, *ea, *ev] if 0.0 <= t <= d):
            _, v, a, j = integ4(t, *x, sn)
            if abs(a) > ta or abs(j) > tj:
                return False
            if abs(v) <= tv:
                inside = True
            elif inside or abs(v) > last * (1 + 1e-12):
                return False
            last = abs(v)
    return True


def unsolved(argument, value):
    return InvalidInputError(argument, value, "a state the solver can plan",
                             detail="no valid 4th-order profile found (numerical failure); "
                             "please report the input")


def validated4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax):
    st = [val.as_float(name, x) for name, x in (("q0", q0), ("v0", v0), ("a0", a0),
                                                  ("j0", j0), ("q1", q1), ("v1", v1), ("a1", a1))]
    lims = [val.positive_float(name, x) for name, x in (("vmax", vmax), ("amax", amax),
                                                          ("jmax", jmax), ("smax", smax))]
    check_target(st[5], st[6], *lims[:3])
    check_target4(st[5], st[6], *lims)
    return st + lims


def ramp_velocity(a, jmax, smax):
    """Velocity gained while the acceleration rises from 0 to ``a`` >= 0 as fast as the jerk
    and snap limits allow, starting and ending with jerk 0: ``a T / 2`` (the rise is symmetric)
    with ``T = a/jmax + jmax/smax`` (jerk trapezoid) or ``2 sqrt(a/smax)`` (triangle)."""
    t = a / jmax + jmax / smax if a * smax >= jmax * jmax else 2.0 * math.sqrt(a / smax)
    return a * t / 2.0


def check_target4(v1, a1, vmax, amax, jmax, smax):
    """Refuse a target whose acceleration forces a velocity beyond the limit before it is
    reached under the snap limit (the fastest rise of a to a1 gives the least velocity change,
    so this is exact; the 4th-order twin of :func:`~..order3.check_target`)."""
    dv = ramp_velocity(abs(a1), jmax, smax)
    tol = LIM_REL * vmax
    if a1 > 0 and v1 - dv < -vmax - tol:
        raise InvalidInputError("a1", a1, "v1 - dv(a1) >= -vmax for a1 > 0", detail=(
            f"with v1 = {v1!r} and smax = {smax!r} the target forces a velocity below "
            f"-vmax = {-vmax!r} before it is reached (dv(a1) = {dv!r}: the velocity an "
            "acceleration rise to a1 takes)"))
    if a1 < 0 and v1 + dv > vmax + tol:
        raise InvalidInputError("a1", a1, "v1 + dv(a1) <= vmax for a1 < 0", detail=(
            f"with v1 = {v1!r} and smax = {smax!r} the target forces a velocity above "
            f"vmax = {vmax!r} before it is reached (dv(a1) = {dv!r}: the velocity an "
            "acceleration rise to |a1| takes)"))
