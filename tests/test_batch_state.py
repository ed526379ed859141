"""plan_joints_batch with boundary states or durations: move by move as plan_joints.

Expected values come from ``plan_joints`` called per move (the same trajectory: knots equal
exactly) and from Ruckig (3rd-order minimum durations, time-synchronised and per joint; a
given duration is reachable exactly when Ruckig's ``minimum_duration`` gives it back). The
4th-order planner is compared with ``plan_joints`` per move; with ``sync="time"`` or a
duration the outcome (the same trajectory or the same typed error) is compared.
"""

from __future__ import annotations

import numpy as np
import pytest

import scurve_ptp.core.batch as batch_mod
from scurve_ptp import (
    BlockedDurationError,
    InvalidInputError,
    JointTrajectory,
    StateTrajectory,
    plan_joints,
    plan_joints_batch,
)

ruckig = pytest.importorskip("ruckig")
from test_state_to_state import ruckig_duration as ruckig_duration_states  # noqa: E402

NAMES = ("v0", "a0", "j0", "v1", "a1")
RTOL = 1e-12


# -- references -------------------------------------------------------------------------
def ruckig_duration(q0, q1, v0, a0, v1, a1, lims, minimum_duration=None):
    """Ruckig's time-synchronised duration of n DoF (``None`` if it refuses the input);
    ``lims`` = (vmax, amax, jmax) per joint (test_state_to_state's reference, rearranged)."""
    return ruckig_duration_states(list(zip(q0, v0, a0, strict=True)),
                                  list(zip(q1, v1, a1, strict=True)),
                                  list(zip(*lims, strict=True)), minimum_duration)


def random_batch(rng, n_moves, n, lims, dyn=0.5, rest_every=0):
    """Boundary arrays (N, n) inside the limits (start states in +-dyn of the limits, with
    zeros mixed in; targets in +-dyn/2, never forcing an overshoot); rows ``::rest_every``
    all zero (rest-to-rest moves)."""
    vmax, amax, jmax = (np.asarray(x, dtype=float) for x in lims[:3])
    q0 = rng.uniform(-2.0, 2.0, (n_moves, n))
    q1 = rng.uniform(-2.0, 2.0, (n_moves, n))
    v0 = rng.uniform(-dyn, dyn, (n_moves, n)) * vmax
    a0 = rng.uniform(-dyn, dyn, (n_moves, n)) * amax
    j0 = rng.uniform(-dyn, dyn, (n_moves, n)) * jmax
    v1 = rng.uniform(-dyn / 2, dyn / 2, (n_moves, n)) * vmax
    a1 = rng.uniform(-dyn / 2, dyn / 2, (n_moves, n)) * amax
    for x in (v0, a0, v1, a1):
        x[rng.random((n_moves, n)) < 0.2] = 0.0
    bnd = [v0, a0, j0, v1, a1]
    if rest_every:
        for x in bnd:
            x[::rest_every] = 0.0
    return q0, q1, dict(zip(NAMES, bnd, strict=True))


def row(bnd, i):
    """The boundary keywords of move ``i`` as plan_joints takes them."""
    return {k: (x[i] if np.ndim(x) == 2 else x) for k, x in bnd.items()}


def outcome(fn, *args, **kw):
    try:
        return fn(*args, **kw)
    except InvalidInputError as e:
        return e


def assert_same_state(tb, tj):
    """The same StateTrajectory: every joint's knots and segments equal exactly."""
    assert type(tb) is StateTrajectory and type(tj) is StateTrajectory
    assert (tb.order, tb.sync, tb.duration, tb.n) == (tj.order, tj.sync, tj.duration, tj.n)
    for pb, pj in zip(tb.axes, tj.axes, strict=True):
        for name in ("t", "q", "v", "a", "j", "u"):
            assert np.array_equal(getattr(pb, name), getattr(pj, name)), name
        assert (pb.kind, pb.n_brake, pb.limits) == (pj.kind, pj.n_brake, pj.limits)


def assert_same_rest(tb, tj):
    """The same JointTrajectory up to rounding (as tests/test_batch.py: the vectorised
    closed form differs from the scalar one by a few ulps)."""
    assert type(tb) is JointTrajectory and type(tj) is JointTrajectory
    assert (tb.q0, tb.q1, tb.order, tb.sync, tb.cases) == (tj.q0, tj.q1, tj.order, tj.sync,
                                                           tj.cases)
    assert tb.duration == pytest.approx(tj.duration, rel=RTOL, abs=0)
    assert np.allclose(tb.phases, tj.phases, rtol=0, atol=RTOL * max(tj.duration, 1e-300))
    pb, pj = np.asarray(tb.peaks), np.asarray(tj.peaks)
    assert np.array_equal(np.isinf(pb), np.isinf(pj))
    fin = np.isfinite(pj)
    assert np.allclose(pb[fin], pj[fin], rtol=RTOL, atol=0)


def assert_same(tb, tj):
    if isinstance(tj, JointTrajectory):
        assert_same_rest(tb, tj)
    else:
        assert_same_state(tb, tj)


def assert_peaks(traj, pk, n=20001):
    """``pk`` (n, 4) are the maxima of the profiles: never below dense samples (the grid
    and every knot) and above them by no more than the grid can miss (a v extremum between
    samples: |j| dt^2; an a extremum of order 4: |s| dt^2)."""
    t = np.union1d(np.linspace(0.0, traj.duration, n), traj.knots)
    dt = traj.duration / (n - 1)
    _, v, a, j, s = traj.evaluate(t)
    dense = np.stack([np.abs(x).max(axis=0) for x in (v, a, j, s)], axis=1)
    assert np.all(pk[:, :3] >= dense[:, :3] * (1 - 1e-12))
    snap = np.where(np.isfinite(pk[:, 3]), pk[:, 3], 0.0)
    slack = np.stack([pk[:, 2] * dt**2, snap * dt**2, 0 * snap], axis=1)
    assert np.all(pk[:, :3] <= dense[:, :3] * (1 + 1e-12) + slack)
    if traj.order == 4:
        assert np.allclose(pk[:, 3], dense[:, 3], rtol=1e-12, atol=0)


LIM3 = ([1.0, 2.0, 1.5, 3.0], [2.0, 4.0, 3.0, 5.0], [10.0, 20.0, 15.0, 40.0])


# -- 3rd order --------------------------------------------------------------------------
@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_order3_per_move_arrays_match_plan_joints(sync):
    rng = np.random.default_rng({"time": 1, "phase": 2, "none": 3}[sync])
    n_moves = 40
    q0, q1, bnd = random_batch(rng, n_moves, 4, LIM3, rest_every=7)
    b = plan_joints_batch(q0, q1, *LIM3, sync=sync, **bnd)
    assert len(b) == n_moves and b.sync == sync and b.order == 3
    rest = np.zeros(n_moves, dtype=bool)
    rest[::7] = True
    assert np.array_equal(b.state_to_state, ~rest)
    assert np.array_equal(b.q0, q0) and np.array_equal(b.q1, q1)
    for i in range(n_moves):
        tj = plan_joints(q0[i], q1[i], *LIM3, sync=sync, **row(bnd, i))
        assert_same(b[i], tj)
        if rest[i]:  # the vectorised rows of a rest-to-rest move
            assert np.allclose(b.phases[i], tj.phases, rtol=0, atol=RTOL * tj.duration)
            assert b.duration[i] == pytest.approx(tj.duration, rel=RTOL, abs=0)
        else:
            assert b.duration[i] == tj.duration
            assert np.isnan(b.phases[i]).all() and not b.reached[i].any()
    assert [tr.duration for tr in b[3:9]] == b.duration[3:9].tolist()


def test_order3_scalar_and_per_joint_boundaries_broadcast():
    rng = np.random.default_rng(4)
    q0, q1, _ = random_batch(rng, 12, 4, LIM3)
    per_joint = dict(v0=[0.3, -0.5, 0.0, 1.0], a1=[0.0, 0.5, -0.2, 0.0])
    scalar = dict(a0=0.4, v1=-0.1)
    for kw in (per_joint, scalar, {**per_joint, **scalar}):
        b = plan_joints_batch(q0, q1, *LIM3, **kw)
        assert b.state_to_state.all()
        for i in range(len(q0)):
            assert_same(b[i], plan_joints(q0[i], q1[i], *LIM3, **kw))
    # an (N, n) array equal to the per-joint one gives the same plan
    full = {k: np.tile(x, (12, 1)) for k, x in per_joint.items()}
    a = plan_joints_batch(q0, q1, *LIM3, **per_joint)
    b = plan_joints_batch(q0, q1, *LIM3, **full)
    assert np.array_equal(a.duration, b.duration) and np.array_equal(a.peaks, b.peaks)


@pytest.mark.parametrize("sync", ["time", "none"])
def test_order3_durations_equal_ruckig(sync):
    rng = np.random.default_rng(5 if sync == "time" else 6)
    lims = [x[:3] for x in LIM3]
    q0, q1, bnd = random_batch(rng, 60, 3, lims, dyn=0.9)
    b = plan_joints_batch(q0, q1, *lims, sync=sync, **bnd)
    compared = 0
    for i in range(len(q0)):
        v0, a0, v1, a1 = (bnd[k][i] for k in ("v0", "a0", "v1", "a1"))
        if sync == "time":
            want = [ruckig_duration(q0[i], q1[i], v0, a0, v1, a1, lims)]
            got = [b.duration[i]]
        else:  # each joint its own optimum: Ruckig per DoF
            want = [ruckig_duration(q0[i, k:k + 1], q1[i, k:k + 1], v0[k:k + 1], a0[k:k + 1],
                                    v1[k:k + 1], a1[k:k + 1],
                                    [[x[k]] for x in lims]) for k in range(3)]
            got = [ax.duration for ax in b[i].axes]
            assert b.duration[i] == max(got)
        for g, w in zip(got, want, strict=True):
            if w is not None:
                assert abs(g - w) <= 1e-9 * w, (i, g, w)
                compared += 1
    assert compared >= 0.9 * len(q0) * (1 if sync == "time" else 3)


def test_order3_given_durations_per_move_and_scalar():
    """duration: N values (per move) or a scalar; a duration Ruckig reaches exactly is
    planned to it, a blocked one raises BlockedDurationError as plan_joints does."""
    rng = np.random.default_rng(7)
    lims = [x[:3] for x in LIM3]
    q0, q1, bnd = random_batch(rng, 30, 3, lims, dyn=0.9)
    bnd.pop("j0")
    t_min = plan_joints_batch(q0, q1, *lims, **bnd).duration
    durs = t_min * rng.uniform(1.0, 1.6, len(q0))
    ok = []
    for i in range(len(q0)):
        v0, a0, v1, a1 = (bnd[k][i] for k in ("v0", "a0", "v1", "a1"))
        tr = ruckig_duration(q0[i], q1[i], v0, a0, v1, a1, lims, minimum_duration=durs[i])
        res = outcome(plan_joints, q0[i], q1[i], *lims, duration=durs[i], **row(bnd, i))
        if tr is not None and abs(tr - durs[i]) <= 1e-9 * durs[i]:
            # Ruckig reaches it: so do we (the fixed-duration families cover it)
            assert isinstance(res, StateTrajectory), (i, res)
        if isinstance(res, StateTrajectory):
            ok.append(i)
    assert len(ok) >= 0.9 * len(q0)
    sub = {k: x[ok] for k, x in bnd.items()}
    b = plan_joints_batch(q0[ok], q1[ok], *lims, duration=durs[ok], **sub)
    assert np.array_equal(b.duration, durs[ok]) and b.state_to_state.all()
    for m, i in enumerate(ok):
        tj = plan_joints(q0[i], q1[i], *lims, duration=durs[i], **row(bnd, i))
        assert_same(b[m], tj)
        q, v, a, _ = b[m].state(durs[i])
        assert np.allclose(q, q1[i], rtol=0, atol=1e-8)
        assert np.allclose(v, bnd["v1"][i], rtol=0, atol=1e-8)
    # a scalar duration for every move, and a duration with rest-to-rest boundaries (the
    # state-to-state planner then plans them too, as plan_joints does)
    t = float(np.max(durs[ok])) * 1.5
    for kw in (sub, {}):
        b = plan_joints_batch(q0[ok][:5], q1[ok][:5], *lims, duration=t,
                              **{k: x[:5] for k, x in kw.items()})
        assert b.state_to_state.all() and np.all(b.duration == t)
        for m in range(5):
            i = ok[m]
            extra = {k: x[m] for k, x in kw.items()}
            res = outcome(plan_joints, q0[i], q1[i], *lims, duration=t, **extra)
            assert_same(b[m], res)


def test_blocked_duration_names_the_move_and_joint():
    q0 = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    q1 = np.array([[1.0, 1.0], [1.0, 1.0], [0.1, 2.0]])
    durs = [5.0, 5.0, 1.0]  # move 2, joint 1 cannot reach its goal in 1 s
    with pytest.raises(BlockedDurationError) as exc:
        plan_joints_batch(q0, q1, 1.0, 2.0, 10.0, duration=durs, v0=0.1)
    with pytest.raises(BlockedDurationError) as ref:
        plan_joints(q0[2], q1[2], 1.0, 2.0, 10.0, duration=1.0, v0=0.1)
    e, r = exc.value, ref.value
    assert (e.argument, e.index, e.duration, e.t_min, e.interval, e.blocked) == (
        r.argument, r.index, r.duration, r.t_min, r.interval, r.blocked)
    assert e.index == 1 and "move 2: below the minimum duration" in str(e)


def test_peaks_are_the_maxima_of_the_profiles():
    rng = np.random.default_rng(8)
    q0, q1, bnd = random_batch(rng, 15, 4, LIM3, dyn=1.3)  # starts outside: brake
    for sync in ("time", "none"):
        b = plan_joints_batch(q0, q1, *LIM3, sync=sync, **bnd)
        for i in range(len(q0)):
            assert_peaks(b[i], b.peaks[i])
            assert np.all(np.isinf(b.peaks[i][:, 3]))  # the jerk steps, as rest to rest


def test_rest_to_rest_values_take_the_vectorised_path():
    """All-zero boundary arrays (j0 ignored for 3rd order) plan exactly today's batch."""
    rng = np.random.default_rng(9)
    q0, q1, bnd = random_batch(rng, 50, 4, LIM3)
    ref = plan_joints_batch(q0, q1, *LIM3)
    zeros = dict(v0=np.zeros((50, 4)), a0=0.0, j0=bnd["j0"], v1=[0.0] * 4, a1=np.zeros(4))
    b = plan_joints_batch(q0, q1, *LIM3, **zeros)
    assert not b.state_to_state.any()
    for name in ("duration", "phases", "peaks", "reached"):
        assert np.array_equal(getattr(b, name), getattr(ref, name)), name
    assert b[3] == ref[3]


def test_mixed_batch_in_blocks(monkeypatch):
    """The rest-to-rest rows of a mixed batch run vectorised in blocks; their errors name
    the batch's move, not the row of the sub-batch."""
    rng = np.random.default_rng(10)
    q0, q1, bnd = random_batch(rng, 23, 4, LIM3, rest_every=2)
    whole = plan_joints_batch(q0, q1, *LIM3, sync="phase", **bnd)
    monkeypatch.setattr(batch_mod, "CHUNK", 4)
    blocks = plan_joints_batch(q0, q1, *LIM3, sync="phase", **bnd)
    for name in ("duration", "peaks", "reached"):
        assert np.array_equal(getattr(whole, name), getattr(blocks, name)), name
    assert np.array_equal(np.isnan(whole.phases), np.isnan(blocks.phases))
    for i in (0, 1, 10, 22):
        assert_same(blocks[i], plan_joints(q0[i], q1[i], *LIM3, sync="phase",
                                           **row(bnd, i)))
    bad0, bad1 = q0.copy(), q1.copy()
    bad0[12, 3], bad1[12, 3] = -1e308, 1e308  # move 12 is rest to rest (12 = 2 * 6)
    with pytest.raises(InvalidInputError, match="move 12") as exc:
        plan_joints_batch(bad0, bad1, *LIM3, **bnd)
    assert (exc.value.argument, exc.value.index) == ("Q1", 3)
    big = [1e-310, 2.0, 1.5, 3.0]  # a velocity limit whose durations overflow: the
    # rest-to-rest moves are planned first, the first of them named
    with pytest.raises(InvalidInputError, match="move 0") as exc:
        plan_joints_batch(q0, q1, big, *LIM3[1:], **bnd)
    assert exc.value.argument == "vmax"


# -- 4th order --------------------------------------------------------------------------
LIM4 = ([1.0, 2.0], [2.0, 4.0], [10.0, 20.0], [200.0, 500.0])


def test_order4_sync_none_matches_plan_joints():
    rng = np.random.default_rng(11)
    q0, q1, bnd = random_batch(rng, 4, 2, LIM4, rest_every=3)
    b = plan_joints_batch(q0, q1, *LIM4, sync="none", **bnd)
    assert b.order == 4 and b.state_to_state.tolist() == [False, True, True, False]
    for i in range(len(q0)):
        tj = plan_joints(q0[i], q1[i], *LIM4, sync="none", **row(bnd, i))
        assert_same(b[i], tj)
        assert b.duration[i] == tj.duration
        if b.state_to_state[i]:  # j0 matters for 4th order
            assert b[i].evaluate(0.0)[3].tolist() == bnd["j0"][i].tolist()
            assert_peaks(b[i], b.peaks[i])


@pytest.mark.parametrize("kw", [dict(sync="time"), dict(sync="phase"),
                                dict(sync="none", duration=4.0)])
def test_order4_sync_or_duration_same_outcome_as_plan_joints(kw):
    """Supported or not yet: the batch gives what plan_joints gives per move (the same
    trajectory, or the same typed error naming the same argument, and the move)."""
    q0 = np.array([[0.0, 0.5], [0.2, 0.0]])
    q1 = np.array([[1.0, -0.5], [1.2, 1.0]])
    bnd = dict(v0=np.array([[0.2, 0.0], [0.0, -0.3]]), j0=0.5)
    per_move = [outcome(plan_joints, q0[i], q1[i], *LIM4, **kw, **row(bnd, i))
                for i in range(2)]
    got = outcome(plan_joints_batch, q0, q1, *LIM4, **kw, **bnd)
    first_err = next((m for m, r in enumerate(per_move) if isinstance(r, Exception)), None)
    if first_err is None:
        assert isinstance(got, batch_mod.BatchPlan)
        for i in range(2):
            assert_same(got[i], per_move[i])
    else:
        ref = per_move[first_err]
        assert type(got) is type(ref)
        assert (got.argument, got.index) == (ref.argument, ref.index)
        assert f"move {first_err}" in str(got)


# -- input errors -----------------------------------------------------------------------
Q0, Q1 = np.zeros((5, 3)), np.ones((5, 3))
LIM = (1.0, 2.0, 10.0)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("shape", [(5, 4), (5,), (4,), (1, 3), (5, 3, 1), (0,)])
def test_boundary_of_the_wrong_shape_names_the_shapes(name, shape):
    with pytest.raises(InvalidInputError) as exc:
        plan_joints_batch(Q0, Q1, *LIM, **{name: np.full(shape, 0.1)})
    assert exc.value.argument == name
    msg = str(exc.value)
    assert "(5, 3) (per move and joint)" in msg and "3 values (per joint)" in msg
    assert f"got shape {shape}" in msg


@pytest.mark.parametrize("name", NAMES)
def test_boundary_not_finite_names_the_move_and_joint(name):
    for bad in (np.nan, np.inf):
        arr = np.full((5, 3), 0.1)
        arr[3, 2] = bad
        with pytest.raises(InvalidInputError, match="move 3") as exc:
            plan_joints_batch(Q0, Q1, *LIM, **{name: arr})
        assert (exc.value.argument, exc.value.index) == (name, 2)
        with pytest.raises(InvalidInputError) as exc:
            plan_joints_batch(Q0, Q1, *LIM, **{name: [0.0, bad, 0.0]})
        assert (exc.value.argument, exc.value.index) == (name, 1)
        with pytest.raises(InvalidInputError) as exc:
            plan_joints_batch(Q0, Q1, *LIM, **{name: bad})
        assert exc.value.argument == name and exc.value.index is None


@pytest.mark.parametrize("bad", [True, np.array([[True] * 3] * 5), "0.1", ["0", 0, 0],
                                 [[0.1, 0.2], [0.3]], 1j, None, {"a": 1}])
def test_boundary_not_real_is_typed(bad):
    with pytest.raises(InvalidInputError) as exc:
        plan_joints_batch(Q0, Q1, *LIM, a0=bad)
    assert exc.value.argument == "a0"


@pytest.mark.parametrize("bad", [np.ones(4), np.ones((5, 3)), np.ones(1), [], "3", True,
                                 [1.0, 2.0, np.nan, 1.0, 1.0], np.inf])
def test_duration_of_the_wrong_shape_or_value(bad):
    with pytest.raises(InvalidInputError) as exc:
        plan_joints_batch(Q0, Q1, *LIM, duration=bad)
    assert exc.value.argument == "duration"
    if np.shape(bad) == (5,):
        assert "move 2" in str(exc.value)
    elif np.ndim(bad) and not isinstance(bad, str):
        assert "5 values (per move)" in str(exc.value)


def test_planning_error_names_the_move_and_joint():
    v1 = np.zeros((5, 3))
    v1[3, 1] = 1.5  # above vmax = 1
    with pytest.raises(InvalidInputError, match="move 3") as exc:
        plan_joints_batch(Q0, Q1, *LIM, v1=v1)
    with pytest.raises(InvalidInputError) as ref:
        plan_joints(Q0[3], Q1[3], *LIM, v1=v1[3])
    e, r = exc.value, ref.value
    assert (e.argument, e.index, e.value, e.valid) == (r.argument, r.index, r.value, r.valid)
    assert (e.argument, e.index) == ("v1", 1)
    assert str(e) == f"{r} (move 3)"  # plan_joints' message, naming the move


def test_batch_size_cap_holds_for_state_batches(monkeypatch):
    monkeypatch.setattr(batch_mod, "MAX_BATCH_ELEMENTS", 12)
    with pytest.raises(InvalidInputError, match="GB") as exc:
        plan_joints_batch(np.zeros((5, 3)), np.ones((5, 3)), *LIM, v0=0.1)
    assert exc.value.argument == "Q0"
    assert len(plan_joints_batch(np.zeros((4, 3)), np.ones((4, 3)), *LIM, v0=0.1)) == 4
