"""CIRC benchmark: plan_circ on a 90° arc of r = 0.1 m on the UR5; plan_lin on the chord and
the arc approximated by 8 LIN segments as the peers, in the same run; the same arc on the
Panda.

All rows move the UR5 from the same start configuration: ``plan_circ`` (the TCP on the arc,
centre mode, orientation fixed; the joint limits by a time stretch), ``plan_lin`` to the same
goal along the chord, and 8 ``plan_lin`` calls along the chords of the arc's 8 sub-arcs (a
polyline within r (1 − cos(π/32)) = 0.5 mm of the arc, stopping at each vertex). Times are
medians of ``--n`` runs (wall: ``time.perf_counter``; CPU: ``time.process_time``). The last
table plans ``--random`` arcs of the same size (90°, r = 0.1 m, random plane and start
configuration; arcs the UR5 cannot follow are drawn again) once each: median, p99 and max.
Limits: TCP 0.5 m/s, 2 m/s², 20 m/s³, 400 m/s⁴ (the tests' LIN limits), the UR5's joint
limits. Target (issue 19): plan_circ median ≤ 30 ms.

Run:  .venv/bin/python benchmarks/bench_circ.py [--n 30] [--random 40]
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import time

import numpy as np
import pinocchio as pin
from bench_lin import _CPU, LIMITS, _median_ms

from scurve_ptp import PathError, load_robot, plan_circ, plan_lin

R, PHI, SEGMENTS = 0.1, math.pi / 2, 8


def _arc_points(c: np.ndarray, e1: np.ndarray, e2: np.ndarray, k: int) -> np.ndarray:
    th = PHI * np.arange(k + 1) / k
    return c + R * (np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2)


def _polyline(robot, q0, oM0, pts):
    q, plans = q0, []
    for p in pts[1:]:
        plan = plan_lin(robot, pin.SE3(oM0.rotation, p), q, **LIMITS, collisions="ignore")
        plans.append(plan)
        q = plan.q_goal
    return plans


def _random_arcs(robot, n: int, seed: int) -> list[float]:
    rng = np.random.default_rng(seed)
    times: list[float] = []
    lo, hi = robot.lower, robot.upper
    while len(times) < n:
        q0 = rng.uniform(np.maximum(lo, -math.pi) + 0.3, np.minimum(hi, math.pi) - 0.3)
        oM0 = robot.fk(q0)
        n_ = rng.normal(size=3)
        n_ /= np.linalg.norm(n_)
        e1 = np.cross(n_, rng.normal(size=3))
        e1 /= np.linalg.norm(e1)
        c = oM0.translation - R * e1
        goal = pin.SE3(oM0.rotation, c + R * (math.cos(PHI) * e1
                                              + math.sin(PHI) * np.cross(n_, e1)))
        t0 = time.perf_counter()
        try:
            plan_circ(robot, goal, q0, center=c, orientation="fixed", **LIMITS,
                      collisions="ignore")
        except PathError:
            continue
        times.append((time.perf_counter() - t0) * 1e3)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=30, help="runs per row (median)")
    parser.add_argument("--random", type=int, default=40, help="random arcs of the last table")
    args = parser.parse_args()
    robot = load_robot("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = robot.fk(q0)
    n = np.array([0.0, 0.0, 1.0])
    e1 = np.array([1.0, 0.0, 0.0])
    c = oM0.translation - R * e1
    e2 = np.cross(n, e1)
    pts = _arc_points(c, e1, e2, SEGMENTS)
    goal = pin.SE3(oM0.rotation, pts[-1])

    t_circ, circ = _median_ms(lambda: plan_circ(robot, goal, q0, center=c, orientation="fixed",
                                                **LIMITS, collisions="ignore"), args.n)
    t_circ_c, circ_c = _median_ms(lambda: plan_circ(robot, goal, q0, center=c,
                                                    orientation="fixed", **LIMITS), args.n)
    t_eval, samples = _median_ms(lambda: circ.sample(1e-3), max(3, args.n // 3))
    t_lin, lin = _median_ms(lambda: plan_lin(robot, goal, q0, **LIMITS, collisions="ignore"),
                            args.n)
    t_poly, poly = _median_ms(lambda: _polyline(robot, q0, oM0, pts), max(3, args.n // 3))
    dev = circ.check.max_path_deviation
    panda = load_robot("panda")
    qp = panda.home
    oMp = panda.fk(qp)
    cp = oMp.translation - R * e1
    goal_p = pin.SE3(oMp.rotation, cp + R * (math.cos(PHI) * e1 + math.sin(PHI) * e2))
    t_panda, circ_p = _median_ms(lambda: plan_circ(panda, goal_p, qp, center=cp,
                                                   orientation="fixed", **LIMITS,
                                                   collisions="ignore"), max(3, args.n // 3))
    rnd = sorted(_random_arcs(robot, args.random, seed=19))

    print(f"UR5, 90° arc of r = 0.1 m (0.157 m); {platform.processor() or platform.machine()},"
          f" Python {platform.python_version()}; medians of {args.n} runs\n")
    print("| what | wall [ms] | CPU [ms] | motion duration [s] | off the arc [mm] | notes |")
    print("|---|---|---|---|---|---|")
    print(f"| plan_circ | {t_circ:.2f} | {_CPU[id(circ)]:.2f} | {circ.duration:.4f} | "
          f"{dev * 1e3:.2g} | λ = {circ.time_scale:.3f}, {circ.coefficients.shape[0]} "
          "Chebyshev terms, target ≤ 30 ms |")
    print(f"| plan_circ, collisions='avoid' (default) | {t_circ_c:.2f} | "
          f"{_CPU[id(circ_c)]:.2f} | {circ_c.duration:.4f} | | swept self-collision check: "
          f"{circ_c.collision_results[0].queries} queries |")
    print(f"| CircPlan.sample(1e-3) | {t_eval:.2f} | {_CPU[id(samples)]:.2f} | | | "
          f"{len(samples.t)} samples ({t_eval * 1e3 / len(samples.t):.1f} µs each) |")
    print(f"| plan_circ, Panda (7 joints), the same arc from home | {t_panda:.2f} | "
          f"{_CPU[id(circ_p)]:.2f} | {circ_p.duration:.4f} | | 256 walk intervals, 2 RK4 "
          "steps each (a redundant arm) |")
    print(f"| plan_lin on the chord (peer) | {t_lin:.2f} | {_CPU[id(lin)]:.2f} | "
          f"{lin.duration:.4f} | {R * (1 - math.cos(PHI / 2)) * 1e3:.1f} | the chord's middle |")
    print(f"| {SEGMENTS} × plan_lin along the arc (peer) | {t_poly:.2f} | {_CPU[id(poly)]:.2f} | "
          f"{sum(p.duration for p in poly):.4f} | "
          f"{R * (1 - math.cos(PHI / SEGMENTS / 2)) * 1e3:.1f} | stops at every vertex |")
    print(f"\nratio plan_circ / plan_lin: {t_circ / t_lin:.2f} (wall), "
          f"{_CPU[id(circ)] / _CPU[id(lin)]:.2f} (CPU); plan_circ / {SEGMENTS} × plan_lin: "
          f"{t_circ / t_poly:.2f} (wall)")
    q = np.percentile(rnd, [50, 99])
    print(f"\n{len(rnd)} random 90° arcs of r = 0.1 m (UR5, centre mode), one plan each: "
          f"median {q[0]:.2f} ms, p99 {q[1]:.2f} ms, max {rnd[-1]:.2f} ms "
          f"(mean {statistics.mean(rnd):.2f} ms)")


if __name__ == "__main__":
    main()
