"""The check report of a plan: :func:`check_plan` assembles :class:`CheckReport` from sections.

Each section is a module of this package with a ``Section`` NamedTuple and a
``measure(plan, samples) -> Section`` function. The report holds each section's result as
an object (:attr:`CheckReport.parts`, :meth:`CheckReport.section`); every field of a section
(less ``problems``) is also a read-only property of the report of the same name
(``report.tcp_peak_speed`` is ``report.section("tcp").tcp_peak_speed``), and each section's
``problems`` are added to the report's. A new field of a section is a new property with no
other change here. The sections, in order:
:mod:`.goal` (final pose error), :mod:`.limits` (joint peaks and position margins),
:mod:`.tcp` (TCP path and speeds by FK), :mod:`.continuity` (jerk at the knots). Every
section takes any :class:`~scurve_ptp.motion.base.MotionPlan` and the samples the report
made once (``plan.sample(dt)``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validate import positive_float
from ..kinematics import MAX_CHECK_INTERVALS, MIN_INTERVALS, check_period
from ..motion.base import as_motion_plan
from . import collision, continuity, goal, limits, tcp
from .goal import GOAL_TOL_M, GOAL_TOL_RAD

if TYPE_CHECKING:
    from ..motion.base import MotionPlan

__all__ = ["MAX_CHECK_INTERVALS", "MIN_INTERVALS", "SECTIONS", "CheckReport", "check_plan"]

SECTIONS = {"goal": goal, "limits": limits, "tcp": tcp, "continuity": continuity,
            "collision": collision}
"""The report's sections by name, in the order they are measured."""


@dataclass(frozen=True)
class CheckReport:
    """What the plan does, measured by FK at the sample rate.

    The section fields below are properties read from :attr:`parts` (module docstring).

    Attributes:
        robot: Robot name.
        duration: Plan duration [s].
        dt: Sample period used [s]: the requested one, refined to ``duration / 1000`` if
            that is finer (at least 1001 samples over a move), and coarsened to
            ``duration / MAX_CHECK_INTERVALS`` (200 000) for a long move (over 200 s at
            the default 1 ms), so that the check stays bounded in time and memory.
        samples: Number of samples.
        order: 4 (15-segment) or 3 (7-segment).
        goal_is_pose: Whether the goal was a pose (else a configuration).
        position_only: Whether only the goal position was required.
        final_position_error: ‖p(q(T)) − p_goal‖ [m] (goal pose, else FK of the goal q).
        final_rotation_error: ‖log3(R(q(T))ᵀ R_goal)‖ [rad].
        final_joint_error: max |difference(q(T), q_goal)| [rad or m].
        joint_names: Names of the nv joints.
        peaks: Peak |v|, |a|, |j|, |s| per joint, shape (nv, 4).
        limits: The plan's limits (after scaling), shape (nv, 4).
        peak_fraction: ``peaks / limits`` (nv, 4); ≤ 1 when the plan is within its limits.
        robot_peak_fraction: ``peaks`` as a fraction of the robot's own limits (nv, 4).
        position_margin: Smallest distance to a position limit over the motion, per joint
            (nv,) [rad or m]; ``inf`` for continuous joints; negative means violated.
        tcp_path_length: Length of the sampled TCP path [m].
        tcp_peak_speed: Peak TCP linear speed [m/s] (refined between samples).
        tcp_peak_angular_speed: Peak TCP angular speed (sampled) [rad/s].
        tcp_speed_limit: The requested TCP speed limit [m/s] or ``None``.
        max_path_deviation: Largest distance of the sampled TCP path from the programmed path
            [m]: the line of a LIN, the arc of a CIRC, the straight start–goal segment of a
            PTP (the plan's ``path`` option).
        max_line_deviation: ``max_path_deviation`` (its name before CIRC, kept as an alias).
        max_jerk_jump: Largest |j(t⁺) − j(t⁻)| at the profile knots, as a fraction of the
            joint's jerk limit (≈ 1 for the 7-segment profile, whose jerk steps).
        knots_checked: Number of knots checked.
        jerk_continuous: ``max_jerk_jump`` ≤ 1e-6.
        collision_free: The swept collision check (:mod:`scurve_ptp.check.collision`): True
            proven free (continuous, not sampled), False a contact, None not checked or not
            proven (``collision_note`` says which).
        min_distance: Smallest distance between the robot's links and the scene (and between
            links) at the instants the collision check sampled [m]; ``inf`` if not checked.
        min_distance_pair: Its pair of geometry names, or ``None``.
        min_distance_time: Its time [s].
        first_contact: ``(time [s], (name_a, name_b), q)`` of the first contact, or ``None``.
        collision_queries: Geometry (pair distance) queries the collision check made.
        collision_note: What the collision check concluded, in words.
        problems: Human-readable reasons why ``ok`` is False (empty when ok).
        parts: Each section's ``Section`` by name (:data:`SECTIONS`), read-only.
        ok: Goal reached (1e-6 m, 1e-6 rad), every peak within its limit (1e-9 relative),
            every joint within its position limits (1e-9), TCP speed within its limit,
            no collision found and, where checked, the motion proven free,
            jerk continuous (4th order), no NaN.
    """

    robot: str
    duration: float
    dt: float
    samples: int
    order: int
    goal_is_pose: bool
    position_only: bool
    joint_names: tuple[str, ...]
    tcp_speed_limit: float | None
    problems: tuple[str, ...]
    ok: bool
    parts: Mapping[str, Any]

    if TYPE_CHECKING:  # the section fields are properties set below the class
        def __getattr__(self, name: str) -> Any: ...

    def section(self, name: str) -> Any:
        """The ``Section`` NamedTuple section ``name`` measured (see :data:`SECTIONS`), with
        its own ``problems``."""
        return self.parts[name]

    def as_dict(self) -> dict[str, Any]:
        """Every field, flat (the report's own, then each section's, then ``problems`` and
        ``ok``): what the report's fields were before the sections became objects."""
        own = {f: getattr(self, f) for f in self.__dataclass_fields__
               if f not in ("parts", "problems", "ok")}
        for sec in self.parts.values():
            own.update((f, getattr(sec, f)) for f in sec._fields if f != "problems")
        own.update(problems=self.problems, ok=self.ok)
        return own

    @property
    def sections(self) -> dict[str, Any]:
        """The report's section fields grouped by the section that measured them."""
        return {name: {f: getattr(sec, f) for f in sec._fields if f != "problems"}
                for name, sec in self.parts.items()}

    def __str__(self) -> str:
        status = "OK" if self.ok else "NOT OK"
        goal = ("goal position" if self.position_only else "goal pose") if self.goal_is_pose \
            else "goal configuration"
        lines = [
            f"Check of the {self.robot} plan: {status} — duration {self.duration:.6g} s, "
            f"{self.samples} samples at {self.dt * 1e3:.3g} ms, order {self.order}",
            (f"  final error vs {goal}: {self.final_position_error:.3g} m (tolerance "
             f"{GOAL_TOL_M:g} m; orientation not constrained, "
             f"{self.final_rotation_error:.3g} rad from the goal's); joints "
             f"{self.final_joint_error:.3g}")
            if self.goal_is_pose and self.position_only else
            (f"  final error vs {goal}: {self.final_position_error:.3g} m, "
             f"{self.final_rotation_error:.3g} rad (tolerance {GOAL_TOL_M:g} m, "
             f"{GOAL_TOL_RAD:g} rad); joints {self.final_joint_error:.3g}"),
        ]
        w = max([5, *(len(n) for n in self.joint_names)])
        head = f"  {'joint':<{w}}  {'v/vmax':>7} {'a/amax':>7} {'j/jmax':>7} {'s/smax':>7}" \
               f"  {'margin':>9}"
        lines.append(head)
        for k, name in enumerate(self.joint_names):
            fr = self.peak_fraction[k]
            mg = self.position_margin[k]
            mg_s = "      inf" if math.isinf(mg) else f"{mg:9.4f}"
            fr_s = " ".join(f"{x:7.4f}" if math.isfinite(x) else f"{'step':>7}" for x in fr)
            lines.append(f"  {name:<{w}}  {fr_s}  {mg_s}")
        lim = "" if self.tcp_speed_limit is None else f" (limit {self.tcp_speed_limit:.4g})"
        lines.append(
            f"  TCP: path {self.tcp_path_length:.4f} m, peak speed {self.tcp_peak_speed:.4f} "
            f"m/s{lim}, peak angular speed {self.tcp_peak_angular_speed:.4f} rad/s, "
            f"max distance from the programmed path {self.max_path_deviation * 1e3:.2f} mm")
        cont = "continuous" if self.jerk_continuous else "NOT continuous"
        lines.append(f"  jerk at {self.knots_checked} knots: largest jump "
                     f"{self.max_jerk_jump:.3g} of the jerk limit — {cont}")
        lines.append(collision.describe(self.section("collision")))
        for p in self.problems:
            lines.append(f"  problem: {p}")
        return "\n".join(lines)


def check_plan(plan: MotionPlan, dt: float = 1e-3) -> CheckReport:
    """Check a plan by FK at period ``min(dt, duration / 1000)`` [s] (see :class:`CheckReport`).

    A ``dt`` coarser than a thousandth of the move is refined, so that the report never
    rests on a handful of samples (at least 1001 for a move of non-zero duration). A ``dt``
    finer than ``duration / MAX_CHECK_INTERVALS`` is coarsened to it (long moves: at most
    200 001 samples). The period used is :attr:`CheckReport.dt`. The peak TCP speed is
    refined between samples and the joint peaks include the plan's analytic ones, so
    neither depends on the period.

    Raises:
        InvalidInputError: ``plan`` not a motion plan, ``dt`` not a positive finite number.
    """
    plan = as_motion_plan(plan)
    dt = check_period(plan.duration, positive_float("dt", dt))
    samples = plan.sample(dt)
    parts: dict[str, Any] = {}
    problems: list[str] = []
    if not all(np.all(np.isfinite(x)) for x in samples[1:]):
        problems.append("NaN or inf in the samples")
    for name, module in SECTIONS.items():
        parts[name] = module.measure(plan, samples)
        problems.extend(parts[name].problems)
    return CheckReport(
        robot=plan.robot.name, duration=float(plan.duration), dt=float(dt),
        samples=len(samples.t), order=plan.order, goal_is_pose=plan.goal_pose is not None,
        position_only=plan.position_only, joint_names=tuple(plan.robot.joint_names),
        tcp_speed_limit=plan.tcp_speed_limit, problems=tuple(problems), ok=not problems,
        parts=MappingProxyType(parts),
    )


def _flat(section: str, name: str) -> property:
    """The report property ``name``: the field of section ``section``'s result."""
    def get(self: CheckReport) -> Any:
        return getattr(self.parts[section], name)

    return property(get, doc=f"``section({section!r}).{name}`` (class docstring).")


for _section, _module in SECTIONS.items():
    for _name in _module.Section._fields:
        if _name != "problems":
            assert _name not in CheckReport.__dataclass_fields__ and not hasattr(CheckReport, _name)
            setattr(CheckReport, _name, _flat(_section, _name))
