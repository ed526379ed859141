"""Step 2 (a given duration): the one-parameter families (cruise, UDUD without plateaus,
step-1 profiles under lowered limits) with bracketed, iteration-bounded searches
(:func:`plan_duration3`).
"""

from __future__ import annotations

from ...errors import BlockedDurationError, InvalidInputError
from .cruise import GRID_FINE, cruise_fast, cruise_solve_grid
from .polynomials import poly_udud_T, y_udud_T
from .profile_check import build_profile, knot_profile, validate_segments
from .roots import bisect, real_roots
from .step1 import Problem

_FAMILY_SCALES = {
    # name: exponents (e_vup, e_vdown, e_aup, e_adown, e_j): the limits are scaled by
    # 2^(e x), x <= 0
    "reduced-jerk": (0.0, 0.0, 0.0, 0.0, 1.0),
    "reduced-acceleration": (0.0, 0.0, 1.0, 1.0, 0.0),
    "reduced-lower-acceleration": (0.0, 0.0, 0.0, 1.0, 0.0),
    "reduced-upper-acceleration": (0.0, 0.0, 1.0, 0.0, 0.0),
    "reduced-jerk+acceleration": (0.0, 0.0, 1.0, 1.0, 1.0),
    "reduced-upper-velocity": (1.0, 0.0, 0.0, 0.0, 0.0),
    "reduced-lower-velocity": (0.0, 1.0, 0.0, 0.0, 0.0),
    "time-scaled-limits": (1.0, 1.0, 2.0, 2.0, 3.0),
}


_X_GRID = (
    -0.01,
    -0.03,
    -0.06,
    -0.1,
    -0.15,
    -0.2,
    -0.3,
    -0.4,
    -0.55,
    -0.75,
    -1.0,
    -1.4,
    -2.0,
    -3.0,
    -4.5,
    -6.5,
    -9.0,
    -13.0,
    -20.0,
    -30.0,
)


def _family_cands(prob, x, ex):
    """Step-1 candidates under the lowered limits of family ``ex`` at parameter x, one per
    structure (direction, reached limits): {key: candidate}."""
    evu, evd, eau, ead, ej = ex
    vu, vd = prob.vmax * 2.0 ** (evu * x), prob.vdn * 2.0 ** (evd * x)
    au, ad = prob.amax * 2.0 ** (eau * x), prob.adn * 2.0 ** (ead * x)
    if not (-vd <= prob.vf <= vu and -ad <= prob.af <= au):
        return {}
    p = Problem(
        prob.pd,
        prob.v0,
        prob.a0,
        prob.vf,
        prob.af,
        vu,
        au,
        prob.jmax * 2.0 ** (ej * x),
        vdn=vd,
        adn=ad,
    )
    p.vtol, p.atol = prob.vtol, prob.atol
    out = {}
    # structures: (direction, reached limits, rank by duration among equal structures)
    cs = sorted(p.solve_all(), key=lambda c: c.dur)
    for c in cs:
        r = 0
        while (c.dirn, c.lim, r) in out:
            if abs(out[(c.dirn, c.lim, r)].dur - c.dur) <= 1e-12 * max(1.0, c.dur):
                break
            r += 1
        out.setdefault((c.dirn, c.lim, r), c)
        if "min" not in out:
            out["min"] = c
    return out


def _structure_at_duration(prob, T, ex, k, x_lo, x_hi, f_lo, f_hi):
    """Structure ``k`` of :func:`_family_cands` bisected (bracketed, bounded) between x_lo
    and x_hi, where its duration minus T changes sign (f_lo, f_hi), to duration T: its
    validated segments, or None."""

    def f(xx):
        cc = _family_cands(prob, xx, ex).get(k)
        return None if cc is None else cc.dur - T

    xr = bisect(f, x_lo, x_hi, f_lo, f_hi)
    if xr is None:
        return None
    cc = _family_cands(prob, xr, ex).get(k)
    if cc is None or abs(cc.dur - T) > 1e-12 * max(1.0, T):
        return None
    segs = [(d, jk) for d, jk in zip(cc.t, cc.j, strict=False)]
    return segs if validate_segments(prob, segs) else None


def _limit_family_solve(prob, T, ex):
    """Family: step-1 profiles (each structure followed separately) under lowered limits
    (scaled by 2^(e x), x <= 0); x found by a bracketed bisection so that the duration of one
    structure is T. Segments or None."""
    prev = _family_cands(prob, 0.0, ex)
    x_prev = 0.0
    if not prev or min(c.dur for c in prev.values()) > T:
        return None
    for x in _X_GRID:
        cur = _family_cands(prob, x, ex)
        keys = sorted(cur, key=lambda k: k != "min")  # the fastest one first
        for k in keys:
            c = cur[k]
            cp = prev.get(k)
            if cp is None:
                continue
            fa, fb = cp.dur - T, c.dur - T
            if (fa < 0.0) == (fb < 0.0) and fa != 0.0 and fb != 0.0:
                continue

            segs = _structure_at_duration(prob, T, ex, k, x, x_prev, fb, fa)
            if segs is not None:
                return segs
        # structures that ended between x_prev and x: follow each to its end (bisection on
        # existence) and look for the duration there
        for k, cp in prev.items():
            if k in cur or k == "min":
                continue
            a_, b_ = x_prev, x
            c_end = cp
            for _ in range(60):
                m = 0.5 * (a_ + b_)
                cm = _family_cands(prob, m, ex).get(k)
                if cm is None:
                    b_ = m
                else:
                    a_, c_end = m, cm
            fa, fb = cp.dur - T, c_end.dur - T
            if a_ == x_prev or (fa < 0.0) == (fb < 0.0):
                continue

            segs = _structure_at_duration(prob, T, ex, k, a_, x_prev, fb, fa)
            if segs is not None:
                return segs
        if not cur:
            return None
        prev, x_prev = cur, x
        if min(c.dur for c in cur.values()) > T + 10.0 * T:
            break
    return None


def _udud_solve(prob, T):
    """Fixed duration T with the four-phase UDUD profile (no plateaus), both directions:
    a cubic in t0 (closed-form coefficients), t2 from the velocity equation."""
    for J in (prob.jmax, -prob.jmax):
        S1 = (T + (prob.af - prob.a0) / J) / 2
        S2 = (T - (prob.af - prob.a0) / J) / 2
        if S1 < 0.0 or S2 < 0.0:
            continue
        c = poly_udud_T(prob.pd, prob.v0, prob.a0, prob.vf, prob.af, J, T)
        for x in real_roots(c, max(T, 1e-300)):
            if not (0.0 <= x <= S1):
                continue
            try:
                y = y_udud_T(prob.v0, prob.a0, prob.vf, prob.af, J, T, x)
            except ZeroDivisionError:
                continue
            if not (0.0 <= y <= S2):
                continue
            segs = [(x, J), (y, -J), (S1 - x, J), (S2 - y, -J)]
            if validate_segments(prob, segs):
                return segs
    return None


def plan_duration3(ax, T, index=None):
    blk = ax.block
    if blk is None and not ax.below(T):
        blk = ax.solve()
    if blk is not None:  # (else T lies above every candidate: reachable, none of them)
        tol = 1e-12 * max(1.0, T)
        iv = blk.interval_of(T)
        if iv is not None and not (abs(T - blk.t_min) <= tol):
            raise BlockedDurationError(
                T, blk.t_min, [(b.left, b.right) for b in blk.blocked], iv, index
            )
        # a step-1 candidate of (nearly) that duration
        for d, c in blk._profiles.items():
            if abs(d - T) <= tol:
                return ax.profile_of(c)
    Tm = T - ax.tb
    pr = ax.prob
    if pr.pd == 0.0 and pr.v0 == 0.0 and pr.a0 == 0.0 and pr.vf == 0.0 and pr.af == 0.0:
        # at rest on the target: stand still
        q0, v0, a0 = ax.start
        q1, v1, a1 = ax.target
        return build_profile(q0, v0, a0, q1, v1, a1, ax.brake, [Tm], [0.0], ax.lims,
                             kind="stand-still")
    kn: list | None = None if ax.brake else []  # (with a brake build_profile integrates after it)
    segs = cruise_fast(pr, Tm, kn)  # (_cruise_solve, written out)
    if segs is None:
        segs = cruise_solve_grid(pr, Tm, GRID_FINE)
    kind = "cruise"
    if kn:
        # the knots the cruise's validation integrated, as build_profile would
        t, ps, v, a, j = kn[0]
        q0 = ax.start[0]
        q1, v1, a1 = ax.target
        q = [q0]
        q += [q0 + x for x in ps[1:]]
        return knot_profile(t, q, v, a, j, 0, q1, v1, a1, ax.lims, kind, 0)
    overflow = False
    try:
        if segs is None:
            segs = _udud_solve(ax.prob, Tm)
            kind = "UDUD/NONE"
        if segs is None:
            for kind, ex in _FAMILY_SCALES.items():  # noqa: B007 (kind is used after the loop)
                segs = _limit_family_solve(ax.prob, Tm, ex)
                if segs is not None:
                    break
    except OverflowError:  # powers of a duration this long leave the float range
        segs, overflow = None, True
    if segs is None:
        blk = ax.solve()
        raise InvalidInputError(
            "duration",
            T,
            f"a duration >= {blk.t_min!r} s outside the blocked intervals",
            detail="too long for the fixed-duration search in floating point (its polynomials "
            "overflow)" if overflow else "reachable, but no profile of this duration was found: "
            "a shape not covered yet by the fixed-duration search; please report the input",
        )
    q0, v0, a0 = ax.start
    q1, v1, a1 = ax.target
    return build_profile(
        q0,
        v0,
        a0,
        q1,
        v1,
        a1,
        ax.brake,
        segs,
        None,
        ax.lims,
        kind=kind,
        direction=0,
    )
