"""Shared robot fixtures of the robot-layer tests (loaded once per test session).

Also independent helpers: forward kinematics with Pinocchio called directly (not through
``Robot.fk``) and random in-limit configurations drawn here, not by the code under test.
"""

from __future__ import annotations

import functools
import importlib.metadata
import math
import pathlib

import numpy as np
import pinocchio as pin

from scurve_ptp.robot import Robot, load_robot

ERD_SHARE = pathlib.Path(
    str(importlib.metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share"))
)
ERD_ROBOTS = ERD_SHARE / "example-robot-data" / "robots"
UR5_URDF = ERD_ROBOTS / "ur_description" / "urdf" / "ur5_robot.urdf"
PANDA_URDF = ERD_ROBOTS / "panda_description" / "urdf" / "panda.urdf"
KINOVA_URDF = ERD_ROBOTS / "kinova_description" / "robots" / "kinova.urdf"

#: Table 3 of Wu & Zhang (2023) and the snap of docs/errata.md.
TABLE3_GOAL = (math.pi / 6, math.pi / 4, math.pi / 3, math.pi / 2, math.pi / 3)
TABLE3_V = (1.0, 1.4, 1.4, 2.0, 3.0)
TABLE3_A = (3.0, 5.0, 5.0, 7.0, 8.0)
TABLE3_J = (25.0, 35.0, 40.0, 40.0, 40.0)
TABLE3_S = 400.0


@functools.cache
def bundled(name: str) -> Robot:
    """A bundled robot, loaded once."""
    return load_robot(name)


@functools.cache
def kinova() -> Robot:
    """example-robot-data's Kinova Jaco (3 continuous joints: nq = 9, nv = 6)."""
    return load_robot(KINOVA_URDF, ee_frame="j2s6s200_end_effector", acceleration=2.0,
                      jerk=20.0, snap=400.0)


def fk_direct(robot: Robot, q: np.ndarray) -> pin.SE3:
    """End-effector placement by Pinocchio directly, on a fresh Data."""
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, np.asarray(q, dtype=float))
    pin.updateFramePlacements(robot.model, data)
    return data.oMf[robot.model.getFrameId(robot.ee_frame)].copy()


def tcp_states(robot: Robot, q: np.ndarray, v: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """End-effector position [m], linear [m/s] and angular [rad/s] velocity (world axes),
    each (N, 3), at the N states (q[k], v[k]), by Pinocchio directly on a fresh Data."""
    model, data = robot.model, robot.model.createData()
    fid = model.getFrameId(robot.ee_frame)
    pos, lin, ang = (np.empty((len(q), 3)) for _ in range(3))
    for k in range(len(q)):
        pin.forwardKinematics(model, data, np.asarray(q[k], dtype=float), v[k])
        pin.updateFramePlacements(model, data)
        pos[k] = data.oMf[fid].translation
        nu = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        lin[k], ang[k] = nu.linear, nu.angular
    return pos, lin, ang


def pose_errors(a: pin.SE3, b: pin.SE3) -> tuple[float, float]:
    """(position error [m], rotation angle [rad]) between two placements."""
    dp = float(np.linalg.norm(a.translation - b.translation))
    return dp, float(np.linalg.norm(pin.log3(a.rotation.T @ b.rotation)))


def random_q(robot: Robot, rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
    """A configuration uniform within the model's limits shrunk by ``margin`` [rad]."""
    model = robot.model
    q = np.zeros(model.nq)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        i = jm.idx_q
        if jm.nq == 1:
            lo = model.lowerPositionLimit[i] + margin
            hi = model.upperPositionLimit[i] - margin
            q[i] = rng.uniform(lo, hi)
        else:
            th = rng.uniform(-math.pi, math.pi)
            q[i], q[i + 1] = math.cos(th), math.sin(th)
    return q


def within_model_limits(robot: Robot, q: np.ndarray, tol: float = 0.0) -> bool:
    """Bounded joints of ``q`` within the Pinocchio model's limits (read here, not Robot's)."""
    model = robot.model
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 1:
            i = jm.idx_q
            if not (model.lowerPositionLimit[i] - tol <= q[i]
                    <= model.upperPositionLimit[i] + tol):
                return False
    return True


_ONE_DOF_URDF = """<robot name="one_{kind}"><link name="base"/><link name="l1"/><link name="tool"/>
<joint name="j1" type="{kind}"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
<joint name="jf" type="fixed"><parent link="l1"/><child link="tool"/><origin xyz="0.5 0 0"/>
</joint></robot>
"""


def one_dof_robot(tmp_path: pathlib.Path, kind: str) -> Robot:
    """A 1-DoF arm written here: joint ``j1`` (``kind``: prismatic or continuous) about or
    along the world z axis, then a tool frame 0.5 m along the link's x axis.

    Prismatic: the tool is at (0.5, 0, q) with the identity rotation. Continuous: at
    (0.5 cos θ, 0.5 sin θ, 0) rotated by θ about z.
    """
    path = tmp_path / f"one_{kind}.urdf"
    path.write_text(_ONE_DOF_URDF.format(kind=kind))
    return load_robot(path, ee_frame="tool", acceleration=2.0, jerk=20.0, snap=400.0)
