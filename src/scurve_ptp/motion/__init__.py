"""Motion types on a robot, each a plan that satisfies :class:`~.base.MotionPlan`.

* :mod:`.base` — the :class:`MotionPlan` protocol (the contract of check, viz, plot, export).
* :mod:`.endpoints` — start and goal parsing (poses, configurations, joint angles).
* :mod:`.ptp` — point to point in joint space: :func:`plan_ptp`, :class:`PTPPlan`.
"""

from .base import MotionPlan, Samples
from .ptp import Candidate, PTPPlan, plan_ptp

__all__ = ["Candidate", "MotionPlan", "PTPPlan", "Samples", "plan_ptp"]
