"""One joint: the rest-to-rest S-curve profile and :func:`plan_axis`.

A profile is stored as its segments — 15 of constant snap (4th order) or 7 of constant jerk
(3rd order). The state (q, v, a, j) is integrated exactly from knot to knot over the first
half, the second half is its point-mirror image, and inside a segment the state is evaluated
by its Taylor polynomial, so the paper's Table 1 (which has typos) is not needed. A last
"goal" segment (q1, 0, 0, 0, 0) makes the goal state exact from the end on.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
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


CASES = (
    "jerk+acceleration+velocity", "jerk+acceleration", "jerk+velocity", "jerk",
    "acceleration+velocity", "acceleration", "velocity", "none",
)
"""The eight profile types of the paper's Figure 4 (plus ``"zero"`` for a zero move)."""

_CASE_OF = {
    (jerk, acc, vel): "+".join(
        n for n, f in (("jerk", jerk), ("acceleration", acc), ("velocity", vel)) if f
    ) or "none"
    for jerk in (True, False) for acc in (True, False) for vel in (True, False)
}


def case_name(jerk: bool, acc: bool, vel: bool) -> str:
    """Name of the profile type: the limits (besides snap) that the profile reaches.

    One of the eight types of the paper's Figure 4 (:data:`CASES`):
    ``"jerk+acceleration+velocity"``, ``"jerk+acceleration"``, ``"jerk+velocity"``,
    ``"jerk"``, ``"acceleration+velocity"``, ``"acceleration"``, ``"velocity"`` and
    ``"none"`` (displacement-limited: only the snap saturates). A 3rd-order (7-segment)
    profile always reaches its jerk limit, so its case is one of the four ``"jerk…"`` types.
    ``"zero"`` (not produced here) marks a move of zero length.
    """
    return _CASE_OF[bool(jerk), bool(acc), bool(vel)]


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
        (``lam`` < 1 compresses it and then exceeds the original limits.) The ``case`` is
        kept: it still names the limits the *unstretched* profile reaches (the phase
        structure, which the stretch preserves); as executed, the stretched profile reaches
        the original limits only for ``lam == 1``.

        Raises:
            InvalidInputError: ``lam`` is not in (0, inf).
        """
        lam = val.positive_float("lam", lam)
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

    # -- segments -------------------------------------------------------------------------
    @cached_property
    def _table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(knots (m+1,), start states (m, 4) = q, v, a, j, snap (m,))``."""
        knots, rows, snap = segment_table(self.q0, self.q1, self.order, self.phases, self.peak)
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
                               (self.peak,), self.duration)


def segment_table(q0: float, q1: float, order: int, phases: tuple[float, float, float, float],
                  peak: tuple[float, float, float, float]
                  ) -> tuple[list[float], list[float], list[float]]:
    """Segments of a profile as plain lists: knots (m+1), start states q, v, a, j (4m, flat),
    snaps (m). m = 15 (4th order) or 7 (3rd order).

    The state is integrated exactly from knot to knot up to the cruise, and the second half
    is the point-mirror image of the first (so the end state is exactly the goal's, up to
    the rounding of q0 + q1 - q0). Values that the profile's structure fixes are set exactly
    rather than integrated: the jerk at every knot (0 or ±j_m), the acceleration entering a
    constant-acceleration or cruise segment (±a_m or 0) and the velocity entering the cruise
    (v_m). Integrating them would let round-off
    (~1e-16 a_m) grow over a long cruise or constant-acceleration phase (a cruise of 1e6 s at
    1e-3 u/s drifted the velocity by 4e-9 relative).
    """
    ts, tj, ta, tv = phases
    sign = 1.0 if q1 >= q0 else -1.0
    vm, am, jm = sign * peak[0], sign * peak[1], sign * peak[2]
    if order == 4:
        durs = [ts, tj, ts, ta, ts, tj, ts, tv, ts, tj, ts, ta, ts, tj, ts]
        snap = [sign * peak[3] * x for x in _SNAP_SIGNS_L] if ts > 0.0 else [0.0] * 15
        jerks = [jm * x for x in _JERK_AT_KNOT_4]
        fixed_a = _FIXED_A_4
        cruise = 7
    else:
        durs = [tj, ta, tj, tv, tj, ta, tj]
        snap = [0.0] * 7
        jerks = [jm * x for x in _JERK_SIGNS_L]
        fixed_a = _FIXED_A_3
        cruise = 3
    # First half (up to the cruise) by exact integration ...
    rows: list[float] = []
    q, v, a = q0, 0.0, 0.0
    for i in range(cruise):
        t, sn, j, fa = durs[i], snap[i], jerks[i], fixed_a[i]
        if fa is not None:
            a = am * fa
        rows += (q, v, a, j)
        q, v, a = (
            q + t * (v + t * (a / 2.0 + t * (j / 6.0 + t * sn / 24.0))),
            v + t * (a + t * (j / 2.0 + t * sn / 6.0)),
            a + t * (j + t * sn / 2.0),
        )
    rows += (q, vm, 0.0, 0.0)  # entering the cruise
    # ... the second half by the profile's point symmetry about its centre:
    # q(T - t) = q0 + q1 - q(t), v(T - t) = v(t), a(T - t) = -a(t), j(T - t) = j(t), so the
    # state entering segment cruise + 1 + i is the mirror of the state entering cruise - i.
    qq = q0 + q1
    for i in range(cruise):
        b = 4 * (cruise - i)
        rows += (qq - rows[b], rows[b + 1], -rows[b + 2], jerks[cruise + 1 + i])
    return [0.0, *itertools.accumulate(durs)], rows, snap


def piecewise_table(q0s: Sequence[float], q1s: Sequence[float], order: int,
                    phases: Sequence[tuple[float, float, float, float]],
                    peaks: Sequence[tuple[float, float, float, float]],
                    t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Evaluation table of n profiles: segment start times and Taylor coefficients.

    Each joint gets its m segments (:func:`segment_table`) plus a last "goal" segment
    ``(q1, 0, 0, 0, 0)`` that starts at ``min(own duration, t_end)``, so that the goal state
    comes out exactly (``q1 + τ·0``) from then on.

    Returns:
        ``starts`` (n, m+1) [s], non-decreasing per row, and ``coef`` (12, n (m+1)) with rows
        ``start, q, v, a, a/2, j, j/2, j/6, s, s/2, s/6, s/24`` per segment.
    """
    knots: list[float] = []
    rows: list[float] = []
    snaps: list[float] = []
    ends: list[float] = []
    for q0, q1, ph, pk in zip(q0s, q1s, phases, peaks, strict=True):
        kn, st, sn = segment_table(q0, q1, order, ph, pk)
        knots += kn
        rows += st
        rows += (q1, 0.0, 0.0, 0.0)
        snaps += sn
        snaps.append(0.0)
        ends.append(8.0 * ph[0] + 4.0 * ph[1] + 2.0 * ph[2] + ph[3])
    n = len(ends)
    m1 = len(snaps) // n
    kn_arr = np.array(knots).reshape(n, m1)
    goal = np.minimum(np.array(ends), t_end)
    kn_arr[:, -1] = goal
    starts = np.minimum(kn_arr, goal[:, None])  # sorted even if round-off put a knot later
    st_arr = np.array(rows).reshape(n * m1, 4).T
    sn_arr = np.array(snaps)
    coef = np.empty((12, n * m1))
    coef[0] = starts.reshape(-1)
    coef[1:4] = st_arr[:3]
    coef[4] = st_arr[2] * 0.5
    coef[5] = st_arr[3]
    coef[6] = st_arr[3] * 0.5
    coef[7] = st_arr[3] * (1.0 / 6.0)
    coef[8] = sn_arr
    coef[9] = sn_arr * 0.5
    coef[10] = sn_arr * (1.0 / 6.0)
    coef[11] = sn_arr * (1.0 / 24.0)
    return starts, coef


EVAL_CHUNK = 2048
"""Times evaluated per pass of :func:`evaluate_table`: its temporaries are about
15 x EVAL_CHUNK x n floats (1.5 MB for 6 joints), whatever the number of times."""


def evaluate_table(starts: np.ndarray, coef: np.ndarray, t: np.ndarray,
                   t_end: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          np.ndarray]:
    """``(q, v, a, j, s)``, each (len(t), n), of a :func:`piecewise_table` at flat times t.

    Times are clamped to [0, t_end]; for ``t ≤ 0`` the start state (jerk and snap 0).
    Evaluated :data:`EVAL_CHUNK` times at a time into the outputs, so the memory beyond the
    outputs themselves (5 x len(t) x n floats) is bounded, and the temporaries stay in cache.
    """
    n, m1 = starts.shape
    size = t.size
    q, v, a, j, s = (np.empty((size, n)) for _ in range(5))
    offsets = np.arange(-1, n * m1 - 1, m1)
    for c0 in range(0, size, EVAL_CHUNK):
        c1 = min(c0 + EVAL_CHUNK, size)
        _evaluate_chunk(starts, coef, offsets, t[c0:c1], t_end,
                        (q[c0:c1], v[c0:c1], a[c0:c1], j[c0:c1], s[c0:c1]))
    return q, v, a, j, s


def _evaluate_chunk(starts: np.ndarray, coef: np.ndarray, offsets: np.ndarray, t: np.ndarray,
                    t_end: float, out: tuple[np.ndarray, ...]) -> None:
    """Fill ``out`` = (q, v, a, j, s) slices (len(t), n) for one chunk of times."""
    tt = np.clip(t, 0.0, t_end)
    n = starts.shape[0]
    idx = np.empty((tt.size, n), dtype=np.intp)
    for k in range(n):
        idx[:, k] = np.searchsorted(starts[k], tt, side="right")
    idx += offsets
    g = coef[:, idx]
    tau = tt[:, None] - g[0]
    q, v, a, j, s = out
    np.multiply(g[11], tau, out=q)
    q += g[7]
    q *= tau
    q += g[4]
    q *= tau
    q += g[2]
    q *= tau
    q += g[1]
    np.multiply(g[10], tau, out=v)
    v += g[6]
    v *= tau
    v += g[3]
    v *= tau
    v += g[2]
    np.multiply(g[9], tau, out=a)
    a += g[5]
    a *= tau
    a += g[3]
    np.multiply(g[8], tau, out=j)
    j += g[5]
    s[...] = g[8]
    before = t <= 0.0
    if before.any():
        j[before] = 0.0
        s[before] = 0.0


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
        InvalidInputError: A position is not finite, a limit is not in (0, inf), or the move
            is too long for double precision at these limits (the duration would overflow,
            ~1e308 s; the error names the limit that makes it so).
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
    d = abs(q1f - q0f)
    res = cascade_scalar(d, v, a, j, s)
    prof = profile_from_cascade(q0f, q1f, order, res, s)
    if not math.isfinite(prof.duration):
        raise val.overflow_error(d, (v, a, j, s))
    return prof
