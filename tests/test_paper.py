"""The paper's worked examples (Wu & Zhang 2023, Tables 2-4), corrected by docs/errata.md.

The paper gives no snap limit; ERRATA: with s = 400 for every joint / axis the printed
4th-order figures are reproduced.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from scurve_ptp import plan_axis, plan_joints

# Table 3: five joints, rest to rest from 0.
Q1 = [math.pi / 6, math.pi / 4, math.pi / 3, math.pi / 2, math.pi / 3]
V = [1.0, 1.4, 1.4, 2.0, 3.0]
A = [3.0, 5.0, 5.0, 7.0, 8.0]
J = [25.0, 35.0, 40.0, 40.0, 40.0]
S = 400.0

# Table 2: a Cartesian line from the origin.
P1 = [3.0, 2.0, 1.5]
VL = [2.0, 1.4, 1.2]
AL = [4.0, 5.0, 3.0]
JL = [40.0, 35.0, 35.0]


def test_table3_fourth_order_synchronised_duration():
    tr = plan_joints([0.0] * 5, Q1, V, A, J, S, sync="time")
    # Table 4: "Fourth-order S-curve 1.3461 s"
    assert round(tr.duration, 4) == 1.3461
    # joint 4 is the slowest and reaches all four limits (ERRATA), so
    # T = d/v + v/a + a/j + j/s = pi/4 + 2/7 + 7/40 + 1/10
    t4 = math.pi / 4 + 2 / 7 + 7 / 40 + 40 / 400
    assert tr.duration == pytest.approx(t4, rel=1e-14)
    solo = [plan_axis(0.0, Q1[k], V[k], A[k], J[k], S) for k in range(5)]
    assert solo[3].case == "jerk+acceleration+velocity"
    assert max(range(5), key=lambda k: solo[k].duration) == 3
    assert all(p.duration < t4 for k, p in enumerate(solo) if k != 3)
    # ERRATA: T_s = j/s = 0.1 s on joints 3-5 (each reaches its jerk limit)
    for k in (2, 3, 4):
        assert solo[k].phases.Ts == pytest.approx(0.1, rel=1e-14)
        assert solo[k].case.startswith("jerk")
    # all joints arrive together at their goals, within their limits
    t, q, v, a, j, s = tr.sample(1e-4)
    assert np.array_equal(q[-1], Q1)
    for x, lim in ((v, V), (a, A), (j, J), (s, [S] * 5)):
        assert np.all(np.abs(x) <= np.array(lim) * (1 + 1e-9))


def test_table3_third_order_joint4_is_time_optimal():
    """ERRATA: Table 4's 1.2734 s is not optimal; the 7-segment joint 4 takes
    pi/4 + 2/7 + 7/40 = 1.2461 s (Ruckig agrees: tests/test_ruckig.py), and it is the
    slowest joint, so the synchronised 3rd-order duration is the same."""
    t3 = math.pi / 4 + 2 / 7 + 7 / 40
    assert round(t3, 4) == 1.2461
    assert plan_axis(0.0, Q1[3], V[3], A[3], J[3]).duration == pytest.approx(t3, rel=1e-14)
    tr = plan_joints([0.0] * 5, Q1, V, A, J, None, sync="time")
    assert tr.duration == pytest.approx(t3, rel=1e-14)
    assert tr.duration < 1.2734
    # jerk-continuity costs exactly j/s = 0.1 s here (the full profile of joint 4)
    assert plan_joints([0.0] * 5, Q1, V, A, J, S).duration - tr.duration == pytest.approx(
        0.1, rel=1e-12)


def segment_distance(q: np.ndarray) -> np.ndarray:
    """Distance [m] of each sample from the straight segment 0 -> P1."""
    u = np.array(P1) / np.linalg.norm(P1)
    along = np.clip(q @ u, 0.0, np.linalg.norm(P1))
    return np.linalg.norm(q - along[:, None] * u, axis=1)


def test_table2_axis_durations():
    """ERRATA: with s = 400 the x axis is the slowest (2.2 s) and z the fastest (the paper's
    text says the opposite)."""
    solo = [plan_axis(0.0, P1[k], VL[k], AL[k], JL[k], S) for k in range(3)]
    # x: d/v + v/a + a/j + j/s = 1.5 + 0.5 + 0.1 + 0.1 (a/j = j/s: T_j = 0, a tie of
    # jerk and acceleration that both branches of the cascade resolve to the same times)
    assert solo[0].duration == pytest.approx(2.2, rel=1e-14)
    assert solo[0].duration > solo[1].duration > solo[2].duration


def test_table2_phase_sync_stays_on_the_line():
    tr = plan_joints([0.0] * 3, P1, VL, AL, JL, S, sync="phase")
    assert tr.duration == pytest.approx(2.2, rel=1e-12)
    t = np.linspace(0.0, tr.duration, 20001)
    q = tr.evaluate(t)[0]
    assert np.max(segment_distance(q)) <= 1e-9  # [m], issue 2
    assert np.array_equal(q[-1], P1)


def test_table2_time_sync_leaves_the_line_by_about_42_mm():
    tr = plan_joints([0.0] * 3, P1, VL, AL, JL, S, sync="time")
    assert tr.duration == pytest.approx(2.2, rel=1e-14)
    t = np.linspace(0.0, tr.duration, 20001)
    q = tr.evaluate(t)[0]
    dev = np.max(segment_distance(q))
    # The deviation derived independently of plan_joints' synchronisation: each axis planned
    # alone (plan_axis, time-optimal duration T_k), then stretched in time to the common
    # duration T = max T_k, q_k(t) = profile_k(t / lam_k) with lam_k = T / T_k (ERRATA: the
    # optimal profile under (v/lam, a/lam^2, j/lam^3, s/lam^4) is the original stretched by
    # lam, exactly). Distance from the segment 0 -> P1 computed here (segment_distance).
    solo = [plan_axis(0.0, P1[k], VL[k], AL[k], JL[k], S) for k in range(3)]
    T = max(p.duration for p in solo)
    assert tr.duration == pytest.approx(T, rel=1e-14)
    q_ref = np.column_stack([p.evaluate(t * (p.duration / T))[0] for p in solo])
    assert np.max(np.abs(q - q_ref)) <= 1e-9  # [m], the planner is this stretch
    dev_ref = np.max(segment_distance(q_ref))
    assert abs(dev - dev_ref) <= 1e-9  # [m]
    # the stretched axes do leave the line (phase sync stays on it to 1e-9 m, above) ...
    assert dev_ref > 1e-3
    # ... by "about 42 mm (s = 400)", the ERRATA figure; a loose sanity band around it
    assert 0.03 <= dev_ref <= 0.06
    # Section 2.3: the synchronised y and z axes run below their original peaks
    for k in (1, 2):
        assert all(x < y for x, y in zip(tr.axes[k].peaks[:3], solo[k].peaks[:3], strict=True))
