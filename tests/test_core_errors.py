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
    err = raised(plan_joints, [0.0], [1e308], 1e-3, 1e-3, 1e-3, 1e-3)
    assert err.argument == "q1" and err.index == 0 and "overflows" in str(err)
    assert raised(plan_axis, 0.0, 1e308, 1e-3, 1e-3, 1e-3, 1e-3).argument == "q1"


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
    ik = IKError("no convergence", q=[0.0, 1.0], position_error=1e-3, rotation_error=0.01)
    assert isinstance(ik, ScurvePtpError) and not isinstance(ik, ValueError)
    assert ik.q == [0.0, 1.0] and ik.position_error == 1e-3 and ik.rotation_error == 0.01


def test_time_scaled_rejects_bad_factor():
    p = plan_axis(0.0, 1.0, **GOOD)
    for lam in (0.0, -1.0, NAN, INF):
        assert raised(p.time_scaled, lam).argument == "lam"
