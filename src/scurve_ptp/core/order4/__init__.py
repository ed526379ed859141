"""4th-order (snap-limited) state-to-state profiles of one joint (numpy only).

No closed form is known for this problem; :class:`Axis4` tries constructions, each exact (the
profile is integrated from its knots and checked), in this order:

* bang-bang snap: without an active limit the time-optimal control of the chain of four
  integrators switches the snap between +smax and -smax at most three times; the four arc
  durations solve the end conditions by Newton (bounded). Where it exceeds a or j, plateaus at
  the limit are inserted (active set) and the durations solved again. This is the optimum the
  LP oracle of the tests approaches (``benchmarks/lp_ratio4.py``: median 0.999 of the LP
  bound).
* ramped 3rd-order structure (where bang-bang does not converge, or ends far above the
  3rd-order minimum): the jerk plateaus of the 3rd-order optimum, reached by full-snap ramps,
  with a free snap arc first or last where the structure needs one more duration; solved by
  Newton and the active set. In jerk-dominated moves the LP optimum has this structure (the
  greedy active set from bang-bang can miss it: up to 1.75x the LP bound before).
* snap cruise at +-vmax (where the bang-bang plan exceeds vmax): the time-optimal (v, a, j)
  transitions (the 3rd-order solver one order up: (v, a, j) with snap control is a 3rd-order
  system) into and out of a cruise at the velocity limit.
* only when both fail, or for durations they do not reach: the moving average (a 3rd-order
  trajectory under the jerk limit j' <= jmax averaged over tau = 2 j'/smax is a 4th-order one;
  j' searched), the ramped 3rd order (every jerk jump of a 3rd-order profile replaced by a
  full-snap ramp, re-targeted by a bounded fixed point) and the snap cruise at any velocity.

A start jerk may first be ramped (full snap) towards a smaller one. A start state that no
construction holds within the limits gets a brake: the brake part of a full-jerk moving-average
brake plan (the 3rd-order brake of x3, the average one window later), then a plan from the
state where it ends (``n_brake`` marks the brake segments). The minimum after a brake is the
fastest of that plan and the lifted brakes (a 3rd-order brake of (v, a, j) to a cruise velocity,
then a plan from there), so that no duration the planner accepts is below it.

Given durations and time synchronisation: the bang-bang plan stretched by a fifth arc
(continuation in steps of 25 %), the cruise at a lower velocity, the moving averages with the
3rd-order part re-planned for ``T - tau`` (3rd-order step 2, blocked intervals exact), the other
constructions along their parameter (bisection). A duration none of them reaches is reported
as blocked (:class:`~scurve_ptp.BlockedDurationError`): unlike 3rd order these are the
planner's gaps, not proven physical ones — a physically reachable duration may be among them,
never the reverse.

Every search is bounded (Newton: ``BB_NEWTON_ITER`` steps, bisections ``BISECT_MAX_ITER``,
golden sections ``GOLDEN_MAX_ITER``, fixed points ``_R4_FIXED_POINT_ITER``). Slow: milliseconds
per joint, tens of milliseconds when the first two constructions fail.

One module per concept: :mod:`.profile_check` (integration, extrema, violations, the knots of a
plan, the input checks), :mod:`.bangbang` (bang-bang snap, limit plateaus, homotopy),
:mod:`.ramped` (the constructions over the 3rd-order solver), :mod:`.cruise` (the snap cruise),
:mod:`.moving_average`, :mod:`.brake`, :mod:`.step1` (the fastest construction), :mod:`.step2`
(a given duration), :mod:`.block` (blocked durations, the candidate sync) and :mod:`.axis`
(:class:`Axis4` — its parts are the mixins of those modules —, :func:`plan4`). Their names are
public to the package (the tests use them).
"""

from .axis import Axis4, plan4, zero_move4
from .profile_check import check_target4, ramp_velocity, validated4

__all__ = [
    "Axis4",
    "check_target4",
    "plan4",
    "ramp_velocity",
    "validated4",
    "zero_move4",
]
