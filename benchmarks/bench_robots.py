"""State-to-state speed under the bundled robots' own limits (UR5, Panda), same run.

Run:  .venv/bin/python benchmarks/bench_robots.py            (about 1-2 min)
      .venv/bin/python benchmarks/bench_robots.py --moves 50 (quicker)

Per robot: time-synchronised state-to-state plans of all its joints (UR5 6, Panda 7) with
``plan_joints``, 4th order (the robot's snap limits) and 3rd order on the same states, as a
user re-planning from a moving state would call it. Start and goal positions uniform in
[-pi, pi] rad; start velocity, acceleration and jerk uniform in +-0.8 of each joint's limits
(90 % of the moves) or one joint's start velocity 1.1-1.5x beyond its limit (10 %: a brake);
target velocity in +-0.5 and acceleration in +-0.3 of the limits (a target state that forces
an overshoot is drawn again). Prints median, p99 and max per call, the errors raised, and the
4th-order median as a multiple of the 3rd-order median on the same states (the issue's
target: median <= 3 ms, p99 <= 15 ms, max <= 50 ms, ratio <= 10x). The machine is shared: the
load average is printed with the table.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from scurve_ptp import InvalidInputError, load_robot, plan_joints


def states(rng, lim, n_moves, nv):
    """n_moves boundary states inside the limits (10 % with one joint beyond its v limit)."""
    out = []
    while len(out) < n_moves:
        v, a, j = lim.v, lim.a, lim.j
        q0 = rng.uniform(-math.pi, math.pi, nv)
        q1 = rng.uniform(-math.pi, math.pi, nv)
        v0 = rng.uniform(-0.8, 0.8, nv) * v
        a0 = rng.uniform(-0.8, 0.8, nv) * a
        j0 = rng.uniform(-0.8, 0.8, nv) * j
        if rng.random() < 0.1:
            k = rng.integers(nv)
            v0[k] = rng.choice([-1.0, 1.0]) * rng.uniform(1.1, 1.5) * v[k]
        v1 = rng.uniform(-0.5, 0.5, nv) * v
        a1 = rng.uniform(-0.3, 0.3, nv) * a
        if np.any(np.abs(v1) + a1 * a1 / (2 * j) > v):  # a target forcing an overshoot
            continue
        out.append(tuple(x.tolist() for x in (q0, q1, v0, a0, j0, v1, a1)))
    return out


def timed(lim, case, order):
    q0, q1, v0, a0, j0, v1, a1 = case
    s = lim.s.tolist() if order == 4 else None
    t0 = time.perf_counter()
    try:
        plan_joints(q0, q1, lim.v.tolist(), lim.a.tolist(), lim.j.tolist(), s, v0=v0, a0=a0,
                    j0=j0, v1=v1, a1=a1)
        err = None
    except InvalidInputError as e:
        err = str(e)
    return time.perf_counter() - t0, err


def fmt(x):
    return f"{x * 1e3:8.2f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=200, help="moves per robot")
    ap.add_argument("--seed", type=int, default=17)
    opts = ap.parse_args()
    rows = []
    slow = []
    for name in ("ur5", "panda"):
        robot = load_robot(name)
        lim = robot.limits
        rng = np.random.default_rng(opts.seed)
        cases = states(rng, lim, opts.moves, robot.nv)
        res = {}
        for order in (3, 4):
            ts, errs = [], []
            for c in cases:
                t, e = timed(lim, c, order)
                ts.append(t)
                if e is not None:
                    errs.append(e)
            res[order] = np.array(ts)
            if order == 4:
                worst = int(np.argmax(ts))
                slow.append((name, ts[worst], cases[worst]))
            rows.append((f"{name} ({robot.nv} joints), order {order}", res[order], len(errs),
                         errs[:1]))
        rows.append((f"{name}: 4th / 3rd order median", float(np.median(res[4]))
                     / float(np.median(res[3])), None, None))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"state to state, time sync, the bundled robots' limits; {opts.moves} moves each, "
          f"seed {opts.seed}; load {load:.2f}")
    print(f"{'':34s} {'median':>11s} {'p99':>11s} {'max':>11s}  errors")
    for label, t, n_err, first in rows:
        if n_err is None:
            print(f"{label:34s} {t:10.1f}x")
            continue
        print(f"{label:34s} {fmt(float(np.median(t)))} {fmt(float(np.percentile(t, 99)))} "
              f"{fmt(float(np.max(t)))}  {n_err}" + (f"  e.g. {first[0][:90]}" if first else ""))
    for name, t, case in slow:
        print(f"slowest 4th-order {name} move ({t * 1e3:.1f} ms): "
              f"v0={np.round(case[2], 3).tolist()} a0={np.round(case[3], 3).tolist()} "
              f"j0={np.round(case[4], 2).tolist()}")


if __name__ == "__main__":
    main()
