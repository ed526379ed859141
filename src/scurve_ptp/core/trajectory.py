"""The result of a plan of n joints (numpy only): :class:`StateTrajectory` (one knot profile per
joint) and its subclass :class:`JointTrajectory` (a rest-to-rest plan: the paper's closed form,
evaluated for all joints in one vectorised pass)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from .. import _validate as val
from .profile import (
    Frozen,
    Peaks,
    Phases,
    Samples,
    check_sample_count,
    evaluate_table,
    piecewise_table,
    sample_times,
)
from .state_profile import AxisProfile, StateProfile, knot_peaks

__all__ = ["JointTrajectory", "StateTrajectory"]


class StateTrajectory(Frozen):
    r"""A trajectory of n joints (frozen): one :class:`StateProfile` each — what
    :func:`scurve_ptp.plan_joints` and ``plan_joints_batch(...)[i]`` always return. A
    rest-to-rest plan is its subclass :class:`JointTrajectory`, which adds the paper's closed
    form (``phases``, ``cases``; its axes are :class:`AxisProfile`\ s); here ``phases`` is
    ``None`` and ``cases`` the axes' kinds.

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

    def __init__(self, axes: tuple[StateProfile, ...], order: int, sync: str,
                 duration: float) -> None:
        self.set_fields(axes=axes, order=order, sync=sync, duration=duration)

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(n={self.n}, order={self.order}, sync={self.sync!r}, "
                f"duration={self.duration!r})")

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.axes)

    @cached_property
    def q0(self) -> tuple[float, ...]:
        """Start positions."""
        return tuple(float(p.q[0]) for p in self.axes)

    @cached_property
    def q1(self) -> tuple[float, ...]:
        """Target positions."""
        return tuple(float(p.q[-1]) for p in self.axes)

    @cached_property
    def phases(self) -> np.ndarray | None:
        """The paper's phase times per joint: only a rest-to-rest :class:`JointTrajectory`
        has them."""
        return None

    @cached_property
    def cases(self) -> tuple[str, ...]:
        """Per joint its profile's family (:attr:`StateProfile.kind`)."""
        return tuple(p.kind for p in self.axes)

    @cached_property
    def peaks(self) -> np.ndarray:
        """Per joint reached ``(|v|, |a|, |j|, |s|)``, shape (n, 4) (read-only): at every
        knot and every interior extremum (:func:`~.state_profile.knot_peaks`)."""
        arr = np.array([knot_peaks(p) for p in self.axes], dtype=float).reshape(self.n, 4)
        arr.flags.writeable = False
        return arr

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


@dataclass(frozen=True, eq=False)
class JointTrajectory(StateTrajectory):
    r"""A synchronised rest-to-rest trajectory of n joints: a :class:`StateTrajectory` (its
    axes :class:`AxisProfile`\ s, made on first use) stored as the paper's closed form.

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

    # (field(): no default, although StateTrajectory has some of these names as properties)
    q0: tuple[float, ...] = field()  # type: ignore[assignment]
    q1: tuple[float, ...] = field()  # type: ignore[assignment]
    order: int = field()
    sync: str = field()
    duration: float = field()
    # per joint (Ts, Tj, Ta, Tv) and (|v|, |a|, |j|, |s|) rows, any (n, 4) sequence; read
    # them as the arrays :attr:`phases` and :attr:`peaks` (made on first use)
    _phases: Any = field(repr=False)
    _peaks: Any = field(repr=False)
    cases: tuple[str, ...] = field()  # type: ignore[assignment]

    @cached_property
    def phases(self) -> np.ndarray:  # type: ignore[override]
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
    def axes(self) -> tuple[AxisProfile, ...]:  # type: ignore[override]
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
