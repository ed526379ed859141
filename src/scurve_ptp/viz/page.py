"""The offline page: :func:`save_html` writes one standalone page of a plan.

Viewer JavaScript and scene embedded, nothing fetched from the network, with a play / pause
button and a time slider. The page builder needs no server: the scene is recorded
in-process by :class:`SceneRecorder` (a stand-in for meshcat's ``ViewerWindow``) and
``Visualizer.static_html()`` returns the page.
"""

from __future__ import annotations

import base64
import html
import json
import os
import pathlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InvalidInputError, ScurvePtpError
from ..outputs import check_output_path, output_file
from .scene import (
    CAMERA_MARGIN,
    MAX_FRAMES,
    ROBOT_NODE,
    LegendEntry,
    Scene,
    build_scene,
    check_fps,
    check_plan,
    import_meshcat,
    title,
)

__all__ = ["SceneRecorder", "html_string", "save_html"]


class SceneRecorder:
    """Stand-in for ``meshcat.visualizer.ViewerWindow`` that keeps the scene in-process.

    It stores every command exactly as meshcat's server does (one node per path: object,
    properties, transform, animation) and renders the same tree as one standalone page.
    """

    def __init__(self, title: str = "scurve-ptp", caption: str = "") -> None:
        from meshcat.servers.tree import SceneTree

        self.tree = SceneTree()
        self.title = title
        self.caption = caption
        self.duration = 0.0
        self.camera: dict[str, Any] | None = None  # target, radius, direction (world, m)
        self.legend: tuple[LegendEntry, ...] = ()
        self.server_proc = None
        self.web_url = ""

    def send(self, command: Any) -> None:
        """Record one meshcat command (same bookkeeping as ``ZMQWebSocketBridge``)."""
        import umsgpack
        from meshcat.servers.tree import SceneTree, find_node

        data = command.lower()
        packed = umsgpack.packb(data)
        kind = data["type"]
        path = [p for p in data["path"].split("/") if p]
        node = find_node(self.tree, path)
        if kind == "set_transform":
            node.transform = packed
        elif kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed
        elif kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()
        else:  # capture_image and friends need a browser
            raise ScurvePtpError(f"meshcat command {kind!r} needs a live viewer")

    def commands(self) -> list[bytes]:
        """The scene as msgpack commands, in meshcat's replay order."""
        from meshcat.servers.tree import walk

        out: list[bytes] = []
        for node in walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                out.append(node.animation)
        return out

    def get_scene(self) -> str:
        """The standalone page (what ``Visualizer.static_html()`` returns)."""
        return page(self.commands(), self.title, self.caption, self.duration, self.camera,
                    self.legend)

    def get_image(self) -> Any:
        raise ScurvePtpError("a recorded scene has no browser to capture an image from")

    def open(self) -> SceneRecorder:
        return self


_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ margin: 0; font-family: sans-serif; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#scurve-ptp-bar {{ position: absolute; left: 0; right: 0; bottom: 0; padding: 6px 10px;
  display: flex; gap: 10px; align-items: center; background: rgba(0, 0, 0, 0.55);
  color: #fff; font-size: 13px; }}
#scurve-ptp-time {{ flex: 1; }}
#scurve-ptp-bar button {{ min-width: 4.5em; }}
#scurve-ptp-legend {{ position: absolute; left: 8px; top: 8px; max-width: 46vw; padding: 4px 8px;
  background: rgba(0, 0, 0, 0.55); color: #fff; font-size: 12px; border-radius: 3px; }}
#scurve-ptp-legend summary {{ cursor: pointer; }}
#scurve-ptp-legend label {{ display: block; margin: 2px 0; cursor: pointer; }}
#scurve-ptp-legend .swatch {{ display: inline-block; width: 0.9em; height: 0.9em;
  margin: 0 4px -1px 2px; border: 1px solid #fff; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
{legend}
<div id="scurve-ptp-bar">
  <button id="scurve-ptp-play" type="button">Play</button>
  <input id="scurve-ptp-time" type="range" min="0" max="{duration}" step="any" value="0">
  <span id="scurve-ptp-label">0.000 / {duration_label} s</span>
  <span>{caption}</span>
</div>
<script>
{mainminjs}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  var commands = [
{commands}
  ];
  for (var i = 0; i < commands.length; i++) {{
    var bin = atob(commands[i]);
    var bytes = new Uint8Array(bin.length);
    for (var k = 0; k < bin.length; k++) {{ bytes[k] = bin.charCodeAt(k); }}
    viewer.handle_command_bytearray(bytes);
  }}
}})();
</script>
<script>
// Play / pause / scrub. Meshcat's animator only applies actions that were started, so the
// actions are started paused: seeking (here or in meshcat's own "Animations" panel) works
// before the first play.
(function () {{
  var anim = viewer.animator;
  var duration = {duration};
  var button = document.getElementById("scurve-ptp-play");
  var slider = document.getElementById("scurve-ptp-time");
  var label = document.getElementById("scurve-ptp-label");
  function arm() {{
    anim.actions.forEach(function (a) {{
      if (!a.isScheduled()) {{ a.play(); a.paused = !anim.playing; }}
    }});
  }}
  var meshcatPlay = anim.play.bind(anim);
  anim.play = function () {{
    if (anim.time >= anim.duration - 1e-9) {{ anim.reset(); }}
    anim.actions.forEach(function (a) {{ a.paused = false; }});
    meshcatPlay();
  }};
  var meshcatSeek = anim.seek.bind(anim);
  anim.seek = function (t) {{
    arm();
    meshcatSeek(t);
    anim.display_progress(Math.max(0, Math.min(anim.duration, t)));
  }};
  arm();
  anim.mixer.update(0);
  viewer.set_dirty();
  button.addEventListener("click", function () {{
    if (anim.playing) {{ anim.pause(); }} else {{ anim.play(); }}
  }});
  slider.addEventListener("input", function () {{
    if (anim.playing) {{ anim.pause(); }}
    anim.seek(parseFloat(slider.value));
  }});
  function tick() {{
    button.textContent = anim.playing ? "Pause" : "Play";
    if (document.activeElement !== slider || anim.playing) {{ slider.value = anim.time; }}
    label.textContent = Number(anim.time).toFixed(3) + " / " + duration.toFixed(3) + " s";
    requestAnimationFrame(tick);
  }}
  requestAnimationFrame(tick);
  window.scurvePtp = {{ duration: duration, robot: {robot_node}, camera: {camera} }};
}})();
</script>
<script>
// Legend: each line's checkbox shows or hides the scene nodes it names; "Legend" folds it.
(function () {{
  function node(path) {{
    var n = viewer.scene_tree;
    var parts = path.split("/").filter(function (s) {{ return s.length > 0; }});
    for (var i = 0; i < parts.length; i++) {{
      n = n.children[parts[i]];
      if (n === undefined) {{ return null; }}
    }}
    return n;
  }}
  var boxes = document.querySelectorAll("#scurve-ptp-legend input[data-nodes]");
  boxes.forEach(function (box) {{
    box.addEventListener("change", function () {{
      JSON.parse(box.dataset.nodes).forEach(function (p) {{
        var n = node(p);
        if (n !== null) {{ n.object.visible = box.checked; }}
      }});
      viewer.set_dirty();
    }});
  }});
}})();
</script>
<script>
// Frame the robot and the TCP path: meshcat orbits about the world origin, so the orbit
// target and the camera are set here (world frame of the plan, Z up, converted through the
// scene's own transforms). The distance is the least at which every point of the content's
// extent (start, goal and their frames, the robot's poses, the TCP path, the obstacles) is
// within {fill_percent} % of the window's half-width and half-height, the bottom bar's height
// kept free at both edges (without an extent: a sphere of `radius` fits the narrower field).
(function () {{
  var cam = window.scurvePtp.camera;
  if (cam === null) {{ return; }}
  function frame() {{
    var camera = viewer.camera, controls = viewer.controls;
    viewer.scene.updateMatrixWorld(true);
    var world = viewer.scene_tree.children["meshcat"].object.matrixWorld;
    var vfov = camera.fov * Math.PI / 180;
    var aspect = window.innerWidth / Math.max(1, window.innerHeight);
    var hfov = 2 * Math.atan(Math.tan(vfov / 2) * aspect);
    var d = {distance_factor} * cam.radius / Math.sin(0.5 * Math.min(vfov, hfov));
    if (cam.extent && cam.extent.length > 0) {{
      var bar = document.getElementById("scurve-ptp-bar");
      var h = Math.max(1, window.innerHeight);
      var free = Math.max(0.3, (h - 2 * (bar ? bar.offsetHeight : 0)) / h);
      var kx = {fill} * Math.tan(hfov / 2), ky = {fill} * free * Math.tan(vfov / 2);
      d = 0;
      var nearest = 0;
      cam.extent.forEach(function (e) {{
        d = Math.max(d, e[0] / kx - e[2], e[1] / ky - e[2]);
        nearest = Math.max(nearest, -e[2]);
      }});
      d = Math.max(d, nearest + 0.05);
    }}
    var t = cam.target, u = cam.direction;
    var target = camera.position.clone().set(t[0], t[1], t[2]).applyMatrix4(world);
    var eye = camera.position.clone().set(t[0] + d * u[0], t[1] + d * u[1], t[2] + d * u[2])
      .applyMatrix4(world);
    camera.parent.updateMatrixWorld(true);
    camera.parent.worldToLocal(target);
    camera.parent.worldToLocal(eye);
    camera.position.copy(eye);
    controls.target.copy(target);
    controls.update();
    viewer.set_dirty();
  }}
  frame();
  window.scurvePtp.frameCamera = frame;
}})();
</script>
</body>
</html>
"""


#: Share of the window's half-width and half-height the content may fill (the rest a margin).
VIEW_FILL = 0.9


def page(commands: list[bytes], title: str, caption: str, duration: float,
         camera: dict[str, Any] | None = None, legend: Sequence[LegendEntry] = ()) -> str:
    meshcat = import_meshcat()

    viewer_js = pathlib.Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    mainminjs = viewer_js.read_text(encoding="utf-8")
    encoded = ",\n".join('"' + base64.b64encode(c).decode("ascii") + '"' for c in commands)
    return _PAGE.format(
        title=html.escape(title),
        caption=html.escape(caption),
        duration=repr(float(duration)),
        duration_label=f"{duration:.3f}",
        mainminjs=mainminjs,
        commands=encoded,
        robot_node='"/meshcat/' + ROBOT_NODE + '"',
        camera=json.dumps(camera) if camera is not None else "null",
        distance_factor=repr(CAMERA_MARGIN),
        fill=repr(VIEW_FILL),
        fill_percent=f"{100 * VIEW_FILL:g}",
        legend=legend_html(legend),
    )


def legend_html(legend: Sequence[LegendEntry]) -> str:
    """The legend box (top left, folded by a click on "Legend"): one line per entry, its
    colour swatch and a checkbox that shows / hides its scene nodes; "" without entries."""
    if not legend:
        return ""
    lines = []
    for entry in legend:
        nodes = html.escape(json.dumps(list(entry.nodes)), quote=True)
        lines.append(f'  <label><input type="checkbox" checked data-nodes="{nodes}">'
                     f'<span class="swatch" style="background:{html.escape(entry.color)}">'
                     f"</span>{html.escape(entry.label)}</label>")
    return ('<details id="scurve-ptp-legend" open>\n  <summary>Legend</summary>\n'
            + "\n".join(lines) + "\n</details>")


def html_string(plan: Any, *, fps: float = 30, play: bool = False) -> str:
    """The standalone animated page of ``plan`` as a string (see :func:`save_html`).

    Handy in a notebook: ``IPython.display.IFrame`` of a saved file, or an ``<iframe
    srcdoc=...>`` of this string (HTML-escape it first).
    """
    meshcat = import_meshcat()

    check_plan(plan)
    fps = check_fps(fps)
    heading, caption = title(plan)
    recorder = SceneRecorder(heading, caption)
    recorder.duration = float(plan.duration)
    vis = meshcat.Visualizer(window=recorder)
    scene = build_scene(vis, plan, fps, bool(play))
    note = f"; {scene.collision_note}" if scene.collision_note else ""
    recorder.caption = caption + note + keyframe_note(scene, fps)
    recorder.camera = {"target": [float(x) for x in scene.target],
                       "radius": float(scene.radius),
                       "direction": [float(x) for x in scene.direction],
                       "extent": [] if scene.extent is None
                       else np.round(scene.extent, 5).tolist()}
    recorder.legend = scene.legend
    return str(vis.static_html())


def keyframe_note(scene: Scene, fps: float) -> str:
    """The caption's note on a lowered keyframe rate ("" when ``fps`` was used)."""
    if scene.fps >= fps:
        return ""
    return (f"; keyframes every {1.0 / scene.fps:.4g} s ({scene.frames} frames: {fps:g} fps "
            f"would exceed {MAX_FRAMES} frames for this long move)")


# endings of the other files we write: plot_profiles' images (plot.FORMATS, named here so that
# matplotlib is not imported for a check) and export.FORMATS (read in check_html_name)
_IMAGE_ENDINGS = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def check_html_name(p: pathlib.Path, path: Any) -> None:
    """Refuse a name of another output format (``x.png``, ``x.csv``): HTML would be written
    into it. Other names (``.html``, ``.htm``, none, …) are the caller's choice. The CLI
    calls it on ``--html`` before planning (it writes through a temporary file whose name
    keeps the suffix)."""
    from ..export import FORMATS

    name = p.name.lower()
    for ending in (*_IMAGE_ENDINGS, *FORMATS):
        if name.endswith(ending):
            raise InvalidInputError("path", os.fspath(path), "a file name for an HTML page "
                                    "(.html or .htm)", detail=f"{ending} names another "
                                    "format (plot_profiles, write)")


def save_html(plan: Any, path: str | os.PathLike[str], *, fps: float = 30,
              play: bool = False) -> pathlib.Path:
    """Write one standalone animated HTML page of ``plan``.

    The page embeds meshcat's viewer and the scene (robot meshes animated along
    ``plan.sample(1 / fps)``, the TCP path, start and goal triads) and fetches nothing from
    the network. A bar at the bottom has Play / Pause and a time slider; meshcat's own
    "Animations" panel (top right, "Open Controls") works too.

    The plan's obstacles (``plan.scene``) are drawn semi-transparent; the closest pair of
    its collision check is marked (the two nearest points joined by a segment, the links'
    checked hulls highlighted) and so is a first contact (a red sphere at the TCP there);
    the caption says ``"closest … mm (link / object) at t = … s"`` or ``"contact … at t =
    … s"``.

    The robot is drawn in its meshes' own colours (Collada materials) with smooth normals,
    and the camera looks at the middle of the robot and the TCP path. A move longer than
    ``MAX_FRAMES / fps`` seconds (10 000 keyframes) gets a lower keyframe rate, which the
    caption states.

    The page is written to a temporary file beside ``path`` and renamed onto it when
    complete: on any error no file, and no folder made by this call, is left behind.

    Args:
        plan: A motion plan (:class:`~scurve_ptp.motion.base.MotionPlan`, e.g. a ``PTPPlan``).
        path: Output file; missing parent folders are created.
        fps: Animation keyframes per second [1/s], 0 < fps <= 240.
        play: Start playing when the page opens (``False``: show the start pose).

    Returns:
        The path written.

    Raises:
        InvalidInputError: ``plan`` is not a plan, ``fps`` is out of range, or ``path`` is
            not a place for a file (an existing folder, a parent that is a file, …) or is
            named as another output format (``.png``, ``.csv``, …; checked first).
        OSError: The file cannot be written (disk full, read-only, …); the message names it.
    """
    check_html_name(check_output_path(path), path)
    text = html_string(plan, fps=fps, play=play)
    with output_file(path) as fh:
        fh.write(text.encode("utf-8"))
    return pathlib.Path(path)
