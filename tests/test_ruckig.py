"""The 3rd-order (smax=None) profile against Ruckig, an independent time-optimal planner.

For rest-to-rest moves Ruckig's time-synchronised duration equals the largest of the
independent per-DoF durations (every longer duration is reachable from rest, so no
blocked intervals), which is our ``sync="time"`` duration.
"""

from __future__ import annotations

import numpy as np
import pytest

from scurve_ptp import plan_axis, plan_joints, plan_joints_batch

ruckig = pytest.importorskip("ruckig")

# issue 2: durations to 1e-9 relative. Ranges where Ruckig's own root refinement is tight:
# moves 1e-2..1e2, limits v 1e-1..1e2, a 1e-1..1e3, j 1e-1..1e4 (log-uniform).
RTOL = 1e-9


def ruckig_duration(q0, q1, v, a, j) -> float:
    n = len(q0)
    otg = ruckig.Ruckig(n)
    inp = ruckig.InputParameter(n)
    traj = ruckig.Trajectory(n)
    inp.current_position = list(q0)
    inp.target_position = list(q1)
    inp.current_velocity = [0.0] * n
    inp.current_acceleration = [0.0] * n
    inp.target_velocity = [0.0] * n
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = list(v)
    inp.max_acceleration = list(a)
    inp.max_jerk = list(j)
    res = otg.calculate(inp, traj)
    assert res == ruckig.Result.Working, res
    return float(traj.duration)


def draw(rng, n):
    d = 10.0 ** rng.uniform(-2, 2, n) * rng.choice([-1.0, 1.0], n)
    q0 = rng.uniform(-2.0, 2.0, n)
    v = 10.0 ** rng.uniform(-1, 2, n)
    a = 10.0 ** rng.uniform(-1, 3, n)
    j = 10.0 ** rng.uniform(-1, 4, n)
    return q0, q0 + d, v, a, j


def test_single_dof_durations_equal_ruckig():
    rng = np.random.default_rng(2024)
    cases = set()
    for _ in range(400):
        q0, q1, v, a, j = draw(rng, 1)
        p = plan_axis(q0[0], q1[0], v[0], a[0], j[0])
        assert p.duration == pytest.approx(ruckig_duration(q0, q1, v, a, j), rel=RTOL)
        cases.add(p.case)
    # the draw covers all four 3rd-order profile types
    assert cases == {"jerk+acceleration+velocity", "jerk+acceleration", "jerk+velocity", "jerk"}


@pytest.mark.parametrize("n", [2, 6])
def test_time_synchronised_multi_dof_equals_ruckig(n):
    rng = np.random.default_rng(7 + n)
    for _ in range(60):
        q0, q1, v, a, j = draw(rng, n)
        tr = plan_joints(q0, q1, v, a, j, None, sync="time")
        t_ref = ruckig_duration(q0, q1, v, a, j)
        assert tr.duration == pytest.approx(t_ref, rel=RTOL)
        assert tr.duration == max(plan_axis(q0[k], q1[k], v[k], a[k], j[k]).duration
                                  for k in range(n))


def test_batch_third_order_equals_ruckig():
    rng = np.random.default_rng(99)
    n_moves, n = 40, 6
    q0 = rng.uniform(-2, 2, (n_moves, n))
    q1 = q0 + 10.0 ** rng.uniform(-2, 1, (n_moves, n)) * rng.choice([-1.0, 1.0], (n_moves, n))
    v, a, j = (np.array([2.0, 2.0, 3.0, 4.0, 4.0, 5.0]), np.full(n, 8.0), np.full(n, 60.0))
    b = plan_joints_batch(q0, q1, v, a, j)
    for i in range(n_moves):
        assert b.duration[i] == pytest.approx(ruckig_duration(q0[i], q1[i], v, a, j), rel=RTOL)


def test_paper_joint4_third_order_is_ruckigs():
    """ERRATA: the time-optimal 7-segment profile of Table 3's joint 4 takes 1.2461 s
    (pi/4 + 2/7 + 7/40, all limits reached), not the printed 1.2734 s."""
    q1, v, a, j = np.pi / 2, 2.0, 7.0, 40.0
    t_ref = ruckig_duration([0.0], [q1], [v], [a], [j])
    p = plan_axis(0.0, q1, v, a, j)
    assert p.duration == pytest.approx(t_ref, rel=RTOL)
    assert round(p.duration, 4) == 1.2461
    assert p.duration == pytest.approx(q1 / v + v / a + a / j, rel=1e-14)
