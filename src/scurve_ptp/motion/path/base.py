"""The contract of a Cartesian path: :class:`Path`.

A path is the end-effector placement as a function of the path parameter ``u ∈ [0, 1]``:
position ``p(u)`` [m] and rotation ``R(u)``, with their u-derivatives as the twist per unit
``u`` in ``LOCAL_WORLD_ALIGNED`` axes, ``ξ(u) = (p'(u), ω(u))`` (``R' = [ω]× R``). The path
follower (:mod:`.follower`) solves ``J(q) q' = ξ(u)`` along it; the planners hold the TCP
limits through :meth:`Path.u_limits`; the check measures the distance of the TCP from it
(:meth:`Path.distance`). :class:`~.line.LinePath` (LIN) and :class:`~.arc.ArcPath` (CIRC) are
the two paths today; a new one (a spline, a blend) is a new module with one such class.
"""

from __future__ import annotations

import abc

import numpy as np

__all__ = ["MAX_NODES", "ZERO_MOVE", "Path"]

ZERO_MOVE = 1e-12  # a path shorter [m] or a turn smaller [rad] is none (rounding of FK)
MAX_NODES = 256  # finest degree of the joint path's series tried before a PathError


class Path(abc.ABC):
    """A TCP path over ``u ∈ [0, 1]``.

    Attributes (set by the subclass):
        kind: The motion's name in messages, e.g. ``"LIN"``.
        noun: What the path is called in messages, e.g. ``"line"``.
        length: Length of the position path [m] (0: the position stays).
        angle: Rotation angle of the orientation path [rad] (0: the orientation stays).
        moves: Whether the placement changes at all.
        max_nodes: The finest degree of the joint path's series the follower tries
            (:data:`MAX_NODES`; a longer path may allow more).
        split_hint: What to do when the fit may need more than ``max_nodes`` (added to the
            follower's error when every grid failed; ``""``: nothing to add).
    """

    kind: str
    noun: str
    length: float
    angle: float
    moves: bool
    max_nodes: int = MAX_NODES
    split_hint: str = ""

    @abc.abstractmethod
    def position(self, u: float) -> np.ndarray:
        """``p(u)`` [m], (3,)."""

    @abc.abstractmethod
    def rotation(self, u: float) -> np.ndarray:
        """``R(u)``, (3, 3)."""

    @abc.abstractmethod
    def twist(self, u: float) -> np.ndarray:
        """``ξ(u) = (p'(u), ω(u))`` (6,) [m, rad per unit u], world axes (LOCAL_WORLD_ALIGNED).

        The caller does not modify the returned array (a constant twist may be shared)."""

    @abc.abstractmethod
    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance [m] of each of ``points`` (N, 3) from the position path, (N,)."""

    def u_limits(self, tcp: tuple[float, ...], rot: tuple[float, ...], order: int
                 ) -> tuple[float, float, float, float | None]:
        """Limits ``(v, a, j, s)`` of ``u(t)``: per derivative ``min(tcp_k / L, rot_k / Θ)``
        (a zero length ``L`` or angle ``Θ`` imposes nothing; the path parameter is
        proportional to the arc length and to the rotation angle). The snap is ``None`` for
        order 3."""
        out = []
        for k in range(4):
            cands = []
            if self.length > 0.0:
                cands.append(tcp[k] / self.length)
            if self.angle > 0.0:
                cands.append(rot[k] / self.angle)
            out.append(min(cands) if cands else 1.0)
        return out[0], out[1], out[2], (out[3] if order == 4 else None)
