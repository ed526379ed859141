"""The brake of a start state no construction holds within the limits (a full-jerk
moving-average brake plan), and joining its piece with the plan after it.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import InvalidInputError
from ..order3 import Axis3
from ..state_profile import StateProfile
from .profile_check import integ4, post_brake_ok


def prepend(st, d, sn, p, brake):
    """The jerk-ramp prefix (duration d, snap sn) from the start state ``st`` before ``p``."""
    if d <= 0.0:
        return p
    q0, v0, a0, j0 = st
    n_brake = p.n_brake + 1 if brake or p.n_brake else 0
    return StateProfile(
        t=np.concatenate([[0.0], d + p.t]),
        q=np.concatenate([[q0], p.q]),
        v=np.concatenate([[v0], p.v]),
        a=np.concatenate([[a0], p.a]),
        j=np.concatenate([[j0], p.j]),
        u=np.concatenate([[sn], p.u]),
        order=4,
        n_brake=n_brake,
        limits=p.limits,
        kind=("jerk-ramp+" + p.kind) if not p.kind.startswith("jerk-ramp") else p.kind,
        direction=0,
    )


def _head(p, k):
    """The first ``k`` segments of ``p``, all marked as the brake."""
    return StateProfile(t=p.t[: k + 1].copy(), q=p.q[: k + 1].copy(), v=p.v[: k + 1].copy(),
                        a=p.a[: k + 1].copy(), j=p.j[: k + 1].copy(), u=p.u[:k].copy(),
                        order=4, n_brake=k, limits=p.limits, kind=p.kind, direction=0)


def join(b, p):
    """The brake piece ``b`` followed by ``p`` (which starts in the state ``b`` ends in)."""
    return StateProfile(
        t=np.concatenate([b.t, b.duration + p.t[1:]]),
        q=np.concatenate([b.q, p.q[1:]]),
        v=np.concatenate([b.v, p.v[1:]]),
        a=np.concatenate([b.a, p.a[1:]]),
        j=np.concatenate([b.j, p.j[1:]]),
        u=np.concatenate([b.u, p.u]),
        order=4,
        n_brake=len(b.u) + p.n_brake,
        limits=p.limits,
        kind="brake+" + p.kind,
        direction=0,
    )


def _piece(st, segs, lims, end):
    """A brake piece: the (duration, snap) list ``segs`` integrated from ``st``; its last
    (v, a, j) set to ``end`` (what the segments reach up to rounding); all segments brake."""
    K = len(segs)
    t, q, v, a, j = (np.empty(K + 1) for _ in range(5))
    t[0], (q[0], v[0], a[0], j[0]) = 0.0, st
    x, acc = st, []
    for i, (d, sn) in enumerate(segs):
        x = integ4(d, *x, sn)
        acc.append(d)
        t[i + 1] = math.fsum(acc)
        q[i + 1], v[i + 1], a[i + 1], j[i + 1] = x
    v[K], a[K], j[K] = end
    return StateProfile(t=t, q=q, v=v, a=a, j=j, u=np.array([sn for _, sn in segs]), order=4,
                        n_brake=K, limits=tuple(lims), kind="brake", direction=0)


def alt_t_min(alt):
    """Shortest duration of a (brake piece, plan) pair."""
    return alt[0].duration + alt[1].t_min


class BrakeSteps:
    """The brake of an :class:`~.axis.Axis4`: where the start needs one, and its parts."""

    def _lifted_brake(self):
        """Brake where the moving average finds none (the fastest of :meth:`_lifted_alts`),
        then a plan without brake from there: (t_min, profile) or None."""
        alts = self._lifted_alts()
        if not alts:
            return None
        self._brake_piece, self._sub = alts[0]
        return alt_t_min(alts[0]), join(alts[0][0], alts[0][1].profile)

    def _fastest_lifted(self):
        """The shortest of :meth:`_lifted_alts` that holds the limits after its brake, as
        (t_min, profile), or None: a minimum no longer than the durations :meth:`at` reaches
        through the lifted brakes."""
        for alt in self._lifted_alts():
            p = join(alt[0], alt[1].profile)
            if post_brake_ok(p):
                return alt_t_min(alt), p, alt
        return None

    def _lifted_parts(self, vc):
        """(v, a, j) with snap control is a 3rd-order system, so its solver (with its own brake
        for a, j beyond amax, jmax) takes the state to (vc, 0, 0): (brake piece, Axis4 from its
        end) or None. From such a state the moving averages reach every duration their
        3rd-order parts reach."""
        (_, v0, a0, j0), (_, amax, jmax, smax) = self.start, self.lims
        try:
            ax = Axis3(v0, a0, j0, vc, 0.0, 0.0, amax, jmax, smax)
        except InvalidInputError:
            return None
        c = ax.block._profiles[ax.block.t_min]
        segs = [(d, u) for d, u in [*ax.brake, *zip(c.t, c.j, strict=True)] if d > 0.0]
        piece = _piece(self.start, segs, self.lims, (vc, 0.0, 0.0))
        try:
            sub = type(self)(float(piece.q[-1]), vc, 0.0, 0.0, *self.target, *self.lims,
                        allow_brake=False)
        except InvalidInputError:
            return None
        sub._after_brake = True
        return piece, sub

    def _lifted_alts(self):
        """For a joint that brakes: lifted brakes to a few cruise velocities (the one the
        state would reach once a is 0, the target's, between them, 0, +-vmax/2), each with its
        plan, fastest first — more ways to reach the durations the first brake plan does not
        (lazily; [] when there are none)."""
        if not self.brake or self._forced:
            return []
        if self._alt_lifted is None:
            (_, v0, a0, _), (_, v1, _), vmax = self.start, self.target, self.lims[0]
            nat = v0 + a0 * abs(a0) / (2.0 * self.lims[2])
            vcs = {min(vmax, max(-vmax, x)) for x in (nat, v1, 0.5 * (nat + v1), 0.0,
                                                     0.5 * vmax, -0.5 * vmax)}
            alts = [a for a in (self._lifted_parts(vc) for vc in sorted(vcs)) if a is not None]
            self._alt_lifted = sorted(alts, key=alt_t_min)
        return self._alt_lifted

    def _split_brake(self):
        """The shortest brake of a moving-average brake plan at the full jerk, then a plan
        without brake from the state where it ends: (t_min, profile) or None."""
        plans = [self._build(("ma", i, self.lims[2]), None) for i in range(len(self._prefixes))]
        plans = [p for p in plans if p is not None and p.n_brake]
        if not plans:
            return None
        p = min(plans, key=lambda p: p.brake_duration)
        nb = p.n_brake
        self._brake_piece = _head(p, nb)
        st = (float(p.q[nb]), float(p.v[nb]), float(p.a[nb]), float(p.j[nb]))
        try:
            sub = type(self)(*st, *self.target, *self.lims, allow_brake=False)
            sub._after_brake = True
        except InvalidInputError:
            try:  # still on a limit: a (short) moving-average brake plan from there
                sub = type(self)(*st, *self.target, *self.lims, force_brake=True)
            except InvalidInputError:
                return None
        self._sub = sub
        tb = self._brake_piece.duration
        return tb + sub.t_min, join(self._brake_piece, sub.profile)
