"""The ``scurve-ptp`` command line (``python -m scurve_ptp`` too).

Sub-commands:

* ``demo`` — a UR5 Cartesian point-to-point move between two fixed poses: prints the check
  table, writes a profile plot (PNG) and an offline Meshcat page (HTML).
* ``plan`` — plan a move of a bundled robot or a URDF to a pose or a joint goal, by any
  motion type (``--motion ptp|lin|circ``); prints the summary and writes samples (one flag
  per export format), a plot and a page on request.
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

The package: :mod:`.parser` (the parser over the sub-command registry), :mod:`.commands`
(the registry :data:`~.commands.COMMANDS`: a new sub-command is one entry), :mod:`.motions`
(the registry :data:`~.motions.MOTIONS` of ``--motion`` types: a new motion type is one
entry), :mod:`.outputs` (the output flags, generated from :data:`scurve_ptp.export.FORMATS`,
and the all-or-nothing writing), :mod:`.numbers` (the number syntax), :mod:`.common`.
"""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Sequence

from ..errors import ScurvePtpError
from .commands import COMMANDS, DEFAULT_DT, demo_plan
from .common import (
    EXIT_BAD_INPUT,
    EXIT_BROKEN_PIPE,
    EXIT_CHECK_FAILED,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    PROG,
    CliError,
)
from .motions import MOTIONS, option_flags
from .parser import build_parser

__all__ = ["COMMANDS", "DEFAULT_DT", "EXIT_BAD_INPUT", "EXIT_BROKEN_PIPE", "EXIT_CHECK_FAILED",
           "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK", "MOTIONS", "PROG", "CliError",
           "build_parser", "demo_plan", "main"]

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
        ("scene", "--scene"), ("clearance", "--clearance"), ("collisions", "--collisions"),
        ("srdf", "--srdf"), ("joint_limits", "--joint-limits"), ("detour", "--no-detour"))},
    **{("plan", opt.keyword): flag for flag, (opt, _) in option_flags().items()},
}

#: Python spellings in the library's messages -> the command line's.
_CLI_SPELLINGS = {"plan with order=3": "plan with --order 3"}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``scurve-ptp`` command line.

    Args:
        argv: Arguments without the program name; ``None`` for ``sys.argv[1:]``.

    Returns:
        Exit code: 0 success; 1 the plan's check failed; 2 bad input, an output path that
        cannot be written, or no IK solution (one line on stderr); 3 internal error (a bug:
        traceback and one line on stderr); 130 interrupted.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, argparse errors (code 2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_BAD_INPUT
    try:
        return COMMANDS[args.command].run(args)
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
            # the start was a pose (--start) or the robot's home, not an option
            flag = "--start" if getattr(args, "start", None) is not None else None
        for python, cli in _CLI_SPELLINGS.items():  # the library's advice, as options
            msg = msg.replace(python, cli)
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


