"""The closed-form phase cascade: constructed cases, case boundaries, twins, limits.

Expected values are derived in the comments from the paper's eq. (6) (errata corrected,
``docs/errata.md``): with T_s, T_j, T_a, T_v the phase times,

    j_m = s T_s,  a_m = j_m (T_s + T_j),  v_m = a_m (2 T_s + T_j + T_a),
    d = v_m (4 T_s + 2 T_j + T_a + T_v),  T = 8 T_s + 4 T_j + 2 T_a + T_v.

Step 1 candidates: T_s^j = j/s, T_s^a = sqrt(a/s), T_s^v = cbrt(v/(2s)), T_s^d = (d/(8s))^(1/4).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import log_uniform

from scurve_ptp import plan_axis
from scurve_ptp.core.rest_to_rest import cascade_array, cascade_scalar

INF = math.inf


def _duration(ph: tuple[float, ...]) -> float:
    return 8.0 * ph[0] + 4.0 * ph[1] + 2.0 * ph[2] + ph[3]


def assert_twins(d: float, v: float, a: float, j: float, s: float) -> None:
    """cascade_scalar and cascade_array agree: times to 1e-12 T, peaks to 1e-12 relative,
    flags equal."""
    r1 = cascade_scalar(d, v, a, j, s)
    r2 = [np.asarray(x).item() for x in cascade_array(*(np.array(x) for x in (d, v, a, j, s)))]
    t = max(_duration(r1[:4]), 1e-300)
    for x, y in zip(r1[:4], r2[:4], strict=True):
        assert abs(x - y) <= 1e-12 * t, (r1, r2)
    for x, y in zip(r1[4:7], r2[4:7], strict=True):
        assert abs(x - y) <= 1e-12 * max(abs(x), abs(y)), (r1, r2)
    assert tuple(r1[7:]) == tuple(bool(x) for x in r2[7:]), (r1, r2)


# ---------------------------------------------------------------------------------------
# The eight profile types of Figure 4, each constructed so that the nested inequalities hold.
# Common choice s = 1000, j = 100 -> T_s^j = 0.1.
#
# "jerk+acceleration+velocity": a = 20 -> T_s^a = 0.141 > 0.1; T_j^a = a/j - T_s = 0.1;
#   v = 10: T_j^v = sqrt(T_s^2/4 + v/j) - 3T_s/2 = 0.170 > 0.1; A = 2T_s + T_j = 0.3,
#   T_a^v = v/a - A = 0.2; d = 20 > a(A + T_a)(2A + T_a) = 20*0.5*0.8 = 8 ->
#   T_v = d/v - (4T_s + 2T_j + T_a) = 1.2; T = d/v + v/a + a/j + j/s = 2 + .5 + .2 + .1 = 2.8.
# "jerk+acceleration": same limits, d = a(A + T_a)(2A + T_a) with T_a = 0.1: 20*0.4*0.7 = 5.6
#   (> 2j(T_s+T_j)(2T_s+T_j)^2 = 3.6, so T_j = T_j^a); T = 0.8 + 0.4 + 0.2 = 1.4.
# "jerk+velocity": a = 20, T_j = 0.05 < T_j^a: v = j(2T_s^2 + 3T_s T_j + T_j^2) = 3.75
#   (T_s^v = cbrt(3.75/2000) = 0.123 > 0.1); d = 3.75 > 2j(T_s+T_j)(2T_s+T_j)^2 = 1.875 ->
#   T_v = 1 - 0.5 = 0.5; T = 0.8 + 0.2 + 0.5 = 1.5.
# "jerk": a = 20, v = 10, T_j = 0.02: d = 2j(T_s+T_j)(2T_s+T_j)^2 = 200*0.12*0.0484 = 1.1616
#   (T_s^d = (1.1616/8000)^(1/4) = 0.110 > 0.1); T = 0.8 + 0.08 = 0.88.
# "acceleration+velocity": a = 2.5 -> T_s^a = 0.05 < T_s^j = 0.1; v = 0.5 (T_s^v = 0.063);
#   A = 2T_s = 0.1, T_a = v/a - A = 0.1; d = 1 > a(A+T_a)(2A+T_a) = 0.15 ->
#   T_v = d/v - (4T_s + T_a) = 1.7; T = 0.4 + 0.2 + 1.7 = 2.3; peak jerk s T_s = 50.
# "acceleration": same limits, T_a = 0.05: d = 2.5*0.15*0.25 = 0.09375
#   (T_s^d = 0.0585 > 0.05); T = 0.4 + 0.1 = 0.5.
# "velocity": a = 10 (T_s^a = 0.1), v = 2 s T_s^3 with T_s = 0.05: v = 0.25; d = 0.5 >
#   8 s T_s^4 = 0.05 -> T_v = d/v - 4T_s = 1.8; T = 0.4 + 1.8 = 2.2.
# "none": v = 0.25, a = 10, d = 8 s T_s^4 with T_s = 0.04: d = 0.02048; T = 0.32.
CASES = [
    # case, d, v, a, j, s, (Ts, Tj, Ta, Tv), T, (peak v, a, j)
    ("jerk+acceleration+velocity", 20.0, 10.0, 20.0, 100.0, 1000.0, (0.1, 0.1, 0.2, 1.2), 2.8,
     (10.0, 20.0, 100.0)),
    ("jerk+acceleration", 5.6, 10.0, 20.0, 100.0, 1000.0, (0.1, 0.1, 0.1, 0.0), 1.4,
     (20.0 * 0.4, 20.0, 100.0)),
    ("jerk+velocity", 3.75, 3.75, 20.0, 100.0, 1000.0, (0.1, 0.05, 0.0, 0.5), 1.5,
     (3.75, 15.0, 100.0)),
    ("jerk", 1.1616, 10.0, 20.0, 100.0, 1000.0, (0.1, 0.02, 0.0, 0.0), 0.88,
     (12.0 * 0.22, 12.0, 100.0)),
    ("acceleration+velocity", 1.0, 0.5, 2.5, 100.0, 1000.0, (0.05, 0.0, 0.1, 1.7), 2.3,
     (0.5, 2.5, 50.0)),
    ("acceleration", 0.09375, 0.5, 2.5, 100.0, 1000.0, (0.05, 0.0, 0.05, 0.0), 0.5,
     (2.5 * 0.15, 2.5, 50.0)),
    ("velocity", 0.5, 0.25, 10.0, 100.0, 1000.0, (0.05, 0.0, 0.0, 1.8), 2.2,
     (0.25, 2.5, 50.0)),
    ("none", 0.02048, 0.25, 10.0, 100.0, 1000.0, (0.04, 0.0, 0.0, 0.0), 0.32,
     (1.6 * 0.08, 1.6, 40.0)),
]


@pytest.mark.parametrize(("case", "d", "v", "a", "j", "s", "phases", "T", "peak"), CASES,
                         ids=[c[0] for c in CASES])
def test_eight_constructed_cases(case, d, v, a, j, s, phases, T, peak):
    p = plan_axis(0.0, d, v, a, j, s)
    assert p.case == case
    assert p.duration == pytest.approx(T, rel=1e-12)
    assert np.allclose(p.phases, phases, rtol=0, atol=1e-12 * T)
    assert np.allclose(p.peaks[:3], peak, rtol=1e-12, atol=0)
    assert p.peaks.s == s
    assert_twins(d, v, a, j, s)


def test_all_eight_types_named():
    from scurve_ptp.core.profile import CASES as NAMES

    assert sorted(NAMES) == sorted(c[0] for c in CASES)


# 3rd order (s = inf): a_m = j T_j, v_m = a_m (T_j + T_a), d = v_m (2T_j + T_a + T_v),
# T = 4T_j + 2T_a + T_v. All reached: T_j = a/j, T_a = v/a - a/j, T_v = d/v - v/a - a/j,
# T = d/v + v/a + a/j. With v = 10, a = 20, j = 100: T_j = 0.2, T_a = 0.3; d = 20 ->
# T_v = 1.3, T = 2.7. "jerk+acceleration": d = a(T_j + T_a)(2T_j + T_a) with T_a = 0.1:
# 20*0.3*0.5 = 3 (v_m = 6 < 10); T = 0.8 + 0.2 = 1.0. "jerk+velocity": v = j T_j^2 with
# T_j = 0.1 -> v = 1 (a_m = 10 < 20), d = 5 -> T_v = d/v - 2T_j = 4.8, T = 5.2.
# "jerk": d = 2 j T_j^3 with T_j = 0.1: d = 0.2 (v_m = 1, a_m = 10), T = 0.4.
CASES3 = [
    ("jerk+acceleration+velocity", 20.0, 10.0, 20.0, 100.0, (0.0, 0.2, 0.3, 1.3), 2.7),
    ("jerk+acceleration", 3.0, 10.0, 20.0, 100.0, (0.0, 0.2, 0.1, 0.0), 1.0),
    ("jerk+velocity", 5.0, 1.0, 20.0, 100.0, (0.0, 0.1, 0.0, 4.8), 5.2),
    ("jerk", 0.2, 10.0, 20.0, 100.0, (0.0, 0.1, 0.0, 0.0), 0.4),
]


@pytest.mark.parametrize(("case", "d", "v", "a", "j", "phases", "T"), CASES3,
                         ids=[c[0] for c in CASES3])
def test_third_order_constructed_cases(case, d, v, a, j, phases, T):
    p = plan_axis(0.0, d, v, a, j)
    assert p.case == case
    assert p.order == 3
    assert p.duration == pytest.approx(T, rel=1e-12)
    assert np.allclose(p.phases, phases, rtol=0, atol=1e-12 * T)
    assert_twins(d, v, a, j, INF)


# ---------------------------------------------------------------------------------------
# Case boundaries, each approached from both sides. (parameter, boundary value, the other
# parameters, case below, case above, (Ts, Tj, Ta, Tv) at the boundary). Boundaries derived
# from the constructions above:
#   d = a A (2A) with A = 2T_s + T_j^a = 0.3 (T_a -> 0): 20*0.3*0.6 = 3.6 is J | J+A; and
#   d = a(A + T_a^v)(2A + T_a^v) = 20*0.5*0.8 = 8 is J+A | J+A+V (T_v -> 0);
#   d = 8 s (j/s)^4 = 0.8 is none | J; d = 2j(T_s+T_j)(2T_s+T_j)^2 = 1.875 (v = 3.75) is J | J+V;
#   v = j(2T_s^2 + 3T_s T_j^a + T_j^a^2) = 6 is J+V | J+A+V;
#   j = s sqrt(a/s) = 1000 sqrt(0.02) is J+A+V | A+V (and J+A | A with d = 5.6);
#   d = a(A + T_a^v)(2A + T_a^v) with A = 0.1, T_a^v = 0.1: 2.5*0.2*0.3 = 0.15 is A | A+V;
#   d = 8 s T_s^4 = 0.05 is none | A and none | V; v = 2 s T_s^3 = 0.25 (T_s = 0.05) is
#   V | A+V; j = s cbrt(v/(2s)) with v = 3.75 is J+V | V.
BOUNDARIES = [
    ("d", 8.0, dict(v=10.0, a=20.0, j=100.0, s=1000.0), "jerk+acceleration",
     "jerk+acceleration+velocity", (0.1, 0.1, 0.2, 0.0)),
    ("d", 3.6, dict(v=10.0, a=20.0, j=100.0, s=1000.0), "jerk", "jerk+acceleration",
     (0.1, 0.1, 0.0, 0.0)),
    ("d", 0.8, dict(v=10.0, a=20.0, j=100.0, s=1000.0), "none", "jerk", (0.1, 0.0, 0.0, 0.0)),
    ("d", 1.875, dict(v=3.75, a=20.0, j=100.0, s=1000.0), "jerk", "jerk+velocity",
     (0.1, 0.05, 0.0, 0.0)),
    ("v", 6.0, dict(d=20.0, a=20.0, j=100.0, s=1000.0), "jerk+velocity",
     "jerk+acceleration+velocity", (0.1, 0.1, 0.0, 20.0 / 6.0 - 0.6)),
    ("j", 1000.0 * math.sqrt(0.02), dict(d=20.0, v=10.0, a=20.0, s=1000.0),
     "jerk+acceleration+velocity", "acceleration+velocity",
     (math.sqrt(0.02), 0.0, 0.5 - 2 * math.sqrt(0.02), 2.0 - 0.5 - 2 * math.sqrt(0.02))),
    ("j", 1000.0 * math.sqrt(0.02), dict(d=5.6, v=10.0, a=20.0, s=1000.0),
     "jerk+acceleration", "acceleration", None),
    ("d", 0.15, dict(v=0.5, a=2.5, j=100.0, s=1000.0), "acceleration", "acceleration+velocity",
     (0.05, 0.0, 0.1, 0.0)),
    ("d", 0.05, dict(v=0.5, a=2.5, j=100.0, s=1000.0), "none", "acceleration",
     (0.05, 0.0, 0.0, 0.0)),
    ("v", 0.25, dict(d=1.0, a=2.5, j=100.0, s=1000.0), "velocity", "acceleration+velocity",
     (0.05, 0.0, 0.0, 4.0 - 0.2)),
    ("d", 0.05, dict(v=0.25, a=10.0, j=100.0, s=1000.0), "none", "velocity",
     (0.05, 0.0, 0.0, 0.0)),
    ("j", 1000.0 * (3.75 / 2000.0) ** (1.0 / 3.0), dict(d=3.75, v=3.75, a=20.0, s=1000.0),
     "jerk+velocity", "velocity", None),
]


@pytest.mark.parametrize("delta", [1e-9, 1e-6])
@pytest.mark.parametrize(("name", "x", "others", "below", "above", "phases_b"), BOUNDARIES,
                         ids=[f"{b[0]}={b[1]:.6g}:{b[3]}|{b[4]}" for b in BOUNDARIES])
def test_case_boundaries_from_both_sides(name, x, others, below, above, phases_b, delta):
    def plan(value):
        kw = dict(others, **{name: value})
        return plan_axis(0.0, kw["d"], kw["v"], kw["a"], kw["j"], kw["s"]), kw

    lo, kw_lo = plan(x * (1.0 - delta))
    hi, kw_hi = plan(x * (1.0 + delta))
    assert (lo.case, hi.case) == (below, above)
    # Continuity: T depends on each of d, v, a, j, s with |d log T / d log x| <= 1, so a
    # relative step 2*delta across the boundary moves T by at most 2*delta*T (+ round-off).
    t_b = max(lo.duration, hi.duration)
    assert abs(hi.duration - lo.duration) <= 2.0 * delta * t_b + 1e-13 * t_b
    if phases_b is not None:
        # phases are Lipschitz in the parameters at the boundary (no square-root onset:
        # every boundary is a simple root); 100 delta T bounds them with a wide margin.
        for p in (lo, hi):
            assert np.allclose(p.phases, phases_b, rtol=0, atol=100 * delta * t_b)
        assert _duration(phases_b) == pytest.approx(t_b, rel=3 * delta)
    for kw in (kw_lo, kw_hi):
        assert_twins(kw["d"], kw["v"], kw["a"], kw["j"], kw["s"])


# ---------------------------------------------------------------------------------------
# Inverting eq. (6): pick the phase times, build the limits that they reach exactly (and
# give the limits that are not reached some slack); the cascade must return those phases
# and flags. The time-optimal rest-to-rest profile is unique, so this covers every type.
@settings(max_examples=400, deadline=None)
@given(
    flags=st.tuples(st.booleans(), st.booleans(), st.booleans()),
    s=log_uniform(1e-3, 1e6), ts=log_uniform(1e-6, 1e2),
    ratios=st.tuples(*[log_uniform(1e-6, 1e2)] * 3),
    slack=st.tuples(*[log_uniform(1e-6, 1e3)] * 3),
)
def test_cascade_inverts_eq6(flags, s, ts, ratios, slack):
    tj, ta, tv = (r * ts if f else 0.0 for r, f in zip(ratios, flags, strict=True))
    jm = s * ts
    am = jm * (ts + tj)
    vm = am * (2 * ts + tj + ta)
    d = vm * (4 * ts + 2 * tj + ta + tv)
    j, a, v = (lim if f else lim * (1.0 + sl)
               for lim, f, sl in zip((jm, am, vm), flags, slack, strict=True))
    r = cascade_scalar(d, v, a, j, s)
    T = _duration((ts, tj, ta, tv))
    # tolerance: the closed forms cancel (e.g. T_v = d/v - (...)) to an absolute error of a
    # few eps * T; 1e-12 T leaves a factor ~4000 of margin.
    assert np.allclose(r[:4], (ts, tj, ta, tv), rtol=0, atol=1e-12 * T)
    assert tuple(r[7:]) == flags
    assert_twins(d, v, a, j, s)


@settings(max_examples=300, deadline=None)
@given(d=log_uniform(1e-9, 1e4), v=log_uniform(1e-3, 1e6), a=log_uniform(1e-3, 1e6),
       j=log_uniform(1e-3, 1e6), s=log_uniform(1e-3, 1e6))
def test_twins_agree_over_wide_ranges(d, v, a, j, s):
    assert_twins(d, v, a, j, s)
    assert_twins(d, v, a, j, INF)


def test_twins_agree_vectorised():
    """cascade_array over a whole array equals cascade_scalar element by element."""
    rng = np.random.default_rng(7)
    n = 3000
    d, v, a, j, s = (10.0 ** rng.uniform(lo, hi, n)
                     for lo, hi in ((-9, 4), (-3, 6), (-3, 6), (-3, 6), (-3, 6)))
    s[::5] = np.inf
    d[::7] = 0.0
    res = cascade_array(d, v, a, j, s)
    for i in range(n):
        r1 = cascade_scalar(d[i], v[i], a[i], j[i], s[i])
        t = max(_duration(r1[:4]), 1e-300)
        assert np.allclose([x[i] for x in res[:4]], r1[:4], rtol=0, atol=1e-12 * t)
        assert np.allclose([x[i] for x in res[4:7]], r1[4:7], rtol=1e-12, atol=0)
        assert tuple(bool(x[i]) for x in res[7:]) == tuple(r1[7:])


def test_zero_distance():
    assert cascade_scalar(0.0, 1.0, 1.0, 1.0, 1.0) == (0.0,) * 7 + (False,) * 3
    res = cascade_array(np.zeros(2), np.ones(2), np.ones(2), np.ones(2), np.array([1.0, INF]))
    assert all(np.all(x == 0) for x in res)


# ---------------------------------------------------------------------------------------
# Full profile and the limit s -> inf.
@settings(max_examples=200, deadline=None)
@given(s=log_uniform(1e-3, 1e6), ts=log_uniform(1e-4, 1e2),
       r=st.tuples(*[log_uniform(1e-3, 1e3)] * 3))
def test_full_profile_duration(s, ts, r):
    # all four limits reached: T = d/v + v/a + a/j + j/s (ERRATA "the model")
    tj, ta, tv = (x * ts for x in r)
    j = s * ts
    a = j * (ts + tj)
    v = a * (2 * ts + tj + ta)
    d = v * (4 * ts + 2 * tj + ta + tv)
    p = plan_axis(0.0, d, v, a, j, s)
    assert p.case == "jerk+acceleration+velocity"
    assert p.duration == pytest.approx(d / v + v / a + a / j + j / s, rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(d=log_uniform(1e-9, 1e4), v=log_uniform(1e-3, 1e6), a=log_uniform(1e-3, 1e6),
       j=log_uniform(1e-3, 1e6), s=log_uniform(1e-3, 1e6))
def test_fourth_order_between_third_order_and_its_smoothing(d, v, a, j, s):
    """T3 <= T4 <= T3 + 2 j/s, so T4 -> T3 as s -> inf.

    Lower bound: a 4th-order feasible profile is 3rd-order feasible. Upper bound: convolve
    the optimal 3rd-order trajectory with a unit box of width tau = 2j/s. Velocity,
    acceleration and jerk are averaged (limits kept), the distance is kept, and the snap
    (j(t) - j(t - tau)) / tau is at most 2j/tau = s: a feasible 4th-order profile of
    duration T3 + tau.
    """
    t3 = plan_axis(0.0, d, v, a, j).duration
    t4 = plan_axis(0.0, d, v, a, j, s).duration
    assert t3 <= t4 * (1 + 1e-12)
    assert t4 <= (t3 + 2.0 * j / s) * (1 + 1e-12)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_fourth_order_tends_to_third_order(case):
    _, d, v, a, j, _, _, _, _ = case
    t3 = plan_axis(0.0, d, v, a, j).duration
    gaps = [plan_axis(0.0, d, v, a, j, j / (t3 * eps)).duration - t3
            for eps in (1e-2, 1e-4, 1e-6, 1e-8)]
    for eps, gap in zip((1e-2, 1e-4, 1e-6, 1e-8), gaps, strict=True):
        assert 0.0 <= gap <= 2.0 * eps * t3 + 1e-14 * t3   # 2 j/s = 2 eps t3
    assert gaps[-1] <= 2e-8 * t3


def test_rows_twin_agrees_with_scalar():
    """cascade_rows (the batch path: limits shared per joint, regimes by distance
    thresholds) equals cascade_scalar: times 1e-12 T, peaks 1e-12 relative, same flags."""
    from scurve_ptp.core.rest_to_rest import cascade_rows

    rng = np.random.default_rng(11)
    for trial in range(12):
        n, m = 6, 300
        v, a, j, s = (10.0 ** rng.uniform(-3, 6, n) for _ in range(4))
        if trial % 3 == 0:
            s = np.full(n, INF)
        d = 10.0 ** rng.uniform(-9, 4, (n, m))
        d[:, ::7] = 0.0
        ph, pk, fl = cascade_rows(d, v, a, j, s)
        for k in range(n):
            for i in range(m):
                r = cascade_scalar(d[k, i], v[k], a[k], j[k], s[k])
                t = max(_duration(r[:4]), 1e-300)
                assert np.allclose(ph[:, k, i], r[:4], rtol=0, atol=1e-12 * t)
                assert np.allclose(pk[:3, k, i], (r[6], r[5], r[4]), rtol=1e-12, atol=0)
                assert pk[3, k, i] == (s[k] if d[k, i] > 0 else 0.0)
                assert tuple(fl[:, k, i]) == tuple(r[7:])


@settings(max_examples=200, deadline=None)
@given(b=st.sampled_from(BOUNDARIES), length=log_uniform(1e-6, 1e4),
       tau=log_uniform(1e-3, 1e3), side=st.sampled_from([-1.0, 1.0]))
def test_case_boundaries_at_every_scale(b, length, tau, side):
    """Units change (lengths by L, times by tau): d -> L d, v -> L/tau v, a -> L/tau^2 a,
    j -> L/tau^3 j, s -> L/tau^4 s. The profile type must not change and T scales by tau,
    on both sides of every boundary (relative offset 1e-9) and over 12+ decades."""
    name, x, others, below, above, _ = b
    kw = dict(others, **{name: x * (1.0 + side * 1e-9)})
    ref = plan_axis(0.0, kw["d"], kw["v"], kw["a"], kw["j"], kw["s"])
    assert ref.case == (below if side < 0 else above)
    p = plan_axis(0.0, length * kw["d"], length / tau * kw["v"], length / tau**2 * kw["a"],
                  length / tau**3 * kw["j"], length / tau**4 * kw["s"])
    assert p.case == ref.case
    assert p.duration == pytest.approx(tau * ref.duration, rel=1e-12)
    assert np.allclose(p.phases, tau * np.array(ref.phases), rtol=0, atol=1e-12 * p.duration)
