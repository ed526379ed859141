"""plan_joints: the three synchronisation modes, their invariants, sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import log_uniform

import scurve_ptp.core.profile as axis_mod
import scurve_ptp.core.profile as joints_mod
from scurve_ptp import InvalidInputError, plan_axis, plan_joints
from scurve_ptp.core.profile import MAX_JOINT_SAMPLES, sample_times

EPS = np.finfo(float).eps
LIMIT_RTOL = 1e-9


@st.composite
def problems(draw, lo_d=1e-9, hi_d=1e4, lo_l=1e-3, hi_l=1e6):
    n = draw(st.integers(1, 6))
    q0 = draw(st.lists(st.floats(-1e3, 1e3), min_size=n, max_size=n))
    d = draw(st.lists(st.one_of(st.just(0.0), log_uniform(lo_d, hi_d)), min_size=n,
                      max_size=n))
    sg = draw(st.lists(st.sampled_from([1.0, -1.0]), min_size=n, max_size=n))
    q1 = [a + s * x for a, s, x in zip(q0, sg, d, strict=True)]
    lims = [draw(st.lists(log_uniform(lo_l, hi_l), min_size=n, max_size=n)) for _ in range(4)]
    order = draw(st.sampled_from([3, 4]))
    return q0, q1, lims[0], lims[1], lims[2], lims[3] if order == 4 else None


def dense(duration: float, n: int = 1501) -> np.ndarray:
    return np.concatenate([np.linspace(0.0, duration, n), [np.nextafter(duration, 0.0)]])


def check_common(tr, q0, q1, v, a, j, s, t_sync):
    n = len(q0)
    assert tr.duration == t_sync
    assert tr.phases.shape == (n, 4)
    assert np.all(np.isfinite(tr.phases)) and np.all(tr.phases >= 0)
    # every joint ends by T_sync (own duration <= T_sync up to the rounding of the scaling)
    for ax in tr.axes:
        assert ax.duration <= t_sync * (1 + 4 * EPS)
    # at and after T_sync every joint is exactly at its goal, at rest
    out = tr.evaluate(np.array([t_sync, t_sync + 1.0, np.inf]))
    assert np.all(out[0] == np.array(q1)[None, :])
    for x in out[1:]:
        assert np.all(x == 0.0)
    start = tr.evaluate(0.0)
    assert np.array_equal(start[0], np.array(q0, dtype=float))
    # limits at dense samples, per joint
    t = dense(t_sync)
    qq, vv, aa, jj, ss = tr.evaluate(t)
    assert qq.shape == (t.size, n)
    for x in (qq, vv, aa, jj, ss):
        assert np.all(np.isfinite(x))
    assert np.all(np.abs(vv) <= np.array(v) * (1 + LIMIT_RTOL))
    assert np.all(np.abs(aa) <= np.array(a) * (1 + LIMIT_RTOL))
    assert np.all(np.abs(jj) <= np.array(j) * (1 + LIMIT_RTOL))
    if s is not None:
        assert np.all(np.abs(ss) <= np.array(s) * (1 + LIMIT_RTOL))
    # C3 (C2 for 3rd order) at every knot of every joint as executed, through the joint
    # trajectory's own evaluation: the tolerance of tests/test_axis.py::check_continuity
    # (derivative bound x time step + 64 eps (magnitude + derivative bound x T))
    T = max(t_sync, 1e-300)
    for k, ax in enumerate(tr.axes):
        kn = ax.knots
        tm, tp = np.nextafter(kn, -np.inf), np.nextafter(kn, np.inf)
        left, right = tr.evaluate(tm), tr.evaluate(tp)
        dx = (v[k], a[k], j[k], math.inf if s is None else s[k])
        mag = (max(abs(q0[k]), abs(q1[k])), v[k], a[k], j[k])
        for i in range(3 if s is None else 4):
            tol = dx[i] * (tp - tm) + 64 * EPS * (mag[i] + dx[i] * T)
            assert np.all(np.abs(right[i][:, k] - left[i][:, k]) <= tol)
    # joints that do not move stay still
    for k in range(n):
        if q0[k] == q1[k]:
            assert np.all(qq[:, k] == q0[k]) and np.all(vv[:, k] == 0.0)
    return qq


def independent(q0, q1, v, a, j, s):
    return [plan_axis(q0[k], q1[k], v[k], a[k], j[k], None if s is None else s[k])
            for k in range(len(q0))]


@settings(max_examples=120, deadline=None)
@given(problems())
def test_time_sync(prob):
    q0, q1, v, a, j, s = prob
    tr = plan_joints(q0, q1, v, a, j, s, sync="time")
    axes = independent(q0, q1, v, a, j, s)
    t_sync = max(p.duration for p in axes)
    check_common(tr, q0, q1, v, a, j, s, t_sync)
    for k, (ax, p) in enumerate(zip(tr.axes, axes, strict=True)):
        if p.duration == 0.0:
            assert ax.duration == 0.0
            continue
        lam = t_sync / p.duration
        # Algorithm 1: the joint runs under (v/l, a/l^2, j/l^3, s/l^4); its profile is the
        # independent one stretched by l, and its peaks stay within those scaled limits
        assert ax.duration == pytest.approx(t_sync, rel=1e-14)
        assert np.allclose(ax.phases, np.array(p.phases) * lam, rtol=1e-14, atol=0)
        lim = (v[k], a[k], j[k], math.inf if s is None else s[k])
        for i in range(4):
            assert ax.peaks[i] <= lim[i] / lam ** (i + 1) * (1 + 1e-12)
        assert ax.case == p.case


@settings(max_examples=120, deadline=None)
@given(problems())
def test_none_sync(prob):
    q0, q1, v, a, j, s = prob
    tr = plan_joints(q0, q1, v, a, j, s, sync="none")
    axes = independent(q0, q1, v, a, j, s)
    check_common(tr, q0, q1, v, a, j, s, max(p.duration for p in axes))
    for ax, p in zip(tr.axes, axes, strict=True):
        assert ax.phases == p.phases and ax.peaks == p.peaks
        # holds its goal once done
        t = np.array([p.duration, 0.5 * (p.duration + tr.duration), tr.duration])
        assert np.all(ax.evaluate(t)[0] == p.q1)


@settings(max_examples=120, deadline=None)
@given(problems())
def test_phase_sync_is_a_straight_line(prob):
    q0, q1, v, a, j, s = prob
    tr = plan_joints(q0, q1, v, a, j, s, sync="phase")
    t_time = max(p.duration for p in independent(q0, q1, v, a, j, s))
    # never faster than time sync (the path limits are the tightest per-joint ratios)
    assert tr.duration >= t_time * (1 - 1e-12)
    qq = check_common(tr, q0, q1, v, a, j, s, tr.duration)
    d = np.array(q1) - np.array(q0)
    moving = d != 0.0
    if not moving.any():
        assert tr.duration == 0.0
        return
    # q_k(t) = q0_k + d_k p(t): the normalised progress is the same for every moving joint,
    # up to the rounding of the positions (8 eps |q| / |d_k|) and of the integration (1e-12)
    p = (qq[:, moving] - np.array(q0)[moving]) / d[moving]
    tol = 1e-12 + 8 * EPS * np.maximum(np.abs(q0), np.abs(q1))[moving] / np.abs(d[moving])
    assert np.all(np.abs(p - p[:, :1]) <= tol[None, :] + tol[0])
    # one shared case and phase-time vector for the moving joints
    ph = tr.phases[moving]
    assert np.all(ph == ph[0])


def test_sync_modes_on_one_example():
    q0, q1 = [0.0, 0.0, 0.0], [1.0, -2.0, 0.0]
    lim = ([1.0, 2.0, 1.0], [2.0, 2.0, 2.0], [10.0, 10.0, 10.0], [100.0, 100.0, 100.0])
    t = {m: plan_joints(q0, q1, *lim, sync=m) for m in ("time", "phase", "none")}
    assert t["time"].duration == t["none"].duration
    assert t["phase"].duration >= t["time"].duration
    assert t["time"].cases[2] == "zero"
    assert t["time"].sync == "time" and t["phase"].sync == "phase"


def test_scalar_limits_broadcast():
    a = plan_joints([0, 0], [1, 2], 1.0, 2.0, 10.0, 100.0)
    b = plan_joints([0, 0], [1, 2], [1.0, 1.0], [2.0, 2.0], [10.0, 10.0], [100.0, 100.0])
    assert a == b
    c = plan_joints(np.zeros(2), np.array([1, 2]), np.float64(1.0), 2, 10, 100)
    assert c.duration == a.duration


def test_all_joints_still():
    tr = plan_joints([1.0, 2.0], [1.0, 2.0], 1.0, 1.0, 1.0, 1.0)
    assert tr.duration == 0.0
    t, q, v, a, j, s = tr.sample(1e-3)
    assert np.array_equal(t, [0.0]) and np.array_equal(q, [[1.0, 2.0]])
    for mode in ("phase", "none"):
        assert plan_joints([1.0], [1.0], 1, 1, 1, 1, sync=mode).duration == 0.0


def test_evaluate_shapes():
    tr = plan_joints([0, 0, 0], [1, 2, 3], 1.0, 2.0, 10.0, 100.0)
    assert all(x.shape == (3,) for x in tr.evaluate(0.5))
    assert all(x.shape == (4, 3) for x in tr.evaluate([0.0, 0.5, 1.0, 2.0]))
    assert all(x.shape == (2, 2, 3) for x in tr.evaluate([[0.0, 0.5], [1.0, 2.0]]))
    with pytest.raises(InvalidInputError):
        tr.evaluate([0.1, math.nan])


def test_evaluate_matches_axes():
    tr = plan_joints([0.1, -0.4, 2.0], [1.1, 0.6, -3.0], [1, 2, 3], [2, 3, 4], [10, 20, 30],
                     [100, 200, 300], sync="none")
    t = np.linspace(-0.1, tr.duration + 0.1, 777)
    out = tr.evaluate(t)
    for k, ax in enumerate(tr.axes):
        for x, y in zip(out, ax.evaluate(t), strict=True):
            assert np.allclose(x[:, k], y, rtol=0, atol=1e-12)


@pytest.mark.parametrize("dt", [1e-3, 0.1, 0.3, 0.7, 5.0])
def test_sample(dt):
    tr = plan_joints([0, 0], [0.9, -0.3], 1.0, 2.0, 10.0, 100.0)
    t, q, v, a, j, s = tr.sample(dt)
    assert t[0] == 0.0 and t[-1] == tr.duration
    assert np.all(np.diff(t) > 0) and np.all(np.diff(t) <= dt * (1 + 1e-12))
    assert q.shape == v.shape == s.shape == (t.size, 2)
    assert np.array_equal(q[-1], [0.9, -0.3])
    assert np.array_equal(q, tr.evaluate(t)[0])


def test_sample_times_edges():
    assert np.array_equal(sample_times(0.0, 0.1), [0.0])
    assert np.array_equal(sample_times(0.3, 0.1)[[0, -1]], [0.0, 0.3])
    assert len(sample_times(0.3, 0.1)) == 4  # 0.3/0.1 rounds below 3: no near-duplicate
    assert np.array_equal(sample_times(1e-12, 1.0), [0.0, 1e-12])


@pytest.mark.parametrize("dt", [0.0, -1e-3, math.nan, math.inf, "fast", None])
def test_sample_rejects_bad_dt(dt):
    tr = plan_joints([0], [1], 1.0, 2.0, 10.0, 100.0)
    with pytest.raises(InvalidInputError, match="dt"):
        tr.sample(dt)


def test_sample_rejects_too_many_samples():
    tr = plan_joints([0], [1], 1.0, 2.0, 10.0, 100.0)
    with pytest.raises(InvalidInputError, match="dt") as exc:
        tr.sample(tr.duration / (10 * MAX_JOINT_SAMPLES))
    assert isinstance(exc.value, ValueError)
    with pytest.raises(InvalidInputError, match="dt"):
        tr.sample(5e-324)  # duration / dt overflows to inf


def test_sample_cap_counts_joint_samples():
    """the cap is on samples x joints (the output memory, 5 x 8 B each), not on
    samples. 6 joints, the longest |d| = 3 under v 1, a 2, j 10, s 100 reaches every limit,
    so T = d/v + v/a + a/j + j/s = 3 + 0.5 + 0.2 + 0.1 = 3.8 s; dt = T / 4e6 would make
    4e6 (+1) samples x 6 = 2.4e7 joint-samples > the cap 2e7."""
    assert MAX_JOINT_SAMPLES == 2 * 10**7  # the documented cap
    tr = plan_joints([0.0] * 6, [1.0, 2.0, 3.0, -1.0, -2.0, -3.0], 1.0, 2.0, 10.0, 100.0)
    with pytest.raises(InvalidInputError) as exc:
        tr.sample(tr.duration / 4e6)
    err = exc.value
    msg = str(err)
    assert err.argument == "dt" and msg.startswith("dt = ")
    assert "4e+06 samples x 6 joints = 2.4e+07 joint-samples" in msg
    assert "the cap is 2e+07 joint-samples" in msg


def test_sample_cap_message_gives_an_accepted_dt(monkeypatch):
    """The smallest dt the message proposes is accepted, and just below the cap too."""
    monkeypatch.setattr(joints_mod, "MAX_JOINT_SAMPLES", 6000)
    tr = plan_joints([0.0] * 6, [1.0, 2.0, 3.0, -1.0, -2.0, -3.0], 1.0, 2.0, 10.0, 100.0)
    with pytest.raises(InvalidInputError) as exc:
        tr.sample(tr.duration / 1500)  # 1502 samples x 6 > 6000
    dt_min = float(str(exc.value).split("dt >= ")[1].split(" s")[0])
    t = tr.sample(dt_min)[0]
    assert len(t) * 6 <= 6000
    assert len(tr.sample(tr.duration / 990)[0]) * 6 <= 6000


def test_evaluate_memory_is_bounded():
    """evaluating N times of n joints needs the outputs (5 N n floats) plus a
    bounded extra. Before, it gathered 12 N n coefficients at once (2.4 x the outputs).
    Measured with tracemalloc (numpy reports its buffers to it); the extra must stay below
    16 MB for N = 2e5, n = 6, where the outputs are 48 MB and the old gather was 115 MB."""
    import tracemalloc

    tr = plan_joints([0.0] * 6, [1.0, 2.0, 3.0, -1.0, -2.0, -3.0], 1.0, 2.0, 10.0, 100.0)
    t = np.linspace(0.0, tr.duration, 200_000)
    tr.evaluate(t[:10])  # build the evaluation table first
    tracemalloc.start()
    try:
        out = tr.evaluate(t)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    outputs = sum(x.nbytes for x in out)
    assert outputs == 5 * 200_000 * 6 * 8
    assert peak - outputs < 16e6


@pytest.mark.parametrize("chunk", [1, 7, 64])
def test_chunked_evaluation_is_seamless(monkeypatch, chunk):
    """Chunk boundaries change nothing: every time evaluated alone (one call per time, a
    single chunk each) equals the chunked evaluation of all times, bit for bit."""
    tr = plan_joints([0.0, 1.0, 2.0], [1.0, -2.0, 2.0], [1.0, 2.0, 1.0], 2.0, 10.0, 100.0)
    t = np.concatenate([[-1.0, 0.0], np.linspace(0.0, tr.duration, 201), [tr.duration + 1.0]])
    alone = [np.stack([x for x in tr.evaluate(np.array([ti]))]) for ti in t]
    monkeypatch.setattr(axis_mod, "EVAL_CHUNK", chunk)
    got = np.stack(tr.evaluate(t))  # (5, len(t), n)
    for i in range(len(t)):
        np.testing.assert_array_equal(got[:, i], alone[i][:, 0], err_msg=f"t = {t[i]}")


def test_cases_name_the_unstretched_profile():
    """cases / axes[k].case are the type of joint k's own time-optimal profile
    (plan_axis under its own limits), while its peaks as executed are those divided by
    lambda^k (lambda = T_sync / T_k)."""
    q0, q1 = [0.0, 0.0], [3.0, 0.5]
    tr = plan_joints(q0, q1, 1.0, 2.0, 10.0, 100.0)
    for k in range(2):
        own = plan_axis(q0[k], q1[k], 1.0, 2.0, 10.0, 100.0)
        assert tr.cases[k] == own.case == tr.axes[k].case
        lam = tr.duration / own.duration
        exp = [p / lam ** (i + 1) for i, p in enumerate(own.peaks)]
        np.testing.assert_allclose(tr.peaks[k], exp, rtol=1e-12, atol=0)
    # joint 1 is stretched (lambda > 2): as executed it stays below every limit by lambda^k,
    # yet its case names the limits its own profile reaches
    assert tr.duration / plan_axis(0.0, 0.5, 1.0, 2.0, 10.0, 100.0).duration > 2
    assert tr.cases[1] == "jerk+acceleration" and all(p < lim for p, lim in
                                         zip(tr.peaks[1], (1.0, 2.0, 10.0, 100.0), strict=True))
