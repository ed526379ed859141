"""The path follower: the joint path ``q(u)`` of a :class:`~.base.Path` by a dense IK walk.

From the start configuration (which fixes the IK branch) on the Chebyshev–Lobatto grid
``u_k = (1 − cos(πk/2M)) / 2`` of 2M intervals (M = :data:`MIN_NODES` first): each step a
predictor — 4th-order Runge–Kutta on ``q' = J⁺ ξ(u)`` (the path's twist at the step's start,
its midpoint and its end: the twist of an arc turns), or for a 6-joint arm after its first
step the cubic Hermite extrapolation of the last two nodes — then undamped Newton iterations
on the exact path pose at the step's ``u`` (error ``(p(u) − p, R log3(Rᵀ R(u)))`` in world
axes, step ``J⁺ e``) to 1e-13 m / rad. ``J⁺`` is ``J⁻¹`` for 6 joints and the minimum-norm
pseudo-inverse ``Jᵀ (J Jᵀ)⁻¹`` for more (the self-motion then follows the minimum-norm flow,
which RK4 integrates). A step whose joint change exceeds :data:`JUMP_FACTOR` × ``h max|q'|``
is a branch flip. If the fit of :mod:`.series` is not accurate, the degree M is raised (to
the power of two the coefficients' decay asks for, at most the path's ``max_nodes``,
:data:`MAX_NODES` unless the path allows more, as an arc of several turns): a 6-joint arm
keeps its nodes (exact IK points) and solves only the new ones, by Newton from the Hermite
interpolation of their neighbours; more joints walk the finer grid again. Newton not
converging, a singular ``J``, a flip or a fit still inaccurate on the finest grid is a
:class:`~scurve_ptp.errors.PathError` (a singularity or the edge of the workspace); a joint
out of its position limits at a node is one at once.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.polynomial import chebyshev as cheb

from ...errors import PathError
from ...robot.model import Robot
from .base import MAX_NODES, Path
from .series import FIT_RTOL, chop, coefficients, lobatto, next_degree

__all__ = ["JUMP_FACTOR", "MAX_NODES", "MIN_NODES", "NEWTON_TOL", "Kinematics", "WalkFailure",
           "path_error", "walk"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

MIN_NODES = 16  # first Chebyshev degree M of the fit (walk: 2M steps)
VALIDATION_STRIDE = 4  # refined 6-joint grids: every 4th odd node validates the fit
NEWTON_TOL = 1e-13  # walk: pose error [m and rad] a node is solved to
JUMP_FACTOR = 3.0  # a step with |Δq| > JUMP_FACTOR h max|q'| (+ 1e-9) is a branch flip


class Kinematics:
    """Frame Jacobian (LWA), pose error and the J⁺ solves of one robot, on its own Data."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.fid = robot.ee_frame_id
        self.square = robot.nv == 6
        self.flat = robot.nq == robot.nv
        self.lower = np.asarray(robot.lower, dtype=float) - 1e-9  # -inf: continuous joints
        self.upper = np.asarray(robot.upper, dtype=float) + 1e-9
        self.v_of_q = np.zeros(robot.nq, dtype=int)  # tangent index of each q entry
        for jm in robot.model.joints[1:]:
            self.v_of_q[jm.idx_q:jm.idx_q + jm.nq] = jm.idx_v

    def check_limits(self, q: np.ndarray, u: float) -> None:
        """A :class:`WalkFailure` (final) if a bounded joint of ``q`` is out of its limits."""
        if np.any(q < self.lower) or np.any(q > self.upper):
            iq = int(np.argmax(np.maximum(self.lower - q, q - self.upper)))
            raise WalkFailure(u, "a joint leaves its position limits",
                               int(self.v_of_q[iq]), final=True)

    def jacobian(self, q: np.ndarray) -> tuple[np.ndarray, pin.SE3]:
        J = pin.computeFrameJacobian(self.model, self.data, q, self.fid, _LWA)
        return J, pin.updateFramePlacement(self.model, self.data, self.fid)

    def solve(self, J: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``J⁺ b``: ``J⁻¹ b`` (6 joints) or ``Jᵀ (J Jᵀ)⁻¹ b`` (more)."""
        if self.square:
            return np.linalg.solve(J, b)
        return J.T @ np.linalg.solve(J @ J.T, b)

    def step(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        return q + dq if self.flat else pin.integrate(self.model, q, dq)

    def diff(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        return q1 - q0 if self.flat else pin.difference(self.model, q0, q1)

    @staticmethod
    def error(oMf: pin.SE3, p_des: np.ndarray, R_des: np.ndarray, out: np.ndarray) -> float:
        """``out ← (p_des − p, R log3(Rᵀ R_des))``, the pose error in world axes [m, rad];
        returns its largest component."""
        R = oMf.rotation
        out[:3] = p_des - oMf.translation
        out[3:] = R @ pin.log3(R.T @ R_des)
        return float(np.max(np.abs(out)))

    def newton(self, q: np.ndarray, path: Path, u: float, tol: float, iterations: int
               ) -> tuple[np.ndarray, np.ndarray, float]:
        """Newton on the path pose at ``u`` from ``q``: ``(q, q' = J⁺ ξ at q, |error|∞)``.

        Each iteration is one Jacobian and one solve with two right-hand sides (the error
        and ξ(u)), so the last one also gives q' at the returned q.
        """
        p_des, R_des = path.position(u), path.rotation(u)
        rhs = np.empty((6, 2))
        rhs[:, 1] = path.twist(u)
        e = np.empty(6)
        err = math.inf
        for _ in range(iterations + 1):
            J, oMf = self.jacobian(q)
            err = self.error(oMf, p_des, R_des, e)
            rhs[:, 0] = e
            sol = self.solve(J, rhs)
            if err <= tol:
                break
            q = self.step(q, sol[:, 0])
        return q, sol[:, 1], err

    def refine(self, q: np.ndarray, path: Path, u: float, tol: float) -> np.ndarray:
        """``q`` moved onto the path pose at ``u``: FK first, and while the position or the
        rotation error exceeds ``tol`` [m, rad] a Newton step (at most 3)."""
        model, data, fid = self.model, self.data, self.fid
        p_des, R_des = path.position(u), path.rotation(u)
        e = np.empty(6)
        for _ in range(3):
            pin.forwardKinematics(model, data, q)
            if self.error(pin.updateFramePlacement(model, data, fid), p_des, R_des, e) \
                    <= tol / math.sqrt(3.0):  # each norm within tol
                break
            J = pin.computeFrameJacobian(model, data, q, fid, _LWA)
            try:
                q = self.step(q, self.solve(J, e))
            except np.linalg.LinAlgError:  # pragma: no cover - the walk refused singular paths
                break
        return q


class WalkFailure(Exception):
    """Where and why a walk failed; ``rates``: q' at the nodes solved, (N, nv), or ``None``."""

    def __init__(self, u: float, reason: str, joint: int | None = None,
                 rates: np.ndarray | None = None, final: bool = False) -> None:
        self.u, self.reason, self.joint, self.rates = u, reason, joint, rates
        self.final = final  # a finer grid cannot help (a joint limit at an exact IK node)
        super().__init__(reason)


def walk(robot: Robot, path: Path, q_start: np.ndarray, tol: float, ud_max: float,
         velocity: np.ndarray, fit_rtol: float = FIT_RTOL,
         min_nodes_redundant: int = MIN_NODES, substeps: int = 1
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Chebyshev coefficients of q'(u) (n, nv) and the configurations at u = 0 (the
    start refined onto the path's start pose to 1e-13) and u = 1.

    The first grid is walked; when its fit is not accurate, the degree needed is estimated
    from the decay of the coefficients and the grid refined: a 6-joint arm keeps the nodes
    already solved (exact IK points whatever the steps) and solves only the new ones, each
    by Newton from the cubic Hermite interpolation of its two neighbours; more joints walk
    the finer grid again (their self-motion depends on the steps).

    ``ud_max`` [1/s], the peak u̇ of the unstretched profile, and the joint ``velocity``
    limits give the stretch a failure's message reports: ``max |q'_j| u̇_max / v_j`` over the
    nodes solved (an estimate of the λ the path would need, from its velocity alone).

    ``fit_rtol``: the fit's accuracy at the validation nodes, relative to max |q'|.
    ``min_nodes_redundant``: the first degree M for an arm of more than 6 joints, whose
    nodes follow the minimum-norm flow only to the RK4 error (∝ M⁻⁴), which the series'
    integral q(u) inherits in the self-motion; ``substeps``: RK4 steps per walk interval for
    such an arm (the error ∝ substeps⁻⁴ at the cost of as many Jacobians).

    Raises:
        PathError: No accurate walk on the finest grid.
    """
    kin = Kinematics(robot)
    m = MIN_NODES if kin.square else min_nodes_redundant
    failure: WalkFailure | None = None
    prev: tuple[np.ndarray, np.ndarray] | None = None
    max_nodes = int(path.max_nodes)
    while m <= max_nodes:
        try:
            if prev is not None and kin.square:
                qs, dqs = _refine_grid(kin, path, prev, 2 * m, tol)
            else:
                qs, dqs = _walk_grid(kin, path, q_start, 2 * m, tol, substeps)
        except WalkFailure as exc:
            failure = exc
            if exc.final:
                break
            if prev is not None:  # the refinement failed: walk this grid instead
                prev = None
                continue
            m *= 2
            continue
        coef = coefficients(dqs[0::2])
        u_odd = lobatto(2 * m)[1::2]
        fit = np.asarray(cheb.chebval(2.0 * u_odd - 1.0, coef)).T
        scale = max(float(np.nanmax(np.abs(dqs))), 1e-300)
        err = np.nan_to_num(np.abs(fit - dqs[1::2]) / scale, nan=0.0)
        if float(np.max(err)) <= fit_rtol:
            return chop(coef, scale, fit_rtol), qs[0], qs[-1]
        i_odd, j_odd = (int(x) for x in np.unravel_index(int(np.argmax(err)), err.shape))
        limit = (f", the node limit of this {path.noun}" if m >= max_nodes else "")
        failure = WalkFailure(float(u_odd[i_odd]), f"the joint path is not smooth enough to "
                               f"follow (fit error {float(np.max(err)):.2g} of max |q'| with "
                               f"{m + 1} nodes{limit}): a singularity near the {path.noun}",
                               j_odd, dqs[0::2])
        # the nodes to keep: all of a walked grid, the fit nodes of a refined one
        prev = (qs, dqs) if np.all(np.isfinite(dqs)) else (qs[0::2], dqs[0::2])
        m = next_degree(coef, scale, m, max_nodes, fit_rtol)
    assert failure is not None
    lam = None
    reason = failure.reason
    if not failure.final and path.split_hint:  # every grid up to the node limit failed
        reason += (f", or the {path.noun} is too long for one series of at most "
                   f"{max_nodes + 1} nodes: {path.split_hint}")
    joint = failure.joint
    rates = failure.rates
    if rates is not None and rates.size and np.all(np.isfinite(rates)):
        need = np.max(np.abs(rates), axis=0) * ud_max / velocity
        j_need = int(np.argmax(need))
        if need[j_need] > 1.0:
            lam = float(need[j_need])
            reason += (f"; joint {robot.joint_names[j_need]!r} would already need a time "
                       f"stretch λ ≥ {lam:.3g} at the nodes solved (unbounded at a "
                       "singularity)")
            joint = j_need if failure.joint is None else failure.joint
    raise path_error(robot, path, failure.u, reason, joint, lam)


def _refine_grid(kin: Kinematics, path: Path, prev: tuple[np.ndarray, np.ndarray], n: int,
                 tol: float) -> tuple[np.ndarray, np.ndarray]:
    """A 6-joint arm's nodes on the Lobatto grid of ``n`` intervals from those of a coarser
    one (``prev``, nested in it): kept, and the new ones by Newton from the cubic Hermite
    interpolation of their neighbours (a correction larger than a tenth of the joints'
    change between the neighbours is a failure: walk instead). Of the odd (validation)
    nodes only every :data:`VALIDATION_STRIDE`-th is solved; the others are NaN."""
    qs_old, dqs_old = prev
    n_old = len(qs_old) - 1
    r = n // n_old
    u_old, u = lobatto(n_old), lobatto(n)
    qs = np.empty((n + 1, qs_old.shape[1]))
    dqs = np.empty((n + 1, dqs_old.shape[1]))
    qs[::r], dqs[::r] = qs_old, dqs_old
    qs[1::2] = np.nan  # validation nodes: only every VALIDATION_STRIDE-th one is solved
    dqs[1::2] = np.nan
    for i in range(n + 1):
        if i % r == 0 or (i % 2 == 1 and (i // 2) % VALIDATION_STRIDE != 0):
            continue
        k = i // r
        h = float(u_old[k + 1] - u_old[k])
        s = float(u[i] - u_old[k]) / h
        delta = kin.diff(qs_old[k], qs_old[k + 1])
        p = ((s**3 - 2 * s**2 + s) * h * dqs_old[k] + (-2 * s**3 + 3 * s**2) * delta
             + (s**3 - s**2) * h * dqs_old[k + 1])
        seed = kin.step(qs_old[k], p)
        try:
            q, dq, err = kin.newton(seed, path, float(u[i]), NEWTON_TOL, 8)
        except np.linalg.LinAlgError:
            raise WalkFailure(float(u[i]), "the Jacobian is singular") from None
        if err > tol or np.max(np.abs(kin.diff(seed, q))) > 0.1 * np.max(np.abs(delta)) + 1e-9:
            raise WalkFailure(float(u[i]), "refinement off its neighbours")
        kin.check_limits(q, float(u[i]))
        qs[i], dqs[i] = q, dq
    return qs, dqs


def _rk4(kin: Kinematics, path: Path, q: np.ndarray, k1: np.ndarray, u0: float, h: float,
         u1: float) -> np.ndarray:
    """One Runge–Kutta 4 step of ``q' = J⁺ ξ(u)`` from ``(u0, q)`` (``k1`` its rate there)
    to ``u1 = u0 + h``."""
    xi_h = path.twist(u0 + 0.5 * h)
    k2 = kin.solve(kin.jacobian(kin.step(q, 0.5 * h * k1))[0], xi_h)
    k3 = kin.solve(kin.jacobian(kin.step(q, 0.5 * h * k2))[0], xi_h)
    k4 = kin.solve(kin.jacobian(kin.step(q, h * k3))[0], path.twist(u1))
    return kin.step(q, (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))


def _walk_grid(kin: Kinematics, path: Path, q_start: np.ndarray, n: int, tol: float,
               substeps: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Configurations (n+1, nq) and q' = J⁺ ξ (n+1, nv) on the Lobatto grid of n intervals.

    Predictor: a Runge–Kutta 4 step of ``q' = J⁺ ξ(u)`` (always for more than 6 joints, whose
    self-motion it integrates; the first step of a 6-joint arm), else the cubic through the
    last two nodes and their q' (a 6-joint arm's Newton then lands on the same IK solution
    whatever the predictor). Corrector: Newton on the exact path pose. An arm of more than
    6 joints takes ``substeps`` RK4 steps per interval (its self-motion is the integral).
    """
    robot = kin.robot
    u = lobatto(n)
    qs = np.empty((n + 1, robot.nq))
    dqs = np.empty((n + 1, robot.nv))
    k = 0
    try:
        q, dq, err = kin.newton(q_start, path, 0.0, NEWTON_TOL, 8)
        if err > tol:
            raise WalkFailure(0.0, f"the start is {err:.3g} off the {path.noun}'s start pose")
        qs[0], dqs[0] = q, dq
        for k in range(1, n + 1):
            h = float(u[k] - u[k - 1])
            k1 = dqs[k - 1]
            if k == 1 or not kin.square:
                n_sub = substeps if not kin.square else 1
                pred, k1_s, u_s, h_s = q, k1, float(u[k - 1]), h / n_sub
                for i in range(n_sub):
                    u_e = float(u[k]) if i == n_sub - 1 else u_s + h_s
                    if i > 0:
                        k1_s = kin.solve(kin.jacobian(pred)[0], path.twist(u_s))
                    pred = _rk4(kin, path, pred, k1_s, u_s, h_s, u_e)
                    u_s = u_e
            else:  # cubic Hermite through (u[k-2], q, q') and (u[k-1], q, q'), extrapolated
                h0 = float(u[k - 1] - u[k - 2])
                r = (kin.diff(q, qs[k - 2]) + k1 * h0) / h0
                b = (dqs[k - 2] - k1 + 3.0 * r) / h0
                c = (b * h0 - r) / (h0 * h0)
                pred = kin.step(q, h * (k1 + h * (b + h * c)))
            q_new, dq_new, err = kin.newton(pred, path, float(u[k]), NEWTON_TOL, 8)
            if err > tol:
                raise WalkFailure(float(u[k]), f"Newton does not reach the {path.noun}'s pose "
                                   f"(residual {err:.3g}): a singularity or out of reach",
                                   rates=dqs[:k])
            jump = np.abs(kin.diff(q, q_new))
            bound = JUMP_FACTOR * h * np.maximum(np.abs(k1), np.abs(dq_new)) + 1e-9
            if np.any(jump > bound):
                jnt = int(np.argmax(jump - bound))
                raise WalkFailure(float(u[k]), f"the joints jump by {float(jump[jnt]):.3g} "
                                   "in one path step (a branch flip at a singularity)", jnt,
                                   dqs[:k])
            kin.check_limits(q_new, float(u[k]))
            q = q_new
            qs[k], dqs[k] = q, dq_new
    except np.linalg.LinAlgError:
        raise WalkFailure(float(u[k]), "the Jacobian is singular",
                           rates=dqs[:k] if k > 0 else None) from None
    if not np.all(np.isfinite(dqs)):
        raise WalkFailure(1.0, "the Jacobian is singular (non-finite joint rates)")
    return qs, dqs


def path_error(robot: Robot, path: Path, u: float, reason: str, joint: int | None = None,
                time_scale: float | None = None) -> PathError:
    xyz = path.position(u)
    name = robot.joint_names[joint] if joint is not None else None
    where = f"at u = {u:.4g} (TCP at {xyz[0]:.4f}, {xyz[1]:.4f}, {xyz[2]:.4f} m)"
    jtxt = f", joint {name!r}" if name is not None else ""
    return PathError(f"{path.kind} of {robot.name} fails {where}{jtxt}: {reason}", u=u, xyz=xyz,
                     joint=name, time_scale=time_scale)
