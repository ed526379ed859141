"""Detours: a joint path around the obstacles, searched by OMPL, timed through its waypoints.

When no IK candidate's direct motion is proven free, :func:`plan_detour` searches a joint
path from the start to each goal candidate in turn with an OMPL planner (``RRTConnect`` by
default; :data:`PLANNERS`):

* **space** — the tangent displacements δ from the start (``q = integrate(q_start, δ)``),
  one real coordinate per joint, bounded by the joint's position limits (a continuous joint
  by ±2π: the planner never wraps a bounded joint);
* **state validity** — every checked pair (self and scene) farther apart than the clearance
  by the exact meshes (:func:`~scurve_ptp.motion.detour_adapter.state_free`);
* **motion validity** — the certified swept check of the straight joint segment
  (:func:`~scurve_ptp.motion.detour_adapter.segment_check`): a segment is valid only when
  proven free, so every edge OMPL keeps is certified (a segment with an interior
  configuration in contact is rejected first, without the swept check:
  :func:`~scurve_ptp.motion.detour_adapter.segment_blocked`);
* **simplification** — OMPL's path simplifier (partial shortcuts and vertex reduction),
  whose every new segment is checked by the same motion validator, then each final segment
  once more, then each inner waypoint pulled towards its neighbours' midpoint while both its
  segments stay proven (:func:`pull`, deterministic);
* **timing** — the waypoints driven through by
  :func:`~scurve_ptp.motion.detour_adapter.time_segments` (today stop-and-go: one
  phase-synchronised rest-to-rest S-curve per straight segment, which stays on the proven
  segment).

Each candidate gets ``planning_time`` seconds of search (the simplification included). The
search is deterministic for a given ``seed`` when it ends within its budget: OMPL's random
generator is re-seeded before each search (its log is silenced meanwhile; OMPL's seed is
process-wide, so concurrent searches in threads are not reproducible); a search or
simplification cut short by the budget depends on the machine's speed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from .. import _validate as val
from ..collision.swept import SweptResult, collision_error
from ..collision.world import Scene
from ..core.profile import Samples, check_sample_count, sample_times, stretch
from ..errors import CollisionError, InvalidInputError
from ..kinematics import peak_tcp_speed
from ..robot.model import Limits, Robot
from .detour_adapter import segment_blocked, segment_check, state_free, time_segments

__all__ = ["DEFAULT_PLANNER", "DEFAULT_PLANNING_TIME", "OPTIMIZING", "PLANNERS", "Detour", "Search",
           "WaypointTrajectory", "check_planner", "check_planning_time", "detour_not_found",
           "plan_detour", "pull", "search_path", "timed_path"]

DEFAULT_PLANNER = "RRTConnect"
DEFAULT_PLANNING_TIME = 1.0  # [s] per goal candidate
PLANNERS = ("RRTConnect", "RRT", "KPIECE1", "BKPIECE1", "LBKPIECE1", "PRM", "RRTstar",
            "PRMstar", "InformedRRTstar", "BITstar")
"""The OMPL geometric planners ``planner=`` may name. The first six stop at the first
path; the optimising ones (:data:`OPTIMIZING`) search for 80 % of ``planning_time`` and
leave the rest to the simplification."""

OPTIMIZING = frozenset({"RRTstar", "PRMstar", "InformedRRTstar", "BITstar"})
_SEARCH_SHARE = 0.8  # of the budget, for an optimising planner

_CONTINUOUS_RANGE = 2.0 * math.pi  # [rad] a continuous joint's travel either way


# ------------------------------------------------------------------------------------------
# The timed path
# ------------------------------------------------------------------------------------------
class _AxisKnots(NamedTuple):
    """One joint's knots along the whole path (what :attr:`PTPPlan.knots` reads)."""

    knots: np.ndarray
    duration: float


@dataclass(frozen=True, eq=False)
class WaypointTrajectory:
    """Straight joint segments through waypoints, each an S-curve, one after the other.

    Seen by :class:`~scurve_ptp.motion.ptp.PTPPlan` as its trajectory: tangent displacements
    from the start (nv values), ``evaluate(t) -> (δ, v, a, j, s)``.

    Attributes:
        segments: The core trajectory of each segment, from 0 to its own displacement.
        bases: (k, nv) displacement from the start at each segment's beginning.
        starts: (k + 1,) times [s] at which the segments begin, and the end.
    """

    segments: tuple[Any, ...]
    bases: np.ndarray
    starts: np.ndarray

    @property
    def order(self) -> int:
        """4 or 3 (the segments')."""
        return int(self.segments[0].order)

    @property
    def sync(self) -> str:
        """``"phase"``: every segment is a straight line in joint space."""
        return "phase"

    @property
    def duration(self) -> float:
        """Total duration [s]."""
        return float(self.starts[-1])

    @property
    def n(self) -> int:
        """Number of joints (nv)."""
        return int(self.bases.shape[1])

    @property
    def q0(self) -> tuple[float, ...]:
        return (0.0,) * self.n

    @cached_property
    def q1(self) -> tuple[float, ...]:
        """The total displacement (the goal's), nv values."""
        last = self.bases[-1] + np.asarray(self.segments[-1].q1, dtype=float)
        return tuple(float(x) for x in last)

    @cached_property
    def peaks(self) -> np.ndarray:
        """(nv, 4) the largest |v|, |a|, |j|, |s| of any segment."""
        out = np.max(np.stack([np.asarray(s.peaks) for s in self.segments]), axis=0)
        out.setflags(write=False)
        return out

    @property
    def cases(self) -> tuple[str, ...]:
        """The first segment's profile types (the CLI prints them)."""
        return tuple(self.segments[0].cases)

    @cached_property
    def axes(self) -> tuple[_AxisKnots, ...]:
        """Per joint, its knots along the whole path (each segment's, shifted)."""
        out = []
        for i in range(self.n):
            kn = [self.starts[k] + np.asarray(seg.axes[i].knots)
                  for k, seg in enumerate(self.segments) if seg.axes[i].duration > 0.0]
            kn.append(self.starts)
            out.append(_AxisKnots(np.unique(np.concatenate(kn)), self.duration))
        return tuple(out)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(δ, v, a, j, s)`` at times ``t`` [s] (1-D), each (len(t), nv); before 0 the
        start, after the end the goal at rest."""
        tt = np.atleast_1d(val.times("t", t)).reshape(-1)
        k = np.clip(np.searchsorted(self.starts, tt, side="right") - 1, 0,
                    len(self.segments) - 1)
        out = [np.zeros((len(tt), self.n)) for _ in range(5)]
        for m in np.unique(k).tolist():
            sel = k == m
            parts = self.segments[m].evaluate(tt[sel] - self.starts[m])
            for o, p in zip(out, parts, strict=True):
                o[sel] = p
            out[0][sel] += self.bases[m]
        return tuple(out)

    def sample(self, dt: float) -> Samples:
        """Every ``dt`` [s], ``t[0] = 0`` and ``t[-1] = duration``."""
        dt = val.positive_float("dt", dt)
        check_sample_count(self.duration, self.n, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self.evaluate(t))


def timed_path(deltas: np.ndarray, limits: Limits, order: int) -> WaypointTrajectory:
    """The waypoints ``deltas`` (m, nv; the first 0) timed by the adapter's segments."""
    steps = np.diff(deltas, axis=0)
    segs = time_segments(steps, limits, order)
    starts = np.concatenate([[0.0], np.cumsum([s.duration for s in segs])])
    bases = np.asarray(deltas[:-1], dtype=float).copy()
    bases.setflags(write=False)
    starts.setflags(write=False)
    return WaypointTrajectory(segs, bases, starts)


# ------------------------------------------------------------------------------------------
# The result
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Detour:
    """How a detour was found (``PTPPlan.detour``).

    Attributes:
        waypoints: (m, nq) configurations the motion passes through, start and goal
            included (after simplification).
        planner: The OMPL planner's name.
        planning_time: Wall time of the search over every candidate tried [s].
        validity_queries: State and motion validity queries made by the search and the
            simplification (``state_queries + motion_queries``).
        state_queries: Configurations checked (robot and scene with the clearance).
        motion_queries: Straight segments checked by the swept check.
        raw_waypoints: Waypoints of the planner's path before simplification.
        candidate: Index of the goal candidate reached (among those tried, fastest first).
        candidates_tried: Goal candidates searched.
        blends: (m - 2,) the blend size used at each inner waypoint (0: an exact stop).
        stop_and_go_duration: Duration of the same waypoints driven with a stop at each [s].
        seed: The seed of OMPL's random generator (``None``: not re-seeded).
    """

    waypoints: np.ndarray
    planner: str
    planning_time: float
    validity_queries: int
    state_queries: int
    motion_queries: int
    raw_waypoints: int
    candidate: int
    candidates_tried: int
    blends: np.ndarray
    stop_and_go_duration: float
    seed: int | None

    def __str__(self) -> str:
        return (f"detour via {len(self.waypoints) - 2} waypoint(s) ({self.planner}, "
                f"{self.planning_time * 1e3:.0f} ms, {self.validity_queries} validity "
                f"queries, candidate {self.candidate} of {self.candidates_tried} tried)")


class Search(NamedTuple):
    """One OMPL search (:func:`search_path`).

    Attributes:
        deltas: (m, nv) the simplified path as displacements from the start, or ``None``.
        raw: Waypoints before simplification (0 when none found).
        elapsed: Wall time [s].
        state_queries: State validity queries.
        motion_queries: Motion validity (swept) queries.
        status: OMPL's planner status text.
        solve_time: The part of ``elapsed`` spent in OMPL's search (the rest: the
            simplification and the final checks) [s].
    """

    deltas: np.ndarray | None
    raw: int
    elapsed: float
    state_queries: int
    motion_queries: int
    status: str
    solve_time: float = 0.0


def check_planner(planner: Any) -> str:
    """``planner`` as one of :data:`PLANNERS`.

    Raises:
        InvalidInputError: Anything else, listing the names.
    """
    if not isinstance(planner, str) or planner not in PLANNERS:
        raise InvalidInputError("planner", planner, "an OMPL planner: " + ", ".join(PLANNERS))
    return planner


def check_planning_time(value: Any) -> float:
    """A search budget > 0 [s] (at most a day).

    Raises:
        InvalidInputError: Not a finite time in (0, 86400].
    """
    t = val.as_float("planning_time", value)
    if not 0.0 < t <= 86400.0:
        raise InvalidInputError("planning_time", value, "a time in (0, 86400] [s]")
    return t


# ------------------------------------------------------------------------------------------
# The search
# ------------------------------------------------------------------------------------------
def _tangent_bounds(robot: Robot, q_start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of δ = difference(q_start, q) per tangent coordinate (nv)."""
    model = robot.model
    lo, hi = np.empty(robot.nv), np.empty(robot.nv)
    for jid in range(1, model.njoints):
        iq, iv = model.idx_qs[jid], model.idx_vs[jid]
        nqj, nvj = model.nqs[jid], model.nvs[jid]
        if nvj == 0:
            continue
        if nvj != 1:
            raise InvalidInputError("robot", robot.name, "a robot whose joints have one "
                                    "degree of freedom each (revolute, prismatic or "
                                    "continuous) for a detour search",
                                    detail=f"joint {model.names[jid]!r} has {nvj}")
        a, b = float(robot.lower[iq]), float(robot.upper[iq])
        if nqj == 1 and math.isfinite(a) and math.isfinite(b):
            lo[iv], hi[iv] = a - q_start[iq], b - q_start[iq]
        else:  # continuous (cos, sin), or an unbounded joint
            lo[iv], hi[iv] = -_CONTINUOUS_RANGE, _CONTINUOUS_RANGE
    return lo, hi


def _ompl_seed(seed: int, k: int) -> int:
    """OMPL's seed (> 0, 32 bits) of candidate ``k``'s search."""
    return (int(seed) * 7919 + k) % (2**31 - 2) + 1


def search_path(robot: Robot, q_start: np.ndarray, q_goal: np.ndarray,
                scene: Scene | None, clearance: float, *, planner: str = DEFAULT_PLANNER,
                planning_time: float = DEFAULT_PLANNING_TIME, seed: int | None = 0
                ) -> Search:
    """Search a free joint path from ``q_start`` to ``q_goal`` with OMPL and simplify it.

    Both ends must be free (the caller checked them). Every segment of the path returned is
    proven free by the swept check with ``clearance``.

    Args:
        robot: The robot (with collision geometry).
        q_start, q_goal: Configurations (nq).
        scene: The obstacles, or ``None``.
        clearance: [m] ≥ 0.
        planner: One of :data:`PLANNERS`.
        planning_time: The budget of search and simplification [s].
        seed: OMPL's seed (an integer ≥ 0), or ``None`` (not re-seeded).
    """
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    t0 = time.perf_counter()
    nv = robot.nv
    lo, hi = _tangent_bounds(robot, q_start)
    d_goal = robot.difference(q_start, q_goal)[0]
    counts = [0, 0]
    failure: list[BaseException] = []

    def configurations(d: np.ndarray) -> np.ndarray:
        return robot.integrate(q_start, d)

    def read(state: Any) -> np.ndarray:
        return np.fromiter((state[i] for i in range(nv)), dtype=float, count=nv)

    def state_valid(state: Any) -> bool:
        counts[0] += 1
        try:
            return state_free(robot, configurations(read(state))[0], scene, clearance)
        except BaseException as exc:  # noqa: BLE001 - re-raised after OMPL returns
            failure.append(exc)
            return False

    def segment_free(a: np.ndarray, b: np.ndarray) -> SweptResult:
        counts[1] += 1
        step = b - a
        return segment_check(robot, lambda s: configurations(a[None, :] + s[:, None] * step),
                             scene, clearance)

    def motion_valid(a: np.ndarray, b: np.ndarray) -> bool:
        step = b - a
        if segment_blocked(robot, lambda s: configurations(a[None, :] + s[:, None] * step),
                           scene, clearance):
            counts[1] += 1
            return False
        return segment_free(a, b).free is True

    class _Motion(ob.MotionValidator):
        def checkMotion(self, s1: Any, s2: Any) -> bool:  # noqa: N802 - OMPL's name
            try:
                return motion_valid(read(s1), read(s2))
            except BaseException as exc:  # noqa: BLE001
                failure.append(exc)
                return False

    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        if seed is not None:
            ou.RNG.setSeed(_ompl_seed(seed, 0))
        space = ob.RealVectorStateSpace(nv)
        bounds = ob.RealVectorBounds(nv)
        for i in range(nv):
            bounds.setLow(i, float(lo[i]))
            bounds.setHigh(i, float(hi[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        si = ss.getSpaceInformation()
        ss.setStateValidityChecker(state_valid)
        validator = _Motion(si)
        si.setMotionValidator(validator)
        start, goal = space.allocState(), space.allocState()
        for i in range(nv):
            start[i] = 0.0
            goal[i] = float(d_goal[i])
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(getattr(og, planner)(si))
        status = ss.solve(planning_time * (_SEARCH_SHARE if planner in OPTIMIZING else 1.0))
        solve_time = time.perf_counter() - t0
        post = t0 + planning_time  # a safety net: the simplification's work is bounded
        deltas, raw = None, 0
        if ss.haveExactSolutionPath() and not failure:
            path = ss.getSolutionPath()
            raw = int(path.getStateCount())
            _simplify(og.PathSimplifier(si), path, post)
            deltas = np.array([read(path.getState(i)) for i in range(path.getStateCount())])
        text = str(status)
    finally:
        ou.setLogLevel(level)
    if failure:
        raise failure[0]
    if deltas is not None:
        deltas = _final_path(deltas, d_goal, segment_free)
    if deltas is not None and len(deltas) > 2:
        deltas = pull(deltas, motion_valid, post, passes=2)
    return Search(deltas, raw, time.perf_counter() - t0, counts[0], counts[1], text,
                  solve_time)


def _simplify(simplifier: Any, path: Any, deadline: float) -> None:
    """OMPL's vertex reduction and shortcuts until no change or the deadline (each OMPL step
    checks its new segments with the motion validator)."""
    for _ in range(2):
        if time.perf_counter() >= deadline:
            return
        n = path.getStateCount()
        changed = simplifier.partialShortcutPath(path)  # may add vertices: reduce them after
        if time.perf_counter() >= deadline:
            return
        changed = simplifier.reduceVertices(path) or changed
        if not changed and path.getStateCount() == n:
            return


_PULL = (1.0, 0.5, 0.25, 0.125)  # fractions of the way to the neighbours' midpoint tried


def pull(deltas: np.ndarray, free: Callable[[np.ndarray, np.ndarray], bool],
          deadline: float, passes: int = 4) -> np.ndarray:
    """Shorten the path: move each inner waypoint towards the midpoint of its neighbours,
    by the largest of :data:`_PULL` whose two segments are proven free (deterministic; the
    path stays certified, segment by segment)."""
    out = deltas.copy()
    for _ in range(passes):
        moved = False
        for k in range(1, len(out) - 1):
            mid = 0.5 * (out[k - 1] + out[k + 1])
            for frac in _PULL:
                if time.perf_counter() >= deadline:
                    return out
                cand = out[k] + frac * (mid - out[k])
                if free(out[k - 1], cand) and free(cand, out[k + 1]):
                    moved = moved or bool(np.max(np.abs(cand - out[k])) > 1e-6)
                    out[k] = cand
                    break
        if not moved:
            break
    return out


def _final_path(deltas: np.ndarray, d_goal: np.ndarray,
                segment_free: Callable[[np.ndarray, np.ndarray], SweptResult]) -> np.ndarray | None:
    """The path with its exact ends and no repeated waypoint; each segment checked once
    more (the certificate of the path returned), ``None`` if one is not proven free."""
    deltas = deltas.copy()
    deltas[0] = 0.0
    deltas[-1] = d_goal
    keep = [0] + [k for k in range(1, len(deltas))
                  if np.max(np.abs(deltas[k] - deltas[k - 1])) > 1e-12]
    deltas = deltas[keep]
    if len(deltas) < 2:
        return None
    for a, b in zip(deltas[:-1], deltas[1:], strict=True):
        if segment_free(a, b).free is not True:
            return None
    return deltas


# ------------------------------------------------------------------------------------------
# Over the goal candidates
# ------------------------------------------------------------------------------------------
def plan_detour(robot: Robot, q_start: np.ndarray, goals: Sequence[np.ndarray],
                limits: Limits, order: int, scene: Scene | None, clearance: float,
                *, planner: str = DEFAULT_PLANNER,
                planning_time: float = DEFAULT_PLANNING_TIME, seed: int | None = 0,
                direct: Sequence[SweptResult] = (), tcp_speed_limit: float | None = None
                ) -> tuple[int, WaypointTrajectory, Detour, Limits, float]:
    """A detour to the first goal candidate (in the order given) that OMPL connects.

    Args:
        robot: The robot.
        q_start: Start (nq), free.
        goals: Goal candidates (each nq, free), fastest first.
        limits: The joint limits (scaled; before any TCP speed stretch).
        order: 4 or 3.
        scene, clearance: As for :func:`~scurve_ptp.plan_ptp`.
        planner: One of :data:`PLANNERS`.
        planning_time: Budget per candidate [s].
        seed: OMPL's seed, or ``None``.
        direct: The swept check of each candidate's direct motion (for the error message).
        tcp_speed_limit: Cap on the peak TCP linear speed [m/s], or ``None``: the detour is
            stretched in time by its own λ = peak / limit when it exceeds it.

    Returns:
        ``(index of the candidate reached, its timed path, the Detour record, the limits
        it was timed with, its TCP speed stretch λ ≥ 1)``.

    Raises:
        CollisionError: No candidate connected within its budget (:func:`detour_not_found`).
    """
    planner = check_planner(planner)
    planning_time = check_planning_time(planning_time)
    spent, n_state, n_motion = 0.0, 0, 0
    for k, q_goal in enumerate(goals):
        found = search_path(robot, q_start, q_goal, scene, clearance, planner=planner,
                            planning_time=planning_time,
                            seed=None if seed is None else _ompl_seed(seed, k))
        spent += found.elapsed
        n_state += found.state_queries
        n_motion += found.motion_queries
        if found.deltas is None:
            continue
        traj = timed_path(found.deltas, limits, order)
        lim, lam = limits, _tcp_stretch(robot, q_start, traj, tcp_speed_limit)
        if lam > 1.0:
            lim = Limits(*stretch(limits, lam))
            traj = timed_path(found.deltas, lim, order)
        waypoints = robot.integrate(q_start, found.deltas)
        waypoints[-1] = q_goal
        waypoints.setflags(write=False)
        blends = np.zeros(max(len(waypoints) - 2, 0))
        blends.setflags(write=False)
        info = Detour(waypoints, planner, spent, n_state + n_motion, n_state, n_motion,
                      found.raw, k, k + 1, blends, traj.duration, seed)
        return k, traj, info, lim, lam
    raise detour_not_found(len(goals), spent, planning_time, planner, direct)


def _tcp_stretch(robot: Robot, q_start: np.ndarray, traj: WaypointTrajectory,
                 tcp_speed_limit: float | None) -> float:
    """λ ≥ 1 bringing the path's peak TCP speed to ``tcp_speed_limit`` (1: none needed)."""
    if tcp_speed_limit is None or traj.duration <= 0.0:
        return 1.0

    def evaluate(t: np.ndarray) -> tuple[np.ndarray, ...]:
        d, v = traj.evaluate(t)[:2]
        return robot.integrate(q_start, d), v

    peak = peak_tcp_speed(robot, evaluate, traj.duration, humps=len(traj.segments) + 2)
    return peak / tcp_speed_limit if peak > tcp_speed_limit else 1.0


def detour_not_found(n: int, spent: float, planning_time: float, planner: str,
                     direct: Sequence[SweptResult]) -> CollisionError:
    """The error of a failed detour search: candidates tried, time spent, and the blocking
    pair of each direct motion (as :func:`~scurve_ptp.collision.swept.collision_error`
    words it)."""
    blocked = ""
    if direct:
        blocked = "; direct motions: " + str(collision_error(direct)).split(": ", 1)[1]
    msg = (f"no collision-free motion: no direct motion is proven free and {planner} found "
           f"no detour to any of {n} goal candidate(s) within {planning_time:g} s each "
           f"({spent:.3g} s spent){blocked}; raise planning_time (CLI: --planning-time) or "
           "move the goal")
    return CollisionError(msg, tuple(r.first_contact for r in direct))
