"""Record (or check) the behaviour corpus of the S-curve core: ``tests/data/core_corpus.json.gz``.

The corpus pins what the planners return on a fixed, seeded set of inputs — rest to rest of
both orders (one joint, n joints time and phase synchronised, a batch), state to state of both
orders (starts inside the limits and beyond them: the brake pre-phase), given durations,
3rd-order blocked intervals, and time and phase synchronisation of n joints between states —
so that a re-cut of the core can be held to it (``tests/test_corpus.py``: durations and knots
equal to 1e-15 relative). A changed result on purpose is re-recorded with this script, and the
commit names the cases whose durations change.

    PYTHONPATH=src python tools/core_corpus.py            # write the fixture
    PYTHONPATH=src python tools/core_corpus.py --check    # compare with it, list differences

Every case is ``{"call": name, "args": [...], "kw": {...}}``; its result is a JSON tree
(``result``) of the returned object's durations, phases, knots and names, or of the typed
error (class and message).
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import random
import sys
from pathlib import Path

import numpy as np

import scurve_ptp as sp
from scurve_ptp.core import state_to_state as sts

FIXTURE = Path(__file__).resolve().parents[1] / "tests" / "data" / "core_corpus.json.gz"
SEED = 20261224


# -- the result of one call as a JSON tree -----------------------------------------------
def _floats(x):
    return [float(v) for v in np.asarray(x, dtype=float).reshape(-1)]


def describe(obj):
    """A JSON tree of a planner's result (floats exact: JSON keeps repr)."""
    if isinstance(obj, sp.AxisProfile):
        return {"type": "AxisProfile", "duration": obj.duration, "phases": list(obj.phases),
                "peaks": _floats(obj.peaks), "case": obj.case, "knots": _floats(obj.knots)}
    if isinstance(obj, sp.StateProfile):
        return {"type": "StateProfile", "duration": obj.duration, "order": obj.order,
                "n_brake": obj.n_brake, "kind": obj.kind, "direction": obj.direction,
                **{k: _floats(getattr(obj, k)) for k in ("t", "q", "v", "a", "j", "u")}}
    if isinstance(obj, sp.JointTrajectory):
        return {"type": "JointTrajectory", "duration": obj.duration, "sync": obj.sync,
                "order": obj.order, "phases": _floats(obj.phases), "peaks": _floats(obj.peaks),
                "cases": list(obj.cases)}
    if isinstance(obj, sp.StateTrajectory):
        return {"type": "StateTrajectory", "duration": obj.duration, "sync": obj.sync,
                "order": obj.order, "axes": [describe(p) for p in obj.axes]}
    if isinstance(obj, sts.Block):
        return {"type": "Block", "t_min": obj.t_min,
                "blocked": [[b.left, b.right] for b in obj.blocked]}
    if isinstance(obj, sp.BatchPlan):
        return {"type": "BatchPlan", "durations": _floats(obj.duration),
                "items": [describe(obj[i]) for i in range(min(len(obj), 3))]}
    raise TypeError(f"no corpus form for {type(obj).__name__}")


CALLS = {
    "plan_axis": sp.plan_axis,
    "plan_joints": sp.plan_joints,
    "plan_joints_batch": sp.plan_joints_batch,
    "block3": sts.block3,
}


def run(case):
    """The result tree of one case (a typed error is a result too)."""
    try:
        out = CALLS[case["call"]](*case["args"], **case["kw"])
    except sp.InvalidInputError as e:
        return {"type": "error", "class": type(e).__name__, "message": str(e)}
    return describe(out)


# -- the inputs ---------------------------------------------------------------------------
def _r(rng, lo, hi):
    return rng.uniform(lo, hi)


def _lims(rng, order):
    v, a, j = (_r(rng, 0.3, 3.0) for _ in range(3))
    if order == 3:
        return [v, a, j]
    return [v, a, j, j * 10 ** _r(rng, -0.5, 2.0)]


def _state(rng, lims, scale, order):
    v, a, j = lims[:3]
    st = {"v0": _r(rng, -scale, scale) * v, "a0": _r(rng, -scale, scale) * a,
          "v1": _r(rng, -0.5, 0.5) * v, "a1": _r(rng, -0.3, 0.3) * a}
    if order == 4:
        st["j0"] = _r(rng, -min(scale, 1.0), min(scale, 1.0)) * j
    return st


def cases():
    """The corpus inputs, from one seed (order 4 kept few: milliseconds each)."""
    rng = random.Random(SEED)
    out = []
    add = out.append
    for order, n in ((3, 30), (4, 30)):  # rest to rest, one joint
        for _ in range(n):
            lims = _lims(rng, order)
            add({"call": "plan_axis", "args": [_r(rng, -2, 2), _r(rng, -2, 2), *lims][:5]
                 + lims[3:], "kw": {}})
    for order in (3, 4):  # rest to rest, n joints, time and phase sync; a batch
        for sync in ("time", "phase", "none"):
            for _ in range(4):
                n = 3
                ls = [_lims(rng, order) for _ in range(n)]
                col = [list(c) for c in zip(*ls, strict=True)]
                kw = {"sync": sync} if order == 3 else {"smax": col[3], "sync": sync}
                add({"call": "plan_joints",
                     "args": [[_r(rng, -2, 2) for _ in range(n)],
                              [_r(rng, -2, 2) for _ in range(n)], *col[:3]], "kw": kw})
        ls = _lims(rng, order)
        lim_kw = {} if order == 3 else {"smax": [ls[3]] * 2}
        add({"call": "plan_joints_batch",
             "args": [[[_r(rng, -2, 2) for _ in range(2)] for _ in range(5)],
                      [[_r(rng, -2, 2) for _ in range(2)] for _ in range(5)],
                      [ls[0]] * 2, [ls[1]] * 2, [ls[2]] * 2], "kw": lim_kw})
    for order, n_in, n_out in ((3, 40, 20), (4, 16, 8)):  # state to state, one joint
        for k in range(n_in + n_out):
            lims = _lims(rng, order)
            st = _state(rng, lims, 0.6 if k < n_in else 1.8, order)
            args = [_r(rng, -2, 2), _r(rng, -2, 2), *lims[:3]] + lims[3:]
            add({"call": "plan_axis", "args": args, "kw": st})
            if k % 2 == 0:  # given durations: above the minimum, and below it (an error)
                base = run({"call": "plan_axis", "args": args, "kw": st})
                if base["type"] == "StateProfile":
                    for f in (1.0, 1.6, 0.9):
                        add({"call": "plan_axis", "args": args,
                             "kw": {**st, "duration": base["duration"] * f}})
    n_blocked = n_free = 0  # 3rd-order blocked intervals: 20 with, 10 without
    while n_blocked < 20 or n_free < 10:
        lims = _lims(rng, 3)
        v0 = _r(rng, -1, 1) * lims[0]
        v1 = _r(rng, -1, 1) * lims[0]
        q0 = _r(rng, -1, 1)
        c = {"call": "block3", "args": [q0, v0, _r(rng, -0.5, 0.5) * lims[1],
                                        q0 + _r(rng, -0.3, 0.3), v1, 0.0, *lims], "kw": {}}
        r = run(c)
        if r["type"] == "Block" and (r["blocked"] and n_blocked < 20
                                     or not r["blocked"] and n_free < 10):
            n_blocked += bool(r["blocked"])
            n_free += not r["blocked"]
            add(c)
            if r["blocked"]:  # a given duration inside the interval, and one past it
                (lo, hi), = r["blocked"][:1]
                q0_, v0_, a0_, q1_, v1_, a1_, *lm = c["args"]
                kw = {"v0": v0_, "a0": a0_, "v1": v1_, "a1": a1_}
                for T in ((lo + hi) / 2, hi * 1.01):
                    add({"call": "plan_axis", "args": [q0_, q1_, *lm],
                         "kw": {**kw, "duration": T}})
    for order, reps in ((3, 8), (4, 3)):  # n joints between states: time, phase, none, given
        for sync in ("time", "phase", "none"):
            for _ in range(reps):
                n = 3
                ls = [_lims(rng, order) for _ in range(n)]
                col = [list(c) for c in zip(*ls, strict=True)]
                sts_ = [_state(rng, lm, 0.6, order) for lm in ls]
                q0 = [_r(rng, -2, 2) for _ in range(n)]
                q1 = [_r(rng, -2, 2) for _ in range(n)]
                kw = {key: [s[key] for s in sts_] for key in sts_[0]}
                if sync == "phase":  # collinear boundary states: the phase line applies
                    d = [b - a for a, b in zip(q0, q1, strict=True)]
                    m = min(min(lm[0] / abs(x), lm[1] / abs(x)) for lm, x in
                            zip(ls, d, strict=True))
                    kw = {"v0": [0.3 * m * x for x in d], "a0": [-0.2 * m * x for x in d],
                          "v1": [0.1 * m * x for x in d], "a1": [0.0] * n}
                    if order == 4:
                        kw["j0"] = [0.0] * n
                kw["sync"] = sync
                if order == 4:
                    kw["smax"] = col[3]
                add({"call": "plan_joints", "args": [q0, q1, *col[:3]], "kw": kw})
                if sync == "time":
                    base = run(out[-1])
                    if base["type"] == "StateTrajectory":
                        add({"call": "plan_joints", "args": [q0, q1, *col[:3]],
                             "kw": {**kw, "duration": base["duration"] * 1.3}})
    return out


# -- comparison ---------------------------------------------------------------------------
def differences(old, new, path="", rel=1e-15):
    """Where two result trees differ (floats beyond ``rel`` of their array's scale)."""
    if isinstance(old, dict) and isinstance(new, dict):
        if old.keys() != new.keys():
            return [f"{path}: keys {sorted(old)} != {sorted(new)}"]
        return [d for k in old for d in differences(old[k], new[k], f"{path}.{k}", rel)]
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: length {len(old)} != {len(new)}"]
        if old and all(isinstance(x, float) for x in old + new):
            scale = max(max(abs(x) for x in old), max(abs(x) for x in new))
            bad = [i for i, (x, y) in enumerate(zip(old, new, strict=True))
                   if not (x == y or abs(x - y) <= rel * scale)]
            return [f"{path}[{i}]: {old[i]!r} != {new[i]!r}" for i in bad[:3]]
        return [d for i, (x, y) in enumerate(zip(old, new, strict=True))
                for d in differences(x, y, f"{path}[{i}]", rel)]
    if isinstance(old, float) and isinstance(new, float):
        if old == new or (math.isfinite(old) and abs(old - new) <= rel * abs(old)):
            return []
        return [f"{path}: {old!r} != {new!r}"]
    return [] if old == new else [f"{path}: {old!r} != {new!r}"]


def load():
    """The recorded corpus: ``{"seed", "cases", "results"}``."""
    return json.loads(gzip.decompress(FIXTURE.read_bytes()))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with the fixture")
    ns = ap.parse_args(argv)
    if ns.check:  # the recorded inputs, run again
        ref = load()
        results = [run(c) for c in ref["cases"]]
        bad = 0
        for i, (c, old, new) in enumerate(zip(ref["cases"], ref["results"], results,
                                              strict=True)):
            d = differences(old, new)
            if d:
                bad += 1
                print(f"case {i} {c['call']} {c['kw'].get('duration', '')}: {d[:3]}")
        print(f"{bad} of {len(results)} cases differ")
        return 1 if bad else 0
    cs = cases()
    results = [run(c) for c in cs]
    FIXTURE.parent.mkdir(exist_ok=True)
    tmp = FIXTURE.with_name(FIXTURE.name + ".tmp")
    text = json.dumps({"seed": SEED, "cases": cs, "results": results}, separators=(",", ":"))
    tmp.write_bytes(gzip.compress(text.encode() + b"\n", 9, mtime=0))
    tmp.replace(FIXTURE)
    kinds = {}
    for r in results:
        kinds[r["type"]] = kinds.get(r["type"], 0) + 1
    print(f"{len(results)} cases -> {FIXTURE} ({FIXTURE.stat().st_size} bytes): {kinds}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
