"""One joint: the rest-to-rest S-curve profile and :func:`plan_axis`.

A profile is stored as its phase times and peaks; its segments — 15 of constant snap (4th
order) or 7 of constant jerk (3rd order) — and their knot states come from
:func:`scurve_ptp.core.profile.segment_table`, and are evaluated by the shared evaluator of
:mod:`scurve_ptp.core.profile`, so the paper's Table 1 (which has typos) is not needed.
"""

from __future__ import annotations

import math
from typing import Any, Literal, overload

from .. import _validate as val
from .order3 import plan3
from .order4 import plan4
from .profile import (
    Peaks,
    Phases,
    case_name,
)
from .rest_to_rest import cascade_scalar, consistent
from .state_profile import AxisProfile, StateProfile, knot_precision_error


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


class RestToRestSolver:
    """The closed-form rest-to-rest profile of one joint as an axis solver (the contract of
    :mod:`scurve_ptp.core.synchronize`): solved on construction, no blocked intervals, the
    profile of a duration ``T`` >= the minimum its own stretched by λ = T / T_min (the
    paper's Algorithm 1, as :func:`~.synchronize.stretch_to_slowest` does on lists).

    Raises:
        InvalidInputError: As :func:`plan_axis`.
    """

    solved = True

    def __init__(self, q0: float, q1: float, vmax: float, amax: float, jmax: float,
                 smax: float | None = None) -> None:
        self.profile = plan_axis(q0, q1, vmax, amax, jmax, smax)

    def minimum(self) -> float:
        """The minimum duration [s]."""
        return self.profile.duration

    lower_bound = estimate = order_key = minimum

    def blocked(self) -> list[tuple[float, float]]:
        """None: every duration from the minimum on is reached."""
        return []

    def at(self, T: float) -> AxisProfile | None:
        """The profile of duration ``T`` [s] (a joint that does not move: its zero profile,
        holding), None below the minimum."""
        d = self.profile.duration
        if d <= 0.0:
            return self.profile
        return None if T < d else self.profile.time_scaled(T / d)

    def can_matter(self, T: float) -> bool:
        """Whether its minimum lies above ``T``."""
        return self.profile.duration > T

    def quick_at(self, T: float) -> None:
        """Never needed (always solved)."""
        return None

    def reach_points(self) -> list[float]:
        """The minimum [s]."""
        return [self.profile.duration]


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
              duration: float | None = None) -> StateProfile: ...


def plan_axis(q0: float, q1: float, vmax: float, amax: float, jmax: float,
              smax: float | None = None, *, v0: float = _Z, a0: float = _Z, j0: float = _Z,
              v1: float = _Z, a1: float = _Z,
              duration: float | None = None) -> StateProfile:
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
        Always a :class:`~scurve_ptp.core.state_profile.StateProfile` (knots with their full
        state: ``t, q, v, a, j, u``, ``evaluate``, ``state``, ``peaks``). With every boundary
        value zero and no ``duration`` it is the rest-to-rest :class:`AxisProfile` (a
        StateProfile with the paper's ``phases`` and ``case``; ``q0 == q1`` gives a
        zero-duration profile). Otherwise: for 3rd order the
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
    try:
        res = cascade_scalar(d, v, a, j, s)
    except ZeroDivisionError:
        raise val.precision_error(d, (v, a, j, s)) from None
    prof = profile_from_cascade(q0f, q1f, order, res, s)
    T = prof.duration
    if not math.isfinite(T):
        raise val.overflow_error(d, (v, a, j, s))
    if not consistent(d, res[6], T):
        raise val.precision_error(d, (v, a, j, s))
    return prof


def _plan_state(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any, v0: Any,
                a0: Any, j0: Any, v1: Any, a1: Any,
                duration: Any) -> StateProfile:
    """:func:`plan_axis` with boundary values or a duration (validated here)."""
    v0f, a0f, j0f, v1f, a1f = (val.as_float(name, x) for name, x in (
        ("v0", v0), ("a0", a0), ("j0", j0), ("v1", v1), ("a1", a1)))
    order3 = smax is None
    if order3:
        j0f = 0.0
    if duration is None and v0f == a0f == j0f == v1f == a1f == 0.0:
        return plan_axis(q0, q1, vmax, amax, jmax, smax)
    if duration is not None:  # (refused before a search that cannot succeed)
        lims = [val.positive_float(n, x) for n, x in (("vmax", vmax), ("amax", amax),
                                                       ("jmax", jmax))]
        if not order3:
            lims.append(val.positive_float("smax", smax))
        err = knot_precision_error(3 if order3 else 4, lims, val.as_float("duration",
                                                                          duration), True)
        if err is not None:
            raise err
    if order3:
        p = plan3(q0, v0f, a0f, q1, v1f, a1f, vmax, amax, jmax, duration=duration)
    else:
        p = plan4(q0, v0f, a0f, j0f, q1, v1f, a1f, vmax, amax, jmax, smax, duration=duration)
    err = knot_precision_error(p.order, p.limits, p.duration, duration is not None)
    if err is not None:
        raise err
    return p
