"""4th-order state-to-state durations against the minimum-time LP bound (the tests' oracle).

Run:  .venv/bin/python benchmarks/lp_ratio4.py            (8 seeds x 25 cases, ~10 min)
      .venv/bin/python benchmarks/lp_ratio4.py --quick    (2 seeds)

Random cases as in ``tests/test_state_to_state.py::_random4`` (states within 0.6 of the limits,
limits U(0.5, 2)); snap-dominated seeds draw smax = jmax * 10^U(-0.5, 0.3) /s, moderate ones
10^U(0.3, 2). Cases that need a brake are left out (the LP holds the limits from t = 0). The LP
(scipy HiGHS, piecewise-constant snap on 100 steps, bisection on T to 1e-4) has a resolution of
~0.5 %, so ratios slightly below 1 occur. Needs the test extras (scipy).
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import test_state_to_state as oracle  # noqa: E402  (the LP oracle and the case generator)

SEEDS = [(11, "snap-dominated"), (12, "moderate"), (21, "snap-dominated"), (22, "moderate"),
         (31, "snap-dominated"), (32, "moderate"), (41, "moderate"), (42, "snap-dominated")]
RANGES = {"snap-dominated": (-0.5, 0.3), "moderate": (0.3, 2.0)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cases", type=int, default=25)
    opts = ap.parse_args()
    seeds = SEEDS[:2] if opts.quick else SEEDS
    ratios: dict[str, list[float]] = {"snap-dominated": [], "moderate": []}
    worst = []
    for seed, kind in seeds:
        rng = np.random.default_rng(seed)
        for i in range(opts.cases):
            st, tg, lims, p = oracle._random4(rng, RANGES[kind])
            if p.n_brake:
                continue
            t_lp = oracle._lp_min_duration(st, tg, lims, p.duration, steps=100)
            if t_lp is None:
                continue
            r = p.duration / t_lp
            ratios[kind].append(r)
            if r > 1.10:
                worst.append((seed, i, r, p.kind))
    print("| snap limits | cases | median | p90 | max | above 1.10 |")
    print("|---|---|---|---|---|---|")
    for kind, rs in ratios.items():
        if rs:
            a = np.array(rs)
            print(f"| {kind} | {len(a)} | {np.median(a):.4f} | {np.percentile(a, 90):.4f} "
                  f"| {a.max():.4f} | {(a > 1.10).sum()} |")
    for seed, i, r, kind in worst:
        print(f"above 1.10: seed {seed} case {i}: {r:.4f} ({kind})")


if __name__ == "__main__":
    main()
