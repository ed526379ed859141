"""LIN benchmark: plan_lin on a 0.3 m UR5 line, its 1 kHz evaluation; plan_ptp as the peer.

Both planners move the UR5 from the same start configuration to the same goal pose, in the
same run: ``plan_lin`` (the TCP on the straight line, the joint limits by a time stretch) and
``plan_ptp`` (joint-space S-curves, 8 IK candidates). Times are medians of ``--n`` runs
(wall: ``time.perf_counter``; CPU: ``time.process_time``, which a shared, loaded machine
inflates less); the 1 kHz row is ``plan.sample(1e-3)`` (every configuration refined
onto the line by Newton). Targets (issue 11): plan_lin ≤ 20 ms.

Run:  .venv/bin/python benchmarks/bench_lin.py [--n 30]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from scurve_ptp import load_robot, plan_lin, plan_ptp

LIMITS = {"tcp_velocity": 0.5, "tcp_acceleration": 2.0, "tcp_jerk": 20.0, "tcp_snap": 400.0}


_CPU: dict[int, float] = {}  # id(result) -> median CPU time [ms] of the row


def _median_ms(fn: Callable[[], Any], n: int) -> tuple[float, Any]:
    """Median wall time [ms] of ``fn`` over ``n`` runs (its median CPU time into _CPU)."""
    out = fn()  # warm-up (caches, first-use imports)
    times, cpu = [], []
    for _ in range(n):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    _CPU[id(out)] = statistics.median(cpu) * 1e3
    return statistics.median(times) * 1e3, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=30, help="runs per row (median)")
    args = parser.parse_args()
    robot = load_robot("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    oM0 = robot.fk(q0)
    direction = np.array([0.1, 0.25, -0.12])
    direction *= 0.3 / np.linalg.norm(direction)
    oM1 = pin.SE3(oM0.rotation @ pin.exp3(np.array([0.0, 0.1, 0.2])),
                  oM0.translation + direction)

    # the geometry and timing of the line alone, then with its swept self-collision check
    t_lin, lin = _median_ms(lambda: plan_lin(robot, oM1, q0, **LIMITS, collisions="ignore"),
                            args.n)
    t_lin_c, lin_c = _median_ms(lambda: plan_lin(robot, oM1, q0, **LIMITS), args.n)
    t_eval, samples = _median_ms(lambda: lin.sample(1e-3), max(3, args.n // 3))
    t_ptp, ptp = _median_ms(lambda: plan_ptp(robot, oM1, q0, collisions="ignore"), args.n)
    t_ptp_c, ptp_c = _median_ms(lambda: plan_ptp(robot, oM1, q0), args.n)
    t_check, report = _median_ms(lambda: type(lin).check.func(lin), 3)  # uncached

    print(f"UR5, 0.3 m line with a 0.22 rad turn; {platform.processor() or platform.machine()},"
          f" Python {platform.python_version()}; medians of {args.n} runs\n")
    print("| what | wall [ms] | CPU [ms] | motion duration [s] | off the line [mm] | notes |")
    print("|---|---|---|---|---|---|")
    print(f"| plan_lin | {t_lin:.2f} | {_CPU[id(lin)]:.2f} | {lin.duration:.4f} | "
          f"{report.max_line_deviation * 1e3:.2g} | λ = {lin.time_scale:.3f}, "
          f"{lin.coefficients.shape[0]} Chebyshev terms, target ≤ 20 ms |")
    print(f"| plan_lin, collisions='avoid' (default) | {t_lin_c:.2f} | "
          f"{_CPU[id(lin_c)]:.2f} | {lin_c.duration:.4f} | | swept self-collision check: "
          f"{lin_c.collision_results[0].queries} queries |")
    print(f"| LinPlan.sample(1e-3) | {t_eval:.2f} | {_CPU[id(samples)]:.2f} | | | "
          f"{len(samples.t)} samples "
          f"({t_eval * 1e3 / len(samples.t):.1f} µs each) |")
    print(f"| LinPlan.check (FK report) | {t_check:.2f} | {_CPU[id(report)]:.2f} | | | "
          f"ok = {report.ok} |")
    print(f"| plan_ptp, collisions='ignore' (peer) | {t_ptp:.2f} | {_CPU[id(ptp)]:.2f} | "
          f"{ptp.duration:.4f} | {ptp.check.max_line_deviation * 1e3:.1f} | 8 IK candidates |")
    print(f"| plan_ptp, collisions='avoid' (peer, default) | {t_ptp_c:.2f} | "
          f"{_CPU[id(ptp_c)]:.2f} | {ptp_c.duration:.4f} | | |")
    print(f"\nratio plan_lin / plan_ptp: {t_lin / t_ptp:.2f} (wall), "
          f"{_CPU[id(lin)] / _CPU[id(ptp)]:.2f} (CPU)")


if __name__ == "__main__":
    main()
