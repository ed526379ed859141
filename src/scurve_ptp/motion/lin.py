"""Linear (LIN) motion, the TCP on a straight line: :func:`plan_lin`, the frozen :class:`LinPlan`.

The path (:class:`~.path.line.LinePath`), for the start and goal placements ``(R0, p0)``,
``(R1, p1)`` of the end-effector frame and the path parameter ``u ∈ [0, 1]``:

.. math::

    p(u) = p_0 + u (p_1 - p_0), \\qquad R(u) = R_0 \\exp(u \\log(R_0^T R_1)).

Its twist per unit ``u`` in ``LOCAL_WORLD_ALIGNED`` axes is the constant
``ξ = (p1 − p0, R0 ω)`` with ``ω = log3(R0ᵀ R1)``, so the joint path ``q(u)`` solves
``J(q) q' = ξ`` (``J`` the frame Jacobian in those axes).

The pipeline is the one of every Cartesian path (:mod:`.path.plan`): one S-curve on the path
parameter with, per derivative k, ``u-limit_k = min(tcp_k / L, rot_k / Θ)`` (``L = |p1 − p0|``,
``Θ = |ω|``; a zero length or angle imposes nothing), so the TCP's linear and angular
velocity, acceleration, jerk (and snap) are held exactly; the joint path by the IK walk
(:mod:`.path.follower`) and its Chebyshev series (:mod:`.path.series`); the joint limits by
the smallest exact time stretch λ ≥ 1 (:mod:`.path.stretch`); evaluation with Newton
refinement onto the exact path pose.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..collision.world import Scene
from ..robot.model import Robot
from .path.line import LinePath
from .path.plan import ROT_PER_METRE, PathPlan, plan_path

__all__ = ["ROT_PER_METRE", "LinPlan", "plan_lin"]


@dataclass(frozen=True, eq=False)
class LinPlan(PathPlan):
    """A planned linear (LIN) motion: the TCP on the straight line, slerp orientation.

    The fields are :class:`~.path.plan.PathPlan`'s; :attr:`path` is the
    :class:`~.path.line.LinePath` from :attr:`start_placement` to :attr:`goal_placement`.
    """


def plan_lin(
    robot: Robot,
    goal: Any,
    start: Any = None,
    *,
    tcp_velocity: float,
    tcp_acceleration: float,
    tcp_jerk: float,
    tcp_snap: float | None = None,
    rot_velocity: float | None = None,
    rot_acceleration: float | None = None,
    rot_jerk: float | None = None,
    rot_snap: float | None = None,
    order: int = 4,
    velocity_scaling: float = 1.0,
    max_stretch: float = 100.0,
    ik_tol: float = 1e-9,
    ik_max_time: float | None = None,
    check_dt: float = 1e-3,
    seed: int = 0,
    scene: Scene | None = None,
    clearance: float = 0.0,
    collisions: str = "avoid",
) -> LinPlan:
    """Plan a linear motion: the TCP on the straight line from start to goal, orientation by
    slerp, one S-curve on the path parameter, the joint limits held by an exact time stretch.

    See the module docstring for the method. TCP limits hold exactly (``|ṗ| = L |u̇|`` …);
    the joint limits (``robot.limits`` scaled by ``velocity_scaling``) by the smallest
    stretch λ ≥ 1 (:attr:`LinPlan.time_scale`; 1 when no joint limit binds, and then the
    duration is the Cartesian one, :attr:`LinPlan.cartesian_duration`).

    Args:
        robot: The robot (6 joints or more).
        goal: Goal: a pose (``pin.SE3`` or 4x4 matrix of ``robot.ee_frame``) or a
            configuration (as :func:`~scurve_ptp.plan_ptp`; the line ends at its FK). A
            6-joint arm must arrive in that configuration (else :class:`PathError`: it is
            on another IK branch); an arm with more joints arrives where the line's
            minimum-norm self-motion takes it (:attr:`LinPlan.q_goal`), which may differ.
        start: Start, a pose or a configuration; default ``robot.home``. A configuration
            fixes the IK branch; a pose is solved by IK seeded from ``robot.home`` (the
            branch nearest home, as :func:`~scurve_ptp.plan_ptp`).
        tcp_velocity: TCP linear speed limit [m/s], > 0.
        tcp_acceleration: TCP linear acceleration limit [m/s²], > 0.
        tcp_jerk: TCP linear jerk limit [m/s³], > 0.
        tcp_snap: TCP linear snap limit [m/s⁴] (order 4); default
            ``tcp_jerk² / tcp_acceleration`` (the jerk then ramps in the time the
            acceleration does).
        rot_velocity: TCP angular speed limit [rad/s]; default
            :data:`ROT_PER_METRE` × ``tcp_velocity`` (5 rad per metre).
        rot_acceleration: [rad/s²]; default :data:`ROT_PER_METRE` × ``tcp_acceleration``.
        rot_jerk: [rad/s³]; default :data:`ROT_PER_METRE` × ``tcp_jerk``.
        rot_snap: [rad/s⁴]; default :data:`ROT_PER_METRE` × the TCP snap.
        order: 4 (15-segment u(t), snap-limited; default) or 3 (7-segment; snaps ignored).
        velocity_scaling: Speed override ``f``, 0 < f ≤ 1: every limit, TCP and joint, is
            scaled as ``(f v, f² a, f³ j, f⁴ s)``, so the same motion takes exactly 1/f as long.
        max_stretch: Largest time stretch λ accepted [-], ≥ 1; a line that needs more (near a
            singularity) is a :class:`PathError`, not a crawling plan.
        ik_tol: Tolerance of the start-pose IK and the largest pose error a path node may
            keep [m and rad].
        ik_max_time: A wall-clock budget of the start-pose IK [s], or ``None`` (default:
            a count of restarts, independent of the machine's load; see ``plan_ptp``).
        check_dt: Sample period of :attr:`LinPlan.check` [s].
        seed: Seed of the start-pose IK restarts.

    Returns:
        The :class:`LinPlan`.

    Collisions: with ``collisions="avoid"`` (default) the line's motion goes through the swept
    check (:func:`scurve_ptp.collision.check_swept`, with the robot's self-collisions
    and ``scene`` at ``clearance``); a line that is not proven free raises
    :class:`~scurve_ptp.CollisionError` (there is no other candidate: the line is the line).
    ``"report"`` returns it and the check reports; ``"ignore"`` skips the check. A start or
    goal configuration already in collision is an InvalidInputError naming the pair.

    Raises:
        InvalidInputError: An invalid argument (named, with its valid range), a robot of
            fewer than 6 joints, a start or goal in collision.
        CollisionError: ``collisions="avoid"`` and the line is not proven free.
        IKError: No IK solution for a start pose (message begins with ``"start pose: "``).
        PathError: The line cannot be followed from the start's branch — out of reach,
            through a singularity (a λ above ``max_stretch``, Newton failing, a branch
            flip), out of the joint position limits, or (6 joints) ending on another IK
            branch than a goal configuration; it names ``u``, the path position, the joint
            and the λ needed where known.
    """
    return plan_path(
        LinPlan, robot, goal, start, LinePath,
        tcp=(tcp_velocity, tcp_acceleration, tcp_jerk, tcp_snap),
        rot=(rot_velocity, rot_acceleration, rot_jerk, rot_snap), order=order,
        velocity_scaling=velocity_scaling, max_stretch=max_stretch, ik_tol=ik_tol,
        ik_max_time=ik_max_time, check_dt=check_dt, seed=seed, scene=scene,
        clearance=clearance, collisions=collisions)
