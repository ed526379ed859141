"""The Cartesian path family (``scurve_ptp.motion.path``): LIN over it unchanged, the paths'
geometry against formulas written here.

``tests/data/lin_reference.json`` holds LIN results recorded before LIN moved onto the path
package (commit 237e959, by the planner of that commit: six lines on the UR5, the Panda and
the Kinova, 4th and 3rd order, stretched and not); the plans of today must equal them to
1e-12 (relative to each quantity's largest magnitude).
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import bundled, kinova

from scurve_ptp import plan_lin
from scurve_ptp.motion.path import ArcPath, LinePath

REF = json.loads((pathlib.Path(__file__).parent / "data" / "lin_reference.json").read_text())


def _robot(name: str):
    return kinova() if name == "kinova" else bundled(name)


@pytest.mark.parametrize("case", REF["cases"], ids=lambda c: f"{c['robot']}-{c['order']}")
def test_lin_unchanged(case):
    robot = _robot(case["robot"])
    goal = pin.XYZQUATToSE3(np.array(case["goal"]))
    plan = plan_lin(robot, goal, np.array(case["q_start"]), order=case["order"],
                    **{**REF["limits"], **case["extra"]})
    assert plan.duration == pytest.approx(case["duration"], rel=1e-12, abs=0)
    assert plan.time_scale == pytest.approx(case["time_scale"], rel=1e-12, abs=0)
    np.testing.assert_allclose(plan.q_goal, case["q_goal"], rtol=0, atol=1e-12)
    got = plan.evaluate(np.array(case["t"]))
    for name, x in zip("qvajs", got, strict=True):
        ref = np.array(case[name])
        scale = max(1.0, float(np.max(np.abs(ref))))
        np.testing.assert_allclose(x, ref, rtol=0, atol=1e-12 * scale, err_msg=name)
    peaks = np.where(np.isfinite(plan.peaks), plan.peaks, -1.0)
    np.testing.assert_allclose(peaks, case["peaks"], rtol=1e-12, atol=0)


def test_line_path_geometry():
    oM0 = pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([0.3, 0.1, 0.4]))
    oM1 = pin.SE3(pin.rpy.rpyToMatrix(-0.2, 0.4, 0.1), np.array([0.1, 0.5, 0.2]))
    path = LinePath(oM0, oM1)
    d = oM1.translation - oM0.translation
    assert path.length == pytest.approx(np.linalg.norm(d))
    np.testing.assert_allclose(path.position(0.25), oM0.translation + 0.25 * d)
    assert np.allclose(path.rotation(1.0), oM1.rotation, atol=1e-12)
    pts = np.array([oM0.translation + 0.5 * d + np.array([0.0, 0.0, 0.1]) * 0,
                    oM1.translation + d])
    np.testing.assert_allclose(path.distance(pts), [0.0, np.linalg.norm(d)], atol=1e-12)


def _circle(c, e1, e2, r, th):
    return c + r * (math.cos(th) * e1 + math.sin(th) * e2)


def test_arc_path_geometry_and_twist():
    """Position on the circle written here; the twist's linear part equals the central
    difference of positions, its angular part the difference of rotations."""
    c = np.array([0.4, -0.1, 0.3])
    n = np.array([0.0, 0.6, 0.8])
    e1 = np.array([1.0, 0.0, 0.0])
    e2 = np.cross(n, e1)
    r, phi = 0.15, math.radians(250.0)
    oM0 = pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.2, 0.1), _circle(c, e1, e2, r, 0.0))
    for mode in ("interpolate", "tangent", "fixed"):
        R1 = (pin.exp3(n * phi) @ oM0.rotation if mode == "tangent" else
              oM0.rotation if mode == "fixed" else pin.rpy.rpyToMatrix(0.0, 0.3, 0.5))
        oM1 = pin.SE3(R1, _circle(c, e1, e2, r, phi))
        path = ArcPath(oM0, oM1, c, n, phi, mode)
        assert path.length == pytest.approx(r * phi, rel=1e-12)
        for u in (0.0, 0.3, 0.77, 1.0):
            np.testing.assert_allclose(path.position(u), _circle(c, e1, e2, r, phi * u),
                                       atol=1e-12)
            h = 1e-6
            dp = (path.position(u + h) - path.position(u - h)) / (2 * h)
            xi = path.twist(u)
            np.testing.assert_allclose(xi[:3], dp, atol=1e-8)
            dR = pin.log3(path.rotation(u + h) @ path.rotation(u - h).T) / (2 * h)
            np.testing.assert_allclose(xi[3:], dR, atol=1e-8)
        assert np.allclose(path.rotation(1.0), R1, atol=1e-12)
        inside = _circle(c, e1, e2, r + 0.01, 0.5 * phi)
        outside = _circle(c, e1, e2, r, phi + 0.5 * (2 * math.pi - phi))  # off the arc
        d = path.distance(np.array([inside, outside]))
        ends = min(np.linalg.norm(outside - oM0.translation),
                   np.linalg.norm(outside - oM1.translation))
        np.testing.assert_allclose(d, [0.01, ends], atol=1e-12)
