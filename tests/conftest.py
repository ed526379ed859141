"""Shared pytest configuration (fixtures shared by several test modules live here)."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
