"""Work caps of the 4th-order searches (issue 17, "Bounded time"): each cap is hit on a
constructed input and the result is still right (a miss, never a wrong root), and the slow
6-joint re-plan of a blend (UR5 limits, once 3.8-7 s) ends with a valid profile, checked
here independently of the planner: dense samples inside the limits, the states at both ends,
and q, v, a, j consistent with each other (trapezoid integration of the samples)."""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pytest

import scurve_ptp as sp
from scurve_ptp.core.order3 import illinois
from scurve_ptp.core.order4.step2 import CURVE_CALL_EVALS, CURVE_ROOT_EVALS, curve_at


def test_illinois_stops_at_its_cap():
    calls = []

    def jump(x):  # a step at x = 1/3: no root, the bracket shrinks to one ulp without a cap
        calls.append(x)
        return -1.0 if x < 1.0 / 3.0 else 1.0

    x = illinois(jump, 0.0, 1.0, -1.0, 1.0, 1e-15, 10)
    assert len(calls) == 10
    assert 0.0 <= x <= 1.0
    calls.clear()
    illinois(jump, 0.0, 1.0, -1.0, 1.0, 1e-15)
    assert len(calls) > 3 * CURVE_ROOT_EVALS // 2  # what the cap saves


def test_curve_search_on_a_jump_is_capped_and_misses():
    """A duration curve with a jump over T: at most CURVE_ROOT_EVALS evaluations (no finer
    grid: none fails, the jump stays), and None rather than a point of another duration."""
    calls = []

    def f(x):
        calls.append(x)
        return (1.0 + x + (1.0 if x > 0.37 else 0.0), ("c", x))

    grid = [(x, f(x)[0]) for x in np.linspace(0.0, 1.0, 5).tolist()]
    calls.clear()
    assert curve_at(f, grid, 1.9) is None
    assert CURVE_ROOT_EVALS <= len(calls) <= CURVE_ROOT_EVALS + 1  # the cap was hit


def test_curve_search_finds_a_smooth_root_well_inside_the_cap():
    calls = []

    def f(x):
        calls.append(x)
        return (1.0 + x * x * x + 0.1 * math.sin(3 * x), ("c", x))

    grid = [(x, f(x)[0]) for x in np.linspace(0.0, 2.0, 5).tolist()]
    calls.clear()
    r = curve_at(f, grid, 3.0)
    assert r is not None and abs(r[0] - 3.0) <= 1e-12 * 3.0
    assert len(calls) < CURVE_ROOT_EVALS // 2


def test_curve_search_refines_where_the_construction_fails():
    """Where the construction fails inside the bracket (no jump known), the finer grid still
    runs and finds the root beside the failing stretch."""
    def f(x):
        if 0.45 < x < 0.55:
            return None
        return (x, ("c", x))

    grid = [(0.0, 0.0), (1.0, 1.0)]
    r = curve_at(f, grid, 0.6)
    assert r is not None and abs(r[0] - 0.6) <= 1e-12


# /work/core_slow_repro.txt: a blend inside a program, UR5 limits (also benchmarks/slow4.py)
BLEND = json.loads((pathlib.Path(__file__).parent / "data" / "slow4_blend.json").read_text())


@pytest.fixture(scope="module")
def blend():
    return sp.plan_joints(**BLEND)


def test_slow_blend_replan_is_valid(blend):
    tr, kw = blend, BLEND
    T = tr.duration
    assert math.isfinite(T) and T > 0.0
    t = np.unique(np.concatenate([np.linspace(0.0, T, 20001), tr.knots]))
    q, v, a, j, s = tr.evaluate(t)
    for name, x in (("vmax", v), ("amax", a), ("jmax", j), ("smax", s)):
        lim = np.array(kw[name])
        assert np.all(np.abs(x) <= lim * (1 + 1e-9)), name
    q0, v0, a0, j0 = tr.state(0.0)
    np.testing.assert_allclose(q0, kw["q0"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(v0, kw["v0"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(a0, kw["a0"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(j0, kw["j0"], rtol=0, atol=1e-12)
    # the end: each joint's own last polynomial evaluated just before T, then at T
    q1, v1, a1, j1 = tr.state(np.nextafter(T, 0.0))
    np.testing.assert_allclose(q1, kw["q1"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(v1, kw["v1"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(a1, kw["a1"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(j1, 0.0, rtol=0, atol=1e-4)
    # consistency of the samples: each derivative integrates (trapezoid) to the next lower
    dt = np.diff(t)[:, None]
    for lo, hi, sc in ((q, v, 1e-9), (v, a, 1e-8), (a, j, 1e-6)):
        trap = np.concatenate([lo[:1], lo[:1] + np.cumsum(0.5 * (hi[1:] + hi[:-1]) * dt, axis=0)])
        assert np.max(np.abs(trap - lo)) <= sc


def test_a_jump_found_once_is_not_searched_again():
    """The candidate search asks one axis for many durations inside the same jump of a
    curve: the jump recorded by the first search (``jumps``) ends the later ones at once; a
    duration outside it is still found, and where no jump is recorded all is as before."""
    calls = []

    def f(x):
        calls.append(x)
        return (1.0 + x + (1.0 if x > 0.37 else 0.0), ("c", x))

    grid = [(x, f(x)[0]) for x in np.linspace(0.0, 1.0, 5).tolist()]
    jumps = {}
    assert curve_at(f, grid, 1.9, jumps=jumps) is None
    (lo, hi), = jumps.values()
    assert lo < 1.37 + 1e-9 and hi > 2.37 - 1e-9 and lo <= 1.9 <= hi
    calls.clear()
    for T in (1.5, 1.9, 2.3):
        assert curve_at(f, grid, T, jumps=jumps) is None
    assert not calls
    r = curve_at(f, grid, 2.6, jumps=jumps)  # beyond the jump: found as without the record
    assert r is not None and abs(r[0] - 2.6) <= 1e-12 * 2.6
    assert curve_at(f, grid, 1.2, jumps=jumps)[0] == pytest.approx(1.2, rel=1e-12)


def test_one_curve_search_has_a_total_cap():
    """A curve that fails in stretches around many jumps over T: the finer grids (two levels,
    a search in every bracket) would take far more; one search stops at CURVE_CALL_EVALS
    and misses (None), as it would have without the cap."""
    def square(x):
        if abs(math.sin(331.0 * x)) < 0.05:  # the construction fails around each jump
            return None
        return (1.0 + 0.5 * math.copysign(1.0, math.sin(331.0 * x)), ("c", x))

    calls = []

    def f(x):
        calls.append(x)
        return square(x)

    grid = [(x, None if (r := square(x)) is None else r[0])
            for x in np.linspace(0.001, 1.0, 21).tolist()]
    assert curve_at(f, grid, 1.0, budget=[10**9]) is None
    uncapped = len(calls)
    assert uncapped > 2 * CURVE_CALL_EVALS
    calls.clear()
    assert curve_at(f, grid, 1.0) is None
    assert CURVE_CALL_EVALS <= len(calls) <= CURVE_CALL_EVALS + 1
