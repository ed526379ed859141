"""Check section: jerk continuity at the plan's knots (C3 for the 4th-order profiles)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..core.profile import Samples

if TYPE_CHECKING:
    from ..motion.base import MotionPlan

JERK_JUMP_RTOL = 1e-6  # jerk jump at a knot, as a fraction of the jerk limit


class Section(NamedTuple):
    max_jerk_jump: float
    knots_checked: int
    jerk_continuous: bool
    problems: list[str]


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """Largest |j(t⁺) − j(t⁻)| at the knots, as a fraction of each joint's jerk limit.

    Evaluated at ``knot ± ε`` with ε small enough that a bounded snap moves the jerk by
    less than 1e-7 of its limit (the ``2 ε |s|peak`` it may move is subtracted), so only a
    genuine step counts. A 3rd-order plan's jerk steps by design: reported, not a problem.
    """
    kt = np.asarray(plan.knots, dtype=float)
    kt = kt[(kt >= 0.0) & (kt <= plan.duration)] if plan.duration > 0.0 else kt[:0]
    if kt.size == 0:
        return Section(0.0, 0, True, [])
    robot = plan.robot
    jl = np.asarray(plan.limits.j, dtype=float)
    snap = np.asarray(robot.snap, dtype=float)
    eps_k = np.where(np.isfinite(snap), 1e-7 * jl / snap, 1e-9)
    eps = float(min(np.min(eps_k), 1e-6 * max(plan.duration, 1e-3)))
    peaks = np.asarray(plan.peaks, dtype=float)
    s_peak = np.where(np.isfinite(peaks[:, 3]), peaks[:, 3], 0.0)
    j_minus = plan.evaluate(kt - eps)[3]
    j_plus = plan.evaluate(kt + eps)[3]
    jump = np.abs(j_plus - j_minus) - 2.0 * eps * s_peak[None, :]
    frac = np.max(np.maximum(jump, 0.0), axis=0) / jl
    max_jump = float(np.max(frac))
    ok = max_jump <= JERK_JUMP_RTOL
    problems = []
    if plan.order == 4 and not ok and math.isfinite(max_jump):
        problems.append(f"jerk jumps by {max_jump:.3g} of its limit at a knot")
    elif plan.order == 4 and not math.isfinite(max_jump):
        problems.append("jerk jump at a knot is not finite")
    return Section(max_jump, int(kt.size), ok, problems)
