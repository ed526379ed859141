"""Meshcat output without a browser: the saved page's scene, and the live viewer's server.

The saved page is decoded back into meshcat's msgpack commands; expected poses come from
Pinocchio's forward kinematics (fresh ``Data``, independent of the viewer code) of the plan's
own samples. The live-viewer tests read the server's listening sockets from /proc and talk
to 127.0.0.1 only.
"""

from __future__ import annotations

import base64
import dataclasses
import os
import re
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import browser
import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")
umsgpack = pytest.importorskip("umsgpack")

from scurve_ptp import InvalidInputError  # noqa: E402
from scurve_ptp.motion.ptp import plan_ptp  # noqa: E402
from scurve_ptp.robot import load_robot  # noqa: E402
from scurve_ptp.viz import (  # noqa: E402
    GOAL_NODE,
    ROBOT_NODE,
    START_NODE,
    TCP_PATH_NODE,
    save_html,
    show,
)

FPS = 30.0
TOL_M = 1e-5      # float32 keyframes / points: ~1e-7 relative at 1 m
TOL_QUAT = 1e-5
TESTS_DIR = Path(__file__).resolve().parent


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------


def decode_page(text: str) -> list[dict[str, Any]]:
    """The meshcat commands embedded in a saved page, in order."""
    block = text.split("var commands = [", 1)[1].split("];", 1)[0]
    blobs = re.findall(r'"([A-Za-z0-9+/=]+)"', block)
    assert blobs, "no embedded commands"
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def by_type(cmds: list[dict[str, Any]], kind: str) -> dict[str, dict[str, Any]]:
    return {c["path"]: c for c in cmds if c["type"] == kind}


def ext_array(x: Any, dtype: Any = np.float32) -> np.ndarray:
    """A meshcat-packed numpy array (umsgpack Ext) as numpy."""
    return np.frombuffer(x.data, dtype=dtype)


def geometry_poses(robot: Any, gmodel: Any, q: np.ndarray) -> list[Any]:
    model = robot.model
    data, gdata = model.createData(), pin.GeometryData(gmodel)
    pin.updateGeometryPlacements(model, data, gmodel, gdata, np.asarray(q, dtype=float))
    return [pin.SE3(gdata.oMg[k]) for k in range(len(gmodel.geometryObjects))]


def ee_placement(robot: Any, q: np.ndarray) -> Any:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, np.asarray(q, dtype=float))
    return pin.SE3(data.oMf[robot.ee_frame_id])


def quat_close(q1: np.ndarray, q2: np.ndarray) -> bool:
    return min(np.max(np.abs(q1 - q2)), np.max(np.abs(q1 + q2))) < TOL_QUAT


def listening_sockets(pid: int) -> list[tuple[str, int]]:
    """(address, port) of the TCP sockets process ``pid`` listens on, from /proc."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    out = []
    for table, width in (("tcp", 8), ("tcp6", 32)):
        path = f"/proc/{pid}/net/{table}"
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = f.read().splitlines()[1:]
        for row in rows:
            cols = row.split()
            local, state, inode = cols[1], cols[3], cols[9]
            if state != "0A" or inode not in inodes:  # 0A: TCP_LISTEN
                continue
            hexaddr, hexport = local.split(":")
            assert len(hexaddr) == width
            raw = bytes.fromhex(hexaddr)
            if width == 8:
                addr = ".".join(str(b) for b in raw[::-1])
            else:  # four little-endian 32-bit words
                words = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
                addr = ":".join(words[i:i + 2].hex() for i in range(0, 16, 2))
            out.append((addr, int(hexport, 16)))
    return out


def process_gone(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            state = f.read().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return True
    return state in ("Z", "X")


def wait_until(predicate: Any, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            pytest.fail(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.05)


def children_of(pid: int) -> list[int]:
    kids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (FileNotFoundError, ProcessLookupError, IndexError, ValueError):
                continue
            if ppid == pid:
                kids.append(int(entry))
    return kids


# --------------------------------------------------------------------------------------
# fixtures
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pose_plan(plan: Any) -> Any:
    """A UR5 plan to a goal *pose* (FK of UR5_Q_GOAL), so ``goal_pose`` is set."""
    oMgoal = ee_placement(plan.robot, browser.UR5_Q_GOAL)
    return plan_ptp(plan.robot, oMgoal, start=browser.UR5_Q_START)


@pytest.fixture(scope="module")
def page(plan: Any, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    path = save_html(plan, tmp_path_factory.mktemp("viz") / "ur5.html", fps=FPS)
    return path, path.read_text(encoding="utf-8")


# --------------------------------------------------------------------------------------
# save_html
# --------------------------------------------------------------------------------------


def test_save_html_writes_one_standalone_file(page: tuple[Path, str]) -> None:
    path, text = page
    assert path.is_file() and path.suffix == ".html"
    umask = os.umask(0o022)
    os.umask(umask)
    # the usual permissions of a new file, not those of the temporary file (0o600)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    assert [p.name for p in path.parent.iterdir()] == [path.name]  # no temporary file left
    assert 0.5e6 < path.stat().st_size < 20e6
    head = text.split("<script>", 1)[0]
    assert "<title>scurve-ptp: ur5</title>" in head
    # nothing referenced by URL: no external script, stylesheet, image or websocket
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", text)
    assert "viewer.connect(" not in text.split("var viewer = new MeshCat.Viewer", 1)[1]


def test_robot_meshes_are_sent_as_triangles(plan: Any, page: tuple[Path, str]) -> None:
    cmds = decode_page(page[1])
    objects = by_type(cmds, "set_object")
    names = [go.name for go in plan.robot.visual_model.geometryObjects]
    for name in names:
        obj = objects[f"/meshcat/{ROBOT_NODE}/visuals/{name}"]["object"]
        (geometry,) = obj["geometries"]
        # a BufferGeometry with vertices, never meshcat's Collada file object (UR5 .dae bug)
        assert geometry["type"] == "BufferGeometry", (name, geometry["type"])
        assert ext_array(geometry["data"]["attributes"]["position"]["array"]).size > 300
    # the robot's own visual model is left as it was (the viewer works on a copy)
    assert all(go.meshPath.endswith(".dae") for go in plan.robot.visual_model.geometryObjects)


def test_keyframes_follow_pinocchio_fk_of_the_plan(plan: Any, page: tuple[Path, str]) -> None:
    cmds = decode_page(page[1])
    (anim,) = by_type(cmds, "set_animation").values()
    assert anim["options"]["play"] is False
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    t, q = plan.sample(1.0 / FPS)[:2]
    gmodel = plan.robot.visual_model
    expected = [geometry_poses(plan.robot, gmodel, qk) for qk in q]
    for k, go in enumerate(gmodel.geometryObjects):
        clip = clips[f"/meshcat/{ROBOT_NODE}/visuals/{go.name}"]
        tracks = {tr["name"]: tr for tr in clip["tracks"]}
        times = np.array([key["time"] for key in tracks[".position"]["keys"]]) / clip["fps"]
        np.testing.assert_allclose(times, t, atol=1e-9)
        for i in (0, len(t) // 2, len(t) - 1):
            oMg = expected[i][k]
            pos = np.array(tracks[".position"]["keys"][i]["value"])
            quat = np.array(tracks[".quaternion"]["keys"][i]["value"])  # (x, y, z, w)
            assert np.max(np.abs(pos - oMg.translation)) < TOL_M
            assert quat_close(quat, pin.Quaternion(oMg.rotation).coeffs())
    # the arm moves: the last link travels between the first and last keyframe
    assert np.linalg.norm(expected[-1][-1].translation - expected[0][-1].translation) > 0.05


def test_tcp_path_and_triads(pose_plan: Any, tmp_path: Path) -> None:
    text = save_html(pose_plan, tmp_path / "pose.html").read_text(encoding="utf-8")
    cmds = decode_page(text)
    objects = by_type(cmds, "set_object")
    transforms = by_type(cmds, "set_transform")
    robot = pose_plan.robot
    line = objects[f"/meshcat/{TCP_PATH_NODE}"]["object"]
    assert line["object"]["type"] == "Line"
    pts = ext_array(line["geometries"][0]["data"]["attributes"]["position"]["array"])
    pts = pts.reshape(-1, 3)
    assert len(pts) >= 50
    start = ee_placement(robot, pose_plan.q_start).translation
    end = ee_placement(robot, pose_plan.q_goal).translation
    assert np.max(np.abs(pts[0] - start)) < TOL_M
    assert np.max(np.abs(pts[-1] - end)) < TOL_M
    # every polyline point is the TCP at some time: check against a fine FK sampling
    qs = pose_plan.sample(pose_plan.duration / 2000)[1]
    fine = np.array([ee_placement(robot, qk).translation for qk in qs])
    gaps = np.min(np.linalg.norm(fine[None, :, :] - pts[:, None, :], axis=2), axis=1)
    assert gaps.max() < 2e-3  # [m]; 2000 samples of a < 2 m path are < 1 mm apart
    # triads: start at FK(q_start), goal at the requested goal pose (column-major 4x4)
    for node, expected in ((START_NODE, ee_placement(robot, pose_plan.q_start)),
                           (GOAL_NODE, pose_plan.goal_pose)):
        assert objects[f"/meshcat/{node}"]["object"]["object"]["type"] == "LineSegments"
        matrix = np.array(transforms[f"/meshcat/{node}"]["matrix"]).reshape(4, 4).T
        np.testing.assert_allclose(matrix, expected.homogeneous, atol=1e-12)


def test_play_flag(plan: Any, tmp_path: Path) -> None:
    text = save_html(plan, tmp_path / "play.html", play=True).read_text(encoding="utf-8")
    (anim,) = by_type(decode_page(text), "set_animation").values()
    assert anim["options"]["play"] is True


def test_save_html_starts_no_server(plan: Any, tmp_path: Path,
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    def no_process(*args: Any, **kwargs: Any) -> None:
        raise AssertionError("save_html must not start a process")

    monkeypatch.setattr(subprocess, "Popen", no_process)
    assert save_html(plan, tmp_path / "sub" / "dir" / "x.html").is_file()


@pytest.mark.parametrize("name", ["ur5", "panda", "paper5dof"])
def test_every_bundled_robot(name: str, tmp_path: Path) -> None:
    robot = load_robot(name)
    lo, hi = robot.lower, robot.upper
    q0 = np.clip(robot.home, lo, hi)
    q1 = np.clip(robot.home + 0.3, lo, hi)
    plan = plan_ptp(robot, q1, start=q0)
    cmds = decode_page(save_html(plan, tmp_path / f"{name}.html").read_text("utf-8"))
    objects = by_type(cmds, "set_object")
    assert robot.visual_model is not None  # every bundled robot has visuals
    for go in robot.visual_model.geometryObjects:
        assert f"/meshcat/{ROBOT_NODE}/visuals/{go.name}" in objects, go.name


def test_robot_without_meshes_shows_joint_markers(plan: Any, tmp_path: Path) -> None:
    bare = dataclasses.replace(plan.robot, visual_model=None, collision_model=None)
    bare_plan = dataclasses.replace(plan, robot=bare)
    cmds = decode_page(save_html(bare_plan, tmp_path / "bare.html").read_text("utf-8"))
    (anim,) = by_type(cmds, "set_animation").values()
    paths = {a["path"] for a in anim["animations"]}
    model = plan.robot.model
    for i in range(1, model.njoints):
        assert f"/meshcat/{ROBOT_NODE}/joints/{model.names[i]}" in paths


@pytest.mark.parametrize(
    "fps", [0, -1.0, float("nan"), float("inf"), 1000, "fast", "30", None, True]
)
def test_bad_fps(plan: Any, tmp_path: Path, fps: Any) -> None:
    with pytest.raises(InvalidInputError, match=r"fps .*0 < fps <= 240"):
        save_html(plan, tmp_path / "x.html", fps=fps)
    assert not (tmp_path / "x.html").exists()


def test_bad_plan_and_path(plan: Any, tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match="plan.*PTPPlan"):
        save_html(object(), tmp_path / "x.html")
    with pytest.raises(InvalidInputError, match="plan.*PTPPlan"):
        show("not a plan", wait=False)
    with pytest.raises(InvalidInputError, match="path.*not an existing folder"):
        save_html(plan, tmp_path)


def test_meshes_keep_their_own_colours_and_have_normals(plan: Any, page: tuple[Path, str]
                                                         ) -> None:
    cmds = decode_page(page[1])
    objects = by_type(cmds, "set_object")
    colours = set()
    for go in plan.robot.visual_model.geometryObjects:
        obj = objects[f"/meshcat/{ROBOT_NODE}/visuals/{go.name}"]["object"]
        (geometry,) = obj["geometries"]
        (material,) = obj["materials"]
        attrs = geometry["data"]["attributes"]
        n = ext_array(attrs["position"]["array"]).size // 3
        normals = ext_array(attrs["normal"]["array"]).reshape(-1, 3)
        assert normals.shape == (n, 3)
        np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
        rgb = ext_array(attrs["color"]["array"], np.uint8).reshape(-1, 3)
        assert rgb.shape == (n, 3) and attrs["color"]["normalized"] is True
        assert material["vertexColors"]
        colours |= {tuple(c) for c in np.unique(rgb, axis=0)}
    # UR5's Collada materials (diffuse colours of the .dae files, x 255): the blue caps
    # 0.25088 0.34752 0.4096 and the dark grey joints 0.14272 — not one flat grey
    assert (64, 89, 104) in colours and (36, 36, 36) in colours, sorted(colours)


def test_collada_triangles_match_what_pinocchio_loaded(plan: Any) -> None:
    from scurve_ptp.viz.meshes import view_mesh

    for go in plan.robot.visual_model.geometryObjects:
        mesh = view_mesh(go)
        assert mesh is not None and mesh.source == "collada", go.name
        bvh = np.asarray(go.geometry.vertices())
        np.testing.assert_allclose(mesh.vertices.min(axis=0), bvh.min(axis=0), atol=1e-5)
        np.testing.assert_allclose(mesh.vertices.max(axis=0), bvh.max(axis=0), atol=1e-5)
        assert len(mesh.faces) >= go.geometry.num_tris


def test_urdf_colour_when_the_file_gives_none_or_the_urdf_overrides(plan: Any,
                                                                    tmp_path: Path) -> None:
    from scurve_ptp.viz.meshes import view_mesh

    go = plan.robot.visual_model.geometryObjects[1].copy()
    go.meshColor = np.array([0.8, 0.1, 0.2, 1.0])
    bad = tmp_path / "broken.dae"
    bad.write_text("<COLLADA><not closed")
    go.meshPath = str(bad)  # unreadable Collada: Pinocchio's triangles in the URDF colour
    mesh = view_mesh(go)
    assert mesh is not None and mesh.source == "pinocchio"
    np.testing.assert_allclose(np.unique(mesh.colors, axis=0), [[0.8, 0.1, 0.2]], atol=1e-6)
    assert len(mesh.faces) == go.geometry.num_tris
    go = plan.robot.visual_model.geometryObjects[1].copy()
    go.meshColor = np.array([0.8, 0.1, 0.2, 1.0])
    go.overrideMaterial = True  # a URDF <material> wins over the file's colours
    mesh = view_mesh(go)
    assert mesh is not None and mesh.source == "pinocchio"
    np.testing.assert_allclose(np.unique(mesh.colors, axis=0), [[0.8, 0.1, 0.2]], atol=1e-6)


def _uv_sphere(n: int) -> np.ndarray:
    """Triangles (M, 3, 3) of a unit UV sphere with n bands and 2n sectors."""
    th = np.linspace(0.0, np.pi, n + 1)
    ph = np.linspace(0.0, 2.0 * np.pi, 2 * n + 1)
    P = np.stack([np.sin(th)[:, None] * np.cos(ph), np.sin(th)[:, None] * np.sin(ph),
                  np.cos(th)[:, None] * np.ones_like(ph)], axis=-1)
    P[:, -1] = P[:, 0]  # close the seam exactly
    tris = []
    for i in range(n):
        for j in range(2 * n):
            a, b, c, d = P[i, j], P[i + 1, j], P[i + 1, j + 1], P[i, j + 1]
            if i > 0:
                tris.append([a, b, d])
            if i < n - 1:
                tris.append([b, c, d])
    return np.array(tris)


def test_smooth_normals_follow_the_surface_and_keep_creases() -> None:
    from scurve_ptp.viz.meshes import smooth_normals

    # sphere: the vertex normal is the radial direction (within 1.5 deg with 24 bands),
    # where a flat face normal is off by up to ~7 deg
    tris = _uv_sphere(24)
    normals = smooth_normals(tris)
    radial = tris / np.linalg.norm(tris, axis=2, keepdims=True)
    err = np.degrees(np.arccos(np.clip(np.sum(normals * radial, axis=2), -1, 1)))
    assert err.max() < 1.5, err.max()
    flat = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    flat /= np.linalg.norm(flat, axis=1, keepdims=True)
    assert np.degrees(np.arccos(np.clip(np.sum(flat[:, None] * radial, axis=2), -1, 1))
                      ).max() > 5.0
    # cube: 90 deg edges are creases, every corner keeps its face's normal
    c = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    bottom = [[c[0], c[2], c[1]], [c[0], c[3], c[2]]]
    cube = []
    for R in (np.eye(3), np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]]),
              np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])):
        for tri in bottom:
            t = np.array(tri) @ R.T
            cube.append(t)
    cube = np.array(cube)
    n_cube = smooth_normals(cube)
    face = np.cross(cube[:, 1] - cube[:, 0], cube[:, 2] - cube[:, 0])
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    np.testing.assert_allclose(n_cube, np.repeat(face[:, None], 3, axis=1), atol=1e-12)


def test_camera_looks_at_the_robot_and_tcp_path(plan: Any, page: tuple[Path, str]) -> None:
    import json

    text = page[1]
    camera = json.loads(text.split("camera: ", 1)[1].split(" };", 1)[0])
    # independent box: Pinocchio FK of the visual meshes' vertices at start and goal
    robot = plan.robot
    gm = robot.visual_model
    pts = []
    for qk in (plan.q_start, plan.q_goal):
        for go, oMg in zip(gm.geometryObjects, geometry_poses(robot, gm, qk), strict=True):
            v = np.asarray(go.geometry.vertices())
            pts.append(v @ oMg.rotation.T + oMg.translation)
    cloud = np.concatenate(pts)
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    target = np.array(camera["target"])
    # the target is the middle of the box of robot (all its poses) + path: inside this box
    # grown by a 10 % margin, and not the world origin the viewer orbits by default
    margin = 0.1 * (hi - lo)
    assert np.all(target > lo - margin) and np.all(target < hi + margin), (target, lo, hi)
    assert np.linalg.norm(target) > 0.1
    assert camera["radius"] >= 0.5 * np.linalg.norm(hi - lo) * 0.99


def test_long_move_caps_the_keyframes(plan: Any, tmp_path: Path) -> None:
    from scurve_ptp.viz.scene import MAX_FRAMES

    slow = plan_ptp(plan.robot, browser.UR5_Q_GOAL, start=browser.UR5_Q_START,
                    velocity_scaling=1e-9)
    assert slow.duration > 1e9  # [s]
    text = save_html(slow, tmp_path / "slow.html").read_text(encoding="utf-8")
    (anim,) = by_type(decode_page(text), "set_animation").values()
    clip = anim["animations"][0]["clip"]
    keys = clip["tracks"][0]["keys"]
    assert len(keys) <= MAX_FRAMES
    # the clip still spans the whole move
    assert keys[-1]["time"] / clip["fps"] == pytest.approx(slow.duration, rel=1e-6)
    assert "keyframes every" in text.split("<body>", 1)[1].split("<script>", 1)[0]
    # a move that fits is not touched: one keyframe per 1/fps
    (anim,) = by_type(decode_page(save_html(plan, tmp_path / "x.html").read_text("utf-8")),
                      "set_animation").values()
    assert anim["animations"][0]["clip"]["fps"] == 30


def test_bad_output_paths_are_invalid_input(plan: Any, tmp_path: Path) -> None:
    (tmp_path / "f").write_text("x")
    for bad in (tmp_path / "f" / "x.html", tmp_path / "f" / "sub" / "x.html"):
        with pytest.raises(InvalidInputError, match=r"^path = .* is a file"):
            save_html(plan, bad)
    with pytest.raises(InvalidInputError, match="^path"):
        save_html(plan, "")
    for other in (5, b"x.html", None):  # was a bare TypeError from os.fspath
        with pytest.raises(InvalidInputError, match="^path = .*a file path") as exc:
            save_html(plan, other)  # type: ignore[arg-type]
        assert type(other).__name__ in str(exc.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]


def test_failed_write_leaves_nothing(plan: Any, tmp_path: Path,
                                     monkeypatch: pytest.MonkeyPatch) -> None:
    import errno

    def no_space(*args: Any) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", no_space)
    target = tmp_path / "new" / "deeper" / "x.html"
    with pytest.raises(OSError, match=re.escape(str(target))) as exc:
        save_html(plan, target)
    assert exc.value.errno == errno.ENOSPC and not isinstance(exc.value, InvalidInputError)
    assert list(tmp_path.iterdir()) == []


def test_file_size_limit_leaves_nothing(tmp_path: Path) -> None:
    """A real failing write: RLIMIT_FSIZE in a child process (EFBIG past 100 kB)."""
    target = tmp_path / "sub" / "x.html"
    code = f"""
import errno, resource, signal, sys
sys.path.insert(0, {str(TESTS_DIR)!r})
import browser
plan = browser.ur5_plan()
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))
from scurve_ptp.viz import save_html
try:
    save_html(plan, {str(target)!r})
except OSError as exc:
    print(type(exc).__name__, exc.errno == errno.EFBIG, {str(target)!r} in str(exc))
    sys.exit(0)
sys.exit("no error")
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["OSError", "True", "True"]
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------------------
# show
# --------------------------------------------------------------------------------------


def test_show_serves_on_loopback_only_and_close_stops_it(
    plan: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    handle = show(plan, wait=False)
    assert handle is not None
    try:
        m = re.fullmatch(r"http://127\.0\.0\.1:(\d+)/static/", handle.url)
        assert m, handle.url
        assert handle.url in capsys.readouterr().out
        assert handle.zmq_url.startswith("tcp://127.0.0.1:")
        sockets = listening_sockets(handle.pid)
        ports = {port for _, port in sockets}
        assert int(m.group(1)) in ports
        assert int(handle.zmq_url.rsplit(":", 1)[1]) in ports
        assert all(addr == "127.0.0.1" for addr, _ in sockets), sockets
        with urllib.request.urlopen(handle.url, timeout=10) as resp:
            assert resp.status == 200
            assert "MeshCat" in resp.read().decode("utf-8")
        assert handle.running
    finally:
        handle.close()
    assert not handle.running
    assert process_gone(handle.pid)
    handle.close()  # idempotent
    with pytest.raises(urllib.error.URLError):
        urllib.request.urlopen(handle.url, timeout=5)


SHOW_SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
import browser
from scurve_ptp.viz import show
show(browser.ur5_plan(), wait=True)
print("show returned", flush=True)
"""


def _start_show_process() -> tuple[subprocess.Popen[str], int, str]:
    proc = subprocess.Popen(
        [sys.executable, "-c", SHOW_SCRIPT.format(tests=str(TESTS_DIR))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()  # blocks until show() prints its URL (or the child dies)
    m = re.search(r"http://127\.0\.0\.1:\d+/static/", line)
    if not m:
        proc.kill()
        pytest.fail(f"no URL from show(): {line!r} {proc.communicate()[1][-2000:]}")
    (server,) = children_of(proc.pid)
    return proc, server, m.group(0)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_stops_show_and_its_server(sig: int) -> None:
    proc, server, url = _start_show_process()
    try:
        with urllib.request.urlopen(url, timeout=10) as resp:
            assert resp.status == 200
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err[-2000:]
    assert "show returned" in out
    assert "Traceback" not in err
    wait_until(lambda: process_gone(server), 5.0, f"server {server} to exit")


def test_server_exits_when_its_parent_is_killed() -> None:
    proc, server, _ = _start_show_process()
    proc.kill()  # SIGKILL: no handler runs; the server's parent watchdog must notice
    proc.communicate(timeout=10)
    wait_until(lambda: process_gone(server), 5.0, f"orphaned server {server} to exit")


def test_missing_browser_skips_or_fails_in_ci(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(browser, "chromium_path", lambda: None)
    monkeypatch.delenv("SCURVE_PTP_REQUIRE_BROWSER", raising=False)
    with pytest.raises(pytest.skip.Exception, match="chromium is not installed"):
        browser.require_chromium()
    monkeypatch.setenv("SCURVE_PTP_REQUIRE_BROWSER", "1")
    with pytest.raises(pytest.fail.Exception, match="SCURVE_PTP_REQUIRE_BROWSER=1"):
        browser.require_chromium()


# --------------------------------------------------------------------------------------
# obstacles, closest pair, first contact
# --------------------------------------------------------------------------------------

#: A UR5 pose goal whose fastest IK candidate sweeps the forearm through BOX (t ~ 0.36 s);
#: plan_ptp(collisions="avoid") returns the next candidate (examples/05_collisions.ipynb).
COLLIDE_START = ((0.40, -0.30, 0.40), (np.pi, 0.0, 0.0))
COLLIDE_GOAL = ((-0.27, 0.32, 0.46), (np.pi, 0.0, 0.0))
BOX = ((0.1, 0.1, 0.1), ((-0.1, 0.11, 0.56), (0.0, 0.0, 0.0)))


def collision_scene(extra: bool = False) -> Any:
    from scurve_ptp.scene import Scene

    scene = Scene()
    scene.add_plane("table")
    scene.add_box("box", *BOX)
    if extra:
        scene.add_sphere("ball", 0.05, ((0.5, 0.3, 0.1), (0.0, 0.0, 0.0)))
        scene.add_cylinder("post", 0.03, 0.5, ((-0.4, -0.4, 0.25), (0.0, 0.0, 0.0)))
        scene.add_capsule("rod", 0.03, 0.3, ((0.4, -0.5, 0.3), (0.3, 0.0, 0.0)))
        mesh_file = load_robot("ur5").visual_model.geometryObjects[3].meshPath  # a .dae
        scene.add_mesh("part", mesh_file, ((0.6, 0.6, 0.0), (0.0, 0.0, 0.0)))
    return scene


def caption(text: str) -> str:
    spans = re.findall(r"<span>(.*?)</span>", text.split("<script>", 1)[0], re.S)
    return spans[-1]


def test_obstacles_are_drawn_semi_transparent(plan: Any, tmp_path: Path) -> None:
    from scurve_ptp import pose
    from scurve_ptp.viz import CLOSEST_NODE, HIGHLIGHT_NODE, SCENE_NODE

    scene = collision_scene(extra=True)
    p = plan_ptp(plan.robot, pose(COLLIDE_GOAL[0], rpy=COLLIDE_GOAL[1]),
                 pose(COLLIDE_START[0], rpy=COLLIDE_START[1]), scene=scene)
    text = save_html(p, tmp_path / "scene.html").read_text("utf-8")
    cmds = decode_page(text)
    objects = by_type(cmds, "set_object")
    transforms = by_type(cmds, "set_transform")
    kinds = {"table": "BoxGeometry", "box": "BoxGeometry", "ball": "SphereGeometry",
             "post": "CylinderGeometry", "rod": "BufferGeometry", "part": "BufferGeometry"}
    for name, kind in kinds.items():
        obj = objects[f"/meshcat/{SCENE_NODE}/{name}"]["object"]
        assert obj["geometries"][0]["type"] == kind, name
        (material,) = obj["materials"]
        assert 0.0 < material["opacity"] < 1.0 and material["transparent"] is True, name
    # the box where the scene puts it; the table a 3 m patch under the base, top at z = 0
    M = np.array(transforms[f"/meshcat/{SCENE_NODE}/box"]["matrix"]).reshape(4, 4).T
    np.testing.assert_allclose(M[:3, 3], BOX[1][0], atol=1e-12)
    table = objects[f"/meshcat/{SCENE_NODE}/table"]["object"]["geometries"][0]
    assert table["width"] == table["height"] == pytest.approx(3.0)
    T = np.array(transforms[f"/meshcat/{SCENE_NODE}/table"]["matrix"]).reshape(4, 4).T
    assert T[2, 3] + 0.5 * table["depth"] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(T[:2, 3]) < 1e-9  # the UR5 base is at the origin
    # the cylinder's axis (meshcat's y) along the scene's z
    C = np.array(transforms[f"/meshcat/{SCENE_NODE}/post"]["matrix"]).reshape(4, 4).T
    np.testing.assert_allclose(C[:3, 1], [0.0, 0.0, 1.0], atol=1e-12)
    # the plan avoided the box: the closest pair marked, a segment between its points
    check = p.check
    assert p.collision_results[0].free is False and check.collision_free is True
    a, b = check.min_distance_pair
    assert f"/meshcat/{CLOSEST_NODE}/segment" in objects
    seg = ext_array(objects[f"/meshcat/{CLOSEST_NODE}/segment"]["object"]["geometries"][0]
                    ["data"]["attributes"]["position"]["array"]).reshape(-1, 3)
    assert np.linalg.norm(seg[1] - seg[0]) == pytest.approx(check.min_distance, abs=1e-4)
    (anim,) = by_type(cmds, "set_animation").values()
    animated = {x["path"] for x in anim["animations"]}
    for name in (a, b):
        if name in scene:
            continue
        assert f"/meshcat/{HIGHLIGHT_NODE}/{name}" in objects
        assert f"/meshcat/{HIGHLIGHT_NODE}/{name}" in animated
    assert (f"closest {check.min_distance * 1e3:.1f} mm ({a} / {b}) at "
            f"t = {check.min_distance_time:.3f} s") in caption(text)


def test_first_contact_is_marked_red_at_the_tcp(plan: Any, tmp_path: Path) -> None:
    from scurve_ptp import pose
    from scurve_ptp.viz import CONTACT_NODE

    p = plan_ptp(plan.robot, pose(COLLIDE_GOAL[0], rpy=COLLIDE_GOAL[1]),
                 pose(COLLIDE_START[0], rpy=COLLIDE_START[1]),
                 scene=collision_scene(), collisions="report")
    check = p.check
    assert check.ok is False and check.first_contact is not None
    t_c, pair, q_c = check.first_contact
    assert "box" in pair
    text = save_html(p, tmp_path / "contact.html").read_text("utf-8")
    cmds = decode_page(text)
    objects = by_type(cmds, "set_object")
    transforms = by_type(cmds, "set_transform")
    marker = objects[f"/meshcat/{CONTACT_NODE}/tcp"]["object"]
    assert marker["geometries"][0]["type"] == "SphereGeometry"
    assert marker["materials"][0]["color"] == 0xFF0000
    M = np.array(transforms[f"/meshcat/{CONTACT_NODE}/tcp"]["matrix"]).reshape(4, 4).T
    tcp = ee_placement(plan.robot, p.evaluate([t_c])[0][0]).translation
    np.testing.assert_allclose(M[:3, 3], tcp, atol=1e-9)
    assert f"contact {pair[0]} / {pair[1]} at t = {t_c:.3f} s" in caption(text)
    lines = dict(_legend_lines(text))
    (contact,) = [lb for lb in lines if lb.startswith("first contact")]
    assert lines[contact] == [f"/meshcat/{CONTACT_NODE}"] and "obstacles (translucent)" in lines


def test_no_collision_marks_when_ignored(plan: Any, tmp_path: Path) -> None:
    from scurve_ptp.viz import CLOSEST_NODE, CONTACT_NODE, SCENE_NODE

    p = plan_ptp(plan.robot, browser.UR5_Q_GOAL, start=browser.UR5_Q_START,
                 collisions="ignore")
    text = save_html(p, tmp_path / "ignored.html").read_text("utf-8")
    assert "check" not in p.__dict__  # the lazy check was not computed
    paths = set(by_type(decode_page(text), "set_object"))
    assert not any(x.startswith(f"/meshcat/{n}") for x in paths
                   for n in (SCENE_NODE, CLOSEST_NODE, CONTACT_NODE))
    assert "closest" not in caption(text) and "contact" not in caption(text)


# --------------------------------------------------------------------------------------
# floor grid, legend, camera fit (issue 22)
# --------------------------------------------------------------------------------------


def _legend_lines(text: str) -> list[tuple[str, list[str]]]:
    """(label, node paths) of each legend line of a saved page."""
    import html as html_mod
    import json

    box = text.split('<details id="scurve-ptp-legend"', 1)[1].split("</details>", 1)[0]
    out = []
    for nodes, label in re.findall(r'data-nodes="([^"]*)">.*?</span>(.*?)</label>', box):
        out.append((html_mod.unescape(label), json.loads(html_mod.unescape(nodes))))
    return out


def test_floor_is_sized_to_the_scene_and_under_it(plan: Any, page: tuple[Path, str]) -> None:
    from scurve_ptp.viz import FLOOR_NODE

    cmds = decode_page(page[1])
    hidden = [c for c in cmds if c["type"] == "set_property" and c["path"] == "/Grid"]
    assert hidden and hidden[-1]["property"] == "visible" and hidden[-1]["value"] is False
    obj = by_type(cmds, "set_object")[f"/meshcat/{FLOOR_NODE}"]["object"]
    seg = ext_array(obj["geometries"][0]["data"]["attributes"]["position"]["array"]
                    ).reshape(-1, 3)
    # independent box: Pinocchio FK of the visual meshes' vertices at start and goal
    gm = plan.robot.visual_model
    pts = []
    for qk in (plan.q_start, plan.q_goal):
        for go, oMg in zip(gm.geometryObjects, geometry_poses(plan.robot, gm, qk), strict=True):
            pts.append(np.asarray(go.geometry.vertices()) @ oMg.rotation.T + oMg.translation)
    cloud = np.concatenate(pts)
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    z = np.unique(seg[:, 2])
    assert z.size == 1 and z[0] <= lo[2] + 1e-6  # one level, under everything
    assert z[0] == pytest.approx(min(0.0, lo[2]), abs=1e-6)  # the UR5 stands at z = 0
    assert np.all(seg[:, :2].min(axis=0) < lo[:2]) and np.all(seg[:, :2].max(axis=0) > hi[:2])
    side = float(seg[:, 0].max() - seg[:, 0].min())
    assert side < 4.0 * float(np.max(hi[:2] - lo[:2]))  # sized to the scene, not 20 m
    lines = seg.shape[0] // 2
    assert 6 <= lines <= 2 * 21  # at most 20 cells a side
    label = [lb for lb, nodes in _legend_lines(page[1]) if f"/meshcat/{FLOOR_NODE}" in nodes]
    spacing = side / (lines // 2 - 1)
    assert label == [f"floor grid, {spacing:.2g} m cells"]


@pytest.mark.parametrize("lo, hi", [([-0.2, -0.3, 0.0], [0.5, 0.6, 0.9]),
                                    ([2.0, 3.0, -0.4], [2.1, 3.05, 0.1]),
                                    ([-5.0, -5.0, 0.2], [5.0, 5.0, 2.0])])
def test_floor_grid_covers_the_box(lo: list[float], hi: list[float]) -> None:
    from scurve_ptp.viz.scene import floor_grid

    f = floor_grid(np.array(lo), np.array(hi))
    (cx, cy), half = f.centre, f.half
    assert cx - half < lo[0] and cx + half > hi[0] and cy - half < lo[1] and cy + half > hi[1]
    assert f.z == min(0.0, lo[2])
    assert 2 * half / f.spacing <= 20 + 1e-9 and half / f.spacing == pytest.approx(
        round(half / f.spacing))


def test_legend_lists_what_the_page_draws(plan: Any, page: tuple[Path, str],
                                          tmp_path: Path) -> None:
    """The legend's lines name nodes the page has, and only the marks that are drawn."""
    lines = _legend_lines(page[1])
    labels = " | ".join(lb for lb, _ in lines)
    assert "TCP path" in labels and "start and goal frames" in labels
    assert "closest pair" in labels and "gold" in labels  # the UR5 plan's check found one
    assert "first contact" not in labels and "obstacles" not in labels
    drawn = {c["path"] for c in decode_page(page[1]) if c["type"] == "set_object"}
    for _, nodes in lines:
        for node in nodes:
            assert node == "/Axes" or any(p.startswith(node) for p in drawn), node
    p = plan_ptp(plan.robot, browser.UR5_Q_GOAL, start=browser.UR5_Q_START,
                 collisions="ignore")
    labels = " | ".join(lb for lb, _ in _legend_lines(save_html(p, tmp_path / "i.html")
                                                        .read_text("utf-8")))
    assert "closest pair" not in labels and "TCP path" in labels


@pytest.mark.parametrize("seed", range(4))
def test_view_extent_fits_every_point(seed: int) -> None:
    """At the distance the page computes from the extent, every point of the cloud projects
    inside the fill fraction of the window (an independent look-at pinhole camera here),
    and a 2 % closer camera loses one: the reduced extent is exact, not just safe."""
    from scurve_ptp.viz.page import VIEW_FILL
    from scurve_ptp.viz.scene import CAMERA_DIRECTION, view_extent

    rng = np.random.default_rng(seed)
    cloud = rng.normal(size=(3000, 3)) * rng.uniform(0.1, 1.0, 3) + rng.uniform(-1, 1, 3)
    target, ext = view_extent(cloud, CAMERA_DIRECTION)
    assert len(ext) < 0.2 * len(cloud)
    vfov = np.radians(75.0)
    for aspect in (1024 / 768, 0.6, 2.0):
        hfov = 2 * np.arctan(np.tan(vfov / 2) * aspect)
        kx, ky = VIEW_FILL * np.tan(hfov / 2), VIEW_FILL * np.tan(vfov / 2)
        d = max(float(np.max(ext[:, 0] / kx - ext[:, 2])),
                float(np.max(ext[:, 1] / ky - ext[:, 2])))

        def ndc(dist: float, hfov: float = hfov) -> np.ndarray:
            eye = target + dist * CAMERA_DIRECTION
            fwd = (target - eye) / np.linalg.norm(target - eye)
            right = np.cross(fwd, [0, 0, 1.0])
            right /= np.linalg.norm(right)
            up = np.cross(right, fwd)
            rel = cloud - eye
            depth = rel @ fwd
            assert np.all(depth > 0)
            return np.column_stack([(rel @ right) / depth / np.tan(hfov / 2),
                                    (rel @ up) / depth / np.tan(vfov / 2)])

        assert np.max(np.abs(ndc(d))) <= VIEW_FILL + 1e-9
        assert np.max(np.abs(ndc(0.98 * d))) > VIEW_FILL
