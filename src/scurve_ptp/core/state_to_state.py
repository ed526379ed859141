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
from .state_profile import StateProfile, knot_precision_error
from .synchronize import indexed, minimum_of, time_sync
from .trajectory import StateTrajectory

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


def plan_joints_state(
    q0: Sequence[float], q1: Sequence[float], vmax: Sequence[float], amax: Sequence[float],
    jmax: Sequence[float], smax: Sequence[float] | None, mode: str,
    boundary: tuple[Sequence[float], ...], duration: float | None,
) -> StateTrajectory:
    """n joints between general boundary states (validated vectors; see
    :func:`scurve_ptp.plan_joints`). ``boundary`` = (v0, a0, j0, v1, a1) per joint.

    Raises:
        InvalidInputError: As :func:`scurve_ptp.plan_joints`; also a trajectory too long for
            its knots' absolute times (:func:`~.state_profile.knot_precision_error`).
    """
    order = 3 if smax is None else 4
    given = duration is not None
    if given:  # (refused before a search that cannot succeed)
        T = val.as_float("duration", duration)
        for k in range(len(q0)):
            lims = (vmax[k], amax[k], jmax[k]) if smax is None else (vmax[k], amax[k],
                                                                      jmax[k], smax[k])
            err = knot_precision_error(order, lims, T, True, k)
            if err is not None:
                raise err
    traj = _plan_joints_state(q0, q1, vmax, amax, jmax, smax, mode, boundary, duration)
    for k, p in enumerate(traj.axes):
        err = knot_precision_error(p.order, p.limits, p.duration, given, k)
        if err is not None:
            raise err
    return traj


def _plan_joints_state(q0, q1, vmax, amax, jmax, smax, mode, boundary, duration):
    """:func:`plan_joints_state` before its precision check."""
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
