"""One 4th-order axis (:class:`Axis4`: brake, step 1, step 2, blocks), :func:`plan4`."""

from __future__ import annotations

import numpy as np

from ... import _validate as val
from ...errors import InvalidInputError
from ..order3 import Axis3
from ..state_profile import StateProfile
from .block import BlockSteps
from .brake import BrakeSteps
from .profile_check import unsolved, validated4
from .step1 import FastestSteps
from .step2 import DurationSteps


class Axis4(BrakeSteps, FastestSteps, DurationSteps, BlockSteps):
    """One joint of a 4th-order state-to-state move: its fastest profile (:attr:`profile`,
    :attr:`t_min`) and profiles of other durations (:meth:`at`). Arguments validated floats;
    see :func:`plan4`."""

    def __init__(self, q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax, allow_brake=True,
                 force_brake=False, solve=True):
        """``solve=False``: the fastest profile is found by :meth:`solve` (lazily: a joint of
        a time-synchronised move may only need :meth:`quick_at`)."""
        self.start = (q0, v0, a0, j0)
        self.target = (q1, v1, a1)
        self.lims = (vmax, amax, jmax, smax)
        self._ma_cache = {}
        self._jumps = {}  # the jumps found on each duration curve (step2.curve_at)
        self.brake = force_brake
        self._sub = None  # after a brake: the plan from the braked state
        self._bb = None  # the bang-bang optimum: (snap, arcs, {duration: arcs})
        self._vc = None  # the snap cruise at +-vmax is the optimum: its velocity
        self._alt_lifted = None  # brake: the lifted brake and its plan (lazily)
        self._forced = force_brake  # a fall-back of a plan after a brake: no further ones
        self._after_brake = False  # this is such a plan
        self._alt = None
        self._ax3 = None  # the 3rd-order plan of the same states (from _t_ref)
        self._ax3_bound = None  # the same, made by lower_bound (for _t_ref)
        self._allow_brake = allow_brake
        self._lb = None  # lower_bound, once the time sync asked for it
        self._min_alt = None  # the lifted brake and plan of the minimum, where that is one
        self.t_min = self.profile = None
        self._prefixes = self._make_prefixes(force_brake)
        if solve:
            self.solve()

    def solve(self):
        """Find the fastest profile (:attr:`t_min`, :attr:`profile`; once), or raise
        :class:`InvalidInputError` where no construction finds one."""
        if self.profile is not None:
            return
        force_brake = self._forced
        best = self._fastest()
        if best is None and self._allow_brake and not force_brake:
            self.brake = True
            self._prefixes = self._make_prefixes(True)
            best = self._fastest()
            if best is not None and best[1].n_brake:
                # a brake that does not depend on the duration (at the full jerk, then a plan
                # from where it ends), unless that is much slower
                split = self._split_brake()
                if split is not None and split[0] <= 1.05 * best[0]:
                    best = split
                else:
                    self._sub = None
            if best is None:
                best = self._lifted_brake()
            else:  # a lifted brake may be faster: the minimum is no longer than what at()
                lifted = self._fastest_lifted()  # reaches through the lifted brakes
                if lifted is not None and lifted[0] < best[0]:
                    best = lifted[:2]
                    self._min_alt = lifted[2]  # (other durations: its brake first)
        if best is None:
            raise unsolved("q1", self.target[0])
        self.t_min, self.profile = best

    def lower_bound(self):
        """A duration no profile of this joint within the limits is shorter than: the
        3rd-order minimum between the same (q, v, a) states (a 4th-order profile that holds
        |v|, |a|, |j| is a 3rd-order one); 0.0 where the start is beyond the limits. (A plan
        that brakes from inside them, e.g. where j0 forces an overshoot of vmax, may be
        shorter: the bound only orders the joints to solve.)"""
        (q0, v0, a0, j0), (vmax, amax, jmax, _) = self.start, self.lims
        if abs(v0) > vmax or abs(a0) > amax or abs(j0) > jmax:
            return 0.0
        try:
            ax3 = Axis3(q0, v0, a0, *self.target, vmax, amax, jmax)
        except InvalidInputError:
            return 0.0
        if ax3.brake:
            return 0.0
        self._ax3_bound = ax3
        return ax3.block.t_min

    # -- the AxisSolver contract (core/synchronize.py; lower_bound, at, quick_at and
    # reach_points are the axis's own) ----------------------------------------------------
    @property
    def solved(self):
        """Whether the fastest profile is found (:meth:`solve`)."""
        return self.profile is not None

    def minimum(self):
        """The minimum duration [s] (solves)."""
        self.solve()
        return self.t_min

    def blocked(self):
        """None known in advance: the planner's gaps are found where :meth:`at` misses
        (:meth:`gap`)."""
        return []

    def estimate(self):
        """Which joint the time sync solves first (the largest), and the order of the others:
        :meth:`lower_bound` (computed once)."""
        if self._lb is None:
            self._lb = self.lower_bound()
        return self._lb

    order_key = estimate

    def can_matter(self, T):
        """Whether the lower bound lies above ``T`` (then the joint may set the duration)."""
        return self.estimate() > T

    def quick_at(self, T):
        """A profile of duration ``T`` from the moving averages alone (:meth:`_ma_at`, no
        brake: within the limits by construction), without solving for the fastest one;
        None where they do not reach ``T``."""
        return None if self.brake else self._ma_at(T)


def zero_move4(q0, v0, a0, j0, q1, v1, a1, *lims):
    if not (q0 == q1 and v0 == v1 and a0 == a1 and j0 == 0.0):
        return None
    z = np.array([0.0])
    return StateProfile(t=z, q=np.array([q0]), v=np.array([v0]), a=np.array([a0]),
                        j=np.array([0.0]), u=np.zeros(0), order=4, limits=tuple(lims),
                        kind="zero")


def plan4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax,
          duration: float | None = None) -> StateProfile:
    """Snap-limited state-to-state profile (start jerk j0, target jerk 0) of one joint.

    Near time-optimal (see the module notes), or exactly ``duration`` long. ``u`` holds the
    snap of each segment, ``j`` the jerk at the knots; a start state outside the limits gets
    a brake pre-phase (``n_brake``).

    Raises:
        InvalidInputError: Bad input, a target outside the limits.
        BlockedDurationError: ``duration`` below the minimum or one the planner cannot reach
            (see the module notes: the planner's gaps).
    """
    args = validated4(q0, v0, a0, j0, q1, v1, a1, vmax, amax, jmax, smax)
    T = None if duration is None else val.as_float("duration", duration)
    z = zero_move4(*args)
    if z is not None and (T is None or T == 0.0):
        return z
    ax = Axis4(*args)
    if T is None:
        return ax.profile
    p = ax.at(T)
    if p is None:
        raise ax.blocked_error(T)
    return p
