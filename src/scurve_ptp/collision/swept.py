"""The certified swept check: a continuous collision check of a motion that cannot miss a contact.

**Certificate** (per pair, per time interval ``[t0, t1]``). With ``Δ_i = ∫|q̇_i| dt`` the
travel of joint ``i`` over the interval and ``r`` the pair's lever arms
(:func:`scurve_ptp.collision.geometry.pair_lever_arms`), no point of the pair moves relative to
the other body by more than ``D = Σ_i r_i Δ_i``. The distance ``d`` is 1-Lipschitz in that
displacement and the travel integral is additive, so for every ``t`` in the interval
``d(t) ≥ max(d(t0) − x, d(t1) − (D − x)) ≥ (d(t0) + d(t1) − D) / 2`` (``x``: the part of the
travel spent before ``t``). The interval is free with clearance ``c`` when

    D < d(t0) + d(t1) − 2c

(implied by the one-sided ``D < d(t0) − c``, and it uses both samples). Distances are first
reduced by ``1e-5 m + 1e-5 |d|`` (GJK's stopping tolerance; ``1e-9 m + 1e-5 |d|`` for a pair
with a half-space, whose distance coal computes in closed form, so that a link resting a few
micrometres above a table can still be proven free). ``d`` is the tightest sound
distance at hand (:meth:`~.state.CollisionWorld.distances`): the hulls' (a lower bound), or
the exact meshes' where the hulls are within ``c + min(D/2, EXACT_MARGIN)`` of each other —
in particular wherever the hulls violate the clearance, so every contact reported is one of
the exact meshes. Before the search the broad phase (:meth:`~.state.CollisionWorld.near_pairs`)
drops the obstacles no robot geometry can come within ``c`` of during the whole motion (its
box at the start grown by its travel bound over ``[0, T]``).

**Search**: breadth-first adaptive bisection (Schwarzer, Saha & Latombe 2005, "Adaptive
dynamic collision checking for single and multiple articulated robots in complex
environments", IEEE T-RO 21(3); the bound of hpp-core's continuous validation). Each interval
carries the pairs not yet certified on it; a pair leaves an interval as soon as its
certificate holds, so a far pair costs two queries per motion. The midpoints of one level are
evaluated in one vectorised call.

**Answers**: ``free=True`` only when every pair is certified on every interval of a partition
of ``[0, T]``; ``free=False`` when a sampled instant violates the clearance (a real contact of
the convex hulls there); ``None`` ("not proven"): the query budget ran out, or an interval
shorter than ``time_resolution`` could not be certified (a pass grazing within ~1e-5 m of
the clearance) — never ``True`` then. A contact at ``t = 0`` (a start in contact) is reported
as the first contact, at 0. After a contact the intervals before it are refined to
``contact_resolution``, so the first contact lies in ``[certified_until, time]``.

**Travel.** :class:`MonotoneTravel` — ``Δ = |q(t1) ⊖ q(t0)|`` per joint, exact when no joint
reverses, as in rest-to-rest S-curve PTP moves (each joint's velocity keeps the sign of its
displacement); :func:`monotone_travel` builds it for a plan. :class:`PeakVelocityTravel` —
``v_max (t1 − t0)``, for any motion. Any callable ``travel(t0, t1) -> (nv,)`` works too.

**Entry points**: :func:`check_swept` (any motion ``q(t)``), :func:`check_segment` (the
straight joint segment ``q0 → q1``, e.g. an edge of a sampling planner),
:func:`check_plan_collisions` (a MotionPlan). The report section is
:mod:`scurve_ptp.check.collision`.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from .._validate import as_float
from ..core.profile import Samples
from ..errors import CollisionError, InvalidInputError
from .geometry import DIST_TOL_REL, Obstacles
from .state import CollisionWorld, collision_world

if TYPE_CHECKING:
    from ..motion.base import MotionPlan
    from ..robot.model import Robot

__all__ = [
    "COLLISION_MODES", "DEFAULT_BUDGET", "EXACT_MARGIN", "Contact", "MonotoneTravel",
    "PeakVelocityTravel", "SweptResult", "check_plan_collisions", "check_segment",
    "check_swept", "collision_error", "monotone_travel", "result_lines", "travel_bound",
]

DEFAULT_BUDGET = 100_000
"""Geometry (pair distance) queries allowed per swept check by default."""

EXACT_MARGIN = 0.02
"""[m] A sampled pair is measured on its exact meshes where its hulls are within
``clearance + min(D / 2, EXACT_MARGIN)`` (``D``: its travel bound over the interval)."""

COLLISION_MODES = ("avoid", "report", "ignore")
"""What a planner does with collisions: skip colliding candidates, report them in the check,
or not check at all."""


# ------------------------------------------------------------------------------------------
# Travel bounds
# ------------------------------------------------------------------------------------------
class MonotoneTravel:
    """Exact joint travel of a motion whose joints are each monotone in time.

    ``travel(t0, t1) = |q(t1) ⊖ q(t0)|`` (``pin.difference``, nv values [rad or m]), which is
    ``∫|q̇_i| dt`` when no joint reverses — true for rest-to-rest S-curve PTP moves, whatever
    the synchronisation. For a continuous joint the difference is the shorter angle: exact
    while the joint turns by less than π over the whole move (``plan_ptp`` moves it by
    ``pin.difference(q_start, q_goal)``, at most π).

    Args:
        model: The ``pin.Model``.
        q_of_t: The motion ``q(t)`` for one time, only needed to call ``travel(t0, t1)``
            directly; :func:`check_swept` uses :meth:`batch` on the configurations it has.
    """

    def __init__(self, model: pin.Model, q_of_t: Callable[[float], Any] | None = None):
        self.model = model
        self.q_of_t = q_of_t
        self.euclidean = model.nq == model.nv

    def __call__(self, t0: float, t1: float) -> np.ndarray:
        if self.q_of_t is None:
            raise InvalidInputError("q_of_t", None, "a motion q(t) to call travel(t0, t1)")
        q0 = np.asarray(self.q_of_t(t0), dtype=float).reshape(-1)
        q1 = np.asarray(self.q_of_t(t1), dtype=float).reshape(-1)
        return np.abs(pin.difference(self.model, q0, q1))

    def batch(self, t0: np.ndarray, t1: np.ndarray, q0: np.ndarray, q1: np.ndarray
              ) -> np.ndarray:
        """Travel (n, nv) over n intervals from their end configurations q0, q1 (n, nq)."""
        if self.euclidean:
            return np.abs(q1 - q0)
        return np.abs(np.array([pin.difference(self.model, a, b) for a, b in zip(q0, q1,
                                                                                strict=True)]))


class PeakVelocityTravel:
    """Travel bound ``v_max (t1 − t0)`` from peak joint speeds ``v_max`` (nv values ≥ 0
    [rad/s or m/s]): sound for any motion whose joint speeds stay within ``v_max``."""

    def __init__(self, v_max: Any):
        v = np.asarray(v_max, dtype=float).reshape(-1)
        if not (np.all(np.isfinite(v)) and np.all(v >= 0)):
            raise InvalidInputError("v_max", v, "finite speeds >= 0 [rad/s or m/s]")
        self.v_max = v

    def __call__(self, t0: float, t1: float) -> np.ndarray:
        return self.v_max * abs(t1 - t0)

    def batch(self, t0: np.ndarray, t1: np.ndarray, q0: np.ndarray, q1: np.ndarray
              ) -> np.ndarray:
        """Travel (n, nv) over n intervals."""
        return np.abs(t1 - t0)[:, None] * self.v_max[None, :]


def monotone_travel(plan: MotionPlan) -> MonotoneTravel:
    """:class:`MonotoneTravel` of a plan whose joints never reverse (rest-to-rest S-curve
    PTP): travel over ``[t0, t1]`` = ``|q(t1) ⊖ q(t0)|`` per joint."""
    return MonotoneTravel(plan.robot.model, lambda t: plan.evaluate(t)[0][0])


def travel_bound(plan: MotionPlan, samples: Samples | None = None
                 ) -> MonotoneTravel | PeakVelocityTravel:
    """A travel bound for ``plan``: :func:`monotone_travel` when the plan declares
    ``joints_monotone = True``; else :class:`PeakVelocityTravel` of its peak joint speeds
    [rad/s or m/s]: the larger of ``plan.peaks[:, 0]`` and, if ``samples`` are given, the
    sampled peak plus ``plan.limits.a · dt / 2`` (how far the speed can rise between two
    samples ``dt`` apart within the acceleration limits, which the limits section checks),
    ×(1 + 1e-9)."""
    if getattr(plan, "joints_monotone", False) is True:
        return monotone_travel(plan)
    v = np.asarray(plan.peaks, dtype=float)[:, 0].copy()
    if samples is not None and len(samples.t) > 1:
        dt = float(np.max(np.diff(samples.t)))
        sampled = np.max(np.abs(samples.v), axis=0) + np.asarray(plan.limits.a) * dt / 2
        v = np.maximum(v, sampled)
    return PeakVelocityTravel(v * (1.0 + 1e-9))


# ------------------------------------------------------------------------------------------
# Result
# ------------------------------------------------------------------------------------------
class Contact(NamedTuple):
    """A sampled instant where a pair violates the clearance.

    Attributes:
        time: Time [s].
        pair: ``(name_a, name_b)``.
        q: Configuration (nq,).
        distance: The pair's distance there [m] (≤ clearance; negative: penetration).
        first: True when ``time`` is the first contact to the contact resolution: the
            motion is certified free on ``[0, certified_until]`` and ``certified_until`` is
            within two resolutions of ``time``.
        certified_until: ``[0, certified_until]`` is certified free [s].
    """

    time: float
    pair: tuple[str, str]
    q: np.ndarray
    distance: float
    first: bool
    certified_until: float


@dataclass(frozen=True)
class SweptResult:
    """Outcome of :func:`check_swept`.

    Attributes:
        free: True (proven free with the clearance), False (a contact was found:
            :attr:`contact`), None (not proven: budget or resolution exhausted).
        min_distance: Smallest pair distance over the instants sampled [m] (the true
            minimum over the motion can be lower, within the certified margins).
        min_pair: Its pair, or ``None`` when nothing was checked.
        min_time: Its time [s].
        contact: The earliest violating sample found, or ``None``.
        queries: Geometry (pair distance) queries made.
        configurations: Configurations evaluated (FK and placements).
        intervals: Intervals examined.
        unresolved: Intervals left uncertified (budget or resolution).
        reason: A short explanation of the answer.
        elapsed: Wall time [s].
        clearance: The clearance checked [m].
        exact_queries: Of ``queries``, those on the exact meshes.
        scene: The scene checked (``None``: self-collisions only).
        scene_version: Its :attr:`~scurve_ptp.Scene.version` at the check (-1 without a
            scene): a report reuses the result while the scene is unchanged.
        duration: The duration checked [s].
    """

    free: bool | None
    min_distance: float
    min_pair: tuple[str, str] | None
    min_time: float
    contact: Contact | None
    queries: int
    configurations: int
    intervals: int
    unresolved: int
    reason: str
    elapsed: float
    clearance: float = 0.0
    exact_queries: int = 0
    scene: Any = field(default=None, repr=False, compare=False)
    scene_version: int = -1
    duration: float = 0.0

    def matches(self, scene: Any, clearance: float, duration: float) -> bool:
        """Whether this result answers a check of ``scene`` (same object, same version),
        ``clearance`` and ``duration`` (the planner's result reused by the report)."""
        version = -1 if scene is None else int(scene.version)
        return (self.scene is scene and self.scene_version == version
                and self.clearance == clearance and self.duration == duration)

    @property
    def first_contact(self) -> tuple[float, tuple[str, str], np.ndarray] | None:
        """``(time [s], pair, q)`` of :attr:`contact`, or ``None``."""
        c = self.contact
        return None if c is None else (c.time, c.pair, c.q)


# ------------------------------------------------------------------------------------------
# The swept check
# ------------------------------------------------------------------------------------------
def _q_batch(q_of_t: Callable[..., Any], ts: np.ndarray, nq: int, vectorized: bool
             ) -> np.ndarray:
    if vectorized:
        out = np.asarray(q_of_t(ts), dtype=float)
        if out.shape != (len(ts), nq):
            raise InvalidInputError("evaluate_q", f"a result of shape {out.shape}",
                                    f"({len(ts)}, {nq}) configurations for {len(ts)} times "
                                    "(vectorized=True); pass vectorized=False for q(t) of "
                                    "one time")
    else:
        out = np.array([np.asarray(q_of_t(float(t)), dtype=float).reshape(-1) for t in ts])
        if out.shape != (len(ts), nq):
            raise InvalidInputError("evaluate_q", f"a result of shape {out.shape[1:]}",
                                    f"({nq},) per time")
    if not np.all(np.isfinite(out)):
        raise InvalidInputError("evaluate_q", "NaN or inf", "finite configurations")
    return out


def _travel_batch(travel: Any, t0: np.ndarray, t1: np.ndarray, q0: np.ndarray,
                  q1: np.ndarray, nv: int) -> np.ndarray:
    if hasattr(travel, "batch"):
        out = np.asarray(travel.batch(t0, t1, q0, q1), dtype=float)
    else:
        out = np.array([np.asarray(travel(float(a), float(b)), dtype=float).reshape(-1)
                        for a, b in zip(t0, t1, strict=True)])
    if out.shape != (len(t0), nv):
        raise InvalidInputError("travel", f"a result of shape {out.shape[1:]}",
                                f"({nv},) joint travels per interval")
    if not np.all(out >= 0):  # also rejects NaN
        raise InvalidInputError("travel", "negative or NaN", "joint travels >= 0")
    return out


def _safe(d: np.ndarray, tol: np.ndarray) -> np.ndarray:
    return d - (tol + DIST_TOL_REL * np.abs(d))


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise InvalidInputError(name, value, "an integer >= 1")
    return int(value)


def check_swept(robot: Robot, evaluate_q: Callable[..., Any], duration: float, travel: Any,
                scene: Obstacles | None = None, clearance: float = 0.0,
                budget: int = DEFAULT_BUDGET, *, vectorized: bool = True,
                time_resolution: float | None = None, locate_first: bool = True,
                contact_resolution: float | None = None) -> SweptResult:
    """Continuous collision check of a motion ``q(t)`` over ``[0, duration]`` (module docstring).

    Args:
        robot: The robot (with collision geometry).
        evaluate_q: The motion: with ``vectorized=True`` (default) a callable taking a 1-D
            array of n times [s] and returning (n, nq) configurations (e.g.
            ``lambda t: plan.evaluate(t)[0]``); with ``vectorized=False``, q(t) of one time.
        duration: T > 0 [s].
        travel: Joint travel bound ``travel(t0, t1) -> (nv,)`` with
            ``travel(t0, t1)_i ≥ ∫|q̇_i| dt`` over ``[t0, t1]``: :class:`MonotoneTravel`,
            :class:`PeakVelocityTravel`, or any callable (objects with a
            ``batch(t0s, t1s, q0s, q1s)`` method are called in batch).
        scene: A :class:`~scurve_ptp.scene.Scene`, or ``None`` (self-collision only).
        clearance: Required distance c ≥ 0 [m].
        budget: Geometry queries allowed (≥ 1; a hull query and an exact-mesh query count
            one each). When exhausted the answer is ``None`` (``False`` if a contact was
            already found), never ``True``; a hull contact the budget leaves no exact query
            for is not reported as a contact.
        vectorized: See ``evaluate_q``.
        time_resolution: Shortest interval bisected [s]; default ``duration * 1e-6``.
        locate_first: After a contact, refine the earlier intervals to report the first one
            (default); ``False`` stops at the first violating sample found.
        contact_resolution: Once a contact is known, intervals before it are refined to this
            length only [s] (default ``duration * 1e-4``).

    Returns:
        A :class:`SweptResult`.

    Raises:
        InvalidInputError: Bad arguments, a robot without collision geometry, an
            ``evaluate_q`` or ``travel`` returning the wrong shape or NaN.
    """
    t_start = _time.perf_counter()
    T = as_float("duration", duration)
    if not T > 0.0:
        raise InvalidInputError("duration", duration, "a finite duration > 0 [s]")
    c = as_float("clearance", clearance)
    if c < 0.0:
        raise InvalidInputError("clearance", clearance, "a distance >= 0 [m]")
    budget = _count("budget", budget)
    res_t = T * 1e-6 if time_resolution is None else as_float("time_resolution",
                                                              time_resolution)
    if not res_t > 0.0:
        raise InvalidInputError("time_resolution", time_resolution, "a duration > 0 [s]")
    res_c = T * 1e-4 if contact_resolution is None else as_float("contact_resolution",
                                                                 contact_resolution)
    res_c = max(res_t, res_c)
    w: CollisionWorld = collision_world(robot, scene)
    nq, nv = w.model.nq, w.model.nv
    data, gdata = w.scratch()
    lever, names = w.pair_lever, w.pair_names
    version = -1 if scene is None else int(scene.version)

    queries = n_conf = n_int = unresolved = n_exact = 0
    exhausted = False
    unresolved_t0 = math.inf  # earliest start of an interval left uncertified
    min_d, min_pair, min_t = math.inf, None, 0.0
    contact: Contact | None = None

    def finish(free: bool | None, reason: str) -> SweptResult:
        return SweptResult(free, min_d, min_pair, min_t, contact, queries, n_conf, n_int,
                           unresolved, reason, _time.perf_counter() - t_start, c, n_exact,
                           scene, version, T)

    if w.n_pairs == 0:
        return finish(True, "no pairs to check")

    def sample(t: float, q: np.ndarray, which: np.ndarray, below: np.ndarray) -> np.ndarray:
        nonlocal queries, n_conf, min_d, min_pair, min_t, contact, n_exact, exhausted
        w.place(q, data, gdata)
        n_conf += 1
        d, ne, hull_only = w.distances(gdata, which, below, budget - queries - len(which))
        queries += len(which) + ne
        n_exact += ne
        k = int(np.argmin(d))
        if d[k] < min_d:
            min_d, min_pair, min_t = float(d[k]), names[int(which[k])], t
        violated = d <= c
        if np.any(violated & hull_only):  # a hull contact the budget left unconfirmed
            exhausted = True
        violated &= ~hull_only
        if violated.any() and (contact is None or t < contact.time):
            k = int(np.flatnonzero(violated)[np.argmin(d[violated])])
            contact = Contact(t, names[int(which[k])], q.copy(), float(d[k]), False, 0.0)
        return d

    qe = _q_batch(evaluate_q, np.array([0.0, T]), nq, vectorized)
    whole = _travel_batch(travel, np.array([0.0]), np.array([T]), qe[:1], qe[1:], nv)[0]
    w.place(qe[0], data, gdata)
    all_pairs = w.near_pairs(gdata, w.robot_lever @ whole + c)
    n_pairs = len(all_pairs)
    if n_pairs == 0:
        return finish(True, "no pair within reach of the motion")
    if 2 * n_pairs > budget:
        return finish(None, f"budget {budget} < {2 * n_pairs} queries for the two end "
                      "configurations")
    below = c + np.minimum(0.5 * (lever[all_pairs] @ whole), EXACT_MARGIN)
    d0 = sample(0.0, qe[0], all_pairs, below)
    d1 = sample(T, qe[1], all_pairs, below)
    # One node: (t0, t1, q0, q1, pair indices, safe d0, safe d1).
    tol = w.pair_tol
    level = [(0.0, T, qe[0], qe[1], all_pairs, _safe(d0, tol[all_pairs]),
              _safe(d1, tol[all_pairs]))]
    while level:
        if contact is not None:
            level = [n for n in level if n[0] < contact.time]
            if not locate_first:
                unresolved_t0 = min([unresolved_t0] + [n[0] for n in level])
                break
            if not level:
                break
        n_int += len(level)
        trav = _travel_batch(travel, np.array([n[0] for n in level]),
                             np.array([n[1] for n in level]), np.array([n[2] for n in level]),
                             np.array([n[3] for n in level]), nv)
        split = []
        for node, dq in zip(level, trav, strict=True):
            pairs, s0, s1 = node[4], node[5], node[6]
            reach = lever[pairs] @ dq
            need = reach >= s0 + s1 - 2.0 * c
            if not need.any():
                continue
            if node[1] - node[0] <= (res_t if contact is None else res_c):
                unresolved += 1
                unresolved_t0 = min(unresolved_t0, node[0])
                continue
            split.append((node, need, c + np.minimum(0.5 * reach[need], EXACT_MARGIN)))
        if not split:
            break
        mids = np.array([0.5 * (n[0] + n[1]) for n, _, _ in split])
        qm = _q_batch(evaluate_q, mids, nq, vectorized)
        nxt = []
        for (node, need, thr), tm, q in zip(split, mids, qm, strict=True):
            t0, t1, q0, q1, pairs, s0, s1 = node
            sub = pairs[need]
            if queries + len(sub) > budget:
                exhausted = True
                unresolved += 1
                unresolved_t0 = min(unresolved_t0, t0)
                continue
            dm = _safe(sample(float(tm), q, sub, thr), tol[sub])
            nxt.append((t0, float(tm), q0, q, sub, s0[need], dm))
            nxt.append((float(tm), t1, q, q1, sub, dm, s1[need]))
        level = nxt
        if exhausted and contact is None:
            break

    if contact is not None:
        until = min(unresolved_t0, contact.time)
        first = locate_first and contact.time - until <= 2.0 * max(res_t, res_c)
        contact = contact._replace(first=first, certified_until=until)
        return finish(False, f"contact {contact.pair[0]} / {contact.pair[1]} at "
                      f"t = {contact.time:.6g} s (distance {contact.distance:.3g} m)")
    if exhausted:
        return finish(None, f"query budget {budget} exhausted before a proof")
    if unresolved:
        return finish(None, f"{unresolved} interval(s) of {res_t:.3g} s not certified "
                      "(a pass grazing the clearance within the distance tolerance)")
    return finish(True, "certified free")


def check_plan_collisions(plan: MotionPlan, scene: Obstacles | None = None,
                          clearance: float = 0.0, budget: int = DEFAULT_BUDGET,
                          samples: Samples | None = None) -> SweptResult:
    """:func:`check_swept` of a plan over ``[0, plan.duration]`` with :func:`travel_bound`."""
    return check_swept(plan.robot, lambda t: plan.evaluate(t)[0], plan.duration,
                       travel_bound(plan, samples), scene, clearance, budget)


def check_segment(robot: Robot, q0: Any, q1: Any, scene: Obstacles | None = None,
                  clearance: float = 0.0, budget: int = DEFAULT_BUDGET) -> SweptResult:
    """The swept check of the straight joint segment ``q(s) = q0 ⊕ s (q1 ⊖ q0)``,
    ``s ∈ [0, 1]`` (an edge of a sampling planner): :func:`check_swept` with the exact
    travel ``|q1 ⊖ q0|`` (every joint is monotone along it). The result's times are the
    segment parameter ``s``. ``free`` is True only when the whole segment is proven to keep
    ``clearance`` [m] (exact meshes near contact); False: a contact (``contact.time`` is
    the ``s`` of the first one); None: not proven within ``budget`` queries.

    Raises:
        InvalidInputError: Bad ``q0`` / ``q1`` (named), clearance or budget; a robot
            without collision geometry.
    """
    qa = robot.check_configuration("q0", q0)
    qb = robot.check_configuration("q1", q1)
    model = robot.model
    dq = pin.difference(model, qa, qb)
    if model.nq == model.nv:
        def evaluate_q(s: np.ndarray) -> np.ndarray:
            return qa[None, :] + np.asarray(s, dtype=float)[:, None] * dq[None, :]
    else:
        def evaluate_q(s: np.ndarray) -> np.ndarray:
            return np.array([pin.integrate(model, qa, float(x) * dq) for x in s])
    return check_swept(robot, evaluate_q, 1.0, MonotoneTravel(model), scene, clearance,
                       budget)


def result_lines(results: Sequence[SweptResult], what: str = "candidate") -> list[str]:
    """One line per result: ``"<what> k: contact a / b at t = … s"`` or ``"<what> k: not
    proven free (reason)"``."""
    lines = []
    for k, r in enumerate(results):
        if r.contact is not None:
            lines.append(f"{what} {k}: contact {r.contact.pair[0]} / {r.contact.pair[1]} at "
                         f"t = {r.contact.time:.4g} s")
        else:
            lines.append(f"{what} {k}: not proven free ({r.reason})")
    return lines


def collision_error(results: Sequence[SweptResult], what: str = "candidate"
                    ) -> CollisionError:
    """The :class:`~scurve_ptp.errors.CollisionError` for moves none of which is proven free
    (``results``: one per candidate, in the order tried)."""
    lines = result_lines(results, what)
    n = len(results)
    msg = (f"no collision-free motion among {n} {what}{'s' if n != 1 else ''}"
           + (f" (clearance {results[0].clearance:g} m)" if n and results[0].clearance else "")
           + ": " + "; ".join(lines))
    return CollisionError(msg, tuple(r.first_contact for r in results))
