"""scurve-ptp: time-optimal, jerk-continuous S-curve point-to-point motion for robots.

Layers (see ``docs/architecture.md``): the S-curve core (``scurve_ptp.core``: numpy only,
knows nothing of robots); the robot layer (``scurve_ptp.robot``: Pinocchio model, poses,
IK); motion types (``scurve_ptp.motion``: ``plan_ptp``), the check (``scurve_ptp.check``),
export, the viewer (``scurve_ptp.viz``) and plots (``scurve_ptp.plot``).
"""

from .core import (
    AxisProfile,
    BatchPlan,
    JointTrajectory,
    Peaks,
    Phases,
    Samples,
    StateProfile,
    StateTrajectory,
    plan_axis,
    plan_joints,
    plan_joints_batch,
)
from .errors import (
    BlockedDurationError,
    CollisionError,
    IKError,
    InvalidInputError,
    PathError,
    ScurvePtpError,
)

__version__ = "0.1.0"

# The robot and viewer layers import Pinocchio / Meshcat / matplotlib: load them on first use,
# so that the core imports fast and without them.
_LAZY = {
    "Robot": "robot.model", "Limits": "robot.model", "load_robot": "robot.loading",
    "bundled_robots": "robot.loading", "pose": "robot.poses",
    "IKResult": "robot.ik", "solve_ik": "robot.ik",
    "MotionPlan": "motion.base", "PTPPlan": "motion.ptp", "plan_ptp": "motion.ptp",
    "LinPlan": "motion.lin", "plan_lin": "motion.lin", "Scene": "collision.world",
    "CircPlan": "motion.circ", "plan_circ": "motion.circ",
    "ptp": "motion.sequence", "lin": "motion.sequence", "circ": "motion.sequence",
    "plan_sequence": "motion.sequence", "SequencePlan": "motion.sequence",
    "blend_joint_waypoints": "motion.sequence",
    "CheckReport": "check.report", "check_plan": "check.report",
    "show": "viz.server", "save_html": "viz.page",
    "plot_profiles": "plot", "write": "export",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        module = importlib.import_module(f".{_LAZY[name]}", __name__)
        return getattr(module, name)
    raise AttributeError(f"module 'scurve_ptp' has no attribute {name!r}")


__all__ = [
    "AxisProfile",
    "BlockedDurationError",
    "CheckReport",
    "CircPlan",
    "CollisionError",
    "IKError",
    "IKResult",
    "Limits",
    "LinPlan",
    "MotionPlan",
    "PTPPlan",
    "PathError",
    "Robot",
    "bundled_robots",
    "check_plan",
    "load_robot",
    "plan_circ",
    "plan_lin",
    "plan_ptp",
    "plot_profiles",
    "pose",
    "SequencePlan",
    "blend_joint_waypoints",
    "circ",
    "lin",
    "plan_sequence",
    "ptp",
    "save_html",
    "show",
    "solve_ik",
    "write",
    "BatchPlan",
    "InvalidInputError",
    "JointTrajectory",
    "Peaks",
    "Phases",
    "Samples",
    "Scene",
    "StateProfile",
    "StateTrajectory",
    "ScurvePtpError",
    "plan_axis",
    "plan_joints",
    "plan_joints_batch",
]
