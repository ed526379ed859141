"""Check section: the TCP path by FK — length, peak speeds, distance from the programmed path
(the plan's ``path`` option: the line of a LIN, the arc of a CIRC; else the straight TCP
segment from start to goal, as for a PTP)."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..core.profile import Samples
from ..kinematics import refine_peak_speed, tcp_states
from ..motion.base import plan_option
from .limits import LIMIT_RTOL

if TYPE_CHECKING:
    from ..motion.base import MotionPlan


class Section(NamedTuple):
    tcp_path_length: float
    tcp_peak_speed: float
    tcp_peak_angular_speed: float
    max_path_deviation: float
    max_line_deviation: float  # the same value: the name of before CIRC (an alias)
    problems: list[str]


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """TCP positions and velocities at every sample; the peak linear speed refined between
    samples (golden section); the largest distance from the programmed path."""
    robot = plan.robot
    t = samples.t
    pos, lin, ang = tcp_states(robot, samples.q, samples.v)
    speed = np.linalg.norm(lin, axis=1)
    peak_speed = refine_peak_speed(robot, plan.evaluate, plan.duration, t, speed) \
        if len(t) > 1 else 0.0
    peak_ang = float(np.max(np.linalg.norm(ang, axis=1)))
    path_len = float(np.sum(np.linalg.norm(np.diff(pos, axis=0), axis=1)))
    problems = []
    limit = plan.tcp_speed_limit
    if limit is not None and not peak_speed <= limit * (1.0 + LIMIT_RTOL):
        problems.append(f"TCP speed {peak_speed:.6g} m/s > limit {limit:g} m/s")
    if not np.all(np.isfinite(pos)) or not np.all(np.isfinite(lin)):
        problems.append("NaN or inf in the TCP path")
    path = plan_option(plan, "path")
    dev = float(np.max(path.distance(pos))) if path is not None else line_deviation(pos)
    return Section(path_len, float(peak_speed), peak_ang, dev, dev, problems)


def line_deviation(pos: np.ndarray) -> float:
    """Largest distance [m] of the points ``pos`` (N, 3) from the segment first–last."""
    p0, p1 = pos[0], pos[-1]
    seg = p1 - p0
    seg2 = float(seg @ seg)
    if seg2 > 0.0:
        lam = np.clip((pos - p0) @ seg / seg2, 0.0, 1.0)
        dev = np.linalg.norm(pos - (p0 + lam[:, None] * seg), axis=1)
    else:
        dev = np.linalg.norm(pos - p0, axis=1)
    return float(np.max(dev))
