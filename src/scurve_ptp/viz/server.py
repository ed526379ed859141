"""The live viewer: :func:`show` serves a plan's scene from a local Meshcat server.

The stock server's web side listens on all interfaces and ``Visualizer.close()`` is broken;
:func:`show` runs its own server process bound to 127.0.0.1 on free ports, stops it on
:meth:`LiveViewer.close`, on Ctrl-C and on SIGTERM, and the server exits by itself within a
second when its parent process is gone.
"""

from __future__ import annotations

import contextlib
import io
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
import webbrowser
from typing import Any

from ..errors import ScurvePtpError
from .scene import build_scene, check_fps, check_plan, import_meshcat

__all__ = ["LiveViewer", "serve", "show"]

_SERVER_START_TIMEOUT = 20.0  # [s]


def serve() -> None:  # pragma: no cover - runs in the server subprocess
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
    src = str(pathlib.Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.Popen(
        [sys.executable, "-u", "-c", "from scurve_ptp.viz.server import serve; serve()"],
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
        plan: A motion plan (:class:`~scurve_ptp.motion.base.MotionPlan`, e.g. a ``PTPPlan``).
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

    meshcat = import_meshcat()
    check_plan(plan)
    fps = check_fps(fps)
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
        build_scene(vis, plan, fps, play=True, static_pose=False)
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
