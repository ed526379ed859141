"""Boundary validation shared by the core entry points (no numpy tracebacks for users)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import InvalidInputError

SYNC_MODES = ("time", "phase", "none")


def as_float(name: str, value: Any) -> float:
    """Return ``value`` as a finite float or raise :class:`InvalidInputError`."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "a finite real number") from None
    if not math.isfinite(x):
        raise InvalidInputError(name, value, "a finite real number")
    return x


def positive_float(name: str, value: Any, index: int | None = None) -> float:
    """Return ``value`` as a float in (0, inf) or raise :class:`InvalidInputError`."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "0 < value < inf", index) from None
    if not (x > 0.0 and math.isfinite(x)):
        raise InvalidInputError(name, value, "0 < value < inf", index)
    return x


def _as_array(name: str, value: Any) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "an array of real numbers") from None
    return arr


def _fast_floats(value: Any) -> list[float] | None:
    """A flat list/tuple/1-D array of reals as a list of floats, or ``None`` (use the slow path).

    The fast path of the validators: one Python-level conversion, no temporary array.
    """
    if isinstance(value, list | tuple):
        try:
            return [float(x) for x in value]
        except (TypeError, ValueError):
            return None
    if isinstance(value, np.ndarray) and value.ndim == 1 and value.dtype.kind in "fiu":
        return value.astype(float).tolist()  # type: ignore[no-any-return]
    return None


def position_vector(name: str, value: Any, n: int | None = None) -> list[float]:
    """Validate a 1-D vector of finite positions; return it as a list of floats."""
    vals = _fast_floats(value)
    if vals is None:
        arr = _as_array(name, value)
        if arr.ndim != 1:
            raise InvalidInputError(
                name, value, "a non-empty 1-D vector", detail=f"got shape {arr.shape}"
            )
        vals = arr.tolist()
    if not vals:
        raise InvalidInputError(name, value, "a non-empty 1-D vector", detail="got shape (0,)")
    if n is not None and len(vals) != n:
        raise InvalidInputError(
            name, value, f"a vector of {n} joints (like q0)", detail=f"got {len(vals)}"
        )
    if not all(map(math.isfinite, vals)):
        for i, x in enumerate(vals):
            if not math.isfinite(x):
                raise InvalidInputError(name, x, "a finite real number", i)
    return vals


def limit_vector(name: str, value: Any, n: int) -> list[float]:
    """Validate a scalar or n-vector of positive finite limits; broadcast to n."""
    if isinstance(value, float | int) and not isinstance(value, bool):
        return [positive_float(name, value)] * n
    vals = _fast_floats(value)
    if vals is None:
        arr = _as_array(name, value)
        if arr.ndim == 0:
            return [positive_float(name, float(arr))] * n
        if arr.ndim != 1:
            raise InvalidInputError(
                name, value, f"a positive scalar or a vector of {n} joints",
                detail=f"got shape {arr.shape}",
            )
        vals = arr.tolist()
    if len(vals) != n:
        raise InvalidInputError(
            name, value, f"a positive scalar or a vector of {n} joints",
            detail=f"got {len(vals)} values",
        )
    if not (all(map(math.isfinite, vals)) and min(vals) > 0.0):
        for i, x in enumerate(vals):
            positive_float(name, x, i)
    return vals


def sync_mode(value: Any) -> str:
    """Return ``value`` if it is one of :data:`SYNC_MODES`, else raise."""
    if not isinstance(value, str) or value not in SYNC_MODES:
        raise InvalidInputError("sync", value, "one of " + ", ".join(map(repr, SYNC_MODES)))
    return str(value)


def matrix(name: str, value: Any, shape: Sequence[int] | None = None) -> np.ndarray:
    """Validate a finite 2-D array (N moves, n joints)."""
    arr = _as_array(name, value)
    if arr.ndim != 2 or arr.shape[1] == 0:
        raise InvalidInputError(
            name, "array", "a 2-D array of shape (N moves, n joints)",
            detail=f"got shape {arr.shape}",
        )
    if shape is not None and arr.shape != tuple(shape):
        raise InvalidInputError(
            name, "array", f"shape {tuple(shape)} (like Q0)", detail=f"got {arr.shape}"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        i, k = (int(x) for x in np.argwhere(bad)[0])
        raise InvalidInputError(
            name, float(arr[i, k]), "a finite real number", k, detail=f"move {i}"
        )
    return arr


def limit_array(name: str, value: Any, n: int) -> np.ndarray:
    """Validate a scalar or n-vector of limits for a batch; returns shape (n,)."""
    return np.asarray(limit_vector(name, value, n), dtype=float)


def times(name: str, value: Any) -> np.ndarray:
    """Validate evaluation times [s]: real, not NaN (±inf allowed: start / goal state)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "real times [s] (scalar or array)") from None
    if np.isnan(arr).any():
        i = int(np.flatnonzero(np.isnan(arr.reshape(-1)))[0])
        raise InvalidInputError(
            name, float("nan"), "real times [s], not NaN", detail=f"element {i} of the array"
        )
    return arr
