"""Robot meshes as the viewer draws them: the file's own colours and smooth normals.

Pinocchio (through coal) loads a Collada ``.dae`` as one triangle soup and forgets its
materials, so a UR5 is drawn flat grey, and without normals the viewer shades it faceted.
Here each mesh becomes one :class:`ViewMesh` — triangles with a colour per vertex and
crease-aware smooth normals:

* Collada: the file is read as XML (effects → diffuse colour, materials → effects, each
  ``<triangles material=...>`` / ``<polylist>`` group of every geometry instanced in the
  visual scene, node transforms and the asset's unit applied). The result is used only if
  its bounding box matches the triangles Pinocchio loaded (scale applied); otherwise, and
  for any other file (STL, OBJ), Pinocchio's triangles are drawn in the URDF colour.
* A URDF ``<material>`` on the visual (Pinocchio's ``overrideMaterial``) wins over the
  file's colours.
* Normals: each corner averages the area-weighted normals of the faces around its vertex
  that are within :data:`CREASE_DEG` of its own face (edges sharper than that stay sharp).
"""

from __future__ import annotations

import functools
import math
import pathlib
import uuid
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["CREASE_DEG", "BufferGeometry", "ViewMesh", "collada_groups", "smooth_normals",
           "triangle_mesh", "view_mesh"]

#: Faces meeting at a sharper angle than this keep separate normals (a crease) [deg].
CREASE_DEG = 40.0
_WELD = 1e-7     # vertices closer than this are one vertex for the normals [m]
_BBOX_TOL = 1e-4  # Collada vs Pinocchio bounding box, relative to the mesh size


@dataclass(frozen=True)
class ViewMesh:
    """An indexed triangle mesh to draw.

    Attributes:
        vertices: (N, 3) positions in the geometry's frame [m], scale applied.
        normals: (N, 3) unit normals.
        colors: (N, 3) RGB in [0, 1].
        faces: (M, 3) vertex indices.
        source: ``"collada"`` (the file's materials) or ``"pinocchio"`` (the loaded
            triangles in one colour).
    """

    vertices: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    faces: np.ndarray
    source: str


class BufferGeometry:
    """A three.js ``BufferGeometry`` with positions, normals and vertex colours, for
    ``meshcat.geometry.Mesh`` (meshcat's ``TriangularMeshGeometry`` sends no normals).

    Colours are sent as normalised ``uint8`` (3 bytes a vertex instead of 12).
    """

    def __init__(self, mesh: ViewMesh) -> None:
        self.uuid = str(uuid.uuid1())
        self.mesh = mesh

    def intrinsic_transform(self) -> np.ndarray:
        return np.eye(4)

    def lower_in_object(self, object_data: dict[str, Any]) -> str:
        object_data.setdefault("geometries", []).append(self.lower(object_data))
        return self.uuid

    def lower(self, object_data: dict[str, Any]) -> dict[str, Any]:
        import umsgpack

        def pack(x: np.ndarray, code: int, kind: str, normalized: bool = False
                 ) -> dict[str, Any]:
            return {"itemSize": int(x.shape[1]), "type": kind,
                    "array": umsgpack.Ext(code, np.ascontiguousarray(x).tobytes()),
                    "normalized": normalized}

        m = self.mesh
        rgb = np.clip(np.rint(m.colors * 255.0), 0, 255).astype(np.uint8)
        return {
            "uuid": self.uuid,
            "type": "BufferGeometry",
            "data": {
                "attributes": {
                    "position": pack(m.vertices.astype(np.float32), 0x17, "Float32Array"),
                    "normal": pack(m.normals.astype(np.float32), 0x17, "Float32Array"),
                    "color": pack(rgb, 0x12, "Uint8Array", normalized=True),
                },
                "index": pack(m.faces.astype(np.uint32).reshape(-1, 1), 0x16, "Uint32Array"),
            },
        }


def view_mesh(go: Any) -> ViewMesh | None:
    """The mesh to draw for a Pinocchio ``GeometryObject``, or ``None`` if it is not a
    triangle mesh (a primitive: box, cylinder, …)."""
    import coal

    geom = go.geometry
    if not isinstance(geom, coal.BVHModelBase) or geom.num_tris == 0:
        return None
    verts = np.asarray(geom.vertices(), dtype=float).reshape(-1, 3)
    tri = np.array([[t[0], t[1], t[2]] for t in (geom.tri_indices(i)
                                                 for i in range(geom.num_tris))], dtype=np.int64)
    colour = np.asarray(go.meshColor, dtype=float)[:3]
    path = str(getattr(go, "meshPath", "") or "")
    if not go.overrideMaterial and path.lower().endswith(".dae"):
        scale = np.asarray(go.meshScale, dtype=float)
        try:
            stamp = pathlib.Path(path).stat().st_mtime_ns
        except OSError:
            stamp = -1
        groups = _collada_cached(path, stamp)
        if groups:
            tris = np.concatenate([g for g, _ in groups]) * scale
            lo, hi = verts.min(axis=0), verts.max(axis=0)
            tol = _BBOX_TOL * max(float(np.max(hi - lo)), 1e-3)
            if (np.max(np.abs(tris.reshape(-1, 3).min(axis=0) - lo)) < tol
                    and np.max(np.abs(tris.reshape(-1, 3).max(axis=0) - hi)) < tol):
                cols = np.concatenate([np.broadcast_to(np.asarray(c, float), (len(g), 3))
                                       for g, c in groups])
                return _compact(tris, cols, "collada")
    tris = verts[tri]
    return _compact(tris, np.broadcast_to(colour, (len(tris), 3)), "pinocchio")


def triangle_mesh(tris: np.ndarray, rgb: np.ndarray) -> ViewMesh:
    """A :class:`ViewMesh` of a triangle soup (M, 3, 3) [m] in one colour ``rgb`` (0..1)."""
    tris = np.asarray(tris, dtype=float).reshape(-1, 3, 3)
    return _compact(tris, np.broadcast_to(np.asarray(rgb, float), (len(tris), 3)), "pinocchio")


def _compact(tris: np.ndarray, face_colors: np.ndarray, source: str) -> ViewMesh:
    """Indexed mesh of a triangle soup: corners with equal position, normal and colour are
    one vertex."""
    normals = smooth_normals(tris)
    pos = tris.reshape(-1, 3)
    nrm = normals.reshape(-1, 3)
    col = np.repeat(np.asarray(face_colors, dtype=float), 3, axis=0)
    key = np.concatenate([np.rint(pos / _WELD), np.rint(nrm * 1e4), np.rint(col * 255.0)],
                         axis=1).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return ViewMesh(pos[first].astype(np.float32), nrm[first].astype(np.float32),
                    col[first].astype(np.float32),
                    inverse.reshape(-1, 3).astype(np.uint32), source)


def smooth_normals(tris: np.ndarray, crease_deg: float = CREASE_DEG) -> np.ndarray:
    """Per-corner normals of a triangle soup, (M, 3, 3) → (M, 3, 3) unit vectors.

    A corner's normal is the sum of the area-weighted normals of the faces sharing its
    vertex (positions equal to :data:`_WELD` m) whose normal is within ``crease_deg`` of its
    own face's; a degenerate face gets its neighbours' normal (or +z alone).
    """
    tris = np.asarray(tris, dtype=float)
    m = len(tris)
    if m == 0:
        return np.zeros((0, 3, 3))
    cross = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])  # |.| = 2 area
    length = np.linalg.norm(cross, axis=1)
    unit = np.where(length[:, None] > 0.0, cross / np.maximum(length, 1e-300)[:, None], 0.0)
    # welded vertex of every corner, corners grouped by vertex
    pos = tris.reshape(-1, 3)
    _, vid = np.unique(np.rint(pos / _WELD).astype(np.int64), axis=0, return_inverse=True)
    vid = vid.reshape(-1)
    face = np.repeat(np.arange(m), 3)
    order = np.argsort(vid, kind="stable")
    counts = np.bincount(vid)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    # every (corner, corner of the same vertex) pair
    k = counts[vid[order]]                      # group size of each sorted corner
    owner = np.repeat(order, k)                 # corner receiving
    offs = np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)
    partner = order[np.repeat(starts[vid[order]], k) + offs]
    fo, fp = face[owner], face[partner]
    keep = np.einsum("ij,ij->i", unit[fo], unit[fp]) >= math.cos(math.radians(crease_deg))
    keep |= fo == fp
    contrib = cross[fp[keep]]
    acc = np.stack([np.bincount(owner[keep], weights=contrib[:, d], minlength=3 * m)
                    for d in range(3)], axis=1)
    norm = np.linalg.norm(acc, axis=1)
    out = np.where(norm[:, None] > 0.0, acc / np.maximum(norm, 1e-300)[:, None], 0.0)
    bad = norm <= 0.0
    if np.any(bad):  # degenerate faces alone at their vertex
        out[bad] = np.array([0.0, 0.0, 1.0])
    return out.reshape(m, 3, 3)


# --------------------------------------------------------------------------------------
# Collada
# --------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=64)
def _collada_cached(path: str, stamp: int
                    ) -> tuple[tuple[np.ndarray, tuple[float, float, float]], ...]:
    """:func:`collada_groups` of a file, cached by path and modification time ``stamp``;
    ``()`` for a file that cannot be read or parsed."""
    try:
        return tuple(collada_groups(pathlib.Path(path)))
    except (OSError, ET.ParseError, ValueError, KeyError, IndexError):
        return ()


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(el: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in el if _local(c.tag) == name]


def _child(el: ET.Element, name: str) -> ET.Element | None:
    found = _children(el, name)
    return found[0] if found else None


def _floats(text: str | None) -> np.ndarray:
    return np.array((text or "").split(), dtype=float)


def collada_groups(path: pathlib.Path) -> list[tuple[np.ndarray, tuple[float, float, float]]]:
    """Triangles of a Collada file by material: ``[(tris (M, 3, 3) [m], rgb), …]``.

    Every geometry instanced by the file's visual scene, with its node transforms and the
    asset's unit applied; a group whose material has no diffuse colour (a texture) is grey
    0.7. ``<lines>`` and other non-triangle primitives are skipped.
    """
    root = ET.parse(path).getroot()
    by_id: dict[str, ET.Element] = {}
    for el in root.iter():
        ident = el.get("id")
        if ident is not None:
            by_id[ident] = el
    unit = 1.0
    asset = _child(root, "asset")
    if asset is not None and (u := _child(asset, "unit")) is not None:
        unit = float(u.get("meter", "1"))

    def ref(url: str | None) -> ET.Element | None:
        return by_id.get((url or "").lstrip("#"))

    def material_rgb(material_url: str | None) -> tuple[float, float, float]:
        mat = ref(material_url)
        inst = _child(mat, "instance_effect") if mat is not None else None
        effect = ref(inst.get("url")) if inst is not None else None
        if effect is not None:
            for el in effect.iter():
                if _local(el.tag) == "diffuse":
                    col = _child(el, "color")
                    if col is not None:
                        c = _floats(col.text)
                        return (float(c[0]), float(c[1]), float(c[2]))
        return (0.7, 0.7, 0.7)

    scene = _child(root, "scene")
    ivs = _child(scene, "instance_visual_scene") if scene is not None else None
    vscene = ref(ivs.get("url")) if ivs is not None else None
    if vscene is None:
        lib = _child(root, "library_visual_scenes")
        vscene = _child(lib, "visual_scene") if lib is not None else None
    if vscene is None:
        return []
    out: list[tuple[np.ndarray, tuple[float, float, float]]] = []

    def walk(node: ET.Element, parent: np.ndarray) -> None:
        M = parent.copy()
        for el in node:
            name = _local(el.tag)
            if name == "matrix":
                M = M @ _floats(el.text).reshape(4, 4)
            elif name == "translate":
                T = np.eye(4)
                T[:3, 3] = _floats(el.text)[:3]
                M = M @ T
            elif name == "rotate":
                x, y, z, deg = _floats(el.text)[:4]
                M = M @ _rotation(np.array([x, y, z]), math.radians(deg))
            elif name == "scale":
                M = M @ np.diag([*_floats(el.text)[:3], 1.0])
        for el in node:
            name = _local(el.tag)
            if name == "instance_geometry":
                geometry = ref(el.get("url"))
                if geometry is not None:
                    bound: dict[str, str] = {}
                    for im in el.iter():
                        if _local(im.tag) == "instance_material":
                            bound[im.get("symbol", "")] = im.get("target", "")
                    for tris, symbol in _mesh_triangles(geometry, ref):
                        pts = tris.reshape(-1, 3) @ M[:3, :3].T + M[:3, 3]
                        rgb = material_rgb(bound.get(symbol or "", "#" + (symbol or "")))
                        out.append((unit * pts.reshape(-1, 3, 3), rgb))
            elif name == "node":
                walk(el, M)
            elif name == "instance_node":
                target = ref(el.get("url"))
                if target is not None:
                    walk(target, M)

    for node in _children(vscene, "node"):
        walk(node, np.eye(4))
    return [(t, c) for t, c in out if len(t)]


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    n = axis / max(float(np.linalg.norm(axis)), 1e-300)
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    R = np.eye(4)
    R[:3, :3] = np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)
    return R


def _mesh_triangles(geometry: ET.Element, ref: Any) -> list[tuple[np.ndarray, str | None]]:
    """``[(tris (M, 3, 3), material symbol), …]`` of one ``<geometry><mesh>``."""
    mesh = _child(geometry, "mesh")
    if mesh is None:
        return []
    out: list[tuple[np.ndarray, str | None]] = []

    def positions(source_url: str | None) -> np.ndarray:
        el = ref(source_url)
        if el is not None and _local(el.tag) == "vertices":
            for inp in _children(el, "input"):
                if inp.get("semantic") == "POSITION":
                    el = ref(inp.get("source"))
                    break
        if el is None:
            raise KeyError(source_url)
        arr = _floats(_child(el, "float_array").text)  # type: ignore[union-attr]
        stride = 3
        tc = _child(el, "technique_common")
        acc = _child(tc, "accessor") if tc is not None else None
        if acc is not None:
            stride = int(acc.get("stride", "3"))
        return arr.reshape(-1, stride)[:, :3]

    for prim in mesh:
        kind = _local(prim.tag)
        if kind not in ("triangles", "polylist"):
            continue
        inputs = _children(prim, "input")
        if not inputs:
            continue
        stride = max(int(i.get("offset", "0")) for i in inputs) + 1
        vin = next((i for i in inputs if i.get("semantic") == "VERTEX"), None)
        p_el = _child(prim, "p")
        if vin is None or p_el is None:
            continue
        idx = np.array((p_el.text or "").split(), dtype=np.int64).reshape(-1, stride)
        corners = idx[:, int(vin.get("offset", "0"))]
        pts = positions(vin.get("source"))
        if kind == "polylist":
            vc_el = _child(prim, "vcount")
            vcount = np.array((vc_el.text or "").split() if vc_el is not None else [],
                              dtype=np.int64)
            if vcount.size == 0:
                continue
            starts = np.concatenate([[0], np.cumsum(vcount)[:-1]])
            fans = [np.stack([np.full(n - 2, s), s + np.arange(1, n - 1),
                              s + np.arange(2, n)], axis=1) for s, n in zip(starts, vcount,
                                                                             strict=True)
                    if n >= 3]
            if not fans:
                continue
            corners = corners[np.concatenate(fans).reshape(-1)]
        tri = corners.reshape(-1, 3)
        out.append((pts[tri], prim.get("material")))
    return out
