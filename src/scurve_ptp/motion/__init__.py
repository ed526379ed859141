"""Motion types on a robot, each a plan that satisfies :class:`~.base.MotionPlan`.

* :mod:`.base` — the :class:`MotionPlan` protocol (the contract of check, viz, plot, export).
* :mod:`.endpoints` — start and goal parsing (poses, configurations, joint angles).
* :mod:`.ptp` — point to point in joint space: :func:`plan_ptp`, :class:`PTPPlan`.
* :mod:`.lin` — the TCP on a straight line: :func:`plan_lin`, :class:`LinPlan`.
* :mod:`.circ` — the TCP on an arc: :func:`plan_circ`, :class:`CircPlan`.
* :mod:`.path` — the Cartesian path family LIN and CIRC share (paths, follower, series,
  stretch, :class:`~.path.plan.PathPlan`).
* :mod:`.sequence` — programs of steps blended through via points: :func:`plan_sequence`,
  :class:`SequencePlan`, :func:`blend_joint_waypoints` (joint-space waypoints); its step
  makers ``ptp``, ``lin``, ``circ`` are exported from :mod:`scurve_ptp` and
  :mod:`.sequence`, not here, where those names are the motion modules.

The motion types are loaded on first use: ``check/`` and the other consumers import
:mod:`.base` alone, so that importing them never imports a motion type (no cycle).
"""

import importlib

from .base import MotionPlan, Samples

_LAZY = {"Candidate": "ptp", "PTPPlan": "ptp", "plan_ptp": "ptp", "LinPlan": "lin",
         "plan_lin": "lin", "CircPlan": "circ", "plan_circ": "circ",
         "plan_sequence": "sequence", "SequencePlan": "sequence",
         "blend_joint_waypoints": "sequence"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["Candidate", "CircPlan", "LinPlan", "MotionPlan", "PTPPlan", "Samples",
           "SequencePlan", "blend_joint_waypoints", "plan_circ", "plan_lin", "plan_ptp",
           "plan_sequence"]
