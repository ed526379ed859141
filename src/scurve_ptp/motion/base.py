"""The contract every motion type fulfils: :class:`MotionPlan`.

``check/``, ``viz/``, ``plot.py`` and ``export.py`` accept any object that satisfies this
protocol (PTP today; LIN and others to come) and read nothing else from it. A new motion type
is a new module in ``motion/`` whose plan class provides these members (see
``docs/architecture.md``).
"""

from __future__ import annotations

import inspect
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from ..core.profile import Samples
from ..errors import InvalidInputError

if TYPE_CHECKING:
    import pinocchio as pin

    from ..check.report import CheckReport
    from ..robot.model import Limits, Robot

__all__ = ["MEMBERS", "OPTIONAL", "MotionPlan", "Samples", "as_motion_plan", "is_motion_plan",
           "plan_option"]


@runtime_checkable
class MotionPlan(Protocol):
    """A planned robot motion over ``[0, duration]``.

    Members (read-only):

    * ``robot`` — the :class:`~scurve_ptp.Robot`.
    * ``duration`` — [s].
    * ``limits`` — the joint limits the motion was planned under (after any scaling),
      :class:`~scurve_ptp.robot.Limits` of (nv,) arrays; the check holds the motion to them.
    * ``order`` — 4 (jerk continuous, snap bounded) or 3 (jerk steps at the knots).
    * ``q_start``, ``q_goal`` — start and goal configurations (nq,).
    * ``goal_pose`` — the requested goal placement (``pin.SE3``), or ``None`` for a
      configuration goal; ``position_only`` — whether only its position was required.
    * ``tcp_speed_limit`` — a TCP linear speed cap [m/s] the motion promises, or ``None``.
    * ``knots`` — sorted times [s] at which the highest derivative may jump (segment
      boundaries); the check tests jerk continuity there.
    * ``peaks`` — (nv, 4) the motion's own peak |v|, |a|, |j|, |s| per joint (analytic
      where known; the check takes the larger of these and the sampled ones).
    * ``label`` — a short description for legends and titles, e.g. ``"PTP, 4th order,
      time sync"``.
    * ``evaluate(t)`` — ``(q (N, nq), v, a, j, s (N, nv))`` at times ``t`` [s] (1-D);
      before 0 the start state, after ``duration`` the goal state.
    * ``sample(dt)`` — :class:`~scurve_ptp.core.Samples` ``(t, q, v, a, j, s)`` every ``dt``
      with ``t[0] = 0`` and ``t[-1] = duration``.
    * ``state(t)`` — ``(q (nq,), v, a, j (nv,))`` at one time ``t`` [s] (new arrays;
      before 0 the start state, after ``duration`` the goal state): where a blended
      sequence joins two plans.
    * ``check`` — the :class:`~scurve_ptp.CheckReport` (computed on first access).

    Optional members (:data:`OPTIONAL`: a plan that does not declare one has its default):
    ``scene`` (the :class:`~scurve_ptp.Scene` the motion must avoid, default ``None``),
    ``clearance`` [m] (default 0), ``collisions`` (``"avoid"``, ``"report"`` or
    ``"ignore"``: whether the check's collision section runs; default ``"ignore"``) and
    ``joints_monotone`` (True when no joint reverses, as in rest-to-rest PTP: the swept
    collision check then bounds each joint's travel by ``|Δq|``; default False), ``path``
    (the programmed Cartesian path, a :class:`~scurve_ptp.motion.path.Path` whose
    ``distance(points)`` the check's TCP section reports as ``max_path_deviation``; default
    ``None``: the straight TCP segment from start to goal), ``blend_spheres`` (a
    program's blend zones, ``(center (3,) [m], radius [m])`` pairs the viewer draws;
    default none) and ``waypoints`` ((m, nq) configurations the motion passes through,
    start and goal included, e.g. a detour's; the page marks them; default ``None``). Read
    them with :func:`plan_option`.
    """

    @property
    def robot(self) -> Robot: ...

    @property
    def duration(self) -> float: ...

    @property
    def limits(self) -> Limits: ...

    @property
    def order(self) -> int: ...

    @property
    def q_start(self) -> np.ndarray: ...

    @property
    def q_goal(self) -> np.ndarray: ...

    @property
    def goal_pose(self) -> pin.SE3 | None: ...

    @property
    def position_only(self) -> bool: ...

    @property
    def tcp_speed_limit(self) -> float | None: ...

    @property
    def knots(self) -> np.ndarray: ...

    @property
    def peaks(self) -> np.ndarray: ...

    @property
    def label(self) -> str: ...

    @property
    def check(self) -> CheckReport: ...

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]: ...

    def sample(self, dt: float) -> Samples: ...

    def state(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...


OPTIONAL: dict[str, Any] = {"scene": None, "clearance": 0.0, "collisions": "ignore",
                            "joints_monotone": False, "path": None,
                            "blend_spheres": (), "waypoints": None}
"""The optional members of :class:`MotionPlan` and their defaults."""


def plan_option(plan: Any, name: str) -> Any:
    """An optional member of a plan (:data:`OPTIONAL`), or its default."""
    return getattr(plan, name, OPTIONAL[name])


MEMBERS = ("robot", "duration", "limits", "order", "q_start", "q_goal", "goal_pose",
           "position_only", "tcp_speed_limit", "knots", "peaks", "label", "check", "evaluate",
           "sample", "state")
"""The members of :class:`MotionPlan`."""


def is_motion_plan(obj: Any) -> bool:
    """Whether ``obj`` has every member of :class:`MotionPlan`.

    Looked up statically (``inspect.getattr_static``): unlike ``isinstance`` with a runtime
    protocol on Python 3.11 this computes no property (``check`` is lazy and costly).
    """
    for name in MEMBERS:
        try:
            inspect.getattr_static(obj, name)
        except AttributeError:
            return False
    return True


def as_motion_plan(plan: Any, name: str = "plan") -> MotionPlan:
    """``plan`` if it satisfies :class:`MotionPlan`, else :class:`InvalidInputError`."""
    if not is_motion_plan(plan):
        raise InvalidInputError(name, type(plan).__name__,
                                "a motion plan (e.g. a PTPPlan from scurve_ptp.plan_ptp)")
    return plan  # type: ignore[no-any-return]
