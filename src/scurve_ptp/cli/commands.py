"""The sub-commands of ``scurve-ptp``: the registry :data:`COMMANDS` (name -> :class:`Command`:
its help, its arguments, its run function). A new sub-command is one entry: a function
adding its arguments to its parser and a function running it (returning the exit code).

* ``demo`` — a UR5 Cartesian point-to-point move between two fixed poses: prints the check
  table, writes a profile plot (PNG) and an offline Meshcat page (HTML).
* ``plan`` — plan a move of a bundled robot or a URDF to a pose or a joint goal, by any
  motion type of :data:`~.motions.MOTIONS` (``--motion ptp|lin|circ``); prints the summary and
  writes samples, a plot and a page on request.
* ``axis`` — one joint's S-curve: duration, phase times, profile type, peaks (core only).
* ``robots`` — the bundled robots with their DoF, end-effector frame and limits.
* ``run`` — plan a program file (:mod:`scurve_ptp.motion.program`) as one blended motion
  (:func:`~scurve_ptp.motion.sequence.plan_sequence`); the outputs of ``plan``.
"""

from __future__ import annotations

import argparse
import math
import pathlib
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .common import (
    EXIT_CODES,
    EXIT_INTERRUPTED,
    EXIT_OK,
    PROG,
    CliError,
    check_exit,
    fmt,
    native_stderr_held,
    vec,
)
from .motions import MOTIONS, Context, Motion, option_flags
from .numbers import integer, number
from .outputs import (
    Outputs,
    add_output_options,
    check_outputs,
    output_path,
    plot_path,
    write_outputs,
)
from .program import add_run_arguments, cmd_run

__all__ = ["COMMANDS", "DEFAULT_DT", "Command", "demo_plan"]

# The embedded demo: UR5 (frame tool0, base at the origin), tool pointing straight down,
# from a pose in front-right of the base to one front-left and lower. Both are well inside
# the 0.85 m reach and away from the wrist and shoulder singularities.
DEMO_ROBOT = "ur5"
DEMO_START_XYZ = (0.40, -0.30, 0.40)  # [m]
DEMO_GOAL_XYZ = (0.30, 0.35, 0.25)  # [m]
DEMO_RPY = (math.pi, 0.0, 0.0)  # [rad] roll-pitch-yaw of tool0: z axis down
DEMO_DT = 0.002  # [s]
DEFAULT_DT = 0.002  # [s] sample period of --csv/--json/--npz (500 Hz)
Q_DIGITS = 6  # decimals of the configurations in the summary (the sample files are exact)


def _print_plan(plan: Any, motion: Motion, start_text: str, goal_text: str) -> None:
    """The summary: robot, start, goal (common to every motion type), the motion's own
    lines, then the check table."""
    robot = plan.robot
    print(f"robot     {robot.name} (frame {robot.ee_frame}, nq {robot.nq}, nv {robot.nv})")
    print(f"start     {start_text}")
    print(f"          q_start {vec(plan.q_start, Q_DIGITS)}")
    print(f"goal      {goal_text}")
    print(f"          q_goal  {vec(plan.q_goal, Q_DIGITS)}  ({Q_DIGITS} decimals; the sample "
          "files are exact)")
    for line in motion.summary(plan):
        print(line)
    print()
    print(plan.check)


def _add_plan_arguments(pl: argparse.ArgumentParser) -> None:
    pl.add_argument("--robot", required=True, metavar="NAME|URDF",
                    help="bundled robot name (see 'scurve-ptp robots') or a URDF file")
    pl.add_argument("--ee-frame", metavar="FRAME", help="end-effector frame (URDF)")
    pl.add_argument("--package-dir", action="append", default=None, metavar="DIR",
                    help="folder that package:// mesh paths resolve in (repeatable)")
    pl.add_argument("--srdf", metavar="FILE", help="SRDF of the URDF robot (disabled "
                    "collision pairs, home from a group state), as load_robot(srdf=...)")
    pl.add_argument("--joint-limits", metavar="FILE", help="joint limits file (MoveIt "
                    "joint_limits.yaml or TOML) of the URDF robot, as load_robot("
                    "joint_limits=...); the --velocity ... options override it")
    for name, unit in (("velocity", "rad/s"), ("acceleration", "rad/s^2"),
                       ("jerk", "rad/s^3"), ("snap", "rad/s^4")):
        pl.add_argument(f"--{name}", type=number, nargs="+", metavar="X",
                        help=f"{name} limit [{unit}]: one value or one per joint")
    goal = pl.add_mutually_exclusive_group(required=True)
    goal.add_argument("--goal", type=number, nargs=3, metavar=("X", "Y", "Z"),
                      help="goal position of the end-effector frame [m] (world)")
    goal.add_argument("--goal-joints", type=number, nargs="+", metavar="Q",
                      help="goal configuration [rad | m]: the robot's nq Pinocchio "
                      "coordinates (a continuous joint as its cos, sin), or for a robot with "
                      "continuous joints (nq > nv) one angle [rad] per joint, nv values "
                      "('scurve-ptp robots' lists dof = nv and nq)")
    rot = pl.add_mutually_exclusive_group()
    rot.add_argument("--rpy", type=number, nargs=3, metavar=("R", "P", "Y"),
                     help="goal orientation as roll, pitch, yaw [rad] (default: keep the "
                     "start orientation; robots with fewer than 6 joints: position only)")
    rot.add_argument("--quat", type=number, nargs=4, metavar=("X", "Y", "Z", "W"),
                     help="goal orientation as a quaternion (x, y, z, w)")
    start = pl.add_mutually_exclusive_group()
    start.add_argument("--start", type=number, nargs=3, metavar=("X", "Y", "Z"),
                       help="start position of the end-effector frame [m] (solved by IK "
                       "from home; orientation by --start-rpy/--start-quat, default home's)")
    start.add_argument("--start-joints", type=number, nargs="+", metavar="Q",
                       help="start configuration [rad | m]: the robot's nq Pinocchio "
                       "coordinates (a continuous joint as its cos, sin) (default: home)")
    srot = pl.add_mutually_exclusive_group()
    srot.add_argument("--start-rpy", type=number, nargs=3, metavar=("R", "P", "Y"),
                      help="with --start: its orientation as roll, pitch, yaw [rad]")
    srot.add_argument("--start-quat", type=number, nargs=4, metavar=("X", "Y", "Z", "W"),
                      help="with --start: its orientation as a quaternion (x, y, z, w)")
    pl.add_argument("--motion", choices=tuple(MOTIONS), default="ptp",
                    help="; ".join(f"{m.name}: {m.help}" for m in MOTIONS.values()))
    for opt, _ in option_flags().values():
        pl.add_argument(opt.flag, **opt.kwargs)
    pl.add_argument("--order", type=integer, choices=(3, 4), default=4,
                    help="4: 15-segment snap-limited (default); 3: 7-segment jerk-limited "
                    "(needs no snap limit)")
    pl.add_argument("--dt", type=number, default=DEFAULT_DT, metavar="S",
                    help=f"sample period of the outputs [s] (default {DEFAULT_DT})")
    pl.add_argument("--velocity-scaling", type=number, default=1.0, metavar="K",
                    help="speed override, 0 < K <= 1: the same motion, exactly 1/K times longer")
    pl.add_argument("--scene", metavar="FILE.toml", help="obstacles to avoid (boxes, spheres, "
                    "cylinders, capsules, meshes, planes; see examples/scene.toml)")
    pl.add_argument("--clearance", type=number, default=0.0, metavar="M",
                    help="smallest distance between the robot's links and the scene [m] "
                    "(default 0)")
    pl.add_argument("--collisions", choices=("avoid", "report", "ignore"), default=None,
                    help="avoid (default): plan the fastest IK candidate whose motion is "
                    "proven collision-free (continuous check, self-collisions and the scene); "
                    "report: plan the fastest and report (exit 1 if it collides); ignore")
    add_output_options(pl)
    pl.add_argument("--show", action="store_true",
                    help="play the plan in a live Meshcat viewer (127.0.0.1) until Ctrl-C")


_PLAN_EPILOG = (
    "examples:\n"
    "  scurve-ptp plan --robot ur5 --goal 0.4 0.1 0.4 --rpy 3.14159 0 0 --csv ur5.csv\n"
    "  scurve-ptp plan --robot panda --goal 0.5 0.2 0.35 --quat 1 0 0 0 "
    "--tcp-speed-limit 0.3 --html panda.html\n"
    "  scurve-ptp plan --robot arm.urdf --ee-frame tool0 --acceleration 3 --jerk 30 "
    "--snap 600 --goal-joints 0 -1 1 0 0 0 --plot arm.png\n"
    "  scurve-ptp plan --robot paper5dof --goal 0.4 0.1 0.3 --position-only\n"
    "  scurve-ptp plan --robot ur5 --start 0.4 -0.1 0.3 --start-rpy 3.14159 0 0 "
    "--goal 0.4 0.1 0.3 --motion circ --via 0.5 0 0.3\n\n"
    "output files: missing parent folders are created; every output path is checked\n"
    "before planning; two outputs may not name the same file.\n\n" + EXIT_CODES)


def _check_motion_options(args: argparse.Namespace) -> Motion:
    """The motion of ``--motion``; options of other motion types are refused, not ignored."""
    motion = MOTIONS[args.motion]
    mine = {o.flag for o in motion.options}
    for flag, (opt, takers) in option_flags().items():
        if opt.given(args) and flag not in mine:
            raise CliError(f"{flag} does not apply to --motion {args.motion} (it is a "
                           f"--motion {'/'.join(takers)} option)")
    return motion


def _pose(robot: Any, xyz: Sequence[float], rpy: Sequence[float] | None,
          quat: Sequence[float] | None, q_ref: np.ndarray) -> Any:
    """The pose at ``xyz`` with ``rpy`` or ``quat``, else with the orientation of FK(q_ref)."""
    from ..robot.poses import pose

    if rpy is None and quat is None:
        oMdes = pose(xyz)
        oMdes.rotation = robot.fk(q_ref).rotation
        return oMdes
    return pose(xyz, quat=quat, rpy=rpy)


def _orientation_text(rpy: Sequence[float] | None, quat: Sequence[float] | None,
                      default: str) -> str:
    if rpy is not None:
        return "rpy " + vec(rpy) + " rad"
    return "quat " + vec(quat) if quat is not None else default


def _cmd_plan(args: argparse.Namespace) -> int:
    from ..errors import InvalidInputError
    from ..robot.loading import load_robot

    dt = float(args.dt)
    if not (dt > 0.0 and math.isfinite(dt)):
        raise InvalidInputError("--dt", args.dt, "0 < dt < inf [s]")
    if args.goal_joints is not None and (args.rpy is not None or args.quat is not None
                                         or args.position_only):
        raise CliError("--rpy/--quat/--position-only cannot be combined with --goal-joints "
                       "(they apply to a pose goal, --goal X Y Z)")
    if args.position_only and (args.rpy is not None or args.quat is not None):
        raise CliError("--position-only cannot be combined with --rpy/--quat "
                       "(it reaches the position in any orientation)")
    if args.start is None and (args.start_rpy is not None or args.start_quat is not None):
        raise CliError("--start-rpy/--start-quat need --start X Y Z (the start pose's "
                       "position)")
    motion = _check_motion_options(args)
    outputs = check_outputs(args)  # before any planning or printing
    with native_stderr_held():  # a malformed URDF: our one line, not urdfdom's two
        robot = load_robot(
            args.robot, ee_frame=args.ee_frame,
            package_dirs=tuple(args.package_dir) if args.package_dir else None,
            velocity=_limit_arg(args.velocity), acceleration=_limit_arg(args.acceleration),
            jerk=_limit_arg(args.jerk), snap=_limit_arg(args.snap), srdf=args.srdf,
            joint_limits=args.joint_limits,
        )
    start: Any
    if args.start is not None:
        start = _pose(robot, args.start, args.start_rpy, args.start_quat, robot.home)
        start_text = (f"pose xyz {vec(args.start)} m, "
                      + _orientation_text(args.start_rpy, args.start_quat,
                                          "the orientation at home"))
    elif args.start_joints is not None:
        start = robot.check_configuration("--start-joints", args.start_joints, limits=True)
        start_text = "joints " + vec(start, Q_DIGITS)
    else:
        start, start_text = None, "home"
    position_only = bool(args.position_only)
    oriented = args.rpy is not None or args.quat is not None
    goal: Any
    if args.goal is not None:
        if robot.nv < 6 and not oriented and not position_only and args.motion == "ptp":
            # fewer than 6 joints cannot reach an arbitrary 6-D pose, and keeping the start
            # orientation at another position is in general one of those: position only
            position_only = True
            how = (f"any orientation (position only: {robot.name} has {robot.nv} joints, "
                   "too few for a full pose; give --rpy/--quat to ask for one)")
        else:
            how = _orientation_text(args.rpy, args.quat, "any orientation" if position_only
                                    else "the start orientation")
        if start is not None and not isinstance(start, np.ndarray) and not oriented:
            from ..robot.poses import pose

            goal = pose(args.goal)  # the start pose's orientation
            goal.rotation = start.rotation
        else:
            goal = _pose(robot, args.goal, args.rpy, args.quat,
                         robot.home if start is None else start)
        goal_text = f"pose xyz {vec(args.goal)} m, {how}"
    else:
        goal = [float(x) for x in args.goal_joints]
        goal_text = f"joints {vec(goal, Q_DIGITS)}"
    scene = None
    if args.scene is not None:
        from ..scene import load_scene

        try:
            scene = load_scene(args.scene)
        except InvalidInputError as exc:
            raise CliError(f"--scene: {exc}") from None
    ctx = Context(robot, goal, start, args, scene, args.collisions or "avoid", position_only)
    plan = motion.plan(ctx)
    _print_plan(plan, motion, start_text, goal_text)
    title = f"{robot.name}: {goal_text}, T = {plan.duration:.4f} s"
    for path in write_outputs(plan, dt, outputs, title):
        print(f"wrote     {path}")
    if args.show:
        from ..viz.server import show

        code = check_exit(plan)
        show(plan, wait=True)  # returns only when interrupted (Ctrl-C or SIGTERM)
        print(f"{PROG}: viewer stopped", file=sys.stderr)
        return EXIT_INTERRUPTED if code == EXIT_OK else code
    return check_exit(plan)


def _limit_arg(values: Sequence[float] | None) -> float | list[float] | None:
    # a plain list (not an array), so an error message shows [1.0, 2.0]
    if values is None:
        return None
    return float(values[0]) if len(values) == 1 else [float(v) for v in values]


def _cmd_axis(args: argparse.Namespace) -> int:
    from ..core.axis import plan_axis
    from ..core.profile import case_text

    prof = plan_axis(args.q0, args.q1, args.vmax, args.amax, args.jmax, args.smax)
    ph, pk = prof.phases, prof.peaks
    segs = 15 if prof.order == 4 else 7
    print(f"axis      {fmt(prof.q0)} -> {fmt(prof.q1)}  (order {prof.order}, {segs} segments)")
    print(f"duration  {prof.duration:.6f} s")
    print(f"phases    Ts {ph.Ts:.6f}  Tj {ph.Tj:.6f}  Ta {ph.Ta:.6f}  Tv {ph.Tv:.6f} [s]"
          "  (T = 8Ts + 4Tj + 2Ta + Tv)")
    print(f"case      {prof.case}  (limits reached: {case_text(prof.case, prof.order)})")
    snap = f"{fmt(pk.s)} [u/s⁴]" if prof.order == 4 else "- (jerk steps: Dirac impulses)"
    print(f"peaks     |v| {fmt(pk.v)} [u/s]  |a| {fmt(pk.a)} [u/s²]  |j| {fmt(pk.j)} [u/s³]"
          f"  |s| {snap}")
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    del args
    from ..robot.loading import bundled_robots, load_robot

    for name, info in bundled_robots().items():
        sm = load_robot(name).summary()  # the limits in force (URDF velocity if not set)
        print(f"{name}: {info.get('description', '')}")
        print(f"  dof {sm['dof']} (nq {sm['nq']}), end-effector frame {sm['ee_frame']}")
        print(f"  {'joint':<24}{'lower':>9}{'upper':>9}{'v':>8}{'a':>8}{'j':>8}{'s':>9}")
        for k, jn in enumerate(sm["joints"]):
            lo = sm["lower"][k] if k < len(sm["lower"]) else math.nan
            hi = sm["upper"][k] if k < len(sm["upper"]) else math.nan
            print(f"  {jn:<24}{lo:>9.4f}{hi:>9.4f}{sm['velocity'][k]:>8.3g}"
                  f"{sm['acceleration'][k]:>8.3g}{sm['jerk'][k]:>8.4g}{sm['snap'][k]:>9.5g}")
        print("  units: rad (m for prismatic joints), per s, s², s³, s⁴")
    return 0


def demo_plan() -> Any:
    """The demo's plan: UR5 from ``DEMO_START_XYZ`` to ``DEMO_GOAL_XYZ``, tool down."""
    from ..motion.ptp import plan_ptp
    from ..robot.loading import load_robot
    from ..robot.poses import pose

    robot = load_robot(DEMO_ROBOT)
    oMstart = pose(DEMO_START_XYZ, rpy=DEMO_RPY)
    oMgoal = pose(DEMO_GOAL_XYZ, rpy=DEMO_RPY)
    return plan_ptp(robot, oMgoal, oMstart)


def _cmd_demo(args: argparse.Namespace) -> int:
    out = pathlib.Path(args.out).expanduser()
    if out.exists() and not out.is_dir():
        raise CliError(f"--out: {out} exists as a file; give a folder")
    # both files are checked before planning or printing anything, written all or nothing
    png = plot_path("--out", out / "profiles.png")
    html_path = output_path("--out", out / "ur5_ptp.html")
    plan = demo_plan()
    _print_plan(plan, MOTIONS["ptp"], f"pose xyz {vec(DEMO_START_XYZ)} m, rpy {vec(DEMO_RPY)} rad",
                   f"pose xyz {vec(DEMO_GOAL_XYZ)} m, rpy {vec(DEMO_RPY)} rad")
    from ..plot import plot_profiles
    from ..viz.page import save_html

    title = f"scurve-ptp demo: UR5 Cartesian PTP, T = {plan.duration:.4f} s"
    outs = Outputs()
    try:
        outs.write("--out", png, lambda tmp: plot_profiles(plan, tmp, title=title))
        outs.write("--out", html_path, lambda tmp: save_html(plan, tmp))
        outs.commit()
    except BaseException:
        outs.abort()
        raise
    print(f"wrote     {png}")
    print(f"wrote     {html_path}  (open it in a browser, press Play; works offline)")
    return check_exit(plan)


def _add_demo_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="scurve-ptp-demo", metavar="DIR",
                   help="output folder (created; default ./scurve-ptp-demo)")


def _add_axis_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("q0", type=number, metavar="Q0", help="start position [u]")
    p.add_argument("q1", type=number, metavar="Q1", help="goal position [u]")
    p.add_argument("--vmax", type=number, required=True, help="velocity limit [u/s]")
    p.add_argument("--amax", type=number, required=True, help="acceleration limit [u/s^2]")
    p.add_argument("--jmax", type=number, required=True, help="jerk limit [u/s^3]")
    p.add_argument("--smax", type=number, default=None,
                    help="snap limit [u/s^4]; omit for the 3rd-order 7-segment profile")


def _add_no_arguments(p: argparse.ArgumentParser) -> None:
    del p


@dataclass(frozen=True)
class Command:
    """A sub-command: its ``help``, ``add_arguments(parser)``, ``run(args) -> exit code``,
    and keywords of its ``add_parser`` (``parser_options``)."""

    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
    parser_options: dict[str, Any] = field(default_factory=dict)


COMMANDS: dict[str, Command] = {
    "demo": Command("UR5 Cartesian PTP: check table, plot PNG, offline HTML",
                    _add_demo_arguments, _cmd_demo),
    "plan": Command("plan a robot move to a pose or joint goal (--motion ptp, lin, circ)",
                    _add_plan_arguments, _cmd_plan,
                    {"formatter_class": argparse.RawDescriptionHelpFormatter,
                     "epilog": _PLAN_EPILOG}),
    "axis": Command("one joint's S-curve: duration, phases, case, peaks",
                    _add_axis_arguments, _cmd_axis),
    "robots": Command("list the bundled robots (DoF, frame, limits)", _add_no_arguments,
                      _cmd_robots),
    "run": Command("plan a program file (TOML steps, blended through their via points)",
                   add_run_arguments, cmd_run),
}
"""The sub-commands by name, in the order ``--help`` lists them."""
