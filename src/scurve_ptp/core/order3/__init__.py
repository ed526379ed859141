"""3rd-order (jerk-limited) state-to-state profiles of one joint (numpy only).

3rd order (jerk-limited): any start state ``(q0, v0, a0)`` to any target ``(q1, v1, a1)`` with
``|v1| <= vmax``, ``|a1| <= amax`` (and a target that does not force a velocity overshoot),
under ``|v| <= vmax``, ``|a| <= amax``, ``|j| <= jmax``; the same minimum duration as Ruckig
(to ~1e-14 relative in the tests):

* Step 1 (minimum duration): a braking pre-phase brings an out-of-limit start state back
  (Ruckig's rule); then every candidate of the UDDU family (jerk +J, 0, -J, 0, -J, 0, +J;
  J = +-jmax) is solved for each combination of reached limits by closed forms or by the real
  roots of a quartic / quadratic (Ferrari / companion matrix, at most :data:`NEWTON_MAX_ITER`
  polishing steps); every candidate is integrated exactly and kept if it reaches the target
  and holds the limits. The fastest is time-optimal; the set of valid ones gives the blocked
  intervals (:class:`Block`, Ruckig's rule). A structure without a velocity plateau is not
  solved where a bound on its displacement (``Problem.no_cruise_possible``) shows that no
  root could pass the check, nor where its quartic (the final position error times a known
  factor) keeps one sign beyond the accepted error over the durations its acceleration
  limits allow (``Problem.root_window``: Bernstein coefficients on that interval).
* Step 2 (a given duration): one-parameter families (cruise at a lower velocity, UDUD without
  plateaus, step-1 profiles under lowered limits) with bracketed, iteration-bounded searches
  (:data:`BISECT_MAX_ITER`); the cruise velocity is the unique valid root of the displacement
  error, found by a safeguarded Newton iteration (the grid search only where that fails).
  Completeness is empirical: a duration no family covers raises an
  :class:`~scurve_ptp.InvalidInputError` naming ``duration``, never a wrong profile.
* Time synchronisation of n joints (:func:`..synchronize.time_sync`, over :class:`Axis3`'s
  AxisSolver methods): the earliest duration outside every joint's blocked intervals. A
  joint whose every candidate is shorter than another joint's minimum
  (:meth:`Axis3.duration_bound`: closed forms, no polynomial) can neither be the slowest nor
  block that duration: its candidates are not enumerated at all (``Axis3(..., solve=False)``;
  step 2 needs only its problem).

The result is a :class:`~..state_profile.StateProfile` with ``order=3``. :class:`Axis3` (step 1
of one axis) and :func:`plan_duration3` (step 2) are the building blocks :mod:`..order4` and
:mod:`..state_to_state` use.

One module per concept (as Ruckig's): :mod:`.roots` (polynomial roots, bounded searches),
:mod:`.polynomials` (the families' coefficients), :mod:`.profile_check` (a candidate, its check,
the limit flags, the profile it becomes), :mod:`.step1` (the minimum-duration families),
:mod:`.brake`, :mod:`.block` (blocked intervals), :mod:`.cruise` and :mod:`.step2` (a given
duration), :mod:`.axis` (one axis: :class:`Axis3`, :func:`plan3`, :func:`block3`). Their names
are public to the package (the tests use them).
"""

from .axis import Axis3, block3, check_target, plan3
from .block import Block, Interval
from .profile_check import LIM_ABS, LIM_REL, integ3
from .roots import BISECT_MAX_ITER, EPS, NEWTON_MAX_ITER, illinois
from .step2 import plan_duration3

__all__ = [
    "BISECT_MAX_ITER",
    "EPS",
    "LIM_ABS",
    "LIM_REL",
    "NEWTON_MAX_ITER",
    "Axis3",
    "Block",
    "Interval",
    "block3",
    "check_target",
    "illinois",
    "integ3",
    "plan3",
    "plan_duration3",
]
