"""Step 1 (minimum duration) of one 4th-order axis: every construction, the fastest kept."""

from __future__ import annotations

import math

import numpy as np

from ...errors import InvalidInputError
from ..order3 import Axis3
from ..search import golden_min
from .bangbang import BB_STARTS, bb_plan, bb_solve
from .brake import prepend
from .cruise import CRUISE_GRID, cruise4_eval, cruise4_ok
from .moving_average import MA_GRID, ma_axis, ma_profile
from .profile_check import integ4, prefix_ok, profile4_from_segs, worst_violation
from .ramped import R4_GRID, RAMPED_SKIP, r4_attempt, ramped_solve

_LOG_TOL = 1e-7  # golden-section bracket in log(j') / relative Vc


def _curve_min(f, xs, log, tol):
    """Grid + golden section over a construction's parameter x (``f(x)`` -> ``(T, how)`` or
    None): ``(grid, best)`` with ``grid`` = [(x, T or None)] sorted by x (the optimum
    included) and ``best`` = (T, how, x) or None."""
    grid = []
    best = None
    for x in xs:
        r = f(x)
        grid.append((x, r[0] if r else None))
        if r and (best is None or r[0] < best[0]):
            best = (r[0], r[1], x)
    if best is None:
        return grid, None
    k = xs.index(best[2])
    lo, hi = xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]
    if hi > lo:
        fwd, inv = (math.log, math.exp) if log else (float, float)

        def g(y):
            x = min(xs[-1], max(xs[0], inv(y)))
            r = f(x)
            return (r[0], r, x) if r else (math.inf, None, x)

        for c in golden_min(g, fwd(lo), fwd(hi), tol):
            if c[1] is not None and c[0] < best[0]:
                best = (c[0], c[1][1], c[2])
    grid.append((best[2], best[0]))
    grid.sort()
    return grid, best


class FastestSteps:
    """Step 1 of an :class:`~.axis.Axis4`: its constructions and the fastest of them."""

    # -- constructions ------------------------------------------------------------------
    def _make_prefixes(self, brake):
        """Jerk ramps (full snap) from j0 towards a smaller jerk: [(d, sn, state after)]."""
        q0, v0, a0, j0 = self.start
        vmax, amax, jmax, smax = self.lims
        if abs(j0) <= jmax:
            targets = [j0] + ([0.5 * j0, 0.0] if j0 != 0.0 else [])
        elif brake:
            targets = [math.copysign(jmax, j0), 0.0]
        else:
            return []
        out = []
        for jc in targets:
            d = abs(j0 - jc) / smax
            sn = -math.copysign(smax, j0 - jc) if d > 0.0 else 0.0
            if d > 0.0 and not brake and not prefix_ok(q0, v0, a0, j0, sn, d, vmax, amax):
                continue
            if d > 0.0:
                q, v, a, _ = integ4(d, q0, v0, a0, j0, sn)
                out.append((d, sn, (q, v, a, jc)))
            else:
                out.append((0.0, 0.0, self.start))
        return out

    def _ma(self, i, jp):
        key = (i, jp, self.brake)
        if key not in self._ma_cache:
            st1 = self._prefixes[i][2]
            self._ma_cache[key] = ma_axis(st1, self.target, self.lims, jp, self.brake)
        return self._ma_cache[key]

    def _ma_f(self, i):
        d = self._prefixes[i][0]

        def f(x):
            m = self._ma(i, x)
            return (d + m[0] + m[2].block.t_min, ("ma", i, x)) if m else None

        return f

    def _fastest(self):
        """(t_min, profile), or None. The faster of the bang-bang construction (at the
        optimum wherever it holds: measured against the LP oracle) and the snap cruise at
        +-vmax; the others only when both fail, or later (:meth:`_complete`) when a duration
        needs them. Every construction
        keeps its duration curve (``self._curves``: [(kind, f, grid)]) for other durations."""
        self._curves = []
        self._done = False
        if not self.brake:
            # where the velocity limit is reached for long: a cruise at +-vmax
            best = None  # (Vc, (T, segs))
            for vc in (self.lims[0], -self.lims[0]):
                r = cruise4_eval(*self.start, *self.target, *self.lims, vc)
                if r is not None and (best is None or r[0] < best[1][0]) and cruise4_ok(
                        self.start, self.target, self.lims, r[1]):
                    best = (vc, r)
            # the bang-bang plan (its limit homotopy only where no such cruise exists; none
            # at all where it exceeds vmax and the cruise has a length: the optimum cruises)
            cruising = best is not None and best[1][2] > 0.0
            c = self._bb_curve(self._t_ref(), homotopy=best is None, v_cruise=cruising)
            pb = None if c is None else self._build(c[1], None)
            if best is not None and (pb is None or best[1][0] < pb.duration):
                p = self._build(("cruise", best[1][1], None), None)
                self._vc = best[0]
                return p.duration, p
            if pb is not None:
                return pb.duration, pb
        return self._fastest_all()

    def _t_ref(self):
        """A duration of the right size for the bang-bang starts: the 3rd-order minimum (from
        q0, v0, a0) plus the jerk ramp time, or a rough sum of the phase times."""
        (q0, v0, a0, _), (q1, v1, a1), (vmax, amax, jmax, smax) = self.start, self.target, \
            self.lims
        try:
            self._ax3 = self._ax3_bound
            if self._ax3 is None:
                self._ax3 = Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax)
            return self._ax3.block.t_min + 2 * jmax / smax
        except InvalidInputError:
            return abs(q1 - q0) / vmax + vmax / amax + amax / jmax + jmax / smax

    def _complete(self):
        """Add the other constructions' curves (for durations the first one misses)."""
        if not self._done:
            bb = self._curves
            self._fastest_all()
            self._curves = bb + [c for c in self._curves if c[0] != ("bb",)]

    def _fastest_all(self):
        """Every construction; (t_min, profile) of the fastest, or None."""
        self._done = True
        st, tg, lims = self.start, self.target, self.lims
        vmax, _, jmax, smax = lims
        curves = []  # (T_best, kind, f, grid, how_best)
        for i in range(len(self._prefixes)):
            lo = max(abs(self._prefixes[i][2][3]), jmax * 1e-6)
            if lo > jmax:
                continue
            xs = np.geomspace(lo, jmax, MA_GRID).tolist() if lo < jmax else [jmax]
            f = self._ma_f(i)
            grid, best = _curve_min(f, xs, True, _LOG_TOL)
            curves.append((best[0] if best else math.inf, ("ma", i), f, grid, best and best[1]))
        if not self.brake:
            j0 = st[3]
            d0 = abs(j0) / smax
            sn0 = -math.copysign(smax, j0) if d0 > 0.0 else 0.0
            if abs(j0) <= jmax and (d0 == 0.0 or prefix_ok(*st, sn0, d0, vmax, lims[1])):
                st0 = integ4(d0, *st, sn0) if d0 > 0.0 else st
                st0 = (st0[0], st0[1], st0[2], 0.0)

                def f_r4(x, st0=st0, d0=d0, sn0=sn0):
                    r = r4_attempt(st0, tg, lims, x)
                    return (d0 + r[0], ("r4", d0, sn0, r[1], x)) if r else None

                xs = np.geomspace(jmax * 1e-3, jmax, R4_GRID).tolist()
                grid, best = _curve_min(f_r4, xs, True, _LOG_TOL)
                curves.append((best[0] if best else math.inf, ("r4",), f_r4, grid,
                               best and best[1]))

            def f_cruise(x):
                r = cruise4_eval(*st, *tg, *lims, x)
                return (r[0], ("cruise", r[1], x)) if r else None

            g = np.concatenate([np.geomspace(1e-6, 1e-2, 4), np.linspace(0.03, 1.0, CRUISE_GRID)])
            xs = np.concatenate([-vmax * g[::-1], vmax * g]).tolist()
            grid, best = _curve_min(f_cruise, xs, False, _LOG_TOL * vmax)
            curves.append((best[0] if best else math.inf, ("cruise",), f_cruise, grid,
                           best and best[1]))
            t_ref = min([c[0] for c in curves if c[0] < math.inf], default=math.inf)
            if t_ref < math.inf and self._bb is None:  # (not again after a success: the
                # profile and self._bb stay the same solution). A start scale from the other
                # constructions; without the homotopy, which measured (33 calls) never
                # succeeded here where the plain active set did not
                c = self._bb_curve(t_ref, homotopy=False)
                if c is not None:
                    curves.append((c[0], ("bb",), None, [], c[1]))
        curves.sort(key=lambda c: c[0])
        self._curves = [(kind, f, grid) for _, kind, f, grid, _ in curves if f is not None]
        for T, _, _, _, how in curves:
            if T == math.inf:
                break
            p = self._build(how, None)
            if p is not None:
                return p.duration, p
        return None

    def _bb_curve(self, t_ref, homotopy=True, v_cruise=False):
        """The bang-bang construction with limit plateaus (both signs), and where it does
        not converge the ramped 3rd-order structure (:func:`ramped_solve`; with ``homotopy``
        only, i.e. where no cruise at +-vmax exists): (T, how) or None; longer durations come
        from :meth:`_bb_at` (one more arc)."""
        st, tg, lims = self.start, self.target, self.lims
        smax = lims[3]
        best = None
        # the equal-quarters start first for both signs (measured: where a solution exists it
        # converges, for one sign only), the other starts only when neither does, and not
        # beside a cruise at +-vmax (measured: 0 of 395 such calls found a plan with them, on
        # the benchmark moves and 580 random ones)
        for starts in (BB_STARTS[:1],) if v_cruise else (BB_STARTS[:1], BB_STARTS[1:]):
            for sg in (1.0, -1.0):
                ts = bb_solve(st, tg, lims, sg * smax, t_ref, starts=starts)
                if ts is not None and v_cruise:
                    w = worst_violation(st, [[sg * smax * (-1) ** k, t, []]
                                              for k, t in enumerate(ts)], lims)
                    if w is not None and w[1] == 1:
                        ts = None
                r = None if ts is None else bb_plan(st, tg, lims, ts, sg * smax, homotopy)
                if r is not None and (best is None or r[0] < best[2][0]):
                    best = (sg, ts, r)
            if best is not None:
                break
        ax3 = self._ax3
        if homotopy and ax3 is not None and not ax3.brake and (
                best is None or best[2][0] > ax3.block.t_min + max(
                    RAMPED_SKIP[0] * lims[2] / smax, RAMPED_SKIP[1] * ax3.block.t_min)):
            # also where the bang-bang plan holds: its greedy active set can end in a longer
            # structure (measured: up to 1.75x the LP bound where this one is at it). Not
            # where it is near the 3rd-order minimum T3 (a lower bound of any 4th-order
            # duration): measured, where both hold, bang-bang is at T3 + 0.5 ... 1.5 jmax/smax
            # and never longer than the ramped one; where bang-bang was longer, by 70 and 400
            # jmax/smax
            self._ax3 = None  # (tried once)
            c = ax3.block._profiles[ax3.block.t_min]
            r = ramped_solve(st, tg, lims, list(c.t), list(c.j))
            if r is not None and (best is None or r[0] < best[2][0]):
                best = (1.0, None, r)
        if best is None:
            return None
        sg, _, r0 = best
        self._bb = (sg * smax, r0[2], {r0[0]: r0[2]})  # snap, arcs, continuation cache
        return r0[0], ("bb", r0[1], r0[2], sg * smax)

    def _build(self, how, T):
        """The profile of construction ``how``: its own duration (T None) or, for a moving
        average, the 3rd-order part re-planned to make it T."""
        st, tg, lims = self.start, self.target, self.lims
        if how[0] == "ma":
            _, i, jp = how
            m = self._ma(i, jp)
            if m is None:
                return None
            d, sn, st1 = self._prefixes[i]
            p = ma_profile(st1, tg, lims, m, None if T is None else T - d)
            if p is None:
                return None
            return prepend(st, d, sn, p, self.brake and abs(st[3]) > lims[2])
        if how[0] == "r4":
            _, d0, sn0, segs, _ = how
            pre = [(d0, sn0)] if d0 > 0.0 else []
            p = profile4_from_segs(*st, *tg, pre + segs, lims, "ramped-3rd-order")
        elif how[0] == "bb":
            p = profile4_from_segs(*st, *tg, how[1], lims, "bang-bang")
        else:
            p = profile4_from_segs(*st, *tg, how[1], lims, "snap-cruise")
            if not cruise4_ok(st, tg, lims, how[1]):
                return None
        return p
