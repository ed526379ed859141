"""plan_joints_batch: one vectorised pass equals plan_joints move by move."""

from __future__ import annotations

import numpy as np
import pytest

from scurve_ptp import BatchPlan, plan_joints, plan_joints_batch

# issue 2: batch[i] matches plan_joints (durations 1e-12). Phase times are compared to
# 1e-12 of the move's duration (a tiny phase computed by cancellation may differ by a few
# ulps of T between numpy's and math's sqrt/cbrt), peaks to 1e-12 relative.
RTOL = 1e-12


def random_moves(rng, n_moves, n, lo_d=-9, hi_d=4):
    q0 = rng.uniform(-3.0, 3.0, (n_moves, n))
    d = 10.0 ** rng.uniform(lo_d, hi_d, (n_moves, n)) * rng.choice([-1.0, 1.0], (n_moves, n))
    d[rng.random((n_moves, n)) < 0.15] = 0.0  # joints that do not move
    d[::17] = 0.0  # moves where nothing moves
    return q0, q0 + d


def assert_same(tb, tj):
    assert tb.q0 == tj.q0 and tb.q1 == tj.q1
    assert tb.order == tj.order and tb.sync == tj.sync
    assert tb.duration == pytest.approx(tj.duration, rel=RTOL, abs=0)
    T = max(tj.duration, 1e-300)
    assert np.allclose(tb.phases, tj.phases, rtol=0, atol=RTOL * T)
    pb, pj = np.array(tb.peaks), np.array(tj.peaks)
    assert np.array_equal(np.isinf(pb), np.isinf(pj))
    fin = np.isfinite(pj)
    assert np.allclose(pb[fin], pj[fin], rtol=RTOL, atol=0)
    assert tb.cases == tj.cases


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
@pytest.mark.parametrize("order", [3, 4])
def test_batch_matches_plan_joints_wide_ranges(sync, order):
    rng = np.random.default_rng(100 + order + len(sync))
    n_moves, n = 300, 6
    q0, q1 = random_moves(rng, n_moves, n)
    lim = [10.0 ** rng.uniform(-3, 6, n) for _ in range(4)]
    smax = lim[3] if order == 4 else None
    b = plan_joints_batch(q0, q1, lim[0], lim[1], lim[2], smax, sync=sync)
    assert isinstance(b, BatchPlan) and len(b) == n_moves
    assert b.duration.shape == (n_moves,) and b.phases.shape == (n_moves, n, 4)
    assert np.all(np.isfinite(b.duration)) and np.all(b.phases >= 0)
    for i in range(n_moves):
        tj = plan_joints(q0[i], q1[i], lim[0], lim[1], lim[2], smax, sync=sync)
        assert_same(b[i], tj)
        assert b.duration[i] == pytest.approx(tj.duration, rel=RTOL, abs=0)
    # rows where nothing moves
    assert np.all(b.duration[::17] == 0.0)


def test_batch_scalar_limits_and_indexing():
    rng = np.random.default_rng(3)
    q0, q1 = random_moves(rng, 20, 3, lo_d=-2, hi_d=1)
    b = plan_joints_batch(q0, q1, 1.0, 2.0, 10.0, 100.0)
    assert_same(b[-1], plan_joints(q0[-1], q1[-1], 1.0, 2.0, 10.0, 100.0))
    assert_same(b[np.int64(4)], plan_joints(q0[4], q1[4], 1.0, 2.0, 10.0, 100.0))
    for bad in (20, -21):
        with pytest.raises(IndexError, match="out of range for 20 moves"):
            b[bad]  # noqa: B018
    # a non-integer index is a TypeError saying what an index must be (it used to
    # be "move index slice(...) out of range"); a bool is not a move index
    for bad in (1.5, "0", True, np.bool_(False), None):
        with pytest.raises(TypeError, match="must be an int or a slice"):
            b[bad]  # noqa: B018


def test_batch_slices_give_lists_of_trajectories():
    """plan[a:b:c] is the list [plan[i] for i in range(a, b, c)], each move as
    plan_joints plans it (checked against plan_joints directly)."""
    rng = np.random.default_rng(4)
    q0, q1 = random_moves(rng, 9, 2, lo_d=-2, hi_d=1)
    b = plan_joints_batch(q0, q1, 1.0, 2.0, 10.0, 100.0)
    cases = ((slice(0, 1), [0]), (slice(2, 8, 3), [2, 5]), (slice(-2, None), [7, 8]),
             (slice(None, None, -4), [8, 4, 0]), (slice(5, 2), []),
             (slice(None), list(range(9))))
    for sl, idx in cases:
        got = b[sl]
        assert isinstance(got, list) and len(got) == len(idx)
        for tr, i in zip(got, idx, strict=True):
            assert_same(tr, plan_joints(q0[i], q1[i], 1.0, 2.0, 10.0, 100.0))


def test_batch_trajectory_evaluates_like_plan_joints():
    rng = np.random.default_rng(5)
    q0, q1 = random_moves(rng, 5, 4, lo_d=-1, hi_d=1)
    b = plan_joints_batch(q0, q1, [1, 2, 3, 4], 5.0, 50.0, 500.0, sync="phase")
    for i in range(5):
        tj = plan_joints(q0[i], q1[i], [1, 2, 3, 4], 5.0, 50.0, 500.0, sync="phase")
        t = np.linspace(0, tj.duration, 201)
        for x, y in zip(b[i].evaluate(t), tj.evaluate(t), strict=True):
            assert np.allclose(x, y, rtol=0, atol=1e-9 * max(1.0, np.max(np.abs(y))))


def test_batch_single_move_and_single_joint():
    b = plan_joints_batch([[0.0]], [[1.0]], 1.0, 2.0, 10.0)
    assert b.order == 3 and len(b) == 1
    assert b.duration[0] == plan_joints([0.0], [1.0], 1.0, 2.0, 10.0).duration


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_blocks_are_seamless(monkeypatch, sync):
    """The batch runs in blocks of CHUNK moves: force tiny, uneven blocks and compare."""
    import scurve_ptp.core.batch as batch_mod

    rng = np.random.default_rng(21)
    q0, q1 = random_moves(rng, 103, 4)
    lim = ([1.0, 2.0, 3.0, 4.0], 5.0, [50.0, 60.0, 70.0, 80.0], 500.0)
    whole = plan_joints_batch(q0, q1, *lim, sync=sync)
    monkeypatch.setattr(batch_mod, "CHUNK", 10)
    blocks = plan_joints_batch(q0, q1, *lim, sync=sync)
    for name in ("duration", "phases", "peaks", "reached"):
        assert np.array_equal(getattr(whole, name), getattr(blocks, name)), name
    for i in (0, 9, 10, 55, 102):
        assert_same(blocks[i], plan_joints(q0[i], q1[i], *lim, sync=sync))
    # errors name the move across blocks
    bad = q1.copy()
    bad[57, 2] = -np.inf
    from scurve_ptp import InvalidInputError

    with pytest.raises(InvalidInputError, match="move 57") as exc:
        plan_joints_batch(q0, bad, *lim, sync=sync)
    assert exc.value.index == 2


def test_batch_plan_is_frozen_and_owns_its_positions():
    q0 = np.zeros((3, 2))
    q1 = np.ones((3, 2))
    b = plan_joints_batch(q0, q1, 1.0, 2.0, 10.0, 100.0)
    q1[0, 0] = 5.0  # the caller's array changes; the plan does not
    assert b.q1[0, 0] == 1.0
    for arr in (b.q0, b.q1, b.duration, b.phases, b.peaks, b.reached):
        with pytest.raises(ValueError):
            arr[(0,) * arr.ndim] = 0
