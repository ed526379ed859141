"""Boundary validation shared by the core entry points (no numpy tracebacks for users)."""

from __future__ import annotations

import math
import os
import pathlib
import sys
import tomllib
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import InvalidInputError

SYNC_MODES = ("time", "phase", "none")


def _is_bool(value: Any) -> bool:
    return isinstance(value, bool | np.bool_)


def _not_a_number(value: Any) -> str | None:
    """``"a bool"`` or ``"a string"`` if ``value`` is one, else ``None``.

    ``float()`` reads both as numbers (``True`` as 1.0, ``"1"`` and ``b"1"`` as 1.0), so they
    are rejected before any conversion. ``np.str_`` / ``np.bytes_`` subclass ``str`` / ``bytes``.
    """
    if isinstance(value, bool | np.bool_):
        return "a bool"
    if isinstance(value, str | bytes | bytearray):
        return "a string"
    if isinstance(value, complex | np.complexfloating):
        return "a complex number"
    if isinstance(value, np.ndarray):  # a 0-d array: np.array("2.5"), np.array(True), ...
        return find_not_a_number(value)
    return None


def find_not_a_number(value: Any) -> str | None:
    """The first bool, string or complex number in a (nested) list/tuple or array, or a
    masked array (see :func:`_not_a_number`)."""
    if isinstance(value, np.ma.MaskedArray):
        return "a masked array"
    if isinstance(value, np.ndarray):
        kind = value.dtype.kind
        if kind == "b":
            return "a bool"
        if kind in "US":
            return "a string"
        if kind == "c":
            return "a complex number"
        if kind != "O":
            return None
        value = value.reshape(-1).tolist()
    if isinstance(value, list | tuple):
        for x in value:
            found = find_not_a_number(x)
            if found:
                return found
        return None
    return _not_a_number(value)


_PLURAL = {"a bool": "bools", "a string": "strings", "a complex number": "complex numbers",
           "a masked array": "a masked array"}
# element types the fast path converts without a look at each value (no bool, no text)
_PLAIN_TYPES = frozenset({float, int, np.float64, np.float32, np.int64, np.int32})


def _big(value: Any) -> str:
    """An integer too large for a float, shown short: ``1.000000e+400``."""
    digits = str(abs(int(value)))
    sign = "-" if int(value) < 0 else ""
    return f"{sign}{digits[0]}.{digits[1:7]:0<6}e+{len(digits) - 1}"


def _no_overflow(name: str, value: Any, index: int, valid: str = "a finite real number",
                 where: str = "") -> None:
    """Raise where ``value`` (joint ``index``; ``where``: e.g. "move 3; ") is an int beyond
    the float range."""
    if isinstance(value, int):
        try:
            float(value)
        except OverflowError:
            raise InvalidInputError(name, _big(value), valid, index,
                                    detail=f"{where}it overflows a float") from None


def as_float(name: str, value: Any) -> float:
    """Return ``value`` as a finite float or raise :class:`InvalidInputError`.

    A bool or a string (``float`` reads ``True`` and ``"1"`` as 1.0) is rejected.
    """
    what = _not_a_number(value)
    if what:
        raise InvalidInputError(name, value, f"a finite real number (not {what})")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "a finite real number") from None
    except OverflowError:  # an int beyond the float range, e.g. 10**400
        raise InvalidInputError(name, _big(value), "a finite real number",
                                detail="it overflows a float") from None
    if not math.isfinite(x):
        raise InvalidInputError(name, value, "a finite real number")
    return x


def positive_float(name: str, value: Any, index: int | None = None) -> float:
    """Return ``value`` as a float in (0, inf) or raise :class:`InvalidInputError`.

    A bool or a string (``True`` and ``"1"`` would read as 1) is rejected.
    """
    what = _not_a_number(value)
    if what:
        raise InvalidInputError(name, value, f"0 < value < inf (a real number, not {what})", index)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "0 < value < inf", index) from None
    except OverflowError:  # an int beyond the float range, e.g. 10**400
        raise InvalidInputError(name, _big(value), "0 < value < inf", index,
                                detail="it overflows a float") from None
    if not (x > 0.0 and math.isfinite(x)):
        raise InvalidInputError(name, value, "0 < value < inf", index)
    return x


def _as_array(name: str, value: Any, valid: str = "an array of real numbers",
              unreadable: str | None = None) -> np.ndarray:
    """``value`` as a float array; bools and strings (``True``, ``"1"`` read as 1) are rejected.

    ``valid`` describes what is accepted; ``unreadable`` (default ``valid``) is the message for
    a value numpy cannot read as floats at all.
    """
    what = find_not_a_number(value)
    if what:
        raise InvalidInputError(name, value, f"{valid} (not {_PLURAL[what]})")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, unreadable or valid) from None
    return arr


def _fast_floats(value: Any) -> list[float] | None:
    """A flat list/tuple/1-D array of reals as a list of floats, or ``None`` (use the slow path).

    The fast path of the validators: one Python-level conversion, no temporary array. Only
    plain int/float elements take it (:data:`_PLAIN_TYPES`); a bool, a string or anything
    else goes the slow path, which rejects bools and strings.
    """
    if isinstance(value, (list, tuple)):
        if not _PLAIN_TYPES.issuperset(map(type, value)):
            return None
        try:
            return list(map(float, value))
        except OverflowError:  # an int beyond the float range: the slow path names it
            return None
    if isinstance(value, np.ndarray) and value.ndim == 1 and value.dtype.kind in "fiu" \
            and not isinstance(value, np.ma.MaskedArray):
        return value.astype(float).tolist()  # type: ignore[no-any-return]
    return None


def state_inputs(q0: Any, q1: Any, limits: Sequence[Any], boundary: Sequence[Any]
                 ) -> tuple[list[float], list[float], list[list[float]], list[list[float]]] | None:
    """The common case of the state-to-state inputs, checked at once: ``q0``, ``q1`` lists or
    tuples of one length n > 0 of finite plain reals (:data:`_PLAIN_TYPES`: no bool, no
    text), each of ``limits`` a positive finite float or n positive finite plain reals, each
    of ``boundary`` a finite float or small int or n finite plain reals. Returns them as
    lists of floats, what :func:`position_vector`, :func:`limit_vector` and a broadcast
    :func:`as_float` return for each; None where anything differs (then those validators
    raise the error)."""
    try:
        p0 = _plain_list(q0)
        p1 = _plain_list(q1)
        if p0 is None or p1 is None:
            return None
        n = len(p0)
        if n == 0 or len(p1) != n or not math.isfinite(sum(p0) + sum(p1)):
            return None
        lims: list[list[float]] = []
        for x in limits:
            if type(x) is float:
                if not (0.0 < x < math.inf):
                    return None
                lims.append([x] * n)
                continue
            f = _plain_list(x)
            if f is None or len(f) != n or not (math.isfinite(sum(f)) and min(f) > 0.0):
                return None
            lims.append(f)
        bnd: list[list[float]] = []
        for x in boundary:
            t = type(x)
            if t is float or (t is int and -(2**53) <= x <= 2**53):
                y = float(x)
                if not math.isfinite(y):
                    return None
                bnd.append([y] * n)
                continue
            f = _plain_list(x)
            if f is None or len(f) != n or not math.isfinite(sum(f)):
                return None
            bnd.append(f)
    except OverflowError:  # an int beyond the float range: the validators say so
        return None
    return p0, p1, lims, bnd


_FLOAT = frozenset({float})


def _plain_list(value: Any) -> list[float] | None:
    """A list or tuple (exactly) of plain reals as a list of floats (a copy), else None."""
    if type(value) is not list and type(value) is not tuple:
        return None
    if _FLOAT.issuperset(map(type, value)):
        return list(value)
    if _PLAIN_TYPES.issuperset(map(type, value)):
        return list(map(float, value))
    return None


def position_vector(name: str, value: Any, n: int | None = None) -> list[float]:
    """Validate a 1-D vector of finite positions; return it as a list of floats."""
    vals: list[float] | None = None
    if isinstance(value, (list, tuple)) and _PLAIN_TYPES.issuperset(map(type, value)):
        try:
            vals = list(map(float, value))  # (the list case of _fast_floats, written out)
        except OverflowError:
            pass
    else:
        vals = _fast_floats(value)
    if vals is None:
        for i, x in enumerate(value if isinstance(value, list | tuple) else ()):
            what = _not_a_number(x)
            if what:  # name the joint
                raise InvalidInputError(name, x, f"a finite real number (not {what})", i)
            _no_overflow(name, x, i)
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
    if not math.isfinite(sum(vals)):  # (finite values can only overflow the sum)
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
        if not isinstance(value, np.ndarray) and _not_a_number(value):
            positive_float(name, value)  # raises
        for i, x in enumerate(value if isinstance(value, list | tuple) else ()):
            if _not_a_number(x):
                positive_float(name, x, i)  # raises, naming the joint
            _no_overflow(name, x, i, "0 < value < inf")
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
    if not (math.isfinite(sum(vals)) and min(vals) > 0.0):
        for i, x in enumerate(vals):
            positive_float(name, x, i)
    return vals


def sync_mode(value: Any) -> str:
    """Return ``value`` if it is one of :data:`SYNC_MODES`, else raise."""
    if not isinstance(value, str) or value not in SYNC_MODES:
        raise InvalidInputError("sync", value, "one of " + ", ".join(map(repr, SYNC_MODES)))
    return str(value)


def matrix(name: str, value: Any, shape: Sequence[int] | None = None) -> np.ndarray:
    """Validate a finite 2-D array (N moves, n joints).

    Errors show the offending value (an element with its move and joint, or the array,
    abbreviated when large) rather than a placeholder.
    """
    try:
        arr = _as_array(name, value)
    except InvalidInputError:
        _raise_bad_row(name, value)
        raise
    if arr.ndim != 2 or arr.shape[1] == 0:
        raise InvalidInputError(
            name, arr, "a 2-D array of shape (N moves, n joints)",
            detail=f"got shape {arr.shape}",
        )
    if shape is not None and arr.shape != tuple(shape):
        raise InvalidInputError(
            name, arr, f"shape {tuple(shape)} (like Q0)", detail=f"got {arr.shape}"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        i, k = (int(x) for x in np.argwhere(bad)[0])
        raise InvalidInputError(
            name, float(arr[i, k]), "a finite real number", k, detail=f"move {i}"
        )
    return arr


def _raise_bad_row(name: str, value: Any) -> None:
    """For a sequence of rows that numpy cannot read as a float matrix, raise naming the
    first offending move (and joint); return if no single row is to blame."""
    if not isinstance(value, Sequence) or isinstance(value, str | bytes):
        return
    n_first: int | None = None
    for i, row in enumerate(value):
        try:
            r = _as_array(name, row)
        except InvalidInputError:
            for k, x in enumerate(row if isinstance(row, Sequence) else ()):
                if _is_bool(x) or not isinstance(x, Sequence | str | bytes):
                    _no_overflow(name, x, k, where=f"move {i}; ")
                    try:
                        if not _is_bool(x):
                            float(x)
                            continue
                    except (TypeError, ValueError):
                        pass
                what = _not_a_number(x)
                raise InvalidInputError(
                    name, x, "a finite real number" + (f" (not {what})" if what else ""),
                    k, detail=f"move {i}") from None
            raise InvalidInputError(name, row, "a row of real numbers",
                                    detail=f"move {i}") from None
        if r.ndim != 1:
            raise InvalidInputError(name, row, "a row of n joint values",
                                    detail=f"move {i}: got shape {r.shape}")
        if n_first is None:
            n_first = len(r)
        elif len(r) != n_first:
            raise InvalidInputError(name, row, f"a row of {n_first} joints (like move 0)",
                                    detail=f"move {i}: got {len(r)} values")


LIMIT_NAMES = ("vmax", "amax", "jmax", "smax")


def overflow_error(dist: float, limits: Sequence[float], index: int | None = None,
                   move: int | None = None,
                   names: Sequence[str] = LIMIT_NAMES) -> InvalidInputError:
    """The error for a move of length ``dist`` whose duration overflows a float.

    It names the limit that makes the move too long: the one with the largest time scale
    ``(dist / limit)^(1/p)`` (p = 1 for velocity ... 4 for snap), compared in logarithms so
    that nothing overflows here. The time-optimal duration is within a small constant factor
    of the largest of these scales, so that limit is the one to raise.
    """
    logd = math.log(dist)
    best, scale = 0, -math.inf
    for p, lim in enumerate(limits):
        if math.isfinite(lim):
            sc = (logd - math.log(lim)) / (p + 1)
            if sc > scale:
                best, scale = p, sc
    move_txt = f"move {move}: " if move is not None else ""
    valid = f"a limit large enough for the move (duration < {sys.float_info.max:.3g} s)"
    if limits[best] < sys.float_info.min:
        valid = f"a limit >= {sys.float_info.min:.3g} (not subnormal) large enough for the move"
    return InvalidInputError(
        names[best], limits[best], valid, index,
        detail=f"{move_txt}too small for a move of |q1 - q0| = {dist:g}: "
        + ("the duration would overflow a float" if limits[best] >= sys.float_info.min else
           "a subnormal limit, the closed form overflows a float"),
    )


def precision_error(dist: float, limits: Sequence[float], index: int | None = None,
                    names: Sequence[str] = LIMIT_NAMES,
                    move: int | None = None) -> InvalidInputError:
    """The error for a move whose limits lie so far apart that the closed form loses double
    precision (its phase times or peaks under- or overflow, or cancel): it names the limit
    whose time scale ``(dist / limit)^(1/p)`` is farthest from the others' (in logarithms)."""
    logd = math.log(dist)
    scales = [(p, (logd - math.log(lim)) / (p + 1)) for p, lim in enumerate(limits)
              if math.isfinite(lim) and lim > 0.0]
    mid = sorted(s for _, s in scales)[len(scales) // 2]
    best = max(scales, key=lambda ps: abs(ps[1] - mid))[0]
    return InvalidInputError(
        names[best], limits[best], "limits whose time scales (|q1 - q0| / limit)^(1/p) are "
        "close enough together for double precision", index,
        detail=("" if move is None else f"move {move}: ")
        + f"too long for double precision: with |q1 - q0| = {dist:g} the closed form "
        "loses its precision at these limits (its duration and peaks would not describe the "
        "move)")


def limit_array(name: str, value: Any, n: int) -> np.ndarray:
    """Validate a scalar or n-vector of limits for a batch; returns shape (n,)."""
    return np.asarray(limit_vector(name, value, n), dtype=float)


def times(name: str, value: Any) -> np.ndarray:
    """Validate evaluation times [s]: real, not NaN (±inf allowed: start / goal state).

    Bools, strings (``True``, ``"1"`` read as 1) and ``None`` (which numpy reads as NaN)
    are rejected.
    """
    if value is None:
        raise InvalidInputError(name, None, "real times [s] (scalar or array)")
    arr = _as_array(name, value, "real times [s]", "real times [s] (scalar or array)")
    if np.isnan(arr).any():
        i = int(np.flatnonzero(np.isnan(arr.reshape(-1)))[0])
        raise InvalidInputError(
            name, float("nan"), "real times [s], not NaN", detail=f"element {i} of the array"
        )
    return arr


def finite_vector(name: str, value: Any, n: int) -> np.ndarray:
    """``n`` finite real numbers as a float array (a pose's xyz, rpy or quaternion).

    Raises:
        InvalidInputError: Not ``n`` real numbers, or one of them NaN or infinite (named
            by its index).
    """
    arr = _as_array(name, value, f"{n} real numbers")
    if arr.shape != (n,):
        raise InvalidInputError(name, value, f"{n} real numbers", detail=f"got shape {arr.shape}")
    for i, x in enumerate(arr.tolist()):
        if not math.isfinite(x):
            raise InvalidInputError(name, x, "a finite real number", i, what="component")
    return arr


def check_seed(seed: Any) -> None:
    """A random seed: ``None`` or an integer >= 0 (not a bool)."""
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)
                             or seed < 0):
        raise InvalidInputError("seed", seed, "None or an integer >= 0")


def factor(name: str, value: Any) -> float:
    """A scaling factor 0 < f <= 1 (a number, not a bool or text)."""
    what = _not_a_number(value)
    if what:
        raise InvalidInputError(name, value, f"0 < factor <= 1 (a number, not {what})")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, "0 < factor <= 1") from None
    if not (0.0 < x <= 1.0):
        raise InvalidInputError(name, value, "0 < factor <= 1")
    return x


def profile_order(value: Any) -> int:
    """The profile order: the integer 3 (7-segment, jerk-limited) or 4 (15-segment,
    snap-limited); not a bool, a float or text."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer) \
            or value not in (3, 4):
        raise InvalidInputError("order", value, "the integer 3 or 4")
    return int(value)


def flag(name: str, value: Any) -> bool:
    """A yes/no option: ``True`` or ``False`` (a numpy bool too), not text or a number."""
    if not isinstance(value, bool | np.bool_):
        raise InvalidInputError(name, value, "True or False")
    return bool(value)


def configuration_values(name: str, value: Any) -> np.ndarray:
    """A configuration's numbers as a float array, with the core's rules: bools, text,
    complex numbers and masked arrays are refused (numpy would read True as 1.0)."""
    return _as_array(name, value, "a configuration of real numbers")


def count(name: str, value: Any, minimum: int = 1) -> int:
    """An integer >= ``minimum`` (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise InvalidInputError(name, value, f"an integer >= {minimum}")
    return int(value)


def toml_file(name: str, path: Any) -> tuple[dict[str, Any], pathlib.Path]:
    """Read a TOML file given as argument ``name`` (a scene or a program file): the parsed
    document and the path (relative files in it are taken from its folder).

    Raises:
        InvalidInputError: ``path`` not a str or path; the file missing, a folder or
            unreadable; not TOML, not UTF-8, or nested too deeply to read.
    """
    if not isinstance(path, str | os.PathLike) or isinstance(os.fspath(path), bytes):
        raise InvalidInputError(name, path, "the path of a TOML file (str or pathlib.Path)")
    p = pathlib.Path(path)
    try:
        with p.open("rb") as fh:
            return tomllib.load(fh), p
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
        raise InvalidInputError(name, str(path), "an existing TOML file") from None
    except PermissionError:
        raise InvalidInputError(name, str(path), "a readable TOML file") from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInputError(name, str(path), "a valid TOML file", detail=str(exc)) from None
    except UnicodeDecodeError as exc:
        raise InvalidInputError(name, str(path), "a TOML file in UTF-8",
                                detail=f"byte {exc.start}: {exc.reason}") from None
    except RecursionError:
        raise InvalidInputError(name, str(path), "a TOML file of plain values",
                                detail="arrays nested too deeply to read") from None
