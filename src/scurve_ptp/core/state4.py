"""4th-order (snap-limited) state-to-state profiles of one joint (numpy only).

No closed form is known for this problem; :class:`Axis4` tries constructions, each exact (the
profile is integrated from its knots and checked), in this order:

* bang-bang snap: without an active limit the time-optimal control of the chain of four
  integrators switches the snap between +smax and -smax at most three times; the four arc
  durations solve the end conditions by Newton (bounded). Where it exceeds a or j, plateaus at
  the limit are inserted (active set) and the durations solved again. This is the optimum the
  LP oracle of the tests approaches (``benchmarks/lp_ratio4.py``: median 0.999 of the LP
  bound).
* ramped 3rd-order structure (where bang-bang does not converge, or ends far above the
  3rd-order minimum): the jerk plateaus of the 3rd-order optimum, reached by full-snap ramps,
  with a free snap arc first or last where the structure needs one more duration; solved by
  Newton and the active set. In jerk-dominated moves the LP optimum has this structure (the
  greedy active set from bang-bang can miss it: up to 1.75x the LP bound before).
* snap cruise at +-vmax (where the bang-bang plan exceeds vmax): the time-optimal (v, a, j)
  transitions (the 3rd-order solver one order up: (v, a, j) with snap control is a 3rd-order
  system) into and out of a cruise at the velocity limit.
* only when both fail, or for durations they do not reach: the moving average (a 3rd-order
  trajectory under the jerk limit j' <= jmax averaged over tau = 2 j'/smax is a 4th-order one;
  j' searched), the ramped 3rd order (every jerk jump of a 3rd-order profile replaced by a
  full-snap ramp, re-targeted by a bounded fixed point) and the snap cruise at any velocity.

A start jerk may first be ramped (full snap) towards a smaller one. A start state that no
construction holds within the limits gets a brake: the brake part of a full-jerk moving-average
brake plan (the 3rd-order brake of x3, the average one window later), then a plan from the
state where it ends (``n_brake`` marks the brake segments).

Given durations and time synchronisation: the bang-bang plan stretched by a fifth arc
(continuation in steps of 25 %), the cruise at a lower velocity, the moving averages with the
3rd-order part re-planned for ``T - tau`` (3rd-order step 2, blocked intervals exact), the other
constructions along their parameter (bisection). A duration none of them reaches is reported
as blocked (:class:`~scurve_ptp.BlockedDurationError`): unlike 3rd order these are the
planner's gaps, not proven physical ones — a physically reachable duration may be among them,
never the reverse.

Every search is bounded (Newton: ``_BB_NEWTON_ITER`` steps, bisections ``BISECT_MAX_ITER``,
golden sections ``GOLDEN_MAX_ITER``, fixed points ``_R4_FIXED_POINT_ITER``). Slow: milliseconds
per joint, tens of milliseconds when the first two constructions fail.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate as val
from ..errors import BlockedDurationError, InvalidInputError
from .search import golden_min
from .state3 import (
    EPS,
    LIM_ABS,
    LIM_REL,
    Axis3,
    check_target,
    illinois,
    integ3,
    plan_duration3,
)
from .state_profile import StateProfile

__all__ = ["Axis4", "plan4", "sync_duration4", "validated4", "zero_move4"]

_MA_GRID = 16  # j' grid points (geometric, |j0| or 1e-6 jmax .. jmax)
_R4_GRID = 12
_CRUISE_GRID = 20
_LOG_TOL = 1e-7  # golden-section bracket in log(j') / relative Vc
_R4_FIXED_POINT_ITER = 6
_HOMOTOPY_STEPS = 8  # limits lowered from the bang-bang plan's peaks to the real ones
_SYNC_CANDIDATES = 256  # durations tried by sync_duration4 at most
_BB_STEPS = 8  # continuation steps (of at most 25 %) of the stretched bang-bang plan
# no ramped 3rd-order structure where bang-bang is within T3 + max(3 jmax/smax, 2 % T3)
_RAMPED_SKIP = (3.0, 0.02)
_RAMPED_PHASES = 4  # phase lists up to this long also tried with one phase unreached



# ---------------------------------------------------------------------------------------
# exact pieces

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



def _integ4(t, q, v, a, j, sn):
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


def _prefix_ok(q, v, a, j, sn, d, vmax, amax):
    """Limits along a constant-snap segment (exact extremes)."""
    tolv = max(LIM_ABS, LIM_REL * vmax)
    tola = max(LIM_ABS, LIM_REL * amax)
    ta, tv = _extremum_times(a, j, sn)
    for t in [0.0, d, *ta, *tv]:
        if 0.0 <= t <= d:
            _, vv, aa, _ = _integ4(t, q, v, a, j, sn)
            if abs(vv) > vmax + tolv or abs(aa) > amax + tola:
                return False
    return True



# ---------------------------------------------------------------------------------------
# moving average
def _ma_axis(st, tg, lims, jp, brake):
    """The 3rd-order part of a moving-average plan under the jerk limit ``jp``.

    ``st`` = (q0, v0, a0, j0), ``tg`` = (q1, v1, a1), ``lims`` = (vmax, amax, jmax, smax).
    Returns ``(tau, pre, ax, pre_brake)`` — the window, the start ``(qs, vs, as)`` of the
    constant-jerk pre-segment on [-tau, 0], the :class:`~.state3.Axis3` from its end to the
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


def _ma_profile(st, tg, lims, m, T=None):
    """The moving-average profile of ``m`` (from :func:`_ma_axis`): time-optimal, or of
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
        x = _integ4(knots[i] - knots[i - 1], *x, u[i - 1])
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



# ---------------------------------------------------------------------------------------
# ramped 3rd order: the 3rd-order profile with every jerk jump replaced by a full-snap ramp
# centred on the jump. A centred ramp leaves the acceleration after it unchanged and only
# shifts the velocity by dJ*delta^2/24 (delta = |dJ|/smax); the small velocity / position
# shifts are removed by re-planning the 3rd-order part towards a corrected target (a fixed
# number of fixed-point steps). The first and last jumps are centred by holding the boundary
# acceleration for delta/2 before / after the 3rd-order part.
def _r4_attempt(st, tg, lims, jp):
    """Time-optimal ramped plan (start jerk 0) under the 3rd-order jerk limit ``jp``:
    ``(duration, [(d, snap), ...])`` or None."""
    q0, v0, a0, _ = st
    q1, v1, a1 = tg
    vmax, amax, jmax, smax = lims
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
        durs, jerks = list(c.t), list(c.j)
        js = [jk for d, jk in zip(durs, jerks, strict=True) if d > 0.0]
        if not js:
            return None
        nd0 = abs(js[0]) / smax
        nde = abs(js[-1]) / smax
        if nd0 != d0 or nde != de:
            d0, de = nd0, nde
            continue
        segs = _r4_segments(jerks, durs, h0, he, smax)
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


def _cruise4_ok(st, tg, lims, segs):
    q0, v0, a0, j0 = st
    q1, v1, a1 = tg
    vmax, amax, jmax, smax = lims
    end = _r4_check(q0, v0, a0, j0, segs, vmax, amax, jmax, smax)
    if end is None:
        return False
    scale = max(1.0, abs(q1), abs(q0))
    return (
        abs(end[0] - q1) <= 1e-9 * scale
        and abs(end[1] - v1) <= 1e-9 * max(1.0, vmax)
        and abs(end[2] - a1) <= 1e-9 * max(1.0, amax)
        and abs(end[3]) <= 1e-9 * max(1.0, jmax)
    )


def _profile4_from_segs(q0, v0, a0, j0, q1, v1, a1, segs, limits, kind, T=None):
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
    return T, segs, t3



# ---------------------------------------------------------------------------------------
# bang-bang snap: without an active limit the time-optimal control of the chain of four
# integrators is bang-bang with at most three switches (Feldbaum: n - 1 for real eigenvalues):
# snap +s, -s, +s, -s (or the mirror) on four arcs. The four durations that reach the target
# state (q1, v1, a1, 0) solve four polynomial equations: damped Newton from a few starts (at
# most _BB_NEWTON_ITER steps each), the Jacobian exact (d x_end / d t_k = Phi(rest) f(x_k)).
# Kept where the limits hold: then it is the optimum the LP oracle approaches. A smaller snap
# magnitude s' <= smax gives longer durations (the construction's curve for given durations).
_BB_NEWTON_ITER = 40
_BB_STARTS = ((0.25, 0.25, 0.25, 0.25), (0.15, 0.35, 0.35, 0.15), (0.35, 0.15, 0.15, 0.35),
              (0.1, 0.4, 0.1, 0.4), (0.4, 0.1, 0.4, 0.1), (0.05, 0.45, 0.45, 0.05))


def _bb_arcs(ts, st, s):
    """States after each arc of snap s, -s, s, -s from ``st``."""
    out = []
    x = st
    for k, t in enumerate(ts):
        x = _integ4(t, *x, s if k % 2 == 0 else -s)
        out.append(x)
    return out


def _solve_n(m, r):
    """Gaussian elimination with partial pivoting (n x n, small); None when singular. From
    n = 6 on LAPACK (numpy) is faster than the Python loops."""
    if len(r) >= 6:
        try:
            x = np.linalg.solve(np.array(m), np.array(r))
        except np.linalg.LinAlgError:
            return None
        return x.tolist() if np.isfinite(x).all() else None
    a = [list(row) + [ri] for row, ri in zip(m, r, strict=True)]
    n = len(a)
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(a[i][c]))
        if abs(a[p][c]) < 1e-300:
            return None
        a[c], a[p] = a[p], a[c]
        for i in range(c + 1, n):
            f = a[i][c] / a[c][c]
            for k in range(c, n + 1):
                a[i][k] -= f * a[c][k]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (a[i][n] - sum(a[i][k] * x[k] for k in range(i + 1, n))) / a[i][i]
    return x


def _bb_newton(st, tg, s, ts):
    """:func:`_bb_newton_raw`, None where the iteration overflows (durations growing without
    bound from a poor start)."""
    try:
        return _bb_newton_raw(st, tg, s, ts)
    except (OverflowError, ZeroDivisionError):
        return None


def _bb_newton_raw(st, tg, s, ts):
    """Arc durations reaching (q1, v1, a1, 0) from the guess ``ts``, or None."""
    goal = (tg[0], tg[1], tg[2], 0.0)

    def resid(ts):
        x = _bb_arcs(ts, st, s)
        T = max(sum(ts), 1e-300)
        sc = (abs(s) * T**4, abs(s) * T**3, abs(s) * T * T, abs(s) * T)  # natural scales
        return x, [(x[-1][i] - goal[i]) / sc[i] for i in range(4)]

    ts = list(ts)
    xs, f = resid(ts)
    for _ in range(_BB_NEWTON_ITER):
        err = max(abs(e) for e in f)
        if err <= 1e-15:
            return ts
        T = sum(ts)
        sc = (abs(s) * T**4, abs(s) * T**3, abs(s) * T * T, abs(s) * T)
        cols = []
        rest = 0.0
        for k in reversed(range(4)):  # d x_end / d t_k = Phi(rest after k) f(x_k, u_k)
            q, v, a, j = xs[k]
            u = s if k % 2 == 0 else -s
            cols.append((v + rest * (a + rest * (j / 2 + rest * u / 6)),
                         a + rest * (j + rest * u / 2), j + rest * u, u))
            rest += ts[k]
        cols.reverse()
        jac = [[cols[k][i] / sc[i] for k in range(4)] for i in range(4)]
        dt = _solve_n(jac, [-e for e in f])
        if dt is None:
            return None
        lam = 1.0
        for _ in range(12):  # damping: the scaled residual must shrink
            nt = [max(0.0, t + lam * d) for t, d in zip(ts, dt, strict=True)]
            if sum(nt) > 0.0:
                nxs, nf = resid(nt)
                if max(abs(e) for e in nf) < err:
                    break
            lam *= 0.5
        else:
            return None
        ts, xs, f = nt, nxs, nf
    return ts if max(abs(e) for e in f) <= 1e-13 else None


def _arc_newton(st, tg, arcs, s, T_fixed=None):
    """:func:`_arc_newton_raw`, None where the iteration overflows (durations growing without
    bound from a poor start)."""
    try:
        return _arc_newton_raw(st, tg, arcs, s, T_fixed)
    except (OverflowError, ZeroDivisionError):
        return None


def _arc_newton_raw(st, tg, arcs, s, T_fixed=None):
    """Damped Newton on the durations of ``arcs`` ([u, t, events]: snap, duration, and
    (component, value) conditions on the state at the arc's end) so that the end state is
    (q1, v1, a1, 0) and every condition holds (a square system). Returns the arcs or None.
    (The hot loop of the 4th-order planner: the integration of :func:`_integ4` and the
    Jacobian columns written out, the same expressions.)"""
    g = (tg[0], tg[1], tg[2], 0.0)
    n = len(arcs)
    us = [a[0] for a in arcs]
    ev = [(k, c, val) for k, a in enumerate(arcs) for c, val in a[2]]
    if len(ev) + 4 + (T_fixed is not None) != n:
        return None
    sa = abs(s)
    q0, v0, a0, j0 = st
    fixed = T_fixed is not None

    def resid(ts):
        xs = []
        q, v, a, j = q0, v0, a0, j0
        for u, t in zip(us, ts, strict=True):
            q, v, a, j = (q + t * (v + t * (a / 2 + t * (j / 6 + t * u / 24))),
                          v + t * (a + t * (j / 2 + t * u / 6)), a + t * (j + t * u / 2),
                          j + t * u)
            xs.append((q, v, a, j))
        T = max(sum(ts), 1e-300)
        sc = (sa * T ** 4, sa * T ** 3, sa * T ** 2, sa * T ** 1)
        f = [(q - g[0]) / sc[0], (v - g[1]) / sc[1], (a - g[2]) / sc[2], (j - g[3]) / sc[3]]
        f += [(xs[k][c] - val) / sc[c] for k, c, val in ev]
        if fixed:
            f.append((math.fsum(ts) - T_fixed) / T_fixed)
        return xs, f, sc

    ts = [a[1] for a in arcs]
    xs, f, sc = resid(ts)
    for _ in range(_BB_NEWTON_ITER):
        err = max(map(abs, f))
        if err <= 1e-15:
            break
        # d x_K / d t_m = Phi(t_{m+1} + ... + t_K) f(x_m, u_m) for m <= K
        cum = [0.0]
        for t in ts:
            cum.append(cum[-1] + t)
        r0, r1, r2, r3 = [], [], [], []
        end = cum[n]
        for m in range(n):
            x = xs[m]
            q, v, a, u = x[1], x[2], x[3], us[m]  # (v, a, j) after arc m and its snap
            r = end - cum[m + 1]
            r0.append((q + r * (v + r * (a / 2 + r * u / 6))) / sc[0])
            r1.append((v + r * (a + r * u / 2)) / sc[1])
            r2.append((a + r * u) / sc[2])
            r3.append(u / sc[3])
        rows = [r0, r1, r2, r3]
        for k, c, _ in ev:
            row = []
            ck = cum[k + 1]
            for m in range(n):
                if m > k:
                    row.append(0.0)
                    continue
                q, v, a, u = xs[m][1], xs[m][2], xs[m][3], us[m]
                r = ck - cum[m + 1]
                if c == 1:
                    d = v + r * (a + r * u / 2)
                elif c == 2:
                    d = a + r * u
                elif c == 3:
                    d = u
                else:
                    d = q + r * (v + r * (a / 2 + r * u / 6))
                row.append(d / sc[c])
            rows.append(row)
        if fixed:
            rows.append([1.0 / T_fixed] * n)
        dt = _solve_n(rows, [-e for e in f])
        if dt is None:
            return None
        lam = 1.0
        for _ in range(12):
            nt = [max(0.0, t + lam * d) for t, d in zip(ts, dt, strict=True)]
            if sum(nt) > 0.0:
                nxs, nf, nsc = resid(nt)
                if max(map(abs, nf)) < err:
                    break
            lam *= 0.5
        else:
            return None
        ts, xs, f, sc = nt, nxs, nf, nsc
    if max(map(abs, f)) > 1e-13:
        return None
    return [[u, t, a[2]] for u, t, a in zip(us, ts, arcs, strict=True)]


def _violations(st, arcs, lims):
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
            y = _integ4(tau, q, v, a, j, u)
            lim = (vmax, amax, jmax)[c - 1]
            ex = abs(y[c]) / lim - 1.0
            if ex > 1e-12 and (c not in worst or ex > worst[c][0]):
                worst[c] = (ex, k, c, tau, math.copysign(1.0, y[c]))
        x = _integ4(t, q, v, a, j, u)
    return [w[1:] for w in sorted(worst.values(), reverse=True)]


def _worst_violation(st, arcs, lims):
    """The largest of :func:`_violations`, or None when the limits hold."""
    ws = _violations(st, arcs, lims)
    return ws[0] if ws else None


def _state_after(st, arcs):
    x = st
    for u, t, _ in arcs:
        x = _integ4(t, *x, u)
    return x


def _limit_options(st, arcs, w, lims):
    """Arc structures that hold the limit ``w`` exceeds: a j plateau at the arc end, an a
    plateau where j = 0, a v touch (v = vmax, a = 0) with one more switch (three places)."""
    vmax, amax, jmax, _ = lims
    k, c, tau, sg = w
    arcs = [list(a) for a in arcs]
    if c == 3:  # j plateau at the arc end (or start) where the excess is
        at = k if tau > 0.0 else k - 1
        if at < 0:
            return []  # the start jerk itself is out: a brake case
        # the jerk tip above the limit cut off: both ramps shortened by d, a plateau of d
        j_end = _integ4(arcs[at][1], *_state_after(st, arcs[:at]), arcs[at][0])[3]
        d = (abs(j_end) - jmax) / abs(arcs[at][0]) if arcs[at][0] != 0.0 else 0.0
        plain = [list(a) for a in arcs]
        plain[at][2] = [*plain[at][2], (3, sg * jmax)]
        plain.insert(at + 1, [0.0, 0.0, []])
        cut = [list(a) for a in plain]
        if 0.0 < d < cut[at][1] and at + 2 < len(cut) and d < cut[at + 2][1]:
            cut[at][1] -= d
            cut[at + 2][1] -= d
            cut[at + 1][1] = d
            return [cut, plain]
        return [plain]
    u, t, evs = arcs[k]
    if c == 2:  # a plateau inside arc k, where j = 0
        return [arcs[:k] + [[u, tau, [(3, 0.0), (2, sg * amax)]], [0.0, 0.0, []],
                            [u, t - tau, evs]] + arcs[k + 1:]]
    split = arcs[:k] + [[u, tau, [(1, sg * vmax), (2, 0.0)]], [u, t - tau, evs]] + arcs[k + 1:]
    ends = [a for a in split if a[0] != 0.0]
    out = [[*split, [-ends[-1][0], 0.0, []]], [[-ends[0][0], 0.0, []], *split]]
    if u != 0.0:
        out.insert(0, split[: k + 1] + [[-u, 0.0, []]] + split[k + 1:])
    else:
        # inside a j plateau: a dip of the jerk, the touch where it is lowest, back onto the
        # plateau (measured: the LP optimum dips, once or more, where v nears vmax there)
        jp = _state_after(st, arcs[:k])[3]
        sm = abs(ends[0][0])
        d = min(0.25 * jmax / sm, 0.25 * t)
        out.insert(0, arcs[:k] + [[0.0, max(tau - d, 0.0), []],
                                  [-math.copysign(sm, jp), d, [(1, sg * vmax), (2, 0.0)]],
                                  [math.copysign(sm, jp), d, [(3, jp)]],
                                  [0.0, max(t - tau - d, 0.0), evs]] + arcs[k + 1:])
    # the touch may also belong on a snap arc next to the one with the excess (measured: the
    # LP optimum touches vmax on the arc after a j plateau with the excess, or at the end of
    # the arc before one of opposite snap)
    for nb, f in ((k + 1, 0.1), (k - 1, 0.9)):
        if 0 <= nb < len(arcs) and arcs[nb][0] != 0.0:
            un, tn, evn = arcs[nb]
            out.append(arcs[:nb] + [[un, f * tn, [(1, sg * vmax), (2, 0.0)]], [-un, 0.0, []],
                                    [un, (1.0 - f) * tn, evn]] + arcs[nb + 1:])
    return out


def _with_limit_arcs(st, tg, lims, s, arcs, T_fixed=None, depth=4, each=False):
    """Active set: where the bang-bang plan exceeds a limit the structures of
    :func:`_limit_options` are solved again (at most ``depth`` levels, one path from the
    largest excess); with ``each``, one path from each violated component (measured: a j
    excess that the optimum's v touch removes, and a path from the largest excess that holds
    the limits 11 % above the one from the v excess). The shortest found that holds every
    limit, or None."""
    ws = _violations(st, arcs, lims)
    if not ws:
        return arcs
    best, t_best = None, math.inf
    for w in ws if each else ws[:1]:
        r = _limit_path(st, tg, lims, s, arcs, w, T_fixed, depth)
        if r is not None and (t := math.fsum(x[1] for x in r)) < t_best:
            best, t_best = r, t
    return best


def _limit_path(st, tg, lims, s, arcs, w, T_fixed, depth):
    """One path of :func:`_with_limit_arcs`, its first step the options of violation ``w``."""
    best, t_best = None, math.inf
    for _ in range(depth):
        if w is None:
            return arcs if math.fsum(x[1] for x in arcs) < t_best else best
        # the options solved; the shortest one that holds the limits is kept, and the search
        # goes on from the shortest one that does not while that is shorter (a structure
        # with one more limit active is not shorter; measured: the option that holds at once
        # can be a detour, e.g. a velocity touch inside a j plateau) — bounded work
        solved = [(math.fsum(x[1] for x in a), a) for a in (
            _arc_newton(st, tg, o, s, T_fixed) for o in _limit_options(st, arcs, w, lims))
            if a is not None]
        solved.sort(key=lambda x: x[0])
        seen = {}  # the violations found, by option (each option's scan done once)
        for t, a in solved:
            if t < t_best:
                seen[id(a)] = wa = _worst_violation(st, a, lims)
                if wa is None:
                    best, t_best = a, t
                    break
        shorter = [a for t, a in solved if t < t_best and a is not best]
        if not shorter or (best is not None and T_fixed is not None):
            return best  # (with T fixed every option has that duration)
        arcs = shorter[0]
        w = seen[id(arcs)] if id(arcs) in seen else _worst_violation(st, arcs, lims)
    if w is None and math.fsum(x[1] for x in arcs) < t_best:
        return arcs
    return best


def _bb_solve(st, tg, lims, s, T0, starts=_BB_STARTS):
    """The 4-arc bang-bang durations with snap s, -s, s, -s (Newton from the ``starts``
    scaled by ``T0``): the first Newton finds, or None."""
    for g in ([T0 * c for c in f] for f in starts):  # the first found (measured: shortest)
        ts = _bb_newton(st, tg, s, g)
        if ts is not None:
            return ts
    return None


def _bb_plan(st, tg, lims, ts, s, homotopy=True):
    """(duration, segs) of the bang-bang plan ``ts`` with the limit plateaus it needs, or
    None."""
    arcs = [[s if k % 2 == 0 else -s, t, []] for k, t in enumerate(ts)]
    r = _with_limit_arcs(st, tg, lims, s, arcs, each=homotopy)
    if r is None and homotopy:
        r = _limit_homotopy(st, tg, lims, s, arcs)
    return _bb_result(st, tg, lims, r)


def _peaks(st, arcs):
    """Largest |v|, |a|, |j| along the arcs (exact extremes)."""
    out = [0.0, 0.0, 0.0]
    x = st
    for u, t, _ in arcs:
        q, v, a, j = x
        ta, tv = _extremum_times(a, j, u)
        for tau in [0.0, t, *ta, *tv]:
            if 0.0 <= tau <= t:
                y = _integ4(tau, q, v, a, j, u)
                for c in range(3):
                    out[c] = max(out[c], abs(y[c + 1]))
        x = _integ4(t, q, v, a, j, u)
    return out


def _drop_options(arcs):
    """The structure without one of its plateaus (shortest first): an a plateau merged back
    into the arc it split, a j plateau and its condition removed."""
    out = []
    for i, (u, t, _) in enumerate(arcs):
        if u != 0.0 or i == 0:
            continue
        pu, pt, pev = arcs[i - 1]
        conds = dict(pev)
        if conds.get(3) == 0.0 and 2 in conds and i + 1 < len(arcs) and arcs[i + 1][0] == pu:
            nu, nt, nev = arcs[i + 1]
            new = [*arcs[: i - 1], [pu, pt + nt, nev], *arcs[i + 2:]]
        elif conds.get(3, 0.0) != 0.0:
            new = [*arcs[: i - 1], [pu, pt, [e for e in pev if e[0] != 3]], *arcs[i + 1:]]
        else:
            continue
        out.append((t, [list(a) for a in new]))
    return [a for _, a in sorted(out, key=lambda x: x[0])]


def _limit_homotopy(st, tg, lims, s, arcs, steps=_HOMOTOPY_STEPS):
    """Where the bang-bang plan exceeds a limit by far, the active set from it does not
    converge: the limits are lowered from the plan's own peaks to the real ones in ``steps``
    geometric steps, the structure solved again at each (its plateau values moved along)."""
    peaks = _peaks(st, arcs)
    if all(p <= lim for p, lim in zip(peaks, lims[:3], strict=False)):
        return None
    for k in range(1, steps + 1):
        f = k / steps
        lk = tuple(lim if p <= lim else p ** (1.0 - f) * lim**f
                   for p, lim in zip(peaks, lims[:3], strict=False)) + (lims[3],)
        moved = [[u, t, [(c, math.copysign(lk[c - 1], val) if val != 0.0 else 0.0)
                         for c, val in ev]] for u, t, ev in arcs]
        solved = _arc_newton(st, tg, moved, s)
        for fewer in [] if solved is not None else _drop_options(moved):
            solved = _arc_newton(st, tg, fewer, s)  # a plateau that has run out, removed
            if solved is not None:
                break
        if solved is None:
            return None
        arcs = _with_limit_arcs(st, tg, lk, s, solved)
        if arcs is None:
            return None
    return arcs


def _bb_result(st, tg, lims, arcs):
    """(duration, segs, arcs) of solved arcs that reach the target within the limits."""
    if arcs is None:
        return None
    segs = [(t, u) for u, t, _ in arcs if t > 0.0]
    if not _cruise4_ok(st, tg, lims, segs):
        return None
    return math.fsum(t for t, _ in segs), segs, arcs


def _phases3(durs3, jerks3, v0, a0, lims):
    """The 3rd-order jerk sequence as phases [duration, jerk, conditions on its plateau]:
    equal jerks merged; a zero-jerk phase at +-amax holds a, one at +-vmax also v (a = 0)."""
    vmax, amax = lims[0], lims[1]
    phases = []
    v, a = v0, a0
    for d, jk in zip(durs3, jerks3, strict=True):
        if d > 0.0:
            if phases and phases[-1][1] == jk:
                phases[-1][0] += d
            else:
                phases.append([d, jk, [(3, jk)]])
            if jk == 0.0 and len(phases[-1][2]) == 1:
                if abs(a) >= amax * (1 - 1e-9):
                    phases[-1][2].append((2, math.copysign(amax, a)))
                elif abs(v) >= vmax * (1 - 1e-9):
                    phases[-1][2] += [(2, 0.0), (1, math.copysign(vmax, v))]
            v, a = v + d * (a + 0.5 * d * jk), a + d * jk
    return phases


def _ramped_variants(phases, smax, j0):
    """Phase lists to try one order up: as they are, and with the zero-jerk a plateaus
    dropped (the active set adds them back where a is exceeded); each also with the phases
    shorter than the ramp to their jerk left unreached (a free snap arc towards it, no
    plateau) and an unreached first or last phase left out, and with one more phase
    unreached."""
    out = [phases]
    merged = []
    for ph in phases:
        if ph[1] == 0.0 and len(ph[2]) == 2:
            continue  # an a plateau
        if merged and merged[-1][1] == ph[1]:
            merged[-1] = [merged[-1][0] + ph[0], ph[1], merged[-1][2]]
        else:
            merged.append(list(ph))
    if len(merged) < len(phases):
        out.append(merged)
    for base in list(out):
        prev, short = j0, []
        for d, jk, _ in base:
            short.append(d < abs(jk - prev) / smax)
            prev = jk
        if any(short):
            out.append([[d, jk, None if sh else ev]
                        for (d, jk, ev), sh in zip(base, short, strict=True)])
    # an unreached first or last phase left out (the lead or trail arc takes its place:
    # measured, the 3rd order's short first jerk step the optimum does not take)
    for base in list(out):
        for cut in ((base[1:],) if base[0][2] is None else ()) + (
                (base[:-1],) if base[-1][2] is None else ()):
            if cut:
                out.append(cut)
    # one more phase unreached (measured: a phase longer than its ramp whose plateau the
    # optimum does not reach); at most _RAMPED_PHASES phases
    for base in list(out):
        if len(base) <= _RAMPED_PHASES:
            for i, (_, jk, ev) in enumerate(base):
                if ev is not None and jk != 0.0:
                    var = [list(ph) for ph in base]
                    var[i][2] = None
                    out.append(var)
    uniq = []  # (each variant solved once)
    for x in out:
        if x not in uniq:
            uniq.append(x)
    return uniq


def _ramped_arcs(st, smax, phases, extra):
    """The arc structure of 3rd-order phases one order up (unsolved): a phase with
    conditions is reached by a full-snap ramp (the conditions at its end) then held (a
    plateau, its guess the phase minus half of both ramps); one without (None) is a free
    snap arc towards its jerk; then a last ramp to j = 0. ``extra``: "lead" / "trail" adds an
    arc of the opposite snap before the first / after the last arc (the freedom a structure
    with fewer conditions than durations needs)."""
    arcs = []
    prev = st[3]
    for k, (d, jk, ev) in enumerate(phases):
        dl = abs(jk - prev) / smax
        u = math.copysign(smax, jk - prev)
        nxt = phases[k + 1][1] if k + 1 < len(phases) else 0.0
        if ev is None:
            arcs.append([u, min(d, dl) if d > 0.0 else dl, []])
            prev = prev + u * arcs[-1][1]
            continue
        if dl > 0.0:
            arcs.append([u, dl, list(ev)])
        elif ev[1:]:
            return None  # conditions with no ramp to carry them
        arcs.append([0.0, max(d - 0.5 * (dl + abs(nxt - jk) / smax), 0.1 * d), []])
        prev = jk
    if prev != 0.0:
        arcs.append([-math.copysign(smax, prev), abs(prev) / smax, []])
    joined = []
    for x in arcs:  # a free arc and the next of the same snap are one arc
        if joined and x[0] != 0.0 and joined[-1][0] == x[0] and not joined[-1][2]:
            joined[-1] = [x[0], joined[-1][1] + x[1], x[2]]
        else:
            joined.append(x)
    arcs = joined
    span = math.fsum(d for d, _, _ in phases)
    ramps = [x for x in arcs if x[0] != 0.0]
    if not ramps:
        return None
    if extra == "lead":
        arcs.insert(0, [-ramps[0][0], 0.01 * span, []])
    elif extra == "trail":
        arcs.append([-ramps[-1][0], 0.01 * span, []])
    return arcs


def _ramped_solve(st, tg, lims, durs3, jerks3):
    """Where the bang-bang plan does not converge to a structure holding the limits: the
    structure of the 3rd-order optimum ramped one order up (:func:`_ramped_variants`,
    :func:`_ramped_arcs`), squared with a lead or trail arc where it has more conditions than
    durations, solved by Newton and the active set. Measured: in jerk-dominated moves the LP
    optimum has such a structure (a free snap arc first, then the jerk plateaus of the
    3rd-order profile), which the bang-bang plan's homotopy does not reach. The shortest
    (duration, segs, arcs) that holds the limits, or None."""
    smax = lims[3]
    best = None
    for phases in _ramped_variants(_phases3(durs3, jerks3, st[1], st[2], lims), smax, st[3]):
        for extra in (None, "lead", "trail"):
            arcs = _ramped_arcs(st, smax, phases, extra)
            if arcs is None or len(arcs) != 4 + sum(len(x[2]) for x in arcs):
                continue  # not square
            solved = _arc_newton(st, tg, arcs, smax)
            if solved is None:
                continue
            r = _bb_result(st, tg, lims, _with_limit_arcs(st, tg, lims, smax, solved))
            if r is not None and (best is None or r[0] < best[0]):
                best = r
    return best


def _bb_longer(st, tg, lims, s, arcs, T):
    """The bang-bang plan ``arcs`` stretched to the duration ``T`` by one more arc (of the
    opposite snap, appended or prepended; the limit plateaus kept and added as needed):
    (duration, segs, arcs) or None. ``arcs`` may already have it (continuation)."""
    tries = [arcs]
    if len(arcs) - sum(len(a[2]) for a in arcs) == 4:  # not extended yet
        tries = [[*arcs, [-arcs[-1][0], 0.0, []]], [[-arcs[0][0], 0.0, []], *arcs]]
    for a in tries:
        a = _arc_newton(st, tg, a, s, T)
        if a is None:
            continue
        r = _bb_result(st, tg, lims, _with_limit_arcs(st, tg, lims, s, a, T))
        if r is not None and abs(r[0] - T) <= 1e-12 * max(1.0, T):
            return r
    return None


# ---------------------------------------------------------------------------------------
# one axis
def _prepend(st, d, sn, p, brake):
    """The jerk-ramp prefix (duration d, snap sn) from the start state ``st`` before ``p``."""
    if d <= 0.0:
        return p
    q0, v0, a0, j0 = st
    n_brake = p.n_brake + 1 if brake or p.n_brake else 0
    return StateProfile(
        t=np.concatenate([[0.0], d + p.t]),
        q=np.concatenate([[q0], p.q]),
        v=np.concatenate([[v0], p.v]),
        a=np.concatenate([[a0], p.a]),
        j=np.concatenate([[j0], p.j]),
        u=np.concatenate([[sn], p.u]),
        order=4,
        n_brake=n_brake,
        limits=p.limits,
        kind=("jerk-ramp+" + p.kind) if not p.kind.startswith("jerk-ramp") else p.kind,
        direction=0,
    )


def _head(p, k):
    """The first ``k`` segments of ``p``, all marked as the brake."""
    return StateProfile(t=p.t[: k + 1].copy(), q=p.q[: k + 1].copy(), v=p.v[: k + 1].copy(),
                        a=p.a[: k + 1].copy(), j=p.j[: k + 1].copy(), u=p.u[:k].copy(),
                        order=4, n_brake=k, limits=p.limits, kind=p.kind, direction=0)


def _join(b, p):
    """The brake piece ``b`` followed by ``p`` (which starts in the state ``b`` ends in)."""
    return StateProfile(
        t=np.concatenate([b.t, b.duration + p.t[1:]]),
        q=np.concatenate([b.q, p.q[1:]]),
        v=np.concatenate([b.v, p.v[1:]]),
        a=np.concatenate([b.a, p.a[1:]]),
        j=np.concatenate([b.j, p.j[1:]]),
        u=np.concatenate([b.u, p.u]),
        order=4,
        n_brake=len(b.u) + p.n_brake,
        limits=p.limits,
        kind="brake+" + p.kind,
        direction=0,
    )


def _piece(st, segs, lims, end):
    """A brake piece: the (duration, snap) list ``segs`` integrated from ``st``; its last
    (v, a, j) set to ``end`` (what the segments reach up to rounding); all segments brake."""
    K = len(segs)
    t, q, v, a, j = (np.empty(K + 1) for _ in range(5))
    t[0], (q[0], v[0], a[0], j[0]) = 0.0, st
    x, acc = st, []
    for i, (d, sn) in enumerate(segs):
        x = _integ4(d, *x, sn)
        acc.append(d)
        t[i + 1] = math.fsum(acc)
        q[i + 1], v[i + 1], a[i + 1], j[i + 1] = x
    v[K], a[K], j[K] = end
    return StateProfile(t=t, q=q, v=v, a=a, j=j, u=np.array([sn for _, sn in segs]), order=4,
                        n_brake=K, limits=tuple(lims), kind="brake", direction=0)


def _post_brake_ok(p):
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
            _, v, a, j = _integ4(t, *x, sn)
            if abs(a) > ta or abs(j) > tj:
                return False
            if abs(v) <= tv:
                inside = True
            elif inside or abs(v) > last * (1 + 1e-12):
                return False
            last = abs(v)
    return True


def _alt_t_min(alt):
    """Shortest duration of a (brake piece, plan) pair."""
    return alt[0].duration + alt[1].t_min


def _unsolved(argument, value):
    return InvalidInputError(argument, value, "a state the solver can plan",
                             detail="no valid 4th-order profile found (numerical failure); "
                             "please report the input")


def _curve_min(f, xs, log, tol):
    """Grid + golden section over a construction's parameter x (``f(x)`` -> ``(T, how)`` or
    None): ``(grid, best)`` with ``grid`` = [(x, T or None)] sorted by x (the optimum
    included) and ``best`` = (T, how, x) or None."""
    grid = []
    best = None
    for x in xs:
        r = f(x)
        grid.append((x, r[0] if r else None))
        if r and (best is None or r[0] < best[0]):
            best = (r[0], r[1], x)
    if best is None:
        return grid, None
    k = xs.index(best[2])
    lo, hi = xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]
    if hi > lo:
        fwd, inv = (math.log, math.exp) if log else (float, float)

        def g(y):
            x = min(xs[-1], max(xs[0], inv(y)))
            r = f(x)
            return (r[0], r, x) if r else (math.inf, None, x)

        for c in golden_min(g, fwd(lo), fwd(hi), tol):
            if c[1] is not None and c[0] < best[0]:
                best = (c[0], c[1][1], c[2])
    grid.append((best[2], best[0]))
    grid.sort()
    return grid, best


def _curve_at(f, grid, T, depth=2):
    """The parameter along a construction whose duration is ``T``: Illinois regula falsi
    (:func:`~.state3.illinois`) between two grid points that bracket it (at most
    BISECT_MAX_ITER steps each); where the construction fails inside the bracket, a finer grid
    there (``depth`` levels of 8 points).
    ``(T', how)`` with ``|T' - T| <= 1e-12 max(1, T)``, or None."""
    tol = 1e-12 * max(1.0, T)
    for (xa0, ta), (xb0, tb) in zip(grid, grid[1:], strict=False):
        if ta is None or tb is None or (ta - T) * (tb - T) > 0.0:
            continue
        seen = {}

        def g(x, seen=seen):
            r = f(x)
            if r is None:
                return None
            seen[x] = r
            return r[0] - T

        x = illinois(g, xa0, xb0, ta - T, tb - T, 0.1 * tol)
        r = None if x is None else seen.get(x) or f(x)
        if r is not None and abs(r[0] - T) <= tol:
            return r
        if depth > 0:
            fine = [(xa0, ta)]
            for x in np.linspace(xa0, xb0, 10)[1:-1].tolist():
                r = f(x)
                fine.append((x, r[0] if r else None))
            fine.append((xb0, tb))
            r = _curve_at(f, fine, T, depth - 1)
            if r is not None:
                return r
    return None


def _with_duration(p, T):
    """``p`` with its last knot moved to exactly ``T`` (a shift of at most ~1e-12 T)."""
    if p.duration == T:
        return p
    t = p.t.copy()
    t[-1] = T
    return StateProfile(t=t, q=p.q, v=p.v, a=p.a, j=p.j, u=p.u, order=4, n_brake=p.n_brake,
                        limits=p.limits, kind=p.kind, direction=p.direction)


class Axis4:
    """One joint of a 4th-order state-to-state move: its fastest profile (:attr:`profile`,
    :attr:`t_min`) and profiles of other durations (:meth:`at`). Arguments validated floats;
    see :func:`plan4`."""

    def __init__(self, q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, allow_brake=True,
                 force_brake=False, solve=True):
        """``solve=False``: the fastest profile is found by :meth:`solve` (lazily: a joint of
        a time-synchronised move may only need :meth:`quick_at`)."""
        self.start = (q0, v0, a0, j0)
        self.target = (q1, v1, a1)
        self.lims = (vmax, amax, jmax, smax)
        self._ma_cache = {}
        self.brake = force_brake
        self._sub = None  # after a brake: the plan from the braked state
        self._bb = None  # the bang-bang optimum: (snap, arcs, {duration: arcs})
        self._vc = None  # the snap cruise at +-vmax is the optimum: its velocity
        self._alt_lifted = None  # brake: the lifted brake and its plan (lazily)
        self._forced = force_brake  # a fall-back of a plan after a brake: no further ones
        self._after_brake = False  # this is such a plan
        self._alt = None
        self._ax3 = None  # the 3rd-order plan of the same states (from _t_ref)
        self._ax3_bound = None  # the same, made by lower_bound (for _t_ref)
        self._allow_brake = allow_brake
        self.t_min = self.profile = None
        self._prefixes = self._make_prefixes(force_brake)
        if solve:
            self.solve()

    def solve(self):
        """Find the fastest profile (:attr:`t_min`, :attr:`profile`; once), or raise
        :class:`InvalidInputError` where no construction finds one."""
        if self.profile is not None:
            return
        force_brake = self._forced
        best = self._fastest()
        if best is None and self._allow_brake and not force_brake:
            self.brake = True
            self._prefixes = self._make_prefixes(True)
            best = self._fastest()
            if best is not None and best[1].n_brake:
                # a brake that does not depend on the duration (at the full jerk, then a plan
                # from where it ends), unless that is much slower
                split = self._split_brake()
                if split is not None and split[0] <= 1.05 * best[0]:
                    best = split
                else:
                    self._sub = None
            if best is None:
                best = self._lifted_brake()
        if best is None:
            raise _unsolved("q1", self.target[0])
        self.t_min, self.profile = best

    def lower_bound(self):
        """A duration no profile of this joint within the limits is shorter than: the
        3rd-order minimum between the same (q, v, a) states (a 4th-order profile that holds
        |v|, |a|, |j| is a 3rd-order one); 0.0 where the start is beyond the limits. (A plan
        that brakes from inside them, e.g. where j0 forces an overshoot of vmax, may be
        shorter: the bound only orders the joints to solve.)"""
        (q0, v0, a0, j0), (vmax, amax, jmax, _) = self.start, self.lims
        if abs(v0) > vmax or abs(a0) > amax or abs(j0) > jmax:
            return 0.0
        try:
            ax3 = Axis3(q0, v0, a0, *self.target, vmax, amax, jmax)
        except InvalidInputError:
            return 0.0
        if ax3.brake:
            return 0.0
        self._ax3_bound = ax3
        return ax3.block.t_min

    def quick_at(self, T):
        """A profile of duration ``T`` from the moving averages alone (:meth:`_ma_at`, no
        brake: within the limits by construction), without solving for the fastest one;
        None where they do not reach ``T``."""
        return None if self.brake else self._ma_at(T)

    def _lifted_brake(self):
        """Brake where the moving average finds none (the fastest of :meth:`_lifted_alts`),
        then a plan without brake from there: (t_min, profile) or None."""
        alts = self._lifted_alts()
        if not alts:
            return None
        self._brake_piece, self._sub = alts[0]
        return _alt_t_min(alts[0]), _join(alts[0][0], alts[0][1].profile)

    def _lifted_parts(self, vc):
        """(v, a, j) with snap control is a 3rd-order system, so its solver (with its own brake
        for a, j beyond amax, jmax) takes the state to (vc, 0, 0): (brake piece, Axis4 from its
        end) or None. From such a state the moving averages reach every duration their
        3rd-order parts reach."""
        (_, v0, a0, j0), (_, amax, jmax, smax) = self.start, self.lims
        try:
            ax = Axis3(v0, a0, j0, vc, 0.0, 0.0, amax, jmax, smax)
        except InvalidInputError:
            return None
        c = ax.block._profiles[ax.block.t_min]
        segs = [(d, u) for d, u in [*ax.brake, *zip(c.t, c.j, strict=True)] if d > 0.0]
        piece = _piece(self.start, segs, self.lims, (vc, 0.0, 0.0))
        try:
            sub = Axis4(float(piece.q[-1]), vc, 0.0, 0.0, *self.target, *self.lims,
                        allow_brake=False)
        except InvalidInputError:
            return None
        sub._after_brake = True
        return piece, sub

    def _lifted_alts(self):
        """For a joint that brakes: lifted brakes to a few cruise velocities (the one the
        state would reach once a is 0, the target's, between them, 0, +-vmax/2), each with its
        plan, fastest first — more ways to reach the durations the first brake plan does not
        (lazily; [] when there are none)."""
        if not self.brake or self._forced:
            return []
        if self._alt_lifted is None:
            (_, v0, a0, _), (_, v1, _), vmax = self.start, self.target, self.lims[0]
            nat = v0 + a0 * abs(a0) / (2.0 * self.lims[2])
            vcs = {min(vmax, max(-vmax, x)) for x in (nat, v1, 0.5 * (nat + v1), 0.0,
                                                     0.5 * vmax, -0.5 * vmax)}
            alts = [a for a in (self._lifted_parts(vc) for vc in sorted(vcs)) if a is not None]
            self._alt_lifted = sorted(alts, key=_alt_t_min)
        return self._alt_lifted

    def _split_brake(self):
        """The shortest brake of a moving-average brake plan at the full jerk, then a plan
        without brake from the state where it ends: (t_min, profile) or None."""
        plans = [self._build(("ma", i, self.lims[2]), None) for i in range(len(self._prefixes))]
        plans = [p for p in plans if p is not None and p.n_brake]
        if not plans:
            return None
        p = min(plans, key=lambda p: p.brake_duration)
        nb = p.n_brake
        self._brake_piece = _head(p, nb)
        st = (float(p.q[nb]), float(p.v[nb]), float(p.a[nb]), float(p.j[nb]))
        try:
            sub = Axis4(*st, *self.target, *self.lims, allow_brake=False)
            sub._after_brake = True
        except InvalidInputError:
            try:  # still on a limit: a (short) moving-average brake plan from there
                sub = Axis4(*st, *self.target, *self.lims, force_brake=True)
            except InvalidInputError:
                return None
        self._sub = sub
        tb = self._brake_piece.duration
        return tb + sub.t_min, _join(self._brake_piece, sub.profile)

    # -- constructions ------------------------------------------------------------------
    def _make_prefixes(self, brake):
        """Jerk ramps (full snap) from j0 towards a smaller jerk: [(d, sn, state after)]."""
        q0, v0, a0, j0 = self.start
        vmax, amax, jmax, smax = self.lims
        if abs(j0) <= jmax:
            targets = [j0] + ([0.5 * j0, 0.0] if j0 != 0.0 else [])
        elif brake:
            targets = [math.copysign(jmax, j0), 0.0]
        else:
            return []
        out = []
        for jc in targets:
            d = abs(j0 - jc) / smax
            sn = -math.copysign(smax, j0 - jc) if d > 0.0 else 0.0
            if d > 0.0 and not brake and not _prefix_ok(q0, v0, a0, j0, sn, d, vmax, amax):
                continue
            if d > 0.0:
                q, v, a, _ = _integ4(d, q0, v0, a0, j0, sn)
                out.append((d, sn, (q, v, a, jc)))
            else:
                out.append((0.0, 0.0, self.start))
        return out

    def _ma(self, i, jp):
        key = (i, jp, self.brake)
        if key not in self._ma_cache:
            st1 = self._prefixes[i][2]
            self._ma_cache[key] = _ma_axis(st1, self.target, self.lims, jp, self.brake)
        return self._ma_cache[key]

    def _ma_f(self, i):
        d = self._prefixes[i][0]

        def f(x):
            m = self._ma(i, x)
            return (d + m[0] + m[2].block.t_min, ("ma", i, x)) if m else None

        return f

    def _fastest(self):
        """(t_min, profile), or None. The faster of the bang-bang construction (at the
        optimum wherever it holds: measured against the LP oracle) and the snap cruise at
        +-vmax; the others only when both fail, or later (:meth:`_complete`) when a duration
        needs them. Every construction
        keeps its duration curve (``self._curves``: [(kind, f, grid)]) for other durations."""
        self._curves = []
        self._done = False
        if not self.brake:
            # where the velocity limit is reached for long: a cruise at +-vmax
            best = None  # (Vc, (T, segs))
            for vc in (self.lims[0], -self.lims[0]):
                r = _cruise4_eval(*self.start, *self.target, *self.lims, vc)
                if r is not None and (best is None or r[0] < best[1][0]) and _cruise4_ok(
                        self.start, self.target, self.lims, r[1]):
                    best = (vc, r)
            # the bang-bang plan (its limit homotopy only where no such cruise exists; none
            # at all where it exceeds vmax and the cruise has a length: the optimum cruises)
            cruising = best is not None and best[1][2] > 0.0
            c = self._bb_curve(self._t_ref(), homotopy=best is None, v_cruise=cruising)
            pb = None if c is None else self._build(c[1], None)
            if best is not None and (pb is None or best[1][0] < pb.duration):
                p = self._build(("cruise", best[1][1], None), None)
                self._vc = best[0]
                return p.duration, p
            if pb is not None:
                return pb.duration, pb
        return self._fastest_all()

    def _t_ref(self):
        """A duration of the right size for the bang-bang starts: the 3rd-order minimum (from
        q0, v0, a0) plus the jerk ramp time, or a rough sum of the phase times."""
        (q0, v0, a0, _), (q1, v1, a1), (vmax, amax, jmax, smax) = self.start, self.target, \
            self.lims
        try:
            self._ax3 = self._ax3_bound
            if self._ax3 is None:
                self._ax3 = Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax)
            return self._ax3.block.t_min + 2 * jmax / smax
        except InvalidInputError:
            return abs(q1 - q0) / vmax + vmax / amax + amax / jmax + jmax / smax

    def _complete(self):
        """Add the other constructions' curves (for durations the first one misses)."""
        if not self._done:
            bb = self._curves
            self._fastest_all()
            self._curves = bb + [c for c in self._curves if c[0] != ("bb",)]

    def _fastest_all(self):
        """Every construction; (t_min, profile) of the fastest, or None."""
        self._done = True
        st, tg, lims = self.start, self.target, self.lims
        vmax, _, jmax, smax = lims
        curves = []  # (T_best, kind, f, grid, how_best)
        for i in range(len(self._prefixes)):
            lo = max(abs(self._prefixes[i][2][3]), jmax * 1e-6)
            if lo > jmax:
                continue
            xs = np.geomspace(lo, jmax, _MA_GRID).tolist() if lo < jmax else [jmax]
            f = self._ma_f(i)
            grid, best = _curve_min(f, xs, True, _LOG_TOL)
            curves.append((best[0] if best else math.inf, ("ma", i), f, grid, best and best[1]))
        if not self.brake:
            j0 = st[3]
            d0 = abs(j0) / smax
            sn0 = -math.copysign(smax, j0) if d0 > 0.0 else 0.0
            if abs(j0) <= jmax and (d0 == 0.0 or _prefix_ok(*st, sn0, d0, vmax, lims[1])):
                st0 = _integ4(d0, *st, sn0) if d0 > 0.0 else st
                st0 = (st0[0], st0[1], st0[2], 0.0)

                def f_r4(x, st0=st0, d0=d0, sn0=sn0):
                    r = _r4_attempt(st0, tg, lims, x)
                    return (d0 + r[0], ("r4", d0, sn0, r[1], x)) if r else None

                xs = np.geomspace(jmax * 1e-3, jmax, _R4_GRID).tolist()
                grid, best = _curve_min(f_r4, xs, True, _LOG_TOL)
                curves.append((best[0] if best else math.inf, ("r4",), f_r4, grid,
                               best and best[1]))

            def f_cruise(x):
                r = _cruise4_eval(*st, *tg, *lims, x)
                return (r[0], ("cruise", r[1], x)) if r else None

            g = np.concatenate([np.geomspace(1e-6, 1e-2, 4), np.linspace(0.03, 1.0, _CRUISE_GRID)])
            xs = np.concatenate([-vmax * g[::-1], vmax * g]).tolist()
            grid, best = _curve_min(f_cruise, xs, False, _LOG_TOL * vmax)
            curves.append((best[0] if best else math.inf, ("cruise",), f_cruise, grid,
                           best and best[1]))
            t_ref = min([c[0] for c in curves if c[0] < math.inf], default=math.inf)
            if t_ref < math.inf and self._bb is None:  # (not again after a success: the
                # profile and self._bb stay the same solution). A start scale from the other
                # constructions; without the homotopy, which measured (33 calls) never
                # succeeded here where the plain active set did not
                c = self._bb_curve(t_ref, homotopy=False)
                if c is not None:
                    curves.append((c[0], ("bb",), None, [], c[1]))
        curves.sort(key=lambda c: c[0])
        self._curves = [(kind, f, grid) for _, kind, f, grid, _ in curves if f is not None]
        for T, _, _, _, how in curves:
            if T == math.inf:
                break
            p = self._build(how, None)
            if p is not None:
                return p.duration, p
        return None

    def _bb_curve(self, t_ref, homotopy=True, v_cruise=False):
        """The bang-bang construction with limit plateaus (both signs), and where it does
        not converge the ramped 3rd-order structure (:func:`_ramped_solve`; with ``homotopy``
        only, i.e. where no cruise at +-vmax exists): (T, how) or None; longer durations come
        from :meth:`_bb_at` (one more arc)."""
        st, tg, lims = self.start, self.target, self.lims
        smax = lims[3]
        best = None
        # the equal-quarters start first for both signs (measured: where a solution exists it
        # converges, for one sign only), the other starts only when neither does, and not
        # beside a cruise at +-vmax (measured: 0 of 395 such calls found a plan with them, on
        # the benchmark moves and 580 random ones)
        for starts in (_BB_STARTS[:1],) if v_cruise else (_BB_STARTS[:1], _BB_STARTS[1:]):
            for sg in (1.0, -1.0):
                ts = _bb_solve(st, tg, lims, sg * smax, t_ref, starts=starts)
                if ts is not None and v_cruise:
                    w = _worst_violation(st, [[sg * smax * (-1) ** k, t, []]
                                              for k, t in enumerate(ts)], lims)
                    if w is not None and w[1] == 1:
                        ts = None
                r = None if ts is None else _bb_plan(st, tg, lims, ts, sg * smax, homotopy)
                if r is not None and (best is None or r[0] < best[2][0]):
                    best = (sg, ts, r)
            if best is not None:
                break
        ax3 = self._ax3
        if homotopy and ax3 is not None and not ax3.brake and (
                best is None or best[2][0] > ax3.block.t_min + max(
                    _RAMPED_SKIP[0] * lims[2] / smax, _RAMPED_SKIP[1] * ax3.block.t_min)):
            # also where the bang-bang plan holds: its greedy active set can end in a longer
            # structure (measured: up to 1.75x the LP bound where this one is at it). Not
            # where it is near the 3rd-order minimum T3 (a lower bound of any 4th-order
            # duration): measured, where both hold, bang-bang is at T3 + 0.5 ... 1.5 jmax/smax
            # and never longer than the ramped one; where bang-bang was longer, by 70 and 400
            # jmax/smax
            self._ax3 = None  # (tried once)
            c = ax3.block._profiles[ax3.block.t_min]
            r = _ramped_solve(st, tg, lims, list(c.t), list(c.j))
            if r is not None and (best is None or r[0] < best[2][0]):
                best = (1.0, None, r)
        if best is None:
            return None
        sg, _, r0 = best
        self._bb = (sg * smax, r0[2], {r0[0]: r0[2]})  # snap, arcs, continuation cache
        return r0[0], ("bb", r0[1], r0[2], sg * smax)

    def _build(self, how, T):
        """The profile of construction ``how``: its own duration (T None) or, for a moving
        average, the 3rd-order part re-planned to make it T."""
        st, tg, lims = self.start, self.target, self.lims
        if how[0] == "ma":
            _, i, jp = how
            m = self._ma(i, jp)
            if m is None:
                return None
            d, sn, st1 = self._prefixes[i]
            p = _ma_profile(st1, tg, lims, m, None if T is None else T - d)
            if p is None:
                return None
            return _prepend(st, d, sn, p, self.brake and abs(st[3]) > lims[2])
        if how[0] == "r4":
            _, d0, sn0, segs, _ = how
            pre = [(d0, sn0)] if d0 > 0.0 else []
            p = _profile4_from_segs(*st, *tg, pre + segs, lims, "ramped-3rd-order")
        elif how[0] == "bb":
            p = _profile4_from_segs(*st, *tg, how[1], lims, "bang-bang")
        else:
            p = _profile4_from_segs(*st, *tg, how[1], lims, "snap-cruise")
            if not _cruise4_ok(st, tg, lims, how[1]):
                return None
        return p

    # -- other durations ----------------------------------------------------------------
    def _bb_at(self, T, direct):
        """The bang-bang optimum stretched to ``T`` by one more arc: in one step from the
        nearest duration solved below T (``direct``), or by continuation from there in steps
        of at most 25 % (at most _BB_STEPS)."""
        if self._bb is None or self.profile.kind != "bang-bang":
            return None
        s, _, cache = self._bb
        below = [d for d in cache if d <= T]
        if not below:
            return None
        d = max(below)
        arcs = cache[d]
        if direct:
            r = _bb_longer(self.start, self.target, self.lims, s, arcs, T)
            if r is None:
                return None
            cache[T] = r[2]
            return _with_duration(_profile4_from_segs(*self.start, *self.target, r[1],
                                                      self.lims, "bang-bang"), T)
        n = min(_BB_STEPS, max(1, math.ceil(math.log(T / d) / math.log(1.25))))
        for k in range(1, n + 1):
            t_k = T if k == n else d * (T / d) ** (k / n)
            r = _bb_longer(self.start, self.target, self.lims, s, arcs, t_k)
            if r is None:
                return None
            arcs = r[2]
            cache[t_k] = arcs
        return _with_duration(_profile4_from_segs(*self.start, *self.target, r[1], self.lims,
                                                  "bang-bang"), T)

    def _ma_at(self, T):
        """A moving average at a few fixed j' (jmax, jmax/2, ... jmax/8) whose 3rd-order part
        takes the rest of ``T`` (3rd-order step 2): cheap, and for any duration its part
        reaches."""
        jmax = self.lims[2]
        for i in range(len(self._prefixes)):
            for jp in (jmax, jmax / 2, jmax / 4, jmax / 8):
                m = self._ma(i, jp)
                if m is None:
                    continue
                T3 = T - self._prefixes[i][0] - m[0]
                if T3 < m[2].block.t_min or m[2].block.is_blocked(T3):
                    continue
                p = self._build(("ma", i, jp), T)
                if p is not None and (not p.n_brake or _post_brake_ok(p)):
                    return p
        return None

    def _cruise_at(self, T):
        """The snap cruise of the optimum at a lower velocity so that it takes ``T``: a
        bracket on |Vc| halving from vmax (at most 60 points), then regula falsi."""
        st, tg, lims = self.start, self.target, self.lims

        def f(x):
            r = _cruise4_eval(*st, *tg, *lims, x)
            return (r[0], ("cruise", r[1], x)) if r else None

        prev = (self._vc, self.t_min)
        for k in range(1, 61):  # |Vc| down to vmax 2^-60: durations up to ~1e18 t_min
            x = self._vc * 0.5**k
            r = f(x)
            if r is None:
                continue
            if r[0] >= T:
                hit = _curve_at(f, sorted([prev, (x, r[0])]), T)
                if hit is None:
                    return None
                p = self._build(hit[1], None)
                return None if p is None else _with_duration(p, T)
            prev = (x, r[0])
        return None

    def _ma_members(self):
        """The moving-average plans on the grids: [(how, offset, Block of the 3rd order)]."""
        out = []
        for i in range(len(self._prefixes)):
            for x in sorted({x for kind, _, grid in self._curves if kind == ("ma", i)
                             for x, T in grid if T is not None}):
                m = self._ma(i, x)
                out.append((("ma", i, x), self._prefixes[i][0] + m[0], m[2].block))
        return out

    def reach_points(self):
        """Durations at which a range this joint reaches begins (sorted)."""
        self.solve()
        self._complete()
        if self._sub is not None:
            tb = self._brake_piece.duration
            pts = [tb + x for x in self._sub.reach_points()]
            for piece, sub in self._lifted_alts():
                pts += [piece.duration + x for x in sub.reach_points()]
            return sorted(p for p in pts if p >= self.t_min)
        pts = {self.t_min}
        for _, _, grid in self._curves:
            pts.update(t for _, t in grid if t is not None)
        for _, off, blk in self._ma_members():
            pts.add(off + blk.t_min)
            pts.update(off + iv.right for iv in blk.blocked)
        alt = self._still_braking()
        if alt is not None:
            pts.update(alt.reach_points())
        return sorted(p for p in pts if p >= self.t_min)

    def at(self, T):
        """A profile of duration ``T`` [s], or None where no construction reaches it (a plan
        with a brake also only where it holds the limits after its brake)."""
        self.solve()
        p = self._at(T)
        if p is not None and p.n_brake and not _post_brake_ok(p):
            p = None
        for piece, sub in self._lifted_alts() if p is None else []:
            if T < _alt_t_min((piece, sub)):
                continue
            q = sub.at(T - piece.duration)
            if q is not None:
                p = _with_duration(_join(piece, q), T)
                if _post_brake_ok(p):
                    return p
                p = None
        return p

    def _at(self, T):
        if abs(T - self.t_min) <= 1e-12 * max(1.0, T):
            return _with_duration(self.profile, T)
        if T < self.t_min:
            return None
        if self._sub is not None:
            p = self._sub.at(T - self._brake_piece.duration)
            return None if p is None else _with_duration(_join(self._brake_piece, p), T)
        p = self._bb_at(T, True) if self._vc is None else self._cruise_at(T)
        if p is None:
            p = self._ma_at(T)
        if p is None and self._vc is None:
            p = self._bb_at(T, False)
        if p is not None:
            return p
        for _, f, grid in self._curves:
            r = _curve_at(f, grid, T)
            if r is not None:
                p = self._build(r[1], None)
                if p is not None:
                    return _with_duration(p, T)
        if not self._done:
            n = len(self._curves)
            self._complete()
            for _, f, grid in self._curves[n:]:
                r = _curve_at(f, grid, T)
                if r is not None:
                    p = self._build(r[1], None)
                    if p is not None:
                        return _with_duration(p, T)
        for how, off, blk in self._ma_members():
            if not blk.is_blocked(T - off):
                p = self._build(how, T)
                if p is not None:
                    return p
        alt = self._still_braking()
        return None if alt is None else alt.at(T)

    def _still_braking(self):
        """After a brake the state may sit on a limit where no construction without a brake
        starts: the moving-average brake plan (which may leave the limits within its first
        window) from there, for the durations the others miss. None otherwise."""
        if not self._after_brake:
            return None
        if self._alt is None:
            try:
                self._alt = Axis4(*self.start, *self.target, *self.lims, force_brake=True)
            except InvalidInputError:
                self._after_brake = False
                return None
        return self._alt

    def gap(self, T):
        """An interval of durations around ``T`` (one :meth:`at` found no profile for) in which
        the planner has none: between the nearest durations verified on the constructions'
        grids and the exact blocked intervals of the moving averages' 3rd-order parts.
        ``(T, T)`` when one of those should reach ``T``."""
        self.solve()
        if T < self.t_min:
            return (0.0, self.t_min)
        self._complete()
        if self._sub is not None:
            tb = self._brake_piece.duration
            lo, hi = self._sub.gap(T - tb)
            if lo == hi:
                return (T, T)
            return self._lifted_gap(T, tb + lo, tb + hi)
        lo, hi = self.t_min, math.inf
        for _, _, grid in self._curves:  # durations verified on the constructions' grids
            for _, t in grid:
                if t is not None and t < T:
                    lo = max(lo, t)
                elif t is not None and t > T:
                    hi = min(hi, t)
        for _, off, blk in self._ma_members():
            iv = blk.interval_of(T - off)
            if iv is None:
                return (T, T)
            if iv[0] > 0.0:
                lo = max(lo, off + iv[0])
            hi = min(hi, off + iv[1])
        alt = self._still_braking()
        if alt is not None:
            lo2, hi2 = alt.gap(T)
            if lo2 == hi2:
                return (T, T)
            lo, hi = max(lo, lo2), min(hi, hi2)
        return self._lifted_gap(T, lo, hi)

    def _lifted_gap(self, T, lo, hi):
        for piece, sub in self._lifted_alts():
            tb = piece.duration
            lo2, hi2 = sub.gap(T - tb) if T - tb >= sub.t_min else (-tb, sub.t_min)
            if lo2 == hi2:
                return (T, T)
            lo, hi = max(lo, tb + lo2), min(hi, tb + hi2)
        return (lo, hi)

    def blocked_error(self, T, index=None):
        self.solve()
        if T < self.t_min:
            return BlockedDurationError(T, self.t_min, [], (0.0, self.t_min), index)
        lo, hi = self.gap(T)
        if not (lo < T < hi) or hi == math.inf:
            return InvalidInputError(
                "duration", T, f"a duration >= {self.t_min!r} s the planner reaches",
                index, detail="reachable, but no 4th-order profile of this duration was "
                "found; please report the input")
        return BlockedDurationError(T, self.t_min, [(lo, hi)], (lo, hi), index)


# ---------------------------------------------------------------------------------------
# public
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
    so this is exact; the 4th-order twin of :func:`~.state3.check_target`)."""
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


def zero_move4(q0, v0, a0, j0, q1, v1, a1, *lims):
    if not (q0 == q1 and v0 == v1 and a0 == a1 and j0 == 0.0):
        return None
    z = np.array([0.0])
    return StateProfile(t=z, q=np.array([q0]), v=np.array([v0]), a=np.array([a0]),
                        j=np.array([0.0]), u=np.zeros(0), order=4, limits=tuple(lims),
                        kind="zero")


def plan4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax,
          duration: float | None = None) -> StateProfile:
    """Snap-limited state-to-state profile (start jerk j0, target jerk 0) of one joint.

    Near time-optimal (see the module notes), or exactly ``duration`` long. ``u`` holds the
    snap of each segment, ``j`` the jerk at the knots; a start state outside the limits gets
    a brake pre-phase (``n_brake``).

    Raises:
        InvalidInputError: Bad input, a target outside the limits.
        BlockedDurationError: ``duration`` below the minimum or one the planner cannot reach
            (see the module notes: the planner's gaps).
    """
    args = validated4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax)
    T = None if duration is None else val.as_float("duration", duration)
    z = zero_move4(*args)
    if z is not None and (T is None or T == 0.0):
        return z
    ax = Axis4(*args)
    if T is None:
        return ax.profile
    p = ax.at(T)
    if p is None:
        raise ax.blocked_error(T)
    return p


def sync_duration4(axes, max_candidates: int = _SYNC_CANDIDATES):
    """Earliest duration every :class:`Axis4` reaches, with the profiles: (T, [profile]).

    The candidates: the largest minimum, then the durations where a joint's reachable ranges
    begin (at most ``max_candidates``), each tried joint by joint, the joint that failed last
    first. Unsolved axes are solved first."""
    for ax in axes:
        ax.solve()
    lower = max(ax.t_min for ax in axes)
    order = list(range(len(axes)))
    pts = [lower]
    failed = 0
    for T in pts:
        profs = [None] * len(axes)
        for i in list(order):
            profs[i] = axes[i].at(T)
            if profs[i] is None:
                failed = i
                order.remove(i)
                order.insert(0, i)
                break
        else:
            return T, profs
        if len(pts) == 1:
            pts += sorted({p for ax in axes for p in ax.reach_points() if p > lower})
            del pts[max_candidates:]
    raise InvalidInputError(
        "sync", "time", "joints whose 4th-order plans reach a common duration", failed,
        f"no duration >= {lower!r} s that every joint's 4th-order planner reaches was found "
        f"among {len(pts)} candidates (joint {failed} last); sync='none' or a given "
        "duration may work")
