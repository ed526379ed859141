"""The frozen :class:`Robot`: Pinocchio model, end-effector frame, per-joint limits.

Joints supported: 1-DoF joints with position limits (revolute, prismatic, helical),
continuous (unbounded revolute, ``nq = 2``, ``nv = 1``) joints and Pinocchio's mimic joints
(``JointModelMimic``, ``nq = nv = 0``: no entry of their own in a configuration, see
:class:`MimicJoint`). Configurations are Pinocchio configurations (``nq`` values);
velocities and the S-curve core live in the tangent space (``nv`` values). Robots are made
by :func:`scurve_ptp.load_robot`.

Thread safety: every public method of a :class:`Robot` may run concurrently on one robot
from several threads. Pinocchio's scratch space (``pin.Data``) is never shared between
threads: :meth:`Robot.thread_data` gives each thread its own (:meth:`Robot.fk` and the IK
solver use it); :attr:`Robot.data` is kept for callers and not used by the package.
"""

from __future__ import annotations

import math
import pathlib
import threading
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..collision import geometry as collision
from ..collision import state as collision_state
from ..errors import InvalidInputError
from .reach import Reach, reach_bound, sampled_reach

__all__ = ["Limits", "MimicJoint", "Robot", "check_robot", "find_frame"]


class Limits(NamedTuple):
    """Velocity, acceleration, jerk and snap limits, each (nv,) [u/s … u/s⁴].

    The fields are named as :class:`scurve_ptp.Peaks`' (``v, a, j, s``); the robot's own
    attributes spell them out (:attr:`Robot.velocity` …).
    """

    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    s: np.ndarray


class MimicJoint(NamedTuple):
    """A joint whose position follows another one: ``q_name = multiplier · q_mimicked + offset``.

    Pinocchio models it as a ``JointModelMimic`` (``nq = nv = 0``): it has no entry in a
    configuration or in the limits, and every FK, Jacobian and velocity Pinocchio computes
    (hence every pose, plan sample and check) applies the relation exactly.
    """

    name: str
    mimicked: str
    multiplier: float
    offset: float


# Preferred frame types when several frames share a name: the link (BODY), then a frame the
# user added (OP_FRAME); a joint's frame and a fixed joint's frame come after.
_FRAME_PREFERENCE = (pin.FrameType.BODY, pin.FrameType.OP_FRAME)


def find_frame(model: pin.Model, name: Any, argument: str = "frame",
               frames_by_name: Mapping[str, list[int]] | None = None) -> int:
    """Index of the frame called ``name``.

    URDFs may give a joint and a link the same name (example-robot-data's Z1:
    ``gripperStator`` is a fixed joint's frame and a body frame); Pinocchio's
    ``getFrameId`` then refuses ("Several frames match"). The BODY frame is preferred,
    then the OP_FRAME; only when that still leaves several (or none of those types) is the
    name ambiguous.

    Args:
        model: The Pinocchio model.
        name: The frame name.
        argument: Argument name for the error message.
        frames_by_name: ``name -> frame indices`` of ``model`` (computed when ``None``).

    Raises:
        InvalidInputError: Not a str, unknown (the message lists the frame names), or
            ambiguous (the message lists the candidates with their types).
    """
    if frames_by_name is None:
        frames_by_name = _frames_by_name(model)
    ids = frames_by_name.get(name) if isinstance(name, str) else None
    if not ids:
        raise InvalidInputError(argument, name, "one of the model's frames: "
                                + ", ".join(frames_by_name))
    if len(ids) == 1:
        return ids[0]
    for kind in _FRAME_PREFERENCE:
        of_kind = [i for i in ids if model.frames[i].type == kind]
        if len(of_kind) == 1:
            return of_kind[0]
        if of_kind:
            ids = of_kind
            break
    cands = ", ".join(f"{model.frames[i].name} ({model.frames[i].type.name}, frame {i})"
                      for i in ids)
    raise InvalidInputError(argument, name, "an unambiguous frame name",
                            detail=f"{len(ids)} frames of that name and no single BODY or "
                            f"OP_FRAME among them: {cands}")


def _frames_by_name(model: pin.Model) -> dict[str, list[int]]:
    out: dict[str, list[int]] = {}
    for i, f in enumerate(model.frames):
        out.setdefault(f.name, []).append(i)
    return out


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot arm: Pinocchio model, end-effector frame and per-joint limits.

    Attributes:
        name: Name (bundled name or the URDF's file stem).
        model: The Pinocchio model (locked joints already removed).
        data: A ``pin.Data`` for ``model``, for the caller's own single-threaded use
            (not used by the package, which takes :meth:`thread_data`; not thread-safe).
        visual_model: Visual geometry, or ``None`` when the URDF has none loadable.
        collision_model: Collision geometry, or ``None``.
        ee_frame: Name of the end-effector frame.
        ee_frame_id: Its Pinocchio frame index.
        velocity: Velocity limits per tangent joint, shape (nv,) [rad/s or m/s].
        acceleration: Acceleration limits, (nv,) [rad/s² or m/s²].
        jerk: Jerk limits, (nv,) [rad/s³ or m/s³].
        snap: Snap limits, (nv,) [rad/s⁴ or m/s⁴]; ``+inf`` where none was given (a URDF
            or a MoveIt ``joint_limits.yaml`` carries none): 3rd-order plans only, a
            4th-order plan is refused (:func:`require_snap`).
        lower: Lower position limits, (nq,) [rad or m]; ``-inf`` for the (cos, sin) entries
            of continuous joints (unbounded).
        upper: Upper position limits, (nq,); ``+inf`` for continuous joints.
        home: Home configuration, (nq,).
        urdf_path: The URDF file, or ``None`` for a robot made from a ``pin.Model`` or a
            ``RobotWrapper``.
        package_dirs: Folders searched for ``package://`` paths.
        joint_names: Names of the nv planning joints (not locked, not mimic), in model
            order.
        srdf_path: The SRDF file read, or ``None``.
        named_configurations: SRDF ``group_state`` name -> configuration (nq,) of this
            (reduced) model, read-only (see :func:`~scurve_ptp.load_robot`'s ``srdf``).
        srdf_disabled_pairs: The SRDF's ``<disable_collisions>`` as ``(link_a, link_b,
            reason)`` (``reason`` ``""`` when the SRDF gives none), in file order. The pairs
            the collision check actually leaves out (SRDF, adjacent links, links rigidly
            attached, pairs in contact at home) are :attr:`disabled_pairs`.
        mimic_joints: The mimic joints (:class:`MimicJoint`) of ``model``.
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
    urdf_path: pathlib.Path | None
    package_dirs: tuple[str, ...]
    joint_names: tuple[str, ...] = ()
    srdf_path: pathlib.Path | None = None
    named_configurations: Mapping[str, np.ndarray] = field(
        default_factory=lambda: MappingProxyType({}))
    srdf_disabled_pairs: tuple[tuple[str, str, str], ...] = ()
    mimic_joints: tuple[MimicJoint, ...] = ()
    # Index helpers (filled in __post_init__): bounded q entries, continuous joints' q index.
    _bounded_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    _continuous_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    _revolute_q: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    # Frame name -> frame indices, and the per-thread scratch of thread_data().
    _frames: dict[str, list[int]] = field(init=False, repr=False, default_factory=dict)
    _local: threading.local = field(init=False, repr=False, default_factory=threading.local)

    def __post_init__(self) -> None:
        bounded, continuous, revolute = [], [], []
        mimicked = {m.mimicked for m in self.mimic_joints}
        for jid, jm in enumerate(self.model.joints):
            if jid == 0 or jm.nq == 0:  # the universe, a mimic joint
                continue
            if jm.nq == 1 and jm.nv == 1:
                bounded.append(jm.idx_q)
                sn = jm.shortname()
                # A mimicked joint is not shifted by 2 pi: its mimic would move by m 2 pi.
                if sn.startswith("JointModelR") and not sn.startswith("JointModelRUB") \
                        and self.model.names[jid] not in mimicked:
                    revolute.append(jm.idx_q)
            else:  # validated in load_robot: nq = 2, nv = 1 (continuous)
                continuous.append(jm.idx_q)
        object.__setattr__(self, "_bounded_q", np.asarray(bounded, dtype=int))
        object.__setattr__(self, "_continuous_q", np.asarray(continuous, dtype=int))
        object.__setattr__(self, "_revolute_q", np.asarray(revolute, dtype=int))
        object.__setattr__(self, "_frames", _frames_by_name(self.model))
        object.__setattr__(self, "_local", threading.local())
        named = {}
        for key, q in dict(self.named_configurations).items():
            arr = np.array(q, dtype=float)
            arr.setflags(write=False)
            named[key] = arr
        object.__setattr__(self, "named_configurations", MappingProxyType(named))
        for arr in (self.velocity, self.acceleration, self.jerk, self.snap, self.lower,
                    self.upper, self.home):
            arr.setflags(write=False)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.pop("_local", None)  # per-thread scratch: not pickled, made afresh
        state["named_configurations"] = dict(self.named_configurations)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        state = dict(state)
        state["named_configurations"] = MappingProxyType(state["named_configurations"])
        self.__dict__.update(state)
        object.__setattr__(self, "_local", threading.local())

    def thread_data(self) -> pin.Data:
        """A ``pin.Data`` of :attr:`model` owned by the calling thread.

        Made on a thread's first call (``createData``, ~20 µs) and reused by its later
        calls, so concurrent calls on one robot never share Pinocchio's scratch space.
        :meth:`fk` and the IK solver compute in it; its content is overwritten by the next
        call of the same thread (copy what you keep).
        """
        local = self._local
        data = getattr(local, "data", None)
        if data is None:
            data = self.model.createData()
            local.data = data
        return data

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
        """All frame names of the model (a name shared by several frames once)."""
        return tuple(self._frames)

    def fk(self, q: Any, frame: str | None = None) -> pin.SE3:
        """Placement of the end-effector frame (or ``frame``) in the world.

        Safe to call from several threads at once (each computes in its own
        :meth:`thread_data`).

        Args:
            q: Configuration, nq values.
            frame: Another frame name; default the end-effector frame. A name shared by
                several frames means the BODY frame, else the OP_FRAME (see
                :meth:`frame_id`).

        Returns:
            A copy of ``oMf`` (``pin.SE3``).
        """
        qv = self.check_configuration("q", q)
        fid = self.ee_frame_id if frame is None else self.frame_id(frame)
        data = self.thread_data()
        pin.forwardKinematics(self.model, data, qv)
        return pin.updateFramePlacement(self.model, data, fid).copy()

    def frame_id(self, frame: str) -> int:
        """Frame index of ``frame``.

        A name shared by several frames (a joint and its link, as on example-robot-data's
        Z1) means the BODY frame, else the single OP_FRAME of that name.

        Raises:
            InvalidInputError: Unknown (the message lists the frames) or ambiguous (several
                frames of that name and no single BODY or OP_FRAME among them; the message
                lists them with their types).
        """
        return find_frame(self.model, frame, "frame", self._frames)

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
        except OverflowError:  # an int beyond the float range, e.g. 10**400
            raise InvalidInputError(name, "an integer beyond the float range",
                                    f"a configuration of {self.nq} finite values") from None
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

    # -- collisions (scurve_ptp.collision) -------------------------------------------------
    @property
    def has_collision_geometry(self) -> bool:
        """Whether the robot has collision geometry (URDF ``<collision>`` elements)."""
        return collision.has_collision_geometry(self)

    @property
    def disabled_pairs(self) -> tuple[collision.DisabledPair, ...]:
        """The link pairs the collision check leaves out, each with its reason: the SRDF's
        ``<disable_collisions>``, adjacent links, links rigidly attached to each other, and
        (without an SRDF) pairs already in contact at :attr:`home`. Computed once (convex
        hulls of the collision meshes); ``()`` for a robot without collision geometry."""
        if not self.has_collision_geometry:
            return ()
        return collision.disabled_pairs(self)

    def in_collision(self, q: Any, scene: Any = None, clearance: float = 0.0, *,
                     exact: bool = True) -> bool:
        """Whether configuration ``q`` has two links, or a link and a scene object, closer
        than ``clearance`` [m]: by the exact collision meshes (default), or with
        ``exact=False`` by their convex hulls (faster, conservative: may say True where the
        meshes are apart, never False where they touch)."""
        return collision_state.in_collision(self, q, scene, clearance, exact=exact)

    def distance(self, q: Any, scene: Any = None, *, exact: bool = True
                 ) -> tuple[float, tuple[str, str] | None]:
        """``(metres, (name_a, name_b))``: the smallest distance over the active pairs at
        ``q`` (links and, with a scene, link–obstacle; negative: penetration) by the exact
        collision meshes (default), or with ``exact=False`` by their convex hulls (faster; a
        lower bound of the exact distance)."""
        return collision_state.distance(self, q, scene, exact=exact)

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
        """A JSON-friendly summary: dof, ee_frame, joint names and limits (a snap limit
        not given is ``None``); ``urdf`` and ``srdf`` are the files' paths or ``None``."""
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
            "snap": [x if math.isfinite(x) else None for x in self.snap.tolist()],
            "home": self.home.tolist(),
            "urdf": None if self.urdf_path is None else str(self.urdf_path),
            "srdf": None if self.srdf_path is None else str(self.srdf_path),
            "named_configurations": {k: v.tolist()
                                     for k, v in self.named_configurations.items()},
            "mimic_joints": [m._asdict() for m in self.mimic_joints],
        }

    def __repr__(self) -> str:
        return (f"Robot(name={self.name!r}, nq={self.nq}, nv={self.nv}, "
                f"ee_frame={self.ee_frame!r})")


def check_robot(robot: Any) -> Robot:
    """``robot`` if it is a :class:`Robot`, else :class:`InvalidInputError`."""
    if not isinstance(robot, Robot):
        raise InvalidInputError("robot", robot, "a Robot (from load_robot(name_or_urdf))")
    return robot


def require_snap(robot: Robot, order: int) -> None:
    """A profile of ``order`` 4 needs every joint's snap limit; 3rd order needs none.

    Raises:
        InvalidInputError: Naming ``snap`` and the first joint without one (``+inf``: none
            given, as from a URDF or a MoveIt ``joint_limits.yaml``), and how to give it.
    """
    if order != 4:
        return
    missing = np.flatnonzero(~np.isfinite(robot.snap))
    if missing.size:
        k = int(missing[0])
        raise InvalidInputError(
            "snap", float(robot.snap[k]), "a finite snap limit per joint for a 4th-order "
            "plan", k,
            what=robot.joint_names[k] if k < len(robot.joint_names) else "joint",
            detail="the robot has none (URDFs and MoveIt joint_limits.yaml carry no snap): "
            "give it as load_robot(..., snap=...) (CLI --snap), or plan with order=3")
