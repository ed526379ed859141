"""What the viewer draws of a plan's collision check: the obstacles and the closest pair.

* The plan's obstacles (``plan.scene``, a :class:`~scurve_ptp.motion.base.MotionPlan` option)
  under :data:`SCENE_NODE`, semi-transparent (:data:`OBSTACLE_OPACITY`): boxes, spheres,
  cylinders and capsules as meshcat geometry, a mesh as its file's triangles, a plane as a
  thin square patch of :data:`PLANE_SIZE` about the robot's base, on its solid side.
* The closest pair of the check (``plan.check.min_distance_pair`` at
  ``min_distance_time``): a segment between the two nearest points with a sphere at each end
  (:data:`CLOSEST_NODE`), and the pair's robot links as their checked convex hulls,
  highlighted and animated with the robot (:data:`HIGHLIGHT_NODE`; a primitive link is drawn
  as itself, a cylinder as the capsule around it).
* The first contact (``plan.check.first_contact``): a red sphere at the TCP position at that
  time and one at the contact point (:data:`CONTACT_NODE`).

The check (lazy, ~10 ms and more) is computed only for a plan with a scene or whose
``collisions`` option is not ``"ignore"``.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..motion.base import MotionPlan, plan_option

__all__ = ["CLOSEST_COLOR", "CLOSEST_NODE", "CONTACT_COLOR", "CONTACT_NODE", "HIGHLIGHT_NODE",
           "OBSTACLE_COLOR", "OBSTACLE_OPACITY", "PLANE_COLOR", "PLANE_SIZE", "SCENE_NODE",
           "CollisionMarks", "capsule_triangles", "draw_collisions", "node_name",
           "wants_check"]

SCENE_NODE = "scurve_ptp/scene"
CLOSEST_NODE = "scurve_ptp/closest"
CONTACT_NODE = "scurve_ptp/contact"
HIGHLIGHT_NODE = "scurve_ptp/highlight"

OBSTACLE_OPACITY = 0.35
OBSTACLE_COLOR = 0xE0302A   # red
PLANE_COLOR = 0x8A9AA8      # grey-blue
CLOSEST_COLOR = 0xFFB000    # amber
CONTACT_COLOR = 0xFF0000
PLANE_SIZE = 3.0            # edge of the square patch drawn for a plane [m]
_PLANE_THICKNESS = 0.01     # [m]
_MARK_RADIUS = 0.012        # closest-point spheres [m]
_CONTACT_RADIUS = 0.02      # contact spheres [m]


class CollisionMarks(NamedTuple):
    """What :func:`draw_collisions` sent.

    Attributes:
        obstacles: Scene paths of the obstacles drawn.
        note: The caption's collision note ("" when nothing was checked), e.g.
            ``"contact forearm_link_0 / box at t = 0.420 s"`` or
            ``"closest 8.1 mm (upper_arm_link_0 / pillar) at t = 1.141 s"``.
        closest: The two nearest points of the closest pair at its time (world [m]), or
            ``None``.
        contact_tcp: The TCP position at the first contact [m], or ``None``.
        highlights: ``(scene path, joint id, placement in the joint frame)`` of the
            highlighted links, animated with the robot.
        points: (N, 3) points of the bounded obstacles, for the camera's box [m].
    """

    obstacles: list[str]
    note: str
    closest: tuple[np.ndarray, np.ndarray] | None
    contact_tcp: np.ndarray | None
    highlights: list[tuple[str, int, Any]]
    points: np.ndarray


def node_name(name: str) -> str:
    """A scene object's name as one meshcat path element (no ``/``)."""
    return name.replace("/", "_") or "_"


def _material(color: int, opacity: float = OBSTACLE_OPACITY, vertex_colors: bool = False
              ) -> Any:
    import meshcat.geometry as mg

    return mg.MeshPhongMaterial(color=0xFFFFFF if vertex_colors else color, opacity=opacity,
                                transparent=opacity < 1.0, vertexColors=vertex_colors,
                                shininess=20, depthWrite=opacity >= 1.0)


def _rgb(color: int) -> np.ndarray:
    return np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255], float) / 255.0


def _mesh_object(tris: np.ndarray, color: int, opacity: float) -> Any:
    import meshcat.geometry as mg

    from .meshes import BufferGeometry, triangle_mesh

    mesh = triangle_mesh(tris, _rgb(color))
    return mg.Mesh(BufferGeometry(mesh), _material(color, opacity, vertex_colors=True))


def capsule_triangles(radius: float, length: float, n: int = 24) -> np.ndarray:
    """Triangles (M, 3, 3) of a capsule along z, centred: ``radius``, axis ``length`` [m]."""
    rings = []  # (z, r) from the bottom pole to the top pole
    half = n // 4
    for k in range(half + 1):  # bottom hemisphere
        a = -0.5 * math.pi + 0.5 * math.pi * k / half
        rings.append((-0.5 * length + radius * math.sin(a), radius * math.cos(a)))
    for k in range(half + 1):  # top hemisphere
        a = 0.5 * math.pi * k / half
        rings.append((0.5 * length + radius * math.sin(a), radius * math.cos(a)))
    phi = np.linspace(0.0, 2.0 * math.pi, n + 1)
    pts = np.array([[[r * math.cos(p), r * math.sin(p), z] for p in phi] for z, r in rings])
    tris = []
    for i in range(len(rings) - 1):
        for j in range(n):
            a, b = pts[i, j], pts[i, j + 1]
            c, d = pts[i + 1, j], pts[i + 1, j + 1]
            tris.append([a, b, d])
            tris.append([a, d, c])
    arr = np.array(tris)
    area = np.linalg.norm(np.cross(arr[:, 1] - arr[:, 0], arr[:, 2] - arr[:, 0]), axis=1)
    return arr[area > 1e-12]


def _bvh_triangles(bvh: Any) -> np.ndarray:
    verts = np.asarray(bvh.vertices(), dtype=float).reshape(-1, 3)
    tri = np.array([[t[0], t[1], t[2]] for t in (bvh.tri_indices(i)
                                                 for i in range(bvh.num_tris))], dtype=np.int64)
    return verts[tri]


def _box_triangles(half: np.ndarray) -> np.ndarray:
    """Triangles (12, 3, 3) of a box of half sides ``half``, centred [m]."""
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    quads = ((0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3))
    faces = [f for a, b, c, d in quads for f in ((a, b, c), (a, c, d))]
    return (corners * np.asarray(half, float))[np.array(faces)]


def _convex_triangles(convex: Any) -> np.ndarray | None:
    """Triangles of a coal ``Convex`` (a hull), a box, sphere, capsule or cylinder; ``None``
    for another geometry."""
    import coal

    if isinstance(convex, coal.Box):
        return _box_triangles(np.asarray(convex.halfSide, float))
    if isinstance(convex, coal.Sphere):
        return capsule_triangles(float(convex.radius), 0.0)
    if isinstance(convex, coal.Capsule | coal.Cylinder):  # a cylinder drawn as its capsule
        return capsule_triangles(float(convex.radius), 2.0 * float(convex.halfLength))
    if not (hasattr(convex, "points") and hasattr(convex, "num_polygons")):
        return None
    pts = np.asarray(convex.points(), dtype=float).reshape(-1, 3)
    faces = []
    for i in range(int(convex.num_polygons)):
        poly = convex.polygons(i)
        faces.append([poly[0], poly[1], poly[2]])
    if not faces:
        return None
    return pts[np.asarray(faces, dtype=np.int64)]


def _rotation_z_to(n: np.ndarray) -> np.ndarray:
    """A rotation taking +z to the unit vector ``n``."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, n)
    c = float(np.dot(z, n))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + K + K @ K * (1.0 / (1.0 + c))


def _draw_obstacle(vis: Any, path: str, obj: Any, base: np.ndarray) -> np.ndarray:
    """Send one obstacle; its points for the camera box (none for a plane)."""
    import meshcat.geometry as mg

    M = np.asarray(obj.placement.homogeneous, dtype=float)
    p = obj.params
    local: np.ndarray
    if obj.kind == "box":
        size = np.asarray(p["size"], float)
        vis[path].set_object(mg.Box(size.tolist()), _material(OBSTACLE_COLOR))
        local = 0.5 * size * np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                       for sz in (-1, 1)])
    elif obj.kind == "sphere":
        r = float(p["radius"])
        vis[path].set_object(mg.Sphere(r), _material(OBSTACLE_COLOR))
        local = r * np.vstack([np.eye(3), -np.eye(3)])
    elif obj.kind == "cylinder":
        r, ln = float(p["radius"]), float(p["length"])
        vis[path].set_object(mg.Cylinder(ln, r), _material(OBSTACLE_COLOR))
        Rx = np.eye(4)  # meshcat's cylinder is along its y axis; ours along z
        Rx[1:3, 1:3] = [[0.0, -1.0], [1.0, 0.0]]
        local = np.array([[x, y, z] for x in (-r, r) for y in (-r, r)
                          for z in (-0.5 * ln, 0.5 * ln)])
        vis[path].set_transform(M @ Rx)
        return local @ M[:3, :3].T + M[:3, 3]
    elif obj.kind == "capsule":
        r, ln = float(p["radius"]), float(p["length"])
        tris = capsule_triangles(r, ln)
        vis[path].set_object(_mesh_object(tris, OBSTACLE_COLOR, OBSTACLE_OPACITY))
        local = tris.reshape(-1, 3)
    elif obj.kind == "mesh":
        import coal

        found: np.ndarray | None
        try:
            bvh = coal.MeshLoader().load(str(p["path"]), np.asarray(p["scale"], float))
            found = _bvh_triangles(bvh)
        except (ValueError, RuntimeError, OSError):  # the file went away: draw its hull
            found = _convex_triangles(obj.geometry)
        if found is None or len(found) == 0:
            return np.zeros((0, 3))
        vis[path].set_object(_mesh_object(found, OBSTACLE_COLOR, OBSTACLE_OPACITY))
        local = found.reshape(-1, 3)
    elif obj.kind == "plane":
        n = np.asarray(p["normal"], float)
        off = float(p["offset"])
        centre = base - (float(n @ base) - off) * n - 0.5 * _PLANE_THICKNESS * n
        T = np.eye(4)
        T[:3, :3] = _rotation_z_to(n)
        T[:3, 3] = centre
        vis[path].set_object(mg.Box([PLANE_SIZE, PLANE_SIZE, _PLANE_THICKNESS]),
                             _material(PLANE_COLOR))
        vis[path].set_transform(T)
        return np.zeros((0, 3))
    else:  # an unknown kind: nothing to draw
        return np.zeros((0, 3))
    vis[path].set_transform(M)
    return np.asarray(local @ M[:3, :3].T + M[:3, 3], dtype=float)


def _sphere(vis: Any, path: str, centre: np.ndarray, radius: float, color: int) -> None:
    import meshcat.geometry as mg

    vis[path].set_object(mg.Sphere(radius), _material(color, 1.0))
    T = np.eye(4)
    T[:3, 3] = centre
    vis[path].set_transform(T)


def wants_check(plan: MotionPlan) -> bool:
    """Whether the viewer computes ``plan.check`` for its collision marks."""
    return (plan_option(plan, "scene") is not None
            or plan_option(plan, "collisions") != "ignore")


def _nearest_points(robot: Any, scene: Any, pair: tuple[str, str], q: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, Any, list[int]] | None:
    """The nearest points of ``pair`` at ``q`` (world [m]), the world, and the indices of
    the pair's robot geometries in it; ``None`` if the pair is not in the world."""
    from ..collision.state import collision_world

    world = collision_world(robot, scene)
    try:
        k = world.pair_names.index(tuple(pair))
    except ValueError:
        return None
    data, gdata = world.new_data()
    world.place(np.asarray(q, dtype=float), data, gdata)
    p1, p2 = world.nearest_points(gdata, k)
    a, b = (int(i) for i in world.pairs[k])
    robots = [i for i in (a, b) if i < world.n_robot]
    return p1, p2, world, robots


def draw_collisions(vis: Any, plan: MotionPlan, base: np.ndarray) -> CollisionMarks:
    """Send the plan's obstacles and its collision marks (module docstring) to ``vis``;
    ``base`` [m] is where a plane's patch is centred (projected onto the plane)."""
    import meshcat.geometry as mg

    scene = plan_option(plan, "scene")
    paths: list[str] = []
    points = [np.zeros((0, 3))]
    if scene is not None:
        for obj in scene.objects:
            path = f"{SCENE_NODE}/{node_name(obj.name)}"
            points.append(_draw_obstacle(vis, path, obj, np.asarray(base, float)))
            paths.append(path)
    cloud = np.concatenate(points)
    if not wants_check(plan):
        return CollisionMarks(paths, "", None, None, [], cloud)
    check = plan.check
    pair = getattr(check, "min_distance_pair", None)
    contact = getattr(check, "first_contact", None)
    if pair is None and contact is None:
        note = "" if scene is None else "obstacles not checked"
        return CollisionMarks(paths, note, None, None, [], cloud)

    closest = None
    highlights: list[tuple[str, int, Any]] = []
    if pair is not None:
        t_min = float(check.min_distance_time)
        q = plan.evaluate(np.array([t_min]))[0][0]
        found = _nearest_points(plan.robot, scene, pair, q)
        if found is not None:
            p1, p2, world, robots = found
            closest = (p1, p2)
            _sphere(vis, f"{CLOSEST_NODE}/a", p1, _MARK_RADIUS, CLOSEST_COLOR)
            _sphere(vis, f"{CLOSEST_NODE}/b", p2, _MARK_RADIUS, CLOSEST_COLOR)
            seg = np.array([p1, p2], dtype=np.float32).T
            vis[f"{CLOSEST_NODE}/segment"].set_object(mg.LineSegments(
                mg.PointsGeometry(seg), mg.LineBasicMaterial(color=CLOSEST_COLOR, linewidth=3)))
            for i in robots:
                go = world.geom_model.geometryObjects[i]
                tris = _convex_triangles(go.geometry)
                if tris is None:
                    continue
                path = f"{HIGHLIGHT_NODE}/{node_name(go.name)}"
                vis[path].set_object(_mesh_object(tris, CLOSEST_COLOR, 0.45))
                highlights.append((path, int(go.parentJoint), go.placement.copy()))
    contact_tcp = None
    if contact is not None:
        t_c, cpair, q_c = contact
        contact_tcp = np.asarray(plan.robot.fk(np.asarray(q_c, float)).translation, float)
        _sphere(vis, f"{CONTACT_NODE}/tcp", contact_tcp, _CONTACT_RADIUS, CONTACT_COLOR)
        found = _nearest_points(plan.robot, scene, cpair, q_c)
        if found is not None:
            _sphere(vis, f"{CONTACT_NODE}/point", 0.5 * (found[0] + found[1]),
                    _CONTACT_RADIUS, CONTACT_COLOR)
        note = f"contact {cpair[0]} / {cpair[1]} at t = {float(t_c):.3f} s"
    else:
        assert pair is not None
        d = float(check.min_distance)
        note = (f"closest {d * 1e3:.1f} mm ({pair[0]} / {pair[1]}) at "
                f"t = {float(check.min_distance_time):.3f} s")
        if getattr(check, "collision_free", None) is None:
            note += ", not proven free"
    return CollisionMarks(paths, note, closest, contact_tcp, highlights, cloud)
