"""The command line's parser: :class:`Parser` (one error prefix, no prefix matching,
negative numbers as values) and :func:`build_parser` over the sub-command registry
:data:`~.commands.COMMANDS`."""

from __future__ import annotations

import argparse
import difflib
import re
from typing import Any, NoReturn

from .common import EXIT_BAD_INPUT, EXIT_CODES, PROG

__all__ = ["Parser", "build_parser"]

# A number, negative and in scientific notation too: -1e-1 is a value, not an option.
_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """argparse with one error prefix (``scurve-ptp: error:``, exit code 2), no prefix
    matching of options (``--start-j`` is not ``--start-joints``), and negative numbers in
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


def build_parser() -> argparse.ArgumentParser:
    """The ``scurve-ptp`` parser: one sub-parser per entry of :data:`~.commands.COMMANDS`."""
    from .. import __version__
    from .commands import COMMANDS

    p = Parser(prog=PROG, description="Time-optimal jerk-continuous S-curve point-to-point "
               "motion for robots (Wu & Zhang 2023), with IK, checks, plots and Meshcat.",
               formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EXIT_CODES)
    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for name, cmd in COMMANDS.items():
        cmd.add_arguments(sub.add_parser(name, help=cmd.help, **cmd.parser_options))
    return p
