"""The shortcuts of the fast 3rd-order state-to-state solver (``core/order3/``) change no
result: the skipped plateau-free families would have had no valid candidate (the
displacement bound and the root window), the Newton root of the cruise family is the grid
search's root, and every search is bounded."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from scurve_ptp import InvalidInputError
from scurve_ptp.core import order3 as o3


def _random_problem(rnd, pd_scale=1.5):
    vmax = 10 ** rnd.uniform(-1, 1)
    amax = 10 ** rnd.uniform(-1, 1.5)
    jmax = 10 ** rnd.uniform(0, 3)
    v0 = rnd.uniform(-1, 1) * vmax
    a0 = rnd.uniform(-1, 1) * amax
    vf = rnd.uniform(-1, 1) * vmax if rnd.random() < 0.8 else 0.0
    af = rnd.uniform(-1, 1) * amax if rnd.random() < 0.8 else 0.0
    try:
        o3.check_target(vf, af, vmax, amax, jmax)
    except InvalidInputError:
        return None
    scale = vmax * (4 * amax / jmax + 2 * vmax / amax)
    pd = rnd.uniform(-pd_scale, pd_scale) * scale * rnd.choice([0.1, 0.5, 1.0])
    return pd, v0, a0, vf, af, vmax, amax, jmax


def _problems(rnd, scales=(0.01, 0.3, 1.5, 4.0)):
    """Valid random problems without end, their displacement scale drawn from ``scales``."""
    while True:
        args = _random_problem(rnd, rnd.choice(scales))
        if args is not None:
            yield args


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
        fast = o3.step1.Problem(*args)
        full = o3.step1.Problem(*args)
        full.no_cruise_pair = lambda dirs=(True, False): tuple((True,) * 4 for _ in dirs)
        full.root_window = lambda up: None
        assert _key(fast.solve()) == _key(full.solve())
        skipped += not all(fast.no_cruise_possible(True) + fast.no_cruise_possible(False))
    assert skipped > n // 4  # the bound does skip work


def test_no_cruise_bound_holds_for_every_candidate():
    """A structure the bound rules out never has a valid candidate (all of them enumerated)."""
    rnd = random.Random(7)
    pc = o3.profile_check
    k_of = {0: 0, pc.ACC0: 1, pc.ACC1: 2, pc.ACC0 | pc.ACC1: 3}
    found = 0
    for _ in range(3000):
        args = _random_problem(rnd, 1.2)
        if args is None:
            continue
        pr = o3.step1.Problem(*args)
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
        pr = o3.step1.Problem(rnd.uniform(-5, 5), rnd.uniform(-1, 1) * vm, rnd.uniform(-1, 1) * am,
                          rnd.uniform(-1, 1) * vm, rnd.uniform(-1, 1) * am, vm, am, jm)
        T, x, h = rnd.uniform(0.1, 5), rnd.uniform(-vm, vm), 1e-6
        _, dd = o3.cruise.cruise_D(pr, x, T)
        fd = (o3.cruise.cruise_D(pr, x + h, T)[0] - o3.cruise.cruise_D(pr, x - h, T)[0]) / (2 * h)
        assert abs(fd - dd) <= 1e-5 * (1 + abs(dd))


def test_cruise_newton_matches_grid():
    """The Newton root of the cruise family gives the grid search's profile (the valid root
    is unique), with a bounded number of evaluations."""
    rnd = random.Random(11)
    calls = [0]
    orig = o3.cruise.cruise_D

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
            ax = o3.Axis3(0.0, v0, a0, pd, vf, af, vmax, amax, jmax)
        except InvalidInputError:
            continue
        T = ax.block.blocked[-1].right if ax.block.blocked else ax.block.t_min
        T = T * rnd.uniform(1.01, 3.0) - ax.tb
        calls[0] = 0
        o3.cruise.cruise_D = counted
        try:
            fast = o3.cruise.cruise_fast(ax.prob, T)
        finally:
            o3.cruise.cruise_D = orig
        assert calls[0] <= 3 + 2 * o3.NEWTON_MAX_ITER + 2 * o3.BISECT_MAX_ITER
        grid = o3.cruise.cruise_solve_grid(ax.prob, T, o3.cruise.GRID_FINE)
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
        assert o3.step1.tent(v0, a, v1, b, vc, T) == pytest.approx(num, abs=1e-5 * (1 + vc * T))
    assert math.isfinite(o3.step1.tent(0.0, 1.0, 0.0, 1.0, 1.0, 0.0))


def _family_durations(kind, pr, up, t):
    """The 7 durations of the plateau-free family ``kind`` at parameter t (as fam_none_acc
    builds them) and its signed jerk."""
    v0, a0, vf, af = pr.v0, pr.a0, pr.vf, pr.af
    J, aM, am = (pr.jmax, pr.amax, -pr.adn) if up else (-pr.jmax, -pr.adn, pr.amax)
    if kind == "NONE":
        h0 = ((a0 * a0 - af * af) / (2 * J) + vf - v0) / (2 * J * t)
        return (h0 + t / 2 - a0 / J, 0.0, t, 0.0, 0.0, 0.0, -h0 + t / 2 + af / J), J
    if kind == "ACC0":
        t1 = 0.5 * (-4 * J * aM * t + 2 * J * (J * t * t - v0 + vf) + a0 * a0 - af * af) / (
            J * aM)
        return ((aM - a0) / J, t1, t, 0.0, 0.0, 0.0, (af - aM) / J + t), J
    t5 = (-J * (J * t * t + 2 * a0 * t + v0 - vf) - 0.5 * a0 * a0 - 0.5 * af * af + am * am) / (
        J * am)
    return (t, 0.0, (a0 - am) / J + t, 0.0, 0.0, t5, (af - am) / J), J


def _family_poly(kind, pr, up):
    J, aM, am = (pr.jmax, pr.amax, -pr.adn) if up else (-pr.jmax, -pr.adn, pr.amax)
    args = (pr.pd, pr.v0, pr.a0, pr.vf, pr.af, J)
    if kind == "NONE":
        return o3.polynomials.poly_none(*args), 48 * J**3, J
    if kind == "ACC0":
        return o3.polynomials.poly_acc0(*args, aM), 24 * J**2 * aM, J
    return o3.polynomials.poly_acc1(*args, am), 24 * J**2 * am, J


def test_plateau_free_quartic_is_the_position_error():
    """What the root window rests on: on each plateau-free family (final v and a met by
    construction) the quartic is K (P(t) - pd), K = 48 J^3 t (NONE), 24 J^2 aM (ACC0),
    24 J^2 am (ACC1), P the final position."""
    rnd = random.Random(17)
    n = 0
    while n < 1500:
        args = _random_problem(rnd)
        if args is None:
            continue
        pr = o3.step1.Problem(*args)
        up = rnd.random() < 0.5
        kind = rnd.choice(["NONE", "ACC0", "ACC1"])
        c, k, J = _family_poly(kind, pr, up)
        t = rnd.uniform(0.01, 3.0) * pr.amax / pr.jmax
        ts, _ = _family_durations(kind, pr, up, t)
        p, v, a = 0.0, pr.v0, pr.a0
        for d, jk in zip(ts, (J, 0.0, -J, 0.0, -J, 0.0, J), strict=True):
            p, v, a = o3.integ3(d, p, v, a, jk)
        f = o3.roots.horner(c, t)
        mag = sum(abs(ci) * t ** (4 - i) for i, ci in enumerate(c))
        kt = k * t if kind == "NONE" else k
        assert abs(f - kt * (p - pr.pd)) <= 1e-9 * mag, (kind, args, up, t)
        n += 1


def _asymmetric_problem(rnd):
    """A random problem, sometimes with the lowered asymmetric limits of step 2's
    families (vdn, adn) and boundary accelerations at a limit."""
    args = _random_problem(rnd, rnd.choice([0.3, 1.5, 4.0]))
    if args is None:
        return None
    pd, v0, a0, vf, af, vmax, amax, jmax = args
    vdn, adn = vmax, amax
    if rnd.random() < 0.3:
        vdn, adn = vmax * rnd.uniform(0.3, 1.0), amax * rnd.uniform(0.3, 1.0)
        if not (-vdn <= vf <= vmax and -adn <= af <= amax and -vdn <= v0 and -adn <= a0):
            return None
    if rnd.random() < 0.1:
        a0 = rnd.choice([amax, -adn])
    if rnd.random() < 0.1:
        af = rnd.choice([amax, -adn])
    return pd, v0, a0, vf, af, vmax, amax, jmax, vdn, adn


def test_root_window_never_hides_a_candidate():
    """Every valid NONE / ACC0 / ACC1 candidate (all roots enumerated, nothing skipped)
    passes its root-window test, and the test does skip most of the fruitless quartics."""
    rnd = random.Random(23)
    s1 = o3.step1
    fn = {"NONE": s1.no_root_none, "ACC0": s1.no_root_acc0, "ACC1": s1.no_root_acc1}
    found = fruitless = skipped = 0
    n = 0
    while n < 4000:
        args = _asymmetric_problem(rnd)
        if args is None:
            continue
        n += 1
        pd, v0, a0, vf, af, vmax, amax, jmax, vdn, adn = args
        pr = o3.step1.Problem(pd, v0, a0, vf, af, vmax, amax, jmax, vdn=vdn, adn=adn)
        for up in (True, False):
            win = pr.root_window(up)
            J = pr.jmax if up else -pr.jmax
            h = (a0 * a0 - af * af) / (2 * J) + vf - v0
            for i, kind in enumerate(("NONE", "ACC0", "ACC1")):
                pr.cands = []
                allow = [False] * 3
                allow[i] = True
                pr.root_window = lambda up: None
                pr.fam_none_acc(up, tuple(allow))
                del pr.root_window
                if win is None:
                    continue
                c = _family_poly(kind, pr, up)[0]
                no_root = fn[kind](c, h if up else -h, win) if kind == "NONE" else \
                    fn[kind](c, win)
                if pr.cands:
                    found += 1
                    assert not no_root, (args, up, kind)
                else:
                    fruitless += 1
                    skipped += no_root
    assert found > 300
    assert skipped > 0.6 * fruitless


def test_one_sign_beyond():
    """A quartic said to keep one sign beyond theta on an interval does (dense samples, no
    real root there); on random quartics and intervals it is often decided."""
    rnd = random.Random(29)
    said = 0
    for _ in range(3000):
        c = [rnd.uniform(-1, 1) * 10 ** rnd.uniform(-3, 3) for _ in range(5)]
        lo = rnd.uniform(-2, 2)
        hi = lo + 10 ** rnd.uniform(-3, 0.5)
        theta = 10 ** rnd.uniform(-6, 0) * max(map(abs, c))
        if not o3.step1.one_sign_beyond(c, lo, hi, theta):
            continue
        said += 1
        xs = [lo + (hi - lo) * i / 2000 for i in range(2001)]
        vals = [o3.roots.horner(c, x) for x in xs]
        assert all(v > theta for v in vals) or all(v < -theta for v in vals)
        for z in np.roots(c):
            assert not (abs(z.imag) <= 1e-9 * max(1.0, abs(z)) and lo <= z.real <= hi)
    assert said > 500


def test_duration_bound_holds_for_every_candidate():
    """No candidate of any family (the degenerate fall-backs too, all of them enumerated)
    is longer than Problem.duration_bound, and the bound is finite wherever the start
    state is inside the limits."""
    rnd = random.Random(31)
    n = cands = 0
    while n < 3000:
        args = _random_problem(rnd, rnd.choice([0.3, 1.5, 4.0]))
        if args is None:
            continue
        pd, v0, a0, vf, af, vmax, amax, jmax = args
        if rnd.random() < 0.2:  # boundary states at a limit: the fall-backs' ground
            a0, v0 = rnd.choice([amax, -amax, 0.0]), rnd.choice([vmax, -vmax, v0])
        pr = o3.step1.Problem(pd, v0, a0, vf, af, vmax, amax, jmax)
        bound = pr.duration_bound()
        if bound is None:
            continue
        n += 1
        pr.root_window = lambda up: None
        for up in (True, False):
            pr.fam_none_acc(up)
            pr.fam_acc0acc1(up)
            pr.fam_vel(up)
            pr.fam_fallbacks(up)
        pr.solve()
        for c in pr.cands:
            cands += 1
            assert c.dur <= bound * (1 + 1e-12) + 1e-15, (args, c.lim, c.dur, bound)
    assert cands > 3000


def test_time_sync_solves_only_what_matters():
    """The time sync of plan_joints_state (joints whose every candidate is shorter than a
    solved joint's minimum left unsolved) gives the duration of the sync over every joint's
    block, and step 2 of an unsolved joint the profile of a solved one."""
    from scurve_ptp.core import synchronize as sy

    rnd = random.Random(37)
    skipped = 0
    for _ in range(300):
        n = rnd.randint(1, 6)
        joints = []
        while len(joints) < n:
            args = _random_problem(rnd, rnd.choice([0.3, 1.5, 4.0]))
            if args is None:
                continue
            pd, v0, a0, vf, af, vmax, amax, jmax = args
            if rnd.random() < 0.2:  # a start beyond the limits: a brake, no bound
                v0 *= 1.5
            joints.append((0.1, v0, a0, 0.1 + pd, vf, af, vmax, amax, jmax))
        try:
            full = [o3.Axis3(*j) for j in joints]
        except InvalidInputError:
            continue
        lazy = [o3.Axis3(*j, solve=False) for j in joints]
        mins = [ax.minimum() for ax in full]
        T = sy.earliest_outside(max(mins), [ax.blocked() for ax in full], mins)
        assert sy.time_sync(lazy)[0] == T
        for a, b in zip(full, lazy, strict=True):
            skipped += b.block is None
            try:
                pa = o3.plan_duration3(a, T)
            except InvalidInputError as e:
                with pytest.raises(InvalidInputError) as info:
                    o3.plan_duration3(b, T)
                assert str(info.value) == str(e)
                continue
            pb = o3.plan_duration3(b, T)
            for x, y in zip((pa.t, pa.q, pa.v, pa.a, pa.u), (pb.t, pb.q, pb.v, pb.a, pb.u),
                            strict=True):
                assert np.array_equal(x, y)
            assert pa.kind == pb.kind
    assert skipped > 200


def test_cruise_bound_fast_covers_the_enumerated_one():
    """The cruise structures' duration bound from the family-A displacement error is never
    below the one enumerating fam_vel's halves (and the fall-backs'), also where a start
    state sits on a switching point (the first jerk's sign, the hold's existence)."""
    rnd = random.Random(41)
    n = 0
    for args in _problems(rnd):
        if n == 20000:
            break
        pd, v0, a0, vf, af, vmax, amax, jmax = args
        u = rnd.random()
        if u < 0.1:
            a0 = rnd.choice([amax, -amax, 0.0])
        elif u < 0.2:
            v0 = rnd.choice([vmax, -vmax, 0.0])
        elif u < 0.3:
            vf, af = rnd.choice([vmax, -vmax, 0.0]), 0.0
        elif u < 0.4:  # zeroing a0 ends at vmax: the first jerk's sign switches here
            a0 = rnd.uniform(0.0, 1.0) * amax
            v0 = vmax - a0 * a0 / (2 * jmax)
        elif u < 0.5:  # the half without a hold peaks at amax: the hold appears here
            a0 = rnd.uniform(-1.0, 1.0) * amax
            v0 = vmax - (amax * amax / jmax**2 - a0 * a0 / (2 * jmax**2)) * jmax
        pr = o3.step1.Problem(pd, v0, a0, vf, af, vmax, amax, jmax)
        if pr.duration_bound() is None:
            continue
        n += 1
        exact, fast = pr._cruise_bound(), pr._cruise_bound_fast()
        assert fast >= exact * (1 - 1e-12), (args, exact, fast)


def test_from_rows_is_the_keyword_profile():
    """StateProfile.from_rows (the solvers' constructor) makes the profile the keyword form
    makes: the same arrays, every one read-only."""
    from scurve_ptp.core.state_profile import StateProfile

    rnd = random.Random(43)
    for n in range(0, 10):
        rows = [rnd.uniform(-2, 2) for _ in range(5 * (n + 1))]
        rows[5 * (n + 1) - 1] = 0.0
        p = StateProfile.from_rows(list(rows), n, 3, min(n, 1), (1.0, 2.0, 3.0), "x", 1)
        m = n + 1
        tab = np.array(rows).reshape(5, m)
        ref = StateProfile(t=tab[0].copy(), q=tab[1].copy(), v=tab[2].copy(), a=tab[3].copy(),
                           j=tab[4].copy(), u=tab[4][:n].copy(), order=3, n_brake=min(n, 1),
                           limits=(1.0, 2.0, 3.0), kind="x", direction=1)
        for name in ("t", "q", "v", "a", "j", "u"):
            x, y = getattr(p, name), getattr(ref, name)
            assert x.dtype == y.dtype and np.array_equal(x, y) and not x.flags.writeable
            with pytest.raises(ValueError):
                x[...] = 0.0
        assert (p.order, p.n_brake, p.limits, p.kind, p.direction, p.duration) == (
            ref.order, ref.n_brake, ref.limits, ref.kind, ref.direction, ref.duration)


def test_state_inputs_is_the_validators():
    """The one-pass check of plan_joints' state inputs returns what the per-argument
    validators return, and None (so that they raise) for anything else."""
    from scurve_ptp import _validate as val

    rnd = random.Random(47)
    for _ in range(300):
        n = rnd.randint(1, 7)

        def vec(lo, hi, n=n):
            v = [rnd.uniform(lo, hi) for _ in range(n)]
            return tuple(v) if rnd.random() < 0.3 else v

        q0, q1 = vec(-3, 3), vec(-3, 3)
        lims = [vec(0.1, 5) if rnd.random() < 0.7 else rnd.uniform(0.1, 5) for _ in range(3)]
        bnd = [vec(-1, 1) if rnd.random() < 0.7 else rnd.choice([0, 0.0, rnd.uniform(-1, 1)])
               for _ in range(5)]
        got = val.state_inputs(q0, q1, lims, bnd)
        assert got is not None
        assert got[0] == val.position_vector("q0", q0)
        assert got[1] == val.position_vector("q1", q1, n)
        assert got[2] == [val.limit_vector("v", x, n) for x in lims]
        assert got[3] == [[float(x)] * n if not isinstance(x, list | tuple)
                          else val.position_vector("b", x, n) for x in bnd]
    ok = ([0.0, 1.0], [1.0, 2.0], [1.0, 1.0, 1.0], [0.0] * 5)
    bad = [([0.0, True], ok[1], ok[2], ok[3]), (ok[0], [1.0], ok[2], ok[3]),
           (ok[0], ok[1], [1.0, -1.0, 1.0], ok[3]), (ok[0], ok[1], [1.0, 1.0, 0.0], ok[3]),
           (ok[0], ok[1], [1.0, 1.0, math.inf], ok[3]), (ok[0], ok[1], ok[2], [math.nan] * 5),
           (ok[0], ok[1], ok[2], ["1", 0.0, 0.0, 0.0, 0.0]), (np.zeros(2), ok[1], ok[2], ok[3]),
           (ok[0], ok[1], ok[2], [[0.0, 0.0, 0.0], 0.0, 0.0, 0.0, 0.0]),
           (ok[0], ok[1], ok[2], [10**400, 0.0, 0.0, 0.0, 0.0]), ([], [], ok[2], ok[3])]
    assert val.state_inputs(*ok) is not None
    for args in bad:
        assert val.state_inputs(*args) is None, args


def test_coarse_cruise_bound():
    """The coarse bound that lets _cruise_bound_fast skip the direction against the move is
    above the cruise duration it stands for (T - D(vM, T) / vM), over random states."""
    n = 0
    for args in _problems(random.Random(53)):
        if n == 20000:
            break
        pr = o3.step1.Problem(*args)
        if pr.duration_bound() is None:
            continue
        n += 1
        for vM in (pr.vmax, -pr.vmax):
            u = -o3.cruise.cruise_D(pr, vM, 0.0)[0] / vM
            ub, mag = pr._coarse_cruise(vM)
            assert ub + 1e-12 * mag >= u, (args, vM, u, ub)
