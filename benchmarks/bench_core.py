"""Benchmark of the S-curve core against Ruckig, measured in the same run.

Run:  .venv/bin/python benchmarks/bench_core.py            (about 5 s)
      .venv/bin/python benchmarks/bench_core.py --quick    (fewer repeats, ~2 s)

Prints one table: per-call median and 95th percentile, throughput, and the ratio to the
peer (Ruckig 3rd-order, time-synchronised, called from Python in a loop with one reused
``Ruckig(6)`` / ``InputParameter`` / ``Trajectory``, positions passed as Python lists — its
fastest Python use). The paper's 1.5 ms per 5-DoF plan (MATLAB, i5-9400F) is a reference
row, not measured here. Everything is single-threaded elementwise numpy (no BLAS), so the
OPENBLAS_* variables of this machine do not matter. The machine is shared: the load average
is printed with the table.

Moves: 6 joints, start and goal uniform in [-pi, pi] rad, limits of a UR5-class arm
(v 3.15 rad/s, a 15-25 rad/s^2, j 150-250 rad/s^3, s 3000-5000 rad/s^4; fixed seed). The
state-to-state rows add start velocities / accelerations uniform in +-0.5 of the limits and
target ones in +-0.3 (200 moves; Ruckig gets the same boundary states).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np

import scurve_ptp
from scurve_ptp import plan_joints, plan_joints_batch

V = [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]
A = [15.0, 15.0, 15.0, 25.0, 25.0, 25.0]
J = [150.0, 150.0, 150.0, 250.0, 250.0, 250.0]
S = [3000.0, 3000.0, 3000.0, 5000.0, 5000.0, 5000.0]


def per_call(fn, args_list, repeats: int) -> np.ndarray:
    """Per-call wall times [s] of fn(*args) cycling through args_list."""
    n = len(args_list)
    out = np.empty(repeats)
    clock = time.perf_counter
    for r in range(repeats):
        args = args_list[r % n]
        t0 = clock()
        fn(*args)
        out[r] = clock() - t0
    return out


def ruckig_setup():
    import ruckig

    otg = ruckig.Ruckig(6)
    inp = ruckig.InputParameter(6)
    traj = ruckig.Trajectory(6)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = V, A, J
    inp.current_velocity = inp.current_acceleration = [0.0] * 6
    inp.target_velocity = inp.target_acceleration = [0.0] * 6

    def plan(q0, q1):
        inp.current_position = q0
        inp.target_position = q1
        otg.calculate(inp, traj)
        return traj.duration

    return ruckig, plan


def fmt_t(x: float) -> str:
    return f"{x * 1e6:9.2f} µs" if x < 1e-3 else f"{x * 1e3:9.2f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--moves", type=int, default=100_000, help="moves in the batch")
    opts = ap.parse_args()
    reps = 3000 if opts.quick else 20000
    brep = 3 if opts.quick else 7
    rng = np.random.default_rng(2026)
    n_moves = opts.moves
    Q0 = rng.uniform(-math.pi, math.pi, (n_moves, 6))
    Q1 = rng.uniform(-math.pi, math.pi, (n_moves, 6))
    pairs = [(Q0[i].tolist(), Q1[i].tolist()) for i in range(2000)]
    rows: list[tuple[str, str, str, str, str]] = []

    # -- Ruckig, the peer ----------------------------------------------------------------
    ruckig, rk_plan = ruckig_setup()
    t_rk = per_call(rk_plan, pairs, reps)
    rk_med = float(np.median(t_rk))
    # and over the batch's own moves, in a loop (throughput peer of the batch)
    q0l, q1l = Q0.tolist(), Q1.tolist()
    loop_times = []
    for _ in range(max(1, brep // 2)):
        t0 = time.perf_counter()
        for i in range(n_moves):
            rk_plan(q0l[i], q1l[i])
        loop_times.append(time.perf_counter() - t0)
    rk_loop = float(np.median(loop_times))
    rk_tput = n_moves / rk_loop
    # agreement check: the 3rd-order batch durations equal Ruckig's
    b3 = plan_joints_batch(Q0[:500], Q1[:500], V, A, J)
    rk_d = np.array([rk_plan(q0l[i], q1l[i]) for i in range(500)])
    agree = float(np.max(np.abs(b3.duration / rk_d - 1.0)))

    # -- single plans ----------------------------------------------------------------
    def single(label, smax, sync="time"):
        t = per_call(lambda q0, q1: plan_joints(q0, q1, V, A, J, smax, sync=sync), pairs, reps)
        med = float(np.median(t))
        rows.append((label, fmt_t(med), fmt_t(float(np.percentile(t, 95))),
                     f"{1 / med:12,.0f} plans/s", f"{rk_med / med:5.2f}x"))

    rows.append(("Ruckig, 6-DoF 3rd order, time sync (peer)", fmt_t(rk_med),
                 fmt_t(float(np.percentile(t_rk, 95))), f"{1 / rk_med:12,.0f} plans/s",
                 " 1.00x"))
    single("plan_joints 6-DoF 4th order, sync='time'", S)
    single("plan_joints 6-DoF 3rd order, sync='time'", None)
    single("plan_joints 6-DoF 4th order, sync='phase'", S, "phase")

    # paper Table 3 (5-DoF, s = 400) vs the paper's MATLAB figure
    q1p = [math.pi / 6, math.pi / 4, math.pi / 3, math.pi / 2, math.pi / 3]
    lp = ([1.0, 1.4, 1.4, 2.0, 3.0], [3.0, 5.0, 5.0, 7.0, 8.0], [25.0, 35.0, 40.0, 40.0, 40.0])
    t_p = per_call(lambda: plan_joints([0.0] * 5, q1p, *lp, 400.0), [()], reps)
    med_p = float(np.median(t_p))
    rows.append(("plan_joints paper Table 3, 5-DoF, s = 400", fmt_t(med_p),
                 fmt_t(float(np.percentile(t_p, 95))), f"{1 / med_p:12,.0f} plans/s",
                 f"{1.5e-3 / med_p:5.0f}x vs paper"))
    rows.append(("paper: 5-DoF plan, MATLAB, i5-9400F (reported)", fmt_t(1.5e-3), "", "",
                 "reference"))

    # -- state to state (3rd order, time sync) vs Ruckig with the same boundary states ----
    n_s2s = 200
    reps_s2s = 200 if opts.quick else 1000
    bv = [(rng.uniform(-0.5, 0.5, 6) * V).tolist() for _ in range(n_s2s)]
    ba = [(rng.uniform(-0.5, 0.5, 6) * A).tolist() for _ in range(n_s2s)]
    tv = [(rng.uniform(-0.3, 0.3, 6) * V).tolist() for _ in range(n_s2s)]
    ta = [(rng.uniform(-0.3, 0.3, 6) * A).tolist() for _ in range(n_s2s)]
    s2s_cases = [(pairs[i][0], pairs[i][1], bv[i], ba[i], tv[i], ta[i]) for i in range(n_s2s)]
    rk_inp = ruckig.InputParameter(6)
    rk_otg, rk_traj = ruckig.Ruckig(6), ruckig.Trajectory(6)
    rk_inp.max_velocity, rk_inp.max_acceleration, rk_inp.max_jerk = V, A, J

    def rk_state(q0, q1, v0, a0, v1, a1):
        rk_inp.current_position, rk_inp.target_position = q0, q1
        rk_inp.current_velocity, rk_inp.current_acceleration = v0, a0
        rk_inp.target_velocity, rk_inp.target_acceleration = v1, a1
        rk_otg.calculate(rk_inp, rk_traj)
        return rk_traj.duration

    def ours_state(q0, q1, v0, a0, v1, a1):
        return plan_joints(q0, q1, V, A, J, v0=v0, a0=a0, v1=v1, a1=a1).duration

    s2s_agree = max(abs(ours_state(*c) / rk_state(*c) - 1.0) for c in s2s_cases)
    t_rks = per_call(rk_state, s2s_cases, reps_s2s)
    t_ours = per_call(ours_state, s2s_cases, reps_s2s)
    rks_med = float(np.median(t_rks))
    rows.append(("Ruckig, 6-DoF state to state, time sync (peer)", fmt_t(rks_med),
                 fmt_t(float(np.percentile(t_rks, 95))), f"{1 / rks_med:12,.0f} plans/s",
                 " 1.00x"))
    med = float(np.median(t_ours))
    rows.append(("plan_joints 6-DoF state to state, 3rd order, time sync", fmt_t(med),
                 fmt_t(float(np.percentile(t_ours, 95))), f"{1 / med:12,.0f} plans/s",
                 f"{rks_med / med:5.3f}x"))

    # 4th order state to state (no peer plans it: Ruckig's 3rd-order call is the reference;
    # the target is 150 µs). Fewer moves: a call takes milliseconds.
    def ours_state4(q0, q1, v0, a0, v1, a1):
        return plan_joints(q0, q1, V, A, J, S, v0=v0, a0=a0, v1=v1, a1=a1).duration

    n4 = 20 if opts.quick else 60
    t_4 = per_call(ours_state4, s2s_cases[:n4], n4)
    med4 = float(np.median(t_4))
    rows.append(("plan_joints 6-DoF state to state, 4th order, time sync", fmt_t(med4),
                 fmt_t(float(np.percentile(t_4, 95))), f"{1 / med4:12,.0f} plans/s",
                 f"{rks_med / med4:5.4f}x"))

    # -- batch ------------------------------------------------------------------------
    rows.append((f"Ruckig in a Python loop over {n_moves:,} moves (peer)", fmt_t(rk_loop), "",
                 f"{rk_tput:12,.0f} moves/s", " 1.00x"))
    for label, smax in (("4th order", S), ("3rd order", None)):
        tb = []
        for _ in range(brep):
            t0 = time.perf_counter()
            plan_joints_batch(Q0, Q1, V, A, J, smax)
            tb.append(time.perf_counter() - t0)
        med = float(np.median(tb))
        rows.append((f"plan_joints_batch {n_moves:,} x 6-DoF, {label}", fmt_t(med),
                     fmt_t(float(np.percentile(tb, 95))), f"{n_moves / med:12,.0f} moves/s",
                     f"{n_moves / med / rk_tput:5.2f}x"))

    # -- sampling ----------------------------------------------------------------------
    trajs = [plan_joints(q0, q1, V, A, J, S) for q0, q1 in pairs[:300]]
    n_samples = sum(len(tr.sample(1e-3)[0]) for tr in trajs[:50]) / 50 * 6
    fresh = [plan_joints(q0, q1, V, A, J, S) for q0, q1 in pairs[300:600]]
    t_first = np.array([_timed(tr.sample, 1e-3) for tr in fresh])
    t_rep = per_call(lambda tr: tr.sample(1e-3), [(tr,) for tr in trajs[:50]], reps // 10)
    for label, t in (("sample(1e-3), first call on a new trajectory", t_first),
                     ("sample(1e-3), repeated call", t_rep)):
        med = float(np.median(t))
        rows.append((label, fmt_t(med), fmt_t(float(np.percentile(t, 95))),
                     f"{n_samples / med:12,.3g} joint-samples/s", ""))
    # a long sampling (1e6 samples x 6 joints, 240 MB of output): evaluated in chunks of
    # scurve_ptp.core.profile.EVAL_CHUNK times, so the extra memory stays ~1.5 MB
    big = trajs[0]
    dt_big = big.duration / 1e6
    t_big = per_call(lambda: big.sample(dt_big), [()], 3 if opts.quick else 5)
    med = float(np.median(t_big))
    rows.append(("sample(duration / 1e6), 1e6 samples x 6", fmt_t(med),
                 fmt_t(float(np.percentile(t_big, 95))),
                 f"{6e6 / med:12,.3g} joint-samples/s", ""))

    # -- print -------------------------------------------------------------------------
    load = os.getloadavg()
    cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                if ln.startswith("model name")), platform.processor())
    print(f"scurve-ptp {scurve_ptp.__version__} core benchmark — Python "
          f"{platform.python_version()}, numpy {np.__version__}, ruckig "
          f"{getattr(ruckig, '__version__', '?')}")
    print(f"CPU: {cpu}, {os.cpu_count()} cores; load average {load[0]:.2f} {load[1]:.2f} "
          f"{load[2]:.2f} (shared machine)")
    print(f"mean samples per trajectory: {n_samples / 6:.0f} (x 6 joints); batch 3rd-order "
          f"durations vs Ruckig: max rel. diff {agree:.1e}; state-to-state durations vs "
          f"Ruckig: max rel. diff {s2s_agree:.1e}")
    print()
    hdr = ("case", "median", "p95", "throughput", "vs peer")
    widths = [max(len(r[i]) for r in [*rows, hdr]) for i in range(5)]
    line = "| " + " | ".join(h.ljust(w) for h, w in zip(hdr, widths, strict=True)) + " |"
    print(line)
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print("| " + " | ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) + " |")


def _timed(fn, *args) -> float:
    t0 = time.perf_counter()
    fn(*args)
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
