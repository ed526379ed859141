"""Linear (LIN) motion, the TCP on a straight line: :func:`plan_lin`, the frozen :class:`LinPlan`.

The path, for the start and goal placements ``(R0, p0)``, ``(R1, p1)`` of the end-effector
frame and the path parameter ``u ∈ [0, 1]``:

.. math::

    p(u) = p_0 + u (p_1 - p_0), \\qquad R(u) = R_0 \\exp(u \\log(R_0^T R_1)).

Its twist per unit ``u`` in ``LOCAL_WORLD_ALIGNED`` axes is the constant
``ξ = (p1 − p0, R0 ω)`` with ``ω = log3(R0ᵀ R1)``, so the joint path ``q(u)`` solves
``J(q) q' = ξ`` (``J`` the frame Jacobian in those axes).

Pipeline:

1. **One S-curve on the path parameter**: ``u(t) = plan_axis(0, 1, vmax, amax, jmax, smax)``
   with, per derivative k, ``u-limit_k = min(tcp_k / L, rot_k / Θ)`` (``L = |p1 − p0|``,
   ``Θ = |ω|``; a zero length or angle imposes nothing). So the TCP's linear and angular
   velocity, acceleration, jerk (and snap) are held exactly: ``|ṗ| = L |u̇|``, ``|ω| = Θ |u̇|``…
2. **The joint path by a dense IK walk** from the start configuration (which fixes the IK
   branch) on the Chebyshev–Lobatto grid ``u_k = (1 − cos(πk/2M)) / 2`` of 2M intervals
   (M = :data:`MIN_NODES` first): each step a predictor — 4th-order Runge–Kutta on
   ``q' = J⁺ ξ``, or for a 6-joint arm after its first step the cubic Hermite extrapolation
   of the last two nodes — then undamped Newton iterations on the exact path pose at the
   step's ``u`` (error ``(p(u) − p, R log3(Rᵀ R(u)))`` in world axes, step ``J⁺ e``) to
   1e-13 m / rad. ``J⁺`` is ``J⁻¹`` for 6 joints and the minimum-norm pseudo-inverse
   ``Jᵀ (J Jᵀ)⁻¹`` for more (the self-motion then follows the minimum-norm flow, which RK4
   integrates). A step whose joint change exceeds :data:`JUMP_FACTOR` × ``h max|q'|`` is a
   branch flip. If the fit of step 3 is not accurate, the degree M is raised (to the power
   of two the coefficients' decay asks for, at most :data:`MAX_NODES`): a 6-joint arm keeps
   its nodes (exact IK points) and solves only the new ones, by Newton from the Hermite
   interpolation of their neighbours; more joints walk the finer grid again. Newton not
   converging, a singular ``J``, a flip or a fit still inaccurate on the finest grid is a
   :class:`~scurve_ptp.errors.PathError` (a singularity or the edge of the workspace); a
   joint out of its position limits at a node is one at once.
3. **q'(u) and its derivatives**: ``q'`` at the even grid points (exact: ``J⁺ ξ`` at the
   walk's configurations) is interpolated by a Chebyshev series per joint; the odd points
   validate it (error ≤ :data:`FIT_RTOL` × max |q'|). ``q'', q''', q''''`` are the series'
   exact derivatives (spectral differentiation: smooth and continuous everywhere, so the
   joint jerk is continuous; their accuracy is the fit's, amplified by differentiation),
   and ``q(u)`` is ``integrate(q_start, ∫₀ᵘ q')``.
4. **Joint limits by the smallest exact time stretch λ ≥ 1 of u(t)**: with
   ``q̇ = q' u̇``, ``q̈ = q'' u̇² + q' ü``,
   ``q⃛ = q''' u̇³ + 3 q'' u̇ ü + q' u⃛``,
   ``q⁗ = q'''' u̇⁴ + 6 q''' u̇² ü + q'' (3 ü² + 4 u̇ u⃛) + q' u⁗``, stretching u(t) by λ
   (:meth:`AxisProfile.time_scaled`, the core's :func:`~scurve_ptp.core.profile.stretch`)
   divides every term of the k-th derivative by λᵏ, so ``λ = max(1, max_k,joint
   (peak_k / limit_k)^(1/k))`` with the peaks of the unstretched plan (sampled densely,
   then each joint's largest sample refined by golden-section search). The stretched plan
   is then evaluated densely, at its knots and at the refined peak times; a peak still
   above its limit by more than :data:`VERIFY_RTOL` (the bound from discrete samples can
   miss peaks between them) multiplies λ by ``(peak / limit)^(1/k)`` (at most
   :data:`VERIFY_ROUNDS` rounds).
   A λ above ``max_stretch`` is a :class:`PathError` (a singular or nearly singular line:
   the plan would crawl).
5. **Evaluation**: ``u(t)`` from the stretched profile; ``q`` from the series, then Newton
   iterations (at most 3) on the exact path pose at ``u`` until within ``ik_tol``, so the
   TCP is on the line to that tolerance at every time evaluated, not only at stored
   samples; ``v … s`` from the formulas of step 4 with the series' derivatives at ``u``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.polynomial import chebyshev as cheb

from .. import _validate as val
from ..collision.swept import SweptResult, check_plan_collisions, collision_error
from ..collision.world import Scene
from ..core.axis import AxisProfile, plan_axis
from ..core.profile import Samples, check_sample_count, sample_times
from ..errors import InvalidInputError, PathError
from ..robot.ik import beyond_reach
from ..robot.model import Limits, Robot, check_robot
from ..robot.poses import as_se3
from .endpoints import (
    collision_options,
    configuration,
    free_configuration,
    is_pose,
    same_configuration,
    start_configuration,
)
from .plan import PlanBase

__all__ = ["ROT_PER_METRE", "LinPlan", "plan_lin"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

ROT_PER_METRE = 5.0
"""Default rotational limits [rad/s^k] = this × the TCP ones [m/s^k]: a point 0.2 m from the
TCP moves, by the rotation alone, no faster than the TCP limits allow."""
ZERO_MOVE = 1e-12  # a line shorter [m] or a turn smaller [rad] is none (rounding of FK)
MIN_NODES = 16  # first Chebyshev degree M of the fit (walk: 2M steps)
MAX_NODES = 256  # finest degree tried before a PathError
VALIDATION_STRIDE = 4  # refined 6-joint grids: every 4th odd node validates the fit
FIT_RTOL = 1e-10  # q' fit error at the odd (validation) points, relative to max |q'|
NEWTON_TOL = 1e-13  # walk: pose error [m and rad] a node is solved to
JUMP_FACTOR = 3.0  # a step with |Δq| > JUMP_FACTOR h max|q'| (+ 1e-9) is a branch flip
PEAK_SAMPLES = 1024  # uniform samples of the peak search (plus the knots and their sides)
GOLDEN_ITERATIONS = 20  # golden-section refinement of each peak (bracket x 0.618^20)
VERIFY_ROUNDS = 4
VERIFY_RTOL = 1e-9
_BLAS_CHUNK = 150_000  # rows x terms x columns of one matrix product (single-threaded BLAS)
_NAMES = ("velocity", "acceleration", "jerk", "snap")


@dataclass(frozen=True, eq=False)
class LinPlan(PlanBase):
    """A planned linear (LIN) motion: the TCP on the straight line, slerp orientation.

    Attributes:
        robot: The robot.
        q_start: Start configuration, nq values (refined by Newton onto the line's start
            pose to 1e-13 m / rad).
        q_goal: Goal configuration: where the line's IK walk arrives, nq values (a goal
            configuration of a 6-joint arm to rounding; see :func:`plan_lin`).
        duration: Duration [s] (``time_scale`` × ``cartesian_duration``).
        profile: The S-curve ``u(t)`` of the path parameter, 0 → 1, stretched by
            ``time_scale``.
        limits: The joint :class:`~scurve_ptp.robot.Limits` the plan holds (the robot's,
            scaled by ``velocity_scaling`` as in :func:`~scurve_ptp.plan_ptp`).
        start_placement: Start placement of the end-effector frame on the line.
        goal_placement: Goal placement on the line (the goal pose, or FK of the goal
            configuration).
        goal_pose: The requested goal placement, or ``None`` for a configuration goal.
        start_pose: The requested start placement, or ``None``.
        tcp_limits: ``(v, a, j, s)`` TCP linear limits [m/s … m/s⁴] (after scaling).
        rot_limits: ``(v, a, j, s)`` TCP angular limits [rad/s … rad/s⁴] (after scaling).
        cartesian_duration: Duration of ``u(t)`` under the TCP limits alone [s].
        time_scale: The stretch λ ≥ 1 that holds the joint limits (1: none binds).
        tcp_speed_limit: The TCP linear speed the plan promises [m/s] (``tcp_limits.v``).
        check_dt: Requested sample period of :attr:`check` [s].
        coefficients: Chebyshev coefficients (in ``x = 2u − 1``) of ``q'(u)`` per joint,
            shape (n, nv) [rad or m per unit u].
        peaks: (nv, 4) peak |v|, |a|, |j|, |s| per joint, from dense samples of the plan
            refined between them (snap ``inf`` for order 3).
        ik_tol: Pose tolerance [m and rad] of every evaluated configuration: FK of each q
            :meth:`evaluate` returns is within it of the path pose at u(t).
        scene, clearance, collisions: As given to :func:`plan_lin` (MotionPlan options: the
            check's collision section runs unless ``collisions="ignore"``; the joints of a
            line may reverse, so the swept check bounds their travel by the peak speeds).
        collision_results: With ``collisions="avoid"``, the swept check of the line.
    """

    robot: Robot
    q_start: np.ndarray
    q_goal: np.ndarray
    duration: float
    profile: AxisProfile
    limits: Limits
    start_placement: pin.SE3
    goal_placement: pin.SE3
    goal_pose: pin.SE3 | None
    start_pose: pin.SE3 | None
    tcp_limits: tuple[float, float, float, float]
    rot_limits: tuple[float, float, float, float]
    cartesian_duration: float
    time_scale: float
    tcp_speed_limit: float | None
    check_dt: float
    coefficients: np.ndarray
    peaks: np.ndarray
    ik_tol: float = 1e-9
    position_only: bool = False
    scene: Scene | None = None
    clearance: float = 0.0
    collisions: str = "ignore"
    collision_results: tuple[SweptResult, ...] = ()

    @property
    def order(self) -> int:
        """4 (15-segment u(t), snap-limited) or 3 (7-segment)."""
        return self.profile.order

    @property
    def knots(self) -> np.ndarray:
        """The u-profile's segment boundaries [s] (where u⁗, or u⃛ for order 3, may jump)."""
        return np.unique(self.profile.knots) if self.duration > 0.0 else np.zeros(1)

    @property
    def label(self) -> str:
        """``"LIN, 4th order"`` or ``"LIN, 3rd order"``."""
        return f"LIN, {'4th' if self.order == 4 else '3rd'} order"

    @cached_property
    def _series(self) -> _Series:
        return _Series(self.coefficients)

    @cached_property
    def _path(self) -> _Path:
        return _Path(self.start_placement, self.goal_placement)

    def path_parameter(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(u, u̇, ü, u⃛, u⁗)`` at times ``t`` [s] (each of the shape of ``t``)."""
        return self.profile.evaluate(t)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D).

        ``q`` is the series' configuration at ``u(t)``, checked by FK and refined by Newton
        iterations on the exact path pose until within ``ik_tol`` of it, so FK of every
        returned q is on the line;
        ``v … s`` are the chain-rule formulas with the series' derivatives at ``u(t)``.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        t_arr = np.atleast_1d(val.times("t", t)).reshape(-1)
        u, ud, udd, uddd, udddd = self.profile.evaluate(t_arr)
        v, a, j, s = self._series.joint_derivatives(u, ud, udd, uddd, udddd)
        q = self._configurations(u)
        q[t_arr <= 0.0] = self.q_start
        if self.duration > 0.0:
            q[t_arr >= self.duration] = self.q_goal
        else:
            q[:] = self.q_start
        return q, v, a, j, s

    def _configurations(self, u: np.ndarray) -> np.ndarray:
        robot = self.robot
        q = robot.integrate(self.q_start, self._series.displacement(u))
        if self.duration <= 0.0:
            return q
        kin = _Kinematics(robot)
        path = self._path
        for i in range(len(u)):
            q[i] = kin.refine(q[i], path, float(u[i]), self.ik_tol)
        return q

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``t`` (N,), ``q`` (N, nq), ``v``, ``a``, ``j``, ``s`` (N, nv).

        ``t[0] = 0`` and ``t[-1] = duration`` exactly; ``q[-1]`` is ``q_goal``.

        Raises:
            InvalidInputError: ``dt`` not positive, or so small the samples exceed the cap.
        """
        dt = val.positive_float("dt", dt)
        check_sample_count(self.duration, self.robot.nv, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self.evaluate(t))

    def tcp_poses(self, t: Any) -> list[pin.SE3]:
        """End-effector placements at times ``t`` [s] (FK of :meth:`evaluate`)."""
        return [self.robot.fk(qi) for qi in self.evaluate(t)[0]]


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
    ik_max_time: float = 0.05,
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
        ik_max_time: Time budget of the start-pose IK [s].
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
    check_robot(robot)
    if robot.nv < 6:
        raise InvalidInputError("robot", robot.name, "a robot of 6 joints or more",
                                detail=f"{robot.name} has {robot.nv}: it cannot follow an "
                                "arbitrary 6-D line; use plan_ptp")
    val.check_seed(seed)
    order = val.profile_order(order)
    f = val.factor("velocity_scaling", velocity_scaling)
    check_dt = val.positive_float("check_dt", check_dt)
    ik_tol = val.positive_float("ik_tol", ik_tol)
    ik_max_time = val.positive_float("ik_max_time", ik_max_time)
    max_stretch = val.positive_float("max_stretch", max_stretch)
    if max_stretch < 1.0:
        raise InvalidInputError("max_stretch", max_stretch, ">= 1")
    tcp, rot = _cartesian_limits(tcp_velocity, tcp_acceleration, tcp_jerk, tcp_snap,
                                 rot_velocity, rot_acceleration, rot_jerk, rot_snap, f)
    limits = Limits(robot.velocity * f, robot.acceleration * f**2, robot.jerk * f**3,
                    robot.snap * f**4)
    world = collision_options(robot, scene, clearance, collisions)
    clearance = val.as_float("clearance", clearance)

    q_start, start_pose = start_configuration(robot, start, position_only=False, tol=ik_tol,
                                              max_time=ik_max_time, seed=seed)
    if world and collisions == "avoid":  # "report" plans from and to a contact
        free_configuration(robot, "start", q_start, scene, clearance)
    oM0 = start_pose if start_pose is not None else robot.fk(q_start)
    goal_pose: pin.SE3 | None = None
    q_goal_req: np.ndarray | None = None
    if is_pose(goal):
        goal_pose = as_se3("goal", goal)
        oM1 = goal_pose
    else:
        q_goal_req = configuration(robot, "goal", goal)
        oM1 = robot.fk(q_goal_req)
    path = _Path(oM0, oM1)
    if beyond_reach(robot, oM1, ik_tol):
        raise _path_error(robot, path, 1.0, "the goal is out of reach (beyond the arm's "
                          f"sure reach bound {robot.reach_bound[1]:.4g} m)")
    ulim = path.u_limits(tcp, rot, order)
    prof = plan_axis(0.0, 1.0 if path.moves else 0.0, *ulim)
    if not path.moves:  # a zero move: stay, unless a goal configuration asks otherwise
        if q_goal_req is not None and not same_configuration(robot, q_start, q_goal_req):
            raise _path_error(robot, path, 1.0, "the goal configuration has the start's "
                              "pose but other joint values: a line cannot move there")
        coef = np.zeros((1, robot.nv))
        q_end = q_start.copy()
    else:
        coef, q_start, q_end = _walk(robot, path, q_start, ik_tol, prof.peaks.v,
                                     np.asarray(limits.v, dtype=float))
    if q_goal_req is not None and path.moves:
        if robot.nv == 6 and not same_configuration(robot, q_end, q_goal_req):
            raise _path_error(robot, path, 1.0, "the line from the start's IK branch arrives "
                              "in another configuration than the goal configuration (another "
                              f"branch): it arrives at {np.array2string(q_end, precision=4)}")
    series = _Series(coef)
    lam, peaks = _stretch(robot, series, prof, limits, order, max_stretch, path)
    prof_s = prof.time_scaled(lam) if lam != 1.0 else prof
    if world and collisions == "avoid":
        free_configuration(robot, "goal", q_end, scene, clearance)
    plan = LinPlan(
        robot=robot, q_start=q_start, q_goal=q_end, duration=prof_s.duration, profile=prof_s,
        limits=limits, start_placement=oM0.copy(), goal_placement=oM1.copy(),
        goal_pose=goal_pose, start_pose=start_pose, tcp_limits=tcp, rot_limits=rot,
        cartesian_duration=prof.duration, time_scale=lam, tcp_speed_limit=tcp[0],
        check_dt=check_dt, coefficients=coef, peaks=peaks, ik_tol=ik_tol, scene=scene,
        clearance=clearance, collisions=collisions,
    )
    if world and collisions == "avoid" and plan.duration > 0.0:
        res = check_plan_collisions(plan, scene, clearance)
        if res.free is not True:
            raise collision_error([res], what="line")
        plan = dataclasses.replace(plan, collision_results=(res,))
    return plan


def _cartesian_limits(tv: Any, ta: Any, tj: Any, ts: Any, rv: Any, ra: Any, rj: Any, rs: Any,
                      f: float) -> tuple[tuple[float, float, float, float],
                                         tuple[float, float, float, float]]:
    """The TCP linear and angular limits ``(v, a, j, s)``, defaults filled, scaled by f^k."""
    v = val.positive_float("tcp_velocity", tv)
    a = val.positive_float("tcp_acceleration", ta)
    j = val.positive_float("tcp_jerk", tj)
    s = j * j / a if ts is None else val.positive_float("tcp_snap", ts)
    tcp = (v, a, j, s)
    rot = []
    for name, given, lin in (("rot_velocity", rv, v), ("rot_acceleration", ra, a),
                             ("rot_jerk", rj, j), ("rot_snap", rs, s)):
        rot.append(ROT_PER_METRE * lin if given is None else val.positive_float(name, given))
    fk = (f, f**2, f**3, f**4)
    tcp_s = tuple(x * g for x, g in zip(tcp, fk, strict=True))
    rot_s = tuple(x * g for x, g in zip(rot, fk, strict=True))
    return tcp_s, rot_s  # type: ignore[return-value]


class _Path:
    """The straight line with slerp orientation between two placements."""

    def __init__(self, oM0: pin.SE3, oM1: pin.SE3) -> None:
        self.p0 = np.array(oM0.translation, dtype=float)
        self.dp = np.array(oM1.translation, dtype=float) - self.p0
        self.R0 = np.array(oM0.rotation, dtype=float)
        self.w = np.array(pin.log3(self.R0.T @ oM1.rotation), dtype=float)
        self.length = float(np.linalg.norm(self.dp))
        self.angle = float(np.linalg.norm(self.w))
        self.xi = np.concatenate([self.dp, self.R0 @ self.w])  # LWA twist per unit u
        if self.length <= ZERO_MOVE:  # rounding of equal positions: no translation
            self.length = 0.0
        if self.angle <= ZERO_MOVE:
            self.angle = 0.0
        self.moves = self.length > 0.0 or self.angle > 0.0

    def position(self, u: float) -> np.ndarray:
        return self.p0 + u * self.dp

    def rotation(self, u: float) -> np.ndarray:
        return self.R0 @ pin.exp3(u * self.w)

    def u_limits(self, tcp: tuple[float, ...], rot: tuple[float, ...], order: int
                 ) -> tuple[float, float, float, float | None]:
        """Per derivative, ``min(tcp_k / L, rot_k / Θ)`` (a zero L or Θ imposes nothing)."""
        out = []
        for k in range(4):
            cands = []
            if self.length > 0.0:
                cands.append(tcp[k] / self.length)
            if self.angle > 0.0:
                cands.append(rot[k] / self.angle)
            out.append(min(cands) if cands else 1.0)
        return out[0], out[1], out[2], (out[3] if order == 4 else None)


class _Kinematics:
    """Frame Jacobian (LWA), pose error and the J⁺ solves of one robot, on its own Data."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.fid = robot.ee_frame_id
        self.square = robot.nv == 6
        self.flat = robot.nq == robot.nv
        self.lower = np.asarray(robot.lower, dtype=float) - 1e-9  # -inf: continuous joints
        self.upper = np.asarray(robot.upper, dtype=float) + 1e-9
        self.v_of_q = np.zeros(robot.nq, dtype=int)  # tangent index of each q entry
        for jm in robot.model.joints[1:]:
            self.v_of_q[jm.idx_q:jm.idx_q + jm.nq] = jm.idx_v

    def check_limits(self, q: np.ndarray, u: float) -> None:
        """A :class:`_WalkFailure` (final) if a bounded joint of ``q`` is out of its limits."""
        if np.any(q < self.lower) or np.any(q > self.upper):
            iq = int(np.argmax(np.maximum(self.lower - q, q - self.upper)))
            raise _WalkFailure(u, "a joint leaves its position limits",
                               int(self.v_of_q[iq]), final=True)

    def jacobian(self, q: np.ndarray) -> tuple[np.ndarray, pin.SE3]:
        J = pin.computeFrameJacobian(self.model, self.data, q, self.fid, _LWA)
        return J, pin.updateFramePlacement(self.model, self.data, self.fid)

    def solve(self, J: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``J⁺ b``: ``J⁻¹ b`` (6 joints) or ``Jᵀ (J Jᵀ)⁻¹ b`` (more)."""
        if self.square:
            return np.linalg.solve(J, b)
        return J.T @ np.linalg.solve(J @ J.T, b)

    def step(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        return q + dq if self.flat else pin.integrate(self.model, q, dq)

    def diff(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        return q1 - q0 if self.flat else pin.difference(self.model, q0, q1)

    @staticmethod
    def error(oMf: pin.SE3, p_des: np.ndarray, R_des: np.ndarray, out: np.ndarray) -> float:
        """``out ← (p_des − p, R log3(Rᵀ R_des))``, the pose error in world axes [m, rad];
        returns its largest component."""
        R = oMf.rotation
        out[:3] = p_des - oMf.translation
        out[3:] = R @ pin.log3(R.T @ R_des)
        return float(np.max(np.abs(out)))

    def newton(self, q: np.ndarray, path: _Path, u: float, tol: float, iterations: int
               ) -> tuple[np.ndarray, np.ndarray, float]:
        """Newton on the path pose at ``u`` from ``q``: ``(q, q' = J⁺ ξ at q, |error|∞)``.

        Each iteration is one Jacobian and one solve with two right-hand sides (the error
        and ξ), so the last one also gives q' at the returned q.
        """
        p_des, R_des = path.position(u), path.rotation(u)
        rhs = np.empty((6, 2))
        rhs[:, 1] = path.xi
        e = np.empty(6)
        err = math.inf
        for _ in range(iterations + 1):
            J, oMf = self.jacobian(q)
            err = self.error(oMf, p_des, R_des, e)
            rhs[:, 0] = e
            sol = self.solve(J, rhs)
            if err <= tol:
                break
            q = self.step(q, sol[:, 0])
        return q, sol[:, 1], err

    def refine(self, q: np.ndarray, path: _Path, u: float, tol: float) -> np.ndarray:
        """``q`` moved onto the path pose at ``u``: FK first, and while the position or the
        rotation error exceeds ``tol`` [m, rad] a Newton step (at most 3)."""
        model, data, fid = self.model, self.data, self.fid
        p_des, R_des = path.position(u), path.rotation(u)
        e = np.empty(6)
        for _ in range(3):
            pin.forwardKinematics(model, data, q)
            if self.error(pin.updateFramePlacement(model, data, fid), p_des, R_des, e) \
                    <= tol / math.sqrt(3.0):  # each norm within tol
                break
            J = pin.computeFrameJacobian(model, data, q, fid, _LWA)
            try:
                q = self.step(q, self.solve(J, e))
            except np.linalg.LinAlgError:  # pragma: no cover - the walk refused singular paths
                break
        return q


class _Series:
    """Chebyshev series (in x = 2u − 1) of q'(u) per joint: its integral and derivatives."""

    def __init__(self, coef: np.ndarray) -> None:
        n, nv = coef.shape
        self.nv = nv
        self.d0 = cheb.chebint(coef, lbnd=-1.0, scl=0.5)  # ∫₀ᵘ q'(s) ds, n + 1 terms
        ders = [coef]
        for _ in range(3):
            prev = ders[-1]
            ders.append(cheb.chebder(prev, scl=2.0) if len(prev) > 1 else np.zeros((1, nv)))
        # the four derivative series side by side, padded to n terms: one matrix product
        self.stack = np.zeros((n, 4 * nv))
        for k, c in enumerate(ders):
            self.stack[: len(c), k * nv:(k + 1) * nv] = c

    def displacement(self, u: np.ndarray) -> np.ndarray:
        """``∫₀ᵘ q'`` (N, nv) [rad or m]."""
        return np.asarray(cheb.chebval(2.0 * np.asarray(u) - 1.0, self.d0)).T

    def path_derivatives(self, u: np.ndarray) -> tuple[np.ndarray, ...]:
        """The 1st to 4th derivatives of q(u) at ``u``, each (N, nv) [per unit u^k]."""
        x = 2.0 * np.asarray(u, dtype=float).reshape(-1) - 1.0
        n = self.stack.shape[0]
        vals = np.empty((x.size, self.stack.shape[1]))
        rows = max(1, _BLAS_CHUNK // (n * self.stack.shape[1]))
        vander = cheb.chebvander(x, n - 1)
        for r0 in range(0, x.size, rows):  # small products: no BLAS threads (2-core boxes)
            vals[r0:r0 + rows] = vander[r0:r0 + rows] @ self.stack
        nv = self.nv
        return tuple(vals[:, k * nv:(k + 1) * nv] for k in range(4))

    def joint_derivatives(self, u: np.ndarray, ud: np.ndarray, udd: np.ndarray,
                          uddd: np.ndarray, udddd: np.ndarray) -> tuple[np.ndarray, ...]:
        """Joint velocity … snap (N, nv) by the chain rule at the path states."""
        q1, q2, q3, q4 = self.path_derivatives(u)
        ud, udd, uddd, udddd = (np.asarray(x).reshape(-1, 1) for x in (ud, udd, uddd, udddd))
        ud2 = ud * ud
        v = q1 * ud
        a = q2 * ud2 + q1 * udd
        j = q3 * (ud2 * ud) + 3.0 * q2 * (ud * udd) + q1 * uddd
        s = (q4 * (ud2 * ud2) + 6.0 * q3 * (ud2 * udd) + q2 * (3.0 * udd * udd + 4.0 * ud * uddd)
             + q1 * udddd)
        return v, a, j, s


_BASIS: dict[int, np.ndarray] = {}


def _values_to_coefficients(m: int) -> np.ndarray:
    """(m+1, m+1) matrix: values at u_k = (1 − cos(πk/m))/2 → Chebyshev coefficients in x."""
    if m not in _BASIS:
        k = np.arange(m + 1)
        w = np.ones(m + 1)
        w[0] = w[-1] = 0.5
        sign = np.where(k % 2 == 0, 1.0, -1.0)  # x_k = −cos(πk/m): T_n(x_k) = (−1)ⁿ cos(πnk/m)
        mat = (2.0 / m) * sign[:, None] * np.cos(np.pi * np.outer(k, k) / m) * w[None, :]
        mat[0] *= 0.5
        mat[-1] *= 0.5
        _BASIS[m] = mat
    return _BASIS[m]


class _WalkFailure(Exception):
    """Where and why a walk failed; ``rates``: q' at the nodes solved, (N, nv), or ``None``."""

    def __init__(self, u: float, reason: str, joint: int | None = None,
                 rates: np.ndarray | None = None, final: bool = False) -> None:
        self.u, self.reason, self.joint, self.rates = u, reason, joint, rates
        self.final = final  # a finer grid cannot help (a joint limit at an exact IK node)
        super().__init__(reason)


def _walk(robot: Robot, path: _Path, q_start: np.ndarray, tol: float, ud_max: float,
          velocity: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Chebyshev coefficients of q'(u) (n, nv) and the configurations at u = 0 (the
    start refined onto the line's start pose to 1e-13) and u = 1.

    The first grid is walked; when its fit is not accurate, the degree needed is estimated
    from the decay of the coefficients and the grid refined: a 6-joint arm keeps the nodes
    already solved (exact IK points whatever the steps) and solves only the new ones, each
    by Newton from the cubic Hermite interpolation of its two neighbours; more joints walk
    the finer grid again (their self-motion depends on the steps).

    ``ud_max`` [1/s], the peak u̇ of the unstretched profile, and the joint ``velocity``
    limits give the stretch a failure's message reports: ``max |q'_j| u̇_max / v_j`` over the
    nodes solved (an estimate of the λ the line would need, from its velocity alone).

    Raises:
        PathError: No accurate walk on the finest grid.
    """
    kin = _Kinematics(robot)
    m = MIN_NODES
    failure: _WalkFailure | None = None
    prev: tuple[np.ndarray, np.ndarray] | None = None
    while m <= MAX_NODES:
        try:
            if prev is not None and kin.square:
                qs, dqs = _refine_grid(kin, path, prev, 2 * m, tol)
            else:
                qs, dqs = _walk_grid(kin, path, q_start, 2 * m, tol)
        except _WalkFailure as exc:
            failure = exc
            if exc.final:
                break
            if prev is not None:  # the refinement failed: walk this grid instead
                prev = None
                continue
            m *= 2
            continue
        coef = _values_to_coefficients(m) @ dqs[0::2]
        u_odd = _lobatto(2 * m)[1::2]
        fit = np.asarray(cheb.chebval(2.0 * u_odd - 1.0, coef)).T
        scale = max(float(np.nanmax(np.abs(dqs))), 1e-300)
        err = np.nan_to_num(np.abs(fit - dqs[1::2]) / scale, nan=0.0)
        if float(np.max(err)) <= FIT_RTOL:
            return _chop(coef, scale), qs[0], qs[-1]
        i_odd, j_odd = (int(x) for x in np.unravel_index(int(np.argmax(err)), err.shape))
        failure = _WalkFailure(float(u_odd[i_odd]), f"the joint path is not smooth enough to "
                               f"follow (fit error {float(np.max(err)):.2g} of max |q'| with "
                               f"{m + 1} nodes): a singularity near the line", j_odd,
                               dqs[0::2])
        # the nodes to keep: all of a walked grid, the fit nodes of a refined one
        prev = (qs, dqs) if np.all(np.isfinite(dqs)) else (qs[0::2], dqs[0::2])
        m = _next_degree(coef, scale, m)
    assert failure is not None
    lam = None
    reason = failure.reason
    joint = failure.joint
    rates = failure.rates
    if rates is not None and rates.size and np.all(np.isfinite(rates)):
        need = np.max(np.abs(rates), axis=0) * ud_max / velocity
        j_need = int(np.argmax(need))
        if need[j_need] > 1.0:
            lam = float(need[j_need])
            reason += (f"; joint {robot.joint_names[j_need]!r} would already need a time "
                       f"stretch λ ≥ {lam:.3g} at the nodes solved (unbounded at a "
                       "singularity)")
            joint = j_need if failure.joint is None else failure.joint
    raise _path_error(robot, path, failure.u, reason, joint, lam)


def _lobatto(n: int) -> np.ndarray:
    """The Chebyshev–Lobatto grid of ``n`` intervals of [0, 1]: ``(1 − cos(πk/n)) / 2``."""
    return (1.0 - np.cos(np.pi * np.arange(n + 1) / n)) / 2.0


def _next_degree(coef: np.ndarray, scale: float, m: int) -> int:
    """The next degree to try: the power of two (at least 2m) beyond 1.25 × the degree at
    which the coefficients' envelope, extrapolated log-linearly from its second half,
    falls to FIT_RTOL / 10 (just 2m when it does not decay)."""
    env = np.log10(np.maximum(np.max(np.abs(coef), axis=1) / scale, 1e-300))
    n = np.arange(len(env), dtype=float)
    half = n >= len(env) // 2
    slope, icpt = np.polyfit(n[half], env[half], 1)
    m_new = 2 * m
    if slope < -1e-3:
        need = (math.log10(FIT_RTOL) - 1.0 - icpt) / slope
        while m_new < 1.25 * need and m_new < MAX_NODES:
            m_new *= 2
    return m_new


def _refine_grid(kin: _Kinematics, path: _Path, prev: tuple[np.ndarray, np.ndarray], n: int,
                 tol: float) -> tuple[np.ndarray, np.ndarray]:
    """A 6-joint arm's nodes on the Lobatto grid of ``n`` intervals from those of a coarser
    one (``prev``, nested in it): kept, and the new ones by Newton from the cubic Hermite
    interpolation of their neighbours (a correction larger than a tenth of the joints'
    change between the neighbours is a failure: walk instead). Of the odd (validation)
    nodes only every :data:`VALIDATION_STRIDE`-th is solved; the others are NaN."""
    qs_old, dqs_old = prev
    n_old = len(qs_old) - 1
    r = n // n_old
    u_old, u = _lobatto(n_old), _lobatto(n)
    qs = np.empty((n + 1, qs_old.shape[1]))
    dqs = np.empty((n + 1, dqs_old.shape[1]))
    qs[::r], dqs[::r] = qs_old, dqs_old
    qs[1::2] = np.nan  # validation nodes: only every VALIDATION_STRIDE-th one is solved
    dqs[1::2] = np.nan
    for i in range(n + 1):
        if i % r == 0 or (i % 2 == 1 and (i // 2) % VALIDATION_STRIDE != 0):
            continue
        k = i // r
        h = float(u_old[k + 1] - u_old[k])
        s = float(u[i] - u_old[k]) / h
        delta = kin.diff(qs_old[k], qs_old[k + 1])
        p = ((s**3 - 2 * s**2 + s) * h * dqs_old[k] + (-2 * s**3 + 3 * s**2) * delta
             + (s**3 - s**2) * h * dqs_old[k + 1])
        seed = kin.step(qs_old[k], p)
        try:
            q, dq, err = kin.newton(seed, path, float(u[i]), NEWTON_TOL, 8)
        except np.linalg.LinAlgError:
            raise _WalkFailure(float(u[i]), "the Jacobian is singular") from None
        if err > tol or np.max(np.abs(kin.diff(seed, q))) > 0.1 * np.max(np.abs(delta)) + 1e-9:
            raise _WalkFailure(float(u[i]), "refinement off its neighbours")
        kin.check_limits(q, float(u[i]))
        qs[i], dqs[i] = q, dq
    return qs, dqs


def _chop(coef: np.ndarray, scale: float) -> np.ndarray:
    """The series without its tail of coefficients below 1e-3 × FIT_RTOL × scale."""
    mags = np.max(np.abs(coef), axis=1)
    big = np.flatnonzero(mags > 1e-3 * FIT_RTOL * scale)
    n = int(big[-1]) + 1 if big.size else 1
    return coef[:n].copy()


def _walk_grid(kin: _Kinematics, path: _Path, q_start: np.ndarray, n: int, tol: float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Configurations (n+1, nq) and q' = J⁺ ξ (n+1, nv) on the Lobatto grid of n intervals.

    Predictor: a Runge–Kutta 4 step of ``q' = J⁺ ξ`` (always for more than 6 joints, whose
    self-motion it integrates; the first step of a 6-joint arm), else the cubic through the
    last two nodes and their q' (a 6-joint arm's Newton then lands on the same IK solution
    whatever the predictor). Corrector: Newton on the exact path pose.
    """
    robot = kin.robot
    u = _lobatto(n)
    qs = np.empty((n + 1, robot.nq))
    dqs = np.empty((n + 1, robot.nv))
    xi = path.xi
    k = 0
    try:
        q, dq, err = kin.newton(q_start, path, 0.0, NEWTON_TOL, 8)
        if err > tol:
            raise _WalkFailure(0.0, f"the start is {err:.3g} off the line's start pose")
        qs[0], dqs[0] = q, dq
        for k in range(1, n + 1):
            h = float(u[k] - u[k - 1])
            k1 = dqs[k - 1]
            if k == 1 or not kin.square:
                k2 = kin.solve(kin.jacobian(kin.step(q, 0.5 * h * k1))[0], xi)
                k3 = kin.solve(kin.jacobian(kin.step(q, 0.5 * h * k2))[0], xi)
                k4 = kin.solve(kin.jacobian(kin.step(q, h * k3))[0], xi)
                pred = kin.step(q, (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
            else:  # cubic Hermite through (u[k-2], q, q') and (u[k-1], q, q'), extrapolated
                h0 = float(u[k - 1] - u[k - 2])
                r = (kin.diff(q, qs[k - 2]) + k1 * h0) / h0
                b = (dqs[k - 2] - k1 + 3.0 * r) / h0
                c = (b * h0 - r) / (h0 * h0)
                pred = kin.step(q, h * (k1 + h * (b + h * c)))
            q_new, dq_new, err = kin.newton(pred, path, float(u[k]), NEWTON_TOL, 8)
            if err > tol:
                raise _WalkFailure(float(u[k]), f"Newton does not reach the line's pose "
                                   f"(residual {err:.3g}): a singularity or out of reach",
                                   rates=dqs[:k])
            jump = np.abs(kin.diff(q, q_new))
            bound = JUMP_FACTOR * h * np.maximum(np.abs(k1), np.abs(dq_new)) + 1e-9
            if np.any(jump > bound):
                jnt = int(np.argmax(jump - bound))
                raise _WalkFailure(float(u[k]), f"the joints jump by {float(jump[jnt]):.3g} "
                                   "in one path step (a branch flip at a singularity)", jnt,
                                   dqs[:k])
            kin.check_limits(q_new, float(u[k]))
            q = q_new
            qs[k], dqs[k] = q, dq_new
    except np.linalg.LinAlgError:
        raise _WalkFailure(float(u[k]), "the Jacobian is singular",
                           rates=dqs[:k] if k > 0 else None) from None
    if not np.all(np.isfinite(dqs)):
        raise _WalkFailure(1.0, "the Jacobian is singular (non-finite joint rates)")
    return qs, dqs


def _path_error(robot: Robot, path: _Path, u: float, reason: str, joint: int | None = None,
                time_scale: float | None = None) -> PathError:
    xyz = path.position(u)
    name = robot.joint_names[joint] if joint is not None else None
    where = f"at u = {u:.4g} (TCP at {xyz[0]:.4f}, {xyz[1]:.4f}, {xyz[2]:.4f} m)"
    jtxt = f", joint {name!r}" if name is not None else ""
    return PathError(f"LIN of {robot.name} fails {where}{jtxt}: {reason}", u=u, xyz=xyz,
                     joint=name, time_scale=time_scale)


def _peak_search(evaluate: Any, duration: float, knots: np.ndarray, kinds: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Peak |d_k| per joint (nv, 4) and the times of the peaks, of ``evaluate(t) -> (v, a, j,
    s)``: dense samples (plus the knots and their sides), then golden-section refinement of
    each joint's largest sample over its two neighbouring intervals (all joints and
    derivatives at once)."""
    eps = 1e-9 * duration
    t = np.unique(np.clip(np.concatenate([np.linspace(0.0, duration, PEAK_SAMPLES), knots,
                                          knots - eps, knots + eps]), 0.0, duration))
    vals = evaluate(t)
    nv = vals[0].shape[1]
    mag = np.stack([np.abs(vals[k]) for k in range(kinds)], axis=1)  # (N, kinds, nv)
    i = np.argmax(mag, axis=0)  # (kinds, nv)
    best = np.take_along_axis(mag, i[None], axis=0)[0]
    best_t = t[i]
    lo = t[np.maximum(i - 1, 0)]
    hi = t[np.minimum(i + 1, len(t) - 1)]
    kk, jj = np.meshgrid(np.arange(kinds), np.arange(nv), indexing="ij")
    rows, kf, jf = np.arange(kinds * nv), kk.reshape(-1), jj.reshape(-1)

    def at(x: np.ndarray) -> np.ndarray:
        out = evaluate(x.reshape(-1))  # each (kinds * nv, nv)
        sel = np.stack([out[k] for k in range(kinds)], axis=1)  # (P, kinds, nv)
        return np.abs(sel[rows, kf, jf]).reshape(kinds, nv)

    def keep(f_: np.ndarray, t_: np.ndarray) -> None:
        nonlocal best, best_t
        better = f_ > best
        best = np.where(better, f_, best)
        best_t = np.where(better, t_, best_t)

    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c = hi - gr * (hi - lo)
    d = lo + gr * (hi - lo)
    fc, fd = at(c), at(d)
    for _ in range(GOLDEN_ITERATIONS):
        keep(fc, c)
        keep(fd, d)
        left = fc > fd
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        c_next = np.where(left, hi - gr * (hi - lo), d)
        d_next = np.where(left, c, lo + gr * (hi - lo))
        fx = at(np.where(left, c_next, d_next))
        fc, fd = np.where(left, fx, fd), np.where(left, fc, fx)
        c, d = c_next, d_next
    keep(fc, c)
    keep(fd, d)
    peaks = np.full((nv, 4), np.inf)
    where = np.zeros((nv, 4))
    peaks[:, :kinds] = best.T
    where[:, :kinds] = best_t.T
    return peaks, where


def _stretch(robot: Robot, series: _Series, prof: AxisProfile, limits: Limits, order: int,
             max_stretch: float, path: _Path) -> tuple[float, np.ndarray]:
    """The smallest λ ≥ 1 that holds the joint limits, verified; and the plan's peaks (nv, 4).

    λ from the refined peaks of the unstretched plan; then the stretched plan is evaluated
    at its own dense grid, its knots and the refined peak times (× λ), and a peak still over
    its limit by more than :data:`VERIFY_RTOL` raises λ by its ``(peak / limit)^(1/k)``
    (at most :data:`VERIFY_ROUNDS` rounds).
    """
    nv = robot.nv
    kinds = 4 if order == 4 else 3
    lim = np.stack(limits, axis=1)  # (nv, 4)
    if prof.duration <= 0.0:
        peaks = np.zeros((nv, 4))
        peaks[:, kinds:] = np.inf
        return 1.0, peaks

    def evaluate_on(p: AxisProfile) -> Any:
        def evaluate(t: np.ndarray) -> tuple[np.ndarray, ...]:
            return series.joint_derivatives(*p.evaluate(t))
        return evaluate

    def needed(peaks: np.ndarray) -> tuple[float, int, int]:
        ratio = peaks[:, :kinds] / lim[:, :kinds]
        lam_k = ratio ** (1.0 / np.arange(1, kinds + 1))[None, :]
        jnt, k = np.unravel_index(int(np.argmax(lam_k)), lam_k.shape)
        return float(lam_k[jnt, k]), int(jnt), int(k)

    def too_slow(lam: float, t_peak: float, jnt: int, k: int) -> PathError:
        u = float(prof.evaluate(t_peak)[0])
        return _path_error(robot, path, u, f"the joint {_NAMES[k]} limit needs a time "
                           f"stretch λ = {lam:.4g} > max_stretch = {max_stretch:g} (a "
                           "singular or nearly singular line: the plan would crawl)", jnt, lam)

    peaks, where = _peak_search(evaluate_on(prof), prof.duration, prof.knots, kinds)
    lam0, jnt, k = needed(peaks)
    lam = lam0 * (1.0 + 1e-12) if lam0 > 1.0 else 1.0
    if lam > max_stretch:
        raise too_slow(lam, float(where[jnt, k]), jnt, k)
    t_peaks = where[:, :kinds].reshape(-1)
    for _ in range(VERIFY_ROUNDS):
        p = prof.time_scaled(lam) if lam != 1.0 else prof
        kn = p.knots
        eps = 1e-9 * p.duration
        t = np.unique(np.clip(np.concatenate([np.linspace(0.0, p.duration, PEAK_SAMPLES),
                                              kn, kn - eps, kn + eps, t_peaks * lam]),
                              0.0, p.duration))
        vals = evaluate_on(p)(t)
        peaks = np.full((nv, 4), np.inf)
        for c in range(kinds):
            peaks[:, c] = np.max(np.abs(vals[c]), axis=0)
        over, jnt, k = needed(peaks)
        if over <= (1.0 + VERIFY_RTOL) ** (1.0 / (k + 1)):
            break
        lam *= over * (1.0 + 1e-12)
    if lam > max_stretch:
        raise too_slow(lam, float(where[jnt, k]), jnt, k)
    return lam, peaks
