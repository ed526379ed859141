"""Check section: the TCP path by FK — length, peak speeds, distance from the straight line."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..core.profile import Samples
from ..kinematics import refine_peak_speed, tcp_states
from .limits import LIMIT_RTOL

if TYPE_CHECKING:
    from ..motion.base import MotionPlan


class Section(NamedTuple):
    tcp_path_length: float
    tcp_peak_speed: float
    tcp_peak_angular_speed: float
    max_line_deviation: float
    problems: list[str]


def measure(plan: MotionPlan, samples: Samples) -> Section:
    """TCP positions and velocities at every sample; the peak linear speed refined between
    samples (golden section); the largest distance from the start–goal segment."""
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
    return Section(path_len, float(peak_speed), peak_ang, line_deviation(pos), problems)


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
