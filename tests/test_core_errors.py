"""Bad input to the core raises InvalidInputError naming the argument, joint and value."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scurve_ptp import (
    IKError,
    InvalidInputError,
    ScurvePtpError,
    plan_axis,
    plan_joints,
    plan_joints_batch,
)

NAN, INF = math.nan, math.inf
GOOD = dict(vmax=1.0, amax=2.0, jmax=10.0, smax=100.0)


def raised(fn, *args, **kw) -> InvalidInputError:
    with pytest.raises(InvalidInputError) as exc:
        fn(*args, **kw)
    err = exc.value
    assert isinstance(err, ValueError) and isinstance(err, ScurvePtpError)
    return err


def check(err: InvalidInputError, argument: str, index: int | None, value) -> None:
    assert err.argument == argument
    assert err.index == index
    msg = str(err)
    assert argument in msg
    if index is not None:
        assert f"{argument}[{index}]" in msg and f"joint {index}" in msg
    if isinstance(value, float) and math.isnan(value):
        assert math.isnan(err.value) and "nan" in msg
    else:
        assert err.value == value or str(value) in msg
        assert repr(value) in msg or str(value) in msg
    assert "valid" in msg


# -- plan_axis ---------------------------------------------------------------------------
@pytest.mark.parametrize(("arg", "value"), [
    ("q0", NAN), ("q0", INF), ("q1", -INF), ("q1", "far"),
    ("vmax", 0.0), ("vmax", -1.0), ("vmax", NAN), ("vmax", INF),
    ("amax", 0.0), ("amax", -INF), ("jmax", -2.0), ("jmax", None),
    ("smax", 0.0), ("smax", NAN), ("smax", -3.0),
])
def test_plan_axis_rejects(arg, value):
    kw = dict(q0=0.0, q1=1.0, **GOOD)
    kw[arg] = value
    err = raised(plan_axis, **kw)
    check(err, arg, None, value)


# -- plan_joints -------------------------------------------------------------------------
@pytest.mark.parametrize(("arg", "value", "index", "bad"), [
    ("q0", [0.0, 0.0, NAN], 2, NAN),
    ("q0", [INF, 0.0, 0.0], 0, INF),
    ("q1", [1.0, -INF, 1.0], 1, -INF),
    ("vmax", [1.0, 0.0, 1.0], 1, 0.0),
    ("vmax", [1.0, 1.0, NAN], 2, NAN),
    ("amax", [-1.0, 1.0, 1.0], 0, -1.0),
    ("jmax", [1.0, INF, 1.0], 1, INF),
    ("smax", [1.0, 1.0, -5.0], 2, -5.0),
    ("smax", [1.0, 0.0, 1.0], 1, 0.0),
])
def test_plan_joints_rejects_bad_joint(arg, value, index, bad):
    kw = dict(q0=[0.0, 0.0, 0.0], q1=[1.0, 2.0, 3.0], **GOOD)
    kw[arg] = value
    err = raised(plan_joints, **kw)
    check(err, arg, index, bad)


@pytest.mark.parametrize(("arg", "value"), [("vmax", 0.0), ("amax", NAN), ("smax", -INF)])
def test_plan_joints_rejects_bad_scalar_limit(arg, value):
    kw = dict(q0=[0.0, 0.0], q1=[1.0, 2.0], **GOOD)
    kw[arg] = value
    check(raised(plan_joints, **kw), arg, None, value)


@pytest.mark.parametrize(("arg", "value", "needle"), [
    ("q1", [1.0, 2.0], "3 joints"),
    ("q0", [[0.0, 0.0, 0.0]], "1-D"),
    ("q0", [], "non-empty"),
    ("q0", 0.0, "1-D"),
    ("vmax", [1.0, 1.0], "3 joints"),
    ("jmax", [[1.0, 1.0, 1.0]], "3 joints"),
    ("amax", "fast", "real"),
])
def test_plan_joints_rejects_bad_shape(arg, value, needle):
    kw = dict(q0=[0.0, 0.0, 0.0], q1=[1.0, 2.0, 3.0], **GOOD)
    kw[arg] = value
    err = raised(plan_joints, **kw)
    assert err.argument == arg
    assert needle in str(err)


@pytest.mark.parametrize("sync", ["fast", "", None, "TIME", ["time"]])
def test_unknown_sync(sync):
    err = raised(plan_joints, [0.0], [1.0], sync=sync, **GOOD)
    assert err.argument == "sync" and "'time'" in str(err) and "'phase'" in str(err)
    err = raised(plan_joints_batch, [[0.0]], [[1.0]], sync=sync, **GOOD)
    assert err.argument == "sync"


def test_move_too_long_for_double_precision():
    for sync in ("time", "phase", "none"):
        err = raised(plan_joints, [0.0, -1e308], [0.0, 1e308], sync=sync, **GOOD)
        assert err.argument == "q1" and err.index == 1
        err = raised(plan_joints_batch, [[0.0, -1e308]], [[0.0, 1e308]], sync=sync, **GOOD)
        assert err.argument == "Q1" and err.index == 1
    # a finite move whose duration overflows: the limit with the largest time scale is
    # named, here vmax (d/v = 1e311 s, against sqrt(d/a) = 3e155 s, ...)
    err = raised(plan_joints, [0.0], [1e308], 1e-3, 1e-3, 1e-3, 1e-3)
    assert err.argument == "vmax" and err.index == 0 and "overflow" in str(err)
    assert raised(plan_axis, 0.0, 1e308, 1e-3, 1e-3, 1e-3, 1e-3).argument == "vmax"


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_overflow_names_the_limit_not_the_goal(sync):
    """plan_axis(0, 1, vmax=1, amax=1, jmax=1e-320) blamed q1 = 1.0. A move of 1
    at jerk 1e-320 needs Tj ~ a/j = 1e320 s > 1.8e308: jmax is the cause and is named."""
    err = raised(plan_axis, 0.0, 1.0, vmax=1.0, amax=1.0, jmax=1e-320)
    assert err.argument == "jmax" and err.value == 1e-320 and err.index is None
    msg = str(err)
    assert msg.startswith("jmax = 1e-320 is invalid")
    assert "too small for a move of |q1 - q0| = 1" in msg and "overflow" in msg
    err = raised(plan_joints, [0.0, 0.0], [1.0, 1.0], 1.0, 1.0, [1.0, 1e-320], sync=sync)
    assert (err.argument, err.index, err.value) == ("jmax", 1, 1e-320)
    err = raised(plan_joints_batch, [[0.0, 0.0]] * 3, [[1.0, 1.0]] * 2 + [[1.0, 2.0]],
                 [1e-310, 1.0], 1.0, 1.0, sync=sync)
    # moves 0 and 1 overflow (joint 0 at v = 1e-310): the first one is reported
    assert (err.argument, err.index, err.value) == ("vmax", 0, 1e-310)
    assert "move 0" in str(err)


@pytest.mark.parametrize("bad", [True, False, np.True_, [1.0, True], (np.False_, 1.0),
                                 np.array([True, True])])
def test_bools_are_not_limits(bad):
    """True read as 1.0 was accepted as a limit; a bool is rejected."""
    for arg in ("vmax", "amax", "jmax", "smax"):
        kw = dict(q0=[0.0, 0.0], q1=[1.0, 2.0], **GOOD)
        kw[arg] = bad
        err = raised(plan_joints, **kw)
        assert err.argument == arg and "bool" in str(err)
        err = raised(plan_joints_batch, [kw["q0"]], [kw["q1"]],
                     **{k: kw[k] for k in GOOD})
        assert err.argument == arg
        if np.ndim(bad) == 0:
            kw1 = dict(q0=0.0, q1=1.0, **GOOD)
            kw1[arg] = bad
            assert raised(plan_axis, **kw1).argument == arg


def test_bools_are_not_positions_times_or_factors():
    assert raised(plan_axis, True, 1.0, **GOOD).argument == "q0"
    assert raised(plan_joints, [0.0, True], [1.0, 1.0], **GOOD).argument == "q0"
    assert raised(plan_joints_batch, [[0.0, 0.0]], [[1.0, np.True_]], **GOOD).argument == "Q1"
    tr = plan_joints([0.0], [1.0], **GOOD)
    assert raised(tr.sample, True).argument == "dt"
    assert raised(plan_axis(0.0, 1.0, **GOOD).time_scaled, True).argument == "lam"


STRINGS = ["1", b"1", np.str_("1"), np.bytes_(b"1"), " 1.0 "]  # float() reads each as 1.0


@pytest.mark.parametrize("text", STRINGS)
def test_strings_are_not_numbers(text):
    """plan_axis("0", "1", 1, 1, 1, 1) returned a duration (float() reads "1" as
    1.0); a string is rejected like a bool, naming the argument and the joint."""
    for arg in ("q0", "q1", "vmax", "amax", "jmax", "smax"):
        kw = dict(q0=0.0, q1=2.0, **GOOD)
        kw[arg] = text
        err = raised(plan_axis, **kw)
        assert err.argument == arg and err.value == text and "string" in str(err)
        kw = dict(q0=[0.0, 0.0], q1=[1.0, 2.0], **GOOD)
        kw[arg] = [1.0, text]  # the second joint
        err = raised(plan_joints, **kw)
        assert (err.argument, err.index, err.value) == (arg, 1, text)
        assert f"{arg}[1] (joint 1)" in str(err) and "string" in str(err)
        if arg.endswith("max"):
            kw[arg] = text  # a scalar limit for every joint
            assert raised(plan_joints, **kw).argument == arg
            bkw = {k: kw[k] for k in GOOD}
            assert raised(plan_joints_batch, [[0.0, 0.0]], [[1.0, 2.0]], **bkw).argument == arg
        else:
            Q = [[0.0, 0.0], [1.0, 1.0]]
            Qbad = [[0.0, 0.0], [1.0, text]]
            bkw = dict(Q0=Qbad, Q1=Q) if arg == "q0" else dict(Q0=Q, Q1=Qbad)
            err = raised(plan_joints_batch, **bkw, **GOOD)
            assert (err.argument, err.index) == (arg.upper(), 1) and "move 1" in str(err)
    tr = plan_joints([0.0], [1.0], **GOOD)
    assert raised(tr.sample, text).argument == "dt"
    assert raised(tr.evaluate, text).argument == "t"
    assert raised(tr.evaluate, [0.0, text]).argument == "t"
    assert raised(plan_axis(0.0, 1.0, **GOOD).evaluate, text).argument == "t"
    assert raised(plan_axis(0.0, 1.0, **GOOD).time_scaled, text).argument == "lam"


def test_string_arrays_are_not_numbers():
    """numpy's float cast reads a str/bytes array ('<U1', '|S1') as numbers; rejected."""
    for dtype in ("U", "S"):
        q = np.array(["0", "1"]).astype(dtype)
        err = raised(plan_joints, q, [1.0, 2.0], **GOOD)
        assert err.argument == "q0" and "strings" in str(err)
        err = raised(plan_joints, [0.0, 0.0], [1.0, 2.0], **{**GOOD, "jmax": q})
        assert err.argument == "jmax" and "strings" in str(err)
        err = raised(plan_joints_batch, np.zeros((1, 2)), q.reshape(1, 2), **GOOD)
        assert err.argument == "Q1" and "strings" in str(err)
        tr = plan_joints([0.0], [1.0], **GOOD)
        assert raised(tr.evaluate, q).argument == "t"
    # an object array mixing numbers and text
    err = raised(plan_joints, np.array([0.0, "1"], dtype=object), [1.0, 2.0], **GOOD)
    assert err.argument == "q0" and "string" in str(err)


def test_number_types_other_than_float_still_accepted():
    """The validators' fast path takes only plain int/float; everything else real goes the
    slow path and must still plan (a Fraction, numpy scalars of other widths)."""
    from fractions import Fraction

    tr = plan_joints([Fraction(0), np.float32(0.0)], [np.int8(1), Fraction(2)], **GOOD)
    ref = plan_joints([0.0, 0.0], [1.0, 2.0], **GOOD)
    assert tr.duration == ref.duration and tr.q1 == (1.0, 2.0)


def test_batch_errors_show_the_value_and_the_move():
    """batch shape errors printed Q1 = 'array'."""
    q0 = [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
    err = raised(plan_joints_batch, q0, [[1.0, 1.0], [1.0, 1.0], [1.0, "x"]], **GOOD)
    assert (err.argument, err.index, err.value) == ("Q1", 1, "x")
    assert "Q1[1] (joint 1) = 'x'" in str(err) and "move 2" in str(err)
    err = raised(plan_joints_batch, q0, [[1.0, 1.0], [1.0], [1.0, 1.0]], **GOOD)
    assert err.argument == "Q1" and "Q1 = [1.0]" in str(err) and "move 1" in str(err)
    err = raised(plan_joints_batch, q0, np.ones((3, 3)), **GOOD)
    assert "'array'" not in str(err) and "Q1 = [[1.0, 1.0, 1.0]," in str(err)
    err = raised(plan_joints_batch, np.zeros(30), np.ones(30), **GOOD)
    assert "'array'" not in str(err) and "<array of shape (30,)" in str(err)


# -- plan_joints_batch -------------------------------------------------------------------
def test_batch_rejects():
    q0 = np.zeros((4, 3))
    q1 = np.ones((4, 3))
    bad = q1.copy()
    bad[3, 2] = NAN
    err = raised(plan_joints_batch, q0, bad, **GOOD)
    check(err, "Q1", 2, NAN)
    assert "move 3" in str(err)
    err = raised(plan_joints_batch, q0, np.ones((4, 2)), **GOOD)
    assert err.argument == "Q1" and "(4, 3)" in str(err)
    err = raised(plan_joints_batch, np.zeros(3), np.ones(3), **GOOD)
    assert err.argument == "Q0" and "2-D" in str(err)
    err = raised(plan_joints_batch, q0, q1, vmax=[1.0, -1.0, 1.0], amax=1, jmax=1)
    check(err, "vmax", 1, -1.0)
    err = raised(plan_joints_batch, q0, q1, vmax=[1.0, 1.0], amax=1, jmax=1)
    assert err.argument == "vmax"


# -- evaluation --------------------------------------------------------------------------
def test_evaluate_and_sample_reject():
    tr = plan_joints([0.0], [1.0], **GOOD)
    assert raised(tr.evaluate, [0.0, NAN]).argument == "t"
    for dt in (0.0, -1.0, NAN, INF, "x"):
        assert raised(tr.sample, dt).argument == "dt"
    p = plan_axis(0.0, 1.0, **GOOD)
    assert raised(p.evaluate, NAN).argument == "t"


def test_never_nan_at_extremes():
    """Far corners of the input space either plan finite trajectories or raise."""
    for d in (5e-324, 1e-300, 1e-9, 1e4, 1e12):
        for lim in (1e-3, 1e6):
            for smax in (None, lim):
                for sync in ("time", "phase", "none"):
                    tr = plan_joints([0.0, 1.0], [d, 1.0 + d], lim, lim, lim, smax, sync=sync)
                    t = np.linspace(0.0, tr.duration, 101)
                    for x in tr.evaluate(t):
                        assert np.all(np.isfinite(x))


def test_error_constructors_keep_their_data():
    e = InvalidInputError("vmax", -1.0, "0 < value < inf", 3, detail="from robot limits")
    assert (e.argument, e.value, e.valid, e.index) == ("vmax", -1.0, "0 < value < inf", 3)
    assert str(e) == ("vmax[3] (joint 3) = -1.0 is invalid; valid: 0 < value < inf "
                      "(from robot limits)")
    # the positional signature (robot.py, ptp.py, cli.py call it) is unchanged
    e = InvalidInputError("xyz", float("nan"), "a finite real number", 2, None)
    assert str(e) == "xyz[2] (joint 2) = nan is invalid; valid: a finite real number"
    ik = IKError("no convergence", q=[0.0, 1.0], position_error=1e-3, rotation_error=0.01)
    assert isinstance(ik, ScurvePtpError) and not isinstance(ik, ValueError)
    assert ik.q == [0.0, 1.0] and ik.position_error == 1e-3 and ik.rotation_error == 0.01


def test_time_scaled_rejects_bad_factor():
    p = plan_axis(0.0, 1.0, **GOOD)
    for lam in (0.0, -1.0, NAN, INF):
        assert raised(p.time_scaled, lam).argument == "lam"


def test_error_index_says_joint_only_for_joints():
    """"(joint i)" was printed for xyz and quaternion components too."""
    e = InvalidInputError("xyz", float("nan"), "a finite real number", 2, what="component")
    assert str(e) == "xyz[2] = nan is invalid; valid: a finite real number"
    assert e.what == "component" and e.index == 2
    e = InvalidInputError("quat", 5.0, "a unit quaternion", 3, what=None)
    assert str(e) == "quat[3] = 5.0 is invalid; valid: a unit quaternion"
    e = InvalidInputError("velocity", -1.0, "0 < value < inf", 0, what="shoulder_pan_joint")
    assert str(e) == ("velocity[0] (joint 'shoulder_pan_joint') = -1.0 is invalid; "
                      "valid: 0 < value < inf")
    e = InvalidInputError("vmax", -1.0, "0 < value < inf", 3)
    assert e.what == "joint" and "vmax[3] (joint 3) = -1.0" in str(e)


def test_error_shows_numpy_values_plainly():
    """N7: --jerk 1 2 printed jerk = array([1., 2.])."""
    e = InvalidInputError("jerk", np.array([1.0, 2.0]), "3 values")
    assert str(e) == "jerk = [1.0, 2.0] is invalid; valid: 3 values"
    e = InvalidInputError("vmax", np.float64(-2.0), "0 < value < inf", 1)
    assert str(e) == "vmax[1] (joint 1) = -2.0 is invalid; valid: 0 < value < inf"
    assert isinstance(e.value, np.float64)  # the attribute keeps the original value
    # a continuous joint's (cos, sin) pair printed (np.float64(2.0), np.float64(0.0))
    pair = (np.float64(2.0), np.float64(0.0))
    e = InvalidInputError("goal", pair, "(cos, sin) of unit norm", 0, what="joint_1")
    assert str(e) == ("goal[0] (joint 'joint_1') = (2.0, 0.0) is invalid; "
                      "valid: (cos, sin) of unit norm")
    assert e.value is pair
    e = InvalidInputError("q", [np.float32(0.5), np.array([1, 2]), "x", None], "numbers")
    assert str(e) == "q = [0.5, [1, 2], 'x', None] is invalid; valid: numbers"


@pytest.mark.parametrize("args", [
    (0.0, 0.3, 3.14, 15.0, 1e-200, 600.0),  # T = 7e100 s and q spanning 5.6e100 before
    (0.0, 1.0, 1e-300, 1e-300, 1e25),  # a bare ZeroDivisionError before
])
def test_extreme_limits_are_a_typed_precision_error(args):
    """Limits so far apart that the closed form loses double precision: a typed error naming
    a limit, from plan_axis and from plan_joints (every sync), never a profile whose duration
    and peaks do not describe the move (vmax T within [d, 2 d] for every valid S-curve)."""
    with pytest.raises(InvalidInputError, match="too long for double precision") as info:
        plan_axis(*args)
    assert info.value.argument in ("vmax", "amax", "jmax", "smax")
    for sync in ("time", "phase", "none"):
        q0, q1, *lims = args
        with pytest.raises(InvalidInputError, match="double precision"):
            plan_joints([q0, 0.0], [q1, 1.0], *lims, sync=sync)
        with pytest.raises(InvalidInputError, match="double precision|large enough"):
            plan_joints_batch([[q0, 0.0]], [[q1, 1.0]], *lims, sync=sync)


def test_precision_bound_holds_for_valid_moves():
    """The bound the precision check uses: d <= vmax_reached T <= 2 d on random moves over
    24 decades of limits and lengths (independent of the check: the cascade's own output)."""
    from scurve_ptp.core.rest_to_rest import cascade_scalar

    rng = np.random.default_rng(3)
    for i in range(20000):
        d = 10 ** rng.uniform(-12, 12)
        v, a, j = 10 ** rng.uniform(-8, 8, 3)
        s = 10 ** rng.uniform(-8, 12) if i % 2 else math.inf
        ts, tj, ta, tv, jm, am, vm = cascade_scalar(d, v, a, j, s)[:7]
        T = 8 * ts + 4 * tj + 2 * ta + tv
        if math.isfinite(T):
            assert d * (1 - 1e-9) <= vm * T <= 2 * d * (1 + 1e-9), (d, v, a, j, s)
