"""State-to-state S-curves (``core/state_to_state.py``; ``plan_axis`` / ``plan_joints`` with the
boundary keywords).

3rd order, compared with Ruckig (>= 0.12, ``ruckig.Ruckig(n).calculate``): minimum durations to
1e-9 relative on random cases drawn as in Ruckig's own tests (positions N(0, 4), velocities and
accelerations N(0, 0.8), zero with probability 0.1 ... 0.4; limits U(0.08, 16) + |target|, the
"high" set U(10, 1e6); start states clipped into the feasible set or left as drawn, which needs
the brake pre-phase), final state errors (q, v <= 1e-8, a <= 1e-10, integrated from the last
knot), limits at dense samples, at every knot and every interior velocity extremum (<= 1e-12
relative, from the moment the velocity is inside its limit after a brake), blocked intervals vs
Ruckig's ``minimum_duration``, fixed durations, 3- and 6-DoF synchronisation vs Ruckig's
multi-DoF duration. An LP oracle (scipy HiGHS, piecewise-constant jerk / snap) checks
independently of Ruckig.

Cases per random set: ``SCURVE_PTP_S2S_N`` (default 300); ``SCURVE_PTP_SLOW=1`` runs 2000 per set
and the larger 4th-order LP sweep.

4th order (``plan4``): measured against the LP oracle (piecewise-constant snap on 100-150 steps,
v/a/j constrained at the grid points, bisection on T to 1e-4; the LP resolution itself is
~0.5 %, so ratios slightly below 1 occur). Measured (random states within 0.6 of the limits, no
brake; ``benchmarks/lp_ratio4.py``), 370 cases: snap-dominated smax = jmax * 10^U(-0.5, 0.3) /s
(84) median 0.9997, max 1.001; moderate 10^U(0.3, 2) (100) median 0.999, max 1.016; wide
10^U(-1, 3) (186) median 0.999, max 1.002 — none above 1.10 (moves that were, in these and in
wider sweeps, are test_order4_structure_vs_lp; ``lp_ratio4.py --sweep 330 400``, seeds not
used for fixing: 0 of 1,315 above 1.10, max 1.042). Asserted: <= 1.10 on the seeds below.
4th-order given durations, time sync (3 and 6 joints; within 10 % of the LP lower bound) and
brakes (start states beyond each limit): exact durations (1e-12), limits (1e-9; after the brake
for v, a, j, the snap always), exact ends; as smax -> inf the brake plan tends to Ruckig's
3rd-order duration.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from conftest import SLOW
from hypothesis import given, settings
from hypothesis import strategies as hst
from strategies import log_uniform

import scurve_ptp as sp
from scurve_ptp.core import order3 as o3
from scurve_ptp.core import state_to_state as sts
from scurve_ptp.core import synchronize as sy
from scurve_ptp.core.axis import AxisProfile

ruckig = pytest.importorskip("ruckig")

N_RANDOM = int(os.environ.get("SCURVE_PTP_S2S_N", "2000" if SLOW else "300"))


# -- references and helpers --
def _ruckig_input(starts, targets, lims):
    n = len(starts)
    inp = ruckig.InputParameter(n)
    inp.current_position = [s[0] for s in starts]
    inp.current_velocity = [s[1] for s in starts]
    inp.current_acceleration = [s[2] for s in starts]
    inp.target_position = [s[0] for s in targets]
    inp.target_velocity = [s[1] for s in targets]
    inp.target_acceleration = [s[2] for s in targets]
    inp.max_velocity = [lim[0] for lim in lims]
    inp.max_acceleration = [lim[1] for lim in lims]
    inp.max_jerk = [lim[2] for lim in lims]
    return inp


def ruckig_duration(starts, targets, lims, minimum_duration=None):
    """Ruckig's duration of n DoF (``None`` if Ruckig refuses the input)."""
    n = len(starts)
    inp = _ruckig_input(starts, targets, lims)
    if minimum_duration is not None:
        inp.minimum_duration = minimum_duration
    traj = ruckig.Trajectory(n)
    try:
        res = ruckig.Ruckig(n).calculate(inp, traj)
    except Exception:
        return None
    if res not in (ruckig.Result.Working, ruckig.Result.Finished):
        return None
    return traj.duration


def _target_ok(v1, a1, vmax, amax, jmax):
    if abs(v1) > vmax or abs(a1) > amax:
        return False
    if a1 < 0 and v1 + a1 * a1 / (2 * jmax) > vmax:
        return False
    return not (a1 > 0 and v1 - a1 * a1 / (2 * jmax) < -vmax)


def random_case(rng, high=False, inside=True, dyn=0.8, pos=4.0):
    """One case as Ruckig's random tests (``high``: False, True (limits to 1e6), "small")."""
    lo, hi = {False: (0.08, 16.0), True: (10.0, 1e6), "small": (0.08, 1.0)}[high]
    p_nonzero = (0.9, 0.8, 0.7, 0.6)
    while True:
        q0, q1 = rng.normal(0, pos), rng.normal(0, pos)
        v0 = rng.normal(0, dyn) if rng.random() < p_nonzero[0] else 0.0
        a0 = rng.normal(0, dyn) if rng.random() < p_nonzero[1] else 0.0
        v1 = rng.normal(0, dyn) if rng.random() < p_nonzero[2] else 0.0
        a1 = rng.normal(0, dyn) if rng.random() < p_nonzero[3] else 0.0
        vmax = rng.uniform(lo, hi) + abs(v1)
        amax = rng.uniform(lo, hi) + abs(a1)
        jmax = rng.uniform(lo, hi)
        if not _target_ok(v1, a1, vmax, amax, jmax):
            continue
        if inside:  # clipped 1e-9 inside the feasible start set: no brake
            a0 = float(np.clip(a0, -amax, amax))
            v0 = float(np.clip(v0, -vmax, vmax))
            if a0 > 0 and v0 + a0 * a0 / (2 * jmax) > vmax:
                v0 = vmax - a0 * a0 / (2 * jmax) - 1e-9 * vmax
                if v0 < -vmax:
                    continue
            if a0 < 0 and v0 - a0 * a0 / (2 * jmax) < -vmax:
                v0 = -vmax + a0 * a0 / (2 * jmax) + 1e-9 * vmax
                if v0 > vmax:
                    continue
        return (q0, v0, a0), (q1, v1, a1), (vmax, amax, jmax)


def _integ(t, p, v, a, j):
    return p + t * (v + t * (a * 0.5 + t * j / 6.0)), v + t * (a + t * j * 0.5), a + t * j


def check_profile(prof, start, target, lims, n_dense=2000):
    """Worst final error (q, v, a), start error, relative limit excess of a 3rd-order profile."""
    vmax, amax, jmax = lims
    T = prof.duration
    q, v, a, j, s = prof.evaluate(T)
    ef = [abs(q - target[0]), abs(v - target[1]), abs(a - target[2])]
    K = len(prof.u)
    if K:  # the last segment integrated from its knot, not the held target
        tau = prof.t[K] - prof.t[K - 1]
        end = _integ(tau, prof.q[K - 1], prof.v[K - 1], prof.a[K - 1], prof.u[K - 1])
        ef = [max(e, abs(x - y)) for e, x, y in zip(ef, end, target, strict=True)]
    s0 = prof.state(0.0)
    es = max(abs(x - y) for x, y in zip(s0[:3], start, strict=True))
    ts = np.concatenate([np.linspace(0, T, n_dense), prof.t,
                         np.nextafter(prof.t, -np.inf).clip(0)])
    tb = prof.brake_duration
    ts = ts[ts >= tb]
    ext = [prof.t[k] - prof.a[k] / prof.u[k] for k in range(K)
           if prof.u[k] != 0 and prof.t[k] >= tb
           and 0 < -prof.a[k] / prof.u[k] < prof.t[k + 1] - prof.t[k]]
    ts = np.sort(np.concatenate([ts, np.array(ext)]))
    _, vs, as_, js, _ = prof.evaluate(ts)
    inside = np.abs(vs) <= vmax
    kn = np.arange(len(prof.t)) >= prof.n_brake
    if len(ts) and not inside[0]:  # after a brake: |v| only shrinks until it is inside
        k = int(np.argmax(inside)) if inside.any() else len(ts)
        pre = np.abs(vs[:k])
        assert np.all(np.diff(pre) <= 1e-12 * max(1.0, pre[0])), "velocity grows outside"
        vs, as_, js = vs[k:], as_[k:], js[k:]
        kn = prof.t >= (ts[k] if k < len(ts) else np.inf)
    ex = max(np.max(np.abs(vs), initial=0) / vmax, np.max(np.abs(as_), initial=0) / amax,
             np.max(np.abs(js), initial=0) / jmax,
             np.max(np.abs(prof.v[kn]), initial=0) / vmax,
             np.max(np.abs(prof.a[kn]), initial=0) / amax) - 1
    return ef, es, ex


def _assert_exact(ef, es, ex):
    assert ef[0] <= 1e-8 and ef[1] <= 1e-8 and ef[2] <= 1e-10, ef
    assert es == 0.0
    assert ex <= 1e-12, ex


def plan(st, tg, lim, duration=None):
    """Through the public entry point."""
    p = sp.plan_axis(st[0], tg[0], *lim, v0=st[1], a0=st[2], v1=tg[1], a1=tg[2],
                     duration=duration)
    if isinstance(p, AxisProfile):  # rest to rest: the state-to-state solver directly
        return sts.plan3(*st, *tg, *lim, duration=duration)
    return p


# -- 3rd order, single axis, vs Ruckig --
SETS = [  # (seed, limits, start inside the limits?, dynamics sigma, position sigma)
    pytest.param(1, False, True, 0.8, 4.0, id="ruckig-random"),
    pytest.param(2, True, True, 0.8, 4.0, id="ruckig-random-high"),
    pytest.param(3, False, False, 0.8, 4.0, id="brake"),
    pytest.param(4, True, False, 0.8, 4.0, id="brake-high"),
    pytest.param(5, "small", False, 1.0, 1.0, id="small-limits-brake"),
    pytest.param(6, False, False, 3.0, 1.0, id="fast-states"),
]


@pytest.mark.parametrize("seed,high,inside,dyn,pos", SETS)
def test_random_vs_ruckig(seed, high, inside, dyn, pos):
    rng = np.random.default_rng(seed)
    n = 0
    worst = 0.0
    while n < N_RANDOM:
        st, tg, lim = random_case(rng, high=high, inside=inside, dyn=dyn, pos=pos)
        tr = ruckig_duration([st], [tg], [lim])
        if tr is None:
            continue
        n += 1
        p = plan(st, tg, lim)
        rel = abs(p.duration - tr) / tr
        worst = max(worst, rel)
        assert rel <= 1e-9, (st, tg, lim, p.duration, tr)
        _assert_exact(*check_profile(p, st, tg, lim, n_dense=400))
        if inside and high is not True:
            assert p.n_brake == 0
    print(f"{n} cases, worst relative duration difference {worst:.2e}")


EDGE = [
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),  # zero move
    ((0.0, 0.5, 0.0), (0.0, 0.5, 0.0), (1.0, 1.0, 1.0)),  # same state, moving
    ((0.0, 1.0, 0.0), (5.0, 1.0, 0.0), (1.0, 1.0, 1.0)),  # at vmax both ends
    ((0.0, 1.0, 0.0), (5.0, -1.0, 0.0), (1.0, 1.0, 1.0)),
    ((0.0, 0.0, 1.0), (1.0, 0.0, -1.0), (2.0, 1.0, 1.0)),  # a at the limit
    ((0.0, 0.5, 1.0), (3.0, 0.5, -1.0), (1.0, 1.0, 2.0)),  # v0 + a0^2/2j == vmax
    ((0.0, 0.0, 0.0), (1e-9, 0.0, 0.0), (1.0, 1.0, 1.0)),  # tiny move
    ((0.0, 0.0, 0.0), (1e4, 0.0, 0.0), (1.0, 1.0, 1.0)),  # long move
    ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1e6, 1e6, 1e6)),  # high limits
    ((0.0, -0.3, 0.2), (-2.0, 0.3, -0.4), (0.5, 0.6, 0.7)),
    ((3.0, 0.0, 0.0), (-3.0, 0.0, 0.0), (2.0, 3.0, 5.0)),  # negative move
    ((0.0, 0.0, 0.0), (0.0, 0.7, 0.0), (1.0, 1.0, 1.0)),  # velocity change only
    ((0.0, 0.2, 0.0), (0.0, 0.0, 0.5), (1.0, 1.0, 1.0)),
]


@pytest.mark.parametrize("st,tg,lim", EDGE)
def test_edge_vs_ruckig(st, tg, lim):
    p = sts.plan3(*st, *tg, *lim)
    tr = ruckig_duration([st], [tg], [lim])
    assert abs(p.duration - tr) <= 1e-9 * max(tr, 1e-12), (p.duration, tr)
    _assert_exact(*check_profile(p, st, tg, lim))


def test_high_limit_set():
    """Ruckig's high-limit distribution with boundary states up to the limits' scale."""
    rng = np.random.default_rng(7)
    for _ in range(max(50, N_RANDOM // 3)):
        st, tg, lim = random_case(rng, high=True, inside=True, dyn=200.0, pos=100.0)
        tr = ruckig_duration([st], [tg], [lim])
        if tr is None:
            continue
        p = sts.plan3(*st, *tg, *lim)
        assert abs(p.duration - tr) <= 1e-9 * tr, (st, tg, lim)
        ef, es, ex = check_profile(p, st, tg, lim, n_dense=300)
        assert ef[0] <= 1e-8 and ef[1] <= 1e-8 and ef[2] <= 1e-9 * lim[1] and ex <= 1e-12


def test_rest_to_rest_agrees_with_the_closed_form():
    """The state-to-state solver at rest boundaries gives the paper's 3rd-order duration."""
    rng = np.random.default_rng(8)
    for _ in range(100):
        q1 = rng.normal(0, 4)
        lim = tuple(10 ** rng.uniform(-2, 2, 3))
        t_closed = sp.plan_axis(0.0, q1, *lim).duration
        assert sts.plan3(0.0, 0.0, 0.0, q1, 0.0, 0.0, *lim).duration == pytest.approx(
            t_closed, rel=1e-12)


def test_brake_marker():
    tg, lim = (1.0, 0.0, 0.0), (1.0, 2.0, 4.0)
    for st in ((0.0, 2.0, 0.0), (0.0, 0.0, 3.0), (0.0, 0.9, 1.9)):  # v, a, overshoot
        p = plan(st, tg, lim)
        assert p.n_brake >= 1 and p.is_brake[0] and not p.is_brake[-1]
        assert 0.0 < p.brake_duration < p.duration
        tr = ruckig_duration([st], [tg], [lim])
        assert abs(p.duration - tr) <= 1e-9 * tr
        ef, es, ex = check_profile(p, st, tg, lim)
        assert ex <= 1e-12 and max(ef) <= 1e-10


@pytest.mark.parametrize("seed", range(3))
def test_independent_lp_oracle(seed):
    """Independent of Ruckig: no piecewise-constant-jerk LP plan (150 steps) is faster than
    the time-optimal profile (to the LP's resolution), and the LP gets close to it."""
    rng = np.random.default_rng(300 + seed)
    st, tg, lim = random_case(rng)
    p = sts.plan3(*st, *tg, *lim)
    t_lp = _lp_min_duration(st, tg, lim, p.duration * 1.05, steps=150)
    assert p.duration * (1 - 2e-3) <= t_lp <= p.duration * 1.03


# -- the profile object --
def test_representation_and_evaluate():
    p = sp.plan_axis(1000.0, 1003.0, 1.5, 2.0, 3.0, v0=0.3, a0=-0.2, v1=-0.1, a1=0.2)
    assert isinstance(p, sp.StateProfile) and p.order == 3
    kk = len(p.u)
    assert p.t[0] == 0.0 and len(p.t) == kk + 1 and np.all(np.diff(p.t) > 0)
    assert np.array_equal(p.knots, p.t) and p.duration == p.t[-1]
    for k in range(kk):  # knot states: the exact integration of the previous segment
        q, v, a = _integ(p.t[k + 1] - p.t[k], p.q[k], p.v[k], p.a[k], p.u[k])
        assert abs(q - p.q[k + 1]) <= 1e-9 and abs(v - p.v[k + 1]) <= 1e-10
        assert abs(a - p.a[k + 1]) <= 1e-10
    ts = np.linspace(-1.0, p.duration + 2.0, 1001)
    q, v, a, j, s = p.evaluate(ts)
    assert q.shape == ts.shape and np.all(s == 0.0)
    after, before = ts >= p.duration, ts < 0
    assert np.all(q[after] == 1003.0) and np.all(v[after] == -0.1) and np.all(a[after] == 0.2)
    assert np.all(j[after] == 0.0)
    assert np.all(q[before] == 1000.0) and np.all(v[before] == 0.3) and np.all(j[before] == 0)
    for t in ts[::97]:  # scalar evaluation agrees; state() is the same as floats
        k = np.searchsorted(ts, t)
        qs, vs, as_, js, _ = p.evaluate(float(t))
        assert qs.shape == () and qs == q[k] and vs == v[k]
        assert p.state(float(t)) == (q[k], v[k], a[k], j[k])
    assert p.evaluate(ts.reshape(7, -1)[:, :143])[0].shape == (7, 143)
    for k in range(1, len(p.t) - 1):  # continuity at the knots
        left, right = p.evaluate(np.nextafter(p.t[k], -np.inf)), p.evaluate(p.t[k])
        assert abs(left[0] - right[0]) < 1e-9 and abs(left[1] - right[1]) < 1e-12
    with pytest.raises(sp.InvalidInputError):
        p.evaluate(math.nan)
    with pytest.raises(ValueError):
        p.t[0] = 1.0  # read-only


def test_replan_from_state():
    """Re-planning from ``state(t)`` of either profile kind continues the motion."""
    for first in (sp.plan_axis(0.0, 2.0, 1.0, 1.0, 1.0),
                  sp.plan_axis(0.0, 2.0, 1.0, 1.0, 1.0, v0=0.4, a1=0.3)):
        t = 0.4 * first.duration
        q, v, a, j = first.state(t)
        assert all(isinstance(x, float) for x in (q, v, a, j))
        second = sp.plan_axis(q, -1.0, 1.0, 1.0, 1.0, v0=v, a0=a, j0=j)
        assert second.state(0.0)[:3] == (q, v, a)
        ref = ruckig_duration([(q, v, a)], [(-1.0, 0.0, 0.0)], [(1.0, 1.0, 1.0)])
        assert second.duration == pytest.approx(ref, rel=1e-9)
    q, v, a, j = first.state(np.array([0.0, 1.0]))
    assert q.shape == (2,)


def test_dispatch_and_fast_path():
    rest = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0)
    assert type(rest) is AxisProfile
    same = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, v0=0.0, a0=np.float64(0.0), v1=0.0, a1=-0.0)
    assert type(same) is AxisProfile and same == rest
    assert sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, j0=0.5) == rest  # the jerk steps at order 3
    r4 = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 20.0)
    assert sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 20.0, v0=0.0) == r4
    p = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, v0=0.2)
    ref = sts.plan3(0.0, 0.2, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0)
    assert np.array_equal(p.t, ref.t) and np.array_equal(p.q, ref.q)
    # a rest-to-rest move of a given duration
    p = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, duration=2 * rest.duration)
    assert isinstance(p, sp.StateProfile) and p.duration == pytest.approx(2 * rest.duration)
    p4 = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 20.0, v0=0.2, j0=0.3)
    assert p4.order == 4 and p4.state(0.0) == (0.0, 0.2, 0.0, 0.3)


@pytest.mark.parametrize("kw,argument", [
    (dict(vmax=0.0), "vmax"), (dict(amax=-1.0), "amax"), (dict(jmax=math.nan), "jmax"),
    (dict(v1=2.0), "v1"), (dict(a1=2.0), "a1"), (dict(v1=0.9, a1=-0.9, jmax=0.1), "a1"),
    (dict(v0=math.inf), "v0"), (dict(a0="1"), "a0"), (dict(v1=True), "v1"),
    (dict(q1=math.nan, v0=0.1), "q1"), (dict(duration=math.nan), "duration"),
])
def test_invalid_inputs(kw, argument):
    args = dict(q0=0.0, q1=1.0, vmax=1.0, amax=1.0, jmax=1.0)
    args.update(kw)
    boundary = {k: args.pop(k) for k in ("v0", "a0", "v1", "a1", "duration") if k in args}
    boundary.setdefault("v0", 0.1)
    with pytest.raises(sp.InvalidInputError) as ei:
        sp.plan_axis(args["q0"], args["q1"], args["vmax"], args["amax"], args["jmax"],
                     **boundary)
    assert ei.value.argument == argument


@pytest.mark.parametrize("kw,argument", [
    (dict(duration=3.0), "duration"), (dict(v1=1.5), "v1"), (dict(a1=-1.5), "a1"),
    (dict(v1=0.5, smax=-1.0), "smax"), (dict(j0=math.nan), "j0"),
])
def test_order4_typed_errors(kw, argument):
    """A duration below the minimum is a BlockedDurationError naming it; bad input is typed."""
    smax = kw.pop("smax", 10.0)
    with pytest.raises(sp.InvalidInputError) as ei:
        sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, smax, v0=0.1, **kw)
    assert ei.value.argument == argument
    if argument == "duration":
        t_min = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, smax, v0=0.1).duration
        assert isinstance(ei.value, sp.BlockedDurationError)
        assert ei.value.t_min == t_min and ei.value.interval == (0.0, t_min)


# -- blocked intervals and fixed durations --
BLOCKED = ((0.6469383074518499, -1.2851040106222216, -0.04872380878692045),
           (-0.31770684435370156, 0.0, 0.9951825357518445),
           (10.006010064972676, 5.54723938771707, 2.7996973027085623))


def test_known_blocked_case():
    st, tg, lim = BLOCKED
    b = sts.block3(*st, *tg, *lim)
    assert len(b.blocked) == 1
    iv = b.blocked[0]
    assert b.t_min < iv.left < iv.right
    for t, expect in ((0.5 * (b.t_min + iv.left), None), (0.5 * (iv.left + iv.right), iv.right),
                      (iv.right * 1.01, None)):
        rk = ruckig_duration([st], [tg], [lim], minimum_duration=t)
        assert abs(rk - (t if expect is None else expect)) <= 1e-9 * rk
    t = 0.5 * (iv.left + iv.right)
    with pytest.raises(sp.BlockedDurationError) as ei:
        plan(st, tg, lim, duration=t)
    e = ei.value
    assert isinstance(e, sp.InvalidInputError) and isinstance(e, ValueError)
    assert e.argument == "duration" and e.duration == t
    assert e.t_min == b.t_min and e.interval == (iv.left, iv.right)
    assert e.blocked == ((iv.left, iv.right),)
    assert repr(iv.left) in str(e) and repr(iv.right) in str(e) and repr(b.t_min) in str(e)
    with pytest.raises(sp.BlockedDurationError) as ei:
        plan(st, tg, lim, duration=0.5 * b.t_min)
    assert ei.value.interval == (0.0, b.t_min) and "minimum" in str(ei.value)
    for t in (0.5 * (b.t_min + iv.left), iv.right, iv.right * 1.2, b.t_min):
        p = plan(st, tg, lim, duration=t)
        assert abs(p.duration - t) <= 1e-12 * t
        _assert_exact(*check_profile(p, st, tg, lim))


@pytest.mark.parametrize("seed,high,inside,dyn,pos", [(11, False, True, 0.8, 4.0),
                                                      (12, False, False, 2.0, 0.5),
                                                      (13, "small", False, 1.0, 1.0)])
def test_blocked_intervals_vs_ruckig(seed, high, inside, dyn, pos):
    """Ruckig with minimum_duration = T returns T if reachable, else the blocked interval's
    right end: compared with ours inside / around every interval and at random durations."""
    rng = np.random.default_rng(seed)
    n_blocked = 0
    for _ in range(N_RANDOM):
        st, tg, lim = random_case(rng, high=high, inside=inside, dyn=dyn, pos=pos)
        b = sts.block3(*st, *tg, *lim)
        durations = [b.t_min * (1 + rng.uniform(0, 2))]
        for iv in b.blocked:
            n_blocked += 1
            durations += [iv.left + (iv.right - iv.left) * f for f in (0.01, 0.5, 0.99)]
            durations += [iv.left * (1 - 1e-7), iv.right * (1 + 1e-7)]
        for t in durations:
            iv = b.interval_of(t)
            mine = t if iv is None else iv[1]
            rk = ruckig_duration([st], [tg], [lim], minimum_duration=t)
            if rk is not None:
                assert abs(rk - mine) <= 1e-9 * mine, (st, tg, lim, t, mine, rk, b)
    print("cases with a blocked interval:", n_blocked)


@pytest.mark.parametrize("seed,high,inside", [(21, False, True), (22, True, True),
                                              (23, False, False)])
def test_fixed_duration(seed, high, inside):
    """Given reachable durations: exact duration, target reached, limits held; a duration no
    family covers is a typed error (at most 1 % here; 0 in the prototype's 24 000 cases)."""
    rng = np.random.default_rng(seed)
    ok = fail = 0
    for _ in range(max(50, N_RANDOM // 5)):
        st, tg, lim = random_case(rng, high=high, inside=inside)
        b = sts.block3(*st, *tg, *lim)
        for f in (1e-6, 1e-3, 0.05, 0.3, 1.0, 3.0):
            t = b.t_min * (1 + f)
            if b.is_blocked(t):
                continue
            try:
                p = plan(st, tg, lim, duration=t)
            except sp.InvalidInputError as e:
                assert e.argument == "duration" and "not covered" in str(e)
                fail += 1
                continue
            ok += 1
            assert abs(p.duration - t) <= 1e-12 * t
            _assert_exact(*check_profile(p, st, tg, lim, n_dense=300))
    print("fixed duration: planned", ok, "not covered", fail)
    assert fail <= 0.01 * (ok + fail)


def test_fixed_duration_edge_cases():
    cases = [((0, 0, 0), (0, 0, 0), (1, 1, 1)), ((0, 0.5, 0), (0, 0.5, 0), (1, 1, 1)),
             ((0, 0, 0), (1, 0, 0), (1, 1, 1)), ((0, 1, 0), (5, 1, 0), (1, 1, 1)),
             ((0, 0, 0), (0, 0.7, 0), (1, 1, 1)), ((0, 0.2, 0), (0, 0, 0.5), (1, 1, 1)),
             ((0, 2, 0), (1, 0, 0), (1, 2, 4)), ((0, 0, 3), (1, 0, 0), (1, 2, 4))]
    for st, tg, lim in cases:
        b = sts.block3(*st, *tg, *lim)
        for t in (b.t_min, b.t_min * 1.0001, b.t_min + 1, b.t_min * 10 + 1, 1e4):
            if b.is_blocked(t) or t == 0.0:
                continue
            p = plan(st, tg, lim, duration=t)
            assert abs(p.duration - t) <= 1e-12 * max(t, 1.0)
            ef, es, ex = check_profile(p, st, tg, lim)
            assert max(ef) <= 1e-8 and ex <= 1e-12, (st, tg, t, p.kind, ef, ex)


# -- n joints --
@pytest.mark.parametrize("ndof,seed,high,inside", [(3, 31, False, True), (3, 32, False, False),
                                                   (6, 33, False, True), (6, 34, True, False),
                                                   (6, 35, "small", False)])
def test_sync_vs_ruckig(ndof, seed, high, inside):
    rng = np.random.default_rng(seed)
    n = max(50, N_RANDOM // 5)
    fails = 0
    for _ in range(n):
        cases = [random_case(rng, high=high, inside=inside) for _ in range(ndof)]
        st, tg, lim = ([c[i] for c in cases] for i in range(3))
        tr = ruckig_duration(st, tg, lim)
        if tr is None:
            continue
        blocks = [sts.block3(*st[k], *tg[k], *lim[k]) for k in range(ndof)]
        mins = [b.t_min for b in blocks]
        t_sync = sy.earliest_outside(max(mins), [[(i.left, i.right) for i in b.blocked]
                                                 for b in blocks], mins)
        assert abs(t_sync - tr) <= 1e-9 * tr, (st, tg, lim, t_sync, tr)
        cols = [np.array([x[i] for x in st]) for i in range(3)]
        tcols = [np.array([x[i] for x in tg]) for i in range(3)]
        lcols = [np.array([x[i] for x in lim]) for i in range(3)]
        try:
            traj = sp.plan_joints(cols[0], tcols[0], *lcols, v0=cols[1], a0=cols[2],
                                  v1=tcols[1], a1=tcols[2])
        except sp.InvalidInputError as e:
            assert "not covered" in str(e)
            fails += 1
            continue
        assert traj.duration == t_sync and traj.sync == "time"
        for k in range(ndof):
            assert abs(traj.axes[k].duration - t_sync) <= 1e-12 * t_sync
            _assert_exact(*check_profile(traj.axes[k], st[k], tg[k], lim[k], n_dense=200))
    print("sync plans not covered by the fixed-duration families:", fails, "of", n)
    assert fails <= 0.02 * n


def test_plan_joints_object_and_modes():
    q0, q1 = [0.0, 0.5, -1.0], [1.0, 2.0, -1.0]
    traj = sp.plan_joints(q0, q1, 1.0, [1.0, 2.0, 1.0], 2.0, v0=[0.5, 0.0, -0.2], a1=0.1)
    assert isinstance(traj, sp.StateTrajectory) and traj.n == 3 and traj.order == 3
    ts = np.linspace(-0.5, traj.duration + 0.5, 333)
    out = traj.evaluate(ts)
    assert len(out) == 5 and all(x.shape == (333, 3) for x in out)
    for k, ax in enumerate(traj.axes):
        assert np.array_equal(out[1][:, k], ax.evaluate(ts)[1])
    assert traj.evaluate(0.3)[0].shape == (3,)
    smp = traj.sample(0.01)
    assert isinstance(smp, sp.Samples) and smp.t[0] == 0.0 and smp.t[-1] == traj.duration
    assert smp.q.shape == (len(smp.t), 3)
    assert np.allclose(smp.q[-1], q1, rtol=0, atol=1e-12) and np.allclose(smp.a[-1], 0.1)
    assert traj.state(0.0)[1].tolist() == [0.5, 0.0, -0.2]
    assert traj.q0 == tuple(q0) and traj.q1 == tuple(q1)
    # phase sync is not possible between general states: time sync, and it says so
    ph = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, sync="phase", v0=0.2)
    assert ph.sync == "time (phase not possible)"
    assert ph.duration == sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, v0=0.2).duration
    none = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, sync="none", v0=0.2)
    assert none.sync == "none" and none.duration == max(a.duration for a in none.axes)
    fixed = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, v0=0.2, duration=10.0)
    assert fixed.duration == 10.0 and all(a.duration == pytest.approx(10.0) for a in fixed.axes)
    four = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, 20.0, sync="none", v0=0.2, j0=0.1)
    assert four.order == 4 and four.evaluate(0.0)[3].tolist() == [0.1, 0.1, 0.1]


@pytest.mark.parametrize("smax", [None, 200.0])
def test_phase_sync_keeps_the_line(smax):
    """Boundary vectors parallel to q1 - q0: sync="phase" moves on the straight line (every
    sample within 1e-12 of it), each joint within its limits (1e-12 relative), exact ends, no
    faster than time sync (the earliest common duration of independent profiles); a re-plan
    from the middle of a phase-synchronised move keeps the line; a state off the line falls
    back to time sync and says so."""
    q0, q1 = np.array([0.0, 1.0, 2.0]), np.array([1.0, -1.0, 2.5])
    d = q1 - q0
    lim = ([1.0, 2.0, 1.5], [2.0, 3.0, 2.0], [10.0, 20.0, 15.0])
    kw = dict(v0=0.3 * d, a0=-0.2 * d, v1=0.1 * d)
    ph = sp.plan_joints(q0, q1, *lim, smax, sync="phase", **kw)
    tm = sp.plan_joints(q0, q1, *lim, smax, **kw)
    assert ph.sync == "phase" and ph.duration >= tm.duration * (1 - 1e-12)
    ts = np.linspace(0.0, ph.duration, 2001)
    q, v, a, j, _ = ph.evaluate(ts)
    u = (q - q0) @ d / (d @ d)
    assert np.abs(q - q0 - np.outer(u, d)).max() <= 1e-12
    for k in range(3):
        assert np.abs(v[:, k]).max() <= lim[0][k] * (1 + 1e-12)
        assert np.abs(a[:, k]).max() <= lim[1][k] * (1 + 1e-12)
    assert np.array_equal(ph.state(0.0)[1], kw["v0"])
    assert np.abs(ph.state(ph.duration)[0] - q1).max() == 0.0
    qm, vm, am, jm = ph.state(0.4 * ph.duration)
    re = sp.plan_joints(qm, q1, *lim, smax, sync="phase", v0=vm, a0=am, j0=jm, v1=kw["v1"])
    assert re.sync == "phase"
    off = sp.plan_joints(q0, q1, *lim, smax, sync="phase", v0=[0.3, 0.0, 0.0])
    assert off.sync == "time (phase not possible)"


def test_plan_joints_rest_to_rest_unchanged():
    args = ([0.0, 0.5, -1.0], [1.0, 2.0, -1.0], 1.0, 1.5, 2.0)
    for smax in (None, 30.0):
        for sync in ("time", "phase", "none"):
            ref = sp.plan_joints(*args, smax, sync)
            again = sp.plan_joints(*args, smax, sync, v0=0.0, a0=[0, 0, 0], v1=np.zeros(3),
                                   a1=0.0)
            assert type(ref) is sp.JointTrajectory and type(again) is sp.JointTrajectory
            assert again == ref


def test_plan_joints_errors():
    q0, q1 = [0.0, 0.0, 0.0], [1.0, 2.0, -1.0]
    with pytest.raises(sp.InvalidInputError) as ei:
        sp.plan_joints(q0, q1, 1.0, 1.0, 1.0, v1=[0.0, 2.0, 0.0])
    assert ei.value.argument == "v1" and ei.value.index == 1
    with pytest.raises(sp.InvalidInputError) as ei:
        sp.plan_joints(q0, q1, 1.0, 1.0, 1.0, v0=[0.1, 0.2])
    assert ei.value.argument == "v0"
    for smax in (None, 10.0):  # below the minimum: the joint with the largest one is named
        with pytest.raises(sp.BlockedDurationError) as ei:
            sp.plan_joints(q0, q1, 1.0, 1.0, 1.0, smax, v0=0.1, duration=1.0)
        t1 = sp.plan_axis(0.0, 2.0, 1.0, 1.0, 1.0, smax, v0=0.1).duration
        assert ei.value.argument == "duration" and ei.value.index == 1
        assert ei.value.t_min == pytest.approx(t1, rel=1e-12)
    st, tg, lim = BLOCKED
    b = sts.block3(*st, *tg, *lim)
    t = 0.5 * (b.blocked[0].left + b.blocked[0].right)
    with pytest.raises(sp.BlockedDurationError) as ei:
        sp.plan_joints([0.0, st[0]], [0.1, tg[0]], [10.0, lim[0]], [10.0, lim[1]],
                       [10.0, lim[2]], v0=[0.0, st[1]], a0=[0.0, st[2]], a1=[0.0, tg[2]],
                       duration=t)
    assert ei.value.index == 1 and ei.value.interval == (b.blocked[0].left, b.blocked[0].right)


# -- 4th order vs the LP oracle --
def _lp_feasible(t, x0, x1, lims, steps):
    """A piecewise-constant highest derivative (len(x0) = 3: jerk, 4: snap) on ``steps`` equal
    steps reaching x1 from x0 in t, every limit held at the grid points (HiGHS)."""
    from scipy.optimize import linprog

    m = len(x0)
    h = t / steps
    a_mat = np.array([[h**(c - r) / math.factorial(c - r) if c >= r else 0.0
                       for c in range(m)] for r in range(m)])
    b_vec = np.array([h**(m - r) / math.factorial(m - r) for r in range(m)])
    powers = [np.eye(m)]
    for _ in range(steps):
        powers.append(a_mat @ powers[-1])
    ab = [powers[k] @ b_vec for k in range(steps)]
    rows, rhs = [], []
    for k in range(1, steps + 1):
        mk = np.zeros((m, steps))
        for i in range(k):
            mk[:, i] = ab[k - 1 - i]
        free = powers[k] @ x0
        if k == steps:
            a_eq, b_eq = mk, x1 - free
            break
        for comp in range(1, m):
            rows += [mk[comp], -mk[comp]]
            rhs += [lims[comp - 1] - free[comp], lims[comp - 1] + free[comp]]
    res = linprog(np.zeros(steps), A_ub=np.array(rows), b_ub=np.array(rhs), A_eq=a_eq,
                  b_eq=b_eq, bounds=[(-lims[m - 1], lims[m - 1])] * steps, method="highs")
    return res.status == 0


def _lp_min_duration(x0, x1, lims, t_hi, steps=120):
    """Smallest feasible t (bisection to ~1e-4 relative; ``t_hi`` enlarged until feasible)."""
    x0, x1 = np.asarray(x0, float), np.asarray(x1, float)
    for _ in range(10):
        if _lp_feasible(t_hi, x0, x1, lims, steps):
            break
        t_hi *= 1.25
    else:
        return None
    lo = 0.0
    for _ in range(30):
        mid = 0.5 * (lo + t_hi)
        if _lp_feasible(mid, x0, x1, lims, steps):
            t_hi = mid
        else:
            lo = mid
        if t_hi - lo < 1e-4 * t_hi:
            break
    return t_hi


def _check4(p, start, target, lims, n=4000):
    vmax, amax, jmax, smax = lims
    ts = np.concatenate([np.linspace(0, p.duration, n), p.t])
    _, v, a, j, s = p.evaluate(ts)
    ex = max(np.abs(v).max() / vmax, np.abs(a).max() / amax, np.abs(j).max() / jmax,
             np.abs(s).max() / smax, np.abs(p.u).max() / smax) - 1
    k = len(p.u) - 1  # the final state from the last knot's polynomial, not the held target
    h = p.t[k + 1] - p.t[k]
    end = (p.q[k] + h * (p.v[k] + h * (p.a[k] / 2 + h * (p.j[k] / 6 + h * p.u[k] / 24))),
           p.v[k] + h * (p.a[k] + h * (p.j[k] / 2 + h * p.u[k] / 6)),
           p.a[k] + h * (p.j[k] + h * p.u[k] / 2), p.j[k] + h * p.u[k])
    ef = max(abs(x - y) for x, y in zip(end, (*target[:3], 0.0), strict=True))
    es = max(abs(x - y) for x, y in zip(p.state(0.0), start, strict=True))
    # C3: each segment's polynomial ends in the next knot's (q, v, a, j)
    h, t0 = np.diff(p.t)[:-1], slice(0, len(p.u) - 1)
    q, v, a, j, u = p.q[t0], p.v[t0], p.a[t0], p.j[t0], p.u[:-1]
    ends = (q + h * (v + h * (a / 2 + h * (j / 6 + h * u / 24))), v + h * (a + h * (j / 2 + h * u
            / 6)), a + h * (j + h * u / 2), j + h * u)
    nxt = (p.q[1:-1], p.v[1:-1], p.a[1:-1], p.j[1:-1])
    scale = (max(1.0, float(np.abs(p.q).max())), vmax, amax, jmax)
    gap = max([0.0] + [float(np.abs(e - x).max()) / sc for e, x, sc in zip(ends, nxt, scale,
                                                                           strict=True)])
    assert gap <= 1e-9, f"C3: a knot state differs from its segment's end by {gap:.2e}"
    return ex, ef, es


def _random4(rng, snap_range):
    while True:
        vmax, amax, jmax = rng.uniform(0.5, 2.0, 3)
        smax = jmax * 10 ** rng.uniform(*snap_range)
        v0, v1 = rng.uniform(-0.6, 0.6, 2) * vmax
        a0, a1 = rng.uniform(-0.6, 0.6, 2) * amax
        j0 = rng.uniform(-0.6, 0.6) * jmax
        q0, q1 = rng.normal(0, 1.5, 2)
        try:
            p = sp.plan_axis(q0, q1, vmax, amax, jmax, smax, v0=v0, a0=a0, j0=j0, v1=v1,
                             a1=a1)
        except sp.InvalidInputError:
            continue
        return (q0, v0, a0, j0), (q1, v1, a1, 0.0), (vmax, amax, jmax, smax), p


def test_order4_rest_to_rest_vs_lp():
    lims = (1.0, 1.0, 1.0, 10.0)
    p = sts.plan4(0, 0, 0, 0, 1, 0, 0, *lims)
    t_lp = _lp_min_duration([0, 0, 0, 0], [1, 0, 0, 0], lims, p.duration, steps=150)
    assert p.duration <= 1.10 * t_lp
    # plan4 (jerk ramped from +jmax straight to -jmax) is faster than the paper's closed-form
    # 15-segment profile (which passes through j = 0 between the acceleration and the
    # deceleration phase) and within the LP's resolution (~0.5 %) of the optimum; plan_axis
    # keeps returning the closed form for rest-to-rest moves (unchanged results).
    closed = sp.plan_axis(0, 1, *lims).duration
    assert 0.995 * t_lp <= p.duration < closed
    ex, ef, es = _check4(p, (0, 0, 0, 0), (1, 0, 0), lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12


@pytest.mark.parametrize("seed", range(24 if SLOW else 8))
def test_order4_moderate_snap_vs_lp(seed):
    """Moderate snap limits (smax = jmax * 10^U(0.7, 2) /s): within 10 % of the LP optimum."""
    rng = np.random.default_rng(100 + seed)
    st, tg, lims, p = _random4(rng, (0.7, 2.0))
    ex, ef, es = _check4(p, st, tg, lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (ex, ef, es)
    t_lp = _lp_min_duration(st, tg, lims, p.duration, steps=120)
    ratio = p.duration / t_lp
    print(f"seed {seed}: T4 / T_LP = {ratio:.4f}")
    assert ratio <= 1.10


@pytest.mark.parametrize("seed", range(6 if SLOW else 3))
def test_order4_snap_dominated_vs_lp(seed):
    """Snap-dominated moves (smax ~ jmax per second; the bang-bang construction with limit
    plateaus): feasible, exact, within 10 % of the LP optimum (measured max 1.02)."""
    rng = np.random.default_rng(200 + seed)
    st, tg, lims, p = _random4(rng, (-0.5, 0.3))
    ex, ef, es = _check4(p, st, tg, lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12
    ratio = p.duration / _lp_min_duration(st, tg, lims, p.duration, steps=100)
    print(f"snap-dominated seed {seed}: T4 / T_LP = {ratio:.4f}")
    assert ratio <= 1.10


@pytest.mark.parametrize(("seed", "snap_range", "index", "before"), [
    (32, (0.3, 2.0), 22, 1.118), (32, (0.3, 2.0), 24, 1.147),
    (103, (0.3, 2.0), 15, 1.756), (111, (-0.5, 0.3), 12, 1.170), (122, (-1.0, 3.0), 4, 1.256),
    (153, (-0.5, 0.3), 13, 1.144), (177, (-0.5, 0.3), 2, 1.254), (185, (-1.0, 3.0), 8, 1.324),
    (247, (0.3, 2.0), 3, 1.385), (279, (-0.5, 0.3), 4, 1.106), (318, (-0.5, 0.3), 18, 1.102),
    (289, (0.3, 2.0), 4, 1.0997), (438, (-0.5, 0.3), 17, 1.107)])
def test_order4_structure_vs_lp(seed, snap_range, index, before):
    """Moves where bang-bang with the greedy active set misses the optimum's structure (found
    in LP sweeps; ``before``: the ratio to the LP bound before the fix). 32/22, 32/24 (from
    ``benchmarks/lp_ratio4.py``): no bang-bang plan converges; the LP's snap sequence shows
    the 3rd-order optimum's jerk plateaus ramped one order up with a free snap arc first,
    which ``_ramped_solve`` builds. 103/15: bang-bang holds the limits but by a detour
    through a velocity touch; the ramped structure is at the LP bound. 111/12: the velocity
    touch belongs on the snap arc after a jerk plateau, not inside it; 122/4 (snap-dominated,
    pure bang-bang): at the end of the + arc before the one where bang-bang exceeds vmax (both
    active-set options); 153/13: the option that holds at once (a touch inside a j plateau)
    is a detour, the search goes on from the shorter one that does not yet; 177/2: the largest
    excess (j) is not the one the optimum holds (a v touch removes it), the active set also
    starts from the other components; 185/8: the optimum does not reach the plateau of a 3rd-
    order phase longer than its ramp (ramped variants with one phase unreached); 247/3: nor
    the 3rd order's short first jerk step (a variant without it); 279/4, 318/18 (from
    ``--sweep 260 330``): the path from the largest excess (j) holds the limits, but 11 % and
    10 % above the one from the v excess (a touch on the arc after the excess): the shortest
    path over all components is kept; 289/4 (the sweep's worst, 1.0997), 438/17 (seeds 400-459):
    v nears vmax inside a j plateau, where the LP optimum dips the jerk and touches vmax at the
    dip's lowest point (the option of a touch inside the plateau needed an arc elsewhere).
    Measured now: 1.000 in all thirteen (LP, 150 steps; its resolution is ~0.5 %)."""
    rng = np.random.default_rng(seed)
    for _ in range(index + 1):
        st, tg, lims, p = _random4(rng, snap_range)
    assert p.n_brake == 0
    ex, ef, es = _check4(p, st, tg, lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (ex, ef, es)
    ratio = p.duration / _lp_min_duration(st, tg, lims, p.duration, steps=150)
    assert ratio <= 1.01, (ratio, before)


def test_order4_smax_to_infinity():
    st, tg, lim = (0.0, 0.2, 0.3), (2.0, -0.3, 0.1), (1.0, 1.0, 1.0)
    t3 = sts.plan3(*st, *tg, *lim).duration
    prev = math.inf
    for smax in (1e2, 1e4, 1e6):
        t4 = sp.plan_axis(st[0], tg[0], *lim, smax, v0=st[1], a0=st[2], v1=tg[1],
                          a1=tg[2]).duration
        assert t3 - 1e-12 <= t4 <= t3 + 3 * lim[2] / smax + 1e-9
        assert t4 <= prev + 1e-12
        prev = t4
    # smax 1e9 x jmax over 4 s: the knots' absolute times (rounded by 4 s x 2.2e-16) would
    # make jerk jumps of 1e9 x 9e-16 = 9e-7 jmax at segment ends, beyond the 1e-9 the limits
    # are held to: a typed error naming smax and the largest it allows
    with pytest.raises(sp.InvalidInputError, match="too long for double precision") as info:
        sp.plan_axis(st[0], tg[0], *lim, 1e9, v0=st[1], a0=st[2], v1=tg[1], a1=tg[2])
    assert info.value.argument == "smax"


def _check4_after_brake(p, start, target, lims, n=3000):
    """_check4 with the limits v, a, j measured from the end of the brake on (the snap, the
    control, always); after the brake a velocity still beyond vmax may only shrink."""
    vmax, amax, jmax, smax = lims
    tb = p.brake_duration
    ts = np.concatenate([np.linspace(tb, p.duration, n), p.t[p.n_brake:]])
    _, v, a, j, s = p.evaluate(np.sort(ts))
    over = np.abs(v) > vmax * (1 + 1e-9)
    if over.any():  # only at the start of the remainder, shrinking
        k = int(np.argmin(over))
        assert not over[k:].any() and np.all(np.diff(np.abs(v[: k + 1])) <= 1e-12 * vmax)
    ex = max(np.abs(a).max() / amax, np.abs(j).max() / jmax, np.abs(p.u).max() / smax,
             np.abs(p.evaluate(np.linspace(0, p.duration, n))[4]).max() / smax) - 1
    _, ef, es = _check4(p, start, target, (math.inf, math.inf, math.inf, smax), n=10)
    return ex, ef, es


@pytest.mark.parametrize("seed", range(8 if SLOW else 3))
def test_order4_fixed_duration(seed):
    """4th order, a given duration: exactly T (1e-12), limits (1e-9), exact end (1e-9) — or a
    BlockedDurationError whose interval holds T. Measured: 0 of 200 durations (1+1e-6 ... 3
    times the minimum, 40 random cases) blocked; asserted <= 10 %."""
    rng = np.random.default_rng(300 + seed)
    blocked = total = 0
    for _ in range(4):
        st, tg, lims, p = _random4(rng, (-0.5, 2.0))
        for f in (1.0 + 1e-6, 1.05, 1.5, 3.0):
            T = p.duration * f
            total += 1
            try:
                pd = sp.plan_axis(st[0], tg[0], *lims, v0=st[1], a0=st[2], j0=st[3], v1=tg[1],
                                  a1=tg[2], duration=T)
            except sp.BlockedDurationError as e:
                blocked += 1
                assert e.interval[0] < T < e.interval[1] and e.t_min == p.duration
                continue
            assert abs(pd.duration - T) <= 1e-12 * T
            ex, ef, es = (_check4_after_brake if pd.n_brake else _check4)(pd, st, tg, lims)
            assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (f, ex, ef, es, pd.kind)
    assert blocked <= 0.1 * total


@pytest.mark.parametrize("ndof,seed", [(3, 0), (6, 1)] + ([(3, 2), (6, 3)] if SLOW else []))
def test_order4_time_sync(ndof, seed):
    """4th-order time sync: every joint ends at the common duration, which is at least each
    joint's minimum, limits held, end exact; and it is within 10 % of the LP lower bound (the
    largest of the joints' LP minimum durations; measured: equal to the largest minimum)."""
    rng = np.random.default_rng(400 + seed)
    cases = [_random4(rng, (-0.5, 2.0)) for _ in range(ndof)]
    st, tg, lims, own = (list(x) for x in zip(*cases, strict=True))
    col = [np.array(x) for x in zip(*lims, strict=True)]
    traj = sp.plan_joints([s[0] for s in st], [t[0] for t in tg], *col,
                          v0=[s[1] for s in st], a0=[s[2] for s in st], j0=[s[3] for s in st],
                          v1=[t[1] for t in tg], a1=[t[2] for t in tg])
    assert traj.order == 4 and traj.sync == "time"
    assert traj.duration >= max(p.duration for p in own) - 1e-12
    for k, p in enumerate(traj.axes):
        assert abs(p.duration - traj.duration) <= 1e-12 * traj.duration
        ex, ef, es = (_check4_after_brake if p.n_brake else _check4)(p, st[k], tg[k], lims[k])
        assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (k, ex, ef, es)
    k = int(np.argmax([p.duration for p in own]))
    if own[k].n_brake == 0:  # (the LP holds the limits from t = 0: no brake)
        t_lp = _lp_min_duration(st[k], tg[k], lims[k], own[k].duration, steps=100)
        assert traj.duration <= 1.10 * t_lp


def test_order4_lazy_sync_is_the_full_search():
    """The 4th-order time sync solves only the joints that can set the duration
    (``synchronize.time_sync``: the others take it from a moving average, no search).
    Reference: the candidate search over every joint fully solved
    (``synchronize.candidate_search``), the earliest duration
    every joint's constructions reach. Over random 4-joint moves the duration is that one (to
    1e-12: it could only be shorter where a moving average reaches below a joint's computed
    minimum, which none of these does), every profile holds its limits and ends exactly, and
    fewer joints are solved."""
    rng = np.random.default_rng(77)
    solved = total = 0
    for _ in range(10):
        cases = [_random4(rng, (-1.0, 3.0)) for _ in range(4)]
        args = [[float(x) for x in (*s, *t[:3], *lim)] for s, t, lim, _ in cases]
        axes = [sts.Axis4(*a, solve=False) for a in args]
        t_lazy, profs = sy.time_sync(axes)
        solved += sum(ax.profile is not None for ax in axes)
        total += len(axes)
        t_ref, _ = sy.candidate_search([sts.Axis4(*a) for a in args])
        assert abs(t_lazy - t_ref) <= 1e-12 * t_ref, (t_lazy, t_ref)
        for p, (s, t, lim, _) in zip(profs, cases, strict=True):
            assert abs(p.duration - t_lazy) <= 1e-12 * t_lazy
            ex, ef, es = (_check4_after_brake if p.n_brake else _check4)(p, s, t, lim)
            assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (ex, ef, es)
    assert solved < total


def test_order4_plan_joints_modes():
    q0, q1 = [0.0, 0.5, -1.0], [1.0, 2.0, -1.0]
    kw = dict(v0=[0.2, 0.0, -0.1], j0=[0.1, 0.0, 0.0])
    t = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, 20.0, **kw)
    ph = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, 20.0, sync="phase", **kw)
    assert ph.sync == "time (phase not possible)" and ph.duration == t.duration
    fixed = sp.plan_joints(q0, q1, 1.0, 1.0, 2.0, 20.0, duration=2 * t.duration, **kw)
    assert fixed.duration == 2 * t.duration
    assert all(a.duration == 2 * t.duration for a in fixed.axes)
    for k, a in enumerate(fixed.axes):
        st = (q0[k], kw["v0"][k], 0.0, kw["j0"][k])
        ex, ef, es = _check4(a, st, (q1[k], 0.0, 0.0), (1.0, 1.0, 2.0, 20.0))
        assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12
    # a rest-to-rest 4th-order move of a given duration goes through the same planner
    r = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 10.0, duration=5.0)
    assert isinstance(r, sp.StateProfile) and r.duration == 5.0 and r.state(5.0)[0] == 1.0


BRAKES4 = [  # (q0, v0, a0, j0), (q1, v1, a1), (vmax, amax, jmax, smax)
    ((0.0, 1.5, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 1.0, 10.0)),  # |v0| > vmax
    ((0.0, 0.2, 1.4, 0.0), (2.0, 0.0, 0.0), (1.0, 1.0, 1.0, 10.0)),  # |a0| > amax
    ((0.0, 0.0, 0.0, 2.5), (1.0, 0.0, 0.0), (1.0, 1.0, 1.0, 10.0)),  # |j0| > jmax
    ((0.0, 0.8, 0.9, 0.5), (3.0, 0.0, 0.0), (1.0, 1.0, 1.0, 5.0)),  # must overshoot vmax
    ((0.0, -2.0, 1.8, -3.0), (-1.0, 0.3, 0.0), (1.0, 1.0, 1.0, 40.0)),  # all of them
]


@pytest.mark.parametrize("st,tg,lims", BRAKES4)
def test_order4_brake(st, tg, lims):
    """A start state beyond the limits: a marked brake, the snap limit held throughout, the
    other limits from the end of the brake on, the target reached exactly; also at a given
    duration and with smax -> inf tending to the 3rd-order (Ruckig) brake and duration."""
    p = sp.plan_axis(st[0], tg[0], *lims, v0=st[1], a0=st[2], j0=st[3], v1=tg[1], a1=tg[2])
    assert p.n_brake > 0 and p.is_brake[: p.n_brake].all() and p.brake_duration > 0.0
    ex, ef, es = _check4_after_brake(p, st, tg, lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (ex, ef, es)
    pd = sp.plan_axis(st[0], tg[0], *lims, v0=st[1], a0=st[2], j0=st[3], v1=tg[1], a1=tg[2],
                      duration=1.5 * p.duration)
    assert pd.duration == 1.5 * p.duration
    if p.kind.startswith("brake+"):  # a brake of its own (not one a moving average shapes)
        tb = np.linspace(0.0, 0.5 * min(p.brake_duration, pd.brake_duration), 50)
        assert np.allclose(np.array(p.state(tb)), np.array(pd.state(tb)), rtol=0, atol=1e-12)
    ex, ef, es = _check4_after_brake(pd, st, tg, lims)
    assert ex <= 1e-9 and ef <= 1e-9 and es <= 1e-12, (ex, ef, es)
    if st[3] == 0.0:  # the 3rd-order problem from the same state (its jerk may step)
        t3 = ruckig_duration([st[:3]], [tg], [lims[:3]])
        big = 1e4 * lims[2] ** 2 / lims[1]
        p4 = sp.plan_axis(st[0], tg[0], *lims[:3], big, v0=st[1], a0=st[2], v1=tg[1],
                          a1=tg[2])
        assert abs(p4.duration - t3) <= 1e-3 * t3


def test_order4_target_forcing_an_overshoot():
    """A target acceleration whose fastest rise (jerk and snap limited, from a = 0) needs more
    velocity change than the limit leaves is refused, naming a1 (derivation: the rise 0 -> a1
    in T = a1/jmax + jmax/smax, a(t) + a(T - t) = a1, so dv = a1 T / 2; here 0.5 * (0.5 + 1)/2
    = 0.375 > v1 + vmax = 0.3)."""
    kw = dict(v0=0.0, v1=-0.7, a1=0.5)
    with pytest.raises(sp.InvalidInputError) as ei:
        sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 1.0, **kw)
    assert ei.value.argument == "a1" and "before it is reached" in str(ei.value)
    # the same target is fine for 3rd order (dv = a1^2 / (2 jmax) = 0.125 <= 0.3) and with a
    # higher snap limit (T = 0.5 + 0.1: dv = 0.15)
    sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, **kw)
    p = sp.plan_axis(0.0, 1.0, 1.0, 1.0, 1.0, 10.0, **kw)
    assert p.state(p.duration)[:3] == (1.0, -0.7, 0.5)


@pytest.mark.parametrize("seed", range(4 if SLOW else 1))
def test_order4_start_states_beyond_the_limits(seed):
    """Random start states up to twice every limit (v0, a0, j0), snap limits over 2.5 decades:
    every plan ends in the target (relative to the distance travelled) and holds the limits
    after its brake; a refusal only names a target that forces an overshoot (never a
    "numerical failure"). Measured on 150 cases: 143 plans, 7 such targets, 0 failures."""
    rng = np.random.default_rng(500 + seed)
    for _ in range(40):
        vmax, amax, jmax = rng.uniform(0.5, 2, 3)
        smax = jmax * 10 ** rng.uniform(-0.5, 2)
        v0, a0, j0 = rng.uniform(-2, 2) * vmax, rng.uniform(-2, 2) * amax, rng.uniform(-2, 2) * jmax
        v1, a1 = rng.uniform(-0.9, 0.9) * vmax, rng.uniform(-0.5, 0.5) * amax
        q0, q1 = rng.normal(0, 1.5, 2)
        try:
            p = sp.plan_axis(q0, q1, vmax, amax, jmax, smax, v0=v0, a0=a0, j0=j0, v1=v1, a1=a1)
        except sp.InvalidInputError as e:
            assert e.argument == "a1" and "before it is reached" in str(e), str(e)
            continue
        travel = max(1.0, float(np.abs(p.q - q0).max()))
        st, tg, lims = (q0, v0, a0, j0), (q1, v1, a1), (vmax, amax, jmax, smax)
        ex, ef, es = (_check4_after_brake if p.n_brake else _check4)(p, st, tg, lims)
        assert ex <= 1e-9 and ef <= 1e-9 * travel and es <= 1e-12, (ex, ef, es, p.kind)


@settings(max_examples=150 if SLOW else 25, deadline=None)
@given(scale=log_uniform(1e-6, 1e6), vmax=log_uniform(1e-6, 1e6), amax=log_uniform(1e-6, 1e6),
       jmax=log_uniform(1e-6, 1e6), snap=log_uniform(1e-2, 1e3),
       fr=hst.tuples(*[hst.floats(-2.0, 2.0)] * 3, *[hst.floats(-1.0, 1.0)] * 2),
       dq=hst.floats(-1.0, 1.0), duration_factor=hst.none() | hst.floats(1.0, 4.0))
def test_property_12_decades_order4(scale, vmax, amax, jmax, snap, fr, dq, duration_factor):
    """4th order over 12 decades, start states up to twice the limits: a profile without NaN
    that ends in the target, or a typed error."""
    smax = snap * jmax * jmax / amax
    v0, a0, j0, v1, a1 = fr[0] * vmax, fr[1] * amax, fr[2] * jmax, fr[3] * vmax, fr[4] * amax
    q1 = dq * scale
    kw = dict(v0=v0, a0=a0, j0=j0, v1=v1, a1=a1)
    try:
        p = sp.plan_axis(0.0, q1, vmax, amax, jmax, smax, **kw)
        if duration_factor is not None:
            p = sp.plan_axis(0.0, q1, vmax, amax, jmax, smax, duration=p.duration
                             * duration_factor, **kw)
    except sp.InvalidInputError:
        return
    assert math.isfinite(p.duration) and p.duration >= 0.0
    out = p.evaluate(np.linspace(0.0, p.duration, 64))
    assert all(np.isfinite(x).all() for x in out)
    assert p.state(p.duration)[:3] == (q1, v1, a1)


def test_order4_newton_is_bounded(monkeypatch):
    """The bang-bang Newton stops after BB_NEWTON_ITER steps (each with at most 12 damping
    trials) on a target it cannot reach: counted state integrations."""
    from scurve_ptp.core.order4 import bangbang

    calls = [0]
    arcs = bangbang.bb_arcs

    def counting(*args):
        calls[0] += 1
        return arcs(*args)

    monkeypatch.setattr(bangbang, "bb_arcs", counting)
    # unreachable with snap +s, -s, +s, -s from rest: a target jerk 0, a1 > 0 but v1 < 0
    r = bangbang.bb_newton((0.0, 0.0, 0.0, 0.0), (1.0, -5.0, 3.0), 1.0, [0.3, 0.3, 0.3, 0.3])
    assert r is None
    assert 1 <= calls[0] <= 1 + bangbang.BB_NEWTON_ITER * 12


# -- bounded work, and a property over 12 decades --
def test_bisect_and_newton_bounds():
    calls = [0]

    def f(x):
        calls[0] += 1
        return x - math.pi

    x = o3.roots.bisect(f, 0.0, 10.0, f(0.0), f(10.0))
    assert abs(x - math.pi) <= 4e-16 * math.pi and calls[0] <= 2 + 64
    calls[0] = 0

    def g(x):
        calls[0] += 1
        return -1.0 if x < 1.0 else 1.0

    o3.roots.bisect(g, -1e300, 1e300, -1.0, 1.0)  # a sign change without a root terminates
    assert calls[0] <= sts.BISECT_MAX_ITER
    for x in o3.roots.real_roots([12.0, 0.0, -5.0, 1.0, -3.0], 1.0):
        assert abs(np.polyval([12.0, 0.0, -5.0, 1.0, -3.0], x)) < 1e-12
    assert sts.NEWTON_MAX_ITER <= 8


@settings(max_examples=1000 if SLOW else 300, deadline=None)
@given(scale=log_uniform(1e-6, 1e6), vmax=log_uniform(1e-6, 1e6), amax=log_uniform(1e-6, 1e6),
       jmax=log_uniform(1e-6, 1e6),
       fr=hst.tuples(*[hst.floats(-2.0, 2.0)] * 2, *[hst.floats(-1.0, 1.0)] * 2),
       dq=hst.floats(-1.0, 1.0), duration_factor=hst.none() | hst.floats(1.0, 4.0))
def test_property_12_decades(scale, vmax, amax, jmax, fr, dq, duration_factor):
    """Limits and distances over 12 decades, start states up to twice the limits (brakes),
    any target: a StateProfile without NaN that ends in the target, or a typed error."""
    v0, a0, v1, a1 = fr[0] * vmax, fr[1] * amax, fr[2] * vmax, fr[3] * amax
    q1 = dq * scale
    try:
        p = sp.plan_axis(0.0, q1, vmax, amax, jmax, v0=v0, a0=a0, v1=v1, a1=a1)
        if duration_factor is not None and isinstance(p, sp.StateProfile):
            p = sp.plan_axis(0.0, q1, vmax, amax, jmax, v0=v0, a0=a0, v1=v1, a1=a1,
                             duration=p.duration * duration_factor)
    except sp.InvalidInputError:
        return
    assert math.isfinite(p.duration) and p.duration >= 0.0
    out = p.evaluate(np.linspace(0.0, p.duration, 64))
    assert all(np.isfinite(x).all() for x in out)
    q, v, a, _ = p.state(p.duration)
    assert (q, v, a) == (q1, v1, a1) or isinstance(p, AxisProfile)
