"""A profile as knots and segments: the shared types, formulas and the evaluator of the core.

Every profile of the core is a sequence of segments of constant highest derivative (snap for
the 15-segment 4th-order profile, jerk for the 7-segment 3rd-order one). Its knots carry the
full state (t, q, v, a, j) and each segment its snap; inside a segment the state is the
Taylor polynomial from the knot before, evaluated with the time *relative* to that knot.

This module holds what every profile shares, written once: the phase-time and peak types
(:class:`Phases`, :class:`Peaks`), the duration ``8 Ts + 4 Tj + 2 Ta + Tv``
(:func:`phase_duration`), the exact time stretch of peaks and limits (:func:`stretch`), the
sample grid (:func:`sample_times`, :func:`check_sample_count`), the knot table of a
symmetric rest-to-rest profile (:func:`segment_table`) and the vectorised evaluator
(:func:`piecewise_table`, :func:`evaluate_table`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import FrozenInstanceError
from typing import Any, NamedTuple, TypeVar

import numpy as np

from ..errors import InvalidInputError


class Frozen:
    """Read-only instances: attributes are set once, by the constructor (``set_fields``)."""

    __slots__ = ()

    def set_fields(self, **fields: Any) -> None:
        """Set the instance's fields (from its constructor only)."""
        for name, x in fields.items():
            object.__setattr__(self, name, x)

    def __setattr__(self, name: str, value: Any) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")

# Snap signs of the 15 segments (4th order) and jerk signs of the 7 segments (3rd order).
SNAP_SIGNS = np.array([1, 0, -1, 0, -1, 0, 1, 0, -1, 0, 1, 0, 1, 0, -1], dtype=float)
JERK_SIGNS = np.array([1, 0, -1, 0, -1, 0, 1], dtype=float)
SNAP_SIGNS_L = SNAP_SIGNS.tolist()
JERK_SIGNS_L = JERK_SIGNS.tolist()
# 4th order: jerk entering each of the 15 segments, in units of the peak jerk j_m.
JERK_AT_KNOT_4 = [0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0, 1.0, 1.0]
# Acceleration entering a segment where the structure fixes it (units of a_m), else None.
FIXED_A_4: list[float | None] = [0.0, None, None, 1.0, 1.0, None, None, 0.0, 0.0, None, None,
                                  -1.0, -1.0, None, None]
FIXED_A_3: list[float | None] = [0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0]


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

CASE_OF = {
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
    return CASE_OF[bool(jerk), bool(acc), bool(vel)]


class Samples(NamedTuple):
    """Samples of a trajectory or plan: ``t`` (N,) [s] and ``q``, ``v``, ``a``, ``j``, ``s``.

    Unpacks as ``t, q, v, a, j, s = traj.sample(dt)``. For a core trajectory each of q … s
    is (N, n); for a robot plan ``q`` is (N, nq) configurations and v … s are (N, nv).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    s: np.ndarray


def case_text(case: str, order: int = 4) -> str:
    """The profile type in words, for tables: which limits the profile reaches.

    ``"jerk+acceleration"`` of a 4th-order profile reads ``"snap, jerk and acceleration"``;
    ``"none"`` (only the snap limit saturates, a short move) reads ``"snap only"``;
    ``"zero"`` reads ``"does not move"``. A 3rd-order profile has no snap limit.
    """
    if case == "zero":
        return "does not move"
    names = (["snap"] if order == 4 else []) + ([] if case == "none" else case.split("+"))
    if not names:
        return "no limit"
    if len(names) == 1:
        return f"{names[0]} only"
    return ", ".join(names[:-1]) + " and " + names[-1]


F = TypeVar("F", float, np.ndarray)


def phase_duration(ts: F, tj: F, ta: F, tv: F) -> F:
    """Duration of the symmetric profile ``8 Ts + 4 Tj + 2 Ta + Tv`` [s] (arrays too)."""
    return 8.0 * ts + 4.0 * tj + 2.0 * ta + tv


def stretch(values: Any, lam: Any) -> tuple[Any, ...]:
    """``(v/λ, a/λ², j/λ³, s/λ⁴)``: peaks or limits of a profile stretched in time by ``lam``.

    The time-optimal profile under these limits is the original one with every phase time
    multiplied by ``lam``: the one formula of every time scaling in the package (λ-sync,
    the speed override, the TCP speed stretch). ``values`` may be numbers or arrays and
    ``lam`` a number or an array broadcasting with them. A scalar ``lam`` ≥ 1e50 divides k
    times, so that ``lam**k`` cannot overflow (a limit ``L/λ^k`` that is still a normal
    float comes out as such, not as 0).
    """
    if isinstance(lam, np.ndarray):
        inv = 1.0 / lam
        inv2 = inv * inv
        powers = (inv, inv2, inv2 * inv, inv2 * inv2)
        return tuple(x * p for x, p in zip(values, powers, strict=False))
    if lam < 1e50:
        if len(values) == 4:  # the common case, unrolled (plan_joints' hot path)
            v, a, j, s = values
            lam2 = lam * lam
            return v / lam, a / lam2, j / (lam2 * lam), s / (lam2 * lam2)
        return tuple(x / lam**k for k, x in enumerate(values, start=1))
    out = []
    for k, x in enumerate(values, start=1):
        for _ in range(k):
            x = x / lam
        out.append(x)
    return tuple(out)


def state_of(evaluated: tuple[Any, ...]) -> tuple[Any, Any, Any, Any]:
    """``(q, v, a, j)`` of one profile's ``evaluate(t)`` output: floats for a scalar ``t``,
    else the arrays (the ``state(t)`` of every single-axis profile)."""
    q, v, a, j = evaluated[:4]
    if np.ndim(q) == 0:
        return float(q), float(v), float(a), float(j)
    return q, v, a, j


MAX_JOINT_SAMPLES = 2 * 10**7
"""Most joint-samples (samples x joints) a ``sample(dt)`` makes; a larger request is an
:class:`~scurve_ptp.InvalidInputError` naming ``dt``. Its output arrays (q, v, a, j, s) are
5 x 8 bytes per joint-sample: at most 800 MB; the evaluation itself needs only a bounded
~1.5 MB more (:data:`EVAL_CHUNK`)."""


def check_sample_count(duration: float, n: int, dt: float) -> None:
    """Refuse a ``dt`` that would give more than :data:`MAX_JOINT_SAMPLES` joint-samples.

    Raises:
        InvalidInputError: Naming ``dt`` and the smallest period accepted for this move.
    """
    n_samples = duration / dt + 2.0 if duration > 0.0 else 1.0  # may be inf
    if n_samples * n <= MAX_JOINT_SAMPLES:
        return
    dt_min = duration / (MAX_JOINT_SAMPLES // n - 2)
    e = 10.0 ** (math.floor(math.log10(dt_min)) - 2)
    dt_min = math.ceil(dt_min / e) * e  # 3 digits, rounded up: that dt is accepted
    raise InvalidInputError(
        "dt", dt,
        f"dt >= {dt_min:.3g} s for this {duration:.6g} s move of {n} joints",
        detail=f"it would make {n_samples:.4g} samples x {n} joints = "
        f"{n_samples * n:.4g} joint-samples ({n_samples * n * 40 / 1e9:.3g} "
        f"GB of output); the cap is {MAX_JOINT_SAMPLES:.0e} joint-samples",
    )


def sample_times(duration: float, dt: float) -> np.ndarray:
    """Times 0, dt, 2dt, … and exactly ``duration`` last (no near-duplicate at the end)."""
    if duration <= 0.0:
        return np.zeros(1)
    m = int(math.floor(duration / dt))
    t = np.arange(m + 1, dtype=float) * dt
    if duration - t[-1] <= 1e-9 * dt:
        t[-1] = duration
        if m == 0:
            t = np.array([0.0, duration])
        return t
    return np.append(t, duration)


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
    durs = segment_durations(order, phases)
    sign = 1.0 if q1 >= q0 else -1.0
    vm, am, jm = sign * peak[0], sign * peak[1], sign * peak[2]
    if order == 4:
        snap = [sign * peak[3] * x for x in SNAP_SIGNS_L] if ts > 0.0 else [0.0] * 15
        jerks = [jm * x for x in JERK_AT_KNOT_4]
        fixed_a = FIXED_A_4
        cruise = 7
    else:
        snap = [0.0] * 7
        jerks = [jm * x for x in JERK_SIGNS_L]
        fixed_a = FIXED_A_3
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


def segment_durations(order: int, phases: Sequence[float]) -> list[float]:
    """Durations of the 15 (4th order) or 7 (3rd order) segments of a profile [s]."""
    ts, tj, ta, tv = phases
    if order == 4:
        return [ts, tj, ts, ta, ts, tj, ts, tv, ts, tj, ts, ta, ts, tj, ts]
    return [tj, ta, tj, tv, tj, ta, tj]


def piecewise_table(q0s: Sequence[float], q1s: Sequence[float], order: int,
                    phases: Sequence[tuple[float, float, float, float]],
                    peaks: Sequence[tuple[float, float, float, float]],
                    t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Evaluation table of n profiles: segment start times and Taylor coefficients.

    Each joint gets its m segments (:func:`segment_table`) plus a last "goal" segment
    ``(q1, 0, 0, 0, 0)`` that starts at ``min(own duration, t_end)``, so that the goal state
    comes out exactly (``q1 + τ·0``) from then on.

    Returns:
        ``starts`` (n, m+1) [s], non-decreasing per row, and ``coef`` (13, n (m+1)) with rows
        ``start, q, v, a, a/2, j, j/2, j/6, s, s/2, s/6, s/24, length`` per segment. The
        length is the segment's own duration (``inf`` for the goal segment): the evaluator
        never extrapolates a segment's polynomial past it, even where the knot times are
        rounded to the duration's float resolution (a segment shorter than that resolution
        would otherwise be evaluated up to ~1e-12 s past its end, its jerk far beyond the
        limit).
    """
    knots: list[float] = []
    rows: list[float] = []
    snaps: list[float] = []
    ends: list[float] = []
    lengths: list[float] = []
    for q0, q1, ph, pk in zip(q0s, q1s, phases, peaks, strict=True):
        kn, st, sn = segment_table(q0, q1, order, ph, pk)
        lengths += segment_durations(order, ph)
        lengths.append(math.inf)
        knots += kn
        rows += st
        rows += (q1, 0.0, 0.0, 0.0)
        snaps += sn
        snaps.append(0.0)
        ends.append(phase_duration(*ph))
    n = len(ends)
    m1 = len(snaps) // n
    kn_arr = np.array(knots).reshape(n, m1)
    goal = np.minimum(np.array(ends), t_end)
    kn_arr[:, -1] = goal
    starts = np.minimum(kn_arr, goal[:, None])  # sorted even if round-off put a knot later
    st_arr = np.array(rows).reshape(n * m1, 4).T
    sn_arr = np.array(snaps)
    coef = np.empty((13, n * m1))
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
    coef[12] = lengths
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
    np.minimum(tau, g[12], out=tau)  # never past the segment's own end (see piecewise_table)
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
