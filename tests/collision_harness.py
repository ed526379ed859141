"""Helpers of the collision tests and benchmark: random scenes and plan_ptp moves, the dense
ground truth (Pinocchio's own collision check on a fine grid, independent of the swept check)
and fixed-step sampling with the swept check's guarantee."""

from __future__ import annotations

import functools
import math
import time

import coal
import numpy as np
import pinocchio as pin

from scurve_ptp import load_robot, plan_ptp
from scurve_ptp.collision.geometry import DIST_TOL_ABS, DIST_TOL_REL
from scurve_ptp.collision.state import CollisionWorld, collision_world, in_collision
from scurve_ptp.collision.swept import check_swept, monotone_travel
from scurve_ptp.collision.world import Scene
from scurve_ptp.motion.ptp import PTPPlan
from scurve_ptp.robot import Robot

DENSE_STEP = 1e-4  # [rad] the largest joint step of the dense ground truth


@functools.cache
def robot(name: str) -> Robot:
    """A bundled robot, loaded once per session."""
    return load_robot(name)


def random_scene(rng: np.random.Generator, r: Robot, n_boxes: int = 5) -> Scene:
    """A table plane (solid z <= 0) and boxes of edges 4-25 cm, 0.3-0.75 m from the base
    axis and 0-0.8 m high, none touching the robot at home."""
    sc = Scene()
    sc.add_plane("table", (0.0, 0.0, 1.0), 0.0)
    k = 0
    while k < n_boxes:
        radius = rng.uniform(0.3, 0.75)
        ang = rng.uniform(-math.pi, math.pi)
        xyz = (radius * math.cos(ang), radius * math.sin(ang), rng.uniform(0.0, 0.8))
        name = f"box{k}"
        sc.add_box(name, rng.uniform(0.04, 0.25, 3), (xyz, (0.0, 0.0, rng.uniform(-3.1, 3.1))))
        if in_collision(r, r.home, sc):
            sc.remove(name)
            continue
        k += 1
    return sc


def random_free_q(r: Robot, scene: Scene, rng: np.random.Generator) -> np.ndarray:
    """A random in-limit configuration free of collisions."""
    for _ in range(5000):
        q = r.random_configuration(rng)
        if not in_collision(r, q, scene):
            return q
    raise RuntimeError("no free configuration found")


def random_plan(r: Robot, scene: Scene, rng: np.random.Generator) -> PTPPlan:
    """A plan_ptp move from a free configuration to the pose of another free one (IK picks
    the fastest of 4 candidates, which need not be free)."""
    qa = random_free_q(r, scene, rng)
    qb = random_free_q(r, scene, rng)
    return plan_ptp(r, r.fk(qb), start=qa, candidates=4, seed=int(rng.integers(0, 2**31)),
                    collisions="ignore")  # the swept check under test is run by the test


def swept(r: Robot, scene: Scene | None, plan: PTPPlan, **kw):
    """The swept check of a PTP plan with the exact (monotone) travel."""
    return check_swept(r, lambda t: plan.evaluate(t)[0], plan.duration, monotone_travel(plan),
                       scene, **kw)


def exact_model(r: Robot, scene: Scene | None, hulls: bool = False) -> pin.GeometryModel:
    """The ground truth's geometry: the robot's own collision meshes (its URDF's BVH, not
    the hulls) and each obstacle's exact geometry (a mesh's BVH), with the world's pairs —
    placed by Pinocchio and tested by coal's collide, not by the distance tiers under test.
    ``hulls=True``: the same objects as convex hulls (a pre-filter: a configuration whose
    hulls are apart has its meshes apart)."""
    w = collision_world(r, scene)
    gm = pin.GeometryModel()
    for k, go in enumerate(r.collision_model.geometryObjects):
        ng = pin.GeometryObject(go)
        if hulls:
            ng.geometry = w.hulls[k]
        gm.addGeometryObject(ng)
    for obj in () if scene is None else scene.objects:
        geom = obj.exact if obj.exact is not None and not hulls else obj.geometry
        gm.addGeometryObject(pin.GeometryObject(obj.name, 0, 0, obj.placement, geom))
    assert [go.name for go in gm.geometryObjects] == list(w.names)
    for a, b in w.pairs.tolist():
        gm.addCollisionPair(pin.CollisionPair(a, b))
    return gm


def winding_number(triangles: np.ndarray, p: np.ndarray) -> float:
    """Generalised winding number of a closed triangle mesh around ``p`` (sum of the signed
    solid angles / 4π, Van Oosterom & Strackee 1983): ≈ 1 inside, ≈ 0 outside — an
    inside test independent of the ray parity the code under test uses."""
    a, b, c = (triangles[:, k] - p for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    num = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la
           + np.einsum("ij,ij->i", c, a) * lb)
    return float(np.sum(2.0 * np.arctan2(num, den)) / (4.0 * math.pi))


def _triangles(geom) -> np.ndarray | None:
    if not isinstance(geom, coal.BVHModelBase):
        return None
    v = np.asarray(geom.vertices(), dtype=float).reshape(-1, 3)
    tri = np.array([[t[0], t[1], t[2]] for t in (geom.tri_indices(i)
                                                 for i in range(geom.num_tris))])
    return v[tri]


def exact_distance(r: Robot, scene: Scene | None, q: np.ndarray) -> float:
    """Ground truth: the smallest exact-mesh distance at ``q`` over the world's pairs
    (Pinocchio's computeDistances on :func:`exact_model`), with 0 for a pair whose surfaces
    are apart but nested (a point of one — a mesh vertex, a primitive's centre — inside the
    other mesh by :func:`winding_number`)."""
    gm = exact_model(r, scene)
    data, gdata = r.model.createData(), gm.createData()
    pin.computeDistances(r.model, data, gm, gdata, np.asarray(q, dtype=float))
    gos = gm.geometryObjects
    best = math.inf
    for k, pair in enumerate(gm.collisionPairs):
        d = float(gdata.distanceResults[k].min_distance)
        if 0.0 < d < best:
            for i, j in ((pair.first, pair.second), (pair.second, pair.first)):
                outer = _triangles(gos[j].geometry)
                if outer is None:
                    continue
                inner = _triangles(gos[i].geometry)
                p_loc = np.zeros(3) if inner is None else inner[0, 0]
                p = gdata.oMg[j].actInv(gdata.oMg[i].act(p_loc))
                if winding_number(outer, np.asarray(p)) > 0.5:
                    d = 0.0
        best = min(best, d)
    return best


def dense_collision(r: Robot, scene: Scene | None, plan: PTPPlan, step: float = DENSE_STEP
                    ) -> float | None:
    """Ground truth: the first time in contact on a grid where every joint moves by at most
    ``step`` between samples, by ``pinocchio.computeCollisionsInParallel`` on the exact
    meshes (:func:`exact_model`), run where the hulls collide; None if none."""
    exact = pin.GeometryPool(r.model, exact_model(r, scene), 1)
    vmax = float(np.max(plan.limits.v))
    n = math.ceil(plan.duration * vmax / step) + 1
    ts = np.linspace(0.0, plan.duration, n + 1)
    pool = pin.GeometryPool(r.model, exact_model(r, scene, hulls=True), 1)
    prev = None
    for s in range(0, len(ts), 20000):
        tt = ts[s:s + 20000]
        q = plan.evaluate(tt)[0]
        qq = q if prev is None else np.vstack([prev[None, :], q])
        assert np.max(np.abs(np.diff(qq, axis=0))) <= step * (1 + 1e-9)
        prev = q[-1]
        hit = np.asarray(pin.computeCollisionsInParallel(1, pool, np.asfortranarray(q.T),
                                                         True, False))
        idx = np.flatnonzero(hit)
        if len(idx):
            hit = np.asarray(pin.computeCollisionsInParallel(
                1, exact, np.asfortranarray(q[idx].T), True, False))
            if hit.any():
                return float(tt[idx[int(np.argmax(hit))]])
    return None


def fixed_step_certificate(world: CollisionWorld, plan: PTPPlan, n: int
                           ) -> tuple[bool, int, float, float]:
    """Fixed-step sampling with the swept check's guarantee: n uniform intervals, all pairs
    at every sample; certified free when the largest pair travel over one interval is below
    the smallest (tolerance-reduced) sampled distance. Returns (certified, queries, seconds,
    min distance)."""
    t0 = time.perf_counter()
    qs = plan.evaluate(np.linspace(0.0, plan.duration, n + 1))[0]
    data, gdata = world.new_data()
    allp = np.arange(world.n_pairs)
    dmin = math.inf
    for q in qs:
        world.place(q, data, gdata)
        dmin = min(dmin, float(np.min(world.pair_distances(gdata, allp))))
    dq = np.abs(np.diff(qs, axis=0))  # monotone joints: the exact travel per interval
    dmax = float(np.max(world.pair_lever @ dq.T))
    safe = dmin - (DIST_TOL_ABS + DIST_TOL_REL * abs(dmin))
    return dmax < safe, world.n_pairs * (n + 1), time.perf_counter() - t0, dmin


def fixed_step_needed(world: CollisionWorld, plan: PTPPlan, n0: int = 4, n_max: int = 1 << 16
                      ) -> tuple[int, int, float] | None:
    """The fewest uniform intervals n for which :func:`fixed_step_certificate` certifies the
    plan (doubling from n0, then bisection); (n, queries, seconds) of that run, or None."""
    n, lo = n0, 0
    found = None
    while n <= n_max:
        ok, queries, secs, dmin = fixed_step_certificate(world, plan, n)
        if ok:
            found = (n, queries, secs)
            break
        if dmin <= 0:
            return None
        lo, n = n, n * 2
    if found is None:
        return None
    hi = n
    while hi - lo > 1:
        mid = (lo + hi) // 2
        ok, queries, secs, _ = fixed_step_certificate(world, plan, mid)
        if ok:
            hi, found = mid, (mid, queries, secs)
        else:
            lo = mid
    return found
