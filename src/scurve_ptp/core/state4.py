"""4th-order (snap-limited) state-to-state profiles of one joint (numpy only)."""

from __future__ import annotations

import math

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from .search import golden_min
from .state3 import EPS, LIM_ABS, LIM_REL, Axis3, check_target, integ3
from .state_profile import StateProfile


# =======================================================================================
# 4th order (snap-limited): moving-average construction
#
# A feasible 3rd-order trajectory x3 (jerk limit j' <= jmax) averaged over a sliding window
# of width tau = 2 j'/smax, x4(t) = (1/tau) * integral_{t-tau}^{t} x3(u) du, is a 4th-order
# trajectory: its snap (j3(t) - j3(t-tau))/tau is bounded by 2 j'/tau = smax, and averaging
# keeps |v|, |a|, |j| within the bounds x3 holds. The pre-history of x3 on [-tau, 0] is one
# segment of constant jerk j0 chosen so that its average is the start state (q0, v0, a0, j0);
# after its end x3 holds the constant acceleration a1 so that the average over the last window
# is the target (q1, v1, a1, 0). The 3rd-order part from x3(0) to the shifted target is the
# time-optimal one above; j' is chosen (bounded grid + golden-section search) to minimise the
# total duration T3(j') + tau(j').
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


def _order4_attempt(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, jp):
    """One moving-average plan with 3rd-order jerk limit jp; (duration, pieces) or None."""
    tau = 2.0 * jp / smax
    if abs(j0) > jp * (1 + 1e-15):
        return None
    # pre-segment on [-tau, 0]: constant jerk j0 from (qs, vs, as) with average = start state
    as_ = a0 - j0 * tau / 2
    vs = v0 - as_ * tau / 2 - j0 * tau * tau / 6
    qs = q0 - vs * tau / 2 - as_ * tau * tau / 6 - j0 * tau**3 / 24
    _, vz, az = integ3(tau, 0.0, vs, as_, j0)
    qz = q0 + (integ3(tau, qs - q0, vs, as_, j0)[0])
    tolv = max(LIM_ABS, LIM_REL * vmax)
    tola = max(LIM_ABS, LIM_REL * amax)
    if max(abs(as_), abs(az)) > amax + tola:
        return None
    for vv in (vs, vz):
        if abs(vv) > vmax + tolv:
            return None
    if as_ * az < 0.0 and j0 != 0.0 and abs(vs - as_ * as_ / (2 * j0)) > vmax + tolv:
        return None
    # shifted target: x3 holds a1 after its end
    v1s = v1 - a1 * tau / 2
    q1s = q1 - v1s * tau / 2 - a1 * tau * tau / 6
    if max(abs(v1s), abs(v1s + a1 * tau)) > vmax + tolv:
        return None
    try:
        ax = Axis3(qz, vz, az, q1s, v1s, a1, vmax, amax, jp)
    except InvalidInputError:
        return None
    if ax.brake:
        return None
    c = ax.block._profiles[ax.block.t_min]
    T3 = ax.block.t_min
    return T3 + tau, (tau, (qs, vs, as_, j0), ax, c)


def _order4_build(q0, v0, a0, j0, q1, v1, a1, pieces, limits):
    tau, (qs, vs, as_, j0_), ax, c = pieces
    segs = [(tau, j0_)] + [(d, jk) for d, jk in zip(c.t, c.j, strict=False)]
    T3 = math.fsum(d for d, _ in segs[1:])
    segs.append((tau, 0.0))  # hold of the target acceleration a1 (jerk 0)
    tr = _Traj3(-tau, qs, vs, as_, segs)
    # 4th-order knots: x3 knots s and s + tau inside [0, T3 + tau]
    T4 = T3 + tau
    ks = sorted(
        set(
            [0.0, T4]
            + [s for s in tr.s if 0.0 < s < T4]
            + [s + tau for s in tr.s if 0.0 < s + tau < T4]
        )
    )
    # merge knots closer than a few ulps
    knots = [ks[0]]
    for s in ks[1:]:
        if s - knots[-1] > 4 * EPS * max(1.0, T4):
            knots.append(s)
    knots[-1] = T4
    K = len(knots) - 1
    t = np.array(knots)
    q = np.empty(K + 1)
    v = np.empty(K + 1)
    a = np.empty(K + 1)
    j = np.empty(K + 1)
    u = np.empty(K)
    for i, tk in enumerate(knots):
        w = tr.window(tk - tau, tk)
        q[i], v[i], a[i], j[i] = w[0] / tau, w[1] / tau, w[2] / tau, w[3] / tau
    for i in range(K):
        mid = 0.5 * (knots[i] + knots[i + 1])
        u[i] = (tr.jerk_at(mid) - tr.jerk_at(mid - tau)) / tau
    # exact boundary states
    q[0], v[0], a[0], j[0] = q0, v0, a0, j0
    q[K], v[K], a[K], j[K] = q1, v1, a1, 0.0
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
        kind="moving-average",
        direction=0,
    )




def _integ4(t, q, v, a, j, sn):
    return (
        q + t * (v + t * (a / 2 + t * (j / 6 + t * sn / 24))),
        v + t * (a + t * (j / 2 + t * sn / 6)),
        a + t * (j + t * sn / 2),
        j + t * sn,
    )


def _prefix_ok(q, v, a, j, sn, d, vmax, amax):
    """Limits along a constant-snap segment (exact extremes)."""
    tolv = max(LIM_ABS, LIM_REL * vmax)
    tola = max(LIM_ABS, LIM_REL * amax)
    ts = [0.0, d]
    if sn != 0.0 and 0.0 < -j / sn < d:
        ts.append(-j / sn)  # extremum of a
    # extrema of v: a(t) = a + j t + sn t^2 / 2 = 0
    A2, B2, C2 = sn / 2, j, a
    if A2 != 0.0:
        disc = B2 * B2 - 4 * A2 * C2
        if disc >= 0.0:
            r = math.sqrt(disc)
            ts += [(-B2 + r) / (2 * A2), (-B2 - r) / (2 * A2)]
    elif B2 != 0.0:
        ts.append(-C2 / B2)
    for t in ts:
        if 0.0 <= t <= d:
            _, vv, aa, _ = _integ4(t, q, v, a, j, sn)
            if abs(vv) > vmax + tolv or abs(aa) > amax + tola:
                return False
    return True


def _plan4_from(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax):
    """Moving-average plan with the pre-segment jerk j0: (duration, pieces) or None."""
    lo = max(abs(j0), jmax * 1e-6)
    if lo > jmax:
        return None
    xs = np.geomspace(lo, jmax, 24).tolist() if lo < jmax else [jmax]
    best = None
    for x in xs:
        r = _order4_attempt(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, x)
        if r and (best is None or r[0] < best[0]):
            best = (r[0], x, r[1])
    if best is None:
        return None
    # golden-section refinement around the best grid point (in log j')
    k = xs.index(best[1])
    a_, b_ = math.log(xs[max(k - 1, 0)]), math.log(xs[min(k + 1, len(xs) - 1)])

    def f(lx):
        r = _order4_attempt(
            q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, min(jmax, max(lo, math.exp(lx)))
        )
        return (r[0], r) if r else (math.inf, None)

    fc, fd = golden_min(f, a_, b_, 1e-10)
    for cand in (fc, fd):
        if cand[1] is not None and cand[0] < best[0]:
            best = (cand[0], None, cand[1][1])
    return best[0], best[2]


_J0_FRACTIONS = (1.0, 0.5, 0.0)


def plan4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax) -> StateProfile:
    """Snap-limited state-to-state profile (start jerk j0, target jerk 0).

    Near time-optimal (moving-average construction, see the module notes); ``u`` holds the
    snap of each segment, ``j`` the jerk at the knots.

    Raises:
        InvalidInputError: Bad input, or a start state that would need a 4th-order braking
            phase (not supported yet).
    """
    q0, v0, a0, j0, q1, v1, a1 = (
        val.as_float(name, x)
        for name, x in (
            ("q0", q0),
            ("v0", v0),
            ("a0", a0),
            ("j0", j0),
            ("q1", q1),
            ("v1", v1),
            ("a1", a1),
        )
    )
    vmax, amax, jmax, smax = (
        val.positive_float(name, x)
        for name, x in (("vmax", vmax), ("amax", amax), ("jmax", jmax), ("smax", smax))
    )
    if abs(j0) > jmax:
        raise InvalidInputError(
            "j0",
            j0,
            f"|j0| <= jmax = {jmax!r}",
            detail="j0 with smax: a start jerk beyond the limit needs a 4th-order brake, "
            "not supported yet for 4th order",
        )
    check_target(v1, a1, vmax, amax, jmax)
    if q0 == q1 and v0 == v1 and a0 == a1 and j0 == 0.0:
        z = np.array([0.0])
        return StateProfile(
            t=z,
            q=np.array([q0]),
            v=np.array([v0]),
            a=np.array([a0]),
            j=np.array([0.0]),
            u=np.zeros(0),
            order=4,
            limits=(vmax, amax, jmax, smax),
            kind="zero",
        )
    # optional prefix: ramp the start jerk j0 towards jc = f*j0 with full snap, then the
    # moving-average construction from there (its window must be >= 2|jc|/smax)
    best = None
    for f in _J0_FRACTIONS:
        jc = f * j0
        if f != 1.0 and j0 == 0.0:
            continue
        d = abs(j0 - jc) / smax
        sn = -math.copysign(smax, j0 - jc) if d > 0 else 0.0
        if d > 0 and not _prefix_ok(q0, v0, a0, j0, sn, d, vmax, amax):
            continue
        qs, vs, as_, js = _integ4(d, q0, v0, a0, j0, sn) if d > 0 else (q0, v0, a0, j0)
        if d > 0:
            js = jc
        r = _plan4_from(qs, vs, as_, js, q1, v1, a1, vmax, amax, jmax, smax)
        if r is not None and (best is None or d + r[0] < best[0]):
            best = (d + r[0], d, sn, (qs, vs, as_, js), r[1])
    # second construction: ramp j0 to 0, then the ramped 3rd-order profile
    r4 = None
    d0 = abs(j0) / smax
    sn0 = -math.copysign(smax, j0) if d0 > 0 else 0.0
    if d0 == 0.0 or _prefix_ok(q0, v0, a0, j0, sn0, d0, vmax, amax):
        qs, vs, as_, _ = _integ4(d0, q0, v0, a0, j0, sn0) if d0 > 0 else (q0, v0, a0, 0.0)
        rr = _r4_plan(qs, vs, as_, q1, v1, a1, vmax, amax, jmax, smax)
        if rr is not None:
            r4 = (d0 + rr[0], ([(d0, sn0)] if d0 > 0 else []) + rr[1])
    c4 = _cruise4_plan(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax)
    if c4 is not None and (r4 is None or c4[0] < r4[0]) and (best is None or c4[0] < best[0]):
        return _profile4_from_segs(
            q0, v0, a0, j0, q1, v1, a1, c4[1], (vmax, amax, jmax, smax), "snap-cruise"
        )
    if r4 is not None and (best is None or r4[0] < best[0]):
        return _profile4_from_segs(
            q0, v0, a0, j0, q1, v1, a1, r4[1], (vmax, amax, jmax, smax), "ramped-3rd-order"
        )
    if best is None:
        raise InvalidInputError(
            "v0/a0/j0",
            (v0, a0, j0),
            "a start state that needs no 4th-order brake",
            detail="v0/a0/j0 with smax: a start state that needs a snap-limited braking "
            "phase is not supported yet for 4th order",
        )
    _, d, sn, x1s, pieces = best
    p = _order4_build(*x1s, q1, v1, a1, pieces, (vmax, amax, jmax, smax))
    if d <= 0.0:
        return p
    # prepend the jerk ramp
    t = np.concatenate([[0.0], d + p.t])
    return StateProfile(
        t=t,
        q=np.concatenate([[q0], p.q]),
        v=np.concatenate([[v0], p.v]),
        a=np.concatenate([[a0], p.a]),
        j=np.concatenate([[j0], p.j]),
        u=np.concatenate([[sn], p.u]),
        order=4,
        n_brake=0,
        limits=p.limits,
        kind="jerk-ramp+moving-average",
        direction=0,
    )


# ---------------------------------------------------------------------------------------
# 4th order, second construction: the 3rd-order profile with every jerk jump replaced by a
# full-snap ramp centred on the jump. A centred ramp leaves the acceleration after it
# unchanged and only shifts the velocity by dJ*delta^2/24 (delta = |dJ|/smax); the small
# velocity / position shifts are removed by re-planning the 3rd-order part towards a
# corrected target (a fixed number of fixed-point steps). The first and last jumps are
# centred by holding the boundary acceleration for delta/2 before / after the 3rd-order part.
_R4_FIXED_POINT_ITER = 6


def _r4_segments(jerks3, durs3, h0, he, smax):
    """4th-order (duration, snap) list for the x3 = [hold h0] + P3 + [hold he] jerk sequence.
    Returns None when two ramps overlap."""
    seq = (
        [(h0, 0.0)]
        + [(d, jk) for d, jk in zip(durs3, jerks3, strict=False) if d > 0.0]
        + [(he, 0.0)]
    )
    # merge equal consecutive jerks
    m = []
    for d, jk in seq:
        if m and m[-1][1] == jk:
            m[-1] = (m[-1][0] + d, jk)
        else:
            m.append((d, jk))
    times = [0.0]
    for d, _ in m:
        times.append(times[-1] + d)
    jumps = []  # (time, dJ)
    prev = 0.0
    for i, (_d, jk) in enumerate(m):
        if jk != prev:
            jumps.append((times[i], jk - prev))
        prev = jk
    if prev != 0.0:
        jumps.append((times[-1], -prev))
    out = []
    t = 0.0
    for tk, dj in jumps:
        dl = abs(dj) / smax
        a, b = tk - dl / 2, tk + dl / 2
        if a < t - 1e-12 * max(1.0, tk):
            return None
        a = max(a, t)
        if a > t:
            out.append((a - t, 0.0))
        out.append((b - a, math.copysign(smax, dj)))
        t = b
    T = times[-1]
    if t < T:
        out.append((T - t, 0.0))
    return out


def _r4_check(q0, v0, a0, j0, segs, vmax, amax, jmax, smax):
    """Exact integration of a (duration, snap) list; limits checked at the exact extremes.
    Returns the end state or None."""
    tolj = max(LIM_ABS, LIM_REL * jmax)
    q, v, a, j = q0, v0, a0, j0
    for d, sn in segs:
        if not _prefix_ok(q, v, a, j, sn, d, vmax, amax):
            return None
        q, v, a, j = _integ4(d, q, v, a, j, sn)
        if abs(j) > jmax + tolj:
            return None
    return q, v, a, j


def _r4_attempt(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, smax, jp):
    """Ramped 3rd-order plan (start jerk 0) with 3rd-order jerk limit jp: (T, segs) or None."""
    d0 = de = jp / smax
    dv = dq = 0.0
    vlim3 = vmax
    for _ in range(_R4_FIXED_POINT_ITER):
        h0, he = d0 / 2, de / 2
        qs, vs, as_ = integ3(h0, q0, v0, a0, 0.0)
        v1s = v1 - a1 * he - dv
        q1s = q1 - (v1 - a1 * he) * he - a1 * he * he / 2 - dq
        if abs(v1s) > vlim3:
            return None
        try:
            ax = Axis3(qs, vs, as_, q1s, v1s, a1, vlim3, amax, jp)
        except InvalidInputError:
            return None
        if ax.brake:
            return None
        c = ax.block._profiles[ax.block.t_min]
        js = [jk for d, jk in zip(c.t, c.j, strict=False) if d > 0.0]
        if not js:
            return None
        nd0 = abs(js[0]) / smax
        nde = abs(js[-1]) / smax
        if nd0 != d0 or nde != de:
            d0, de = nd0, nde
            continue
        segs = _r4_segments(c.j, c.t, h0, he, smax)
        if segs is None:
            return None
        end = _r4_check(q0, v0, a0, 0.0, segs, vmax, amax, jmax, smax)
        if end is None:
            # a velocity overshoot at a ramp next to a cruise: plan with a lower 3rd-order
            # velocity limit once
            if vlim3 == vmax:
                vlim3 = vmax * (1.0 - 1e-3) - jp**3 / (24.0 * smax * smax)
                if vlim3 <= 0.0:
                    return None
                continue
            return None
        eq, ev, ea = end[0] - q1, end[1] - v1, end[2] - a1
        scale = max(1.0, abs(q1), abs(q0))
        if (
            abs(eq) <= 1e-11 * scale
            and abs(ev) <= 1e-12 * max(1.0, vmax)
            and abs(ea) <= 1e-12 * max(1.0, amax)
        ):
            return math.fsum(d for d, _ in segs), segs
        dv += ev
        dq += eq
    return None


def _r4_plan(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, smax):
    xs = np.geomspace(jmax * 1e-3, jmax, 16).tolist()
    best = None
    for x in xs:
        r = _r4_attempt(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, smax, x)
        if r and (best is None or r[0] < best[0]):
            best = (r[0], x, r[1])
    if best is None:
        return None
    k = xs.index(best[1])
    a_, b_ = math.log(xs[max(k - 1, 0)]), math.log(xs[min(k + 1, len(xs) - 1)])

    def f(lx):
        r = _r4_attempt(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, smax, min(jmax, math.exp(lx)))
        return (r[0], r) if r else (math.inf, None)

    fc, fd = golden_min(f, a_, b_, 1e-9)
    for cand in (fc, fd):
        if cand[1] is not None and cand[0] < best[0]:
            best = (cand[0], None, cand[1][1])
    return best[0], best[2]


def _profile4_from_segs(q0, v0, a0, j0, q1, v1, a1, segs, limits, kind):
    segs = [(d, sn) for d, sn in segs if d > 0.0]
    K = len(segs)
    t, q, v, a, j = (np.empty(K + 1) for _ in range(5))
    u = np.empty(K)
    t[0], q[0], v[0], a[0], j[0] = 0.0, q0, v0, a0, j0
    qq, vv, aa, jj = q0, v0, a0, j0
    acc = []
    for i, (d, sn) in enumerate(segs):
        qq, vv, aa, jj = _integ4(d, qq, vv, aa, jj, sn)
        acc.append(d)
        t[i + 1] = math.fsum(acc)
        q[i + 1], v[i + 1], a[i + 1], j[i + 1] = qq, vv, aa, jj
        u[i] = sn
    q[K], v[K], a[K], j[K] = q1, v1, a1, 0.0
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


# ---------------------------------------------------------------------------------------
# 4th order, third construction: cruise family one order up. Ignoring the position, (v, a, j)
# with snap control is a 3rd-order system, so the time-optimal transition (v0, a0, j0) ->
# (Vc, 0, 0) is the 3rd-order step-1 solution with (vmax, amax, jmax) -> (amax, jmax, smax);
# then a cruise at Vc and the transition (Vc, 0, 0) -> (v1, a1, 0); the cruise length comes from
# the position, Vc is optimised (grid + golden section). Bang-bang in snap: good where the snap
# limit dominates.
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


def _cruise4_eval(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, Vc):
    h1 = _snap_transition(v0, a0, j0, Vc, 0.0, amax, jmax, smax)
    h2 = _snap_transition(Vc, 0.0, 0.0, v1, a1, amax, jmax, smax)
    if h1 is None or h2 is None:
        return None
    qa, va, aa, ja = q0, v0, a0, j0
    for d, sn in h1:
        qa, va, aa, ja = _integ4(d, qa, va, aa, ja, sn)
    qb, vb, ab, jb = 0.0, Vc, 0.0, 0.0
    for d, sn in h2:
        qb, vb, ab, jb = _integ4(d, qb, vb, ab, jb, sn)
    t3 = (q1 - qa - qb) / Vc
    if not (t3 >= 0.0):
        return None
    segs = h1 + [(t3, 0.0)] + h2
    T = math.fsum(d for d, _ in segs)
    return T, segs


def _cruise4_plan(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax):
    sgn = 1.0 if q1 >= q0 else -1.0
    best = None
    g = np.concatenate([np.geomspace(1e-6, 1e-2, 4), np.linspace(0.03, 1.0, 20)])
    for s_ in (sgn, -sgn):
        xs = (s_ * vmax * g).tolist()
        vals = []
        for x in xs:
            r = _cruise4_eval(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, x)
            vals.append(r)
            if r is not None and (best is None or r[0] < best[0]):
                best = (r[0], x, r[1], xs, len(vals) - 1)
    if best is None:
        return None
    _, x, segs, xs, k = best
    # golden section between the neighbours of the best grid point
    a_, b_ = xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]

    def f(x):
        r = _cruise4_eval(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, x)
        return (r[0], r) if r else (math.inf, None)

    fc, fd = golden_min(f, a_, b_, 1e-12 * vmax)
    for cand in (fc, fd):
        if cand[1] is not None and cand[0] < best[0]:
            best = (cand[0], None, cand[1][1], None, None)
    segs = best[2]
    end = _r4_check(q0, v0, a0, j0, segs, vmax, amax, jmax, smax)
    if end is None:
        return None
    scale = max(1.0, abs(q1), abs(q0))
    if (
        abs(end[0] - q1) > 1e-9 * scale
        or abs(end[1] - v1) > 1e-9 * max(1.0, vmax)
        or abs(end[2] - a1) > 1e-9 * max(1.0, amax)
        or abs(end[3]) > 1e-9 * max(1.0, jmax)
    ):
        return None
    return best[0], segs
