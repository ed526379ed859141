"""Many joints: :func:`plan_joints` and the synchronised :class:`JointTrajectory`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, overload

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from .axis import AxisProfile
from .profile import (
    CASE_OF,
    Peaks,
    Phases,
    Samples,
    check_sample_count,
    evaluate_table,
    phase_duration,
    piecewise_table,
    sample_times,
)
from .rest_to_rest import cascade_scalar
from .state_to_state import StateTrajectory, plan_joints_state
from .sync import ZERO4, phase_sync, time_sync


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """A synchronised rest-to-rest trajectory of n joints.

    Attributes:
        q0: Start positions, n values [u].
        q1: Goal positions [u].
        order: 4 (15-segment, snap-limited) or 3 (7-segment, jerk-limited).
        sync: ``"time"``, ``"phase"`` or ``"none"``.
        duration: Time at which the last joint arrives [s].
        phases: Per joint ``(Ts, Tj, Ta, Tv)`` as executed, shape (n, 4) [s] (read-only).
        peaks: Per joint reached ``(|v|, |a|, |j|, |s|)`` as executed, shape (n, 4).
        cases: Per joint profile type (see :func:`~scurve_ptp.core.profile.case_name`) of
            that joint's own time-optimal profile under its own limits, *before* the synchronising
            stretch: which of its jerk, acceleration and velocity limits that profile reaches.
            With ``sync="time"`` a stretched joint (λ > 1) reaches none of its limits as
            executed (its peaks are ``peak/λ^k``), but it keeps the same phase structure,
            which is what the case names. With ``sync="phase"`` it is the type of the shared
            path profile (under the path limits); ``"zero"`` for a joint that does not move.
    """

    q0: tuple[float, ...]
    q1: tuple[float, ...]
    order: int
    sync: str
    duration: float
    # per joint (Ts, Tj, Ta, Tv) and (|v|, |a|, |j|, |s|) rows, any (n, 4) sequence; read
    # them as the arrays :attr:`phases` and :attr:`peaks` (made on first use)
    _phases: Any = field(repr=False)
    _peaks: Any = field(repr=False)
    cases: tuple[str, ...]

    @cached_property
    def phases(self) -> np.ndarray:
        """Per joint ``(Ts, Tj, Ta, Tv)`` as executed, shape (n, 4) [s] (read-only)."""
        return _frozen_rows(self._phases, self.n)

    @cached_property
    def peaks(self) -> np.ndarray:
        """Per joint reached ``(|v|, |a|, |j|, |s|)`` as executed, shape (n, 4) (read-only)."""
        return _frozen_rows(self._peaks, self.n)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, JointTrajectory):
            return NotImplemented
        return (self.q0, self.q1, self.order, self.sync, self.duration, self.cases) == (
            other.q0, other.q1, other.order, other.sync, other.duration, other.cases
        ) and np.array_equal(self.phases, other.phases) and np.array_equal(self.peaks,
                                                                           other.peaks)

    __hash__ = None  # type: ignore[assignment]

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.q0)

    @cached_property
    def axes(self) -> tuple[AxisProfile, ...]:
        """Per-joint profiles as executed (synchronised): phases and peaks after the stretch.

        Each ``.case`` is the type of the joint's unstretched time-optimal profile (the
        limits that profile reaches), not of the limits reached as executed; see
        :attr:`cases`.
        """
        return tuple(
            AxisProfile(q0, q1, self.order, Phases(*ph), Peaks(*pk), c)
            for q0, q1, ph, pk, c in zip(
                self.q0, self.q1, _rows(self._phases), _rows(self._peaks), self.cases,
                strict=True
            )
        )

    @cached_property
    def _pw(self) -> tuple[np.ndarray, np.ndarray]:
        """Evaluation table of all joints (see :func:`scurve_ptp.core.profile.piecewise_table`)."""
        return piecewise_table(self.q0, self.q1, self.order, _rows(self._phases),
                               _rows(self._peaks), self.duration)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q, v, a, j, s)`` at times ``t`` [s], each shaped ``(len(t), n)``.

        Exact piecewise polynomials, evaluated for all joints in one vectorised pass. Each
        output has shape ``(*np.shape(t), n)``: a scalar ``t`` gives ``(n,)``. For ``t ≤ 0`` the
        start state; for ``t ≥`` a joint's own end, and for every joint at ``t ≥ duration``,
        exactly the goal state ``(q1, 0, 0, 0, 0)`` (a resting joint holds).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        t_arr = val.times("t", t)
        return self._evaluate(t_arr)

    def _evaluate(self, t_arr: np.ndarray) -> tuple[np.ndarray, ...]:
        starts, coef = self._pw
        out = evaluate_table(starts, coef, t_arr.reshape(-1), self.duration)
        shape = (*t_arr.shape, self.n)
        return tuple(x.reshape(shape) for x in out)

    def state(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(q, v, a, j)`` at ``t`` [s], each ``(*np.shape(t), n)`` — a state to re-plan from
        (``plan_joints(q, q1, ..., v0=v, a0=a, j0=j)``).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        q, v, a, j, _ = self.evaluate(t)
        return q, v, a, j

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``(t, q, v, a, j, s)``, t[0] = 0 and t[-1] = duration.

        The last interval is shorter than ``dt`` when the duration is not a multiple of it.

        Memory: the outputs take 5 x 8 bytes per joint-sample (plus 8 bytes per sample for
        ``t``); the evaluation needs only a bounded extra (it runs in chunks).

        Raises:
            InvalidInputError: ``dt`` is not in (0, inf), or it would give more than
                :data:`MAX_JOINT_SAMPLES` joint-samples (samples x joints).
        """
        dt = val.positive_float("dt", dt)
        check_sample_count(self.duration, self.n, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self._evaluate(t))


def _rows(rows: Any) -> list[Any]:
    return rows.tolist() if isinstance(rows, np.ndarray) else list(rows)


def _frozen_rows(rows: Any, n: int) -> np.ndarray:
    arr = np.array(rows, dtype=float).reshape(n, 4)
    arr.flags.writeable = False
    return arr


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
                ) -> JointTrajectory | StateTrajectory: ...


def plan_joints(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                sync: str = "time", *, v0: Any = _Z, a0: Any = _Z, j0: Any = _Z,
                v1: Any = _Z, a1: Any = _Z,
                duration: float | None = None) -> JointTrajectory | StateTrajectory:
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
        Rest to rest (every boundary value zero, no ``duration``): the
        :class:`JointTrajectory`. Otherwise a
        :class:`~scurve_ptp.core.state_to_state.StateTrajectory` (``duration``,
        ``evaluate``, ``sample``, ``state``, ``axes``, ``sync``).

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
        ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(d, vk, ak, jk, sk)
        phase_times.append((ts, tj, ta, tv))
        peaks.append((vm, am, jm, sk))
        cases.append(CASE_OF[fj, fa, fv])
        durations.append(phase_duration(ts, tj, ta, tv))
    if not all(map(math.isfinite, durations)):
        k = next(k for k in range(n) if not math.isfinite(durations[k]))
        raise val.overflow_error(dist[k], (vs[k], as_[k], js[k], ss[k]), k)
    t_sync = time_sync(durations, phase_times, peaks) if mode == "time" else max(durations)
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
