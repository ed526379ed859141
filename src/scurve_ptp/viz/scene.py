"""The Meshcat scene of a plan: robot meshes animated along the motion, TCP path, start and
goal triads (x red, y green, z blue). Shared by the offline page (:mod:`.page`) and the live
viewer (:mod:`.server`).

Meshcat 0.3.2 quirk handled here: UR5's multi-material ``.dae`` visuals render with bodies
missing, so every mesh is sent as the triangles Pinocchio already loaded (scale applied; flat
colour from the URDF, Collada materials are not used).
"""

from __future__ import annotations

import contextlib
import io
import math
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..motion.base import MotionPlan, as_motion_plan

__all__ = ["GOAL_NODE", "ROBOT_NODE", "START_NODE", "TCP_NODE", "TCP_PATH_NODE",
           "build_scene", "check_fps", "check_plan", "import_meshcat", "title"]

#: Scene paths (meshcat's root is ``/meshcat``).
ROBOT_NODE = "scurve_ptp/robot"
TCP_PATH_NODE = "scurve_ptp/tcp_path"
START_NODE = "scurve_ptp/start"
GOAL_NODE = "scurve_ptp/goal"
TCP_NODE = "scurve_ptp/tcp"

MAX_FPS = 240.0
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


def display_geometry(robot: Any) -> Any:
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


def build_scene(vis: Any, plan: MotionPlan, fps: float, play: bool) -> list[str]:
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
    geom = display_geometry(robot)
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
    goal_pose = plan.goal_pose
    oMgoal = goal_pose if goal_pose is not None else robot.fk(np.asarray(plan.q_goal, float))
    for node, oM in ((START_NODE, oMstart), (GOAL_NODE, oMgoal)):
        vis[node].set_object(mg.triad(_TRIAD_SCALE))
        vis[node].set_transform(oM.homogeneous)

    frame_camera(vis, model, data, q, pts)
    vis.set_animation(anim, play=play, repetitions=1)
    return animated


def frame_camera(vis: Any, model: Any, data: Any, q: np.ndarray, pts: np.ndarray) -> None:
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


def title(plan: MotionPlan) -> tuple[str, str]:
    name = plan.robot.name
    return (f"scurve-ptp: {name}", f"{name} {plan.label}, duration {float(plan.duration):.4f} s")
