"""plan_ptp: goals reached (FK in the test), continuous joints, scaling, TCP speed limit."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots_fixtures import (
    TABLE3_GOAL,
    bundled,
    fk_direct,
    kinova,
    pose_errors,
    random_q,
    tcp_states,
    within_model_limits,
)

from scurve_ptp import IKError, InvalidInputError, load_robot
from scurve_ptp.core.axis import plan_axis
from scurve_ptp.core.joints import plan_joints
from scurve_ptp.motion.ptp import PTPPlan, plan_ptp
from scurve_ptp.robot import pose

GOAL_TOL = 1e-6  # [m] and [rad]


def _end_errors(plan: PTPPlan, goal: pin.SE3) -> tuple[float, float]:
    """Pose error of the plan's last sample and of its state at t = duration (FK here)."""
    _, q, *_ = plan.sample(0.01)
    q_T = plan.evaluate([plan.duration])[0][0]
    e1 = pose_errors(fk_direct(plan.robot, q[-1]), goal)
    e2 = pose_errors(fk_direct(plan.robot, q_T), goal)
    return max(e1[0], e2[0]), max(e1[1], e2[1])


@pytest.mark.parametrize("name", ["ur5", "panda", "paper5dof"])
def test_plan_reaches_goal_pose(name):
    r = bundled(name)
    rng = np.random.default_rng(2024)
    for _ in range(6):
        goal = fk_direct(r, random_q(r, rng, margin=0.05))
        plan = plan_ptp(r, goal, ik_max_time=0.5)
        dp, dr = _end_errors(plan, goal)
        assert dp <= GOAL_TOL and dr <= GOAL_TOL
        assert plan.goal_pose is not None
        assert within_model_limits(r, plan.q_goal)
        np.testing.assert_array_equal(plan.q_start, r.home)
        assert plan.check.ok, str(plan.check)


def test_sample_shapes_and_ends():
    r = bundled("panda")
    goal = fk_direct(r, random_q(r, np.random.default_rng(8), margin=0.1))
    plan = plan_ptp(r, goal)
    t, q, v, a, j, s = plan.sample(0.002)
    n = len(t)
    assert t[0] == 0.0 and t[-1] == plan.duration
    assert q.shape == (n, r.nq) and all(x.shape == (n, r.nv) for x in (v, a, j, s))
    np.testing.assert_allclose(q[0], plan.q_start, atol=1e-15)
    np.testing.assert_allclose(q[-1], plan.q_goal, atol=1e-12)
    for x in (v, a, j, s):
        np.testing.assert_array_equal(x[0], 0.0)
        np.testing.assert_allclose(x[-1], 0.0, atol=1e-9)
    assert plan.duration == plan.trajectory.duration
    np.testing.assert_allclose(plan.delta, pin.difference(r.model, plan.q_start, plan.q_goal),
                               atol=1e-12)


def test_candidates_distinct_sorted_and_valid():
    r = bundled("ur5")
    goal = fk_direct(r, random_q(r, np.random.default_rng(21), margin=0.1))
    plan = plan_ptp(r, goal, candidates=8, ik_max_time=0.5)
    cands = plan.candidates
    assert len(cands) >= 1
    durations = [c.duration for c in cands]
    assert durations == sorted(durations)
    assert plan.duration == pytest.approx(durations[0], rel=1e-12)
    for c in cands:
        dp, dr = pose_errors(fk_direct(r, c.q), goal)
        assert dp <= GOAL_TOL and dr <= GOAL_TOL
        assert within_model_limits(r, c.q)
    for i in range(len(cands)):
        for k in range(i + 1, len(cands)):
            assert np.max(np.abs(cands[i].q - cands[k].q)) > 1e-4
    # The plan is the fastest candidate: every candidate's duration recomputed here with
    # plan_joints (independent of the sort), the plan's duration is their minimum and its
    # goal is the argmin candidate's configuration.
    recomputed = [plan_joints(np.zeros(r.nv), pin.difference(r.model, plan.q_start, c.q),
                              r.velocity, r.acceleration, r.jerk, r.snap).duration
                  for c in cands]
    assert plan.duration == pytest.approx(min(recomputed), rel=1e-12)
    best = cands[int(np.argmin(recomputed))]
    np.testing.assert_allclose(plan.q_goal, best.q, rtol=0, atol=1e-12)


def test_configuration_goal_reproduces_table4():
    # Table 3's move with s = 400 rad/s^4 takes 1.3461 s (paper Table 4; docs/errata.md).
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    assert plan.duration == pytest.approx(1.3461, abs=5e-5)
    assert plan.goal_pose is None and len(plan.candidates) == 1
    np.testing.assert_allclose(plan.q_goal, TABLE3_GOAL, atol=0)
    assert plan.check.ok


def test_paper5dof_reachable_full_pose_and_start_pose():
    r = bundled("paper5dof")
    q_goal = np.array(TABLE3_GOAL)
    goal = fk_direct(r, q_goal)
    plan = plan_ptp(r, goal.homogeneous)  # a 4x4 matrix works too
    dp, dr = _end_errors(plan, goal)
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    # A start given as a pose.
    start = fk_direct(r, np.array([0.2, 0.1, 0.3, -0.2, 0.1]))
    plan2 = plan_ptp(r, goal, start=start)
    dp0, dr0 = pose_errors(fk_direct(r, plan2.q_start), start)
    assert dp0 <= GOAL_TOL and dr0 <= GOAL_TOL
    assert plan2.start_pose is not None


def test_position_only_goal_for_5dof():
    r = bundled("paper5dof")
    target = fk_direct(r, np.array([0.4, 0.3, 0.5, 0.2, 0.0])).translation
    plan = plan_ptp(r, pose(target, rpy=(1.0, 2.0, 3.0)), position_only=True)
    end = fk_direct(r, plan.sample(0.01)[1][-1])
    assert np.linalg.norm(end.translation - target) <= GOAL_TOL
    assert plan.check.ok


def test_continuous_joint_takes_the_short_way():
    # Kinova joint 1 is continuous: from +3.0 rad to -3.0 rad the short way is +0.283 rad
    # through pi (2 pi - 6), not -6 rad through 0.
    r = kinova()
    rng = np.random.default_rng(4)
    q0 = random_q(r, rng, margin=0.3)
    q1 = q0.copy()
    i = r.model.joints[1].idx_q
    assert r.model.joints[1].nq == 2
    q0[i:i + 2] = math.cos(3.0), math.sin(3.0)
    q1[i:i + 2] = math.cos(-3.0), math.sin(-3.0)
    plan = plan_ptp(r, q1, start=q0)
    assert plan.trajectory.q1[0] == pytest.approx(2 * math.pi - 6.0, abs=1e-12)
    _, q, *_ = plan.sample(0.005)
    theta = np.arctan2(q[:, i + 1], q[:, i])
    assert np.min(np.abs(theta)) >= 3.0 - 1e-9  # never goes near 0
    goal = fk_direct(r, q1)
    dp, dr = _end_errors(plan, goal)
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    # The continuous joint's own move lasts what a 0.283 rad S-curve lasts.
    ax = plan_axis(0.0, 2 * math.pi - 6.0, r.velocity[0], r.acceleration[0], r.jerk[0],
                   r.snap[0])
    assert plan.trajectory.axes[0].duration <= plan.duration + 1e-12
    assert ax.duration <= plan.duration + 1e-12
    assert plan.check.ok


def test_continuous_joint_pose_goal():
    r = kinova()
    rng = np.random.default_rng(9)
    goal = fk_direct(r, random_q(r, rng, margin=0.3))
    plan = plan_ptp(r, goal, start=random_q(r, rng, margin=0.3), ik_max_time=0.5)
    dp, dr = _end_errors(plan, goal)
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    # Every tangent move of a continuous joint is the short way: |delta| <= pi.
    for jm in r.model.joints[1:]:
        if jm.nq == 2:
            assert abs(plan.delta[jm.idx_v]) <= math.pi + 1e-12


def test_velocity_scaling_half_doubles_duration_exactly():
    """velocity_scaling=0.5 doubles the duration exactly (a speed override).

    Derivation: plan_ptp plans with (f v, f^2 a, f^3 j, f^4 s). With f = 1/2 these are
    (v/λ, a/λ², j/λ³, s/λ⁴) for λ = 2, under which the time-optimal profile is the original
    one with every phase time multiplied by λ, so q_scaled(λ t) = q(t), v_scaled(λ t) =
    v(t) / λ and T_scaled = λ T (the paper's synchronisation argument, Algorithm 1 step 5).
    """
    r = bundled("ur5")
    goal = fk_direct(r, random_q(r, np.random.default_rng(12), margin=0.1))
    base = plan_ptp(r, goal, candidates=1)
    slow = plan_ptp(r, goal, candidates=1, velocity_scaling=0.5)
    assert slow.duration == pytest.approx(2.0 * base.duration, rel=1e-12)
    t = np.linspace(0.0, base.duration, 57)
    np.testing.assert_allclose(slow.evaluate(2.0 * t)[0], base.evaluate(t)[0], atol=1e-12)
    np.testing.assert_allclose(slow.evaluate(2.0 * t)[1], base.evaluate(t)[1] / 2, atol=1e-12)
    np.testing.assert_allclose(slow.limits[0], 0.5 * r.velocity, rtol=1e-15, atol=0)
    np.testing.assert_allclose(slow.limits[1], 0.25 * r.acceleration, rtol=1e-15, atol=0)


def test_acceleration_scaling_alone_keeps_velocity_limit():
    """acceleration_scaling=0.25 alone: T < T' <= 2 T, velocity limits unchanged.

    The profile at (v/2, a/4, j/8, s/16) takes exactly 2 T and is admissible under the
    looser (v, a/4, j/8, s/16), and the time-optimal profile under those is no longer; it is
    strictly longer than T because the acceleration phases (non-empty here) slow down.
    """
    r = bundled("panda")
    goal = fk_direct(r, random_q(r, np.random.default_rng(13), margin=0.1))
    base = plan_ptp(r, goal, candidates=1)
    slow = plan_ptp(r, goal, candidates=1, acceleration_scaling=0.25)
    assert base.duration < slow.duration <= 2.0 * base.duration * (1 + 1e-12)
    peaks = slow.check.peaks
    assert np.all(peaks[:, 1] <= 0.25 * r.acceleration * (1 + 1e-9))
    np.testing.assert_allclose(slow.limits[0], r.velocity, rtol=1e-15, atol=0)


def test_acceleration_scaling_scales_jerk_and_snap_dimensionally():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL), acceleration_scaling=0.25)
    np.testing.assert_allclose(plan.limits[0], r.velocity, rtol=1e-15, atol=0)
    np.testing.assert_allclose(plan.limits[1], r.acceleration * 0.25, rtol=1e-15, atol=0)
    np.testing.assert_allclose(plan.limits[2], r.jerk * 0.125, rtol=1e-15, atol=0)
    np.testing.assert_allclose(plan.limits[3], r.snap * 0.0625, rtol=1e-15, atol=0)


@pytest.mark.parametrize("name", ["ur5", "paper5dof"])
def test_tcp_speed_limit_met_by_exact_stretch(name):
    r = bundled(name)
    goal = fk_direct(r, random_q(r, np.random.default_rng(31), margin=0.1))
    free = plan_ptp(r, goal, candidates=1)
    limit = 0.5 * free.check.tcp_peak_speed
    plan = plan_ptp(r, goal, candidates=1, tcp_speed_limit=limit)
    # Independent finite differences of Pinocchio FK on a fine grid (0.2 ms).
    t = np.arange(0.0, plan.duration, 2e-4)
    q = plan.evaluate(t)[0]
    p = np.array([fk_direct(r, qi).translation for qi in q])
    fd_speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)
    assert fd_speed.max() <= limit * (1 + 1e-6)
    assert fd_speed.max() >= limit * 0.99  # the stretch is not more than needed
    assert plan.check.tcp_peak_speed <= limit * (1 + 1e-9)
    assert plan.check.ok
    # Exact stretch: T' = λ T with λ = peak / limit = 2.
    assert plan.time_scale == pytest.approx(2.0, rel=1e-6)
    assert plan.duration == pytest.approx(plan.time_scale * free.duration, rel=1e-12)


def test_tcp_speed_limit_above_peak_changes_nothing():
    r = bundled("ur5")
    goal = fk_direct(r, random_q(r, np.random.default_rng(32), margin=0.1))
    free = plan_ptp(r, goal, candidates=1)
    plan = plan_ptp(r, goal, candidates=1, tcp_speed_limit=100.0)
    assert plan.time_scale == 1.0 and plan.duration == free.duration


def test_zero_move():
    r = bundled("ur5")
    plan = plan_ptp(r, r.home)
    assert plan.duration == 0.0
    t, q, *_ = plan.sample(0.001)
    np.testing.assert_array_equal(q[-1], r.home)
    assert plan.check.ok


@pytest.mark.parametrize("kwargs,arg", [
    (dict(velocity_scaling=0.0), "velocity_scaling"),
    (dict(velocity_scaling=1.5), "velocity_scaling"),
    (dict(velocity_scaling=math.nan), "velocity_scaling"),
    (dict(acceleration_scaling=-0.1), "acceleration_scaling"),
    (dict(tcp_speed_limit=0.0), "tcp_speed_limit"),
    (dict(tcp_speed_limit=math.inf), "tcp_speed_limit"),
    (dict(candidates=0), "candidates"),
    (dict(sync="fast"), "sync"),
    (dict(order=5), "order"),
    (dict(seed="x"), "seed"), (dict(seed=True), "seed"),
    (dict(tcp_speed_limit=True), "tcp_speed_limit"),
    (dict(velocity_scaling=True), "velocity_scaling"), (dict(check_dt=True), "check_dt"),
])
def test_invalid_arguments(kwargs, arg):
    r = bundled("paper5dof")
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, list(TABLE3_GOAL), **kwargs)
    assert exc.value.argument == arg


def test_goal_configuration_outside_limits():
    r = bundled("paper5dof")
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, [0.0, 0.0, 0.0, 2.5, 0.0])
    assert exc.value.argument == "goal" and exc.value.index == 3
    with pytest.raises(InvalidInputError, match="5 values"):
        plan_ptp(r, [0.0, 0.0])


def test_unreachable_goal_raises_ikerror():
    r = bundled("ur5")
    with pytest.raises(IKError):
        plan_ptp(r, pose([2.5, 0.0, 0.3]), ik_max_time=0.01, candidates=2)


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_sync_modes_reach_goal(sync):
    r = bundled("panda")
    goal = fk_direct(r, random_q(r, np.random.default_rng(40), margin=0.1))
    plan = plan_ptp(r, goal, sync=sync)
    dp, dr = _end_errors(plan, goal)
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    assert plan.trajectory.sync == sync


def test_third_order_baseline():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL), order=3)
    # docs/errata.md: the time-optimal 7-segment profile of joint 4 takes 1.2461 s.
    assert plan.duration == pytest.approx(1.2461, abs=5e-5)
    assert plan.trajectory.order == 3


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), f=st.floats(0.05, 1.0), g=st.floats(0.05, 1.0),
       sync=st.sampled_from(["time", "phase", "none"]),
       name=st.sampled_from(["paper5dof", "ur5", "panda"]))
def test_property_configuration_moves_are_checked_ok(seed, f, g, sync, name):
    """Any in-limit start and goal, any scaling: the goal is reached and every limit holds."""
    r = bundled(name)
    rng = np.random.default_rng(seed)
    q0, q1 = random_q(r, rng), random_q(r, rng)
    # random configurations fold the arm into itself often: collisions are not the subject
    plan = plan_ptp(r, q1, start=q0, sync=sync, velocity_scaling=f, acceleration_scaling=g,
                    collisions="ignore")
    rep = plan.check
    assert rep.ok, str(rep)
    np.testing.assert_allclose(plan.sample(0.01)[1][-1], q1, atol=1e-12)
    # Peaks within the robot's own limits scaled by (f, g, g^1.5, g^2).
    scale = np.array([f, g, g**1.5, g**2])
    assert np.all(rep.robot_peak_fraction <= scale * (1 + 1e-9))


# -- regressions -------------------------------------------------------------------------
def _tcp_peak_speed_direct(r, q_start, traj, n=4001):
    """Peak TCP linear speed by Pinocchio called here (fresh Data), on n samples."""
    t = np.linspace(0.0, traj.duration, n)
    d, v = traj.evaluate(t)[:2]
    q = [pin.integrate(r.model, q_start, dk) for dk in d]
    return float(np.max(np.linalg.norm(tcp_states(r, q, v)[1], axis=1)))


def test_candidate_durations_recomputed_with_plan_joints():
    """Each candidate's duration is plan_joints(0, difference(q_start, c.q)) under the limits."""
    r = bundled("ur5")
    goal = fk_direct(r, random_q(r, np.random.default_rng(21), margin=0.1))
    plan = plan_ptp(r, goal, candidates=8, ik_max_time=0.5)
    assert len(plan.candidates) >= 2
    for c in plan.candidates:
        d = pin.difference(r.model, plan.q_start, c.q)
        tr = plan_joints(np.zeros(r.nv), d, r.velocity, r.acceleration, r.jerk, r.snap)
        assert c.duration == pytest.approx(tr.duration, rel=1e-12)
        assert c.time_scale == 1.0


def test_tcp_speed_limit_picks_the_fastest_stretched_candidate():
    """With a TCP limit the candidates are compared after their own stretch.

    Stretching candidate c by λ_c = peak_c / limit takes λ_c T_c exactly (time scaling, see
    test_velocity_scaling...); the peak here is measured by Pinocchio directly on 4001
    samples (below the true peak by at most ~1e-6 relative at this density), so the check
    tolerance is 1e-5 relative. Goal: a UR5 move at 0.1 m/s,
    where the unstretched shortest candidate ends 58.9 s against 43.8 s for another.
    """
    r = bundled("ur5")
    rng = np.random.default_rng(0)
    for _ in range(7):
        q = r.random_configuration(rng)
    goal = r.fk(q)
    limit = 0.1
    plan = plan_ptp(r, goal, tcp_speed_limit=limit, seed=6)
    assert len(plan.candidates) >= 2
    stretched = []
    for c in plan.candidates:
        d = pin.difference(r.model, plan.q_start, c.q)
        tr = plan_joints(np.zeros(r.nv), d, r.velocity, r.acceleration, r.jerk, r.snap)
        lam = max(1.0, _tcp_peak_speed_direct(r, plan.q_start, tr) / limit)
        stretched.append(lam * tr.duration)
        assert c.duration == pytest.approx(lam * tr.duration, rel=1e-5)
        assert c.time_scale == pytest.approx(lam, rel=1e-5)
    assert [c.duration for c in plan.candidates] == sorted(c.duration for c in plan.candidates)
    assert plan.duration == pytest.approx(min(stretched), rel=1e-5)
    assert plan.duration == pytest.approx(plan.candidates[0].duration, rel=1e-12)
    assert plan.check.ok and plan.check.tcp_peak_speed <= limit * (1 + 1e-9)


def test_three_numbers_as_goal_hint_pose():
    r = bundled("ur5")
    with pytest.raises(InvalidInputError, match=r"pose\(xyz") as exc:
        plan_ptp(r, (0.3, 0.2, 0.4))
    assert exc.value.argument == "goal"


def test_ik_failure_says_goal_or_start():
    r = bundled("ur5")
    with pytest.raises(IKError, match=r"^goal pose.*outside the workspace"):
        plan_ptp(r, pose([3.0, 0.0, 0.4]), ik_max_time=0.01, candidates=2)
    with pytest.raises(IKError, match=r"^start pose"):
        plan_ptp(r, r.home, start=pose([3.0, 0.0, 0.4]), ik_max_time=0.01)


def test_robot_must_be_a_robot():
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp("ur5", [0.0] * 6)
    assert exc.value.argument == "robot" and "load_robot" in str(exc.value)


@pytest.mark.parametrize("kind", ["prismatic", "continuous"])
def test_one_dof_robot_pose_goal(tmp_path, kind):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, kind)
    if kind == "prismatic":
        goal = pose([0.5, 0.0, 0.4])  # q = 0.4 (see one_dof_robot)
    else:
        th = 1.0
        goal = pose([0.5 * math.cos(th), 0.5 * math.sin(th), 0.0], rpy=(0, 0, th))
    plan = plan_ptp(r, goal, tcp_speed_limit=0.2)
    dp, dr = _end_errors(plan, goal)
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    assert plan.check.ok, str(plan.check)


# -- edge cases --------------------------------------------------------------------------
@pytest.mark.parametrize("limit", [1e-300, 1e-200, 5e-324])
def test_tiny_tcp_speed_limit_is_a_typed_error(limit):
    """λ = peak / limit overflows (λ⁴ = inf): name tcp_speed_limit."""
    r = bundled("ur5")
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, r.home + 0.5, tcp_speed_limit=limit)
    assert exc.value.argument == "tcp_speed_limit"


@pytest.mark.parametrize("kwargs,arg", [
    (dict(velocity_scaling=1e-300), "velocity_scaling"),  # f² underflows to 0
    (dict(velocity_scaling=1e-80), "velocity_scaling"),  # f⁴ s is subnormal
    (dict(acceleration_scaling=1e-300), "acceleration_scaling"),  # g² underflows
])
def test_extreme_scaling_names_the_scaling(kwargs, arg):
    """scaled limits that underflow blame the scaling, not amax."""
    r = bundled("ur5")
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, r.home + 0.5, **kwargs)
    assert exc.value.argument == arg


def test_goal_as_joint_angles_for_continuous_joints():
    """nv angles for a robot with continuous joints (nq != nv).

    The Kinova has 3 continuous joints (nq = 9, nv = 6): 6 angles θ map to the Pinocchio
    configuration with (cos θ, sin θ) for each continuous joint, θ itself for the others.
    """
    r = kinova()
    rng = np.random.default_rng(5)
    q_ref = random_q(r, rng, margin=0.3)
    angles = np.zeros(r.nv)
    for jm in r.model.joints[1:]:
        if jm.nq == 2:
            angles[jm.idx_v] = math.atan2(q_ref[jm.idx_q + 1], q_ref[jm.idx_q])
        else:
            angles[jm.idx_v] = q_ref[jm.idx_q]
    plan = plan_ptp(r, angles)
    np.testing.assert_allclose(plan.q_goal, q_ref, rtol=0, atol=1e-12)
    dp, dr = _end_errors(plan, fk_direct(r, q_ref))
    assert dp <= GOAL_TOL and dr <= GOAL_TOL
    plan_s = plan_ptp(r, r.home, start=angles)
    np.testing.assert_allclose(plan_s.q_start, q_ref, rtol=0, atol=1e-12)
    # A bounded joint's angle is still checked against its limits, by joint name.
    bounded = next(jm for jm in r.model.joints[1:] if jm.nq == 1)
    bad = angles.copy()
    bad[bounded.idx_v] = 10.0
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, bad)
    assert exc.value.argument == "goal"
    assert r.model.names[bounded.id] in str(exc.value)
    # Neither nq nor nv values: the message says both sizes and is not Python-only.
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, np.zeros(7))
    msg = str(exc.value)
    assert "9 values" in msg and "6 joint angles" in msg and "--goal" in msg


def test_a_state_at_rest_is_a_start():
    # review item 2: plan.state(t) at rest (v = a = j = 0) was refused as a start
    robot = bundled("ur5")
    down = (math.pi, 0.0, 0.0)
    a = pose((0.40, -0.10, 0.30), rpy=down)
    b = pose((0.40, 0.10, 0.30), rpy=down)
    p0 = plan_ptp(robot, b, start=a, order=3)
    for t in (0.0, p0.duration):
        q = p0.state(t)[0]
        from_state = plan_ptp(robot, a, start=p0.state(t), order=3)
        from_q = plan_ptp(robot, a, start=q, order=3)
        assert np.array_equal(from_state.q_start, q)
        assert from_state.duration == from_q.duration
    # the rows of a pose matrix (4 vectors, like a state) are still a pose
    rows = [list(r) for r in np.asarray(b.homogeneous)]
    assert np.allclose(plan_ptp(robot, a, start=rows, order=3).q_start,
                       plan_ptp(robot, a, start=b, order=3).q_start)
    with pytest.raises(InvalidInputError, match="start.v"):
        plan_ptp(robot, a, start=(p0.q_goal, [0.0] * 5, np.zeros(6), np.zeros(6)))


def test_4th_order_without_snap_shows_the_value():
    # review item 6: the refusal showed "snap[0] = None" where the robot's value is inf
    from robots_fixtures import UR5_URDF

    r = load_robot(str(UR5_URDF), ee_frame="tool0", acceleration=5.0, jerk=50.0)
    assert np.all(np.isinf(r.snap))
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(r, r.home + 0.1, start=r.home, order=4)
    err = exc.value
    assert err.argument == "snap" and err.index == 0 and err.value == math.inf
    assert " = inf is invalid" in str(err) and "None" not in str(err)
    assert "order=3" in str(err)
