"""What every part of the command line shares: the program name, the exit codes, the
usage error :class:`CliError`, number formatting and the holding of native stderr."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..errors import ScurvePtpError

__all__ = ["EXIT_BAD_INPUT", "EXIT_BROKEN_PIPE", "EXIT_CHECK_FAILED", "EXIT_CODES",
           "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK", "PROG", "CliError", "check_exit",
           "fmt", "native_stderr_held", "vec"]

PROG = "scurve-ptp"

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


def fmt(x: float) -> str:
    return "inf" if math.isinf(x) else f"{x:.6g}"


def vec(x: Any, digits: int = 4) -> str:
    """``[x0, x1, …]`` with ``digits`` decimals (a summary line; the files are exact)."""
    vals = (round(float(v), digits) + 0.0 for v in np.asarray(x).reshape(-1))  # no -0.0
    return "[" + ", ".join(f"{v:.{digits}f}" for v in vals) + "]"


@contextlib.contextmanager
def native_stderr_held() -> Iterator[None]:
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


def check_exit(plan: Any) -> int:
    if getattr(plan.check, "ok", True):
        return EXIT_OK
    print(f"{PROG}: check FAILED: the plan does not meet the tolerances above",
          file=sys.stderr)
    return EXIT_CHECK_FAILED


