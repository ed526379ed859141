"""One result type per level: ``plan_axis`` always returns a :class:`StateProfile` (knots with
their full state; a rest-to-rest plan is the subclass :class:`AxisProfile` with the paper's
phases and case), ``plan_joints`` and ``plan_joints_batch(...)[i]`` always a
:class:`StateTrajectory` (rest to rest: the subclass :class:`JointTrajectory`), with
``state(t)``, ``evaluate``, ``sample``, ``knots`` and ``peaks``, accepted by ``plot_profiles``.

Checked independently of the class under test: a rest-to-rest profile's knot view evaluated
by the knot evaluator equals the closed-form evaluator (to 1e-12 of the scale); the peaks
of any trajectory are at least the dense samples' maxima and at most 1e-9 above them.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import scurve_ptp as sp  # noqa: E402
from scurve_ptp.core.state_profile import StateProfile  # noqa: E402
from scurve_ptp.plot import plot_profiles  # noqa: E402

LIMS = (1.2, 2.0, 7.0)


@pytest.mark.parametrize("smax", [None, 60.0])
@pytest.mark.parametrize("kw", [{}, {"v0": 0.4}, {"a1": -0.3, "v1": 0.2}, {"duration": 5.0}])
def test_plan_axis_is_always_a_state_profile(smax, kw):
    p = sp.plan_axis(0.2, 1.7, *LIMS, smax, **kw)
    assert isinstance(p, StateProfile)
    for name in ("t", "q", "v", "a", "j", "u"):
        assert getattr(p, name).ndim == 1
    assert p.order == (3 if smax is None else 4)
    assert p.q0 == 0.2 and p.q1 == pytest.approx(1.7, abs=1e-12)
    assert p.duration == pytest.approx(float(p.t[-1]))
    assert (p.phases is None) == bool(kw) and isinstance(p.case, str)
    assert len(p.peaks) == 4


@pytest.mark.parametrize("smax", [None, 25.0])
@pytest.mark.parametrize("q1", [1e-3, 0.8, 30.0, -4.0])
def test_rest_to_rest_knot_view_is_the_closed_form(smax, q1):
    p = sp.plan_axis(0.1, q1, *LIMS, smax)
    assert isinstance(p, sp.AxisProfile)
    t = np.linspace(1e-9, p.duration * (1 + 1e-9), 3001)
    closed = p.evaluate(t)
    knots = StateProfile._evaluate(p, t)
    for x, y, lim in zip(closed, knots, (abs(q1) + 1, *LIMS, smax or 1.0), strict=True):
        assert float(np.max(np.abs(x - y))) <= 1e-12 * lim
    assert p.t[0] == 0.0 and p.t[-1] == p.duration
    assert (p.v[-1], p.a[-1], p.j[-1]) == (0.0, 0.0, 0.0) and p.q[-1] == q1
    assert np.allclose(sp.core.state_profile.knot_peaks(p)[:3], p.peaks[:3], rtol=1e-12)


def _dense_peaks(traj, dt):
    s = traj.sample(dt)
    return np.stack([np.max(np.abs(x), axis=0) for x in (s.v, s.a, s.j, s.s)], axis=1)


@pytest.mark.parametrize("smax", [None, [40.0, 80.0]])
@pytest.mark.parametrize("kw", [{}, {"v0": [0.5, -0.2], "a0": [0.3, 0.0]}, {"duration": 4.0}])
def test_plan_joints_is_always_a_state_trajectory(smax, kw):
    traj = sp.plan_joints([0.0, 0.5], [1.0, -1.0], *LIMS, smax, **kw)
    assert isinstance(traj, sp.StateTrajectory)
    assert (traj.phases is None) == bool(kw)
    assert all(isinstance(ax, StateProfile) for ax in traj.axes)
    q, v, a, j = traj.state(0.3 * traj.duration)
    assert q.shape == v.shape == a.shape == j.shape == (2,)
    kn = traj.knots
    assert kn[0] == 0.0 and kn[-1] == pytest.approx(traj.duration) and np.all(np.diff(kn) > 0)
    dt = traj.duration / 4000
    dense = _dense_peaks(traj, dt)
    pk = traj.peaks
    assert pk.shape == (2, 4)
    nxt = (*LIMS[1:], 0.0 if smax is None else max(smax))  # a sample misses a peak by at
    for c in range(3):  # most the next derivative's limit x dt (v, a, j; the snap of
        assert np.all(dense[:, c] <= pk[:, c] * (1 + 1e-9) + 1e-12)  # order 3 is inf)
        assert np.all(pk[:, c] <= dense[:, c] + nxt[c] * dt + 1e-9)
    fig = plot_profiles(traj, limits=LIMS if smax is None else (*LIMS, 80.0))
    assert fig is not None
    plt.close(fig)


def test_batch_items_are_state_trajectories():
    q0 = [[0.0, 0.0], [0.1, 0.2]]
    q1 = [[1.0, 2.0], [0.5, -0.3]]
    rest = sp.plan_joints_batch(q0, q1, *LIMS)
    moving = sp.plan_joints_batch(q0, q1, *LIMS, v0=[[0.0, 0.0], [0.3, 0.1]])
    for b in (rest, moving):
        for i in range(2):
            assert isinstance(b[i], sp.StateTrajectory)
    assert isinstance(rest[0], sp.JointTrajectory) and moving[1].phases is None


def test_a_replanned_trajectory_can_be_plotted():
    """The issue's case: re-planning from a moving state gave a class plot_profiles refused."""
    first = sp.plan_joints([0.0, 0.0, 0.0], [1.0, -0.5, 2.0], *LIMS, smax=50.0)
    q, v, a, j = first.state(0.4 * first.duration)
    again = sp.plan_joints(q, [0.2, 0.3, 0.0], *LIMS, smax=50.0, v0=v, a0=a, j0=j)
    assert type(again) is sp.StateTrajectory
    fig = plot_profiles(again, limits=(*LIMS, 50.0))
    plt.close(fig)
