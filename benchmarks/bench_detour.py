"""Benchmark of the detours (plan_ptp with a scene, collisions="avoid", detour on): success
rate, planning time and the detour's duration against its waypoints driven stop-and-go.

Run:  .venv/bin/python benchmarks/bench_detour.py                 (50 pairs per robot and scene)
      .venv/bin/python benchmarks/bench_detour.py --pairs 10      (a quick look)

UR5 and Panda (bundled limits), two scenes (tests/detour_harness.py): a wall 30 cm high
between start and goal (TCP low on either side, pointing down), and a shelf with four
compartments 30 x 35 cm, 30 cm deep (goal: the TCP 3-10 cm inside a compartment, pointing
in; start above or beside the shelf). Start and goal are free configurations solved by IK
near the robot's home branch; a pair is kept when its direct motion (plan_ptp's S-curve,
``detour=False``) is not proven free and a long OMPL run (RRTConnect, ``--long`` seconds,
another seed) finds a free path, so every pair counted has a known free path. Each kept
pair is then planned by ``plan_ptp(robot, q_goal, start=q_start, scene=...)`` with the
defaults (RRTConnect, 1 s per candidate).

Reported: success rate, median and p95 planning time (search, OMPL's simplification, the
waypoint pull and the final segment checks: ``plan.detour.planning_time``), the median
plan_ptp's CPU time (the process's, which the load of a shared machine inflates less), the
number of waypoints, and the detour's duration against the same waypoints driven
stop-and-go (``plan.detour.stop_and_go_duration``), the peer measured in the same run.
The probe column times the same waypoints with the sequence machinery's joint-space blends
(``blend_joint_waypoints``, the largest radius the swept check proves free, by halving), which
the detour cannot call yet (an import cycle, docs/architecture.md): what switching would give.
With ``--truth`` every detour also goes through the tests' exact-mesh dense ground truth
(tests/detour_harness.py: the URDF's own meshes, every joint step <= 1.5e-3 rad) and the
detours found in contact are counted. The machine is shared: the load average is printed.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

import detour_harness as H  # noqa: E402

from scurve_ptp import CollisionError, plan_ptp  # noqa: E402
from scurve_ptp.collision.swept import PeakVelocityTravel, check_swept  # noqa: E402
from scurve_ptp.motion.detour import search_path  # noqa: E402
from scurve_ptp.motion.sequence import blend_joint_waypoints  # noqa: E402
from scurve_ptp.robot.model import Limits  # noqa: E402

BLEND_SHRINKS = 4  # halvings of the probe's blend radius before an exact stop


def known_pairs(name: str, scene_name: str, n: int, rng: np.random.Generator, long: float
                ) -> tuple[list[tuple[np.ndarray, np.ndarray]], int]:
    """n pairs whose direct motion (``plan_ptp(..., detour=False)``) is refused and for
    which a long run finds a path; and how many such pairs the long run could not solve
    (dropped)."""
    r, sc = H.robot(name), H.scene(scene_name)
    pairs, dropped = [], 0
    while len(pairs) < n:
        qs, qg = H.random_pair(r, scene_name, sc, rng)
        try:  # the direct motion (the time-synchronised S-curve) proven free: no detour
            plan_ptp(r, qg, start=qs, scene=sc, detour=False)
            continue
        except CollisionError:
            pass
        found = search_path(r, qs, qg, sc, 0.0, planning_time=long,
                            seed=int(rng.integers(1000, 2**30)))
        if found.deltas is None:
            dropped += 1
            continue
        pairs.append((qs, qg))
    return pairs, dropped


def blended_probe(plan, sc) -> float:
    """Duration of the detour's waypoints blended by the sequence machinery
    (``blend_joint_waypoints``, joint-space radius half the shorter neighbouring segment,
    halved while the swept check of the whole blended motion does not prove it free, then
    an exact stop): what the blends would give once the detour can call them."""
    w = np.asarray(plan.detour.waypoints)
    seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
    radius = 0.5 * np.minimum(seg[:-1], seg[1:])
    for _ in range(BLEND_SHRINKS + 1):
        motion = blend_joint_waypoints(Limits(*plan.limits), w, radius, order=plan.order)
        travel = PeakVelocityTravel(np.asarray(motion.peaks)[:, 0] * (1 + 1e-9))
        res = check_swept(plan.robot, lambda t, m=motion: m.evaluate(t)[0], motion.duration,
                          travel, sc, 0.0, 20_000)
        if res.free is True:
            return float(motion.duration)
        radius = radius / 2
    return float(plan.duration)  # every blend an exact stop: the stop-and-go motion


def run(name: str, scene_name: str, n: int, seed: int, long: float, truth: bool = False
        ) -> list[str]:
    rng = np.random.default_rng(seed)
    r, sc = H.robot(name), H.scene(scene_name)
    t0 = time.perf_counter()
    pairs, dropped = known_pairs(name, scene_name, n, rng, long)
    prep = time.perf_counter() - t0
    ok, times, cpus, ratios, wps, fails, probes, misses = 0, [], [], [], [], [], [], 0
    for k, (qs, qg) in enumerate(pairs):
        c0 = time.process_time()
        try:
            plan = plan_ptp(r, qg, start=qs, scene=sc, seed=k)
        except CollisionError as exc:
            fails.append(str(exc)[:80])
            continue
        cpus.append(1e3 * (time.process_time() - c0))
        if plan.detour is None:  # cannot happen: the direct motion is blocked
            raise AssertionError("a blocked pair planned without a detour")
        ok += 1
        times.append(plan.detour.planning_time)
        ratios.append(plan.duration / plan.detour.stop_and_go_duration)
        wps.append(len(plan.detour.waypoints) - 2)
        probes.append(blended_probe(plan, sc) / plan.detour.stop_and_go_duration)
        if truth and H.exact_first_contact(name, sc, plan) is not None:
            misses += 1
    times_ms = sorted(1e3 * t for t in times)
    p95 = times_ms[min(len(times_ms) - 1, int(0.95 * len(times_ms)))] if times_ms else float("nan")
    med = statistics.median(times_ms) if times_ms else float("nan")
    return [name, scene_name, f"{len(pairs)} ({dropped} dropped)",
            f"{100.0 * ok / len(pairs):.0f} %",
            f"{med:.0f}", f"{p95:.0f}", f"{statistics.median(cpus) if cpus else float('nan'):.0f}",
            f"{statistics.median(wps) if wps else float('nan'):.0f}",
            f"{statistics.median(ratios) if ratios else float('nan'):.3f}",
            f"{max(ratios) if ratios else float('nan'):.3f}",
            f"{statistics.median(probes) if probes else float('nan'):.3f}", f"{prep:.0f}"] + (
                [f"{misses} of {ok}"] if truth else [])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pairs", type=int, default=50, help="pairs per robot and scene")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--long", type=float, default=10.0,
                    help="budget of the long run that proves a pair solvable [s]")
    ap.add_argument("--robots", default="ur5,panda")
    ap.add_argument("--scenes", default="wall,shelf")
    ap.add_argument("--truth", action="store_true",
                    help="also run the exact-mesh dense ground truth on every detour (slow)")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores\n")
    print(f"detours: {args.pairs} blocked pairs with a known free path per robot and scene, "
          "plan_ptp defaults (RRTConnect, 1 s per candidate)\n")
    hdr = ["robot", "scene", "pairs", "success", "median planning [ms]", "p95 [ms]",
           "median plan_ptp CPU [ms]",
           "waypoints (median)", "duration / stop-and-go (median)", "(max)",
           "blended probe / stop-and-go (median)", "pair search [s]"] + (
               ["ground truth: detours in contact"] if args.truth else [])
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---|" * len(hdr))
    for k, name in enumerate(args.robots.split(",")):
        for m, scene_name in enumerate(args.scenes.split(",")):
            row = run(name, scene_name, args.pairs, args.seed + 100 * k + m, args.long,
                      args.truth)
            print("| " + " | ".join(row) + " |", flush=True)
    print()


if __name__ == "__main__":
    main()
