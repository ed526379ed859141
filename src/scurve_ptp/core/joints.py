"""Many joints: :func:`plan_joints` (its results: :mod:`.trajectory`)."""

from __future__ import annotations

import math
from typing import Any, Literal, overload

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from .profile import (
    CASE_OF,
    phase_duration,
)
from .rest_to_rest import cascade_scalar, consistent
from .state_to_state import plan_joints_state
from .synchronize import ZERO4, phase_sync, stretch_to_slowest
from .trajectory import JointTrajectory, StateTrajectory

_Z = 0  # the default of the boundary keywords: ``x is _Z`` is the fast rest-to-rest test


@overload
def plan_joints(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                sync: str = "time", *, v0: Literal[0] = 0, a0: Literal[0] = 0,
                j0: Literal[0] = 0, v1: Literal[0] = 0, a1: Literal[0] = 0,
                duration: None = None) -> JointTrajectory: ...


@overload
def plan_joints(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                sync: str = "time", *, v0: Any = 0, a0: Any = 0, j0: Any = 0, v1: Any = 0,
                a1: Any = 0, duration: float | None = None
                ) -> StateTrajectory: ...


def plan_joints(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                sync: str = "time", *, v0: Any = _Z, a0: Any = _Z, j0: Any = _Z,
                v1: Any = _Z, a1: Any = _Z,
                duration: float | None = None) -> StateTrajectory:
    """Plan a synchronised S-curve for n joints: rest to rest, or between any states.

    Each joint gets the time-optimal profile of :func:`scurve_ptp.plan_axis`, then:

    * ``sync="time"`` — the paper's Algorithm 1: ``T_sync = max_k T_k``,
      ``λ_k = T_sync / T_k`` and limits ``(v/λ, a/λ², j/λ³, s/λ⁴)``. The time-optimal profile
      under those scaled limits is exactly the original profile stretched by ``λ`` in time
      (every phase time scales by λ), so no re-planning is done. All joints start and stop
      together, but their normalised profiles differ: a straight line in joint space bends.
    * ``sync="phase"`` — all joints share one normalised profile ``p(t) ∈ [0, 1]``,
      ``q_k(t) = q0_k + d_k p(t)``, planned under the path limits ``min_k(lim_k / |d_k|)``:
      the motion is a straight line in joint space. Never faster than ``"time"``.
    * ``sync="none"`` — each joint its own optimal profile, holding at its goal afterwards.

    Joints that do not move stay still.

    Args:
        q0: Start positions, n values [u].
        q1: Goal positions, n values [u].
        vmax: Velocity limits [u/s], scalar or n values, > 0.
        amax: Acceleration limits [u/s²].
        jmax: Jerk limits [u/s³].
        smax: Snap limits [u/s⁴], or ``None`` for the 3rd-order (7-segment) profile.
        sync: ``"time"`` (default), ``"phase"`` or ``"none"``.
        v0, a0, j0, v1, a1: Boundary states (keywords, scalars broadcast or n values;
            default rest): start velocity, acceleration, jerk (``j0`` ignored for 3rd
            order), target velocity and acceleration. Any of them nonzero, or ``duration``,
            plans the state-to-state profiles of :mod:`scurve_ptp.core.state_to_state`
            (3rd order: Ruckig's minimum durations; 4th order: at the LP bound in the
            tests). ``sync="time"`` takes the earliest common duration outside every
            joint's blocked intervals; ``sync="phase"`` keeps the straight line from q0 to q1
            when every boundary vector is a multiple of ``q1 - q0`` (one profile along the
            line, ``result.sync == "phase"``) and otherwise falls back to time sync (the
            result's ``sync`` reads ``"time (phase not possible)"``).
        duration: A given common duration [s], reachable by every joint.

    Returns:
        Always a :class:`~scurve_ptp.core.trajectory.StateTrajectory` (``duration``,
        ``evaluate``, ``sample``, ``state``, ``knots``, ``peaks``, ``axes`` — one
        :class:`~scurve_ptp.StateProfile` per joint —, ``sync``; ``plot_profiles`` takes it).
        Rest to rest (every boundary value zero, no ``duration``) it is the
        :class:`JointTrajectory`: a StateTrajectory with the paper's ``phases`` and
        ``cases``.

    Raises:
        InvalidInputError: Non-finite positions, limits not in (0, inf), mismatched shapes,
            unknown ``sync``, or a move too long for double precision (~1e308); a boundary
            value not finite or a target state outside the joint's limits.
        BlockedDurationError: ``duration`` is below a joint's minimum or in one of its
            blocked intervals (the error names the joint; for 4th order the intervals are the
            planner's gaps, see :mod:`scurve_ptp.core.order4`).
    """
    if not (duration is None and v0 is _Z and a0 is _Z and j0 is _Z and v1 is _Z
            and a1 is _Z):
        traj = _plan_state(q0, q1, vmax, amax, jmax, smax, sync, (v0, a0, j0, v1, a1),
                           duration)
        if traj is not None:
            return traj
    p0 = val.position_vector("q0", q0)
    n = len(p0)
    p1 = val.position_vector("q1", q1, n)
    vs = val.limit_vector("vmax", vmax, n)
    as_ = val.limit_vector("amax", amax, n)
    js = val.limit_vector("jmax", jmax, n)
    order = 3 if smax is None else 4
    ss = [math.inf] * n if smax is None else val.limit_vector("smax", smax, n)
    mode = val.sync_mode(sync)
    dist = [abs(b - a) for a, b in zip(p0, p1, strict=True)]
    if not all(map(math.isfinite, dist)):
        k = next(k for k in range(n) if not math.isfinite(dist[k]))
        raise InvalidInputError("q1", p1[k], "|q1 - q0| < inf (the move overflows a float)", k)

    if mode == "phase":
        t_path, phases, peaks_p, cases_p = phase_sync(dist, vs, as_, js, ss, order)
        return JointTrajectory(tuple(p0), tuple(p1), order, "phase", t_path, phases,
                               peaks_p, cases_p)

    phase_times: list[tuple[float, float, float, float]] = []
    peaks: list[tuple[float, float, float, float]] = []
    cases: list[str] = []
    durations: list[float] = []
    for d, vk, ak, jk, sk in zip(dist, vs, as_, js, ss, strict=True):
        if d == 0.0:
            phase_times.append(ZERO4)
            peaks.append(ZERO4)
            cases.append("zero")
            durations.append(0.0)
            continue
        try:
            ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(d, vk, ak, jk, sk)
        except ZeroDivisionError:
            k = len(durations)
            raise val.precision_error(d, (vk, ak, jk, sk), k) from None
        phase_times.append((ts, tj, ta, tv))
        peaks.append((vm, am, jm, sk))
        cases.append(CASE_OF[fj, fa, fv])
        tk = phase_duration(ts, tj, ta, tv)
        durations.append(tk)
        x = vm * tk  # (consistent(d, vm, tk), its bounds written out for speed)
        if not (0.5 * d <= x <= 4.0 * d) and math.isfinite(tk) \
                and not consistent(d, vm, tk):
            raise val.precision_error(d, (vk, ak, jk, sk), len(durations) - 1)
    if not all(map(math.isfinite, durations)):
        k = next(k for k in range(n) if not math.isfinite(durations[k]))
        raise val.overflow_error(dist[k], (vs[k], as_[k], js[k], ss[k]), k)
    t_sync = stretch_to_slowest(durations, phase_times, peaks) if mode == "time" else max(durations)
    return JointTrajectory(tuple(p0), tuple(p1), order, mode, t_sync, phase_times, peaks,
                           tuple(cases))


def _boundary_vector(name: str, value: Any, n: int) -> list[float]:
    """A boundary value: a scalar broadcast to n joints, or n finite values."""
    if type(value) is float or type(value) is int or (
            not isinstance(value, (list, tuple)) and np.ndim(value) == 0):
        return [val.as_float(name, value)] * n
    return val.position_vector(name, value, n)


def _plan_state(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any, sync: Any,
                boundary: tuple[Any, ...], duration: Any) -> StateTrajectory | None:
    """:func:`plan_joints` with boundary values or a duration; ``None`` when they are all
    zero and ``duration`` is ``None`` (then the rest-to-rest path plans it)."""
    fast = val.state_inputs(q0, q1, (vmax, amax, jmax), boundary) if smax is None else None
    if fast is not None and sync in val.SYNC_MODES and type(sync) is str:
        # (lists of plain finite floats: what the validators below return)
        p0, p1, (vs, as_, js), bnd = fast
        bnd[2] = [0.0] * len(p0)  # the jerk may step at the start of a 3rd-order profile
        if duration is None and not any(map(any, bnd)):  # (every boundary value 0.0)
            return None
        return plan_joints_state(p0, p1, vs, as_, js, None, str(sync),
                                 (bnd[0], bnd[1], bnd[2], bnd[3], bnd[4]), duration)
    p0 = val.position_vector("q0", q0)
    n = len(p0)
    p1 = val.position_vector("q1", q1, n)
    vs = val.limit_vector("vmax", vmax, n)
    as_ = val.limit_vector("amax", amax, n)
    js = val.limit_vector("jmax", jmax, n)
    ss = None if smax is None else val.limit_vector("smax", smax, n)
    mode = val.sync_mode(sync)
    names = ("v0", "a0", "j0", "v1", "a1")
    bnd = [_boundary_vector(name, x, n) for name, x in zip(names, boundary, strict=True)]
    if ss is None:
        bnd[2] = [0.0] * n  # the jerk may step at the start of a 3rd-order profile
    if duration is None and not any(map(any, bnd)):  # (every boundary value 0.0)
        return None
    return plan_joints_state(p0, p1, vs, as_, js, ss, mode,
                             (bnd[0], bnd[1], bnd[2], bnd[3], bnd[4]), duration)


__all__ = ["JointTrajectory", "plan_joints"]
