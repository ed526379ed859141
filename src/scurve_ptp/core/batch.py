"""Batch planning: N moves of n joints, vectorised over the moves.

numpy works on all moves at once, in blocks of :data:`scurve_ptp.core.rest_to_rest.CHUNK` moves (so
that temporaries stay in cache); the Python loops run over joints and blocks, never over
single moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, overload

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from .joints import JointTrajectory
from .profile import case_name, phase_duration, stretch
from .rest_to_rest import CHUNK, cascade_array, cascade_rows_into, regime_table
from .sync import phase_overflow


@dataclass(frozen=True)
class BatchPlan:
    """N synchronised moves of n joints, planned together.

    Attributes:
        q0: Start positions, shape (N, n) [u].
        q1: Goal positions, shape (N, n) [u].
        order: 4 or 3.
        sync: ``"time"``, ``"phase"`` or ``"none"``.
        duration: Per-move duration, shape (N,) [s].
        phases: Per-move, per-joint ``(Ts, Tj, Ta, Tv)`` as executed, shape (N, n, 4) [s]
            (like ``peaks`` and ``reached``, a transposed view of joint-major planes: use
            ``np.ascontiguousarray`` where a C-ordered array matters).
        peaks: Reached ``(|v|, |a|, |j|, |s|)`` as executed, shape (N, n, 4).
        reached: Whether the jerk, acceleration and velocity limits shape each joint's own
            time-optimal profile before the synchronising stretch (its case, see
            :attr:`scurve_ptp.JointTrajectory.cases`), shape (N, n, 3) of bool.
    """

    q0: np.ndarray
    q1: np.ndarray
    order: int
    sync: str
    duration: np.ndarray
    phases: np.ndarray
    peaks: np.ndarray
    reached: np.ndarray

    def __len__(self) -> int:
        return int(self.duration.shape[0])

    @overload
    def __getitem__(self, i: int) -> JointTrajectory: ...

    @overload
    def __getitem__(self, i: slice) -> list[JointTrajectory]: ...

    def __getitem__(self, i: int | slice) -> JointTrajectory | list[JointTrajectory]:
        """The :class:`JointTrajectory` of move ``i`` (as :func:`plan_joints` gives it).

        A slice gives a list of them (``plan[10:20]``).

        Raises:
            TypeError: ``i`` is neither an integer nor a slice (a bool is not a move index).
            IndexError: ``i`` is out of range.
        """
        n_moves = len(self)
        if isinstance(i, slice):
            return [self._move(k) for k in range(*i.indices(n_moves))]
        if not isinstance(i, int | np.integer) or isinstance(i, bool | np.bool_):
            raise TypeError(f"move index must be an int or a slice, not {type(i).__name__}")
        if not -n_moves <= i < n_moves:
            raise IndexError(f"move index {int(i)} out of range for {n_moves} moves")
        return self._move(int(i))

    def _move(self, i: int) -> JointTrajectory:
        q0, q1 = self.q0[i].tolist(), self.q1[i].tolist()
        cases = tuple(
            "zero" if a == b else case_name(*map(bool, r))
            for a, b, r in zip(q0, q1, self.reached[i], strict=True)
        )
        return JointTrajectory(
            tuple(q0), tuple(q1), self.order, self.sync, float(self.duration[i]),
            self.phases[i], self.peaks[i], cases,
        )


def plan_joints_batch(Q0: Any, Q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                      sync: str = "time", *, v0: Any = 0, a0: Any = 0, j0: Any = 0,
                      v1: Any = 0, a1: Any = 0, duration: Any = None) -> BatchPlan:
    """Plan N rest-to-rest moves of n joints at once (vectorised; no Python loop over moves).

    Same semantics as :func:`scurve_ptp.plan_joints`, applied row by row; ``result[i]`` is
    the trajectory ``plan_joints(Q0[i], Q1[i], ...)`` gives.

    Args:
        Q0: Start positions, shape (N, n) [u].
        Q1: Goal positions, shape (N, n) [u].
        vmax: Velocity limits [u/s], scalar or n values (shared by all moves).
        amax: Acceleration limits [u/s²].
        jmax: Jerk limits [u/s³].
        smax: Snap limits [u/s⁴], or ``None`` for the 3rd-order profile.
        sync: ``"time"``, ``"phase"`` or ``"none"``.
        v0, a0, j0, v1, a1, duration: As :func:`scurve_ptp.plan_joints`, but only their
            rest-to-rest values (zero, ``None``) are accepted for now.

    Raises:
        InvalidInputError: As :func:`scurve_ptp.plan_joints`; a non-zero boundary state or a
            duration (state-to-state batches are not supported yet).
    """
    _rest_to_rest_only(v0=v0, a0=a0, j0=j0, v1=v1, a1=a1, duration=duration)
    p0 = val.matrix("Q0", Q0)
    n_moves, n = p0.shape
    check_batch_size(n_moves, n)
    p1 = val.matrix("Q1", Q1, p0.shape)
    v = val.limit_array("vmax", vmax, n)
    a = val.limit_array("amax", amax, n)
    j = val.limit_array("jmax", jmax, n)
    order = 3 if smax is None else 4
    s = np.full(n, np.inf) if smax is None else val.limit_array("smax", smax, n)
    mode = val.sync_mode(sync)
    # Joint-major planes (k, n, N), filled block by block of CHUNK moves: every temporary
    # stays small; the loops run over blocks and joints, never over single moves.
    ph = np.empty((4, n, n_moves))
    pk = np.empty((4, n, n_moves))
    reached = np.empty((3, n, n_moves), dtype=bool)
    duration = np.empty(n_moves)
    consts = regime_table(v, a, j, s)
    for c0 in range(0, n_moves, CHUNK):
        sl = slice(c0, c0 + CHUNK)
        with np.errstate(over="ignore"):  # an overflowing difference is reported just below
            dist = np.abs(p1[sl].T - p0[sl].T)
        if not np.isfinite(dist).all():
            k, i = (int(x) for x in np.argwhere(~np.isfinite(dist))[0])
            raise InvalidInputError("Q1", float(p1[c0 + i, k]),
                                    "|Q1 - Q0| < inf (the move overflows a float)", k,
                                    detail=f"move {c0 + i}")
        ph_c, pk_c, fl_c = ph[:, :, sl], pk[:, :, sl], reached[:, :, sl]
        if mode == "phase":
            duration[sl] = _phase_block(dist, v, a, j, s, order, p1[sl], c0, ph_c, pk_c, fl_c)
            continue
        cascade_rows_into(dist, consts, ph_c, pk_c, fl_c)
        dur_k = phase_duration(*ph_c)
        _check_finite(dur_k, dist, (v, a, j, s), c0, phase=False)
        dur = dur_k.max(axis=0)
        duration[sl] = dur
        if mode == "time":
            # Algorithm 1: stretch joint k by lam = T_sync / T_k (peaks scale by lam^-1..-4)
            lam = np.divide(dur, dur_k, out=np.ones_like(dur_k), where=dur_k > 0.0)
            ph_c *= lam
            with np.errstate(invalid="ignore"):  # inf snap (3rd order) stays inf
                pk_c[...] = stretch(pk_c, lam)
    # (k, n, N) planes -> (N, n, k) arrays as documented (transposed views, no copy);
    # the plan is frozen: its arrays are read-only, the positions are our own copies
    arrays = (p0.copy(), p1.copy(), duration, ph.transpose(2, 1, 0), pk.transpose(2, 1, 0),
              reached.transpose(2, 1, 0))
    for arr in arrays:
        arr.flags.writeable = False
    q0c, q1c, dur, phases, peaks, flags = arrays
    return BatchPlan(q0c, q1c, order, mode, dur, phases, peaks, flags)


def _rest_to_rest_only(**boundary: Any) -> None:
    """The batch path plans rest-to-rest moves only: any other boundary is a typed error."""
    for name, value in boundary.items():
        if value is None:
            continue
        arr = val.configuration_values(name, value)
        if name == "duration" or np.any(arr != 0.0):
            raise InvalidInputError(
                name, "given", "0 (the batch path plans rest-to-rest moves only)",
                detail="state-to-state batches are not supported yet: call plan_joints per "
                "move with v0, a0, j0, v1, a1, duration")


MAX_BATCH_ELEMENTS = 5 * 10**7
"""Most moves x joints :func:`plan_joints_batch` plans in one call: its outputs take about
83 bytes per move and joint (phases, peaks, flags, positions), so at most ~4.2 GB."""

_BYTES_PER_ELEMENT = 83


def check_batch_size(n_moves: int, n: int) -> None:
    """Refuse a batch whose outputs would exceed :data:`MAX_BATCH_ELEMENTS`, up front.

    Raises:
        InvalidInputError: Naming ``Q0``, with the estimate and the largest batch accepted.
    """
    if n_moves * n <= MAX_BATCH_ELEMENTS:
        return
    raise InvalidInputError(
        "Q0", f"{n_moves} moves x {n} joints",
        f"at most {MAX_BATCH_ELEMENTS // n} moves of {n} joints per call (split the batch)",
        detail=f"the plan would take about {n_moves * n * _BYTES_PER_ELEMENT / 1e9:.3g} GB; "
        f"the cap is {MAX_BATCH_ELEMENTS:.0e} moves x joints")


def _phase_block(dist: np.ndarray, v: np.ndarray, a: np.ndarray, j: np.ndarray,
                 s: np.ndarray, order: int, p1: np.ndarray, c0: int, ph: np.ndarray,
                 pk: np.ndarray, fl: np.ndarray) -> np.ndarray:
    """Phase sync of a block of moves (dist (n, C)): as plan_joints, one path profile per
    move in units of its longest move D. Fills the (k, n, C) planes, returns durations."""
    moving = dist > 0.0
    big_d = dist.max(axis=0)
    any_moving = big_d > 0.0
    safe_d = np.where(any_moving, big_d, 1.0)
    with np.errstate(divide="ignore", over="ignore"):
        ratio = np.where(moving, big_d / np.where(moving, dist, 1.0), np.inf)  # >= 1
        lims = [np.min(lim[:, None] * ratio, axis=0) for lim in (v, a, j, s)]
    # moves with no moving joint: any finite limits; their duration is set to 0 below
    lims = [np.where(any_moving | (k == 3), x, 1.0) for k, x in enumerate(lims)]
    res = cascade_array(safe_d, *lims)
    ts, tj, ta, tv, jm, am, vm = (np.asarray(x) for x in res[:7])
    duration = np.where(any_moving, phase_duration(ts, tj, ta, tv), 0.0)
    _check_finite(duration[None, :], dist, (v, a, j, s), c0, phase=True)
    sm = lims[3] if order == 4 else np.full(big_d.shape, np.inf)
    frac = dist / safe_d  # joint k moves frac_k of the path
    ph[...] = np.where(moving, np.stack([ts, tj, ta, tv])[:, None, :], 0.0)
    with np.errstate(invalid="ignore"):  # inf snap (3rd order) times a zero distance
        pk[...] = np.where(moving, np.stack([vm, am, jm, sm])[:, None, :] * frac, 0.0)
    fl[...] = moving & np.stack(res[7:])[:, None, :]
    return duration


def _check_finite(dur: np.ndarray, dist: np.ndarray, lims: tuple[np.ndarray, ...], c0: int,
                  phase: bool) -> None:
    """Raise if a duration (planes (n or 1, C) of the block starting at move c0) overflowed
    (e.g. |d|/a > 1e308), naming the limit that makes the move too long and the move."""
    bad = ~np.isfinite(dur)
    if bad.any():
        k, i = (int(x) for x in np.argwhere(bad)[0])
        if phase:
            raise phase_overflow(dist[:, i].tolist(), tuple(x.tolist() for x in lims),
                                  move=c0 + i)
        raise val.overflow_error(float(dist[k, i]), [float(x[k]) for x in lims], k,
                                 move=c0 + i)
