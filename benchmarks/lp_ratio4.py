"""4th-order state-to-state durations against the minimum-time LP bound (the tests' oracle).

Run:  .venv/bin/python benchmarks/lp_ratio4.py            (16 seeds x 25 cases, ~7 min)
      .venv/bin/python benchmarks/lp_ratio4.py --quick    (2 seeds)
      .venv/bin/python benchmarks/lp_ratio4.py --sweep 100 260   (the wider sweep, ~1 h)

Random cases as in ``tests/test_state_to_state.py::_random4`` (states within 0.6 of the limits,
limits U(0.5, 2)); snap-dominated seeds draw smax = jmax * 10^U(-0.5, 0.3) /s, moderate ones
10^U(0.3, 2), wide ones 10^U(-1, 3). Cases that need a brake are left out (the LP holds the
limits from t = 0). The LP (scipy HiGHS, piecewise-constant snap on 100 steps, bisection on T
to 1e-4) has a resolution of ~0.5 %, so ratios slightly below 1 occur. Second table: given
durations (FACTORS x the minimum) the planner reports blocked, and how many of those the LP
(150 steps) finds feasible: those are the planner's gaps (an LP-infeasible one is very likely,
not provably, physically blocked: the LP's piecewise-constant snap is a restriction). Needs the
test extras (scipy).
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

import scurve_ptp as sp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import test_state_to_state as oracle  # noqa: E402  (the LP oracle and the case generator)

SEEDS = [(11, "snap-dominated"), (12, "moderate"), (21, "snap-dominated"), (22, "moderate"),
         (31, "snap-dominated"), (32, "moderate"), (41, "moderate"), (42, "snap-dominated"),
         *[(s, "wide") for s in range(51, 59)]]
RANGES = {"snap-dominated": (-0.5, 0.3), "moderate": (0.3, 2.0), "wide": (-1.0, 3.0)}
FACTORS = (1.001, 1.02, 1.1, 1.3, 1.6, 2.0, 3.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cases", type=int, default=25)
    ap.add_argument("--sweep", type=int, nargs=2, metavar=("FIRST", "LAST"),
                    help="instead of SEEDS: seeds FIRST..LAST-1, kind by seed %% 3 "
                         "(snap-dominated, moderate, wide), 20 cases each")
    opts = ap.parse_args()
    seeds = SEEDS[:2] if opts.quick else SEEDS
    if opts.sweep:
        kinds = list(RANGES)
        seeds = [(sd, kinds[sd % 3]) for sd in range(*opts.sweep)]
        opts.cases = 20
    ratios: dict[str, list[float]] = {k: [] for k in RANGES}
    n_fixed, blocked, lp_ok = ({k: 0 for k in RANGES} for _ in range(3))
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
            for f in FACTORS:  # given durations: blocked ones, and which the LP can reach
                T = f * p.duration
                n_fixed[kind] += 1
                try:
                    sp.plan_axis(st[0], tg[0], *lims, v0=st[1], a0=st[2], j0=st[3], v1=tg[1],
                                 a1=tg[2], duration=T)
                except sp.BlockedDurationError:
                    blocked[kind] += 1
                    x0, x1 = np.asarray(st, float), np.asarray(tg, float)
                    lp_ok[kind] += bool(oracle._lp_feasible(T, x0, x1, lims, 150))
    print("| snap limits | cases | median | p90 | max | above 1.10 |")
    print("|---|---|---|---|---|---|")
    for kind, rs in ratios.items():
        if rs:
            a = np.array(rs)
            print(f"| {kind} | {len(a)} | {np.median(a):.4f} | {np.percentile(a, 90):.4f} "
                  f"| {a.max():.4f} | {(a > 1.10).sum()} |")
    for seed, i, r, kind in worst:
        print(f"above 1.10: seed {seed} case {i}: {r:.4f} ({kind})")
    print()
    print(f"| snap limits | given durations ({', '.join(map(str, FACTORS))} x the minimum) "
          "| blocked | of those, feasible for the LP (planner gaps) |")
    print("|---|---|---|---|")
    for kind in RANGES:
        if n_fixed[kind]:
            print(f"| {kind} | {n_fixed[kind]} | {blocked[kind]} | {lp_ok[kind]} |")


if __name__ == "__main__":
    main()
