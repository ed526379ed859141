"""Hypothesis strategies shared by the core's property tests (no pinocchio needed)."""

from __future__ import annotations

import math

from hypothesis import strategies as st


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] spread evenly over the decades (uniform exponent)."""
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)
