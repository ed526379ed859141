"""Synchronisation of n axes: the one time sync over the :class:`AxisSolver` contract, the
closed form's λ stretch, and phase synchronisation (numpy only).

**The contract.** An axis solver is one joint's planner between two states: the closed-form
rest-to-rest profile (:class:`~.axis.RestToRestSolver`), 3rd order
(:class:`~.order3.Axis3`) and 4th order (:class:`~.order4.Axis4`) satisfy it. It gives

* ``minimum()`` — the minimum duration [s] (solving the axis, once; ``solved`` tells);
* ``lower_bound()`` — a duration no profile is shorter than, without solving (cheap);
* ``blocked()`` — the blocked intervals ``[(lo, hi), ...]`` known once solved (exact for the
  closed form, none, and for 3rd order; the 4th order's gaps are found where ``at`` misses);
* ``at(T)`` — the profile of duration ``T``, or None where the axis does not reach it;

and, so that the time sync solves only the axes that can set or block the duration:
``estimate()`` and ``order_key()`` (which axis to solve first, and the order of the others,
largest first),
``can_matter(T)`` (an unsolved axis might set or block ``T``), ``quick_at(T)`` (an unsolved
axis's profile of duration ``T`` without solving, or None) and ``reach_points()`` (the
durations above the minimum where a reachable range begins).

**The time sync** (:func:`time_sync`) is the earliest common duration outside every axis's
blocked intervals, with every axis's profile of it: the axes that can set it are solved (the
largest ``estimate`` first, then in ``order_key`` order each that ``can_matter`` at the
largest minimum so far), the duration moved past the solved axes' blocked intervals, every
other axis's profile from ``quick_at`` (solved where that misses; where its minimum is larger
the duration grows to it and the profiles are made again — at most once an axis). Where a
solved axis misses the duration (a 4th-order gap): the candidate search over every axis
solved (:func:`candidate_search`: the largest minimum, then the reach points, at most
``max_candidates``).

For the closed form the earliest common duration is the slowest joint's, each joint's
profile its own stretched by λ = T / T_k (the paper's Algorithm 1: limits ``(v/λ, a/λ², j/λ³,
s/λ⁴)``); :func:`stretch_to_slowest` is that on per-joint lists (the scalar path of
:func:`scurve_ptp.plan_joints`, equal to :func:`time_sync` over
:class:`~.axis.RestToRestSolver`\\ s), the batch path (:mod:`.batch`) the same on arrays.
:func:`phase_sync` plans one path profile shared by every joint under the path limits
``min_k(lim_k D / d_k)`` (D the longest move): a straight line in joint space.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

from .. import _validate as val
from ..errors import BlockedDurationError, InvalidInputError
from .profile import CASE_OF, phase_duration, stretch
from .rest_to_rest import cascade_scalar, consistent

ZERO4 = (0.0, 0.0, 0.0, 0.0)
_PATH_NAMES = ("vmax", "amax", "jmax", "smax")  # (the path limits are the joints' scaled)
SYNC_CANDIDATES = 256  # durations the candidate search tries at most

Quad = tuple[float, float, float, float]


@runtime_checkable
class AxisSolver(Protocol):
    """One joint's planner as the time sync sees it (see the module's docstring)."""

    @property
    def solved(self) -> bool: ...

    def minimum(self) -> float: ...

    def lower_bound(self) -> float: ...

    def blocked(self) -> list[tuple[float, float]]: ...

    def at(self, T: float) -> Any: ...

    def estimate(self) -> float: ...

    def order_key(self) -> float: ...

    def can_matter(self, T: float) -> bool: ...

    def quick_at(self, T: float) -> Any: ...

    def reach_points(self) -> list[float]: ...


def indexed(err: InvalidInputError, k: int) -> InvalidInputError:
    """The same error naming joint ``k``."""
    if isinstance(err, BlockedDurationError):
        return BlockedDurationError(err.duration, err.t_min, err.blocked, err.interval, k)
    if err.index is not None:
        return err
    msg = str(err)
    head = f"valid: {err.valid}"
    rest = msg[msg.find(head) + len(head):] if head in msg else ""
    detail = rest[2:-1] if rest.startswith(" (") and rest.endswith(")") else None
    return InvalidInputError(err.argument, err.value, err.valid, k, detail)


def minimum_of(s: AxisSolver, k: int) -> float:
    """Axis ``k`` solved: its minimum, errors naming the joint."""
    try:
        return s.minimum()
    except InvalidInputError as e:
        raise indexed(e, k) from None


def _at(s: AxisSolver, T: float, k: int, quick: bool = False) -> Any:
    try:
        return s.quick_at(T) if quick else s.at(T)
    except InvalidInputError as e:
        raise indexed(e, k) from None


def earliest_outside(T: float, blocked: Sequence[Sequence[tuple[float, float]]],
                     minima: Sequence[float]) -> float:
    """The earliest duration >= T outside every interval of ``blocked`` (per axis, with the
    axes' minima): T itself, or the right end of an interval."""
    if not any(blocked):
        return T
    cands = list(minima) + [hi for b in blocked for _, hi in b]
    for t in sorted(cands):
        if t < T:
            continue
        if not any(t < m for m in minima) and not any(lo < t < hi for b in blocked
                                                         for lo, hi in b):
            return t
    raise AssertionError("no common duration")  # cannot happen: the largest right end is free


def time_sync(solvers: Sequence[AxisSolver],
              max_candidates: int = SYNC_CANDIDATES) -> tuple[float, list[Any]]:
    """The earliest common duration of every axis and their profiles of it: ``(T, profiles)``.

    Raises:
        InvalidInputError: An axis has no profile (naming the joint), or the candidate search
            finds no common duration among ``max_candidates``.
    """
    n = len(solvers)
    est = [s.estimate() for s in solvers]
    k0 = max(range(n), key=est.__getitem__)
    T = minimum_of(solvers[k0], k0)
    rest = [k for k in range(n) if k != k0]
    if len(rest) > 1:
        keys = [solvers[k].order_key() for k in rest]
        rest = [rest[i] for i in sorted(range(len(rest)), key=keys.__getitem__, reverse=True)]
    for k in rest:
        if solvers[k].can_matter(T):
            m = minimum_of(solvers[k], k)
            if m > T:
                T = m
    solved = [s for s in solvers if s.solved]
    T = earliest_outside(T, [s.blocked() for s in solved], [s.minimum() for s in solved])
    profs: list[Any] = [None] * n
    k = 0
    while k < n:
        s, p = solvers[k], None
        if not s.solved:
            p = _at(s, T, k, quick=True)
            if p is None:
                m = minimum_of(s, k)
                if m > T:
                    T, profs, k = m, [None] * n, 0
                    continue
        if p is None:
            p = _at(s, T, k)
            if p is None:  # a solved axis misses the duration: every axis, every candidate
                return candidate_search(solvers, max_candidates)
        profs[k] = p
        k += 1
    return T, profs


def candidate_search(solvers: Sequence[AxisSolver],
                     max_candidates: int = SYNC_CANDIDATES) -> tuple[float, list[Any]]:
    """Every axis solved; the earliest of the candidates (the largest minimum, then every
    axis's reach points above it, at most ``max_candidates``) that every axis reaches, tried
    axis by axis, the axis that failed last first: ``(T, profiles)``.

    Raises:
        InvalidInputError: None of the candidates is reached by every axis.
    """
    for k, s in enumerate(solvers):
        minimum_of(s, k)
    lower = max(s.minimum() for s in solvers)
    order = list(range(len(solvers)))
    pts = [lower]
    failed = 0
    for T in pts:
        profs: list[Any] = [None] * len(solvers)
        for i in list(order):
            profs[i] = _at(solvers[i], T, i)
            if profs[i] is None:
                failed = i
                order.remove(i)
                order.insert(0, i)
                break
        else:
            return T, profs
        if len(pts) == 1:
            pts += sorted({p for s in solvers for p in s.reach_points() if p > lower})
            del pts[max_candidates:]
    raise InvalidInputError(
        "sync", "time", "joints whose 4th-order plans reach a common duration", failed,
        f"no duration >= {lower!r} s that every joint's 4th-order planner reaches was found "
        f"among {len(pts)} candidates (joint {failed} last); sync='none' or a given "
        "duration may work")


def stretch_to_slowest(durations: list[float], phases: list[Quad], peaks: list[Quad]) -> float:
    """The closed form's time sync on per-joint lists: every joint stretched to the slowest
    one's duration, in place; returns ``T_sync``.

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
    try:
        ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(big_d, vp, ap, jp, sp)
    except ZeroDivisionError:
        raise val.precision_error(big_d, (vp, ap, jp, sp), names=_PATH_NAMES) from None
    ph = (ts, tj, ta, tv)
    t_path = phase_duration(*ph)
    if not math.isfinite(t_path):
        raise phase_overflow(dist, (vs, as_, js, ss))
    if not consistent(big_d, vm, t_path):
        raise val.precision_error(big_d, (vp, ap, jp, sp), names=_PATH_NAMES)
    case = CASE_OF[fj, fa, fv]
    sm = sp if order == 4 else math.inf
    peaks = []
    for k in range(n):
        f = dist[k] / big_d
        peaks.append((vm * f, am * f, jm * f, sm * f) if f > 0.0 else ZERO4)
    phases = tuple(ph if dist[k] > 0.0 else ZERO4 for k in range(n))
    cases = tuple(case if dist[k] > 0.0 else "zero" for k in range(n))
    return t_path, phases, tuple(peaks), cases
