"""Check section: the final pose (FK at exactly t = duration) against the goal."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from ..core.profile import Samples

if TYPE_CHECKING:
    from ..motion.base import MotionPlan

GOAL_TOL_M = 1e-6  # final position error [m]
GOAL_TOL_RAD = 1e-6  # final rotation error [rad]


class Section(NamedTuple):
    final_position_error: float
    final_rotation_error: float
    final_joint_error: float
    problems: list[str]


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """Position, rotation and joint error of the last sample against the goal (the goal
    pose, else FK of the goal configuration)."""
    robot = plan.robot
    q_end = samples.q[-1]
    oMend = robot.fk(q_end)
    target = plan.goal_pose if plan.goal_pose is not None else robot.fk(plan.q_goal)
    pos_err = float(np.linalg.norm(oMend.translation - target.translation))
    rot_err = float(np.linalg.norm(pin.log3(oMend.rotation.T @ target.rotation)))
    joint_err = float(np.max(np.abs(pin.difference(robot.model, q_end, plan.q_goal)))) \
        if robot.nv else 0.0
    problems = []
    if not pos_err <= GOAL_TOL_M:
        problems.append(f"final position error {pos_err:.3g} m > {GOAL_TOL_M:g} m")
    need_rot = not (plan.goal_pose is not None and plan.position_only)
    if need_rot and not rot_err <= GOAL_TOL_RAD:
        problems.append(f"final rotation error {rot_err:.3g} rad > {GOAL_TOL_RAD:g} rad")
    return Section(pos_err, rot_err, joint_err, problems)
