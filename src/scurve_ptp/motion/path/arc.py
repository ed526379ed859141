"""The circular arc (CIRC): :class:`ArcPath`, built by :func:`arc_through` (via a point) or
:func:`arc_about` (about a centre).

With the centre ``c``, the unit normal ``n`` (the arc turns positively about it), the unit
start direction ``e1 = (p0 − c)_⊥ / r0`` in the plane, ``e2 = n × e1`` and the arc angle ``φ``:

.. math::

    p(u) = c + h(u)\\,n + r(u) (\\cos(φu)\\, e_1 + \\sin(φu)\\, e_2),

with ``r(u) = r0 + (r1 − r0) u`` and ``h(u) = h0 + (h1 − h0) u`` the start's and goal's
radii and heights above the plane (equal radii and zero heights through a via point; in
centre mode they may differ by up to ``radius_tolerance``, so that the path ends exactly at
the goal). The orientation, by ``orientation``:

* ``"interpolate"`` — slerp from the start's to the goal's, ``R0 exp(u log(R0ᵀ R1))`` (as
  Pilz CIRC); its angular velocity per unit u is the constant ``R0 log3(R0ᵀ R1)``;
* ``"tangent"`` — constant relative to the path's moving frame (UR mode 1): the start's
  turned about ``n`` with the arc, ``exp(φu [n]×) R0``; the goal's must be the start's turned
  by ``φ`` about ``n``;
* ``"fixed"`` — the start's throughout; the goal's must equal it.

``length`` is ``max_u |p'(u)|`` (``r φ`` for a circle), so the TCP path speed
``|p'| |u̇|`` is at most ``length × |u̇|``; the arc caps ``u̇`` further so that the
centripetal acceleration ``v² / r`` stays within the TCP acceleration
(:func:`centripetal_cap`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from ... import _validate as val
from ...errors import InvalidInputError
from .base import MAX_NODES, ZERO_MOVE, Path

__all__ = ["ORIENTATIONS", "ORIENTATION_TOL", "ArcPath", "arc_about", "arc_through",
           "centripetal_cap"]

ORIENTATIONS = ("interpolate", "tangent", "fixed")
ORIENTATION_TOL = 1e-6  # [rad] a goal orientation of "tangent" / "fixed" must be within
MIN_RADIUS = 1e-6  # [m] a smaller radius is a zero radius
COLLINEAR = 1e-6  # |(v - p0) x (p1 - p0)| below this x |v - p0| |p1 - p0|: collinear
TWO_PI = 2.0 * math.pi
MAX_COORD = 1e150  # [m] a larger coordinate of a point: its squared distances overflow a float
MAX_NODES_ARC = 4096  # the finest series of any arc (the joints turn once per turn: ~75 a turn)
MAX_TURNS = int(MAX_NODES_ARC / math.pi)  # a series needs more than π nodes per period


def _xyz(p: np.ndarray) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g})"


class ArcPath(Path):
    """A circular arc (with the small radius and height blends of centre mode) and an
    orientation mode; see the module docstring.

    Attributes:
        center: Centre ``c`` [m], (3,).
        normal: Unit normal ``n``, (3,): the arc turns positively about it.
        arc_angle: The arc's angle ``φ`` [rad], in (0, 2π·(turns + 1)].
        radius: The start radius ``r0`` [m] (``radius_goal``: the goal's).
        orientation: ``"interpolate"``, ``"tangent"`` or ``"fixed"``.
        max_nodes: The follower's node limit, :data:`~.base.MAX_NODES` a turn (at most
            :data:`MAX_NODES_ARC`).
    """

    kind = "CIRC"
    noun = "arc"

    def __init__(self, oM0: pin.SE3, oM1: pin.SE3, center: np.ndarray, normal: np.ndarray,
                 arc_angle: float, orientation: str = "interpolate") -> None:
        p0 = np.array(oM0.translation, dtype=float)
        p1 = np.array(oM1.translation, dtype=float)
        self.center = np.array(center, dtype=float)
        n = np.array(normal, dtype=float)
        self.normal = n / np.linalg.norm(n)
        self.arc_angle = float(arc_angle)
        self.orientation = orientation
        r0v, r1v = p0 - self.center, p1 - self.center
        self.h0 = float(r0v @ self.normal)
        self.h1 = float(r1v @ self.normal)
        w0 = r0v - self.h0 * self.normal
        w1 = r1v - self.h1 * self.normal
        self.radius = float(np.linalg.norm(w0))
        self.radius_goal = float(np.linalg.norm(w1))
        self.e1 = w0 / self.radius
        self.e2 = np.cross(self.normal, self.e1)
        self.dr = self.radius_goal - self.radius
        self.dh = self.h1 - self.h0
        r_max = max(self.radius, self.radius_goal)
        self.length = math.sqrt(self.dr**2 + self.dh**2 + (r_max * self.arc_angle) ** 2)
        self.R0 = np.array(oM0.rotation, dtype=float)
        if orientation == "interpolate":
            self.w = np.array(pin.log3(self.R0.T @ oM1.rotation), dtype=float)
            self.omega = self.R0 @ self.w
        elif orientation == "tangent":
            self.w = self.R0.T @ (self.normal * self.arc_angle)  # R(u) = R0 exp(u w)
            self.omega = self.normal * self.arc_angle
        else:
            self.w = np.zeros(3)
            self.omega = np.zeros(3)
        self.angle = float(np.linalg.norm(self.omega))
        if self.angle <= ZERO_MOVE:
            self.angle = 0.0
        self.moves = True
        # the joint path repeats about once a turn: the series' node limit grows with the turns
        per_turn = 2 ** max(0, math.ceil(math.log2(max(self.arc_angle / TWO_PI, 1.0))))
        self.max_nodes = min(MAX_NODES * per_turn, MAX_NODES_ARC)
        self.split_hint = (f"split the arc of {self.arc_angle / TWO_PI:.4g} turns into arcs of "
                           "fewer turns (plan_circ with fewer turns, one after another)"
                           if self.arc_angle > TWO_PI else "")

    def _angle_radius_height(self, u: float) -> tuple[float, float, float]:
        return self.arc_angle * u, self.radius + self.dr * u, self.h0 + self.dh * u

    def position(self, u: float) -> np.ndarray:
        th, r, h = self._angle_radius_height(u)
        return self.center + h * self.normal + r * (math.cos(th) * self.e1
                                                    + math.sin(th) * self.e2)

    def rotation(self, u: float) -> np.ndarray:
        return self.R0 @ pin.exp3(u * self.w)

    def twist(self, u: float) -> np.ndarray:
        th, r, _ = self._angle_radius_height(u)
        c, s = math.cos(th), math.sin(th)
        dp = (self.dr * (c * self.e1 + s * self.e2) + self.dh * self.normal
              + r * self.arc_angle * (c * self.e2 - s * self.e1))
        return np.concatenate([dp, self.omega])

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance [m] of each point from the arc: to the arc's point at the point's angle
        about the normal (each turn of a multi-turn arc tried), or to an end."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        rel = pts - self.center
        theta = np.mod(np.arctan2(rel @ self.e2, rel @ self.e1), TWO_PI)
        best = np.minimum(np.linalg.norm(pts - self.position(0.0), axis=1),
                          np.linalg.norm(pts - self.position(1.0), axis=1))
        for k in range(int(self.arc_angle // TWO_PI) + 1):
            th = theta + TWO_PI * k
            inside = th <= self.arc_angle
            u = np.clip(th / self.arc_angle, 0.0, 1.0)
            r = self.radius + self.dr * u
            h = self.h0 + self.dh * u
            on = (self.center + h[:, None] * self.normal
                  + r[:, None] * (np.cos(th)[:, None] * self.e1 + np.sin(th)[:, None] * self.e2))
            d = np.linalg.norm(pts - on, axis=1)
            best = np.where(inside, np.minimum(best, d), best)
        return best


def centripetal_cap(path: Path, tcp: tuple[float, ...]) -> float:
    """The largest ``u̇`` [1/s] whose centripetal acceleration ``v² / r`` stays within
    ``tcp[1]`` (the TCP acceleration limit) at the smaller radius: ``√(a r) / length``."""
    assert isinstance(path, ArcPath)
    r = min(path.radius, path.radius_goal)
    return math.sqrt(tcp[1] * r) / path.length


def orientation_mode(value: Any) -> str:
    """``orientation`` validated: one of :data:`ORIENTATIONS`."""
    if not isinstance(value, str) or value not in ORIENTATIONS:
        raise InvalidInputError("orientation", value, " or ".join(map(repr, ORIENTATIONS)))
    return value


def point(name: str, value: Any) -> np.ndarray:
    """A point or direction (3 finite numbers, each within ±:data:`MAX_COORD`) [m]."""
    p = val.finite_vector(name, value, 3)
    for i, x in enumerate(p.tolist()):
        if abs(x) > MAX_COORD:
            raise InvalidInputError(
                name, x, f"a coordinate within ±{MAX_COORD:g} m", i, what="component",
                detail="beyond it the arc's squared distances overflow a float: no arc can "
                "be computed")
    return p


def _goal_orientation(oM0: pin.SE3, oM1: pin.SE3, path: ArcPath) -> None:
    """In ``"tangent"`` and ``"fixed"`` modes the goal orientation is the mode's: refuse a
    goal whose rotation differs by more than :data:`ORIENTATION_TOL`, naming the right one."""
    if path.orientation == "interpolate":
        return
    R_end = path.rotation(1.0)
    err = float(np.linalg.norm(pin.log3(R_end.T @ oM1.rotation)))
    if err <= ORIENTATION_TOL:
        return
    quat = pin.Quaternion(R_end).coeffs()  # x, y, z, w
    rpy = pin.rpy.matrixToRpy(R_end)
    what = ("the start's orientation" if path.orientation == "fixed" else
            f"the start's orientation turned by the arc angle {math.degrees(path.arc_angle):.6g}°"
            " about the normal")
    raise InvalidInputError(
        "goal", f"a pose {err:.3g} rad from the orientation of orientation="
        f"{path.orientation!r}", f"{what} (within {ORIENTATION_TOL:g} rad)",
        detail="give the goal quat (x, y, z, w) = ("
        + ", ".join(f"{x:.9f}" for x in quat) + ") / rpy = ("
        + ", ".join(f"{x:.9f}" for x in rpy) + ") rad, or orientation='interpolate'")


def arc_through(oM0: pin.SE3, oM1: pin.SE3, via: Any, orientation: str) -> ArcPath:
    """The arc from the start through ``via`` to the goal (any arc short of a full circle).

    Raises:
        InvalidInputError: ``via`` not 3 finite numbers; start, via and goal collinear or
            two of them equal (a goal equal to the start: a full circle is asked for with
            ``center``, ``normal`` and ``turns=1``).
    """
    pv = point("via", via)
    p0 = np.asarray(oM0.translation, dtype=float)
    p1 = np.asarray(oM1.translation, dtype=float)
    a, b = pv - p0, p1 - p0
    na, nb, nab = float(np.linalg.norm(a)), float(np.linalg.norm(b)), float(np.linalg.norm(b - a))
    pts = f"start {_xyz(p0)}, via {_xyz(pv)}, goal {_xyz(p1)} m"
    if nb <= MIN_RADIUS:
        raise InvalidInputError(
            "goal", p1.tolist(), "a goal other than the start for an arc through via",
            detail=f"{pts}: a full circle through a via point is ambiguous; give center, "
            "normal and turns=1 (CLI: --center X Y Z --normal X Y Z --turns 1)")
    if na <= MIN_RADIUS or nab <= MIN_RADIUS:
        raise InvalidInputError("via", pv.tolist(), "a point apart from the start and the goal",
                                detail=f"{pts}")
    w = np.cross(a, b)
    if float(np.linalg.norm(w)) <= COLLINEAR * na * nb:
        raise InvalidInputError(
            "via", pv.tolist(), "a point off the line through the start and the goal",
            detail=f"{pts} are collinear: no circle passes through them (a line is plan_lin)")
    gram = np.array([[a @ a, a @ b], [a @ b, b @ b]])
    alpha, beta = np.linalg.solve(gram, 0.5 * np.array([a @ a, b @ b]))
    c = p0 + alpha * a + beta * b
    n = w / np.linalg.norm(w)
    e1 = (p0 - c) / np.linalg.norm(p0 - c)
    e2 = np.cross(n, e1)
    phi = float(np.mod(math.atan2(float((p1 - c) @ e2), float((p1 - c) @ e1)), TWO_PI))
    path = ArcPath(oM0, oM1, c, n, phi, orientation)
    _goal_orientation(oM0, oM1, path)
    return path


def arc_about(oM0: pin.SE3, oM1: pin.SE3, center: Any, normal: Any, turns: Any,
              orientation: str, radius_tolerance: float) -> ArcPath:
    """The arc about ``center`` from the start to the goal: the shorter one in the plane of
    the centre, start and goal without ``normal``; with ``normal``, the one turning
    positively about it (so a half circle or a longer arc), plus ``turns`` full turns
    (``turns=1`` and the goal at the start: a full circle).

    Raises:
        InvalidInputError: A zero radius; start and goal radii (or heights off the plane,
            with ``normal``) differing by more than ``radius_tolerance``; without ``normal``,
            the goal at the start or opposite it about the centre (no plane); ``turns`` with
            no ``normal`` or above :data:`MAX_TURNS`; a zero arc; a point beyond
            ±:data:`MAX_COORD`.
    """
    c = point("center", center)
    p0 = np.asarray(oM0.translation, dtype=float)
    p1 = np.asarray(oM1.translation, dtype=float)
    if not isinstance(turns, (int, np.integer)) or isinstance(turns, bool) or turns < 0:
        raise InvalidInputError("turns", turns, "a whole number of full turns >= 0")
    if turns > MAX_TURNS:
        raise InvalidInputError(
            "turns", turns, f"at most {MAX_TURNS} full turns in one arc",
            detail=f"its joint path is one series of at most {MAX_NODES_ARC} nodes, more "
            "than π a turn: split the arc (plan_circ with fewer turns, one after another)")
    turns = int(turns)
    pts = f"start {_xyz(p0)}, goal {_xyz(p1)}, center {_xyz(c)} m"
    if normal is None:
        if turns:
            raise InvalidInputError("turns", turns, "0 without normal",
                                    detail="full turns need the plane and the direction: "
                                    "give normal")
        r0v, r1v = p0 - c, p1 - c
        r0, r1 = float(np.linalg.norm(r0v)), float(np.linalg.norm(r1v))
        _radii(c, r0, r1, pts, radius_tolerance)
        w = np.cross(r0v, r1v)
        if float(np.linalg.norm(w)) <= COLLINEAR * r0 * r1:
            same = float(r0v @ r1v) > 0.0
            raise InvalidInputError(
                "normal", None, "a normal vector (X, Y, Z) fixing the arc's plane and direction",
                detail=f"{pts}: the goal is "
                + ("at the start: a zero arc (a full circle: normal and turns=1)" if same else
                   "opposite the start: a half circle in any plane through them")
                + " (CLI: --normal X Y Z)")
        n = w / np.linalg.norm(w)
        phi = float(math.atan2(float(np.linalg.norm(w)), float(r0v @ r1v)))  # (0, π)
    else:
        n = point("normal", normal)
        nn = float(np.linalg.norm(n))
        if nn <= 1e-12:
            raise InvalidInputError("normal", n.tolist(), "a non-zero vector")
        n = n / nn
        h0, h1 = float((p0 - c) @ n), float((p1 - c) @ n)
        for name, h, p in (("start", h0, p0), ("goal", h1, p1)):
            if abs(h) > radius_tolerance:
                raise InvalidInputError(
                    name, p.tolist(), f"a point in the plane through the centre normal to "
                    f"normal (within radius_tolerance = {radius_tolerance:g} m)",
                    detail=f"{pts}, normal {_xyz(n)}: it is {h:.3g} m off the plane")
        w0 = p0 - c - h0 * n
        w1 = p1 - c - h1 * n
        r0, r1 = float(np.linalg.norm(w0)), float(np.linalg.norm(w1))
        _radii(c, r0, r1, pts, radius_tolerance)
        e1 = w0 / r0
        e2 = np.cross(n, e1)
        phi = float(np.mod(math.atan2(float(w1 @ e2), float(w1 @ e1)), TWO_PI))
        if phi * r1 <= MIN_RADIUS or (TWO_PI - phi) * r1 <= MIN_RADIUS:
            phi = 0.0  # the goal at the start
        phi += TWO_PI * turns
        if phi <= 0.0:
            raise InvalidInputError(
                "goal", p1.tolist(), "a goal other than the start, or turns >= 1",
                detail=f"{pts}: a zero arc; turns=1 gives a full circle")
    path = ArcPath(oM0, oM1, c, n, phi, orientation)
    _goal_orientation(oM0, oM1, path)
    return path


def _radii(c: np.ndarray, r0: float, r1: float, pts: str, tol: float) -> None:
    """Refuse ``center`` (the value given) for a zero radius or radii differing by more than
    ``tol``; the message gives both radii."""
    if min(r0, r1) <= MIN_RADIUS:
        which = "start" if r0 <= MIN_RADIUS else "goal"
        raise InvalidInputError(
            "center", c.tolist(), f"a centre apart from the {which} (radius > {MIN_RADIUS:g} m)",
            detail=f"{pts}: start radius {r0:.3g} m, goal radius {r1:.3g} m")
    if abs(r0 - r1) > tol:
        raise InvalidInputError(
            "center", c.tolist(), f"a centre equidistant from start and goal (radii within "
            f"radius_tolerance = {tol:g} m)",
            detail=f"{pts}: start radius {r0:.6g} m, goal radius {r1:.6g} m (differ by "
            f"{abs(r0 - r1):.3g} m)")
