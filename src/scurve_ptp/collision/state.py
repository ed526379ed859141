"""A robot and its obstacles prepared for queries (:class:`CollisionWorld`), and the state
queries at one configuration: :func:`distance`, :func:`in_collision`, :func:`is_free`.

**World** (:func:`collision_world`): the robot's geometry (:mod:`.geometry`) and a scene's
obstacles (any object with the members of :class:`~.geometry.Obstacles`, e.g.
:class:`scurve_ptp.collision.world.Scene`). Pairs: the active self pairs + every *moving*
robot geometry × every obstacle, minus the scene's allowed contacts. Robot geometry fixed to
the world (the base) is not paired with obstacles — its distance never changes, e.g. a base
standing on a table plane; such pairs are listed in :attr:`CollisionWorld.skipped`. The
robot × obstacle pairs are arrays (no per-pair Python object): a world of 10 000 boxes builds
in well under a second.

**Broad phase** (:meth:`CollisionWorld.near_pairs`): a query first keeps the robot ×
obstacle pairs whose axis-aligned boxes — the robot geometry's at the configuration, grown by
how far it may travel (the swept check's whole-motion travel bound) and by the clearance —
overlap the obstacle's. A pair left out is farther apart than the clearance during the whole
motion (the boxes are apart by more than that along one axis), so distant obstacles cost
nothing.

**Tiers** (:meth:`CollisionWorld.distances`), cheapest first: the convex hull (GJK; a lower
bound of the mesh distance, because the hull contains the mesh); where it is within the
threshold the caller needs — always where the hulls are within the clearance, so contact
and clearance verdicts are the meshes' — the exact mesh (the coal BVH of the same file):
first coal's collide with the threshold as security margin (is the mesh distance above it?),
and only where it is not, the mesh distance itself.
Two mesh surfaces apart can still be nested (a small obstacle inside a link): where the hulls
overlap and the surfaces do not touch, a point of each is tested inside the other
(:func:`point_in_mesh`, ray parity on a watertight mesh; an open mesh counts as its hull) and
a nested pair is in contact (its distance is then reported as 0). A pair with a half-space
(a table plane) is never refined: the distance of a convex hull to a half-space is its mesh's
(the extreme point is a vertex).

Distances are signed: negative is a penetration depth (coal's; for two meshes in contact
coal reports 0).

**Thread safety.** Worlds are immutable once built; they are built per scene version without
any lock held (two threads asking for the same new world may both build it; one is kept).
Each thread has its own Pinocchio scratch data per world (:meth:`CollisionWorld.scratch`).
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import coal
import numpy as np
import pinocchio as pin

from .._validate import as_float
from ..errors import InvalidInputError
from .geometry import (
    DIST_TOL_ABS,
    MeshData,
    Obstacles,
    RobotGeometry,
    geometry_support,
    mesh_data,
    pair_lever_arms,
    robot_geometry,
)

if TYPE_CHECKING:
    from ..robot.model import Robot

__all__ = ["WORLD_CACHE_SIZE", "CollisionWorld", "collision_world", "distance",
           "in_collision", "is_free", "penetration_depth", "point_in_mesh"]

WORLD_CACHE_SIZE = 8
"""Worlds (scene versions) kept per robot."""

HALFSPACE_TOL_ABS = 1e-9
"""[m] Tolerance of a distance to a half-space (closed form in coal, no GJK iteration)."""

_REQ = coal.DistanceRequest()
_DISTANCE_GROW = (0.05, 1.0, math.inf)  # [m] broad-phase margins tried by distance()
_RAY = np.array([0.5773502691896257, 0.5773502691896258, 0.5773502691896258]) + \
    np.array([1e-3, -2e-3, 0.0])  # a fixed direction unlikely to hit an edge exactly
_RAY /= np.linalg.norm(_RAY)


def _se3_matrix(M: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(M.rotation), np.asarray(M.translation)


def point_in_mesh(mesh: MeshData, p: np.ndarray) -> bool:
    """Whether the point ``p`` (mesh frame) is inside the closed mesh (ray-crossing parity,
    Möller–Trumbore); for an open mesh, whether it is inside the mesh's bounding box
    (conservative: an open surface has no inside, so its hull's box stands for it)."""
    tri = mesh.triangles
    if not mesh.closed:
        lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
        return bool(np.all(p >= lo) and np.all(p <= hi))
    v0, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    h = np.cross(_RAY, e2)
    a = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(a) > 1e-15
    f = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    s = p - v0
    u = f * np.einsum("ij,ij->i", s, h)
    qv = np.cross(s, e1)
    v = f * (qv @ _RAY)
    t = f * np.einsum("ij,ij->i", e2, qv)
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    return bool(np.count_nonzero(hit) % 2 == 1)


@dataclass(frozen=True, eq=False)
class CollisionWorld:
    """A robot's geometry and a scene's obstacles prepared for queries (immutable).

    Objects are numbered robot geometries first (``0 … n_robot−1``, as in the robot's
    geometry model), then the obstacles.

    Attributes:
        model: The kinematic model.
        geom_model: The robot's convex geometry (``pin.GeometryModel``; its placements are
            set by :meth:`place`).
        n_robot: Number of robot geometry objects.
        names: Every object's name.
        hulls: Every object's convex (hull) geometry.
        exact: Every object's exact geometry where it differs from its hull (a BVH mesh),
            else ``None``.
        meshes: Every object's :class:`~.geometry.MeshData` (``None``: not a mesh).
        obstacle_placements: The obstacles' world placements (``pin.SE3``).
        pairs: (P, 2) object indices of the checked pairs (self pairs first).
        pair_names: Their ``(name_a, name_b)``.
        self_pair: (P,) True for robot-robot pairs.
        pair_lever: (P, nv) lever arms of the pairs' relative motion [m/rad or m/m].
        refine: (P,) whether the pair has an exact tier above its hulls.
        pair_tol: (P,) [m] the absolute tolerance of the pair's distance: GJK's
            (:data:`~.geometry.DIST_TOL_ABS`), or 1e-9 for a pair with a half-space (closed
            form).
        skipped: ``(robot geometry, obstacle, reason)`` of the robot × obstacle pairs not
            checked: ``"static"`` (robot geometry fixed to the world, apart from the
            obstacle), ``"static_contact"`` (fixed to the world and touching it, e.g. the
            base on the table: permanent, not a motion's collision), ``"allowed"``.
    """

    model: pin.Model
    geom_model: pin.GeometryModel
    n_robot: int
    names: tuple[str, ...]
    hulls: tuple[Any, ...]
    exact: tuple[Any, ...]
    meshes: tuple[MeshData | None, ...]
    obstacle_placements: tuple[pin.SE3, ...]
    pairs: np.ndarray
    pair_names: tuple[tuple[str, str], ...]
    self_pair: np.ndarray
    pair_lever: np.ndarray
    refine: np.ndarray
    skipped: tuple[tuple[str, str, str], ...]
    pair_tol: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    robot_support: tuple[tuple[np.ndarray, float], ...] = field(repr=False, default=())
    obstacle_box: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 2, 3)))
    robot_lever: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 0)))
    local: threading.local = field(default_factory=threading.local, repr=False)
    pair_list: list[list[int]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "pair_list", self.pairs.tolist())  # fast Python indexing

    @property
    def n_pairs(self) -> int:
        """Number of checked pairs."""
        return int(self.pairs.shape[0])

    def new_data(self) -> tuple[pin.Data, pin.GeometryData]:
        """Fresh scratch data (``pin.Data``, ``pin.GeometryData``)."""
        return self.model.createData(), self.geom_model.createData()

    def scratch(self) -> tuple[pin.Data, pin.GeometryData]:
        """The calling thread's scratch data for this world (created on first use)."""
        data = getattr(self.local, "data", None)
        if data is None:
            data = self.new_data()
            self.local.data = data
        return data  # type: ignore[no-any-return]

    def place(self, q: np.ndarray, data: pin.Data, gdata: pin.GeometryData) -> None:
        """Forward kinematics and robot geometry placements at ``q`` (nq)."""
        pin.forwardKinematics(self.model, data, q)
        pin.updateGeometryPlacements(self.model, data, self.geom_model, gdata)

    def placement(self, i: int, gdata: pin.GeometryData) -> pin.SE3:
        """World placement of object ``i`` (robot ones as last set by :meth:`place`)."""
        return gdata.oMg[i] if i < self.n_robot else self.obstacle_placements[i - self.n_robot]

    # -- broad phase -----------------------------------------------------------------------
    def near_pairs(self, gdata: pin.GeometryData, grow: np.ndarray | float = 0.0
                   ) -> np.ndarray:
        """Indices of the pairs to check (module docstring, "Broad phase"): every self pair
        and each robot × obstacle pair whose robot geometry's world box, grown by ``grow``
        [m] (a scalar or one value per robot geometry), overlaps the obstacle's box."""
        n_obs = len(self.obstacle_placements)
        n_self = int(np.count_nonzero(self.self_pair))
        if n_obs == 0 or self.n_pairs == n_self:
            return np.arange(self.n_pairs)
        g = np.broadcast_to(np.asarray(grow, dtype=float), (self.n_robot,))
        lo = np.full((self.n_robot, 3), -np.inf)
        hi = np.full((self.n_robot, 3), np.inf)
        for i, (pts, r) in enumerate(self.robot_support):
            R, t = _se3_matrix(gdata.oMg[i])
            w = pts @ R.T + t
            lo[i] = w.min(axis=0) - r - g[i]
            hi[i] = w.max(axis=0) + r + g[i]
        box = self.obstacle_box  # (n_obs, 2, 3)
        near = np.ones((self.n_robot, n_obs), dtype=bool)
        for ax in range(3):  # robot box i overlaps obstacle box o on every axis
            near &= (lo[:, ax, None] <= box[None, :, 1, ax]) & \
                (box[None, :, 0, ax] <= hi[:, ax, None])
        ra = self.pairs[n_self:, 0]
        ob = self.pairs[n_self:, 1] - self.n_robot
        keep = near[ra, ob]
        return np.concatenate([np.arange(n_self), n_self + np.flatnonzero(keep)])

    # -- distances -------------------------------------------------------------------------
    def pair_distances(self, gdata: pin.GeometryData, which: np.ndarray) -> np.ndarray:
        """Hull distances [m] (negative: penetration) of the pairs ``which`` (indices into
        :attr:`pairs`), at the placements last set by :meth:`place`: lower bounds of the
        exact ones."""
        out = np.empty(len(which))
        hulls, pairs, n_robot = self.hulls, self.pair_list, self.n_robot
        placed, obstacles = list(gdata.oMg), self.obstacle_placements
        res = coal.DistanceResult()
        for n, k in enumerate(which.tolist()):
            a, b = pairs[k]
            res.clear()
            out[n] = coal.distance(hulls[a], placed[a] if a < n_robot else obstacles[a - n_robot],
                                   hulls[b], placed[b] if b < n_robot else obstacles[b - n_robot],
                                   _REQ, res)
        return out

    def exact_distance(self, gdata: pin.GeometryData, k: int, hull: float = -1.0) -> float:
        """The exact distance [m] of pair ``k`` (meshes where the object has one; 0 for a
        pair whose meshes are nested); ``hull``: its hull distance if known (≤ 0 triggers
        the nesting test when the surfaces are apart)."""
        a, b = int(self.pairs[k, 0]), int(self.pairs[k, 1])
        ga = self.exact[a] if self.exact[a] is not None else self.hulls[a]
        gb = self.exact[b] if self.exact[b] is not None else self.hulls[b]
        Ma, Mb = self.placement(a, gdata), self.placement(b, gdata)
        d = float(coal.distance(ga, Ma, gb, Mb, _REQ, coal.DistanceResult()))
        if d > 0.0 and hull <= 0.0 and self._nested(a, b, Ma, Mb):
            return 0.0
        return d

    def exact_bound(self, gdata: pin.GeometryData, k: int, below: float, hull: float
                    ) -> float:
        """The exact distance of pair ``k`` where it is ≤ ``below`` [m]; else the float just
        above ``below``, a lower bound of it (coal's collide with ``below`` as its security
        margin tells which, ~5x cheaper than a mesh distance). ``hull``: its hull distance."""
        a, b = self.pair_list[k]
        ga = self.exact[a] if self.exact[a] is not None else self.hulls[a]
        gb = self.exact[b] if self.exact[b] is not None else self.hulls[b]
        Ma, Mb = self.placement(a, gdata), self.placement(b, gdata)
        req = coal.CollisionRequest()
        req.security_margin = max(float(below), 0.0)
        if coal.collide(ga, Ma, gb, Mb, req, coal.CollisionResult()):
            return self.exact_distance(gdata, k, hull)
        if hull <= 0.0 and self._nested(a, b, Ma, Mb):
            return 0.0
        return math.nextafter(max(float(below), 0.0), math.inf)  # apart: more than below

    def _nested(self, a: int, b: int, Ma: pin.SE3, Mb: pin.SE3) -> bool:
        """Whether one of two objects whose surfaces are apart lies inside the other: a point
        of each (a vertex of a mesh, the centre of a primitive) tested inside the other mesh;
        a point inside a solid primitive would have made the surfaces' distance ≤ 0."""
        for inner, outer, Mi, Mo in ((a, b, Ma, Mb), (b, a, Mb, Ma)):
            mesh = self.meshes[outer]
            if mesh is None:
                continue
            m_in = self.meshes[inner]
            p_local = m_in.triangles[0, 0] if m_in is not None else np.zeros(3)
            p_world = Mi.act(np.asarray(p_local, dtype=float))
            if point_in_mesh(mesh, Mo.actInv(p_world)):
                return True
        return False

    def distances(self, gdata: pin.GeometryData, which: np.ndarray,
                  below: np.ndarray | float, limit: int | None = None
                  ) -> tuple[np.ndarray, int, np.ndarray]:
        """Tiered distances of the pairs ``which``: the hull distance, replaced by the exact
        one where it is ≤ ``below`` [m] (a scalar or one threshold per pair) and the pair has
        an exact tier (:meth:`exact_bound`: the exact distance where it is ≤ the threshold,
        else the threshold, a lower bound) — at most ``limit`` of them, closest hulls first
        (``None``: no limit).
        Returns the distances, the number of exact queries made and a mask of the pairs
        that needed one and were left at their hull distance by ``limit``."""
        d = self.pair_distances(gdata, which)
        thr = np.broadcast_to(np.asarray(below, dtype=float), d.shape)
        idx = np.flatnonzero((d <= thr) & self.refine[which])
        hull_only = np.zeros(len(d), dtype=bool)
        if limit is not None and len(idx) > max(limit, 0):
            idx = idx[np.argsort(d[idx], kind="stable")]
            hull_only[idx[max(limit, 0):]] = True
            idx = idx[:max(limit, 0)]
        for n in idx.tolist():
            d[n] = max(d[n], self.exact_bound(gdata, int(which[n]), float(thr[n]),
                                              float(d[n])))
        return d, len(idx), hull_only

    def nearest_points(self, gdata: pin.GeometryData, k: int, exact: bool = True
                       ) -> tuple[np.ndarray, np.ndarray]:
        """The nearest points (world [m]) of pair ``k`` at the placements last set."""
        a, b = int(self.pairs[k, 0]), int(self.pairs[k, 1])
        geo = self.exact if exact else (None,) * len(self.hulls)
        ga = geo[a] if geo[a] is not None else self.hulls[a]
        gb = geo[b] if geo[b] is not None else self.hulls[b]
        res = coal.DistanceResult()
        req = coal.DistanceRequest()
        req.enable_nearest_points = True
        coal.distance(ga, self.placement(a, gdata), gb, self.placement(b, gdata), req, res)
        return (np.array(res.getNearestPoint1(), dtype=float),
                np.array(res.getNearestPoint2(), dtype=float))


def _box_of(geom: Any, M: pin.SE3) -> np.ndarray:
    """(2, 3) world axis-aligned box of a geometry (unbounded: ±inf)."""
    try:
        pts, r = geometry_support(geom)
    except InvalidInputError:  # a half-space or plane: unbounded
        return np.array([[-np.inf] * 3, [np.inf] * 3])
    R, t = _se3_matrix(M)
    w = pts @ R.T + t
    return np.array([w.min(axis=0) - r, w.max(axis=0) + r])


def _check_obstacles(scene: Any) -> Obstacles:
    for member in ("objects", "allowed", "version"):
        if not hasattr(scene, member):
            raise InvalidInputError("scene", type(scene).__name__,
                                    "None or a Scene (scurve_ptp.Scene)")
    return scene  # type: ignore[no-any-return]


def _build_world(geo: RobotGeometry, scene: Obstacles | None) -> CollisionWorld:
    model = geo.model
    robot_objs = list(geo.geom_model.geometryObjects)
    names = [go.name for go in robot_objs]
    name_set = set(names)
    n_robot = len(robot_objs)
    hulls = [go.geometry for go in robot_objs]
    exact: list[Any] = list(geo.exact) if geo.exact else [None] * n_robot
    meshes: list[MeshData | None] = list(geo.meshes) if geo.meshes else [None] * n_robot
    self_pairs = np.array([(int(p.first), int(p.second))
                           for p in geo.geom_model.collisionPairs], dtype=int).reshape(-1, 2)
    support = tuple(geometry_support(g) for g in hulls)
    moving = [i for i, go in enumerate(robot_objs) if go.parentJoint != 0]
    fixed = [i for i, go in enumerate(robot_objs) if go.parentJoint == 0]
    placements: list[pin.SE3] = []
    boxes: list[np.ndarray] = []
    skipped: list[tuple[str, str, str]] = []
    obs_pairs: list[np.ndarray] = []
    if scene is not None:
        allowed = scene.allowed
        data = model.createData()
        gdata = geo.geom_model.createData()
        pin.updateGeometryPlacements(model, data, geo.geom_model, gdata, pin.neutral(model))
        fixed_boxes = [_box_of(hulls[i], gdata.oMg[i]) for i in fixed]
        for obj in scene.objects:
            if obj.name in name_set:
                raise InvalidInputError("scene", obj.name, "object names distinct from the "
                                        "robot's geometry names: " + ", ".join(sorted(names)))
            oi = n_robot + len(placements)
            M = pin.SE3(obj.placement)
            box = _box_of(obj.geometry, M)
            placements.append(M)
            boxes.append(box)
            names.append(obj.name)
            hulls.append(obj.geometry)
            ex = getattr(obj, "exact", None)
            exact.append(ex)
            meshes.append(None if ex is None else mesh_data(ex))
            for i, fb in zip(fixed, fixed_boxes, strict=True):
                apart = bool(np.any((fb[1] < box[0]) | (box[1] < fb[0])))
                d = 1.0 if apart else float(coal.distance(
                    hulls[i], gdata.oMg[i], obj.geometry, M, _REQ, coal.DistanceResult()))
                skipped.append((names[i], obj.name, "static" if d > 0 else "static_contact"))
            if allowed:
                keep = [i for i in moving if (names[i], obj.name) not in allowed]
                skipped.extend((names[i], obj.name, "allowed") for i in moving
                               if (names[i], obj.name) in allowed)
            else:
                keep = moving
            if keep:
                obs_pairs.append(np.column_stack([keep, np.full(len(keep), oi)]))
    pairs = np.concatenate([self_pairs, *obs_pairs]) if obs_pairs else self_pairs
    n_self = len(self_pairs)
    self_flags = np.zeros(len(pairs), dtype=bool)
    self_flags[:n_self] = True
    plev_self = pair_lever_arms(model, geo.geom_model, np.asarray(geo.joint_lever),
                                [tuple(p) for p in self_pairs.tolist()])
    # A robot × obstacle pair moves as its robot geometry: the geometry's own lever arms.
    plev = np.concatenate([plev_self.reshape(n_self, model.nv),
                           np.asarray(geo.lever)[pairs[n_self:, 0]]])
    is_half = np.array([isinstance(h, coal.Halfspace | coal.Plane) for h in hulls])
    has_exact = np.array([e is not None for e in exact])
    half_pair = is_half[pairs[:, 0]] | is_half[pairs[:, 1]]
    refine = (has_exact[pairs[:, 0]] | has_exact[pairs[:, 1]]) & ~half_pair
    pair_tol = np.where(half_pair, HALFSPACE_TOL_ABS, DIST_TOL_ABS)
    pair_names = tuple((names[a], names[b]) for a, b in pairs.tolist())
    obstacle_box = np.asarray(boxes, dtype=float).reshape(-1, 2, 3)
    for x in (pairs, plev, self_flags, refine, obstacle_box, pair_tol):
        x.setflags(write=False)
    return CollisionWorld(model, geo.geom_model, n_robot, tuple(names), tuple(hulls),
                          tuple(exact), tuple(meshes), tuple(placements), pairs, pair_names,
                          self_flags, plev, refine, tuple(skipped), pair_tol, support,
                          obstacle_box, np.asarray(geo.lever))


_WORLDS: weakref.WeakKeyDictionary[Any, OrderedDict[tuple[int, int], tuple[Any, Any]]] = \
    weakref.WeakKeyDictionary()
_WORLDS_LOCK = threading.Lock()  # guards the dictionaries only, never a build


def collision_world(robot: Robot, scene: Obstacles | None = None) -> CollisionWorld:
    """The :class:`CollisionWorld` of ``robot`` and ``scene`` (cached per robot, keyed by the
    scene object and its ``version``: a modified scene gets a new world).

    Raises:
        InvalidInputError: Not a Robot, a robot without collision geometry, a scene that is
            not a Scene, or an obstacle named like a robot geometry object.
    """
    geo = robot_geometry(robot)
    if scene is not None:
        scene = _check_obstacles(scene)
    key = (0, 0) if scene is None else (id(scene), int(scene.version))
    with _WORLDS_LOCK:
        cache = _WORLDS.setdefault(robot, OrderedDict())
        hit = cache.get(key)
        if hit is not None:
            cache.move_to_end(key)
            return hit[1]  # type: ignore[no-any-return]
    world = _build_world(geo, scene)  # no lock held: other threads keep querying
    with _WORLDS_LOCK:
        cache = _WORLDS.setdefault(robot, OrderedDict())
        hit = cache.get(key)
        if hit is not None:
            return hit[1]  # type: ignore[no-any-return]
        cache[key] = (scene, world)  # the scene kept: its id stays unique meanwhile
        while len(cache) > WORLD_CACHE_SIZE:
            cache.popitem(last=False)
    return world


# ------------------------------------------------------------------------------------------
# State queries
# ------------------------------------------------------------------------------------------
def _clearance(value: Any) -> float:
    c = as_float("clearance", value)
    if c < 0.0:
        raise InvalidInputError("clearance", value, "a distance >= 0 [m]")
    return c


def _exact_flag(value: Any) -> bool:
    if not isinstance(value, bool):
        raise InvalidInputError("exact", value, "True (exact meshes) or False (convex hulls)")
    return value


def _placed(robot: Robot, q: Any, scene: Obstacles | None
            ) -> tuple[CollisionWorld, pin.GeometryData]:
    world = collision_world(robot, scene)
    qv = robot.check_configuration("q", q)
    data, gdata = world.scratch()
    world.place(qv, data, gdata)
    return world, gdata


def in_collision(robot: Robot, q: Any, scene: Obstacles | None = None,
                 clearance: float = 0.0, *, exact: bool = True) -> bool:
    """Whether any checked pair (active self pairs, robot × scene) is within ``clearance``
    at ``q``.

    Args:
        robot: The robot (with collision geometry).
        q: Configuration (nq values).
        scene: A :class:`~scurve_ptp.Scene`, or ``None`` (self-collision only).
        clearance: Required distance [m] ≥ 0; 0: in contact or penetrating.
        exact: True (default): the exact meshes decide; False: the convex hulls only (faster,
            conservative: True whenever the meshes are in collision, and sometimes when they
            are not).

    Raises:
        InvalidInputError: Bad ``q`` or ``clearance``; a robot without collision geometry.
    """
    c = _clearance(clearance)
    exact = _exact_flag(exact)
    world, gdata = _placed(robot, q, scene)
    which = world.near_pairs(gdata, c)
    if len(which) == 0:
        return False
    d, _, _ = world.distances(gdata, which, c if exact else -math.inf)
    return bool(np.any(d <= c))


def distance(robot: Robot, q: Any, scene: Obstacles | None = None, *, exact: bool = True
             ) -> tuple[float, tuple[str, str] | None]:
    """The smallest distance [m] over the checked pairs at ``q`` (negative: penetration
    depth) and that pair's names; ``(inf, None)`` when nothing is checked.

    ``exact=True`` (default): the exact meshes' distance (pairs are refined closest hull
    first until no hull distance is below the best exact one); ``exact=False``: the convex
    hulls' — a lower bound of the exact distance, faster.

    Raises:
        InvalidInputError: Bad ``q``; a robot without collision geometry.
    """
    exact = _exact_flag(exact)
    world, gdata = _placed(robot, q, scene)
    if world.n_pairs == 0:
        return math.inf, None
    for grow in _DISTANCE_GROW:  # the pairs left out are farther apart than ``grow``
        which = world.near_pairs(gdata, grow)
        if len(which) == 0:
            continue
        d = world.pair_distances(gdata, which)
        if exact:
            best = math.inf
            for n in np.argsort(d, kind="stable").tolist():
                if d[n] >= best:
                    break
                k = int(which[n])
                if world.refine[k]:
                    d[n] = max(d[n], world.exact_distance(gdata, k, float(d[n])))
                best = min(best, float(d[n]))
        n = int(np.argmin(d))
        if d[n] <= grow:
            return float(d[n]), world.pair_names[int(which[n])]
    return math.inf, None  # pragma: no cover - the last grow keeps every pair


def is_free(robot: Robot, q: Any, scene: Obstacles | None = None, clearance: float = 0.0
            ) -> bool:
    """The state-validity query: True when every checked pair is farther apart than
    ``clearance`` [m] at ``q`` by the exact meshes (``not in_collision(...)``)."""
    return not in_collision(robot, q, scene, clearance)


def penetration_depth(robot: Robot, q: Any, scene: Obstacles | None, pair: tuple[str, str]
                      ) -> tuple[float, bool]:
    """How deep the pair ``pair`` (names) penetrates at ``q`` [m, ≥ 0], and whether that is
    only an upper bound: coal reports a mesh–primitive depth, but 0 for two meshes in
    contact; then the hulls' depth (at least the meshes') is given, as a bound.

    Raises:
        InvalidInputError: Bad ``q``; ``pair`` not a checked pair of the world.
    """
    world, gdata = _placed(robot, q, scene)
    try:
        k = world.pair_names.index(tuple(pair))
    except ValueError:
        raise InvalidInputError("pair", pair, "a checked pair of the robot and scene") from None
    which = np.array([k])
    hull = float(world.pair_distances(gdata, which)[0])
    exact = world.exact_distance(gdata, k, hull) if world.refine[k] else hull
    if exact < 0.0:
        return -exact, False
    return max(0.0, -hull), True
