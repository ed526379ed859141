"""Step 1 (minimum duration): the UDDU profile families of one problem after the brake,
solved per combination of reached limits, with the bounds that skip structures and joints
that cannot matter (:class:`Problem`).
"""

from __future__ import annotations

import math

from .cruise import cruise_D
from .polynomials import poly_acc0, poly_acc0acc1, poly_acc1, poly_none
from .profile_check import A_PREC, ACC0, ACC1, END_REL, V_PREC, VEL, ProblemCheck, integ3
from .roots import EPS, real_roots


def _half_in(d0, d1, d2, v0, a0, J):
    """Position after (d0, +J), (d1, 0), (d2, -J) from (0, v0, a0) (integ3 written out)."""
    p = 0.0 + d0 * (v0 + d0 * (a0 * 0.5 + d0 * J / 6.0))
    v = v0 + d0 * (a0 + d0 * J * 0.5)
    a = a0 + d0 * J
    p, v = p + d1 * (v + d1 * (a * 0.5 + d1 * 0.0 / 6.0)), v + d1 * (a + d1 * 0.0 * 0.5)
    return p + d2 * (v + d2 * (a * 0.5 + d2 * -J / 6.0))


def _half_out(d0, d1, d2, vM, J):
    """Position after (d0, -J), (d1, 0), (d2, +J) from (0, vM, 0) (integ3 written out)."""
    q = 0.0 + d0 * (vM + d0 * (0.0 * 0.5 + d0 * -J / 6.0))
    w = vM + d0 * (0.0 + d0 * -J * 0.5)
    b = 0.0 + d0 * -J
    q, w = q + d1 * (w + d1 * (b * 0.5 + d1 * 0.0 / 6.0)), w + d1 * (b + d1 * 0.0 * 0.5)
    return q + d2 * (w + d2 * (b * 0.5 + d2 * J / 6.0))


def tent(v0, A, v1, B, vc, T):
    """Integral over [0, T] of max(0, min(vc, v0 + A t, v1 + B (T - t))) (A, B > 0)."""
    if T <= 0.0 or vc <= 0.0:
        return 0.0
    # where both lines are positive
    ta = -v0 / A if v0 < 0.0 else 0.0
    tb = T + v1 / B if v1 < 0.0 else T
    if not (ta < tb):
        return 0.0
    tx = (v1 + B * T - v0) / (A + B)  # the lines cross
    tx = ta if tx < ta else (tb if tx > tb else tx)
    l1a, l1x = v0 + A * ta, v0 + A * tx
    l2x, l2b = v1 + B * (T - tx), v1 + B * (T - tb)
    area = 0.5 * (l1a + l1x) * (tx - ta) + 0.5 * (l2x + l2b) * (tb - tx)
    # minus the part above vc
    tc1 = (vc - v0) / A
    tc2 = T - (vc - v1) / B
    tc1 = ta if tc1 < ta else tc1
    tc2 = tb if tc2 > tb else tc2
    if tc1 < tc2:
        ty = (v1 + B * T - v0) / (A + B)
        ty = tc1 if ty < tc1 else (tc2 if ty > tc2 else ty)
        e1a, e1y = v0 + A * tc1 - vc, v0 + A * ty - vc
        e2y, e2b = v1 + B * (T - ty) - vc, v1 + B * (T - tc2) - vc
        area -= 0.5 * (e1a + e1y) * (ty - tc1) + 0.5 * (e2y + e2b) * (tc2 - ty)
    return area


def one_sign_beyond(c, lo, hi, theta):
    """True when the quartic ``c`` (5 coefficients, highest first) keeps one sign on
    [lo, hi] with |value| > theta there: its Bernstein coefficients on the interval (its
    values there are convex combinations of them) all beyond +-theta, theta raised by 1e-9
    of the magnitude of its terms (far above the rounding of this computation)."""
    c0, c1, c2, c3, c4 = c
    # Taylor coefficients at lo (synthetic division): g(s) = f(lo + s)
    b1 = c1 + lo * c0
    b2 = c2 + lo * b1
    b3 = c3 + lo * b2
    g0 = c4 + lo * b3
    b1 += lo * c0
    b2 += lo * b1
    g1 = b3 + lo * b2
    b1 += lo * c0
    g2 = b2 + lo * b1
    g3 = b1 + lo * c0
    w = hi - lo
    f1 = g1 * w
    w2 = w * w
    f2 = g2 * w2
    f3 = g3 * w2 * w
    f4 = c0 * w2 * w2
    # the Bernstein coefficients of g(w x), x in [0, 1]
    x = abs(lo) if abs(lo) > abs(hi) else abs(hi)
    theta += 1e-9 * ((((abs(c0) * x + abs(c1)) * x + abs(c2)) * x + abs(c3)) * x + abs(c4))
    if g0 > theta:
        return (g0 + 0.25 * f1 > theta and g0 + 0.5 * f1 + f2 / 6.0 > theta
                and g0 + 0.75 * f1 + 0.5 * f2 + 0.25 * f3 > theta
                and g0 + f1 + f2 + f3 + f4 > theta)
    if g0 < -theta:
        return (g0 + 0.25 * f1 < -theta and g0 + 0.5 * f1 + f2 / 6.0 < -theta
                and g0 + 0.75 * f1 + 0.5 * f2 + 0.25 * f3 < -theta
                and g0 + f1 + f2 + f3 + f4 < -theta)
    return False


# Which roots of the plateau-free quartics check() can accept (see Problem.root_window).
# On each family (the final velocity and acceleration met by construction) the quartic is
# K (P(t) - pd), P the final position: K = 48 J^3 t (NONE), 24 J^2 aM (ACC0), 24 J^2 am
# (ACC1). check() bounds the accelerations at the knots, so an acceptable root lies in an
# interval [lo, hi]; where the quartic keeps one sign there with |value| > |K| tol, every
# point of it misses pd by more than the position error check() accepts: no root (neither
# an exact one nor a nearly-real one of the eigenvalue fall-back) would be kept.
def no_root_none(c, H, win):
    """NONE (jerks +J, -J, +J; t the middle one): the peak acceleration
    aP = H / (2 t) + jm t / 2 <= ahi and the trough aP - jm t >= alo (mirrored frame, H
    the mirrored h of fam_none_acc): t between the roots of jm t^2 - 2 ahi t + H and of
    jm t^2 + 2 alo t - H."""
    jm, ahi, alo, _, _, _, _, _, tol = win
    d1 = ahi * ahi - jm * H
    d2 = alo * alo + jm * H
    if d1 < 0.0 or d2 < 0.0:
        return True
    r1, r2 = math.sqrt(d1), math.sqrt(d2)
    lo = max((ahi - r1) / jm, (-alo - r2) / jm, 0.0)
    hi = min((ahi + r1) / jm, (r2 - alo) / jm)
    if lo > hi:
        return True
    return one_sign_beyond(c, lo, hi, 48.0 * jm * jm * jm * hi * tol)


def no_root_acc0(c, win):
    """ACC0 (t: the ramp down from aM): t6 = (af - aM) / J + t >= 0 and the acceleration
    after it, aM - jm t >= alo (mirrored frame)."""
    jm, ahi, alo, a0, af, aM, am, dt, tol = win
    lo = (aM - af) / jm - dt
    return one_sign_beyond(c, lo if lo > 0.0 else 0.0, (aM - alo) / jm,
                            24.0 * jm * jm * aM * tol)


def no_root_acc1(c, win):
    """ACC1 (t: the first ramp up from a0): the acceleration after it a0 + jm t <= ahi and
    the ramp down to am, t2 = (a0 - am) / J + t >= 0 (mirrored frame)."""
    jm, ahi, alo, a0, af, aM, am, dt, tol = win
    lo = (am - a0) / jm - dt
    return one_sign_beyond(c, lo if lo > 0.0 else 0.0, (ahi - a0) / jm,
                            -24.0 * jm * jm * am * tol)


_ALL_POSSIBLE = (True, True, True, True)
_NONE_POSSIBLE = (False, False, False, False)


class Problem(ProblemCheck):
    """One step-1 problem and its profile families (its data and check: the base)."""

    # -- profile families ---------------------------------------------------------------
    def fam_vel(self, up):
        """Cruise at +-vmax: the two halves are closed-form velocity transitions."""
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if up:
            J, aM, am, vM = self.jmax, self.amax, -self.adn, self.vmax
        else:
            J, aM, am, vM = -self.jmax, -self.adn, self.amax, -self.vdn
        jm, atl = self.jmax, self.atol
        # first half (v0, a0) -> (vM, 0): with a hold at aM (A) or without (N); an N half
        # whose peak acceleration (the knot after segment 0, up to rounding) is beyond the
        # limit is one check() rejects: left out
        t1 = (a0 * a0 * 0.5 - aM * aM - J * (v0 - vM)) / (aM * J)
        x0, x2 = (aM - a0) / J, aM / J
        okA0 = not (min(x0, t1, x2) < 0.0)
        okN0 = False
        r = a0 * a0 / (2 * J * J) + (vM - v0) / J
        if r >= 0.0:
            ta = math.sqrt(r)
            if not (jm * ta > abs(aM) * (1.0 + 1e-9) + atl):
                n0 = ta - a0 / J
                okN0 = not (min(n0, 0.0, ta) < 0.0)
        if not (okA0 or okN0):
            return False
        # second half (vM, 0) -> (vf, af)
        t5 = -(af * af * 0.5 - am * am - J * (vf - vM)) / (am * J)
        y0 = -am / J
        y2 = y0 + af / J
        okA1 = not (min(y0, t5, y2) < 0.0)
        okN1 = False
        r = af * af / (2 * J * J) + (vM - vf) / J
        if r >= 0.0:
            tb = math.sqrt(r)
            if not (jm * tb > abs(am) * (1.0 + 1e-9) + atl):
                n2 = tb + af / J
                okN1 = not (min(tb, 0.0, n2) < 0.0)
        if not (okA1 or okN1):
            return False
        pd = self.pd
        # Ruckig's order: ACC0_ACC1_VEL, ACC1_VEL, ACC0_VEL, VEL (each half's position
        # computed once)
        pA0 = pN0 = None
        if okA1:
            qA1 = _half_out(y0, t5, y2, vM, J)
            if okA0:
                pA0 = _half_in(x0, t1, x2, v0, a0, J)
                t3 = (pd - pA0 - qA1) / vM
                if t3 >= EPS and self.check(  # (check() rejects VEL with t3 < EPS)
                        (x0, t1, x2, t3, y0, t5, y2), J, VEL | ACC0 | ACC1, up):
                    return True
            if okN0:
                pN0 = _half_in(n0, 0.0, ta, v0, a0, J)
                t3 = (pd - pN0 - qA1) / vM
                if t3 >= EPS and self.check((n0, 0.0, ta, t3, y0, t5, y2), J, VEL | ACC1, up):
                    return True
        if okN1:
            qN1 = _half_out(tb, 0.0, n2, vM, J)
            if okA0:
                if pA0 is None:
                    pA0 = _half_in(x0, t1, x2, v0, a0, J)
                t3 = (pd - pA0 - qN1) / vM
                if t3 >= EPS and self.check((x0, t1, x2, t3, tb, 0.0, n2), J, VEL | ACC0, up):
                    return True
            if okN0:
                if pN0 is None:
                    pN0 = _half_in(n0, 0.0, ta, v0, a0, J)
                t3 = (pd - pN0 - qN1) / vM
                if t3 >= EPS and self.check((n0, 0.0, ta, t3, tb, 0.0, n2), J, VEL, up):
                    return True
        return False

    def fam_acc0acc1(self, up):
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        if up:
            J, aM, am = self.jmax, self.amax, -self.adn
        else:
            J, aM, am = -self.jmax, -self.adn, self.amax
        c = poly_acc0acc1(pd, v0, a0, vf, af, J, aM, am)
        found = False
        for x in real_roots(c, abs(aM / J), -1e-3 * abs(aM / J)):
            y = (-J * (aM * x + v0 - vf) + 0.5 * a0 * a0 - aM * aM - 0.5 * af * af + am * am) / (
                J * am
            )
            t = ((aM - a0) / J, x, aM / J, 0.0, -am / J, y, (af - am) / J)
            found |= self.check(t, J, ACC0 | ACC1, up)
        return found

    def fam_none_acc(self, up, allow=(True, True, True)):
        """NONE, ACC0 and ACC1 (those ``allow`` lets through, see no_cruise_possible); a
        quartic :meth:`root_window` shows to have no acceptable root is not solved."""
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        if up:
            J, aM, am = self.jmax, self.amax, -self.adn
        else:
            J, aM, am = -self.jmax, -self.adn, self.amax
        tsc = abs(aM / J)
        lo = -1e-3 * tsc  # every root here is a duration (>= 0): far negative ones dropped
        found = False
        win = self.root_window(up)
        # NONE: t = duration of the (merged) middle segment
        h = (a0 * a0 - af * af) / (2 * J) + vf - v0
        if allow[0]:
            c = poly_none(pd, v0, a0, vf, af, J)
            if win is None or not no_root_none(c, h if up else -h, win):
                for t in real_roots(c, tsc, lo):
                    if not (t > 0.0):
                        continue
                    h0 = h / (2 * J * t)
                    tt = (h0 + t / 2 - a0 / J, 0.0, t, 0.0, 0.0, 0.0, -h0 + t / 2 + af / J)
                    found |= self.check(tt, J, 0, up)
        # ACC0
        if allow[1]:
            c = poly_acc0(pd, v0, a0, vf, af, J, aM)
            if win is None or not no_root_acc0(c, win):
                for t in real_roots(c, tsc, lo):
                    t1 = (
                        0.5
                        * (-4 * J * aM * t + 2 * J * (J * t * t - v0 + vf) + a0 * a0 - af * af)
                        / (J * aM)
                    )
                    tt = ((aM - a0) / J, t1, t, 0.0, 0.0, 0.0, (af - aM) / J + t)
                    found |= self.check(tt, J, ACC0, up)
        # ACC1
        if allow[2]:
            c = poly_acc1(pd, v0, a0, vf, af, J, am)
            if win is None or not no_root_acc1(c, win):
                for t in real_roots(c, tsc, lo):
                    t5 = (
                        -J * (J * t * t + 2 * a0 * t + v0 - vf)
                        - 0.5 * a0 * a0
                        - 0.5 * af * af
                        + am * am
                    ) / (J * am)
                    tt = (t, 0.0, (a0 - am) / J + t, 0.0, 0.0, t5, (af - am) / J)
                    found |= self.check(tt, J, ACC1, up)
        return found

    def root_window(self, up):
        """What bounds the durations of an acceptable NONE / ACC0 / ACC1 candidate of this
        direction, for the :func:`no_root_none` family of tests: ``(jm, ahi, alo, a0, af,
        aM, am, dt, tol)`` in the mirrored frame (direction up: +jm first), the acceleration
        limits widened by 1e-6 of the limit (far beyond check()'s tolerances and rounding),
        ``dt`` the same margin in time, ``tol`` twice the largest final position error
        check() accepts; None (no test) where a start velocity or a boundary acceleration is
        outside the limits (the duration bound of :meth:`no_cruise_pair` needs them inside).
        """
        vtl, atl = self.vtol, self.atol
        vhi, vlo = self.vmax + vtl, -self.vdn - vtl
        ahi, alo = self.amax + atl, -self.adn - atl
        v0, a0, af = self.v0, self.a0, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        jm = self.jmax
        tol = self._tol2
        if tol is None:
            # the largest duration of such a candidate (see no_cruise_pair)
            vlim = max(vhi, -vlo)
            t_e = 5.0 * (ahi - alo) / jm + 2.0 * (2.0 * vlim + abs(v0) + abs(self.vf)) / min(
                self.amax, self.adn)
            tol = self._tol2 = 2.0 * self.end_tolerances(t_e)[0]
        da = 1e-6 * max(self.amax, self.adn)
        dt = 1e-6 * (self.amax + self.adn) / jm
        if up:
            return (jm, ahi + da, alo - da, a0, af, self.amax, -self.adn, dt, tol)
        return (jm, da - alo, -ahi - da, -a0, -af, self.adn, -self.amax, dt, tol)

    def fam_fallbacks(self, up):
        """Degenerate structures (numerical edge cases: zero-length phases)."""
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        J, aM, am, vM = self._dir(up)
        s = 1.0 if up else -1.0
        r = (a0 * a0 + af * af) / 2 + J * (vf - v0)
        if r >= 0:
            h0 = s * math.sqrt(r)
            if self.check(((h0 - a0) / J, 0.0, (h0 - af) / J, 0.0, 0.0, 0.0, 0.0), J, 0, up):
                return True
        if self.check(((af - a0) / J, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), J, 0, up):
            return True
        if 2 * a0 * J != 0.0:  # (a0 != 0, and the product not below the float range)
            t = (
                0.0,
                (af * af - a0 * a0 + 2 * J * (vf - v0)) / (2 * a0 * J),
                (a0 - af) / J,
                0.0,
                0.0,
                0.0,
                0.0,
            )
            if self.check(t, J, ACC0, up):
                return True
        t = (
            (aM - a0) / J,
            (a0 * a0 + af * af - 2 * aM * aM + 2 * J * (vf - v0)) / (2 * aM * J),
            (aM - af) / J,
            0.0,
            0.0,
            0.0,
            0.0,
        )
        if self.check(t, J, ACC0, up):
            return True
        tm = (aM - am) / J
        t = (
            (aM - a0) / J,
            (a0 * a0 - af * af) / (2 * aM * J) + (vf - v0 + J * tm * tm) / aM - 2 * tm,
            tm,
            0.0,
            0.0,
            0.0,
            (af - am) / J,
        )
        if self.check(t, J, ACC0, up):
            return True
        # cruise at vM entered with a ramp down only / first ramp skipped
        r = af * af / (2 * J * J) + (vM - vf) / J
        if r >= 0.0:
            h1 = math.sqrt(r)
            for first in ((-a0 / J, 0.0, 0.0), (0.0, 0.0, a0 / J)):
                if self.check_cruise(first, (h1, 0.0, h1 + af / J), J, vM, up, VEL):
                    return True
        t5 = -(af * af * 0.5 - am * am + J * (vM - vf)) / (am * J)
        if self.check_cruise(
            (0.0, 0.0, a0 / J), (-am / J, t5, -am / J + af / J), J, vM, up, VEL | ACC1
        ):
            return True
        return False

    def check_cruise(self, h1, h2, J, vM, up, lim):
        t3 = self._cruise_t3(h1, h2, J, vM)
        return self.check((h1[0], h1[1], h1[2], t3, h2[0], h2[1], h2[2]), J, lim, up)

    def _cruise_t3(self, h1, h2, J, vM):
        """The cruise at vM between the halves h1 (jerks J, 0, -J from the start state) and
        h2 (-J, 0, J to the target) that fills the displacement."""
        p, v, a = integ3(h1[0], 0.0, self.v0, self.a0, J)
        p, v, a = integ3(h1[1], p, v, a, 0.0)
        p, v, a = integ3(h1[2], p, v, a, -J)
        q, w, b = integ3(h2[0], 0.0, vM, 0.0, -J)
        q, w, b = integ3(h2[1], q, w, b, 0.0)
        q, w, b = integ3(h2[2], q, w, b, J)
        return (self.pd - p - q) / vM

    def solve_all(self):
        """All structures of both directions (no early exits), then the fallbacks."""
        for u in (True, False):
            self.fam_none_acc(u)
            self.fam_acc0acc1(u)
            self.fam_vel(u)
        if not self.cands:
            for u in (True, False):
                if self.fam_fallbacks(u):
                    break
        return self.cands

    def no_cruise_possible(self, up):
        """Which candidates without a velocity plateau of this direction can pass
        :meth:`check`: (NONE, ACC0, ACC1, ACC0_ACC1) as booleans; for a False one every root
        would be rejected, so its polynomial need not be solved (a cheap, conservative
        bound: True when unsure).

        Such a candidate holds |v| <= vlim at every knot and velocity extremum, so
        |pd| <= vlim * duration (+ the end tolerance). Its duration is bounded by its
        structure: the jerk phases by the acceleration range they cross (between checked
        knots), the hold at aM (ACC0) by the velocity at its end (a knot, <= vlim), the hold
        at am (ACC1) by the velocity at its start (a knot), which the last ramp ties to vf."""
        return self.no_cruise_pair((up,))[0]

    def no_cruise_pair(self, dirs=(True, False)):
        """:meth:`no_cruise_possible` of each direction in ``dirs`` (the part they share
        computed once)."""
        core = self._no_cruise(dirs)
        if core is None:
            return tuple(_ALL_POSSIBLE for _ in dirs)
        return tuple(ok for ok, _ in core)

    def _no_cruise(self, dirs, verdicts=True):
        """Per direction in ``dirs``: (the verdict of :meth:`no_cruise_possible` or None
        without ``verdicts``, the bound on the duration of a plateau-free candidate of that
        direction: the largest of the structures' bounds); None where a start velocity or a
        boundary acceleration is outside the limits (no bound)."""
        vtl, atl = self.vtol, self.atol
        vhi, vlo = self.vmax + vtl, -self.vdn - vtl
        ahi, alo = self.amax + atl, -self.adn - atl
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        J = self.jmax
        vlim = max(vhi, -vlo)
        # the end state is met to the end tolerances only (at most those of this duration)
        tsc = (ahi - alo) / J  # (the same in both directions)
        t_e = 5.0 * tsc + 2.0 * (2.0 * vlim + abs(v0) + abs(vf)) / min(self.amax, self.adn)
        ptl, vte, ate = self.end_tolerances(t_e)
        if verdicts:
            apd = abs(self.pd) - 2.0 * ptl
            lim = apd / (vlim * (1.0 + 1e-6))
            # sharper: the velocity also ramps from v0 and to vf at a bounded acceleration
            # (a <= ahi, >= alo at every knot, linear between; the rounding-level
            # corrections of reached limits allowed for), so |pd| <= the area under
            # min(vlim, v0 + ahi t, vf + |alo| (Tb - t)) (or its mirror for pd < 0),
            # clipped at 0
            e = 2e-9 * max(self.amax, self.adn)
            if self.pd >= 0.0:
                args = (v0, ahi + e, vf + 2.0 * vte, e - alo, vhi)
            else:
                args = (-v0, e - alo, 2.0 * vte - vf, ahi + e, -vlo)
        out: list = []
        for up in dirs:
            if up:
                a0_, af_, v0_, vf_ = a0, af, v0, vf
                aM, am = self.amax, -self.adn
                ahi_, alo_, vhi_ = ahi, alo, vhi
            else:  # mirrored: v -> -v, a -> -a
                a0_, af_, v0_, vf_ = -a0, -af, -v0, -vf
                aM, am = self.adn, -self.amax
                ahi_, alo_, vhi_ = -alo, -ahi, -vlo
            base = (ahi_ - a0_) / J + tsc + (af_ + 2.0 * ate - alo_) / J
            t1 = (vhi_ - v0_ - (aM * aM - a0_ * a0_) / (2.0 * J)) / aM
            afe = abs(af_) + 2.0 * ate
            vc = vf_ - 2.0 * vte - (afe * afe - am * am) / (2.0 * J)
            t5 = (vhi_ - vc) / -am
            t1 = t1 if t1 > 0.0 else 0.0
            t5 = t5 if t5 > 0.0 else 0.0
            tb3 = base + t1 + t5
            if not verdicts:
                out.append((None, tb3))
                continue
            if not (lim <= tb3):
                out.append((_NONE_POSSIBLE, tb3))
                continue
            # (the area grows with Tb: NONE's is the smallest, ACC0_ACC1's the largest)
            if lim <= base and tent(*args, base) * (1.0 + 1e-6) >= apd:
                out.append((_ALL_POSSIBLE, tb3))
                continue
            if tent(*args, tb3) * (1.0 + 1e-6) < apd:
                out.append((_NONE_POSSIBLE, tb3))
                continue
            tb1, tb2 = base + t1, base + t5
            out.append(((
                False,
                lim <= tb1 and tent(*args, tb1) * (1.0 + 1e-6) >= apd,
                lim <= tb2 and tent(*args, tb2) * (1.0 + 1e-6) >= apd,
                True,
            ), tb3))
        return out

    def duration_bound(self):
        """An upper bound [s] on the duration of every candidate :meth:`solve` can keep
        (any family, the degenerate fall-backs too), or None where a start velocity or a
        boundary acceleration is outside the limits.

        A candidate without a velocity plateau: its structure's bound (the jerk phases by
        the acceleration range they cross, the holds by the velocity range; see
        :meth:`no_cruise_possible`). A candidate with a cruise at +-vmax: its halves are
        closed forms and the cruise fills the displacement (:meth:`_cruise_bound`; with
        symmetric limits :meth:`_cruise_bound_fast`, the same to 1e-9)."""
        bound = self._plateau_free_bound()
        if bound is None:
            return None
        if self.vdn == self.vmax and self.adn == self.amax:
            return self._cruise_bound_fast(bound)
        d = self._cruise_bound()
        return d if d > bound else bound

    def _plateau_free_bound(self):
        """The larger of the two directions' plateau-free duration bounds of
        :meth:`_no_cruise` (0 at least), or None outside the limits: the same expressions,
        written out for :meth:`duration_bound`."""
        vtl, atl = self.vtol, self.atol
        vmax, vdn, amax, adn, J = self.vmax, self.vdn, self.amax, self.adn, self.jmax
        vhi, vlo = vmax + vtl, -vdn - vtl
        ahi, alo = amax + atl, -adn - atl
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        if not (vlo <= v0 <= vhi and alo <= a0 <= ahi and alo <= af <= ahi):
            return None
        vlim = -vlo if -vlo > vhi else vhi  # max(vhi, -vlo)
        tsc = (ahi - alo) / J
        t_e = 5.0 * tsc + 2.0 * (2.0 * vlim + abs(v0) + abs(vf)) / (
            adn if adn < amax else amax)
        as_ = self._as
        vte = END_REL * (self._vs + as_ * t_e)  # end_tolerances(t_e)[1:]
        vte = vte if vte > V_PREC else V_PREC
        ate = END_REL * as_
        ate = ate if ate > A_PREC else A_PREC
        J2 = 2.0 * J
        out = 0.0
        for a0_, af_, v0_, vf_, aM, am, ahi_, alo_, vhi_ in (
                (a0, af, v0, vf, amax, -adn, ahi, alo, vhi),
                (-a0, -af, -v0, -vf, adn, -amax, -alo, -ahi, -vlo)):
            base = (ahi_ - a0_) / J + tsc + (af_ + 2.0 * ate - alo_) / J
            t1 = (vhi_ - v0_ - (aM * aM - a0_ * a0_) / J2) / aM
            afe = abs(af_) + 2.0 * ate
            t5 = (vhi_ - (vf_ - 2.0 * vte - (afe * afe - am * am) / J2)) / -am
            tb3 = base + (t1 if t1 > 0.0 else 0.0) + (t5 if t5 > 0.0 else 0.0)
            if tb3 > out:
                out = tb3
        return out

    def _cruise_bound_fast(self, floor=0.0):
        """:meth:`_cruise_bound` from the family-A displacement error (symmetric limits), or
        ``floor`` if that is larger: fam_vel's halves that check() can accept are the
        time-optimal transitions to and from vM that :func:`cruise_D` integrates (a half
        with the other first jerk would pass vM; the variants with and without the hold
        that both hold the limits, to check()'s tolerance, differ in duration and
        displacement at second order), and a cruise at vM filling the displacement makes a
        duration of T - D(vM, T) / vM for any T, here 0 (one that check() rejects for a
        cruise below EPS, counted too, is shorter than its halves). Raised by 1e-9 of its
        terms for those second-order and rounding differences; where a fall-back's first
        ramp ends at +-vmax, :meth:`_cruise_bound` itself.

        The direction against pd is computed only where a coarse bound does not keep it
        below the rest: each transition lasts at most Tk = (2 amax + |a|) / jmax +
        (|vM - v| + a^2 / (2 jmax)) / amax (ramps, and a hold of the velocity change left),
        its velocity times sign(vM) is at least mk = sign(vM) v - a^2 / (2 jmax), so its
        displacement times sign(vM) at least min(0, Tk mk), and T1 + T2 + (pd - p1 - p2) / vM
        at most T1 + T2 + (sign(vM) pd - min(0, T1 m1) - min(0, T2 m2)) / vmax."""
        pd, vmax, jm = self.pd, self.vmax, self.jmax
        v0, a0 = self.v0, self.a0
        r0 = a0 * a0 / (2.0 * jm)
        e = 4e-9 * (vmax if vmax > 1.0 else 1.0)
        if abs(abs(v0 + r0) - vmax) <= e or abs(abs(v0 - r0) - vmax) <= e:
            d = self._cruise_bound()  # (the fall-backs' ramp may end at vM)
            return d if d > floor else floor
        vM = vmax if pd >= 0.0 else -vmax
        u = -cruise_D(self, vM, 0.0)[0] / vM
        u += 1e-9 * (abs(u) + abs(pd / vM))
        out = u if u > floor else floor
        vM = -vM
        ub, mag = self._coarse_cruise(vM)
        if ub + 1e-8 * mag < out:
            return out
        u = -cruise_D(self, vM, 0.0)[0] / vM
        u += 1e-9 * (abs(u) + abs(pd / vM))
        return u if u > out else out

    def _coarse_cruise(self, vM):
        """(An upper bound on T1 + T2 + (pd - p1 - p2) / vM for the time-optimal transitions
        to and from a cruise at vM = +-vmax, the magnitude of its terms): see
        :meth:`_cruise_bound_fast` (symmetric limits)."""
        pd, vmax, jm, amax = self.pd, self.vmax, self.jmax, self.amax
        v0, a0, vf, af = self.v0, self.a0, self.vf, self.af
        r0 = a0 * a0 / (2.0 * jm)
        rf = af * af / (2.0 * jm)
        t1 = (2.0 * amax + abs(a0)) / jm + (abs(vM - v0) + r0) / amax
        t2 = (2.0 * amax + abs(af)) / jm + (abs(vM - vf) + rf) / amax
        if vM > 0.0:
            m1, m2, spd = v0 - r0, vf - rf, pd
        else:
            m1, m2, spd = -v0 - r0, -vf - rf, -pd
        e1 = t1 * m1 if m1 < 0.0 else 0.0
        e2 = t2 * m2 if m2 < 0.0 else 0.0
        return t1 + t2 + (spd - e1 - e2) / vmax, t1 + t2 + (abs(pd) - e1 - e2) / vmax

    def _cruise_bound(self):
        """The longest duration (0 if none) of the structures with a cruise at +-vmax that
        check() could accept (halves with durations >= 0, a cruise >= EPS), both
        directions: fam_vel's four and the fall-backs'."""
        v0, a0, vf, af, pd = self.v0, self.a0, self.vf, self.af, self.pd
        jm, atl = self.jmax, self.atol
        out = 0.0
        for J, aM, am, vM in ((jm, self.amax, -self.adn, self.vmax),
                              (-jm, -self.adn, self.amax, -self.vdn)):
            # fam_vel's halves: (v0, a0) -> (vM, 0) with a hold at aM (A) or without (N)
            h1 = []  # the halves: (duration, displacement)
            h2 = []
            t1 = (a0 * a0 * 0.5 - aM * aM - J * (v0 - vM)) / (aM * J)
            x0, x2 = (aM - a0) / J, aM / J
            if not (min(x0, t1, x2) < 0.0):
                a = aM
                v = v0 + x0 * (a0 + x0 * J * 0.5)
                p = x0 * (v0 + x0 * (a0 * 0.5 + x0 * J / 6.0)) + t1 * (v + t1 * a * 0.5)
                v += t1 * a
                p += x2 * (v + x2 * (a * 0.5 - x2 * J / 6.0))
                h1.append((x0 + t1 + x2, p))
            r = a0 * a0 / (2 * J * J) + (vM - v0) / J
            if r >= 0.0:
                ta = math.sqrt(r)
                n0 = ta - a0 / J
                if not (jm * ta > abs(aM) * (1.0 + 1e-9) + atl) and not (min(n0, 0.0, ta) < 0.0):
                    a = a0 + n0 * J
                    v = v0 + n0 * (a0 + n0 * J * 0.5)
                    p = n0 * (v0 + n0 * (a0 * 0.5 + n0 * J / 6.0)) + ta * (
                        v + ta * (a * 0.5 - ta * J / 6.0))
                    h1.append((n0 + ta, p))
            # (vM, 0) -> (vf, af)
            t5 = -(af * af * 0.5 - am * am - J * (vf - vM)) / (am * J)
            y0 = -am / J
            y2 = y0 + af / J
            okA1 = not (min(y0, t5, y2) < 0.0)
            if okA1:
                a = -y0 * J
                v = vM - y0 * y0 * J * 0.5
                q = y0 * (vM - y0 * y0 * J / 6.0) + t5 * (v + t5 * a * 0.5)
                v += t5 * a
                q += y2 * (v + y2 * (a * 0.5 + y2 * J / 6.0))
                qA1 = q
                h2.append((y0 + t5 + y2, q))
            r = af * af / (2 * J * J) + (vM - vf) / J
            tb = math.sqrt(r) if r >= 0.0 else -1.0
            n2 = tb + af / J
            okN1 = tb >= 0.0 and not (min(tb, 0.0, n2) < 0.0)
            if okN1:
                # (fam_vel leaves out the one beyond the acceleration limit, the fall-backs
                # not)
                a = -tb * J
                v = vM - tb * tb * J * 0.5
                q = tb * (vM - tb * tb * J / 6.0) + n2 * (v + n2 * (a * 0.5 + n2 * J / 6.0))
                qN1 = q
                h2.append((tb + n2, q))
            for d1, p in h1:
                for d2, q in h2:
                    t3 = (pd - p - q) / vM
                    if t3 >= EPS and d1 + t3 + d2 > out:
                        out = d1 + t3 + d2
            # the fall-backs' cruises (fam_fallbacks, check_cruise): a first ramp only, which
            # check() keeps only where it ends at vM (to 1e-9; here to twice that)
            vt = 2e-9 * max(1.0, abs(vM))
            for d, jk, then_a1 in ((-a0 / J, J, False), (a0 / J, -J, True)):
                if not (d >= 0.0 and abs(v0 + d * (a0 + d * jk * 0.5) - vM) <= vt):
                    continue
                p = d * (v0 + d * (a0 * 0.5 + d * jk / 6.0))
                if okN1:
                    t3 = (pd - p - qN1) / vM
                    if t3 >= EPS and d + tb + n2 + t3 > out:
                        out = d + tb + n2 + t3
                if then_a1 and okA1:
                    t3 = (pd - p - qA1) / vM
                    if t3 >= EPS and d + y0 + t5 + y2 + t3 > out:
                        out = d + y0 + t5 + y2 + t3
        return out

    def solve(self):
        """Run the enumeration (same order and early exits as Ruckig's step 1)."""
        vf, af, pd = self.vf, self.af, self.pd
        if abs(vf) < EPS and abs(af) < EPS:
            up = pd >= 0
            if abs(self.v0) < EPS and abs(self.a0) < EPS and abs(pd) < EPS:
                self.fam_none_acc(up)
            else:
                for u in (up, not up):
                    if self.fam_vel(u):
                        break
                    ok = self.no_cruise_possible(u)
                    if (ok[0] or ok[1] or ok[2]) and self.fam_none_acc(u, ok):
                        break
                    if ok[3] and self.fam_acc0acc1(u):
                        break
        else:
            ok_up, ok_dn = self.no_cruise_pair()
            if ok_up[0] or ok_up[1] or ok_up[2]:
                self.fam_none_acc(True, ok_up)
            if ok_dn[0] or ok_dn[1] or ok_dn[2]:
                self.fam_none_acc(False, ok_dn)
            if ok_up[3]:
                self.fam_acc0acc1(True)
            if ok_dn[3]:
                self.fam_acc0acc1(False)
            self.fam_vel(True)
            self.fam_vel(False)
        if not self.cands:
            for u in (True, False):
                if self.fam_fallbacks(u):
                    break
        return self.cands
