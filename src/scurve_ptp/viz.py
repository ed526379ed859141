"""Meshcat playback of a :class:`~scurve_ptp.ptp.PTPPlan`: an offline HTML page or a live viewer.

:func:`save_html` writes one standalone page (viewer JavaScript and scene embedded, nothing
fetched from the network) with a play / pause button and a time slider. :func:`show` serves
the same scene from a local Meshcat server that listens on 127.0.0.1 only.

Both draw the robot's meshes animated along ``plan.sample(1 / fps)``, the TCP path as a
polyline, and the start and goal frames as triads (x red, y green, z blue).

Meshcat 0.3.2 quirks handled here (see the project's field notes):

* UR5's multi-material ``.dae`` visuals render with bodies missing, so every mesh is sent
  as the triangles Pinocchio already loaded (scale applied; flat colour from the URDF,
  Collada materials are not used).
* The stock server's web side listens on all interfaces and ``Visualizer.close()`` is
  broken; :func:`show` runs its own server process bound to 127.0.0.1 on free ports, stops
  it on :meth:`LiveViewer.close`, on Ctrl-C and on SIGTERM, and the server exits by itself
  within a second when its parent process is gone.
* The page builder needs no server: the scene is recorded in-process by
  :class:`_SceneRecorder` (a stand-in for meshcat's ``ViewerWindow``) and
  ``Visualizer.static_html()`` returns the page.
"""

from __future__ import annotations

import base64
import contextlib
import html
import io
import math
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
import webbrowser
from typing import Any

import numpy as np

from .errors import InvalidInputError, ScurvePtpError

__all__ = ["LiveViewer", "html_string", "save_html", "show"]

#: Scene paths (meshcat's root is ``/meshcat``).
ROBOT_NODE = "scurve_ptp/robot"
TCP_PATH_NODE = "scurve_ptp/tcp_path"
START_NODE = "scurve_ptp/start"
GOAL_NODE = "scurve_ptp/goal"
TCP_NODE = "scurve_ptp/tcp"

_MAX_FPS = 240.0
_PATH_POINTS = 400          # TCP polyline resolution (samples over the whole motion)
_TRIAD_SCALE = 0.1          # [m]
_SERVER_START_TIMEOUT = 20.0  # [s]


# --------------------------------------------------------------------------------------
# Scene recording without a server
# --------------------------------------------------------------------------------------


class _SceneRecorder:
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
        return _page(self.commands(), self.title, self.caption, self.duration)

    def get_image(self) -> Any:
        raise ScurvePtpError("a recorded scene has no browser to capture an image from")

    def open(self) -> _SceneRecorder:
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
</style>
</head>
<body>
<div id="meshcat-pane"></div>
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
  window.scurvePtp = {{ duration: duration, robot: {robot_node} }};
}})();
</script>
</body>
</html>
"""


def _import_meshcat() -> Any:
    """``import meshcat`` without its pyzmq deprecation warning (meshcat 0.3.2)."""
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"meshcat\..*")
        warnings.filterwarnings("ignore", message=r".*zmq\.eventloop\.ioloop.*")
        import meshcat
        import meshcat.visualizer  # noqa: F401
    return meshcat


def _page(commands: list[bytes], title: str, caption: str, duration: float) -> str:
    meshcat = _import_meshcat()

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
    )


# --------------------------------------------------------------------------------------
# Scene content
# --------------------------------------------------------------------------------------


def _check_plan(plan: Any) -> None:
    needed = ("robot", "sample", "q_start", "q_goal", "duration")
    missing = [name for name in needed if not hasattr(plan, name)]
    robot_needed = ("model", "ee_frame_id", "fk")
    if not missing:
        missing = [f"robot.{n}" for n in robot_needed if not hasattr(plan.robot, n)]
    if missing:
        raise InvalidInputError(
            "plan", type(plan).__name__, "a PTPPlan from scurve_ptp.plan_ptp",
            detail=f"missing {', '.join(missing)}",
        )


def _check_fps(fps: Any) -> float:
    valid = f"0 < fps <= {_MAX_FPS:g} [frames/s]"
    if isinstance(fps, bool | np.bool_ | str | bytes):  # True is not 1 frame/s, "30" not 30
        raise InvalidInputError("fps", fps, valid)
    try:
        x = float(fps)
    except (TypeError, ValueError):
        raise InvalidInputError("fps", fps, valid) from None
    if not (0.0 < x <= _MAX_FPS):
        raise InvalidInputError("fps", fps, valid)
    return x


def _display_geometry(robot: Any) -> Any:
    """A copy of the geometry model to draw (visual, else collision), or ``None``.

    Every mesh Pinocchio loaded as triangles gets ``meshPath = ""`` so that Pinocchio's
    meshcat visualizer sends those triangles instead of the file: meshcat 0.3.2 drops bodies
    of multi-material Collada files (UR5's), and the loaded triangles already carry the
    URDF's mesh scale, so the animated placements are pure rigid motions (``oMg``).
    """
    import coal

    for attr in ("visual_model", "collision_model"):
        gm = getattr(robot, attr, None)
        if gm is not None and len(gm.geometryObjects) > 0:
            gm = gm.copy()
            for go in gm.geometryObjects:
                if go.meshPath and isinstance(go.geometry, coal.BVHModelBase):
                    go.meshPath = ""
            return gm
    return None


def _build_scene(vis: Any, plan: Any, fps: float, play: bool) -> list[str]:
    """Send the plan's scene and animation to the meshcat visualizer ``vis``.

    Returns:
        The scene paths of the robot's animated meshes.
    """
    import meshcat.geometry as mg
    import pinocchio as pin
    from meshcat.animation import Animation
    from pinocchio.visualize import MeshcatVisualizer

    robot = plan.robot
    model = robot.model
    data = model.createData()
    t, q = plan.sample(1.0 / fps)[:2]
    t = np.asarray(t, dtype=float)
    q = np.atleast_2d(np.asarray(q, dtype=float))

    anim = Animation(default_framerate=fps)
    animated: list[str] = []
    geom = _display_geometry(robot)
    if geom is not None:
        pviz = MeshcatVisualizer(model, collision_model=None, visual_model=geom)
        pviz.initViewer(viewer=vis)
        with contextlib.redirect_stderr(io.StringIO()):
            pviz.loadViewerModel(rootNodeName=ROBOT_NODE)
        gdata = pin.GeometryData(geom)
        names = [f"{ROBOT_NODE}/visuals/{go.name}" for go in geom.geometryObjects]
        animated = [f"/meshcat/{n}" for n in names]

        def place(qk: np.ndarray, frame_vis: Any) -> None:
            pin.forwardKinematics(model, data, qk)
            pin.updateGeometryPlacements(model, data, geom, gdata)
            for k, name in enumerate(names):
                frame_vis[name].set_transform(gdata.oMg[k].homogeneous)
    else:  # no meshes: a sphere at every joint origin
        names = [f"{ROBOT_NODE}/joints/{model.names[i]}" for i in range(1, model.njoints)]
        for name in names:
            vis[name].set_object(mg.Sphere(0.03), mg.MeshPhongMaterial(color=0xB0B0B0))
        animated = [f"/meshcat/{n}" for n in names]

        def place(qk: np.ndarray, frame_vis: Any) -> None:
            pin.forwardKinematics(model, data, qk)
            for i, name in enumerate(names, start=1):
                frame_vis[name].set_transform(data.oMi[i].homogeneous)

    # Start pose as the static pose, then one keyframe per sample (frame = t * fps).
    place(q[0], vis)
    tcp = vis[TCP_NODE]
    tcp.set_object(mg.triad(0.6 * _TRIAD_SCALE))
    tcp.set_transform(robot.fk(q[0]).homogeneous)
    for tk, qk in zip(t, q, strict=True):
        frame_vis = anim.at_frame(vis, float(tk) * fps)
        place(qk, frame_vis)
        frame_vis[TCP_NODE].set_transform(robot.fk(qk).homogeneous)

    # TCP path as a polyline (finer than the animation), start and goal frames.
    duration = float(plan.duration)
    n_path = max(2, min(_PATH_POINTS, int(math.ceil(duration * 200.0)) + 1))
    qs = plan.sample(duration / (n_path - 1))[1] if duration > 0.0 else q
    pts = np.array([robot.fk(qk).translation for qk in np.atleast_2d(qs)], dtype=np.float32)
    if len(pts) < 2:
        pts = np.vstack([pts, pts])
    vis[TCP_PATH_NODE].set_object(
        mg.Line(mg.PointsGeometry(pts.T), mg.LineBasicMaterial(color=0xFFAA00, linewidth=2))
    )
    oMstart = robot.fk(np.asarray(plan.q_start, dtype=float))
    goal_pose = getattr(plan, "goal_pose", None)
    oMgoal = goal_pose if goal_pose is not None else robot.fk(np.asarray(plan.q_goal, float))
    for node, oM in ((START_NODE, oMstart), (GOAL_NODE, oMgoal)):
        vis[node].set_object(mg.triad(_TRIAD_SCALE))
        vis[node].set_transform(oM.homogeneous)

    _frame_camera(vis, model, data, q, pts)
    vis.set_animation(anim, play=play, repetitions=1)
    return animated


def _frame_camera(vis: Any, model: Any, data: Any, q: np.ndarray, pts: np.ndarray) -> None:
    """Put the default camera where the whole motion is in view.

    Meshcat orbits about the world origin; its camera node is Y-up, so a world point
    (x, y, z) is set as (x, z, -y) on ``/Cameras/default/rotated/<object>``.
    """
    import pinocchio as pin

    reach = float(np.max(np.linalg.norm(pts, axis=1))) if len(pts) else 0.5
    for qk in (q[0], q[-1]):
        pin.forwardKinematics(model, data, qk)
        for i in range(1, model.njoints):
            reach = max(reach, float(np.linalg.norm(data.oMi[i].translation)))
    r = max(0.3, 1.1 * reach)
    eye = np.array([1.3 * r, 1.0 * r, 0.75 * r])
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(eye[0]), float(eye[2]), float(-eye[1])]
    )


def _title(plan: Any) -> tuple[str, str]:
    name = getattr(plan.robot, "name", "robot")
    return (f"scurve-ptp: {name}", f"{name} PTP, duration {float(plan.duration):.4f} s")


# --------------------------------------------------------------------------------------
# Offline page
# --------------------------------------------------------------------------------------


def html_string(plan: Any, *, fps: float = 30, play: bool = False) -> str:
    """The standalone animated page of ``plan`` as a string (see :func:`save_html`).

    Handy in a notebook: ``IPython.display.IFrame`` of a saved file, or an ``<iframe
    srcdoc=...>`` of this string (HTML-escape it first).
    """
    meshcat = _import_meshcat()

    _check_plan(plan)
    fps = _check_fps(fps)
    title, caption = _title(plan)
    recorder = _SceneRecorder(title, caption)
    recorder.duration = float(plan.duration)
    vis = meshcat.Visualizer(window=recorder)
    _build_scene(vis, plan, fps, bool(play))
    return str(vis.static_html())


def save_html(plan: Any, path: str | os.PathLike[str], *, fps: float = 30,
              play: bool = False) -> pathlib.Path:
    """Write one standalone animated HTML page of ``plan``.

    The page embeds meshcat's viewer and the scene (robot meshes animated along
    ``plan.sample(1 / fps)``, the TCP path, start and goal triads) and fetches nothing from
    the network. A bar at the bottom has Play / Pause and a time slider; meshcat's own
    "Animations" panel (top right, "Open Controls") works too.

    Args:
        plan: A :class:`~scurve_ptp.ptp.PTPPlan`.
        path: Output file; missing parent folders are created.
        fps: Animation keyframes per second [1/s], 0 < fps <= 240.
        play: Start playing when the page opens (``False``: show the start pose).

    Returns:
        The path written.

    Raises:
        InvalidInputError: ``plan`` is not a plan or ``fps`` is out of range.
    """
    text = html_string(plan, fps=fps, play=play)
    out = pathlib.Path(path)
    if out.is_dir():
        raise InvalidInputError("path", str(path), "a file path, not an existing folder")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return out


# --------------------------------------------------------------------------------------
# Live viewer
# --------------------------------------------------------------------------------------


def _serve() -> None:  # pragma: no cover - runs in the server subprocess
    """Entry point of the server subprocess: meshcat's bridge bound to 127.0.0.1 only.

    Both sockets take free ports from the OS. Prints ``zmq_url=`` and ``web_url=`` lines,
    then serves until SIGTERM or until its parent process is gone (checked every 0.5 s).
    """
    import tornado.httpserver
    import tornado.ioloop
    import tornado.netutil
    import zmq
    from meshcat.servers.tree import SceneTree
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    parent = os.getppid()

    class LocalBridge(ZMQWebSocketBridge):
        def __init__(self) -> None:  # replaces the all-interfaces constructor
            self.host = "127.0.0.1"
            self.websocket_pool: set[Any] = set()
            self.app = self.make_app()
            self.ioloop = tornado.ioloop.IOLoop.current()
            self.zmq_socket, self.zmq_stream, _ = self.setup_zmq("tcp://127.0.0.1:*")
            self.zmq_url = self.zmq_socket.getsockopt_string(zmq.LAST_ENDPOINT)
            sockets = tornado.netutil.bind_sockets(0, address="127.0.0.1")
            server = tornado.httpserver.HTTPServer(self.app)
            server.add_sockets(sockets)
            self.fileserver_port = sockets[0].getsockname()[1]
            self.web_url = f"http://127.0.0.1:{self.fileserver_port}/static/"
            self.tree = SceneTree()

    bridge = LocalBridge()

    def stop(*_: Any) -> None:
        bridge.ioloop.add_callback_from_signal(bridge.ioloop.stop)

    def watch_parent() -> None:
        if os.getppid() != parent:
            bridge.ioloop.stop()

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop
    tornado.ioloop.PeriodicCallback(watch_parent, 500).start()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    bridge.run()


def _start_server() -> tuple[subprocess.Popen[bytes], str, str]:
    """Start the 127.0.0.1-only server subprocess; return (process, zmq_url, web_url)."""
    env = dict(os.environ)
    src = str(pathlib.Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.Popen(
        [sys.executable, "-u", "-c", "from scurve_ptp.viz import _serve; _serve()"],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL,
        env=env, start_new_session=True,
    )
    urls: dict[str, str] = {}
    assert proc.stdout is not None
    deadline = time.monotonic() + _SERVER_START_TIMEOUT

    def read() -> None:
        assert proc.stdout is not None
        for raw in proc.stdout:
            line = raw.decode("utf-8", "replace").strip()
            key, _, value = line.partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
            if len(urls) == 2:
                break

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        reader.join(max(0.0, deadline - time.monotonic()))
    except BaseException:  # Ctrl-C / SIGTERM while waiting: leave no server behind
        _stop_process(proc)
        raise
    if len(urls) != 2:
        _stop_process(proc)
        raise ScurvePtpError(
            f"the meshcat server did not start within {_SERVER_START_TIMEOUT:g} s "
            f"(exit code {proc.poll()})"
        )
    # Keep draining stdout so the server never blocks on a full pipe.
    threading.Thread(target=lambda: proc.stdout and proc.stdout.read(), daemon=True).start()
    return proc, urls["zmq_url"], urls["web_url"]


def _stop_process(proc: subprocess.Popen[bytes], timeout: float = 5.0) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout)


class LiveViewer:
    """Handle on a running live viewer (returned by ``show(plan, wait=False)``).

    Attributes:
        url: The page to open, ``http://127.0.0.1:<port>/static/``.
        zmq_url: Where meshcat commands go (``tcp://127.0.0.1:<port>``).
        pid: Process id of the server subprocess.
        visualizer: The ``meshcat.Visualizer`` connected to it (send more objects if you
            like).
    """

    def __init__(self, proc: subprocess.Popen[bytes], zmq_url: str, url: str,
                 visualizer: Any) -> None:
        self._proc = proc
        self.zmq_url = zmq_url
        self.url = url
        self.pid = proc.pid
        self.visualizer = visualizer
        self._lock = threading.Lock()
        self._closed = False

    @property
    def running(self) -> bool:
        """Whether the server process is still alive."""
        return self._proc.poll() is None

    def wait(self) -> None:
        """Block until Ctrl-C, SIGTERM or the server's exit, then :meth:`close`."""
        previous = _sigterm_to_keyboard_interrupt()
        try:
            while self._proc.poll() is None:
                try:
                    self._proc.wait(0.5)
                except subprocess.TimeoutExpired:
                    pass
        except KeyboardInterrupt:
            pass
        finally:
            self.close()
            if previous is not None:
                signal.signal(signal.SIGTERM, previous)

    def close(self) -> None:
        """Stop the server process and drop the connection (idempotent)."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
        window = getattr(self.visualizer, "window", None)
        sock = getattr(window, "zmq_socket", None)
        if sock is not None:
            sock.close(linger=0)
        _stop_process(self._proc)

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:  # last resort; close() is the way
        with contextlib.suppress(Exception):
            self.close()

    def __repr__(self) -> str:
        state = "running" if self.running else "stopped"
        return f"<LiveViewer {self.url} ({state}, pid {self.pid})>"


def show(plan: Any, *, fps: float = 30, wait: bool = True,
         open_browser: bool = False) -> LiveViewer | None:
    """Play ``plan`` in a live Meshcat viewer on 127.0.0.1 and print its URL.

    The robot plays the motion once when a browser connects (replay it from meshcat's
    "Animations" panel: Open Controls → Animations → play / time). The TCP path and the
    start and goal triads are drawn as in :func:`save_html`.

    Args:
        plan: A :class:`~scurve_ptp.ptp.PTPPlan`.
        fps: Animation keyframes per second [1/s], 0 < fps <= 240.
        wait: Block until Ctrl-C or SIGTERM, then stop the server and return ``None``.
            ``False`` returns the running :class:`LiveViewer` (for notebooks and tests);
            call its ``close()`` when done.
        open_browser: Also open the URL in the default web browser.

    Returns:
        ``None`` if ``wait``, else the :class:`LiveViewer` handle.

    Raises:
        InvalidInputError: ``plan`` is not a plan or ``fps`` is out of range.
        ScurvePtpError: The server did not start.
    """
    import zmq

    meshcat = _import_meshcat()
    _check_plan(plan)
    fps = _check_fps(fps)
    previous = _sigterm_to_keyboard_interrupt() if wait else None
    try:
        return _show(meshcat, zmq, plan, fps, wait, open_browser)
    except KeyboardInterrupt:
        if not wait:
            raise
        return None  # Ctrl-C or SIGTERM while the scene was still being sent
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _sigterm_to_keyboard_interrupt() -> Any:
    """Make SIGTERM raise KeyboardInterrupt (main thread only); return the old handler."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def on_sigterm(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    return signal.signal(signal.SIGTERM, on_sigterm)


def _show(meshcat: Any, zmq: Any, plan: Any, fps: float, wait: bool,
          open_browser: bool) -> LiveViewer | None:
    proc, zmq_url, web_url = _start_server()
    viewer: LiveViewer | None = None
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its own URL
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, 30000)
        vis.window.zmq_socket.setsockopt(zmq.SNDTIMEO, 30000)
        viewer = LiveViewer(proc, zmq_url, web_url, vis)
        _build_scene(vis, plan, fps, play=True)
    except BaseException:
        if viewer is not None:
            viewer.close()
        else:
            _stop_process(proc)
        raise
    hint = " (Ctrl-C to stop)" if wait else ""
    print(f"Meshcat viewer: {web_url}{hint}", flush=True)
    if open_browser:
        webbrowser.open(web_url, new=2)
    if not wait:
        return viewer
    viewer.wait()
    return None
