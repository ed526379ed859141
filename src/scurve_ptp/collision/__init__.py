"""Collision checking below the motion types, one module per concept.

* :mod:`.geometry` — the robot's collision geometry: convex hulls, exact meshes (validated),
  the checked pairs and why the others are not, lever arms (the travel bound).
* :mod:`.world` — static obstacles: :class:`Scene` (box, sphere, cylinder, capsule, mesh,
  plane) and scene files (:func:`load_scene`).
* :mod:`.state` — a robot and a scene prepared for queries (:class:`CollisionWorld`, broad
  phase, hull → exact-mesh tiers) and the state queries :func:`is_free`,
  :func:`in_collision`, :func:`distance`.
* :mod:`.swept` — the certified swept check: :func:`check_segment` (a straight joint segment),
  :func:`check_plan_collisions` (a plan), :func:`check_swept` (any motion ``q(t)``).

The stable entry points for planners built on top (e.g. a sampling-based detour):

* ``is_free(robot, q, scene=None, clearance=0.0) -> bool`` — exact state validity;
* ``check_segment(robot, q0, q1, scene=None, clearance=0.0, budget=...) -> SweptResult`` —
  ``.free`` is True (proven), False (contact, ``.contact``) or None (not proven);
* ``check_plan_collisions(plan, scene=None, clearance=0.0) -> SweptResult``.

Names are loaded on first use (``scurve_ptp.robot`` imports :mod:`.geometry` and
:mod:`.state`, which import nothing of the robot layer; :mod:`.world` imports the robot
layer's poses).
"""

import importlib

_LAZY = {
    "Scene": "world", "SceneObject": "world", "load_scene": "world", "SHAPES": "world",
    "CollisionWorld": "state", "collision_world": "state", "distance": "state",
    "in_collision": "state", "is_free": "state",
    "Contact": "swept", "SweptResult": "swept", "MonotoneTravel": "swept",
    "PeakVelocityTravel": "swept", "check_swept": "swept", "check_segment": "swept",
    "check_plan_collisions": "swept", "COLLISION_MODES": "swept", "DEFAULT_BUDGET": "swept",
    "DisabledPair": "geometry", "RobotGeometry": "geometry", "robot_geometry": "geometry",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = sorted(_LAZY)
