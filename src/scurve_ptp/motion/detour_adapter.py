"""What the detour search needs from the collision layer and the timing layer, in one place.

:mod:`scurve_ptp.motion.detour` asks four things, and only through this module:

* :func:`state_free` — whether the robot keeps the clearance to itself and the scene at one
  configuration (the state-validity query, exact meshes);
* :func:`segment_blocked` — a cheap early rejection of a straight joint segment: one of a
  few interior configurations is in contact (it never says "free");
* :func:`segment_check` — the certified swept check of the straight joint segment between
  two configurations (``True`` only when proven free);
* :func:`time_segments` — the rest-to-rest S-curve of each straight segment of a joint path
  (phase synchronised: each stays on its straight line, as the swept check proved it).

They sit on :mod:`scurve_ptp.collision` (:func:`~scurve_ptp.collision.state.is_free`, exact
meshes where the hulls are too close, and :func:`~scurve_ptp.collision.swept.check_swept`)
and on the core's :func:`~scurve_ptp.core.joints.plan_joints` driven stop-and-go (the
sequence machinery's blends replace it once they can be imported from below ``ptp.py``).
Switching either is a change of this file only.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..collision import state as collision_state
from ..collision.swept import MonotoneTravel, SweptResult, check_swept
from ..collision.world import Scene
from ..core.joints import JointTrajectory, plan_joints
from ..robot.model import Limits, Robot

__all__ = ["PRECHECK_SAMPLES", "SEGMENT_BUDGET", "segment_blocked", "segment_check",
           "state_free", "time_segments"]

SEGMENT_BUDGET = 20_000
"""Geometry queries allowed per swept check of one segment during the search (exhausted:
the segment counts as blocked, never as free)."""


PRECHECK_SAMPLES = 2
"""Interior configurations of a segment tested (the state query) before its swept check: a
contact there rejects the segment at once, which is most of a search's segments."""


def state_free(robot: Robot, q: np.ndarray, scene: Scene | None, clearance: float) -> bool:
    """Whether every checked pair is farther apart than ``clearance`` [m] at ``q`` (nq)."""
    return collision_state.is_free(robot, q, scene, clearance)


def segment_blocked(robot: Robot, configurations: Callable[[np.ndarray], np.ndarray],
                    scene: Scene | None, clearance: float,
                    samples: int = PRECHECK_SAMPLES) -> bool:
    """True when one of ``samples`` evenly spaced interior configurations of the segment
    ``s ↦ configurations(s)`` violates the clearance: a real contact, so the segment is
    blocked (False proves nothing: the swept check decides)."""
    s = (np.arange(samples) + 0.5) / samples
    return any(not collision_state.is_free(robot, q, scene, clearance)
               for q in configurations(s))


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
