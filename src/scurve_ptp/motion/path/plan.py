"""What the motions along a Cartesian path share: the plan class :class:`PathPlan` and the
pipeline :func:`plan_path`.

The pipeline, for a :class:`~.base.Path` from the start placement to the goal placement:

1. **One S-curve on the path parameter**: ``u(t) = plan_axis(0, 1, vmax, amax, jmax, smax)``
   with the path's :meth:`~.base.Path.u_limits` (per derivative ``min(tcp_k / L,
   rot_k / Θ)``; an arc also caps ``vmax`` by its centripetal acceleration). So the TCP's
   path speed, acceleration, jerk (and snap) are held exactly: ``|ṡ| = L |u̇|`` …
2. **The joint path** ``q(u)`` by the follower's IK walk (:mod:`.follower`) and the
   Chebyshev series of ``q'(u)`` (:mod:`.series`).
3. **The joint limits** by the smallest exact time stretch λ ≥ 1 of ``u(t)``
   (:mod:`.stretch`).
4. **Evaluation**: ``u(t)`` from the stretched profile; ``q`` from the series, then Newton
   iterations (at most 3) on the exact path pose at ``u`` until within ``ik_tol``, so the
   TCP is on the path to that tolerance at every time evaluated, not only at stored
   samples; ``v … s`` by the chain rule with the series' derivatives at ``u``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin

from ... import _validate as val
from ...collision.swept import SweptResult, check_plan_collisions, collision_error
from ...collision.world import Scene
from ...core.axis import AxisProfile, plan_axis
from ...errors import InvalidInputError
from ...robot.ik import beyond_reach
from ...robot.model import Limits, Robot, check_robot, require_snap
from ...robot.poses import as_se3
from ..endpoints import (
    collision_options,
    configuration,
    free_configuration,
    is_pose,
    same_configuration,
    start_configuration,
)
from ..plan import PlanBase
from .base import Path
from .follower import MIN_NODES, Kinematics, path_error, walk
from .series import FIT_RTOL, Series
from .stretch import stretch

__all__ = ["ROT_PER_METRE", "PathPlan", "cartesian_limits", "plan_path"]

ROT_PER_METRE = 5.0
"""Default rotational limits [rad/s^k] = this × the TCP ones [m/s^k]: a point 0.2 m from the
TCP moves, by the rotation alone, no faster than the TCP limits allow."""


@dataclass(frozen=True, eq=False)
class PathPlan(PlanBase):
    """A planned motion of the TCP along a :class:`~.base.Path` (LIN, CIRC).

    Attributes:
        robot: The robot.
        q_start: Start configuration, nq values (refined by Newton onto the path's start
            pose to 1e-13 m / rad).
        q_goal: Goal configuration: where the path's IK walk arrives, nq values (a goal
            configuration of a 6-joint arm to rounding).
        duration: Duration [s] (``time_scale`` × ``cartesian_duration``).
        profile: The S-curve ``u(t)`` of the path parameter, 0 → 1, stretched by
            ``time_scale``.
        limits: The joint :class:`~scurve_ptp.robot.Limits` the plan holds (the robot's,
            scaled by ``velocity_scaling`` as in :func:`~scurve_ptp.plan_ptp`).
        start_placement: Start placement of the end-effector frame on the path.
        goal_placement: Goal placement on the path (the goal pose, or FK of the goal
            configuration).
        goal_pose: The requested goal placement, or ``None`` for a configuration goal.
        start_pose: The requested start placement, or ``None``.
        tcp_limits: ``(v, a, j, s)`` TCP linear limits [m/s … m/s⁴] (after scaling), along
            the path (of the arc length's derivatives).
        rot_limits: ``(v, a, j, s)`` TCP angular limits [rad/s … rad/s⁴] (after scaling).
        cartesian_duration: Duration of ``u(t)`` under the TCP limits alone [s].
        time_scale: The stretch λ ≥ 1 that holds the joint limits (1: none binds).
        tcp_speed_limit: The TCP linear speed the plan promises [m/s] (``tcp_limits.v``).
        check_dt: Requested sample period of :attr:`check` [s].
        coefficients: Chebyshev coefficients (in ``x = 2u − 1``) of ``q'(u)`` per joint,
            shape (n, nv) [rad or m per unit u].
        peaks: (nv, 4) peak |v|, |a|, |j|, |s| per joint, from dense samples of the plan
            refined between them (snap ``inf`` for order 3).
        path: The programmed :class:`~.base.Path` (a MotionPlan option: the check measures
            the TCP's distance from it).
        ik_tol: Pose tolerance [m and rad] of every evaluated configuration: FK of each q
            :meth:`evaluate` returns is within it of the path pose at u(t).
        scene, clearance, collisions: As given to the planner (MotionPlan options: the
            check's collision section runs unless ``collisions="ignore"``; the joints along
            a path may reverse, so the swept check bounds their travel by the peak speeds).
        collision_results: With ``collisions="avoid"``, the swept check of the motion.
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
    path: Path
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
        """E.g. ``"LIN, 4th order"`` or ``"CIRC, 3rd order"``."""
        return f"{self.path.kind}, {'4th' if self.order == 4 else '3rd'} order"

    @cached_property
    def _series(self) -> Series:
        return Series(self.coefficients)

    def path_parameter(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(u, u̇, ü, u⃛, u⁗)`` at times ``t`` [s] (each of the shape of ``t``)."""
        return self.profile.evaluate(t)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D).

        ``q`` is the series' configuration at ``u(t)``, checked by FK and refined by Newton
        iterations on the exact path pose until within ``ik_tol`` of it, so FK of every
        returned q is on the path;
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
        kin = Kinematics(robot)
        path = self.path
        for i in range(len(u)):
            q[i] = kin.refine(q[i], path, float(u[i]), self.ik_tol)
        return q


def cartesian_limits(tv: Any, ta: Any, tj: Any, ts: Any, rv: Any, ra: Any, rj: Any, rs: Any,
                     f: float) -> tuple[tuple[float, float, float, float],
                                        tuple[float, float, float, float]]:
    """The TCP linear and angular limits ``(v, a, j, s)``, defaults filled, scaled by f^k."""
    v = val.positive_float("tcp_velocity", tv)
    a = val.positive_float("tcp_acceleration", ta)
    j = val.positive_float("tcp_jerk", tj)
    if ts is None:
        s = j * j / a
        if not np.isfinite(s):
            raise InvalidInputError(
                "tcp_jerk", tj, "a jerk whose default snap tcp_jerk² / tcp_acceleration "
                "is finite", detail=f"tcp_jerk = {j:g}, tcp_acceleration = {a:g} give "
                "tcp_snap = inf; give a smaller tcp_jerk or a tcp_snap")
    else:
        s = val.positive_float("tcp_snap", ts)
    tcp = (v, a, j, s)
    rot = []
    for name, given, lin in (("rot_velocity", rv, v), ("rot_acceleration", ra, a),
                             ("rot_jerk", rj, j), ("rot_snap", rs, s)):
        rot.append(ROT_PER_METRE * lin if given is None else val.positive_float(name, given))
    fk = (f, f**2, f**3, f**4)
    tcp_s = tuple(x * g for x, g in zip(tcp, fk, strict=True))
    rot_s = tuple(x * g for x, g in zip(rot, fk, strict=True))
    return tcp_s, rot_s  # type: ignore[return-value]


def plan_path(
    cls: type[PathPlan],
    robot: Robot,
    goal: Any,
    start: Any,
    build: Callable[[pin.SE3, pin.SE3], Path],
    *,
    tcp: tuple[Any, Any, Any, Any],
    rot: tuple[Any, Any, Any, Any],
    order: Any,
    velocity_scaling: Any,
    max_stretch: Any,
    ik_tol: Any,
    ik_max_time: Any,
    check_dt: Any,
    seed: Any,
    scene: Any,
    clearance: Any,
    collisions: Any,
    speed_cap: Callable[[Path, tuple[float, ...]], float] | None = None,
    fit_rtol: float = FIT_RTOL,
    min_nodes_redundant: int = MIN_NODES,
    substeps_redundant: int = 1,
    **fields: Any,
) -> Any:
    """The plan of class ``cls`` of a motion along ``build(start placement, goal placement)``.

    Validates the common arguments (named as the planners name them), resolves the start
    and the goal (:mod:`..endpoints`), builds the path, plans ``u(t)`` under the path's
    limits (``speed_cap(path, tcp)``, if given, a further cap on ``u̇`` [1/s]), walks and
    fits the joint path (to ``fit_rtol`` of max |q'| at the validation nodes, from the
    degree ``min_nodes_redundant`` and with ``substeps_redundant`` RK4 steps per interval for
    more than 6 joints: :func:`.follower.walk`),
    stretches for the joint limits and checks collisions. ``fields`` are passed to ``cls``.
    """
    check_robot(robot)
    if robot.nv < 6:
        raise InvalidInputError("robot", robot.name, "a robot of 6 joints or more",
                                detail=f"{robot.name} has {robot.nv}: it cannot follow an "
                                "arbitrary 6-D path; use plan_ptp")
    val.check_seed(seed)
    order = val.profile_order(order)
    require_snap(robot, order)
    f = val.factor("velocity_scaling", velocity_scaling)
    check_dt = val.positive_float("check_dt", check_dt)
    ik_tol = val.positive_float("ik_tol", ik_tol)
    ik_max_time = None if ik_max_time is None else val.positive_float("ik_max_time",
                                                                       ik_max_time)
    max_stretch = val.positive_float("max_stretch", max_stretch)
    if max_stretch < 1.0:
        raise InvalidInputError("max_stretch", max_stretch, ">= 1")
    tcp_l, rot_l = cartesian_limits(*tcp, *rot, f)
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
    path = build(oM0, oM1)
    if beyond_reach(robot, oM1, ik_tol):
        raise path_error(robot, path, 1.0, "the goal is out of reach (beyond the arm's "
                         f"sure reach bound {robot.reach_bound[1]:.4g} m)")
    ulim = path.u_limits(tcp_l, rot_l, order)
    if speed_cap is not None and path.moves:
        ulim = (min(ulim[0], speed_cap(path, tcp_l)), *ulim[1:])
    _finite_u_limits(ulim, path, tcp_l, rot_l)
    prof = plan_axis(0.0, 1.0 if path.moves else 0.0, *ulim)
    if not path.moves:  # a zero move: stay, unless a goal configuration asks otherwise
        if q_goal_req is not None and not same_configuration(robot, q_start, q_goal_req):
            raise path_error(robot, path, 1.0, "the goal configuration has the start's "
                             f"pose but other joint values: a {path.noun} cannot move there")
        coef = np.zeros((1, robot.nv))
        q_end = q_start.copy()
    else:
        coef, q_start, q_end = walk(robot, path, q_start, ik_tol, prof.peaks.v,
                                    np.asarray(limits.v, dtype=float), fit_rtol,
                                    min_nodes_redundant, substeps_redundant)
    if q_goal_req is not None and path.moves:
        if robot.nv == 6 and not same_configuration(robot, q_end, q_goal_req):
            raise path_error(robot, path, 1.0, f"the {path.noun} from the start's IK branch "
                             "arrives in another configuration than the goal configuration "
                             f"(another branch): it arrives at "
                             f"{np.array2string(q_end, precision=4)}")
    series = Series(coef)
    lam, peaks = stretch(robot, series, prof, limits, order, max_stretch, path)
    prof_s = prof.time_scaled(lam) if lam != 1.0 else prof
    if world and collisions == "avoid":
        free_configuration(robot, "goal", q_end, scene, clearance)
    plan = cls(
        robot=robot, q_start=q_start, q_goal=q_end, duration=prof_s.duration, profile=prof_s,
        limits=limits, start_placement=oM0.copy(), goal_placement=oM1.copy(),
        goal_pose=goal_pose, start_pose=start_pose, tcp_limits=tcp_l, rot_limits=rot_l,
        cartesian_duration=prof.duration, time_scale=lam, tcp_speed_limit=tcp_l[0],
        check_dt=check_dt, coefficients=coef, peaks=peaks, path=path, ik_tol=ik_tol,
        scene=scene, clearance=clearance, collisions=collisions, **fields,
    )
    if world and collisions == "avoid" and plan.duration > 0.0:
        res = check_plan_collisions(plan, scene, clearance)
        if res.free is not True:
            raise collision_error([res], what=path.noun)
        plan = dataclasses.replace(plan, collision_results=(res,))
    return plan


_LIMIT_NAMES = ("velocity", "acceleration", "jerk", "snap")


def _finite_u_limits(ulim: tuple[Any, ...], path: Path, tcp: tuple[float, ...],
                     rot: tuple[float, ...]) -> None:
    """A limit of u(t) that overflows (a huge TCP limit over a short path) is an
    InvalidInputError naming the user's TCP or rotational argument, not the core's."""
    for k, x in enumerate(ulim):
        if x is None or np.isfinite(x):
            continue
        lin = path.length > 0.0 and not np.isfinite(tcp[k] / path.length)
        name = f"{'tcp' if lin else 'rot'}_{_LIMIT_NAMES[k]}"
        given = tcp[k] if lin else rot[k]
        size = f"length {path.length:g} m" if lin else f"rotation {path.angle:g} rad"
        raise InvalidInputError(name, given, "a limit that is finite per unit of the path",
                                detail=f"{given:g} over a path of {size} overflows a float; "
                                "give a smaller limit")
