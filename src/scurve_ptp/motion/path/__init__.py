"""Motions along a Cartesian path (LIN, CIRC): the path family and its planning machinery.

* :mod:`.base` — the :class:`Path` contract (position and orientation at ``u ∈ [0, 1]``, the
  twist per unit ``u``, length, rotation angle, distance of points from it).
* :mod:`.line` — :class:`LinePath`, the straight line with slerp orientation (LIN).
* :mod:`.arc` — :class:`ArcPath`, the circular arc (CIRC) and its orientation modes.
* :mod:`.follower` — the IK walk along a path (the twist may vary with ``u``).
* :mod:`.series` — the Chebyshev series of ``q'(u)`` and the chain rule to joint derivatives.
* :mod:`.stretch` — the smallest exact time stretch of ``u(t)`` that holds the joint limits.
* :mod:`.plan` — :class:`PathPlan`, the plan class both share, and :func:`plan_path`, the
  pipeline from start and goal to the plan.
"""

from .arc import ArcPath
from .base import Path
from .line import LinePath
from .plan import ROT_PER_METRE, PathPlan, plan_path

__all__ = ["ROT_PER_METRE", "ArcPath", "LinePath", "Path", "PathPlan", "plan_path"]
