"""Inputs that are wrong but used to be accepted, or right but crashed untyped (issue 8).

One validation for both layers: bools, text, complex numbers and masked arrays are refused
wherever a number is expected, with an InvalidInputError naming the argument.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import scurve_ptp.core.batch as batch_mod
from scurve_ptp import (
    InvalidInputError,
    load_robot,
    plan_axis,
    plan_joints,
    plan_joints_batch,
    plan_ptp,
    pose,
)

LIM = (1.0, 2.0, 10.0, 100.0)


@pytest.mark.parametrize("value, what", [
    (np.complex128(1 + 2j), "complex"),
    (np.array("2.5"), "string"),
    (np.array(True), "bool"),
    (10**400, "overflows"),
])
def test_plan_axis_refuses_what_is_not_a_real_number(value, what):
    with pytest.raises(InvalidInputError, match=what) as exc:
        plan_axis(value, 3.0, *LIM)
    assert exc.value.argument == "q0"
    assert len(str(exc.value)) < 200  # 10**400 is shown short, not as 401 digits


def test_limits_refuse_complex_and_huge_ints():
    with pytest.raises(InvalidInputError, match="complex") as exc:
        plan_joints([0, 0], [1, 1], [1 + 1j, 1], 2, 10, 100)
    assert exc.value.argument == "vmax"
    with pytest.raises(InvalidInputError, match="overflows") as exc:
        plan_axis(0, 1, 10**400, 2, 10, 100)
    assert exc.value.argument == "vmax"


@pytest.mark.parametrize("call, argument, index", [
    (lambda b: plan_joints([b, 0], [1, 1], *LIM), "q0", 0),
    (lambda b: plan_joints([0, 0], [1, b], *LIM), "q1", 1),
    (lambda b: plan_joints([0, 0], [1, 1], [1, b], 2, 10, 100), "vmax", 1),
    (lambda b: plan_joints([0, 0], [1, 1], 1, 2, 10, [100, b]), "smax", 1),
    (lambda b: plan_joints([0, 0], [1, 1], *LIM, v0=[b, 0]), "v0", 0),
    (lambda b: plan_joints([0, 0], [1, 1], *LIM, a1=[0, b]), "a1", 1),
    (lambda b: plan_joints_batch([[b, 0]], [[1, 1]], *LIM), "Q0", 0),
    (lambda b: plan_joints_batch([[0, 0]], [[1, 1]], [1, b], 2, 10, 100), "vmax", 1),
])
def test_huge_ints_in_vectors_name_the_joint(call, argument, index):
    """An int beyond the float range inside a vector: a typed error naming the argument and
    the joint, shown short (it used to be a bare OverflowError from float())."""
    with pytest.raises(InvalidInputError, match="overflows a float") as exc:
        call(10**400)
    assert exc.value.argument == argument and exc.value.index == index
    assert len(str(exc.value)) < 200


def test_ints_just_below_the_float_overflow_are_accepted():
    """float() overflows only at 2**1024 - 2**970 (rounding), not at int(float max): an int
    between the two is a float, and the slow path (a numpy scalar beside it) says the same."""
    big = 2**1024 - 2**970 - 1  # the largest int that rounds (down) to the largest float
    assert float(big) == float(np.finfo(float).max)
    for v in ([1, big], [np.float16(1), big]):
        assert plan_joints([0, 0], [1, 1], v, 2, 10, 100).duration > 0.0


@pytest.mark.parametrize("smax", [None, 100.0])
def test_durations_too_long_for_floats_are_typed(smax):
    """A given duration whose polynomials overflow a float (1e100 s from a moving start): a
    typed error on the duration, not a bare OverflowError from inside the solver."""
    for call in (lambda: plan_axis(0, 1, 1, 2, 10, smax, v0=0.2, duration=1e100),
                 lambda: plan_joints([0, 0], [1, 2], 1, 2, 10, smax, duration=1e100)):
        with pytest.raises(InvalidInputError) as exc:
            call()
        assert exc.value.argument == "duration"


@pytest.mark.parametrize("t", ["abc", 1j, np.ma.masked_array([0.1, 0.2], [0, 1]), True])
def test_evaluate_refuses_what_is_not_a_time(t):
    with pytest.raises(InvalidInputError) as exc:
        plan_axis(0, 1, *LIM).evaluate(t)
    assert exc.value.argument == "t"


def test_masked_positions_are_refused():
    with pytest.raises(InvalidInputError, match="masked") as exc:
        plan_joints(np.ma.masked_array([0.0, 0.0], [0, 1]), [1, 1], *LIM)
    assert exc.value.argument == "q0"


def test_time_scaled_that_overflows_is_typed():
    p = plan_axis(0, 1, *LIM)
    with pytest.raises(InvalidInputError, match="overflow") as exc:
        p.time_scaled(1e308)
    assert exc.value.argument == "lam"
    assert math.isfinite(p.time_scaled(1e300).duration)


def test_batch_too_large_is_refused_up_front(monkeypatch):
    """The estimate comes before any allocation (a 5e7-move batch would take ~25 GB)."""
    monkeypatch.setattr(batch_mod, "MAX_BATCH_ELEMENTS", 12)
    with pytest.raises(InvalidInputError, match="GB") as exc:
        plan_joints_batch(np.zeros((3, 6)), np.ones((3, 6)), *LIM)
    assert exc.value.argument == "Q0"
    assert len(plan_joints_batch(np.zeros((2, 6)), np.ones((2, 6)), *LIM)) == 2


def test_segment_shorter_than_the_time_resolution_keeps_its_limits():
    """Ts = 1.8e-13 s inside an 11 083 s move (the duration's float spacing is 1.8e-12 s):
    a time rounded past the tiny segment's end used to extrapolate its snap polynomial,
    |j| = 9 jmax. Evaluated within each segment's own length, the jerk stays bounded."""
    args = (0, 232.58897501674693, 0.02117927467848461, 160393.73913402727,
            8.255848609426312e-06, 45402608.51461801)
    p = plan_axis(*args)
    jmax = args[4]
    assert p.phases.Ts < np.spacing(p.duration)  # the case the test is about
    t = np.concatenate([[11083.212978165537], p.knots,
                        p.knots[-1] - np.arange(1, 50) * np.spacing(p.duration)])
    _, v, a, j, _ = p.evaluate(t)
    assert np.all(np.abs(j) <= jmax * (1 + 1e-9))
    assert np.all(np.abs(v) <= args[2] * (1 + 1e-9))
    assert np.all(np.abs(a) <= args[3] * (1 + 1e-9))


DOWN = (math.pi, 0.0, 0.0)


@pytest.mark.parametrize("kw", [
    {"position_only": "yes"}, {"order": 3.0}, {"order": True}, {"velocity_scaling": "0.5"},
    {"acceleration_scaling": np.array("0.5")}, {"velocity_scaling": 0.5 + 0j},
])
def test_plan_ptp_options_use_the_core_rules(ur5, kw):
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(ur5, pose((0.3, 0.35, 0.25), rpy=DOWN), **kw)
    assert exc.value.argument == next(iter(kw))


def test_goal_of_bools_is_not_a_configuration(ur5):
    with pytest.raises(InvalidInputError, match="bools") as exc:
        plan_ptp(ur5, [True] * 6)
    assert exc.value.argument == "goal"


def test_pose_of_bools_and_text_is_refused():
    with pytest.raises(InvalidInputError) as exc:
        pose([True, "1", 0])
    assert exc.value.argument == "xyz"


def test_seed_none_plans(ur5):
    plan = plan_ptp(ur5, pose((0.3, 0.35, 0.25), rpy=DOWN), seed=None)
    assert plan.check.ok


def test_tcp_speed_limit_search_is_bounded_for_slow_moves(ur5):
    """velocity_scaling 0.01 makes a 157 s move; the peak-speed search used to sample every
    candidate at 1 ms (4 s). The joint-speed bound shows the limit cannot bind."""
    goal, start = pose((0.3, 0.35, 0.25), rpy=DOWN), pose((0.4, -0.3, 0.4), rpy=DOWN)
    plan_ptp(ur5, goal, start, velocity_scaling=0.01, tcp_speed_limit=0.25)  # warm caches
    t0 = time.perf_counter()
    plan = plan_ptp(ur5, goal, start, velocity_scaling=0.01, tcp_speed_limit=0.25)
    elapsed = time.perf_counter() - t0
    assert plan.time_scale == 1.0 and plan.check.tcp_peak_speed <= 0.25
    assert elapsed < 0.5  # 50 ms target measured in benchmarks; generous on a shared machine


def test_tcp_speed_limit_is_met_exactly_when_it_binds(ur5):
    rng = np.random.default_rng(3)
    for _ in range(10):
        goal = ur5.fk(ur5.random_configuration(rng))
        plan = plan_ptp(ur5, goal, tcp_speed_limit=0.1, collisions="ignore")
        assert plan.check.ok, plan.check.problems
        if plan.time_scale > 1.0:
            assert plan.check.tcp_peak_speed == pytest.approx(0.1, rel=1e-9)


def test_subnormal_robot_limit_is_refused_at_load():
    """acceleration=1e-320 used to load and then be blamed on velocity_scaling."""
    with pytest.raises(InvalidInputError, match="normal float") as exc:
        load_robot("ur5", acceleration=1e-320)
    assert exc.value.argument == "acceleration"


def test_batch_with_boundary_states_plans_them():
    """plan_joints_batch takes boundary states (planned like plan_joints, move by move); a
    boundary array of the wrong shape is a typed error naming it."""
    b = plan_joints_batch(np.zeros((2, 3)), np.ones((2, 3)), 1, 1, 1, v0=np.full((2, 3), 0.5))
    assert b.state_to_state.all()
    ref = plan_joints(np.zeros(3), np.ones(3), 1, 1, 1, v0=np.full(3, 0.5))
    assert b[1].duration == ref.duration
    with pytest.raises(InvalidInputError) as exc:
        plan_joints_batch(np.zeros((2, 3)), np.ones((2, 3)), 1, 1, 1, v0=np.ones((2, 2)))
    assert exc.value.argument == "v0"
    assert len(plan_joints_batch(np.zeros((2, 3)), np.ones((2, 3)), 1, 1, 1, a1=0.0)) == 2


def test_joint_trajectory_state_to_replan_from():
    """traj.state(t) on a rest-to-rest trajectory gives (q, v, a, j) to re-plan from; the
    re-plan starts exactly there (the state-to-state planner's start is the given state)."""
    tr = plan_joints([0, 0, 0], [1.2, -0.8, 0.5], 1.0, 2.0, 10.0)
    q, v, a, j = tr.state(0.4 * tr.duration)
    assert q.shape == v.shape == (3,)
    re = plan_joints(q, [-0.4, 0.6, 1.5], 1.0, 2.0, 10.0, v0=v, a0=a)
    q2, v2, a2, _ = re.state(0.0)
    np.testing.assert_allclose(np.concatenate([q2, v2, a2]), np.concatenate([q, v, a]),
                               rtol=0, atol=1e-12)


@pytest.mark.parametrize("robot_name, value", [
    # 7 numbers to the 7-joint Panda: xyz + quaternion, read as joints (joint 4 out of range)
    ("panda", [0.4, 0.1, 0.5, 1.0, 0.0, 0.0, 0.0]),
    # 6 numbers to the 6-joint UR5: xyz + rpy, read as joints (joint 4 beyond 2 pi)
    ("ur5", [0.4, 0.1, 0.5, 7.0, 0.0, 0.0]),
])
@pytest.mark.parametrize("argument", ["goal", "start"])
def test_a_pose_read_as_joints_says_how_to_give_a_pose(robot_name, value, argument):
    """Where a flat list could be a pose or the robot's joints, it is read as joints; when
    those fail, the error still names the joint and also says how to give a pose."""
    robot = load_robot(robot_name)
    kw = {"goal": value} if argument == "goal" else {"goal": robot.home, "start": value}
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(robot, **kw)
    msg = str(exc.value)
    assert exc.value.argument == argument and exc.value.index == 3
    assert exc.value.what == robot.joint_names[3] and robot.joint_names[3] in msg
    assert "pose((x, y, z), quat=" in msg and f"{robot.nq} numbers" in msg
    assert "\n" not in msg
