"""Exceptions of scurve-ptp.

Every error the package raises on purpose derives from :class:`ScurvePtpError`.
Bad input raises :class:`InvalidInputError`, which is also a :class:`ValueError`, and
names the argument, the index (and whether it is a joint) where there is one, the value and
the valid range.
"""

from __future__ import annotations

from typing import Any


class ScurvePtpError(Exception):
    """Root of all errors raised by scurve-ptp."""


class InvalidInputError(ScurvePtpError, ValueError):
    """An argument is out of its valid range, of the wrong shape or unknown.

    Attributes:
        argument: Name of the offending argument (e.g. ``"vmax"``).
        index: Index of the offending element inside the argument (a joint, a move's joint,
            a vector component), or ``None`` for a whole argument.
        value: The offending value.
        valid: Human-readable description of the valid range or choices.
        what: What ``index`` counts, for the message: ``"joint"`` (default) reads
            ``vmax[3] (joint 3)``; ``"component"`` or ``None`` reads just ``xyz[2]`` (a vector
            component, not a joint); any other string is a joint name and reads
            ``vmax[0] (joint 'shoulder_pan_joint')``.

    The message is ``<argument>[<index>] (joint …) = <value> is invalid; valid: <valid>
    (<detail>)``; numpy values are shown as plain Python numbers and lists.
    """

    def __init__(
        self,
        argument: str,
        value: Any,
        valid: str,
        index: int | None = None,
        detail: str | None = None,
        *,
        what: str | None = "joint",
    ) -> None:
        self.argument = argument
        self.index = index
        self.value = value
        self.valid = valid
        self.what = what
        where = argument
        if index is not None:
            where = f"{argument}[{index}]"
            if what == "joint":
                where += f" (joint {index})"
            elif what not in (None, "component"):
                where += f" (joint {what!r})"
        msg = f"{where} = {_show(value)} is invalid; valid: {valid}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


def _show(value: Any) -> str:
    """``repr`` of a value for a message; numpy arrays and scalars as plain Python values,
    arrays of more than 20 elements abbreviated (shape and first and last elements)."""
    if type(value) in (list, tuple):  # e.g. a (cos, sin) pair of numpy scalars: (2.0, 0.0)
        return repr(_plain(value))
    tolist = getattr(value, "tolist", None)
    if tolist is None or type(value) in (bool, int, float, str, bytes):
        return repr(value)
    size = getattr(value, "size", 0)
    if isinstance(size, int) and size > 20:
        flat = value.reshape(-1).tolist()
        head = ", ".join(map(repr, flat[:3]))
        tail = ", ".join(map(repr, flat[-3:]))
        return f"<array of shape {tuple(value.shape)}: {head}, ..., {tail}>"
    return repr(tolist())


def _plain(value: Any) -> Any:
    """``value`` with numpy scalars and arrays inside plain lists/tuples as Python values."""
    if type(value) in (list, tuple):
        return type(value)(map(_plain, value))
    tolist = getattr(value, "tolist", None)
    if tolist is None or type(value) in (bool, int, float, str, bytes):
        return value
    return tolist()


class IKError(ScurvePtpError):
    """Inverse kinematics did not converge within its time budget.

    Attributes:
        q: The best configuration found (always within the joint limits), nq values.
        position_error: Its position residual [m].
        rotation_error: Its rotation residual [rad].
    """

    def __init__(self, message: str, q: Any, position_error: float,
                 rotation_error: float) -> None:
        self.q = q
        self.position_error = position_error
        self.rotation_error = rotation_error
        super().__init__(message)


class CollisionError(ScurvePtpError):
    """No candidate motion is proven collision-free (``collisions="avoid"``).

    Attributes:
        contacts: Per candidate, in the order tried: its first contact ``(time [s],
            (name_a, name_b), q (nq,))``, or ``None`` when the candidate was not proven free
            without a contact found (query budget, grazing pass).
    """

    def __init__(self, message: str, contacts: Any) -> None:
        self.contacts = tuple(contacts)
        super().__init__(message)


class PathError(ScurvePtpError):
    """A Cartesian path (a LIN line) the robot cannot follow from its start configuration:
    out of reach, through or near a singularity (the joint limits would need a time
    stretch beyond the accepted one, or the IK walk flips branch), out of the joint position
    limits.

    Attributes:
        u: The path parameter in [0, 1] where it fails.
        xyz: The path position there [m], (3,), or ``None``.
        joint: Name of the joint concerned, or ``None``.
        time_scale: The time stretch λ the joint limits would need, or ``None``.
    """

    def __init__(self, message: str, *, u: float, xyz: Any = None, joint: str | None = None,
                 time_scale: float | None = None) -> None:
        self.u = u
        self.xyz = xyz
        self.joint = joint
        self.time_scale = time_scale
        super().__init__(message)


class BlockedDurationError(InvalidInputError):
    """A requested duration of a state-to-state move cannot be reached: it is below the
    minimum duration or inside a blocked interval (an open interval of durations above the
    minimum that no profile under the limits reaches; only moves that do not start and end
    at rest have them).

    Attributes (besides those of :class:`InvalidInputError`, whose ``argument`` is
    ``"duration"``):
        duration: The requested duration [s].
        t_min: The minimum duration [s].
        blocked: Every blocked interval ``(left, right)`` [s] of that joint, a tuple.
        interval: The one containing ``duration``, or ``(0.0, t_min)`` below the minimum.
    """

    def __init__(self, duration: float, t_min: float, blocked: Any, interval: Any,
                 index: int | None = None) -> None:
        self.duration = duration
        self.t_min = t_min
        self.blocked = tuple((float(lo), float(hi)) for lo, hi in blocked)
        self.interval = (float(interval[0]), float(interval[1]))
        free = f"duration >= {t_min!r} s"
        if self.blocked:
            free += " outside " + ", ".join(f"({lo!r}, {hi!r})" for lo, hi in self.blocked)
        if self.interval[0] <= 0.0 and self.interval[1] == t_min:
            detail = f"below the minimum duration {t_min!r} s"
        else:
            detail = (f"inside the blocked interval ({self.interval[0]!r}, "
                      f"{self.interval[1]!r}) s; the minimum duration is {t_min!r} s")
        super().__init__("duration", duration, free, index, detail)


def renamed(exc: InvalidInputError, argument: str) -> InvalidInputError:
    """``exc`` with another argument name (same value, valid range, index and detail): how a
    caller names the input its user gave (``step[2] (circ).via``, ``box.size``)."""
    tail = str(exc).split(f"valid: {exc.valid}", 1)[-1].strip()
    detail = tail[1:-1] if tail.startswith("(") and tail.endswith(")") else None
    return InvalidInputError(argument, exc.value, exc.valid, exc.index, detail,
                             what=exc.what)
