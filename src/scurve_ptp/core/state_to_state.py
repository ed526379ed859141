"""State-to-state S-curves: any start state to any target state, one joint or n (numpy only).

The solvers live in :mod:`.order3` (3rd order) and :mod:`.order4` (4th order), the result of one
joint in :mod:`.state_profile`; this module re-exports them and plans n joints.

3rd order (jerk-limited, :mod:`.order3`): Ruckig's minimum duration, its brake and blocked
intervals, given durations; time synchronisation of n joints
(:func:`~.synchronize.time_sync`) at the earliest duration outside every joint's blocked
intervals.

4th order (snap-limited, start jerk ``j0``, target jerk 0, :mod:`.order4`): :func:`plan4` /
:class:`Axis4`, bang-bang snap with limit plateaus (at the LP bound in the tests) and exact
constructions over the 3rd-order solver, with a brake, given durations and time synchronisation
(:func:`~.synchronize.time_sync`, as for 3rd order: the earliest duration every joint's
constructions reach; it solves only the joints that can set it, the others take it from a
moving average). Slow: milliseconds per solved joint.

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
)
from .order4 import Axis4, plan4, validated4, zero_move4
from .profile import Samples, check_sample_count, sample_times
from .state_profile import StateProfile
from .synchronize import indexed, minimum_of, time_sync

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
            raise indexed(e, k) from None
    label = "time (phase not possible)" if mode == "phase" else "time"
    if duration is None and mode != "none":
        t_sync, profs = time_sync(axes)
        return StateTrajectory(tuple(profs), 3, label, t_sync)
    for k, ax in enumerate(axes):
        minimum_of(ax, k)
    if duration is None:
        profs = [ax.profile_of(ax.block._profiles[ax.block.t_min]) for ax in axes]
        return StateTrajectory(tuple(profs), 3, "none", max(p.duration for p in profs))
    t_sync = val.as_float("duration", duration)
    # below some joint's minimum: name the joint with the largest one (the binding one)
    k = max(range(n), key=lambda i: axes[i].block.t_min)
    blk = axes[k].block
    if t_sync < blk.t_min * (1 - 1e-12):
        raise BlockedDurationError(t_sync, blk.t_min, [(b.left, b.right) for b in blk.blocked],
                                   (0.0, blk.t_min), k)
    profs = []
    for k, ax in enumerate(axes):
        try:
            profs.append(plan_duration3(ax, t_sync, k))
        except InvalidInputError as e:
            raise indexed(e, k) from None
    return StateTrajectory(tuple(profs), 3, label, t_sync)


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
            raise indexed(e, k) from None
    zeros = [zero_move4(*a) for a in args]
    if all(z is not None for z in zeros) and (T is None or T == 0.0):
        return StateTrajectory(tuple(zeros), 4, "none" if mode == "none" else "time", 0.0)
    axes = [Axis4(*a, solve=False) for a in args]
    if mode == "none" and T is None:
        for k, ax in enumerate(axes):
            minimum_of(ax, k)
        profs = [z if z is not None else ax.profile for z, ax in zip(zeros, axes, strict=True)]
        return StateTrajectory(tuple(profs), 4, "none", max(p.duration for p in profs))
    if T is None:
        T, profs = time_sync(axes)
    else:  # every joint solved: each profile is plan_axis's of that duration
        for k, ax in enumerate(axes):
            minimum_of(ax, k)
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
