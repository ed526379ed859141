"""scurve-ptp: time-optimal, jerk-continuous S-curve point-to-point motion for robots.

The S-curve core (:func:`plan_axis`, :func:`plan_joints`, :func:`plan_joints_batch`) knows
nothing of robots; the robot layer (``scurve_ptp.robot``, ``scurve_ptp.ik``,
``scurve_ptp.ptp``) plans end-effector poses with Pinocchio; ``scurve_ptp.viz`` and
``scurve_ptp.plot`` show the result.
"""

from .axis import AxisProfile, Peaks, Phases, plan_axis
from .batch import BatchPlan, plan_joints_batch
from .errors import IKError, InvalidInputError, ScurvePtpError
from .joints import JointTrajectory, plan_joints

__version__ = "0.1.0"

# The robot and viewer layers import Pinocchio / Meshcat / matplotlib: load them on first use,
# so that the core imports fast and without them.
_LAZY = {
    "Robot": "robot", "load_robot": "robot", "pose": "robot", "bundled_robots": "robot",
    "IKResult": "ik", "solve_ik": "ik",
    "PTPPlan": "ptp", "plan_ptp": "ptp",
    "CheckReport": "check",
    "show": "viz", "save_html": "viz",
    "plot_profiles": "plot",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        module = importlib.import_module(f".{_LAZY[name]}", __name__)
        return getattr(module, name)
    raise AttributeError(f"module 'scurve_ptp' has no attribute {name!r}")


__all__ = [
    "AxisProfile",
    "CheckReport",
    "IKError",
    "IKResult",
    "PTPPlan",
    "Robot",
    "bundled_robots",
    "load_robot",
    "plan_ptp",
    "plot_profiles",
    "pose",
    "save_html",
    "show",
    "solve_ik",
    "BatchPlan",
    "InvalidInputError",
    "JointTrajectory",
    "Peaks",
    "Phases",
    "ScurvePtpError",
    "plan_axis",
    "plan_joints",
    "plan_joints_batch",
]
