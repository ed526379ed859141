"""Meshcat playback of a plan: :func:`save_html` (offline page) and :func:`show` (live).

* :mod:`.scene` — the scene of a plan (meshes, TCP path, start and goal triads, floor grid,
  legend, camera).
* :mod:`.collisions` — the plan's obstacles, its closest pair and first contact.
* :mod:`.meshes` — robot meshes in their files' own colours with smooth normals.
* :mod:`.page` — the standalone offline page.
* :mod:`.server` — the live viewer on 127.0.0.1.

Output files are written whole or not at all by :mod:`scurve_ptp.outputs` (also used by the
plots and the exports).
"""

from .page import html_string, save_html
from .scene import (
    CLOSEST_NODE,
    CONTACT_NODE,
    FLOOR_NODE,
    GOAL_NODE,
    HIGHLIGHT_NODE,
    ROBOT_NODE,
    SCENE_NODE,
    START_NODE,
    TCP_NODE,
    TCP_PATH_NODE,
    WAYPOINT_NODE,
)
from .server import LiveViewer, show

__all__ = ["CLOSEST_NODE", "CONTACT_NODE", "FLOOR_NODE", "GOAL_NODE", "HIGHLIGHT_NODE",
           "ROBOT_NODE", "SCENE_NODE", "START_NODE", "TCP_NODE", "TCP_PATH_NODE",
           "WAYPOINT_NODE", "LiveViewer",
           "html_string", "save_html", "show"]
