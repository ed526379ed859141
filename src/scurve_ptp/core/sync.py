"""Synchronisation of n joints: the paper's λ time scaling and phase synchronisation.

Both work on plain per-joint lists (the scalar path of :func:`scurve_ptp.plan_joints`); the
batch path (:mod:`scurve_ptp.core.batch`) applies the same rules to arrays of moves.

* :func:`time_sync` — the paper's Algorithm 1: ``T_sync = max_k T_k``, ``λ_k = T_sync / T_k``
  and limits ``(v/λ, a/λ², j/λ³, s/λ⁴)``: the time-optimal profile under those limits is the
  joint's own profile with every phase time multiplied by λ (:func:`profile.stretch`).
* :func:`phase_sync` — one path profile ``p(t)`` shared by every joint, planned under the
  path limits ``min_k(lim_k D / d_k)`` (D the longest move): a straight line in joint space.
"""

from __future__ import annotations

import math

from .. import _validate as val
from ..errors import InvalidInputError
from .profile import CASE_OF, phase_duration, stretch
from .rest_to_rest import cascade_scalar

ZERO4 = (0.0, 0.0, 0.0, 0.0)

Quad = tuple[float, float, float, float]


def time_sync(durations: list[float], phases: list[Quad], peaks: list[Quad]) -> float:
    """Stretch every joint to the slowest one's duration, in place; returns ``T_sync``.

    ``phases[k]`` and ``peaks[k]`` (the joint's own time-optimal profile, duration
    ``durations[k]``) are replaced by the stretched ones (λ_k = T_sync / T_k). Joints that do
    not move (duration 0) stay as they are.
    """
    t_sync = max(durations)
    if t_sync <= 0.0:
        return t_sync
    for k, tk in enumerate(durations):
        if tk <= 0.0 or tk == t_sync:
            continue
        lam = t_sync / tk
        ts, tj, ta, tv = phases[k]
        phases[k] = (ts * lam, tj * lam, ta * lam, tv * lam)
        peaks[k] = stretch(peaks[k], lam)  # type: ignore[assignment]
    return t_sync


def phase_overflow(dist: list[float], lims: tuple[list[float], ...],
                   move: int | None = None) -> InvalidInputError:
    """The overflow error of a phase-synchronised move: the path limit (in units of the
    longest move D) with the largest time scale, blamed on the joint that sets it."""
    big_d = max(dist)
    moving = [k for k in range(len(dist)) if dist[k] > 0.0]
    path = [min(lim[k] * (big_d / dist[k]) for k in moving) for lim in lims]
    p = val.overflow_error(big_d, path).argument
    li = val.LIMIT_NAMES.index(p)
    k = min(moving, key=lambda k: lims[li][k] * (big_d / dist[k]))
    return InvalidInputError(
        p, lims[li][k], "a limit large enough for the move (duration < 1.8e+308 s)", k,
        detail=("" if move is None else f"move {move}: ")
        + f"too small for a move of |q1 - q0| = {dist[k]:g} (the longest is {big_d:g}) "
        "under phase sync: the duration would overflow a float",
    )


def phase_sync(dist: list[float], vs: list[float], as_: list[float], js: list[float],
               ss: list[float], order: int
               ) -> tuple[float, tuple[Quad, ...], tuple[Quad, ...], tuple[str, ...]]:
    """One path profile for all joints, planned in units of the longest move D.

    Joint k moves d_k p(t) / D, so it needs path limits lim_k D / d_k; the path runs under
    the smallest. (Normalising by D rather than to a unit path keeps every ratio in
    [lim_k, inf]: no overflow to a NaN or underflow to 0 for very short or very long moves.)

    Returns:
        ``(duration, phases, peaks, cases)`` per joint, as executed.

    Raises:
        InvalidInputError: The path's duration overflows (:func:`phase_overflow`).
    """
    n = len(dist)
    big_d = max(dist)
    if big_d == 0.0:
        return 0.0, (ZERO4,) * n, (ZERO4,) * n, ("zero",) * n
    moving = [k for k in range(n) if dist[k] > 0.0]
    ratio = [big_d / dist[k] for k in moving]  # >= 1, inf for a vanishing move
    vp = min(vs[k] * r for k, r in zip(moving, ratio, strict=True))
    ap = min(as_[k] * r for k, r in zip(moving, ratio, strict=True))
    jp = min(js[k] * r for k, r in zip(moving, ratio, strict=True))
    sp = min(ss[k] * r for k, r in zip(moving, ratio, strict=True))
    ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(big_d, vp, ap, jp, sp)
    ph = (ts, tj, ta, tv)
    t_path = phase_duration(*ph)
    if not math.isfinite(t_path):
        raise phase_overflow(dist, (vs, as_, js, ss))
    case = CASE_OF[fj, fa, fv]
    sm = sp if order == 4 else math.inf
    peaks = []
    for k in range(n):
        f = dist[k] / big_d
        peaks.append((vm * f, am * f, jm * f, sm * f) if f > 0.0 else ZERO4)
    phases = tuple(ph if dist[k] > 0.0 else ZERO4 for k in range(n))
    cases = tuple(case if dist[k] > 0.0 else "zero" for k in range(n))
    return t_path, phases, tuple(peaks), cases
