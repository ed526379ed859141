"""Inverse kinematics: :func:`solve_ik` (damped least squares on the SE3 error, joint limits).

The solver is Levenberg–Marquardt on Pinocchio's ``log6`` error, as in Pinocchio's IK example
(``iMd = oMf.actInv(oMdes)``, ``err = log6(iMd)``, Jacobian ``-Jlog6(iMd⁻¹) J``, in the
frame's LOCAL coordinates), with

* a damping ``μ = c·E + μ₀`` (E = ½‖err‖², Sugihara 2011) whose factor ``c`` grows when a
  step does not lower the error and shrinks when it does (step control: a rejected step is
  retried with more damping, so the error never increases);
* the joint position limits enforced at every step (the step is clipped into
  ``[lower, upper]``), so every iterate — and every returned ``q`` — is within the limits;
* restarts from uniformly random in-limit configurations (seeded) until a budget runs out.

The budget is a count by default: :data:`MAX_RESTARTS` random restarts of at most
``max_iterations`` iterations each (a failure costs ~45 ms on a 6-joint arm). The result then
depends only on the inputs and the seed, never on the machine's speed or load. A wall-clock
budget (``max_time``) is an option; with one, the result may depend on how fast the
machine runs at the time (a loaded machine makes fewer attempts before the deadline).

Thread safety: a solve computes in the calling thread's own ``pin.Data``
(:meth:`Robot.thread_data`), so solves (and :func:`scurve_ptp.plan_ptp`) may run
concurrently on one robot; with the same seed and no ``max_time`` they give the same result
as run one after the other, however loaded the machine.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from .._validate import check_seed, positive_float
from ..errors import IKError, InvalidInputError
from .model import Robot, check_robot
from .poses import as_se3
from .reach import REACH_SAMPLES

__all__ = ["MAX_RESTARTS", "IKResult", "solve_ik"]

_LOCAL = pin.ReferenceFrame.LOCAL
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
# Stagnation test: restart when the error did not drop by _PROGRESS within _WINDOW iterations.
_WINDOW = 5
_PROGRESS = 0.25
# Levenberg-Marquardt damping mu = c * E + _MU0, c adapted by _C_DOWN / _C_UP.
_C0 = 1e-2
_C_MIN = 1e-6
_C_DOWN = 0.3
_C_UP = 10.0
_MU0 = 1e-10
_MAX_REJECTS = 8
MAX_ITERATIONS = 60  # LM iterations per attempt (default of solve_ik and plan_ptp's solves)
#: Random restarts of a solve without ``max_time`` (the default budget; ~220 fit in the former
#: 50 ms wall-clock default on a 6-joint arm, and of 300 random reachable UR5 / Panda poses
#: none needed more than 22).
MAX_RESTARTS = 200


@dataclass(frozen=True)
class IKResult:
    """A converged IK solution.

    Attributes:
        q: Configuration, nq values, within the joint limits.
        position_error: ‖p(q) − p_des‖ [m].
        rotation_error: ‖log3(R(q)ᵀ R_des)‖ [rad] (reported, not required, when
            ``position_only``).
        iterations: Jacobian evaluations over all attempts.
        restarts: Random restarts used (0: converged from the seed).
        elapsed: Wall time [s].
        position_only: Whether only the position was solved for.
    """

    q: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int
    restarts: int
    elapsed: float
    position_only: bool = False


def solve_ik(
    robot: Robot,
    oMdes: Any,
    q_seed: Any = None,
    *,
    position_only: bool = False,
    tol: float = 1e-6,
    max_time: float | None = None,
    max_iterations: int = MAX_ITERATIONS,
    max_restarts: int | None = None,
    seed: int | None = 0,
) -> IKResult:
    """Solve for a configuration that places the end-effector frame at ``oMdes``.

    Converged means ‖position error‖ ≤ ``tol`` [m] and ‖rotation error‖ ≤ ``tol`` [rad]
    (only the first with ``position_only``). The first attempt starts at ``q_seed`` (default
    ``robot.home``), later ones at random in-limit configurations (from ``seed``), until
    the budget is spent: by default :data:`MAX_RESTARTS` restarts, so that the result
    depends only on the inputs and the seed, not on the machine's speed or load.

    Args:
        robot: The robot.
        oMdes: Desired placement of ``robot.ee_frame`` in the world: ``pin.SE3`` or a 4x4
            homogeneous matrix.
        q_seed: First guess, nq values, within the joint limits (1e-9 tolerance).
        position_only: Solve for the position only (e.g. for a 5-DoF arm).
        tol: Convergence tolerance [m] and [rad], > 0.
        max_time: A wall-clock budget [s], > 0, or ``None`` (default: none). The deadline is
            checked at every iteration (one iteration, ~30 us, may run past it); at least
            one iteration is made. With a ``max_time`` the result is not load-independent:
            a solve that needs many restarts may fail (or find another solution) on a busy
            machine where it succeeds on an idle one.
        max_iterations: Iterations per attempt before a restart.
        max_restarts: Random restarts at most (0: the seed's attempt only). ``None``
            (default): :data:`MAX_RESTARTS` without ``max_time``; with ``max_time``, no
            count (restart until the deadline).
        seed: Seed of the random restarts (``None``: fresh entropy).

    Returns:
        The :class:`IKResult`.

    Raises:
        IKError: Not converged within the budget; carries the best q (within the limits)
            and its residuals, reported in mm (and degrees, unless ``position_only``) in
            the message, with hints: a target farther than the sampled reach
            (:attr:`Robot.reach`, when already computed or when the budget leaves time for
            it), or fewer than 6 joints for a full pose (use ``position_only``). A target
            beyond the sure bound (:attr:`Robot.reach_bound`) raises at once, without
            iterating: the message gives distance − bound, the error carries the seed
            and its residuals.
        InvalidInputError: Not a Robot; invalid pose, seed (a ``q_seed`` outside the
            limits names the joint and its range), tolerance or budget.
    """
    t_start = time.perf_counter()
    check_robot(robot)
    oMdes = as_se3("oMdes", oMdes)
    tol = positive_float("tol", tol)
    max_time = None if max_time is None else positive_float("max_time", max_time)
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) \
            or max_iterations < 1:
        raise InvalidInputError("max_iterations", max_iterations, "an integer >= 1")
    if max_restarts is not None and (isinstance(max_restarts, bool)
                                     or not isinstance(max_restarts, int) or max_restarts < 0):
        raise InvalidInputError("max_restarts", max_restarts, "None or an integer >= 0")
    if max_restarts is None and max_time is None:
        max_restarts = MAX_RESTARTS
    check_seed(seed)
    if q_seed is None:
        q0 = robot.home.copy()
    else:  # within the limits (1e-9 for rounding, then clipped exactly onto them)
        q0 = robot.clip(robot.check_configuration("q_seed", q_seed, limits=True))
    what = "position" if position_only else "pose"
    if beyond_reach(robot, oMdes, tol):
        origin, bound = robot.reach_bound
        dist = float(np.linalg.norm(np.asarray(oMdes.translation) - origin))
        # Fail fast: no configuration comes closer than dist - bound. The error carries the
        # seed and its own residuals.
        solver = _Solver(robot, oMdes, False, tol)
        _, pos, rot, _ = solver._error(q0)
        raise IKError(
            f"IK for {robot.name} frame {robot.ee_frame!r} cannot reach the {what} (0 "
            f"iterations): the target is {dist:.4g} m from the first joint, beyond the "
            f"arm's reach (at most {bound:.4g} m): it is outside the workspace, at least "
            f"{(dist - bound) * 1e3:.4g} mm from any reachable point; the seed's residual "
            f"is {pos * 1e3:.4g} mm" + ("" if position_only else f", {math.degrees(rot):.4g} "
                                        "deg") + _hints(robot, oMdes, position_only, 0.0),
            q0, pos, rot,
        )
    res = solve_attempts(robot, oMdes, q0, position_only, tol, max_time, max_iterations,
                         max_restarts, seed, t_start)
    if isinstance(res, IKResult):
        return res
    best_q, best_pos, best_rot, restarts, iterations = res
    residual = f"{best_pos * 1e3:.4g} mm (tolerance {tol * 1e3:.3g} mm)" if position_only \
        else (f"{best_pos * 1e3:.4g} mm, {math.degrees(best_rot):.4g} deg (tolerance "
              f"{tol * 1e3:.3g} mm / {math.degrees(tol):.3g} deg)")
    spent = (time.perf_counter() - t_start) * 1e3
    budget = [] if max_restarts is None else [f"max_restarts={max_restarts}"]
    budget += [] if max_time is None else [f"max_time {max_time * 1e3:.3g} ms"]
    raise IKError(
        f"IK for {robot.name} frame {robot.ee_frame!r} did not reach the {what} in "
        f"{restarts} restarts, {iterations} iterations, {spent:.3g} ms (budget "
        f"{' and '.join(budget)}): best residual {residual}; best q = "
        f"{np.array2string(best_q, precision=4)}"
        + _hints(robot, oMdes, position_only, math.inf if max_time is None
                 else t_start + max_time - time.perf_counter()),
        best_q, best_pos, best_rot,
    )


def beyond_reach(robot: Robot, oMdes: pin.SE3, tol: float) -> bool:
    """Whether the target position is farther than ``tol`` [m] beyond the sure reach bound
    (:attr:`Robot.reach_bound`): no configuration reaches it."""
    origin, bound = robot.reach_bound
    return float(np.linalg.norm(np.asarray(oMdes.translation) - origin)) > bound + tol


#: Budget left [s] below which a failed solve does not compute the sampled reach (~24 ms
#: for a 6-joint arm) for its hint; an already computed :attr:`Robot.reach` is always used.
_REACH_COST = 0.05


def _hints(robot: Robot, oMdes: pin.SE3, position_only: bool, time_left: float) -> str:
    """Likely reasons for an IK failure, as sentences appended to the IKError message.

    A target beyond the sure reach bound is reported by :func:`solve_ik` before solving.
    The "probably outside" hint needs the sampled reach: used when already computed, or
    computed when ``time_left`` [s] of the budget allows it.
    """
    out = ""
    reach = robot.__dict__.get("reach")
    if reach is None and time_left >= _REACH_COST:
        reach = robot.reach
    dist = math.inf if reach is None else float(
        np.linalg.norm(np.asarray(oMdes.translation) - reach.origin))
    if reach is not None and reach.bound >= dist > 1.05 * reach.sampled:
        out += (f". The target is {dist:.4g} m from the first joint, farther than the "
                f"end-effector gets in {REACH_SAMPLES} random configurations "
                f"({reach.sampled:.4g} m): it is probably outside the workspace")
    if robot.nv < 6 and not position_only:
        out += (f". {robot.name} has {robot.nv} joints, so it cannot reach an arbitrary 6-D "
                "pose; to reach the position in any orientation use position_only=True "
                "(CLI: --position-only)")
    return out



def solve_attempts(robot: Robot, oMdes: pin.SE3, q0: np.ndarray, position_only: bool, tol: float,
                   max_time: float | None, max_iterations: int, max_restarts: int | None,
                   seed: int | None, t_start: float
                   ) -> IKResult | tuple[np.ndarray, float, float, int, int]:
    """The solver loop on validated input: an IKResult, or the best (q, pos, rot, restarts,
    iterations) on failure. ``max_time`` ``None``: no deadline (``max_restarts`` is then
    the budget and must be given)."""
    if max_time is None and max_restarts is None:
        raise ValueError("solve_attempts: an unbounded budget (give max_restarts)")
    rng: np.random.Generator | None = None
    solver = _Solver(robot, oMdes, position_only, tol)
    deadline = math.inf if max_time is None else t_start + max_time
    best_q, best_pos, best_rot, best_cost = q0, math.inf, math.inf, math.inf
    iterations = 0
    restarts = 0
    q_init = q0
    while True:
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            q, cost, pos, rot, its, ok = solver.run(q_init, max_iterations, deadline)
        iterations += its
        if position_only:
            rot = solver.rotation_error(q)
        if ok:
            return IKResult(q, pos, rot, iterations, restarts, time.perf_counter() - t_start,
                            position_only)
        if cost < best_cost:
            best_q, best_pos, best_rot, best_cost = q, pos, rot, cost
        if time.perf_counter() >= deadline or (
                max_restarts is not None and restarts >= max_restarts):
            break
        if rng is None:
            rng = np.random.default_rng(seed)
        q_init = robot.random_configuration(rng)
        restarts += 1
    return best_q, best_pos, best_rot, restarts, iterations


class _Solver:
    """One robot and target; :meth:`run` is one LM attempt from a given configuration.

    Computes in the constructing thread's ``robot.thread_data()``: use it in that thread.
    """

    def __init__(self, robot: Robot, oMdes: pin.SE3, position_only: bool, tol: float) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.thread_data()
        self.fid = robot.ee_frame_id
        self.oMdes = oMdes
        self.p_des = np.array(oMdes.translation)
        self.R_des = np.array(oMdes.rotation)
        self.position_only = position_only
        self.tol = tol
        self.lower = robot.lower.copy()
        self.upper = robot.upper.copy()
        self.simple = robot.nq == robot.nv and robot._continuous_q.size == 0
        self.nv = robot.nv
        m = 3 if position_only else 6
        self.primal = self.nv <= m  # solve the nv x nv system, else the m x m one
        self.eye = np.eye(self.nv if self.primal else m)

    def _error(self, q: np.ndarray) -> tuple[np.ndarray, float, float, pin.SE3]:
        """(err vector, position error [m], rotation error [rad], iMd or oMf)."""
        pin.forwardKinematics(self.model, self.data, q)
        oMf = pin.updateFramePlacement(self.model, self.data, self.fid)
        if self.position_only:
            err = oMf.translation - self.p_des
            pos = math.sqrt(float(err @ err))
            return err, pos, math.nan, oMf
        iMd = oMf.actInv(self.oMdes)
        err = pin.log6(iMd).vector
        t = iMd.translation  # R^T (p_des - p): its norm is the position error
        w = err[3:]
        return err, math.sqrt(float(t @ t)), math.sqrt(float(w @ w)), iMd

    def rotation_error(self, q: np.ndarray) -> float:
        """‖log3(R(q)ᵀ R_des)‖ [rad]."""
        pin.forwardKinematics(self.model, self.data, q)
        oMf = pin.updateFramePlacement(self.model, self.data, self.fid)
        w = pin.log3(oMf.rotation.T @ self.R_des)
        return math.sqrt(float(w @ w))

    def _jacobian(self, q: np.ndarray, iMd: pin.SE3) -> np.ndarray:
        # eigenpy returns a (6, 1) matrix as a flat (6,) array: reshape (1-DoF robots).
        if self.position_only:
            J = pin.computeFrameJacobian(self.model, self.data, q, self.fid, _LWA)
            return J.reshape(6, self.nv)[:3]
        J = pin.computeFrameJacobian(self.model, self.data, q, self.fid, _LOCAL)
        return (-pin.Jlog6(iMd.inverse()) @ J.reshape(6, self.nv)).reshape(6, self.nv)

    def _step(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        if self.simple:
            return np.minimum(np.maximum(q + dq, self.lower), self.upper)
        return self.robot.clip(pin.integrate(self.model, q, dq))

    def _direction(self, J: np.ndarray, err: np.ndarray, mu: float) -> np.ndarray:
        if self.primal:
            return -_linsolve(J.T @ J + mu * self.eye, J.T @ err)
        return -J.T @ _linsolve(J @ J.T + mu * self.eye, err)

    def run(self, q: np.ndarray, max_iterations: int, deadline: float
            ) -> tuple[np.ndarray, float, float, float, int, bool]:
        """One LM attempt from ``q``: (q, cost, pos err, rot err, iterations, converged)."""
        tol = self.tol
        pos_only = self.position_only
        bounded = self.simple
        lower, upper = self.lower, self.upper
        err, pos, rot, iMd = self._error(q)
        cost = 0.5 * float(err @ err)
        c = _C0            # damping factor on the error (adapted)
        its = 0
        history = [cost]
        while its < max_iterations:
            if pos <= tol and (pos_only or rot <= tol):
                return q, cost, pos, rot, its, True
            if its > 0 and time.perf_counter() >= deadline:
                break
            J = self._jacobian(q, iMd)
            its += 1
            if bounded:
                # Joints at a limit are frozen for this step (their column removed), so the
                # others still make full progress instead of the step being clipped away.
                at_lo = q <= lower
                at_hi = q >= upper
                if at_lo.any() or at_hi.any():
                    dq = self._direction(J, err, c * cost + _MU0)
                    frozen = (at_lo & (dq < 0.0)) | (at_hi & (dq > 0.0))
                    if frozen.any():
                        J = J.copy()
                        J[:, frozen] = 0.0
            accepted = False
            for _ in range(_MAX_REJECTS):
                dq = self._direction(J, err, c * cost + _MU0)
                q_new = self._step(q, dq)
                err_n, pos_n, rot_n, iMd_n = self._error(q_new)
                cost_n = 0.5 * float(err_n @ err_n)
                if cost_n < cost:
                    q, err, pos, rot, iMd, cost = q_new, err_n, pos_n, rot_n, iMd_n, cost_n
                    c = max(c * _C_DOWN, _C_MIN)
                    accepted = True
                    break
                c *= _C_UP
            if not accepted:
                break  # stuck (a local minimum or a joint limit): restart
            history.append(cost)
            if its >= _WINDOW and cost > _PROGRESS * history[its - _WINDOW]:
                break  # too slow (a valley along a joint limit, a singularity): restart
        ok = pos <= tol and (pos_only or rot <= tol)
        return q, cost, pos, rot, its, ok


def _solve_numpy(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.linalg.solve(a, b)


_linsolve: Callable[[np.ndarray, np.ndarray], np.ndarray]
try:  # numpy's gufunc behind np.linalg.solve, without its ~10 us of Python checks. A singular
    # system gives NaN instead of raising: the NaN step's error is not smaller, so it is
    # rejected (the iterate never becomes NaN).
    from numpy.linalg import _umath_linalg

    _solve1: Any = _umath_linalg.solve1
    _a = np.array([[2.0, 1.0], [1.0, 3.0]])
    if not np.allclose(_solve1(_a, np.array([1.0, 2.0])), np.linalg.solve(_a, [1.0, 2.0])):
        raise ImportError
    _linsolve = _solve1
except (ImportError, AttributeError, TypeError):  # pragma: no cover - other numpy versions
    _linsolve = _solve_numpy
