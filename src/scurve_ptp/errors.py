"""Exceptions of scurve-ptp.

Every error the package raises on purpose derives from :class:`ScurvePtpError`.
Bad input raises :class:`InvalidInputError`, which is also a :class:`ValueError`, and
names the argument, the joint index (where there is one), the value and the valid range.
"""

from __future__ import annotations

from typing import Any


class ScurvePtpError(Exception):
    """Root of all errors raised by scurve-ptp."""


class InvalidInputError(ScurvePtpError, ValueError):
    """An argument is out of its valid range, of the wrong shape or unknown.

    Attributes:
        argument: Name of the offending argument (e.g. ``"vmax"``).
        index: Joint index inside the argument, or ``None`` for a whole argument.
        value: The offending value.
        valid: Human-readable description of the valid range or choices.
    """

    def __init__(
        self,
        argument: str,
        value: Any,
        valid: str,
        index: int | None = None,
        detail: str | None = None,
    ) -> None:
        self.argument = argument
        self.index = index
        self.value = value
        self.valid = valid
        where = argument if index is None else f"{argument}[{index}] (joint {index})"
        msg = f"{where} = {value!r} is invalid; valid: {valid}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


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
