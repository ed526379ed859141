"""The plan base (``scurve_ptp.motion.plan.PlanBase``): ``state``, ``sample`` and ``tcp_poses``
of every motion type, against the plan's ``evaluate`` and Pinocchio FK on a fresh Data."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import bundled, fk_direct

from scurve_ptp import InvalidInputError, plan_lin, plan_ptp
from scurve_ptp.motion.base import MEMBERS


@pytest.fixture(scope="module")
def plans():
    robot = bundled("ur5")
    ptp = plan_ptp(robot, robot.home + 0.3, collisions="ignore")
    oM0 = robot.fk(robot.home)
    goal = pin.SE3(oM0.rotation, oM0.translation + np.array([0.05, 0.1, 0.0]))
    lin = plan_lin(robot, goal, tcp_velocity=0.5, tcp_acceleration=2.0, tcp_jerk=20.0,
                   collisions="ignore")
    return [ptp, lin]


def test_state_is_in_the_contract():
    assert "state" in MEMBERS


def test_state_matches_evaluate_and_rests_outside(plans):
    for plan in plans:
        T = plan.duration
        for t in (0.13 * T, 0.5 * T, 0.91 * T):
            q, v, a, j = plan.state(t)
            ref = plan.evaluate(np.array([t]))
            for got, want in zip((q, v, a, j), ref[:4], strict=True):
                assert got.shape == want[0].shape
                np.testing.assert_array_equal(got, want[0])
            assert np.max(np.abs(v)) > 0.0  # moving in the middle
        q, v, a, j = plan.state(-1.0)
        np.testing.assert_allclose(q, plan.q_start, atol=1e-12)
        q, v, a, j = plan.state(T + 1.0)
        np.testing.assert_allclose(q, plan.q_goal, atol=1e-12)
        for x in (v, a, j):
            np.testing.assert_allclose(x, 0.0, atol=1e-9)
        q[:] = 0.0  # new arrays
        assert np.any(plan.state(T + 1.0)[0] != 0.0)


@pytest.mark.parametrize("bad", [float("nan"), "1", True, [0.1, 0.2], None])
def test_state_refuses_bad_time(plans, bad):
    with pytest.raises(InvalidInputError, match="'t'|t "):
        plans[0].state(bad)


def test_tcp_poses_are_fk(plans):
    for plan in plans:
        t = np.linspace(0.0, plan.duration, 5)
        q = plan.evaluate(t)[0]
        for oM, qi in zip(plan.tcp_poses(t), q, strict=True):
            ref = fk_direct(plan.robot, qi)
            assert np.allclose(oM.homogeneous, ref.homogeneous, atol=1e-12)


def test_sample_ends_exactly(plans):
    for plan in plans:
        s = plan.sample(0.01)
        assert s.t[0] == 0.0 and s.t[-1] == plan.duration
        np.testing.assert_allclose(s.q[-1], plan.q_goal, atol=1e-9)


def test_state_of_none_names_none_not_nan():
    """``state(None)`` is refused naming the value given (numpy reads None as NaN, and the
    message used to say ``t = nan``)."""
    from scurve_ptp import load_robot

    robot = load_robot("ur5")
    plan = plan_ptp(robot, robot.home + 0.2, robot.home, order=3)
    with pytest.raises(InvalidInputError, match=r"t = None"):
        plan.state(None)
    with pytest.raises(InvalidInputError, match=r"t = None"):
        plan.evaluate(None)
