"""Collision geometry of a robot: convex hulls, exact meshes, pairs and their reasons, lever arms.

**Geometry** (:func:`robot_geometry`, built once per robot and cached). The robot's own
collision model (``robot.collision_model``: the URDF's ``<collision>`` elements, already
reduced for locked joints — Panda's fingers sit on ``panda_joint7`` at their locked
placement) with every mesh replaced by its convex hull: a superset of the mesh, so a motion
proven free for the hulls is free for the meshes, and distances ~100x cheaper. Active pairs:
every pair of geometries on different joints, minus

1. ``rigid``: pairs on the same joint (their relative placement never changes; this covers
   links welded together by fixed or locked joints),
2. ``srdf``: the SRDF's ``<disable_collisions>`` — the SRDF ``load_robot`` read
   (``robot.srdf_path``; the bundled UR5 and Panda use example-robot-data's), else the one
   :func:`find_srdf` finds next to the URDF — or without an SRDF ``adjacent``: the links of
   a joint's child body and of its parent body,
3. ``contact_at_home``: pairs already touching at ``robot.home``.

**Exact tier.** Beside each hull the geometry keeps the robot's own mesh (a coal BVH of the
same file, :attr:`RobotGeometry.exact`) and its triangles (:class:`MeshData`): the world
(:mod:`.state`) measures a pair on the meshes where the hulls are closer than it needs.
Meshes are validated before coal sees them (:func:`check_mesh`): too few vertices, all
vertices on a plane or a line, or a NaN / inf vertex would crash coal's hull builder.

**Travel bound** (:func:`lever_arms`, :func:`pair_lever_arms`): for a geometry ``g`` on joint
``k`` and a 1-DoF joint ``i`` in the support of ``k`` with motion subspace ``(lin_i, ang_i)``
(constant in its own frame), every point ``p`` of ``g`` moves at
``q̇_i (lin_i + ang_i × (p − o_i))``, so ``|ṗ| ≤ Σ_i r_i |q̇_i|`` with
``r_i = |lin_i| + |ang_i| · sup dist(p, axis_i)``. The supremum is bounded for every
configuration by walking the chain ``i → c1 → … → k``: the part of the constant offset
``jP[c1].t`` perpendicular to joint ``i``'s axis, plus ``|jP[m].t|`` for the joints after
``c1``, plus each prismatic joint's own travel (its position limits), plus ``ρ(g)``, the
largest distance of ``g``'s support points from joint ``k``'s origin; for ``i = k`` the
distance to the axis is taken exactly over the support points (a convex function: its
maximum over a convex hull is at a vertex). Integrating, no point moves by more than
``Σ_i r_i Δ_i`` with ``Δ_i = ∫|q̇_i| dt``. For a self pair the joints shared by both supports
move both bodies rigidly and do not change their distance, so the pair's lever arms drop them.
A mimic joint moves at ``|multiplier| · |q̇|`` of the joint it follows: its lever arm is added,
so scaled, to that joint's column (only the mimic's own contribution is dropped when shared).

**Thread safety.** The geometry is immutable once built (built once per robot under a
per-robot lock). Building it (hulls, pairs, lever arms) costs ~10-50 ms for the UR5 or the
Panda, once.
"""

from __future__ import annotations

import math
import pathlib
import threading
import weakref
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol

import coal
import numpy as np
import pinocchio as pin

from .._validate import as_float
from ..errors import InvalidInputError

if TYPE_CHECKING:
    from ..robot.model import Robot

__all__ = [
    "DIST_TOL_ABS", "DIST_TOL_REL", "PAIR_REASONS", "DisabledPair", "JointTwist", "MeshData",
    "Obstacles", "RobotGeometry", "active_pairs", "build_robot_geometry", "check_mesh",
    "convex_geometry_model", "disabled_pairs", "find_srdf", "geometry_support",
    "has_collision_geometry", "joint_lever_arms", "joint_twists", "lever_arms", "mesh_data",
    "pair_lever_arms", "robot_geometry", "select_pairs", "support_joints",
]

# GJK stops within a relative tolerance (coal's default 1e-6): a distance used to prove a
# motion free is first reduced by DIST_TOL_ABS + DIST_TOL_REL * |d| [m].
DIST_TOL_ABS = 1e-5
DIST_TOL_REL = 1e-5

PAIR_REASONS = ("rigid", "srdf", "adjacent", "contact_at_home")
"""Why a pair of robot geometries is not checked (:attr:`DisabledPair.reason`)."""



class DisabledPair(NamedTuple):
    """A pair of robot geometry objects that is not checked, and why.

    Attributes:
        a, b: Geometry object names.
        link_a, link_b: Their links (parent frame names).
        reason: One of :data:`PAIR_REASONS`.
    """

    a: str
    b: str
    link_a: str
    link_b: str
    reason: str


@dataclass(frozen=True, eq=False)
class RobotGeometry:
    """The convex collision geometry of a robot (:func:`robot_geometry`).

    Attributes:
        model: The kinematic model.
        geom_model: Convex geometry with the active self pairs as its collision pairs.
        disabled: Every pair of geometries that is not checked, with the reason.
        srdf: The SRDF used, or ``None``.
        lever: (n_geoms, nv) lever arms per geometry [m/rad or m/m] (module docstring).
        joint_lever: (n_geoms, njoints) the same per joint id (:func:`joint_lever_arms`).
        exact: Per geometry, the exact geometry (the robot's own BVH mesh) where it differs
            from the hull in ``geom_model``, else ``None``.
        meshes: Per geometry, the mesh's :class:`MeshData` (``None`` for a primitive).
    """

    model: pin.Model
    geom_model: pin.GeometryModel
    disabled: tuple[DisabledPair, ...]
    srdf: str | None
    lever: np.ndarray
    joint_lever: np.ndarray
    exact: tuple[Any, ...] = ()
    meshes: tuple[MeshData | None, ...] = ()

    @property
    def active_pairs(self) -> tuple[tuple[str, str], ...]:
        """``(name_a, name_b)`` of the active self pairs."""
        g = self.geom_model.geometryObjects
        return tuple((g[p.first].name, g[p.second].name) for p in self.geom_model.collisionPairs)


class Obstacles(Protocol):
    """What the queries read from a scene (:class:`scurve_ptp.scene.Scene` provides it).

    ``objects``: items with ``name``, ``geometry`` (coal) and ``placement`` (``pin.SE3``);
    ``allowed``: ``(robot geometry name, object name)`` pairs not checked; ``version``: an
    integer that changes with every modification.
    """

    @property
    def objects(self) -> tuple[Any, ...]: ...

    @property
    def allowed(self) -> frozenset[tuple[str, str]]: ...

    @property
    def version(self) -> int: ...


# ------------------------------------------------------------------------------------------
# Support points and convex hulls
# ------------------------------------------------------------------------------------------
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)],
                    dtype=float)


def geometry_support(geom: Any) -> tuple[np.ndarray, float]:
    """Points ``P`` (n, 3) and a radius ``r`` [m] with ``geom ⊆ conv(P) ⊕ ball(r)`` (local frame).

    A convex function of the position (a distance to a point or a line) is therefore at most
    its maximum over ``P`` plus ``r`` on the whole geometry.

    Raises:
        InvalidInputError: An unbounded geometry (plane, half-space) or an unknown type.
    """
    extra = float(geom.getSweptSphereRadius()) if hasattr(geom, "getSweptSphereRadius") else 0.0
    if isinstance(geom, coal.Box):
        return _CORNERS * np.asarray(geom.halfSide, dtype=float), extra
    if isinstance(geom, coal.Sphere):
        return np.zeros((1, 3)), extra + float(geom.radius)
    if isinstance(geom, coal.Capsule | coal.Cylinder | coal.Cone):
        hl = float(geom.halfLength)
        return np.array([[0.0, 0.0, -hl], [0.0, 0.0, hl]]), extra + float(geom.radius)
    if isinstance(geom, coal.Ellipsoid):
        return _CORNERS * np.asarray(geom.radii, dtype=float), extra
    if isinstance(geom, coal.ConvexBase):
        return np.asarray(geom.points(), dtype=float).reshape(-1, 3), extra
    if isinstance(geom, coal.BVHModelBase):
        return np.asarray(geom.vertices(), dtype=float).reshape(-1, 3), extra
    if isinstance(geom, coal.Halfspace | coal.Plane):
        raise InvalidInputError("geometry", type(geom).__name__, "a bounded geometry",
                                detail="planes and half-spaces are unbounded; only scene "
                                "objects may be")
    raise InvalidInputError("geometry", type(geom).__name__, "a coal Box, Sphere, Capsule, "
                            "Cylinder, Cone, Ellipsoid, Convex or BVH mesh")


class MeshData(NamedTuple):
    """The triangles of a mesh in its own frame, for the point-in-mesh test of the exact tier.

    Attributes:
        triangles: (n, 3, 3) vertices of each triangle [m].
        closed: Whether every edge is shared by exactly two triangles (a watertight surface:
            the parity of a ray's crossings tells inside from outside); an open mesh is
            taken as its convex hull by the containment test (conservative).
    """

    triangles: np.ndarray
    closed: bool


def check_mesh(argument: str, name: str, vertices: Any, n_triangles: int) -> np.ndarray:
    """The vertices (n, 3) of a mesh, validated before coal builds anything from them.

    Raises:
        InvalidInputError: Naming ``argument`` and ``name`` (the file or geometry): fewer
            than 4 vertices or no triangle, a NaN or infinite vertex, coordinates beyond
            1e150 m, or every vertex on one plane or line (no volume: coal's hull builder
            crashes on such a mesh).
    """
    v = np.asarray(vertices, dtype=float).reshape(-1, 3)
    if len(v) < 4 or n_triangles < 1:
        raise InvalidInputError(argument, name, "a mesh of at least 4 vertices and 1 triangle",
                                detail=f"{len(v)} vertices, {n_triangles} triangles")
    bad = ~np.all(np.isfinite(v), axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise InvalidInputError(argument, name, "a mesh of finite vertices",
                                detail=f"vertex {k} is {v[k].tolist()}")
    if float(np.max(np.abs(v))) > 1e150:
        raise InvalidInputError(argument, name, "a mesh with coordinates within 1e150 m",
                                detail=f"largest |coordinate| {float(np.max(np.abs(v))):.3g}")
    c = v - v.mean(axis=0)
    sv = np.linalg.svd(c, compute_uv=False)
    if not sv[0] > 0.0 or sv[2] <= 1e-9 * sv[0]:
        shape = "a point" if not sv[0] > 0.0 else (
            "a line" if sv[1] <= 1e-9 * sv[0] else "a plane")
        raise InvalidInputError(argument, name, "a mesh enclosing a volume",
                                detail=f"its {len(v)} vertices lie on {shape}")
    return v


def mesh_data(geom: Any) -> MeshData:
    """The :class:`MeshData` of a coal BVH mesh."""
    v = np.asarray(geom.vertices(), dtype=float).reshape(-1, 3)
    tri = np.array([[t[0], t[1], t[2]] for t in (geom.tri_indices(i)
                                                 for i in range(geom.num_tris))], dtype=int)
    # Watertight: vertices merged by position, each undirected edge used exactly twice.
    _, inv = np.unique(np.round(v, 9), axis=0, return_inverse=True)
    t = inv.reshape(-1)[tri]
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return MeshData(v[tri], bool(np.all(counts == 2)))


def _hull(geom: Any, name: str) -> Any:
    """The convex hull (``coal.Convex``) of a BVH mesh (built on a copy: the robot's own
    mesh is left untouched); other geometries are returned as they are.

    Raises:
        InvalidInputError: A mesh :func:`check_mesh` refuses.
    """
    if not isinstance(geom, coal.BVHModelBase):
        return geom
    check_mesh("collision mesh", name, geom.vertices(), geom.num_tris)
    copy = geom.clone()
    copy.buildConvexHull(True, "Qt")
    return copy.convex


def convex_geometry_model(geom_model: pin.GeometryModel) -> pin.GeometryModel:
    """A copy of ``geom_model`` with every mesh replaced by its convex hull (pairs kept)."""
    out = pin.GeometryModel()
    for go in geom_model.geometryObjects:
        ng = pin.GeometryObject(go)
        ng.geometry = _hull(go.geometry, go.name)
        out.addGeometryObject(ng)
    for p in geom_model.collisionPairs:
        out.addCollisionPair(pin.CollisionPair(p.first, p.second))
    return out


# ------------------------------------------------------------------------------------------
# Pairs
# ------------------------------------------------------------------------------------------
def find_srdf(urdf_path: str | pathlib.Path) -> str | None:
    """The SRDF shipped with a URDF, or ``None``: ``<stem>.srdf`` (also without a ``_robot``
    or ``_description`` suffix) in ``../srdf/``, the URDF's folder or ``./srdf/``.
    example-robot-data: ``ur5_robot.urdf`` → ``srdf/ur5.srdf``, ``panda.urdf`` →
    ``srdf/panda.srdf``."""
    p = pathlib.Path(urdf_path)
    stems = [p.stem] + [p.stem[: -len(s)] for s in ("_robot", "_description")
                        if p.stem.endswith(s)]
    for folder in (p.parent.parent / "srdf", p.parent, p.parent / "srdf"):
        for stem in stems:
            cand = folder / f"{stem}.srdf"
            if cand.is_file():
                return str(cand)
    return None


def select_pairs(model: pin.Model, geom_model: pin.GeometryModel, srdf: str | None = None,
                 home: Any = None, contact_margin: float = 0.0) -> tuple[DisabledPair, ...]:
    """Set ``geom_model``'s active pairs (in place) and return the disabled ones.

    Args:
        model: The kinematic model (reduced or not) the geometry belongs to.
        geom_model: Its geometry model.
        srdf: SRDF path whose ``disable_collisions`` are removed (or ``None``). The pairs of
            adjacent links (one's joint the parent of the other's) are removed in any case:
            an SRDF that lists none of them (some of example-robot-data's) would otherwise
            leave links that touch at their joint in the check.
        home: A configuration (nq) at which touching pairs are disabled; ``None``: skip.
        contact_margin: Distance [m] (≥ 0) at or below which a pair touches at ``home``.
    """
    gos = list(geom_model.geometryObjects)
    frame = [model.frames[g.parentFrame].name for g in gos]
    disabled: list[DisabledPair] = []

    def record(i: int, j: int, reason: str) -> None:
        disabled.append(DisabledPair(gos[i].name, gos[j].name, frame[i], frame[j], reason))

    geom_model.removeAllCollisionPairs()
    candidates = []
    for i in range(len(gos)):
        for j in range(i + 1, len(gos)):
            if gos[i].parentJoint == gos[j].parentJoint:
                record(i, j, "rigid")
            else:
                candidates.append((i, j))
                geom_model.addCollisionPair(pin.CollisionPair(i, j))
    if srdf is not None:
        if not pathlib.Path(srdf).is_file():
            raise InvalidInputError("srdf", str(srdf), "an existing SRDF file")
        pin.removeCollisionPairs(model, geom_model, str(srdf), False)
        kept = {(p.first, p.second) for p in geom_model.collisionPairs}
        for i, j in candidates:
            if (i, j) not in kept:
                record(i, j, "srdf")
        candidates = [c for c in candidates if c in kept]
    parents = list(model.parents)
    for i, j in candidates:
        ja, jb = gos[i].parentJoint, gos[j].parentJoint
        if parents[ja] == jb or parents[jb] == ja:
            geom_model.removeCollisionPair(pin.CollisionPair(i, j))
            record(i, j, "adjacent")
    if home is not None:
        q = np.asarray(home, dtype=float)
        if q.shape != (model.nq,) or not np.all(np.isfinite(q)):
            raise InvalidInputError("home", home, f"{model.nq} finite values (model.nq)")
        margin = as_float("contact_margin", contact_margin)
        if margin < 0.0:
            raise InvalidInputError("contact_margin", contact_margin, "a distance >= 0 [m]")
        data, gdata = model.createData(), geom_model.createData()
        pin.updateGeometryPlacements(model, data, geom_model, gdata, q)
        touching = [(p.first, p.second) for k, p in enumerate(geom_model.collisionPairs)
                    if pin.computeDistance(geom_model, gdata, k).min_distance <= margin]
        for i, j in touching:
            geom_model.removeCollisionPair(pin.CollisionPair(i, j))
            record(i, j, "contact_at_home")
    return tuple(disabled)


# ------------------------------------------------------------------------------------------
# Lever arms (travel bound)
# ------------------------------------------------------------------------------------------
class JointTwist(NamedTuple):
    """How a joint moves the subtree below it, per joint id (arrays of length njoints).

    Attributes:
        lin, ang: (njoints, 3) its motion subspace in its own frame (the twist per unit of
            its own velocity; revolute: ``lin = 0``, ``ang`` the unit axis).
        ext: (njoints,) [m] a bound on the norm of its own translation (prismatic: from its
            position limits; 0 otherwise).
        column: (njoints,) the tangent index whose velocity drives it (its own; for a mimic
            joint the mimicked joint's); -1 for the universe.
        scale: (njoints,) |multiplier| of that velocity (1; a mimic joint's |scaling|).
    """

    lin: np.ndarray
    ang: np.ndarray
    ext: np.ndarray
    column: np.ndarray
    scale: np.ndarray


def joint_twists(model: pin.Model) -> JointTwist:
    """The :class:`JointTwist` of every joint of ``model``.

    Each joint's own twist is its LOCAL Jacobian less the part its parent carries over
    (``J_i − Ad(liMi⁻¹) J_parent``, at the neutral configuration), so a mimic joint's own
    motion is separated from the joint it follows.

    Raises:
        InvalidInputError: A joint with more than one degree of freedom.
    """
    data = model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    n = model.njoints
    lin, ang, ext = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n)
    column, scale = np.full(n, -1, dtype=int), np.zeros(n)
    local = [np.zeros((6, model.nv))] + [
        np.asarray(pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL))
        for jid in range(1, n)]
    for jid in range(1, n):
        jm = model.joints[jid]
        mimic = jm.shortname() == "JointModelMimic"
        if not mimic and jm.nv != 1:
            raise InvalidInputError("model", f"joint {model.names[jid]!r} ({jm.shortname()})",
                                    "a model of 1-DoF (or mimic) joints")
        col = int(jm.idx_v)
        k = abs(float(jm.extract().scaling)) if mimic else 1.0
        column[jid], scale[jid] = col, k
        if k == 0.0:
            continue
        parent = int(model.parents[jid])
        carried = np.asarray(data.liMi[jid].inverse().action) @ local[parent]
        own = (local[jid] - carried)[:, col] / k
        lin[jid], ang[jid] = own[:3], own[3:]
        nl = float(np.linalg.norm(lin[jid]))
        if nl > 1e-12:
            if mimic:  # its position is scaling · q_mimicked + offset
                e = jm.extract()
                src = next((m for m in model.joints[1:] if m.idx_v == col and m.nq == 1
                            and m.shortname() != "JointModelMimic"), None)
                lo = hi = math.inf
                if src is not None:
                    lo, hi = (float(e.scaling) * float(x) + float(e.offset) for x in
                              (model.lowerPositionLimit[src.idx_q],
                               model.upperPositionLimit[src.idx_q]))
            elif jm.nq != 1:
                lo = hi = math.inf
            else:
                lo = float(model.lowerPositionLimit[jm.idx_q])
                hi = float(model.upperPositionLimit[jm.idx_q])
            b = nl * max(abs(lo), abs(hi))
            ext[jid] = b if math.isfinite(b) else math.inf
    return JointTwist(lin, ang, ext, column, scale)


def support_joints(model: pin.Model, jid: int) -> list[int]:
    """Joint ids from the root down to ``jid`` (the universe excluded)."""
    chain = []
    while jid > 0:
        chain.append(jid)
        jid = int(model.parents[jid])
    return chain[::-1]


def joint_lever_arms(model: pin.Model, geom_model: pin.GeometryModel,
                     twists: JointTwist | None = None) -> np.ndarray:
    """Lever arms per geometry and joint id, (n_geoms, njoints) [m/rad or m/m]: entry
    ``(g, i)`` bounds the speed of every point of geometry ``g`` per unit of joint ``i``'s
    own speed (module docstring); zero rows for geometry fixed to the world."""
    tw = joint_twists(model) if twists is None else twists
    gos = list(geom_model.geometryObjects)
    out = np.zeros((len(gos), model.njoints))
    for row, go in enumerate(gos):
        k = int(go.parentJoint)
        if k == 0:
            continue
        pts, extra = geometry_support(go.geometry)
        pk = (np.asarray(go.placement.rotation) @ pts.T).T + np.asarray(go.placement.translation)
        rho = float(np.max(np.linalg.norm(pk, axis=1))) + extra
        chain = support_joints(model, k)
        for n_i, i in enumerate(chain):
            na = float(np.linalg.norm(tw.ang[i]))
            ahat = tw.ang[i] / na if na > 1e-12 else np.zeros(3)
            if i == k:
                perp = pk - np.outer(pk @ ahat, ahat)
                dist_axis = float(np.max(np.linalg.norm(perp, axis=1))) + extra
            else:
                c1 = chain[n_i + 1]
                t1 = np.asarray(model.jointPlacements[c1].translation, dtype=float)
                first = float(np.linalg.norm(t1 - (t1 @ ahat) * ahat)) + tw.ext[c1]
                rest = sum(float(np.linalg.norm(model.jointPlacements[m].translation))
                           + tw.ext[m] for m in chain[n_i + 2:])
                dist_axis = first + rest + rho
            out[row, i] = float(np.linalg.norm(tw.lin[i])) + (na * dist_axis if na > 1e-12
                                                               else 0.0)
    return out


def _to_columns(model: pin.Model, per_joint: np.ndarray, tw: JointTwist) -> np.ndarray:
    """(n, njoints) per-joint lever arms → (n, nv) per tangent velocity (scaled, summed)."""
    out = np.zeros((per_joint.shape[0], model.nv))
    for jid in range(1, model.njoints):
        if tw.column[jid] >= 0:
            out[:, tw.column[jid]] += tw.scale[jid] * per_joint[:, jid]
    return out


def lever_arms(model: pin.Model, geom_model: pin.GeometryModel) -> np.ndarray:
    """Lever arms (n_geoms, nv) [m/rad or m/m]: row g bounds the speed of every point of
    geometry g per unit joint speed, ``|ṗ| ≤ row · |q̇|`` (module docstring)."""
    tw = joint_twists(model)
    return _to_columns(model, joint_lever_arms(model, geom_model, tw), tw)


def pair_lever_arms(model: pin.Model, geom_model: pin.GeometryModel, joint_lever: np.ndarray,
                    pairs: Iterable[tuple[int, int]]) -> np.ndarray:
    """Per pair (n_pairs, nv): the bound on the pair's relative motion, the joints shared by
    both supports dropped. ``joint_lever``: :func:`joint_lever_arms` rows of every geometry
    of ``geom_model`` (zero rows for static obstacles)."""
    tw = joint_twists(model)
    gos = list(geom_model.geometryObjects)
    rows = []
    for a, b in pairs:
        sa = support_joints(model, int(gos[a].parentJoint))
        sb = support_joints(model, int(gos[b].parentJoint))
        row = joint_lever[a] + joint_lever[b]
        row[list(set(sa) & set(sb))] = 0.0
        rows.append(row)
    per_joint = np.asarray(rows, dtype=float).reshape(-1, model.njoints)
    return _to_columns(model, per_joint, tw)


# ------------------------------------------------------------------------------------------
# Robot geometry (cached per Robot)
# ------------------------------------------------------------------------------------------
def build_robot_geometry(model: pin.Model, collision_model: pin.GeometryModel, *,
                         urdf_path: str | pathlib.Path | None = None, srdf: Any = "auto",
                         home: Any = None, contact_margin: float = 0.0) -> RobotGeometry:
    """The convex geometry of ``collision_model`` with its active pairs (not cached).

    Args:
        model: The kinematic model (reduced models welcome).
        collision_model: Its collision geometry (meshes are replaced by hulls in a copy).
        urdf_path: The URDF, where ``srdf="auto"`` looks for the SRDF (:func:`find_srdf`).
        srdf: An SRDF path, ``"auto"`` (default) or ``None`` (adjacent links disabled).
        home: Configuration at which touching pairs are disabled (``None``: skip).
        contact_margin: Distance [m] at or below which a pair touches at ``home``.
    """
    gm = convex_geometry_model(collision_model)
    if isinstance(srdf, str) and srdf == "auto":
        srdf_path = find_srdf(urdf_path) if urdf_path is not None else None
    else:
        srdf_path = None if srdf is None else str(srdf)
    disabled = select_pairs(model, gm, srdf_path, home, contact_margin)
    tw = joint_twists(model)
    joint_lever = joint_lever_arms(model, gm, tw)
    lever = _to_columns(model, joint_lever, tw)
    for x in (lever, joint_lever):
        x.setflags(write=False)
    exact = tuple(go.geometry if isinstance(go.geometry, coal.BVHModelBase) else None
                  for go in collision_model.geometryObjects)
    meshes = tuple(None if e is None else mesh_data(e) for e in exact)
    return RobotGeometry(model, gm, disabled, srdf_path, lever, joint_lever, exact, meshes)


@dataclass(eq=False)
class _Entry:
    """The cache entry of one robot: its geometry (or why there is none)."""

    geometry: RobotGeometry | None
    missing: str


_CACHE: weakref.WeakKeyDictionary[Any, _Entry] = weakref.WeakKeyDictionary()
_LOCK = threading.RLock()


def _robot_model(robot: Any) -> pin.Model:
    model = getattr(robot, "model", None)
    if not isinstance(model, pin.Model) or not hasattr(robot, "collision_model"):
        raise InvalidInputError("robot", robot, "a Robot (from load_robot(name_or_urdf))")
    return model


def _entry(robot: Robot) -> _Entry:
    model = _robot_model(robot)
    with _LOCK:
        entry = _CACHE.get(robot)
        if entry is None:
            cm = robot.collision_model
            if cm is None or len(cm.geometryObjects) == 0:
                why = ("its collision model is None" if cm is None
                       else "its collision model has no geometry objects")
                src = ("load_robot(model, collision_model=...) was given none"
                       if robot.urdf_path is None else
                       f"its URDF {robot.urdf_path} has no loadable <collision> elements")
                entry = _Entry(None, f"robot {robot.name!r} has no collision geometry "
                               f"({why}: {src})")
            else:
                srdf = getattr(robot, "srdf_path", None)  # the SRDF load_robot read
                entry = _Entry(build_robot_geometry(
                    model, cm, urdf_path=robot.urdf_path,
                    srdf="auto" if srdf is None else str(srdf), home=robot.home), "")
            _CACHE[robot] = entry
        return entry


def has_collision_geometry(robot: Robot) -> bool:
    """Whether ``robot`` has collision geometry to check (its URDF's ``<collision>``)."""
    return _entry(robot).geometry is not None


def robot_geometry(robot: Robot) -> RobotGeometry:
    """The convex collision geometry of ``robot`` (built on first use, then cached).

    Raises:
        InvalidInputError: ``robot`` is not a Robot, or has no collision geometry.
    """
    entry = _entry(robot)
    if entry.geometry is None:
        raise InvalidInputError("robot", robot.name, "a robot with collision geometry",
                                detail=entry.missing)
    return entry.geometry


def disabled_pairs(robot: Robot) -> tuple[DisabledPair, ...]:
    """The robot's geometry pairs that are not checked, with the reason (:data:`PAIR_REASONS`)."""
    return robot_geometry(robot).disabled


def active_pairs(robot: Robot) -> tuple[tuple[str, str], ...]:
    """The robot's self pairs that are checked, ``(name_a, name_b)``."""
    return robot_geometry(robot).active_pairs
