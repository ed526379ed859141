"""Check section: the collision part of the report, from the certified swept check.

The check itself is :mod:`scurve_ptp.collision.swept` (its names are re-exported here for the
old import path). The scene, clearance and mode are read from the plan (``plan.scene``,
``plan.clearance``, ``plan.collisions``: optional members of the MotionPlan contract; absent:
no scene, 0 m, ``"ignore"``). A plan that declares ``joints_monotone = True`` is checked
with :class:`MonotoneTravel`, any other with :class:`PeakVelocityTravel` from its peak joint
speeds. A planner that already ran the swept check of the plan's own motion leaves it in
``plan.collision_results`` (last entry); the section reuses it when the scene has not
changed since (same scene object and :attr:`~scurve_ptp.Scene.version`, same clearance and
duration) instead of running the check again. Without a scene and without robot collision
geometry the section reports "not checked" (``collision_free = None``, no problem).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..collision.geometry import has_collision_geometry
from ..collision.state import distance
from ..collision.swept import (
    COLLISION_MODES,
    DEFAULT_BUDGET,
    EXACT_MARGIN,
    Contact,
    MonotoneTravel,
    PeakVelocityTravel,
    SweptResult,
    check_plan_collisions,
    check_segment,
    check_swept,
    collision_error,
    monotone_travel,
    travel_bound,
)
from ..core.profile import Samples
from ..motion.base import plan_option

if TYPE_CHECKING:
    from ..motion.base import MotionPlan

__all__ = [
    "COLLISION_MODES", "DEFAULT_BUDGET", "EXACT_MARGIN", "Contact", "MonotoneTravel",
    "PeakVelocityTravel", "Section", "SweptResult", "check_plan_collisions", "check_segment",
    "check_swept", "collision_error", "describe", "measure", "monotone_travel",
    "reusable_result", "travel_bound",
]


def reusable_result(plan: MotionPlan) -> SweptResult | None:
    """The planner's swept check of this plan's own motion, if it still answers the report's
    question (module docstring), else ``None``."""
    results = getattr(plan, "collision_results", ())
    if not results:
        return None
    last = results[-1]
    if not isinstance(last, SweptResult):
        return None
    ok = last.matches(plan_option(plan, "scene"), float(plan_option(plan, "clearance")),
                      float(plan.duration))
    return last if ok else None


class Section(NamedTuple):
    collision_free: bool | None
    min_distance: float
    min_distance_pair: tuple[str, str] | None
    min_distance_time: float
    first_contact: tuple[float, tuple[str, str], np.ndarray] | None
    collision_queries: int
    collision_note: str
    problems: list[str]


def _not_checked(note: str, problems: list[str] | None = None) -> Section:
    return Section(None, math.inf, None, 0.0, None, 0, note, problems or [])


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """The swept check of the plan against ``plan.scene`` with ``plan.clearance`` (optional
    members of the plan, :func:`~scurve_ptp.motion.base.plan_option`), or "not checked"
    (module docstring).

    ``collision_free`` True: proven free; False: contact (``first_contact`` is ``(time [s],
    pair, q)``); None: not checked or not proven (``collision_note`` says which).
    ``min_distance`` [m] is the smallest pair distance at the instants the check sampled.
    A contact, a clearance violation and a motion not proven free are problems.
    """
    scene = plan_option(plan, "scene")
    clearance = plan_option(plan, "clearance")
    mode = plan_option(plan, "collisions")
    robot = plan.robot
    if mode == "ignore":
        return _not_checked("not checked (collisions='ignore')")
    if not has_collision_geometry(robot):
        if scene is None:
            return _not_checked("not checked (no collision geometry, no scene)")
        return _not_checked("not checked", [f"a scene is given but robot {robot.name!r} has no "
                                            "collision geometry: collisions not checked"])
    what = "self-collision" if scene is None else "collision"
    if plan.duration <= 0.0:  # no motion: the configuration alone
        d, pair = distance(plan.robot, plan.q_start, scene)
        if pair is not None and d <= clearance:
            return Section(False, d, pair, 0.0, (0.0, pair, np.array(plan.q_start)), 1,
                           f"{what}: contact at the start (no motion)",
                           [f"{what}: {pair[0]} / {pair[1]} at distance {d:.3g} m (no motion)"])
        return Section(True, d, pair, 0.0, None, 1, f"{what} free (no motion, one query)", [])
    res = reusable_result(plan)
    if res is None:
        res = check_plan_collisions(plan, scene, clearance, DEFAULT_BUDGET, samples)
    problems = []
    if res.free is False and res.contact is not None:
        kind = "contact" if res.contact.distance <= 0.0 else \
            f"clearance {res.clearance:g} m violated"
        problems.append(f"{what}: {kind}, {res.contact.pair[0]} / {res.contact.pair[1]} at "
                        f"t = {res.contact.time:.6g} s (distance {res.contact.distance:.3g} m)")
    elif res.free is None:
        problems.append(f"{what}: not proven free ({res.reason})")
    note = {True: "proven free", False: "contact", None: "not proven free"}[res.free]
    return Section(res.free, res.min_distance, res.min_pair, res.min_time, res.first_contact,
                   res.queries, f"{what} {note} ({res.reason})", problems)


def describe(section: Section) -> str:
    """A line for the report's ``__str__``."""
    if section.collision_queries == 0 and section.collision_free is None:
        return f"  collisions: {section.collision_note}"
    pair = "" if section.min_distance_pair is None else \
        f" ({section.min_distance_pair[0]} / {section.min_distance_pair[1]} at " \
        f"t = {section.min_distance_time:.4g} s)"
    return (f"  collisions: {section.collision_note}; closest {section.min_distance * 1e3:.1f} "
            f"mm{pair}, {section.collision_queries} queries")
