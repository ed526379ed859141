"""The slow 4th-order calls of issue 17 ("Bounded time"), timed: each call once per run,
the median of ``--runs`` runs, beside the same states planned at 3rd order (smax dropped) as
the peer ratio.

Run:  PYTHONPATH=src .venv/bin/python benchmarks/slow4.py [--runs 3]

* ``blend``: the 6-joint re-plan of a blend inside a program (UR5 limits; the candidate
  search of the time sync, one joint missing ~75 candidate durations);
* ``sync-decades``: a 6-joint time sync with limits spread over four decades
  (``benchmarks/slow4_sync_decades.json``: seed 4, case 39 of a random sweep; the candidate
  search, one joint missing ~15 candidates in the bang-bang stretch's active set);
* ``axis-duration``: one axis with a given duration (start (7.9e-7, -0.0043, 31.3, -0.606),
  target (5.2e-7, 0, 0), limits (0.00624, 206.1, 0.2414, 0.00043), 1.01x its minimum; today a
  typed precision error, the profile would be ~5e11 s long).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import time

import scurve_ptp as sp
from scurve_ptp.errors import InvalidInputError

BLEND = json.loads((pathlib.Path(__file__).resolve().parents[1] / "tests" / "data"
                    / "slow4_blend.json").read_text())  # (tests/test_order4_caps.py)


def blend(order):
    kw = dict(BLEND)
    if order == 3:
        kw.pop("smax")
        kw.pop("j0")  # (3rd order starts from (q, v, a))
    return sp.plan_joints(**kw)


SYNC = json.loads((pathlib.Path(__file__).resolve().parent / "slow4_sync_decades.json")
                  .read_text())


def sync_decades(order):
    kw = dict(SYNC)
    if order == 3:
        kw.pop("smax")
        kw.pop("j0")
    try:
        return sp.plan_joints(**kw)
    except InvalidInputError as e:  # (a 4th-order start beyond the 3rd-order limits)
        return e


AX = (7.9e-7, 5.2e-7, 0.00624, 206.1, 0.2414, 0.00043)
AXKW = dict(v0=-0.0043, a0=31.3, j0=-0.606, v1=0.0, a1=0.0)


def axis_duration(order):
    args, kw = AX, dict(AXKW)
    if order == 3:
        args, kw = AX[:5], {k: v for k, v in kw.items() if k != "j0"}
    try:
        p = sp.plan_axis(*args, **kw)
        return sp.plan_axis(*args, **kw, duration=1.01 * p.duration)
    except InvalidInputError as e:
        return e


def timed(fn, order, runs):
    ts, out = [], None
    for _ in range(runs):
        t = time.perf_counter()
        out = fn(order)
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    n = ap.parse_args().runs
    print(f"{'call':16} {'4th order [s]':>14} {'3rd order [s]':>14} {'ratio':>8}  "
          "result (4th; 3rd)")
    for name, fn in (("blend", blend), ("sync-decades", sync_decades),
                     ("axis-duration", axis_duration)):
        t4, r4 = timed(fn, 4, n)
        t3, r3 = timed(fn, 3, n)
        res = "; ".join(f"T = {r.duration:.6g} s" if hasattr(r, "duration")
                        else type(r).__name__ for r in (r4, r3))
        print(f"{name:16} {t4:14.4f} {t3:14.4f} {t4 / t3:8.1f}  {res}")


if __name__ == "__main__":
    main()
