"""The FK check report: Cartesian quantities against analytic oracles, limit violations."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from robots_fixtures import TABLE3_GOAL, bundled, fk_direct, random_q, tcp_states

from scurve_ptp.check import CheckReport, check_plan
from scurve_ptp.motion.ptp import plan_ptp
from scurve_ptp.robot import pose


def test_single_joint_rotation_against_the_circle():
    """Only the base yaw moves by θ: the TCP runs on a horizontal circle of radius R.

    Path length R θ; its largest distance from the chord is the sagitta R (1 − cos(θ/2));
    peak TCP speed R · peak yaw rate, angular speed = peak yaw rate (other joints still).
    """
    r = bundled("paper5dof")
    q0 = np.array([0.0, 0.3, -0.4, 0.2, 0.0])
    theta = 1.2
    q1 = q0.copy()
    q1[0] = theta
    plan = plan_ptp(r, q1, start=q0)
    p = fk_direct(r, q0).translation
    R = math.hypot(p[0], p[1])
    rep = plan.check
    assert rep.ok, str(rep)
    assert rep.tcp_path_length == pytest.approx(R * theta, rel=1e-6)
    assert rep.max_line_deviation == pytest.approx(R * (1 - math.cos(theta / 2)), abs=1e-7)
    w_peak = plan.trajectory.peaks[0][0]
    assert rep.tcp_peak_speed == pytest.approx(R * w_peak, rel=1e-9)
    assert rep.tcp_peak_angular_speed == pytest.approx(w_peak, rel=1e-6)


def test_peaks_fractions_and_margins():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    rep = plan.check
    assert isinstance(rep, CheckReport) and rep.ok
    assert rep.peak_fraction.shape == (5, 4) and rep.position_margin.shape == (5,)
    assert np.all(rep.peak_fraction <= 1 + 1e-9)
    # Time sync: the slowest joint (4, index 3; docs/errata.md) uses its full limits.
    assert rep.peak_fraction[3].max() == pytest.approx(1.0, abs=1e-9)
    # Margins: the goal is the closest point to each upper limit on this monotone move.
    np.testing.assert_allclose(rep.position_margin, r.upper - np.array(TABLE3_GOAL), atol=1e-12)
    # Unscaled plan: plan limits are the robot's, so the two fractions are the same numbers.
    np.testing.assert_allclose(rep.robot_peak_fraction, rep.peak_fraction, rtol=1e-15, atol=0)
    assert rep.final_position_error <= 1e-12 and rep.final_rotation_error <= 1e-12
    assert rep.jerk_continuous and rep.max_jerk_jump <= 1e-6 and rep.knots_checked > 0
    assert rep.samples == len(plan.sample(rep.dt)[0])


def test_path_length_and_speed_against_finite_differences():
    r = bundled("ur5")
    goal = fk_direct(r, random_q(r, np.random.default_rng(5), margin=0.1))
    plan = plan_ptp(r, goal, candidates=1)
    rep = plan.check
    t = np.linspace(0.0, plan.duration, 20001)
    q = plan.evaluate(t)[0]
    p = np.array([fk_direct(r, qi).translation for qi in q])
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert rep.tcp_path_length == pytest.approx(steps.sum(), rel=1e-5)
    assert rep.tcp_peak_speed == pytest.approx((steps / np.diff(t)).max(), rel=1e-4)
    seg = p[-1] - p[0]
    lam = np.clip((p - p[0]) @ seg / (seg @ seg), 0, 1)
    dev = np.linalg.norm(p - (p[0] + lam[:, None] * seg), axis=1).max()
    assert rep.max_line_deviation == pytest.approx(dev, rel=1e-4, abs=1e-6)


def test_violated_limits_are_reported():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    v, a, j, s = plan.limits
    tight = dataclasses.replace(plan, limits=(v * 0.5, a, j, s))
    rep = check_plan(tight)
    assert not rep.ok
    assert any("velocity" in p for p in rep.problems)
    assert rep.peak_fraction[3, 0] == pytest.approx(2.0, rel=1e-9)


def test_goal_miss_is_reported():
    r = bundled("paper5dof")
    goal = fk_direct(r, np.array(TABLE3_GOAL))
    plan = plan_ptp(r, goal)
    moved = pose(goal.translation + [0.0, 0.0, 1e-3], quat=(0, 0, 0, 1))
    rep = check_plan(dataclasses.replace(plan, goal_pose=goal.__class__(goal.rotation,
                                                                         moved.translation)))
    assert not rep.ok
    assert rep.final_position_error == pytest.approx(1e-3, rel=1e-6)
    assert any("position error" in p for p in rep.problems)


def test_position_limit_violation_is_reported():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    lowered = dataclasses.replace(r, upper=r.upper - 0.6)  # joint 4 goal pi/2 > 2.094-0.6
    rep = check_plan(dataclasses.replace(plan, robot=lowered))
    assert not rep.ok and rep.position_margin[3] < 0
    assert any("position limits" in p for p in rep.problems)


def test_tcp_speed_limit_violation_is_reported():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    rep = check_plan(dataclasses.replace(plan, tcp_speed_limit=0.5 * plan.check.tcp_peak_speed))
    assert not rep.ok and any("TCP speed" in p for p in rep.problems)


def test_third_order_jerk_steps_but_is_ok():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL), order=3)
    rep = plan.check
    # The 7-segment profile's jerk steps from 0 to the limit at t = 0 for the slowest joint.
    assert not rep.jerk_continuous
    assert rep.max_jerk_jump == pytest.approx(1.0, rel=1e-9)
    assert rep.ok  # jerk continuity is only required of the 15-segment profile
    assert "NOT continuous" in str(rep)


def test_str_table_is_readable():
    r = bundled("ur5")
    plan = plan_ptp(r, fk_direct(r, random_q(r, np.random.default_rng(1), margin=0.1)))
    text = str(plan.check)
    assert "OK" in text and "TCP" in text and "jerk" in text and "collisions:" in text
    for name in r.joint_names:
        assert name in text
    # status + goal, table head, one row per joint, TCP, jerk, collisions
    assert len(text.splitlines()) == 2 + 1 + r.nv + 3


def test_report_is_frozen_and_cached():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    assert plan.check is plan.check
    with pytest.raises(dataclasses.FrozenInstanceError):
        plan.check.ok = False  # type: ignore[misc]


def test_finer_sampling_agrees():
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    a = check_plan(plan, 1e-3)
    b = check_plan(plan, 2.5e-4)
    assert b.samples > 3 * a.samples
    assert a.tcp_path_length == pytest.approx(b.tcp_path_length, rel=1e-5)
    assert a.tcp_peak_speed == pytest.approx(b.tcp_peak_speed, rel=1e-9)


def test_coarse_check_dt_still_samples_the_move_densely():
    """check_dt = 10 s on a 1.35 s move must not check 2 samples.

    The report samples at min(dt, duration / 1000), so >= 1001 samples; its line deviation
    and peak angular speed match Pinocchio's FK run here on 4001 samples (the sampled
    maximum of a smooth function is below the true one by O(h²); 1e-5 m and 1e-3 relative).
    """
    r = bundled("paper5dof")
    plan = plan_ptp(r, list(TABLE3_GOAL))
    rep = check_plan(plan, 10.0)
    assert rep.samples >= 1001 and rep.dt <= plan.duration / 1000 * (1 + 1e-12)
    assert rep.samples == len(plan.sample(rep.dt)[0])
    coarse = plan_ptp(r, list(TABLE3_GOAL), check_dt=10.0).check
    assert coarse.samples >= 1001
    # Independent oracle: FK at 4001 times.
    t = np.linspace(0.0, plan.duration, 4001)
    q, v = plan.evaluate(t)[:2]
    pos, _, ang_vel = tcp_states(r, q, v)
    ang = np.linalg.norm(ang_vel, axis=1)
    seg = pos[-1] - pos[0]
    lam = np.clip((pos - pos[0]) @ seg / (seg @ seg), 0.0, 1.0)
    dev = float(np.max(np.linalg.norm(pos - (pos[0] + lam[:, None] * seg), axis=1)))
    assert dev > 1e-3  # the move is not a straight line: the check has something to find
    assert rep.max_line_deviation == pytest.approx(dev, abs=1e-5)
    assert rep.tcp_peak_angular_speed == pytest.approx(max(ang), rel=1e-3)


def test_long_move_is_checked_at_a_coarser_period():
    """a move of hours is checked, not refused for its sample count.

    At velocity_scaling 1e-4 the UR5 move home -> home + 1 rad lasts 1e4 times its full-speed
    duration (exact time scaling, test_ptp), ~1.4e4 s: 1.4e7 samples at the default 1 ms,
    past JointTrajectory.sample's 2e7 joint-sample cap. The report samples at most
    MAX_CHECK_INTERVALS intervals, says so in dt, and still finds the goal and the limits.
    """
    from scurve_ptp.check import MAX_CHECK_INTERVALS

    r = bundled("ur5")
    fast = plan_ptp(r, r.home + 1.0)
    plan = plan_ptp(r, r.home + 1.0, velocity_scaling=1e-4)
    assert plan.duration == pytest.approx(fast.duration * 1e4, rel=1e-12)
    rep = plan.check
    assert rep.ok, str(rep)
    assert rep.dt == pytest.approx(plan.duration / MAX_CHECK_INTERVALS, rel=1e-12)
    assert rep.samples == MAX_CHECK_INTERVALS + 1
    assert MAX_CHECK_INTERVALS >= 10**5
    # Time scaling by 1e4: every velocity peak is 1e-4 of the full-speed one; the TCP peak
    # speed likewise (refined between samples, so not limited by the coarse period).
    assert rep.tcp_peak_speed == pytest.approx(fast.check.tcp_peak_speed * 1e-4, rel=1e-6)
    assert rep.max_line_deviation == pytest.approx(fast.check.max_line_deviation, rel=1e-4)
    # A short move keeps >= 1001 samples and the requested 1 ms.
    assert fast.check.samples >= 1001 and fast.check.dt <= 1e-3


def test_tcp_speed_limit_on_a_long_move_is_planned():
    """CLI: a 1e-4 m/s TCP limit stretches the move to hours;
    the stretch's peak search and the check sample it at a bounded count."""
    r = bundled("ur5")
    goal = pose([0.3, 0.35, 0.25], rpy=(3.14159, 0.0, 0.0))
    plan = plan_ptp(r, goal, tcp_speed_limit=1e-4, candidates=2)
    assert plan.duration > 1000.0
    rep = plan.check
    assert rep.ok, str(rep)
    assert rep.tcp_peak_speed <= 1e-4 * (1 + 1e-9)
