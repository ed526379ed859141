"""The frozen :class:`Robot`: Pinocchio model, end-effector frame, per-joint limits.

Joints supported: 1-DoF joints with position limits (revolute, prismatic, helical) and
continuous (unbounded revolute, ``nq = 2``, ``nv = 1``) joints. Configurations are
Pinocchio configurations (``nq`` values); velocities and the S-curve core live in the
tangent space (``nv`` values). Robots are made by :func:`scurve_ptp.load_robot`.
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError
from .reach import Reach, reach_bound, sampled_reach

__all__ = ["Limits", "Robot", "check_robot"]


class Limits(NamedTuple):
    """Velocity, acceleration, jerk and snap limits, each (nv,) [u/s … u/s⁴].

    The fields are named as :class:`scurve_ptp.Peaks`' (``v, a, j, s``); the robot's own
    attributes spell them out (:attr:`Robot.velocity` …).
    """

    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    s: np.ndarray


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot arm: Pinocchio model, end-effector frame and per-joint limits.

    Attributes:
        name: Name (bundled name or the URDF's file stem).
        model: The Pinocchio model (locked joints already removed).
        data: A ``pin.Data`` for ``model`` (scratch space, not thread-safe).
        visual_model: Visual geometry, or ``None`` when the URDF has none loadable.
        collision_model: Collision geometry, or ``None``.
        ee_frame: Name of the end-effector frame.
        ee_frame_id: Its Pinocchio frame index.
        velocity: Velocity limits per tangent joint, shape (nv,) [rad/s or m/s].
        acceleration: Acceleration limits, (nv,) [rad/s² or m/s²].
        jerk: Jerk limits, (nv,) [rad/s³ or m/s³].
        snap: Snap limits, (nv,) [rad/s⁴ or m/s⁴].
        lower: Lower position limits, (nq,) [rad or m]; ``-inf`` for the (cos, sin) entries
            of continuous joints (unbounded).
        upper: Upper position limits, (nq,); ``+inf`` for continuous joints.
        home: Home configuration, (nq,).
        urdf_path: The URDF file.
        package_dirs: Folders searched for ``package://`` paths.
        joint_names: Names of the (non-locked) joints, in model order.
    """

    name: str
    model: pin.Model
    data: pin.Data
    visual_model: pin.GeometryModel | None
    collision_model: pin.GeometryModel | None
    ee_frame: str
    ee_frame_id: int
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    snap: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    home: np.ndarray
    urdf_path: pathlib.Path
    package_dirs: tuple[str, ...]
    joint_names: tuple[str, ...] = ()
    # Index helpers (filled in __post_init__): bounded q entries, continuous joints' q index.
    _bounded_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    _continuous_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    _revolute_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)

    def __post_init__(self) -> None:
        bounded, continuous, revolute = [], [], []
        for jm in self.model.joints[1:]:
            if jm.nq == 1 and jm.nv == 1:
                bounded.append(jm.idx_q)
                sn = jm.shortname()
                if sn.startswith("JointModelR") and not sn.startswith("JointModelRUB"):
                    revolute.append(jm.idx_q)
            else:  # validated in load_robot: nq = 2, nv = 1 (continuous)
                continuous.append(jm.idx_q)
        object.__setattr__(self, "_bounded_q", np.asarray(bounded, dtype=int))
        object.__setattr__(self, "_continuous_q", np.asarray(continuous, dtype=int))
        object.__setattr__(self, "_revolute_q", np.asarray(revolute, dtype=int))
        for arr in (self.velocity, self.acceleration, self.jerk, self.snap, self.lower,
                    self.upper, self.home):
            arr.setflags(write=False)

    @property
    def nq(self) -> int:
        """Configuration size."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Tangent (velocity) size = number of 1-DoF joints."""
        return int(self.model.nv)

    @property
    def limits(self) -> Limits:
        """``Limits(v, a, j, s)``: velocity, acceleration, jerk and snap limits, each (nv,)."""
        return Limits(self.velocity, self.acceleration, self.jerk, self.snap)

    @cached_property
    def reach(self) -> Reach:
        """How far the end-effector frame can get from the first joint (computed once).

        See :class:`Reach`: a sampled estimate (2000 random in-limit configurations, a
        lower bound) and a sure upper bound (the sum of the joint-to-joint distances along
        the chain, plus the travel of prismatic joints).
        """
        return sampled_reach(self)

    @cached_property
    def reach_bound(self) -> tuple[np.ndarray, float]:
        """``(origin, bound)`` of :attr:`reach` without the sampled estimate (cheap: a sum
        over the chain, no FK): the first joint's world position [m] and the sure upper
        bound of the end-effector's distance from it [m]."""
        return reach_bound(self)

    @property
    def frame_names(self) -> tuple[str, ...]:
        """All frame names of the model."""
        return tuple(f.name for f in self.model.frames)

    def fk(self, q: Any, frame: str | None = None) -> pin.SE3:
        """Placement of the end-effector frame (or ``frame``) in the world.

        Args:
            q: Configuration, nq values.
            frame: Another frame name; default the end-effector frame.

        Returns:
            A copy of ``oMf`` (``pin.SE3``).
        """
        qv = self.check_configuration("q", q)
        fid = self.ee_frame_id if frame is None else self.frame_id(frame)
        pin.forwardKinematics(self.model, self.data, qv)
        return pin.updateFramePlacement(self.model, self.data, fid).copy()

    def frame_id(self, frame: str) -> int:
        """Frame index of ``frame``; :class:`InvalidInputError` listing the frames if unknown."""
        if not isinstance(frame, str) or not self.model.existFrame(frame):
            raise InvalidInputError("frame", frame, "one of the model's frames: "
                                    + ", ".join(self.frame_names))
        return int(self.model.getFrameId(frame))

    # -- configurations -----------------------------------------------------------------
    def check_configuration(self, name: str, q: Any, *, limits: bool = False,
                            tol: float = 1e-9) -> np.ndarray:
        """Validate a configuration (nq finite values; continuous joints normalised).

        Args:
            name: Argument name for the error message.
            q: Configuration.
            limits: Also require the position limits (with ``tol``).
            tol: Tolerance on the limits [rad or m].

        Raises:
            InvalidInputError: Wrong size, non-finite, a continuous joint's (cos, sin) not of
                unit norm (tolerance 1e-6), or (``limits=True``) outside the limits.
        """
        try:
            qv = np.array(q, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(name, q, f"a configuration of {self.nq} values") from None
        if qv.shape != (self.nq,):
            raise InvalidInputError(name, q, f"a configuration of {self.nq} values "
                                    f"(model.nq for {self.name})",
                                    detail=f"got shape {qv.shape}")
        for i, x in enumerate(qv.tolist()):
            if not math.isfinite(x):
                raise InvalidInputError(name, x, "a finite real number", i,
                                        what=self._q_joint(i))
        for i in self._continuous_q.tolist():
            nrm = math.hypot(qv[i], qv[i + 1])
            if abs(nrm - 1.0) > 1e-6:
                raise InvalidInputError(name, (float(qv[i]), float(qv[i + 1])),
                                        "(cos, sin) of unit norm for a continuous joint",
                                        i, what=self._q_joint(i),
                                        detail=f"{name}[{i}:{i + 2}], norm {nrm:.6g}")
            qv[i] /= nrm
            qv[i + 1] /= nrm
        if limits:
            for i in self._bounded_q.tolist():
                if not (self.lower[i] - tol <= qv[i] <= self.upper[i] + tol):
                    raise InvalidInputError(
                        name, float(qv[i]), f"[{self.lower[i]:.6g}, {self.upper[i]:.6g}] "
                        f"({self._q_joint_name(i)})", i, what=self._q_joint(i))
        return qv

    def within_limits(self, q: Any, tol: float = 0.0) -> bool:
        """True if the bounded joints of ``q`` are within ``[lower - tol, upper + tol]``."""
        qv = np.asarray(q, dtype=float)
        b = self._bounded_q
        return bool(np.all(qv[b] >= self.lower[b] - tol) and np.all(qv[b] <= self.upper[b] + tol))

    def clip(self, q: Any) -> np.ndarray:
        """``q`` with bounded joints clipped into their limits and continuous ones normalised."""
        qv = np.array(q, dtype=float)
        b = self._bounded_q
        qv[b] = np.minimum(np.maximum(qv[b], self.lower[b]), self.upper[b])
        for i in self._continuous_q.tolist():
            nrm = math.hypot(qv[i], qv[i + 1])
            qv[i], qv[i + 1] = (qv[i] / nrm, qv[i + 1] / nrm) if nrm > 0 else (1.0, 0.0)
        return qv

    def nearest_equivalent(self, q: Any, q_ref: Any) -> np.ndarray:
        """``q`` with each bounded revolute joint moved by a multiple of 2π towards ``q_ref``.

        Only shifts that stay within the limits are used (joints whose range exceeds 2π, as
        on the UR5), so the result has the same end-effector pose as ``q``.
        """
        qv = np.array(q, dtype=float)
        ref = np.asarray(q_ref, dtype=float)
        two_pi = 2.0 * math.pi
        for i in self._revolute_q.tolist():
            if self.upper[i] - self.lower[i] < two_pi:
                continue
            best = qv[i]
            k0 = round((ref[i] - qv[i]) / two_pi)
            for k in (k0, k0 - 1, k0 + 1):
                cand = qv[i] + k * two_pi
                if self.lower[i] <= cand <= self.upper[i] and abs(cand - ref[i]) < abs(
                        best - ref[i]):
                    best = cand
            qv[i] = best
        return qv

    def integrate(self, q: Any, deltas: Any) -> np.ndarray:
        """Configurations ``pin.integrate(model, q, δ)`` for tangent displacements δ (N, nv).

        Returns an (N, nq) array; for a robot without continuous joints this is ``q + δ``.
        """
        d = np.atleast_2d(np.asarray(deltas, dtype=float))
        qv = np.asarray(q, dtype=float)
        if self.nq == self.nv and self._continuous_q.size == 0:
            return qv[None, :] + d
        return np.array([pin.integrate(self.model, qv, row) for row in d])

    def difference(self, q: Any, qs: Any) -> np.ndarray:
        """Tangent displacements ``pin.difference(model, q, q_k)`` of configurations qs
        (N, nq) from ``q``, as an (N, nv) array."""
        qv = np.asarray(q, dtype=float)
        return np.array([pin.difference(self.model, qv, row)
                         for row in np.atleast_2d(np.asarray(qs, dtype=float))])

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        """A configuration drawn uniformly within the limits (continuous: angle in [-π, π))."""
        q = np.zeros(self.nq)
        b = self._bounded_q
        q[b] = rng.uniform(self.lower[b], self.upper[b])
        for i in self._continuous_q.tolist():
            th = rng.uniform(-math.pi, math.pi)
            q[i], q[i + 1] = math.cos(th), math.sin(th)
        return q

    def mid_configuration(self) -> np.ndarray:
        """The mid-range configuration (continuous joints at angle 0)."""
        q = np.zeros(self.nq)
        b = self._bounded_q
        q[b] = 0.5 * (self.lower[b] + self.upper[b])
        for i in self._continuous_q.tolist():
            q[i], q[i + 1] = 1.0, 0.0
        return q

    def _q_joint(self, iq: int) -> str:
        """Name of the joint that configuration entry ``iq`` belongs to."""
        for jid, jm in enumerate(self.model.joints):
            if jid > 0 and jm.idx_q <= iq < jm.idx_q + jm.nq:
                return str(self.model.names[jid])
        return "?"  # pragma: no cover - every entry belongs to a joint

    def _q_joint_name(self, iq: int) -> str:
        return f"joint {self._q_joint(iq)!r}"

    def summary(self) -> dict[str, Any]:
        """A JSON-friendly summary: dof, ee_frame, joint names and limits."""
        return {
            "name": self.name,
            "dof": self.nv,
            "nq": self.nq,
            "ee_frame": self.ee_frame,
            "joints": list(self.joint_names),
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "velocity": self.velocity.tolist(),
            "acceleration": self.acceleration.tolist(),
            "jerk": self.jerk.tolist(),
            "snap": self.snap.tolist(),
            "home": self.home.tolist(),
            "urdf": str(self.urdf_path),
        }

    def __repr__(self) -> str:
        return (f"Robot(name={self.name!r}, nq={self.nq}, nv={self.nv}, "
                f"ee_frame={self.ee_frame!r})")


def check_robot(robot: Any) -> Robot:
    """``robot`` if it is a :class:`Robot`, else :class:`InvalidInputError`."""
    if not isinstance(robot, Robot):
        raise InvalidInputError("robot", robot, "a Robot (from load_robot(name_or_urdf))")
    return robot
