"""State-to-state S-curves: any start state to any target state, one joint or n (numpy only).

The solvers live in :mod:`.order3` (3rd order) and :mod:`.order4` (4th order), the result of one
joint in :mod:`.state_profile`; this module re-exports them and plans n joints.

3rd order (jerk-limited, :mod:`.order3`): Ruckig's minimum duration, its brake and blocked
intervals, given durations; time synchronisation of n joints (:func:`sync_duration`) at the
earliest duration outside every joint's blocked intervals.

4th order (snap-limited, start jerk ``j0``, target jerk 0, :mod:`.order4`): :func:`plan4` /
:class:`Axis4`, bang-bang snap with limit plateaus (at the LP bound in the tests) and exact
constructions over the 3rd-order solver, with a brake, given durations and time synchronisation
(:func:`sync_duration4`: the earliest duration every joint's constructions reach; the time
sync solves only the joints that can set it, the others take it from a moving average). Slow:
milliseconds per solved joint.

The result is a :class:`StateProfile`: knots with their full state and the constant highest
derivative per segment, evaluated in the time relative to the knot. Entry points for users are
:func:`scurve_ptp.plan_axis` and :func:`scurve_ptp.plan_joints` with the boundary keywords.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate as val
from ..errors import BlockedDurationError, InvalidInputError
from .order3 import (
    BISECT_MAX_ITER,
    NEWTON_MAX_ITER,
    Axis3,
    Block,
    Interval,
    block3,
    plan3,
    plan_duration3,
    sync_duration,
)
from .order4 import Axis4, plan4, sync_duration4, validated4, zero_move4
from .profile import Samples, check_sample_count, sample_times
from .state_profile import StateProfile

__all__ = [
    "BISECT_MAX_ITER",
    "NEWTON_MAX_ITER",
    "Block",
    "Interval",
    "StateProfile",
    "StateTrajectory",
    "block3",
    "plan3",
    "plan4",
    "plan_joints_state",
    "sync_duration",
]


# ---------------------------------------------------------------------------------------
# n joints
@dataclass(frozen=True, eq=False)
class StateTrajectory:
    """A state-to-state trajectory of n joints (frozen): one :class:`StateProfile` each.

    Attributes:
        axes: Per joint its profile as executed.
        order: 3 or 4.
        sync: ``"time"`` (every joint takes ``duration``: the earliest common duration
            outside every joint's blocked intervals, or the given one), ``"phase"`` (the
            boundary vectors are multiples of ``q1 - q0``: one profile along the straight
            line), ``"time (phase not possible)"`` (``sync="phase"`` was asked, but the
            boundary states leave the line, so it is time-synchronised) or ``"none"`` (each
            joint its own time-optimal profile, holding its target state afterwards).
        duration: Time at which the last joint arrives [s].
    """

    axes: tuple[StateProfile, ...]
    order: int
    sync: str
    duration: float

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.axes)

    @property
    def q0(self) -> tuple[float, ...]:
        """Start positions."""
        return tuple(float(p.q[0]) for p in self.axes)

    @property
    def q1(self) -> tuple[float, ...]:
        """Target positions."""
        return tuple(float(p.q[-1]) for p in self.axes)

    @property
    def knots(self) -> np.ndarray:
        """Sorted union of every joint's knot times [s]."""
        return np.unique(np.concatenate([p.t for p in self.axes]))

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q, v, a, j, s)`` at times ``t`` [s], each shaped ``(*np.shape(t), n)``.

        Per joint as :meth:`StateProfile.evaluate`: the start state before 0, the target
        state held from the joint's own end on.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        return self._evaluate(val.times("t", t))

    def _evaluate(self, tt: np.ndarray) -> tuple[np.ndarray, ...]:
        flat = tt.reshape(-1)
        cols = [p._evaluate(flat) for p in self.axes]
        shape = (*tt.shape, self.n)
        return tuple(np.stack([c[i] for c in cols], axis=-1).reshape(shape) for i in range(5))

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``Samples(t, q, v, a, j, s)``, t[0] = 0, t[-1] = duration.

        Raises:
            InvalidInputError: ``dt`` is not in (0, inf), or it would give more than
                :data:`~scurve_ptp.core.profile.MAX_JOINT_SAMPLES` joint-samples.
        """
        dt = val.positive_float("dt", dt)
        check_sample_count(self.duration, self.n, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self._evaluate(t))

    def state(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(q, v, a, j)`` at ``t`` [s], each ``(*np.shape(t), n)`` — a state to re-plan from.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        q, v, a, j, _ = self.evaluate(t)
        return q, v, a, j


def _indexed(err: InvalidInputError, k: int) -> InvalidInputError:
    """The same error naming joint ``k``."""
    if isinstance(err, BlockedDurationError):
        return BlockedDurationError(err.duration, err.t_min, err.blocked, err.interval, k)
    if err.index is not None:
        return err
    msg = str(err)
    head = f"valid: {err.valid}"
    rest = msg[msg.find(head) + len(head):] if head in msg else ""
    detail = rest[2:-1] if rest.startswith(" (") and rest.endswith(")") else None
    return InvalidInputError(err.argument, err.value, err.valid, k, detail)


def plan_joints_state(
    q0: Sequence[float], q1: Sequence[float], vmax: Sequence[float], amax: Sequence[float],
    jmax: Sequence[float], smax: Sequence[float] | None, mode: str,
    boundary: tuple[Sequence[float], ...], duration: float | None,
) -> StateTrajectory:
    """n joints between general boundary states (validated vectors; see
    :func:`scurve_ptp.plan_joints`). ``boundary`` = (v0, a0, j0, v1, a1) per joint."""
    n = len(q0)
    v0, a0, j0, v1, a1 = boundary
    if mode == "phase":
        line = _phase_line(q0, q1, vmax, amax, jmax, smax, boundary, duration)
        if line is not None:
            return line
    if smax is not None:
        return _plan_joints4(q0, q1, vmax, amax, jmax, smax, mode, boundary, duration)
    axes = []
    for k in range(n):
        try:
            axes.append(Axis3(q0[k], v0[k], a0[k], q1[k], v1[k], a1[k], vmax[k], amax[k],
                              jmax[k], solve=False, checked=True))
        except InvalidInputError as e:
            raise _indexed(e, k) from None
    if duration is None and mode != "none":
        t_sync = _sync_time3(axes)
    else:
        blocks = [_solved(ax, k) for k, ax in enumerate(axes)]
        if duration is None:
            profs = [ax.profile_of(b._profiles[b.t_min]) for ax, b in zip(axes, blocks,
                                                                           strict=True)]
            return StateTrajectory(tuple(profs), 3, "none", max(p.duration for p in profs))
        t_sync = val.as_float("duration", duration)
        # below some joint's minimum: name the joint with the largest one (the binding one)
        k = max(range(n), key=lambda i: blocks[i].t_min)
        if t_sync < blocks[k].t_min * (1 - 1e-12):
            raise BlockedDurationError(t_sync, blocks[k].t_min,
                                       [(b.left, b.right) for b in blocks[k].blocked],
                                       (0.0, blocks[k].t_min), k)
    profs = []
    for k, ax in enumerate(axes):
        try:
            profs.append(plan_duration3(ax, t_sync, k))
        except InvalidInputError as e:
            raise _indexed(e, k) from None
    label = "time (phase not possible)" if mode == "phase" else "time"
    return StateTrajectory(tuple(profs), 3, label, t_sync)


def _solved(ax: Axis3, k: int) -> Block:
    """The block of joint k (its candidates enumerated), errors naming the joint."""
    try:
        return ax.solve()
    except InvalidInputError as e:
        raise _indexed(e, k) from None


def _sync_time3(axes: Sequence[Axis3]) -> float:
    """:func:`sync_duration` of the joints' blocks, solving only the joints that can matter:
    the one likely the slowest (:meth:`Axis3.duration_estimate`) first, then every one not
    :meth:`Axis3.below` the largest minimum found so far, the longest duration bound first
    (all of a joint's candidates shorter: it can neither be the slowest joint nor block a
    duration above it). The same duration as over all blocks."""
    n = len(axes)
    est = [ax.duration_estimate() for ax in axes]
    k0 = max(range(n), key=est.__getitem__)
    blk = _solved(axes[k0], k0)
    t0 = blk.t_min
    blocks = [blk]
    rest = [k for k in range(n) if k != k0]
    if len(rest) > 1:
        keys = [math.inf if b is None else b for b in (axes[k].duration_bound() for k in rest)]
        rest = [rest[i] for i in sorted(range(len(rest)), key=keys.__getitem__, reverse=True)]
    for k in rest:
        if axes[k].below(t0):
            continue
        blk = _solved(axes[k], k)
        blocks.append(blk)
        if blk.t_min > t0:
            t0 = blk.t_min
    return sync_duration(blocks)


def _plan_joints4(q0, q1, vmax, amax, jmax, smax, mode, boundary, duration):
    """:func:`plan_joints_state` with snap limits."""
    n = len(q0)
    v0, a0, j0, v1, a1 = boundary
    T = None if duration is None else val.as_float("duration", duration)
    args = []
    for k in range(n):
        try:
            args.append(validated4(q0[k], v0[k], a0[k], j0[k], q1[k], v1[k], a1[k], vmax[k],
                                   amax[k], jmax[k], smax[k]))
        except InvalidInputError as e:
            raise _indexed(e, k) from None
    zeros = [zero_move4(*a) for a in args]
    if all(z is not None for z in zeros) and (T is None or T == 0.0):
        return StateTrajectory(tuple(zeros), 4, "none" if mode == "none" else "time", 0.0)
    axes = [Axis4(*a, solve=False) for a in args]
    if mode == "none" and T is None:
        _solve_all4(axes)
        profs = [z if z is not None else ax.profile for z, ax in zip(zeros, axes, strict=True)]
        return StateTrajectory(tuple(profs), 4, "none", max(p.duration for p in profs))
    if T is None:
        r = _sync_time4(axes)
        if r is None:  # a solved joint misses the largest minimum: the candidate search
            _solve_all4(axes)
            r = sync_duration4(axes)
        T, profs = r
    else:  # every joint solved: each profile is plan_axis's of that duration
        _solve_all4(axes)
        k = max(range(n), key=lambda i: axes[i].t_min)  # below it: name the binding joint
        if T < axes[k].t_min * (1 - 1e-12):
            raise axes[k].blocked_error(T, k)
        profs = []
        for k, ax in enumerate(axes):
            p = ax.at(T)
            if p is None:
                raise ax.blocked_error(T, k)
            profs.append(p)
    label = "time (phase not possible)" if mode == "phase" else "time"
    return StateTrajectory(tuple(profs), 4, label, T)


def _solved4(ax: Axis4, k: int) -> None:
    """Joint k solved for its fastest profile, errors naming the joint."""
    try:
        ax.solve()
    except InvalidInputError as e:
        raise _indexed(e, k) from None


def _solve_all4(axes: Sequence[Axis4]) -> None:
    for k, ax in enumerate(axes):
        _solved4(ax, k)


def _sync_time4(axes: Sequence[Axis4]):
    """The earliest common duration with the profiles, solving only the joints that can set
    it: the joints by their lower bounds (:meth:`Axis4.lower_bound`, largest first), each
    solved while its bound is above the largest minimum so far; every other one takes that
    duration from :meth:`Axis4.quick_at` (a moving average, no search), and is solved where
    that misses it — where its minimum is larger, the duration grows to it and the joints
    are tried again (at most once a joint: each time one more is solved). None where a
    solved joint misses the duration (then :func:`sync_duration4` over every joint). The
    duration is the largest minimum of :func:`sync_duration4`, or shorter where a quick
    profile reaches below the minimum the joint's solve finds."""
    n = len(axes)
    lb = [ax.lower_bound() for ax in axes]
    order = sorted(range(n), key=lb.__getitem__, reverse=True)
    _solved4(axes[order[0]], order[0])
    T = axes[order[0]].t_min
    for k in order[1:]:
        if lb[k] > T:
            _solved4(axes[k], k)
            T = max(T, axes[k].t_min)
    profs = [None] * n
    k = 0
    while k < n:
        ax, p = axes[k], None
        if ax.profile is None:
            p = ax.quick_at(T)
            if p is None:
                _solved4(ax, k)
                if ax.t_min > T:
                    T, profs, k = ax.t_min, [None] * n, 0
                    continue
        if p is None:
            p = ax.at(T)
            if p is None:
                return None
        profs[k] = p
        k += 1
    return T, profs


_COLLINEAR_REL = 1e-12  # boundary vectors parallel to q1 - q0 up to rounding


def _phase_line(q0, q1, vmax, amax, jmax, smax, boundary, duration):
    """Phase synchronisation between boundary states: where every boundary vector (v0, a0,
    j0 for 4th order, v1, a1) is a multiple of d = q1 - q0, the joints move on the straight
    line q0 + d s(t) with one state-to-state profile s(t) from (0, α...) to (1, γ...), under
    the tightest of the joints' limits divided by |d_k|. None where the states do not allow
    it (or the joints' inputs are invalid: the time-sync path names the joint)."""
    order = 3 if smax is None else 4
    d = [b - a for a, b in zip(q0, q1, strict=True)]
    dd = math.fsum(x * x for x in d)
    if not dd > 0.0:
        return None
    vecs = [boundary[i] for i in ((0, 1, 3, 4) if order == 3 else (0, 1, 2, 3, 4))]
    coef = []
    for b in vecs:
        c = math.fsum(x * y for x, y in zip(b, d, strict=True)) / dd
        scale = max(abs(x) for x in b)
        if any(abs(x - c * y) > _COLLINEAR_REL * scale for x, y in zip(b, d, strict=True)):
            return None
        coef.append(c)
    if order == 3:
        coef.insert(2, 0.0)
    al0, be0, ga0, al1, be1 = coef
    moving = [k for k, x in enumerate(d) if x != 0.0]
    lim = [min(lims[k] / abs(d[k]) for k in moving)
           for lims in ((vmax, amax, jmax) if order == 3 else (vmax, amax, jmax, smax))]
    try:
        if order == 3:
            sp = plan3(0.0, al0, be0, 1.0, al1, be1, *lim, duration=duration)
        else:
            sp = plan4(0.0, al0, be0, ga0, 1.0, al1, be1, *lim, duration=duration)
    except InvalidInputError:
        return None  # e.g. a duration the line cannot take: the time-sync path explains
    axes = []
    for k in range(len(d)):
        dk = d[k]
        q, v, a, j = (q0[k] + dk * sp.q, dk * sp.v, dk * sp.a, dk * sp.j)
        q[0], v[0], a[0] = q0[k], boundary[0][k], boundary[1][k]
        if order == 4:
            j[0] = boundary[2][k]
        q[-1], v[-1], a[-1] = q1[k], boundary[3][k], boundary[4][k]
        limits = (vmax[k], amax[k], jmax[k]) if order == 3 else (vmax[k], amax[k], jmax[k],
                                                                 smax[k])
        axes.append(StateProfile(t=sp.t.copy(), q=q, v=v, a=a, j=j, u=dk * sp.u, order=order,
                                 n_brake=sp.n_brake, limits=limits, kind="phase/" + sp.kind,
                                 direction=sp.direction))
    return StateTrajectory(tuple(axes), order, "phase", sp.duration)
