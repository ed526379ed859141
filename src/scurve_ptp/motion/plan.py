"""What every motion type's plan class shares: :class:`PlanBase`.

MotionPlan members that are the same for every motion type: ``limits`` is held as
:class:`~scurve_ptp.robot.Limits` (whatever sequence the constructor got), ``check`` is the
:func:`~scurve_ptp.check.report.check_plan` report at the plan's ``check_dt``, computed on
first access, ``sample(dt)`` is :meth:`evaluate` on the sample grid, ``tcp_poses(t)`` FK of
the evaluated configurations, and ``state(t)`` the plan's state ``(q, v, a, j)`` at one time
(where a blended sequence joins two plans). A plan class (a frozen dataclass with fields
``robot``, ``duration``, ``limits`` and ``check_dt`` and an ``evaluate``) inherits them from
here; one whose trajectory samples faster itself (PTP) may override ``sample``. (Not in
:mod:`.base`: the check imports the protocol from there.)
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as val
from ..check.report import CheckReport, check_plan
from ..core.profile import Samples, check_sample_count, sample_times
from ..errors import InvalidInputError
from ..robot.model import Limits

if TYPE_CHECKING:
    import pinocchio as pin

    from ..robot.model import Robot

__all__ = ["PlanBase"]


class PlanBase:
    """Mixin of a frozen plan dataclass: ``limits`` as ``Limits``, a lazy ``check``,
    ``sample``, ``tcp_poses`` and ``state`` from the plan's ``evaluate``."""

    robot: Robot
    duration: float
    limits: Any
    check_dt: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "limits", Limits(*self.limits))

    @cached_property
    def check(self) -> CheckReport:
        """The FK check report at ``check_dt`` (computed on first access, then cached)."""
        return check_plan(self, self.check_dt)  # type: ignore[arg-type]

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:  # pragma: no cover - abstract
        raise NotImplementedError

    def sample(self, dt: float) -> Samples:
        """Sample every ``dt`` [s]: ``t`` (N,), ``q`` (N, nq), ``v``, ``a``, ``j``, ``s`` (N, nv).

        ``t[0] = 0`` and ``t[-1] = duration`` exactly; ``q[-1]`` is ``q_goal``.

        Raises:
            InvalidInputError: ``dt`` not positive, or so small the samples exceed the cap.
        """
        dt = val.positive_float("dt", dt)
        check_sample_count(self.duration, self.robot.nv, dt)
        t = sample_times(self.duration, dt)
        return Samples(t, *self.evaluate(t))

    def tcp_poses(self, t: Any) -> list[pin.SE3]:
        """End-effector placements at times ``t`` [s] (FK of :meth:`evaluate`)."""
        return [self.robot.fk(qi) for qi in self.evaluate(t)[0]]

    def state(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The state ``(q (nq,), v, a, j (nv,))`` at one time ``t`` [s].

        Before 0 the start state, after ``duration`` the goal state (at rest for the
        rest-to-rest motion types). The arrays are new (the caller may modify them).

        Raises:
            InvalidInputError: ``t`` not one real number, or NaN.
        """
        arr = val.times("t", t)
        if arr.ndim != 0 and arr.shape != (1,):
            raise InvalidInputError("t", f"an array of shape {arr.shape}", "one time [s]",
                                    detail="use evaluate(t) for many times")
        q, v, a, j, _ = self.evaluate(arr.reshape(1))
        return (np.array(q[0], dtype=float), np.array(v[0], dtype=float),
                np.array(a[0], dtype=float), np.array(j[0], dtype=float))
