"""Helpers of the detour tests, benchmark and notebook: the wall and shelf scenes, random
start/goal pairs whose direct motion is blocked, and an exact-mesh dense ground truth.

The ground truth is independent of the code under test: the robot's collision meshes are
read from its URDF by Pinocchio directly (the meshes themselves, as coal BVHs — not the
convex hulls the planner checks), the scene's shapes are added as they are, and every
robot × obstacle pair and every self pair the robot checks is tested with
``pinocchio.computeCollisions`` on a grid where no joint moves by more than ``step``.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pinocchio as pin

from scurve_ptp import load_robot, pose
from scurve_ptp.robot import Robot
from scurve_ptp.robot.collision import active_pairs
from scurve_ptp.robot.ik import solve_ik
from scurve_ptp.scene import Scene

SCENES = ("wall", "shelf")
DOWN = (math.pi, 0.0, 0.0)  # rpy: tool z axis pointing down
FORWARD = (0.0, math.pi / 2, 0.0)  # rpy: tool z axis along +x (into the shelf)


@functools.cache
def robot(name: str) -> Robot:
    """A bundled robot, loaded once per session."""
    return load_robot(name)


def wall_scene() -> Scene:
    """The table (solid z <= 0) and a wall 30 cm long, 4 cm thick, 30 cm high in the plane
    y = 0 in front of the robot: start on one side (y < 0), goal on the other."""
    sc = Scene()
    sc.add_plane("table", (0.0, 0.0, 1.0), 0.0)
    sc.add_box("wall", (0.3, 0.04, 0.3), ((0.55, 0.0, 0.15), (0.0, 0.0, 0.0)))
    return sc


SHELF_X = (0.5, 0.8)  # [m] front and back of the shelf
SHELF_Y = 0.35  # [m] half width
SHELF_BOARDS = (0.3, 0.6)  # [m] heights of the two boards (the table is the bottom)


def shelf_scene() -> Scene:
    """The table and a shelf 30 cm deep, 60 cm wide in front of the robot, open towards it:
    two boards (z = 0.3, 0.6 m), two sides, a back and a middle divider, four
    compartments 30 cm high and 35 cm wide below the top board and above the table."""
    sc = Scene()
    sc.add_plane("table", (0.0, 0.0, 1.0), 0.0)
    x0, x1 = SHELF_X
    xc, depth, t = 0.5 * (x0 + x1), x1 - x0, 0.02
    top = SHELF_BOARDS[-1]
    for k, z in enumerate(SHELF_BOARDS):
        sc.add_box(f"board{k}", (depth, 2 * SHELF_Y, t), ((xc, 0.0, z), (0.0, 0.0, 0.0)))
    for name, y in (("side_left", SHELF_Y), ("side_right", -SHELF_Y), ("divider", 0.0)):
        sc.add_box(name, (depth, t, top), ((xc, y, top / 2), (0.0, 0.0, 0.0)))
    sc.add_box("back", (t, 2 * SHELF_Y, top), ((x1, 0.0, top / 2), (0.0, 0.0, 0.0)))
    return sc


def scene(name: str) -> Scene:
    """``"wall"`` or ``"shelf"``."""
    return {"wall": wall_scene, "shelf": shelf_scene}[name]()


def _solve(r: Robot, xyz: tuple[float, float, float], rpy: tuple[float, float, float],
           sc: Scene, rng: np.random.Generator) -> np.ndarray | None:
    """A free IK solution of the pose, seeded near the robot's home (the arm's usual
    elbow-up branch), or None."""
    q_seed = r.clip(r.home + rng.normal(scale=0.3, size=r.nq))
    try:
        res = solve_ik(r, pose(xyz, rpy=rpy), q_seed, max_time=0.02, max_restarts=0,
                       seed=int(rng.integers(0, 2**31)))
    except Exception:  # noqa: BLE001 - IKError: try another pose
        return None
    q = r.clip(res.q)
    return None if r.in_collision(q, sc) else q


def wall_pose(rng: np.random.Generator, side: float) -> tuple[tuple[float, ...], tuple]:
    """A TCP pose low beside the wall on the side ``sign(side)``, pointing down."""
    xyz = (rng.uniform(0.45, 0.65), side * rng.uniform(0.15, 0.3), rng.uniform(0.08, 0.25))
    return xyz, (DOWN[0], 0.0, rng.uniform(-math.pi, math.pi))


def shelf_goal_pose(rng: np.random.Generator) -> tuple[tuple[float, ...], tuple]:
    """A TCP pose inside one of the four compartments, pointing into the shelf."""
    zs = (0.0,) + SHELF_BOARDS
    k = int(rng.integers(0, len(zs) - 1))
    z = 0.5 * (zs[k] + zs[k + 1]) + rng.uniform(-0.03, 0.03)
    side = 1.0 if rng.uniform() < 0.5 else -1.0
    xyz = (rng.uniform(0.53, 0.6), side * rng.uniform(0.12, 0.23), z)
    return xyz, FORWARD


def shelf_start_pose(rng: np.random.Generator) -> tuple[tuple[float, ...], tuple]:
    """A TCP pose above the shelf or beside it, pointing down."""
    if rng.uniform() < 0.5:
        xyz = (rng.uniform(0.35, 0.55), rng.uniform(-0.25, 0.25), rng.uniform(0.7, 0.8))
    else:
        side = 1.0 if rng.uniform() < 0.5 else -1.0
        xyz = (rng.uniform(0.25, 0.45), side * rng.uniform(0.45, 0.6), rng.uniform(0.1, 0.4))
    return xyz, (DOWN[0], 0.0, rng.uniform(-math.pi, math.pi))


def random_pair(r: Robot, name: str, sc: Scene, rng: np.random.Generator,
                tries: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Free start and goal configurations of scene ``name`` (wall: on either side; shelf:
    the goal in a compartment)."""
    for _ in range(tries):
        if name == "wall":
            side = 1.0 if rng.uniform() < 0.5 else -1.0
            a, b = wall_pose(rng, -side), wall_pose(rng, side)
        else:
            a, b = shelf_start_pose(rng), shelf_goal_pose(rng)
        qs = _solve(r, *a, sc, rng)
        if qs is None:
            continue
        qg = _solve(r, *b, sc, rng)
        if qg is not None:
            return qs, qg
    raise RuntimeError(f"no free pair found in scene {name!r}")


# ------------------------------------------------------------------------------------------
# Exact-mesh ground truth
# ------------------------------------------------------------------------------------------
@functools.cache
def _mesh_models(name: str) -> tuple[pin.Model, pin.GeometryModel]:
    r = robot(name)  # its (possibly reduced: Panda's fingers locked) kinematic model
    geom = pin.buildGeomFromUrdf(r.model, str(r.urdf_path), pin.GeometryType.COLLISION,
                                 package_dirs=[str(d) for d in r.package_dirs])
    return r.model, geom


def exact_world(name: str, sc: Scene) -> tuple[pin.Model, pin.GeometryModel]:
    """The robot's exact collision meshes and the scene's shapes, with the pairs: every
    robot object on a moving joint × every obstacle, and the robot's checked self pairs."""
    model, geom0 = _mesh_models(name)
    gm = pin.GeometryModel()
    for go in geom0.geometryObjects:
        gm.addGeometryObject(pin.GeometryObject(go))
    n_robot = len(geom0.geometryObjects)
    index = {gm.geometryObjects[i].name: i for i in range(n_robot)}
    for a, b in active_pairs(robot(name)):
        gm.addCollisionPair(pin.CollisionPair(index[a], index[b]))
    for obj in sc.objects:
        oi = gm.addGeometryObject(pin.GeometryObject(obj.name, 0, 0, obj.placement,
                                                     obj.geometry))
        for ri in range(n_robot):
            if gm.geometryObjects[ri].parentJoint != 0:
                gm.addCollisionPair(pin.CollisionPair(ri, int(oi)))
    return model, gm


def exact_first_contact(name: str, sc: Scene, plan, step: float = 1.5e-3) -> float | None:
    """Ground truth: the first time [s] the exact meshes touch on a grid where no joint
    moves by more than ``step`` [rad] between samples (checked), or None."""
    model, gm = exact_world(name, sc)
    data, gdata = model.createData(), gm.createData()
    vmax = float(np.max(plan.peaks[:, 0]))
    n = max(2, math.ceil(plan.duration * vmax / step) + 1)
    ts = np.linspace(0.0, plan.duration, n + 1)
    prev = None
    for s in range(0, len(ts), 5000):
        tt = ts[s:s + 5000]
        q = plan.evaluate(tt)[0]
        qq = q if prev is None else np.vstack([prev[None, :], q])
        assert np.max(np.abs(np.diff(qq, axis=0))) <= step * (1 + 1e-6)
        prev = q[-1]
        for t, qi in zip(tt, q, strict=True):
            if pin.computeCollisions(model, data, gm, gdata, qi, True):
                return float(t)
    return None


def fk_direct(r: Robot, q: np.ndarray) -> np.ndarray:
    """The TCP position [m] by Pinocchio directly, on a fresh Data."""
    data = r.model.createData()
    pin.framesForwardKinematics(r.model, data, np.asarray(q, dtype=float))
    return data.oMf[r.model.getFrameId(r.ee_frame)].translation.copy()
