"""One joint: the rest-to-rest S-curve profile and :func:`plan_axis`.

A profile is stored as its segments — 15 of constant snap (4th order) or 7 of constant jerk
(3rd order). The state (q, v, a, j) is integrated exactly from knot to knot and, inside a
segment, evaluated by its Taylor polynomial, so the paper's Table 1 (which has typos) is not
needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from . import _validate as val
from ._cascade import cascade_scalar

# Snap signs of the 15 segments (4th order) and jerk signs of the 7 segments (3rd order).
_SNAP_SIGNS = np.array([1, 0, -1, 0, -1, 0, 1, 0, -1, 0, 1, 0, 1, 0, -1], dtype=float)
_JERK_SIGNS = np.array([1, 0, -1, 0, -1, 0, 1], dtype=float)
_SNAP_SIGNS_L = _SNAP_SIGNS.tolist()
_JERK_SIGNS_L = _JERK_SIGNS.tolist()
# 4th order: jerk entering each of the 15 segments, in units of the peak jerk j_m.
_JERK_AT_KNOT_4 = [0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0, 1.0, 1.0]
# Acceleration entering a segment where the structure fixes it (units of a_m), else None.
_FIXED_A_4: list[float | None] = [0.0, None, None, 1.0, 1.0, None, None, 0.0, 0.0, None, None,
                                  -1.0, -1.0, None, None]
_FIXED_A_3: list[float | None] = [0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0]


class Phases(NamedTuple):
    """The four phase times of the symmetric profile [s].

    ``Ts`` varying jerk (0 for 3rd order), ``Tj`` constant jerk, ``Ta`` constant
    acceleration, ``Tv`` constant velocity. Duration ``8 Ts + 4 Tj + 2 Ta + Tv``.
    """

    Ts: float
    Tj: float
    Ta: float
    Tv: float


class Peaks(NamedTuple):
    """Reached peak magnitudes |v| [u/s], |a| [u/s²], |j| [u/s³], |s| [u/s⁴].

    For a 3rd-order profile the jerk steps, so ``s`` is ``inf`` (zero for a zero move).
    """

    v: float
    a: float
    j: float
    s: float


def case_name(jerk: bool, acc: bool, vel: bool) -> str:
    """Name of the profile type: the limits (besides snap) that the profile reaches.

    One of the eight types of the paper's Figure 4: ``"jerk+acceleration+velocity"``,
    ``"jerk+acceleration"``, ``"jerk+velocity"``, ``"jerk"``, ``"acceleration+velocity"``,
    ``"acceleration"``, ``"velocity"`` and ``"none"`` (displacement-limited: only the snap, or
    for 3rd order only the jerk, saturates). ``"zero"`` for a move of zero length.
    """
    parts = [n for n, f in (("jerk", jerk), ("acceleration", acc), ("velocity", vel)) if f]
    return "+".join(parts) if parts else "none"


@dataclass(frozen=True)
class AxisProfile:
    """A rest-to-rest S-curve of one joint (frozen; evaluate with :meth:`evaluate`).

    Attributes:
        q0: Start position [u].
        q1: Goal position [u].
        order: 4 for the 15-segment snap-limited profile, 3 for the 7-segment one.
        phases: ``(Ts, Tj, Ta, Tv)`` [s].
        peak: Reached ``(|v|, |a|, |j|, |s|)``.
        case: Profile type, see :func:`case_name`.
        duration: ``8 Ts + 4 Tj + 2 Ta + Tv`` [s].
    """

    q0: float
    q1: float
    order: int
    phases: Phases
    peak: Peaks
    case: str
    duration: float = field(init=False)

    def __post_init__(self) -> None:
        ts, tj, ta, tv = self.phases
        object.__setattr__(self, "duration", 8.0 * ts + 4.0 * tj + 2.0 * ta + tv)

    # -- construction helpers -------------------------------------------------------------
    def time_scaled(self, lam: float) -> AxisProfile:
        """The same path stretched in time by ``lam`` ≥ 1 (peaks scale as 1/lam^k).

        It is exactly the time-optimal profile under the limits (v/λ, a/λ², j/λ³, s/λ⁴).
        """
        if lam == 1.0:
            return self
        ts, tj, ta, tv = self.phases
        v, a, j, s = self.peak
        return AxisProfile(
            self.q0, self.q1, self.order,
            Phases(ts * lam, tj * lam, ta * lam, tv * lam),
            Peaks(v / lam, a / lam**2, j / lam**3, s / lam**4),
            self.case,
        )

    def mapped(self, q0: float, q1: float) -> AxisProfile:
        """The same timing with positions mapped affinely onto ``q0 → q1`` (phase sync)."""
        d_old = self.q1 - self.q0
        k = abs((q1 - q0) / d_old) if d_old != 0.0 else 0.0
        v, a, j, s = self.peak
        if k == 0.0:
            return zero_profile(q0, self.order, self.duration)
        return AxisProfile(
            q0, q1, self.order, self.phases, Peaks(v * k, a * k, j * k, s * k), self.case
        )

    # -- segments -------------------------------------------------------------------------
    @cached_property
    def _table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(knots (m+1,), start states (m, 4) = q, v, a, j, snap (m,))``.

        The state is integrated exactly from knot to knot, except that the values the
        profile's structure fixes are set exactly rather than integrated: the jerk at every
        knot (0 or ±j_m), the acceleration entering a constant-acceleration or cruise
        segment (±a_m or 0) and the velocity entering the cruise (v_m). Integrating them would
        let round-off (~1e-16 a_m) grow over a long cruise or constant-acceleration phase
        (a cruise of 1e6 s at 1e-3 u/s drifted the velocity by 4e-9 relative).
        """
        ts, tj, ta, tv = self.phases
        sign = 1.0 if self.q1 >= self.q0 else -1.0
        vm, am, jm = sign * self.peak.v, sign * self.peak.a, sign * self.peak.j
        if self.order == 4:
            durs = [ts, tj, ts, ta, ts, tj, ts, tv, ts, tj, ts, ta, ts, tj, ts]
            snap = [sign * self.peak.s * x for x in _SNAP_SIGNS_L] if ts > 0.0 else [0.0] * 15
            jerks = [jm * x for x in _JERK_AT_KNOT_4]
            fixed_a = _FIXED_A_4
        else:
            durs = [tj, ta, tj, tv, tj, ta, tj]
            snap = [0.0] * 7
            jerks = [jm * x for x in _JERK_SIGNS_L]
            fixed_a = _FIXED_A_3
        cruise = len(durs) // 2
        m = len(durs)
        knots = np.empty(m + 1)
        knots[0] = 0.0
        np.cumsum(durs, out=knots[1:])
        states = np.empty((m, 4))
        q, v, a = self.q0, 0.0, 0.0
        for i in range(m):
            j = jerks[i]
            fa = fixed_a[i]
            if fa is not None:
                a = am * fa
            if i == cruise:
                v = vm
            states[i] = (q, v, a, j)
            t, sn = durs[i], snap[i]
            q, v, a = (
                q + t * (v + t * (a / 2.0 + t * (j / 6.0 + t * sn / 24.0))),
                v + t * (a + t * (j / 2.0 + t * sn / 6.0)),
                a + t * (j + t * sn / 2.0),
            )
        return knots, states, np.asarray(snap, dtype=float)

    @property
    def knots(self) -> np.ndarray:
        """Segment boundary times (16 for 4th order, 8 for 3rd order) [s]."""
        return self._table[0].copy()

    def evaluate(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration, jerk and snap at times ``t`` [s].

        Exact piecewise polynomials. For ``t ≤ 0`` the start state, for ``t ≥ duration``
        exactly the goal state ``(q1, 0, 0, 0, 0)``. Each output has the shape of ``t``.
        """
        t_in = np.asarray(t, dtype=float)
        t = t_in.reshape(-1)
        knots, states, snap = self._table
        idx = np.searchsorted(knots, t, side="right") - 1
        np.clip(idx, 0, snap.size - 1, out=idx)
        tau = np.clip(t, 0.0, self.duration) - knots[idx]
        st = states[idx]
        q0, v0, a0, j0 = st[..., 0], st[..., 1], st[..., 2], st[..., 3]
        sn = snap[idx]
        q = q0 + tau * (v0 + tau * (a0 / 2.0 + tau * (j0 / 6.0 + tau * (sn / 24.0))))
        v = v0 + tau * (a0 + tau * (j0 / 2.0 + tau * (sn / 6.0)))
        a = a0 + tau * (j0 + tau * (sn / 2.0))
        j = j0 + tau * sn
        s = sn.copy()
        before = t <= 0.0
        after = t >= self.duration
        for arr, start, end in ((q, self.q0, self.q1), (v, 0.0, 0.0), (a, 0.0, 0.0),
                                (j, 0.0, 0.0), (s, 0.0, 0.0)):
            arr[before] = start
            arr[after] = end
        shape = t_in.shape
        return q.reshape(shape), v.reshape(shape), a.reshape(shape), j.reshape(shape), \
            s.reshape(shape)


def zero_profile(q: float, order: int, duration: float = 0.0) -> AxisProfile:
    """A profile that stays at ``q`` (a joint that does not move)."""
    del duration  # a resting joint is at its goal from t = 0 on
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


def plan_axis(q0: float, q1: float, vmax: float, amax: float, jmax: float,
              smax: float | None = None) -> AxisProfile:
    """Time-optimal rest-to-rest S-curve of one joint.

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

    Returns:
        The :class:`AxisProfile`. ``q0 == q1`` gives a zero-duration profile.

    Raises:
        InvalidInputError: A position is not finite or a limit is not in (0, inf).
    """
    q0f = val.as_float("q0", q0)
    q1f = val.as_float("q1", q1)
    v = val.positive_float("vmax", vmax)
    a = val.positive_float("amax", amax)
    j = val.positive_float("jmax", jmax)
    order = 3 if smax is None else 4
    s = math.inf if smax is None else val.positive_float("smax", smax)
    if q0f == q1f:
        return zero_profile(q0f, order)
    res = cascade_scalar(abs(q1f - q0f), v, a, j, s)
    return profile_from_cascade(q0f, q1f, order, res, s)
