"""The motion types of ``scurve-ptp plan --motion NAME``: the registry :data:`MOTIONS`.

Each entry (:class:`Motion`) gives the motion's options (flags added to ``plan``, refused
with another ``--motion``), how to plan it from the parsed arguments, and the lines of its
summary. A new motion type is one entry here: its options, a ``plan`` function calling its
planner, and a ``summary`` function.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .common import vec
from .numbers import integer, number

__all__ = ["MOTIONS", "Context", "Motion", "Option", "option_flags"]


@dataclass(frozen=True)
class Option:
    """One motion option: ``flag`` (``--tcp-velocity``), ``add_argument`` keywords (no
    default: an option not given is ``None`` and the planner's default applies), and the
    planner keyword it becomes (``keyword``; its error messages name it)."""

    flag: str
    keyword: str
    kwargs: dict[str, Any] = field(default_factory=dict)

    @property
    def dest(self) -> str:
        return self.flag[2:].replace("-", "_")

    def given(self, args: Any) -> bool:
        value = getattr(args, self.dest, None)
        return value is not None and value is not False


@dataclass(frozen=True)
class Context:
    """What ``plan`` needs besides the motion's own options: the robot, the parsed start and
    goal, the scene and the collision mode, and every parsed argument."""

    robot: Any
    goal: Any
    start: Any
    args: Any
    scene: Any
    collisions: str
    position_only: bool


@dataclass(frozen=True)
class Motion:
    """A motion type of the CLI: ``name`` (``--motion`` value), ``help``, its ``options``,
    ``plan(ctx) -> plan`` and ``summary(plan) -> lines`` (after the robot, start and goal
    lines and before the check table)."""

    name: str
    help: str
    options: tuple[Option, ...]
    plan: Callable[[Context], Any]
    summary: Callable[[Any], list[str]]

    def keywords(self, args: Any) -> dict[str, Any]:
        """The planner keywords of the options given (the others keep their defaults)."""
        return {o.keyword: _value(getattr(args, o.dest)) for o in self.options if o.given(args)}


def _value(x: Any) -> Any:
    return [float(v) for v in x] if isinstance(x, list) else x


def _xyz(help_text: str) -> dict[str, Any]:
    return {"type": number, "nargs": 3, "metavar": ("X", "Y", "Z"), "help": help_text}


TCP_OPTIONS = (
    Option("--tcp-velocity", "tcp_velocity", {"type": number, "metavar": "V",
           "help": "lin, circ: TCP speed limit along the path [m/s] (default 0.25)"}),
    Option("--tcp-acceleration", "tcp_acceleration", {"type": number, "metavar": "A",
           "help": "lin, circ: TCP acceleration limit [m/s^2] (default 1; circ: also the "
           "centripetal v^2/r)"}),
    Option("--tcp-jerk", "tcp_jerk", {"type": number, "metavar": "J",
           "help": "lin, circ: TCP jerk limit [m/s^3] (default 10)"}),
    Option("--tcp-snap", "tcp_snap", {"type": number, "metavar": "S",
           "help": "lin, circ: TCP snap limit [m/s^4] (default jerk^2 / acceleration)"}),
)
_TCP_DEFAULTS = {"tcp_velocity": 0.25, "tcp_acceleration": 1.0, "tcp_jerk": 10.0}

PTP_OPTIONS = (
    Option("--sync", "sync", {"choices": ("time", "phase", "none"),
           "help": "ptp: joint synchronisation (default: time)"}),
    Option("--acceleration-scaling", "acceleration_scaling", {"type": number, "metavar": "K",
           "help": "ptp: scale of the acceleration limits (jerk K^1.5, snap K^2), 0 < K <= 1"}),
    Option("--tcp-speed-limit", "tcp_speed_limit", {"type": number, "metavar": "V",
           "help": "ptp: limit of the end-effector speed [m/s]"}),
    Option("--position-only", "position_only", {"action": "store_true", "default": None,
           "help": "ptp, with --goal: reach the position in any orientation (the default for "
           "robots with fewer than 6 joints when no --rpy/--quat is given)"}),
    Option("--no-detour", "no_detour", {"action": "store_true", "default": None,
           "help": "ptp, with --collisions avoid: fail when no direct motion is proven free "
           "(default: search a detour around the obstacles with OMPL)"}),
    Option("--planning-time", "planning_time", {"type": number, "metavar": "S",
           "help": "ptp: the detour search's budget per goal candidate [s] (default 1)"}),
    Option("--planner", "planner", {"metavar": "NAME",
           "help": "ptp: the OMPL planner of the detour search (default RRTConnect; also "
           "RRT, KPIECE1, BKPIECE1, LBKPIECE1, PRM, RRTstar, PRMstar, InformedRRTstar, "
           "BITstar)"}),
)

CIRC_OPTIONS = (
    Option("--via", "via", _xyz("circ: a point the arc passes through [m] (or --center)")),
    Option("--center", "center", _xyz("circ: the arc's centre [m]: the shorter arc, or with "
                                      "--normal the one turning positively about it")),
    Option("--normal", "normal", _xyz("circ, with --center: the arc plane's normal and "
                                      "direction (a half circle, a longer arc, full turns)")),
    Option("--turns", "turns", {"type": integer, "metavar": "N",
           "help": "circ, with --center and --normal: full turns added (goal = start and "
           "--turns 1: a full circle)"}),
    Option("--orientation", "orientation", {"choices": ("interpolate", "tangent", "fixed"),
           "help": "circ: interpolate (slerp start -> goal, default), tangent (constant "
           "relative to the path; the goal's must be the start's turned with the arc) or "
           "fixed (the start's; the goal's must equal it)"}),
    Option("--radius-tolerance", "radius_tolerance", {"type": number, "metavar": "M",
           "help": "circ: largest difference of start and goal radii [m] (default 1e-4)"}),
)


def _common(ctx: Context) -> dict[str, Any]:
    a = ctx.args
    return {"order": a.order, "velocity_scaling": a.velocity_scaling, "scene": ctx.scene,
            "clearance": a.clearance, "collisions": ctx.collisions}


def _plan_ptp(ctx: Context) -> Any:
    from ..motion.ptp import plan_ptp  # looked up at each call (tests patch it)

    kw = MOTIONS["ptp"].keywords(ctx.args)
    kw["position_only"] = ctx.position_only
    if kw.pop("no_detour", False):
        kw["detour"] = False
    return plan_ptp(ctx.robot, ctx.goal, ctx.start, **{"sync": "time", **kw},
                        **_common(ctx))


def _plan_lin(ctx: Context) -> Any:
    from ..motion.lin import plan_lin  # looked up at each call (tests patch it)

    kw = {**_TCP_DEFAULTS, **MOTIONS["lin"].keywords(ctx.args)}
    return plan_lin(ctx.robot, ctx.goal, ctx.start, **kw, **_common(ctx))


def _plan_circ(ctx: Context) -> Any:
    from ..motion.circ import plan_circ  # looked up at each call (tests patch it)

    kw = {**_TCP_DEFAULTS, **MOTIONS["circ"].keywords(ctx.args)}
    return plan_circ(ctx.robot, ctx.goal, ctx.start, **kw, **_common(ctx))


def _ptp_summary(plan: Any) -> list[str]:
    from ..core.profile import case_text
    from ..export import coordinate_names

    traj = plan.trajectory
    lines = []
    cands = tuple(plan.candidates)
    if plan.goal_pose is not None and cands:
        others = ", ".join(f"{float(c.duration):.4f}" for c in cands[1:6]) or "none"
        if len(cands) > 6:
            others += ", …"
        lines.append(f"IK        {len(cands)} distinct goal solution(s); chosen the fastest, "
                     f"{float(cands[0].duration):.4f} s (others: {others} s)")
    stretch = "" if plan.time_scale == 1.0 else \
        f", stretched x{plan.time_scale:.4f} for the TCP speed limit"
    lines.append(f"duration  {plan.duration:.6f} s  (order {traj.order}, sync {traj.sync}"
                 f"{stretch})")
    det = plan.detour
    if det is not None:  # no direct motion proven free: the joint path OMPL found
        lines.append("detour    " + str(det).removeprefix("detour "))
        lines.extend(f"          waypoint {k}: {vec(w)}" for k, w in
                     enumerate(det.waypoints[1:-1], start=1))
        lines.append(f"profile   {len(traj.segments)} straight joint segments, each a "
                     "phase-synchronised S-curve from rest to rest")
        return lines
    _, vn = coordinate_names(plan.robot)
    w = max(len(n) for n in vn) + 2
    what = {"time": "limits each joint's own optimal profile reaches, before the "
                    "stretch to the slowest",
            "phase": "limits the shared path profile reaches",
            "none": "limits each joint reaches"}.get(traj.sync, "")
    lines.append(f"profile   {what}:")
    lines.extend(f"          {vn[k]:<{w}}{case_text(ax.case, traj.order)}"
                 for k, ax in enumerate(traj.axes))
    return lines


def _path_summary(plan: Any) -> list[str]:
    from ..core.profile import case_text

    stretch = "" if plan.time_scale == 1.0 else \
        f", stretched x{plan.time_scale:.4f} for the joint limits (Cartesian " \
        f"{plan.cartesian_duration:.6f} s)"
    return [f"duration  {plan.duration:.6f} s  ({plan.label}{stretch})",
            f"path      limits reached: {case_text(plan.profile.case, plan.order)}"]


def _circ_summary(plan: Any) -> list[str]:
    import math

    lines = _path_summary(plan)
    lines.insert(1, f"arc       centre {vec(plan.center)} m, radius {plan.radius:.6g} m, "
                 f"{math.degrees(plan.arc_angle):.6g}° about normal {vec(plan.normal)}, "
                 f"orientation {plan.orientation}")
    return lines


MOTIONS: dict[str, Motion] = {
    "ptp": Motion("ptp", "point to point in joint space (default)", PTP_OPTIONS, _plan_ptp,
                  _ptp_summary),
    "lin": Motion("lin", "the TCP on the straight line (orientation by slerp), joint limits "
                  "held by a time stretch", TCP_OPTIONS, _plan_lin, _path_summary),
    "circ": Motion("circ", "the TCP on an arc through --via or about --center, joint limits "
                   "held by a time stretch", TCP_OPTIONS + CIRC_OPTIONS, _plan_circ,
                   _circ_summary),
}
"""The motion types by ``--motion`` name."""


def option_flags() -> dict[str, tuple[Option, list[str]]]:
    """Every motion option once: flag -> (the option, the motions that take it)."""
    out: dict[str, tuple[Option, list[str]]] = {}
    for m in MOTIONS.values():
        for o in m.options:
            out.setdefault(o.flag, (o, []))[1].append(m.name)
    return out
