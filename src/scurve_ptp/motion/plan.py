"""What every motion type's plan class shares: :class:`PlanBase`.

Two MotionPlan members are the same for every motion type: ``limits`` is held as
:class:`~scurve_ptp.robot.Limits` (whatever sequence the constructor got), and ``check`` is
the :func:`~scurve_ptp.check.report.check_plan` report at the plan's ``check_dt``, computed
on first access. A plan class (a frozen dataclass with fields ``limits`` and ``check_dt``)
inherits them from here. (Not in :mod:`.base`: the check imports the protocol from there.)
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

from ..check.report import CheckReport, check_plan
from ..robot.model import Limits

__all__ = ["PlanBase"]


class PlanBase:
    """Mixin of a frozen plan dataclass: ``limits`` as ``Limits``, a lazy ``check``."""

    limits: Any
    check_dt: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "limits", Limits(*self.limits))

    @cached_property
    def check(self) -> CheckReport:
        """The FK check report at ``check_dt`` (computed on first access, then cached)."""
        return check_plan(self, self.check_dt)  # type: ignore[arg-type]
