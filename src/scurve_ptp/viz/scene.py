"""The Meshcat scene of a plan: robot meshes animated along the motion, TCP path, start and
goal triads (x red, y green, z blue), and the plan's obstacles with its closest pair and first
contact (:mod:`.collisions`). Shared by the offline page (:mod:`.page`) and the live
viewer (:mod:`.server`).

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
from .collisions import CLOSEST_NODE, CONTACT_NODE, HIGHLIGHT_NODE, SCENE_NODE, draw_collisions

__all__ = ["CAMERA_DIRECTION", "CAMERA_MARGIN", "CLOSEST_NODE", "CONTACT_NODE", "GOAL_NODE",
           "HIGHLIGHT_NODE", "MAX_FRAMES", "ROBOT_NODE", "SCENE_NODE", "START_NODE", "TCP_NODE",
           "TCP_PATH_NODE", "WAYPOINT_NODE", "Scene", "build_scene", "camera_distance",
           "check_fps", "check_plan", "import_meshcat", "keyframe_rate", "title"]

#: Scene paths (meshcat's root is ``/meshcat``).
ROBOT_NODE = "scurve_ptp/robot"
TCP_PATH_NODE = "scurve_ptp/tcp_path"
START_NODE = "scurve_ptp/start"
GOAL_NODE = "scurve_ptp/goal"
TCP_NODE = "scurve_ptp/tcp"
WAYPOINT_NODE = "scurve_ptp/waypoints"  # one sphere per inner waypoint, at the TCP

MAX_FPS = 240.0
#: Most keyframes of an animation (a longer move gets a lower keyframe rate).
MAX_FRAMES = 10_000
_BOX_POSES = 9             # robot poses in the camera's bounding box
_PATH_POINTS = 400          # TCP polyline resolution (samples over the whole motion)
_TRIAD_SCALE = 0.1          # [m]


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
    """

    animated: list[str]
    fps: float
    frames: int
    target: np.ndarray
    radius: float
    direction: np.ndarray
    collision_note: str = ""
    obstacles: tuple[str, ...] = ()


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
        mg.Line(mg.PointsGeometry(pts.T), mg.LineBasicMaterial(color=0xFFAA00, linewidth=2))
    )
    oMstart = robot.fk(np.asarray(plan.q_start, dtype=float))
    goal_pose = plan.goal_pose
    oMgoal = goal_pose if goal_pose is not None else robot.fk(np.asarray(plan.q_goal, float))
    for node, oM in ((START_NODE, oMstart), (GOAL_NODE, oMgoal)):
        vis[node].set_object(mg.triad(_TRIAD_SCALE))
        vis[node].set_transform(oM.homogeneous)
    waypoints = plan_option(plan, "waypoints")  # e.g. a detour's (start and goal included)
    for k, w in enumerate([] if waypoints is None else np.asarray(waypoints)[1:-1]):
        node = vis[f"{WAYPOINT_NODE}/{k}"]
        node.set_object(mg.Sphere(0.015), mg.MeshLambertMaterial(color=0x2080FF))
        node.set_transform(robot.fk(np.asarray(w, dtype=float)).homogeneous)

    # Bounding box of the robot at a few of its poses and of the TCP path and goal.
    picks = np.unique(np.linspace(0, len(q) - 1, min(len(q), _BOX_POSES)).round().astype(int))
    clouds = [np.asarray(pts, dtype=float), oMgoal.translation[None, :], marks.points]
    for i in picks:
        clouds.extend(place(q[i], None))
    cloud = np.concatenate(clouds)
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    target = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.05)
    frame_camera(vis, target, radius)
    vis.set_animation(anim, play=play, repetitions=1)
    return Scene(animated, rate, len(t), target, radius, CAMERA_DIRECTION.copy(),
                 marks.note, tuple(marks.obstacles))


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
