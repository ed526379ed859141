"""Collision geometry, scenes, static queries and the swept check (robot/collision.py,
scene.py, check/collision.py).

The oracles are independent of the code under test: dense forward kinematics of every support
point for the travel bound, and Pinocchio's own collision check on a fine grid (every joint
step <= 1e-4 rad, ``computeCollisionsInParallel`` on the same convex geometry and pairs) for
the swept check. The many-plan ground truth runs with ``SCURVE_PTP_SLOW=1``.
"""

from __future__ import annotations

import dataclasses
import gc
import math
import pathlib
import threading
import weakref
from collections import Counter

import coal
import numpy as np
import pinocchio as pin
import pytest
from collision_harness import (
    dense_collision,
    exact_model,
    random_plan,
    random_scene,
    robot,
    swept,
)

from scurve_ptp import InvalidInputError, ScurvePtpError, plan_ptp
from scurve_ptp.check import collision as cc
from scurve_ptp.errors import CollisionError
from scurve_ptp.robot import collision as rc
from scurve_ptp.scene import READERS, Scene, load_scene

EXAMPLE_SCENE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "scene.toml"


# ------------------------------------------------------------------------------------------
# Travel bound: dense FK of every support point never moves farther than the lever arms say
# ------------------------------------------------------------------------------------------
def _points_world(data, gm, gi):
    go = gm.geometryObjects[gi]
    pts, _ = rc.geometry_support(go.geometry)
    M = data.oMi[go.parentJoint] * go.placement
    return (np.asarray(M.rotation) @ pts.T).T + np.asarray(M.translation)


def _path_lengths(model, gm, qs, frame_joint=None):
    """Largest path length of a support point, per geometry, along configurations ``qs``
    (in the world, or in the frame of joint ``frame_joint[g]``)."""
    data = model.createData()
    prev, total = None, [np.zeros(1)] * len(gm.geometryObjects)
    for q in qs:
        pin.forwardKinematics(model, data, q)
        cur = []
        for gi in range(len(gm.geometryObjects)):
            p = _points_world(data, gm, gi)
            if frame_joint is not None and frame_joint[gi] > 0:
                Mi = data.oMi[frame_joint[gi]].inverse()
                p = (np.asarray(Mi.rotation) @ p.T).T + np.asarray(Mi.translation)
            cur.append(p)
        if prev is not None:
            total = [t + np.linalg.norm(b - a, axis=1)
                     for t, a, b in zip(total, prev, cur, strict=True)]
        prev = cur
    return [float(np.max(t)) for t in total]


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_body_travel_bound_on_random_segments(name):
    r = robot(name)
    gm = rc.robot_geometry(r).geom_model
    lev = rc.robot_geometry(r).lever
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(4):
        qa, qb = r.random_configuration(rng), r.random_configuration(rng)
        qs = qa + np.linspace(0, 1, 300)[:, None] * (qb - qa)
        bound = lev @ np.abs(qb - qa)
        for gi, (ln, b) in enumerate(zip(_path_lengths(r.model, gm, qs), bound, strict=True)):
            assert ln <= b + 1e-9, (gm.geometryObjects[gi].name, ln, b)
            if b > 0:
                worst = max(worst, ln / b)
    assert worst > 0.3  # not absurdly loose


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_pair_bound_relative_to_the_deepest_shared_joint(name):
    r = robot(name)
    geo = rc.robot_geometry(r)
    gm = geo.geom_model
    pairs = [(int(p.first), int(p.second)) for p in gm.collisionPairs]
    plev = rc.pair_lever_arms(r.model, gm, geo.joint_lever, pairs)
    rng = np.random.default_rng(11)
    for _ in range(2):
        qa, qb = r.random_configuration(rng), r.random_configuration(rng)
        qs = qa + np.linspace(0, 1, 200)[:, None] * (qb - qa)
        for k, (a, b) in enumerate(pairs[:8]):
            sa = rc.support_joints(r.model, gm.geometryObjects[a].parentJoint)
            sb = rc.support_joints(r.model, gm.geometryObjects[b].parentJoint)
            shared = [j for j in sa if j in sb]
            frame = [shared[-1] if shared else 0] * len(gm.geometryObjects)
            lengths = _path_lengths(r.model, gm, qs, frame)
            assert lengths[a] + lengths[b] <= plev[k] @ np.abs(qb - qa) + 1e-9


def _random_chain(seed):
    """Revolute / prismatic, aligned / unaligned, continuous joints; every primitive shape."""
    rng = np.random.default_rng(seed)
    model, geom = pin.Model(), pin.GeometryModel()
    makers = {"RX": pin.JointModelRX, "RY": pin.JointModelRY, "RZ": pin.JointModelRZ,
              "PX": pin.JointModelPX, "PY": pin.JointModelPY, "PZ": pin.JointModelPZ,
              "RUBZ": pin.JointModelRUBZ}
    kinds = [*makers, "RU", "PU"]
    parent = 0
    for k in range(int(rng.integers(2, 6))):
        kind = kinds[int(rng.integers(len(kinds)))]
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        joint = (pin.JointModelRevoluteUnaligned(ax) if kind == "RU" else
                 pin.JointModelPrismaticUnaligned(ax) if kind == "PU" else makers[kind]())
        M = pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-3, 3, 3)), rng.uniform(-0.3, 0.3, 3))
        nq = joint.nq
        jid = model.addJoint(parent, joint, M, f"j{k}", np.full(1, 10.0), np.full(1, 1.0),
                             np.full(nq, -0.5 if nq == 1 else -1.01),
                             np.full(nq, 0.7 if nq == 1 else 1.01))
        shape = [coal.Box(*rng.uniform(0.02, 0.3, 3)), coal.Sphere(rng.uniform(0.01, 0.1)),
                 coal.Capsule(rng.uniform(0.01, 0.05), rng.uniform(0.05, 0.3)),
                 coal.Cylinder(rng.uniform(0.01, 0.05), rng.uniform(0.05, 0.3))][
            int(rng.integers(4))]
        geom.addGeometryObject(pin.GeometryObject(
            f"g{k}", jid, pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-3, 3, 3)),
                                  rng.uniform(-0.2, 0.2, 3)), shape))
        parent = jid
    return model, geom


@pytest.mark.parametrize("seed", range(8))
def test_travel_bound_on_random_chains(seed):
    """Every support point's path length <= lever arms x joint travel (MonotoneTravel)."""
    model, gm = _random_chain(seed)
    lev = rc.lever_arms(model, gm)
    tr = cc.MonotoneTravel(model)
    pin.seed(seed)
    for _ in range(3):
        qa, qb = pin.randomConfiguration(model), pin.randomConfiguration(model)
        qs = [pin.interpolate(model, qa, qb, s) for s in np.linspace(0, 1, 200)]
        dq = tr.batch(np.zeros(1), np.ones(1), qa[None, :], qb[None, :])[0]
        assert np.all(np.asarray(_path_lengths(model, gm, qs)) <= lev @ dq + 1e-9)


# j2 mimics j1 (q_j2 = 0.5 q_j1 + 0.1), with a box on every link.
MIMIC_URDF = """<robot name="mimic_boxes">
  <link name="base"/>
  <link name="l1"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.05 0.05"/>
    </geometry></collision></link>
  <link name="l2"><collision><origin xyz="0.15 0.02 0.02" rpy="0.3 0 0"/><geometry>
    <box size="0.3 0.04 0.06"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0.05 0 0"/><geometry><sphere radius="0.04"/>
    </geometry></collision></link>
  <link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.6" velocity="0.4" effort="1"/>
    <mimic joint="j1" multiplier="0.5" offset="0.1"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" velocity="1" effort="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l3"/><child link="tcp"/>
    <origin xyz="0.1 0.02 0.03"/></joint>
</robot>
"""


def test_travel_bound_with_a_mimic_joint(tmp_path):
    """A mimic joint moves with |multiplier| x the joint it follows: bodies and every pair
    (also one sharing only the mimicked joint) stay within their lever arms."""
    from scurve_ptp import load_robot

    path = tmp_path / "mimic_boxes.urdf"
    path.write_text(MIMIC_URDF)
    r = load_robot(path, ee_frame="tcp", acceleration=5.0, jerk=50.0, snap=1000.0)
    assert r.mimic_joints and r.nv == 2
    geo = rc.robot_geometry(r)
    gm, model = geo.geom_model, r.model
    n = len(gm.geometryObjects)
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    plev = rc.pair_lever_arms(model, gm, geo.joint_lever, pairs)
    rng = np.random.default_rng(2)
    for _ in range(4):
        qa, qb = r.random_configuration(rng), r.random_configuration(rng)
        qs = qa + np.linspace(0, 1, 300)[:, None] * (qb - qa)
        dq = np.abs(qb - qa)
        assert np.all(np.asarray(_path_lengths(model, gm, qs)) <= geo.lever @ dq + 1e-9)
        for k, (a, b) in enumerate(pairs):
            sa = rc.support_joints(model, gm.geometryObjects[a].parentJoint)
            sb = rc.support_joints(model, gm.geometryObjects[b].parentJoint)
            shared = [j for j in sa if j in sb]
            frame = [shared[-1] if shared else 0] * n
            lengths = _path_lengths(model, gm, qs, frame)
            assert lengths[a] + lengths[b] <= plev[k] @ dq + 1e-9, (k, a, b)
    plan = plan_ptp(r, r.upper - 0.05, start=r.lower + 0.05, collisions="ignore")
    res = swept(r, None, plan)
    assert res.free is not None and res.queries > 0


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_ptp_joints_are_monotone(name):
    """MonotoneTravel's premise: in a rest-to-rest plan_ptp move no joint reverses, and the
    travel built from the plan equals the integral of |v| (dense samples)."""
    r = robot(name)
    rng = np.random.default_rng(5)
    for _ in range(3):
        qa, qb = r.random_configuration(rng), r.random_configuration(rng)
        for sync in ("time", "phase", "none"):
            plan = plan_ptp(r, qb, start=qa, sync=sync, collisions="ignore")
            _, _, v, *_ = plan.sample(plan.duration / 4000)
            assert np.all(v * np.sign(plan.delta)[None, :] >= -1e-9)
            tr = cc.monotone_travel(plan)
            t0, t1 = 0.2 * plan.duration, 0.7 * plan.duration
            ts = np.linspace(t0, t1, 20001)
            av = np.abs(plan.evaluate(ts)[1])
            integral = np.sum(0.5 * (av[1:] + av[:-1]) * np.diff(ts)[:, None], axis=0)
            np.testing.assert_allclose(tr(t0, t1), integral, rtol=2e-3, atol=1e-6)


# ------------------------------------------------------------------------------------------
# Robot geometry: hulls, pairs, reasons
# ------------------------------------------------------------------------------------------
def test_ur5_pairs_from_its_srdf():
    r = robot("ur5")
    geo = rc.robot_geometry(r)
    assert geo.srdf is not None and geo.srdf.endswith("ur5.srdf")
    reasons = {(d.link_a, d.link_b): d.reason for d in rc.disabled_pairs(r)}
    assert reasons[("base_link", "shoulder_link")] == "srdf"
    assert reasons[("wrist_3_link", "ee_link")] == "rigid"
    active = set(rc.active_pairs(r))
    assert ("base_link_0", "forearm_link_0") in active
    assert ("shoulder_link_0", "upper_arm_link_0") not in active
    n = len(geo.geom_model.geometryObjects)
    assert len(active) + len(geo.disabled) == n * (n - 1) // 2
    assert {d.reason for d in geo.disabled} <= set(rc.PAIR_REASONS)
    assert rc.robot_geometry(r) is geo  # built once


def test_panda_reduced_model_fingers_and_srdf():
    r = robot("panda")
    geo = rc.robot_geometry(r)
    gos = {g.name: g for g in geo.geom_model.geometryObjects}
    j7 = r.model.getJointId("panda_joint7")
    assert gos["panda_leftfinger_0"].parentJoint == j7 == gos["panda_hand_0"].parentJoint
    for g in r.collision_model.geometryObjects:  # same placements as the robot's meshes
        assert np.allclose(gos[g.name].placement.homogeneous, g.placement.homogeneous)
        assert not isinstance(gos[g.name].geometry, coal.BVHModelBase)
        if isinstance(g.geometry, coal.BVHModelBase):
            assert g.geometry.convex is None  # the robot's own mesh is left untouched
    by = Counter(d.reason for d in geo.disabled)
    assert by["srdf"] > 0 and by["rigid"] > 0
    rigid = {(d.a, d.b) for d in geo.disabled if d.reason == "rigid"}
    assert ("panda_hand_0", "panda_leftfinger_0") in rigid
    srdf = {(d.link_a, d.link_b) for d in geo.disabled if d.reason == "srdf"}
    assert ("panda_link0", "panda_link1") in srdf
    assert ("panda_link2_0", "panda_hand_0") in set(geo.active_pairs)


def test_without_srdf_adjacent_and_home_contacts():
    r = robot("ur5")
    geo = rc.build_robot_geometry(r.model, r.collision_model, srdf=None, home=r.home,
                                  contact_margin=0.05)
    by = {(d.a, d.b): d.reason for d in geo.disabled}
    assert by[("shoulder_link_0", "upper_arm_link_0")] == "adjacent"
    assert by[("base_link_0", "shoulder_link_0")] == "adjacent"
    near = [k for k, why in by.items() if why == "contact_at_home"]
    assert near and geo.srdf is None
    gm = geo.geom_model
    idx = {g.name: i for i, g in enumerate(gm.geometryObjects)}
    probe = gm.copy()
    probe.removeAllCollisionPairs()
    for a, b in near + list(geo.active_pairs):
        probe.addCollisionPair(pin.CollisionPair(idx[a], idx[b]))
    pd = probe.createData()
    pin.computeDistances(r.model, r.model.createData(), probe, pd, r.home)
    for k, res in enumerate(pd.distanceResults):
        assert (res.min_distance <= 0.05) == (k < len(near))


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_hulls_contain_the_meshes(name):
    """A hull distance never exceeds the mesh distance: a mesh contact is a hull contact."""
    r = robot(name)
    hull = rc.robot_geometry(r).geom_model
    mesh = r.collision_model.copy()
    mesh.removeAllCollisionPairs()
    for p in hull.collisionPairs:
        mesh.addCollisionPair(pin.CollisionPair(p.first, p.second))
    md, mg = r.model.createData(), mesh.createData()
    hd, hg = r.model.createData(), hull.createData()
    rng = np.random.default_rng(4)
    for _ in range(8):
        q = r.random_configuration(rng)
        pin.computeDistances(r.model, md, mesh, mg, q)
        pin.computeDistances(r.model, hd, hull, hg, q)
        for k in range(len(hull.collisionPairs)):
            assert hg.distanceResults[k].min_distance <= \
                max(mg.distanceResults[k].min_distance, 0.0) + 1e-6


def test_robot_without_collision_geometry(tmp_path):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, "prismatic")
    assert not rc.has_collision_geometry(r)
    for call in (lambda: rc.in_collision(r, [0.0]), lambda: rc.distance(r, [0.0]),
                 lambda: rc.disabled_pairs(r)):
        with pytest.raises(InvalidInputError, match="no collision geometry") as ei:
            call()
        assert ei.value.argument == "robot"
    with pytest.raises(InvalidInputError, match="Robot"):
        rc.in_collision("ur5", [0.0] * 6)  # type: ignore[arg-type]


def test_find_srdf_and_geometry_errors(tmp_path):
    r = robot("panda")
    assert rc.find_srdf(r.urdf_path).endswith("panda.srdf")
    assert rc.find_srdf(tmp_path / "nothing.urdf") is None
    with pytest.raises(InvalidInputError) as ei:
        rc.build_robot_geometry(r.model, r.collision_model, srdf=tmp_path / "x.srdf")
    assert ei.value.argument == "srdf"
    with pytest.raises(InvalidInputError):
        rc.geometry_support(coal.Halfspace(np.array([0, 0, 1.0]), 0.0))


def test_geometry_is_cached_per_robot_and_released_with_it():
    from scurve_ptp import load_robot

    r = load_robot("ur5")
    geo = rc.robot_geometry(r)
    assert rc.robot_geometry(r) is geo and rc.collision_world(r) is rc.collision_world(r)
    other = load_robot("ur5")
    assert rc.robot_geometry(other) is not geo  # keyed by the Robot, not by equality
    refs = [weakref.ref(r), weakref.ref(other)]
    del r, other
    gc.collect()
    assert [ref() for ref in refs] == [None, None]  # the cache keeps no robot alive


# ------------------------------------------------------------------------------------------
# Static queries
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_in_collision_agrees_with_distance_and_pinocchio(name):
    """Exact verdicts agree with the exact distance and with Pinocchio's collide on the
    exact meshes (the ground truth's model); hull verdicts are conservative and agree with
    the hull distance."""
    r = robot(name)
    rng = np.random.default_rng(3)
    scene = random_scene(rng, r)
    gm = exact_model(r, scene)
    data, gdata = r.model.createData(), gm.createData()
    n_hit = n_hull = 0
    for _ in range(40):
        q = r.random_configuration(rng)
        hit = rc.in_collision(r, q, scene)
        d, _ = rc.distance(r, q, scene)
        hull = rc.in_collision(r, q, scene, exact=False)
        dh, _ = rc.distance(r, q, scene, exact=False)
        assert hit == (d <= 1e-9), (hit, d)
        assert hull == (dh <= 1e-9) and dh <= d + 1e-9 and (hull or not hit)
        assert pin.computeCollisions(r.model, data, gm, gdata, q, True) == hit
        for c in (0.01, 0.05):
            assert rc.in_collision(r, q, scene, c) == (d <= c)
        n_hit += hit
        n_hull += hull
    assert 0 < n_hit <= n_hull < 40


def test_pairs_static_and_allowed():
    r = robot("ur5")
    sc = Scene()
    sc.add_plane("table", (0, 0, 1), 0.0)
    sc.add_box("post", (0.1, 0.1, 0.1), ((0.5, 0.0, 0.5), (0, 0, 0)))
    sc.allow("wrist_3_link_0", "post")
    w = rc.collision_world(r, sc)
    skipped = {(a, b): why for a, b, why in w.skipped}
    assert skipped[("base_link_0", "table")] == "static_contact"  # the base stands on z = 0
    assert skipped[("wrist_3_link_0", "post")] == "allowed"
    assert ("forearm_link_0", "table") in w.pair_names
    assert w.n_pairs == len(rc.active_pairs(r)) + 7 * 2 - 1
    assert not rc.in_collision(r, r.home, sc)
    floor = Scene()
    floor.add_plane("floor", (0, 0, 1), -0.5)
    assert {(a, b): why for a, b, why in rc.collision_world(r, floor).skipped}[
        ("base_link_0", "floor")] == "static"


def test_worlds_follow_scene_versions():
    r = robot("ur5")
    sc = Scene()
    sc.add_plane("table", (0, 0, 1), 0.0)
    w1 = rc.collision_world(r, sc)
    assert rc.collision_world(r, sc) is w1
    sc.add_sphere("ball", 0.1, ((0.4, 0.0, 0.4), (0, 0, 0)))
    w2 = rc.collision_world(r, sc)
    assert w2 is not w1 and w2.n_pairs == w1.n_pairs + 7
    assert rc.collision_world(r).n_pairs == len(rc.active_pairs(r))


def test_query_errors():
    r = robot("ur5")
    with pytest.raises(InvalidInputError) as ei:
        rc.in_collision(r, np.zeros(5))
    assert ei.value.argument == "q"
    with pytest.raises(InvalidInputError):
        rc.distance(r, np.full(6, np.nan))
    with pytest.raises(InvalidInputError) as ei:
        rc.in_collision(r, r.home, clearance=-0.1)
    assert ei.value.argument == "clearance"
    with pytest.raises(InvalidInputError) as ei:
        rc.in_collision(r, r.home, scene="table.toml")  # type: ignore[arg-type]
    assert ei.value.argument == "scene"
    sc = Scene()
    sc.add_box("base_link_0", (0.1, 0.1, 0.1), ((2, 0, 0), (0, 0, 0)))
    with pytest.raises(InvalidInputError) as ei:
        rc.collision_world(r, sc)
    assert ei.value.argument == "scene"


def test_threads_build_once_and_agree():
    """8 threads query a freshly loaded robot at once: one geometry, identical answers."""
    from scurve_ptp import load_robot

    r = load_robot("panda")
    rng = np.random.default_rng(8)
    qs = [r.random_configuration(rng) for _ in range(100)]
    sc = Scene()
    sc.add_plane("table", (0, 0, 1), 0.0)
    sc.add_box("crate", (0.3, 0.3, 0.3), ((0.5, 0.0, 0.15), (0, 0, 0)))
    out: list = [None] * 8
    geos: list = [None] * 8
    barrier = threading.Barrier(8)

    def work(k):
        barrier.wait()
        geos[k] = rc.robot_geometry(r)
        out[k] = [(rc.distance(r, q, sc), rc.in_collision(r, q, sc, 0.02)) for q in qs]

    th = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in th:
        t.start()
    for t in th:
        t.join()
    assert all(g is geos[0] for g in geos)
    assert all(o == out[0] for o in out)
    assert out[0] == [(rc.distance(r, q, sc), rc.in_collision(r, q, sc, 0.02)) for q in qs]


# ------------------------------------------------------------------------------------------
# Scene
# ------------------------------------------------------------------------------------------
def _stl():
    r = robot("ur5")
    return pathlib.Path(r.urdf_path).parents[1] / "meshes" / "ur5" / "collision" / "base.stl"


def test_scene_shapes_and_poses():
    sc = Scene()
    sc.add_box("b", (0.1, 0.2, 0.3), ((0.5, 0, 0.1), (0, 0, math.pi / 2)))
    sc.add_sphere("s", 0.05, pin.SE3(np.eye(3), np.array([0.3, 0.2, 0.4])))
    M = np.eye(4)
    M[:3, 3] = (0.1, -0.2, 0.3)
    sc.add_cylinder("c", 0.03, 0.4, M)
    sc.add_capsule("k", 0.02, 0.3)
    sc.add_plane("table", (0, 0, 2.0), 0.1)
    assert [o.kind for o in sc.objects] == ["box", "sphere", "cylinder", "capsule", "plane"]
    assert sc.names == ("b", "s", "c", "k", "table")
    assert np.allclose(sc["c"].placement.translation, (0.1, -0.2, 0.3))
    assert np.allclose(sc["b"].placement.rotation, pin.rpy.rpyToMatrix(0, 0, math.pi / 2))
    assert np.allclose(sc["table"].params["normal"], (0, 0, 1))
    assert len(sc) == 5 and "s" in sc
    v = sc.version
    sc.remove("s")
    assert "s" not in sc and sc.version > v


def test_scene_mesh_is_its_convex_hull():
    stl = _stl()
    sc = Scene()
    o = sc.add_mesh("m", stl, ((0.5, 0, 0), (0, 0, 0)), scale=2.0)
    assert o.kind == "mesh" and isinstance(o.geometry, coal.ConvexBase)
    assert o.geometry.num_points > 4
    for kw, arg in [({"path": stl.with_name("nope.stl")}, "path"),
                    ({"path": stl, "scale": -1}, "scale"),
                    ({"path": 3}, "path")]:
        with pytest.raises(InvalidInputError) as ei:
            sc.add_mesh("m2", **kw)
        assert ei.value.argument == arg


@pytest.mark.parametrize("call,arg", [
    (lambda s: s.add_box("x", (0.1, 0.0, 0.1)), "size"),
    (lambda s: s.add_box("x", (0.1, -1, 0.1)), "size"),
    (lambda s: s.add_box("x", (0.1, math.nan, 0.1)), "size"),
    (lambda s: s.add_box("x", (0.1, 0.1)), "size"),
    (lambda s: s.add_sphere("x", math.nan), "radius"),
    (lambda s: s.add_sphere("x", 0.0), "radius"),
    (lambda s: s.add_sphere("x", True), "radius"),
    (lambda s: s.add_cylinder("x", 0.1, -0.2), "length"),
    (lambda s: s.add_capsule("x", math.inf, 0.2), "radius"),
    (lambda s: s.add_plane("x", (0, 0, 0), 0.0), "normal"),
    (lambda s: s.add_plane("x", (0, 0, 1), math.nan), "offset"),
    (lambda s: s.add_box("", (0.1, 0.1, 0.1)), "name"),
    (lambda s: s.add_box(3, (0.1, 0.1, 0.1)), "name"),
    (lambda s: s.add_box("dup", (0.1, 0.1, 0.1)), "name"),
    (lambda s: s.add_box("x", (0.1, 0.1, 0.1), np.ones((4, 4))), "pose"),
    (lambda s: s.add_box("x", (0.1, 0.1, 0.1), np.eye(3)), "pose"),
    (lambda s: s.add_box("x", (0.1, 0.1, 0.1), "up"), "pose"),
    (lambda s: s.add_box("x", (0.1, 0.1, 0.1), ((0, 0, math.nan), (0, 0, 0))), "pose.xyz"),
    (lambda s: s.add_box("x", (0.1, 0.1, 0.1), ((0, 0, 0), (0, 0, 90))), "pose.rpy"),
    (lambda s: s.allow("base_link_0", "nope"), "obj"),
    (lambda s: s.remove("nope"), "name"),
    (lambda s: s["nope"], "name"),
])
def test_scene_typed_errors(call, arg):
    sc = Scene()
    sc.add_box("dup", (0.1, 0.1, 0.1))
    with pytest.raises(InvalidInputError) as ei:
        call(sc)
    assert ei.value.argument == arg
    assert isinstance(ei.value, ValueError) and isinstance(ei.value, ScurvePtpError)
    assert "valid:" in str(ei.value)
    assert len(sc) == 1  # nothing added by a failed call


def test_scene_toml(tmp_path):
    stl = _stl()
    p = tmp_path / "scene.toml"
    p.write_text(f'''
allowed = [["wrist_3_link_0", "post"]]

[[object]]
name = "crate"
type = "box"
size = [0.2, 0.3, 0.4]
xyz = [0.5, 0.0, 0.2]
rpy = [0.0, 0.0, 0.3]

[[object]]
name = "ball"
type = "sphere"
radius = 0.05
xyz = [0.4, 0.2, 0.5]
quat = [0.0, 0.0, 0.0, 1.0]

[[object]]
name = "post"
type = "cylinder"
radius = 0.03
length = 0.6
matrix = [[1, 0, 0, 0.3], [0, 1, 0, -0.4], [0, 0, 1, 0.3], [0, 0, 0, 1]]

[[object]]
name = "pill"
type = "capsule"
radius = 0.02
length = 0.2

[[object]]
name = "fixture"
type = "mesh"
path = "{stl}"
scale = 0.5
xyz = [0.6, 0.0, 0.0]

[[object]]
name = "table"
type = "plane"
normal = [0.0, 0.0, 1.0]
offset = -0.01
''')
    sc = Scene.from_toml(p)
    assert sc.names == ("crate", "ball", "post", "pill", "fixture", "table")
    assert np.allclose(sc["post"].placement.translation, (0.3, -0.4, 0.3))
    assert np.allclose(sc["crate"].placement.rotation, pin.rpy.rpyToMatrix(0, 0, 0.3))
    assert sc["crate"].params["size"] == [0.2, 0.3, 0.4]
    assert ("wrist_3_link_0", "post") in sc.allowed
    assert load_scene(p).names == sc.names and ".toml" in READERS


@pytest.mark.parametrize("text,arg", [
    ('[[object]]\nname = "b"\ntype = "box"\nsize = [0.1, -0.1, 0.1]\n', "object[0] ('b').size"),
    ('[[object]]\nname = "b"\ntype = "torus"\n', "object[0] ('b').type"),
    ('[[object]]\nname = "b"\ntype = "box"\nsizes = [0.1, 0.1, 0.1]\n',
     "object[0] ('b').sizes"),
    ('[[object]]\nname = "b"\ntype = "sphere"\nradius = 0.1\nxyz = [0, 0]\n',
     "object[0] ('b').xyz"),
    ('[[object]]\nname = "b"\ntype = "sphere"\nradius = 0.1\nrpy = [0, 0, 0]\n'
     'quat = [0, 0, 0, 1]\n', "object[0] ('b').quat"),
    ('[[object]]\nname = "m"\ntype = "mesh"\npath = "missing.stl"\n', "object[0] ('m').path"),
    ('[[object]]\ntype = "sphere"\nradius = 0.1\n', "object[0] (None).name"),
    ('allowed = [["a"]]\n', "allowed[0]"),
    ('allowed = [["a", "nope"]]\n', "allowed[0].obj"),
    ('objects = []\n', "scene"),
    ('[[object]\n', "path"),
])
def test_scene_toml_errors(tmp_path, text, arg):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(InvalidInputError) as ei:
        Scene.from_toml(p)
    assert ei.value.argument == arg


def test_scene_files_missing_or_unknown(tmp_path):
    with pytest.raises(InvalidInputError) as ei:
        Scene.from_toml(tmp_path / "missing.toml")
    assert ei.value.argument == "path"
    with pytest.raises(InvalidInputError, match=r"\.toml"):
        load_scene(tmp_path / "scene.yaml")


def test_plane_is_a_solid_half_space():
    sc = Scene()
    sc.add_plane("floor", (0, 0, 1), 0.2)
    h = sc["floor"].geometry
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    above, below = coal.Transform3s(), coal.Transform3s()
    above.setTranslation(np.array([0, 0, 0.5]))
    below.setTranslation(np.array([0, 0, -3.0]))  # deep inside the solid
    assert abs(coal.distance(coal.Sphere(0.1), above, h, coal.Transform3s(), req, res)
               - 0.2) < 1e-9
    assert coal.distance(coal.Sphere(0.1), below, h, coal.Transform3s(), req, res) < 0


def test_example_scene_file():
    sc = load_scene(EXAMPLE_SCENE)
    assert [o.kind for o in sc.objects] == ["plane", "box", "cylinder", "sphere"]
    for name in ("ur5", "panda"):
        assert not rc.in_collision(robot(name), robot(name).home, sc)


# ------------------------------------------------------------------------------------------
# Swept check: ground truth against the dense check
# ------------------------------------------------------------------------------------------
def _ground_truth(name, n_scenes, n_plans, seed):
    r = robot(name)
    rng = np.random.default_rng(seed)
    stats = Counter()
    for _ in range(n_scenes):
        scene = random_scene(rng, r)
        for _ in range(n_plans):
            plan = random_plan(r, scene, rng)
            res = swept(r, scene, plan)
            truth = dense_collision(r, scene, plan)
            stats["free" if res.free else ("contact" if res.free is False else "none")] += 1
            if truth is not None:
                stats["dense_contact"] += 1
                assert res.free is not True, (name, truth, res)
            if res.free is True:
                assert truth is None
            if res.free is False:
                # The contact reported is a real sample of the checked geometry.
                assert rc.in_collision(r, res.contact.q, scene) or res.contact.distance <= 0.0
                if truth is not None:
                    assert res.contact.certified_until <= truth + 1e-9
    return stats


@pytest.mark.parametrize("name,seed", [("ur5", 2024), ("panda", 99)])
def test_ground_truth_few_plans(name, seed):
    stats = _ground_truth(name, 2, 2, seed)
    assert stats["free"] + stats["contact"] + stats["none"] == 4


@pytest.mark.slow
@pytest.mark.parametrize("name,seed", [("ur5", 7), ("panda", 8)])
def test_ground_truth_many_plans(name, seed):
    """100 plans per robot (~7 min each on the exact-mesh ground truth; at 03:30 UTC on
    2026-12-24: UR5 55 free / 45 contact, Panda 70 / 30, every contact also a dense one, none
    not proven): no plan called free has a dense contact."""
    stats = _ground_truth(name, 10, 10, seed)
    print(name, dict(stats))
    assert stats["free"] > 0 and stats["contact"] > 0


# ------------------------------------------------------------------------------------------
# A thin obstacle between two coarse samples
# ------------------------------------------------------------------------------------------
PAN = {"ur5": (1.2, 8), "panda": (2.5, 3)}  # pan angle [rad], coarse intervals


def _pan_move(r):
    qb = np.array(r.home, dtype=float)
    qb[0] += PAN[r.name][0]
    return plan_ptp(r, qb, start=r.home, collisions="ignore")


def _thin_plate_scene(r, plan, n_coarse):
    """A 2 mm plate across the tool's path, midway between two coarse samples."""
    ts = np.linspace(0.0, plan.duration, n_coarse + 1)
    k = n_coarse // 2 - (1 if n_coarse % 2 == 0 else 0)
    q_star = plan.evaluate(0.5 * (ts[k] + ts[k + 1]))[0][0]
    data = r.model.createData()
    pin.forwardKinematics(r.model, data, q_star)
    go = next(g for g in rc.robot_geometry(r).geom_model.geometryObjects
              if g.name in ("ee_link_0", "panda_hand_0"))
    p = np.asarray((data.oMi[go.parentJoint] * go.placement).translation)
    tangent = np.cross([0.0, 0.0, 1.0], p)  # of the pan motion at p: horizontal
    scene = Scene()
    scene.add_plane("table", (0, 0, 1), -0.05)
    scene.add_box("plate", (0.002, 0.08, 0.08),
                  (p, (0.0, 0.0, math.atan2(tangent[1], tangent[0]))))
    return scene, ts, k


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_thin_obstacle_caught_where_sampling_misses(name):
    r = robot(name)
    plan = _pan_move(r)
    scene, ts, k = _thin_plate_scene(r, plan, PAN[name][1])
    qs = plan.evaluate(ts)[0]
    assert not any(rc.in_collision(r, q, scene) for q in qs), "sampling must miss the plate"
    truth = dense_collision(r, scene, plan)
    assert truth is not None  # the plate is really hit
    res = swept(r, scene, plan)
    assert res.free is False and "plate" in res.contact.pair
    assert ts[k] < res.contact.time < ts[k + 1]
    assert res.contact.first
    assert res.contact.certified_until - 1e-9 <= truth <= res.contact.time + 1e-4
    quick = swept(r, scene, plan, locate_first=False)
    assert quick.free is False and quick.queries <= res.queries
    assert quick.contact.certified_until <= truth + 1e-9


# ------------------------------------------------------------------------------------------
# Budget: never True unless proven
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_budget_exhaustion_is_not_proven(name):
    r = robot(name)
    plan = _pan_move(r)
    scene = Scene()
    scene.add_plane("table", (0, 0, 1), -0.05)
    full = swept(r, scene, plan)
    assert full.free is True
    n = rc.collision_world(r, scene).n_pairs
    for budget in (1, n, 2 * n, 2 * n + 5, full.queries // 2, full.queries - 1):
        res = swept(r, scene, plan, budget=budget)
        assert res.free is None, (budget, res)
        assert res.queries <= budget
    assert swept(r, scene, plan, budget=full.queries).free is True


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_budget_never_free_on_colliding_moves(name):
    r = robot(name)
    plan = _pan_move(r)
    scene, _, _ = _thin_plate_scene(r, plan, PAN[name][1])
    full = swept(r, scene, plan, locate_first=False)
    assert full.free is False
    for budget in range(1, full.queries + 40, max(1, full.queries // 10)):
        res = swept(r, scene, plan, budget=budget)
        assert res.free is not True and res.queries <= budget


# ------------------------------------------------------------------------------------------
# Clearance, generic travel bounds, scalar q(t), threads, errors
# ------------------------------------------------------------------------------------------
def test_clearance_against_a_dense_security_margin():
    r = robot("ur5")
    plan = _pan_move(r)
    # A sphere 12 cm above the tool at mid-move: a minimum distance of a few cm.
    q_mid = plan.evaluate(0.5 * plan.duration)[0][0]
    data = r.model.createData()
    pin.forwardKinematics(r.model, data, q_mid)
    p = np.asarray(data.oMi[r.model.njoints - 1].translation) + np.array([0.0, 0.0, 0.12])
    scene = Scene()
    scene.add_plane("table", (0, 0, 1), -0.05)
    scene.add_sphere("ball", 0.03, (p, (0, 0, 0)))
    w = rc.collision_world(r, scene)
    qs = plan.evaluate(np.linspace(0, plan.duration, 10001))[0]
    data, gdata = w.new_data()
    dmin = min(float(gdata.distanceResults[pin.computeDistances(
        w.model, data, w.geom_model, gdata, q)].min_distance) for q in qs[::10])
    assert 0.005 < dmin < 0.2
    n_geom = len(w.geom_model.geometryObjects)
    for c in (0.5 * dmin, 0.98 * dmin, 1.02 * dmin, 2.0 * dmin):
        res = swept(r, scene, plan, clearance=c)
        assert res.clearance == c
        gdata.setSecurityMargins(w.geom_model, np.full((n_geom, n_geom), c))
        dense_hit = any(pin.computeCollisions(w.model, data, w.geom_model, gdata, q, True)
                        for q in qs)
        if dense_hit:
            assert res.free is not True, c
        if res.free:
            assert not dense_hit
        if c < 0.9 * dmin:
            assert res.free is True
        if c > 1.1 * dmin:
            assert res.free is False


def test_peak_velocity_travel_and_scalar_q():
    r = robot("ur5")
    plan = _pan_move(r)
    scene = Scene()
    scene.add_plane("table", (0, 0, 1), -0.05)
    vmax = np.max(np.abs(plan.sample(plan.duration / 5000)[2]), axis=0) * 1.001
    res = cc.check_swept(r, lambda t: plan.evaluate(t)[0][0], plan.duration,
                         cc.PeakVelocityTravel(vmax), scene, vectorized=False)
    assert res.free is True
    assert swept(r, scene, plan).queries <= res.queries  # the exact bound is tighter
    res2 = cc.check_swept(r, lambda t: plan.evaluate(t)[0], plan.duration,
                          lambda t0, t1: vmax * (t1 - t0), scene)  # a plain callable
    assert res2.free is True and res2.queries == res.queries
    assert isinstance(cc.travel_bound(plan), cc.MonotoneTravel)  # PTPPlan declares it

    class NotMonotone:  # the same plan, not declaring joints_monotone
        def __init__(self, plan):
            self._plan = plan

        def __getattr__(self, name):
            if name == "joints_monotone":
                raise AttributeError(name)
            return getattr(self._plan, name)

    bound = cc.travel_bound(NotMonotone(plan))
    assert isinstance(bound, cc.PeakVelocityTravel)
    assert np.all(bound.v_max >= np.asarray(plan.peaks)[:, 0])
    dense_peak = np.max(np.abs(plan.evaluate(np.linspace(0, plan.duration, 20001))[1]), axis=0)
    coarse = cc.travel_bound(NotMonotone(plan), plan.sample(plan.duration / 7))  # 8 samples
    assert np.all(coarse.v_max >= dense_peak)


def test_swept_checks_in_threads_agree():
    r = robot("panda")
    rng = np.random.default_rng(1)
    scene = random_scene(rng, r)
    plans = [random_plan(r, scene, rng) for _ in range(3)]
    serial = [swept(r, scene, p) for p in plans]
    out: list = [None] * 6

    def work(k):
        out[k] = swept(r, scene, plans[k % 3])

    th = [threading.Thread(target=work, args=(k,)) for k in range(6)]
    for t in th:
        t.start()
    for t in th:
        t.join()
    for k, res in enumerate(out):
        s = serial[k % 3]
        assert (res.free, res.queries, res.min_distance) == (s.free, s.queries, s.min_distance)


def test_swept_invalid_arguments():
    r = robot("ur5")
    plan = _pan_move(r)

    def f(t):
        return plan.evaluate(t)[0]

    tr = cc.monotone_travel(plan)
    for kw, arg in [({"clearance": -1.0}, "clearance"), ({"clearance": math.nan}, "clearance"),
                    ({"budget": 0}, "budget"), ({"budget": 2.5}, "budget"),
                    ({"budget": True}, "budget"), ({"time_resolution": 0.0},
                                                   "time_resolution")]:
        with pytest.raises(InvalidInputError) as ei:
            cc.check_swept(r, f, plan.duration, tr, **kw)
        assert ei.value.argument == arg
    with pytest.raises(InvalidInputError) as ei:
        cc.check_swept(r, f, math.nan, tr)
    assert ei.value.argument == "duration"
    with pytest.raises(InvalidInputError) as ei:
        cc.check_swept(r, lambda t: plan.evaluate(t)[0][0], plan.duration, tr)
    assert ei.value.argument == "evaluate_q"
    with pytest.raises(InvalidInputError) as ei:
        cc.check_swept(r, f, plan.duration, lambda a, b: -np.ones(6))
    assert ei.value.argument == "travel"
    with pytest.raises(InvalidInputError):
        cc.PeakVelocityTravel([1.0, -1.0])


# ------------------------------------------------------------------------------------------
# The check section and the error of the planner
# ------------------------------------------------------------------------------------------
class _WithScene:
    """A plan with the members the integrator will add (scene, clearance, collisions)."""

    def __init__(self, plan, scene=None, clearance=0.0, collisions="report", monotone=None):
        self.plan, self.scene, self.clearance, self.collisions = plan, scene, clearance, \
            collisions
        if monotone is not None:
            self.joints_monotone = monotone

    def __getattr__(self, name):
        return getattr(self.plan, name)


def test_section_fields_and_problems():
    r = robot("ur5")
    plan = _pan_move(r)
    samples = plan.sample(1e-3)
    scene, _, _ = _thin_plate_scene(r, plan, PAN["ur5"][1])
    hit = cc.measure(_WithScene(plan, scene, monotone=True), samples)
    assert list(cc.Section._fields)[-1] == "problems"
    assert hit.collision_free is False
    t, pair, q = hit.first_contact
    assert "plate" in pair and 0 < t < plan.duration and q.shape == (r.nq,)
    assert hit.collision_queries > 0 and hit.min_distance <= 0.0
    assert len(hit.problems) == 1 and "plate" in hit.problems[0]
    free = cc.measure(_WithScene(plan), samples)  # no scene: self-collision only
    assert free.collision_free is True and free.problems == [] and free.first_contact is None
    assert free.min_distance > 0 and free.min_distance_pair is not None
    assert "self-collision" in cc.describe(free)
    tight = cc.measure(_WithScene(plan, scene, clearance=0.5), samples)
    assert tight.collision_free is False and "clearance" in tight.problems[0]
    ignored = cc.measure(_WithScene(plan, scene, collisions="ignore"), samples)
    assert ignored.collision_free is None and ignored.problems == []
    # a plain PTPPlan (no scene) checks its self-collisions unless told to ignore them
    assert cc.measure(dataclasses.replace(plan, collisions="avoid"),
                      samples).collision_free is True


def test_section_without_collision_geometry(tmp_path):
    from robots_fixtures import one_dof_robot

    r = one_dof_robot(tmp_path, "prismatic")
    plan = plan_ptp(r, [0.5], start=[0.0])
    samples = plan.sample(1e-3)
    sec = cc.measure(plan, samples)
    assert sec.collision_free is None and sec.problems == []
    assert "not checked" in sec.collision_note and "not checked" in cc.describe(sec)
    sc = Scene()
    sc.add_sphere("ball", 0.1, ((0.5, 0, 0.2), (0, 0, 0)))
    sec = cc.measure(_WithScene(plan, sc), samples)
    assert sec.collision_free is None and "no collision geometry" in sec.problems[0]


def test_collision_error_carries_each_first_contact():
    r = robot("ur5")
    plan = _pan_move(r)
    scene, _, _ = _thin_plate_scene(r, plan, PAN["ur5"][1])
    hit = cc.check_plan_collisions(_WithScene(plan, monotone=True), scene)
    short = cc.check_plan_collisions(plan, scene, budget=5)
    err = cc.collision_error([hit, short])
    assert isinstance(err, CollisionError) and isinstance(err, ScurvePtpError)
    t, pair, q = err.contacts[0]
    assert t == hit.contact.time and "plate" in pair and np.array_equal(q, hit.contact.q)
    assert err.contacts[1] is None
    assert "candidate 0: contact" in str(err) and "candidate 1: not proven" in str(err)
