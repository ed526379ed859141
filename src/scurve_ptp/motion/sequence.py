"""Programs: sequences of PTP, LIN and CIRC steps blended through their via points.

A program is a list of steps (:func:`ptp`, :func:`lin`, :func:`circ`), each with the options
of its planner and a blend radius ``blend`` [m, TCP]. :func:`plan_sequence` plans every step
rest to rest from the previous step's goal (exactly as planning them one by one), then
replaces the stop at each via point whose radius is > 0 by a blend:

* the motion leaves step i's programmed motion where the TCP enters the sphere of radius r
  about the via point for the last time (``t_in``, in step i's own time) and rejoins step
  i+1's programmed motion where the TCP leaves the sphere for the first time (``t_out``);
* in between, a joint-space state-to-state transition of the core from the full state
  ``(q, v, a, j)`` of step i at ``t_in`` to the full state of step i+1 at ``t_out``, under
  the joint limits of the two steps (the smaller of each, or the larger where an end state is
  outside the smaller). 3rd order: one time-synchronised transition (Ruckig's minimum, C2).
  4th order: the core's 4th-order transitions end with zero jerk, so the blend is two of
  them meeting in a middle state ``M = (q_m, v_m, a_m, 0)`` — forward from the entry state,
  and backward in time from the exit state (a transition of the time-reversed motion) —
  which is C3 at the entry, at ``M`` and at the exit. Two middle states are tried and the
  faster blend kept: the state of the 3rd-order blend planned under half the jerk limits
  where its acceleration is least in the middle of its time (:func:`_middle_state`), with
  zero jerk, and the via configuration at rest;
* a blend is kept only where it is proven: strictly shorter than the stop it replaces (the
  rest of step i after ``t_in`` plus step i+1 up to ``t_out``; a 4th-order blend through
  the via configuration at rest that is no shorter is that stop, moved, so it is refused),
  the TCP within r of the via point on dense FK samples, the joints within their position
  limits, and — with a collision check — the swept check proves it free. Otherwise its
  radius is halved (up to :data:`MAX_SHRINKS` times) and then it is an exact stop; every
  shrink is reported in the step's ``note``.

Outside the spheres the motion *is* the steps' programmed motions (their own plans,
evaluated in their own time), so a LIN stays on its line, a CIRC on its arc and a PTP on its
joint motion. A radius larger than half of either neighbouring step (the larger of half the
TCP distance from its start to its goal and the largest distance of its TCP path from the
nearer of its two ends — the diameter of a full circle, whose chord is 0; :func:`_extent`)
is shrunk to it (``strict=True`` raises); that leaves each step a part of its own outside
the spheres about its two ends. A radius below :data:`MIN_RADIUS` is then an exact stop.

The same machinery blends joint-space waypoints: :func:`blend_joint_waypoints` (radii in
joint space, [rad]), for paths found by a sampling planner.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from .. import _validate as val
from ..collision.world import Scene
from ..core.joints import plan_joints
from ..core.profile import Samples, check_sample_count, sample_times
from ..errors import InvalidInputError, ScurvePtpError, renamed
from ..robot.model import Limits, Robot, check_robot
from .endpoints import collision_options, configuration, moving_state, rest_start
from .plan import PlanBase

__all__ = ["MAX_SHRINKS", "BlendedMotion", "SequencePlan", "Step", "StepInfo",
           "blend_joint_waypoints", "circ", "lin", "plan_sequence", "ptp"]

MAX_SHRINKS = 5
"""A blend that is not proven is retried with half the radius at most this many times, then
it is an exact stop."""

SPHERE_RTOL = 1e-9  # the TCP may exceed the radius by this fraction (rounding of FK)
BLEND_SAMPLES = 200  # FK samples of a blend at least (and at most 1 ms apart)
CROSSING_SAMPLES = 16  # samples of a step's motion that bracket the sphere crossing
CROSSING_ITERATIONS = 60  # bisection steps of the crossing at most
CROSSING_RTOL = 1e-10  # ... until the bracket is this fraction of the step's duration
MIDDLE_JERK = 0.5  # 4th order: the middle state is the 3rd-order blend's under this x jerk
MIDDLE_SAMPLES = 21  # ... at its least acceleration among these samples
LIMIT_RTOL = 1e-9  # a blend's sampled joint peaks may exceed its limits by this fraction
MIN_RADIUS = 1e-9  # [m or rad] a radius below this (after the half-step rule) is a stop
EXTENT_SAMPLES = 256  # samples of a step's TCP path for the half-step rule (_extent)
AT_REST = ("through the via point at rest (4th order: no faster blend through a moving "
           "middle state)")  # the note of a kept blend through the via-at-rest middle state
SHORTER_RTOL = 1e-9  # a blend is kept only if shorter than its stop by this fraction at least

_KINDS = ("ptp", "lin", "circ")
_PROGRAM_OPTIONS = ("start", "scene", "clearance", "collisions", "order", "check_dt")


# ------------------------------------------------------------------------------------------
# Steps
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Step:
    """One step of a program: its kind, goal, blend radius and the options of its planner.

    Build it with :func:`ptp`, :func:`lin` or :func:`circ`.
    """

    kind: str
    goal: Any
    blend: float = 0.0
    options: Mapping[str, Any] = field(default_factory=dict)


def _step(kind: str, goal: Any, blend: Any, options: dict[str, Any]) -> Step:
    b = val.as_float("blend", blend)
    if b < 0.0:
        raise InvalidInputError("blend", blend, "a radius >= 0 [m] (0: an exact stop)")
    for name in _PROGRAM_OPTIONS:
        if name in options:
            raise InvalidInputError(
                name, options[name], f"not an option of a {kind} step",
                detail="the program's start, scene, clearance, collisions and order are "
                "arguments of plan_sequence, the same for every step")
    _check_options(kind, options)
    return Step(kind, goal, b, dict(options))


def _check_options(kind: str, options: dict[str, Any]) -> None:
    """The step's options are keywords of its planner, and its required ones are given."""
    params = inspect.signature(_planner(kind)).parameters
    known = {n for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}
    for name in options:
        if name not in known:
            raise InvalidInputError(
                name, options[name], f"an option of plan_{kind}",
                detail="one of " + ", ".join(sorted(known - set(_PROGRAM_OPTIONS))))
    for name, par in params.items():  # (in the planner's order)
        if name in known and par.default is inspect.Parameter.empty and name not in options:
            raise InvalidInputError(name, None, f"required by a {kind} step (plan_{kind})")


def ptp(goal: Any, blend: float = 0.0, **ptp_options: Any) -> Step:
    """A point-to-point step to ``goal`` (as :func:`~scurve_ptp.plan_ptp`'s goal), blended
    into the next step within ``blend`` [m] of its goal; ``ptp_options`` are
    :func:`~scurve_ptp.plan_ptp`'s keywords (``sync``, ``velocity_scaling``, …)."""
    return _step("ptp", goal, blend, ptp_options)


def lin(goal: Any, blend: float = 0.0, **lin_options: Any) -> Step:
    """A linear step to ``goal`` (as :func:`~scurve_ptp.plan_lin`'s goal);
    ``lin_options`` are :func:`~scurve_ptp.plan_lin`'s keywords (``tcp_velocity``, … —
    required there, required here)."""
    return _step("lin", goal, blend, lin_options)


def circ(goal: Any, via: Any = None, center: Any = None, blend: float = 0.0,
         **circ_options: Any) -> Step:
    """A circular step to ``goal`` through ``via`` or about ``center`` (exactly one of the
    two), planned by ``plan_circ`` with ``circ_options``."""
    if (via is None) == (center is None):
        raise InvalidInputError("via", via, "exactly one of via= and center= for a circ step")
    opts = dict(circ_options)
    if via is not None:
        opts["via"] = via
    else:
        opts["center"] = center
    return _step("circ", goal, blend, opts)


def _planner(kind: str) -> Callable[..., Any]:
    if kind == "ptp":
        from .ptp import plan_ptp
        return plan_ptp
    if kind == "lin":
        from .lin import plan_lin
        return plan_lin
    try:
        from .circ import plan_circ  # type: ignore[import-not-found,unused-ignore]
    except ImportError:
        raise InvalidInputError("steps", "circ", "ptp or lin steps",
                                detail="CIRC (plan_circ) is not part of this version") from None
    return plan_circ  # type: ignore[no-any-return]


# ------------------------------------------------------------------------------------------
# The blended motion: pieces on one time line
# ------------------------------------------------------------------------------------------
class _Piece(NamedTuple):
    """A part of the motion over ``[t0, t0 + duration]`` (global time): ``evaluate`` takes
    local times (N,) and returns ``(q (N, nq), v, a, j, s (N, nv))``."""

    t0: float
    duration: float
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, ...]]
    knots: np.ndarray  # local times where the highest derivative may jump
    peaks: np.ndarray  # (nv, 4) bound of |v|, |a|, |j|, |s| on the piece


@dataclass(frozen=True, eq=False)
class BlendedMotion:
    """A motion made of pieces (step slices and blends) on one time line (frozen).

    Attributes:
        pieces: The pieces in time order (each ``t0``, ``duration``, local ``evaluate``).
        duration: Total duration [s].
        order: 3 or 4.
        via_times: Per via point the time [s] of its junction: the stop of an exact stop,
            the middle of a blend (4th order: where its two halves meet).
    """

    pieces: tuple[_Piece, ...]
    duration: float
    order: int
    via_times: np.ndarray

    @cached_property
    def _starts(self) -> np.ndarray:
        return np.array([p.t0 for p in self.pieces])

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D); the start state
        before 0, the goal state (at rest) after the duration.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        tt = np.atleast_1d(val.times("t", t)).reshape(-1)
        idx = np.clip(np.searchsorted(self._starts, tt, side="right") - 1, 0,
                      len(self.pieces) - 1)
        out: list[np.ndarray] | None = None
        for k in np.unique(idx).tolist():
            sel = idx == k
            p = self.pieces[k]
            local = np.clip(tt[sel] - p.t0, 0.0, p.duration)
            res = p.evaluate(local)
            if out is None:
                out = [np.empty((len(tt), r.shape[1])) for r in res]
            for o, r in zip(out, res, strict=True):
                o[sel] = r
        assert out is not None
        return tuple(out)

    def state(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(q, v, a, j)`` at times ``t`` [s]: a state to re-plan from."""
        q, v, a, j, _ = self.evaluate(t)
        return q, v, a, j

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``Samples(t, q, v, a, j, s)``, t[0] = 0, t[-1] = duration."""
        dt = val.positive_float("dt", dt)
        nv = self.pieces[0].peaks.shape[0]
        check_sample_count(self.duration, nv, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self.evaluate(t))

    @cached_property
    def knots(self) -> np.ndarray:
        """Every piece's knots and every junction [s], sorted and unique."""
        kn = [np.array([0.0, self.duration])]
        for p in self.pieces:
            kn.append(p.t0 + np.asarray(p.knots, dtype=float))
            kn.append(np.array([p.t0, p.t0 + p.duration]))
        k = np.unique(np.concatenate(kn))
        return k[(k >= 0.0) & (k <= self.duration)]

    @cached_property
    def peaks(self) -> np.ndarray:
        """(nv, 4) the largest of the pieces' peaks |v|, |a|, |j|, |s|."""
        return np.max(np.stack([p.peaks for p in self.pieces]), axis=0)


def _slice(motion: Any, a: float, b: float, t0: float) -> _Piece:
    """Step ``motion`` (a plan or a core trajectory) over its own times ``[a, b]``."""
    def evaluate(tl: np.ndarray) -> tuple[np.ndarray, ...]:
        return motion.evaluate(tl + a)

    kn = np.asarray(motion.knots, dtype=float)
    kn = kn[(kn > a) & (kn < b)] - a
    return _Piece(t0, b - a, evaluate, kn, np.asarray(motion.peaks, dtype=float))


# ------------------------------------------------------------------------------------------
# The configuration space of a program: how to move, measure and check
# ------------------------------------------------------------------------------------------
class _Space:
    """Joint space of the program: tangent displacements, position limits, the distance of
    a configuration from a via point (TCP [m] or joint space [rad]) and the swept check."""

    def __init__(self, robot: Robot | None, n: int, metric: str, lower: np.ndarray | None = None,
                 upper: np.ndarray | None = None, world: bool = False,
                 scene: Scene | None = None, clearance: float = 0.0) -> None:
        self.robot, self.n, self.metric = robot, n, metric
        self.world, self.scene, self.clearance = world, scene, clearance
        if robot is not None:
            self.data = robot.model.createData()

    def integrate(self, q: np.ndarray, d: np.ndarray) -> np.ndarray:
        return d + q[None, :] if self.robot is None else self.robot.integrate(q, d)

    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        if self.robot is None:
            return np.asarray(q1 - q0, dtype=float)
        return np.asarray(pin.difference(self.robot.model, q0, q1), dtype=float)

    def point(self, q: np.ndarray) -> np.ndarray:
        """The TCP position (tcp metric) or the configuration itself, (N, 3) or (N, nq)."""
        if self.metric == "joint":
            return np.asarray(q, dtype=float)
        robot = self.robot
        assert robot is not None
        model, data, fid = robot.model, self.data, robot.ee_frame_id
        out = np.empty((len(q), 3))
        for k in range(len(q)):
            pin.forwardKinematics(model, data, q[k])
            out[k] = pin.updateFramePlacement(model, data, fid).translation
        return out

    def distance(self, q: np.ndarray, center_q: np.ndarray, center_p: np.ndarray
                 ) -> np.ndarray:
        """Distances of configurations q (N, nq) from a via point."""
        if self.metric == "joint" and self.robot is not None and \
                self.robot.nq != self.robot.nv:
            return np.linalg.norm(self.robot.difference(center_q, q), axis=1)
        return np.linalg.norm(self.point(q) - center_p[None, :], axis=1)

    def within_positions(self, q: np.ndarray) -> bool:
        if self.robot is None:
            return True
        # per coordinate: every sample within [lower, upper] iff the least and the largest
        return self.robot.within_limits(np.min(q, axis=0), 1e-9) and \
            self.robot.within_limits(np.max(q, axis=0), 1e-9)

    def free(self, evaluate_q: Callable[[np.ndarray], np.ndarray], duration: float,
             v_bound: np.ndarray) -> bool:
        if not self.world or duration <= 0.0:
            return True
        from ..collision.swept import PeakVelocityTravel, check_swept
        assert self.robot is not None
        res = check_swept(self.robot, evaluate_q, duration,
                          PeakVelocityTravel(v_bound * (1.0 + 1e-9)), self.scene,
                          self.clearance)
        return res.free is True


# ------------------------------------------------------------------------------------------
# One blend
# ------------------------------------------------------------------------------------------
class _Blend(NamedTuple):
    t_in: float  # in step i's own time
    t_out: float  # in step i+1's own time
    duration: float
    middle: float  # time of the middle junction, from the blend's start
    parts: tuple[tuple[float, Callable[..., tuple[np.ndarray, ...]], np.ndarray,
                       np.ndarray], ...]  # (duration, local evaluate, local knots, peaks)


def _distance_along(motion: Any, space: _Space, cq: np.ndarray, cp: np.ndarray
                    ) -> Callable[[np.ndarray], np.ndarray]:
    """Distance from the via point along a step's motion as a function of its time: for a
    Cartesian-path step (LIN, CIRC: a ``path`` and a ``path_parameter``) the TCP's position
    on its path at ``u(t)`` (the programmed path, which FK of its configurations follows to
    ``ik_tol``), else FK of its configurations."""
    path = getattr(motion, "path", None)
    if space.metric == "tcp" and callable(getattr(path, "position", None)) and \
            callable(getattr(motion, "path_parameter", None)):

        def on_path(t: np.ndarray) -> np.ndarray:
            u = np.asarray(motion.path_parameter(t)[0], dtype=float).reshape(-1)
            pos = np.array([path.position(float(x)) for x in u]).reshape(len(u), 3)
            return np.linalg.norm(pos - cp[None, :], axis=1)
        return on_path

    def by_fk(t: np.ndarray) -> np.ndarray:
        return space.distance(motion.evaluate(t)[0], cq, cp)
    return by_fk


def _crossing(motion: Any, space: _Space, cq: np.ndarray, cp: np.ndarray, r: float,
              last: bool) -> float:
    """``last``: the time after which ``motion`` stays within ``r`` of the via point (the
    last entry into the sphere); else the first time it leaves it. Bracketed on
    :data:`CROSSING_SAMPLES` samples, then refined by regula falsi (Illinois) with a
    bisection whenever the bracket does not halve; returns a time inside the sphere."""
    T = float(motion.duration)
    t = np.linspace(0.0, T, CROSSING_SAMPLES + 1)
    dist = _distance_along(motion, space, cq, cp)
    d = dist(t) - r
    out = np.flatnonzero(d >= 0.0)
    if last:
        k = int(out[-1]) if out.size else 0
        k = min(k, len(t) - 2)
    else:
        k = int(out[0]) - 1 if out.size else len(t) - 2
        k = max(k, 0)
    a, b, fa, fb = float(t[k]), float(t[k + 1]), float(d[k]), float(d[k + 1])
    side = 0
    for _ in range(CROSSING_ITERATIONS):
        width = b - a
        if width <= CROSSING_RTOL * T or fa == fb:
            break
        x = b - fb * (b - a) / (fb - fa)
        if not a < x < b:
            x = 0.5 * (a + b)
        fx = float(dist(np.array([x]))[0]) - r
        if (fx >= 0.0) == (fa >= 0.0):
            a, fa = x, fx
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = x, fx
            if side == 1:
                fa *= 0.5
            side = 1
        if b - a > 0.5 * width:  # a slow side: bisect once
            m = 0.5 * (a + b)
            fm = float(dist(np.array([m]))[0]) - r
            if (fm >= 0.0) == (fa >= 0.0):
                a, fa = m, fm
            else:
                b, fb = m, fm
            side = 0
    # the end inside the sphere (distance < r): b for the last entry, a for the first exit
    return b if last else a


def _transition(d0: np.ndarray, s0: tuple[np.ndarray, ...], d1: np.ndarray,
                s1: tuple[np.ndarray, ...], lim: Limits, order: int) -> Any:
    """The core's time-synchronised transition from (d0, v0, a0, j0) to (d1, v1, a1, 0)."""
    v0, a0, j0 = s0
    v1, a1 = s1[:2]
    return plan_joints(d0, d1, lim.v, lim.a, lim.j, lim.s if order == 4 else None,
                       v0=v0, a0=a0, j0=j0 if order == 4 else 0.0, v1=v1, a1=a1)


def _forward(traj: Any, space: _Space, q_ref: np.ndarray) -> Callable[..., Any]:
    def evaluate(tl: np.ndarray) -> tuple[np.ndarray, ...]:
        d, v, a, j, s = traj.evaluate(tl)
        return space.integrate(q_ref, d), v, a, j, s
    return evaluate


def _backward(traj: Any, space: _Space, q_ref: np.ndarray) -> Callable[..., Any]:
    """The time reversal of ``traj``: x(T - t), with v and j negated."""
    T = float(traj.duration)

    def evaluate(tl: np.ndarray) -> tuple[np.ndarray, ...]:
        d, v, a, j, s = traj.evaluate(T - tl)
        return space.integrate(q_ref, d), -v, a, -j, s
    return evaluate


def _blend_limits(la: Limits, lb: Limits, ends: Sequence[tuple[np.ndarray, ...]], order: int
                  ) -> Limits:
    """The smaller of the two steps' limits, or the larger where an end state is outside."""
    lo = Limits(*(np.minimum(x, y) for x, y in zip(la, lb, strict=True)))
    kinds = 3 if order == 4 else 2
    for v, a, j in ends:
        for x, m in zip((v, a, j)[:kinds], lo[:kinds], strict=True):
            if np.any(np.abs(x) > m):
                return Limits(*(np.maximum(x, y) for x, y in zip(la, lb, strict=True)))
    return lo


def _middle_state(soft: Any, lim: Limits) -> tuple[np.ndarray, ...]:
    """The moving middle state of a 4th-order blend: the state ``(q, v, a)`` of the soft
    3rd-order blend ``soft`` where its largest acceleration (as a fraction of the limits) is
    least over the middle 40 % of its time (:data:`MIDDLE_SAMPLES` samples). A middle state
    with a large acceleration is slow for the core to reach with zero jerk (its 4th-order
    solves took 55 s on the 10-step UR5 benchmark program at the time midpoint, 3 s here,
    with a 1 % shorter cycle); a zero acceleration instead is a state off the blend's
    natural motion (longer cycles)."""
    T = float(soft.duration)
    ts = np.linspace(0.3 * T, 0.7 * T, MIDDLE_SAMPLES)
    a = soft.evaluate(ts)[2]
    k = int(np.argmin(np.max(np.abs(a) / np.asarray(lim.a)[None, :], axis=1)))
    return tuple(soft.state(float(ts[k])))[:3]


def _peaks_of(res: tuple[np.ndarray, ...], traj: Any) -> np.ndarray:
    """(nv, 4) peaks of a transition: its samples, its knots' states and its highest
    derivative per segment (snap of a 4th-order one: exact)."""
    _, v, a, j, s = res
    pk = np.stack([np.max(np.abs(x), axis=0) for x in (v, a, j, s)], axis=1)
    for k, ax in enumerate(traj.axes):
        for col, x in enumerate((ax.v, ax.a, ax.j)):
            pk[k, col] = max(pk[k, col], float(np.max(np.abs(x))))
        if getattr(ax, "order", 3) == 4 and len(ax.u):
            pk[k, 3] = max(pk[k, 3], float(np.max(np.abs(ax.u))))
    if traj.order == 3:
        pk[:, 3] = np.inf
    return pk


# A transition the core cannot plan leaves an exact stop (reported), never a failed program:
# its typed errors, and (a core defect, reported in the note as such) an arithmetic or index
# error of its solvers.
_CORE_FAILURES = (ScurvePtpError, ArithmeticError, IndexError)


def _failure(exc: Exception) -> str:
    if isinstance(exc, ScurvePtpError):
        return str(exc)
    return f"core defect, please report: {type(exc).__name__}: {exc}"


def _plan_blend(mo_a: Any, mo_b: Any, space: _Space, cq: np.ndarray, cp: np.ndarray,
                r: float, order: int, check_dt: float) -> tuple[_Blend | None, str]:
    """The blend of radius ``r`` between step motions ``mo_a`` and ``mo_b`` about the via
    point (configuration ``cq``, point ``cp``) and a remark for the note (``""``, or
    :data:`AT_REST` for a 4th-order blend through the via configuration at rest), or
    ``(None, why not)``."""
    t_in = _crossing(mo_a, space, cq, cp, r, last=True)
    t_out = _crossing(mo_b, space, cq, cp, r, last=False)
    stop = (float(mo_a.duration) - t_in) + t_out  # what the blend replaces
    qa, va, aa, ja, _ = (x[0] for x in mo_a.evaluate(np.array([t_in])))
    qb, vb, ab, jb, _ = (x[0] for x in mo_b.evaluate(np.array([t_out])))
    lim = _blend_limits(mo_a.limits, mo_b.limits, ((va, aa, ja), (vb, ab, jb)), order)
    d_out = space.difference(qa, qb)
    zero = np.zeros_like(d_out)
    candidates: list[tuple[tuple[tuple[Any, ...], ...], str]] = []  # (parts, note if kept)
    why = "the core found no transition"
    try:
        t3 = _transition(zero, (va, aa, ja), d_out, (vb, ab, jb), lim, 3)
    except _CORE_FAILURES as exc:
        return None, f"no transition between the blend's end states ({_failure(exc)})"
    if order == 3:
        candidates.append((((t3, "f"),), ""))
    else:
        mids = [(space.difference(qa, cq), zero, zero, AT_REST)]  # the via configuration at rest
        try:  # the middle of the 3rd-order blend under half the jerk (away from the limits)
            soft = _transition(zero, (va, aa, ja), d_out, (vb, ab, jb),
                               lim._replace(j=np.asarray(lim.j) * MIDDLE_JERK), 3)
            mids.insert(0, (*_middle_state(soft, lim), ""))
        except _CORE_FAILURES:
            pass
        for dm, vm, am, label in mids:
            try:
                first = _transition(zero, (va, aa, ja), dm, (vm, am), lim, 4)
                second = _transition(d_out, (-vb, ab, -jb), dm, (-vm, am), lim, 4)
            except _CORE_FAILURES as exc:
                why = f"no 4th-order transition through the middle state ({_failure(exc)})"
                continue
            candidates.append((((first, "f"), (second, "b")), label))
        candidates.sort(key=lambda c: sum(float(tr.duration) for tr, _ in c[0]))
    for cand, label in candidates:
        total = sum(float(tr.duration) for tr, _ in cand)
        if not total < stop * (1.0 - SHORTER_RTOL):  # a blend no shorter is the stop, moved
            why = f"the blend ({total:.6g} s) would not be shorter than the stop ({stop:.6g} s)"
            break  # the candidates are sorted: the later ones are no shorter either
        parts, ok = [], True
        for tr, way in cand:
            T = float(tr.duration)
            ev = _forward(tr, space, qa) if way == "f" else _backward(tr, space, qa)
            n = max(BLEND_SAMPLES, int(math.ceil(T / check_dt)))
            ts = np.linspace(0.0, T, n + 1)
            res = ev(ts)
            kn = np.unique(np.concatenate([ax.t for ax in tr.axes]))
            kn = kn if way == "f" else T - kn[::-1]
            pk = _peaks_of(res, tr)
            dist = space.distance(res[0], cq, cp)
            if not np.all(dist <= r * (1.0 + SPHERE_RTOL)):
                why = (f"the TCP leaves the sphere ({float(np.max(dist)):.6g} > {r:.6g})"
                       if space.metric == "tcp" else "the blend leaves the joint-space ball")
                ok = False
            elif not space.within_positions(res[0]):
                why, ok = "the blend leaves the joint position limits", False
            elif not all(np.all(pk[:, c] <= np.asarray(lim[c]) * (1 + LIMIT_RTOL))
                         for c in range(order)):
                why, ok = "the blend's end states are outside the joint limits", False
            elif not space.free(lambda t, ev=ev: ev(np.asarray(t, dtype=float))[0], T,
                                np.asarray(lim.v, dtype=float)):
                why, ok = "the blend is not proven free of collisions", False
            if not ok:
                break
            parts.append((T, ev, kn[(kn > 0.0) & (kn < T)], pk))
        if ok:
            middle = float(cand[0][0].duration) if order == 4 else 0.5 * total
            return _Blend(t_in, t_out, total, middle, tuple(parts)), label
    return None, why


# ------------------------------------------------------------------------------------------
# The program: steps, radii, blends
# ------------------------------------------------------------------------------------------
class _Junction(NamedTuple):
    asked: float
    used: float
    blend: _Blend | None
    note: str


def _blend_all(motions: Sequence[Any], radii: Sequence[float], space: _Space, order: int,
               check_dt: float, strict: bool, unit: str
               ) -> tuple[BlendedMotion, list[_Junction]]:
    """Blend the via points of rest-to-rest step motions with the given radii (already
    validated and, for the last step, dropped)."""
    n = len(motions)
    starts = [np.asarray(m.q_start, dtype=float) for m in motions]
    goals = [np.asarray(m.q_goal, dtype=float) for m in motions]
    pts = space.point(np.array(starts + [goals[-1]]))
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1) if space.metric == "tcp" or \
        space.robot is None or space.robot.nq == space.robot.nv else np.array(
            [np.linalg.norm(space.difference(a, b)) for a, b in zip(starts, goals, strict=True)])
    halves = 0.5 * chords
    if space.metric == "tcp":  # a curved TCP path (a CIRC, a full circle: chord 0, a PTP)
        halves = np.maximum(halves, [_extent(m, space) for m in motions])
    junctions: list[_Junction] = []
    for i in range(n - 1):
        asked = float(radii[i])
        r, note = asked, ""
        r_max = float(min(halves[i], halves[i + 1]))
        if r > r_max:
            if strict:
                raise InvalidInputError(
                    f"steps[{i}].blend", asked, f"<= {r_max:.6g} {unit} (half of the shorter "
                    "neighbouring step)", detail="strict=True; strict=False shrinks it")
            r, note = r_max, f"shrunk to half of the shorter neighbouring step ({r_max:.6g} {unit})"
        if 0.0 < r < MIN_RADIUS:
            r, note = 0.0, _join(note, f"below {MIN_RADIUS:g} {unit}: an exact stop")
        blend = None
        shrinks = 0
        while r > 0.0:
            blend, why = _plan_blend(motions[i], motions[i + 1], space, goals[i], pts[i + 1],
                                     r, order, check_dt)
            if blend is not None:
                note = _join(note, why)  # (a kept blend's remark, e.g. AT_REST)
                break
            if shrinks == MAX_SHRINKS:
                r = 0.0
                note = _join(note, f"{why}: an exact stop")
                break
            shrinks += 1
            note = _join(note, f"{why}: radius halved to {r / 2:.6g} {unit}")
            r *= 0.5
        junctions.append(_Junction(asked, r if blend is not None else 0.0, blend, note))
    pieces: list[_Piece] = []
    via_times = []
    t = 0.0
    a = 0.0
    for i, m in enumerate(motions):
        jn = junctions[i] if i < n - 1 else None
        b = float(m.duration) if jn is None or jn.blend is None else jn.blend.t_in
        if b > a or not pieces:
            pieces.append(_slice(m, a, max(a, b), t))
            t += max(0.0, b - a)
        if jn is None:
            break
        if jn.blend is None:
            via_times.append(t)
            a = 0.0
            continue
        via_times.append(t + jn.blend.middle)
        for T, ev, kn, pk in jn.blend.parts:
            pieces.append(_Piece(t, T, ev, kn, pk))
            t += T
        a = jn.blend.t_out
    motion = BlendedMotion(tuple(pieces), t, order, np.array(via_times))
    return motion, junctions


def _extent(motion: Any, space: _Space) -> float:
    """Half of a step for the radius rule, on its TCP path: the largest distance of a sample
    from the nearer of the step's two ends (half the chord for a line; the diameter for a
    full circle, whose chord is 0). Spheres about the two ends of a smaller radius leave a
    part of the step outside both."""
    t = np.linspace(0.0, float(motion.duration), EXTENT_SAMPLES + 1)
    p = space.point(motion.evaluate(t)[0])
    near = np.minimum(np.linalg.norm(p - p[0], axis=1), np.linalg.norm(p - p[-1], axis=1))
    return float(np.max(near))


def _join(a: str, b: str) -> str:
    return f"{a}; {b}" if a else b


# ------------------------------------------------------------------------------------------
# plan_sequence and its plan
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class StepInfo:
    """What became of one step of a program.

    Attributes:
        kind: ``"ptp"``, ``"lin"`` or ``"circ"``.
        start, end: The step's time span in the program [s]: from the previous via point's
            junction (0 for the first step) to its own (the duration for the last).
        goal: The programmed goal (as given).
        blend_asked: The radius asked at the step's goal [m] (0 for the last step).
        blend_used: The radius used (after the half-step rule and any shrink; 0: an exact
            stop).
        blend_start, blend_end: Times [s] the blend at the step's goal begins and ends, or
            ``None`` for an exact stop.
        note: Why the radius used differs from the one asked ("" if it does not), and
            whether a 4th-order blend passes the via point at rest (:data:`AT_REST`).
        plan: The step's own rest-to-rest plan (as planned one by one).
    """

    kind: str
    start: float
    end: float
    goal: Any
    blend_asked: float
    blend_used: float
    blend_start: float | None
    blend_end: float | None
    note: str
    plan: Any = field(repr=False)


@dataclass(frozen=True, eq=False)
class SequencePlan(PlanBase):
    """A planned program: its steps blended into one motion (a MotionPlan).

    Attributes:
        robot: The robot.
        trajectory: The :class:`BlendedMotion` (pieces on one time line).
        steps: Per step a :class:`StepInfo`.
        limits: The largest of the steps' joint limits (each piece holds its own, which are
            within these).
        stop_and_go_duration: The same program with every blend 0 [s] (the sum of the
            steps' durations).
        check_dt: Requested sample period of :attr:`check` [s].
        scene, clearance, collisions: As given to :func:`plan_sequence`.
        blend_metric: ``"tcp"`` (radii in metres about the TCP's via points) or
            ``"joint"`` (:func:`blend_joint_waypoints`: radii in joint space).
    """

    robot: Robot
    trajectory: BlendedMotion
    steps: tuple[StepInfo, ...]
    limits: Limits
    stop_and_go_duration: float
    check_dt: float = 1e-3
    scene: Scene | None = None
    clearance: float = 0.0
    collisions: str = "ignore"
    blend_metric: str = "tcp"

    @property
    def duration(self) -> float:
        """Cycle time [s]."""
        return self.trajectory.duration

    @property
    def order(self) -> int:
        """4 (C3, snap-limited) or 3 (C2, jerk-limited)."""
        return self.trajectory.order

    @property
    def via_times(self) -> np.ndarray:
        """Per via point the time of its junction [s] (see :class:`BlendedMotion`)."""
        return self.trajectory.via_times

    @property
    def q_start(self) -> np.ndarray:
        """Start configuration (nq,)."""
        return np.asarray(self.steps[0].plan.q_start)

    @property
    def q_goal(self) -> np.ndarray:
        """Goal configuration of the last step (nq,)."""
        return np.asarray(self.steps[-1].plan.q_goal)

    @property
    def goal_pose(self) -> pin.SE3 | None:
        """The last step's goal pose, or ``None`` for a configuration goal."""
        return getattr(self.steps[-1].plan, "goal_pose", None)

    @property
    def position_only(self) -> bool:
        """Whether the last step's goal pose was solved for its position only."""
        return bool(getattr(self.steps[-1].plan, "position_only", False))

    @property
    def tcp_speed_limit(self) -> float | None:
        """``None``: a blend promises the joint limits, not a TCP speed."""
        return None

    @property
    def knots(self) -> np.ndarray:
        """Every piece's knots and junctions [s]."""
        return self.trajectory.knots

    @property
    def peaks(self) -> np.ndarray:
        """(nv, 4) the largest of the pieces' peaks."""
        return self.trajectory.peaks

    @property
    def label(self) -> str:
        """E.g. ``"Program of 5 steps (PTP, LIN), 4th order, 3 blends"``."""
        kinds = ", ".join(k.upper() for k in dict.fromkeys(s.kind for s in self.steps))
        nb = sum(1 for s in self.steps if s.blend_start is not None)
        order = "4th order" if self.order == 4 else "3rd order"
        return f"Program of {len(self.steps)} steps ({kinds}), {order}, {nb} blends"

    @cached_property
    def path(self) -> _ProgramPath | None:
        """The programmed TCP path (a MotionPlan option: the check's ``max_path_deviation``
        is the distance from it): the union of the steps' paths — a LIN's line, a CIRC's
        arc, a PTP's straight TCP segment from its start to its goal. ``None`` for
        joint-space radii."""
        if self.blend_metric != "tcp":
            return None
        parts = []
        for st in self.steps:
            path = getattr(st.plan, "path", None)
            if callable(getattr(path, "distance", None)):
                parts.append(path)
            else:
                a, b = (self.robot.fk(np.asarray(q)).translation.copy()
                        for q in (st.plan.q_start, st.plan.q_goal))
                parts.append(_Segment(a, b))
        return _ProgramPath(tuple(parts))

    @property
    def blend_spheres(self) -> tuple[tuple[np.ndarray, float], ...]:
        """Per blend used its sphere: (the via point's TCP position (3,) [m], the radius
        used [m]) — drawn by the viewer and the offline page."""
        out: list[tuple[np.ndarray, float]] = []
        if self.blend_metric != "tcp":
            return ()
        for st in self.steps:
            if st.blend_start is not None:
                out.append((self.robot.fk(np.asarray(st.plan.q_goal)).translation.copy(),
                            float(st.blend_used)))
        return tuple(out)

    @property
    def cycle_time_saving(self) -> float:
        """``1 - duration / stop_and_go_duration`` (0 for a program that does not move)."""
        sg = self.stop_and_go_duration
        return 1.0 - self.duration / sg if sg > 0.0 else 0.0

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        return self.trajectory.evaluate(t)



class _Segment(NamedTuple):
    """A straight TCP segment (a PTP step's programmed path, as the check reads a PTP)."""

    a: np.ndarray
    b: np.ndarray

    def distance(self, points: np.ndarray) -> np.ndarray:
        ab = self.b - self.a
        n2 = float(ab @ ab)
        lam = np.clip((points - self.a) @ ab / n2, 0.0, 1.0) if n2 > 0.0 else \
            np.zeros(len(points))
        return np.linalg.norm(points - (self.a + lam[:, None] * ab), axis=1)


class _ProgramPath(NamedTuple):
    """The union of a program's step paths: ``distance(points)`` (N, 3) -> (N,) [m]."""

    parts: tuple[Any, ...]

    def distance(self, points: np.ndarray) -> np.ndarray:
        pts = np.asarray(points, dtype=float)
        return np.min(np.stack([np.asarray(p.distance(pts), dtype=float)
                                for p in self.parts]), axis=0)


def _steps_arg(steps: Any) -> list[Step]:
    if isinstance(steps, Step):
        steps = [steps]
    try:
        out = list(steps)
    except TypeError:
        raise InvalidInputError("steps", type(steps).__name__,
                                "a list of steps (ptp(...), lin(...), circ(...))") from None
    if not out:
        raise InvalidInputError("steps", out, "at least one step")
    for i, s in enumerate(out):
        if not isinstance(s, Step):
            raise InvalidInputError(f"steps[{i}]", type(s).__name__,
                                    "a step made by ptp(...), lin(...) or circ(...)")
    return out


def plan_sequence(robot: Robot, steps: Sequence[Step], start: Any = None, *,
                  scene: Scene | None = None, clearance: float = 0.0,
                  collisions: str = "avoid", order: int = 4, strict: bool = False,
                  check_dt: float = 1e-3) -> SequencePlan:
    """Plan a program: each step rest to rest from the previous goal, each via point with a
    radius > 0 blended (module docstring).

    Args:
        robot: The robot.
        steps: The steps (:func:`ptp`, :func:`lin`, :func:`circ`), at least one.
        start: The program's start (a pose or configuration, as :func:`~scurve_ptp.plan_ptp`;
            default ``robot.home``), or a moving state ``(q, v, a, j)`` — e.g.
            ``plan.state(t)`` of a running plan — to re-plan the program from wherever the
            arm is: the first step (a PTP) is then planned from that state
            (:func:`~scurve_ptp.plan_ptp`'s moving start: the core's state-to-state
            S-curves), and :attr:`SequencePlan.stop_and_go_duration` counts it so.
        scene, clearance, collisions: As :func:`~scurve_ptp.plan_ptp`, for every step; with
            ``"avoid"`` each blend too is proven free by the swept check (else shrunk).
        order: 4 (C3, snap-limited; default) or 3 (C2).
        strict: Raise on a radius larger than half of a neighbouring step (default: shrink
            it, reported in the step's ``note``).
        check_dt: Sample period of the plan's check [s].

    Returns:
        The :class:`SequencePlan`.

    Raises:
        InvalidInputError: A bad argument (named), a radius too large with ``strict=True``,
            a step's own planner refusing its goal or an option (named with the step, e.g.
            ``step[2] (lin).goal``, ``step[0] (ptp).sync``).
        IKError, PathError, CollisionError: A step cannot be planned (as planning it alone).
    """
    check_robot(robot)
    order = val.profile_order(order)
    strict = val.flag("strict", strict)
    check_dt = val.positive_float("check_dt", check_dt)
    world = collision_options(robot, scene, clearance, collisions)
    clearance = val.as_float("clearance", clearance)
    prog = _steps_arg(steps)
    if moving_state(robot, start) is not None and prog[0].kind != "ptp":
        raise InvalidInputError("start", "a moving state", "a configuration or pose, or a "
                                "state (q, v, a, j) before a PTP first step",
                                detail=f"the first step is {prog[0].kind.upper()}: its path "
                                "starts at rest; begin the program with a ptp step")
    plans = []
    prev: Any = rest_start(robot, start)  # (a moving state: plan_ptp plans from it)
    for k, s in enumerate(prog):
        try:
            plan = _planner(s.kind)(robot, s.goal, prev, scene=scene, clearance=clearance,
                                    collisions=collisions, order=order, check_dt=check_dt,
                                    **s.options)
        except InvalidInputError as exc:  # the step's own goal or option: name the step
            root = exc.argument.split(".", 1)[0].split("[", 1)[0]
            if root == "goal" or root in s.options:
                raise renamed(exc, f"step[{k}] ({s.kind}).{exc.argument}") from None
            raise
        plans.append(plan)
        prev = plan.q_goal
    radii = [s.blend for s in prog[:-1]]
    last = prog[-1].blend
    if last > 0.0 and strict:
        raise InvalidInputError(f"steps[{len(prog) - 1}].blend", last,
                                "0 (the last step ends at rest)", detail="strict=True")
    space = _Space(robot, robot.nq, "tcp", world=world and collisions == "avoid",
                   scene=scene, clearance=clearance)
    motion, junctions = _blend_all(plans, radii, space, order, check_dt, strict, "m")
    infos = _infos(prog, plans, motion, junctions, last)
    limits = Limits(*(np.max(np.stack([np.asarray(p.limits[c]) for p in plans]), axis=0)
                      for c in range(4)))
    return SequencePlan(robot=robot, trajectory=motion, steps=tuple(infos), limits=limits,
                        stop_and_go_duration=math.fsum(float(p.duration) for p in plans),
                        check_dt=check_dt, scene=scene, clearance=clearance,
                        collisions=collisions)


def _infos(prog: Sequence[Step], plans: Sequence[Any], motion: BlendedMotion,
           junctions: Sequence[_Junction], last_blend: float) -> list[StepInfo]:
    infos = []
    vt = motion.via_times.tolist()
    t_blend = _blend_spans(motion, junctions)
    for i, (s, p) in enumerate(zip(prog, plans, strict=True)):
        start = 0.0 if i == 0 else vt[i - 1]
        end = motion.duration if i == len(prog) - 1 else vt[i]
        if i < len(junctions):
            jn = junctions[i]
            bs, be = t_blend[i]
            infos.append(StepInfo(s.kind, start, end, s.goal, jn.asked, jn.used, bs, be,
                                  jn.note, p))
        else:
            note = "the last step ends at rest: its blend is not used" if last_blend > 0 \
                else ""
            infos.append(StepInfo(s.kind, start, end, s.goal, last_blend, 0.0, None, None,
                                  note, p))
    return infos


def _blend_spans(motion: BlendedMotion, junctions: Sequence[_Junction]
                 ) -> list[tuple[float | None, float | None]]:
    """Per junction the global (start, end) of its blend, or (None, None)."""
    spans = []
    for vt, jn in zip(motion.via_times.tolist(), junctions, strict=True):
        if jn.blend is None:
            spans.append((None, None))
        else:
            b0 = vt - jn.blend.middle
            spans.append((b0, b0 + jn.blend.duration))
    return spans


# ------------------------------------------------------------------------------------------
# Joint-space waypoints
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _JointMove:
    """A core rest-to-rest trajectory between two waypoints, with the plan members the
    blending reads (``q_start``, ``q_goal``, ``limits``, ``knots``, ``peaks``)."""

    trajectory: Any
    q_start: np.ndarray
    q_goal: np.ndarray
    limits: Limits

    @property
    def duration(self) -> float:
        return float(self.trajectory.duration)

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        return self.trajectory.evaluate(np.asarray(t, dtype=float))

    @property
    def knots(self) -> np.ndarray:
        kn = [ax.knots for ax in self.trajectory.axes if ax.duration > 0.0]
        return np.unique(np.concatenate(kn)) if kn else np.zeros(1)

    @property
    def peaks(self) -> np.ndarray:
        return np.asarray(self.trajectory.peaks, dtype=float)


def blend_joint_waypoints(robot_or_limits: Robot | Limits, waypoints: Any, blends: Any, *,
                          order: int = 4, sync: str = "phase", scene: Scene | None = None,
                          clearance: float = 0.0, collisions: str = "ignore",
                          strict: bool = False, check_dt: float = 1e-3
                          ) -> SequencePlan | BlendedMotion:
    """Time joint-space waypoints as one motion: rest-to-rest S-curves between consecutive
    waypoints, each inner waypoint blended within a joint-space ball (module docstring).

    Args:
        robot_or_limits: A :class:`~scurve_ptp.Robot` (its limits; configurations; the
            result is a :class:`SequencePlan` of PTP steps) or a
            :class:`~scurve_ptp.robot.Limits` of (n,) arrays (plain joint vectors; the result
            a :class:`BlendedMotion`).
        waypoints: (m, nq) configurations (m >= 2), the first the start.
        blends: Per waypoint the radius [rad or m, Euclidean norm of the joint displacement]
            of the ball about it in which the motion may leave the segments: m values (the
            first and last are ignored — the motion starts and ends at rest) or m - 2 (the
            inner waypoints only), or one number for every inner waypoint.
        order: 4 (C3) or 3 (C2).
        sync: The segments' synchronisation, ``"phase"`` (default: straight joint-space
            segments, the path a sampling planner validated) or ``"time"``.
        scene, clearance, collisions: With a robot: as :func:`plan_sequence` (default
            ``"ignore"``: the waypoints' path is taken as already validated; ``"avoid"``
            checks every segment — one not proven free is a ``CollisionError``, never a
            detour — and every blend, and shrinks a blend not proven free).
        strict: Raise on a radius above half of a neighbouring segment instead of shrinking.
        check_dt: Sample period of the plan's check [s] and the blends' FK samples.

    Returns:
        :class:`SequencePlan` (robot) or :class:`BlendedMotion` (limits): ``duration``,
        ``evaluate``, ``state``, ``sample``, ``via_times``; the plan's ``steps`` say which
        radii were used.

    Raises:
        InvalidInputError: A bad argument (named).
    """
    order = val.profile_order(order)
    strict = val.flag("strict", strict)
    check_dt = val.positive_float("check_dt", check_dt)
    sync = val.sync_mode(sync)
    if isinstance(robot_or_limits, Robot):
        robot = robot_or_limits
        wps = [configuration(robot, f"waypoints[{i}]", w) for i, w in enumerate(waypoints)]
        if len(wps) < 2:
            raise InvalidInputError("waypoints", len(wps), "at least 2 waypoints")
        radii = _radii(blends, len(wps))
        steps = [ptp(w, blend=r, sync=sync) for w, r in zip(wps[1:], radii[1:], strict=True)]
        world = collision_options(robot, scene, clearance, collisions)
        from .ptp import plan_ptp
        plans = [plan_ptp(robot, s.goal, a, scene=scene, clearance=clearance,
                          collisions=collisions, order=order, check_dt=check_dt, sync=sync,
                          detour=False)
                 for s, a in zip(steps, wps[:-1], strict=True)]
        space = _Space(robot, robot.nq, "joint", world=world and collisions == "avoid",
                       scene=scene, clearance=float(clearance))
        motion, junctions = _blend_all(plans, radii[1:-1], space, order, check_dt, strict,
                                       "rad")
        infos = _infos(steps, plans, motion, junctions, 0.0)
        limits = Limits(*(np.max(np.stack([np.asarray(p.limits[c]) for p in plans]), axis=0)
                          for c in range(4)))
        return SequencePlan(robot=robot, trajectory=motion, steps=tuple(infos), limits=limits,
                            stop_and_go_duration=math.fsum(p.duration for p in plans),
                            check_dt=check_dt, scene=scene, clearance=float(clearance),
                            collisions=collisions, blend_metric="joint")
    if not isinstance(robot_or_limits, Limits):
        raise InvalidInputError("robot_or_limits", type(robot_or_limits).__name__,
                                "a Robot or a Limits(v, a, j, s) of joint limits")
    arr = np.asarray(val.configuration_values("waypoints", waypoints), dtype=float)
    if arr.ndim != 2 or arr.shape[0] < 2 or not np.all(np.isfinite(arr)):
        raise InvalidInputError("waypoints", arr.shape, "an (m, n) array of finite joint "
                                "positions, m >= 2")
    n = arr.shape[1]
    lim = Limits(*(np.asarray(val.limit_vector(name, x, n), dtype=float) for name, x in
                   zip(("vmax", "amax", "jmax", "smax"), robot_or_limits, strict=True)))
    radii = _radii(blends, len(arr))
    moves = []
    for a, b in zip(arr[:-1], arr[1:], strict=True):
        traj = plan_joints(a, b, lim.v, lim.a, lim.j, lim.s if order == 4 else None, sync)
        moves.append(_JointMove(traj, a, b, lim))
    motion, _ = _blend_all(moves, radii[1:-1], _Space(None, n, "joint"), order, check_dt,
                           strict, "rad")
    return motion


def _radii(blends: Any, m: int) -> list[float]:
    """Per waypoint (m) a blend radius >= 0 (first and last 0)."""
    if np.ndim(blends) == 0:
        inner = [val.as_float("blends", blends)] * (m - 2)
    else:
        vals = [val.as_float(f"blends[{i}]", b) for i, b in enumerate(list(blends))]
        if len(vals) == m:
            inner = vals[1:-1]
        elif len(vals) == m - 2:
            inner = vals
        else:
            raise InvalidInputError("blends", len(vals), f"{m} or {m - 2} radii (one per "
                                    "waypoint, or per inner waypoint), or one number")
    for i, r in enumerate(inner):
        if not r >= 0.0:
            raise InvalidInputError("blends", r, "radii >= 0", i + 1, what="component")
    return [0.0] + inner + [0.0]
