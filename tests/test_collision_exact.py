"""The exact tier (issue 18), the report's reuse of the planner's swept check, the scene's
hostile input and scale (issues 18 and 22), the public collision API.

Ground truth is the harness's own (:func:`collision_harness.exact_distance`,
:func:`collision_harness.dense_collision`): Pinocchio's distance and collide on the robot's
URDF meshes and the obstacles' own BVH, not the tiers under test. Targets: no configuration
called colliding has an exact distance > 1 mm; none called free is in contact.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest
from collision_harness import (
    dense_collision,
    exact_distance,
    random_plan,
    random_scene,
    robot,
    swept,
)
from conftest import SLOW
from robots_fixtures import kinova

from scurve_ptp import CollisionError, InvalidInputError, Scene, plan_ptp
from scurve_ptp import collision as api
from scurve_ptp.check import collision as cc
from scurve_ptp.collision import state
from scurve_ptp.collision.world import load_scene


def _robot(name):
    return kinova() if name == "kinova" else robot(name)


# ------------------------------------------------------------------------------------------
# State verdicts against the exact ground truth
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ur5", "panda", "kinova"])
def test_state_verdicts_match_the_exact_meshes(name):
    """Random configurations: every one called colliding is within 1 mm by the ground
    truth, every one called free is free; the hulls call more colliding (the false alarms
    the exact tier removes; measured in the comment of the first run)."""
    r = _robot(name)
    rng = np.random.default_rng(11)
    scene = random_scene(rng, r) if name != "kinova" else None
    n = 150 if not SLOW else 2000
    hull_hits = exact_hits = 0
    for _ in range(n):
        q = r.random_configuration(rng)
        hit = r.in_collision(q, scene)
        hull = r.in_collision(q, scene, exact=False)
        truth = exact_distance(r, scene, q)
        if hit:
            assert truth <= 1e-3, (q, truth)
        else:
            assert truth > 0.0, (q, truth)
        assert hull or not hit
        hull_hits += hull
        exact_hits += hit
        d, _ = r.distance(q, scene)
        assert abs(d - truth) <= 1e-4 or (d <= 0 and truth <= 0), (d, truth)
    assert exact_hits <= hull_hits
    print(name, "hull", hull_hits, "exact", exact_hits, "of", n)


def test_is_free_is_the_exact_verdict():
    r = robot("ur5")
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = r.random_configuration(rng)
        assert api.is_free(r, q) == (not r.in_collision(q))
        assert api.is_free(r, q, clearance=0.02) == (r.distance(q)[0] > 0.02)


def _hull_alarm(r, rng, scene=None, tries=3000):
    """A configuration the hulls call colliding whose exact meshes are > 5 mm apart."""
    for _ in range(tries):
        q = r.random_configuration(rng)
        if r.in_collision(q, scene, exact=False) and r.distance(q, scene)[0] > 5e-3:
            return q
    raise AssertionError("no hull false alarm found")


def test_exact_keyword_is_validated():
    r = robot("ur5")
    with pytest.raises(InvalidInputError, match="exact"):
        r.in_collision(r.home, exact="yes")


# ------------------------------------------------------------------------------------------
# Swept check and planning with the exact tier
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name,seed", [("ur5", 31), ("panda", 32)])
def test_swept_never_misses_and_contacts_are_exact(name, seed):
    r = robot(name)
    rng = np.random.default_rng(seed)
    scene = random_scene(rng, r)
    for _ in range(3):
        plan = random_plan(r, scene, rng)
        res = swept(r, scene, plan)
        truth = dense_collision(r, scene, plan)
        if truth is not None:
            assert res.free is not True
        if res.free is False:
            q = res.contact.q
            assert exact_distance(r, scene, q) <= 1e-3
            if truth is not None:
                assert res.contact.certified_until <= truth + 1e-9


def test_segment_check_api():
    """check_segment: the straight joint segment, its parameter s in [0, 1]."""
    r = robot("ur5")
    sc = Scene()
    # a wall 1.2 rad round the base from the TCP at home (0.49, 0.11, 0.43)
    sc.add_box("wall", (0.6, 0.05, 0.6), ((0.2, 0.55, 0.4), (0.0, 0.0, 0.0)))
    q0 = np.array(r.home, dtype=float)
    assert api.is_free(r, q0, sc)
    free = api.check_segment(r, q0, q0 + np.r_[0.05, 0, 0, 0, 0, 0], sc)
    assert free.free is True and free.duration == 1.0
    for a in (0.5, 1.0, 1.6, 2.4):
        q1 = q0.copy()
        q1[0] = q0[0] + a
        res = api.check_segment(r, q0, q1, sc)
        ss = np.linspace(0, 1, 2001)
        hits = [not api.is_free(r, q0 + s * (q1 - q0), sc) for s in ss]
        if any(hits):
            assert res.free is False
            assert 0.0 <= res.contact.time <= ss[int(np.argmax(hits))] + 1e-9
        if res.free is True:
            assert not any(hits)
    with pytest.raises(InvalidInputError, match="q1"):
        api.check_segment(r, q0, [0.0] * 5, sc)


def test_plan_from_a_hull_alarm_start_is_planned():
    """A start the hulls call colliding (exact meshes > 5 mm apart) is planned with
    "avoid" (it was refused as "a configuration free of collisions"), and the plan is
    proven free."""
    r = robot("ur5")
    rng = np.random.default_rng(2)
    for _ in range(20):
        q = _hull_alarm(r, rng)
        goal = r.clip(q + np.r_[0.0, 0.0, 0.0, 0.0, 0.0, 0.2])
        try:
            plan = plan_ptp(r, goal, start=q)
        except CollisionError:
            continue
        assert plan.collision_results[-1].free is True and plan.check.collision_free is True
        return
    raise AssertionError("no hull-alarm start with a free move found")


def test_report_plans_from_a_start_in_contact():
    """collisions="report": a start in contact is planned, the contact reported at t = 0;
    "avoid" refuses it naming the pair and the penetration depth."""
    r = robot("ur5")
    sc = Scene()
    sc.add_box("crate", (0.2, 0.2, 0.2), ((0.0, 0.3, 0.5), (0.0, 0.0, 0.0)))
    q0 = np.array(r.home, dtype=float)
    assert not api.is_free(r, q0, sc) or pytest.skip("home not in contact with the crate")
    goal = q0 + np.r_[0.0, 0.0, 0.0, 0.3, 0.0, 0.0]
    plan = plan_ptp(r, goal, start=q0, scene=sc, collisions="report")
    check = plan.check
    assert check.collision_free is False and check.first_contact[0] == 0.0
    assert "crate" in check.first_contact[1]
    with pytest.raises(InvalidInputError, match=r"crate.*penetration depth"):
        plan_ptp(r, goal, start=q0, scene=sc, collisions="avoid")


def test_report_reuses_the_planners_swept_result(monkeypatch):
    r = robot("ur5")
    sc = Scene()
    sc.add_box("crate", (0.1, 0.1, 0.1), ((0.5, 0.4, 0.3), (0.0, 0.0, 0.0)))
    q1 = np.array(r.home, dtype=float) + np.r_[0.4, 0.1, 0.0, 0.0, 0.0, 0.0]
    plan = plan_ptp(r, q1, start=r.home, scene=sc)
    res = plan.collision_results[-1]
    assert res.free is True and cc.reusable_result(plan) is res
    calls = []
    real = cc.check_plan_collisions
    monkeypatch.setattr(cc, "check_plan_collisions",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    assert plan.check.collision_free is True and plan.check.collision_queries == res.queries
    assert calls == []
    sc.add_box("far", (0.1, 0.1, 0.1), ((3.0, 3.0, 3.0), (0.0, 0.0, 0.0)))  # version + 1
    assert cc.reusable_result(plan) is None
    fresh = plan_ptp(r, q1, start=r.home, scene=sc)
    sc.remove("far")
    assert cc.reusable_result(fresh) is None


# ------------------------------------------------------------------------------------------
# Hostile input: meshes, overflow, many boxes
# ------------------------------------------------------------------------------------------
def _obj(path: pathlib.Path, vertices, faces) -> pathlib.Path:
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + \
        [f"f {a} {b} {c}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


BAD_MESHES = {
    "coplanar": ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], [(1, 2, 3), (2, 4, 3)],
                 "plane"),
    "collinear": ([(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)], [(1, 2, 3), (2, 3, 4)],
                  "line"),
    "nan": ([(0, 0, 0), (1, 0, 0), (0, 1, 0), ("nan", 0, 1)], [(1, 2, 3), (1, 2, 4)],
            "finite"),
}


@pytest.mark.parametrize("kind", sorted(BAD_MESHES))
def test_degenerate_mesh_is_a_typed_error_not_a_crash(kind, tmp_path):
    """Each used to kill the process in coal (segfault, CLI exit 139); run in a child so
    that a crash fails this test instead of the session."""
    v, f, word = BAD_MESHES[kind]
    path = _obj(tmp_path / f"{kind}.obj", v, f)
    code = ("from scurve_ptp import Scene, InvalidInputError\n"
            f"try:\n    Scene().add_mesh('m', {str(path)!r})\n"
            "except InvalidInputError as e:\n    print('typed:', e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, env={**os.environ})
    assert out.returncode == 0, (out.returncode, out.stderr[-500:])
    assert "typed:" in out.stdout and path.name in out.stdout and word in out.stdout, out.stdout
    toml = tmp_path / "s.toml"
    toml.write_text(f'[[object]]\nname = "m"\ntype = "mesh"\npath = "{path.name}"\n')
    code2 = ("from scurve_ptp.collision.world import load_scene\n"
             "from scurve_ptp import InvalidInputError\n"
             f"try:\n    load_scene({str(toml)!r})\n"
             "except InvalidInputError as e:\n    print('typed:', e)\n")
    out = subprocess.run([sys.executable, "-c", code2], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0 and "object[0]" in out.stdout and path.name in out.stdout


def test_valid_mesh_obstacle_uses_its_exact_mesh(tmp_path):
    """An L-shaped (non-convex) mesh obstacle: a point in its notch is inside the hull, not
    the mesh; the exact tier says so."""
    v = [(0, 0, 0), (2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0)]
    top = [(x, y, 1) for x, y, _ in v]
    verts = v + top
    faces = [(1, 3, 2), (1, 4, 3), (1, 5, 4), (1, 6, 5),
             (7, 8, 9), (7, 9, 10), (7, 10, 11), (7, 11, 12)]
    for i in range(6):
        j = (i + 1) % 6
        faces += [(i + 1, j + 1, j + 7), (i + 1, j + 7, i + 7)]
    path = _obj(tmp_path / "L.obj", verts, faces)
    sc = Scene()
    obj = sc.add_mesh("L", path, scale=0.2)
    assert obj.exact is not None
    r = robot("ur5")
    w = state.collision_world(r, sc)
    assert w.meshes[-1].closed
    assert state.point_in_mesh(w.meshes[-1], np.array([0.1, 0.1, 0.1]))
    assert not state.point_in_mesh(w.meshes[-1], np.array([0.3, 0.3, 0.1]))


@pytest.mark.parametrize("call,word", [
    (lambda s: s.add_plane("p", (1e308, 1e308, 0.0)), None),
    (lambda s: s.add_sphere("s", 0.1, ((1e308, 0.0, 0.0), (0.0, 0.0, 0.0))), "pose"),
    (lambda s: s.add_box("b", (1e300, 1.0, 1.0)), "size"),
    (lambda s: s.add_sphere("s", 1e300), "radius"),
    (lambda s: s.add_plane("p", (0.0, 0.0, 1.0), 1e300), "offset"),
])
def test_overflowing_scene_values(call, word):
    sc = Scene()
    if word is None:  # the plane's normal is normalised without overflow
        obj = call(sc)
        assert np.allclose(obj.params["normal"], [2 ** -0.5, 2 ** -0.5, 0.0])
        r = robot("ur5")
        assert r.in_collision(r.home, sc) == (r.distance(r.home, sc)[0] <= 0)
        return
    with pytest.raises(InvalidInputError, match=word):
        call(sc)


def test_many_boxes_use_the_broad_phase():
    """10 000 boxes: the world builds and answers like the scene of the boxes near the
    robot only (time measured in benchmarks/bench_collision.py --many)."""
    r = robot("ur5")
    rng = np.random.default_rng(4)
    big, near = Scene(), Scene()
    pos = rng.uniform(-20, 20, (10_000, 3))
    pos[:50] = rng.uniform(-0.8, 0.8, (50, 3))
    for k, p in enumerate(pos):
        for sc in (big, near) if k < 50 else (big,):
            sc.add_box(f"b{k}", (0.05, 0.05, 0.05), (p, (0.0, 0.0, 0.0)))
    t0 = time.perf_counter()
    w = state.collision_world(r, big)
    elapsed = time.perf_counter() - t0
    assert w.n_pairs > 10_000 * 5
    for _ in range(10):
        q = r.random_configuration(rng)
        assert r.in_collision(q, big) == r.in_collision(q, near)
        assert r.distance(q, big) == r.distance(q, near)
    print(f"10k boxes world in {elapsed:.3f} s")


# ------------------------------------------------------------------------------------------
# Issue 22: typed errors from the scene's TOML and API
# ------------------------------------------------------------------------------------------
TOML_CASES = {
    "type_list": ('[[object]]\nname = "b"\ntype = ["box"]\nsize = [0.1, 0.1, 0.1]\n',
                  r"object\[0\] \('b'\)\.type"),
    "allowed_list": ('allowed = [["base_link_0", ["b"]]]\n[[object]]\nname = "b"\n'
                     'type = "box"\nsize = [0.1, 0.1, 0.1]\n', r"allowed\[0\]\.obj"),
    "ragged_matrix": ('[[object]]\nname = "b"\ntype = "box"\nsize = [0.1, 0.1, 0.1]\n'
                      'matrix = [[1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n',
                      r"matrix.*4 rows of 4"),
    "nan_matrix": ('[[object]]\nname = "b"\ntype = "box"\nsize = [0.1, 0.1, 0.1]\n'
                   'matrix = [[1, 0, 0, nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n',
                   r"matrix = nan .*row 0, column 3"),
    "deep_size": ('[[object]]\nname = "b"\ntype = "box"\nsize = ' + "[" * 5000 + "]" * 5000
                  + "\n", r"nested|size"),
}


@pytest.mark.parametrize("case", sorted(TOML_CASES))
def test_scene_toml_typed_errors(case, tmp_path):
    text, pattern = TOML_CASES[case]
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(InvalidInputError, match=pattern):
        load_scene(path)


def test_scene_toml_not_utf8(tmp_path):
    path = tmp_path / "s.toml"
    path.write_bytes(b'[[object]]\nname = "b\xff"\ntype = "box"\n')
    with pytest.raises(InvalidInputError, match="UTF-8"):
        load_scene(path)


def test_scene_api_unhashable_names():
    sc = Scene()
    sc.add_box("b", (0.1, 0.1, 0.1))
    for call, arg in ((lambda: sc.remove(["b"]), "name"), (lambda: sc[["b"]], "name"),
                      (lambda: sc.allow("x", ["b"]), "obj")):
        with pytest.raises(InvalidInputError, match=f"^{arg} ="):
            call()
    assert ["b"] not in sc
    deep: list = []
    for _ in range(5000):
        deep = [deep]
    with pytest.raises(InvalidInputError, match="size"):
        sc.add_box("c", deep)


def test_huge_integer_in_q_is_typed():
    r = robot("ur5")
    with pytest.raises(InvalidInputError, match="^q ="):
        r.in_collision([10 ** 400, 0, 0, 0, 0, 0])
    with pytest.raises(InvalidInputError, match="^q ="):
        r.distance([0, 0, 0, 10 ** 400, 0, 0])


def test_cli_exit_code_for_a_bad_scene(tmp_path):
    """Was exit 3 (internal error: a bare TypeError); now bad input, exit 2."""
    path = tmp_path / "s.toml"
    path.write_text(TOML_CASES["type_list"][0])
    out = subprocess.run([sys.executable, "-m", "scurve_ptp", "plan", "--robot", "ur5",
                          "--goal-joints", "0.1", "-1.5", "1.5", "0", "0", "0",
                          "--scene", str(path)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, (out.returncode, out.stderr[-500:])
    assert "type" in out.stderr


# ------------------------------------------------------------------------------------------
# The report holds its sections as objects
# ------------------------------------------------------------------------------------------
def test_report_sections_are_objects_with_flat_properties():
    from scurve_ptp.check import report as rp

    r = robot("ur5")
    plan = plan_ptp(r, np.array(r.home) + 0.2, start=r.home)
    rep = plan.check
    for name, module in rp.SECTIONS.items():
        sec = rep.section(name)
        assert isinstance(sec, module.Section)
        for f in sec._fields:
            if f != "problems":
                assert getattr(rep, f) is getattr(sec, f)
                assert rep.as_dict()[f] is getattr(sec, f)
    assert rep.section("collision").collision_free is rep.collision_free is True
    assert set(rep.as_dict()) >= {"robot", "tcp_peak_speed", "collision_note", "problems", "ok"}
    with pytest.raises(AttributeError):
        rep.tcp_peak_speed = 0.0  # read-only


def test_a_start_micrometres_above_the_table_is_proven_free():
    """A link 3 µm above the table plane at the start: the half-space distance is closed-form,
    so its tolerance is 1e-9 m, not GJK's 1e-5 m (with which the move was "not proven")."""
    r = robot("ur5")
    q0 = np.array(r.home, dtype=float)
    q0[1] += 1.2  # the arm bent down towards the table
    probe = Scene()
    probe.add_plane("table", (0.0, 0.0, 1.0), -5.0)
    w = state.collision_world(r, probe)
    data, gdata = w.new_data()
    w.place(q0, data, gdata)
    which = np.array([k for k, n in enumerate(w.pair_names) if "table" in n])
    lowest = float(np.min(w.pair_distances(gdata, which))) - 5.0  # z of the lowest point
    sc = Scene()
    sc.add_plane("table", (0.0, 0.0, 1.0), lowest - 3e-6)
    d, pair = r.distance(q0, sc)
    assert abs(d - 3e-6) < 1e-9 and "table" in pair
    q1 = q0.copy()
    q1[1] -= 0.5  # lift away
    plan = plan_ptp(r, q1, start=q0, scene=sc)
    assert plan.collision_results[-1].free is True
