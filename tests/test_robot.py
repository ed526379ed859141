"""Robots: bundled configs, URDF loading, locked and continuous joints, poses."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import (
    KINOVA_URDF,
    PANDA_URDF,
    TABLE3_A,
    TABLE3_GOAL,
    TABLE3_J,
    TABLE3_S,
    TABLE3_V,
    UR5_URDF,
    bundled,
    fk_direct,
    kinova,
    random_q,
)

from scurve_ptp import InvalidInputError, ScurvePtpError, plan_lin, plan_ptp
from scurve_ptp.robot import Robot, as_se3, bundled_robots, load_robot, pose, robots_dir

LIMITS = dict(acceleration=5.0, jerk=50.0, snap=1000.0)


def test_bundled_robots_listed_and_loadable():
    info = bundled_robots()
    assert set(info) >= {"ur5", "panda", "paper5dof"}
    expected = {"ur5": (6, "tool0"), "panda": (7, "panda_hand_tcp"), "paper5dof": (5, "tool0")}
    for name, (dof, frame) in expected.items():
        assert info[name]["dof"] == dof
        assert info[name]["ee_frame"] == frame
        r = bundled(name)
        assert isinstance(r, Robot)
        assert (r.nv, r.ee_frame) == (dof, frame)
        for arr in (r.velocity, r.acceleration, r.jerk, r.snap):
            assert arr.shape == (dof,) and np.all(arr > 0) and np.all(np.isfinite(arr))
        assert r.lower.shape == r.upper.shape == r.home.shape == (r.nq,)
        assert r.within_limits(r.home)
        assert r.visual_model is not None and r.visual_model.ngeoms > 0
        # paper5dof's shapes are a guess at the paper's robot: visual only, no collision
        assert r.has_collision_geometry == (name != "paper5dof")
        assert r.model.getFrameId(frame) == r.ee_frame_id


def test_bundled_configs_found_in_repository_or_wheel():
    folder = robots_dir()
    assert (folder / "ur5.toml").is_file()
    assert (folder / "paper5dof.urdf").is_file()


def test_paper5dof_has_table3_limits_and_reaches_its_goal():
    r = bundled("paper5dof")
    np.testing.assert_array_equal(r.velocity, TABLE3_V)
    np.testing.assert_array_equal(r.acceleration, TABLE3_A)
    np.testing.assert_array_equal(r.jerk, TABLE3_J)
    np.testing.assert_array_equal(r.snap, [TABLE3_S] * 5)
    # The URDF itself carries Table 3's velocities.
    np.testing.assert_array_equal(r.model.velocityLimit, TABLE3_V)
    np.testing.assert_array_equal(r.home, np.zeros(5))
    assert r.within_limits(np.array(TABLE3_GOAL))
    # Chain of Figure 7: base yaw (z), three pitches (y), wrist roll (x).
    axes = [j.shortname() for j in r.model.joints[1:]]
    assert axes == ["JointModelRZ", "JointModelRY", "JointModelRY", "JointModelRY",
                    "JointModelRX"]
    # Plausible masses: every link has mass, total a few kg.
    masses = [r.model.inertias[i].mass for i in range(1, r.model.njoints)]
    assert all(m > 0 for m in masses) and 2.0 < sum(masses) < 20.0


def test_ur5_velocity_defaults_to_the_urdf():
    # A URDF path without velocity= takes the URDF's limits (the bundled "ur5" overrides
    # them with the datasheet's pi rad/s: test_ur5_velocity_is_the_datasheet_180_deg_per_s).
    r = load_robot(UR5_URDF, ee_frame="tool0", **LIMITS)
    np.testing.assert_array_equal(r.velocity, [3.15, 3.15, 3.15, 3.2, 3.2, 3.2])


def test_panda_fingers_locked_and_fk_matches_full_model():
    r = bundled("panda")
    assert r.nq == 7 and "panda_finger_joint1" not in r.joint_names
    full = pin.buildModelFromUrdf(str(PANDA_URDF))
    data = full.createData()
    fid = full.getFrameId("panda_hand_tcp")
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = random_q(r, rng)
        q_full = np.concatenate([q, [0.0, 0.0]])  # the fingers are locked at 0
        pin.framesForwardKinematics(full, data, q_full)
        M = r.fk(q)
        np.testing.assert_allclose(M.homogeneous, data.oMf[fid].homogeneous, atol=1e-12)
    # Geometry follows the reduction: the finger meshes are still there.
    names = [g.name for g in r.visual_model.geometryObjects]
    assert any("finger" in n for n in names)


def test_fk_matches_pinocchio_called_directly():
    for name in ("ur5", "panda", "paper5dof"):
        r = bundled(name)
        rng = np.random.default_rng(1)
        for _ in range(5):
            q = random_q(r, rng)
            np.testing.assert_allclose(r.fk(q).homogeneous, fk_direct(r, q).homogeneous,
                                       atol=1e-12)


def test_paper5dof_zero_pose_by_construction():
    # URDF: yaw joint at z = 0.1, shoulder 0.2 above, upper arm 0.35 up, forearm 0.3 along x,
    # wrist link 0.08, tool 0.06: tool0 at (0.44, 0, 0.65) with the identity rotation.
    M = bundled("paper5dof").fk(np.zeros(5))
    np.testing.assert_allclose(M.translation, [0.44, 0.0, 0.65], atol=1e-12)
    np.testing.assert_allclose(M.rotation, np.eye(3), atol=1e-12)


def test_urdf_path_with_python_limits_and_broadcast():
    r = load_robot(UR5_URDF, ee_frame="tool0", **LIMITS)
    assert r.name == "ur5_robot" and r.nv == 6
    np.testing.assert_array_equal(r.acceleration, np.full(6, 5.0))
    np.testing.assert_array_equal(r.velocity, [3.15, 3.15, 3.15, 3.2, 3.2, 3.2])
    r2 = load_robot(UR5_URDF, ee_frame="tool0", velocity=[1, 2, 3, 4, 5, 6], **LIMITS)
    np.testing.assert_array_equal(r2.velocity, [1, 2, 3, 4, 5, 6])


def test_urdf_package_meshes_resolve():
    r = load_robot(UR5_URDF, ee_frame="tool0", **LIMITS)
    assert r.visual_model is not None
    for g in r.visual_model.geometryObjects:
        if g.meshPath:
            assert pathlib.Path(g.meshPath).is_file(), g.meshPath


@pytest.mark.parametrize("missing", ["acceleration", "jerk"])
def test_missing_limit_is_an_error_not_a_default(missing):
    kw = dict(LIMITS)
    del kw[missing]
    with pytest.raises(InvalidInputError, match=missing):
        load_robot(UR5_URDF, ee_frame="tool0", **kw)


def test_missing_snap_is_needed_by_4th_order_plans_only():
    """URDFs and MoveIt files carry no snap: the robot loads without one (snap = +inf,
    "none given"), a 3rd-order plan is the one it would be with any snap, and a 4th-order
    plan is refused with a message saying how to give it."""
    kw = {k: v for k, v in LIMITS.items() if k != "snap"}
    r = load_robot(UR5_URDF, ee_frame="tool0", **kw)
    assert r.snap.shape == (6,) and np.all(np.isposinf(r.snap))
    with_snap = load_robot(UR5_URDF, ee_frame="tool0", **LIMITS)
    goal = [0.3, -1.2, 1.4, -1.7, -1.5, 0.2]
    p3 = plan_ptp(r, goal, start=np.zeros(6), order=3)
    ref = plan_ptp(with_snap, goal, start=np.zeros(6), order=3)
    assert p3.duration == ref.duration and p3.check.ok
    t = np.linspace(0.0, ref.duration, 101)
    np.testing.assert_array_equal(p3.evaluate(t)[0], ref.evaluate(t)[0])
    for order in (4, None):
        with pytest.raises(InvalidInputError, match="snap=") as exc:
            plan_ptp(r, goal, start=np.zeros(6), **({} if order is None else {"order": order}))
        assert exc.value.argument == "snap" and "order=3" in str(exc.value)
        with pytest.raises(InvalidInputError, match="snap=") as exc:
            plan_lin(r, r.fk(np.array(goal)), start=np.array(goal) + 0.05, tcp_velocity=0.1,
                     tcp_acceleration=1.0, tcp_jerk=10.0, tcp_snap=100.0)
        assert exc.value.argument == "snap"
    assert r.summary()["snap"] == [None] * 6  # JSON has no infinity


def test_missing_ee_frame_for_urdf():
    with pytest.raises(InvalidInputError, match="ee_frame"):
        load_robot(UR5_URDF, **LIMITS)


def test_unknown_frame_lists_the_frames():
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", ee_frame="tool_nope")
    msg = str(exc.value)
    assert "tool_nope" in msg and "tool0" in msg and "wrist_3_link" in msg


def test_unknown_robot_lists_bundled_names():
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur6")
    assert "ur5" in str(exc.value) and "paper5dof" in str(exc.value)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_limit_names_joint(bad):
    acc = [5.0] * 6
    acc[2] = bad
    with pytest.raises(InvalidInputError) as exc:
        load_robot(UR5_URDF, ee_frame="tool0", acceleration=acc, jerk=50.0, snap=1000.0)
    assert exc.value.argument == "acceleration" and exc.value.index == 2


def test_wrong_limit_size():
    with pytest.raises(InvalidInputError, match="6"):
        load_robot(UR5_URDF, ee_frame="tool0", acceleration=[1.0, 2.0], jerk=50.0,
                   snap=1000.0)


def test_locked_joints_by_name_and_value():
    r = load_robot(UR5_URDF, ee_frame="tool0", locked_joints={"wrist_3_joint": 0.5}, **LIMITS)
    assert r.nv == 5 and "wrist_3_joint" not in r.joint_names
    full = bundled("ur5")
    q = np.array([0.1, -1.0, 1.2, -0.3, 0.4])
    np.testing.assert_allclose(r.fk(q).homogeneous,
                               full.fk(np.append(q, 0.5)).homogeneous, atol=1e-12)
    r2 = load_robot(UR5_URDF, ee_frame="tool0", locked_joints=["elbow_joint"], **LIMITS)
    assert r2.nv == 5 and r2.visual_model is not None
    with pytest.raises(InvalidInputError, match="shoulder_pan_joint"):
        load_robot(UR5_URDF, ee_frame="tool0", locked_joints=["nope"], **LIMITS)


def test_home_outside_limits_rejected():
    with pytest.raises(InvalidInputError) as exc:
        load_robot("paper5dof", home=[0.0, 0.0, 0.0, 3.0, 0.0])
    assert exc.value.index == 3


def test_continuous_joints_are_unbounded():
    r = kinova()
    assert (r.nq, r.nv) == (9, 6)
    cont = [j.idx_q for j in r.model.joints[1:] if j.nq == 2]
    assert len(cont) == 3
    for i in cont:
        assert r.lower[i] == -np.inf and r.upper[i] == np.inf
    rng = np.random.default_rng(3)
    q = r.random_configuration(rng)
    for i in cont:
        assert math.isclose(math.hypot(q[i], q[i + 1]), 1.0, rel_tol=1e-12)
    with pytest.raises(InvalidInputError, match="unit norm"):
        bad = q.copy()
        bad[cont[0]] = 2.0
        r.fk(bad)


def test_kinova_urdf_path():
    assert KINOVA_URDF.is_file()


def test_pose_quaternion_is_xyzw_and_rpy():
    th = 0.7
    M = pose([1, 2, 3], quat=(0.0, 0.0, math.sin(th / 2), math.cos(th / 2)))
    Rz = np.array([[math.cos(th), -math.sin(th), 0], [math.sin(th), math.cos(th), 0], [0, 0, 1]])
    np.testing.assert_allclose(M.rotation, Rz, atol=1e-15)
    np.testing.assert_array_equal(M.translation, [1, 2, 3])
    # rpy: R = Rz(yaw) Ry(pitch) Rx(roll)
    r_, p_, y_ = 0.1, -0.4, 2.0
    cx, sx, cy, sy, cz, sz = (math.cos(r_), math.sin(r_), math.cos(p_), math.sin(p_),
                              math.cos(y_), math.sin(y_))
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rzz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    np.testing.assert_allclose(pose([0, 0, 0], rpy=(r_, p_, y_)).rotation, Rzz @ Ry @ Rx,
                               atol=1e-15)
    np.testing.assert_array_equal(pose([0, 0, 0]).rotation, np.eye(3))
    # A quaternion of norm 2 is a mistake, not silently normalised.
    with pytest.raises(InvalidInputError, match="unit quaternion"):
        pose([0, 0, 0], quat=(0, 0, 2 * math.sin(th / 2), 2 * math.cos(th / 2)))


@pytest.mark.parametrize("kwargs", [
    dict(xyz=[0, 0]), dict(xyz=[0, 0, math.nan]), dict(xyz=[0, 0, 0], quat=(0, 0, 0, 0)),
    dict(xyz=[0, 0, 0], quat=(0, 0, 0, 1), rpy=(0, 0, 0)), dict(xyz=[0, 0, 0], rpy=(0, 1)),
])
def test_pose_rejects_bad_input(kwargs):
    with pytest.raises(InvalidInputError):
        pose(**kwargs)


def test_as_se3_validates_matrices():
    M = pose([0.1, 0.2, 0.3], rpy=(0.3, 0.2, 0.1))
    np.testing.assert_array_equal(as_se3("goal", M.homogeneous).homogeneous, M.homogeneous)
    bad = M.homogeneous.copy()
    bad[:3, :3] *= 1.01  # not orthonormal
    with pytest.raises(InvalidInputError, match="R\\^T R"):
        as_se3("goal", bad)
    mirror = M.homogeneous.copy()
    mirror[:3, 0] *= -1.0  # det = -1
    with pytest.raises(InvalidInputError, match="det"):
        as_se3("goal", mirror)
    nan = M.homogeneous.copy()
    nan[0, 3] = math.nan
    with pytest.raises(InvalidInputError, match="finite"):
        as_se3("goal", nan)
    with pytest.raises(InvalidInputError, match="4x4"):
        as_se3("goal", np.eye(3))
    row = M.homogeneous.copy()
    row[3, 0] = 1.0
    with pytest.raises(InvalidInputError, match="last row"):
        as_se3("goal", row)


def test_errors_share_the_root():
    assert issubclass(InvalidInputError, ScurvePtpError)


def test_robot_is_frozen():
    r = bundled("ur5")
    with pytest.raises(AttributeError):
        r.name = "x"  # type: ignore[misc]
    with pytest.raises(ValueError):
        r.velocity[0] = 1.0


# -- regressions -------------------------------------------------------------------------
@pytest.mark.parametrize("value,match", [
    (math.nan, "finite"), (10.0, r"\[-3\.14159, 3\.14159\]"), ("abc", "elbow_joint"),
    (True, "elbow_joint"),
])
def test_locked_joint_values_validated(value, match):
    with pytest.raises(InvalidInputError, match=match) as exc:
        load_robot("ur5", locked_joints={"elbow_joint": value})
    assert "elbow_joint" in str(exc.value)


def test_locked_joints_merge_with_the_config_and_lock_at_its_home():
    # panda.toml locks the two fingers; locking joint 7 too must keep them locked (nv 6, not
    # 8) and lock joint 7 at the config's home value pi/4 (the "ready" pose).
    full = bundled("panda")
    r = load_robot("panda", locked_joints=["panda_joint7"])
    assert r.nv == 6 and r.joint_names == full.joint_names[:6]
    np.testing.assert_array_equal(r.home, full.home[:6])
    q = np.array([0.1, -0.5, 0.2, -2.0, 0.3, 1.5])
    np.testing.assert_allclose(r.fk(q).homogeneous,
                               full.fk(np.append(q, math.pi / 4)).homogeneous, atol=1e-12)
    r2 = load_robot("panda", locked_joints={"panda_joint7": 0.0})
    np.testing.assert_allclose(r2.fk(q).homogeneous,
                               full.fk(np.append(q, 0.0)).homogeneous, atol=1e-12)


def test_robot_names_case_insensitive():
    assert load_robot("UR5").name == "ur5"
    assert load_robot("Paper5DOF").nv == 5


def test_bad_argument_types_are_typed_errors(tmp_path):
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", ee_frame=3)
    assert exc.value.argument == "ee_frame"
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", acceleration=True)
    assert exc.value.argument == "acceleration"
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", jerk=[30.0, 30.0, True, 60.0, 60.0, 60.0])
    assert exc.value.argument == "jerk"
    # numpy would read text as a number ("1" -> 1.0): a limit given as text is an error
    for text in ("3", ["3"] * 6, np.array(["3"] * 6)):
        with pytest.raises(InvalidInputError) as exc:
            load_robot("ur5", acceleration=text)
        assert exc.value.argument == "acceleration"


def test_package_dirs_single_string_is_one_folder():
    # A str is one folder, not a sequence of one-character folders.
    r = load_robot("ur5", package_dirs="/tmp")
    assert "/tmp" in r.package_dirs and "/" not in r.package_dirs and "t" not in r.package_dirs


def test_limit_error_names_the_joint():
    with pytest.raises(InvalidInputError, match="shoulder_pan_joint") as exc:
        load_robot("ur5", acceleration=[-1.0, 3, 3, 6, 6, 6])
    assert exc.value.index == 0


@pytest.mark.parametrize("quat", [(0, 0, 0, 5), (0, 0, 0, 0), (0.1, 0, 0, 1.0)])
def test_pose_rejects_unnormalised_quaternion(quat):
    with pytest.raises(InvalidInputError, match="unit") as exc:
        pose([0, 0, 0], quat=quat)
    assert exc.value.argument == "quat"


def test_pose_accepts_nearly_unit_quaternion():
    # |q| = 1.0005 is within the 1e-3 tolerance; the rotation is that of q / |q|: 90 deg about z.
    s = math.sqrt(0.5) * 1.0005
    M = pose([0, 0, 0], quat=(0, 0, s, s))
    np.testing.assert_allclose(M.rotation, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)


def test_pose_rejects_degrees():
    with pytest.raises(InvalidInputError, match="radians") as exc:
        pose([0, 0, 0], rpy=(180, 0, 0))
    assert exc.value.argument == "rpy"
    pose([0, 0, 0], rpy=(2 * math.pi, -2 * math.pi, 0))  # the bounds themselves are fine


def test_one_dof_urdfs_load(tmp_path):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, "prismatic")
    assert (r.nq, r.nv) == (1, 1)
    np.testing.assert_allclose(r.fk([0.3]).translation, [0.5, 0.0, 0.3], atol=1e-15)
    c = one_dof_robot(tmp_path, "continuous")
    assert (c.nq, c.nv) == (2, 1)


def test_reach_bounds_the_workspace():
    # UR5 (DH, Universal Robots): a2 = 0.425, a3 = 0.39225, d4 = 0.10915, d5 = 0.09465,
    # d6 = 0.0823; the farthest TCP from the shoulder is ~0.95 m; the bound is the sum of the
    # joint-to-joint distances, >= that.
    r = bundled("ur5")
    reach = r.reach
    sampled, bound = reach.sampled, reach.bound
    assert 0.85 <= sampled <= bound
    assert bound <= 1.3
    rng = np.random.default_rng(3)
    data = r.model.createData()
    for _ in range(200):
        q = random_q(r, rng)
        pin.forwardKinematics(r.model, data, q)
        pin.updateFramePlacements(r.model, data)
        d = np.linalg.norm(data.oMf[r.ee_frame_id].translation - data.oMi[1].translation)
        np.testing.assert_allclose(data.oMi[1].translation, reach.origin, atol=1e-15)
        assert d <= bound + 1e-12


# -- edge cases --------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,where", [
    (dict(xyz=(math.nan, 0.0, 0.4)), "xyz[0] = nan"),
    (dict(xyz=(0.0, 0.0, 0.4), quat=(0.0, math.inf, 0.0, 1.0)), "quat[1] = inf"),
    (dict(xyz=(0.0, 0.0, 0.4), rpy=(0.0, 0.0, math.nan)), "rpy[2] = nan"),
])
def test_pose_component_errors_do_not_say_joint(kwargs, where):
    """xyz/quat/rpy entries are vector components, not joints."""
    with pytest.raises(InvalidInputError) as exc:
        pose(**kwargs)
    assert where in str(exc.value) and "joint" not in str(exc.value)


def test_joint_vector_errors_name_the_joint():
    """a limit or configuration entry names its joint, not 'joint 2'."""
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", acceleration=[3.0, 3.0, -1.0, 6.0, 6.0, 6.0])
    assert "acceleration[2] (joint 'elbow_joint') = -1.0" in str(exc.value)
    assert exc.value.index == 2
    r = bundled("ur5")
    q = np.array(r.home)
    q[4] = math.nan
    with pytest.raises(InvalidInputError) as exc:
        r.fk(q)
    assert "q[4] (joint 'wrist_2_joint') = nan" in str(exc.value)
    q = np.array(r.home)
    q[1] = 7.0
    with pytest.raises(InvalidInputError) as exc:
        r.check_configuration("goal", q, limits=True)
    assert "goal[1] (joint 'shoulder_lift_joint') = 7.0" in str(exc.value)


def test_locking_every_joint_is_a_typed_error():
    """a model with no free joint is refused by name."""
    names = list(bundled("ur5").joint_names)
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", locked_joints=names)
    assert exc.value.argument == "locked_joints"
    assert "at least one joint must stay free" in str(exc.value)


def test_non_rotation_matrix_message_shows_det_and_rows():
    """det R is printed (finite) with the rotation rows."""
    M = np.eye(4)
    M[:3, :3] = np.diag([2.0, 1.0, 1.0])  # det 2, R^T R - I = diag(3, 0, 0)
    with pytest.raises(InvalidInputError) as exc:
        as_se3("goal", M)
    msg = str(exc.value)
    assert "det R = 2" in msg and "nan" not in msg
    assert "max |R^T R - I| = 3" in msg
    assert "[[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]" in msg
    se3 = pin.SE3.Identity()
    se3.rotation = np.diag([1.0, 1.0, -1.0])  # a mirror: orthonormal, det -1
    with pytest.raises(InvalidInputError) as exc:
        as_se3("goal", se3)
    assert "det R = -1" in str(exc.value) and "nan" not in str(exc.value)


def test_ur5_velocity_is_the_datasheet_180_deg_per_s():
    """UR5 datasheet: every joint ±180 °/s = π rad/s (URDF: 3.15/3.2)."""
    r = bundled("ur5")
    np.testing.assert_array_equal(r.velocity, [math.pi] * 6)
    assert bundled_robots()["ur5"]["velocity"] == [math.pi] * 6


def test_continuous_joint_norm_error_prints_plain_floats():
    """(2.0, 0.0), not (np.float64(2.0), np.float64(0.0))."""
    r = kinova()
    q = np.array(r.home)
    i = r.model.joints[1].idx_q
    q[i], q[i + 1] = 2.0, 0.0
    with pytest.raises(InvalidInputError) as exc:
        r.fk(q)
    assert "(2.0, 0.0)" in str(exc.value) and "np.float64" not in str(exc.value)
