"""One 3rd-order axis: its inputs checked, the brake, step 1 and its block (:class:`Axis3`);
:func:`plan3` and :func:`block3`.
"""

from __future__ import annotations

import math

from ... import _validate as val
from ...errors import BlockedDurationError, InvalidInputError
from ..state_profile import StateProfile
from .block import Block, block_from_cands
from .brake import brake_phases, v_at_a_zero
from .profile_check import LIM_NAMES, Candidate, build_profile, integ3
from .step1 import Problem
from .step2 import plan_duration3


def _unsolved(argument, value, detail):
    return InvalidInputError(argument, value, "a state the solver can plan", detail=detail)


def check_target(v1, a1, vmax, amax, jmax):
    """Refuse a target outside the limits or one that forces a velocity overshoot (as Ruckig)."""
    if abs(v1) > vmax:
        raise InvalidInputError("v1", v1, f"|v1| <= vmax = {vmax!r}")
    if abs(a1) > amax:
        raise InvalidInputError("a1", a1, f"|a1| <= amax = {amax!r}")
    if a1 < 0 and v_at_a_zero(v1, a1, jmax) > vmax:
        raise InvalidInputError(
            "a1",
            a1,
            "v1 + a1^2 / (2 jmax) <= vmax for a1 < 0",
            detail=f"with v1 = {v1!r} the target forces a velocity above vmax = {vmax!r} "
            "before it is reached",
        )
    if a1 > 0 and v_at_a_zero(v1, a1, -jmax) < -vmax:
        raise InvalidInputError(
            "a1",
            a1,
            "v1 - a1^2 / (2 jmax) >= -vmax for a1 > 0",
            detail=f"with v1 = {v1!r} the target forces a velocity below -vmax = {-vmax!r} "
            "before it is reached",
        )


def _target_inside(v1, a1, vmax, amax, jmax):
    """Whether :func:`check_target` accepts (v1, a1): its conditions in one expression (the
    fast path of validated floats; check_target names what fails)."""
    return (abs(v1) <= vmax and abs(a1) <= amax
            and not (a1 < 0 and v1 + (a1 * a1) / (2 * jmax) > vmax)
            and not (a1 > 0 and v1 + (a1 * a1) / (2 * -jmax) < -vmax))


def _check_inputs(q0, v0, a0, q1, v1, a1, vmax, amax, jmax):
    if (type(q0) is float and type(v0) is float and type(a0) is float and type(q1) is float
            and type(v1) is float and type(a1) is float and type(vmax) is float
            and type(amax) is float and type(jmax) is float
            and math.isfinite(q0 + v0 + a0 + q1 + v1 + a1)
            and 0.0 < vmax < math.inf and 0.0 < amax < math.inf and 0.0 < jmax < math.inf):
        # plain finite floats: what the checks below return unchanged
        if not _target_inside(v1, a1, vmax, amax, jmax):
            check_target(v1, a1, vmax, amax, jmax)  # (raises)
        return q0, v0, a0, q1, v1, a1, vmax, amax, jmax
    vals = [
        val.as_float(name, x)
        for name, x in (("q0", q0), ("v0", v0), ("a0", a0), ("q1", q1), ("v1", v1), ("a1", a1))
    ]
    vals += [
        val.positive_float(name, x) for name, x in (("vmax", vmax), ("amax", amax), ("jmax", jmax))
    ]
    check_target(vals[4], vals[5], vals[6], vals[7], vals[8])
    return vals


class Axis3:
    """Step 1 of one axis: brake, candidates, block.

    With ``solve=False`` only the brake and the problem after it; :meth:`solve` enumerates
    the candidates when they are needed (``block`` is None until then), and
    :meth:`below` tells without them whether a duration lies above every candidate.
    ``checked``: the arguments are floats already validated (finite, the limits > 0), only
    the target is checked against the limits."""

    def __init__(self, q0, v0, a0, q1, v1, a1, vmax, amax, jmax, solve=True, checked=False):
        if not checked:
            q0, v0, a0, q1, v1, a1, vmax, amax, jmax = _check_inputs(
                q0, v0, a0, q1, v1, a1, vmax, amax, jmax
            )
        elif not _target_inside(v1, a1, vmax, amax, jmax):
            check_target(v1, a1, vmax, amax, jmax)  # (raises)
        self.start = (q0, v0, a0)
        self.target = (q1, v1, a1)
        self.lims = (vmax, amax, jmax)
        if (-vmax <= v0 <= vmax and -amax <= a0 <= amax
                and not (a0 > 0 and v0 + (a0 * a0) / (2 * jmax) > vmax)
                and not (a0 < 0 and v0 + (a0 * a0) / (2 * -jmax) < -vmax)):
            tb0 = tb1 = jb = 0.0  # inside the limits: what brake_phases decides, written out
        else:
            (tb0, tb1), jb = brake_phases(v0, a0, vmax, amax, jmax)
        brake = []
        p, v, a = 0.0, v0, a0
        if tb0 > 0.0 or tb1 > 0.0:
            brake.append((tb0, jb))
            p, v, a = integ3(tb0, p, v, a, jb)
            if tb1 > 0.0:
                brake.append((tb1, 0.0))
                p, v, a = integ3(tb1, p, v, a, 0.0)
        self.brake = brake
        self.tb = math.fsum([d for d, _ in brake]) if brake else 0.0
        self.s = (p, v, a)  # state after braking, position relative to q0
        self.prob = Problem((q1 - q0) - p, v, a, v1, a1, vmax, amax, jmax)
        self.block: Block | None = None
        self._bound: float | None = -1.0  # duration_bound, once computed
        if solve:
            self.solve()

    def solve(self) -> Block:
        """The candidates and their :class:`Block` (enumerated once)."""
        if self.block is None:
            blk = block_from_cands(self.prob.solve(), self.tb)
            if blk is None:
                raise _unsolved("q1", self.target[0], "no valid profile found (numerical "
                                "failure); please report the input")
            self.block = blk
        return self.block

    def duration_bound(self) -> float | None:
        """An upper bound [s] on the duration of every candidate, brake included
        (:meth:`Problem.duration_bound`; None: no bound)."""
        if self._bound is not None and self._bound < 0.0:
            d = self.prob.duration_bound()
            self._bound = None if d is None else self.tb + d
        return self._bound

    def duration_estimate(self) -> float:
        """A rough guess [s] of the minimum duration, to order joints by (no bound): the
        brake, then a cruise at vmax reached and left at amax with infinite jerk, plus one
        jerk ramp."""
        pr = self.prob
        vm, am = pr.vmax, pr.amax
        vc = vm if pr.pd >= 0.0 else -vm
        e0, ef = vc - pr.v0, vc - pr.vf
        return self.tb + abs(pr.pd) / vm + (e0 * e0 + ef * ef) / (2.0 * am * vm) + am / pr.jmax

    def below(self, T: float) -> bool:
        """Whether every candidate is shorter than T [s], by more than the tolerances of
        :func:`plan_duration3` (then T is reachable, in no blocked interval and no
        candidate's duration): known from :meth:`duration_bound`, without solving."""
        b = self._bound
        if b is not None and b < 0.0:
            b = self.duration_bound()
        return b is not None and b < T * (1.0 - 1e-11) - 1e-11

    # -- the AxisSolver contract (core/synchronize.py) ------------------------------------
    @property
    def solved(self) -> bool:
        """Whether the candidates are enumerated (:meth:`solve`)."""
        return self.block is not None

    def minimum(self) -> float:
        """The minimum duration [s] (solves)."""
        return self.solve().t_min

    def lower_bound(self) -> float:
        """A duration no profile is shorter than, without solving: the brake's (weak; the
        time sync orders the joints by :meth:`sync_keys` instead)."""
        return self.tb

    def blocked(self) -> list[tuple[float, float]]:
        """The blocked intervals (solves): open ``(lo, hi)`` [s], exact."""
        return [(b.left, b.right) for b in self.solve().blocked]

    def at(self, T: float) -> StateProfile | None:
        """The profile of duration ``T`` [s] (:func:`plan_duration3`), None where ``T`` is
        blocked or below the minimum.

        Raises:
            InvalidInputError: No family reaches the (unblocked) duration.
        """
        try:
            return plan_duration3(self, T)
        except BlockedDurationError:
            return None

    def estimate(self) -> float:
        """Which joint the time sync solves first (the largest): :meth:`duration_estimate`."""
        return self.duration_estimate()

    def order_key(self) -> float:
        """The order the time sync solves the others in (largest first):
        :meth:`duration_bound`, inf where there is none."""
        b = self.duration_bound()
        return math.inf if b is None else b

    def can_matter(self, T: float) -> bool:
        """Whether some candidate may be as long as ``T`` (else :meth:`below`)."""
        return not self.below(T)

    def quick_at(self, T: float) -> StateProfile | None:
        """Unsolved and :meth:`below` ``T``: its profile of ``T`` (step 2 needs only the
        problem); None otherwise."""
        return plan_duration3(self, T) if self.block is None and self.below(T) else None

    def reach_points(self) -> list[float]:
        """The minimum and the right ends of the blocked intervals [s] (solves)."""
        blk = self.solve()
        return [blk.t_min] + [b.right for b in blk.blocked]

    def profile_of(self, c: Candidate) -> StateProfile:
        q0, v0, a0 = self.start
        q1, v1, a1 = self.target
        return build_profile(
            q0,
            v0,
            a0,
            q1,
            v1,
            a1,
            self.brake,
            c.t,
            c.j,
            self.lims,
            kind=f"UDDU/{LIM_NAMES[c.lim]}",
            direction=c.dirn,
            states=(c.p, c.v, c.a),
        )


def block3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax) -> Block:
    """Minimum duration and blocked intervals of one axis (durations include the brake)."""
    return Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax).solve()


def plan3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax, duration: float | None = None) -> StateProfile:
    """Time-optimal (or, with ``duration``, exactly that long) 3rd-order profile of one axis."""
    ax = Axis3(q0, v0, a0, q1, v1, a1, vmax, amax, jmax)
    if duration is None:
        blk = ax.solve()
        return ax.profile_of(blk._profiles[blk.t_min])
    return plan_duration3(ax, val.as_float("duration", duration))
