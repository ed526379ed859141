"""plan_axis / AxisProfile: properties over 12 decades, continuity, goal, symmetry, shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import log_uniform

from scurve_ptp import AxisProfile, InvalidInputError, plan_axis

EPS = np.finfo(float).eps
LIMIT_RTOL = 1e-9  # issue 2: no limit exceeded by more than 1e-9 relative


moves = log_uniform(1e-9, 1e4)
limits = log_uniform(1e-3, 1e6)
starts = st.floats(-1e3, 1e3)
signs = st.sampled_from([1.0, -1.0])
orders = st.sampled_from([3, 4])


def dense_times(p: AxisProfile, n: int = 2001) -> np.ndarray:
    """Uniform samples, the knots, and the floats just left and right of every knot."""
    kn = p.knots
    return np.concatenate([np.linspace(0.0, p.duration, n), kn,
                           np.nextafter(kn, -np.inf), np.nextafter(kn, np.inf)])


def check_profile(p: AxisProfile, q0: float, q1: float, v: float, a: float, j: float,
                  s: float | None) -> None:
    ph = np.array(p.phases)
    assert np.all(np.isfinite(ph)) and np.all(ph >= 0.0)
    assert p.duration == pytest.approx(8 * ph[0] + 4 * ph[1] + 2 * ph[2] + ph[3], rel=1e-15)
    if s is None:
        assert ph[0] == 0.0
    # peaks within the limits
    pv, pa, pj, ps = p.peaks
    assert pv <= v * (1 + LIMIT_RTOL) and pa <= a * (1 + LIMIT_RTOL)
    assert pj <= j * (1 + LIMIT_RTOL)
    assert ps == (math.inf if s is None else s)

    t = dense_times(p)
    qq, vv, aa, jj, ss = p.evaluate(t)
    for x in (qq, vv, aa, jj, ss):
        assert np.all(np.isfinite(x))
    assert np.max(np.abs(vv)) <= v * (1 + LIMIT_RTOL)
    assert np.max(np.abs(aa)) <= a * (1 + LIMIT_RTOL)
    assert np.max(np.abs(jj)) <= j * (1 + LIMIT_RTOL)
    if s is not None:
        assert np.max(np.abs(ss)) <= s * (1 + LIMIT_RTOL)
    # monotone move: q stays within [q0, q1] up to the rounding of the positions
    qscale = max(abs(q0), abs(q1))
    lo, hi = min(q0, q1), max(q0, q1)
    assert np.all(qq >= lo - 8 * EPS * qscale) and np.all(qq <= hi + 8 * EPS * qscale)
    # velocity has the sign of the move
    sign = 1.0 if q1 >= q0 else -1.0
    assert np.all(sign * vv >= -8 * EPS * v)

    # goal exact for t >= duration, start for t <= 0
    te = np.array([p.duration, p.duration * (1 + 1e-12) + 1e-300, p.duration + 1.0,
                   2 * p.duration + 1.0, np.inf])
    ge = p.evaluate(te)
    assert np.all(ge[0] == q1)
    for x in ge[1:]:
        assert np.all(x == 0.0)
    gs = p.evaluate(np.array([0.0, -1e-300, -1.0, -np.inf]))
    assert np.all(gs[0] == q0)
    for x in gs[1:]:
        assert np.all(x == 0.0)

    check_continuity(p, q0, q1, v, a, j, s)


def check_continuity(p: AxisProfile, q0: float, q1: float, v: float, a: float, j: float,
                     s: float | None) -> None:
    """q, v, a (and j for 4th order: C3) continuous at every knot.

    Derived tolerance for x in (q, v, a, j) with derivative bound D_x = (v, a, j, s) and
    magnitude X = (max|q|, v, a, j): between t- = nextafter(t_k, -inf) and
    t+ = nextafter(t_k, +inf) the exact function moves by at most D_x (t+ - t-). The
    evaluation adds round-off: each Taylor term is bounded by a few X + D_x T (within a
    segment a*tau <= 2v, j*tau <= 2a, s*tau <= 2j), the knot states carry <= 15 integration
    steps, and the time itself is rounded to eps*T, which moves x by D_x eps T. Together
    64 eps (X + D_x T) bounds the round-off with margin.
    """
    kn = p.knots
    T = p.duration
    tm, tp = np.nextafter(kn, -np.inf), np.nextafter(kn, np.inf)
    left, right = p.evaluate(tm), p.evaluate(tp)
    dx = (v, a, j, math.inf if s is None else s)
    mag = (max(abs(q0), abs(q1)), v, a, j)
    n_cont = 3 if s is None else 4  # 3rd order: jerk steps at the knots (C2 only)
    for i in range(n_cont):
        tol = dx[i] * (tp - tm) + 64 * EPS * (mag[i] + dx[i] * T)
        assert np.all(np.abs(right[i] - left[i]) <= tol), (i, np.abs(right[i] - left[i]), tol)


@settings(max_examples=250, deadline=None)
@given(q0=starts, d=moves, sign=signs, v=limits, a=limits, j=limits, s=limits, order=orders)
def test_properties_over_twelve_decades(q0, d, sign, v, a, j, s, order):
    smax = s if order == 4 else None
    q1 = q0 + sign * d
    if q1 == q0:  # d below the resolution of q0: a zero move (tested below)
        return
    p = plan_axis(q0, q1, v, a, j, smax)
    check_profile(p, q0, q1, v, a, j, smax)


@settings(max_examples=150, deadline=None)
@given(d=moves, v=limits, a=limits, j=limits, s=limits, order=orders)
def test_negative_move_is_exact_mirror(d, v, a, j, s, order):
    smax = s if order == 4 else None
    pos, neg = plan_axis(0.0, d, v, a, j, smax), plan_axis(0.0, -d, v, a, j, smax)
    assert pos.phases == neg.phases and pos.peaks == neg.peaks and pos.case == neg.case
    t = dense_times(pos, 301)
    for x, y in zip(pos.evaluate(t), neg.evaluate(t), strict=True):
        assert np.array_equal(x, -y)  # negation is exact in IEEE arithmetic


@pytest.mark.parametrize("smax", [None, 50.0])
@pytest.mark.parametrize("q", [0.0, -3.5, 1e4])
def test_zero_move(q, smax):
    p = plan_axis(q, q, 1.0, 2.0, 3.0, smax)
    assert p.duration == 0.0
    assert p.phases == (0.0, 0.0, 0.0, 0.0)
    assert p.case == "zero"
    out = p.evaluate(np.array([-1.0, 0.0, 1.0, np.inf]))
    assert np.all(out[0] == q)
    for x in out[1:]:
        assert np.all(x == 0.0)


def test_evaluate_shapes_scalar_list_2d():
    p = plan_axis(0.0, 1.0, 1.0, 2.0, 10.0, 100.0)
    out = p.evaluate(0.3)
    assert all(np.shape(x) == () for x in out)
    out_list = p.evaluate([0.1, 0.3, 0.5])
    assert all(x.shape == (3,) for x in out_list)
    grid = np.array([[0.1, 0.3, 0.5], [0.7, 0.9, 1.1]])
    out2 = p.evaluate(grid)
    assert all(x.shape == (2, 3) for x in out2)
    for k in range(5):
        assert float(out[k]) == out_list[k][1] == out2[k][0, 1]
        assert np.array_equal(out2[k].ravel(), p.evaluate(grid.ravel())[k])


@pytest.mark.parametrize("smax", [None, 100.0])
def test_evaluate_exactly_at_knots(smax):
    """At a knot the value is the right segment's start state, continuous with the left."""
    p = plan_axis(0.2, 1.7, 1.0, 2.0, 10.0, smax)
    kn = p.knots
    assert kn[0] == 0.0 and kn[-1] == pytest.approx(p.duration, rel=1e-15)
    assert np.all(np.diff(kn) >= 0)
    at = p.evaluate(kn)
    right = p.evaluate(np.nextafter(kn, np.inf))
    for i in range(3 if smax is None else 4):
        assert np.allclose(at[i], right[i], rtol=0, atol=1e-12)
    assert len(kn) == (8 if smax is None else 16)


def test_evaluate_rejects_nan_times():
    p = plan_axis(0.0, 1.0, 1.0, 2.0, 10.0, 100.0)
    with pytest.raises(InvalidInputError, match="t"):
        p.evaluate([0.1, float("nan")])
    with pytest.raises(InvalidInputError):
        p.evaluate("soon")


def test_long_cruise_does_not_drift():
    """Regression: a cruise of ~3e6 s used to drift the velocity by 4e-9 relative (the
    acceleration entering the cruise was integrated, not set to 0)."""
    p = plan_axis(0.0, 3803.1, 0.0011230525394118134, 0.017113018410975372,
                  0.275443665280932, 78.77241374988094)
    assert p.case.endswith("velocity") and p.phases.Tv > 1e6
    t = np.linspace(0.0, p.duration, 100001)
    v = p.evaluate(t)[1]
    assert np.max(np.abs(v)) <= 0.0011230525394118134 * (1 + 1e-12)


@pytest.mark.parametrize("smax", [None, 100.0])
def test_time_scaled_is_the_profile_under_scaled_limits(smax):
    """ERRATA: the optimal profile under (v/l, a/l^2, j/l^3, s/l^4) is the one stretched by l."""
    lam = 1.7
    p = plan_axis(0.0, 1.3, 1.0, 2.0, 10.0, smax)
    scaled = p.time_scaled(lam)
    direct = plan_axis(0.0, 1.3, 1.0 / lam, 2.0 / lam**2, 10.0 / lam**3,
                       None if smax is None else smax / lam**4)
    assert scaled.duration == pytest.approx(lam * p.duration, rel=1e-14)
    assert np.allclose(scaled.phases, direct.phases, rtol=0, atol=1e-13 * direct.duration)
    assert np.allclose(scaled.peaks[:3], direct.peaks[:3], rtol=1e-13)
    t = np.linspace(0.0, scaled.duration, 501)
    # q_l(t) = q(t/l): the k-th derivative scales by l^-k. (3rd order: the jerk steps at the
    # knots, where t and t/l may round to different sides, so compare q, v, a only.)
    scale = (1.3, 1.0, 2.0, 10.0, 100.0)
    n_cmp = 3 if smax is None else 5
    for k, (x, y) in enumerate(zip(scaled.evaluate(t), p.evaluate(t / lam), strict=True)):
        if k < n_cmp:
            assert np.allclose(x, y / lam**k, rtol=0, atol=1e-12 * scale[k])
