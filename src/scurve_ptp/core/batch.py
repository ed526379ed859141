"""Batch planning: N moves of n joints, vectorised over the moves.

Rest-to-rest moves: numpy works on all moves at once, in blocks of
:data:`scurve_ptp.core.rest_to_rest.CHUNK` moves (so that temporaries stay in cache); the Python
loops run over joints and blocks, never over single moves. State-to-state moves (boundary states
or a given duration) are planned one by one by :func:`~.state_to_state.plan_joints_state`, as
:func:`~scurve_ptp.plan_joints` plans them: a Python loop over those moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, overload

import numpy as np

from .. import _validate as val
from ..errors import BlockedDurationError, InvalidInputError
from .joints import JointTrajectory
from .profile import case_name, phase_duration, stretch
from .rest_to_rest import CHUNK, cascade_array, cascade_rows_into, regime_table
from .state_to_state import StateTrajectory, plan_joints_state
from .synchronize import phase_overflow


@dataclass(frozen=True)
class BatchPlan:
    """N moves of n joints, planned together.

    Attributes:
        q0: Start positions, shape (N, n) [u].
        q1: Goal positions, shape (N, n) [u].
        order: 4 or 3.
        sync: ``"time"``, ``"phase"`` or ``"none"`` (as asked; a state-to-state move's own
            ``result[i].sync`` says what it got, e.g. ``"time (phase not possible)"``).
        duration: Per-move duration, shape (N,) [s].
        phases: Per-move, per-joint ``(Ts, Tj, Ta, Tv)`` as executed, shape (N, n, 4) [s]
            (like ``peaks`` and ``reached``, a transposed view of joint-major planes: use
            ``np.ascontiguousarray`` where a C-ordered array matters). NaN for the
            state-to-state moves (see :attr:`state_to_state`): their profiles are knots, not
            these four phase times.
        peaks: Reached ``(|v|, |a|, |j|, |s|)`` as executed, shape (N, n, 4) (a
            state-to-state move: the maxima of its profile up to its end, including a brake
            pre-phase; ``|s|`` is inf for a 3rd-order joint whose jerk steps, as for
            rest-to-rest moves).
        reached: Whether the jerk, acceleration and velocity limits shape each joint's own
            time-optimal profile before the synchronising stretch (its case, see
            :attr:`scurve_ptp.JointTrajectory.cases`), shape (N, n, 3) of bool; False for
            the state-to-state moves (they have no case: see ``result[i].axes[k].kind``).
    """

    q0: np.ndarray
    q1: np.ndarray
    order: int
    sync: str
    duration: np.ndarray
    phases: np.ndarray
    peaks: np.ndarray
    reached: np.ndarray
    # per move its StateTrajectory, None for a rest-to-rest move; None: all rest to rest
    _states: tuple[StateTrajectory | None, ...] | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.duration.shape[0])

    @property
    def state_to_state(self) -> np.ndarray:
        """Per move, whether it was planned state to state (``result[i]`` is then a
        :class:`~scurve_ptp.StateTrajectory`), shape (N,) of bool."""
        if self._states is None:
            return np.zeros(len(self), dtype=bool)
        return np.array([tr is not None for tr in self._states], dtype=bool)

    @overload
    def __getitem__(self, i: int) -> StateTrajectory: ...

    @overload
    def __getitem__(self, i: slice) -> list[StateTrajectory]: ...

    def __getitem__(self, i: int | slice) -> StateTrajectory | list[StateTrajectory]:
        """The trajectory of move ``i``, as :func:`plan_joints` gives it: a
        :class:`JointTrajectory` (rest to rest) or a
        :class:`~scurve_ptp.StateTrajectory` (boundary states or a duration).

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

    def _move(self, i: int) -> StateTrajectory:
        if self._states is not None:
            state = self._states[i]
            if state is not None:
                return state
        q0, q1 = self.q0[i].tolist(), self.q1[i].tolist()
        cases = tuple(
            "zero" if a == b else case_name(*map(bool, r))
            for a, b, r in zip(q0, q1, self.reached[i], strict=True)
        )
        return JointTrajectory(
            tuple(q0), tuple(q1), self.order, self.sync, float(self.duration[i]),
            self.phases[i], self.peaks[i], cases,
        )


_Z = 0  # the default of the boundary keywords: ``x is _Z`` is the fast rest-to-rest test
_BOUNDARY_NAMES = ("v0", "a0", "j0", "v1", "a1")


def plan_joints_batch(Q0: Any, Q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                      sync: str = "time", *, v0: Any = _Z, a0: Any = _Z, j0: Any = _Z,
                      v1: Any = _Z, a1: Any = _Z, duration: Any = None) -> BatchPlan:
    """Plan N moves of n joints at once: rest to rest, or between any states.

    Same semantics as :func:`scurve_ptp.plan_joints`, applied row by row; ``result[i]`` is
    the trajectory ``plan_joints(Q0[i], Q1[i], ..., v0=v0[i], ..., duration=duration[i])``
    gives (a :class:`JointTrajectory` or a :class:`~scurve_ptp.StateTrajectory`).

    Rest-to-rest moves (every boundary value of the move zero, ``j0`` ignored for 3rd order,
    and no ``duration``) are planned vectorised, with no Python loop over moves. The other
    moves are planned one by one by the state-to-state planner (a Python loop, ~1.5 ms per
    6-joint move for 3rd order, much more for 4th order); a batch may mix both.

    Args:
        Q0: Start positions, shape (N, n) [u].
        Q1: Goal positions, shape (N, n) [u].
        vmax: Velocity limits [u/s], scalar or n values (shared by all moves).
        amax: Acceleration limits [u/s²].
        jmax: Jerk limits [u/s³].
        smax: Snap limits [u/s⁴], or ``None`` for the 3rd-order profile.
        sync: ``"time"``, ``"phase"`` or ``"none"``.
        v0, a0, j0, v1, a1: Boundary states (keywords, default rest), as
            :func:`scurve_ptp.plan_joints`: each a scalar (every move and joint), n values
            (per joint, shared by all moves; a 1-D array is always per joint) or an (N, n)
            array (per move and joint).
        duration: ``None``, a scalar (every move) or N values (per move) [s]: a given
            duration makes the move state to state, as in :func:`scurve_ptp.plan_joints`.

    Raises:
        InvalidInputError: As :func:`scurve_ptp.plan_joints` for a move (the message names
            the move, ``index`` the joint where there is one; the rest-to-rest moves are
            planned first, then the others in order, and the first error found is raised);
            a boundary array or ``duration`` of another shape (naming the shapes accepted),
            not real or not finite (naming the move and joint).
        BlockedDurationError: A move's ``duration`` is below a joint's minimum or inside one
            of its blocked intervals (as :func:`scurve_ptp.plan_joints`, naming the move).
    """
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
    boundary = (v0, a0, j0, v1, a1)
    if duration is None and all(x is _Z for x in boundary):
        return _frozen_plan(p0, p1, order, mode, *_plan_rest(p0, p1, v, a, j, s, order, mode))
    bnd = [_boundary_array(name, x, n_moves, n)
           for name, x in zip(_BOUNDARY_NAMES, boundary, strict=True)]
    if order == 3:
        bnd[2] = np.zeros((n_moves, n))  # the jerk may step at the start of a 3rd-order profile
    durs = _durations(duration, n_moves)
    if durs is None:
        state = np.zeros(n_moves, dtype=bool)
        for b in bnd:
            state |= np.any(b != 0.0, axis=1)
        if not state.any():
            return _frozen_plan(p0, p1, order, mode,
                                *_plan_rest(p0, p1, v, a, j, s, order, mode))
    else:
        state = np.ones(n_moves, dtype=bool)
    # rest-to-rest moves of the batch vectorised, then the others one by one
    dur = np.empty(n_moves)
    ph = np.full((4, n, n_moves), np.nan)
    pk = np.empty((4, n, n_moves))
    reached = np.zeros((3, n, n_moves), dtype=bool)
    rest = np.flatnonzero(~state)
    if rest.size:
        dur[rest], ph[:, :, rest], pk[:, :, rest], reached[:, :, rest] = _plan_rest(
            p0[rest], p1[rest], v, a, j, s, order, mode, moves=rest)
    lims = (v.tolist(), a.tolist(), j.tolist(), None if smax is None else s.tolist())
    states: list[StateTrajectory | None] = [None] * n_moves
    for i in np.flatnonzero(state).tolist():
        try:
            tr = plan_joints_state(p0[i].tolist(), p1[i].tolist(), *lims, mode,
                                   tuple(b[i].tolist() for b in bnd),
                                   None if durs is None else float(durs[i]))
        except InvalidInputError as e:
            raise _in_move(e, i) from None
        states[i] = tr
        dur[i] = tr.duration
        pk[:, :, i] = tr.peaks.T
    return _frozen_plan(p0, p1, order, mode, dur, ph, pk, reached, tuple(states))


def _plan_rest(p0: np.ndarray, p1: np.ndarray, v: np.ndarray, a: np.ndarray, j: np.ndarray,
               s: np.ndarray, order: int, mode: str, moves: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest moves (N, n), vectorised: (duration (N,), phases (4, n, N), peaks
    (4, n, N), reached (3, n, N)). ``moves``: the batch's index of each row (for errors)."""
    n_moves, n = p0.shape
    # Joint-major planes (k, n, N), filled block by block of CHUNK moves: every temporary
    # stays small; the loops run over blocks and joints, never over single moves.
    ph = np.empty((4, n, n_moves))
    pk = np.empty((4, n, n_moves))
    reached = np.empty((3, n, n_moves), dtype=bool)
    duration = np.empty(n_moves)
    try:
        consts = regime_table(v, a, j, s)
    except ZeroDivisionError:  # limits too far apart for the closed form's constants
        k = next(k for k in range(n) if _zero_division(v[k], a[k], j[k], s[k]))
        d = float(abs(p1[0, k] - p0[0, k])) or 1.0  # (the first move's, for the message)
        raise val.precision_error(d, [float(x[k]) for x in (v, a, j, s)], k) from None
    for c0 in range(0, n_moves, CHUNK):
        sl = slice(c0, c0 + CHUNK)
        with np.errstate(over="ignore"):  # an overflowing difference is reported just below
            dist = np.abs(p1[sl].T - p0[sl].T)
        if not np.isfinite(dist).all():
            k, i = (int(x) for x in np.argwhere(~np.isfinite(dist))[0])
            raise InvalidInputError("Q1", float(p1[c0 + i, k]),
                                    "|Q1 - Q0| < inf (the move overflows a float)", k,
                                    detail=f"move {_move_id(moves, c0 + i)}")
        ph_c, pk_c, fl_c = ph[:, :, sl], pk[:, :, sl], reached[:, :, sl]
        if mode == "phase":
            duration[sl] = _phase_block(dist, v, a, j, s, order, c0, moves, ph_c, pk_c, fl_c)
            continue
        cascade_rows_into(dist, consts, ph_c, pk_c, fl_c)
        dur_k = phase_duration(*ph_c)
        _check_finite(dur_k, dist, (v, a, j, s), c0, moves, phase=False)
        _check_precise(pk_c[0] * dur_k, dist, (v, a, j, s), c0, moves)
        dur = dur_k.max(axis=0)
        duration[sl] = dur
        if mode == "time":
            # Algorithm 1: stretch joint k by lam = T_sync / T_k (peaks scale by lam^-1..-4)
            lam = np.divide(dur, dur_k, out=np.ones_like(dur_k), where=dur_k > 0.0)
            ph_c *= lam
            with np.errstate(invalid="ignore"):  # inf snap (3rd order) stays inf
                pk_c[...] = stretch(pk_c, lam)
    return duration, ph, pk, reached


def _move_id(moves: np.ndarray | None, row: int) -> int:
    return row if moves is None else int(moves[row])


def _frozen_plan(p0: np.ndarray, p1: np.ndarray, order: int, mode: str, duration: np.ndarray,
                 ph: np.ndarray, pk: np.ndarray, reached: np.ndarray,
                 states: tuple[StateTrajectory | None, ...] | None = None) -> BatchPlan:
    """The BatchPlan of the (k, n, N) planes."""
    # (k, n, N) planes -> (N, n, k) arrays as documented (transposed views, no copy);
    # the plan is frozen: its arrays are read-only, the positions are our own copies
    arrays = (p0.copy(), p1.copy(), duration, ph.transpose(2, 1, 0), pk.transpose(2, 1, 0),
              reached.transpose(2, 1, 0))
    for arr in arrays:
        arr.flags.writeable = False
    q0c, q1c, dur, phases, peaks, flags = arrays
    return BatchPlan(q0c, q1c, order, mode, dur, phases, peaks, flags, states)


def _real_array(name: str, value: Any, shapes: str) -> np.ndarray:
    """``value`` as a float array; bools, text, complex numbers and masked arrays refused."""
    what = val.find_not_a_number(value)
    if what:
        raise InvalidInputError(name, value, f"real numbers: {shapes}", detail=f"not {what}")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, f"real numbers: {shapes}") from None


def _boundary_array(name: str, value: Any, n_moves: int, n: int) -> np.ndarray:
    """A boundary value as an (N, n) array (a read-only broadcast view): a scalar, n values
    (per joint) or (N, n) values (per move and joint), all finite."""
    shapes = (f"a scalar, {n} values (per joint) or an array of shape ({n_moves}, {n}) "
              "(per move and joint)")
    arr = _real_array(name, value, shapes)
    if arr.shape not in ((), (n,), (n_moves, n)):
        raise InvalidInputError(name, arr, shapes, detail=f"got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        if arr.ndim == 2:
            i, k = (int(x) for x in np.argwhere(bad)[0])
            raise InvalidInputError(name, float(arr[i, k]), "a finite real number", k,
                                    detail=f"move {i}")
        if arr.ndim == 1:
            k = int(np.flatnonzero(bad)[0])
            raise InvalidInputError(name, float(arr[k]), "a finite real number", k,
                                    detail="every move")
        raise InvalidInputError(name, float(arr), "a finite real number")
    return np.broadcast_to(arr, (n_moves, n))


def _durations(value: Any, n_moves: int) -> np.ndarray | None:
    """``duration``: ``None``, or a scalar or N finite values as an (N,) array."""
    if value is None:
        return None
    shapes = f"None, a scalar or {n_moves} values (per move) [s]"
    arr = _real_array("duration", value, shapes)
    if arr.shape not in ((), (n_moves,)):
        raise InvalidInputError("duration", arr, shapes, detail=f"got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.flatnonzero(bad.reshape(-1))[0])
        raise InvalidInputError("duration", float(arr.reshape(-1)[i]), "a finite real number",
                                detail=f"move {i}" if arr.ndim else "every move")
    return np.broadcast_to(arr, (n_moves,))


def _in_move(err: InvalidInputError, i: int) -> InvalidInputError:
    """The same error (same type, argument, value and index), its message naming move ``i``."""
    tag = f"move {i}"
    if isinstance(err, BlockedDurationError):
        new = BlockedDurationError(err.duration, err.t_min, err.blocked, err.interval,
                                   err.index)
        msg = str(new)
        head = f" is invalid; valid: {new.valid} ("
        at = msg.find(head)
        # its detail is fixed by the constructor: name the move in front of it
        new.args = (msg[:at + len(head)] + f"{tag}: " + msg[at + len(head):] if at >= 0
                    else f"{msg} ({tag})",)
        return new
    msg = str(err)
    head = f" is invalid; valid: {err.valid}"
    at = msg.find(head)
    rest = msg[at + len(head):] if at >= 0 else ""
    detail = rest[2:-1] if rest.startswith(" (") and rest.endswith(")") else None
    return InvalidInputError(err.argument, err.value, err.valid, err.index,
                             f"{tag}: {detail}" if detail else tag, what=err.what)


MAX_BATCH_ELEMENTS = 5 * 10**7
"""Most moves x joints :func:`plan_joints_batch` plans in one call: its outputs take about
83 bytes per move and joint (phases, peaks, flags, positions), so at most ~4.2 GB. A
state-to-state move also keeps its :class:`~scurve_ptp.StateTrajectory` (knots: about 2.4 kB
per move and joint), planned at about 0.25 ms per joint (3rd order)."""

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
                 s: np.ndarray, order: int, c0: int, moves: np.ndarray | None,
                 ph: np.ndarray, pk: np.ndarray, fl: np.ndarray) -> np.ndarray:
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
    _check_finite(duration[None, :], dist, (v, a, j, s), c0, moves, phase=True)
    with np.errstate(invalid="ignore"):
        bad = ~((vm * duration >= 0.5 * big_d)
                & (vm * duration <= 4.0 * big_d)) & (big_d >= 1e-290)
    if bad.any():  # the path's closed form lost double precision (see _check_precise)
        i = int(np.argmax(bad))
        raise val.precision_error(float(big_d[i]), [float(x[i]) for x in lims],
                                  names=("vmax", "amax", "jmax", "smax"),
                                  move=_move_id(moves, c0 + i))
    sm = lims[3] if order == 4 else np.full(big_d.shape, np.inf)
    frac = dist / safe_d  # joint k moves frac_k of the path
    ph[...] = np.where(moving, np.stack([ts, tj, ta, tv])[:, None, :], 0.0)
    with np.errstate(invalid="ignore"):  # inf snap (3rd order) times a zero distance
        pk[...] = np.where(moving, np.stack([vm, am, jm, sm])[:, None, :] * frac, 0.0)
    fl[...] = moving & np.stack(res[7:])[:, None, :]
    return duration


def _zero_division(*lims: float) -> bool:
    """Whether the closed form's constants of these limits divide by zero."""
    try:
        regime_table(*(np.array([x]) for x in lims))
    except ZeroDivisionError:
        return True
    return False


def _check_precise(vt: np.ndarray, dist: np.ndarray, lims: tuple[np.ndarray, ...], c0: int,
                   moves: np.ndarray | None) -> None:
    """Raise where a joint's closed form lost double precision at extreme limits: its peak
    velocity times its duration ``vt`` far outside [d, 2 d], beyond [0.5, 4] d (see
    :func:`~.rest_to_rest.consistent`; moves shorter than 1e-290 not judged)."""
    with np.errstate(invalid="ignore"):
        bad = ~((vt >= 0.5 * dist) & (vt <= 4.0 * dist)) \
            & (dist >= 1e-290)
    if bad.any():
        k, i = (int(x) for x in np.argwhere(bad)[0])
        raise val.precision_error(float(dist[k, i]), [float(x[k]) for x in lims], k,
                                  move=_move_id(moves, c0 + i))


def _check_finite(dur: np.ndarray, dist: np.ndarray, lims: tuple[np.ndarray, ...], c0: int,
                  moves: np.ndarray | None, phase: bool) -> None:
    """Raise if a duration (planes (n or 1, C) of the block starting at row c0) overflowed
    (e.g. |d|/a > 1e308), naming the limit that makes the move too long and the move (the
    batch's index of the row: ``moves[row]``, or the row)."""
    bad = ~np.isfinite(dur)
    if bad.any():
        k, i = (int(x) for x in np.argwhere(bad)[0])
        if phase:
            raise phase_overflow(dist[:, i].tolist(), tuple(x.tolist() for x in lims),
                                  move=_move_id(moves, c0 + i))
        raise val.overflow_error(float(dist[k, i]), [float(x[k]) for x in lims], k,
                                 move=_move_id(moves, c0 + i))
