"""Programs (motion/sequence.py): steps blended through via points.

Oracles: the steps planned one by one here (plan_ptp / plan_lin called by the test), the
programmed geometry computed here (the line between two TCP positions by Pinocchio FK called
directly, the PTP joint motion re-planned), and Ruckig for every 3rd-order blend (its minimum
time-synchronised duration between the blend's end states).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from robots_fixtures import bundled, fk_direct
from scipy.optimize import minimize_scalar

import scurve_ptp as sp
from scurve_ptp import InvalidInputError
from scurve_ptp.errors import PathError
from scurve_ptp.motion.circ import plan_circ
from scurve_ptp.motion.sequence import (
    BlendedMotion,
    SequencePlan,
    blend_joint_waypoints,
    circ,
    lin,
    plan_sequence,
    ptp,
)
from scurve_ptp.robot.model import Limits

LIN_LIMITS = dict(tcp_velocity=1.0, tcp_acceleration=5.0, tcp_jerk=50.0)
PATH_TOL = 1e-6  # m (LIN line) and rad (PTP joint motion)
LIMIT_RTOL = 1e-9
SPHERE_RTOL = 1e-9


def _pos(robot, q):
    return fk_direct(robot, q).translation.copy()


def _offset(robot, q, d):
    m = fk_direct(robot, q)
    m.translation = m.translation + np.asarray(d, dtype=float)
    return m


# ------------------------------------------------------------------------------------------
# Random programs
# ------------------------------------------------------------------------------------------
def _random_program(robot, rng, n_steps, max_radius=0.1, order=3):
    """Steps with their programmed data: (kind, goal q, goal point, line start point). The
    goals are reached by planning each step alone (the test's own plans), so a program that
    cannot be planned is redrawn step by step."""
    q = robot.home.copy()
    steps, prog = [], []
    while len(steps) < n_steps:
        x = rng.random()
        kind = "lin" if x < 0.4 else ("circ" if x < 0.6 else "ptp")
        r = float(rng.uniform(0.0, max_radius)) if rng.random() < 0.8 else 0.0
        try:
            if kind == "circ":
                goal = _offset(robot, q, rng.uniform(-0.2, 0.2, 3))
                a_pt, b_pt = _pos(robot, q), goal.translation
                mid = 0.5 * (a_pt + b_pt)
                side = np.cross(b_pt - a_pt, rng.normal(size=3))
                via = mid + side / np.linalg.norm(side) * rng.uniform(0.02, 0.06)
                p = plan_circ(robot, goal, q, via=via, collisions="ignore", order=order,
                              **LIN_LIMITS)
                step = circ(goal, via=via, blend=r, **LIN_LIMITS)
                prog.append((kind, p, a_pt, b_pt, via))
                steps.append(step)
                q = p.q_goal
                continue
            if kind == "lin":
                goal = _offset(robot, q, rng.uniform(-0.2, 0.2, 3))
                p = sp.plan_lin(robot, goal, q, collisions="ignore", order=order,
                                **LIN_LIMITS)
                step = lin(goal, blend=r, **LIN_LIMITS)
            else:
                goal = robot.clip(q + rng.uniform(-0.6, 0.6, robot.nv))
                p = sp.plan_ptp(robot, goal, q, collisions="ignore", order=order)
                step = ptp(goal, blend=r)
        except PathError:
            continue
        prog.append((kind, p, _pos(robot, q), _pos(robot, p.q_goal), None))
        steps.append(step)
        q = p.q_goal
    return steps, prog


def _on_ptp(plan_ref, q, t_guess):
    """Distance [rad] of configuration q from the PTP joint motion (closest time)."""
    T = plan_ref.duration
    ts = np.linspace(0.0, T, 401)
    qs = plan_ref.evaluate(ts)[0]
    k = int(np.argmin(np.linalg.norm(qs - q, axis=1)))
    lo, hi = ts[max(k - 1, 0)], ts[min(k + 1, len(ts) - 1)]
    res = minimize_scalar(lambda t: float(np.linalg.norm(plan_ref.evaluate([t])[0][0] - q)),
                          bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    return float(res.fun)


def _circle_distance(p, a, via, b):
    """Distance of p from the circle through a, via, b (the test's own circumcircle)."""
    u, w = via - a, b - a
    n = np.cross(u, w)
    c = a + (np.cross(n, u) * (w @ w) + np.cross(w, n) * (u @ u)) / (2.0 * (n @ n))
    n = n / np.linalg.norm(n)
    R = np.linalg.norm(a - c)
    h = (p - c) @ n
    rho = np.linalg.norm((p - c) - h * n)
    return float(math.hypot(h, rho - R))


def _line_distance(p, a, b):
    ab = b - a
    lam = np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0) if ab @ ab > 0 else 0.0
    return float(np.linalg.norm(p - (a + lam * ab)))


def _check_program(robot, plan, prog, n_samples=1500):
    """Every property of the issue on one planned program."""
    assert isinstance(plan, SequencePlan)
    # stop and go: the steps planned one by one by the test
    sg = math.fsum(entry[1].duration for entry in prog)
    assert plan.stop_and_go_duration == pytest.approx(sg, rel=1e-12)
    assert plan.duration <= plan.stop_and_go_duration * (1 + 1e-12)
    info = plan.steps
    spans = [(s.blend_start, s.blend_end, s.blend_used, i) for i, s in enumerate(info)
             if s.blend_start is not None]
    t = np.linspace(0.0, plan.duration, n_samples)
    q, v, a, j, s = plan.evaluate(t)
    # limits (1e-9 relative) of the robot (default scaling everywhere)
    lim = robot.limits
    for x, m in zip((v, a, j), (lim.v, lim.a, lim.j), strict=True):
        assert np.all(np.abs(x) <= np.asarray(m) * (1 + LIMIT_RTOL))
    if plan.order == 4:
        assert np.all(np.abs(s) <= np.asarray(lim.s) * (1 + LIMIT_RTOL))
    for k in range(len(t)):
        tk = t[k]
        blend = next((sp_ for sp_ in spans if sp_[0] < tk < sp_[1]), None)
        pk = _pos(robot, q[k])
        if blend is not None:  # inside the sphere about the via point
            i, r = blend[3], blend[2]
            via = prog[i][3]
            assert np.linalg.norm(pk - via) <= r * (1 + SPHERE_RTOL) + 1e-12
            continue
        i = next(i for i, st in enumerate(info) if st.start - 1e-12 <= tk <= st.end + 1e-12)
        kind, p_ref, a_pt, b_pt, via = prog[i]
        if kind == "lin":
            assert _line_distance(pk, a_pt, b_pt) <= PATH_TOL, (k, i)
        elif kind == "circ":
            assert _circle_distance(pk, a_pt, via, b_pt) <= PATH_TOL, (k, i)
        elif k % 5 == 0:  # (the PTP distance is a search: every 5th sample)
            assert _on_ptp(p_ref, q[k], tk - info[i].start) <= PATH_TOL, (k, i)
    # continuity at every junction (piece boundaries)
    junctions = sorted({x for b0, b1, _, _ in spans for x in (b0, b1)}
                       | set(plan.via_times.tolist()))
    eps = 1e-10
    tj = np.array([x for x in junctions if eps < x < plan.duration - eps])
    if tj.size:
        lo, hi = plan.evaluate(tj - eps), plan.evaluate(tj + eps)
        steps_ = ((0, 1e-8), (1, 1e-7), (2, 1e-6))
        if plan.order == 4:
            steps_ += ((3, 1e-5),)
        for idx, tol in steps_:
            scale = 1.0 if idx == 0 else np.asarray(lim[idx - 1])
            assert np.all(np.abs(hi[idx] - lo[idx]) <= tol * scale), idx


def _ruckig_duration(robot, s0, s1):
    """Ruckig's minimum time-synchronised duration from (q, v, a) s0 to s1 under the
    robot's limits."""
    ruckig = pytest.importorskip("ruckig")
    lim, n = robot.limits, robot.nv
    otg, inp, traj = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
    inp.current_position, inp.current_velocity, inp.current_acceleration = map(list, s0)
    inp.target_position, inp.target_velocity, inp.target_acceleration = map(list, s1)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(lim.v), list(lim.a), list(lim.j)
    res = otg.calculate(inp, traj)
    assert res == ruckig.Result.Working, res
    return float(traj.duration)


def _ruckig_blend(robot, plan):
    """Each 3rd-order blend's duration against Ruckig's between its end states."""
    checked = 0
    for st in plan.steps:
        if st.blend_start is None:
            continue
        expected = _ruckig_duration(robot, plan.state(st.blend_start)[:3],
                                    plan.state(st.blend_end)[:3])
        assert st.blend_end - st.blend_start == pytest.approx(expected, rel=1e-9)
        checked += 1
    return checked


@pytest.mark.parametrize("name,seed,n", [("ur5", 1, 4), ("panda", 2, 5), ("ur5", 3, 3)])
def test_random_programs_3rd_order(name, seed, n):
    robot = bundled(name)
    rng = np.random.default_rng(seed)
    steps, prog = _random_program(robot, rng, n)
    plan = plan_sequence(robot, steps, robot.home, order=3, collisions="ignore")
    _check_program(robot, plan, prog)
    assert _ruckig_blend(robot, plan) >= 1
    assert plan.duration < plan.stop_and_go_duration  # a blend saves time


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(10, 30))
def test_random_programs_sweep(seed):
    robot = bundled("ur5" if seed % 2 else "panda")
    rng = np.random.default_rng(seed)
    order = 3 if seed % 3 else 4
    steps, prog = _random_program(robot, rng, int(rng.integers(3, 11)), order=order)
    plan = plan_sequence(robot, steps, robot.home, order=order, collisions="ignore")
    _check_program(robot, plan, prog)
    if order == 3:
        _ruckig_blend(robot, plan)


def test_program_4th_order_is_c3_on_its_paths():
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.15, 0.0, 0.0))
    g2 = _offset(robot, q0, (0.15, 0.15, 0.0))
    p1 = sp.plan_lin(robot, g1, q0, collisions="ignore", **LIN_LIMITS)
    p2 = sp.plan_lin(robot, g2, p1.q_goal, collisions="ignore", **LIN_LIMITS)
    q3 = robot.clip(p2.q_goal + np.array([-0.3, 0.2, -0.2, 0.1, 0.2, -0.3]))
    p3 = sp.plan_ptp(robot, q3, p2.q_goal, collisions="ignore")
    steps = [lin(g1, blend=0.05, **LIN_LIMITS), lin(g2, blend=0.05, **LIN_LIMITS), ptp(q3)]
    prog = [("lin", p1, _pos(robot, q0), _pos(robot, p1.q_goal), None),
            ("lin", p2, _pos(robot, p1.q_goal), _pos(robot, p2.q_goal), None),
            ("ptp", p3, _pos(robot, p2.q_goal), _pos(robot, q3), None)]
    plan = plan_sequence(robot, steps, q0, collisions="ignore")
    assert plan.order == 4
    _check_program(robot, plan, prog)
    assert plan.steps[0].blend_used == 0.05
    assert plan.duration < plan.stop_and_go_duration
    # a kept blend through the via point at rest says so (review item 1)
    for st, vt in zip(plan.steps, plan.via_times, strict=False):
        if st.blend_used > 0:
            at_rest = float(np.max(np.abs(plan.state(vt)[1]))) == 0.0
            assert at_rest == ("via point at rest" in st.note), (st.note, vt)
    report = plan.check
    assert report.ok, report.problems
    assert report.jerk_continuous


def test_zero_blends_are_the_steps_one_by_one():
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.1, 0.05, 0.0))
    p1 = sp.plan_lin(robot, g1, q0, collisions="ignore", **LIN_LIMITS)
    q2 = robot.clip(p1.q_goal + 0.3)
    p2 = sp.plan_ptp(robot, q2, p1.q_goal, collisions="ignore")
    plan = plan_sequence(robot, [lin(g1, **LIN_LIMITS), ptp(q2)], q0, collisions="ignore")
    assert plan.duration == pytest.approx(p1.duration + p2.duration, rel=1e-12, abs=0)
    assert plan.stop_and_go_duration == pytest.approx(plan.duration, rel=1e-12)
    assert plan.via_times[0] == pytest.approx(p1.duration, rel=1e-12)
    t = np.linspace(0.0, plan.duration, 301)
    q = plan.evaluate(t)[0]
    first = t <= p1.duration
    np.testing.assert_allclose(q[first], p1.evaluate(t[first])[0], atol=1e-12)
    np.testing.assert_allclose(q[~first], p2.evaluate(t[~first] - p1.duration)[0], atol=1e-12)
    assert [s.blend_start for s in plan.steps] == [None, None]


def test_radius_above_half_a_step_is_shrunk_or_refused():
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.1, 0.0, 0.0))
    g2 = _offset(robot, q0, (0.1, 0.3, 0.0))
    steps = [lin(g1, blend=0.2, **LIN_LIMITS), lin(g2, **LIN_LIMITS)]
    plan = plan_sequence(robot, steps, q0, order=3, collisions="ignore")
    st = plan.steps[0]
    assert st.blend_asked == 0.2
    assert st.blend_used == pytest.approx(0.05, rel=1e-9)  # half of the 0.1 m step
    assert "half of the shorter neighbouring step" in st.note
    with pytest.raises(InvalidInputError, match=r"steps\[0\]\.blend"):
        plan_sequence(robot, steps, q0, order=3, collisions="ignore", strict=True)


def test_last_step_ends_at_rest():
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.1, 0.0, 0.0))
    plan = plan_sequence(robot, [lin(g1, blend=0.05, **LIN_LIMITS)], q0, order=3,
                         collisions="ignore")
    assert plan.steps[-1].blend_used == 0.0 and "ends at rest" in plan.steps[-1].note
    q, v, a, j = plan.state(plan.duration)
    assert np.all(v == 0.0) and np.all(a == 0.0)
    with pytest.raises(InvalidInputError, match="last step"):
        plan_sequence(robot, [lin(g1, blend=0.05, **LIN_LIMITS)], q0, order=3,
                      collisions="ignore", strict=True)


def test_a_blend_not_proven_free_shrinks_towards_a_stop():
    robot = bundled("panda")
    q0 = robot.home
    p0 = _pos(robot, q0)
    g1 = _offset(robot, q0, (0.2, 0.0, 0.0))
    g2 = _offset(robot, q0, (0.2, 0.2, 0.0))
    # an obstacle in the corner the blend would cut, clear of both lines and the TCP stop
    scene = sp.Scene()
    corner = p0 + np.array([0.2 - 0.035, 0.035, 0.0])
    scene.add_sphere("post", 0.012, (corner, (0.0, 0.0, 0.0)))
    steps = [lin(g1, blend=0.09, **LIN_LIMITS), lin(g2, **LIN_LIMITS)]
    free = plan_sequence(robot, steps, q0, order=3)
    with_scene = plan_sequence(robot, steps, q0, order=3, scene=scene)
    assert free.steps[0].blend_used == 0.09
    st = with_scene.steps[0]
    assert st.blend_used < 0.09 and "collisions" in st.note
    assert with_scene.check.collision_free is True


def test_steps_and_arguments_are_validated():
    with pytest.raises(InvalidInputError, match="blend"):
        ptp([0.0] * 6, blend=-0.1)
    with pytest.raises(InvalidInputError, match="blend"):
        ptp([0.0] * 6, blend=float("nan"))
    with pytest.raises(InvalidInputError, match="scene"):
        ptp([0.0] * 6, scene=None)
    with pytest.raises(InvalidInputError, match="via"):
        circ(np.eye(4))
    with pytest.raises(InvalidInputError, match="an option of plan_ptp"):
        ptp([0.0] * 6, speed=2.0)
    with pytest.raises(InvalidInputError, match="tcp_velocity"):
        lin(np.eye(4), tcp_acceleration=1.0, tcp_jerk=10.0)
    robot = bundled("ur5")
    with pytest.raises(InvalidInputError, match="steps"):
        plan_sequence(robot, [], robot.home)
    with pytest.raises(InvalidInputError, match=r"steps\[1\]"):
        plan_sequence(robot, [ptp(robot.home), "home"], robot.home)
    with pytest.raises(InvalidInputError, match="order"):
        plan_sequence(robot, [ptp(robot.home)], robot.home, order=5)


def test_plan_is_a_motion_plan_for_the_consumers(tmp_path):
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.1, 0.0, 0.0))
    q2 = robot.clip(q0 + 0.2)
    plan = sp.plan_sequence(robot, [sp.lin(g1, blend=0.03, **LIN_LIMITS), sp.ptp(q2)], q0,
                            order=3, collisions="ignore")
    assert sp.motion.base.is_motion_plan(plan)
    from scurve_ptp import export
    out = tmp_path / "seq.csv"
    export.write(plan, out, dt=0.01)
    assert out.read_text().count("\n") > 10
    assert plan.label.startswith("Program of 2 steps (LIN, PTP)")
    assert 0.0 < plan.cycle_time_saving < 1.0


# ------------------------------------------------------------------------------------------
# Joint-space waypoints
# ------------------------------------------------------------------------------------------
def test_joint_waypoints_with_limits():
    lim = Limits(np.full(3, 2.0), np.full(3, 8.0), np.full(3, 80.0), np.full(3, 2000.0))
    wps = np.array([[0.0, 0.0, 0.0], [1.0, 0.2, -0.3], [1.2, 1.0, 0.0], [0.0, 1.0, 0.5]])
    for order in (3, 4):
        m = blend_joint_waypoints(lim, wps, 0.2, order=order)
        assert isinstance(m, BlendedMotion)
        stop = blend_joint_waypoints(lim, wps, 0.0, order=order)
        assert m.duration < stop.duration
        t = np.linspace(0.0, m.duration, 2001)
        q, v, a, j, s = m.evaluate(t)
        np.testing.assert_allclose(q[0], wps[0], atol=1e-12)
        np.testing.assert_allclose(q[-1], wps[-1], atol=1e-12)
        for x, lm in zip((v, a, j), lim[:3], strict=True):
            assert np.all(np.abs(x) <= lm * (1 + 1e-9))
        # every sample is on a straight segment or within 0.2 of an inner waypoint
        for qk in q:
            d_seg = min(_line_distance(qk, wps[i], wps[i + 1]) for i in range(3))
            d_via = min(np.linalg.norm(qk - wps[i]) for i in (1, 2))
            assert d_seg <= 1e-9 or d_via <= 0.2 * (1 + 1e-9)


def test_joint_waypoints_with_a_robot_is_a_plan():
    robot = bundled("panda")
    rng = np.random.default_rng(4)
    wps = [robot.home]
    for _ in range(3):
        wps.append(robot.clip(wps[-1] + rng.uniform(-0.4, 0.4, robot.nv)))
    plan = blend_joint_waypoints(robot, wps, [0.0, 0.1, 0.1, 0.0], order=3)
    assert isinstance(plan, SequencePlan)
    assert plan.duration < plan.stop_and_go_duration
    assert [s.blend_used for s in plan.steps] == [0.1, 0.1, 0.0]
    assert plan.check.ok, plan.check.problems
    with pytest.raises(InvalidInputError, match="blends"):
        blend_joint_waypoints(robot, wps, [0.1, 0.1, 0.1])
    with pytest.raises(InvalidInputError, match="robot_or_limits"):
        blend_joint_waypoints("panda", wps, 0.1)


# ------------------------------------------------------------------------------------------
# Re-planning from a moving state
# ------------------------------------------------------------------------------------------
def test_program_replanned_from_a_moving_state():
    robot = bundled("ur5")
    q0 = robot.home
    q1 = robot.clip(q0 + np.array([0.5, -0.3, 0.4, 0.2, -0.3, 0.5]))
    g2 = _offset(robot, q1, (0.1, 0.05, -0.05))
    first = plan_sequence(robot, [ptp(q1), lin(g2, **LIN_LIMITS)], q0, order=3,
                          collisions="ignore")
    t_cut = 0.4 * first.steps[0].end
    state = first.state(t_cut)
    assert np.any(np.abs(state[1]) > 0.1)  # moving
    q2 = robot.clip(q1 - 0.3)
    again = plan_sequence(robot, [ptp(q2), lin(g2, **LIN_LIMITS)], state, order=3,
                          collisions="ignore")
    for x, y in zip(again.state(0.0)[:3], state[:3], strict=True):  # (3rd order: C2)
        np.testing.assert_allclose(x, y, atol=1e-12)
    # the first step is Ruckig's minimum from the state to q2 at rest
    assert again.steps[0].end == pytest.approx(_ruckig_to_rest(robot, state, q2), rel=1e-9)
    assert again.check.ok, again.check.problems
    np.testing.assert_allclose(again.q_goal, first.q_goal, atol=1e-9)
    with pytest.raises(InvalidInputError, match="PTP first step"):
        plan_sequence(robot, [lin(g2, **LIN_LIMITS)], state, order=3, collisions="ignore")


def test_moving_start_4th_order_is_c3_at_the_start():
    robot = bundled("panda")
    q0 = robot.home
    q1 = robot.clip(q0 + 0.3)
    first = plan_sequence(robot, [ptp(q1)], q0, collisions="ignore")
    state = first.state(0.3 * first.duration)
    q2 = robot.clip(q1 + 0.2)
    again = plan_sequence(robot, [ptp(q2, blend=0.05), ptp(q0)], state, collisions="ignore")
    for x, y in zip(again.state(0.0), state, strict=True):
        np.testing.assert_allclose(x, y, atol=1e-12)
    assert again.check.ok, again.check.problems
    assert again.duration <= again.stop_and_go_duration * (1 + 1e-12)


def test_check_measures_the_distance_from_the_programmed_path():
    robot = bundled("ur5")
    q0 = robot.home
    g1 = _offset(robot, q0, (0.12, 0.0, 0.0))
    g2 = _offset(robot, q0, (0.12, 0.12, 0.0))
    plan = plan_sequence(robot, [lin(g1, blend=0.03, **LIN_LIMITS), lin(g2, **LIN_LIMITS)],
                         q0, order=3, collisions="ignore")
    pts = np.array([_pos(robot, q) for q in plan.evaluate(np.linspace(0, plan.duration, 500))[0]])
    d = plan.path.distance(pts)
    assert np.max(d) <= 0.03 * (1 + 1e-9)  # off the lines only inside the sphere
    assert np.max(d) > 1e-3  # the corner is cut
    dev = getattr(plan.check, "max_path_deviation", None)  # (the check's path option)
    if dev is not None:
        assert dev == pytest.approx(float(np.max(plan.path.distance(
            np.array([_pos(robot, q) for q in plan.sample(plan.check.dt).q])))), rel=1e-9)


def _ruckig_to_rest(robot, state, q_goal):
    zero = np.zeros(robot.nv)
    return _ruckig_duration(robot, state[:3], (q_goal, zero, zero))


@pytest.mark.parametrize("order", [3, 4])
def test_plan_ptp_from_a_moving_state(order):
    robot = bundled("ur5")
    q0 = robot.home
    q1 = robot.clip(q0 + np.array([0.5, -0.3, 0.4, 0.2, -0.3, 0.5]))
    running = sp.plan_ptp(robot, q1, q0, order=order, collisions="ignore")
    state = running.state(0.4 * running.duration)
    q2 = robot.clip(q1 - 0.3)
    plan = sp.plan_ptp(robot, q2, state, order=order)  # swept check from the moving state
    n_cont = 3 if order == 3 else 4  # (3rd order: the jerk may step at the start)
    for x, y in zip(plan.state(0.0)[:n_cont], state[:n_cont], strict=True):
        np.testing.assert_allclose(x, y, atol=1e-12)
    np.testing.assert_allclose(plan.q_goal, q2, atol=1e-12)
    assert plan.moving_start and not plan.joints_monotone
    assert plan.check.ok, plan.check.problems
    if order == 3:
        assert plan.duration == pytest.approx(_ruckig_to_rest(robot, state, q2), rel=1e-9)
    pose_goal = sp.plan_ptp(robot, robot.fk(q2), state, order=order, collisions="ignore")
    assert pose_goal.duration <= plan.duration * (1 + 1e-9)  # q2 is among its candidates
    with pytest.raises(InvalidInputError, match="tcp_speed_limit"):
        sp.plan_ptp(robot, q2, state, tcp_speed_limit=0.5)
    with pytest.raises(InvalidInputError, match=r"start\.v"):
        sp.plan_ptp(robot, q2, (state[0], state[1][:3], state[2], state[3]))


def test_4th_order_blend_no_shorter_than_its_stop_is_the_exact_stop():
    # review item 1: the via-at-rest middle state gave a "blend" exactly as long as the stop
    # (v = 0 at the via, off the PTP motion for no gain) reported as used
    robot = bundled("ur5")
    down = (math.pi, 0.0, 0.0)
    a = sp.pose((0.40, -0.10, 0.30), rpy=down)
    b = sp.pose((0.40, 0.10, 0.30), rpy=down)
    c = sp.pose((0.30, 0.10, 0.40), rpy=down)
    plan = plan_sequence(robot, [ptp(b, blend=0.05), ptp(c)], a)
    assert plan.order == 4
    st = plan.steps[0]
    assert st.blend_used == 0.0 and "not be shorter than the stop" in st.note
    assert st.note.endswith("an exact stop")
    p1 = sp.plan_ptp(robot, b, start=a)
    p2 = sp.plan_ptp(robot, c, start=p1.q_goal)
    t = np.linspace(0.0, p1.duration, 50)
    assert np.allclose(plan.evaluate(t)[0], p1.evaluate(t)[0], atol=1e-12)
    t2 = np.linspace(0.0, p2.duration, 50)
    assert np.allclose(plan.evaluate(p1.duration + t2)[0], p2.evaluate(t2)[0], atol=1e-9)
    h = robot.home
    wps = [h, h + 0.3, h + np.array([0.6, 0, 0.3, 0, 0, 0]), h]
    jp = blend_joint_waypoints(robot, wps, 0.1)
    assert [s.blend_used for s in jp.steps] == [0.0, 0.0, 0.0]
    assert all(s.blend_start is None for s in jp.steps)
    assert jp.duration == pytest.approx(jp.stop_and_go_duration, rel=1e-12)


def test_program_starts_from_a_state_at_rest():
    # review item 2: a plan's state(t) at rest was passed on whole as a configuration
    robot = bundled("ur5")
    down = (math.pi, 0.0, 0.0)
    a = sp.pose((0.40, -0.10, 0.30), rpy=down)
    b = sp.pose((0.40, 0.10, 0.30), rpy=down)
    p0 = sp.plan_ptp(robot, b, start=a, order=3)
    end = p0.state(p0.duration)
    for steps in ([ptp(a)], [lin(a, **LIN_LIMITS)]):
        plan = plan_sequence(robot, steps, end, order=3)
        one = plan_sequence(robot, steps, end[0], order=3)
        assert np.array_equal(plan.q_start, end[0])
        assert plan.duration == one.duration


@pytest.mark.parametrize("k,make,argument", [
    (1, lambda b, a: ptp([0.4, 0.1, 0.3]), "step[1] (ptp).goal"),
    (0, lambda b, a: ptp(b, sync=3), "step[0] (ptp).sync"),
    (0, lambda b, a: ptp(b, velocity_scaling="fast"), "step[0] (ptp).velocity_scaling"),
    (1, lambda b, a: circ(a, via="x", **LIN_LIMITS), "step[1] (circ).via"),
    (1, lambda b, a: ptp([100.0, 0, 0, 0, 0, 0]), "step[1] (ptp).goal"),
])
def test_a_step_planner_refusal_names_the_step(k, make, argument):
    # review item 6: a planner's InvalidInputError inside a program did not say which step
    robot = bundled("ur5")
    down = (math.pi, 0.0, 0.0)
    a = sp.pose((0.40, -0.10, 0.30), rpy=down)
    b = sp.pose((0.40, 0.10, 0.30), rpy=down)
    steps = [ptp(b), make(b, a)] if k == 1 else [make(b, a)]
    with pytest.raises(InvalidInputError) as exc:
        plan_sequence(robot, steps, a, order=3, collisions="ignore")
    assert exc.value.argument == argument
    assert str(exc.value).startswith(argument)
    with pytest.raises(InvalidInputError) as exc:  # the program's own arguments keep theirs
        plan_sequence(robot, [ptp(b)], a, order=3, clearance=-1.0)
    assert exc.value.argument == "clearance"


def test_blends_beside_a_full_circle_use_its_path_not_its_chord():
    # review item 7: the half-step rule used the start-goal chord (0 for a full circle):
    # the blends shrank to 9.4e-17 m, then 5 pointless halvings filled the note
    robot = bundled("ur5")
    down = (math.pi, 0.0, 0.0)
    a = sp.pose((0.40, -0.10, 0.30), rpy=down)
    d = sp.pose((0.40, -0.10, 0.45), rpy=down)
    tcp = dict(tcp_velocity=0.25, tcp_acceleration=1.0, tcp_jerk=10.0)
    centre = np.array([0.4, 0.0, 0.3])
    steps = [lin(a, blend=0.05, **tcp),
             circ(a, center=tuple(centre), normal=(0, 0, 1), turns=1, blend=0.05, **tcp),
             lin(d, **tcp)]
    plan = plan_sequence(robot, steps, d, order=3, collisions="ignore")
    assert [s.blend_used for s in plan.steps] == [0.05, 0.05, 0.0]
    assert [s.note for s in plan.steps] == ["", "", ""]
    assert plan.duration < plan.stop_and_go_duration
    assert plan.check.ok, plan.check.problems
    # on the circle (our geometry: 0.1 m about the centre in z = 0.3) wherever the TCP is
    # outside both spheres during the circle step
    s = plan.steps[1]
    t = np.linspace(s.start, s.end, 400)
    p = np.array([fk_direct(robot, q).translation for q in plan.evaluate(t)[0]])
    out = np.linalg.norm(p - a.translation, axis=1) > 0.05 * (1 + 1e-6)
    assert out.sum() > 200
    assert np.allclose(np.linalg.norm(p[out] - centre, axis=1), 0.1, atol=1e-6)
    assert np.allclose(p[out, 2], 0.3, atol=1e-6)
    # a radius below the tolerance is an exact stop at once, not halved five times
    tiny = plan_sequence(robot, [lin(a, blend=1e-12, **tcp), lin(d, **tcp)], d, order=3,
                         collisions="ignore")
    assert tiny.steps[0].blend_used == 0.0
    assert tiny.steps[0].note == "below 1e-09 m: an exact stop"
