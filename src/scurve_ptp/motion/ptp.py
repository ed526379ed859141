"""Point-to-point motion of a robot: :func:`plan_ptp` and the frozen :class:`PTPPlan`.

Pipeline: start and goal (configurations or end-effector poses) → IK (several solves, distinct
solutions kept) → per-joint S-curves of the core in the tangent space, synchronised → the
candidate with the shortest duration → optional stretch in time for a TCP speed limit →
the FK check report (:class:`scurve_ptp.CheckReport`, computed on first access).

The core plans ``q0 = 0 → q1 = pin.difference(model, q_start, q_goal)`` (nv values); the
configuration at time t is ``pin.integrate(model, q_start, δ(t))``, so continuous joints take
the short way round.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin

from .. import _validate as val
from ..collision import state as collision_state
from ..collision.swept import (
    MonotoneTravel,
    PeakVelocityTravel,
    SweptResult,
    check_swept,
    collision_error,
)
from ..collision.world import Scene
from ..core.joints import plan_joints
from ..core.profile import Samples, stretch
from ..core.trajectory import StateTrajectory
from ..errors import IKError, InvalidInputError
from ..kinematics import peak_tcp_speed, tcp_speed_bound
from ..robot.ik import MAX_ITERATIONS, IKResult, beyond_reach, solve_attempts, solve_ik
from ..robot.model import Limits, Robot, check_robot, require_snap
from ..robot.poses import as_se3
from .detour import (
    DEFAULT_PLANNER,
    DEFAULT_PLANNING_TIME,
    Detour,
    check_planner,
    check_planning_time,
    plan_detour,
)
from .endpoints import (
    collision_options,
    configuration,
    free_configuration,
    is_pose,
    moving_state,
    same_configuration,
    start_configuration,
    which_pose,
)
from .plan import PlanBase

__all__ = ["Candidate", "PTPPlan", "plan_ptp"]


@dataclass(frozen=True, eq=False)
class Candidate:
    """One goal configuration considered by :func:`plan_ptp`.

    Attributes:
        q: Goal configuration, nq values (within the limits).
        duration: Duration of the move from the start to ``q`` as it would be planned [s]:
            the synchronised S-curve duration under the (scaled) limits, times
            ``time_scale`` — i.e. after this candidate's own TCP speed stretch when a
            ``tcp_speed_limit`` is given. Candidates are sorted by it.
        ik: The IK result that produced it (``None`` for a configuration goal).
        time_scale: This candidate's TCP speed stretch λ ≥ 1 (1: no limit, or not needed);
            ``duration / time_scale`` is the unstretched duration.
    """

    q: np.ndarray
    duration: float
    ik: IKResult | None = None
    time_scale: float = 1.0


@dataclass(frozen=True, eq=False)
class PTPPlan(PlanBase):
    """A planned point-to-point motion.

    Attributes:
        robot: The robot.
        q_start: Start configuration, nq values.
        q_goal: Goal configuration, nq values.
        duration: Duration [s].
        trajectory: The core's :class:`~scurve_ptp.core.StateTrajectory` (rest to rest its
            subclass :class:`~scurve_ptp.JointTrajectory`) in the tangent
            space: from 0 to ``pin.difference(model, q_start, q_goal)`` (nv joints).
        limits: :class:`~scurve_ptp.robot.Limits` ``(v, a, j, s)`` the trajectory was
            planned with (after scaling and any TCP-speed stretch), each (nv,).
        candidates: Every distinct goal configuration considered, shortest first (by
            :attr:`Candidate.duration`, after each one's TCP speed stretch).
        goal_pose: The requested goal placement, or ``None`` for a configuration goal.
        start_pose: The requested start placement, or ``None``.
        time_scale: The TCP speed stretch λ ≥ 1 applied (1: none).
        tcp_speed_limit: The requested TCP speed limit [m/s], or ``None``.
        position_only: Whether the goal pose was solved for its position only.
        check_dt: Requested sample period of :attr:`check` [s] (the report uses at most
            duration / 1000 and at least duration / 200 000, for long moves;
            :attr:`CheckReport.dt` is the period used).
        scene: The obstacles the motion was planned to avoid, or ``None``.
        clearance: The distance links and obstacles were kept apart [m].
        collisions: ``"avoid"``, ``"report"`` or ``"ignore"`` (as given to plan_ptp; the
            check's collision section runs unless ``"ignore"``).
        collision_results: With ``"avoid"``, the swept check of every candidate tried,
            fastest first (the last one is the plan's, proven free).
        detour: ``None`` for a direct motion; when no direct motion was proven free, how
            the detour was found (:class:`~scurve_ptp.motion.detour.Detour`: waypoints,
            planner, planning time, validity queries); :attr:`trajectory` is then a
            :class:`~scurve_ptp.motion.detour.WaypointTrajectory` through the waypoints.
        moving_start: Whether it starts from a moving state (``start=(q, v, a, j)``):
            :attr:`trajectory` is then the core's state-to-state trajectory from it.
    """

    robot: Robot
    q_start: np.ndarray
    q_goal: np.ndarray
    duration: float
    trajectory: StateTrajectory
    limits: Limits
    candidates: tuple[Candidate, ...]
    goal_pose: pin.SE3 | None = None
    start_pose: pin.SE3 | None = None
    time_scale: float = 1.0
    tcp_speed_limit: float | None = None
    position_only: bool = False
    check_dt: float = 1e-3
    scene: Scene | None = None
    clearance: float = 0.0
    collisions: str = "ignore"
    collision_results: tuple[SweptResult, ...] = ()
    detour: Detour | None = None
    moving_start: bool = False

    @property
    def joints_monotone(self) -> bool:
        """The joints of a rest-to-rest S-curve never reverse: the swept collision check
        bounds each joint's travel by |Δq| (a MotionPlan option); a detour's and a moving
        start's may."""
        return self.detour is None and not self.moving_start

    @property
    def waypoints(self) -> np.ndarray | None:
        """A detour's waypoints (m, nq), start and goal included; ``None`` for a direct
        motion (a MotionPlan option: the page marks them)."""
        return None if self.detour is None else self.detour.waypoints

    @property
    def order(self) -> int:
        """4 (15-segment, snap-limited) or 3 (7-segment)."""
        return self.trajectory.order

    @cached_property
    def knots(self) -> np.ndarray:
        """Every joint's segment boundaries [s], sorted and unique."""
        kn = [ax.knots for ax in self.trajectory.axes if ax.duration > 0.0]
        return np.unique(np.concatenate(kn)) if kn else np.zeros(1)

    @property
    def peaks(self) -> np.ndarray:
        """The core's analytic peaks per joint, (nv, 4) (snap ``inf`` for 3rd order)."""
        return self.trajectory.peaks

    @property
    def label(self) -> str:
        """E.g. ``"PTP, 4th order, time sync"`` (``"PTP detour, ..."`` for a detour)."""
        order = "4th order" if self.order == 4 else "3rd order"
        sync = {"time": "time sync", "phase": "phase sync", "none": "unsynchronised"}
        kind = "PTP" if self.detour is None else "PTP detour"
        return f"{kind}, {order}, {sync.get(self.trajectory.sync, self.trajectory.sync)}"

    @property
    def delta(self) -> np.ndarray:
        """``pin.difference(model, q_start, q_goal)``, nv values."""
        return np.asarray(self.trajectory.q1, dtype=float)

    def configurations(self, delta: np.ndarray) -> np.ndarray:
        """Configurations ``integrate(q_start, δ)`` for tangent displacements δ (N, nv)."""
        return self.robot.integrate(self.q_start, delta)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        t_arr = np.atleast_1d(val.times("t", t))
        d, v, a, j, s = self.trajectory.evaluate(t_arr)
        return self.configurations(d), v, a, j, s

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``t`` (N,), ``q`` (N, nq), ``v``, ``a``, ``j``, ``s`` (N, nv).

        ``t[0] = 0`` and ``t[-1] = duration`` exactly; ``q[-1]`` is ``q_goal`` to rounding.
        Overrides :meth:`PlanBase.sample` to use the core trajectory's own sampler (its
        vectorised evaluator over the knot table); ``tcp_poses`` and ``state`` are the base's.
        """
        t, d, v, a, j, s = self.trajectory.sample(dt)
        return Samples(t, self.configurations(d), v, a, j, s)


def plan_ptp(
    robot: Robot,
    goal: Any,
    start: Any = None,
    *,
    sync: str = "time",
    velocity_scaling: float = 1.0,
    acceleration_scaling: float = 1.0,
    tcp_speed_limit: float | None = None,
    candidates: int = 8,
    order: int = 4,
    position_only: bool = False,
    ik_tol: float = 1e-6,
    ik_max_time: float | None = None,
    check_dt: float = 1e-3,
    seed: int | None = 0,
    scene: Scene | None = None,
    clearance: float = 0.0,
    collisions: str = "avoid",
    detour: bool = True,
    planner: str = DEFAULT_PLANNER,
    planning_time: float = DEFAULT_PLANNING_TIME,
) -> PTPPlan:
    """Plan a synchronised S-curve point-to-point motion to a pose or configuration.

    Limits: with ``f = velocity_scaling`` and ``g = acceleration_scaling`` the joints are
    planned with ``(f v, f² g a, f³ g^1.5 j, f⁴ g² s)``.

    * ``velocity_scaling`` is a speed override (the teach pendant's speed slider): the same
      motion, stretched exactly in time by ``1/f``. The time-optimal profile under
      ``(v/λ, a/λ², j/λ³, s/λ⁴)`` is the original one with every phase time multiplied by λ,
      so ``velocity_scaling=0.5`` doubles the duration exactly and halves every velocity.
    * ``acceleration_scaling`` softens only the dynamics: acceleration by ``g``, jerk and
      snap with the exponents of time scaling (``g^1.5``, ``g²``); velocity limits are kept,
      so the move lengthens by a factor between 1 and ``1/sqrt(g)``.

    ``tcp_speed_limit`` then stretches the plan by ``λ = peak / limit`` ≥ 1 (the peak TCP
    linear speed scales as 1/λ), planned as the limits ``(v/λ, a/λ², j/λ³, s/λ⁴)``. Each
    goal candidate is stretched by its own λ and the candidates are compared after the
    stretch (:attr:`Candidate.duration`), so the fastest move under the limit is chosen.

    Args:
        robot: The robot.
        goal: Goal, one of: a pose (``pin.SE3`` or 4x4 homogeneous matrix of
            ``robot.ee_frame`` in the world; build one with
            :func:`~scurve_ptp.pose`); a Pinocchio configuration (``robot.nq``
            values, a continuous joint as its (cos θ, sin θ) pair); or, for a robot with
            continuous joints (``nq != nv``), ``robot.nv`` joint angles [rad or m] in
            joint order, a continuous joint's angle θ converted to (cos θ, sin θ). For
            ``nq == nv`` the two last forms are the same. Bounded joints must be within
            their position limits (1e-9 tolerance).
        start: Start, in the same forms as ``goal``; default ``robot.home``. A start pose is
            solved by IK seeded from ``robot.home``. Or a moving state ``(q, v, a, j)``
            (configuration, then nv velocities, accelerations, jerks; e.g. a running plan's
            ``state(t)``): the joints are planned by the core's state-to-state S-curves from
            it (time-synchronised, the start outside the limits braked first), the goal
            candidates compared by those durations; no ``tcp_speed_limit`` (its stretch
            would change the start state) and no detour (a detour starts at rest).
        sync: ``"time"`` (default), ``"phase"`` (straight line in joint space) or ``"none"``.
        velocity_scaling: Speed override ``f``, 0 < f ≤ 1: exact time scaling by 1/f.
        acceleration_scaling: Factor ``g`` on acceleration (jerk g^1.5, snap g²), 0 < g ≤ 1.
        tcp_speed_limit: Cap on the peak TCP linear speed [m/s], > 0, or ``None``.
        candidates: IK solves for a goal pose (≥ 1): the first seeded from the start (with
            restarts up to :func:`~scurve_ptp.solve_ik`'s budget), the others one attempt
            each from a random
            in-limit seed. Each solution's revolute joints with a range over 2π are moved by
            multiples of 2π towards the start (same pose, shorter move); the distinct
            solutions are compared and the one with the shortest duration (after its TCP
            speed stretch, if any) is planned. Cost: about 0.3 ms per extra candidate
            (``candidates=1000`` takes ~0.3 s on a 6-joint arm), plus the swept collision
            check of each candidate tried with ``collisions="avoid"`` (a few ms each).
        order: 4 (15-segment, snap-limited; default) or 3 (7-segment baseline, no snap).
        position_only: Solve a goal (and start) pose for its position only.
        ik_tol: IK tolerance [m] and [rad].
        ik_max_time: A wall-clock budget of each IK solve [s], or ``None`` (default): the
            solves then stop after a count of restarts (``solve_ik``'s ``MAX_RESTARTS``),
            so the plan depends only on the inputs and ``seed``, not on the machine's load.
            With a time budget a loaded machine may fail a solve an idle one completes.
        check_dt: Sample period of the check report [s] (refined to at most
            duration / 1000, coarsened to at least duration / 200 000 for long moves,
            see :func:`scurve_ptp.check.check_plan`).
        seed: Seed of the IK restarts (reproducible plans), an integer >= 0, or ``None``
            for fresh randomness (then plans may differ from call to call).
        scene: Obstacles (:class:`~scurve_ptp.Scene`) the motion must keep ``clearance``
            from; ``None``: the robot's self-collisions only.
        clearance: Smallest distance allowed between the robot's links and the scene (and
            between links) [m], >= 0.
        collisions: ``"avoid"`` (default): each candidate's motion, fastest first, goes
            through the swept check (:func:`scurve_ptp.collision.check_swept`:
            continuous, it cannot miss a contact between two instants) and the first one
            proven free is planned; ``"report"``: the fastest is planned and the check
            reports its collisions; ``"ignore"``: no collision check. A robot without
            collision geometry and no scene is not checked.
        detour: With ``"avoid"``, when no candidate's direct motion is proven free, search
            a joint path around the obstacles to each candidate in turn with OMPL
            (:mod:`scurve_ptp.motion.detour`) and plan through its waypoints (default
            True); False: raise the ``CollisionError`` at once.
        planner: The OMPL planner of the detour search (``"RRTConnect"``; see
            :data:`scurve_ptp.motion.detour.PLANNERS`).
        planning_time: The detour search's budget per goal candidate [s], > 0 (default 1).

    Returns:
        The :class:`PTPPlan`; the one of ``candidates`` with the shortest duration.

    Raises:
        InvalidInputError: Invalid argument (named, with its valid range), ``robot`` not a
            :class:`Robot`, a start or goal configuration outside the joint limits (or 3,
            6 or 7 numbers that are not a configuration: the message says how to give a
            pose), a ``velocity_scaling`` / ``acceleration_scaling`` so small that the
            scaled limits underflow, a ``tcp_speed_limit`` so small that the stretch
            overflows (each message gives the smallest value accepted).
        IKError: No IK solution for the start or goal pose; the message begins with
            ``"start pose: "`` or ``"goal pose: "``.
        CollisionError: ``collisions="avoid"`` and no candidate's motion is proven free
            (and, with ``detour``, no detour found within the budget);
            ``.contacts`` has each candidate's first contact ``(time, pair, q)``.
    """
    check_robot(robot)
    val.check_seed(seed)
    f = val.factor("velocity_scaling", velocity_scaling)
    g = val.factor("acceleration_scaling", acceleration_scaling)
    if tcp_speed_limit is not None:
        tcp_speed_limit = val.positive_float("tcp_speed_limit", tcp_speed_limit)
    val.count("candidates", candidates)
    order = val.profile_order(order)
    require_snap(robot, order)
    position_only = val.flag("position_only", position_only)
    check_dt = val.positive_float("check_dt", check_dt)
    sync = val.sync_mode(sync)
    world = collision_options(robot, scene, clearance, collisions)
    detour = val.flag("detour", detour)
    options = (check_planner(planner), check_planning_time(planning_time)) if detour else None
    clearance = val.as_float("clearance", clearance)
    _check_scaled(robot, f, g, order)
    limits = Limits(robot.velocity * f, robot.acceleration * (g * f**2),
                    robot.jerk * (g**1.5 * f**3), robot.snap * (g**2 * f**4))

    state = moving_state(robot, start)
    if state is not None:  # a moving start: the core's state-to-state S-curves from it
        if tcp_speed_limit is not None:
            raise InvalidInputError("tcp_speed_limit", tcp_speed_limit, "None with a moving "
                                    "start", detail="its time stretch would change the start "
                                    "state; scale the limits (velocity_scaling) instead")
        start, options = state[0], None  # (a detour starts at rest)
    q_start, start_pose = start_configuration(robot, start, position_only=position_only,
                                              tol=ik_tol, max_time=ik_max_time, seed=seed)
    avoid = world and collisions == "avoid"  # "report" plans from and to a contact
    if avoid:
        free_configuration(robot, "start", q_start, scene, clearance)
    solver = _Planner(robot, q_start, limits, order, sync, tcp_speed_limit,
                      None if state is None else state[1:])
    goal_pose: pin.SE3 | None = None
    if is_pose(goal):
        goal_pose = as_se3("goal", goal)
        cands = _pose_candidates(solver, goal_pose, int(candidates), position_only, ik_tol,
                                 ik_max_time, seed)
    else:
        q = configuration(robot, "goal", goal)
        if avoid:
            free_configuration(robot, "goal", q, scene, clearance)
        cands = [solver.candidate(q, None)]
    cands.sort(key=lambda c: c.duration)
    results: tuple[SweptResult, ...] = ()
    if avoid:
        free_goals = cands if goal_pose is None else \
            _free_goal_candidates(robot, cands, scene, clearance)
        best, limits, traj, results, way = _first_free(solver, free_goals, scene,
                                                       clearance, options, seed)
        q_goal = robot.clip(best.q)
    else:
        best, way = cands[0], None
        q_goal = robot.clip(best.q)
        limits, traj = solver.final(q_goal, best.time_scale)
    return PTPPlan(
        robot=robot, q_start=q_start, q_goal=q_goal, duration=traj.duration, trajectory=traj,
        limits=limits, candidates=tuple(cands), goal_pose=goal_pose,
        start_pose=start_pose, time_scale=best.time_scale, tcp_speed_limit=tcp_speed_limit,
        position_only=position_only, check_dt=check_dt, scene=scene, clearance=clearance,
        collisions=collisions, collision_results=results, detour=way,
        moving_start=state is not None,
    )


def _free_goal_candidates(robot: Robot, cands: list[Candidate], scene: Scene | None,
                          clearance: float) -> list[Candidate]:
    """The candidates whose goal configuration is itself free of collisions.

    Raises:
        InvalidInputError: Every IK solution of the goal pose is in collision (naming the
            pair of the fastest): the pose itself cannot be reached without contact.
    """
    free, first = [], None
    for cand in cands:
        d, pair = collision_state.distance(robot, cand.q, scene)
        if pair is None or d > clearance:
            free.append(cand)
        elif first is None:
            first = (d, pair)
    if free:
        return free
    assert first is not None
    d, pair = first
    what = "in contact" if d <= 0.0 else f"closer than the clearance {clearance:g} m"
    raise InvalidInputError(
        "goal", "pose", "a goal pose reachable without collision",
        detail=f"all {len(cands)} IK solution(s) collide; at the fastest, {pair[0]} and "
        f"{pair[1]} are {what} (distance {d:.4g} m); pass collisions='ignore' (CLI: "
        "--collisions ignore) to plan anyway")


def _first_free(planner: _Planner, cands: list[Candidate], scene: Scene | None,
                clearance: float, detour: tuple[str, float] | None, seed: int | None
                ) -> tuple[Candidate, Limits, Any, tuple[SweptResult, ...], Detour | None]:
    """The fastest candidate whose motion the swept check proves free; else, with
    ``detour = (planner, planning_time)``, the first candidate OMPL finds a detour to.

    Raises:
        CollisionError: None is proven free (each candidate's first contact).
    """
    robot, q_start = planner.robot, planner.q_start
    results: list[SweptResult] = []
    travel: Any = MonotoneTravel(robot.model)
    for cand in cands:
        limits, traj = planner.final(robot.clip(cand.q), cand.time_scale)
        if traj.duration <= 0.0:
            return cand, limits, traj, tuple(results), None  # no motion: the start is free

        def evaluate_q(t: np.ndarray, traj: StateTrajectory = traj) -> np.ndarray:
            return robot.integrate(q_start, traj.evaluate(t)[0])

        if planner.moving is not None:  # joints may reverse: bound by the peak speeds
            travel = PeakVelocityTravel(np.maximum(np.asarray(traj.peaks)[:, 0],
                                                   np.abs(planner.moving[0])) * (1 + 1e-9))
        res = check_swept(robot, evaluate_q, traj.duration, travel, scene, clearance)
        results.append(res)
        if res.free is True:
            return cand, limits, traj, tuple(results), None
    if detour is None:
        raise collision_error(results)
    k, path, way, limits, lam = plan_detour(
        robot, q_start, [robot.clip(c.q) for c in cands], planner.limits, planner.order, scene,
        clearance, planner=detour[0], planning_time=detour[1], seed=seed, direct=results,
        tcp_speed_limit=planner.tcp_speed_limit)
    chosen = dataclasses.replace(cands[k], duration=path.duration, time_scale=lam)
    return chosen, limits, path, tuple(results), way


class _Planner:
    """The S-curve of a move from ``q_start`` to a goal configuration, under the limits."""

    def __init__(self, robot: Robot, q_start: np.ndarray, limits: Limits, order: int,
                 sync: str, tcp_speed_limit: float | None,
                 moving: tuple[np.ndarray, ...] | None = None) -> None:
        self.robot, self.q_start, self.limits = robot, q_start, limits
        self.order, self.sync, self.tcp_speed_limit = order, sync, tcp_speed_limit
        self.moving = moving  # (v, a, j) of a moving start, else None (at rest)

    def plan(self, d: np.ndarray, limits: Limits) -> StateTrajectory:
        v, a, j, s = limits
        if self.moving is not None:
            v0, a0, j0 = self.moving
            return plan_joints(np.zeros(len(d)), d, v, a, j, s if self.order == 4 else None,
                               sync=self.sync, v0=v0, a0=a0, j0=j0)
        return plan_joints(np.zeros(len(d)), d, v, a, j, s if self.order == 4 else None,
                           sync=self.sync)

    def trajectory(self, q: np.ndarray) -> StateTrajectory:
        return self.plan(pin.difference(self.robot.model, self.q_start, q), self.limits)

    def candidate(self, q: np.ndarray, res: IKResult | None) -> Candidate:
        """A goal candidate; with a TCP limit stretched by its own λ = peak / limit, which
        takes exactly λ T (time scaling): candidates are compared after the stretch."""
        traj = self.trajectory(q)
        lam = self.tcp_stretch(traj)
        if lam != 1.0:
            _check_stretch(lam, traj.duration, self.limits, self.order, self.tcp_speed_limit)
        return Candidate(q, traj.duration * lam, res, lam)

    def tcp_stretch(self, traj: StateTrajectory) -> float:
        """The time scale λ ≥ 1 that brings the peak TCP speed of ``traj`` to the limit."""
        if self.tcp_speed_limit is None or traj.duration <= 0.0:
            return 1.0
        if tcp_speed_bound(self.robot, traj.peaks[:, 0]) <= self.tcp_speed_limit:
            return 1.0  # the limit cannot bind: no FK needed

        def evaluate(t: np.ndarray) -> tuple[np.ndarray, ...]:
            d, v = traj.evaluate(t)[:2]
            return self.robot.integrate(self.q_start, d), v

        peak = peak_tcp_speed(self.robot, evaluate, traj.duration)
        return peak / self.tcp_speed_limit if peak > self.tcp_speed_limit else 1.0

    def final(self, q_goal: np.ndarray, lam: float) -> tuple[Limits, StateTrajectory]:
        """The limits and trajectory of the chosen goal, stretched by ``lam``."""
        traj = self.trajectory(q_goal)
        if lam == 1.0:
            return self.limits, traj
        limits = Limits(*stretch(self.limits, lam))
        return limits, self.plan(np.asarray(traj.q1), limits)


def _pose_candidates(planner: _Planner, goal_pose: pin.SE3, n: int, position_only: bool,
                     tol: float, max_time: float | None, seed: int | None
                     ) -> list[Candidate]:
    """Distinct IK solutions of the goal pose, as candidates.

    The first solve is seeded from the start, with restarts until its budget; the others
    one attempt each from a random in-limit seed (a miss costs ~0.3 ms).

    Raises:
        IKError: No solution (message begins with ``"goal pose: "``).
    """
    robot, q_start = planner.robot, planner.q_start
    rng = np.random.default_rng(seed)
    first_error: IKError | None = None
    cands: list[Candidate] = []
    for k in range(n):
        if k == 0:
            try:
                res = solve_ik(robot, goal_pose, q_start, position_only=position_only,
                               tol=tol, max_time=max_time,
                               seed=None if seed is None else seed + 1000)
            except IKError as exc:
                first_error = exc
                if beyond_reach(robot, goal_pose, tol):
                    break  # no other seed can do better
                continue
        else:
            out = solve_attempts(robot, goal_pose, robot.random_configuration(rng),
                                 position_only, tol, max_time, MAX_ITERATIONS, 0, None,
                                 time.perf_counter())
            if not isinstance(out, IKResult):
                continue
            res = out
        q_c = robot.nearest_equivalent(res.q, q_start)
        if any(same_configuration(robot, q_c, c.q) for c in cands):
            continue
        cands.append(planner.candidate(q_c, res))
    if not cands:
        if first_error is None:  # pragma: no cover - the first solve raised or succeeded
            raise IKError("goal pose: IK failed", q_start, math.inf, math.inf)
        raise which_pose("goal", first_error) from None
    return cands


_TINY = sys.float_info.min  # smallest positive normal float
_LOG_TINY = math.log(_TINY)
_LOG_HUGE = math.log(sys.float_info.max)


def _check_scaled(robot: Robot, f: float, g: float, order: int) -> None:
    """The scaled limits ``(f v, f² g a, f³ g^1.5 j, f⁴ g² s)`` are positive normal floats.

    Raises:
        InvalidInputError: Naming ``velocity_scaling`` (if ``f`` alone makes a limit
            underflow) or ``acceleration_scaling``, with the smallest factor accepted.
    """
    kinds = ((robot.velocity, 1, 0.0), (robot.acceleration, 2, 1.0), (robot.jerk, 3, 1.5),
             (robot.snap, 4, 2.0))[:4 if order == 4 else 3]
    lf, lg = math.log(f), math.log(g)

    def log_min(lim: np.ndarray) -> float:
        return math.log(float(np.min(lim)))

    # log of the smallest scaled limit of each kind: log L + k log f + e log g
    if all(log_min(L) + k * lf + e * lg >= _LOG_TINY for L, k, e in kinds):
        return
    if any(log_min(L) + k * lf < _LOG_TINY for L, k, _ in kinds):
        f_min = math.exp(max((_LOG_TINY - log_min(L) - e * min(lg, 0.0)) / k
                             for L, k, e in kinds))
        raise InvalidInputError(
            "velocity_scaling", f, f"0 < factor <= 1, at least {f_min:.3g} here",
            detail="a smaller factor makes the scaled limits (f v, f² a, f³ j, f⁴ s) "
            "underflow to zero")
    g_min = math.exp(max((_LOG_TINY - log_min(L) - k * lf) / e for L, k, e in kinds if e))
    raise InvalidInputError(
        "acceleration_scaling", g, f"0 < factor <= 1, at least {g_min:.3g} here",
        detail="a smaller factor makes the scaled limits (g a, g^1.5 j, g² s) underflow to "
        "zero")


def _check_stretch(lam: float, T: float, limits: tuple[np.ndarray, ...], order: int,
                   tcp_speed_limit: float | None) -> None:
    """The TCP speed stretch λ keeps ``λ T`` finite and ``(v/λ, a/λ², j/λ³, s/λ⁴)`` normal.

    Raises:
        InvalidInputError: Naming ``tcp_speed_limit``, with the smallest limit accepted.
    """
    kinds = limits[:4 if order == 4 else 3]
    # The largest λ allowed: L_k / λ^k >= tiny for every kind k, and λ T <= max float.
    log_lam_max = min(min((math.log(float(np.min(L))) - _LOG_TINY) / k
                          for k, L in enumerate(kinds, start=1)),
                      _LOG_HUGE - math.log(T))
    if math.isfinite(lam) and math.log(lam) <= log_lam_max:
        return
    assert tcp_speed_limit is not None
    peak = lam * tcp_speed_limit if math.isfinite(lam) else math.inf
    min_limit = tcp_speed_limit * math.exp(math.log(lam) - log_lam_max) \
        if math.isfinite(lam) else math.inf
    raise InvalidInputError(
        "tcp_speed_limit", tcp_speed_limit,
        f"> 0 [m/s], at least {min_limit:.3g} m/s for this move" if math.isfinite(min_limit)
        else "> 0 [m/s], a limit the stretch can reach",
        detail=f"the move's peak TCP speed {peak:.4g} m/s needs a stretch by λ = "
        f"{lam:.3g}, which makes the duration or the limits (v/λ, a/λ², j/λ³, s/λ⁴) "
        "overflow or underflow")
