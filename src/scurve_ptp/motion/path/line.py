"""The straight line with slerp orientation (LIN): :class:`LinePath`.

.. math::

    p(u) = p_0 + u (p_1 - p_0), \\qquad R(u) = R_0 \\exp(u \\log(R_0^T R_1)),

with the constant twist per unit ``u`` ``ξ = (p1 − p0, R0 ω)``, ``ω = log3(R0ᵀ R1)``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .base import ZERO_MOVE, Path

__all__ = ["LinePath", "segment_distance"]


class LinePath(Path):
    """The straight line with slerp orientation between two placements."""

    kind = "LIN"
    noun = "line"

    def __init__(self, oM0: pin.SE3, oM1: pin.SE3) -> None:
        self.p0 = np.array(oM0.translation, dtype=float)
        self.dp = np.array(oM1.translation, dtype=float) - self.p0
        self.R0 = np.array(oM0.rotation, dtype=float)
        self.w = np.array(pin.log3(self.R0.T @ oM1.rotation), dtype=float)
        self.length = float(np.linalg.norm(self.dp))
        self.angle = float(np.linalg.norm(self.w))
        self.xi = np.concatenate([self.dp, self.R0 @ self.w])  # LWA twist per unit u
        if self.length <= ZERO_MOVE:  # rounding of equal positions: no translation
            self.length = 0.0
        if self.angle <= ZERO_MOVE:
            self.angle = 0.0
        self.moves = self.length > 0.0 or self.angle > 0.0

    def position(self, u: float) -> np.ndarray:
        return self.p0 + u * self.dp

    def rotation(self, u: float) -> np.ndarray:
        return self.R0 @ pin.exp3(u * self.w)

    def twist(self, u: float) -> np.ndarray:
        return self.xi

    def distance(self, points: np.ndarray) -> np.ndarray:
        return segment_distance(np.asarray(points, dtype=float), self.p0, self.p0 + self.dp)


def segment_distance(pos: np.ndarray, p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """Distance [m] of each of the points ``pos`` (N, 3) from the segment ``p0``–``p1``."""
    seg = p1 - p0
    seg2 = float(seg @ seg)
    if seg2 > 0.0:
        lam = np.clip((pos - p0) @ seg / seg2, 0.0, 1.0)
        return np.asarray(np.linalg.norm(pos - (p0 + lam[:, None] * seg), axis=1))
    return np.asarray(np.linalg.norm(pos - p0, axis=1))
