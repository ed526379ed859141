"""Where robots come from (issue 8, robot layer): frames shared by a joint and a link, mimic
joints, URDFs without a movable joint, pin.Model / RobotWrapper input, SRDF and MoveIt
joint_limits.yaml.

Oracles: Pinocchio called directly here (a model parsed without mimic joints, frame
placements from ``framesForwardKinematics``), and the SRDF / YAML values written in the test.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import ERD_ROBOTS, PANDA_URDF, UR5_URDF, bundled

from scurve_ptp import InvalidInputError, plan_ptp
from scurve_ptp.robot import MimicJoint, load_robot

LIMITS = dict(acceleration=5.0, jerk=50.0, snap=1000.0)
Z1_URDF = ERD_ROBOTS / "z1_description" / "urdf" / "z1.urdf"

# j2 mimics j1: q_j2 = 0.5 q_j1 + 0.1. j2's own range [-0.5, 0.6] narrows j1's [-2, 2] to
# [(-0.5 - 0.1) / 0.5, (0.6 - 0.1) / 0.5] = [-1.2, 1.0]; its velocity 0.4 caps j1's 1.5 to
# 0.4 / 0.5 = 0.8.
MIMIC_URDF = """<robot name="mimic_arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.6" velocity="0.4" effort="1"/>
    <mimic joint="j1" multiplier="0.5" offset="0.1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l3"/><child link="tcp"/>
    <origin xyz="0.1 0.02 0.03"/></joint>
</robot>
"""


def _mimic_robot(tmp_path: pathlib.Path, **kw):
    path = tmp_path / "mimic_arm.urdf"
    path.write_text(MIMIC_URDF)
    return path, load_robot(path, ee_frame="tcp", **{**LIMITS, **kw})


# -- 1. a frame name used twice ---------------------------------------------------------------
def test_z1_frame_shared_by_a_joint_and_a_link_means_the_body():
    model = pin.buildModelFromUrdf(str(Z1_URDF))
    kinds = sorted(f.type.name for f in model.frames if f.name == "gripperStator")
    assert kinds == ["BODY", "FIXED_JOINT"]  # the case of the issue
    body = model.getFrameId("gripperStator", pin.FrameType.BODY)
    r = load_robot(Z1_URDF, ee_frame="gripperStator", **LIMITS)
    assert r.ee_frame_id == body
    data = model.createData()
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = r.random_configuration(rng)
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(r.fk(q).homogeneous, data.oMf[body].homogeneous,
                                   atol=1e-12)
        np.testing.assert_allclose(r.fk(q, frame="gripperStator").homogeneous,
                                   data.oMf[body].homogeneous, atol=1e-12)
    assert r.frame_id("gripperStator") == body
    assert r.frame_names.count("gripperStator") == 1


def test_ambiguous_frame_name_lists_the_candidates_and_their_types():
    # (Pinocchio keeps one frame per name and type, so BODY or OP_FRAME decides whenever
    # one of them is among the candidates.) A joint's frame and a fixed joint's frame of
    # one name: neither BODY nor OP_FRAME.
    model = pin.buildModelFromUrdf(str(UR5_URDF))
    jid = model.getJointId("elbow_joint")
    model.addFrame(pin.Frame("elbow_joint", jid, model.getFrameId("elbow_joint"),
                             pin.SE3.Identity(), pin.FrameType.FIXED_JOINT))
    with pytest.raises(InvalidInputError) as exc:
        load_robot(model, ee_frame="elbow_joint", **LIMITS)
    assert exc.value.argument == "ee_frame" and "\n" not in str(exc.value)
    r = load_robot(model, ee_frame="tool0", **LIMITS)
    with pytest.raises(InvalidInputError) as exc:
        r.fk(r.home, frame="elbow_joint")
    assert exc.value.argument == "frame"
    assert "elbow_joint (JOINT" in str(exc.value) and "elbow_joint (FIXED_JOINT" in str(exc.value)
    with pytest.raises(InvalidInputError, match="one of the model's frames"):
        r.fk(r.home, frame="nope")


# -- 2. mimic joints --------------------------------------------------------------------------
def test_mimic_joint_is_not_a_planning_joint(tmp_path):
    _, r = _mimic_robot(tmp_path)
    assert (r.nq, r.nv) == (2, 2) and r.joint_names == ("j1", "j3")
    assert r.mimic_joints == (MimicJoint("j2", "j1", 0.5, 0.1),)
    # j2's own range narrows j1's; j2's velocity / |multiplier| caps j1's URDF velocity
    np.testing.assert_allclose(r.lower, [-1.2, -2.0], atol=1e-15)
    np.testing.assert_allclose(r.upper, [1.0, 2.0], atol=1e-15)
    np.testing.assert_allclose(r.velocity, [0.8, 1.0], atol=1e-15)
    assert r.summary()["mimic_joints"] == [
        {"name": "j2", "mimicked": "j1", "multiplier": 0.5, "offset": 0.1}]


def test_planned_configurations_keep_the_mimic_relation(tmp_path):
    path, r = _mimic_robot(tmp_path)
    plain = pin.buildModelFromUrdf(str(path))  # without mimic: j2 a joint of its own
    pdata = plain.createData()
    rdata = r.model.createData()
    j2 = r.model.getJointId("j2")
    rng = np.random.default_rng(0)
    goal_q = r.random_configuration(rng)
    plans = [plan_ptp(r, goal_q),
             plan_ptp(r, r.fk(r.random_configuration(rng)), position_only=True)]
    for plan in plans:
        q = plan.sample(1e-3).q
        assert q.shape[1] == 2
        for qk in q[:: max(1, len(q) // 50)].tolist() + [plan.q_goal.tolist()]:
            q1, q3 = qk
            follows = 0.5 * q1 + 0.1
            pin.framesForwardKinematics(r.model, rdata, np.array(qk))
            # the mimic joint's own angle, from the placement of its child link
            R = rdata.liMi[j2].rotation
            assert abs(math.atan2(R[0, 2], R[0, 0]) - follows) <= 1e-12
            pin.framesForwardKinematics(plain, pdata, np.array([q1, follows, q3]))
            for name in ("l2", "l3", "tcp"):
                np.testing.assert_allclose(
                    rdata.oMf[r.model.getFrameId(name)].homogeneous,
                    pdata.oMf[plain.getFrameId(name)].homogeneous, atol=1e-12)
            assert -0.5 - 1e-12 <= follows <= 0.6 + 1e-12  # within j2's own range
    assert plans[0].check.ok and plans[1].check.ok


def test_mimic_joints_lock_with_the_joint_they_follow(tmp_path):
    path, _ = _mimic_robot(tmp_path)
    with pytest.raises(InvalidInputError) as exc:
        load_robot(path, ee_frame="tcp", locked_joints=["j2"], **LIMITS)
    assert exc.value.argument == "locked_joints" and "lock 'j1'" in str(exc.value)
    r = load_robot(path, ee_frame="tcp", locked_joints={"j1": 0.4}, **LIMITS)
    assert r.joint_names == ("j3",) and r.mimic_joints == ()
    plain = pin.buildModelFromUrdf(str(path))
    data = plain.createData()
    pin.framesForwardKinematics(plain, data, np.array([0.4, 0.3, 0.7]))
    np.testing.assert_allclose(r.fk([0.7]).homogeneous,
                               data.oMf[plain.getFrameId("tcp")].homogeneous, atol=1e-12)
    # both named: the mimic's value must follow (0.5 * 0.4 + 0.1 = 0.3)
    load_robot(path, ee_frame="tcp", locked_joints={"j1": 0.4, "j2": 0.3}, **LIMITS)
    with pytest.raises(InvalidInputError, match="follows 'j1'"):
        load_robot(path, ee_frame="tcp", locked_joints={"j1": 0.4, "j2": 0.0}, **LIMITS)


def test_panda_urdf_finger_mimic(tmp_path):
    # example-robot-data's panda.urdf: panda_finger_joint2 mimics panda_finger_joint1
    r = load_robot(PANDA_URDF, ee_frame="panda_hand_tcp", **LIMITS)
    assert r.nv == 8 and "panda_finger_joint2" not in r.joint_names
    assert r.mimic_joints == (MimicJoint("panda_finger_joint2", "panda_finger_joint1", 1.0,
                                         0.0),)
    # the bundled panda locks both fingers (the lock of the mimic follows the other's)
    assert bundled("panda").nv == 7


# -- 3. no movable joint ----------------------------------------------------------------------
def test_urdf_with_only_fixed_joints_is_refused_at_load(tmp_path):
    path = tmp_path / "rigid.urdf"
    path.write_text('<robot name="rigid"><link name="base"/><link name="tool"/>'
                    '<joint name="f" type="fixed"><parent link="base"/><child link="tool"/>'
                    '<origin xyz="0 0 1"/></joint></robot>')
    with pytest.raises(InvalidInputError) as exc:
        load_robot(path, ee_frame="tool", **LIMITS)
    assert exc.value.argument == "name_or_urdf"
    assert "at least one movable joint" in str(exc.value)


# -- 4. pin.Model and RobotWrapper ------------------------------------------------------------
def test_pin_model_with_geometry_keywords():
    ur5 = bundled("ur5")
    model, collision, visual = pin.buildModelsFromUrdf(str(UR5_URDF),
                                                       package_dirs=list(ur5.package_dirs))
    r = load_robot(model, ee_frame="tool0", velocity=math.pi, collision_model=collision,
                   visual_model=visual, **LIMITS)
    assert r.urdf_path is None and r.name == model.name
    assert r.visual_model is not None and r.collision_model is not None
    assert r.visual_model is not visual  # copied
    model.lowerPositionLimit[0] = 0.0  # the caller's model changing later: not ours
    assert r.lower[0] == ur5.lower[0]
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = r.random_configuration(rng)
        np.testing.assert_allclose(r.fk(q).homogeneous, ur5.fk(q).homogeneous, atol=1e-12)
    sm = r.summary()
    assert sm["urdf"] is None and sm["dof"] == 6
    plan = plan_ptp(r, ur5.fk(ur5.home + 0.2), start=ur5.home)
    assert plan.check.ok
    # a locked joint and limits from a model, as for a URDF
    r5 = load_robot(model, ee_frame="tool0", locked_joints=["wrist_3_joint"], **LIMITS)
    assert r5.nv == 5
    with pytest.raises(InvalidInputError) as exc:
        load_robot(model, ee_frame="tool0")
    assert exc.value.argument == "acceleration"


def test_robot_wrapper():
    ur5 = bundled("ur5")
    wrapper = pin.RobotWrapper.BuildFromURDF(str(UR5_URDF), list(ur5.package_dirs))
    r = load_robot(wrapper, ee_frame="tool0", **LIMITS)
    assert r.urdf_path is None and r.visual_model is not None
    assert len(r.visual_model.geometryObjects) == len(wrapper.visual_model.geometryObjects)
    np.testing.assert_allclose(r.fk(ur5.home).homogeneous, ur5.fk(ur5.home).homogeneous,
                               atol=1e-12)


@pytest.mark.parametrize("value", [{"model": 1}, 42, 3.5, b"ur5", None, [1, 2]])
def test_other_objects_get_a_one_line_error_with_their_type(value):
    with pytest.raises(InvalidInputError) as exc:
        load_robot(value)
    msg = str(exc.value)
    assert exc.value.argument == "name_or_urdf" and "\n" not in msg and len(msg) < 300
    assert type(value).__name__ in msg
    assert exc.value.value is value


def test_geometry_keywords_only_with_a_model():
    _, collision, _ = pin.buildModelsFromUrdf(str(UR5_URDF),
                                              package_dirs=list(bundled("ur5").package_dirs))
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", collision_model=collision)
    assert exc.value.argument == "collision_model"
    with pytest.raises(InvalidInputError) as exc:
        load_robot(pin.buildModelFromUrdf(str(UR5_URDF)), ee_frame="tool0",
                   visual_model="meshes", **LIMITS)
    assert exc.value.argument == "visual_model" and "str" in str(exc.value)


# -- 5. SRDF ----------------------------------------------------------------------------------
def test_bundled_panda_and_ur5_read_their_srdf():
    panda = bundled("panda")
    # the TOML's home wins over the SRDF's "default" (which rounds: 1.5707, 0.785398)
    np.testing.assert_array_equal(panda.home, [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0,
                                               math.pi / 2, math.pi / 4])
    assert list(panda.named_configurations) == ["default"]
    np.testing.assert_array_equal(panda.named_configurations["default"],
                                  [0.0, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398])
    assert len(panda.srdf_disabled_pairs) == 35
    assert panda.srdf_disabled_pairs[0] == ("panda_hand", "panda_leftfinger", "Adjacent")
    assert panda.srdf_path is not None and panda.srdf_path.name == "panda.srdf"
    ur5 = bundled("ur5")
    assert ur5.named_configurations == {} and len(ur5.srdf_disabled_pairs) == 10
    assert ur5.srdf_disabled_pairs[0] == ("base_link", "shoulder_link", "")
    with pytest.raises(TypeError):
        panda.named_configurations["x"] = panda.home  # type: ignore[index]
    assert not panda.named_configurations["default"].flags.writeable


def _srdf(states: str, pairs: str = "") -> str:
    return f'<?xml version="1.0"?><robot name="ur5">{states}{pairs}</robot>'


UR5_READY = ('<group_state name="ready" group="arm">'
             '<joint name="shoulder_lift_joint" value="-1.2"/>'
             '<joint name="elbow_joint" value="1.1"/></group_state>'
             '<group_state name="up" group="arm"><joint name="wrist_1_joint" value="0.5"/>'
             '</group_state>')


def test_srdf_keyword_named_configurations_and_home(tmp_path):
    path = tmp_path / "ur5.srdf"
    path.write_text(_srdf(UR5_READY, '<disable_collisions link1="base_link" '
                                     'link2="shoulder_link" reason="Adjacent"/>'))
    r = load_robot(UR5_URDF, ee_frame="tool0", srdf=path, **LIMITS)
    # the joints a state does not name take their neutral value (0 here)
    np.testing.assert_array_equal(r.named_configurations["ready"], [0, -1.2, 1.1, 0, 0, 0])
    np.testing.assert_array_equal(r.named_configurations["up"], [0, 0, 0, 0.5, 0, 0])
    np.testing.assert_array_equal(r.home, r.named_configurations["ready"])  # no home given
    assert r.srdf_disabled_pairs == (("base_link", "shoulder_link", "Adjacent"),)
    explicit = load_robot(UR5_URDF, ee_frame="tool0", srdf=str(path), home=np.zeros(6),
                          **LIMITS)
    np.testing.assert_array_equal(explicit.home, np.zeros(6))
    # a locked joint's value is not part of the reduced model's configuration
    locked = load_robot(UR5_URDF, ee_frame="tool0", srdf=path,
                        locked_joints=["elbow_joint"], **LIMITS)
    np.testing.assert_array_equal(locked.named_configurations["ready"], [0, -1.2, 0, 0, 0])
    assert load_robot("ur5", srdf=path).home[1] == -math.pi / 2  # the TOML's home wins


@pytest.mark.parametrize("srdf_text, match", [
    (_srdf('<group_state name="s" group="a"><joint name="nope" value="0"/></group_state>'),
     "nope"),
    (_srdf('<group_state name="s" group="a"><joint name="elbow_joint" value="9"/>'
           '</group_state>'), "elbow_joint"),
    (_srdf('<group_state name="s" group="a"><joint name="elbow_joint" value="x"/>'
           '</group_state>'), "one finite number"),
    (_srdf("", '<disable_collisions link1="base_link" link2="ghost_link"/>'), "ghost_link"),
    ("<robot><unclosed></robot>", "an SRDF"),
])
def test_bad_srdf_is_a_typed_error(tmp_path, srdf_text, match):
    path = tmp_path / "bad.srdf"
    path.write_text(srdf_text)
    with pytest.raises(InvalidInputError, match=match) as exc:
        load_robot(UR5_URDF, ee_frame="tool0", srdf=path, **LIMITS)
    assert exc.value.argument == "srdf"
    with pytest.raises(InvalidInputError) as exc:
        load_robot(UR5_URDF, ee_frame="tool0", srdf=tmp_path / "missing.srdf", **LIMITS)
    assert exc.value.argument == "srdf"


# -- 6. MoveIt joint_limits.yaml --------------------------------------------------------------
UR5_YAML = """# MoveIt joint_limits.yaml
default_velocity_scaling_factor: 0.1
joint_limits:
  shoulder_pan_joint:
    has_velocity_limits: true
    max_velocity: 1.0
    has_acceleration_limits: true
    max_acceleration: 2.0
    has_jerk_limits: true
    max_jerk: 20
  elbow_joint:
    has_velocity_limits: true
    max_velocity: 1.5
    has_acceleration_limits: false
    max_acceleration: 0
    has_position_limits: true
    min_position: -1
    max_position: 1
"""


def test_moveit_joint_limits_yaml(tmp_path):
    path = tmp_path / "joint_limits.yaml"
    path.write_text(UR5_YAML)
    urdf_v = np.array(pin.buildModelFromUrdf(str(UR5_URDF)).velocityLimit)
    # missing entries: the keyword (a URDF has no acceleration/jerk/snap)
    r = load_robot(UR5_URDF, ee_frame="tool0", joint_limits=path, **LIMITS)
    np.testing.assert_array_equal(r.acceleration, [5.0] * 6)  # the keyword overrides
    r = load_robot(UR5_URDF, ee_frame="tool0", joint_limits=str(path), acceleration=[3.0] * 6,
                   jerk=50.0, snap=1000.0)
    np.testing.assert_array_equal(r.velocity, [1.0, urdf_v[1], 1.5, *urdf_v[3:]])
    # no acceleration keyword: the file's value, and the joints without one name themselves
    with pytest.raises(InvalidInputError) as exc:
        load_robot(UR5_URDF, ee_frame="tool0", joint_limits=path, jerk=50.0, snap=1000.0)
    assert exc.value.argument == "acceleration" and exc.value.what == "shoulder_lift_joint"
    # the bundled UR5: the file over its TOML, the TOML for the rest, keywords over both
    ur5 = bundled("ur5")
    r = load_robot("ur5", joint_limits=path)
    np.testing.assert_array_equal(r.velocity, [1.0, math.pi, 1.5, math.pi, math.pi, math.pi])
    np.testing.assert_array_equal(r.acceleration, [2.0, *ur5.acceleration[1:]])
    np.testing.assert_array_equal(r.jerk, [20.0, *ur5.jerk[1:]])
    np.testing.assert_array_equal(r.snap, ur5.snap)
    np.testing.assert_array_equal(r.lower, ur5.lower)  # position limits are not read
    r = load_robot("ur5", joint_limits=path, jerk=7.0)
    np.testing.assert_array_equal(r.jerk, [7.0] * 6)
    # a locked joint's entry is ignored
    r = load_robot("ur5", joint_limits=path, locked_joints=["shoulder_pan_joint"])
    np.testing.assert_array_equal(r.velocity, [math.pi, 1.5, math.pi, math.pi, math.pi])


UR5_JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
              "wrist_2_joint", "wrist_3_joint")
# Written here, per joint k: v = 1 + k/10, a = 2 + k, j = 30 + 10 k (never the URDF's or
# the bundled config's values).
FILE_V = [1.0 + k / 10 for k in range(6)]
FILE_A = [2.0 + k for k in range(6)]
FILE_J = [30.0 + 10 * k for k in range(6)]


def _moveit_yaml(joints=UR5_JOINTS, has=True) -> str:
    flag = "true" if has else "false"
    lines = ["joint_limits:"]
    for k, name in enumerate(UR5_JOINTS):
        if name not in joints:
            continue
        lines += [f"  {name}:", f"    has_velocity_limits: {flag}",
                  f"    max_velocity: {FILE_V[k]}", f"    has_acceleration_limits: {flag}",
                  f"    max_acceleration: {FILE_A[k]}", f"    has_jerk_limits: {flag}",
                  f"    max_jerk: {FILE_J[k]}"]
    return "\n".join(lines) + "\n"


KEYWORDS = dict(velocity=0.5, acceleration=4.0, jerk=45.0, snap=900.0)


@pytest.mark.parametrize("keywords", [False, True])
@pytest.mark.parametrize("source", ["urdf", "bundled"])
@pytest.mark.parametrize("kind", ["complete", "partial", "has_false"])
def test_joint_limits_file_precedence(tmp_path, kind, source, keywords):
    """Per joint and kind: the keyword, else the file's entry, else the config (bundled) or
    the URDF (velocity only); a URDF joint with none of them is an error naming it."""
    joints = UR5_JOINTS if kind != "partial" else UR5_JOINTS[:2]
    path = tmp_path / "joint_limits.yaml"
    path.write_text(_moveit_yaml(joints, has=kind != "has_false"))
    kw = dict(KEYWORDS) if keywords else {}
    args = (UR5_URDF,) if source == "urdf" else ("ur5",)
    if source == "urdf":
        kw["ee_frame"] = "tool0"
    in_file = [n in joints and kind != "has_false" for n in UR5_JOINTS]
    if source == "urdf" and not keywords and not all(in_file):
        with pytest.raises(InvalidInputError) as exc:
            load_robot(*args, joint_limits=path, **kw)
        assert exc.value.argument == "acceleration"
        if kind == "partial":  # the first joint the file leaves out
            assert exc.value.what == UR5_JOINTS[2] and "acceleration=" in str(exc.value)
        return
    r = load_robot(*args, joint_limits=path, **kw)
    urdf_v = np.array(pin.buildModelFromUrdf(str(UR5_URDF)).velocityLimit)
    ur5 = bundled("ur5")
    fallback = {"velocity": urdf_v if source == "urdf" else ur5.velocity,
                "acceleration": ur5.acceleration, "jerk": ur5.jerk}
    for name, file_vals in (("velocity", FILE_V), ("acceleration", FILE_A),
                            ("jerk", FILE_J)):
        if keywords:
            expect = np.full(6, KEYWORDS[name])
        else:
            expect = np.where(in_file, file_vals, fallback[name])
        np.testing.assert_array_equal(getattr(r, name), expect, err_msg=name)
    if keywords:
        np.testing.assert_array_equal(r.snap, [900.0] * 6)
    elif source == "bundled":
        np.testing.assert_array_equal(r.snap, ur5.snap)
    else:  # MoveIt files carry no snap: none given, a 3rd-order plan needs none
        assert np.all(np.isposinf(r.snap))
        p = plan_ptp(r, [0.3, -1.2, 1.4, -1.7, -1.5, 0.2], start=np.zeros(6), order=3)
        assert p.check.ok
        with pytest.raises(InvalidInputError, match="snap=") as exc:
            plan_ptp(r, [0.3, -1.2, 1.4, -1.7, -1.5, 0.2], start=np.zeros(6), order=4)
        assert exc.value.argument == "snap"


@pytest.mark.parametrize("value", ["1" + "0" * 400, "1e400", "-" + "9" * 400])
def test_huge_number_in_a_joint_limits_file_is_a_typed_error(tmp_path, value):
    path = tmp_path / "joint_limits.yaml"
    path.write_text("joint_limits:\n  elbow_joint:\n    has_velocity_limits: true\n"
                    f"    max_velocity: {value}\n")
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", joint_limits=path)
    assert exc.value.argument == "joint_limits" and "elbow_joint" in str(exc.value)
    assert "max_velocity" in str(exc.value) and len(str(exc.value)) < 400


@pytest.mark.parametrize("text, match", [
    ("joint_limits:\n  ghost_joint:\n    has_velocity_limits: true\n    max_velocity: 1\n",
     "ghost_joint"),
    ("joint_limits:\n  elbow_joint:\n    has_velocity_limits: true\n", "max_velocity"),
    ("joint_limits:\n  elbow_joint:\n    has_velocity_limits: true\n    max_velocity: -1\n",
     "elbow_joint"),
    ("joint_limits:\n  elbow_joint:\n    has_jerk_limits: yes please\n", "true or false"),
    ("limits: {}\n", "joint_limits:"),
    ("joint_limits: [unclosed\n", "YAML"),
])
def test_bad_joint_limits_file_is_a_typed_error(tmp_path, text, match):
    path = tmp_path / "joint_limits.yaml"
    path.write_text(text)
    with pytest.raises(InvalidInputError, match=match) as exc:
        load_robot("ur5", joint_limits=path)
    assert exc.value.argument == "joint_limits"
    assert "\n" not in str(exc.value)
    with pytest.raises(InvalidInputError) as exc:
        load_robot("ur5", joint_limits=tmp_path / "missing.yaml")
    assert exc.value.argument == "joint_limits"


def test_mimicked_joint_is_not_moved_by_two_pi(tmp_path):
    # j1 ranges over more than 2 pi: a pose goal's solution would be moved by 2 pi towards
    # the start (same pose for j1 alone), but its mimic j2 = 0.5 q1 would turn by pi.
    path = tmp_path / "wide.urdf"
    path.write_text(MIMIC_URDF.replace('lower="-2" upper="2" velocity="1.5"',
                                       'lower="-7" upper="7" velocity="1.5"')
                    .replace('lower="-0.5" upper="0.6"', 'lower="-4" upper="4"'))
    r = load_robot(path, ee_frame="tcp", **LIMITS)
    assert r.upper[0] == 7.0
    goal = r.fk([3.0, 0.4])
    plan = plan_ptp(r, goal, start=[-3.0, 0.0], position_only=True)
    np.testing.assert_allclose(r.fk(plan.q_goal).translation, goal.translation, atol=1e-6)
    assert plan.check.ok
