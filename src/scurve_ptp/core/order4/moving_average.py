"""The moving average: a 3rd-order trajectory under the jerk limit j' <= jmax averaged
over tau = 2 j'/smax is a 4th-order one (j' searched).
"""

from __future__ import annotations

import numpy as np

from ...errors import InvalidInputError
from ..order3 import EPS, LIM_ABS, LIM_REL, Axis3, integ3, plan_duration3
from ..state_profile import StateProfile
from .profile_check import integ4

MA_GRID = 16  # j' grid points (geometric, |j0| or 1e-6 jmax .. jmax)


def _seg_window_integral(q, v, a, j, L):
    """Integrals over [0, L] of (q, v, a, j) along a constant-jerk segment from (q, v, a)."""
    return (
        L * (q + L * (v / 2 + L * (a / 6 + L * j / 24))),
        L * (v + L * (a / 2 + L * j / 6)),
        L * (a + L * j / 2),
        L * j,
    )


class _Traj3:
    """Piecewise constant-jerk trajectory: knot times s[0..K], states, jerks (on a time axis
    that may start before 0)."""

    def __init__(self, s0, q, v, a, segs):
        self.s = [s0]
        self.q, self.v, self.a = [q], [v], [a]
        self.j = []
        for d, jk in segs:
            if d <= 0.0:
                continue
            q, v, a = integ3(d, q, v, a, jk)
            self.s.append(self.s[-1] + d)
            self.q.append(q)
            self.v.append(v)
            self.a.append(a)
            self.j.append(jk)

    def jerk_at(self, t):
        """Jerk of the segment containing t (right-continuous)."""
        k = max(0, min(len(self.j) - 1, _bisect_right(self.s, t) - 1))
        return self.j[k]

    def window(self, ta, tb):
        """Integrals of (q, v, a, j) over [ta, tb]."""
        out = [0.0, 0.0, 0.0, 0.0]
        k = max(0, min(len(self.j) - 1, _bisect_right(self.s, ta) - 1))
        t = ta
        while t < tb and k < len(self.j):
            end = self.s[k + 1] if k + 1 < len(self.j) else tb
            end = min(end, tb)
            if end > t:
                h = t - self.s[k]
                q, v, a = integ3(h, self.q[k], self.v[k], self.a[k], self.j[k])
                w = _seg_window_integral(q, v, a, self.j[k], end - t)
                for i in range(4):
                    out[i] += w[i]
            t = end
            k += 1
        return out


def _bisect_right(arr, x):
    lo, hi = 0, len(arr)
    while lo < hi:  # bounded: log2(len) steps
        mid = (lo + hi) // 2
        if x < arr[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


def ma_axis(st, tg, lims, jp, brake):
    """The 3rd-order part of a moving-average plan under the jerk limit ``jp``.

    ``st`` = (q0, v0, a0, j0), ``tg`` = (q1, v1, a1), ``lims`` = (vmax, amax, jmax, smax).
    Returns ``(tau, pre, ax, pre_brake)`` — the window, the start ``(qs, vs, as)`` of the
    constant-jerk pre-segment on [-tau, 0], the :class:`~..order3.Axis3` from its end to the
    shifted target, whether the pre-segment leaves the limits — or None."""
    q0, v0, a0, j0 = st
    q1, v1, a1 = tg
    vmax, amax, _, smax = lims
    tau = 2.0 * jp / smax
    if abs(j0) > jp * (1 + 1e-15):
        return None
    as_ = a0 - j0 * tau / 2
    vs = v0 - as_ * tau / 2 - j0 * tau * tau / 6
    qs = q0 - vs * tau / 2 - as_ * tau * tau / 6 - j0 * tau**3 / 24
    _, vz, az = integ3(tau, 0.0, vs, as_, j0)
    qz = q0 + integ3(tau, qs - q0, vs, as_, j0)[0]
    tolv = max(LIM_ABS, LIM_REL * vmax)
    tola = max(LIM_ABS, LIM_REL * amax)
    inside = (
        max(abs(as_), abs(az)) <= amax + tola
        and max(abs(vs), abs(vz)) <= vmax + tolv
        and not (as_ * az < 0.0 and j0 != 0.0 and abs(vs - as_ * as_ / (2 * j0)) > vmax + tolv)
    )
    if not (inside or brake):
        return None
    # shifted target: x3 holds a1 over the last window
    v1s = v1 - a1 * tau / 2
    q1s = q1 - v1s * tau / 2 - a1 * tau * tau / 6
    if max(abs(v1s), abs(v1s + a1 * tau)) > vmax + tolv:
        return None
    try:
        ax = Axis3(qz, vz, az, q1s, v1s, a1, vmax, amax, jp)
    except InvalidInputError:
        return None
    if ax.brake and not brake:
        return None
    return tau, (qs, vs, as_), ax, not inside


def ma_profile(st, tg, lims, m, T=None):
    """The moving-average profile of ``m`` (from :func:`ma_axis`): time-optimal, or of
    duration ``T`` (None when the 3rd-order part cannot take ``T - tau``)."""
    tau, pre, ax, pre_brake = m
    if T is None:
        p3 = ax.profile_of(ax.block._profiles[ax.block.t_min])
        T = tau + p3.duration
    else:
        T3 = T - tau
        if not (T3 >= 0.0):
            return None
        try:
            p3 = plan_duration3(ax, T3)
        except InvalidInputError:
            return None
    segs = [(tau, st[3])]
    segs += zip(np.diff(p3.t).tolist(), p3.u.tolist(), strict=True)
    segs.append((tau, 0.0))  # hold of the target acceleration a1 (jerk 0)
    brake_end = p3.brake_duration + tau if (p3.n_brake or pre_brake) else 0.0
    return _average(st, tg, lims, tau, pre, segs, T, brake_end)


def _average(st, tg, lims, tau, pre, segs, T4, brake_end):
    """The average over the window ``tau`` of the constant-jerk trajectory ``segs`` (which
    starts at -tau from ``pre``): knots at every x3 knot s and s + tau inside [0, T4]."""
    q0, v0, a0, j0 = st
    q1, v1, a1 = tg
    tr = _Traj3(-tau, *pre, segs)
    ks = sorted(
        {0.0, T4}
        | {s for s in tr.s if 0.0 < s < T4}
        | {s + tau for s in tr.s if 0.0 < s + tau < T4}
    )
    knots = [ks[0]]
    for s in ks[1:]:  # merge knots closer than a few ulps
        if s - knots[-1] > 4 * EPS * max(1.0, T4):
            knots.append(s)
    knots[-1] = T4
    K = len(knots) - 1
    t = np.array(knots)
    q, v, a, j = (np.empty(K + 1) for _ in range(4))
    u = np.empty(K)
    for i in range(K):
        mid = 0.5 * (knots[i] + knots[i + 1])
        u[i] = (tr.jerk_at(mid) - tr.jerk_at(mid - tau)) / tau
    # knot states: the window averages (each exact up to rounding), then the segment
    # polynomials from the previous knot wherever they agree to rounding, so that each segment
    # ends exactly in the next knot's state (C3 by construction; long segments would amplify
    # a rounding difference of the averages)
    x = (q0, v0, a0, j0)
    q[0], v[0], a[0], j[0] = x
    jr, ar = 1e-12 * lims[2], 1e-12 * lims[1]
    for i in range(1, K + 1):
        x = integ4(knots[i] - knots[i - 1], *x, u[i - 1])
        if i < K and u[i] == 0.0 and abs(x[3]) <= jr:
            # a hold of x3 averaged is a hold: its jerk is 0, and a cruise's acceleration
            # too (rounding left there would grow quadratically over a long segment)
            x = (x[0], x[1], 0.0 if abs(x[2]) <= ar else x[2], 0.0)
        q[i], v[i], a[i], j[i] = x
    # the end the segments reach must be the target (the 3rd-order part is accurate to its
    # solver's tolerances, which a long plan at a high speed can magnify): else no profile
    scale = [max(1.0, float(np.abs(z).max())) for z in (q - q0, v, a, j)]
    scale[0] += 1e-3 * scale[1] * T4  # + the velocity's rounding (1e-12) over the duration
    if any(abs(e - g) > 1e-9 * sc for e, g, sc in zip(x, (q1, v1, a1, 0.0), scale, strict=True)):
        return None
    q[K], v[K], a[K], j[K] = q1, v1, a1, 0.0
    n_brake = 0
    if brake_end > 0.0:
        lim = brake_end + 8 * EPS * max(1.0, T4)
        n_brake = int(np.searchsorted(t[1:], lim, side="right"))
    return StateProfile(t=t, q=q, v=v, a=a, j=j, u=u, order=4, n_brake=n_brake,
                        limits=tuple(lims), kind="moving-average", direction=0)
