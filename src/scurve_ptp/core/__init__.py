"""The S-curve core: numpy only (importing it imports neither Pinocchio nor matplotlib).

* :mod:`.profile` — what every profile shares: phase times, peaks, samples, the duration and
  time-stretch formulas, the knot table and the evaluator.
* :mod:`.rest_to_rest` — the paper's closed-form nested saturation (phase times of one move).
* :mod:`.axis` — one joint (:func:`plan_axis`, :class:`AxisProfile`).
* :mod:`.synchronize` — the axis-solver contract and the one time sync over it (closed form,
  3rd and 4th order), the closed form's λ stretch and phase synchronisation of n joints.
* :mod:`.order3`, :mod:`.order4` — the state-to-state solvers of one joint.
* :mod:`.joints` — n joints (:func:`plan_joints`, :class:`JointTrajectory`).
* :mod:`.state_to_state` — any state to any state (:class:`StateProfile`,
  :class:`StateTrajectory`; reached through :func:`plan_axis` / :func:`plan_joints` with the
  boundary keywords).
* :mod:`.batch` — N moves of n joints at once (:func:`plan_joints_batch`, :class:`BatchPlan`).
"""

from .axis import AxisProfile, plan_axis
from .batch import BatchPlan, plan_joints_batch
from .joints import JointTrajectory, plan_joints
from .profile import CASES, Peaks, Phases, Samples, case_name
from .state_to_state import StateProfile, StateTrajectory

__all__ = [
    "CASES",
    "AxisProfile",
    "BatchPlan",
    "JointTrajectory",
    "Peaks",
    "Phases",
    "Samples",
    "StateProfile",
    "StateTrajectory",
    "case_name",
    "plan_axis",
    "plan_joints",
    "plan_joints_batch",
]
