"""The result of a plan of one joint (numpy only): :class:`StateProfile` (knots with their full
state), and its subclass :class:`AxisProfile` (a rest-to-rest plan: the paper's closed form)."""

from __future__ import annotations

import math
import struct
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from .. import _validate as val
from ..errors import InvalidInputError
from .profile import (
    Frozen,
    Peaks,
    Phases,
    evaluate_table,
    phase_duration,
    piecewise_table,
    segment_table,
    state_of,
    stretch,
)

__all__ = ["AxisProfile", "StateProfile", "knot_peaks", "knot_precision_error", "knot_time_limit"]

_PACKERS: dict[int, Callable[..., bytes]] = {}  # knots -> packer of a from_rows table


class StateProfile(Frozen):
    """The profile of one joint, stored as knots with their full state (frozen): what
    :func:`scurve_ptp.plan_axis` always returns. A rest-to-rest plan is its subclass
    :class:`AxisProfile`, which adds the paper's closed form (``phases``, ``peaks``, ``case``);
    here those are ``None`` (``case`` is :attr:`kind`).

    Attributes:
        t: Knot times ``t[0..K]`` [s], ``t[0] = 0``, ``t[K] = duration``.
        q, v, a, j: The full state at every knot (order 3: ``j[k]`` is the jerk of the
            segment that starts at knot k; order 4: the jerk at the knot); ``j[K] = 0``.
        u: The constant highest derivative of each segment ``u[0..K-1]`` (jerk for order 3,
            snap for order 4).
        order: 3 (jerk-limited) or 4 (snap-limited).
        n_brake: The first ``n_brake`` segments are the braking pre-phase (a start state
            outside the limits brought back); :attr:`brake_duration` is its length.
        limits: The limits ``(vmax, amax, jmax[, smax])`` it was planned under.
        kind: Profile family, e.g. ``"UDDU/ACC0_VEL"``, ``"cruise"``, ``"ramped-3rd-order"``.
        direction: Sign of the first jerk of a step-1 profile (+1 / -1), 0 otherwise.

    After a brake pre-phase the velocity may still be outside its limit (as in Ruckig); from
    there on it only shrinks in magnitude until it is inside, and the limits hold after that.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    u: np.ndarray
    order: int
    n_brake: int
    limits: tuple[float, ...]
    kind: str
    direction: int

    def __init__(self, t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                 j: np.ndarray, u: np.ndarray, order: int = 3, n_brake: int = 0,
                 limits: tuple[float, ...] = (), kind: str = "", direction: int = 0) -> None:
        for x in (t, q, v, a, j, u):
            x.flags.writeable = False
        self.set_fields(t=t, q=q, v=v, a=a, j=j, u=u, order=order, n_brake=n_brake,
                        limits=limits, kind=kind, direction=direction)

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(duration={self.duration!r}, order={self.order}, "
                f"kind={self.kind!r}, knots={len(self.t)}, n_brake={self.n_brake})")

    @classmethod
    def from_rows(cls, rows: list[float], n: int, order: int, n_brake: int,
                  limits: tuple[float, ...], kind: str, direction: int) -> StateProfile:
        """The profile of ``n`` segments from its knot table written row after row: t, q, v,
        a, j (``n + 1`` floats each, ``j[n] = 0``); ``u`` is ``j[:n]`` (order 3) — the
        solvers' constructor: one read-only array whose slices are the fields, the same
        profile as the keyword form."""
        m = n + 1
        pack = _PACKERS.get(m)
        if pack is None:
            pack = _PACKERS[m] = struct.Struct(f"{5 * m}d").pack
        f = np.frombuffer(pack(*rows))  # (float64 over immutable bytes: read-only)
        m2 = m + m
        m3 = m2 + m
        m4 = m3 + m
        self = object.__new__(cls)
        object.__setattr__(self, "__dict__", {
            "t": f[:m], "q": f[m:m2], "v": f[m2:m3], "a": f[m3:m4], "j": f[m4:],
            "u": f[m4:m4 + n], "order": order, "n_brake": n_brake, "limits": limits,
            "kind": kind, "direction": direction})
        return self

    @cached_property
    def phases(self) -> None:
        """The paper's phase times: only a rest-to-rest :class:`AxisProfile` has them."""
        return None

    @cached_property
    def case(self) -> str:
        """The profile family (:attr:`kind`; an :class:`AxisProfile`: the paper's case)."""
        return self.kind

    @cached_property
    def q0(self) -> float:
        """Start position [u]."""
        return float(self.q[0])

    @cached_property
    def q1(self) -> float:
        """Target position [u]."""
        return float(self.q[-1])

    @property
    def duration(self) -> float:
        """Time at which the target state is reached [s]."""
        return float(self.t[-1])

    @property
    def knots(self) -> np.ndarray:
        """Segment boundary times [s] (where the highest derivative may jump)."""
        return self.t.copy()

    @property
    def brake_duration(self) -> float:
        """Length of the braking pre-phase [s] (0 without one)."""
        return float(self.t[self.n_brake])

    @property
    def is_brake(self) -> np.ndarray:
        """Boolean per segment: True for the braking pre-phase."""
        m = np.zeros(len(self.u), dtype=bool)
        m[: self.n_brake] = True
        return m

    @property
    def start(self) -> tuple[float, ...]:
        """The start state ``(q0, v0, a0)`` (order 3) or ``(q0, v0, a0, j0)`` (order 4)."""
        k = 4 if self.order == 4 else 3
        return tuple(float(x[0]) for x in (self.q, self.v, self.a, self.j)[:k])

    @property
    def target(self) -> tuple[float, float, float]:
        """The target state ``(q1, v1, a1)`` (the target jerk is 0)."""
        return float(self.q[-1]), float(self.v[-1]), float(self.a[-1])

    def evaluate(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration, jerk and snap at times ``t`` [s].

        Exact piecewise polynomials from the knot before each time, in the time relative to
        that knot. For ``t < 0`` the start state (jerk 0 for order 3, ``j0`` for order 4;
        snap 0), for ``t >= duration`` exactly the target state held (jerk and snap 0). Each
        output has the shape of ``t`` (a scalar gives 0-d arrays). Order 3 has snap 0.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        tt = val.times("t", t)
        q, v, a, jj, s = self._evaluate(tt.reshape(-1))
        shape = tt.shape
        return (
            q.reshape(shape),
            v.reshape(shape),
            a.reshape(shape),
            jj.reshape(shape),
            s.reshape(shape),
        )

    def _evaluate(self, tt: np.ndarray) -> tuple[np.ndarray, ...]:
        kk = len(self.u)
        if kk == 0:
            z = np.zeros_like(tt)
            j0 = self.j[0] if self.order == 4 else 0.0
            return z + self.q[0], z + self.v[0], z + self.a[0], z + j0, z
        k = np.searchsorted(self.t, tt, side="right") - 1
        np.clip(k, 0, kk - 1, out=k)
        tau = np.clip(tt - self.t[k], 0.0, self.t[k + 1] - self.t[k])
        uk = self.u[k]
        ak = self.a[k]
        vk = self.v[k]
        if self.order == 4:
            jk = self.j[k]
            q = self.q[k] + tau * (vk + tau * (ak * 0.5 + tau * (jk / 6.0 + tau * uk / 24.0)))
            v = vk + tau * (ak + tau * (jk * 0.5 + tau * uk / 6.0))
            a = ak + tau * (jk + tau * uk * 0.5)
            jj = jk + tau * uk
            s = uk.copy()
        else:
            q = self.q[k] + tau * (vk + tau * (ak * 0.5 + tau * uk / 6.0))
            v = vk + tau * (ak + tau * uk * 0.5)
            a = ak + tau * uk
            jj = uk.copy()
            s = np.zeros_like(tau)
        end = tt >= self.t[-1]
        if end.any():
            q[end], v[end], a[end] = self.q[-1], self.v[-1], self.a[-1]
            jj[end] = 0.0
            s[end] = 0.0
        before = tt < 0.0
        if before.any():
            jj[before] = self.j[0] if self.order == 4 else 0.0
            s[before] = 0.0
        return q, v, a, jj, s

    def state(self, t: Any) -> tuple[Any, Any, Any, Any]:
        """``(q, v, a, j)`` at ``t`` [s] — a state to re-plan from (``plan_axis(q, q1, ...,
        v0=v, a0=a, j0=j)``). Floats for a scalar ``t``, else arrays shaped like ``t``. For
        order 3 ``j`` is the jerk of the segment that starts at ``t``.

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        return state_of(self.evaluate(t))

    @cached_property
    def peaks(self) -> tuple[float, float, float, float]:
        """Reached ``(|v|, |a|, |j|, |s|)``: at every knot and every interior extremum of v
        (and of a, order 4); the snap of order 3 is inf where the jerk steps, else 0."""
        return knot_peaks(self)


KNOT_REL = 1e-9  # the limits' stated tolerance, relative
_EPS = 2.220446049250313e-16


def knot_time_limit(order: int, limits: Sequence[float]) -> float:
    """The longest duration [s] whose knots' absolute times keep the profile within 1e-9 of
    its limits (see :func:`knot_precision_error`); inf without the limits."""
    if len(limits) < 3:
        return math.inf
    hi, lo = (limits[3], limits[2]) if order == 4 else (limits[2], limits[1])
    return KNOT_REL * lo / (hi * _EPS)


def knot_precision_error(order: int, limits: Sequence[float], T: float, given: bool,
                         index: int | None = None) -> InvalidInputError | None:
    """The typed error for a profile of duration ``T`` too long for its knots' absolute
    times, or None.

    A knot time t carries a rounding of up to t x 2.2e-16 s; the highest derivative (snap,
    order 3: jerk) turns it into an error of the next one at the end of a segment (a jump of
    the jerk, order 3: the acceleration). Where that can exceed 1e-9 of its limit (smax T eps
    > 1e-9 jmax; order 3: jmax T eps > 1e-9 amax) the profile is refused rather than returned
    with the jump: ``duration`` is named where it was given (the joint in the detail), else
    the limit of joint ``index``."""
    t_max = knot_time_limit(order, limits)
    if not T > t_max:
        return None
    hi = limits[3] if order == 4 else limits[2]
    name = "smax" if order == 4 else "jmax"
    detail = (f"too long for double precision: knots at absolute times up to {T:.6g} s round "
              f"by up to T x 2.2e-16 s, which {name} turns into a jump of the "
              + ("jerk" if order == 4 else "acceleration") + " above 1e-9 of its limit")
    if given:
        joint = "" if index is None else f"joint {index}: "
        return InvalidInputError("duration", T, f"a duration <= {t_max:.6g} s at these limits",
                                 detail=joint + detail)
    return InvalidInputError(name, hi, f"{name} <= {hi * t_max / T:.6g} for this {T:.6g} s "
                             "profile", index, detail=detail)


def knot_peaks(p: StateProfile) -> tuple[float, float, float, float]:
    """``(|v|, |a|, |j|, |s|)`` reached by a knot profile (see :attr:`StateProfile.peaks`)."""
    t0, h, u = p.t[:-1], np.diff(p.t), p.u
    a0, j0 = p.a[:-1], p.j[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        if p.order == 3:  # a = a0 + u tau: v extremal at tau = -a0 / u
            taus = [-a0 / u]
        else:  # a = a0 + j0 tau + u tau^2 / 2, j = j0 + u tau
            root = np.sqrt(j0 * j0 - 2.0 * u * a0)
            taus = [-j0 / u, (-j0 + root) / u, (-j0 - root) / u,
                    np.where(u == 0.0, -a0 / j0, np.nan)]
    inner = [t0[m] + x[m] for x in taus for m in [(x > 0.0) & (x < h)]]
    _, vv, aa, jj, _ = StateProfile._evaluate(p, np.concatenate([p.t, *inner]))
    if p.order == 3:
        snap = np.inf if np.any(u != 0.0) else 0.0
    else:
        snap = float(np.max(np.abs(u))) if u.size else 0.0
    return (float(np.max(np.abs(vv))), float(np.max(np.abs(aa))), float(np.max(np.abs(jj))),
            snap)


@dataclass(frozen=True)
class AxisProfile(StateProfile):
    """A rest-to-rest S-curve of one joint (frozen; evaluate with :meth:`evaluate`): a
    :class:`StateProfile` (its knots with their full state, made on first use) that also has
    the paper's closed form — phase times, peaks and case.

    Attributes:
        q0: Start position [u].
        q1: Goal position [u].
        order: 4 for the 15-segment snap-limited profile, 3 for the 7-segment one.
        phases: ``(Ts, Tj, Ta, Tv)`` [s].
        peaks: Reached ``(|v|, |a|, |j|, |s|)``.
        case: Profile type, see :func:`case_name`.
        duration: ``8 Ts + 4 Tj + 2 Ta + Tv`` [s].
    """

    # (field(): no default, although StateProfile has these names as lazy properties)
    q0: float = field()  # type: ignore[assignment]
    q1: float = field()  # type: ignore[assignment]
    order: int = field()
    phases: Phases = field()  # type: ignore[assignment]
    peaks: Peaks = field()  # type: ignore[assignment]
    case: str = field()  # type: ignore[assignment]

    @cached_property
    def duration(self) -> float:  # type: ignore[override]
        """``8 Ts + 4 Tj + 2 Ta + Tv`` [s]."""
        return phase_duration(*self.phases)

    # -- the StateProfile view: knots with their full state -------------------------------
    n_brake = 0
    limits = ()  # (the peaks are the closed form's)

    @property
    def kind(self) -> str:  # type: ignore[override]
        """The case (:func:`~.profile.case_name`)."""
        return self.case

    @property
    def direction(self) -> int:  # type: ignore[override]
        """Sign of the move (of its first jerk / snap), 0 for a zero move."""
        return 0 if self.q1 == self.q0 else (1 if self.q1 > self.q0 else -1)

    @cached_property
    def _knot_state(self) -> tuple[np.ndarray, ...]:
        """``(t, q, v, a, j, u)`` of the StateProfile view (read-only; zero-length segments
        kept; order 3: ``u`` the jerk of each segment)."""
        knots, rows, snap = self._table
        q = np.append(rows[:, 0], self.q1)
        v = np.append(rows[:, 1], 0.0)
        a = np.append(rows[:, 2], 0.0)
        j = np.append(rows[:, 3], 0.0)
        u = snap.copy() if self.order == 4 else j[:-1].copy()
        t = knots.copy()
        t[-1] = self.duration  # (t[K] = duration, as every StateProfile's)
        out = (t, q, v, a, j, u)
        for x in out:
            x.flags.writeable = False
        return out

    t = property(lambda self: self._knot_state[0], doc="Knot times [s].")  # type: ignore
    q = property(lambda self: self._knot_state[1], doc="Position at every knot.")  # type: ignore
    v = property(lambda self: self._knot_state[2], doc="Velocity at every knot.")  # type: ignore
    a = property(lambda self: self._knot_state[3], doc="Acceleration at every knot.")  # type: ignore
    j = property(lambda self: self._knot_state[4], doc="Jerk at every knot.")  # type: ignore
    u = property(lambda self: self._knot_state[5],  # type: ignore
                 doc="Highest derivative of every segment (snap; order 3: jerk).")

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

    def _evaluate(self, tt: np.ndarray) -> tuple[np.ndarray, ...]:
        starts, coef = self._pw
        return evaluate_table(starts, coef, tt, self.duration)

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
