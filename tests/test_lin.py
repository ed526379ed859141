"""LIN motion (``scurve_ptp.motion.lin``): the TCP on the straight line, checked by Pinocchio.

Oracles are independent of the path code: Pinocchio FK on a fresh Data (``fk_direct``,
``tcp_states`` of ``robots_fixtures``), the segment and the slerp written here, finite
differences of evaluated configurations, ``plan_axis`` for the Cartesian duration.

Tolerances:

* FK position on the segment: 1e-6 m; orientation vs the slerp at the projected u: 1e-6 rad.
* TCP linear / angular speed from FK velocities (``getFrameVelocity``, LOCAL_WORLD_ALIGNED)
  and acceleration (``getFrameClassicalAcceleration``): ≤ limit × (1 + 1e-9).
* Joint velocity and acceleration by central differences of evaluated configurations with
  step δ = 1e-4 s: ≤ limit × (1 + 1e-6) + the difference's own error, bounded as
  ``δ²/6 · peak|jerk| + 2 ε_q/δ`` (velocity) and ``δ²/12 · peak|snap| + 4 ε_q/δ²``
  (acceleration), with ε_q = 1e-13 rad the configurations' rounding (1e-12 after the Newton
  refinement) and the peaks the sampled ones (which the check holds to their limits).

The default run plans 12 random lines per robot; ``SCURVE_PTP_SLOW=1`` runs 200 per robot.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import bundled, fk_direct, kinova, random_q, tcp_states

from scurve_ptp import (
    InvalidInputError,
    LinPlan,
    PathError,
    check_plan,
    plan_axis,
    plan_lin,
    plan_ptp,
    plot_profiles,
    save_html,
    solve_ik,
)
from scurve_ptp.export import write
from scurve_ptp.motion.base import is_motion_plan

# collisions="ignore": lines near random configurations; the line's geometry is the subject
# here (the collision-checked LIN is in tests/test_ptp_collisions.py)
LIMITS = {"tcp_velocity": 0.5, "tcp_acceleration": 2.0, "tcp_jerk": 20.0, "tcp_snap": 400.0,
          "collisions": "ignore"}
ROBOTS = {"ur5": lambda: bundled("ur5"), "panda": lambda: bundled("panda"), "kinova": kinova}
DELTA = 1e-4  # finite-difference step [s]
EPS_Q = 1e-12  # rounding of an evaluated configuration [rad]


def _segment_errors(p0: np.ndarray, p1: np.ndarray, R0: np.ndarray, R1: np.ndarray,
                    oM: pin.SE3) -> tuple[float, float, float]:
    """(distance from the segment [m], angle from the slerp at the projected u [rad], u)."""
    d = p1 - p0
    pos = np.asarray(oM.translation)
    w = pin.log3(R0.T @ R1)
    if float(d @ d) > 0.0:
        u = float(np.clip((pos - p0) @ d / (d @ d), 0.0, 1.0))
    else:  # a pure rotation: u from the angle
        u = float(np.clip(pin.log3(R0.T @ oM.rotation) @ w / (w @ w), 0.0, 1.0))
    dist = float(np.linalg.norm(pos - (p0 + u * d)))
    R_u = R0 @ pin.exp3(u * w)
    return dist, float(np.linalg.norm(pin.log3(R_u.T @ oM.rotation))), u


def _well_conditioned(robot, q: np.ndarray) -> bool:
    data = robot.model.createData()
    J = pin.computeFrameJacobian(robot.model, data, q, robot.model.getFrameId(robot.ee_frame),
                                 pin.LOCAL_WORLD_ALIGNED)
    return float(np.linalg.svd(J, compute_uv=False)[5]) > 0.03


def _random_lines(robot, n: int, seed: int, **limits):
    """``n`` plans of random reachable lines (0.05–0.3 m, up to 0.3 rad) near random
    configurations; lines the robot cannot follow (PathError) are drawn again."""
    rng = np.random.default_rng(seed)
    plans, refused = [], 0
    while len(plans) < n:
        q0 = random_q(robot, rng, margin=0.3)
        if not _well_conditioned(robot, q0):
            continue
        oM0 = fk_direct(robot, q0)
        d = rng.normal(size=3)
        d *= rng.uniform(0.05, 0.3) / np.linalg.norm(d)
        axis = rng.normal(size=3)
        axis *= rng.uniform(0.0, 0.3) / np.linalg.norm(axis)
        oM1 = pin.SE3(oM0.rotation @ pin.exp3(axis), oM0.translation + d)
        try:
            plans.append(plan_lin(robot, oM1, q0, **{**LIMITS, **limits}))
        except PathError:
            refused += 1
        assert refused <= 3 * n + 10, f"{refused} of {refused + len(plans)} lines refused"
    return plans


def _check_line(plan: LinPlan, rng: np.random.Generator, n_samples: int = 400) -> None:
    robot = plan.robot
    oM0, oM1 = plan.start_placement, plan.goal_placement
    p0, p1 = np.asarray(oM0.translation), np.asarray(oM1.translation)
    R0, R1 = np.asarray(oM0.rotation), np.asarray(oM1.rotation)
    T = plan.duration
    t = np.concatenate([np.linspace(0.0, T, n_samples), rng.uniform(0.0, T, 50)])
    q, v, a, j, s = plan.evaluate(t)
    us = []
    for qi in q:
        dist, ang, u = _segment_errors(p0, p1, R0, R1, fk_direct(robot, qi))
        assert dist <= 1e-6 and ang <= 1e-6, (dist, ang)
        us.append(u)
    assert np.all(np.diff(us[:n_samples]) >= -1e-9), "the TCP goes back along the line"
    # TCP limits from FK velocities (LOCAL_WORLD_ALIGNED)
    _, lin, ang = tcp_states(robot, q, v)
    v_tcp, v_rot = plan.tcp_limits[0], plan.rot_limits[0]
    assert np.max(np.linalg.norm(lin, axis=1)) <= v_tcp * (1 + 1e-9)
    assert np.max(np.linalg.norm(ang, axis=1)) <= v_rot * (1 + 1e-9)
    # TCP linear and angular acceleration by FK (classical, LOCAL_WORLD_ALIGNED)
    model, data = robot.model, robot.model.createData()
    fid = model.getFrameId(robot.ee_frame)
    lin_acc, ang_acc = [], []
    for k in range(len(t)):
        pin.forwardKinematics(model, data, q[k], v[k], a[k])
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        lin_acc.append(np.linalg.norm(acc.linear))
        ang_acc.append(np.linalg.norm(acc.angular))
    assert max(lin_acc) <= plan.tcp_limits[1] * (1 + 1e-9)
    assert max(ang_acc) <= plan.rot_limits[1] * (1 + 1e-9)
    # joint velocity and acceleration by central differences of configurations
    vl, al = np.asarray(plan.limits.v), np.asarray(plan.limits.a)
    i_v = np.argmax(np.abs(v[:n_samples]), axis=0)
    i_a = np.argmax(np.abs(a[:n_samples]), axis=0)
    tc = np.clip(np.concatenate([t[:n_samples:4], t[i_v], t[i_a]]), DELTA, T - DELTA)
    qm, q0_, qp = (robot.difference(plan.q_start, plan.evaluate(tc + k * DELTA)[0])
                   for k in (-1, 0, 1))
    v_fd = (qp - qm) / (2 * DELTA)
    a_fd = (qp - 2 * q0_ + qm) / DELTA**2
    jerk_pk = np.max(np.abs(j), axis=0)
    snap_pk = np.max(np.abs(s), axis=0)
    tol_v = DELTA**2 / 6 * jerk_pk + 2 * EPS_Q / DELTA
    tol_a = DELTA**2 / 12 * snap_pk + 4 * EPS_Q / DELTA**2
    assert np.all(np.abs(v_fd) <= vl * (1 + 1e-6) + tol_v)
    assert np.all(np.abs(a_fd) <= al * (1 + 1e-6) + tol_a)
    # the evaluated v and a are those of the configurations
    v_ev, a_ev = plan.evaluate(tc)[1:3]
    assert np.all(np.abs(v_fd - v_ev) <= 1e-6 * vl + tol_v)
    assert np.all(np.abs(a_fd - a_ev) <= 1e-6 * al + tol_a)
    # no jumps between consecutive samples
    dq = np.abs(np.diff(robot.difference(plan.q_start, q[:n_samples]), axis=0))
    assert np.all(dq <= vl * (T / (n_samples - 1)) * (1 + 1e-6))
    # duration: the Cartesian one, stretched by λ; λ = 1 when no joint limit binds
    assert plan.duration == pytest.approx(plan.time_scale * plan.cartesian_duration, rel=1e-12)
    assert plan.cartesian_duration == pytest.approx(_cartesian_duration(plan), rel=1e-12)
    frac = np.max(plan.peaks[:, :plan.order] / np.stack(plan.limits, axis=1)[:, :plan.order])
    if plan.time_scale == 1.0:
        assert frac <= 1.0 + 1e-9
    else:  # the smallest stretch: some joint derivative at its limit
        assert 1.0 - 1e-6 <= frac <= 1.0 + 1e-9


def _cartesian_duration(plan: LinPlan) -> float:
    """plan_axis on u alone under min(tcp_k / L, rot_k / Θ), computed here."""
    oM0, oM1 = plan.start_placement, plan.goal_placement
    L = float(np.linalg.norm(oM1.translation - oM0.translation))
    th = float(np.linalg.norm(pin.log3(oM0.rotation.T @ oM1.rotation)))
    lims = [min(([x / L] if L > 1e-12 else []) + ([y / th] if th > 1e-12 else []))
            for x, y in zip(plan.tcp_limits, plan.rot_limits, strict=True)]
    return plan_axis(0.0, 1.0, *lims[:3], lims[3] if plan.order == 4 else None).duration


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_lines_on_the_segment_within_limits(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(11)
    plans = _random_lines(robot, 12, seed=sum(map(ord, name)))
    for plan in plans:
        _check_line(plan, rng)
    for plan in plans[:2]:  # the package's own FK check agrees
        assert plan.check.ok, plan.check.problems


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_lines_sweep(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(12)
    for plan in _random_lines(robot, 200, seed=1000 + sum(map(ord, name))):
        _check_line(plan, rng, n_samples=200)
        assert plan.check.ok, plan.check.problems


def test_duration_is_cartesian_when_no_joint_limit_binds():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = fk_direct(robot, q0)
    oM1 = pin.SE3(oM0.rotation @ pin.exp3(np.array([0.0, 0.0, 0.1])),
                  oM0.translation + np.array([0.1, 0.05, -0.08]))
    plan = plan_lin(robot, oM1, q0, tcp_velocity=0.05, tcp_acceleration=0.2, tcp_jerk=2.0,
                    collisions="ignore")
    assert plan.time_scale == 1.0
    assert plan.duration == pytest.approx(_cartesian_duration(plan), rel=1e-12)
    assert plan.duration == plan.cartesian_duration
    _check_line(plan, np.random.default_rng(0))
    # the default snap and rotational limits, as documented
    assert plan.tcp_limits[3] == pytest.approx(2.0**2 / 0.2)
    assert plan.rot_limits == pytest.approx(tuple(5.0 * x for x in plan.tcp_limits))
    # a binding TCP limit is met exactly (FK speed)
    _, lin, _ = tcp_states(robot, *plan.sample(1e-3)[1:3])
    assert np.max(np.linalg.norm(lin, axis=1)) == pytest.approx(0.05, rel=1e-6)


def test_speed_override_is_exact_and_order_3():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM1 = pin.SE3(fk_direct(robot, q0).rotation, fk_direct(robot, q0).translation
                  + np.array([0.0, 0.2, 0.0]))
    fast = plan_lin(robot, oM1, q0, **LIMITS)
    slow_plan = plan_lin(robot, oM1, q0, **LIMITS, velocity_scaling=0.5)
    assert slow_plan.duration == pytest.approx(2.0 * fast.duration, rel=1e-9)
    assert slow_plan.tcp_speed_limit == pytest.approx(0.25)
    p3 = plan_lin(robot, oM1, q0, **LIMITS, order=3)
    assert p3.order == 3 and p3.label == "LIN, 3rd order" and fast.label == "LIN, 4th order"
    assert p3.duration < fast.duration
    _check_line(p3, np.random.default_rng(1), n_samples=200)
    assert p3.check.ok, p3.check.problems


def _wrist_singular_line(robot):
    """A UR5 line through a wrist singularity (wrist 2 = 0) at u = 0.5, and a start
    configuration on the wrist-2 > 0 branch."""
    q_mid = np.array([0.3, -1.2, 1.4, -1.6, 0.0, 0.5])
    q_a = q_mid + np.array([0.05, 0.05, -0.05, 0.1, 0.15, 0.1])
    oMa, oMm = fk_direct(robot, q_a), fk_direct(robot, q_mid)
    # the goal mirrors the start about the singular pose: the line's midpoint is oMm
    R_b = oMm.rotation @ oMa.rotation.T @ oMm.rotation
    oMb = pin.SE3(R_b, 2 * oMm.translation - oMa.translation)
    return q_a, oMb, oMm


def test_singular_line_is_a_path_error_fast():
    robot = bundled("ur5")
    q_a, oMb, oMm = _wrist_singular_line(robot)
    t0 = time.perf_counter()
    with pytest.raises(PathError) as info:
        plan_lin(robot, oMb, q_a, **LIMITS)
    assert time.perf_counter() - t0 <= 0.5
    err = info.value
    assert 0.3 <= err.u <= 0.7, err
    assert np.linalg.norm(np.asarray(err.xyz) - oMm.translation) <= 0.1
    assert "u = " in str(err) and "TCP at" in str(err)


def test_out_of_reach_lines_are_path_errors_fast():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = fk_direct(robot, q0)
    for goal_xyz in ((1.5, 0.0, 0.3), (0.95, 0.2, 0.3)):
        t0 = time.perf_counter()
        with pytest.raises(PathError) as info:
            plan_lin(robot, pin.SE3(oM0.rotation, np.array(goal_xyz)), q0, **LIMITS)
        assert time.perf_counter() - t0 <= 0.5
        assert info.value.xyz is not None and 0.0 <= info.value.u <= 1.0


def test_joint_position_limit_is_a_path_error():
    robot = bundled("panda")
    q_s = np.array([0.0, 0.2, 0.0, -0.2, 0.0, 1.5, 0.8])  # joint 4 near its upper limit
    q_g = q_s.copy()
    q_g[3] = 0.1  # beyond panda_joint4's upper limit (-0.0698 rad): pose only
    t0 = time.perf_counter()
    with pytest.raises(PathError) as info:
        plan_lin(robot, fk_direct(robot, q_g), q_s, **LIMITS)
    assert time.perf_counter() - t0 <= 0.5
    assert info.value.joint == "panda_joint4" and "limits" in str(info.value)


def test_max_stretch_refuses_a_crawling_plan():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM1 = pin.SE3(fk_direct(robot, q0).rotation, fk_direct(robot, q0).translation
                  + np.array([0.0, 0.2, 0.0]))
    fast = {"tcp_velocity": 50.0, "tcp_acceleration": 500.0, "tcp_jerk": 5000.0}
    lam = plan_lin(robot, oM1, q0, **fast).time_scale
    assert lam > 1.5
    with pytest.raises(PathError) as info:
        plan_lin(robot, oM1, q0, **fast, max_stretch=lam / 1.2)
    assert info.value.time_scale == pytest.approx(lam, rel=1e-6)
    assert info.value.joint in robot.joint_names


def test_start_pose_and_goal_configuration():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    q1 = q0 + np.array([0.1, -0.05, 0.08, 0.02, 0.05, -0.1])
    plan = plan_lin(robot, q1, q0, **LIMITS)  # a configuration goal on the same branch
    assert plan.goal_pose is None
    assert np.max(np.abs(plan.q_goal - q1)) <= 1e-9
    assert np.max(np.abs(plan.evaluate(plan.duration)[0][0] - q1)) <= 1e-9
    assert plan.check.ok, plan.check.problems
    # a start pose takes the IK branch nearest home (as plan_ptp)
    oM0 = fk_direct(robot, q0)
    by_pose = plan_lin(robot, fk_direct(robot, q1), oM0, **LIMITS)
    ptp = plan_ptp(robot, fk_direct(robot, q1), oM0)
    assert np.max(np.abs(by_pose.q_start - ptp.q_start)) <= 1e-6
    # the other wrist branch of the goal pose: not where the line arrives
    guess = q1.copy()
    guess[3] += math.pi
    guess[4] = -guess[4]
    guess[5] += math.pi
    q1_flip = solve_ik(robot, fk_direct(robot, q1), guess, tol=1e-10).q
    assert np.max(np.abs(q1_flip - q1)) > 0.1
    with pytest.raises(PathError, match="another"):
        plan_lin(robot, q1_flip, q0, **LIMITS)


def test_zero_and_rotation_only_moves():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = fk_direct(robot, q0)
    zero = plan_lin(robot, oM0, q0, **LIMITS)
    assert zero.duration == 0.0 and len(zero.sample(0.01).t) == 1
    assert np.allclose(zero.evaluate([0.0, 1.0])[0], q0)
    spin = plan_lin(robot, pin.SE3(oM0.rotation @ pin.exp3(np.array([0.0, 0.0, 0.4])),
                                   oM0.translation), q0, **LIMITS)
    _check_line(spin, np.random.default_rng(2), n_samples=200)


def test_is_a_motion_plan_and_every_consumer_takes_it(tmp_path):
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM1 = pin.SE3(fk_direct(robot, q0).rotation, fk_direct(robot, q0).translation
                  + np.array([0.05, 0.15, -0.05]))
    plan = plan_lin(robot, oM1, q0, **LIMITS)
    assert is_motion_plan(plan) and "check" not in plan.__dict__
    s = plan.sample(0.01)
    assert s.t[0] == 0.0 and s.t[-1] == plan.duration
    assert s.q.shape == (len(s.t), robot.nq) and s.s.shape == (len(s.t), robot.nv)
    assert np.all(np.diff(plan.knots) > 0) and plan.peaks.shape == (robot.nv, 4)
    assert plan.tcp_speed_limit == LIMITS["tcp_velocity"] and plan.position_only is False
    report = check_plan(plan)
    assert report.ok, report.problems
    assert report.max_line_deviation <= 1e-9 and report.jerk_continuous
    assert plot_profiles(plan, tmp_path / "lin.png") is not None
    assert (tmp_path / "lin.png").stat().st_size > 0
    assert save_html(plan, tmp_path / "lin.html").stat().st_size > 10_000
    out = write(plan, tmp_path / "lin.csv", dt=0.01)
    assert len(out.read_text().splitlines()) == len(s.t) + 1


@pytest.mark.parametrize("kwargs, name", [
    ({"tcp_velocity": 0.0}, "tcp_velocity"),
    ({"tcp_snap": -1.0}, "tcp_snap"),
    ({"rot_jerk": float("nan")}, "rot_jerk"),
    ({"order": 5}, "order"),
    ({"velocity_scaling": 2.0}, "velocity_scaling"),
    ({"max_stretch": 0.5}, "max_stretch"),
])
def test_invalid_arguments(kwargs, name):
    robot = bundled("ur5")
    with pytest.raises(InvalidInputError, match=name):
        plan_lin(robot, robot.fk(robot.home), robot.home, **{**LIMITS, **kwargs})


def test_fewer_than_six_joints_is_refused():
    robot = bundled("paper5dof")
    with pytest.raises(InvalidInputError, match="6 joints"):
        plan_lin(robot, robot.fk(robot.home), **LIMITS)


@pytest.mark.parametrize("kw, name", [({"tcp_jerk": 1e300}, "tcp_jerk"),
                                      ({"tcp_velocity": 1e308}, "tcp_velocity")])
def test_huge_tcp_limits_name_the_users_argument(kw, name):
    """A default snap tcp_jerk² / tcp_acceleration that overflows, or a limit per unit of the
    path that does, names the argument given (not the core's smax / vmax = inf)."""
    robot = bundled("ur5")
    oM0 = robot.fk(robot.home)
    goal = pin.SE3(oM0.rotation, oM0.translation + np.array([0.0, 0.0, -1e-3]))
    with pytest.raises(InvalidInputError) as exc:
        plan_lin(robot, goal, **{**LIMITS, "tcp_snap": None, **kw})
    assert exc.value.argument == name, str(exc.value)
    assert "smax" not in str(exc.value) and "vmax" not in str(exc.value)
