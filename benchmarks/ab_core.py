"""Same-run A/B of the core's hot paths: this checkout against another one.

Run:  git worktree add /tmp/before <commit>
      .venv/bin/python benchmarks/ab_core.py --before /tmp/before/src     (about 1 min)

Each round runs the same measurement in a fresh interpreter, once with the other checkout's
``src`` first on ``sys.path`` and once with this one, alternating (``--rounds``, default 3),
so that both see the same machine load. Prints one table of the best round per version.
Moves: 6 joints, start and goal uniform in [-3, 3] rad, UR5-class limits (as bench_core.py).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys

MEASURE = r"""
import json, timeit, numpy as np
from scurve_ptp import plan_joints, plan_joints_batch
rng = np.random.default_rng(0)
V = [3.15] * 3 + [3.2] * 3; A = [15.0] * 3 + [25.0] * 3
J = [150.0] * 3 + [250.0] * 3; S = [3000.0] * 3 + [5000.0] * 3
q0s = rng.uniform(-3, 3, (200, 6)).tolist(); q1s = rng.uniform(-3, 3, (200, 6)).tolist()
def per_call(order, sync):
    s = S if order == 4 else None
    def f():
        for a, b in zip(q0s, q1s):
            plan_joints(a, b, V, A, J, s, sync=sync)
    return min(timeit.repeat(f, number=5, repeat=7)) / 1000
Q0 = rng.uniform(-3, 3, (100000, 6)); Q1 = rng.uniform(-3, 3, (100000, 6))
tr = plan_joints(q0s[0], q1s[0], V, A, J, S)
print(json.dumps({
    "plan_joints 6-DoF 4th order, time sync": per_call(4, "time"),
    "plan_joints 6-DoF 3rd order, time sync": per_call(3, "time"),
    "plan_joints 6-DoF 4th order, phase sync": per_call(4, "phase"),
    "plan_joints_batch 100,000 x 6-DoF, 4th order": min(timeit.repeat(
        lambda: plan_joints_batch(Q0, Q1, V, A, J, S), number=1, repeat=5)),
    "sample(1e-3) of one 6-DoF trajectory": min(timeit.repeat(
        lambda: tr.sample(1e-3), number=20, repeat=5)) / 20,
}))
"""


def run(src: str | None) -> dict[str, float]:
    env = dict(os.environ)
    if src:
        env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-c", MEASURE], env=env, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def fmt(x: float) -> str:
    return f"{x * 1e6:.2f} µs" if x < 1e-3 else f"{x * 1e3:.1f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="the other checkout's src folder")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    here = str(pathlib.Path(__file__).resolve().parents[1] / "src")
    best: dict[str, dict[str, float]] = {"before": {}, "after": {}}
    for _ in range(args.rounds):
        for name, src in (("before", args.before), ("after", here)):
            for k, v in run(src).items():
                best[name][k] = min(v, best[name].get(k, float("inf")))
    print(f"load average {os.getloadavg()[0]:.2f}; best of {args.rounds} alternating rounds\n")
    print("| case | before | after | after / before |")
    print("|---|---:|---:|---:|")
    for k, b in best["before"].items():
        a = best["after"][k]
        print(f"| {k} | {fmt(b)} | {fmt(a)} | {a / b:.2f} |")


if __name__ == "__main__":
    main()
