"""Bounded one-dimensional searches shared by the core and the robot layer."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

__all__ = ["GOLDEN_MAX_ITER", "golden_min"]

GOLDEN_MAX_ITER = 60
"""Most golden-section steps of :func:`golden_min` (0.618^60 ≈ 3e-13 of the bracket)."""

_GR = (math.sqrt(5.0) - 1.0) / 2.0


def golden_min(f: Callable[[float], Any], a: float, b: float, tol: float,
               max_iter: int = GOLDEN_MAX_ITER) -> tuple[Any, Any]:
    """Golden-section search for a minimum of ``f`` on ``[a, b]``.

    ``f(x)`` returns a tuple whose first element is the value minimised (the rest is carried
    along, e.g. the profile that value belongs to). Stops when the bracket is shorter than
    ``tol`` or after ``max_iter`` steps, whichever comes first (never unbounded).

    Returns:
        The last two evaluations ``(f(c), f(d))`` at the interior points.
    """
    c, d = b - _GR * (b - a), a + _GR * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(max_iter):
        if abs(b - a) <= tol:
            break
        if fc[0] < fd[0]:
            b, d, fd = d, c, fc
            c = b - _GR * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + _GR * (b - a)
            fd = f(d)
    return fc, fd
