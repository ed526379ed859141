"""The shortcuts of the fast 3rd-order state-to-state solver (``core/state3.py``) change no
result: the skipped plateau-free families would have had no valid candidate, the Newton
root of the cruise family is the grid search's root, and every search is bounded."""

from __future__ import annotations

import math
import random

import pytest

from scurve_ptp import InvalidInputError
from scurve_ptp.core import state3 as st3


def _random_problem(rnd, pd_scale=1.5):
    vmax = 10 ** rnd.uniform(-1, 1)
    amax = 10 ** rnd.uniform(-1, 1.5)
    jmax = 10 ** rnd.uniform(0, 3)
    v0 = rnd.uniform(-1, 1) * vmax
    a0 = rnd.uniform(-1, 1) * amax
    vf = rnd.uniform(-1, 1) * vmax if rnd.random() < 0.8 else 0.0
    af = rnd.uniform(-1, 1) * amax if rnd.random() < 0.8 else 0.0
    try:
        st3.check_target(vf, af, vmax, amax, jmax)
    except InvalidInputError:
        return None
    scale = vmax * (4 * amax / jmax + 2 * vmax / amax)
    pd = rnd.uniform(-pd_scale, pd_scale) * scale * rnd.choice([0.1, 0.5, 1.0])
    return pd, v0, a0, vf, af, vmax, amax, jmax


def _key(cands):
    return [(c.t, c.lim, c.dirn) for c in cands]


def test_skipped_families_have_no_candidate():
    rnd = random.Random(2026)
    n = skipped = 0
    while n < 3000:
        args = _random_problem(rnd)
        if args is None:
            continue
        n += 1
        fast = st3._Problem(*args)
        full = st3._Problem(*args)
        full.no_cruise_possible = lambda up: (True, True, True, True)
        assert _key(fast.solve()) == _key(full.solve())
        skipped += not all(fast.no_cruise_possible(True) + fast.no_cruise_possible(False))
    assert skipped > n // 4  # the bound does skip work


def test_no_cruise_bound_holds_for_every_candidate():
    """A structure the bound rules out never has a valid candidate (all of them enumerated)."""
    rnd = random.Random(7)
    k_of = {0: 0, st3._ACC0: 1, st3._ACC1: 2, st3._ACC0 | st3._ACC1: 3}
    found = 0
    for _ in range(3000):
        args = _random_problem(rnd, 1.2)
        if args is None:
            continue
        pr = st3._Problem(*args)
        for up in (True, False):
            pr.cands = []
            pr.fam_none_acc(up)
            pr.fam_acc0acc1(up)
            ok = pr.no_cruise_possible(up)
            for c in pr.cands:
                found += 1
                assert ok[k_of[c.lim]], (args, up, c.lim)
    assert found > 100


def test_cruise_derivative():
    rnd = random.Random(3)
    for _ in range(500):
        vm = 3.0
        am = 10 ** rnd.uniform(-0.5, 1.5)
        jm = 10 ** rnd.uniform(0.5, 3)
        pr = st3._Problem(rnd.uniform(-5, 5), rnd.uniform(-1, 1) * vm, rnd.uniform(-1, 1) * am,
                          rnd.uniform(-1, 1) * vm, rnd.uniform(-1, 1) * am, vm, am, jm)
        T, x, h = rnd.uniform(0.1, 5), rnd.uniform(-vm, vm), 1e-6
        _, dd = st3._cruise_D(pr, x, T)
        fd = (st3._cruise_D(pr, x + h, T)[0] - st3._cruise_D(pr, x - h, T)[0]) / (2 * h)
        assert abs(fd - dd) <= 1e-5 * (1 + abs(dd))


def test_cruise_newton_matches_grid():
    """The Newton root of the cruise family gives the grid search's profile (the valid root
    is unique), with a bounded number of evaluations."""
    rnd = random.Random(11)
    calls = [0]
    orig = st3._cruise_D

    def counted(*a):
        calls[0] += 1
        return orig(*a)

    compared = 0
    for _ in range(400):
        args = _random_problem(rnd, 3.0)
        if args is None:
            continue
        pd, v0, a0, vf, af, vmax, amax, jmax = args
        try:
            ax = st3.Axis3(0.0, v0, a0, pd, vf, af, vmax, amax, jmax)
        except InvalidInputError:
            continue
        T = ax.block.blocked[-1].right if ax.block.blocked else ax.block.t_min
        T = T * rnd.uniform(1.01, 3.0) - ax.tb
        calls[0] = 0
        st3._cruise_D = counted
        try:
            fast = st3._cruise_fast(ax.prob, T)
        finally:
            st3._cruise_D = orig
        assert calls[0] <= 3 + 2 * st3.NEWTON_MAX_ITER + 2 * st3.BISECT_MAX_ITER
        grid = st3._cruise_solve_grid(ax.prob, T, st3._GRID_FINE)
        if fast is None or grid is None:
            continue
        compared += 1
        for (d1, j1), (d2, j2) in zip(fast, grid, strict=True):
            assert j1 == j2
            assert abs(d1 - d2) <= 1e-9 * max(1.0, T)
    assert compared > 100


def test_tent_area():
    rnd = random.Random(5)
    for _ in range(300):
        v0, v1 = rnd.uniform(-3, 3), rnd.uniform(-3, 3)
        a, b = 10 ** rnd.uniform(-1, 1), 10 ** rnd.uniform(-1, 1)
        vc, T = rnd.uniform(0.01, 3.5), rnd.uniform(0.0, 4.0)
        v0 = min(v0, vc)
        n = 4000
        num = 0.0
        for i in range(n):
            t = (i + 0.5) * T / n
            num += max(0.0, min(vc, v0 + a * t, v1 + b * (T - t))) * T / n
        assert st3._tent(v0, a, v1, b, vc, T) == pytest.approx(num, abs=1e-5 * (1 + vc * T))
    assert math.isfinite(st3._tent(0.0, 1.0, 0.0, 1.0, 1.0, 0.0))
