"""The path machinery with a path written here (``scurve_ptp.motion.path``: follower, series,
stretch, plan_path): a new Path subclass is all a new Cartesian motion needs.

The helix below (radius 5 cm, 3/4 of a turn, 6 cm rise, the tool turning with it) is not one of
the package's paths; its points, written in the test, are the oracle for Pinocchio FK of the
planned configurations (1e-6 m, 1e-6 rad). The series is checked against a polynomial whose
derivatives are written here.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from robots_fixtures import bundled, fk_direct

from scurve_ptp.motion.path import Path, PathPlan, plan_path
from scurve_ptp.motion.path.series import Series

TURNS, RISE, R = 0.75, 0.06, 0.05


class Helix(Path):
    """p(u) = c + R (cos φu e1 + sin φu e2) + RISE u n, R(u) = exp(φu [n]×) R0."""

    kind = "HELIX"
    noun = "helix"

    def __init__(self, oM0: pin.SE3) -> None:
        self.n = np.array([0.0, 0.0, 1.0])
        self.e1 = np.array([1.0, 0.0, 0.0])
        self.e2 = np.cross(self.n, self.e1)
        self.c = np.asarray(oM0.translation) - R * self.e1
        self.R0 = np.asarray(oM0.rotation)
        self.phi = 2 * math.pi * TURNS
        self.length = math.hypot(R * self.phi, RISE)
        self.angle = self.phi
        self.moves = True

    def position(self, u: float) -> np.ndarray:
        th = self.phi * u
        return self.c + R * (math.cos(th) * self.e1 + math.sin(th) * self.e2) + RISE * u * self.n

    def rotation(self, u: float) -> np.ndarray:
        return pin.exp3(self.n * self.phi * u) @ self.R0

    def twist(self, u: float) -> np.ndarray:
        th = self.phi * u
        dp = R * self.phi * (-math.sin(th) * self.e1 + math.cos(th) * self.e2) + RISE * self.n
        return np.concatenate([dp, self.n * self.phi])

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Nearest of 2001 samples, then Newton on (p(u) − x)·p'(u) = 0 (all points at once)."""
        x = np.asarray(points, dtype=float)
        grid = np.linspace(0.0, 1.0, 2001)
        curve = self._at(grid)[0]
        u = grid[np.argmin(np.linalg.norm(x[:, None, :] - curve[None], axis=2), axis=1)]
        for _ in range(6):
            p, d1, d2 = self._at(u)
            r = p - x
            g = np.sum(r * d1, axis=1)
            dg = np.sum(d1 * d1, axis=1) + np.sum(r * d2, axis=1)
            u = np.clip(u - g / dg, 0.0, 1.0)
        return np.linalg.norm(self._at(u)[0] - x, axis=1)

    def _at(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        th = self.phi * np.asarray(u)[:, None]
        ring = np.cos(th) * self.e1 + np.sin(th) * self.e2
        p = self.c + R * ring + RISE * np.asarray(u)[:, None] * self.n
        d1 = R * self.phi * (np.cos(th) * self.e2 - np.sin(th) * self.e1) + RISE * self.n
        return p, d1, -R * self.phi**2 * ring


class HelixPlan(PathPlan):
    pass


def test_a_new_path_is_one_class():
    robot = bundled("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = fk_direct(robot, q0)
    helix = Helix(oM0)
    goal = pin.SE3(helix.rotation(1.0), helix.position(1.0))
    plan = plan_path(HelixPlan, robot, goal, q0, lambda a, b: Helix(a),
                     tcp=(0.2, 1.0, 10.0, None), rot=(None, None, None, None), order=4,
                     velocity_scaling=1.0, max_stretch=100.0, ik_tol=1e-9, ik_max_time=0.05,
                     check_dt=1e-3, seed=0, scene=None, clearance=0.0, collisions="ignore")
    assert plan.label == "HELIX, 4th order"
    t = np.linspace(0.0, plan.duration, 300)
    u = plan.path_parameter(t)[0]
    for ti, ui, qi in zip(t, u, plan.evaluate(t)[0], strict=True):
        oM = fk_direct(robot, qi)
        th = helix.phi * ui  # the helix written here, at the plan's u
        p = helix.c + R * (math.cos(th) * helix.e1 + math.sin(th) * helix.e2) \
            + RISE * ui * helix.n
        assert np.linalg.norm(oM.translation - p) <= 1e-6, ti
        R_u = pin.exp3(helix.n * th) @ helix.R0
        assert np.linalg.norm(pin.log3(R_u.T @ oM.rotation)) <= 1e-6
    rep = plan.check
    assert rep.ok, rep.problems
    assert rep.max_path_deviation <= 1e-6
    # the TCP speed along the helix: |p'| u̇ = L u̇ ≤ 0.2 m/s, and reached
    assert helix.length * np.max(plan.path_parameter(t)[1]) * plan.time_scale == \
        pytest.approx(min(0.2, 5 * 0.2 * helix.length / helix.angle), rel=1e-9)


def test_series_derivatives_and_chain_rule():
    """q'(u) = (1 + 2u + 3u², u³) as a Chebyshev series in x = 2u − 1: the integral and
    the derivatives written here, and the chain rule of the joint derivatives."""
    from numpy.polynomial import chebyshev as cheb

    x = np.linspace(-1.0, 1.0, 9)
    uu = (x + 1.0) / 2.0  # a cubic in u is a cubic in x: the fit is exact
    coef = np.stack([cheb.chebfit(x, 1 + 2 * uu + 3 * uu**2, 3), cheb.chebfit(x, uu**3, 3)],
                    axis=1)
    s = Series(coef)
    u = np.array([0.0, 0.3, 0.8, 1.0])
    d1, d2, d3, d4 = s.path_derivatives(u)
    np.testing.assert_allclose(d1[:, 0], 1 + 2 * u + 3 * u**2, atol=1e-13)
    np.testing.assert_allclose(d2[:, 0], 2 + 6 * u, atol=1e-12)
    np.testing.assert_allclose(d3[:, 1], 6 * u, atol=1e-11)
    np.testing.assert_allclose(d4[:, 1], 6.0, atol=1e-10)
    np.testing.assert_allclose(s.displacement(u)[:, 0], u + u**2 + u**3, atol=1e-13)
    ud, udd, uddd, udddd = 0.7, -0.2, 0.5, 3.0
    v, a, j, sn = s.joint_derivatives(u, *(np.full(4, x) for x in (ud, udd, uddd, udddd)))
    np.testing.assert_allclose(v, d1 * ud, atol=1e-13)
    np.testing.assert_allclose(a, d2 * ud**2 + d1 * udd, atol=1e-12)
    np.testing.assert_allclose(j, d3 * ud**3 + 3 * d2 * ud * udd + d1 * uddd, atol=1e-11)
    np.testing.assert_allclose(
        sn, d4 * ud**4 + 6 * d3 * ud**2 * udd + d2 * (3 * udd**2 + 4 * ud * uddd)
        + d1 * udddd, atol=1e-10)


def test_a_long_series_by_the_dct_and_evaluated_by_blocks():
    """q'(u) = cos(80πu) (40 periods, as an arc of 40 turns): its coefficients at the 2049
    Lobatto points (degree > 256: by the DCT) reproduce it at points between them, and the
    derivative series evaluated over 3000 points (two Vandermonde blocks) is -80π sin(80πu)
    there (the formula written here)."""
    from scurve_ptp.motion.path.series import coefficients, lobatto

    w = 80.0 * math.pi
    m = 2048
    coef = coefficients(np.cos(w * lobatto(m))[:, None])
    assert coef.shape == (m + 1, 1)
    u = np.linspace(0.0, 1.0, 3000)
    d1, d2, _, _ = Series(coef).path_derivatives(u)
    np.testing.assert_allclose(d1[:, 0], np.cos(w * u), atol=1e-12)
    np.testing.assert_allclose(d2[:, 0], -w * np.sin(w * u), atol=1e-8 * w)
