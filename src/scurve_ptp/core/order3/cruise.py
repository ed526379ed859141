"""The cruise family of a given duration: cruise at a lower velocity, the two halves
closed-form velocity transitions; the cruise velocity is the valid root of the displacement
error (safeguarded Newton, a grid where that fails).
"""

from __future__ import annotations

import math

import numpy as np

from .profile_check import advance, integ3
from .roots import BISECT_MAX_ITER, NEWTON_MAX_ITER, illinois

_sqrt = math.sqrt


def _vel_transition(vs, as_, ve, ae, amax, jmax):
    """Time-optimal velocity transition (vs, as) -> (ve, ae) under amax, jmax.

    Returns [(duration, jerk), ...] (at most 3 phases: jerk, hold, jerk) or None.
    """
    if as_ == ae:
        sig = 1.0 if ve >= vs else -1.0
    else:
        sd = 1.0 if ae > as_ else -1.0
        v_direct = vs + (ae * ae - as_ * as_) / (2.0 * sd * jmax)
        sig = 1.0 if ve >= v_direct else -1.0
    J = sig * jmax
    r = J * (ve - vs) + 0.5 * (as_ * as_ + ae * ae)
    if r < 0.0:
        if r > -1e-12 * (as_ * as_ + ae * ae + abs(J * (ve - vs))):
            r = 0.0
        else:
            return None
    A = sig * math.sqrt(r)
    if abs(A) <= amax:
        return [((A - as_) / J, J), (0.0, 0.0), ((A - ae) / J, -J)]
    A = sig * amax
    t0 = (A - as_) / J
    t2 = (A - ae) / J
    th = (ve - vs - (A * A - as_ * as_) / (2 * J) - (A * A - ae * ae) / (2 * J)) / A
    return [(t0, J), (th, 0.0), (t2, -J)]


def _run(segs, p, v, a):
    tt = 0.0
    for d, jk in segs:
        p, v, a = integ3(d, p, v, a, jk)
        tt += d
    return tt, p, v, a


def _cruise_eval(prob, Vc):
    """Family A: time-optimal transition to (Vc, 0), cruise, transition to the target."""
    h1 = _vel_transition(prob.v0, prob.a0, Vc, 0.0, prob.amax, prob.jmax)
    h2 = _vel_transition(Vc, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    if h1 is None or h2 is None:
        return None
    if min(h1[0][0], h1[1][0], h1[2][0]) < 0.0 or min(h2[0][0], h2[1][0], h2[2][0]) < 0.0:
        return None
    T1, p1, _, _ = _run(h1, 0.0, prob.v0, prob.a0)
    T2, p2, _, _ = _run(h2, 0.0, Vc, 0.0)
    t3 = (prob.pd - p1 - p2) / Vc
    return T1 + T2 + t3, t3, h1, h2


_N_GRID = 96
_GRID_COARSE = np.concatenate([np.geomspace(1e-9, 1e-2, 4), np.linspace(0.03, 1.0, 12)])
GRID_FINE = np.concatenate([np.geomspace(1e-9, 1e-2, 12), np.linspace(0.02, 1.0, _N_GRID - 12)])


def _cruise_solve(prob, T, knots=None):
    """Find Vc with T(Vc) = T in family A; returns the segment list or None. The bracketed
    root of :func:`cruise_D` first; the grid search only when that gives no valid profile.
    (``knots``: see :func:`_cruise_finish`, from the first.)"""
    segs = cruise_fast(prob, T, knots)
    if segs is not None:
        return segs
    return cruise_solve_grid(prob, T, GRID_FINE)


def _vel_transition_vec(vs, as_, ve, ae, amax, jmax):
    """Vectorised _vel_transition: durations (t0, th, t2) and jerk sign arrays (NaN: none)."""
    vs, ve = np.broadcast_arrays(np.asarray(vs, float), np.asarray(ve, float))
    if as_ == ae:
        sig = np.where(ve >= vs, 1.0, -1.0)
    else:
        sd = 1.0 if ae > as_ else -1.0
        v_direct = vs + (ae * ae - as_ * as_) / (2.0 * sd * jmax)
        sig = np.where(ve >= v_direct, 1.0, -1.0)
    J = sig * jmax
    r = J * (ve - vs) + 0.5 * (as_ * as_ + ae * ae)
    r = np.where((r < 0.0) & (r > -1e-12 * (as_ * as_ + ae * ae + np.abs(J * (ve - vs)))), 0.0, r)
    with np.errstate(invalid="ignore", divide="ignore"):
        A = sig * np.sqrt(r)
        over = np.abs(A) > amax
        A = np.where(over, sig * amax, A)
        t0 = (A - as_) / J
        t2 = (A - ae) / J
        th = np.where(
            over, (ve - vs - (A * A - as_ * as_) / (2 * J) - (A * A - ae * ae) / (2 * J)) / A, 0.0
        )
    return t0, th, t2, J


def _cruise_grid_vec(prob, Vc):
    """T(Vc) - and validity - of family A on an array of cruise velocities."""
    t0, t1, t2, J1 = _vel_transition_vec(prob.v0, prob.a0, Vc, 0.0, prob.amax, prob.jmax)
    t4, t5, t6, J2 = _vel_transition_vec(Vc, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    with np.errstate(invalid="ignore", divide="ignore"):
        p, v, a = integ3(t0, 0.0, prob.v0, prob.a0, J1)
        p, v, a = integ3(t1, p, v, a, 0.0)
        p, v, a = integ3(t2, p, v, a, -J1)
        q, w, b = integ3(t4, 0.0, Vc, 0.0, J2)
        q, w, b = integ3(t5, q, w, b, 0.0)
        q, w, b = integ3(t6, q, w, b, -J2)
        t3 = (prob.pd - p - q) / Vc
        Tt = t0 + t1 + t2 + t3 + t4 + t5 + t6
        ok = (
            np.minimum(
                np.minimum(np.minimum(t0, t1), np.minimum(t2, t3)),
                np.minimum(np.minimum(t4, t5), t6),
            )
            >= 0.0
        ) & np.isfinite(Tt)
    return Tt, ok


def _cruise_finish(prob, T, x, knots=None):
    """The validated segments of family A at cruise velocity x and total duration T (the
    cruise takes what the transitions leave), or None (:func:`_cruise_eval` and
    :func:`validate_segments` in one: the first transition's integration by :func:`advance`
    is the validation's; a segment of duration 0 changes nothing there and is passed over,
    as in :func:`build_profile`). ``knots``: a list that gets, on success, the knot lists of the
    segments of duration > 0 as build_profile integrates them from the start state (t, relative
    positions, v, a; the jerks)."""
    v0, a0 = prob.v0, prob.a0
    h1 = _vel_transition(v0, a0, x, 0.0, prob.amax, prob.jmax)
    h2 = _vel_transition(x, 0.0, prob.vf, prob.af, prob.amax, prob.jmax)
    if h1 is None or h2 is None:
        return None
    s0, s1, s2 = h1
    s4, s5, s6 = h2
    d0, d1, d2 = s0[0], s1[0], s2[0]
    d4, j4 = s4
    d5, j5 = s5
    d6, j6 = s6
    if min(d0, d1, d2) < 0.0 or min(d4, d5, d6) < 0.0:
        return None
    vlim = prob.vmax + prob.vtol
    alim = prob.amax + prob.atol
    # (the jerks are +-jmax or 0: validate_segments' jerk test cannot fail here)
    fsum = math.fsum
    p, v, a = 0.0, v0, a0
    entered = not (abs(v) > vlim)
    rec = ds, kt, kp, kv, ka, kj = [], [0.0], [0.0], [v0], [a0], []
    r = advance(h1, p, v, a, entered, vlim, alim, rec)
    if r is None:
        return None
    p, v, a, entered = r
    # the second transition's displacement (from (0, x, 0)): with the first one's, the sign
    # of the cruise they leave
    q = 0.0 + d4 * (x + d4 * (0.0 * 0.5 + d4 * j4 / 6.0))
    w, b = x + d4 * (0.0 + d4 * j4 * 0.5), 0.0 + d4 * j4
    q, w, b = (q + d5 * (w + d5 * (b * 0.5 + d5 * j5 / 6.0)), w + d5 * (b + d5 * j5 * 0.5),
               b + d5 * j5)
    q += d6 * (w + d6 * (b * 0.5 + d6 * j6 / 6.0))
    if (prob.pd - p - q) / x < 0.0:
        return None
    # make the total exactly T by the cruise duration
    t3 = T - fsum((d0, d1, d2, d4, d5, d6))
    if t3 < 0.0:
        return None
    segs = [s0, s1, s2, (t3, 0.0), s4, s5, s6]
    r = advance(segs[3:], p, v, a, entered, vlim, alim, rec)
    if r is None:
        return None
    p, v, a, entered = r
    ptol, vtol, atol = prob.end_tolerances(fsum(ds))
    if abs(p - prob.pd) < ptol and abs(v - prob.vf) < vtol and abs(a - prob.af) < atol:
        if knots is not None:
            knots.append((kt, kp, kv, ka, kj))
        return segs
    return None


def _cruise_valid(prob, x):
    r = _cruise_eval(prob, x)
    if r is None or not (r[1] >= 0.0):
        return None
    if min(d for d, _ in r[2]) < 0.0 or min(d for d, _ in r[3]) < 0.0:
        return None
    return r[0]


def cruise_solve_grid(prob, T, g):
    vmax = prob.vmax

    def f(x):
        r = _cruise_eval(prob, x)
        return None if r is None else r[0] - T

    # grid in Vc on both signs: geometric near 0 (where t3 -> infinity), uniform elsewhere
    edges = []
    for sgn in (1.0, -1.0):
        xa = sgn * vmax * g
        Tt, ok = _cruise_grid_vec(prob, xa)
        xs = xa.tolist()
        vals = [float(x) - T if o else None for x, o in zip(Tt.tolist(), ok.tolist(), strict=False)]
        for k in range(len(xs) - 1):
            fa, fb = vals[k], vals[k + 1]
            if (fa is None) != (fb is None):
                edges.append((xs[k], xs[k + 1], fa, fb))
            if fa is None or fb is None:
                continue
            if fa == 0.0 or (fa < 0.0) != (fb < 0.0) or fb == 0.0:
                x = (
                    xs[k]
                    if fa == 0.0
                    else (
                        xs[k + 1]
                        if fb == 0.0
                        else illinois(f, xs[k], xs[k + 1], fa, fb, 1e-15 * T)
                    )
                )
                if x is None:
                    continue
                segs = _cruise_finish(prob, T, x)
                if segs is not None:
                    return segs
    # second pass: the family's domain ends between two grid points (e.g. t3 -> 0): find the
    # end by bisection on validity, then bracket between it and the valid grid point
    for xa_, xb_, fa, fb in edges:
        good, bad, fg = (xa_, xb_, fa) if fa is not None else (xb_, xa_, fb)
        fe = fg
        xe = good
        for _ in range(60):
            m = 0.5 * (good + bad)
            if m == good or m == bad:
                break
            tm = _cruise_valid(prob, m)
            if tm is None:
                bad = m
            else:
                good, fe, xe = m, tm - T, m
        if xe == (xa_ if fa is not None else xb_) or (fe < 0.0) == (fg < 0.0):
            continue
        x0 = xa_ if fa is not None else xb_
        x = illinois(f, x0, xe, fg, fe, 1e-15 * T)
        if x is None:
            continue
        segs = _cruise_finish(prob, T, x)
        if segs is not None:
            return segs
    return None


def cruise_D(prob, Vc, T):
    """Displacement error of family A at cruise velocity ``Vc`` and total duration ``T``:
    p1 + p2 + Vc (T - T1 - T2) - pd (T1, p1: the time-optimal transition (v0, a0) -> (Vc, 0);
    T2, p2: (Vc, 0) -> (vf, af)), and its derivative in Vc. Smooth in Vc (no 1/Vc), its sign
    is that of Vc (T - T(Vc)).

    The derivative is the integral of dv(t)/dVc over the fixed duration: t3 on the cruise
    and half the ramp next to it on each transition (the ramp from a = 0, or to it, is the
    only part of a transition whose velocity at a fixed time moves with Vc, by 2 s dA/dVc,
    with or without an acceleration hold): D' = t3 + tr1 / 2 + tr2 / 2 > 0 wherever the
    profile is valid (t3 >= 0), so the valid root is unique."""
    jmax, amax = prob.jmax, prob.amax
    v0, a0 = prob.v0, prob.a0
    vf, af = prob.vf, prob.af
    k = prob._dk
    if k is None:
        # what does not depend on Vc: where each transition's first jerk changes sign, and
        # a^2 / 2 of its boundary
        k = prob._dk = (
            v0 if a0 == 0.0 else (
                v0 - a0 * a0 / (2.0 * jmax) if a0 < 0.0 else v0 + a0 * a0 / (2.0 * jmax)),
            0.5 * a0 * a0,
            af * af / (2.0 * jmax) if af != 0.0 else 0.0,
            0.5 * af * af,
        )
    v_sw, h0, d_sw, hf = k
    # transition 1: (v0, a0) -> (Vc, 0)
    J = jmax if Vc >= v_sw else -jmax
    r = J * (Vc - v0) + h0
    A = _sqrt(r) if r > 0.0 else 0.0
    if J < 0.0:
        A = -A
    if -amax <= A <= amax:
        t0 = (A - a0) / J
        t2 = A / J
        # p over (t0, +J), (t2, -J)
        v1 = v0 + t0 * (a0 + 0.5 * t0 * J)
        p = t0 * (v0 + t0 * (0.5 * a0 + t0 * J / 6.0)) + t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T1 = t0 + t2
    else:
        A = amax if J > 0.0 else -amax
        t0 = (A - a0) / J
        t2 = A / J
        th = (Vc - v0 - (A * A - a0 * a0) / (2.0 * J) - A * A / (2.0 * J)) / A
        v1 = v0 + t0 * (a0 + 0.5 * t0 * J)
        p = t0 * (v0 + t0 * (0.5 * a0 + t0 * J / 6.0)) + th * (v1 + 0.5 * th * A)
        v1 += th * A
        p += t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T1 = t0 + th + t2
    ramps = t2
    # transition 2: (Vc, 0) -> (vf, af)
    if af == 0.0:
        J = jmax if vf >= Vc else -jmax
    elif af > 0.0:
        J = jmax if vf >= Vc + d_sw else -jmax
    else:
        J = jmax if vf >= Vc - d_sw else -jmax
    r = J * (vf - Vc) + hf
    A = _sqrt(r) if r > 0.0 else 0.0
    if J < 0.0:
        A = -A
    if -amax <= A <= amax:
        t0 = A / J
        t2 = (A - af) / J
        v1 = Vc + 0.5 * t0 * A
        p += t0 * (Vc + t0 * t0 * J / 6.0) + t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T2 = t0 + t2
        ramps += t0
    else:
        A = amax if J > 0.0 else -amax
        t0 = A / J
        t2 = (A - af) / J
        th = (vf - Vc - A * A / (2.0 * J) - (A * A - af * af) / (2.0 * J)) / A
        v1 = Vc + 0.5 * t0 * A
        p += t0 * (Vc + t0 * t0 * J / 6.0) + th * (v1 + 0.5 * th * A)
        v1 += th * A
        p += t2 * (v1 + t2 * (0.5 * A - t2 * J / 6.0))
        T2 = t0 + th + t2
        ramps += t0
    t3 = T - T1 - T2
    return p + Vc * t3 - prob.pd, t3 + 0.5 * ramps


def _cruise_root(prob, T, lo, hi, dlo, dhi):
    """Root of cruise_D in [lo, hi] (dlo, dhi of opposite signs): Newton steps on D with
    its derivative, kept inside the shrinking bracket (a bisection where a step leaves it or
    shrinks it too little); at most BISECT_MAX_ITER evaluations."""
    tol = 1e-16 * (abs(prob.pd) + prob.vmax * T)
    if dlo > 0.0:
        lo, hi, dlo, dhi = hi, lo, dhi, dlo  # D(lo) < 0 < D(hi)
    x = hi - dhi * (hi - lo) / (dhi - dlo)  # regula falsi start
    s1 = s2 = abs(hi - lo)  # the last two step lengths
    for _ in range(BISECT_MAX_ITER):
        dx, ddx = cruise_D(prob, x, T)
        if abs(dx) <= tol:
            return x
        if dx < 0.0:
            lo = x
        else:
            hi = x
        xn = x - dx / ddx if ddx > 0.0 else lo
        # outside the bracket, or not converging (a step over half the one before last):
        # bisect
        if not (min(lo, hi) < xn < max(lo, hi)) or abs(xn - x) > 0.5 * s2:
            xn = 0.5 * (lo + hi)
        elif abs(xn - x) <= 1e-9 * abs(x):
            # a Newton step this small: the next one would be below rounding (quadratic
            # convergence on the smooth piece), so xn is the root to double precision
            return xn
        s2, s1 = s1, abs(xn - x)
        if xn == x or xn == lo or xn == hi:
            break
        x = xn
    return x


def _cruise_newton0(prob, T, sgn, d0, dd0):
    """Root of cruise_D on the side ``sgn`` of Vc = 0: Newton from 0 while the iterates keep
    the sign of D(0) (at most NEWTON_MAX_ITER steps, each inside (0, sgn vmax) and not
    longer than the one before); at the first sign change (or when a step is refused) the
    bracketed :func:`_cruise_root` takes over, bracketed by +-vmax if needed. None when D
    has the sign of D(0) at sgn vmax too (no bracket on this side)."""
    vmax = prob.vmax
    tol = 1e-16 * (abs(prob.pd) + vmax * T)
    x, dx, ddx = 0.0, d0, dd0
    s_prev = vmax
    for _ in range(NEWTON_MAX_ITER):
        if not (ddx > 0.0):
            break
        xn = x - dx / ddx
        step = abs(xn - x)
        if not (0.0 < xn * sgn < vmax) or step > s_prev:
            break
        if step <= 1e-9 * abs(x):
            return xn  # converged (see _cruise_root)
        dn, ddn = cruise_D(prob, xn, T)
        if abs(dn) <= tol:
            return xn
        if (dn < 0.0) != (d0 < 0.0):
            return _cruise_root(prob, T, x, xn, dx, dn)
        x, dx, ddx, s_prev = xn, dn, ddn, step
    xe = sgn * vmax
    de = cruise_D(prob, xe, T)[0]
    if de == 0.0:
        return xe
    if (de < 0.0) == (d0 < 0.0):
        return None
    return _cruise_root(prob, T, x, xe, dx, de)


def cruise_fast(prob, T, knots=None):
    """Family A through the unique valid root of cruise_D: bracketed between Vc = 0 and
    +-vmax (the side the sign of D(0) points to first); None when that bracket does not give
    a valid profile (the grid search then decides)."""
    vmax = prob.vmax
    d0, dd0 = cruise_D(prob, 0.0, T)
    if d0 == 0.0:
        return None
    order = (1.0, -1.0) if d0 < 0.0 else (-1.0, 1.0)
    for sgn in order:
        x = _cruise_newton0(prob, T, sgn, d0, dd0)
        if x is None:
            continue
        if not (abs(x) >= 1e-9 * vmax):
            return None
        segs = _cruise_finish(prob, T, x, knots)
        if segs is not None:
            return segs
    return None
