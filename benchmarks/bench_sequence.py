"""Sequence benchmark: plan_sequence of a blended program vs planning its steps one by one.

Programs: a 10-step UR5 program (LIN and PTP, blend radii 0.02–0.06 m) and the Panda
pick-and-place cycle of ``examples/pick_and_place.toml`` (with its table and divider, swept
collision checks on). For each program and order, in the same run: the steps planned one by
one from the previous goal (``plan_ptp`` / ``plan_lin``, the peer: what stop-and-go costs),
and ``plan_sequence`` (the same plans, plus every blend: sphere crossings, the core's
state-to-state transitions, FK sampling of each blend, its swept check). Times are medians of
``--n`` runs (wall and CPU); the ratio is plan_sequence / one by one (target, issue 20:
<= 1.5 for the 10-step UR5 program). Cycle times: blended vs stop-and-go and the saving.

Run:  .venv/bin/python benchmarks/bench_sequence.py [--n 5] [--orders 3 4]
"""

from __future__ import annotations

import argparse
import pathlib
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from scurve_ptp import load_robot, plan_lin, plan_ptp
from scurve_ptp.motion.program import load_program
from scurve_ptp.motion.sequence import Step, lin, plan_sequence, ptp

LIN = {"tcp_velocity": 0.8, "tcp_acceleration": 4.0, "tcp_jerk": 40.0}
EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "pick_and_place.toml"


def ur5_program(robot: Any) -> tuple[np.ndarray, list[Step]]:
    """10 steps around a UR5 work cell: approaches and retreats as LIN, transfers as PTP."""
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])
    m0 = robot.fk(q0)

    def at(dx: float, dy: float, dz: float) -> Any:
        m = m0.copy()
        m.translation = m.translation + np.array([dx, dy, dz])
        return m

    steps = [
        lin(at(0.0, 0.0, -0.12), blend=0.0, **LIN),
        lin(at(0.0, 0.0, 0.0), blend=0.04, **LIN),
        ptp(at(0.12, 0.1, 0.0), blend=0.06),
        lin(at(0.12, 0.1, -0.12), blend=0.0, **LIN),
        lin(at(0.12, 0.1, 0.0), blend=0.04, **LIN),
        lin(at(0.12, -0.1, 0.05), blend=0.05, **LIN),
        ptp(at(-0.08, -0.12, 0.05), blend=0.06),
        lin(at(-0.08, -0.12, -0.08), blend=0.02, **LIN),
        lin(at(-0.08, 0.05, -0.08), blend=0.05, **LIN),
        ptp(q0),
    ]
    return q0, steps


def one_by_one(robot: Any, steps: list[Step], start: Any, options: dict[str, Any]) -> float:
    """The steps planned one by one (stop and go); returns the total duration."""
    total, prev = 0.0, start
    for s in steps:
        fn = plan_ptp if s.kind == "ptp" else plan_lin
        p = fn(robot, s.goal, prev, **options, **s.options)
        total += p.duration
        prev = p.q_goal
    return total


def _median_ms(fn: Callable[[], Any], n: int) -> tuple[float, float, Any]:
    out = fn()  # warm-up
    wall, cpu = [], []
    for _ in range(n):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=5, help="runs per row (median)")
    parser.add_argument("--orders", type=int, nargs="+", default=[3, 4])
    args = parser.parse_args()
    ur5 = load_robot("ur5")
    q0, steps = ur5_program(ur5)
    prog = load_program(EXAMPLE)
    panda = load_robot(prog.robot or "panda")
    cases = [("UR5, 10 steps", ur5, steps, q0, {"collisions": "ignore"}),
             ("Panda pick and place, 7 steps", panda, list(prog.steps), prog.start,
              dict(prog.options))]
    print(f"# {platform.python_implementation()} {platform.python_version()}, "
          f"{platform.machine()}, medians of {args.n} runs")
    print("| program | order | one by one [ms] | plan_sequence [ms] | ratio (wall) | "
          "ratio (CPU) | blends used | stop-and-go [s] | blended [s] | saving |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, robot, stp, start, opts in cases:
        for order in args.orders:
            o = {**opts, "order": order}
            w1, c1, sg = _median_ms(
                lambda r=robot, st=stp, s0=start, o=o: one_by_one(r, st, s0, o), args.n)
            w2, c2, plan = _median_ms(
                lambda r=robot, st=stp, s0=start, o=o: plan_sequence(r, st, s0, **o), args.n)
            assert abs(plan.stop_and_go_duration - sg) <= 1e-12 * sg
            used = sum(1 for s in plan.steps if s.blend_start is not None)
            asked = sum(1 for s in plan.steps[:-1] if s.blend_asked > 0)
            print(f"| {name} | {order} | {w1:.1f} | {w2:.1f} | {w2 / w1:.2f} | "
                  f"{c2 / c1:.2f} | {used} of {asked} | {sg:.4f} | {plan.duration:.4f} | "
                  f"{100 * plan.cycle_time_saving:.1f} % |")


if __name__ == "__main__":
    main()
