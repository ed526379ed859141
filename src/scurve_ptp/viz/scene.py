"""The Meshcat scene of a plan: robot meshes animated along the motion, TCP path, start and
goal triads (x red, y green, z blue), the plan's obstacles with its closest pair and first
contact (:mod:`.collisions`), and a floor grid sized to the scene, under the robot (meshcat's
own 20 m grid is hidden: from a camera close to the robot its far lines are dropped and it
shows as a sliver in the air). Shared by the offline page (:mod:`.page`) and the live
viewer (:mod:`.server`). :class:`Scene` also says what the page's legend lists and how far
the content extends across the view (for the page's camera).

Meshcat 0.3.2 quirk handled here: UR5's multi-material ``.dae`` visuals render with bodies
missing, so no mesh file is sent: every mesh is sent as triangles with its own colours per
vertex and smooth normals (:mod:`.meshes`); primitives (boxes, cylinders) go through
Pinocchio's meshcat visualizer in their URDF colour.

Long moves: the animation has at most :data:`MAX_FRAMES` keyframes; a move longer than
``MAX_FRAMES / fps`` gets a lower keyframe rate (:func:`keyframe_rate`), which the offline
page's caption states.
"""

from __future__ import annotations

import contextlib
import io
import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import InvalidInputError
from ..motion.base import MotionPlan, as_motion_plan, plan_option
from .collisions import (
    CLOSEST_COLOR,
    CLOSEST_NODE,
    CONTACT_COLOR,
    CONTACT_NODE,
    HIGHLIGHT_NODE,
    OBSTACLE_COLOR,
    SCENE_NODE,
    CollisionMarks,
    draw_collisions,
)

__all__ = ["CAMERA_DIRECTION", "CAMERA_MARGIN", "CLOSEST_NODE", "CONTACT_NODE", "FLOOR_NODE",
           "GOAL_NODE", "HIGHLIGHT_NODE", "MAX_FRAMES", "ROBOT_NODE", "SCENE_NODE", "START_NODE",
           "TCP_NODE", "TCP_PATH_NODE", "WAYPOINT_NODE", "Floor", "LegendEntry", "Scene",
           "build_scene", "camera_distance", "check_fps", "check_plan", "floor_grid",
           "import_meshcat", "keyframe_rate", "title", "view_extent"]

#: Scene paths (meshcat's root is ``/meshcat``).
ROBOT_NODE = "scurve_ptp/robot"
TCP_PATH_NODE = "scurve_ptp/tcp_path"
START_NODE = "scurve_ptp/start"
GOAL_NODE = "scurve_ptp/goal"
TCP_NODE = "scurve_ptp/tcp"
FLOOR_NODE = "scurve_ptp/floor"
#: meshcat's own grid (20 m, 0.5 m cells), hidden in favour of :data:`FLOOR_NODE`.
MESHCAT_GRID = "/Grid"
#: meshcat's world axes at the origin (kept; listed in the legend).
MESHCAT_AXES = "/Axes"
BLENDS_NODE = "scurve_ptp/blends"  # a program's blend spheres (SequencePlan.blend_spheres)
WAYPOINT_NODE = "scurve_ptp/waypoints"  # one sphere per inner waypoint, at the TCP
_WAYPOINT_COLOR = 0x2080FF

MAX_FPS = 240.0
#: Most keyframes of an animation (a longer move gets a lower keyframe rate).
MAX_FRAMES = 10_000
_BOX_POSES = 9             # robot poses in the camera's bounding box
_PATH_POINTS = 400          # TCP polyline resolution (samples over the whole motion)
_TRIAD_SCALE = 0.1          # [m]
_TCP_PATH_COLOR = 0xFFAA00
_FLOOR_COLOR = 0x8C96A0
_FLOOR_SPACINGS = (0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0)  # [m], the first giving <= 20 cells
_FLOOR_MAX_CELLS = 20


def import_meshcat() -> Any:
    """``import meshcat`` without its pyzmq deprecation warning (meshcat 0.3.2)."""
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"meshcat\..*")
        warnings.filterwarnings("ignore", message=r".*zmq\.eventloop\.ioloop.*")
        import meshcat
        import meshcat.visualizer  # noqa: F401
    return meshcat


def check_plan(plan: Any) -> MotionPlan:
    """``plan`` if it is a :class:`~scurve_ptp.motion.base.MotionPlan`, else a typed error."""
    return as_motion_plan(plan)


def check_fps(fps: Any) -> float:
    valid = f"0 < fps <= {MAX_FPS:g} [frames/s]"
    if isinstance(fps, bool | np.bool_ | str | bytes):  # True is not 1 frame/s, "30" not 30
        raise InvalidInputError("fps", fps, valid)
    try:
        x = float(fps)
    except (TypeError, ValueError):
        raise InvalidInputError("fps", fps, valid) from None
    if not (0.0 < x <= MAX_FPS):
        raise InvalidInputError("fps", fps, valid)
    return x


def keyframe_rate(duration: float, fps: float) -> float:
    """The animation's keyframe rate [1/s]: ``fps``, lowered for a move so long that it
    would need more than :data:`MAX_FRAMES` keyframes (then ``(MAX_FRAMES - 1) / duration``).
    """
    if duration > 0.0 and duration * fps + 1.0 > MAX_FRAMES:
        return (MAX_FRAMES - 1) / duration
    return fps


def display_geometry(robot: Any) -> Any:
    """The geometry model to draw (visual, else collision), or ``None``."""
    for attr in ("visual_model", "collision_model"):
        gm = getattr(robot, attr, None)
        if gm is not None and len(gm.geometryObjects) > 0:
            return gm
    return None


class LegendEntry(NamedTuple):
    """One line of the page's legend: what a colour means and the scene nodes it names.

    Attributes:
        label: The text, e.g. ``"closest pair 50.2 mm: links highlighted gold"``.
        color: Its swatch colour, CSS ``#rrggbb``.
        nodes: The scene paths (``/meshcat/...``) the line's checkbox shows and hides.
    """

    label: str
    color: str
    nodes: tuple[str, ...]


class Floor(NamedTuple):
    """The floor grid: a square of ``2 half`` [m] centred at ``centre`` (x, y) [m], lines every
    ``spacing`` [m], at height ``z`` [m]."""

    centre: tuple[float, float]
    half: float
    spacing: float
    z: float


class Scene(NamedTuple):
    """What :func:`build_scene` sent.

    Attributes:
        animated: Scene paths of the robot's animated nodes.
        fps: The keyframe rate used [1/s] (:func:`keyframe_rate`).
        frames: Number of keyframes.
        target: Centre of the bounding box of the robot (at its sampled poses) and the TCP
            path, world frame [m]: where the camera looks.
        radius: Half the diagonal of that box [m].
        direction: Unit vector from the target to the camera, world frame.
        collision_note: The collision check in words for the caption ("" when the plan
            has no scene and ``collisions="ignore"``), e.g. ``"contact forearm_link_0 / box
            at t = 0.420 s"`` (:func:`scurve_ptp.viz.collisions.draw_collisions`).
        obstacles: Scene paths of the obstacles drawn (``plan.scene``).
        legend: The legend's lines (:class:`LegendEntry`).
        floor: The floor grid drawn (:class:`Floor`).
        extent: (K, 3) ``(|x|, |y|, z)`` of the content's outermost points in the camera's
            frame about ``target`` (x right, y up, z away from the camera) [m]: the camera
            sees them all at a distance ``d`` when ``|x| <= (d + z) tan(hfov / 2)`` and
            ``|y| <= (d + z) tan(vfov / 2)`` (:func:`view_extent`).
    """

    animated: list[str]
    fps: float
    frames: int
    target: np.ndarray
    radius: float
    direction: np.ndarray
    collision_note: str = ""
    obstacles: tuple[str, ...] = ()
    legend: tuple[LegendEntry, ...] = ()
    floor: Floor | None = None
    extent: np.ndarray | None = None


#: Camera direction from the target (a three-quarter view from above), world frame.
CAMERA_DIRECTION = np.array([1.3, 1.0, 0.75]) / np.linalg.norm([1.3, 1.0, 0.75])
#: Camera distance over the distance at which the bounding sphere just fits the view.
CAMERA_MARGIN = 0.95


def _robot_nodes(vis: Any, robot: Any, geom: Any) -> tuple[list[str], list[np.ndarray | None]]:
    """Send the robot's meshes and primitives; their scene names and (for meshes) their
    vertices in the geometry frame."""
    import meshcat.geometry as mg
    import pinocchio as pin
    from pinocchio.visualize import MeshcatVisualizer

    from .meshes import BufferGeometry, view_mesh

    names = [f"{ROBOT_NODE}/visuals/{go.name}" for go in geom.geometryObjects]
    local: list[np.ndarray | None] = []
    primitives = pin.GeometryModel()
    for go, name in zip(geom.geometryObjects, names, strict=True):
        mesh = view_mesh(go)
        if mesh is None:
            primitives.addGeometryObject(go)
            local.append(None)
            continue
        alpha = float(np.asarray(go.meshColor)[3]) if go.overrideMaterial else 1.0
        material = mg.MeshPhongMaterial(color=0xFFFFFF, vertexColors=True, opacity=alpha,
                                        shininess=30)
        vis[name].set_object(mg.Mesh(BufferGeometry(mesh), material))
        local.append(mesh.vertices.astype(float))
    if len(primitives.geometryObjects) > 0:
        pviz = MeshcatVisualizer(robot.model, collision_model=None, visual_model=primitives)
        pviz.initViewer(viewer=vis)
        with contextlib.redirect_stderr(io.StringIO()):
            pviz.loadViewerModel(rootNodeName=ROBOT_NODE)
    return names, local


def build_scene(vis: Any, plan: MotionPlan, fps: float, play: bool,
                static_pose: bool = True) -> Scene:
    """Send the plan's scene and animation to the meshcat visualizer ``vis``.

    The keyframes are ``plan.sample(1 / rate)`` with ``rate = keyframe_rate(duration, fps)``.
    ``static_pose``: also set the animated nodes' transforms to the start pose. The live
    viewer passes ``False``: meshcat's server replays the animation (kept at the scene's
    root) *before* the nodes' transforms, so a browser that is still loading the meshes
    when the motion ends would jump back to the start pose.
    """
    import meshcat.geometry as mg
    import pinocchio as pin
    from meshcat.animation import Animation

    robot = plan.robot
    model = robot.model
    data = model.createData()
    duration = float(plan.duration)
    rate = keyframe_rate(duration, fps)
    t, q = plan.sample(1.0 / rate)[:2]
    t = np.asarray(t, dtype=float)
    q = np.atleast_2d(np.asarray(q, dtype=float))

    anim = Animation(default_framerate=rate)
    geom = display_geometry(robot)
    if geom is not None:
        names, local = _robot_nodes(vis, robot, geom)
        gdata = pin.GeometryData(geom)

        def place(qk: np.ndarray, frame_vis: Any) -> list[np.ndarray]:
            """Send the pose ``qk`` to ``frame_vis``; with ``None``, return the robot's
            points at ``qk`` instead (mesh vertices, else origins) [m]."""
            pin.forwardKinematics(model, data, qk)
            pin.updateGeometryPlacements(model, data, geom, gdata)
            out = []
            for k, name in enumerate(names):
                M = gdata.oMg[k].homogeneous
                if frame_vis is not None:
                    frame_vis[name].set_transform(M)
                    continue
                pts = local[k]
                out.append(M[:3, 3][None, :] if pts is None else pts @ M[:3, :3].T + M[:3, 3])
            return out
    else:  # no meshes: a sphere at every joint origin
        names = [f"{ROBOT_NODE}/joints/{model.names[i]}" for i in range(1, model.njoints)]
        for name in names:
            vis[name].set_object(mg.Sphere(0.03), mg.MeshPhongMaterial(color=0xB0B0B0))

        def place(qk: np.ndarray, frame_vis: Any) -> list[np.ndarray]:
            pin.forwardKinematics(model, data, qk)
            out = []
            for i, name in enumerate(names, start=1):
                M = data.oMi[i].homogeneous
                if frame_vis is not None:
                    frame_vis[name].set_transform(M)
                else:
                    out.append(M[:3, 3][None, :])
            return out
    # Obstacles, closest pair and first contact (a plane's patch about the robot's base).
    pin.forwardKinematics(model, data, q[0])
    base = np.asarray(data.oMi[1].translation if model.njoints > 1 else np.zeros(3), float)
    marks = draw_collisions(vis, plan, base)
    animated = [f"/meshcat/{n}" for n in names] + [f"/meshcat/{h[0]}" for h in marks.highlights]

    def place_highlights(frame_vis: Any) -> None:
        """The highlighted links at the pose ``place`` last computed (``data``)."""
        for path, joint, local in marks.highlights:
            frame_vis[path].set_transform((data.oMi[joint] * local).homogeneous)

    # Start pose as the static pose, then one keyframe per sample (frame = t * rate).
    tcp = vis[TCP_NODE]
    tcp.set_object(mg.triad(0.6 * _TRIAD_SCALE))
    if static_pose:
        place(q[0], vis)
        place_highlights(vis)
        tcp.set_transform(robot.fk(q[0]).homogeneous)
    for tk, qk in zip(t, q, strict=True):
        frame_vis = anim.at_frame(vis, float(tk) * rate)
        place(qk, frame_vis)
        place_highlights(frame_vis)
        frame_vis[TCP_NODE].set_transform(robot.fk(qk).homogeneous)

    # TCP path as a polyline (finer than the animation), start and goal frames.
    n_path = max(2, min(_PATH_POINTS, int(math.ceil(duration * 200.0)) + 1))
    qs = plan.sample(duration / (n_path - 1))[1] if duration > 0.0 else q
    pts = np.array([robot.fk(qk).translation for qk in np.atleast_2d(qs)], dtype=np.float32)
    if len(pts) < 2:
        pts = np.vstack([pts, pts])
    vis[TCP_PATH_NODE].set_object(
        mg.Line(mg.PointsGeometry(pts.T), mg.LineBasicMaterial(color=_TCP_PATH_COLOR,
                                                                linewidth=2))
    )
    for k, (center, r) in enumerate(plan_option(plan, "blend_spheres")):
        vis[f"{BLENDS_NODE}/{k}"].set_object(
            mg.Sphere(float(r)), mg.MeshPhongMaterial(color=0x3399FF, opacity=0.25,
                                                      transparent=True))
        vis[f"{BLENDS_NODE}/{k}"].set_transform(pin.SE3(np.eye(3), np.asarray(center,
                                                                               float)).homogeneous)
    oMstart = robot.fk(np.asarray(plan.q_start, dtype=float))
    goal_pose = plan.goal_pose
    oMgoal = goal_pose if goal_pose is not None else robot.fk(np.asarray(plan.q_goal, float))
    for node, oM in ((START_NODE, oMstart), (GOAL_NODE, oMgoal)):
        vis[node].set_object(mg.triad(_TRIAD_SCALE))
        vis[node].set_transform(oM.homogeneous)
    waypoints = plan_option(plan, "waypoints")  # e.g. a detour's (start and goal included)
    inner = [] if waypoints is None else list(np.asarray(waypoints)[1:-1])
    for k, w in enumerate(inner):
        node = vis[f"{WAYPOINT_NODE}/{k}"]
        node.set_object(mg.Sphere(0.015), mg.MeshLambertMaterial(color=_WAYPOINT_COLOR))
        node.set_transform(robot.fk(np.asarray(w, dtype=float)).homogeneous)

    # Bounding box of the robot at a few of its poses, the TCP path, the start and goal
    # frames (their triads' tips too) and the obstacles.
    picks = np.unique(np.linspace(0, len(q) - 1, min(len(q), _BOX_POSES)).round().astype(int))
    tips = [oM.act(_TRIAD_SCALE * np.eye(3)[k]) for oM in (oMstart, oMgoal) for k in range(3)]
    clouds = [np.asarray(pts, dtype=float), oMstart.translation[None, :],
              oMgoal.translation[None, :], np.array(tips, dtype=float), marks.points]
    for i in picks:
        clouds.extend(place(q[i], None))
    cloud = np.concatenate(clouds)
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    floor = floor_grid(lo, hi)
    _draw_floor(vis, floor)
    target, extent = view_extent(cloud, CAMERA_DIRECTION)
    radius = max(float(np.max(np.linalg.norm(cloud - target, axis=1))),
                 0.5 * float(np.linalg.norm(hi - lo)), 0.05)
    frame_camera(vis, target, radius)
    vis.set_animation(anim, play=play, repetitions=1)
    return Scene(animated, rate, len(t), target, radius, CAMERA_DIRECTION.copy(),
                 marks.note, tuple(marks.obstacles), _legend(marks, floor, len(inner)), floor,
                 extent)


def _css(color: int) -> str:
    return f"#{color:06x}"


def _legend(marks: CollisionMarks, floor: Floor, n_waypoints: int = 0
            ) -> tuple[LegendEntry, ...]:
    """The legend's lines: what is drawn, in the colours it is drawn in."""
    out = [LegendEntry("TCP path", _css(_TCP_PATH_COLOR), (f"/meshcat/{TCP_PATH_NODE}",)),
           LegendEntry("start and goal frames (x red, y green, z blue)", "#e03030",
                       (f"/meshcat/{START_NODE}", f"/meshcat/{GOAL_NODE}"))]
    if n_waypoints:
        out.append(LegendEntry(f"waypoints ({n_waypoints}): the TCP at each",
                               _css(_WAYPOINT_COLOR), (f"/meshcat/{WAYPOINT_NODE}",)))
    if marks.obstacles:
        out.append(LegendEntry("obstacles (translucent)", _css(OBSTACLE_COLOR),
                               (f"/meshcat/{SCENE_NODE}",)))
    if marks.closest is not None:
        out.append(LegendEntry("closest pair: its two nearest points joined, its links "
                               "highlighted (gold)", _css(CLOSEST_COLOR),
                               (f"/meshcat/{CLOSEST_NODE}", f"/meshcat/{HIGHLIGHT_NODE}")))
    if marks.contact_tcp is not None:
        out.append(LegendEntry("first contact: the TCP there and the contact point (red)",
                               _css(CONTACT_COLOR), (f"/meshcat/{CONTACT_NODE}",)))
    out.append(LegendEntry(f"floor grid, {floor.spacing:g} m cells", _css(_FLOOR_COLOR),
                           (f"/meshcat/{FLOOR_NODE}",)))
    out.append(LegendEntry("world frame at the origin (meshcat's axes, 0.5 m)", "#30a030",
                           (MESHCAT_AXES,)))
    return tuple(out)


def floor_grid(lo: np.ndarray, hi: np.ndarray) -> Floor:
    """The floor under a scene whose content spans the box ``[lo, hi]`` [m]: at z = 0 (the
    world's floor) or lower when the content goes lower, centred under the box, a square 1.3
    times its larger horizontal side (at least 0.5 m), with the first of
    ``0.05, 0.1, 0.25, 0.5, 1, 2, 5`` m as the cell size that gives at most 20 cells a side.
    """
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    half = max(0.65 * float(np.max(hi[:2] - lo[:2])), 0.25)
    spacing = next((s for s in _FLOOR_SPACINGS if 2.0 * half / s <= _FLOOR_MAX_CELLS),
                   _FLOOR_SPACINGS[-1])
    half = math.ceil(half / spacing) * spacing
    cx, cy = (round(0.5 * (lo[k] + hi[k]) / spacing) * spacing for k in range(2))
    return Floor((float(cx), float(cy)), float(half), float(spacing), min(0.0, float(lo[2])))


def _draw_floor(vis: Any, floor: Floor) -> None:
    """Hide meshcat's 20 m grid; draw ``floor`` as line segments."""
    import meshcat.geometry as mg

    vis[MESHCAT_GRID].set_property("visible", False)
    (cx, cy), half, z = floor.centre, floor.half, floor.z
    ticks = np.linspace(-half, half, int(round(2.0 * half / floor.spacing)) + 1)
    segs = []
    for s in ticks:
        segs += [(cx + s, cy - half, z), (cx + s, cy + half, z),
                 (cx - half, cy + s, z), (cx + half, cy + s, z)]
    vis[FLOOR_NODE].set_object(mg.LineSegments(
        mg.PointsGeometry(np.array(segs, dtype=np.float32).T),
        mg.LineBasicMaterial(color=_FLOOR_COLOR, linewidth=1)))


def _camera_basis(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(right, up, forward) of a camera on ``direction`` from its target, world z up."""
    forward = -np.asarray(direction, float) / np.linalg.norm(direction)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    return right, np.cross(right, forward), forward


def _not_dominated(a: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Mask of the points no other point dominates (``a' >= a`` and ``z' <= z``): for every
    k > 0 the largest ``a / k - z`` is at one of them."""
    order = np.lexsort((-a, z))  # z ascending, then a descending
    running = np.maximum.accumulate(a[order])
    before = np.concatenate([[-np.inf], running[:-1]])
    keep = np.zeros(a.size, dtype=bool)
    keep[order] = a[order] > before
    return keep


def view_extent(cloud: np.ndarray, direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where a camera on ``direction`` should look to see ``cloud`` (N, 3) [m] in the middle
    of its view, and the content's extent about that target (:attr:`Scene.extent`).

    The target is the box centre moved across the view to the middle of the content's
    (parallel) projection; the extent keeps only the points that can set the distance.
    """
    cloud = np.asarray(cloud, float)
    right, up, forward = _camera_basis(direction)
    centre = 0.5 * (cloud.min(axis=0) + cloud.max(axis=0))
    x, y = (cloud - centre) @ right, (cloud - centre) @ up
    target = centre + 0.5 * (x.min() + x.max()) * right + 0.5 * (y.min() + y.max()) * up
    rel = cloud - target
    ax, ay, z = np.abs(rel @ right), np.abs(rel @ up), rel @ forward
    keep = _not_dominated(ax, z) | _not_dominated(ay, z)
    return target, np.column_stack([ax, ay, z])[keep]


def camera_distance(radius: float, fov_deg: float = 75.0) -> float:
    """Camera distance [m] for a sphere of ``radius`` [m] in a view whose narrower field of
    view is ``fov_deg`` (meshcat's default camera: 75° vertical): :data:`CAMERA_MARGIN`
    times the distance at which the sphere just fits."""
    return CAMERA_MARGIN * radius / math.sin(math.radians(0.5 * fov_deg))


def frame_camera(vis: Any, target: np.ndarray, radius: float) -> None:
    """Put the default camera on :data:`CAMERA_DIRECTION` from the world origin, far enough
    to see the sphere of ``radius`` about ``target``.

    Meshcat 0.3.2 cannot move its orbit target from the world origin, so this camera (the
    live viewer's) looks at the origin and sees a sphere about the origin holding the one
    about ``target``; the offline page's script then turns it to ``target``. The camera
    node is Y-up: a world point (x, y, z) is set as (x, z, -y) on
    ``/Cameras/default/rotated/<object>``.
    """
    reach = float(np.linalg.norm(np.asarray(target, float))) + float(radius)
    eye = camera_distance(reach) * CAMERA_DIRECTION
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(eye[0]), float(eye[2]), float(-eye[1])]
    )


def title(plan: MotionPlan) -> tuple[str, str]:
    name = plan.robot.name
    return (f"scurve-ptp: {name}", f"{name} {plan.label}, duration {float(plan.duration):.4f} s")
