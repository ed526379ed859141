"""Start and goal of a motion: a pose, a configuration, or joint angles.

Shared by every motion type: :func:`is_pose` tells a placement from a configuration,
:func:`configuration` validates a configuration (nq values, or nv joint angles on a robot
with continuous joints), :func:`start_configuration` resolves a start given in any form,
:func:`same_configuration` tells two IK solutions apart, :func:`collision_options` validates
the collision options of a planner and :func:`free_configuration` refuses a start or goal
already in collision.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from .. import _validate as val
from ..collision import geometry as collision_geometry
from ..collision import state as collision_state
from ..collision.swept import COLLISION_MODES
from ..collision.world import Scene
from ..errors import IKError, InvalidInputError
from ..robot.ik import solve_ik
from ..robot.model import Robot
from ..robot.poses import as_se3

__all__ = ["DISTINCT", "collision_options", "configuration", "free_configuration", "is_pose",
           "moving_state",
           "same_configuration", "start_configuration", "which_pose"]

DISTINCT = 1e-4  # two IK solutions are the same if no joint differs by more [rad or m]


def which_pose(what: str, exc: IKError) -> IKError:
    """``exc`` with its message prefixed by which pose failed (start or goal)."""
    return IKError(f"{what} pose: {exc}", exc.q, exc.position_error, exc.rotation_error)


def configuration(robot: Robot, name: str, value: Any) -> np.ndarray:
    """A start or goal configuration within the limits, from nq values or (when the robot
    has continuous joints, nq != nv) nv joint angles; a hint for 3, 6 or 7 numbers.
    Bools, text and complex numbers are refused (the core's rules), not read as 1.0."""
    val.configuration_values(name, value)
    try:
        shape = np.shape(value)
    except (TypeError, ValueError):
        shape = None
    nq, nv = robot.nq, robot.nv
    if nq != nv and shape == (nv,):
        return from_angles(robot, name, value)
    wrong_size = shape is not None and len(shape) == 1 and shape != (nq,)
    if wrong_size and (shape in ((3,), (6,), (7,)) or nq != nv):
        angles = f" or {nv} joint angles [rad or m], one per joint" if nq != nv else ""
        what = "position" if shape == (3,) else "pose"
        hint = (f"for a {what} give a pin.SE3 or a 4x4 matrix (Python: pose(xyz, rpy=...) "
                "or pose(xyz, quat=(x, y, z, w)); CLI: --goal X Y Z with --rpy or "
                "--quat)")
        raise InvalidInputError(
            name, value, f"a pose (pin.SE3 or 4x4 matrix) or a configuration of {nq} "
            f"values (model.nq for {robot.name}){angles}",
            detail=f"got {shape[0]} numbers; {hint}")
    try:
        return robot.check_configuration(name, value, limits=True)
    except InvalidInputError as exc:
        if shape not in ((3,), (6,), (7,)):
            raise
        # As many numbers as joints, and as a pose takes: read as joints; say how to
        # give the pose this may have been.
        raise InvalidInputError(
            exc.argument, exc.value, exc.valid, exc.index, what=exc.what,
            detail=f"{nq} numbers are read as the joints; for a pose give "
            "pose((x, y, z), quat=(x, y, z, w)) or pose((x, y, z), rpy=(r, p, y)) (a "
            "pin.SE3)" + ("; CLI: --goal X Y Z with --rpy or --quat" if name == "goal"
                          else "")) from None


def from_angles(robot: Robot, name: str, value: Any) -> np.ndarray:
    """The configuration (nq) of nv joint angles: (cos θ, sin θ) for a continuous joint."""
    try:
        ang = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, f"{robot.nv} joint angles") from None
    q = np.zeros(robot.nq)
    for jid in range(1, robot.model.njoints):
        jm = robot.model.joints[jid]
        jname = str(robot.model.names[jid])
        x = float(ang[jm.idx_v])
        if not math.isfinite(x):
            raise InvalidInputError(name, x, "a finite angle [rad] or position [m]", jm.idx_v,
                                    what=jname)
        if jm.nq == 2:
            q[jm.idx_q], q[jm.idx_q + 1] = math.cos(x), math.sin(x)
            continue
        lo, hi = float(robot.lower[jm.idx_q]), float(robot.upper[jm.idx_q])
        if not (lo - 1e-9 <= x <= hi + 1e-9):
            raise InvalidInputError(name, x, f"[{lo:.6g}, {hi:.6g}] (joint {jname!r})",
                                    jm.idx_v, what=jname,
                                    detail=f"given as {robot.nv} joint angles")
        q[jm.idx_q] = x
    return robot.check_configuration(name, q, limits=True)


def same_configuration(robot: Robot, q1: np.ndarray, q2: np.ndarray) -> bool:
    return float(np.max(np.abs(pin.difference(robot.model, q1, q2)))) <= DISTINCT


def is_pose(x: Any) -> bool:
    if isinstance(x, pin.SE3):
        return True
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        return False
    return arr.shape == (4, 4)


def moving_state(robot: Robot, start: Any
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """``(q, v, a, j)`` of a start given as a moving state — a 4-tuple of vectors, e.g. a
    plan's ``state(t)``, whose velocity, acceleration or jerk is not zero — else ``None`` (a
    pose, a configuration, or a state at rest: planned as its configuration).

    Raises:
        InvalidInputError: A bad configuration, or v, a, j not ``robot.nv`` finite values
            (named ``start.v`` …).
    """
    if not (isinstance(start, tuple | list) and len(start) == 4
            and all(np.ndim(x) == 1 for x in start)):
        return None
    q = configuration(robot, "start", start[0])
    v, a, j = (np.asarray(val.position_vector(f"start.{n}", x, robot.nv), dtype=float)
               for n, x in zip("vaj", start[1:], strict=True))
    if not (np.any(v) or np.any(a) or np.any(j)):
        return None
    return q, v, a, j


def start_configuration(robot: Robot, start: Any, *, position_only: bool, tol: float,
                        max_time: float | None, seed: int | None
                        ) -> tuple[np.ndarray, pin.SE3 | None]:
    """``(q_start, start_pose)`` of a start given as ``None`` (home), a pose (IK seeded from
    ``robot.home``) or a configuration.

    Raises:
        IKError: No IK solution for a start pose (message begins with ``"start pose: "``).
        InvalidInputError: An invalid configuration.
    """
    if start is None:
        return robot.home.copy(), None
    if not is_pose(start):
        return configuration(robot, "start", start), None
    start_pose = as_se3("start", start)
    try:
        q = solve_ik(robot, start_pose, robot.home, position_only=position_only, tol=tol,
                     max_time=max_time, seed=seed).q
    except IKError as exc:
        raise which_pose("start", exc) from None
    return q, start_pose


def collision_options(robot: Robot, scene: Any, clearance: Any, collisions: Any) -> bool:
    """Validate the collision options; whether the motion is to be collision-checked."""
    if collisions not in COLLISION_MODES:
        raise InvalidInputError("collisions", collisions, " or ".join(map(repr, COLLISION_MODES)))
    if scene is not None and not isinstance(scene, Scene):
        raise InvalidInputError("scene", type(scene).__name__, "a Scene (scurve_ptp.Scene) or "
                                "None")
    c = val.as_float("clearance", clearance)
    if c < 0.0:
        raise InvalidInputError("clearance", clearance, "a distance >= 0 [m]")
    if collisions == "ignore":
        return False
    if collision_geometry.has_collision_geometry(robot):
        return True
    if scene is not None:
        raise InvalidInputError("scene", "Scene", f"no scene for robot {robot.name!r}: it has no "
                                "collision geometry", detail="load a URDF with <collision> "
                                "elements, or pass collisions='ignore'")
    return False


def free_configuration(robot: Robot, name: str, q: np.ndarray, scene: Scene | None,
                        clearance: float) -> None:
    """A start or goal configuration already in collision (exact meshes) is bad input,
    naming the pair and its penetration depth."""
    d, pair = collision_state.distance(robot, q, scene)
    if pair is not None and d <= clearance:
        if d <= 0.0:
            depth, bound = collision_state.penetration_depth(robot, q, scene, pair)
            what = (f"in contact (penetration depth {'at most ' if bound else ''}"
                    f"{depth:.4g} m)")
        else:
            what = f"closer than the clearance {clearance:g} m (distance {d:.4g} m)"
        raise InvalidInputError(
            name, [round(float(x), 6) for x in q], "a configuration free of collisions",
            detail=f"{pair[0]} and {pair[1]} are {what} there; pass collisions='report' to "
            "plan and report the contact, or 'ignore' (CLI: --collisions) to plan anyway")
