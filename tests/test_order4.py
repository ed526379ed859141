"""The 4th-order solver (``core/order4/``): its minimum is the minimum of what it accepts.

Starts that need a brake or an overshoot (beyond vmax, amax or jmax, or a jerk that carries
the velocity over its limit): the minimum duration ``plan_axis`` reports must be no longer
than any duration ``plan_axis(..., duration=T)`` accepts. Checked by trying durations below
the minimum — a scan over [0.25, 1) of it and a bisection-like approach to it from below
(``t_min (1 - 2^-k)``) — each must be refused (``BlockedDurationError``). The issue's three
moves (reported 25.84 s, 103.9 s and 317.4 s while 18.93 s, 57.6 s and 90 s were accepted)
are kept, and two brake starts are held to the LP bound from the brake's end state
(the oracle of test_state_to_state: piecewise-constant snap, HiGHS).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_state_to_state import _lp_min_duration

import scurve_ptp as sp
from scurve_ptp.errors import BlockedDurationError

ISSUE = [  # (args, kw, a duration the planner accepted below the minimum it reported)
    ((0, 1, 1, 1, 1, 1.0), {"a0": 2.0}, 18.93),
    ((0, 1, 1, 1, 1, 0.2), {"a0": 2.0}, 57.6),
    ((-0.43, -1.55, 0.75, 1.4, 1.95, 0.25),
     {"v0": -0.1, "a0": -0.15, "j0": 0.9, "v1": -0.6, "a1": -0.27}, 90.0),
]


@pytest.mark.parametrize("case", ISSUE)
def test_issue_minimum_is_no_longer_than_an_accepted_duration(case):
    args, kw, accepted = case
    p = sp.plan_axis(*args, **kw)
    q = sp.plan_axis(*args, **kw, duration=accepted)
    assert q.duration == pytest.approx(accepted, rel=1e-12)
    assert p.duration <= accepted


def _brake_starts(n, seed):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        vmax, amax, jmax = rng.uniform(0.5, 2.0, 3)
        smax = jmax * 10 ** rng.uniform(-0.5, 1.5)
        v0, a0, j0 = (rng.uniform(-0.6, 0.6) * x for x in (vmax, amax, jmax))
        kind = len(out) % 4
        if kind == 0:
            v0 = rng.choice([-1, 1]) * rng.uniform(1.05, 1.6) * vmax
        elif kind == 1:
            a0 = rng.choice([-1, 1]) * rng.uniform(1.05, 2.5) * amax
        elif kind == 2:
            j0 = rng.choice([-1, 1]) * rng.uniform(1.05, 2.0) * jmax
        else:  # inside the limits, but the jerk carries v over vmax
            v0 = 0.95 * vmax
            a0 = 0.8 * amax
            j0 = 0.9 * jmax
        q0, q1 = rng.normal(0, 1.5, 2)
        v1, a1 = rng.uniform(-0.4, 0.4) * vmax, rng.uniform(-0.3, 0.3) * amax
        try:
            p = sp.plan_axis(q0, q1, vmax, amax, jmax, smax, v0=v0, a0=a0, j0=j0, v1=v1, a1=a1)
        except sp.InvalidInputError:
            continue
        if p.n_brake:
            out.append(((q0, q1, vmax, amax, jmax, smax),
                        {"v0": v0, "a0": a0, "j0": j0, "v1": v1, "a1": a1}, p))
    return out


def _refused(args, kw, T):
    try:
        sp.plan_axis(*args, **kw, duration=T)
    except BlockedDurationError:
        return True
    return False


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_no_duration_below_the_minimum_is_accepted(seed):
    for args, kw, p in _brake_starts(4, seed):
        t = p.duration
        below = [t * f for f in np.linspace(0.25, 0.98, 10)]
        below += [t * (1 - 2.0**-k) for k in range(2, 14, 2)]
        accepted = [T for T in below if not _refused(args, kw, T)]
        assert not accepted, (args, kw, t, accepted[:3])
        assert not _refused(args, kw, t)


def test_brake_starts_at_the_lp_bound_after_their_brake():
    for args, kw, p in _brake_starts(2, 5):
        q0, q1, vmax, amax, jmax, smax = args
        k = p.n_brake
        x0 = [float(p.q[k]), float(p.v[k]), float(p.a[k]), float(p.j[k])]
        x1 = [q1, kw["v1"], kw["a1"], 0.0]
        rest = p.duration - p.brake_duration
        t_lp = _lp_min_duration(x0, x1, (vmax, amax, jmax, smax), rest, steps=100)
        assert t_lp is not None
        assert rest <= 1.10 * t_lp, (args, kw, rest, t_lp)


@pytest.mark.parametrize("T", [1000.0, 5000.0, 1e4])
def test_long_profiles_are_refused_not_jumping(T):
    """The issue's long profiles: knots at absolute times up to T with 1e-6 s segments
    (jmax / smax) end with a jerk jump (3.8e-5 at 1000 s) or exceed jmax (5000 s) or fail
    ("please report", 1e4 s): a typed error naming the duration and the longest allowed
    (1e-9 jmax / (smax eps) = 4.5 s); the minimum (1.7 s) is still planned and its jerk ends
    at 0 to 1e-9 of jmax."""
    args = (0, 1, 1, 1, 1, 1e6)
    with pytest.raises(sp.InvalidInputError, match="too long for double precision") as info:
        sp.plan_axis(*args, v0=0.5, v1=0.5, duration=T)
    assert info.value.argument == "duration" and "4.5036 s" in str(info.value)
    p = sp.plan_axis(*args, v0=0.5, v1=0.5)
    k = len(p.u)
    end = p.j[k - 1] + (p.t[k] - p.t[k - 1]) * p.u[k - 1]
    assert abs(end) <= 1e-9
    with pytest.raises(sp.InvalidInputError, match="joint 1: too long"):
        sp.plan_joints([0, 0], [1, 1], 1, 1, 1, [10.0, 1e6], v0=[0.1, 0.5], duration=T)
