"""Benchmark of the swept (continuous) collision check against fixed-step sampling with the
same guarantee, measured in the same run; prints two markdown tables.

Run:  .venv/bin/python benchmarks/bench_collision.py                 (100 plans per robot)
      .venv/bin/python benchmarks/bench_collision.py --plans 200     (the README's numbers)
      .venv/bin/python benchmarks/bench_collision.py --static-only   (query costs only)
      .venv/bin/python benchmarks/bench_collision.py --many          (world build, many boxes)
      .venv/bin/python benchmarks/bench_collision.py --verdicts 2000 (hull vs exact verdicts)
      .venv/bin/python benchmarks/bench_collision.py --goals 200     (reachable goals planned)

UR5 and Panda, random ``plan_ptp`` moves (10 per scene) among 5 random boxes of 4-25 cm and a
table plane; start and goal-pose configurations collision-free, IK picks the fastest of 4
candidates (which may collide). Per plan: the swept check (exact monotone travel, clearance
0; hulls first, exact meshes where the hulls are close) — wall time and geometry queries
(hull and exact-mesh queries, each counted once; the exact ones also shown alone). Peer: for
the plans the swept check proves free, the fixed-step sampling that gives the same
certificate (all pairs at every sample on the hulls, the fewest uniform intervals for which
the largest pair travel between samples is below the smallest sampled distance, found by
doubling and bisection; only the final run is counted, as if the right step were known in
advance — flattering to sampling). Also the static query costs per configuration (best of 5
blocks). The machine is shared: the load average is printed.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import sys
import time

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

from collision_harness import (  # noqa: E402
    exact_distance,
    fixed_step_needed,
    random_plan,
    random_scene,
    robot,
    swept,
)

from scurve_ptp.collision.geometry import robot_geometry  # noqa: E402
from scurve_ptp.collision.state import collision_world, distance, in_collision  # noqa: E402
from scurve_ptp.collision.world import Scene  # noqa: E402


def _pct(xs: list[float], p: float) -> float:
    return float(np.percentile(np.asarray(xs, dtype=float), p)) if xs else float("nan")


def _med(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def run(name: str, n_plans: int, per_scene: int, seed: int) -> dict:
    r = robot(name)
    rng = np.random.default_rng(seed)
    rows, n_pairs = [], 0
    while len(rows) < n_plans:
        scene = random_scene(rng, r)
        w = collision_world(r, scene)
        n_pairs = w.n_pairs
        for _ in range(min(per_scene, n_plans - len(rows))):
            plan = random_plan(r, scene, rng)
            res = swept(r, scene, plan)
            row = {"free": res.free, "ms": res.elapsed * 1e3, "queries": res.queries,
                   "exact": res.exact_queries}
            if res.free:
                fs = fixed_step_needed(w, plan)
                if fs is not None:
                    row["fs_queries"], row["fs_ms"] = fs[1], fs[2] * 1e3
            rows.append(row)
    return {"rows": rows, "pairs": n_pairs}


def swept_table(robots: list[str], n_plans: int, per_scene: int, seed: int) -> None:
    print(f"swept check vs fixed-step sampling with the same guarantee: {n_plans} plans per "
          f"robot, {per_scene} per scene, 5 boxes + table, seed {seed}\n")
    hdr = ("robot", "pairs", "free/contact/not proven", "swept ms median", "p95",
           "free ms median", "contact ms median", "queries median", "exact-mesh queries median",
           "free: swept queries",
           "free: fixed-step queries", "query ratio median (min)", "free: fixed-step ms")
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---|" * len(hdr))
    for name in robots:
        out = run(name, n_plans, per_scene, seed)
        rows = out["rows"]
        free = [x for x in rows if x["free"] is True]
        cont = [x for x in rows if x["free"] is False]
        none = [x for x in rows if x["free"] is None]
        cmp_rows = [x for x in free if "fs_queries" in x]
        ratio = [x["fs_queries"] / x["queries"] for x in cmp_rows]
        cells = (
            name, str(out["pairs"]), f"{len(free)}/{len(cont)}/{len(none)}",
            f"{_med([x['ms'] for x in rows]):.2f}", f"{_pct([x['ms'] for x in rows], 95):.2f}",
            f"{_med([x['ms'] for x in free]):.2f}", f"{_med([x['ms'] for x in cont]):.2f}",
            f"{_med([x['queries'] for x in rows]):.0f}",
            f"{_med([x['exact'] for x in rows]):.0f}",
            f"{_med([x['queries'] for x in cmp_rows]):.0f}",
            f"{_med([x['fs_queries'] for x in cmp_rows]):.0f}",
            f"{_med(ratio):.1f}x ({min(ratio):.1f}x)" if ratio else "-",
            f"{_med([x['fs_ms'] for x in cmp_rows]):.2f}",
        )
        print("| " + " | ".join(cells) + " |")
    print()


def _best_us(fn, qs: list[np.ndarray], n: int, blocks: int = 5) -> float:
    """Best of ``blocks`` block averages [µs] (robust to other load on the machine)."""
    best = float("inf")
    for _ in range(blocks):
        t = time.perf_counter()
        for k in range(n):
            fn(qs[k % len(qs)])
        best = min(best, (time.perf_counter() - t) / n * 1e6)
    return best


def static_row(name: str, reps: int) -> list[str]:
    """One row of the static table: query costs for robot ``name`` [µs]."""
    r = robot(name)
    rng = np.random.default_rng(0)
    scene = random_scene(rng, r)
    w = collision_world(r, scene)
    qs = [r.random_configuration(rng) for _ in range(50)]
    hull = robot_geometry(r).geom_model
    mesh = r.collision_model.copy()  # the URDF meshes with the same pairs
    mesh.removeAllCollisionPairs()
    for p in hull.collisionPairs:
        mesh.addCollisionPair(pin.CollisionPair(p.first, p.second))
    md, mg = r.model.createData(), mesh.createData()
    hd, hg = r.model.createData(), hull.createData()
    costs = [
        _best_us(lambda q: in_collision(r, q, scene), qs, reps),
        _best_us(lambda q: in_collision(r, q, scene, 0.01), qs, reps // 4),
        _best_us(lambda q: distance(r, q, scene), qs, reps // 4),
        _best_us(lambda q: pin.computeCollisions(r.model, md, mesh, mg, q, False), qs,
                 reps // 4),
        _best_us(lambda q: pin.computeCollisions(r.model, hd, hull, hg, q, False), qs, reps),
        _best_us(lambda q: pin.computeDistances(r.model, md, mesh, mg, q), qs, 20),
        _best_us(lambda q: pin.computeDistances(r.model, hd, hull, hg, q), qs, reps),
    ]
    return [name, str(w.n_pairs), str(len(hull.collisionPairs)), *(f"{c:.1f}" for c in costs)]


def static_table(robots: list[str], reps: int) -> None:
    print("static query costs per configuration [µs] (best of 5 blocks), 5 boxes + table\n")
    hdr = ("robot", "pairs", "self pairs", "in_collision", "in_collision, clearance 1 cm",
           "distance", "self collision, meshes", "self collision, hulls",
           "self distance, meshes", "self distance, hulls")
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---|" * len(hdr))
    for name in robots:
        print("| " + " | ".join(static_row(name, reps)) + " |")
    print()


def many_table(counts: list[int]) -> None:
    """World build with many boxes: seconds to the first in_collision answer (the world is
    built then), and one more query, for boxes scattered over 40 m (50 near the robot)."""
    print("many boxes: world build + first in_collision, then one query (UR5)\n")
    print("| boxes | pairs | first in_collision s | next query ms |")
    print("|---|---|---|---|")
    r = robot("ur5")
    for n in counts:
        rng = np.random.default_rng(n)
        sc = Scene()
        pos = rng.uniform(-20, 20, (n, 3))
        pos[:50] = rng.uniform(-0.8, 0.8, (50, 3))
        for k, x in enumerate(pos):
            sc.add_box(f"b{k}", (0.05, 0.05, 0.05), (x, (0.0, 0.0, 0.0)))
        q = r.random_configuration(rng)
        t0 = time.perf_counter()
        in_collision(r, q, sc)
        t1 = time.perf_counter()
        in_collision(r, r.random_configuration(rng), sc)
        t2 = time.perf_counter()
        print(f"| {n} | {collision_world(r, sc).n_pairs} | {t1 - t0:.3f} | "
              f"{(t2 - t1) * 1e3:.2f} |")
    print()


def verdict_table(robots: list[str], n: int) -> None:
    """Random configurations (self-collision and 5 boxes + table): how many the hulls and the
    exact tier call colliding, against the ground truth's exact-mesh distance (harness)."""
    print(f"state verdicts on {n} random configurations per robot (5 boxes + table) against "
          "the exact-mesh ground truth\n")
    print("| robot | hulls: colliding | of which > 1 mm apart | exact: colliding | of which > 1 mm "
          "apart | exact: free but in contact | exact in_collision µs median |")
    print("|---|---|---|---|---|---|---|")
    for name in robots:
        r = robot(name)
        rng = np.random.default_rng(5)
        scene = random_scene(rng, r)
        hh = hf = eh = ef = miss = 0
        ts = []
        for _ in range(n):
            q = r.random_configuration(rng)
            truth = exact_distance(r, scene, q)
            hull = in_collision(r, q, scene, exact=False)
            t0 = time.perf_counter()
            hit = in_collision(r, q, scene)
            ts.append((time.perf_counter() - t0) * 1e6)
            hh += hull
            hf += hull and truth > 1e-3
            eh += hit
            ef += hit and truth > 1e-3
            miss += (not hit) and truth <= 0.0
        print(f"| {name} | {hh} | {hf} | {eh} | {ef} | {miss} | {_med(ts):.0f} |")
    print()


def goals_line(n: int) -> None:
    """``n`` random reachable UR5 goal poses (FK of random configurations free by the exact
    meshes, self-collision only) planned from home with 8 IK candidates, no detour: how many
    are planned, refused ("every IK solution collides") or have no candidate proven free."""
    from scurve_ptp import CollisionError, InvalidInputError, plan_ptp

    r = robot("ur5")
    rng = np.random.default_rng(7)
    planned = refused = blocked = k = 0
    while k < n:
        q = r.random_configuration(rng)
        if in_collision(r, q):
            continue
        k += 1
        try:
            plan_ptp(r, r.fk(q), start=r.home, candidates=8, seed=k, detour=False)
            planned += 1
        except InvalidInputError as exc:
            refused += exc.argument == "goal"
        except CollisionError:
            blocked += 1
    print(f"{n} random reachable UR5 goals from home: planned {planned}, refused (every IK "
          f"solution collides) {refused}, no candidate proven free {blocked}\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plans", type=int, default=100, help="plans per robot (default 100)")
    ap.add_argument("--per-scene", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--robots", default="ur5,panda")
    ap.add_argument("--reps", type=int, default=2000, help="static queries per block")
    ap.add_argument("--static-only", action="store_true")
    ap.add_argument("--many", action="store_true", help="only the many-boxes table")
    ap.add_argument("--goals", type=int, default=0, metavar="N",
                    help="only: N random reachable UR5 goals planned from home")
    ap.add_argument("--verdicts", type=int, default=0, metavar="N",
                    help="only the state-verdict table on N random configurations")
    args = ap.parse_args()
    robots = args.robots.split(",")
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores\n")
    if args.many:
        many_table([1000, 2000, 4000, 10000])
        return
    if args.verdicts:
        verdict_table(robots, args.verdicts)
        return
    if args.goals:
        goals_line(args.goals)
        return
    if not args.static_only:
        swept_table(robots, args.plans, args.per_scene, args.seed)
    static_table(robots, args.reps)


if __name__ == "__main__":
    main()
