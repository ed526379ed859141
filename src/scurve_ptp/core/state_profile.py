"""The result of a state-to-state plan of one joint: :class:`StateProfile` (numpy only)."""

from __future__ import annotations

import struct
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate as val
from .profile import state_of

__all__ = ["StateProfile"]

_PACKERS: dict[int, Callable[..., bytes]] = {}  # knots -> packer of a from_rows table


@dataclass(frozen=True, eq=False)
class StateProfile:
    """A state-to-state profile of one joint, stored as knots (frozen).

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
    order: int = 3
    n_brake: int = 0
    limits: tuple[float, ...] = ()
    kind: str = ""
    direction: int = 0

    def __post_init__(self) -> None:
        for name in ("t", "q", "v", "a", "j", "u"):
            getattr(self, name).flags.writeable = False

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

