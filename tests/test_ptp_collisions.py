"""plan_ptp with a scene: the fastest IK candidate whose motion the swept check proves free.

The oracle of "free" is held in tests/test_collision.py (dense ground truth); here the
planner's use of it: which candidate is returned, what is raised, what the check reports.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from scurve_ptp import CollisionError, InvalidInputError, load_robot, plan_ptp, pose
from scurve_ptp.scene import Scene

DOWN = (math.pi, 0.0, 0.0)
GOAL = pose((0.30, 0.35, 0.25), rpy=DOWN)
START = pose((0.40, -0.30, 0.40), rpy=DOWN)


@pytest.fixture(scope="module")
def cell():
    """A table under the base and a post between start and goal: the faster candidates
    sweep a link through the post or the table at 1 cm clearance, a later one does not."""
    scene = Scene()
    scene.add_plane("table", (0, 0, 1), 0.0)
    scene.add_box("post", (0.1, 0.1, 0.3), ((0.45, 0.05, 0.15), (0, 0, 0)))
    return scene


def test_avoid_returns_the_fastest_free_candidate(ur5, cell):
    plan = plan_ptp(ur5, GOAL, START, scene=cell, clearance=0.01)
    res = plan.collision_results
    assert res and res[-1].free is True and all(r.free is False for r in res[:-1])
    assert len(res) >= 2  # the fastest candidate collides: the case under test
    durations = sorted(c.duration for c in plan.candidates)
    assert plan.duration > durations[0]  # not the fastest: that one collides
    assert any(plan.duration == pytest.approx(d, rel=1e-12) for d in durations)
    assert plan.check.ok and plan.check.collision_free is True
    assert plan.check.min_distance > 0.01 * (1 - 1e-6) - 1e-5


def test_report_plans_the_fastest_and_reports_its_contact(ur5, cell):
    plan = plan_ptp(ur5, GOAL, START, scene=cell, clearance=0.01, collisions="report")
    assert plan.duration == pytest.approx(min(c.duration for c in plan.candidates), rel=1e-12)
    rep = plan.check
    assert rep.collision_free is False and not rep.ok
    t, pair, q = rep.first_contact
    assert 0.0 < t < plan.duration and q.shape == (ur5.nq,) and len(pair) == 2
    assert any("collision" in p for p in rep.problems)
    assert "collisions:" in str(rep)


def test_no_free_candidate_raises_with_each_first_contact(ur5, cell):
    with pytest.raises(CollisionError) as exc:
        # detour=False: the direct motions' verdict (a detour is tests/test_detour.py's)
        plan_ptp(ur5, GOAL, START, scene=cell, clearance=0.01, candidates=1, detour=False)
    assert len(exc.value.contacts) == 1
    t, pair, q = exc.value.contacts[0]
    assert t > 0 and len(pair) == 2 and np.asarray(q).shape == (ur5.nq,)


def test_start_in_collision_names_the_pair(ur5):
    scene = Scene()
    q = ur5.home
    tcp = ur5.fk(q).translation
    scene.add_sphere("ball", 0.05, (tuple(tcp), (0, 0, 0)))
    with pytest.raises(InvalidInputError, match="ball") as exc:
        plan_ptp(ur5, GOAL, q, scene=scene)
    assert exc.value.argument == "start"
    plan = plan_ptp(ur5, GOAL, q, scene=scene, collisions="ignore")  # planned anyway
    assert plan.check.collision_free is None and "not checked" in plan.check.collision_note


@pytest.mark.parametrize("kw, arg", [
    ({"collisions": "maybe"}, "collisions"), ({"clearance": -0.1}, "clearance"),
    ({"scene": "cell.toml"}, "scene"), ({"clearance": "0.1"}, "clearance"),
])
def test_bad_collision_options(ur5, kw, arg):
    with pytest.raises(InvalidInputError) as exc:
        plan_ptp(ur5, GOAL, START, **kw)
    assert exc.value.argument == arg


def test_robot_methods(ur5, cell):
    assert ur5.has_collision_geometry
    assert not ur5.in_collision(ur5.home, cell)
    d, pair = ur5.distance(ur5.home, cell)
    assert d > 0 and len(pair) == 2
    reasons = {p.reason for p in ur5.disabled_pairs}
    assert "srdf" in reasons  # the bundled UR5 reads example-robot-data's SRDF
    paper = load_robot("paper5dof")  # no collision geometry: not checked, never an error
    assert not paper.has_collision_geometry and paper.disabled_pairs == ()
    plan = plan_ptp(paper, [0.1, 0.2, 0.3, 0.4, 0.5])
    assert plan.check.collision_free is None and plan.check.ok
    with pytest.raises(InvalidInputError, match="collision geometry"):
        plan_ptp(paper, [0.1, 0.2, 0.3, 0.4, 0.5], scene=cell)


def test_adjacent_links_are_never_checked_even_with_an_srdf():
    """example-robot-data's Kinova SRDF lists no <disable_collisions>: the links that touch
    at their joint must still be left out (they were checked, 0.05 mm apart at home)."""
    from robots_fixtures import kinova

    import scurve_ptp.robot.collision as rc

    r = kinova()
    geo = rc.robot_geometry(r)
    model, gm = r.model, geo.geom_model
    active = {(p.first, p.second) for p in gm.collisionPairs}
    parents = list(model.parents)
    gos = list(gm.geometryObjects)
    for i, j in active:
        ja, jb = gos[i].parentJoint, gos[j].parentJoint
        assert parents[ja] != jb and parents[jb] != ja, (gos[i].name, gos[j].name)
    assert any(p.reason == "adjacent" for p in r.disabled_pairs)


def test_goal_pose_in_collision_is_bad_input_naming_the_pair(ur5):
    """A goal pose inside an obstacle: every IK solution collides, so the pose itself is the
    problem (InvalidInputError naming the pair), not the paths to it (CollisionError)."""
    scene = Scene()
    goal = pose((0.45, 0.2, 0.3), rpy=DOWN)
    scene.add_box("crate", (0.2, 0.2, 0.2), ((0.45, 0.2, 0.3), (0, 0, 0)))
    with pytest.raises(InvalidInputError, match="crate") as exc:
        plan_ptp(ur5, goal, scene=scene)
    assert exc.value.argument == "goal" and "--collisions ignore" in str(exc.value)


def test_lin_through_an_obstacle_is_refused_and_reported(ur5):
    """A LIN line through a box: "avoid" raises CollisionError (the line is its only
    candidate), "report" plans it and the check names the box; a clear line is proven free."""
    from scurve_ptp import plan_lin

    start = pose((0.40, -0.20, 0.30), rpy=DOWN)
    goal = pose((0.40, 0.20, 0.30), rpy=DOWN)
    lim = dict(tcp_velocity=0.25, tcp_acceleration=1.0, tcp_jerk=10.0)
    wall = Scene()
    wall.add_box("wall", (0.3, 0.02, 0.3), ((0.40, 0.0, 0.30), (0, 0, 0)))
    with pytest.raises(CollisionError, match="wall") as exc:
        plan_lin(ur5, goal, start, scene=wall, **lim)
    assert len(exc.value.contacts) == 1 and exc.value.contacts[0] is not None
    plan = plan_lin(ur5, goal, start, scene=wall, collisions="report", **lim)
    assert plan.check.collision_free is False and "wall" in str(plan.check.first_contact)
    far = Scene()
    far.add_box("far", (0.1, 0.1, 0.1), ((-0.6, -0.6, 0.05), (0, 0, 0)))
    ok = plan_lin(ur5, goal, start, scene=far, **lim)
    assert ok.collision_results[0].free is True and ok.check.collision_free is True
