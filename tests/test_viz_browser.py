"""The Meshcat pages in real headless Chromium (Debian ``chromium`` through Playwright).

Skipped without Chromium unless ``SCURVE_PTP_REQUIRE_BROWSER=1`` (CI), which fails instead.
Expected poses come from Pinocchio's forward kinematics of the plan's samples, not from the
page builder. The page is polled, never waited on with sleeps.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from typing import Any

import browser
import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

FPS = 30.0
POSE_TOL_M = 1e-4     # float32 keyframes in the page, ~1e-7 relative: 0.1 mm is generous
POSE_TOL_ROT = 1e-3   # rotation-matrix entries (dimensionless)
TIMEOUT_MS = 15_000

# JS: the meshcat scene node at a path like "/meshcat/a/b" without creating missing nodes.
JS_NODE = """
window.__node = function (path) {
  let node = viewer.scene_tree;
  for (const name of path.split("/").filter(s => s.length > 0)) {
    node = node.children[name];
    if (node === undefined) { return null; }
  }
  return node;
};
window.__meshPose = function (path) {
  // Pose of the mesh at `path` relative to meshcat's root node ("/meshcat" is the world of
  // the Python side; the three.js scene above it is rotated to Y-up), column-major 4x4.
  viewer.scene.updateMatrixWorld(true);
  const root = window.__node("/meshcat").object;
  const mesh = window.__node(path).children["<object>"].object;
  const rel = root.matrixWorld.clone().invert().multiply(mesh.matrixWorld);
  return Array.from(rel.elements);
};
"installed";
"""


def visual_paths(plan: Any) -> list[str]:
    """Scene paths of the robot's visual meshes, from the robot's own visual model."""
    from scurve_ptp.viz import ROBOT_NODE

    return [f"/meshcat/{ROBOT_NODE}/visuals/{go.name}"
            for go in plan.robot.visual_model.geometryObjects]


def geometry_poses(plan: Any, q: np.ndarray) -> list[np.ndarray]:
    """World placements of the visual geometries at ``q`` by Pinocchio FK [m]."""
    model, gmodel = plan.robot.model, plan.robot.visual_model
    data, gdata = model.createData(), pin.GeometryData(gmodel)
    pin.updateGeometryPlacements(model, data, gmodel, gdata, np.asarray(q, dtype=float))
    return [gdata.oMg[k].homogeneous.copy() for k in range(len(gmodel.geometryObjects))]


def page_pose(page: Any, path: str) -> np.ndarray:
    return np.array(page.evaluate("p => window.__meshPose(p)", path)).reshape(4, 4).T


def assert_pose_close(actual: np.ndarray, expected: np.ndarray, what: str) -> None:
    dp = float(np.max(np.abs(actual[:3, 3] - expected[:3, 3])))
    dr = float(np.max(np.abs(actual[:3, :3] - expected[:3, :3])))
    assert dp < POSE_TOL_M and dr < POSE_TOL_ROT, f"{what}: |dp| = {dp:.2e} m, |dR| = {dr:.2e}"


def next_frames(page: Any) -> None:
    """Let the viewer render twice (its render loop runs on requestAnimationFrame)."""
    page.evaluate(
        "() => new Promise(r => { viewer.set_dirty();"
        " requestAnimationFrame(() => requestAnimationFrame(r)); })"
    )


@pytest.fixture(scope="module")
def html_file(plan: Any, tmp_path_factory: pytest.TempPathFactory) -> Any:
    from scurve_ptp.viz import save_html

    return save_html(plan, tmp_path_factory.mktemp("viz") / "ur5.html", fps=FPS)


@pytest.fixture(scope="module")
def context() -> Iterator[Any]:
    with browser.launch() as ctx:
        yield ctx


@pytest.fixture(scope="module")
def loaded(
    context: Any, html_file: Any, plan: Any
) -> Iterator[tuple[Any, browser.RequestLog, list[str]]]:
    """The saved page open in Chromium with its meshes arrived, all requests logged."""
    page = context.new_page()
    log = browser.RequestLog(page)
    try:
        errors: list[str] = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.goto(html_file.resolve().as_uri(), wait_until="load", timeout=TIMEOUT_MS)
        page.wait_for_function("() => window.scurvePtp !== undefined", timeout=TIMEOUT_MS)
        page.evaluate(JS_NODE)
        paths = visual_paths(plan)
        page.wait_for_function(
            """paths => paths.every(p => {
                 const n = window.__node(p);
                 return n !== null && n.children["<object>"] !== undefined
                     && n.children["<object>"].object.isMesh; })""",
            arg=paths, timeout=TIMEOUT_MS,
        )
        yield page, log, errors
    finally:
        page.close()


def test_page_loads_without_errors(loaded: Any, plan: Any) -> None:
    page, _, errors = loaded
    assert errors == []
    duration = page.evaluate("() => window.scurvePtp.duration")
    assert duration == pytest.approx(plan.duration, abs=1e-9)
    # meshcat's own animation panel exists and knows the clip length (float32 key times)
    assert page.evaluate("() => viewer.animator.time_scrubber !== null")
    assert page.evaluate("() => viewer.animator.duration") == pytest.approx(
        plan.duration, rel=1e-6
    )


def test_robot_meshes_are_in_the_scene(loaded: Any, plan: Any) -> None:
    page, _, _ = loaded
    counts = page.evaluate(
        """paths => paths.map(p =>
             window.__node(p).children["<object>"].object.geometry.attributes.position.count)""",
        visual_paths(plan),
    )
    assert len(counts) == len(plan.robot.visual_model.geometryObjects) > 0
    assert min(counts) > 100, counts  # real meshes, not placeholders


def test_seeking_moves_the_arm_along_the_plan(loaded: Any, plan: Any) -> None:
    page, _, _ = loaded
    t, q = plan.sample(1.0 / FPS)[:2]
    paths = visual_paths(plan)
    # seek to keyframe times: the page must show Pinocchio's FK of those samples
    for k in (0, len(t) // 2, len(t) - 1):
        page.evaluate("t => viewer.animator.seek(t)", float(t[k]))
        expected = geometry_poses(plan, q[k])
        for path, oMg in zip(paths, expected, strict=True):
            assert_pose_close(page_pose(page, path), oMg, f"{path} at t = {t[k]:.4f} s")
    # and the wrist really moved between start and goal
    page.evaluate("() => viewer.animator.seek(0)")
    p0 = page_pose(page, paths[-1])[:3, 3]
    page.evaluate("t => viewer.animator.seek(t)", float(plan.duration))
    p1 = page_pose(page, paths[-1])[:3, 3]
    assert np.linalg.norm(p1 - p0) > 0.05


def test_time_slider_and_play_button(loaded: Any, plan: Any) -> None:
    page, _, _ = loaded
    t, q = plan.sample(1.0 / FPS)[:2]
    paths = visual_paths(plan)
    k = len(t) // 3
    page.evaluate(
        """t => { const s = document.getElementById("scurve-ptp-time");
                  s.value = t; s.dispatchEvent(new Event("input")); }""",
        float(t[k]),
    )
    assert_pose_close(page_pose(page, paths[-1]), geometry_poses(plan, q[k])[-1], "slider")
    # meshcat's own "Animations" time control (dat.GUI) seeks too; it rounds to its 1 ms
    # step, so take a keyframe on a 0.1 s boundary (k = 3 m at 30 fps)
    k2 = 3 * ((2 * len(t) // 3) // 3)
    assert abs(t[k2] * 1000 - round(t[k2] * 1000)) < 1e-6
    page.evaluate("t => viewer.animator.time_scrubber.setValue(t)", float(t[k2]))
    assert_pose_close(page_pose(page, paths[-1]), geometry_poses(plan, q[k2])[-1], "meshcat")
    page.evaluate("() => viewer.animator.seek(0)")
    page.click("#scurve-ptp-play")
    page.wait_for_function("() => viewer.animator.time > 0", timeout=TIMEOUT_MS)
    page.wait_for_function("() => !viewer.animator.playing", timeout=TIMEOUT_MS)
    # played to the end: the arm rests at the goal
    assert_pose_close(page_pose(page, paths[-1]), geometry_poses(plan, q[-1])[-1], "end")


def _screenshot(page: Any) -> np.ndarray:
    from PIL import Image

    next_frames(page)
    png = page.screenshot(clip={"x": 0, "y": 0, "width": 1024, "height": 700})
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_screenshot_shows_the_robot(loaded: Any, plan: Any) -> None:
    page, _, _ = loaded
    from scurve_ptp.viz import ROBOT_NODE

    node = f"/meshcat/{ROBOT_NODE}"
    page.evaluate("() => viewer.animator.seek(0)")
    with_robot = _screenshot(page)
    page.evaluate("p => window.__node(p).object.visible = false", node)
    try:
        without_robot = _screenshot(page)
    finally:
        page.evaluate("p => window.__node(p).object.visible = true", node)
    assert with_robot.std() > 10.0  # not a blank page
    changed = np.max(np.abs(with_robot - without_robot), axis=2) > 30
    # the robot covers a visible part of the 1024 x 700 view (UR5 here: several percent)
    assert changed.mean() > 0.005, f"robot pixels: {changed.mean():.4%}"


def test_page_makes_no_outside_request(loaded: Any) -> None:
    page, log, _ = loaded
    next_frames(page)
    assert log.seen, "the request log saw nothing: routing is not in effect"
    assert log.outside() == []


def test_request_log_catches_outside_requests(context: Any) -> None:
    """Control for the test above: an outside request is seen and blocked."""
    page = context.new_page()
    log = browser.RequestLog(page)
    try:
        page.set_content('<img src="http://192.0.2.1/x.png">')  # TEST-NET-1, never routed
        page.wait_for_function("() => document.images[0].complete", timeout=TIMEOUT_MS)
        assert log.outside() == ["http://192.0.2.1/x.png"]
        assert log.blocked == ["http://192.0.2.1/x.png"]
    finally:
        page.close()


def test_live_viewer_page_receives_the_scene(context: Any, plan: Any) -> None:
    from scurve_ptp.viz import show

    handle = show(plan, wait=False)
    assert handle is not None
    page = context.new_page()
    origin = handle.url.split("/static/")[0]
    outside: list[str] = []
    page.on("request", lambda r: None if r.url.startswith(origin) else outside.append(r.url))
    try:
        page.goto(handle.url, timeout=TIMEOUT_MS)
        page.wait_for_function("() => typeof viewer !== 'undefined'", timeout=TIMEOUT_MS)
        page.evaluate(JS_NODE)
        paths = visual_paths(plan)
        page.wait_for_function(
            """paths => paths.every(p => { const n = window.__node(p);
                 return n !== null && n.children["<object>"] !== undefined
                     && n.children["<object>"].object.isMesh; })""",
            arg=paths, timeout=TIMEOUT_MS,
        )
        # the live page auto-plays once and ends at the goal
        page.wait_for_function(
            "() => viewer.animator.actions.length > 0 && !viewer.animator.playing"
            " && viewer.animator.time > 0",
            timeout=TIMEOUT_MS,
        )
        q_goal = plan.sample(1.0 / FPS)[1][-1]
        assert_pose_close(page_pose(page, paths[-1]), geometry_poses(plan, q_goal)[-1], "live")
        assert [u for u in outside if not browser.is_local(u)] == []
    finally:
        page.close()
        handle.close()


def test_autoplay_page_plays_to_the_goal(context: Any, plan: Any, tmp_path: Any) -> None:
    from scurve_ptp.viz import save_html

    path = save_html(plan, tmp_path / "autoplay.html", fps=FPS, play=True)
    page = context.new_page()
    log = browser.RequestLog(page)
    try:
        page.goto(path.as_uri(), timeout=TIMEOUT_MS)
        page.wait_for_function("() => window.scurvePtp !== undefined", timeout=TIMEOUT_MS)
        page.evaluate(JS_NODE)
        page.wait_for_function("() => viewer.animator.time > 0", timeout=TIMEOUT_MS)
        page.wait_for_function("() => !viewer.animator.playing", timeout=TIMEOUT_MS)
        q_goal = plan.sample(1.0 / FPS)[1][-1]
        paths = visual_paths(plan)
        for path_, oMg in zip(paths, geometry_poses(plan, q_goal), strict=True):
            assert_pose_close(page_pose(page, path_), oMg, f"{path_} after autoplay")
        assert log.outside() == []
    finally:
        page.close()


# --------------------------------------------------------------------------------------
# what users see: the meshes' own colours, the robot framed in the middle of the view
# --------------------------------------------------------------------------------------

W, H = 1024, 768  # the viewport (browser.CHROMIUM_ARGS)


def _full_screenshot(page: Any) -> np.ndarray:
    from PIL import Image

    next_frames(page)
    png = page.screenshot(clip={"x": 0, "y": 0, "width": W, "height": H})
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def robot_pixels(page: Any) -> tuple[np.ndarray, np.ndarray]:
    """(mask of the pixels the robot covers, the start-pose screenshot); the mask is what
    changes when the robot node is hidden, the meshcat bar and panel are static."""
    from scurve_ptp.viz import ROBOT_NODE

    node = f"/meshcat/{ROBOT_NODE}"
    page.evaluate("() => viewer.animator.seek(0)")
    with_robot = _full_screenshot(page)
    page.evaluate("p => window.__node(p).object.visible = false", node)
    try:
        without_robot = _full_screenshot(page)
    finally:
        page.evaluate("p => window.__node(p).object.visible = true", node)
    changed = np.max(np.abs(with_robot - without_robot), axis=2) > 30
    return changed, with_robot


def interior(mask: np.ndarray, k: int = 2) -> np.ndarray:
    """``mask`` eroded by ``k`` pixels (drops the edge pixels blended with the sky)."""
    out = mask.copy()
    for _ in range(k):
        out[1:, :] &= out[:-1, :].copy()
        out[:-1, :] &= out[1:, :].copy()
        out[:, 1:] &= out[:, :-1].copy()
        out[:, :-1] &= out[:, 1:].copy()
    return out


def hsv(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hue [deg], saturation and value [0, 1] of (N, 3) 0..255 colours."""
    x = rgb.astype(float) / 255.0
    mx, mn = x.max(axis=1), x.min(axis=1)
    d = np.where(mx - mn > 0, mx - mn, 1.0)
    r, g, b = x.T
    hue = np.where(mx == r, (g - b) / d % 6, np.where(mx == g, (b - r) / d + 2, (r - g) / d + 4))
    return 60.0 * hue, np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0.0), mx


def assert_centred(mask: np.ndarray, what: str) -> None:
    ys, xs = np.nonzero(mask)
    cx, cy = 0.5 * (xs.min() + xs.max()), 0.5 * (ys.min() + ys.max())
    dx, dy = (cx - W / 2) / W, (cy - H / 2) / H
    assert abs(dx) < 0.15 and abs(dy) < 0.15, f"{what}: box centre off by {dx:+.1%}, {dy:+.1%}"


def open_page(context: Any, path: Any, plan: Any) -> Any:
    page = context.new_page()
    page.goto(path.resolve().as_uri(), wait_until="load", timeout=TIMEOUT_MS)
    page.wait_for_function("() => window.scurvePtp !== undefined", timeout=TIMEOUT_MS)
    page.evaluate(JS_NODE)
    page.wait_for_function(
        """paths => paths.every(p => { const n = window.__node(p);
             return n !== null && n.children["<object>"] !== undefined
                 && n.children["<object>"].object.isMesh; })""",
        arg=visual_paths(plan), timeout=TIMEOUT_MS,
    )
    return page


def test_ur5_is_drawn_in_its_colours_and_centred(loaded: Any) -> None:
    page, _, _ = loaded
    mask, shot = robot_pixels(page)
    assert mask.mean() > 0.01, f"robot pixels: {mask.mean():.4%}"
    assert_centred(mask, "UR5")
    hue, sat, val = hsv(shot[interior(mask)])
    blue = (sat > 0.2) & (hue > 180) & (hue < 250)   # the blue joint caps
    grey = sat < 0.12                                  # black and grey links
    assert blue.mean() > 0.02 and grey.mean() > 0.2, (blue.mean(), grey.mean())


@pytest.fixture(scope="module")
def panda_page(context: Any, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    from scurve_ptp.motion.ptp import plan_ptp
    from scurve_ptp.robot import load_robot
    from scurve_ptp.viz import save_html

    robot = load_robot("panda")
    q0 = np.clip(robot.home, robot.lower, robot.upper)
    plan = plan_ptp(robot, np.clip(robot.home + 0.3, robot.lower, robot.upper), start=q0)
    path = save_html(plan, tmp_path_factory.mktemp("viz") / "panda.html", fps=FPS)
    page = open_page(context, path, plan)
    try:
        yield page
    finally:
        page.close()


def test_panda_is_drawn_white_and_black_and_centred(panda_page: Any) -> None:
    mask, shot = robot_pixels(panda_page)
    assert mask.mean() > 0.01
    assert_centred(mask, "Panda")
    _, sat, val = hsv(shot[interior(mask)])
    white = (sat < 0.15) & (val > 0.7)
    black = (sat < 0.15) & (val < 0.35)
    assert white.mean() > 0.2 and black.mean() > 0.03, (white.mean(), black.mean())


# --------------------------------------------------------------------------------------
# obstacles: a red box in front of the robot shows through
# --------------------------------------------------------------------------------------


def test_obstacle_box_is_visible(context: Any, plan: Any, tmp_path: Any) -> None:
    import dataclasses

    from PIL import Image

    from scurve_ptp.scene import Scene
    from scurve_ptp.viz import SCENE_NODE, save_html

    scene = Scene()
    scene.add_plane("table")
    # in front of the robot, between it and the camera (a three-quarter view from +x +y)
    scene.add_box("crate", (0.25, 0.25, 0.25), ((0.55, 0.45, 0.125), (0.0, 0.0, 0.0)))
    with_scene = dataclasses.replace(plan, scene=scene, collisions="report")
    path = save_html(with_scene, tmp_path / "obstacles.html", fps=FPS)
    page = open_page(context, path, with_scene)
    try:
        node = f"/meshcat/{SCENE_NODE}/crate"
        page.wait_for_function(
            "p => { const n = window.__node(p);"
            " return n !== null && n.children['<object>'] !== undefined; }",
            arg=node, timeout=TIMEOUT_MS)
        page.evaluate("() => viewer.animator.seek(0)")
        shown = _full_screenshot(page)
        page.evaluate("p => window.__node(p).object.visible = false", node)
        try:
            hidden = _full_screenshot(page)
        finally:
            page.evaluate("p => window.__node(p).object.visible = true", node)
        changed = np.max(np.abs(shown - hidden), axis=2) > 12
        assert changed.mean() > 0.01, f"obstacle pixels: {changed.mean():.4%}"
        Image.fromarray(shown.astype(np.uint8)).save(tmp_path / "obstacles.png")
        # the box's pixels are reddish: semi-transparent red over the scene behind it
        hue, sat, _ = hsv(shown[interior(changed)])
        red = (sat > 0.12) & ((hue < 30) | (hue > 330))
        assert red.mean() > 0.3, f"red share of the obstacle pixels: {red.mean():.2%}"
        # the caption reports the collision check
        bar = page.inner_text("#scurve-ptp-bar")
        assert "closest" in bar or "contact" in bar, bar
    finally:
        page.close()
