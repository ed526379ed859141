"""What the detour search needs from the collision layer and the timing layer, in one place.

:mod:`scurve_ptp.motion.detour` asks three things, and only through this module:

* :func:`state_distance` — the smallest distance [m] of the robot to itself and the scene at
  one configuration (a configuration is valid when it exceeds the clearance);
* :func:`segment_check` — the certified swept check of the straight joint segment between
  two configurations (``True`` only when proven free);
* :func:`time_segments` — the rest-to-rest S-curve of each straight segment of a joint path
  (phase synchronised: each stays on its straight line, as the swept check proved it).

They sit on :mod:`scurve_ptp.collision` (exact meshes where the hulls are too close:
:func:`scurve_ptp.collision.state.distance` and :func:`scurve_ptp.collision.check_swept`)
and on the core's
:func:`~scurve_ptp.core.joints.plan_joints` driven stop-and-go (the sequence machinery's
blends replace it). Switching either is a change of this file only.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..collision import state as collision_state
from ..collision.swept import MonotoneTravel, SweptResult, check_swept
from ..collision.world import Scene
from ..core.joints import JointTrajectory, plan_joints
from ..robot.model import Limits, Robot

__all__ = ["SEGMENT_BUDGET", "segment_check", "state_distance", "time_segments"]

SEGMENT_BUDGET = 20_000
"""Geometry queries allowed per swept check of one segment during the search (exhausted:
the segment counts as blocked, never as free)."""


def state_distance(robot: Robot, q: np.ndarray, scene: Scene | None
                   ) -> tuple[float, tuple[str, str] | None]:
    """Smallest pair distance [m] at ``q`` (nq) and its pair (``(inf, None)``: no pairs)."""
    return collision_state.distance(robot, q, scene)


def segment_check(robot: Robot, configurations: Callable[[np.ndarray], np.ndarray],
                  scene: Scene | None, clearance: float, budget: int = SEGMENT_BUDGET
                  ) -> SweptResult:
    """The swept check of a straight joint segment ``s ↦ configurations(s)``, s in [0, 1]
    (a vectorised callable: (n,) → (n, nq)). Each joint moves monotonically along it, so
    the travel is exact (:class:`MonotoneTravel`). It stops at the first contact found."""
    return check_swept(robot, configurations, 1.0, MonotoneTravel(robot.model), scene,
                       clearance, budget, locate_first=False)


def time_segments(deltas: np.ndarray, limits: Limits, order: int
                  ) -> tuple[JointTrajectory, ...]:
    """One rest-to-rest, phase-synchronised S-curve per tangent displacement ``deltas[k]``
    (each (nv,)), under ``limits``: the path driven stop-and-go through its waypoints."""
    v, a, j, s = limits
    return tuple(plan_joints(np.zeros(len(d)), d, v, a, j, s if order == 4 else None,
                             sync="phase") for d in np.asarray(deltas, dtype=float))
