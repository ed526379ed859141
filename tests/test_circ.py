"""CIRC motion (``scurve_ptp.plan_circ``): the TCP on the arc, checked by Pinocchio FK against
the circle written here (centre, normal, radius and angle drawn by the test, not by the path
code).

Tolerances:

* FK position on the circle (radius and height off the plane): 1e-6 m, and within the arc's
  angular range; orientation against the mode's (slerp at the FK point's angle / the start's
  turned about the normal by that angle / the start's): 1e-6 rad.
* TCP path speed |ṗ| (FK velocity) ≤ tcp_velocity (1 + 1e-9); the tangential and the
  centripetal parts of the FK classical acceleration ≤ tcp_acceleration (1 + 1e-9); angular
  speed ≤ rot_velocity (1 + 1e-9); the arc-length jerk ``rφ u⃛`` ≤ tcp_jerk (1 + 1e-9).
* Joint peaks ≤ limits (1 + 1e-9) (the check report, whose peaks include dense samples), and
  the joint velocity by central differences of evaluated configurations (δ = 1e-4 s) within
  its limit plus the difference's own error ``δ²/6 · peak|jerk| + 2 ε_q/δ``.
* Duration: ``plan_axis(0, 1, ...)`` under the limits per unit u computed here
  (``min(tcp_k / (rφ), rot_k / Θ)``, the speed also ``≤ √(a r) / (rφ)``), to 1e-12; equal to
  the plan's when no joint limit binds (λ = 1).

The default run plans 4 arcs per robot and mode (via, centre, centre with normal);
``SCURVE_PTP_SLOW=1`` runs 200 per robot (mixed modes).
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import bundled, fk_direct, kinova, random_q, tcp_states

from scurve_ptp import CircPlan, InvalidInputError, PathError, plan_axis, plan_circ

LIMITS = {"tcp_velocity": 0.5, "tcp_acceleration": 2.0, "tcp_jerk": 20.0, "tcp_snap": 400.0,
          "collisions": "ignore"}
ROBOTS = {"ur5": lambda: bundled("ur5"), "panda": lambda: bundled("panda"), "kinova": kinova}
MODES = ("interpolate", "tangent", "fixed")
DELTA = 1e-4
EPS_Q = 1e-12


class Arc:
    """The circle of a test arc: centre, unit normal, e1 (towards the start), radius, angle,
    the start rotation and the orientation mode."""

    def __init__(self, c, n, e1, r, phi, R0, mode, R1):
        self.c, self.n, self.e1, self.r, self.phi, self.R0, self.mode, self.R1 = (
            c, n, e1, r, phi, R0, mode, R1)
        self.e2 = np.cross(n, e1)

    def point(self, th: float) -> np.ndarray:
        return self.c + self.r * (math.cos(th) * self.e1 + math.sin(th) * self.e2)

    def rotation(self, th: float) -> np.ndarray:
        if self.mode == "fixed":
            return self.R0
        if self.mode == "tangent":
            return pin.exp3(self.n * th) @ self.R0
        w = pin.log3(self.R0.T @ self.R1)
        return self.R0 @ pin.exp3(w * (th / self.phi))

    def errors(self, oM: pin.SE3) -> tuple[float, float, float]:
        """(distance from the circle [m], orientation error [rad], angle θ of the point)."""
        rel = np.asarray(oM.translation) - self.c
        h = float(rel @ self.n)
        x, y = float(rel @ self.e1), float(rel @ self.e2)
        th = math.atan2(y, x) % (2 * math.pi)
        if th > self.phi + 0.5 * (2 * math.pi - self.phi):  # just before the start
            th -= 2 * math.pi
        dist = math.hypot(h, math.hypot(x, y) - self.r)
        assert -1e-6 / self.r <= th <= self.phi + 1e-6 / self.r, (th, self.phi)
        th = min(max(th, 0.0), self.phi)
        ang = float(np.linalg.norm(pin.log3(self.rotation(th).T @ oM.rotation)))
        return dist, ang, th


def _unit(v):
    return v / np.linalg.norm(v)


def _draw(robot, rng, kind: str, mode: str):
    """A random arc from a random configuration: (q0, goal pose, plan_circ keywords, Arc)."""
    while True:
        q0 = random_q(robot, rng, margin=0.3)
        data = robot.model.createData()
        J = pin.computeFrameJacobian(robot.model, data, q0, robot.model.getFrameId(
            robot.ee_frame), pin.LOCAL_WORLD_ALIGNED)
        if np.linalg.svd(J, compute_uv=False)[5] > 0.03:
            break
    oM0 = fk_direct(robot, q0)
    n = _unit(rng.normal(size=3))
    e1 = _unit(np.cross(n, rng.normal(size=3)))
    r = float(np.exp(rng.uniform(math.log(0.02), math.log(0.4))))
    top = 175.0 if kind == "center" else 350.0  # centre without normal: the shorter arc
    phi = math.radians(rng.uniform(10.0, top))
    c = oM0.translation - r * e1
    R0 = np.asarray(oM0.rotation)
    R1 = {"fixed": R0, "tangent": pin.exp3(n * phi) @ R0,
          "interpolate": R0 @ pin.exp3(rng.normal(size=3) * 0.2)}[mode]
    arc = Arc(c, n, e1, r, phi, R0, mode, R1)
    goal = pin.SE3(R1, arc.point(phi))
    if kind == "via":
        kw = {"via": arc.point(phi * rng.uniform(0.2, 0.8))}
    elif kind == "center":
        kw = {"center": c}
    else:
        kw = {"center": c, "normal": n * rng.uniform(0.5, 2.0)}
    return q0, goal, {**kw, "orientation": mode}, arc


def _random_arcs(robot, n: int, seed: int, kinds=("via", "center", "normal")):
    rng = np.random.default_rng(seed)
    out, refused = [], 0
    while len(out) < n:
        kind = kinds[len(out) % len(kinds)]
        mode = MODES[(len(out) // len(kinds)) % len(MODES)]
        q0, goal, kw, arc = _draw(robot, rng, kind, mode)
        try:
            out.append((plan_circ(robot, goal, q0, **kw, **LIMITS), arc))
        except PathError:
            refused += 1  # out of reach, a singularity or a joint limit on the way
        assert refused <= 30 * n + 30, f"{refused} arcs refused for {len(out)} planned"
    return out


def _cartesian_duration(plan: CircPlan, arc: Arc) -> float:
    L = arc.r * arc.phi
    th = {"fixed": 0.0, "tangent": arc.phi,
          "interpolate": float(np.linalg.norm(pin.log3(arc.R0.T @ arc.R1)))}[arc.mode]
    lims = [min([x / L] + ([y / th] if th > 1e-12 else []))
            for x, y in zip(plan.tcp_limits, plan.rot_limits, strict=True)]
    lims[0] = min(lims[0], math.sqrt(plan.tcp_limits[1] * arc.r) / L)
    return plan_axis(0.0, 1.0, *lims[:3], lims[3] if plan.order == 4 else None).duration


def _check_arc(plan: CircPlan, arc: Arc, rng, n_samples: int = 300) -> None:
    robot = plan.robot
    T = plan.duration
    t = np.concatenate([np.linspace(0.0, T, n_samples), rng.uniform(0.0, T, 40)])
    q, v, a, j, s = plan.evaluate(t)
    ths = []
    for qi in q:
        dist, ang, th = arc.errors(fk_direct(robot, qi))
        assert dist <= 1e-6 and ang <= 1e-6, (dist, ang)
        ths.append(th)
    assert np.all(np.diff(ths[:n_samples]) >= -1e-9), "the TCP goes back along the arc"
    assert ths[0] == pytest.approx(0.0, abs=1e-9) and ths[n_samples - 1] == pytest.approx(
        arc.phi, abs=1e-9)
    _, lin, angv = tcp_states(robot, q, v)
    speed = np.linalg.norm(lin, axis=1)
    tv, ta, tj = plan.tcp_limits[:3]
    assert np.max(speed) <= tv * (1 + 1e-9)
    assert np.max(np.linalg.norm(angv, axis=1)) <= plan.rot_limits[0] * (1 + 1e-9)
    model, data = robot.model, robot.model.createData()
    fid = model.getFrameId(robot.ee_frame)
    for k in range(0, len(t), 3):
        pin.forwardKinematics(model, data, q[k], v[k], a[k])
        acc = np.asarray(pin.getFrameClassicalAcceleration(model, data, fid,
                                                           pin.LOCAL_WORLD_ALIGNED).linear)
        if speed[k] > 1e-9:
            tang = lin[k] / speed[k]
            a_t = float(acc @ tang)
            a_n = float(np.linalg.norm(acc - a_t * tang))
            assert abs(a_t) <= ta * (1 + 1e-9) + 1e-9
            assert a_n <= ta * (1 + 1e-9) + 1e-9
            assert a_n == pytest.approx(speed[k] ** 2 / arc.r, rel=1e-5, abs=1e-9)
    uddd = plan.path_parameter(t)[3]
    assert arc.r * arc.phi * np.max(np.abs(uddd)) <= tj * (1 + 1e-9)
    # joint limits: the report's peaks (dense, refined) and central differences
    assert plan.check.ok, plan.check.problems
    assert np.max(plan.check.peak_fraction[:, :plan.order]) <= 1.0 + 1e-9
    assert plan.check.max_path_deviation <= 1e-6
    vl = np.asarray(plan.limits.v)
    tc = np.clip(t[:n_samples:3], DELTA, T - DELTA)
    qm, qp = (robot.difference(plan.q_start, plan.evaluate(tc + k * DELTA)[0]) for k in (-1, 1))
    v_fd = (qp - qm) / (2 * DELTA)
    tol_v = DELTA**2 / 6 * np.max(np.abs(j), axis=0) + 2 * EPS_Q / DELTA
    assert np.all(np.abs(v_fd) <= vl * (1 + 1e-6) + tol_v)
    # duration: the Cartesian one; λ = 1 when no joint limit binds
    assert plan.cartesian_duration == pytest.approx(_cartesian_duration(plan, arc), rel=1e-12)
    assert plan.duration == pytest.approx(plan.time_scale * plan.cartesian_duration, rel=1e-12)
    frac = np.max(plan.peaks[:, :plan.order] / np.stack(plan.limits, axis=1)[:, :plan.order])
    if plan.time_scale == 1.0:
        assert frac <= 1.0 + 1e-9
    else:
        assert 1.0 - 1e-6 <= frac <= 1.0 + 1e-9


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_arcs_on_the_circle_within_limits(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(5)
    for plan, arc in _random_arcs(robot, 9, seed=sum(map(ord, name))):
        _check_arc(plan, arc, rng)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_arcs_sweep(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(6)
    for plan, arc in _random_arcs(robot, 200, seed=2000 + sum(map(ord, name))):
        _check_arc(plan, arc, rng, n_samples=150)


def _ur5_arc(r: float = 0.1, deg: float = 90.0):
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = fk_direct(robot, q0)
    n = np.array([0.0, 0.0, 1.0])
    e1 = np.array([1.0, 0.0, 0.0])
    c = oM0.translation - r * e1
    arc = Arc(c, n, e1, r, math.radians(deg), np.asarray(oM0.rotation), "fixed",
              np.asarray(oM0.rotation))
    return robot, q0, oM0, arc


def test_full_circle_with_center_normal_and_one_turn():
    robot, q0, oM0, arc = _ur5_arc(0.05, 360.0)
    plan = plan_circ(robot, oM0, q0, center=arc.c, normal=arc.n, turns=1,
                     orientation="fixed", **LIMITS)
    assert plan.arc_angle == pytest.approx(2 * math.pi)
    t = np.linspace(0.0, plan.duration, 200)
    pts = np.array([fk_direct(robot, qi).translation for qi in plan.evaluate(t)[0]])
    rel = pts - arc.c
    assert np.max(np.abs(np.linalg.norm(rel[:, :2], axis=1) - 0.05)) <= 1e-6
    th = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    assert th[-1] - th[0] == pytest.approx(2 * math.pi, abs=1e-6)


def test_normal_picks_the_direction_and_the_longer_arc():
    robot, q0, oM0, arc = _ur5_arc(0.08, 90.0)
    goal = pin.SE3(oM0.rotation, arc.point(arc.phi))
    short = plan_circ(robot, goal, q0, center=arc.c, orientation="fixed", **LIMITS)
    long = plan_circ(robot, goal, q0, center=arc.c, normal=-arc.n, orientation="fixed",
                     **LIMITS)
    assert short.arc_angle == pytest.approx(math.pi / 2)
    assert long.arc_angle == pytest.approx(1.5 * math.pi)
    mid = fk_direct(robot, long.evaluate([0.5 * long.duration])[0][0]).translation
    # the long way round passes the point opposite the short arc's middle
    np.testing.assert_allclose(mid, arc.point(arc.phi / 2 + math.pi), atol=1e-6)


def test_tight_arc_is_slowed_by_the_centripetal_cap():
    """Two full turns of r = 2 cm: the speed cruises at √(a r) / λ, far below tcp_velocity."""
    robot, q0, oM0, arc = _ur5_arc(0.02, 720.0)
    lim = {**LIMITS, "tcp_velocity": 1.0, "tcp_acceleration": 2.0, "tcp_jerk": 100.0,
           "tcp_snap": 1e4}
    plan = plan_circ(robot, oM0, q0, center=arc.c, normal=arc.n, turns=2,
                     orientation="fixed", **lim)
    cap = math.sqrt(2.0 * 0.02) / plan.time_scale  # v² / r ≤ a
    _, lin, _ = tcp_states(robot, *plan.evaluate(np.linspace(0, plan.duration, 2000))[:2])
    speed = np.linalg.norm(lin, axis=1)
    assert np.max(speed) <= cap * (1 + 1e-9)
    assert np.max(speed) >= cap * (1 - 1e-6)  # cruising at the cap (λ: the joint limits)


def test_report_measures_the_distance_from_the_arc():
    robot, q0, oM0, arc = _ur5_arc(0.1, 90.0)
    goal = pin.SE3(oM0.rotation, arc.point(arc.phi))
    plan = plan_circ(robot, goal, q0, center=arc.c, orientation="fixed", **LIMITS)
    rep = plan.check
    assert rep.ok and rep.max_path_deviation <= 1e-9
    assert rep.max_line_deviation == rep.max_path_deviation
    # from the chord the arc is r (1 - cos(φ/2)) away at its middle
    assert plan.label == "CIRC, 4th order"


def _errors_cases():
    robot, q0, oM0, arc = _ur5_arc(0.1, 90.0)
    p0 = oM0.translation
    goal = pin.SE3(oM0.rotation, arc.point(arc.phi))
    R = oM0.rotation
    return robot, q0, [
        ("via", {"goal": goal, "via": p0 + 0.5 * (goal.translation - p0)}, "collinear"),
        ("goal", {"goal": oM0, "via": arc.point(1.0)}, "full circle"),
        ("via", {"goal": goal}, "neither"),
        ("via", {"goal": goal, "via": arc.point(0.5), "center": arc.c}, "both"),
        ("center", {"goal": pin.SE3(R, arc.c + np.array([0.0, 0.1002, 0.0])), "center": arc.c},
         "radius 0.1002"),
        ("center", {"goal": goal, "center": p0}, "start radius 0 m"),
        ("normal", {"goal": pin.SE3(R, arc.point(math.pi)), "center": arc.c}, "half circle"),
        ("goal", {"goal": oM0, "center": arc.c, "normal": arc.n}, "turns=1"),
        ("turns", {"goal": oM0, "center": arc.c, "turns": 1}, "normal"),
        ("normal", {"goal": goal, "via": arc.point(0.5), "normal": arc.n}, "via"),
        ("goal", {"goal": pin.SE3(R @ pin.exp3(np.array([0.0, 0.0, 0.1])), goal.translation),
                  "center": arc.c, "orientation": "fixed"}, "quat"),
        ("goal", {"goal": goal, "center": arc.c, "orientation": "tangent"}, "turned"),
        ("orientation", {"goal": goal, "center": arc.c, "orientation": "slerp"}, "tangent"),
        ("radius_tolerance", {"goal": goal, "center": arc.c, "radius_tolerance": -1.0}, "0 <"),
        ("via", {"goal": goal, "via": [0.1, float("nan"), 0.2]}, "finite"),
    ]


@pytest.mark.parametrize("k", range(len(_errors_cases()[2])))
def test_typed_errors_name_the_argument_fast(k):
    robot, q0, cases = _errors_cases()
    arg, kw, words = cases[k]
    goal = kw.pop("goal")
    t0 = time.perf_counter()
    with pytest.raises(InvalidInputError) as exc:
        plan_circ(robot, goal, q0, **kw, **LIMITS)
    assert time.perf_counter() - t0 < 0.5
    assert exc.value.argument == arg, str(exc.value)
    assert words in str(exc.value), str(exc.value)


def test_out_of_reach_arc_is_a_path_error_naming_u():
    robot, q0, oM0, arc = _ur5_arc(0.4, 180.0)
    arc.c = oM0.translation + np.array([0.4, 0.0, 0.0])  # swings 0.8 m further out
    goal = pin.SE3(oM0.rotation, oM0.translation + np.array([0.8, 0.0, 0.0]))
    t0 = time.perf_counter()
    with pytest.raises(PathError) as exc:
        plan_circ(robot, goal, q0, center=arc.c, normal=[0.0, 0.0, 1.0],
                  orientation="fixed", **LIMITS)
    assert time.perf_counter() - t0 < 0.5
    assert 0.0 <= exc.value.u <= 1.0 and "CIRC of ur5" in str(exc.value)


def _four_turn_case():
    """UR5 (review item 4): the half circle of r = 0.1 m about (0.4, 0, 0.3) plus 4 turns."""
    robot = bundled("ur5")
    R = pin.rpy.rpyToMatrix(math.pi, 0.0, 0.0)
    start = pin.SE3(R, np.array([0.40, -0.10, 0.30]))
    goal = pin.SE3(R, np.array([0.40, 0.10, 0.30]))
    kw = {"center": (0.4, 0.0, 0.3), "normal": (0.0, 0.0, 1.0), "turns": 4,
          "tcp_velocity": 0.25, "tcp_acceleration": 1.0, "tcp_jerk": 10.0}
    return robot, start, goal, kw


def test_four_turns_are_planned_not_a_singularity():
    """4 turns needed more than the 257 nodes of one series: the node limit grows with the
    turns. FK on the circle written here, and the angle turned 4.5 turns (unwrapped)."""
    robot, start, goal, kw = _four_turn_case()
    plan = plan_circ(robot, goal, start, **kw)
    t = np.linspace(0.0, plan.duration, 3000)
    pts = np.array([fk_direct(robot, qi).translation for qi in plan.evaluate(t)[0]])
    rel = pts - np.array([0.4, 0.0, 0.3])
    assert np.max(np.abs(np.linalg.norm(rel[:, :2], axis=1) - 0.1)) <= 1e-6
    assert np.max(np.abs(rel[:, 2])) <= 1e-6
    th = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    assert np.all(np.diff(th) >= -1e-9)
    assert th[-1] - th[0] == pytest.approx(9.0 * math.pi, abs=1e-6)
    assert plan.check.ok, plan.check.problems


def test_an_arc_beyond_the_node_limit_names_it_and_says_split(monkeypatch):
    """With the arcs' node limit held at 256 the 4 turns fail as before: the error names the
    limit and what to do, not just 'a singularity'."""
    import scurve_ptp.motion.path.arc as arc_mod

    monkeypatch.setattr(arc_mod, "MAX_NODES_ARC", 256)
    robot, start, goal, kw = _four_turn_case()
    with pytest.raises(PathError) as exc:
        plan_circ(robot, goal, start, **kw)
    msg = str(exc.value)
    assert "257 nodes, the node limit of this arc" in msg, msg
    assert "split the arc of 4.5 turns into arcs of fewer turns" in msg, msg


@pytest.mark.parametrize("center, radii", [
    ((0.4, -0.1, 0.3), "start radius 0 m, goal radius 0.2 m"),
    ((0.4, 0.05, 0.3), "start radius 0.15 m, goal radius 0.05 m"),
])
def test_a_refused_center_names_the_value_given_and_the_radii(center, radii):
    robot, start, goal, kw = _four_turn_case()
    kw = {k: kw[k] for k in ("tcp_velocity", "tcp_acceleration", "tcp_jerk")}
    with pytest.raises(InvalidInputError) as exc:
        plan_circ(robot, goal, start, center=center, **kw)
    assert exc.value.argument == "center" and exc.value.value == list(center)
    assert "None" not in str(exc.value) and radii in str(exc.value), str(exc.value)


@pytest.mark.parametrize("arg, value", [("via", (1e300, 0.0, 0.3)),
                                        ("center", (0.4, -1e200, 0.3)),
                                        ("normal", (0.0, 0.0, 1e300))])
def test_a_point_beyond_what_can_be_computed_is_refused_without_a_warning(arg, value):
    robot, start, goal, kw = _four_turn_case()
    kw = {k: kw[k] for k in ("tcp_velocity", "tcp_acceleration", "tcp_jerk")}
    if arg == "normal":
        kw["center"] = (0.4, 0.0, 0.3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the overflow's RuntimeWarning would be an error
        with pytest.raises(InvalidInputError) as exc:
            plan_circ(robot, goal, start, **{arg: value}, **kw)
    i = int(np.argmax(np.abs(value)))
    assert exc.value.argument == arg and exc.value.index == i, str(exc.value)
    assert "overflow" in str(exc.value) and "collinear" not in str(exc.value)


@pytest.mark.parametrize("turns", [10**400, 1304])
def test_more_turns_than_one_series_can_follow_are_refused_typed(turns):
    """A series of at most 4096 nodes needs more than π nodes a turn: above 1303 turns no
    arc can be planned (10**400 overflowed a float)."""
    robot, start, goal, kw = _four_turn_case()
    with pytest.raises(InvalidInputError) as exc:
        plan_circ(robot, goal, start, **{**kw, "turns": turns})
    assert exc.value.argument == "turns" and "at most 1303" in str(exc.value), str(exc.value)
    assert "split the arc" in str(exc.value)
