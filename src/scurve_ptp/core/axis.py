"""One joint: the rest-to-rest S-curve profile and :func:`plan_axis`.

A profile is stored as its phase times and peaks; its segments — 15 of constant snap (4th
order) or 7 of constant jerk (3rd order) — and their knot states come from
:func:`scurve_ptp.core.profile.segment_table`, and are evaluated by the shared evaluator of
:mod:`scurve_ptp.core.profile`, so the paper's Table 1 (which has typos) is not needed.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, overload

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from . import state_to_state
from .profile import (
    Peaks,
    Phases,
    case_name,
    evaluate_table,
    phase_duration,
    piecewise_table,
    segment_table,
    state_of,
    stretch,
)
from .rest_to_rest import cascade_scalar
from .state_to_state import StateProfile


@dataclass(frozen=True)
class AxisProfile:
    """A rest-to-rest S-curve of one joint (frozen; evaluate with :meth:`evaluate`).

    Attributes:
        q0: Start position [u].
        q1: Goal position [u].
        order: 4 for the 15-segment snap-limited profile, 3 for the 7-segment one.
        phases: ``(Ts, Tj, Ta, Tv)`` [s].
        peaks: Reached ``(|v|, |a|, |j|, |s|)``.
        case: Profile type, see :func:`case_name`.
        duration: ``8 Ts + 4 Tj + 2 Ta + Tv`` [s].
    """

    q0: float
    q1: float
    order: int
    phases: Phases
    peaks: Peaks
    case: str
    duration: float = field(init=False)

    def __post_init__(self) -> None:
        ts, tj, ta, tv = self.phases
        object.__setattr__(self, "duration", phase_duration(*self.phases))

    # -- construction helpers -------------------------------------------------------------
    def time_scaled(self, lam: float) -> AxisProfile:
        """The same path stretched in time by ``lam`` ≥ 1 (peaks scale as 1/lam^k).

        It is exactly the time-optimal profile under the limits (v/λ, a/λ², j/λ³, s/λ⁴).
        (``lam`` < 1 compresses it and then exceeds the original limits.) The ``case`` is
        kept: it still names the limits the *unstretched* profile reaches (the phase
        structure, which the stretch preserves); as executed, the stretched profile reaches
        the original limits only for ``lam == 1``.

        Raises:
            InvalidInputError: ``lam`` is not in (0, inf), or the stretched duration
            overflows a float.
        """
        lam = val.positive_float("lam", lam)
        if lam == 1.0:
            return self
        if not math.isfinite(self.duration * lam):
            raise InvalidInputError(
                "lam", lam, f"0 < lam <= {sys.float_info.max / self.duration:.6g} for this "
                f"{self.duration:.6g} s profile", detail="the stretched duration would "
                "overflow a float")
        return AxisProfile(
            self.q0, self.q1, self.order, Phases(*(x * lam for x in self.phases)),
            Peaks(*stretch(self.peaks, lam)), self.case,
        )

    # -- segments -------------------------------------------------------------------------
    @cached_property
    def _table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(knots (m+1,), start states (m, 4) = q, v, a, j, snap (m,))``."""
        knots, rows, snap = segment_table(self.q0, self.q1, self.order, self.phases, self.peaks)
        m = len(snap)
        return np.array(knots), np.array(rows).reshape(m, 4), np.array(snap)

    @property
    def knots(self) -> np.ndarray:
        """Segment boundary times (16 for 4th order, 8 for 3rd order) [s]."""
        return self._table[0].copy()

    def evaluate(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration, jerk and snap at times ``t`` [s].

        Exact piecewise polynomials. For ``t ≤ 0`` the start state, for ``t ≥ duration``
        exactly the goal state ``(q1, 0, 0, 0, 0)``. Each output has the shape of ``t``
        (a scalar gives 0-d arrays).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        t_in = val.times("t", t)
        starts, coef = self._pw
        q, v, a, j, sn = evaluate_table(starts, coef, t_in.reshape(-1), self.duration)
        shape = t_in.shape
        return q.reshape(shape), v.reshape(shape), a.reshape(shape), j.reshape(shape), \
            sn.reshape(shape)

    @cached_property
    def _pw(self) -> tuple[np.ndarray, np.ndarray]:
        return piecewise_table((self.q0,), (self.q1,), self.order, (self.phases,),
                               (self.peaks,), self.duration)

    def state(self, t: Any) -> tuple[Any, Any, Any, Any]:
        """``(q, v, a, j)`` at ``t`` [s] — a state to re-plan from (``plan_axis(q, q1, ...,
        v0=v, a0=a, j0=j)``). Floats for a scalar ``t``, else arrays shaped like ``t``.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        return state_of(self.evaluate(t))


def zero_profile(q: float, order: int) -> AxisProfile:
    """A profile that stays at ``q`` (a joint that does not move; at its goal from t = 0)."""
    return AxisProfile(q, q, order, Phases(0.0, 0.0, 0.0, 0.0), Peaks(0.0, 0.0, 0.0, 0.0), "zero")


def profile_from_cascade(q0: float, q1: float, order: int, res: tuple[Any, ...],
                         s: float) -> AxisProfile:
    """Build an :class:`AxisProfile` from one joint's :func:`cascade` result."""
    ts, tj, ta, tv, jm, am, vm, jerk, acc, vel = res
    if q0 == q1:
        return zero_profile(q0, order)
    peak_s = s if order == 4 else math.inf
    return AxisProfile(
        q0, q1, order, Phases(ts, tj, ta, tv), Peaks(vm, am, jm, peak_s),
        case_name(bool(jerk), bool(acc), bool(vel)),
    )


_Z = 0  # the default of the boundary keywords: ``x is _Z`` is the fast rest-to-rest test


@overload
def plan_axis(q0: float, q1: float, vmax: float, amax: float, jmax: float,
              smax: float | None = None, *, v0: Literal[0] = 0, a0: Literal[0] = 0,
              j0: Literal[0] = 0, v1: Literal[0] = 0, a1: Literal[0] = 0,
              duration: None = None) -> AxisProfile: ...


@overload
def plan_axis(q0: float, q1: float, vmax: float, amax: float, jmax: float,
              smax: float | None = None, *, v0: float = 0, a0: float = 0, j0: float = 0,
              v1: float = 0, a1: float = 0,
              duration: float | None = None) -> AxisProfile | StateProfile: ...


def plan_axis(q0: float, q1: float, vmax: float, amax: float, jmax: float,
              smax: float | None = None, *, v0: float = _Z, a0: float = _Z, j0: float = _Z,
              v1: float = _Z, a1: float = _Z,
              duration: float | None = None) -> AxisProfile | StateProfile:
    """Time-optimal S-curve of one joint: rest to rest, or any state to any state.

    With ``smax`` the jerk-continuous 15-segment (4th-order) profile of Wu & Zhang 2023 by the
    four-step nested saturation T_s → T_j → T_a → T_v; with ``smax=None`` the classic
    7-segment jerk-limited profile. Closed form throughout (no iteration).

    Args:
        q0: Start position [u] (rad or m).
        q1: Goal position [u].
        vmax: Velocity limit [u/s], > 0.
        amax: Acceleration limit [u/s²], > 0.
        jmax: Jerk limit [u/s³], > 0.
        smax: Snap limit [u/s⁴], > 0, or ``None`` for the 3rd-order profile.
        v0, a0, j0: Start velocity, acceleration, jerk (keywords; default rest). ``j0`` is
            ignored for 3rd order (the jerk may step there).
        v1, a1: Target velocity and acceleration (the target jerk is 0); ``|v1| <= vmax``,
            ``|a1| <= amax`` and no forced velocity overshoot.
        duration: A given duration [s] instead of the minimum; it must be reachable: at
            least the minimum and outside the blocked intervals.

    Returns:
        With every boundary value zero and no ``duration``: the rest-to-rest
        :class:`AxisProfile` (``q0 == q1`` gives a zero-duration profile). Otherwise a
        :class:`~scurve_ptp.core.state_to_state.StateProfile`: for 3rd order the
        time-optimal one (Ruckig's minimum duration, a brake pre-phase first when the start
        state is outside the limits); for 4th order the near-optimal ``plan4`` construction
        (start jerk ``j0``; a brake pre-phase for a start state outside the limits).

    Raises:
        InvalidInputError: A position is not finite, a limit is not in (0, inf), or the move
            is too long for double precision at these limits (the duration would overflow,
            ~1e308 s; the error names the limit that makes it so); a boundary value not
            finite or a target state outside the limits.
        BlockedDurationError: ``duration`` is below the minimum or in a blocked interval (for
            4th order: one the planner has no profile in, see :mod:`scurve_ptp.core.order4`).
    """
    if not (duration is None and v0 is _Z and a0 is _Z and j0 is _Z and v1 is _Z
            and a1 is _Z):
        return _plan_state(q0, q1, vmax, amax, jmax, smax, v0, a0, j0, v1, a1, duration)
    q0f = val.as_float("q0", q0)
    q1f = val.as_float("q1", q1)
    v = val.positive_float("vmax", vmax)
    a = val.positive_float("amax", amax)
    j = val.positive_float("jmax", jmax)
    order = 3 if smax is None else 4
    s = math.inf if smax is None else val.positive_float("smax", smax)
    if q0f == q1f:
        return zero_profile(q0f, order)
    d = abs(q1f - q0f)
    res = cascade_scalar(d, v, a, j, s)
    prof = profile_from_cascade(q0f, q1f, order, res, s)
    if not math.isfinite(prof.duration):
        raise val.overflow_error(d, (v, a, j, s))
    return prof


def _plan_state(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any, v0: Any,
                a0: Any, j0: Any, v1: Any, a1: Any,
                duration: Any) -> AxisProfile | StateProfile:
    """:func:`plan_axis` with boundary values or a duration (validated here)."""
    v0f, a0f, j0f, v1f, a1f = (val.as_float(name, x) for name, x in (
        ("v0", v0), ("a0", a0), ("j0", j0), ("v1", v1), ("a1", a1)))
    order3 = smax is None
    if order3:
        j0f = 0.0
    if duration is None and v0f == a0f == j0f == v1f == a1f == 0.0:
        return plan_axis(q0, q1, vmax, amax, jmax, smax)
    if order3:
        return state_to_state.plan3(q0, v0f, a0f, q1, v1f, a1f, vmax, amax, jmax,
                                    duration=duration)
    return state_to_state.plan4(q0, v0f, a0f, j0f, q1, v1f, a1f, vmax, amax, jmax, smax,
                                duration=duration)
