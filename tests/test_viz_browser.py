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
BAR_PX = 40       # the page's bottom bar (play button, slider, caption) is ~33 px high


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


def assert_in_view(mask: np.ndarray, what: str) -> None:
    """The robot's pixels clear of the window's edges and of the bottom bar, its box centre
    within 25 % of the window's middle (the camera frames the whole move, start to goal, so
    the start pose alone need not be centred)."""
    ys, xs = np.nonzero(mask)
    assert xs.min() > 0.01 * W and xs.max() < 0.99 * W and ys.min() > 0.01 * H, what
    assert ys.max() < H - BAR_PX, f"{what}: robot pixels under the bar (row {ys.max()})"
    cx, cy = 0.5 * (xs.min() + xs.max()), 0.5 * (ys.min() + ys.max())
    dx, dy = (cx - W / 2) / W, (cy - H / 2) / H
    assert abs(dx) < 0.25 and abs(dy) < 0.25, f"{what}: box centre off by {dx:+.1%}, {dy:+.1%}"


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
    assert_in_view(mask, "UR5")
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
    assert_in_view(mask, "Panda")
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


# --------------------------------------------------------------------------------------
# floor, legend and camera framing (issue 22)
# --------------------------------------------------------------------------------------

# JS: window pixel (x, y from the top left) and NDC depth of world points of the plan's frame.
JS_SCREEN = """
window.__screen = function (pts) {
  viewer.scene.updateMatrixWorld(true);
  const world = viewer.scene_tree.children["meshcat"].object.matrixWorld;
  const cam = viewer.camera;
  cam.updateMatrixWorld(true);
  return pts.map(function (p) {
    const v = cam.position.clone().set(p[0], p[1], p[2]).applyMatrix4(world).project(cam);
    return [(v.x + 1) / 2 * window.innerWidth, (1 - v.y) / 2 * window.innerHeight, v.z];
  });
};
"installed";
"""


def screen_points(page: Any, pts: np.ndarray) -> np.ndarray:
    page.evaluate(JS_SCREEN)
    return np.array(page.evaluate("p => window.__screen(p)", np.asarray(pts, float).tolist()))


def grid_pixels(page: Any) -> np.ndarray:
    """Mask of the pixels that change when every floor grid is hidden (ours and meshcat's)."""
    from scurve_ptp.viz import scene

    # meshcat's own grid too (the page before our floor drew it), whichever is there
    nodes = [f"/meshcat/{getattr(scene, 'FLOOR_NODE', 'scurve_ptp/floor')}", "/Grid"]
    shown = _full_screenshot(page)
    page.evaluate("ps => ps.forEach(p => { const n = window.__node(p);"
                  " if (n !== null) { n.__was = n.object.visible; n.object.visible = false; } })",
                  nodes)
    try:
        hidden = _full_screenshot(page)
    finally:
        page.evaluate("ps => ps.forEach(p => { const n = window.__node(p);"
                      " if (n !== null) { n.object.visible = n.__was; } })", nodes)
    return np.max(np.abs(shown - hidden), axis=2) > 12


def test_floor_grid_is_under_the_robot(loaded: Any, plan: Any) -> None:
    """The floor is drawn around and below the robot's base, not as a sliver in the air
    (meshcat's 20 m grid, seen from a camera near the robot, lost its far lines)."""
    page, _, _ = loaded
    page.evaluate("() => viewer.animator.seek(0)")
    mask = grid_pixels(page)
    assert mask.mean() > 0.02, f"grid pixels: {mask.mean():.3%}"
    # the base: the first joint's origin, by Pinocchio FK here
    data = plan.robot.model.createData()
    pin.forwardKinematics(plan.robot.model, data, plan.q_start)
    bx, by, _ = screen_points(page, data.oMi[1].translation[None, :])[0]
    ys, xs = np.nonzero(mask)
    below = float(np.mean(ys > by))
    assert below > 0.4, f"{below:.0%} of the grid pixels are below the base (row {by:.0f})"
    near = (np.abs(xs - bx) < 80) & (np.abs(ys - by) < 80)
    assert near.sum() > 50, "no grid about the robot's base"
    assert np.any(ys[near] < by) and np.any(ys[near] > by), "the base is not on the grid"


def test_legend_names_the_marks_and_hides_them(loaded: Any) -> None:
    """The gold band is the closest pair, and the page says so; its checkbox hides it and a
    click on "Legend" folds the legend away."""
    from scurve_ptp.viz import HIGHLIGHT_NODE

    page, _, _ = loaded
    text = page.inner_text("#scurve-ptp-legend", timeout=3000)
    assert "closest pair" in text and "gold" in text and "TCP path" in text
    node = f"/meshcat/{HIGHLIGHT_NODE}"
    assert page.evaluate("p => window.__node(p).object.visible", node)
    box = page.locator("#scurve-ptp-legend label", has_text="closest pair").locator("input")
    before = _full_screenshot(page)
    box.click()
    try:
        assert not page.evaluate("p => window.__node(p).object.visible", node)
        after = _full_screenshot(page)
        changed = np.max(np.abs(before - after), axis=2) > 30
        assert changed.mean() > 0.002, f"hiding the closest pair changed {changed.mean():.3%}"
        hue, sat, _ = hsv(before[changed])
        gold = (sat > 0.3) & (hue > 30) & (hue < 60)
        assert gold.mean() > 0.3, f"gold share of the hidden pixels: {gold.mean():.0%}"
    finally:
        box.click()
    assert page.evaluate("p => window.__node(p).object.visible", node)
    page.click("#scurve-ptp-legend summary")
    try:
        assert not box.is_visible()
    finally:
        page.click("#scurve-ptp-legend summary")
    assert box.is_visible()


def _frames_and_path(plan: Any) -> np.ndarray:
    """Start and goal frame origins and triad tips (0.1 m axes) and the TCP path, world [m],
    by Pinocchio FK here."""
    from robots_fixtures import fk_direct

    pts = []
    for q in (plan.q_start, plan.q_goal):
        M = fk_direct(plan.robot, q)
        pts += [M.translation] + [M.act(0.1 * np.eye(3)[k]) for k in range(3)]
    pts += [fk_direct(plan.robot, q).translation for q in plan.sample(plan.duration / 50)[1]]
    return np.array(pts)


@pytest.fixture(scope="module")
def xarm_plan() -> Any:
    from robots_fixtures import ERD_ROBOTS

    from scurve_ptp.motion.ptp import plan_ptp
    from scurve_ptp.robot import load_robot

    robot = load_robot(ERD_ROBOTS / "xarm_description" / "urdf" / "xarm7.urdf", ee_frame="link7",
                       acceleration=5.0, jerk=50.0, snap=1000.0)
    q0 = robot.clip(np.zeros(robot.nq))
    goal = robot.fk(robot.clip(q0 + np.array([0.8, 0.5, 0.0, 0.9, 0.0, 0.4, 0.0])))
    return plan_ptp(robot, goal, start=q0, collisions="ignore")


@pytest.mark.parametrize("which", ["ur5", "xarm7"])
def test_camera_frames_start_goal_and_path(which: str, context: Any, plan: Any,
                                           xarm_plan: Any, tmp_path: Any) -> None:
    """Every point of the start and goal frames and of the TCP path is in the window, clear
    of its edges and above the bottom bar (the xArm7's goal frame used to be cut off)."""
    from scurve_ptp.viz import save_html

    p = plan if which == "ur5" else xarm_plan
    path = save_html(p, tmp_path / f"{which}.html", fps=FPS)
    page = open_page(context, path, p)
    try:
        next_frames(page)
        bar = page.evaluate("() => document.getElementById('scurve-ptp-bar').offsetHeight")
        xy = screen_points(page, _frames_and_path(p))
        assert np.all(np.abs(xy[:, 2]) < 1.0), "a point is outside the depth range"
        x, y = xy[:, 0], xy[:, 1]
        assert x.min() > 0.02 * W and x.max() < 0.98 * W, (x.min(), x.max())
        assert y.min() > 0.02 * H and y.max() < H - bar - 0.01 * H, (y.min(), y.max(), bar)
        # and the content is not a speck: it spans a good part of the window
        assert (x.max() - x.min()) > 0.25 * W or (y.max() - y.min()) > 0.25 * H
    finally:
        page.close()
