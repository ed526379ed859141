"""Test helpers for the Meshcat pages: headless Debian Chromium through Playwright, a UR5 plan.

Chromium is the system one (``/usr/bin/chromium``, Debian package ``chromium``); Playwright
never downloads a browser here. Without it the page tests skip, unless
``SCURVE_PTP_REQUIRE_BROWSER=1`` (set by ``.ci/run``), which makes them fail instead.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

#: Headless Chromium flags (no GPU, no background traffic, software WebGL).
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    "--window-size=1024,768",
)

#: Schemes a standalone page may load; anything else is an outside request.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")


def chromium_path() -> str | None:
    """Path of the system Chromium, or ``None``."""
    for name in ("/usr/bin/chromium", "chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return None


def require_chromium() -> str:
    """The Chromium path; skip (or fail when ``SCURVE_PTP_REQUIRE_BROWSER=1``) without it."""
    path = chromium_path()
    why = None
    if path is None:
        why = "Debian chromium is not installed (apt-get install -y chromium)"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            why = "the playwright Python package is not installed"
    if why is not None:
        if os.environ.get("SCURVE_PTP_REQUIRE_BROWSER") == "1":
            pytest.fail(f"SCURVE_PTP_REQUIRE_BROWSER=1 but {why}")
        pytest.skip(why)
    assert path is not None
    return path


@contextlib.contextmanager
def launch() -> Iterator[Any]:
    """A headless Chromium ``BrowserContext`` (closed on exit); one at a time per thread."""
    path = require_chromium()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as profile, sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            profile,
            executable_path=path,
            headless=True,
            args=list(CHROMIUM_ARGS),
            viewport={"width": 1024, "height": 768},
        )
        try:
            yield context
        finally:
            context.close()


def is_local(url: str) -> bool:
    """Whether ``url`` is one a standalone page may load (file, data, blob, about)."""
    return url.startswith(LOCAL_SCHEMES)


class RequestLog:
    """Routes every request of a page: local ones pass, the rest are aborted and listed."""

    def __init__(self, page: Any) -> None:
        self.seen: list[str] = []
        self.blocked: list[str] = []
        page.route("**/*", self._route)
        page.on("request", lambda request: self.seen.append(request.url))

    def _route(self, route: Any) -> None:
        url = route.request.url
        if is_local(url):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort()

    def outside(self) -> list[str]:
        """Every URL requested that is not local (whether routed or only observed)."""
        return sorted({u for u in self.seen + self.blocked if not is_local(u)})


# --------------------------------------------------------------------------------------
# A UR5 plan
# --------------------------------------------------------------------------------------

UR5_Q_START = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])  # [rad]
UR5_Q_GOAL = np.array([1.2, -0.8, 1.0, -1.5, -1.57, 0.8])   # [rad]


def ur5_plan() -> Any:
    """A joint-space UR5 :class:`~scurve_ptp.PTPPlan`, UR5_Q_START -> UR5_Q_GOAL."""
    from scurve_ptp.motion.ptp import plan_ptp
    from scurve_ptp.robot import load_robot

    return plan_ptp(load_robot("ur5"), UR5_Q_GOAL, start=UR5_Q_START)
