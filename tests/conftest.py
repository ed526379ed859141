"""Shared pytest configuration: the slow switch, the hypothesis profiles, shared fixtures.

Slow tests
    ``SCURVE_PTP_SLOW=1`` is the one switch. A long sweep is marked ``@pytest.mark.slow``
    and is skipped (reported as such) unless the switch is on. A test that only grows with
    the switch (more seeds, more examples) reads ``SLOW``: ``from conftest import SLOW``.

Hypothesis profiles (``HYPOTHESIS_PROFILE``, default ``dev``; ``.ci/run`` sets ``ci``)
    ``dev``: random examples, failures kept in ``.hypothesis/`` and replayed first.
    ``ci``: derandomized (the same examples on every run, so a red CI run reproduces) and no
    example database. Both: no per-example deadline (a shared machine is not a benchmark).
    A test's own ``@settings(max_examples=...)`` still sets its count.

Fixtures shared by several modules
    ``ur5`` (the bundled UR5, :func:`~scurve_ptp.load_robot`) and ``plan`` (the joint-space
    UR5 plan of ``browser.ur5_plan``), both built once per session. Treat them as read-only:
    a test that needs a plan in a known state (nothing computed yet) builds its own.
"""

from __future__ import annotations

import os
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

os.environ.setdefault("MPLBACKEND", "Agg")

#: Whether the long sweeps run (``SCURVE_PTP_SLOW=1``; any other value, or unset, is off).
SLOW = os.environ.get("SCURVE_PTP_SLOW") == "1"

settings.register_profile("dev", deadline=None, print_blob=True)
settings.register_profile("ci", deadline=None, print_blob=True, derandomize=True,
                          database=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "slow: a long sweep, run only with SCURVE_PTP_SLOW=1 (skipped otherwise)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if SLOW:
        return
    skip = pytest.mark.skip(reason="slow: set SCURVE_PTP_SLOW=1 to run it")
    for item in items:
        if item.get_closest_marker("slow") is not None:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def ur5() -> Any:
    from scurve_ptp import load_robot

    return load_robot("ur5")


@pytest.fixture(scope="session")
def plan() -> Any:
    """A joint-space UR5 plan, ``browser.UR5_Q_START -> browser.UR5_Q_GOAL``."""
    import browser

    return browser.ur5_plan()
