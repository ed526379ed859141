"""Step 2 (a given duration) of one 4th-order axis: each construction along its parameter."""

from __future__ import annotations

import math

import numpy as np

from ...errors import InvalidInputError
from ..order3 import illinois
from ..state_profile import StateProfile
from .bangbang import BB_STEPS, bb_longer
from .brake import alt_t_min, join
from .cruise import cruise4_eval
from .profile_check import post_brake_ok, profile4_from_segs

# Illinois on a construction's duration curve: at most CURVE_ROOT_EVALS evaluations a bracket
# (measured, tests/test_corpus.py and the core tests: every root found took at most 17; a
# bracket around a jump of the curve instead bisects to one ulp, 45-95 evaluations, and then
# misses anyway). The root found is checked against T either way: the cap only ends a search
# that would have missed. One search of a curve (its finer grids included) evaluates it at
# most CURVE_CALL_EVALS times (measured: at most 32 on the corpus and the core tests; the
# finer grids, 8 points and a search in each bracket, two levels deep, could take ~3,000 a
# bracket on a curve that fails in stretches).
CURVE_ROOT_EVALS = 32
CURVE_CALL_EVALS = 256


def jump_of(grid_pair, seen, T):
    """The durations on both sides of the narrowest sign change of ``t - T`` among the
    points a search of one bracket evaluated (``seen``: {x: (t, how)}): ``(t_lo, t_hi)``."""
    pts = sorted([*grid_pair, *((x, r[0]) for x, r in seen.items())])
    best = None
    for (xa, ta), (xb, tb) in zip(pts, pts[1:], strict=False):
        if (ta - T) * (tb - T) <= 0.0 and (best is None or xb - xa < best[0]):
            best = (xb - xa, min(ta, tb), max(ta, tb))
    return None if best is None else best[1:]


def curve_at(f, grid, T, depth=2, jumps=None, budget=None):
    """The parameter along a construction whose duration is ``T``: Illinois regula falsi
    (:func:`~..order3.illinois`, at most CURVE_ROOT_EVALS evaluations) between two grid
    points that bracket it; where the construction fails inside the bracket, a finer grid
    there (``depth`` levels of 8 points). Where the search ends on a jump of the curve (its
    durations on both sides of T, none at it) no finer grid: a jump stays one at any spacing.
    ``jumps`` ({bracket: (t_lo, t_hi)}, kept by the caller per curve) records such a jump, and
    a later T strictly inside one is not searched for again in that bracket (the candidate
    search of a time sync asks one axis for dozens of durations inside the same jump).
    At most CURVE_CALL_EVALS evaluations of ``f`` in all (``budget``: [left], shared by the
    finer grids); then None.
    ``(T', how)`` with ``|T' - T| <= 1e-12 max(1, T)``, or None."""
    tol = 1e-12 * max(1.0, T)
    budget = [CURVE_CALL_EVALS] if budget is None else budget

    def fb(x):
        budget[0] -= 1
        return f(x)

    for (xa0, ta), (xb0, tb) in zip(grid, grid[1:], strict=False):
        if budget[0] <= 0:
            return None
        if ta is None or tb is None or (ta - T) * (tb - T) > 0.0:
            continue
        known = None if jumps is None else jumps.get((xa0, xb0))
        if known is not None and known[0] < T < known[1]:
            continue
        seen = {}
        failed = []

        def g(x, seen=seen, failed=failed):
            r = fb(x)
            if r is None:
                failed.append(x)
                return None
            seen[x] = r
            return r[0] - T

        cap = min(CURVE_ROOT_EVALS, budget[0])
        x = illinois(g, xa0, xb0, ta - T, tb - T, 0.1 * tol, cap)
        r = None if x is None else seen.get(x) or fb(x)
        if r is not None and abs(r[0] - T) <= tol:
            return r
        if jumps is not None and x is not None and not failed and cap == CURVE_ROOT_EVALS:
            jump = jump_of(((xa0, ta), (xb0, tb)), seen, T)
            if jump is not None:
                jumps[(xa0, xb0)] = jump
        if depth > 0 and failed and budget[0] > 0:
            fine = [(xa0, ta)]
            for x in np.linspace(xa0, xb0, 10)[1:-1].tolist():
                r = fb(x) if budget[0] > 0 else None
                fine.append((x, r[0] if r else None))
            fine.append((xb0, tb))
            r = curve_at(f, fine, T, depth - 1, jumps, budget)
            if r is not None:
                return r
    return None


def _with_duration(p, T):
    """``p`` with its last knot moved to exactly ``T`` (a shift of at most ~1e-12 T)."""
    if p.duration == T:
        return p
    t = p.t.copy()
    t[-1] = T
    return StateProfile(t=t, q=p.q, v=p.v, a=p.a, j=p.j, u=p.u, order=4, n_brake=p.n_brake,
                        limits=p.limits, kind=p.kind, direction=p.direction)


class DurationSteps:
    """Step 2 of an :class:`~.axis.Axis4`: a profile at a given duration."""

    # -- other durations ----------------------------------------------------------------
    def _bb_at(self, T, direct):
        """The bang-bang optimum stretched to ``T`` by one more arc: in one step from the
        nearest duration solved below T (``direct``), or by continuation from there in steps
        of at most 25 % (at most BB_STEPS; called after the direct attempt missed, so not
        where that is one step)."""
        if self._bb is None or self.profile.kind != "bang-bang":
            return None
        s, _, cache = self._bb
        below = [d for d in cache if d <= T]
        if not below:
            return None
        d = max(below)
        arcs = cache[d]
        if direct:
            r = bb_longer(self.start, self.target, self.lims, s, arcs, T)
            if r is None:
                return None
            cache[T] = r[2]
            return _with_duration(profile4_from_segs(*self.start, *self.target, r[1],
                                                      self.lims, "bang-bang"), T)
        n = min(BB_STEPS, max(1, math.ceil(math.log(T / d) / math.log(1.25))))
        if n == 1:  # one step: the direct attempt's call (same arcs, same T), which missed
            return None
        for k in range(1, n + 1):
            t_k = T if k == n else d * (T / d) ** (k / n)
            r = bb_longer(self.start, self.target, self.lims, s, arcs, t_k)
            if r is None:
                return None
            arcs = r[2]
            cache[t_k] = arcs
        return _with_duration(profile4_from_segs(*self.start, *self.target, r[1], self.lims,
                                                  "bang-bang"), T)

    def _ma_at(self, T):
        """A moving average at a few fixed j' (jmax, jmax/2, ... jmax/8) whose 3rd-order part
        takes the rest of ``T`` (3rd-order step 2): cheap, and for any duration its part
        reaches."""
        jmax = self.lims[2]
        for i in range(len(self._prefixes)):
            for jp in (jmax, jmax / 2, jmax / 4, jmax / 8):
                m = self._ma(i, jp)
                if m is None:
                    continue
                T3 = T - self._prefixes[i][0] - m[0]
                if T3 < m[2].block.t_min or m[2].block.is_blocked(T3):
                    continue
                p = self._build(("ma", i, jp), T)
                if p is not None and (not p.n_brake or post_brake_ok(p)):
                    return p
        return None

    def _cruise_at(self, T):
        """The snap cruise of the optimum at a lower velocity so that it takes ``T``: a
        bracket on |Vc| halving from vmax (at most 60 points), then regula falsi."""
        st, tg, lims = self.start, self.target, self.lims

        def f(x):
            r = cruise4_eval(*st, *tg, *lims, x)
            return (r[0], ("cruise", r[1], x)) if r else None

        prev = (self._vc, self.t_min)
        for k in range(1, 61):  # |Vc| down to vmax 2^-60: durations up to ~1e18 t_min
            x = self._vc * 0.5**k
            r = f(x)
            if r is None:
                continue
            if r[0] >= T:
                hit = curve_at(f, sorted([prev, (x, r[0])]), T)
                if hit is None:
                    return None
                p = self._build(hit[1], None)
                return None if p is None else _with_duration(p, T)
            prev = (x, r[0])
        return None

    def _ma_members(self):
        """The moving-average plans on the grids: [(how, offset, Block of the 3rd order)]."""
        out = []
        for i in range(len(self._prefixes)):
            for x in sorted({x for kind, _, grid in self._curves if kind == ("ma", i)
                             for x, T in grid if T is not None}):
                m = self._ma(i, x)
                out.append((("ma", i, x), self._prefixes[i][0] + m[0], m[2].block))
        return out

    def reach_points(self):
        """Durations at which a range this joint reaches begins (sorted)."""
        self.solve()
        self._complete()
        if self._sub is not None:
            tb = self._brake_piece.duration
            pts = [tb + x for x in self._sub.reach_points()]
            for piece, sub in self._lifted_alts():
                pts += [piece.duration + x for x in sub.reach_points()]
            return sorted(p for p in pts if p >= self.t_min)
        pts = {self.t_min}
        for _, _, grid in self._curves:
            pts.update(t for _, t in grid if t is not None)
        for _, off, blk in self._ma_members():
            pts.add(off + blk.t_min)
            pts.update(off + iv.right for iv in blk.blocked)
        alt = self._still_braking()
        if alt is not None:
            pts.update(alt.reach_points())
        return sorted(p for p in pts if p >= self.t_min)

    def at(self, T):
        """A profile of duration ``T`` [s], or None where no construction reaches it (a plan
        with a brake also only where it holds the limits after its brake)."""
        self.solve()
        p = self._at(T)
        if p is not None and p.n_brake and not post_brake_ok(p):
            p = None
        for piece, sub in self._lifted_alts() if p is None else []:
            if T < alt_t_min((piece, sub)):
                continue
            q = sub.at(T - piece.duration)
            if q is not None:
                p = _with_duration(join(piece, q), T)
                if post_brake_ok(p):
                    return p
                p = None
        return p

    def _at(self, T):
        if abs(T - self.t_min) <= 1e-12 * max(1.0, T):
            return _with_duration(self.profile, T)
        if T < self.t_min:
            return None
        if self._min_alt is not None:  # the minimum's lifted brake first, where it reaches T
            piece, sub = self._min_alt
            q = sub.at(T - piece.duration)
            if q is not None:
                p = _with_duration(join(piece, q), T)
                if post_brake_ok(p):
                    return p
        if self._sub is not None:
            p = self._sub.at(T - self._brake_piece.duration)
            return None if p is None else _with_duration(join(self._brake_piece, p), T)
        p = self._bb_at(T, True) if self._vc is None else self._cruise_at(T)
        if p is None:
            p = self._ma_at(T)
        if p is None and self._vc is None:
            p = self._bb_at(T, False)
        if p is not None:
            return p
        for _, f, grid in self._curves:
            r = curve_at(f, grid, T, jumps=self._jumps.setdefault(f, {}))
            if r is not None:
                p = self._build(r[1], None)
                if p is not None:
                    return _with_duration(p, T)
        if not self._done:
            n = len(self._curves)
            self._complete()
            for _, f, grid in self._curves[n:]:
                r = curve_at(f, grid, T, jumps=self._jumps.setdefault(f, {}))
                if r is not None:
                    p = self._build(r[1], None)
                    if p is not None:
                        return _with_duration(p, T)
        for how, off, blk in self._ma_members():
            if not blk.is_blocked(T - off):
                p = self._build(how, T)
                if p is not None:
                    return p
        alt = self._still_braking()
        return None if alt is None else alt.at(T)

    def _still_braking(self):
        """After a brake the state may sit on a limit where no construction without a brake
        starts: the moving-average brake plan (which may leave the limits within its first
        window) from there, for the durations the others miss. None otherwise."""
        if not self._after_brake:
            return None
        if self._alt is None:
            try:
                self._alt = type(self)(*self.start, *self.target, *self.lims, force_brake=True)
            except InvalidInputError:
                self._after_brake = False
                return None
        return self._alt
