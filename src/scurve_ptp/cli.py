"""The ``scurve-ptp`` command line (``python -m scurve_ptp`` too).

Sub-commands:

* ``demo`` — a UR5 Cartesian point-to-point move between two fixed poses: prints the check
  table, writes a profile plot (PNG) and an offline Meshcat page (HTML).
* ``plan`` — plan a move of a bundled robot or a URDF to a pose or a joint goal; prints the
  summary and writes samples (CSV / JSON / NPZ), a plot and a page on request.
* ``axis`` — one joint's S-curve: duration, phase times, profile type, peaks (core only:
  no Pinocchio import, fast).
* ``robots`` — the bundled robots with their DoF, end-effector frame and limits.

Exit codes (also in ``scurve-ptp --help``): 0 success; 1 the plan's check failed (its table
is printed); 2 bad input, an output path that cannot be written, or no IK solution — one line
``scurve-ptp: error: ...`` on stderr; 3 internal error (a bug: the traceback is printed, then
one line ``scurve-ptp: internal error: ...``); 130 interrupted (Ctrl-C, SIGTERM, also the
end of ``--show``); 141 the output pipe was closed (``| head``).

Outputs are all or nothing: every path is checked before planning, every file is written to
a temporary file beside its target, and only when all are complete are they renamed onto
their paths; on any failure no new file or folder is left behind.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import math
import os
import pathlib
import re
import sys
import tempfile
import traceback
from collections.abc import Iterator, Sequence
from typing import Any, NoReturn

import numpy as np

from .errors import ScurvePtpError

PROG = "scurve-ptp"

# The embedded demo: UR5 (frame tool0, base at the origin), tool pointing straight down,
# from a pose in front-right of the base to one front-left and lower. Both are well inside
# the 0.85 m reach and away from the wrist and shoulder singularities.
DEMO_ROBOT = "ur5"
DEMO_START_XYZ = (0.40, -0.30, 0.40)  # [m]
DEMO_GOAL_XYZ = (0.30, 0.35, 0.25)  # [m]
DEMO_RPY = (math.pi, 0.0, 0.0)  # [rad] roll-pitch-yaw of tool0: z axis down
DEMO_DT = 0.002  # [s]
DEFAULT_DT = 0.002  # [s] sample period of --csv/--json/--npz (500 Hz)

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
EXIT_INTERRUPTED, EXIT_BROKEN_PIPE = 130, 141  # 128 + SIGINT, 128 + SIGPIPE, as a shell says
EXIT_CODES = ("exit codes:\n"
              "  0  success\n"
              "  1  the plan's check failed (its table is printed)\n"
              "  2  bad input, an output path that cannot be written, or no IK solution\n"
              "     (one line 'scurve-ptp: error: ...' on stderr)\n"
              "  3  internal error, a bug: traceback, then 'scurve-ptp: internal error: ...'\n"
              "  130  interrupted (Ctrl-C, SIGTERM; also how --show ends)\n"
              "  141  the output pipe was closed")


class CliError(ScurvePtpError):
    """A command-line usage error whose message is printed as it is (exit code 2)."""


# A number, negative and in scientific notation too: -1e-1 is a value, not an option.
_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    """argparse with one error prefix (``scurve-ptp: error:``, exit code 2), no prefix
    matching of options (``--start`` is not ``--start-joints``), and negative numbers in
    any notation read as values."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NUMBER  # argparse's own: plain decimals only

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{PROG}: error: {message} (see '{self.prog} --help')\n")

    def parse_known_args(self, args: Any = None, namespace: Any = None) -> Any:
        # an unknown option is the error to report, not the required one it was meant as
        for token in list(args) if args is not None else []:
            token = str(token)
            if token == "--":
                break
            if token.startswith("-") and not _NUMBER.match(token) and token != "-":
                name = token.split("=", 1)[0]
                if name not in self._option_string_actions and self._subparsers is None:
                    close = difflib.get_close_matches(name, list(self._option_string_actions),
                                                      n=1)
                    hint = f" (did you mean {close[0]}?)" if close else ""
                    self.error(f"unknown option {name}{hint}")
        return super().parse_known_args(args, namespace)


def _build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Time-optimal jerk-continuous S-curve point-to-point "
                "motion for robots (Wu & Zhang 2023), with IK, checks, plots and Meshcat.",
                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EXIT_CODES)
    from . import __version__

    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    d = sub.add_parser("demo", help="UR5 Cartesian PTP: check table, plot PNG, offline HTML")
    d.add_argument("--out", default="scurve-ptp-demo", metavar="DIR",
                   help="output folder (created; default ./scurve-ptp-demo)")

    pl = sub.add_parser(
        "plan", help="plan a robot move to a pose or joint goal",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n"
        "  scurve-ptp plan --robot ur5 --goal 0.4 0.1 0.4 --rpy 3.14159 0 0 --csv ur5.csv\n"
        "  scurve-ptp plan --robot panda --goal 0.5 0.2 0.35 --quat 1 0 0 0 "
        "--tcp-speed-limit 0.3 --html panda.html\n"
        "  scurve-ptp plan --robot arm.urdf --ee-frame tool0 --acceleration 3 --jerk 30 "
        "--snap 600 --goal-joints 0 -1 1 0 0 0 --plot arm.png\n"
        "  scurve-ptp plan --robot paper5dof --goal 0.4 0.1 0.3 --position-only\n\n"
        "output files: missing parent folders are created; every output path is checked\n"
        "before planning; two outputs may not name the same file.\n\n" + EXIT_CODES)
    pl.add_argument("--robot", required=True, metavar="NAME|URDF",
                    help="bundled robot name (see 'scurve-ptp robots') or a URDF file")
    pl.add_argument("--ee-frame", metavar="FRAME", help="end-effector frame (URDF)")
    pl.add_argument("--package-dir", action="append", default=None, metavar="DIR",
                    help="folder that package:// mesh paths resolve in (repeatable)")
    for name, unit in (("velocity", "rad/s"), ("acceleration", "rad/s^2"),
                       ("jerk", "rad/s^3"), ("snap", "rad/s^4")):
        pl.add_argument(f"--{name}", type=float, nargs="+", metavar="X",
                        help=f"{name} limit [{unit}]: one value or one per joint")
    goal = pl.add_mutually_exclusive_group(required=True)
    goal.add_argument("--goal", type=float, nargs=3, metavar=("X", "Y", "Z"),
                      help="goal position of the end-effector frame [m] (world)")
    goal.add_argument("--goal-joints", type=float, nargs="+", metavar="Q",
                      help="goal configuration [rad | m]: the robot's nq Pinocchio "
                      "coordinates (a continuous joint as its cos, sin), or for a robot with "
                      "continuous joints (nq > nv) one angle [rad] per joint, nv values "
                      "('scurve-ptp robots' lists dof = nv and nq)")
    rot = pl.add_mutually_exclusive_group()
    rot.add_argument("--rpy", type=float, nargs=3, metavar=("R", "P", "Y"),
                     help="goal orientation as roll, pitch, yaw [rad] (default: keep the "
                     "start orientation; robots with fewer than 6 joints: position only)")
    rot.add_argument("--quat", type=float, nargs=4, metavar=("X", "Y", "Z", "W"),
                     help="goal orientation as a quaternion (x, y, z, w)")
    pl.add_argument("--start-joints", type=float, nargs="+", metavar="Q",
                    help="start configuration [rad | m]: the robot's nq Pinocchio "
                    "coordinates (a continuous joint as its cos, sin) (default: home)")
    pl.add_argument("--position-only", action="store_true",
                    help="with --goal: reach the position in any orientation (the default "
                    "for robots with fewer than 6 joints when no --rpy/--quat is given)")
    pl.add_argument("--motion", choices=("ptp", "lin"), default="ptp",
                    help="ptp (default): point to point in joint space; lin: the TCP on the "
                    "straight line (orientation by slerp), joint limits held by a time stretch")
    pl.add_argument("--tcp-velocity", type=float, default=0.25, metavar="V",
                    help="lin: TCP speed limit [m/s] (default 0.25)")
    pl.add_argument("--tcp-acceleration", type=float, default=1.0, metavar="A",
                    help="lin: TCP acceleration limit [m/s^2] (default 1)")
    pl.add_argument("--tcp-jerk", type=float, default=10.0, metavar="J",
                    help="lin: TCP jerk limit [m/s^3] (default 10)")
    pl.add_argument("--tcp-snap", type=float, default=None, metavar="S",
                    help="lin: TCP snap limit [m/s^4] (default jerk^2 / acceleration)")
    pl.add_argument("--sync", choices=("time", "phase", "none"), default=None,
                    help="ptp: joint synchronisation (default: time)")
    pl.add_argument("--order", type=int, choices=(3, 4), default=4,
                    help="4: 15-segment snap-limited (default); 3: 7-segment jerk-limited")
    pl.add_argument("--dt", type=float, default=DEFAULT_DT, metavar="S",
                    help=f"sample period of the outputs [s] (default {DEFAULT_DT})")
    pl.add_argument("--tcp-speed-limit", type=float, metavar="V",
                    help="limit of the end-effector speed [m/s]")
    pl.add_argument("--velocity-scaling", type=float, default=1.0, metavar="K",
                    help="speed override, 0 < K <= 1: the same motion, exactly 1/K times longer")
    pl.add_argument("--acceleration-scaling", type=float, default=1.0, metavar="K",
                    help="scale of the acceleration limits (jerk K^1.5, snap K^2), 0 < K <= 1")
    pl.add_argument("--scene", metavar="FILE.toml", help="obstacles to avoid (boxes, spheres, "
                    "cylinders, capsules, meshes, planes; see examples/scene.toml)")
    pl.add_argument("--clearance", type=float, default=0.0, metavar="M",
                    help="smallest distance between the robot's links and the scene [m] "
                    "(default 0)")
    pl.add_argument("--collisions", choices=("avoid", "report", "ignore"), default=None,
                    help="avoid (default): plan the fastest IK candidate whose motion is "
                    "proven collision-free (continuous check, self-collisions and the scene); "
                    "report: plan the fastest and report (exit 1 if it collides); ignore")
    pl.add_argument("--csv", metavar="FILE", help="write samples t, q, v, a, j, s as CSV")
    pl.add_argument("--json", metavar="FILE", help="write samples as JSON")
    pl.add_argument("--npz", metavar="FILE", help="write samples as numpy .npz")
    pl.add_argument("--ros-yaml", metavar="FILE", help="write a ROS 2 trajectory_msgs/"
                    "JointTrajectory as YAML (dense, one point per --dt)")
    pl.add_argument("--ros-json", metavar="FILE", help="write a ROS 2 trajectory_msgs/"
                    "JointTrajectory as JSON (dense, one point per --dt)")
    pl.add_argument("--plot", metavar="FILE", help="write the profile plot; the extension "
                    "picks the format: .png, .pdf, .svg, .jpg")
    pl.add_argument("--html", metavar="FILE", help="write the offline Meshcat page")
    pl.add_argument("--show", action="store_true",
                    help="play the plan in a live Meshcat viewer (127.0.0.1) until Ctrl-C")

    ax = sub.add_parser("axis", help="one joint's S-curve: duration, phases, case, peaks")
    ax.add_argument("q0", type=float, metavar="Q0", help="start position [u]")
    ax.add_argument("q1", type=float, metavar="Q1", help="goal position [u]")
    ax.add_argument("--vmax", type=float, required=True, help="velocity limit [u/s]")
    ax.add_argument("--amax", type=float, required=True, help="acceleration limit [u/s^2]")
    ax.add_argument("--jmax", type=float, required=True, help="jerk limit [u/s^3]")
    ax.add_argument("--smax", type=float, default=None,
                    help="snap limit [u/s^4]; omit for the 3rd-order 7-segment profile")

    sub.add_parser("robots", help="list the bundled robots (DoF, frame, limits)")
    return p


# -- helpers ---------------------------------------------------------------------------------
def _fmt(x: float) -> str:
    return "inf" if math.isinf(x) else f"{x:.6g}"


def _vec(x: Any) -> str:
    return "[" + ", ".join(f"{float(v):.4f}" for v in np.asarray(x).reshape(-1)) + "]"


def _limit_arg(values: Sequence[float] | None) -> float | list[float] | None:
    # a plain list (not an array), so an error message shows [1.0, 2.0]
    if values is None:
        return None
    return float(values[0]) if len(values) == 1 else [float(v) for v in values]


def _output_path(flag: str, value: str | os.PathLike[str]) -> pathlib.Path:
    """Check before planning that an output file can be written; nothing is left behind.

    The nearest existing ancestor must be a folder in which the missing folders and a file
    can be created: a probe creates them and removes them again (they are created for good
    when the outputs are written, and removed if writing fails). A symlink is followed: the
    file it points to is the one written.

    Raises:
        CliError: The path is an existing folder, an ancestor is a file, a symlink loop, or
            the folder or file cannot be created.
    """
    path = pathlib.Path(value).expanduser()
    if path.is_dir():
        raise CliError(f"{flag}: {path} is a folder; give a file path")
    for folder in path.absolute().parents:  # the nearest existing ancestor must be a folder
        if folder.exists():
            if not folder.is_dir():
                raise CliError(f"{flag}: cannot write {path}: {folder} is a file, not a folder")
            break
    if path.is_symlink():
        existed = path.exists()
        try:
            with path.open("ab"):  # follows the link; a loop fails here
                pass
        except OSError as exc:
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        if not existed:
            with contextlib.suppress(OSError):
                pathlib.Path(os.path.realpath(path)).unlink()
        path = pathlib.Path(os.path.realpath(path))
    _probe(flag, path)
    return path


def _probe(flag: str, path: pathlib.Path) -> None:
    """Create the missing folders of ``path`` and a temporary file beside it, then remove
    them again: a folder that cannot be created or written fails here, before planning."""
    created: list[pathlib.Path] = []
    try:
        for folder in reversed([f for f in path.absolute().parents if not f.exists()]):
            folder.mkdir()
            created.append(folder)
        if path.exists() and not path.is_file():
            return  # a device or FIFO is written directly
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".probe")
        os.close(fd)
        os.unlink(tmp)
        if path.exists() and not os.access(path, os.W_OK):
            raise PermissionError(13, "Permission denied")
    except OSError as exc:
        raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
    finally:
        for folder in reversed(created):
            with contextlib.suppress(OSError):
                folder.rmdir()


class _Outputs:
    """All-or-nothing output files: :meth:`temp` gives a temporary path beside each target
    (its folders created and remembered); :meth:`commit` renames them all onto their
    targets; :meth:`abort` removes the temporary files and the folders it created."""

    def __init__(self) -> None:
        self.pending: list[tuple[str, pathlib.Path, pathlib.Path]] = []
        self.created: list[pathlib.Path] = []

    def temp(self, flag: str, path: pathlib.Path) -> pathlib.Path:
        if path.exists() and not path.is_file():  # /dev/null, a FIFO: written directly
            return path
        missing = [f for f in path.absolute().parents if not f.exists()]
        try:
            for folder in reversed(missing):
                folder.mkdir()
                self.created.append(folder)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.",
                                       suffix=f".tmp{path.suffix}")
            os.close(fd)
        except OSError as exc:
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        self.pending.append((flag, path, pathlib.Path(tmp)))
        return pathlib.Path(tmp)

    def commit(self) -> list[pathlib.Path]:
        for flag, path, tmp in self.pending:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        done = [path for _, path, _ in self.pending]
        self.pending, self.created = [], []
        return done

    def abort(self) -> None:
        for _, _, tmp in self.pending:
            with contextlib.suppress(OSError):
                tmp.unlink()
        for folder in reversed(self.created):
            with contextlib.suppress(OSError):
                folder.rmdir()
        self.pending, self.created = [], []

    def write(self, flag: str, path: pathlib.Path, fn: Any) -> None:
        """``fn(tmp_path)`` writes the output; an OSError names the option and the path."""
        tmp = self.temp(flag, path)
        try:
            fn(tmp)
        except OSError as exc:
            if exc.filename is not None and str(exc.filename) == str(tmp):
                exc.filename = str(path)
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None


_OUTPUT_FLAGS = ("--csv", "--json", "--npz", "--ros-yaml", "--ros-json", "--plot", "--html")
_SAMPLE_FORMATS = {"--csv": ".csv", "--json": ".json", "--npz": ".npz",
                   "--ros-yaml": ".yaml", "--ros-json": ".ros2.json"}


def _dest(flag: str) -> str:
    """The argparse attribute of an option: ``--ros-yaml`` -> ``ros_yaml``."""
    return flag[2:].replace("-", "_")


def _distinct_outputs(values: dict[str, str | os.PathLike[str] | None]) -> None:
    """Reject two output options that name the same file (the later would overwrite it).

    Paths are compared after ``~`` expansion and ``os.path.realpath`` (``a/../o.csv`` and a
    symlink to the same file are the same path); two existing files are also compared with
    ``os.path.samefile`` (hard links).

    Raises:
        CliError: Two options name the same file.
    """
    seen: list[tuple[str, pathlib.Path, str]] = []
    for flag, value in values.items():
        if not value:
            continue
        path = pathlib.Path(value).expanduser()
        real = os.path.realpath(path)  # never raises (a symlink loop is left to _output_path)
        for other, prev, prev_real in seen:
            same = real == prev_real
            if not same:
                with contextlib.suppress(OSError, ValueError):
                    same = path.is_file() and prev.is_file() and os.path.samefile(path, prev)
            if same:
                raise CliError(f"{flag}: {path} is also the {other} output; give each "
                               "output its own file")
        seen.append((flag, path, real))


def _plot_path(flag: str, value: str | os.PathLike[str]) -> pathlib.Path:
    from .errors import InvalidInputError
    from .plot import figure_path

    try:
        figure_path(value)
    except InvalidInputError as exc:
        raise CliError(f"{flag}: {exc}") from None
    return _output_path(flag, value)


@contextlib.contextmanager
def _native_stderr_held() -> Iterator[None]:
    """Hold what native code (urdfdom, Pinocchio) writes to fd 2 during the block.

    If the block raises a :class:`ScurvePtpError`, the held text is dropped — the error's
    one line says what went wrong (e.g. a malformed URDF, which urdfdom also reports in two
    lines of its own). Otherwise (success, or any other exception) it is written out after
    the block, so no warning is lost.
    """
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable fd 2: nothing to hold
        yield
        return
    keep = True
    with tempfile.TemporaryFile() as held:
        os.dup2(held.fileno(), 2)
        try:
            yield
        except ScurvePtpError:
            keep = False
            raise
        finally:
            with contextlib.suppress(OSError, ValueError):
                sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            if keep:
                held.seek(0)
                data = held.read()
                if data:
                    os.write(2, data)


def _write_samples(plan: Any, dt: float, paths: dict[str, pathlib.Path],
                   outs: _Outputs) -> None:
    """Write the plan's samples (made once) to each path, in the format of its flag
    (``--csv`` → ``.csv``, ``--ros-yaml`` → ROS 2 YAML), through ``outs`` (temporary files,
    renamed at the end)."""
    from .export import write

    if not paths:
        return
    samples = plan.sample(dt)
    for flag, path in paths.items():
        outs.write(flag, path, lambda tmp, f=flag: write(plan, tmp, dt=dt,
                                                         fmt=_SAMPLE_FORMATS[f],
                                                         samples=samples))


def _print_endpoints(plan: Any, start_text: str, goal_text: str) -> None:
    """The summary's first lines, common to every motion type: robot, start, goal."""
    robot = plan.robot
    print(f"robot     {robot.name} (frame {robot.ee_frame}, nq {robot.nq}, nv {robot.nv})")
    print(f"start     {start_text}")
    print(f"          q_start {_vec(plan.q_start)}")
    print(f"goal      {goal_text}")
    print(f"          q_goal  {_vec(plan.q_goal)}")


def _print_summary(plan: Any, start_text: str, goal_text: str) -> None:
    traj = plan.trajectory
    robot = plan.robot
    _print_endpoints(plan, start_text, goal_text)
    cands = tuple(plan.candidates)
    if plan.goal_pose is not None and cands:
        others = ", ".join(f"{float(c.duration):.4f}" for c in cands[1:6]) or "none"
        if len(cands) > 6:
            others += ", …"
        print(f"IK        {len(cands)} distinct goal solution(s); chosen the fastest, "
              f"{float(cands[0].duration):.4f} s (others: {others} s)")
    stretch = "" if plan.time_scale == 1.0 else \
        f", stretched x{plan.time_scale:.4f} for the TCP speed limit"
    print(f"duration  {plan.duration:.6f} s  (order {traj.order}, sync {traj.sync}{stretch})")
    from .export import coordinate_names

    _, vn = coordinate_names(robot)
    w = max(len(n) for n in vn) + 2
    from .core.profile import case_text

    what = {"time": "limits each joint's own optimal profile reaches, before the "
                    "stretch to the slowest",
            "phase": "limits the shared path profile reaches",
            "none": "limits each joint reaches"}.get(traj.sync, "")
    print(f"profile   {what}:")
    print("          " + "\n          ".join(
        f"{vn[k]:<{w}}{case_text(ax.case, traj.order)}" for k, ax in enumerate(traj.axes)))
    print()
    print(plan.check)


def _print_lin_summary(plan: Any, start_text: str, goal_text: str) -> None:
    from .core.profile import case_text

    _print_endpoints(plan, start_text, goal_text)
    stretch = "" if plan.time_scale == 1.0 else \
        f", stretched x{plan.time_scale:.4f} for the joint limits (Cartesian " \
        f"{plan.cartesian_duration:.6f} s)"
    print(f"duration  {plan.duration:.6f} s  ({plan.label}{stretch})")
    print(f"path      limits reached: {case_text(plan.profile.case, plan.order)}")
    print()
    print(plan.check)


# -- commands --------------------------------------------------------------------------------
def _cmd_axis(args: argparse.Namespace) -> int:
    from .core.axis import plan_axis
    from .core.profile import case_text

    prof = plan_axis(args.q0, args.q1, args.vmax, args.amax, args.jmax, args.smax)
    ph, pk = prof.phases, prof.peaks
    segs = 15 if prof.order == 4 else 7
    print(f"axis      {_fmt(prof.q0)} -> {_fmt(prof.q1)}  (order {prof.order}, {segs} segments)")
    print(f"duration  {prof.duration:.6f} s")
    print(f"phases    Ts {ph.Ts:.6f}  Tj {ph.Tj:.6f}  Ta {ph.Ta:.6f}  Tv {ph.Tv:.6f} [s]"
          "  (T = 8Ts + 4Tj + 2Ta + Tv)")
    print(f"case      {prof.case}  (limits reached: {case_text(prof.case, prof.order)})")
    snap = f"{_fmt(pk.s)} [u/s⁴]" if prof.order == 4 else "- (jerk steps: Dirac impulses)"
    print(f"peaks     |v| {_fmt(pk.v)} [u/s]  |a| {_fmt(pk.a)} [u/s²]  |j| {_fmt(pk.j)} [u/s³]"
          f"  |s| {snap}")
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    del args
    from .robot.loading import bundled_robots, load_robot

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


def _oMgoal(robot: Any, xyz: Sequence[float], rpy: Sequence[float] | None,
            quat: Sequence[float] | None, q_start: np.ndarray) -> Any:
    from .robot.poses import pose

    if rpy is None and quat is None:  # keep the start orientation
        oMdes = pose(xyz)
        oMdes.rotation = robot.fk(q_start).rotation
        return oMdes
    return pose(xyz, quat=quat, rpy=rpy)


_PTP_ONLY = {"--sync": lambda a: a.sync is not None,
             "--acceleration-scaling": lambda a: a.acceleration_scaling != 1.0,
             "--tcp-speed-limit": lambda a: a.tcp_speed_limit is not None,
             "--position-only": lambda a: a.position_only}
_LIN_ONLY = {"--tcp-velocity": lambda a: a.tcp_velocity != 0.25,
             "--tcp-acceleration": lambda a: a.tcp_acceleration != 1.0,
             "--tcp-jerk": lambda a: a.tcp_jerk != 10.0,
             "--tcp-snap": lambda a: a.tcp_snap is not None}


def _check_motion_options(args: argparse.Namespace) -> None:
    """Options of the other motion type are refused, not silently ignored."""
    other = _PTP_ONLY if args.motion == "lin" else _LIN_ONLY
    given = [flag for flag, used in other.items() if used(args)]
    if given:
        raise CliError(f"{given[0]} does not apply to --motion {args.motion}"
                       + (" (LIN plans the TCP on its line: use --tcp-velocity etc.)"
                          if args.motion == "lin" else " (it is a --motion lin option)"))


def _cmd_plan(args: argparse.Namespace) -> int:
    from .errors import InvalidInputError
    from .robot.loading import load_robot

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
    _check_motion_options(args)
    # every output path is checked (and its folder created) before any planning or printing
    _distinct_outputs({flag: getattr(args, _dest(flag)) for flag in _OUTPUT_FLAGS})
    outputs = {flag: _output_path(flag, getattr(args, _dest(flag)))
               for flag in (*_SAMPLE_FORMATS, "--html") if getattr(args, _dest(flag))}
    if args.plot:
        outputs["--plot"] = _plot_path("--plot", args.plot)
    with _native_stderr_held():  # a malformed URDF: our one line, not urdfdom's two
        robot = load_robot(
            args.robot, ee_frame=args.ee_frame,
            package_dirs=tuple(args.package_dir) if args.package_dir else None,
            velocity=_limit_arg(args.velocity), acceleration=_limit_arg(args.acceleration),
            jerk=_limit_arg(args.jerk), snap=_limit_arg(args.snap),
        )
    from .motion.ptp import plan_ptp

    if args.start_joints is None:
        start = None
        q_ref = robot.home
        start_text = "home"
    else:
        start = robot.check_configuration("--start-joints", args.start_joints, limits=True)
        q_ref = start
        start_text = "joints " + _vec(start)
    position_only = bool(args.position_only)
    oriented = args.rpy is not None or args.quat is not None
    if args.goal is not None:
        if robot.nv < 6 and not oriented and not position_only:
            # fewer than 6 joints cannot reach an arbitrary 6-D pose, and keeping the start
            # orientation at another position is in general one of those: position only
            position_only = True
            how = (f"any orientation (position only: {robot.name} has {robot.nv} joints, "
                   "too few for a full pose; give --rpy/--quat to ask for one)")
        else:
            how = ("rpy " + _vec(args.rpy) + " rad") if args.rpy is not None else (
                "quat " + _vec(args.quat) if args.quat is not None else
                ("any orientation" if position_only else "the start orientation"))
        goal: Any = _oMgoal(robot, args.goal, args.rpy, args.quat, np.asarray(q_ref))
        goal_text = f"pose xyz {_vec(args.goal)} m, {how}"
    else:
        goal = [float(x) for x in args.goal_joints]
        goal_text = f"joints {_vec(goal)}"
    scene = None
    if args.scene is not None:
        from .scene import load_scene

        try:
            scene = load_scene(args.scene)
        except InvalidInputError as exc:
            raise CliError(f"--scene: {exc}") from None
    collisions = args.collisions or "avoid"
    if args.motion == "lin":
        from .motion.lin import plan_lin

        plan: Any = plan_lin(robot, goal, start, tcp_velocity=args.tcp_velocity,
                             tcp_acceleration=args.tcp_acceleration, tcp_jerk=args.tcp_jerk,
                             tcp_snap=args.tcp_snap, order=args.order,
                             velocity_scaling=args.velocity_scaling, scene=scene,
                             clearance=args.clearance, collisions=collisions)
        _print_lin_summary(plan, start_text, goal_text)
    else:
        # an IKError for a full pose on < 6 joints already suggests --position-only
        plan = plan_ptp(robot, goal, start, sync=args.sync or "time", order=args.order,
                        velocity_scaling=args.velocity_scaling,
                        acceleration_scaling=args.acceleration_scaling,
                        tcp_speed_limit=args.tcp_speed_limit, position_only=position_only,
                        scene=scene, clearance=args.clearance, collisions=collisions)
        _print_summary(plan, start_text, goal_text)
    outs = _Outputs()
    try:
        _write_samples(plan, dt, {f: outputs[f] for f in _SAMPLE_FORMATS if f in outputs},
                       outs)
        if "--plot" in outputs:
            from .plot import plot_profiles

            title = f"{robot.name}: {goal_text}, T = {plan.duration:.4f} s"
            outs.write("--plot", outputs["--plot"],
                       lambda tmp: plot_profiles(plan, tmp, title=title))
        if "--html" in outputs:
            from .viz.page import save_html

            outs.write("--html", outputs["--html"], lambda tmp: save_html(plan, tmp))
        written = outs.commit()
    except BaseException:
        outs.abort()
        raise
    for path in written:
        print(f"wrote     {path}")
    if args.show:
        from .viz.server import show

        code = _check_exit(plan)
        show(plan, wait=True)  # returns only when interrupted (Ctrl-C or SIGTERM)
        print(f"{PROG}: viewer stopped", file=sys.stderr)
        return EXIT_INTERRUPTED if code == EXIT_OK else code
    return _check_exit(plan)


def _check_exit(plan: Any) -> int:
    if getattr(plan.check, "ok", True):
        return EXIT_OK
    print(f"{PROG}: check FAILED: the plan does not meet the tolerances above",
          file=sys.stderr)
    return EXIT_CHECK_FAILED


def demo_plan() -> Any:
    """The demo's plan: UR5 from ``DEMO_START_XYZ`` to ``DEMO_GOAL_XYZ``, tool down."""
    from .motion.ptp import plan_ptp
    from .robot.loading import load_robot
    from .robot.poses import pose

    robot = load_robot(DEMO_ROBOT)
    oMstart = pose(DEMO_START_XYZ, rpy=DEMO_RPY)
    oMgoal = pose(DEMO_GOAL_XYZ, rpy=DEMO_RPY)
    return plan_ptp(robot, oMgoal, oMstart)


def _cmd_demo(args: argparse.Namespace) -> int:
    out = pathlib.Path(args.out).expanduser()
    if out.exists() and not out.is_dir():
        raise CliError(f"--out: {out} exists as a file; give a folder")
    # both files are checked before planning or printing anything, written all or nothing
    png = _plot_path("--out", out / "profiles.png")
    html_path = _output_path("--out", out / "ur5_ptp.html")
    plan = demo_plan()
    _print_summary(plan, f"pose xyz {_vec(DEMO_START_XYZ)} m, rpy {_vec(DEMO_RPY)} rad",
                   f"pose xyz {_vec(DEMO_GOAL_XYZ)} m, rpy {_vec(DEMO_RPY)} rad")
    from .plot import plot_profiles
    from .viz.page import save_html

    title = f"scurve-ptp demo: UR5 Cartesian PTP, T = {plan.duration:.4f} s"
    outs = _Outputs()
    try:
        outs.write("--out", png, lambda tmp: plot_profiles(plan, tmp, title=title))
        outs.write("--out", html_path, lambda tmp: save_html(plan, tmp))
        outs.commit()
    except BaseException:
        outs.abort()
        raise
    print(f"wrote     {png}")
    print(f"wrote     {html_path}  (open it in a browser, press Play; works offline)")
    return _check_exit(plan)


# Python argument names in error messages -> the command-line option they came from
_FLAGS = {
    **{("axis", k): v for k, v in (("q0", "Q0"), ("q1", "Q1"))},
    **{("plan", k): v for k, v in (
        ("name_or_urdf", "--robot"), ("ee_frame", "--ee-frame"), ("velocity", "--velocity"),
        ("acceleration", "--acceleration"), ("jerk", "--jerk"), ("snap", "--snap"),
        ("goal", "--goal/--goal-joints"), ("start", "--start-joints"), ("xyz", "--goal"),
        ("quat", "--quat"), ("rpy", "--rpy"), ("velocity_scaling", "--velocity-scaling"),
        ("acceleration_scaling", "--acceleration-scaling"),
        ("tcp_speed_limit", "--tcp-speed-limit"), ("vmax", "--velocity"),
        ("amax", "--acceleration"), ("jmax", "--jerk"), ("smax", "--snap"),
        ("scene", "--scene"), ("clearance", "--clearance"), ("collisions", "--collisions"))},
}

_COMMANDS = {"demo": _cmd_demo, "plan": _cmd_plan, "axis": _cmd_axis, "robots": _cmd_robots}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``scurve-ptp`` command line.

    Args:
        argv: Arguments without the program name; ``None`` for ``sys.argv[1:]``.

    Returns:
        Exit code: 0 success; 1 the plan's check failed; 2 bad input, an output path that
        cannot be written, or no IK solution (one line on stderr); 3 internal error (a bug:
        traceback and one line on stderr); 130 interrupted.
    """
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, argparse errors (code 2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_BAD_INPUT
    try:
        return _COMMANDS[args.command](args)
    except BrokenPipeError:  # e.g. `scurve-ptp plan ... | head`: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except ScurvePtpError as exc:  # InvalidInputError, IKError, CliError: the user's input
        msg = " ".join(str(exc).split()) or type(exc).__name__
        flag = _FLAGS.get((args.command, str(getattr(exc, "argument", ""))))
        if flag == "--goal/--goal-joints":  # the one of the two that was given
            flag = "--goal" if getattr(args, "goal_joints", None) is None else "--goal-joints"
        if flag == "--start-joints" and getattr(args, "start_joints", None) is None:
            flag = None  # the start was the robot's home, not an option
        if flag:
            msg = f"{flag}: {msg}"
        print(f"{PROG}: error: {msg}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # a file that cannot be read or written (names the file)
        msg = " ".join(str(exc).split()) or type(exc).__name__
        print(f"{PROG}: error: {msg}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # a bug: never disguised as bad input
        traceback.print_exc()
        msg = " ".join(str(exc).split())
        print(f"{PROG}: internal error: {type(exc).__name__}: {msg} (a bug in scurve-ptp; "
              "please report it with the traceback above)", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
