"""The S-curve core: numpy only (importing it imports neither Pinocchio nor matplotlib).

* :mod:`.profile` — what every profile shares: phase times, peaks, samples, the duration and
  time-stretch formulas, the knot table and the evaluator.
* :mod:`.rest_to_rest` — the paper's closed-form nested saturation (phase times of one move).
* :mod:`.state_profile` — the result of one joint: :class:`StateProfile` (knots with their
  full state; what :func:`plan_axis` always returns) and its rest-to-rest subclass
  :class:`AxisProfile` (the paper's phases and case).
* :mod:`.trajectory` — the result of n joints: :class:`StateTrajectory` (what
  :func:`plan_joints` and ``plan_joints_batch(...)[i]`` always return) and its rest-to-rest
  subclass :class:`JointTrajectory`.
* :mod:`.axis` — one joint (:func:`plan_axis`; the closed form as an axis solver).
* :mod:`.order3`, :mod:`.order4` — the state-to-state solvers of one joint (3rd order as
  Ruckig; 4th order), one module per concept.
* :mod:`.synchronize` — the axis-solver contract and the one time sync over it (closed form,
  3rd and 4th order), the closed form's λ stretch and phase synchronisation of n joints.
* :mod:`.joints` — n joints (:func:`plan_joints`).
* :mod:`.state_to_state` — n joints between any states (reached through :func:`plan_joints`
  with the boundary keywords), and the re-exports of the solvers.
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
