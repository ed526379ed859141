"""IK: FK <-> IK round trips, joint limits at every step, failures within the budget.

The oracle is Pinocchio's forward kinematics, called directly in the tests (independent of
the IK that produced q): a target is the FK of a random in-limit configuration, so it is
reachable by construction.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots_fixtures import bundled, fk_direct, pose_errors, random_q, within_model_limits

import scurve_ptp.robot.ik as ik_mod
from scurve_ptp import IKError, InvalidInputError, ScurvePtpError
from scurve_ptp.robot import load_robot, pose
from scurve_ptp.robot.ik import IKResult, solve_ik

TOL = 1e-6  # [m] and [rad], the default tolerance
BUDGET = 0.5  # [s]: generous, so that a loaded CI machine does not make a test flaky


@pytest.mark.parametrize("name", ["ur5", "panda", "paper5dof"])
def test_round_trip_full_pose(name):
    r = bundled(name)
    rng = np.random.default_rng(42)
    for _ in range(25):
        oMdes = fk_direct(r, random_q(r, rng))
        res = solve_ik(r, oMdes, max_time=BUDGET)
        assert isinstance(res, IKResult)
        dp, dr = pose_errors(fk_direct(r, res.q), oMdes)
        assert dp <= TOL and dr <= TOL
        assert res.position_error == pytest.approx(dp, abs=1e-12)
        assert res.rotation_error == pytest.approx(dr, abs=1e-9)
        assert within_model_limits(r, res.q)


@pytest.mark.parametrize("name", ["paper5dof", "ur5"])
def test_round_trip_position_only(name):
    r = bundled(name)
    rng = np.random.default_rng(7)
    for _ in range(20):
        target = fk_direct(r, random_q(r, rng))
        # Any orientation: only the position is asked for.
        oMdes = pose(target.translation, rpy=rng.uniform(-3, 3, 3))
        res = solve_ik(r, oMdes, position_only=True, max_time=BUDGET)
        dp, _ = pose_errors(fk_direct(r, res.q), oMdes)
        assert dp <= TOL and res.position_only
        assert within_model_limits(r, res.q)


def test_tighter_tolerance_is_met():
    r = bundled("ur5")
    oMdes = fk_direct(r, random_q(r, np.random.default_rng(3)))
    res = solve_ik(r, oMdes, tol=1e-9, max_time=BUDGET)
    dp, dr = pose_errors(fk_direct(r, res.q), oMdes)
    assert dp <= 1e-9 and dr <= 1e-9


def test_seed_at_solution_returns_it_immediately():
    r = bundled("panda")
    q = random_q(r, np.random.default_rng(5))
    res = solve_ik(r, fk_direct(r, q), q_seed=q)
    assert res.iterations == 0 and res.restarts == 0
    np.testing.assert_array_equal(res.q, q)


def _record_iterates(monkeypatch):
    seen: list[np.ndarray] = []
    original = ik_mod._Solver._error

    def spy(self, q):
        seen.append(np.array(q))
        return original(self, q)

    monkeypatch.setattr(ik_mod._Solver, "_error", spy)
    return seen


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), reach=st.floats(0.2, 1.6),
       name=st.sampled_from(["ur5", "panda", "paper5dof"]))
def test_every_iterate_within_limits(seed, reach, name):
    """Every configuration the solver evaluates — reachable target or not — is within limits."""
    r = bundled(name)
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=3)
    oMdes = pose(reach * direction / np.linalg.norm(direction), rpy=rng.uniform(-3, 3, 3))
    # A seed on the limits (a corner of the box; a seed outside them is an error now).
    lo, hi = r.model.lowerPositionLimit, r.model.upperPositionLimit
    q_seed = np.where(rng.random(r.nq) < 0.5, lo, hi)
    with pytest.MonkeyPatch.context() as mp:
        seen = _record_iterates(mp)
        try:
            res = solve_ik(r, oMdes, q_seed, max_time=0.01)
            q_out = res.q
        except IKError as exc:
            q_out = exc.q
    assert seen, "the solver evaluated no configuration"
    for q in seen:
        assert within_model_limits(r, q)
    assert within_model_limits(r, q_out)


def test_unreachable_pose_raises_within_budget():
    # 1.15 m from the shoulder (z = 0.089159 m, UR5 DH d1): beyond the UR5's reach (about
    # 0.95 m to tool0, see test_robot's reach test) but within the sure bound (1.24 m), so
    # the solver restarts until its budget (a target beyond the bound fails at once:
    # test_target_beyond_the_sure_bound_fails_fast).
    r = bundled("ur5")
    oMdes = pose([1.15, 0.0, 0.089159])
    budget = 0.05
    t0 = time.perf_counter()
    with pytest.raises(IKError) as exc:
        solve_ik(r, oMdes, max_time=budget)
    elapsed = time.perf_counter() - t0
    # It restarts until the budget is spent, then stops: one iteration (~30 us) may run past
    # the deadline. The upper bound is loose (0.25 s) so that a loaded CI machine passes; it
    # still fails a solver that ignores its budget (e.g. runs every attempt to the end).
    assert budget <= elapsed <= budget + 0.25
    assert exc.value.args[0].count("restarts") == 1
    err = exc.value
    assert isinstance(err, ScurvePtpError)
    assert within_model_limits(r, err.q)
    # The best residual is at least the distance beyond the reach (1.15 - 0.96 m).
    assert err.position_error > 0.15
    msg = str(err)
    assert "mm" in msg and "deg" in msg
    assert f"{err.position_error * 1e3:.4g} mm" in msg
    assert f"{math.degrees(err.rotation_error):.4g} deg" in msg
    dp, dr = pose_errors(fk_direct(r, err.q), oMdes)
    assert dp == pytest.approx(err.position_error, rel=1e-9)


def test_unreachable_orientation_for_5dof():
    # The yaw joint puts the whole pitch chain, the TCP and the roll (tool x) axis in one
    # vertical plane. A TCP at azimuth atan2(0.25, 0.44) = 0.517 rad with a horizontal tool x
    # axis at azimuth 1.2 rad (rpy yaw) is outside that plane: unreachable for any q.
    r = bundled("paper5dof")
    M0 = fk_direct(r, np.zeros(5))
    oMdes = pose(M0.translation + [0.0, 0.25, 0.0], rpy=(0.0, 0.0, 1.2))
    with pytest.raises(IKError) as exc:
        solve_ik(r, oMdes, max_time=0.02)
    assert within_model_limits(r, exc.value.q)


@pytest.mark.parametrize("kwargs,arg", [
    (dict(tol=0.0), "tol"), (dict(tol=math.nan), "tol"), (dict(max_time=-1.0), "max_time"),
    (dict(max_iterations=0), "max_iterations"), (dict(max_restarts=-1), "max_restarts"),
    (dict(max_restarts=True), "max_restarts"), (dict(max_iterations=2.0), "max_iterations"),
])
def test_invalid_arguments(kwargs, arg):
    r = bundled("ur5")
    with pytest.raises(InvalidInputError) as exc:
        solve_ik(r, r.fk(r.home), **kwargs)
    assert exc.value.argument == arg


def test_invalid_pose_and_seed():
    r = bundled("ur5")
    with pytest.raises(InvalidInputError, match="oMdes"):
        solve_ik(r, np.eye(3))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(InvalidInputError, match="R\\^T R"):
        solve_ik(r, bad)
    with pytest.raises(InvalidInputError, match="q_seed"):
        solve_ik(r, r.fk(r.home), q_seed=[0.0, 1.0])
    with pytest.raises(InvalidInputError, match="q_seed"):
        solve_ik(r, r.fk(r.home), q_seed=[0.0, math.nan, 0, 0, 0, 0])


def test_matrix_goal_same_as_se3():
    r = bundled("ur5")
    M = fk_direct(r, random_q(r, np.random.default_rng(11)))
    # this target needs restarts; the default budget is a count, so both forms make the
    # same seeded restarts whatever the machine's load
    a = solve_ik(r, M)
    b = solve_ik(r, M.homogeneous)
    np.testing.assert_array_equal(a.q, b.q)  # deterministic (seeded restarts)


class _SlowClock:
    """A stand-in for the ``time`` module whose clock runs 1 s per call: a machine so loaded
    that every iteration takes a second of wall time."""

    def __init__(self) -> None:
        self.now = 0.0

    def perf_counter(self) -> float:
        self.now += 1.0
        return self.now


def _needs_restarts(r, n: int) -> pin.SE3:
    """The FK (Pinocchio, here) of the first random configuration whose pose the solver
    reaches only after ``n`` or more restarts from home."""
    rng = np.random.default_rng(3)
    for _ in range(500):
        M = fk_direct(r, random_q(r, rng))
        if solve_ik(r, M).restarts >= n:
            return M
    raise AssertionError("no target needing restarts found")


def test_default_budget_does_not_depend_on_the_clock(monkeypatch):
    """Default solves count restarts, not milliseconds: on a machine slowed down 30 000
    times the same target gives the same q after the same restarts and iterations (with
    the former 50 ms default, the first iteration exhausted the budget: an IKError)."""
    r = bundled("ur5")
    M = _needs_restarts(r, 3)
    ref = solve_ik(r, M)
    monkeypatch.setattr(ik_mod, "time", _SlowClock())
    res = solve_ik(r, M)
    np.testing.assert_array_equal(res.q, ref.q)
    assert (res.restarts, res.iterations) == (ref.restarts, ref.iterations)
    dp, dr = pose_errors(fk_direct(r, res.q), M)
    assert dp <= TOL and dr <= TOL
    with pytest.raises(IKError, match=r"budget max_time 5e\+03 ms\)"):  # a deadline still is
        solve_ik(r, M, max_time=5.0)


def test_default_budget_failure_is_a_count_of_restarts(monkeypatch):
    """An unreachable target (1.15 m from the shoulder, within the sure bound) fails after
    MAX_RESTARTS restarts, with the same best configuration on every call and any clock."""
    r = bundled("ur5")
    oMdes = pose([1.15, 0.0, 0.089159])
    with pytest.raises(IKError) as first:
        solve_ik(r, oMdes)
    msg = str(first.value)
    assert f"in {ik_mod.MAX_RESTARTS} restarts" in msg
    assert f"budget max_restarts={ik_mod.MAX_RESTARTS})" in msg
    monkeypatch.setattr(ik_mod, "time", _SlowClock())
    with pytest.raises(IKError) as again:
        solve_ik(r, oMdes)
    np.testing.assert_array_equal(again.value.q, first.value.q)
    assert again.value.position_error == first.value.position_error
    with pytest.raises(IKError, match="in 3 restarts"):
        solve_ik(r, oMdes, max_restarts=3)


# -- regressions -------------------------------------------------------------------------
def test_one_dof_prismatic(tmp_path):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, "prismatic")
    # The tool is at (0.5, 0, q), identity rotation (see one_dof_robot): q = 0.3.
    res = solve_ik(r, pose([0.5, 0.0, 0.3]), q_seed=[0.0], max_time=BUDGET)
    assert res.q[0] == pytest.approx(0.3, abs=TOL)
    res = solve_ik(r, pose([0.5, 0.0, -0.2]), position_only=True, max_time=BUDGET)
    assert res.q[0] == pytest.approx(-0.2, abs=TOL)


def test_one_dof_continuous(tmp_path):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, "continuous")
    th = 2.5  # the tool at (0.5 cos θ, 0.5 sin θ, 0), rotated by θ about z
    res = solve_ik(r, pose([0.5 * math.cos(th), 0.5 * math.sin(th), 0.0], rpy=(0, 0, th)),
                   max_time=BUDGET)
    np.testing.assert_allclose(res.q, [math.cos(th), math.sin(th)], atol=1e-6)


def test_seed_outside_limits_is_an_error():
    r = bundled("paper5dof")
    with pytest.raises(InvalidInputError, match=r"q_seed.*\[-2\.094, 2\.094\]") as exc:
        solve_ik(r, r.fk(r.home), q_seed=[0.0, 0.0, 0.0, 2.5, 0.0])
    assert exc.value.argument == "q_seed" and exc.value.index == 3
    assert r.joint_names[3] in str(exc.value)


def test_fewer_than_six_joints_hint_position_only():
    r = bundled("paper5dof")
    M0 = fk_direct(r, np.zeros(5))
    oMdes = pose(M0.translation + [0.0, 0.25, 0.0], rpy=(0.0, 0.0, 1.2))
    with pytest.raises(IKError, match="position_only=True") as exc:
        solve_ik(r, oMdes, max_time=0.02)
    assert "5 joints" in str(exc.value)


def test_target_beyond_reach_says_outside_workspace():
    r = bundled("ur5")
    with pytest.raises(IKError, match="outside the workspace"):
        solve_ik(r, pose([3.0, 0.0, 0.4]), max_time=0.01)


def test_bad_robot_and_seed_types():
    r = bundled("ur5")
    with pytest.raises(InvalidInputError) as exc:
        solve_ik("ur5", r.fk(r.home))
    assert exc.value.argument == "robot"
    with pytest.raises(InvalidInputError) as exc:
        solve_ik(r, r.fk(r.home), seed="x")
    assert exc.value.argument == "seed"


# -- edge cases --------------------------------------------------------------------------
def _shoulder(r):
    """World position of the UR5's first joint, by Pinocchio FK here (fresh Data)."""
    data = r.model.createData()
    pin.forwardKinematics(r.model, data, r.home)
    return np.array(data.oMi[1].translation)


def test_target_beyond_the_sure_bound_fails_fast():
    """a target beyond Reach.bound raises at once, without iterating,
    and without computing the sampled reach (2000 FKs, ~24 ms) on a fresh robot."""
    r = load_robot("ur5")  # fresh: nothing cached
    oMdes = pose([3.0, 0.0, 0.5])
    budget = 5.0
    t0 = time.perf_counter()
    with pytest.raises(IKError) as exc:
        solve_ik(r, oMdes, max_time=budget)
    elapsed = time.perf_counter() - t0
    assert elapsed < 0.5  # a budget-spending solver takes >= 5 s
    assert "reach" not in vars(r)  # the sampled estimate was not computed
    err = exc.value
    msg = str(err)
    assert "outside the workspace" in msg and "0 iterations" in msg
    dist = float(np.linalg.norm(oMdes.translation - _shoulder(r)))
    assert f"{(dist - r.reach.bound) * 1e3:.4g} mm" in msg
    # The error still carries a configuration and its own residuals (the seed, home).
    assert within_model_limits(r, err.q)
    dp, dr = pose_errors(fk_direct(r, err.q), oMdes)
    assert dp == pytest.approx(err.position_error, rel=1e-9)
    assert dr == pytest.approx(err.rotation_error, abs=1e-9)
    assert err.position_error > 1.9  # at least 3.03 - 1.24 m
    assert f"{err.position_error * 1e3:.4g} mm" in msg
    with pytest.raises(IKError, match="outside the workspace"):
        solve_ik(r, oMdes, position_only=True, max_time=budget)


def test_failure_does_not_compute_the_sampled_reach_past_the_deadline():
    """the 'probably outside' hint uses the sampled reach only when it
    is already known; on a fresh robot a failure does not spend ~24 ms after the deadline."""
    r = load_robot("ur5")
    with pytest.raises(IKError) as exc:
        solve_ik(r, pose([1.15, 0.0, 0.089159]), max_time=0.01)
    assert "reach" not in vars(r)
    assert "probably outside" not in str(exc.value)
    _ = r.reach  # now known: the hint uses it
    with pytest.raises(IKError, match="probably outside the workspace"):
        solve_ik(r, pose([1.15, 0.0, 0.089159]), max_time=0.01)


def test_position_only_failure_reports_no_rotation():
    """a position-only failure reports the position residual only."""
    r = bundled("ur5")
    with pytest.raises(IKError) as exc:
        solve_ik(r, pose([1.15, 0.0, 0.089159]), position_only=True, max_time=0.01)
    msg = str(exc.value)
    assert "did not reach the position" in msg
    assert f"best residual {exc.value.position_error * 1e3:.4g} mm (tolerance" in msg
    assert "deg" not in msg
