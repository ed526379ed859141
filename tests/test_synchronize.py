"""The one time sync (``core/synchronize.py``) and its axis-solver contract.

* the closed-form rest-to-rest profile, 3rd order and 4th order all satisfy the contract;
* over closed-form solvers the time sync is the paper's λ stretch that ``plan_joints`` returns
  (bit for bit);
* the algorithm on synthetic solvers with known answers: blocked intervals skipped, an
  unsolved axis whose quick profile misses and whose minimum is larger raising the duration,
  a solved axis that misses falling back to the candidate search, and that search's cap (a
  typed error after ``max_candidates`` durations, each axis asked at most once per
  candidate).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst

import scurve_ptp as sp
from scurve_ptp.core import synchronize as sy
from scurve_ptp.core.axis import RestToRestSolver
from scurve_ptp.core.order3 import Axis3
from scurve_ptp.core.order4 import Axis4


def test_every_solver_satisfies_the_contract():
    solvers = [RestToRestSolver(0.0, 1.0, 1.0, 2.0, 5.0),
               RestToRestSolver(0.0, 1.0, 1.0, 2.0, 5.0, 40.0),
               Axis3(0.0, 0.3, 0.1, 1.0, 0.0, 0.0, 1.0, 2.0, 5.0, solve=False),
               Axis4(0.0, 0.3, 0.1, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 5.0, 40.0, solve=False)]
    for s in solvers:
        assert isinstance(s, sy.AxisSolver)
        lb = s.lower_bound()
        t = s.minimum()
        assert s.solved and lb <= t * (1 + 1e-12)
        p = s.at(1.5 * t)
        assert abs(p.duration - 1.5 * t) <= 1e-9 * t
        assert s.at(0.5 * t) is None
        assert t in s.reach_points() or isinstance(s, Axis4)
        assert all(lo < hi for lo, hi in s.blocked())


_limits = hst.floats(0.2, 20.0)


@settings(max_examples=60, deadline=None)
@given(hst.lists(hst.tuples(hst.floats(-3, 3), hst.floats(-3, 3), _limits, _limits, _limits,
                            _limits), min_size=1, max_size=6),
       hst.booleans())
def test_closed_form_time_sync_is_plan_joints(joints, order4):
    cols = [list(c) for c in zip(*joints, strict=True)]
    smax = cols[5] if order4 else None
    traj = sp.plan_joints(cols[0], cols[1], cols[2], cols[3], cols[4], smax=smax)
    solvers = [RestToRestSolver(q0, q1, v, a, j, s if order4 else None)
               for q0, q1, v, a, j, s in joints]
    T, profs = sy.time_sync(solvers)
    assert T == traj.duration
    assert np.array_equal(np.array([p.phases for p in profs]), traj.phases)
    assert np.array_equal(np.array([p.peaks for p in profs]), traj.peaks)


class _Fake:
    """A solver with a given minimum, blocked intervals and quick profiles (durations only)."""

    def __init__(self, t_min, blocked=(), quick=None, gaps=(), lb=None):
        self.t_min, self._blocked, self._quick, self._gaps = t_min, list(blocked), quick, gaps
        self._lb = t_min if lb is None else lb
        self.solved = False
        self.asked = 0

    def minimum(self):
        self.solved = True
        return self.t_min

    def lower_bound(self):
        return self._lb

    estimate = order_key = lower_bound

    def blocked(self):
        return self._blocked

    def at(self, T):
        self.asked += 1
        if T < self.t_min or any(lo < T < hi for lo, hi in self._blocked + list(self._gaps)):
            return None
        return ("profile", T)

    def can_matter(self, T):
        return self._lb > T

    def quick_at(self, T):
        return None if self._quick is None or T < self._quick else ("quick", T)

    def reach_points(self):
        return [self.t_min] + [hi for _, hi in self._blocked + list(self._gaps)]


def test_time_sync_skips_blocked_intervals():
    a = _Fake(2.0)
    b = _Fake(1.0, blocked=[(1.5, 3.0)], lb=2.5)  # solved (its bound is above 2): blocks 2
    c = _Fake(0.5, quick=0.0, lb=0.1)  # never solved: its quick profile serves
    T, profs = sy.time_sync([a, b, c])
    assert T == 3.0 and profs == [("profile", 3.0)] * 2 + [("quick", 3.0)]
    assert not c.solved


def test_time_sync_grows_to_an_unsolved_minimum():
    a = _Fake(2.0)
    b = _Fake(4.0, lb=1.0)  # its bound says it cannot matter, its quick profile misses
    T, profs = sy.time_sync([a, b])
    assert T == 4.0 and profs == [("profile", 4.0), ("profile", 4.0)]


def test_a_gap_falls_back_to_the_candidate_search():
    a = _Fake(2.0)
    b = _Fake(2.0, gaps=[(1.9, 2.5)])  # misses 2.0 without a listed interval
    T, profs = sy.time_sync([a, b])
    assert T == 2.5 and profs == [("profile", 2.5)] * 2


def test_candidate_search_is_capped():
    gaps = [(2.0 + k - 0.1, 2.0 + k + 0.5) for k in range(400)]
    a = _Fake(2.0)
    b = _Fake(2.0, gaps=gaps)  # reach points 2.5, 3.5, ... each inside the next gap
    b.reach_points = lambda: [2.0 + k + 0.4 for k in range(400)]
    with pytest.raises(sp.InvalidInputError, match="among 16 candidates"):
        sy.candidate_search([a, b], max_candidates=16)
    assert b.asked <= 16 and a.asked <= 16


def test_earliest_outside():
    assert sy.earliest_outside(1.0, [[], []], [1.0, 0.5]) == 1.0
    assert sy.earliest_outside(1.0, [[(0.8, 2.0)], [(1.9, 3.0)]], [1.0, 0.5]) == 3.0
    assert sy.earliest_outside(2.0, [[(0.8, 2.0)]], [1.0]) == 2.0
