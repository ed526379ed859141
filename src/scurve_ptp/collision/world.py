"""Static obstacles around a robot: :class:`Scene` (box, sphere, cylinder, capsule, mesh, plane).

Every object is a coal geometry at a fixed placement in the world frame. A mesh is kept twice:
its convex hull (a superset of the mesh: the cheap tier, a lower bound of the distance) and
the mesh itself (a coal BVH, the exact tier where the hull is too close to decide; see
:mod:`.state`). Meshes are validated before coal sees them (a flat, collinear or NaN mesh
would crash it). A plane is a half-space: everything on the side opposite to its normal is
solid (a table top with normal +z and offset h is the solid ``z <= h``).

Sizes and positions must stay within :data:`MAX_EXTENT` (1e6 m): beyond it the distances
lose every digit (a sphere at 1e308 would be "in contact" with everything).

Poses are a ``pin.SE3``, a 4x4 homogeneous matrix (:func:`scurve_ptp.robot.as_se3`), or
``(xyz, rpy)`` — position [m] and roll, pitch, yaw [rad], ``R = Rz(yaw) Ry(pitch) Rx(roll)``
(:func:`scurve_ptp.robot.pose`); ``None`` is the identity.

Scene files: :func:`load_scene` picks the reader by suffix from :data:`READERS` (TOML today,
:meth:`Scene.from_toml`). The TOML format::

    # optional, before the first [[object]]: contacts that are allowed, not checked
    # (robot geometry name, scene object name)
    allowed = [["base_link_0", "table"]]

    # one [[object]] table per obstacle; type: box | sphere | cylinder | capsule | mesh | plane
    [[object]]
    name = "crate"
    type = "box"
    size = [0.2, 0.3, 0.4]      # full edge lengths [m]
    xyz = [0.5, 0.0, 0.2]       # position [m]                     (default 0 0 0)
    rpy = [0.0, 0.0, 0.3]       # orientation [rad]                (default 0 0 0)
    # or quat = [x, y, z, w] instead of rpy; or matrix = [[4 rows of 4]] instead of both

    [[object]]
    name = "post"
    type = "cylinder"           # or "capsule"; axis along the local z, centred
    radius = 0.03
    length = 0.6                # full length of the axis segment [m]
    xyz = [0.3, -0.4, 0.3]

    [[object]]
    name = "fixture"
    type = "mesh"
    path = "meshes/fixture.stl" # relative to the TOML file's folder
    scale = 0.001               # scalar or 3 values (default 1)

    [[object]]
    name = "table"
    type = "plane"
    normal = [0.0, 0.0, 1.0]    # solid side: normal . x <= offset (normal is normalised)
    offset = 0.0                # [m]

A sphere takes ``radius``. Unknown keys are errors (a typo would otherwise be ignored).
Bad input raises :class:`~scurve_ptp.errors.InvalidInputError` naming the argument — for a
TOML entry ``object[3] ('crate').size`` — and the valid range.
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from .._validate import as_float, finite_vector, toml_file
from ..errors import InvalidInputError, renamed
from ..robot.poses import as_se3, pose
from .geometry import check_mesh

__all__ = ["MAX_EXTENT", "READERS", "SHAPES", "Scene", "SceneObject", "as_placement",
           "load_scene"]

MAX_EXTENT = 1e6
"""[m] The largest size, offset or position coordinate accepted for a scene object."""

SHAPES = ("box", "sphere", "cylinder", "capsule", "mesh", "plane")
"""The kinds of scene object."""


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One static obstacle.

    Attributes:
        name: Unique name in its scene.
        kind: One of :data:`SHAPES`.
        geometry: The coal geometry of the first tier (a mesh's convex hull; a plane's
            ``coal.Halfspace``).
        placement: Its placement in the world (``pin.SE3``; the identity for a plane).
        params: The parameters it was built from (sizes [m], path, scale, normal, offset).
        exact: A mesh's exact geometry (its coal BVH); ``None`` for a primitive, exact
            already.
    """

    name: str
    kind: str
    geometry: Any
    placement: pin.SE3
    params: dict[str, Any] = field(default_factory=dict)
    exact: Any = None


def as_placement(name: str, value: Any) -> pin.SE3:
    """A pose as ``pin.SE3``: ``None`` (identity), ``pin.SE3``, 4x4 matrix or ``(xyz, rpy)``.

    Raises:
        InvalidInputError: Anything else; a non-rigid matrix (:func:`~scurve_ptp.robot.as_se3`);
            a bad xyz or rpy (:func:`~scurve_ptp.robot.pose`; the argument reads
            ``pose.xyz`` / ``pose.rpy``).
    """
    if value is None:
        return pin.SE3.Identity()
    if isinstance(value, tuple | list) and len(value) == 2:
        try:
            return pose(value[0], rpy=value[1])
        except InvalidInputError as exc:
            raise renamed(exc, f"{name}.{exc.argument}") from None
    if isinstance(value, pin.SE3) or np.ndim(value) == 2:
        return as_se3(name, value)
    raise InvalidInputError(name, value, "a pin.SE3, a 4x4 matrix or (xyz [m], rpy [rad])")


def _vector(name: str, value: Any, n: int) -> np.ndarray:
    """``n`` finite real numbers; nested deeper than a vector (or recursively) is refused
    with the typed error, not numpy's RecursionError or ValueError."""
    if isinstance(value, list | tuple) and any(isinstance(x, list | tuple) for x in value):
        raise InvalidInputError(name, "a nested list", f"{n} real numbers")
    return finite_vector(name, value, n)


def _size(name: str, value: Any, n: int) -> np.ndarray:
    """``n`` finite lengths > 0 [m], at most :data:`MAX_EXTENT`."""
    arr = _vector(name, value, n)
    for i, x in enumerate(arr.tolist()):
        if not 0.0 < x <= MAX_EXTENT:
            raise InvalidInputError(name, x, f"a length > 0 and <= {MAX_EXTENT:g} [m]", i,
                                    what="component")
    return arr


def _positive(name: str, value: Any) -> float:
    x = as_float(name, value)
    if not 0.0 < x <= MAX_EXTENT:
        raise InvalidInputError(name, value, f"a finite length > 0 and <= {MAX_EXTENT:g} [m]")
    return x


def _placement(name: str, value: Any) -> pin.SE3:
    """:func:`as_placement`, with the position within :data:`MAX_EXTENT`."""
    M = as_placement(name, value)
    t = np.asarray(M.translation, dtype=float)
    if float(np.max(np.abs(t))) > MAX_EXTENT:
        raise InvalidInputError(name, t.tolist(), f"a position within {MAX_EXTENT:g} m of "
                                "the origin")
    return M


def _name_arg(argument: str, value: Any) -> None:
    """An object name given where a string is expected: a list is a TypeError (unhashable)
    in a dictionary look-up; refuse it typed."""
    if not isinstance(value, str):
        raise InvalidInputError(argument, value, "an object name (a string)")


class Scene:
    """A set of named static obstacles (poses and file format: see the module docstring).

    Objects are added with :meth:`add_box`, :meth:`add_sphere`, :meth:`add_cylinder`,
    :meth:`add_capsule`, :meth:`add_mesh` and :meth:`add_plane`, removed with
    :meth:`remove`; :meth:`allow` exempts a (robot geometry, object) contact from the checks.
    Every change increments :attr:`version`, by which the collision queries cache what they
    build from a scene. Not safe for concurrent modification; queries may run concurrently
    on a scene that is not being modified.
    """

    def __init__(self) -> None:
        self._objects: dict[str, SceneObject] = {}
        self._allowed: set[tuple[str, str]] = set()
        self.version = 0

    # -- container -------------------------------------------------------------------------
    @property
    def objects(self) -> tuple[SceneObject, ...]:
        """The obstacles, in insertion order."""
        return tuple(self._objects.values())

    @property
    def allowed(self) -> frozenset[tuple[str, str]]:
        """Allowed contacts ``(robot geometry name, object name)``: not checked."""
        return frozenset(self._allowed)

    @property
    def names(self) -> tuple[str, ...]:
        """The object names, in insertion order."""
        return tuple(self._objects)

    def __len__(self) -> int:
        return len(self._objects)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self._objects

    def __getitem__(self, name: str) -> SceneObject:
        _name_arg("name", name)
        if name not in self._objects:
            raise InvalidInputError("name", name, "an object of the scene: "
                                    + (", ".join(self._objects) or "(the scene is empty)"))
        return self._objects[name]

    def __repr__(self) -> str:
        return f"Scene({', '.join(f'{o.name}: {o.kind}' for o in self.objects)})"

    def remove(self, name: str) -> None:
        """Remove the object ``name`` (and its allowed contacts)."""
        self[name]  # noqa: B018 - raises the typed error for an unknown name
        del self._objects[name]
        self._allowed = {p for p in self._allowed if p[1] != name}
        self.version += 1

    def allow(self, robot_geometry: str, obj: str) -> None:
        """Allow contact between a robot geometry object (by name, e.g. ``"base_link_0"``)
        and the scene object ``obj``: that pair is not checked."""
        if not isinstance(robot_geometry, str) or not robot_geometry:
            raise InvalidInputError("robot_geometry", robot_geometry,
                                    "the name of a robot geometry object")
        _name_arg("obj", obj)
        if obj not in self._objects:
            raise InvalidInputError("obj", obj, "an object of the scene: "
                                    + (", ".join(self._objects) or "(the scene is empty)"))
        self._allowed.add((robot_geometry, obj))
        self.version += 1

    def _add(self, name: Any, kind: str, geometry: Any, placement: pin.SE3,
             params: dict[str, Any], exact: Any = None) -> SceneObject:
        obj = SceneObject(name, kind, geometry, placement, params, exact)
        self._objects[name] = obj
        self.version += 1
        return obj

    def _check_name(self, name: Any) -> str:
        if not isinstance(name, str) or not name.strip():
            raise InvalidInputError("name", name, "a non-empty string")
        if name in self._objects:
            raise InvalidInputError("name", name, "a name not already in the scene",
                                    detail="duplicate; remove() it first")
        return name

    # -- shapes ----------------------------------------------------------------------------
    def add_box(self, name: str, size: Any, pose: Any = None) -> SceneObject:
        """A box of full edge lengths ``size`` (3 values > 0 [m]) centred at ``pose``."""
        name = self._check_name(name)
        s = _size("size", size, 3)
        return self._add(name, "box", coal.Box(*s.tolist()), _placement("pose", pose),
                         {"size": s.tolist()})

    def add_sphere(self, name: str, radius: Any, pose: Any = None) -> SceneObject:
        """A sphere of ``radius`` > 0 [m] centred at ``pose``."""
        name = self._check_name(name)
        r = _positive("radius", radius)
        return self._add(name, "sphere", coal.Sphere(r), _placement("pose", pose),
                         {"radius": r})

    def add_cylinder(self, name: str, radius: Any, length: Any, pose: Any = None
                     ) -> SceneObject:
        """A cylinder along the local z axis, centred, of ``radius`` and full ``length`` [m]."""
        name = self._check_name(name)
        r, ln = _positive("radius", radius), _positive("length", length)
        return self._add(name, "cylinder", coal.Cylinder(r, ln), _placement("pose", pose),
                         {"radius": r, "length": ln})

    def add_capsule(self, name: str, radius: Any, length: Any, pose: Any = None
                    ) -> SceneObject:
        """A capsule: the points within ``radius`` of a segment of full ``length`` along the
        local z axis, centred [m]."""
        name = self._check_name(name)
        r, ln = _positive("radius", radius), _positive("length", length)
        return self._add(name, "capsule", coal.Capsule(r, ln), _placement("pose", pose),
                         {"radius": r, "length": ln})

    def add_mesh(self, name: str, path: Any, pose: Any = None, scale: Any = 1.0
                 ) -> SceneObject:
        """A mesh file (STL, OBJ, DAE, …): its convex hull first, the mesh itself where the
        hull is too close to decide; ``scale`` > 0, a scalar or 3 values (e.g. 0.001 for a
        file in millimetres).

        Raises:
            InvalidInputError: Naming ``path``: a missing or unreadable file, fewer than 4
                vertices, a NaN or infinite vertex, all vertices on a plane or a line
                (:func:`~.geometry.check_mesh`), or coordinates beyond :data:`MAX_EXTENT`.
        """
        name = self._check_name(name)
        if not isinstance(path, str | pathlib.Path):
            raise InvalidInputError("path", path, "the path of a mesh file (str or Path)")
        p = pathlib.Path(path).expanduser()
        if not p.is_file():
            raise InvalidInputError("path", str(path), "an existing mesh file")
        sc = (np.full(3, _positive("scale", scale)) if np.ndim(scale) == 0
              else _size("scale", scale, 3))
        try:
            bvh = coal.MeshLoader().load(str(p), sc)
        except (ValueError, RuntimeError) as exc:
            raise InvalidInputError("path", str(path), "a mesh file coal can read",
                                    detail=str(exc).strip()) from None
        v = check_mesh("path", str(path), bvh.vertices(), bvh.num_tris)
        if float(np.max(np.abs(v))) > MAX_EXTENT:
            raise InvalidInputError("path", str(path), f"a mesh within {MAX_EXTENT:g} m of "
                                    "its origin (after scale)")
        placement = _placement("pose", pose)
        hull = bvh.clone()
        hull.buildConvexHull(True, "Qt")
        return self._add(name, "mesh", hull.convex, placement,
                         {"path": str(p), "scale": sc.tolist()}, exact=bvh)

    def add_plane(self, name: str, normal: Any = (0.0, 0.0, 1.0), offset: Any = 0.0
                  ) -> SceneObject:
        """A half-space: the solid ``n·x <= offset`` with ``n = normal / |normal|`` [m]."""
        name = self._check_name(name)
        n = _vector("normal", normal, 3)
        big = float(np.max(np.abs(n)))
        if not big > 0.0:
            raise InvalidInputError("normal", n.tolist(), "a non-zero vector")
        n = n / big  # the norm of [1e308, 1e308, 0] overflows: scale first
        nrm = float(np.linalg.norm(n))
        if not (big * nrm > 1e-12 and math.isfinite(nrm)):
            raise InvalidInputError("normal", normal, "a non-zero vector")
        off = as_float("offset", offset)
        if abs(off) > MAX_EXTENT:
            raise InvalidInputError("offset", offset, f"an offset within {MAX_EXTENT:g} m")
        n = n / nrm
        return self._add(name, "plane", coal.Halfspace(n, off), pin.SE3.Identity(),
                         {"normal": n.tolist(), "offset": off})

    # -- files -----------------------------------------------------------------------------
    @classmethod
    def from_toml(cls, path: str | pathlib.Path) -> Scene:
        """Read a scene from a TOML file (format in the module docstring).

        Raises:
            InvalidInputError: Missing or unreadable file, invalid TOML or UTF-8, or a bad
                entry (named ``object[k] ('name').key``).
        """
        doc, p = toml_file("path", path)
        return cls.from_dict(doc, base=p.parent)

    @classmethod
    def from_dict(cls, doc: Any, base: str | pathlib.Path = ".") -> Scene:
        """A scene from the parsed TOML structure ``{"object": [...], "allowed": [...]}``;
        relative mesh paths are taken from ``base``."""
        if not isinstance(doc, dict):
            raise InvalidInputError("scene", doc, "a table with [[object]] entries")
        unknown = sorted(set(doc) - {"object", "allowed"})
        if unknown:
            raise InvalidInputError("scene", unknown[0], "the top-level keys [[object]] and "
                                    "allowed", detail=f"unknown key {unknown[0]!r} (each "
                                    "obstacle is an [[object]] table)")
        scene = cls()
        objs = doc.get("object", [])
        if not isinstance(objs, list):
            raise InvalidInputError("object", objs, "an array of tables [[object]]")
        for k, entry in enumerate(objs):
            _add_entry(scene, k, entry, pathlib.Path(base))
        allowed = doc.get("allowed", [])
        if not isinstance(allowed, list):
            raise InvalidInputError("allowed", allowed, "an array of [robot geometry, object]")
        for k, pair in enumerate(allowed):
            if not (isinstance(pair, list) and len(pair) == 2):
                raise InvalidInputError(f"allowed[{k}]", pair,
                                        "a pair [robot geometry name, object name]")
            try:
                scene.allow(pair[0], pair[1])
            except InvalidInputError as exc:
                raise renamed(exc, f"allowed[{k}].{exc.argument}") from None
        return scene


_KEYS = {
    "box": {"size"}, "sphere": {"radius"}, "cylinder": {"radius", "length"},
    "capsule": {"radius", "length"}, "mesh": {"path", "scale"}, "plane": {"normal", "offset"},
}
_POSE_KEYS = {"xyz", "rpy", "quat", "matrix"}


def _entry_pose(o: dict[str, Any]) -> Any:
    """The pose of a TOML object table: matrix, or xyz with rpy or quat."""
    if "matrix" in o:
        if {"xyz", "rpy", "quat"} & set(o):
            raise InvalidInputError("matrix", o["matrix"], "either matrix or xyz/rpy/quat")
        return as_placement("matrix", _matrix4("matrix", o["matrix"]))
    xyz = o.get("xyz", [0.0, 0.0, 0.0])
    if "quat" in o:
        if "rpy" in o:
            raise InvalidInputError("quat", o["quat"], "either quat or rpy, not both")
        return pose(xyz, quat=o["quat"])
    return pose(xyz, rpy=o.get("rpy", [0.0, 0.0, 0.0]))


def _matrix4(name: str, value: Any) -> np.ndarray:
    """A 4x4 matrix of finite numbers from a TOML value: a ragged, nested or non-finite one
    is refused naming the row and column and showing the value (not numpy's ValueError)."""
    if not (isinstance(value, list) and len(value) == 4
            and all(isinstance(r, list) and len(r) == 4 for r in value)):
        raise InvalidInputError(name, value, "4 rows of 4 numbers (a homogeneous matrix)")
    for i, row in enumerate(value):
        for j, x in enumerate(row):
            if isinstance(x, bool) or not isinstance(x, int | float):
                raise InvalidInputError(name, x, "a real number", detail=f"row {i}, column {j}")
            try:
                ok = math.isfinite(float(x))
            except OverflowError:
                ok = False
            if not ok:
                raise InvalidInputError(name, x if isinstance(x, float) else "a huge integer",
                                        "a finite real number",
                                        detail=f"row {i}, column {j}")
    return np.array(value, dtype=float)


def _add_entry(scene: Scene, k: int, o: Any, base: pathlib.Path) -> None:
    """Add the TOML table ``object[k]`` to ``scene``."""
    if not isinstance(o, dict):
        raise InvalidInputError(f"object[{k}]", o, "a table with name, type and its sizes")
    kind = o.get("type")
    name: Any = o.get("name")  # validated by the add_* method
    where = f"object[{k}] ({name!r})"
    if not isinstance(kind, str) or kind not in _KEYS:
        extra = [key for key in o if key not in {"name", "type"} | _POSE_KEYS
                 and not any(key in keys for keys in _KEYS.values())]
        raise InvalidInputError(f"{where}.type", kind, "one of " + ", ".join(SHAPES),
                                detail=f"unknown key {extra[0]!r}" if extra and kind is None
                                else "")
    allowed = {"name", "type"} | _KEYS[kind] | (_POSE_KEYS if kind != "plane" else set())
    unknown = sorted(set(o) - allowed)
    if unknown:
        raise InvalidInputError(f"{where}.{unknown[0]}", o[unknown[0]],
                                f"a key of a {kind}: " + ", ".join(sorted(allowed)))
    try:
        if kind == "plane":
            scene.add_plane(name, o.get("normal", [0.0, 0.0, 1.0]), o.get("offset", 0.0))
            return
        placement = _entry_pose(o)
        if kind == "mesh":
            mp = o.get("path")
            if isinstance(mp, str) and not pathlib.Path(mp).expanduser().is_absolute():
                mp = str(base / mp)
            scene.add_mesh(name, mp, placement, o.get("scale", 1.0))
        else:
            adders: dict[str, Callable[..., SceneObject]] = {
                "box": scene.add_box, "sphere": scene.add_sphere,
                "cylinder": scene.add_cylinder, "capsule": scene.add_capsule}
            sizes = [o.get(key) for key in
                     {"box": ("size",), "sphere": ("radius",)}.get(kind, ("radius", "length"))]
            adders[kind](name, *sizes, placement)
    except InvalidInputError as exc:
        raise renamed(exc, f"{where}.{exc.argument}") from None


READERS: dict[str, Callable[[pathlib.Path], Scene]] = {".toml": Scene.from_toml}
"""Scene file readers by suffix (lower case)."""


def load_scene(path: str | pathlib.Path) -> Scene:
    """Read a scene file, the reader chosen by its suffix (:data:`READERS`)."""
    if not isinstance(path, str | pathlib.Path):
        raise InvalidInputError("path", path, "the path of a scene file (str or Path)")
    p = pathlib.Path(path)
    reader = READERS.get(p.suffix.lower())
    if reader is None:
        raise InvalidInputError("path", str(path), "a scene file with suffix "
                                + ", ".join(sorted(READERS)))
    return reader(p)
