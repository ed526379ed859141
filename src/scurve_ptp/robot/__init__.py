"""The robot layer: Pinocchio models, poses, reach and inverse kinematics.

* :mod:`.model` — the frozen :class:`Robot`, its :class:`Limits` and :class:`MimicJoint`.
* :mod:`.loading` — :func:`load_robot` (bundled name, URDF, pin.Model or RobotWrapper;
  SRDF, MoveIt joint limits), :func:`bundled_robots`,
  where robots are found on disk (:func:`robots_dir`, :func:`erd_share_dir`).
* :mod:`.poses` — :func:`pose` and :func:`as_se3`.
* :mod:`.reach` — how far the end-effector gets (:class:`Reach`).
* :mod:`.ik` — :func:`solve_ik`.

The robot layer knows nothing of plots or viewers.
"""

from .ik import IKResult, solve_ik
from .loading import bundled_robots, erd_share_dir, load_robot, robots_dir
from .model import Limits, MimicJoint, Robot
from .poses import as_se3, pose
from .reach import Reach

__all__ = [
    "IKResult",
    "Limits",
    "MimicJoint",
    "Reach",
    "Robot",
    "as_se3",
    "bundled_robots",
    "erd_share_dir",
    "load_robot",
    "pose",
    "robots_dir",
    "solve_ik",
]
