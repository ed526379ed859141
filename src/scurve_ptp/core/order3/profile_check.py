"""A 3rd-order candidate (7 durations, jerks UDDU), its check against the limits and
the target, the limit flags and their names; the segment stepper of the given-duration
families; the :class:`~..state_profile.StateProfile` a checked candidate becomes.
"""

from __future__ import annotations

import math

from ..state_profile import StateProfile
from .roots import EPS

_P_PREC = 1e-8  # acceptance of a candidate: final position error
V_PREC = 1e-8  # final velocity error
A_PREC = 1e-10  # final acceleration error
END_REL = 1e-12  # ... or relative to the move's scale, when larger (see end_tolerances)
LIM_REL = 5e-13  # relative tolerance on the limits (output held to 1e-12)
LIM_ABS = 0.0  # no absolute floor: the tolerance is relative


def integ3(t, p, v, a, j):
    return (p + t * (v + t * (a * 0.5 + t * j / 6.0)), v + t * (a + t * j * 0.5), a + t * j)


VEL, ACC0, ACC1 = 1, 2, 4  # bit flags of the reached limits


class Candidate:
    __slots__ = ("t", "j", "p", "v", "a", "dur", "dirn", "lim")

    def __init__(self, t, j, p, v, a, dirn, lim, dur=None):
        self.t, self.j, self.p, self.v, self.a = t, j, p, v, a
        self.dur = math.fsum(t) if dur is None else dur  # dur: fsum(t) when known
        self.dirn, self.lim = dirn, lim


class ProblemCheck:
    """One step-1 problem (after braking): relative target pd, boundary v/a, limits."""

    def __init__(self, pd, v0, a0, vf, af, vmax, amax, jmax, vdn=None, adn=None):
        self.pd, self.v0, self.a0, self.vf, self.af = pd, v0, a0, vf, af
        # upper limits vmax, amax; lower limits -vdn, -adn (default symmetric)
        self.vmax, self.amax, self.jmax = vmax, amax, jmax
        self.vdn = vmax if vdn is None else vdn
        self.adn = amax if adn is None else adn
        vtol = LIM_REL * vmax  # (max(LIM_ABS, LIM_REL * vmax), written out)
        self.vtol = vtol if vtol > LIM_ABS else LIM_ABS
        atol = LIM_REL * amax
        self.atol = atol if atol > LIM_ABS else LIM_ABS
        self.ptol = _P_PREC
        self.cands: list[Candidate] = []
        self._tol2 = None  # cached by root_window
        self._dk = None  # cached by cruise_D
        # the scales of end_tolerances
        # (max(vmax, vdn, |v0|, |vf|) and max(amax, adn, |a0|, |af|), written out)
        m = self.vdn if self.vdn > vmax else vmax
        x = abs(v0)
        m = x if x > m else m
        x = abs(vf)
        self._vs = x if x > m else m
        m = self.adn if self.adn > amax else amax
        x = abs(a0)
        m = x if x > m else m
        x = abs(af)
        self._as = x if x > m else m

    # -- validation of a candidate ----------------------------------------------------
    def check(self, t, J, lim, up):
        """Integrate the UDDU candidate ``t`` (7 durations) and keep it if valid.

        (The seven segments written out: jerks J, 0, -J, 0, -J, 0, J, a zero one where its
        duration is 0; the reached limits set exactly after segments 0, 2, 4.)"""
        t0, t1, t2, t3, t4, t5, t6 = t
        # also rejects NaN
        if not (t0 >= 0.0 and t1 >= 0.0 and t2 >= 0.0 and t3 >= 0.0 and t4 >= 0.0
                and t5 >= 0.0 and t6 >= 0.0):
            return False
        if lim & VEL and t3 < EPS:
            return False
        if lim & ACC0 and t1 < EPS:
            return False
        if lim & ACC1 and t5 < EPS:
            return False
        j0 = J if t0 > 0 else 0.0
        j2 = -J if t2 > 0 else 0.0
        j4 = -J if t4 > 0 else 0.0
        j6 = J if t6 > 0 else 0.0
        if up:
            aM, am, vM = self.amax, -self.adn, self.vmax
        else:
            aM, am, vM = -self.adn, self.amax, -self.vdn
        atl = 1e-9 * max(self.amax, self.adn)
        vhi, vlo = self.vmax + self.vtol, -self.vdn - self.vtol
        ahi, alo = self.amax + self.atol, -self.adn - self.atol
        p, v, a = 0.0, self.v0, self.a0
        v_, a_ = v, a
        # a start velocity beyond the limit (left by the brake pre-phase, as Ruckig's) is
        # only required to come back inside by the end of segment 2
        vout = not (vlo <= v <= vhi)
        # segment 0
        vp, ap = v, a
        p, v, a = (
            p + t0 * (v + t0 * (a * 0.5 + t0 * j0 / 6.0)),
            v + t0 * (a + t0 * j0 * 0.5),
            a + t0 * j0,
        )
        if lim & ACC0:
            if abs(a - aM) > atl:
                return False
            a = aM
        if not (alo <= a <= ahi):
            return False
        if not vout:
            if not (vlo <= v <= vhi):
                return False
            if j0 != 0.0 and ap * a < 0.0:
                vz = vp - ap * ap / (2.0 * j0)
                if not (vlo <= vz <= vhi):
                    return False
        p0, v0, a0 = p, v, a
        # segment 1
        p, v = p + t1 * (v + t1 * (a * 0.5)), v + t1 * a  # a unchanged (checked)
        if not vout:
            if not (vlo <= v <= vhi):
                return False
        p1, v1, a1 = p, v, a
        # segment 2
        vp, ap = v, a
        p, v, a = (
            p + t2 * (v + t2 * (a * 0.5 + t2 * j2 / 6.0)),
            v + t2 * (a + t2 * j2 * 0.5),
            a + t2 * j2,
        )
        if lim & VEL:
            if abs(a) > atl or abs(v - vM) > 1e-9 * max(1.0, abs(vM)):
                return False
            a = 0.0
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j2 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j2)
            if not (vlo <= vz <= vhi):
                return False
        p2, v2, a2 = p, v, a
        # segment 3
        p, v = p + t3 * (v + t3 * (a * 0.5)), v + t3 * a  # a unchanged (checked)
        if not (vlo <= v <= vhi):
            return False
        p3, v3, a3 = p, v, a
        # segment 4
        vp, ap = v, a
        p, v, a = (
            p + t4 * (v + t4 * (a * 0.5 + t4 * j4 / 6.0)),
            v + t4 * (a + t4 * j4 * 0.5),
            a + t4 * j4,
        )
        if lim & ACC1:
            if abs(a - am) > atl:
                return False
            a = am
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j4 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j4)
            if not (vlo <= vz <= vhi):
                return False
        p4, v4, a4 = p, v, a
        # segment 5
        p, v = p + t5 * (v + t5 * (a * 0.5)), v + t5 * a  # a unchanged (checked)
        if not (vlo <= v <= vhi):
            return False
        p5, v5, a5 = p, v, a
        # segment 6
        vp, ap = v, a
        p, v, a = (
            p + t6 * (v + t6 * (a * 0.5 + t6 * j6 / 6.0)),
            v + t6 * (a + t6 * j6 * 0.5),
            a + t6 * j6,
        )
        if not (alo <= a <= ahi):
            return False
        if not (vlo <= v <= vhi):
            return False
        if j6 != 0.0 and ap * a < 0.0:
            vz = vp - ap * ap / (2.0 * j6)
            if not (vlo <= vz <= vhi):
                return False
        p6, v6, a6 = p, v, a
        dur = math.fsum(t)
        ptol, vtol, atol = self.end_tolerances(dur)
        if abs(p - self.pd) >= ptol or abs(v - self.vf) >= vtol or abs(a - self.af) >= atol:
            return False
        self.cands.append(
            Candidate(
                tuple(t),
                (j0, 0.0, j2, 0.0, j4, 0.0, j6),
                (0.0, p0, p1, p2, p3, p4, p5, p6),
                (v_, v0, v1, v2, v3, v4, v5, v6),
                (a_, a0, a1, a2, a3, a4, a5, a6),
                1 if up else -1,
                lim,
                dur,
            )
        )
        return True

    def end_tolerances(self, duration):
        """Accepted final errors (q, v, a) of a candidate of this duration: Ruckig's absolute
        1e-8 / 1e-8 / 1e-10, or :data:`END_REL` of the scale the integration works at when
        that is larger (a long move at a high speed: positions of 1e8 cannot be met to 1e-8)."""
        vs, as_ = self._vs, self._as
        return (max(self.ptol, END_REL * (abs(self.pd) + vs * duration)),
                max(V_PREC, END_REL * (vs + as_ * duration)),
                max(A_PREC, END_REL * as_))

    def _dir(self, up):
        """Signed (J, aM, am, vM) of a direction (up: +jmax first)."""
        if up:
            return self.jmax, self.amax, -self.adn, self.vmax
        return -self.jmax, -self.adn, self.amax, -self.vdn


def build_profile(
    q0, v0, a0, q1, v1, a1, brake, durs, jerks, limits=(), kind="", direction=0, states=None
):
    """Profile from the brake segments and the main segments (zero durations dropped;
    ``jerks`` None: ``durs`` holds the (duration, jerk) pairs).

    ``states``: optional exact states ``(p, v, a)`` of the main part, three sequences with the
    state after segment k at index k + 1 (p relative to the start of the main part; as the
    candidate check made them: reached limits exact)."""
    fsum = math.fsum
    t, q, v, a, j = [0.0], [q0], [v0], [a0], []
    ts = []  # the durations so far: knot times by compensated summation

    def run(segs, p, vv, aa):  # the knots of segments of duration > 0, integrated exactly
        for d, jk in segs:
            if d > 0.0:
                j.append(jk)
                p, vv, aa = (
                    p + d * (vv + d * (aa * 0.5 + d * jk / 6.0)),
                    vv + d * (aa + d * jk * 0.5),
                    aa + d * jk,
                )
                ts.append(d)
                t.append(fsum(ts))
                q.append(q0 + p)
                v.append(vv)
                a.append(aa)
        return p, vv, aa

    p, vv, aa = run(brake, 0.0, v0, a0)
    nb = len(j)
    if states is None:
        p, vv, aa = run(durs if jerks is None else zip(durs, jerks, strict=False), p, vv, aa)
    else:
        sp, sv, sa = states
        for i, d in enumerate(durs):
            if d > 0.0:
                j.append(jerks[i])
                ts.append(d)
                t.append(fsum(ts))
                q.append(q0 + (p + sp[i + 1]))
                v.append(sv[i + 1])
                a.append(sa[i + 1])
    return knot_profile(t, q, v, a, j, nb, q1, v1, a1, limits, kind, direction)


def knot_profile(t, q, v, a, j, nb, q1, v1, a1, limits, kind, direction):
    """The profile of the knot lists t, q, v, a (K + 1 each) and the segments' jerks j (K;
    the first nb the brake's): the last knot set to the target exactly, the knots' v and a
    rounded onto a limit they exceed by rounding only (lists reused)."""
    K = len(j)
    if K:
        q[K], v[K], a[K] = q1, v1, a1
    # exact limit values on constant segments (remove rounding beyond the limits)
    if limits:
        for arr, lim in ((v, limits[0]), (a, limits[1])):
            part = arr[nb:] if nb else arr
            if max(part) <= lim and min(part) >= -lim:
                continue
            hi = lim + max(LIM_ABS, LIM_REL * lim)
            for k in range(nb, K + 1):
                x = arr[k]
                if lim < abs(x) <= hi:
                    arr[k] = lim if x > 0.0 else -lim
    j.append(0.0)
    t += q
    t += v
    t += a
    t += j
    return StateProfile.from_rows(t, K, 3, nb, tuple(limits), kind, direction)


LIM_NAMES = {
    0: "NONE",
    VEL: "VEL",
    ACC0: "ACC0",
    ACC1: "ACC1",
    ACC0 | ACC1: "ACC0_ACC1",
    VEL | ACC0: "ACC0_VEL",
    VEL | ACC1: "ACC1_VEL",
    VEL | ACC0 | ACC1: "ACC0_ACC1_VEL",
}


def advance(segs, p, v, a, entered, vlim, alim, rec):
    """The exact state (p, v, a, entered) after constant-jerk segments [(d, jerk)] with
    |a| <= alim held at every end and |v| <= vlim at every end and extremum once inside
    (``entered``: a start outside the velocity limit may brake back in), or None where a
    limit is exceeded or a duration is negative (a duration of 0 changes nothing and is
    passed over). ``rec``: None, or lists (ds, t, p, v, a, jerk) that get each segment's
    duration and its end knot. The jerks are not checked."""
    for d, jk in segs:
        if not (d > 0.0):
            if d == 0.0:
                continue
            return None
        a2 = a + d * jk
        if abs(a2) > alim:
            return None
        v2 = v + d * (a + d * jk * 0.5)
        if entered:
            if abs(v2) > vlim:
                return None
            if jk != 0.0 and a * a2 < 0.0 and abs(v - a * a / (2 * jk)) > vlim:
                return None
        elif abs(v2) <= vlim:
            entered = True
        p, v, a = p + d * (v + d * (a * 0.5 + d * jk / 6.0)), v2, a2
        if rec is not None:
            ds, kt, kp, kv, ka, kj = rec
            ds.append(d)
            kt.append(math.fsum(ds))
            kp.append(p)
            kv.append(v)
            ka.append(a)
            kj.append(jk)
    return p, v, a, entered


def validate_segments(prob, segs):
    """Exact integration + limit / target check of a general segment list (after brake)."""
    jlim = prob.jmax * (1 + 1e-12)
    if not all(abs(jk) <= jlim for _, jk in segs):  # (a NaN jerk too)
        return False
    vlim = prob.vmax + prob.vtol
    r = advance(segs, 0.0, prob.v0, prob.a0, not (abs(prob.v0) > vlim), vlim,
                 prob.amax + prob.atol, None)
    if r is None:
        return False
    p, v, a, _ = r
    ptol, vtol, atol = prob.end_tolerances(math.fsum(d for d, _ in segs))
    return abs(p - prob.pd) < ptol and abs(v - prob.vf) < vtol and abs(a - prob.af) < atol
