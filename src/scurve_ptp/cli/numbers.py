"""The command line's number syntax: :func:`number` for argparse ``type=``.

Python's ``float`` also reads ``0.1_0`` (digit grouping), ``" 1 "`` and ``"infinity"``; on a
command line ``0.1_0`` is a typo, so only plain decimal and scientific notation (and
``inf``/``nan``, which the planners then refuse by name) are numbers here.
"""

from __future__ import annotations

import argparse
import re

__all__ = ["INTEGER", "NUMBER", "integer", "number"]

NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(inf|nan)$", re.IGNORECASE)
"""A number as the command line accepts it: ``1``, ``-0.5``, ``.5``, ``2e-3``, ``inf``."""
INTEGER = re.compile(r"^[-+]?\d+$")
"""A whole number as the command line accepts it: ``3``, ``-1`` (not ``1_0``)."""


def number(text: str) -> float:
    """``text`` as a float, if it is a plain number (:data:`NUMBER`), else an argparse error
    (``0.1_0`` is refused, not read as 0.1)."""
    if not NUMBER.match(text):
        hint = " (no '_' digit separators)" if "_" in text else ""
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}{hint}")
    return float(text)


def integer(text: str) -> int:
    """``text`` as an int, if it is plain digits (:data:`INTEGER`), else an argparse error."""
    if not INTEGER.match(text):
        hint = " (no '_' digit separators)" if "_" in text else ""
        raise argparse.ArgumentTypeError(f"invalid whole number: {text!r}{hint}")
    return int(text)
