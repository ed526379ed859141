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

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from .core.search import golden_min
from .robot.model import Robot
from .robot.reach import ee_chain

__all__ = [
    "MAX_CHECK_INTERVALS",
    "MIN_INTERVALS",
    "check_period",
    "PEAK_SEARCH_SAMPLES",
    "lever_arms",
    "peak_tcp_speed",
    "tcp_speed_bound",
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

    def neg_speed(x: float) -> tuple[float]:
        return (-float(tcp_speeds(robot, evaluate, np.array([x]), data)[0]),)

    fc, fd = golden_min(neg_speed, lo, hi, 1e-12 * max(1.0, duration))
    return max(best, -fc[0], -fd[0])


PEAK_SEARCH_SAMPLES = 500
"""Samples of :func:`peak_tcp_speed` over a move, whatever its duration (the TCP speed of a
joint-space S-curve is smooth between its few knots; the largest local maxima are then
refined)."""


def peak_tcp_speed(robot: Robot, evaluate: Evaluate, duration: float,
                   samples: int = PEAK_SEARCH_SAMPLES, humps: int = 3) -> float:
    """Peak TCP linear speed of a motion [m/s].

    ``samples`` evenly spaced samples over the move (bounded cost for any duration), then a
    golden-section search around each of the ``humps`` largest local maxima; the largest
    result.
    """
    if duration <= 0.0:
        return 0.0
    t = np.linspace(0.0, duration, max(int(samples), 3))
    speed = tcp_speeds(robot, evaluate, t)
    inner = np.flatnonzero((speed[1:-1] >= speed[:-2]) & (speed[1:-1] >= speed[2:])) + 1
    cands = np.concatenate([inner, [0, len(t) - 1]])
    top = cands[np.argsort(speed[cands])[::-1][:humps]]
    best = float(np.max(speed))
    for i in top:
        lo, hi = max(i - 1, 0), min(i + 1, len(t) - 1)
        best = max(best, refine_peak_speed(robot, evaluate, duration, t[lo:hi + 1],
                                           speed[lo:hi + 1]))
    return best


def lever_arms(robot: Robot) -> np.ndarray:
    """Per tangent joint, a bound on the TCP's linear speed per unit joint speed [m/rad or 1].

    For a revolute joint of the end-effector's chain, the largest distance the TCP can be
    from its axis: the sum of the constant joint-to-joint distances from it to the TCP frame
    plus the travel of the prismatic joints after it; 1 for a prismatic joint; 0 for a
    joint off the chain; a mimic joint adds ``|multiplier|`` times its own lever to the joint
    it mimics. ``Σ_i |v_i| lever_i`` bounds the TCP speed at any configuration.
    """
    model = robot.model
    fr = model.frames[robot.ee_frame_id]
    mimics = {m.name: m for m in robot.mimic_joints}
    levers = np.zeros(robot.nv)
    reach = float(np.linalg.norm(fr.placement.translation))
    for k in reversed(ee_chain(robot)):  # from the TCP's joint towards the base
        jm = model.joints[k]
        if model.names[k] in mimics:  # moves at |m| times the joint it mimics
            mim = mimics[model.names[k]]
            src = model.joints[model.getJointId(mim.mimicked)]
            prismatic = src.shortname().startswith("JointModelP")
            levers[src.idx_v] += abs(mim.multiplier) * (1.0 if prismatic else reach)
            if prismatic:
                i = src.idx_q
                reach += abs(mim.multiplier) * max(abs(float(robot.lower[i])),
                                                   abs(float(robot.upper[i]))) + abs(mim.offset)
        else:
            prismatic = jm.shortname().startswith("JointModelP")
            levers[jm.idx_v] += 1.0 if prismatic else reach
            if prismatic and jm.nq == 1:
                i = jm.idx_q
                reach += max(abs(float(robot.lower[i])), abs(float(robot.upper[i])))
        reach += float(np.linalg.norm(model.jointPlacements[k].translation))
    return levers


def tcp_speed_bound(robot: Robot, joint_speeds: np.ndarray) -> float:
    """A sure upper bound on the TCP linear speed [m/s] when each joint's speed is at most
    ``joint_speeds`` (nv,): ``Σ_i |v_i| lever_i`` (:func:`lever_arms`)."""
    return float(np.abs(np.asarray(joint_speeds, dtype=float)) @ lever_arms(robot))
