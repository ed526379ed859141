"""The ``run`` sub-command: plan a program file (TOML steps, :mod:`scurve_ptp.motion.program`)
as one blended motion and write the outputs of ``plan``."""

from __future__ import annotations

import argparse
import math
import sys

from .common import EXIT_INTERRUPTED, EXIT_OK, PROG, CliError, check_exit, native_stderr_held
from .numbers import number
from .outputs import add_output_options, check_outputs, write_outputs

__all__ = ["add_run_arguments", "cmd_run"]

DEFAULT_DT = 0.002  # [s] sample period of the sample files (as plan's)


def add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("program", metavar="PROGRAM.toml",
                   help="the program: one [[step]] table per step (see "
                   "examples/pick_and_place.toml)")
    p.add_argument("--robot", metavar="NAME|URDF", default=None,
                   help="bundled robot name or URDF file (default: the program's robot)")
    p.add_argument("--start-joints", type=number, nargs="+", metavar="Q",
                   help="start configuration [rad | m] (default: the program's start, else "
                   "home)")
    p.add_argument("--order", type=int, choices=(3, 4), default=None,
                   help="4 (C3, snap-limited) or 3 (C2); default: the program's, else 4")
    p.add_argument("--collisions", choices=("avoid", "report", "ignore"), default=None,
                   help="default: the program's, else avoid (every step and blend proven "
                   "free; a blend that is not shrinks towards an exact stop)")
    p.add_argument("--strict", action="store_true",
                   help="refuse a blend radius above half of a neighbouring step (default: "
                   "shrink it, reported)")
    p.add_argument("--dt", type=number, default=DEFAULT_DT, metavar="S",
                   help=f"sample period of the outputs [s] (default {DEFAULT_DT})")
    add_output_options(p)
    p.add_argument("--show", action="store_true",
                   help="open the live viewer (until Ctrl-C)")


def cmd_run(args: argparse.Namespace) -> int:
    from ..errors import InvalidInputError
    from ..motion.program import load_program
    from ..motion.sequence import plan_sequence
    from ..robot.loading import load_robot

    dt = float(args.dt)
    if not (dt > 0.0 and math.isfinite(dt)):
        raise InvalidInputError("--dt", args.dt, "0 < dt < inf [s]")
    outputs = check_outputs(args)  # before any planning or printing
    prog = load_program(args.program)
    name = args.robot or prog.robot
    if name is None:
        raise CliError("--robot: the program names no robot (robot = \"...\"); give --robot")
    with native_stderr_held():
        robot = load_robot(name)
    start = prog.start
    if args.start_joints is not None:
        start = robot.check_configuration("--start-joints", args.start_joints, limits=True)
    opts = dict(prog.options)
    for key in ("order", "collisions"):
        if getattr(args, key) is not None:
            opts[key] = getattr(args, key)
    plan = plan_sequence(robot, prog.steps, start, strict=bool(args.strict), **opts)
    print(f"program   {prog.path} ({len(plan.steps)} steps), robot {robot.name}")
    print("step  kind  span [s]            blend asked  used [m]  blend [s]")
    for i, s in enumerate(plan.steps):
        blend = "stop" if s.blend_start is None else f"{s.blend_start:.4f} - {s.blend_end:.4f}"
        print(f"{i:>4}  {s.kind.upper():<4}  {s.start:8.4f} - {s.end:8.4f}  "
              f"{s.blend_asked:11.4g}  {s.blend_used:8.4g}  {blend}")
        if s.note:
            print(f"      note: {s.note}")
    print(f"cycle     {plan.duration:.6f} s (stop and go {plan.stop_and_go_duration:.6f} s, "
          f"saving {100 * plan.cycle_time_saving:.1f} %), order {plan.order}")
    print(plan.check)
    title = f"{robot.name}: {prog.path.name if prog.path else 'program'}, " \
            f"T = {plan.duration:.4f} s"
    for path in write_outputs(plan, dt, outputs, title):
        print(f"wrote     {path}")
    if args.show:
        from ..viz.server import show

        code = check_exit(plan)
        show(plan, wait=True)
        print(f"{PROG}: viewer stopped", file=sys.stderr)
        return EXIT_INTERRUPTED if code == EXIT_OK else code
    return check_exit(plan)
