"""IK and plan_ptp benchmark (TRAC-IK's protocol); prints a markdown table.

Protocol of TRAC-IK (Beeson & Ames 2015): random configurations uniform within the joint
limits -> FK -> IK from the mid-range seed, tolerance 1e-6 here (TRAC-IK: 1e-5), time budget
5 ms (TRAC-IK's). A solve succeeds when the returned q reaches the pose within the tolerance
by an FK computed here, and is within the limits.

Peer measured in the same run: Pinocchio's documented IK example (damped least squares,
``v = -J^T (J J^T + damp I)^-1 err``, ``q = integrate(q, v DT)`` with DT = 0.1 and
damp = 1e-6, on the frame's log6 error), with the same joint-limit clipping, random restarts
and time budget, so both are held to the same rules. TRAC-IK itself is not installable here;
its published figures are printed beside.

Run:  .venv/bin/python benchmarks/bench_ik.py [--n 1000] [--budget-ms 5]
"""

from __future__ import annotations

import argparse
import math
import platform
import time

import numpy as np
import pinocchio as pin

from scurve_ptp import IKError
from scurve_ptp.core.joints import plan_joints
from scurve_ptp.errors import CollisionError, InvalidInputError
from scurve_ptp.motion.ptp import plan_ptp
from scurve_ptp.robot import Robot, load_robot
from scurve_ptp.robot.ik import solve_ik

# TRAC-IK paper (Beeson & Ames, Humanoids 2015), Table I, tolerance 1e-5, 5 ms timeout.
TRAC_IK = {"ur5": (99.17, 0.37), "panda": (99.88, 0.37)}


def _reached(robot: Robot, q: np.ndarray, oMdes: pin.SE3, tol: float) -> bool:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    oMf = data.oMf[robot.ee_frame_id]
    dp = float(np.linalg.norm(oMf.translation - oMdes.translation))
    dr = float(np.linalg.norm(pin.log3(oMf.rotation.T @ oMdes.rotation)))
    return dp <= tol and dr <= tol and robot.within_limits(q)


def pinocchio_example_ik(robot: Robot, oMdes: pin.SE3, q0: np.ndarray, tol: float,
                         budget: float, rng: np.random.Generator) -> np.ndarray | None:
    """Pinocchio's IK example (frame version), clipped to the limits, restarts until budget."""
    model, data, fid = robot.model, robot.data, robot.ee_frame_id
    dt, damp = 0.1, 1e-6
    deadline = time.perf_counter() + budget
    q = q0.copy()
    it = 0
    while time.perf_counter() < deadline:
        pin.framesForwardKinematics(model, data, q)
        oMf = data.oMf[fid]
        iMd = oMf.actInv(oMdes)
        err = pin.log6(iMd).vector
        if np.linalg.norm(iMd.translation) <= tol and np.linalg.norm(err[3:]) <= tol:
            return q
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
        J = -pin.Jlog6(iMd.inverse()) @ J
        v = -J.T @ np.linalg.solve(J @ J.T + damp * np.eye(6), err)
        q = robot.clip(pin.integrate(model, q, v * dt))
        it += 1
        if it % 200 == 0:  # restart from a random in-limit configuration
            q = robot.random_configuration(rng)
    return None


def bench_robot(name: str, n: int, budget: float, tol: float) -> dict[str, float]:
    robot = load_robot(name)
    rng = np.random.default_rng(2015)
    targets = [robot.fk(robot.random_configuration(rng)) for _ in range(n)]
    seed = robot.mid_configuration()
    out: dict[str, float] = {}
    for label, fn in (("ours", None), ("peer", pinocchio_example_ik)):
        times, ok = [], 0
        prng = np.random.default_rng(0)
        for oMdes in targets:
            t0 = time.perf_counter()
            if fn is None:
                try:
                    q = solve_ik(robot, oMdes, seed, tol=tol, max_time=budget).q
                except IKError:
                    q = None
            else:
                q = fn(robot, oMdes, seed, tol, budget, prng)
            times.append(time.perf_counter() - t0)
            ok += q is not None and _reached(robot, q, oMdes, tol)
        ts = np.array(times) * 1e3
        out[f"{label}_success"] = 100.0 * ok / n
        out[f"{label}_median"] = float(np.median(ts))
        out[f"{label}_p95"] = float(np.percentile(ts, 95))
        out[f"{label}_mean"] = float(np.mean(ts))
    return out


def bench_plan(n: int, collisions: str) -> dict[str, float]:
    """plan_ptp and its check on n random goal poses; with collisions="avoid" (the default)
    the IK candidates go through the swept self-collision check, and goals whose every
    candidate collides (CollisionError / InvalidInputError) are counted, not timed."""
    robot = load_robot("ur5")
    rng = np.random.default_rng(7)
    goals = [robot.fk(robot.random_configuration(rng)) for _ in range(n)]
    t_plan, t_check, t_core, cands = [], [], [], []
    refused = 0
    for g in goals:
        t0 = time.perf_counter()
        try:
            plan = plan_ptp(robot, g, collisions=collisions)
        except (CollisionError, InvalidInputError):
            refused += 1
            continue
        t1 = time.perf_counter()
        _ = plan.check
        t2 = time.perf_counter()
        t_plan.append(t1 - t0)
        t_check.append(t2 - t1)
        cands.append(len(plan.candidates))
        d = np.asarray(plan.trajectory.q1)
        t3 = time.perf_counter()
        plan_joints(np.zeros(6), d, *plan.limits)
        t_core.append(time.perf_counter() - t3)
    return {
        "plan_median": 1e3 * float(np.median(t_plan)),
        "plan_p95": 1e3 * float(np.percentile(t_plan, 95)),
        "check_median": 1e3 * float(np.median(t_check)),
        "core_median": 1e3 * float(np.median(t_core)),
        "candidates": float(np.mean(cands)),
        "refused": float(refused),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="IK targets per robot")
    ap.add_argument("--n-plan", type=int, default=200, help="plan_ptp goals for ur5")
    ap.add_argument("--budget-ms", type=float, default=5.0, help="IK time budget [ms]")
    ap.add_argument("--tol", type=float, default=1e-6, help="IK tolerance [m] and [rad]")
    args = ap.parse_args()
    budget = args.budget_ms * 1e-3
    print(f"# IK: {args.n} random in-limit targets per robot, mid-range seed, tol {args.tol:g}, "
          f"budget {args.budget_ms:g} ms ({platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}, pinocchio {pin.__version__})\n")
    print("| robot | solver | success % | median ms | p95 ms | mean ms |")
    print("|---|---|---:|---:|---:|---:|")
    for name in ("ur5", "panda"):
        r = bench_robot(name, args.n, budget, args.tol)
        print(f"| {name} | scurve_ptp.solve_ik | {r['ours_success']:.2f} | "
              f"{r['ours_median']:.3f} | {r['ours_p95']:.3f} | {r['ours_mean']:.3f} |")
        print(f"| {name} | Pinocchio IK example (same rules) | {r['peer_success']:.2f} | "
              f"{r['peer_median']:.3f} | {r['peer_p95']:.3f} | {r['peer_mean']:.3f} |")
        s, m = TRAC_IK[name]
        print(f"| {name} | TRAC-IK, published (tol 1e-5) | {s:.2f} | – | – | {m:.2f} |")
        ratio = r["peer_median"] / r["ours_median"] if r["ours_median"] > 0 else math.nan
        print(f"| {name} | ratio peer / ours (median time) | | {ratio:.1f}x | | |")
    print(f"\n# plan_ptp end to end, ur5, {args.n_plan} random reachable goal poses from home "
          f"(8 IK candidates, 4th order, time sync)\n")
    print("| collisions | step | median ms |")
    print("|---|---|---:|")
    for mode in ("ignore", "avoid"):
        p = bench_plan(args.n_plan, mode)
        extra = "" if mode == "ignore" else (
            f"; {p['refused']:.0f} goals refused: every candidate self-collides")
        print(f"| {mode} | plan_ptp (IK candidates + S-curves; p95 {p['plan_p95']:.2f} ms; "
              f"{p['candidates']:.1f} distinct candidates on average{extra}) | "
              f"{p['plan_median']:.3f} |")
        print(f"| {mode} | plan.check (FK report at 1 ms, on first access) | "
              f"{p['check_median']:.3f} |")
        print(f"| {mode} | core plan_joints alone (6 joints) | {p['core_median']:.3f} |")


if __name__ == "__main__":
    main()
