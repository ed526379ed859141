"""The FK check report of a plan: :func:`check_plan` and the frozen :class:`CheckReport`.

Everything Cartesian is computed with Pinocchio's forward kinematics at every sample (period
``dt``): TCP positions from ``oMf``, TCP velocities from ``pin.getFrameVelocity`` in
``LOCAL_WORLD_ALIGNED`` after ``forwardKinematics(q, v)`` (analytic, not finite differences).
The peak TCP linear speed is refined between samples (golden-section search around the
largest sample), so it is the true peak to ~1e-9 relative, not just the sampled one.
Joint peaks are the larger of the sampled and the core's analytic peaks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ._validate import positive_float
from .joints import JointTrajectory, sample_times

if TYPE_CHECKING:
    from .ptp import PTPPlan
    from .robot import Robot

__all__ = ["MAX_CHECK_INTERVALS", "CheckReport", "check_plan", "peak_tcp_speed"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

#: Tolerances of the ``ok`` flag.
GOAL_TOL_M = 1e-6  # final position error [m]
GOAL_TOL_RAD = 1e-6  # final rotation error [rad]
LIMIT_RTOL = 1e-9  # peaks may exceed their limit by this fraction (rounding)
POSITION_TOL = 1e-9  # joint position margin may be this negative [rad or m]
JERK_JUMP_RTOL = 1e-6  # jerk jump at a knot, as a fraction of the jerk limit


@dataclass(frozen=True)
class CheckReport:
    """What the plan does, measured by FK at the sample rate.

    Attributes:
        robot: Robot name.
        duration: Plan duration [s].
        dt: Sample period used [s]: the requested one, refined to ``duration / 1000`` if
            that is finer (at least 1001 samples over a move), and coarsened to
            ``duration / MAX_CHECK_INTERVALS`` (200 000) for a long move (over 200 s at
            the default 1 ms), so that the check stays bounded in time and memory.
        samples: Number of samples.
        order: 4 (15-segment) or 3 (7-segment).
        goal_is_pose: Whether the goal was a pose (else a configuration).
        position_only: Whether only the goal position was required.
        final_position_error: ‖p(q(T)) − p_goal‖ [m] (goal pose, else FK of the goal q).
        final_rotation_error: ‖log3(R(q(T))ᵀ R_goal)‖ [rad].
        final_joint_error: max |difference(q(T), q_goal)| [rad or m].
        joint_names: Names of the nv joints.
        peaks: Peak |v|, |a|, |j|, |s| per joint, shape (nv, 4).
        limits: The plan's limits (after scaling), shape (nv, 4).
        peak_fraction: ``peaks / limits`` (nv, 4); ≤ 1 when the plan is within its limits.
        robot_peak_fraction: ``peaks`` as a fraction of the robot's own limits (nv, 4).
        position_margin: Smallest distance to a position limit over the motion, per joint
            (nv,) [rad or m]; ``inf`` for continuous joints; negative means violated.
        tcp_path_length: Length of the sampled TCP path [m].
        tcp_peak_speed: Peak TCP linear speed [m/s] (refined between samples).
        tcp_peak_angular_speed: Peak TCP angular speed (sampled) [rad/s].
        tcp_speed_limit: The requested TCP speed limit [m/s] or ``None``.
        max_line_deviation: Largest distance of the TCP path from the straight start–goal
            segment [m].
        max_jerk_jump: Largest |j(t⁺) − j(t⁻)| at the profile knots, as a fraction of the
            joint's jerk limit (≈ 1 for the 7-segment profile, whose jerk steps).
        knots_checked: Number of knots checked.
        jerk_continuous: ``max_jerk_jump`` ≤ 1e-6.
        problems: Human-readable reasons why ``ok`` is False (empty when ok).
        ok: Goal reached (1e-6 m, 1e-6 rad), every peak within its limit (1e-9 relative),
            every joint within its position limits (1e-9), TCP speed within its limit,
            jerk continuous (4th order), no NaN.
    """

    robot: str
    duration: float
    dt: float
    samples: int
    order: int
    goal_is_pose: bool
    position_only: bool
    final_position_error: float
    final_rotation_error: float
    final_joint_error: float
    joint_names: tuple[str, ...]
    peaks: np.ndarray
    limits: np.ndarray
    peak_fraction: np.ndarray
    robot_peak_fraction: np.ndarray
    position_margin: np.ndarray
    tcp_path_length: float
    tcp_peak_speed: float
    tcp_peak_angular_speed: float
    tcp_speed_limit: float | None
    max_line_deviation: float
    max_jerk_jump: float
    knots_checked: int
    jerk_continuous: bool
    problems: tuple[str, ...]
    ok: bool

    def __str__(self) -> str:
        status = "OK" if self.ok else "NOT OK"
        goal = ("goal position" if self.position_only else "goal pose") if self.goal_is_pose \
            else "goal configuration"
        lines = [
            f"Check of the {self.robot} plan: {status} — duration {self.duration:.6g} s, "
            f"{self.samples} samples at {self.dt * 1e3:.3g} ms, order {self.order}",
            f"  final error vs {goal}: {self.final_position_error:.3g} m, "
            f"{self.final_rotation_error:.3g} rad (tolerance {GOAL_TOL_M:g} m, "
            f"{GOAL_TOL_RAD:g} rad); joints {self.final_joint_error:.3g}",
        ]
        w = max([5, *(len(n) for n in self.joint_names)])
        head = f"  {'joint':<{w}}  {'v/vmax':>7} {'a/amax':>7} {'j/jmax':>7} {'s/smax':>7}" \
               f"  {'margin':>9}"
        lines.append(head)
        for k, name in enumerate(self.joint_names):
            fr = self.peak_fraction[k]
            mg = self.position_margin[k]
            mg_s = "      inf" if math.isinf(mg) else f"{mg:9.4f}"
            fr_s = " ".join(f"{x:7.4f}" if math.isfinite(x) else f"{'step':>7}" for x in fr)
            lines.append(f"  {name:<{w}}  {fr_s}  {mg_s}")
        lim = "" if self.tcp_speed_limit is None else f" (limit {self.tcp_speed_limit:.4g})"
        lines.append(
            f"  TCP: path {self.tcp_path_length:.4f} m, peak speed {self.tcp_peak_speed:.4f} "
            f"m/s{lim}, peak angular speed {self.tcp_peak_angular_speed:.4f} rad/s, "
            f"max distance from the straight segment {self.max_line_deviation * 1e3:.2f} mm")
        cont = "continuous" if self.jerk_continuous else "NOT continuous"
        lines.append(f"  jerk at {self.knots_checked} knots: largest jump "
                     f"{self.max_jerk_jump:.3g} of the jerk limit — {cont}")
        for p in self.problems:
            lines.append(f"  problem: {p}")
        return "\n".join(lines)


def _tcp_state(robot: Robot, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                    np.ndarray]:
    """Position [m], linear [m/s] and angular [rad/s] velocity of the TCP (world axes)."""
    model, data, fid = robot.model, robot.data, robot.ee_frame_id
    pin.forwardKinematics(model, data, q, v)
    oMf = pin.updateFramePlacement(model, data, fid)
    nu = pin.getFrameVelocity(model, data, fid, _LWA)
    return np.array(oMf.translation), np.array(nu.linear), np.array(nu.angular)


def _tcp_speeds(robot: Robot, q_start: np.ndarray, traj: JointTrajectory,
                t: np.ndarray) -> np.ndarray:
    """TCP linear speed [m/s] at times ``t`` [s] of a tangent-space trajectory from ``q_start``."""
    d, v = traj.evaluate(t)[:2]
    speed = np.empty(len(t))
    for k in range(len(t)):
        q = pin.integrate(robot.model, q_start, d[k])
        speed[k] = np.linalg.norm(_tcp_state(robot, q, v[k])[1])
    return speed


def _speed_at(robot: Robot, q_start: np.ndarray, traj: JointTrajectory, t: float) -> float:
    return float(_tcp_speeds(robot, q_start, traj, np.array([t]))[0])


def _refine_peak(robot: Robot, q_start: np.ndarray, traj: JointTrajectory, t: np.ndarray,
                 speed: np.ndarray) -> float:
    """Golden-section search for the speed maximum around the largest sample."""
    i = int(np.argmax(speed))
    lo = t[max(i - 1, 0)]
    hi = t[min(i + 1, len(t) - 1)]
    best = float(speed[i])
    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c = hi - gr * (hi - lo)
    d = lo + gr * (hi - lo)
    fc = _speed_at(robot, q_start, traj, c)
    fd = _speed_at(robot, q_start, traj, d)
    for _ in range(60):
        if hi - lo <= 1e-12 * max(1.0, traj.duration):
            break
        if fc > fd:
            hi, d, fd = d, c, fc
            c = hi - gr * (hi - lo)
            fc = _speed_at(robot, q_start, traj, c)
        else:
            lo, c, fc = c, d, fd
            d = lo + gr * (hi - lo)
            fd = _speed_at(robot, q_start, traj, d)
    return max(best, fc, fd)


def peak_tcp_speed(robot: Robot, q_start: np.ndarray, traj: JointTrajectory,
                   dt: float | None = None) -> float:
    """Peak TCP linear speed of a tangent-space trajectory from ``q_start`` [m/s].

    Sampled every ``dt`` (default ``min(1 ms, duration / 1000)``), then refined by a
    golden-section search around the largest sample.
    """
    if traj.duration <= 0.0:
        return 0.0
    if dt is None:
        dt = min(1e-3, traj.duration / MIN_INTERVALS)
    dt = max(dt, traj.duration / MAX_CHECK_INTERVALS)
    t = sample_times(traj.duration, dt)
    return _refine_peak(robot, q_start, traj, t, _tcp_speeds(robot, q_start, traj, t))


#: The check samples every move at least this many intervals (dt <= duration / MIN_INTERVALS).
MIN_INTERVALS = 1000
#: ... and at most this many (dt >= duration / MAX_CHECK_INTERVALS): ~1 s of FK and ~60 MB
#: for a 6-joint arm, far below JointTrajectory.sample's cap on samples x joints.
MAX_CHECK_INTERVALS = 200_000


def check_plan(plan: PTPPlan, dt: float = 1e-3) -> CheckReport:
    """Check a plan by FK at period ``min(dt, duration / 1000)`` [s] (see :class:`CheckReport`).

    A ``dt`` coarser than a thousandth of the move is refined, so that the report never
    rests on a handful of samples (at least 1001 for a move of non-zero duration). A ``dt``
    finer than ``duration / MAX_CHECK_INTERVALS`` is coarsened to it (long moves: at most
    200 001 samples). The period used is :attr:`CheckReport.dt`. The peak TCP speed is
    refined between samples and the joint peaks are the core's analytic ones, so neither
    depends on the period.

    Raises:
        InvalidInputError: ``dt`` not a positive finite number.
    """
    dt = positive_float("dt", dt)  # a bool is rejected there
    robot = plan.robot
    model = robot.model
    traj = plan.trajectory
    if plan.duration > 0.0:
        dt = min(dt, plan.duration / MIN_INTERVALS)
        dt = max(dt, plan.duration / MAX_CHECK_INTERVALS)
    t, q, v, a, j, s = plan.sample(dt)
    n = len(t)
    nv = robot.nv

    pos = np.empty((n, 3))
    lin = np.empty((n, 3))
    ang = np.empty((n, 3))
    for k in range(n):
        pos[k], lin[k], ang[k] = _tcp_state(robot, q[k], v[k])
    speed = np.linalg.norm(lin, axis=1)
    peak_speed = _refine_peak(robot, plan.q_start, traj, t, speed) if n > 1 else 0.0
    peak_ang = float(np.max(np.linalg.norm(ang, axis=1)))
    path_len = float(np.sum(np.linalg.norm(np.diff(pos, axis=0), axis=1)))

    p0, p1 = pos[0], pos[-1]
    seg = p1 - p0
    seg2 = float(seg @ seg)
    if seg2 > 0.0:
        lam = np.clip((pos - p0) @ seg / seg2, 0.0, 1.0)
        dev = np.linalg.norm(pos - (p0 + lam[:, None] * seg), axis=1)
    else:
        dev = np.linalg.norm(pos - p0, axis=1)
    max_dev = float(np.max(dev))

    # Final pose error (FK at exactly t = duration).
    oMend = robot.fk(q[-1])
    target = plan.goal_pose if plan.goal_pose is not None else robot.fk(plan.q_goal)
    pos_err = float(np.linalg.norm(oMend.translation - target.translation))
    rot_err = float(np.linalg.norm(pin.log3(oMend.rotation.T @ target.rotation)))
    joint_err = float(np.max(np.abs(pin.difference(model, q[-1], plan.q_goal)))) if nv else 0.0

    # Joint peaks: sampled, and the core's analytic ones.
    sampled = np.stack([np.max(np.abs(x), axis=0) for x in (v, a, j, s)], axis=1)
    analytic = np.array(traj.peaks, dtype=float).reshape(nv, 4)
    if traj.order == 3:
        analytic[:, 3] = np.where(analytic[:, 3] == np.inf, np.nan, analytic[:, 3])
    peaks = np.fmax(sampled, analytic)
    lim = np.stack(plan.limits, axis=1)
    rob = np.stack(robot.limits, axis=1)
    frac = peaks / lim
    rfrac = peaks / rob
    if traj.order == 3:  # the 7-segment profile has no snap limit: its jerk steps
        frac[:, 3] = np.inf
        rfrac[:, 3] = np.inf
        peaks[:, 3] = np.inf

    # Position margins per tangent joint.
    margin = np.full(nv, np.inf)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 1:
            iq, iv = jm.idx_q, jm.idx_v
            margin[iv] = float(np.min(np.minimum(q[:, iq] - robot.lower[iq],
                                                 robot.upper[iq] - q[:, iq])))

    # Jerk continuity at the knots of every joint's profile.
    jumps = []
    knots = 0
    for k, ax in enumerate(traj.axes):
        if ax.duration <= 0.0:
            continue
        kt = np.unique(ax.knots)
        s_peak = ax.peak.s if math.isfinite(ax.peak.s) else 0.0
        jl = plan.limits[2][k]
        eps = 1e-7 * jl / robot.snap[k] if math.isfinite(robot.snap[k]) else 1e-9
        eps = min(eps, 1e-6 * max(ax.duration, 1e-3))
        jm_ = ax.evaluate(kt - eps)[3]
        jp_ = ax.evaluate(kt + eps)[3]
        jump = np.abs(jp_ - jm_) - 2.0 * eps * s_peak
        jumps.append(float(np.max(np.maximum(jump, 0.0))) / jl)
        knots += kt.size
    max_jump = max(jumps) if jumps else 0.0
    jerk_ok = max_jump <= JERK_JUMP_RTOL

    problems: list[str] = []
    finite = all(np.all(np.isfinite(x)) for x in (q, v, a, j, s, pos, lin, ang))
    if not finite:
        problems.append("NaN or inf in the samples")
    need_rot = not (plan.goal_pose is not None and plan.position_only)
    if not pos_err <= GOAL_TOL_M:
        problems.append(f"final position error {pos_err:.3g} m > {GOAL_TOL_M:g} m")
    if need_rot and not rot_err <= GOAL_TOL_RAD:
        problems.append(f"final rotation error {rot_err:.3g} rad > {GOAL_TOL_RAD:g} rad")
    names = ("velocity", "acceleration", "jerk", "snap")
    cols = 3 if traj.order == 3 else 4
    for k in range(nv):
        for c in range(cols):
            if not frac[k, c] <= 1.0 + LIMIT_RTOL:
                problems.append(f"joint {robot.joint_names[k]} {names[c]} at "
                                f"{frac[k, c]:.6f} of its limit")
    for k in range(nv):
        if not margin[k] >= -POSITION_TOL:
            problems.append(f"joint {robot.joint_names[k]} leaves its position limits by "
                            f"{-margin[k]:.3g}")
    if plan.tcp_speed_limit is not None and not (
            peak_speed <= plan.tcp_speed_limit * (1.0 + LIMIT_RTOL)):
        problems.append(f"TCP speed {peak_speed:.6g} m/s > limit {plan.tcp_speed_limit:g} m/s")
    if traj.order == 4 and not jerk_ok:
        problems.append(f"jerk jumps by {max_jump:.3g} of its limit at a knot")

    return CheckReport(
        robot=robot.name, duration=float(plan.duration), dt=float(dt), samples=n,
        order=traj.order, goal_is_pose=plan.goal_pose is not None,
        position_only=plan.position_only, final_position_error=pos_err,
        final_rotation_error=rot_err, final_joint_error=joint_err,
        joint_names=tuple(robot.joint_names), peaks=peaks, limits=lim, peak_fraction=frac,
        robot_peak_fraction=rfrac, position_margin=margin, tcp_path_length=path_len,
        tcp_peak_speed=float(peak_speed), tcp_peak_angular_speed=peak_ang,
        tcp_speed_limit=plan.tcp_speed_limit, max_line_deviation=max_dev,
        max_jerk_jump=float(max_jump), knots_checked=knots, jerk_continuous=jerk_ok,
        problems=tuple(problems), ok=not problems,
    )
