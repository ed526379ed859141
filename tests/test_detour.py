"""Detours (motion/detour.py, plan_ptp's detour=): found where the direct motion is blocked,
free by an independent exact-mesh dense ground truth, within the limits, continuous,
reproducible for a seed, and a typed failure within the budget when no path exists.

A few seeds only (2 cores shared); the 50-pair sweep is benchmarks/bench_detour.py.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import time

import detour_harness as H
import numpy as np
import pytest

from scurve_ptp import CollisionError, InvalidInputError, plan_ptp, pose
from scurve_ptp.motion.detour import PLANNERS, WaypointTrajectory
from scurve_ptp.motion.detour_adapter import segment_check
from scurve_ptp.robot.ik import solve_ik

WALL_A = (0.55, -0.2, 0.12)  # [m] TCP beside the wall, start side
WALL_B = (0.55, 0.2, 0.12)  # the other side


def _wall_pair(name: str = "ur5") -> tuple[np.ndarray, np.ndarray]:
    """Start and goal on either side of the wall, on the same IK branch (the goal solved from
    the start): the direct joint motion sweeps through the wall."""
    r = H.robot(name)
    qs = r.clip(solve_ik(r, pose(WALL_A, rpy=H.DOWN), r.home).q)
    qg = r.clip(solve_ik(r, pose(WALL_B, rpy=H.DOWN), qs).q)
    return qs, qg


def _direct_blocked(r, qs, qg, sc) -> bool:
    """plan_ptp refuses the direct motion (detour=False); the straight joint segment too."""
    d = qg - qs
    if segment_check(r, lambda s: qs[None] + s[:, None] * d[None], sc, 0.0).free is True:
        return False
    try:
        plan_ptp(r, qg, start=qs, scene=sc, detour=False)
    except CollisionError:
        return True
    return False


def _assert_valid_detour(name: str, sc, plan, qs, qg) -> None:
    r = H.robot(name)
    det = plan.detour
    assert det is not None and isinstance(plan.trajectory, WaypointTrajectory)
    assert det.planner in PLANNERS and det.planning_time > 0.0
    assert det.validity_queries == det.state_queries + det.motion_queries > 0
    assert len(det.waypoints) >= 3  # at least one waypoint between start and goal
    np.testing.assert_array_equal(det.waypoints[0], qs)
    np.testing.assert_array_equal(det.waypoints[-1], qg)
    # the ends, exactly, and through every waypoint
    q_end = plan.evaluate([plan.duration])[0][0]
    assert np.max(np.abs(q_end - qg)) <= 1e-12
    qw = plan.evaluate(plan.trajectory.starts)[0]
    assert np.max(np.abs(qw - det.waypoints)) <= 1e-9
    # independent ground truth: exact meshes on a dense grid
    assert H.exact_first_contact(name, sc, plan) is None
    # limits on dense samples (1e-9 relative), positions within the joint limits
    s = plan.sample(1e-3)
    for k, lim in enumerate((plan.limits.v, plan.limits.a, plan.limits.j)):
        arr = (s.v, s.a, s.j)[k]
        assert np.all(np.abs(arr) <= lim * (1 + 1e-9))
    assert np.all(s.q >= r.lower - 1e-9) and np.all(s.q <= r.upper + 1e-9)
    # continuity: q and v agree with the integral of v and a (trapezoid, fine grid)
    f = plan.sample(1e-4)
    dt = np.diff(f.t)[:, None]
    assert np.max(np.abs(np.diff(f.q, axis=0) - 0.5 * (f.v[1:] + f.v[:-1]) * dt)) < 1e-6
    assert np.max(np.abs(np.diff(f.v, axis=0) - 0.5 * (f.a[1:] + f.a[:-1]) * dt)) < 1e-5
    # the report proves the whole motion free, as for any plan
    rep = plan.check
    assert rep.ok, rep.problems
    assert rep.collision_free is True and rep.jerk_continuous


def test_wall_detour_ur5():
    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    assert _direct_blocked(r, qs, qg, sc)
    with pytest.raises(CollisionError):
        plan_ptp(r, qg, start=qs, scene=sc, detour=False)
    plan = plan_ptp(r, qg, start=qs, scene=sc)
    _assert_valid_detour("ur5", sc, plan, qs, qg)
    assert plan.detour.stop_and_go_duration == pytest.approx(plan.duration, rel=1e-12)
    assert not plan.joints_monotone and "detour" in str(plan.detour)


@pytest.mark.parametrize(("name", "scene_name", "seed"),
                         [("ur5", "shelf", 3), ("panda", "wall", 1), ("panda", "shelf", 2)])
def test_random_detours(name, scene_name, seed):
    r, sc = H.robot(name), H.scene(scene_name)
    rng = np.random.default_rng(seed)
    for _ in range(50):
        qs, qg = H.random_pair(r, scene_name, sc, rng)
        if _direct_blocked(r, qs, qg, sc):
            break
    else:
        pytest.fail("no pair with a blocked direct motion in 50 draws")
    plan = plan_ptp(r, qg, start=qs, scene=sc, planning_time=3.0, seed=seed)
    _assert_valid_detour(name, sc, plan, qs, qg)


def test_same_seed_same_path():
    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    a = plan_ptp(r, qg, start=qs, scene=sc, seed=5)
    b = plan_ptp(r, qg, start=qs, scene=sc, seed=5)
    np.testing.assert_array_equal(a.detour.waypoints, b.detour.waypoints)
    assert a.duration == b.duration


def test_goal_pose_inside_a_closed_box_is_refused_typed():
    r, sc = H.robot("ur5"), H.wall_scene()
    centre = np.array([0.45, 0.35, 0.3])
    for k, (size, off) in enumerate(
            [((0.3, 0.3, 0.02), (0, 0, 0.15)), ((0.3, 0.3, 0.02), (0, 0, -0.15)),
             ((0.02, 0.3, 0.3), (0.15, 0, 0)), ((0.02, 0.3, 0.3), (-0.15, 0, 0)),
             ((0.3, 0.02, 0.3), (0, 0.15, 0)), ((0.3, 0.02, 0.3), (0, -0.15, 0))]):
        sc.add_box(f"lid{k}", size, (tuple(centre + off), (0.0, 0.0, 0.0)))
    t0 = time.perf_counter()
    with pytest.raises(InvalidInputError, match="goal"):
        plan_ptp(r, pose(tuple(centre), rpy=H.DOWN), scene=sc, planning_time=0.5)
    assert time.perf_counter() - t0 < 5.0


def _trap(r, q, sc) -> None:
    """A small box 5 µm from the tool at ``q``: the configuration is free, but no motion
    out of it can be certified (the gap is below the distance tolerance, 1e-5 m)."""
    tcp = r.fk(q).translation
    lo, hi = 0.0, 0.2  # box centre below the TCP by s; its top face at s - 0.01

    def gap(s: float) -> float:
        if "trap" in sc:
            sc.remove("trap")
        sc.add_box("trap", (0.02, 0.02, 0.02), ((tcp[0], tcp[1], tcp[2] - s), (0, 0, 0)))
        return r.distance(q, sc)[0]

    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if gap(mid) > 5e-6:
            hi = mid
        else:
            lo = mid
    gap(hi)


def test_blocked_goal_fails_typed_within_the_budget():
    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    _trap(r, qg, sc)
    d = r.distance(qg, sc)[0]
    assert 0.0 < d <= 1e-5  # free, but closer than the certificate can resolve
    budget = 0.3
    t0 = time.perf_counter()
    with pytest.raises(CollisionError) as err:
        plan_ptp(r, qg, start=qs, scene=sc, planning_time=budget)
    elapsed = time.perf_counter() - t0
    msg = str(err.value)
    assert "no detour" in msg and "1 goal candidate" in msg and "0.3 s each" in msg
    assert "candidate 0" in msg  # the direct motion's verdict
    spent = float(re.search(r"\(([0-9.]+) s spent\)", msg).group(1))
    assert budget <= spent <= budget + 0.3 and elapsed <= budget + 2.0
    assert len(err.value.contacts) == 1


def test_bad_options_are_typed():
    r = H.robot("ur5")
    with pytest.raises(InvalidInputError, match="planner"):
        plan_ptp(r, r.home, planner="AStar")
    for bad in (0.0, -1.0, math.nan, "1"):
        with pytest.raises(InvalidInputError, match="planning_time"):
            plan_ptp(r, r.home, planning_time=bad)
    with pytest.raises(InvalidInputError, match="detour"):
        plan_ptp(r, r.home, detour="yes")


def test_page_marks_the_waypoints(tmp_path):
    from test_viz import by_type, decode_page

    from scurve_ptp import save_html
    from scurve_ptp.viz import TCP_PATH_NODE, WAYPOINT_NODE

    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    plan = plan_ptp(r, qg, start=qs, scene=sc)
    assert plan.label.startswith("PTP detour") and plan.waypoints is plan.detour.waypoints
    cmds = decode_page(save_html(plan, tmp_path / "detour.html").read_text("utf-8"))
    objects, transforms = by_type(cmds, "set_object"), by_type(cmds, "set_transform")
    assert f"/meshcat/{TCP_PATH_NODE}" in objects
    inner = plan.detour.waypoints[1:-1]
    for k, w in enumerate(inner):
        node = f"/meshcat/{WAYPOINT_NODE}/{k}"
        assert objects[node]["object"]["geometries"][0]["type"] == "SphereGeometry"
        M = np.array(transforms[node]["matrix"]).reshape(4, 4).T
        p = H.fk_direct(r, w)
        np.testing.assert_allclose(M[:3, 3], p, atol=1e-9)
    assert f"/meshcat/{WAYPOINT_NODE}/{len(inner)}" not in objects


def test_tcp_speed_limit_stretches_the_detour():
    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    free = plan_ptp(r, qg, start=qs, scene=sc)
    capped = plan_ptp(r, qg, start=qs, scene=sc, tcp_speed_limit=0.5)
    np.testing.assert_array_equal(capped.detour.waypoints, free.detour.waypoints)
    assert capped.time_scale > 1.0
    assert capped.duration == pytest.approx(free.duration * capped.time_scale, rel=1e-9)
    rep = capped.check
    assert rep.ok, rep.problems
    assert rep.tcp_peak_speed <= 0.5 * (1 + 1e-6)


def test_another_planner_by_name():
    r, sc = H.robot("ur5"), H.wall_scene()
    qs, qg = _wall_pair()
    plan = plan_ptp(r, qg, start=qs, scene=sc, planner="KPIECE1", planning_time=2.0)
    assert plan.detour.planner == "KPIECE1"
    _assert_valid_detour("ur5", sc, plan, qs, qg)


WALL_TOML = """
[[object]]
name = "table"
type = "plane"
normal = [0.0, 0.0, 1.0]
offset = 0.0

[[object]]
name = "wall"
type = "box"
size = [0.3, 0.04, 0.3]
xyz = [0.55, 0.0, 0.15]
"""


def _cli(tmp_path, *extra):
    scene = tmp_path / "wall.toml"
    scene.write_text(WALL_TOML)
    qs, qg = _wall_pair()
    args = [sys.executable, "-m", "scurve_ptp", "plan", "--robot", "ur5", "--start-joints",
            *(repr(float(x)) for x in qs), "--goal-joints", *(repr(float(x)) for x in qg),
            "--scene", str(scene), *extra]
    return subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=tmp_path)


def test_cli_detour_and_its_flags(tmp_path):
    res = _cli(tmp_path, "--planning-time", "2")
    assert res.returncode == 0, res.stderr
    assert res.stderr == ""  # OMPL's log and nanobind's leak report stay silent
    assert "detour    via" in res.stdout and "waypoint 1:" in res.stdout
    assert "collision proven free" in res.stdout
    res = _cli(tmp_path, "--no-detour")
    assert res.returncode == 2 and "no collision-free motion" in res.stderr
    res = _cli(tmp_path, "--planning-time", "0")
    assert res.returncode == 2 and "--planning-time" in res.stderr
    res = _cli(tmp_path, "--planner", "AStar")
    assert res.returncode == 2 and "--planner" in res.stderr and "RRTConnect" in res.stderr


def test_pull_shortens_and_keeps_every_segment_free():
    from scurve_ptp.motion.detour import pull

    def free(a, b):  # 2-D: the segment stays out of the square |x| < 0.5, |y| < 0.5
        s = np.linspace(0.0, 1.0, 201)[:, None]
        p = a[None, :] + s * (b - a)[None, :]
        return not np.any((np.abs(p[:, 0]) < 0.5) & (np.abs(p[:, 1]) < 0.5))

    path = np.array([[-1.0, 0.0], [-1.0, 2.0], [1.0, 2.0], [1.0, 0.0]])
    out = pull(path, free, time.perf_counter() + 10.0)
    np.testing.assert_array_equal(out[[0, -1]], path[[0, -1]])
    assert all(free(a, b) for a, b in zip(out[:-1], out[1:], strict=True))

    def length(p):
        return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))

    assert length(out) < 0.8 * length(path)
    np.testing.assert_array_equal(pull(path, free, time.perf_counter() + 10.0), out)
    straight = pull(path, lambda a, b: True, time.perf_counter() + 10.0, passes=50)
    assert np.max(np.abs(straight[:, 1])) < 0.1  # nothing in the way: towards the line
