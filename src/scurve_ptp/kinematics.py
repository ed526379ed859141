"""TCP kinematics along a trajectory: pose, velocity and speed by Pinocchio's FK.

Positions from ``oMf``; velocities from ``pin.getFrameVelocity`` in ``LOCAL_WORLD_ALIGNED``
after ``forwardKinematics(q, v)`` (analytic, not finite differences). The peak TCP linear
speed is refined between samples by a golden-section search around the largest sample, so it
is the true peak to ~1e-9 relative, not just the sampled one.

Every function takes the motion as ``evaluate(t) -> (q (N, nq), v (N, nv), ...)`` — a plan's
:meth:`~scurve_ptp.motion.base.MotionPlan.evaluate` — so it serves every motion type. Each
call uses its own ``pin.Data`` (safe to run from several threads on one robot).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from .core.profile import sample_times
from .robot.model import Robot

__all__ = [
    "MAX_CHECK_INTERVALS",
    "MIN_INTERVALS",
    "check_period",
    "peak_tcp_speed",
    "refine_peak_speed",
    "tcp_states",
]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

#: A move is sampled at least this many intervals (dt <= duration / MIN_INTERVALS) ...
MIN_INTERVALS = 1000
#: ... and at most this many (dt >= duration / MAX_CHECK_INTERVALS): ~1 s of FK and ~60 MB
#: for a 6-joint arm, far below the samples x joints cap of ``sample``.
MAX_CHECK_INTERVALS = 200_000

Evaluate = Callable[[np.ndarray], tuple[Any, ...]]


def check_period(duration: float, dt: float) -> float:
    """``dt`` refined to at most ``duration / MIN_INTERVALS`` and coarsened to at least
    ``duration / MAX_CHECK_INTERVALS`` (unchanged for a zero-duration move)."""
    if duration > 0.0:
        dt = min(dt, duration / MIN_INTERVALS)
        dt = max(dt, duration / MAX_CHECK_INTERVALS)
    return dt


def tcp_states(robot: Robot, q: np.ndarray, v: np.ndarray, data: pin.Data | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """TCP position [m], linear [m/s] and angular [rad/s] velocity (world axes), each (N, 3),
    for configurations ``q`` (N, nq) and joint velocities ``v`` (N, nv).

    ``data``: a ``pin.Data`` of the caller's own to reuse; default a new one.
    """
    model, fid = robot.model, robot.ee_frame_id
    data = model.createData() if data is None else data
    n = len(q)
    pos, lin, ang = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    for k in range(n):
        pin.forwardKinematics(model, data, q[k], v[k])
        pos[k] = pin.updateFramePlacement(model, data, fid).translation
        nu = pin.getFrameVelocity(model, data, fid, _LWA)
        lin[k] = nu.linear
        ang[k] = nu.angular
    return pos, lin, ang


def tcp_speeds(robot: Robot, evaluate: Evaluate, t: np.ndarray,
               data: pin.Data | None = None) -> np.ndarray:
    """TCP linear speed [m/s] at times ``t`` [s]."""
    q, v = evaluate(np.asarray(t, dtype=float))[:2]
    return np.linalg.norm(tcp_states(robot, q, v, data)[1], axis=1)


def refine_peak_speed(robot: Robot, evaluate: Evaluate, duration: float, t: np.ndarray,
                      speed: np.ndarray) -> float:
    """Golden-section search for the TCP speed maximum around the largest sample."""
    i = int(np.argmax(speed))
    lo = t[max(i - 1, 0)]
    hi = t[min(i + 1, len(t) - 1)]
    best = float(speed[i])
    data = robot.model.createData()

    def at(x: float) -> float:
        return float(tcp_speeds(robot, evaluate, np.array([x]), data)[0])

    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c = hi - gr * (hi - lo)
    d = lo + gr * (hi - lo)
    fc, fd = at(c), at(d)
    for _ in range(60):
        if hi - lo <= 1e-12 * max(1.0, duration):
            break
        if fc > fd:
            hi, d, fd = d, c, fc
            c = hi - gr * (hi - lo)
            fc = at(c)
        else:
            lo, c, fc = c, d, fd
            d = lo + gr * (hi - lo)
            fd = at(d)
    return max(best, fc, fd)


def peak_tcp_speed(robot: Robot, evaluate: Evaluate, duration: float,
                   dt: float | None = None) -> float:
    """Peak TCP linear speed of a motion [m/s].

    Sampled every ``dt`` (default ``min(1 ms, duration / 1000)``, never finer than
    ``duration / MAX_CHECK_INTERVALS``), then refined by a golden-section search around the
    largest sample.
    """
    if duration <= 0.0:
        return 0.0
    dt = check_period(duration, 1e-3 if dt is None else dt)
    t = sample_times(duration, dt)
    return refine_peak_speed(robot, evaluate, duration, t, tcp_speeds(robot, evaluate, t))
