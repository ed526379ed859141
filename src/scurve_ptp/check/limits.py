"""Check section: joint peaks against the plan's and the robot's limits, position margins."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..core.profile import Samples

if TYPE_CHECKING:
    from ..motion.base import MotionPlan

LIMIT_RTOL = 1e-9  # peaks may exceed their limit by this fraction (rounding)
POSITION_TOL = 1e-9  # joint position margin may be this negative [rad or m]
_NAMES = ("velocity", "acceleration", "jerk", "snap")


class Section(NamedTuple):
    peaks: np.ndarray
    limits: np.ndarray
    peak_fraction: np.ndarray
    robot_peak_fraction: np.ndarray
    position_margin: np.ndarray
    problems: list[str]


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """Peaks: the larger of the sampled and the plan's own (analytic) ones, per joint."""
    robot = plan.robot
    nv = robot.nv
    sampled = np.stack([np.max(np.abs(x), axis=0) for x in samples[2:]], axis=1)
    analytic = np.array(plan.peaks, dtype=float).reshape(nv, 4)
    if plan.order == 3:
        analytic[:, 3] = np.where(analytic[:, 3] == np.inf, np.nan, analytic[:, 3])
    peaks = np.fmax(sampled, analytic)
    lim = np.stack(plan.limits, axis=1)
    frac = peaks / lim
    rfrac = peaks / np.stack(robot.limits, axis=1)
    if plan.order == 3:  # the 7-segment profile has no snap limit: its jerk steps
        frac[:, 3] = np.inf
        rfrac[:, 3] = np.inf
        peaks[:, 3] = np.inf
    margin = _position_margins(plan, samples.q)
    problems = []
    for k in range(nv):
        for c in range(3 if plan.order == 3 else 4):
            if not frac[k, c] <= 1.0 + LIMIT_RTOL:
                problems.append(f"joint {robot.joint_names[k]} {_NAMES[c]} at "
                                f"{frac[k, c]:.6f} of its limit")
    for k in range(nv):
        if not margin[k] >= -POSITION_TOL:
            problems.append(f"joint {robot.joint_names[k]} leaves its position limits by "
                            f"{-margin[k]:.3g}")
    return Section(peaks, lim, frac, rfrac, margin, problems)


def _position_margins(plan: MotionPlan, q: np.ndarray) -> np.ndarray:
    """Smallest distance to a position limit per tangent joint (inf for continuous)."""
    robot = plan.robot
    model = robot.model
    margin = np.full(robot.nv, np.inf)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 1:
            iq, iv = jm.idx_q, jm.idx_v
            margin[iv] = float(np.min(np.minimum(q[:, iq] - robot.lower[iq],
                                                 robot.upper[iq] - q[:, iq])))
    return margin
