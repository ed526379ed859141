"""How far a robot's end-effector frame can get: :class:`Reach` and its sure bound."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from .model import Robot

__all__ = ["REACH_SAMPLES", "Reach", "ee_chain", "reach_bound", "sampled_reach"]


@dataclass(frozen=True)
class Reach:
    """Reach of a robot's end-effector frame, measured from its first joint.

    Attributes:
        origin: World position of the first joint of the end-effector's chain [m] (fixed:
            the point the joint's own motion does not move).
        sampled: Largest distance of the end-effector frame from ``origin`` over 2000
            random in-limit configurations [m] (a lower bound of the true reach).
        bound: Sure upper bound of that distance [m]: the sum of the constant
            joint-to-joint distances along the chain and of the prismatic travels. A
            target farther than this is outside the workspace.
    """

    origin: np.ndarray
    sampled: float
    bound: float


REACH_SAMPLES = 2000


def reach_bound(robot: Robot) -> tuple[np.ndarray, float]:
    """(origin, sure bound) of the end-effector's distance from its chain's first joint.

    A mimic joint on the chain adds the travel ``|multiplier| · max(|lower|, |upper|) +
    |offset|`` of the joint it mimics when that joint is prismatic (a mimic joint is taken
    to be of its mimicked joint's kind, as in URDF grippers).
    """
    model = robot.model
    fr = model.frames[robot.ee_frame_id]
    chain = ee_chain(robot)
    if not chain:  # the frame is fixed to the world
        return np.array(robot.fk(robot.home).translation), 0.0
    first = chain[0]
    mimics = {m.name: m for m in robot.mimic_joints}
    origin = np.array(model.jointPlacements[first].translation, dtype=float)
    bound = float(np.linalg.norm(fr.placement.translation))
    for k in chain:
        if k != first:
            bound += float(np.linalg.norm(model.jointPlacements[k].translation))
        jm = model.joints[k]
        if jm.shortname().startswith("JointModelP") and jm.nq == 1:
            i = jm.idx_q
            bound += max(abs(float(robot.lower[i])), abs(float(robot.upper[i])))
        elif model.names[k] in mimics:  # a mimic of a prismatic joint travels m q + offset
            mim = mimics[model.names[k]]
            pj = model.joints[model.getJointId(mim.mimicked)]
            if pj.shortname().startswith("JointModelP") and pj.nq == 1:
                i = pj.idx_q
                bound += abs(mim.multiplier) * max(abs(float(robot.lower[i])),
                                                   abs(float(robot.upper[i]))) + abs(mim.offset)
    return origin, bound


def ee_chain(robot: Robot) -> list[int]:
    """Joint ids of the end-effector frame's chain, from the base to the frame's joint."""
    model = robot.model
    chain = []
    jid = int(model.frames[robot.ee_frame_id].parentJoint)
    while jid > 0:
        chain.append(jid)
        jid = int(model.parents[jid])
    chain.reverse()
    return chain


def sampled_reach(robot: Robot) -> Reach:
    model = robot.model
    origin, bound = robot.reach_bound
    if bound == 0.0:  # the frame is fixed to the world
        return Reach(origin, 0.0, 0.0)
    rng = np.random.default_rng(0)
    data = model.createData()
    best = 0.0
    for _ in range(REACH_SAMPLES):
        pin.forwardKinematics(model, data, robot.random_configuration(rng))
        p = pin.updateFramePlacement(model, data, robot.ee_frame_id).translation
        best = max(best, float(np.linalg.norm(p - origin)))
    return Reach(origin, best, max(bound, best))
