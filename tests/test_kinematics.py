"""kinematics.py: the TCP speed bound from joint speeds, held against Pinocchio FK."""

from __future__ import annotations

import numpy as np
import pytest

from scurve_ptp import load_robot
from scurve_ptp.kinematics import lever_arms, tcp_speed_bound
from scurve_ptp.kinematics import tcp_states as our_tcp_states  # per-call pin.Data


@pytest.mark.parametrize("name", ["ur5", "panda", "paper5dof"])
def test_speed_bound_holds_at_random_states(name):
    """|v_tcp| <= Σ |q̇_i| lever_i at 500 random in-limit configurations and velocities
    (the bound is configuration independent: it must hold at every one)."""
    robot = load_robot(name)
    rng = np.random.default_rng(0)
    q = np.array([robot.random_configuration(rng) for _ in range(500)])
    v = rng.uniform(-1, 1, (500, robot.nv)) * robot.velocity
    _, lin, _ = our_tcp_states(robot, q, v)
    speeds = np.linalg.norm(lin, axis=1)
    bounds = np.array([tcp_speed_bound(robot, vk) for vk in v])
    assert np.all(speeds <= bounds * (1 + 1e-12))
    assert np.all(lever_arms(robot) > 0.0)  # every joint of these arms moves the TCP
