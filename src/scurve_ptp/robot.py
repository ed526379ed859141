"""Robots: :func:`load_robot`, the frozen :class:`Robot`, :func:`pose` and the bundled configs.

A robot is a Pinocchio model (with its visual and collision geometry), an end-effector frame
and per-joint limits on velocity, acceleration, jerk and snap. Bundled robots are TOML files
in the package's ``_robots`` folder (the repository's ``robots/``); any URDF works too, with
the limits given in Python (URDFs carry velocity limits only).

Joints supported: 1-DoF joints with position limits (revolute, prismatic, helical) and
continuous (unbounded revolute, ``nq = 2``, ``nv = 1``) joints. Configurations are
Pinocchio configurations (``nq`` values); velocities and the S-curve core live in the
tangent space (``nv`` values).
"""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import math
import pathlib
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache, cached_property
from typing import Any

import numpy as np
import pinocchio as pin

from ._validate import _find_not_a_number
from .errors import InvalidInputError, ScurvePtpError

__all__ = ["Reach", "Robot", "bundled_robots", "load_robot", "pose", "robots_dir", "erd_share_dir"]


# --------------------------------------------------------------------------------------------
# Locations
# --------------------------------------------------------------------------------------------
def robots_dir() -> pathlib.Path:
    """Folder of the bundled robot configs.

    ``scurve_ptp/_robots`` inside an installed wheel; the repository's ``robots/`` in an
    editable (development) install.
    """
    try:
        res = importlib.resources.files("scurve_ptp") / "_robots"
        if res.is_dir():
            return pathlib.Path(str(res))
    except (ModuleNotFoundError, TypeError):  # pragma: no cover - odd importers
        pass
    return pathlib.Path(__file__).resolve().parents[2] / "robots"


@cache
def erd_share_dir() -> str | None:
    """example-robot-data's ``share`` folder (for ``package://example-robot-data/...``).

    The wheel ships only data (no Python module); ``None`` if it is not installed.
    """
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    share = pathlib.Path(str(dist.locate_file("cmeel.prefix/share")))
    return str(share) if share.is_dir() else None


# --------------------------------------------------------------------------------------------
# Poses
# --------------------------------------------------------------------------------------------
def pose(xyz: Any, quat: Any = None, rpy: Any = None) -> pin.SE3:
    """A placement from a position and an orientation.

    Args:
        xyz: Position (x, y, z) [m].
        quat: Orientation quaternion ``(x, y, z, w)``, of unit norm within 1e-3 (then
            normalised exactly).
        rpy: Orientation as roll, pitch, yaw [rad], each within [-2π, 2π]
            (``R = Rz(yaw) Ry(pitch) Rx(roll)``).
            Give at most one of ``quat`` and ``rpy``; neither means the identity rotation.

    Returns:
        The ``pin.SE3`` placement.

    Raises:
        InvalidInputError: Wrong sizes, non-finite values, a quaternion whose norm is not
            1 within 1e-3 (zero included), an rpy angle beyond ±2π (degrees given as
            radians, most likely), or both ``quat`` and ``rpy``.
    """
    p = _finite_vector("xyz", xyz, 3)
    if quat is not None and rpy is not None:
        raise InvalidInputError("quat", quat, "give either quat or rpy, not both")
    if quat is not None:
        qv = _finite_vector("quat", quat, 4)
        nrm = float(np.linalg.norm(qv))
        if not abs(nrm - 1.0) <= _QUAT_NORM_TOL:
            raise InvalidInputError(
                "quat", [float(x) for x in qv], "a unit quaternion (x, y, z, w), "
                f"| |q| - 1 | <= {_QUAT_NORM_TOL:g}", detail=f"got |q| = {nrm:.6g}")
        qv = qv / nrm
        rot = pin.Quaternion(qv[3], qv[0], qv[1], qv[2]).toRotationMatrix()
    elif rpy is not None:
        r = _finite_vector("rpy", rpy, 3)
        for i, x in enumerate(r.tolist()):
            if abs(x) > _TWO_PI:
                raise InvalidInputError(
                    "rpy", x, "an angle in [-2π, 2π] [rad]",
                    detail=f"rpy[{i}]; angles are in radians, not degrees: "
                    f"{x:g} deg would be {math.radians(x):.6g} rad")
        rot = pin.rpy.rpyToMatrix(float(r[0]), float(r[1]), float(r[2]))
    else:
        rot = np.eye(3)
    return pin.SE3(np.asarray(rot, dtype=float), p)


def as_se3(name: str, value: Any) -> pin.SE3:
    """Validate a placement given as ``pin.SE3`` or a 4x4 homogeneous matrix.

    Raises:
        InvalidInputError: Not 4x4, non-finite, last row not (0, 0, 0, 1), or a rotation
            that is not orthonormal with determinant +1 (tolerance 1e-6).
    """
    if isinstance(value, pin.SE3):
        rot = value.rotation
        trans = value.translation
    else:
        try:
            mat = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(name, value, "a pin.SE3 or a 4x4 matrix") from None
        if mat.shape != (4, 4):
            raise InvalidInputError(name, value, "a pin.SE3 or a 4x4 matrix",
                                    detail=f"got shape {mat.shape}")
        if not np.all(np.isfinite(mat)):
            raise InvalidInputError(name, "matrix", "finite entries", detail="got NaN or inf")
        if float(np.max(np.abs(mat[3] - (0.0, 0.0, 0.0, 1.0)))) > 1e-9:
            raise InvalidInputError(name, mat[3].tolist(), "last row (0, 0, 0, 1)")
        rot = mat[:3, :3]
        trans = mat[:3, 3]
    if not (np.all(np.isfinite(rot)) and np.all(np.isfinite(trans))):
        raise InvalidInputError(name, "placement", "finite entries", detail="got NaN or inf")
    ortho = float(np.max(np.abs(rot.T @ rot - _EYE3)))
    det = float(np.linalg.det(rot))  # finite: the entries are
    if ortho > 1e-6 or abs(det - 1.0) > 1e-6:
        rows = [[float(x) for x in row] for row in np.asarray(rot, dtype=float)]
        raise InvalidInputError(
            name, rows, "a rotation with R^T R = I and det R = +1 (tolerance 1e-6)",
            detail=f"the value shown is R, the rotation block; max |R^T R - I| = "
            f"{ortho:.3g}, det R = {det:.6g}",
        )
    return pin.SE3(np.array(rot), np.array(trans))


_EYE3 = np.eye(3)
_QUAT_NORM_TOL = 1e-3  # | |q| - 1 | allowed for a quaternion given to pose()
_TWO_PI = 2.0 * math.pi


def _finite_vector(name: str, value: Any, n: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, f"{n} real numbers") from None
    if arr.shape != (n,):
        raise InvalidInputError(name, value, f"{n} real numbers", detail=f"got shape {arr.shape}")
    for i, x in enumerate(arr.tolist()):
        if not math.isfinite(x):
            raise InvalidInputError(name, x, "a finite real number", i, what="component")
    return arr


# --------------------------------------------------------------------------------------------
# Robot
# --------------------------------------------------------------------------------------------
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
    def limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(velocity, acceleration, jerk, snap)`` limits, each (nv,)."""
        return self.velocity, self.acceleration, self.jerk, self.snap

    @cached_property
    def reach(self) -> Reach:
        """How far the end-effector frame can get from the first joint (computed once).

        See :class:`Reach`: a sampled estimate (2000 random in-limit configurations, a
        lower bound) and a sure upper bound (the sum of the joint-to-joint distances along
        the chain, plus the travel of prismatic joints).
        """
        return _reach(self)

    @cached_property
    def reach_bound(self) -> tuple[np.ndarray, float]:
        """``(origin, bound)`` of :attr:`reach` without the sampled estimate (cheap: a sum
        over the chain, no FK): the first joint's world position [m] and the sure upper
        bound of the end-effector's distance from it [m]."""
        return _reach_bound(self)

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


@dataclass(frozen=True)
class Reach:
    """Reach of a robot's end-effector frame, measured from its first joint.

    Attributes:
        origin: World position of the first joint of the end-effector's chain [m] (fixed:
            the point the joint's own motion does not move).
        sampled: Largest distance of the end-effector frame from ``origin`` over 2000
            random in-limit configurations [m] (a lower bound of the true reach).
        bound: Sure upper bound of that distance [m]: the sum of the constant
            joint-to-joint distances along the chain and of the prismatic travels. A
            target farther than this is outside the workspace.
    """

    origin: np.ndarray
    sampled: float
    bound: float


_REACH_SAMPLES = 2000


def _reach_bound(robot: Robot) -> tuple[np.ndarray, float]:
    """(origin, sure bound) of the end-effector's distance from its chain's first joint."""
    model = robot.model
    fr = model.frames[robot.ee_frame_id]
    chain = []
    jid = int(fr.parentJoint)
    while jid > 0:
        chain.append(jid)
        jid = int(model.parents[jid])
    chain.reverse()
    if not chain:  # the frame is fixed to the world
        return np.array(robot.fk(robot.home).translation), 0.0
    first = chain[0]
    origin = np.array(model.jointPlacements[first].translation, dtype=float)
    bound = float(np.linalg.norm(fr.placement.translation))
    for k in chain:
        if k != first:
            bound += float(np.linalg.norm(model.jointPlacements[k].translation))
        jm = model.joints[k]
        if jm.shortname().startswith("JointModelP") and jm.nq == 1:
            i = jm.idx_q
            bound += max(abs(float(robot.lower[i])), abs(float(robot.upper[i])))
    return origin, bound


def _reach(robot: Robot) -> Reach:
    model = robot.model
    origin, bound = robot.reach_bound
    if bound == 0.0:  # the frame is fixed to the world
        return Reach(origin, 0.0, 0.0)
    rng = np.random.default_rng(0)
    data = model.createData()
    best = 0.0
    for _ in range(_REACH_SAMPLES):
        pin.forwardKinematics(model, data, robot.random_configuration(rng))
        p = pin.updateFramePlacement(model, data, robot.ee_frame_id).translation
        best = max(best, float(np.linalg.norm(p - origin)))
    return Reach(origin, best, max(bound, best))


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------
def _bundled_configs() -> dict[str, pathlib.Path]:
    folder = robots_dir()
    if not folder.is_dir():
        return {}
    return {p.stem: p for p in sorted(folder.glob("*.toml"))}


def bundled_robots() -> dict[str, dict[str, Any]]:
    """The bundled robots: name -> summary (dof, ee_frame, limits, home, urdf, description)."""
    out: dict[str, dict[str, Any]] = {}
    for name, path in _bundled_configs().items():
        cfg = _read_toml(path)
        dof = len(cfg.get("acceleration", []))
        out[name] = {
            "dof": dof,
            "ee_frame": cfg.get("ee_frame"),
            "urdf": cfg.get("urdf"),
            "description": cfg.get("description", ""),
            "velocity": cfg.get("velocity"),
            "acceleration": cfg.get("acceleration"),
            "jerk": cfg.get("jerk"),
            "snap": cfg.get("snap"),
            "home": cfg.get("home"),
            "locked_joints": dict(cfg.get("locked_joints", {})),
            "config": str(path),
        }
    return out


def _read_toml(path: pathlib.Path) -> dict[str, Any]:
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ScurvePtpError(f"robot config {path} is not valid TOML: {exc}") from None


def _resolve_package_path(url: str, package_dirs: Sequence[str]) -> pathlib.Path:
    rel = url[len("package://"):]
    for d in package_dirs:
        cand = pathlib.Path(d) / rel
        if cand.is_file():
            return cand
    raise InvalidInputError("urdf", url, "a file found under the package dirs: "
                            + ", ".join(package_dirs))


def load_robot(
    name_or_urdf: str | pathlib.Path,
    *,
    ee_frame: str | None = None,
    package_dirs: Sequence[str | pathlib.Path] | None = None,
    locked_joints: Sequence[str] | Mapping[str, float] = (),
    velocity: Any = None,
    acceleration: Any = None,
    jerk: Any = None,
    snap: Any = None,
    home: Any = None,
) -> Robot:
    """Load a bundled robot by name, or any URDF file.

    Bundled names: see :func:`bundled_robots` (``"ur5"``, ``"panda"``, ``"paper5dof"``;
    case-insensitive).
    For a URDF path, ``ee_frame`` and the acceleration, jerk and snap limits are required
    (URDFs carry none); velocity defaults to the URDF's ``velocity`` limits. For a bundled
    robot, any argument given overrides its config. Scalars broadcast to every joint.

    Args:
        name_or_urdf: Bundled name or path to a ``.urdf`` file.
        ee_frame: End-effector frame name.
        package_dirs: Extra folders for ``package://`` paths, one folder (str or path) or
            a sequence (example-robot-data's share folder and the URDF's own folder are
            always searched).
        locked_joints: Joints to remove, added to the config's locks (a joint in both: the
            value given here wins). Joint names, or a mapping name -> locked value [rad or
            m] (continuous joint: its angle [rad]). A value must be finite and within the
            joint's limits. A joint given without a value is locked at the config's home
            value for it (bundled robots), else at the neutral value (0, or the middle of
            the limits when 0 is outside them).
        velocity: Velocity limits [rad/s], scalar or one per remaining joint (nv).
        acceleration: Acceleration limits [rad/s²].
        jerk: Jerk limits [rad/s³].
        snap: Snap limits [rad/s⁴].
        home: Home configuration of the reduced model (nq); default the config's (without
            the entries of joints locked here), else the neutral configuration clipped
            into the limits.

    Returns:
        The :class:`Robot`.

    Raises:
        InvalidInputError: Unknown name or missing file, unknown ``ee_frame`` (the message
            lists the frames), unknown locked joint or a locked value that is not finite or
            outside the joint's limits, missing or invalid limits, unsupported
            joint types, a home outside the limits.
    """
    configs = _bundled_configs()
    cfg: dict[str, Any] = {}
    key = str(name_or_urdf)
    if isinstance(package_dirs, str | pathlib.Path):
        package_dirs = (package_dirs,)  # one folder, not a sequence of characters
    try:
        extra_dirs = [str(pathlib.Path(p)) for p in (package_dirs or ())]
    except TypeError:
        raise InvalidInputError("package_dirs", package_dirs,
                                "a folder or a sequence of folders") from None
    share = erd_share_dir()
    by_lower = {k.lower(): k for k in configs}
    if key.lower() in by_lower and not key.lower().endswith(".urdf"):
        key = by_lower[key.lower()]
        cfg = _read_toml(configs[key])
        name = key
        base = configs[key].parent
        dirs = [*extra_dirs, *([share] if share else []), str(base)]
        urdf_ref = str(cfg["urdf"])
        if urdf_ref.startswith("package://"):
            urdf_path = _resolve_package_path(urdf_ref, dirs)
        else:
            urdf_path = (base / urdf_ref).resolve()
    else:
        urdf_path = pathlib.Path(key).expanduser()
        if urdf_path.suffix.lower() != ".urdf" or not urdf_path.is_file():
            raise InvalidInputError(
                "name_or_urdf", key,
                "a bundled robot (" + ", ".join(sorted(configs)) + ") or an existing .urdf file",
            )
        urdf_path = urdf_path.resolve()
        name = urdf_path.stem
        dirs = [*extra_dirs, *([share] if share else [])]
    # The URDF's folder and its parents let package://<pkg>/... resolve in ad-hoc layouts.
    for parent in list(urdf_path.parents)[:4]:
        if str(parent) not in dirs:
            dirs.append(str(parent))

    ee = ee_frame if ee_frame is not None else cfg.get("ee_frame")
    if ee is None:
        raise InvalidInputError("ee_frame", None, "the name of the end-effector frame "
                                "(required for a URDF path)")
    if not isinstance(ee, str):
        raise InvalidInputError("ee_frame", ee, "a frame name (str)")

    model, collision, visual = _build_models(urdf_path, dirs)

    # -- locked joints --------------------------------------------------------------------
    cfg_locks: dict[str, Any] = dict(cfg.get("locked_joints", {}))
    user_locks: dict[Any, Any]
    if isinstance(locked_joints, Mapping):
        user_locks = dict(locked_joints)
    elif isinstance(locked_joints, str):
        user_locks = {locked_joints: None}
    else:
        try:
            user_locks = dict.fromkeys(locked_joints or ())
        except TypeError:
            raise InvalidInputError("locked_joints", locked_joints,
                                    "joint names, or a mapping name -> value") from None
    # The config's home (of the model reduced by the config's locks), by joint name.
    cfg_home = _home_by_joint(model, cfg.get("home"), set(cfg_locks)) if home is None else {}
    full_model = model
    lock_spec = {**cfg_locks, **user_locks}
    if lock_spec:
        ref = _clipped_neutral(model)
        ids = []
        for jname, val in lock_spec.items():
            if not isinstance(jname, str) or not model.existJointName(jname):
                raise InvalidInputError("locked_joints", jname, "joint names of the URDF: "
                                        + ", ".join(model.names[1:]))
            jid = model.getJointId(jname)
            jm = model.joints[jid]
            if val is None:
                if jname in cfg_home:
                    ref[jm.idx_q:jm.idx_q + jm.nq] = cfg_home[jname]
            else:
                ref[jm.idx_q:jm.idx_q + jm.nq] = _lock_value(model, jid, val)
            ids.append(jid)
        if len(set(ids)) == model.njoints - 1:
            raise InvalidInputError("locked_joints", sorted(lock_spec),
                                    "at least one joint must stay free",
                                    detail=f"the URDF has {model.njoints - 1} joints, all locked")
        geoms = [g for g in (visual, collision) if g is not None]
        if geoms:
            model, new_geoms = pin.buildReducedModel(model, geoms, ids, ref)
            it = iter(new_geoms)
            visual = next(it) if visual is not None else None
            collision = next(it) if collision is not None else None
        else:
            model = pin.buildReducedModel(model, ids, ref)

    # -- joints and frame -----------------------------------------------------------------
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if not ((jm.nq == 1 and jm.nv == 1) or (jm.nq == 2 and jm.nv == 1)):
            raise InvalidInputError(
                "name_or_urdf", str(urdf_path),
                "a model of revolute, prismatic and continuous joints",
                detail=f"joint {model.names[jid]!r} is {jm.shortname()}")
    if not model.existFrame(ee):
        raise InvalidInputError("ee_frame", ee, "one of the model's frames: "
                                + ", ".join(f.name for f in model.frames))
    fid = int(model.getFrameId(ee))

    nv, nq = int(model.nv), int(model.nq)
    lower = np.array(model.lowerPositionLimit, dtype=float)
    upper = np.array(model.upperPositionLimit, dtype=float)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 2:
            lower[jm.idx_q:jm.idx_q + 2] = -np.inf
            upper[jm.idx_q:jm.idx_q + 2] = np.inf
        else:
            i = jm.idx_q
            if not (np.isfinite(lower[i]) and np.isfinite(upper[i]) and lower[i] <= upper[i]):
                raise InvalidInputError("urdf limits", (float(lower[i]), float(upper[i])),
                                        "finite lower <= upper", i, what=str(model.names[jid]))

    joint_names = tuple(model.names[1:])

    def limit(arg_name: str, given: Any, default: Any) -> np.ndarray:
        value = given if given is not None else default
        if given is None and user_locks and value is not None:
            # The config's per-joint limits without the entries of the joints locked here.
            split = _home_by_joint(full_model, value, set(cfg_locks), tangent=True)
            if split and all(n in split for n in joint_names):
                value = np.concatenate([split[n] for n in joint_names])
        if value is None:
            raise InvalidInputError(
                arg_name, None, f"a positive limit per joint ({nv} values or a scalar)",
                detail="URDFs carry no acceleration, jerk or snap limits; pass them")
        return _limit_array(arg_name, value, nv, joint_names)

    urdf_vel = np.array(model.velocityLimit, dtype=float)
    vel_default = cfg.get("velocity") if cfg.get("velocity") is not None else urdf_vel
    if velocity is None and cfg.get("velocity") is None:
        bad = [k for k in range(nv) if not (np.isfinite(urdf_vel[k]) and urdf_vel[k] > 0)]
        if bad:
            raise InvalidInputError("velocity", float(urdf_vel[bad[0]]), "0 < value < inf",
                                    bad[0], what=joint_names[bad[0]], detail="the URDF gives "
                                    "no usable velocity limit; pass velocity=")
    vel = limit("velocity", velocity, vel_default)
    acc = limit("acceleration", acceleration, cfg.get("acceleration"))
    jrk = limit("jerk", jerk, cfg.get("jerk"))
    snp = limit("snap", snap, cfg.get("snap"))

    data = model.createData()
    proto = Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                  upper, np.zeros(nq), urdf_path, tuple(dirs), joint_names)
    home_src = home if home is not None else cfg.get("home")
    if home is None and cfg_home and user_locks:
        # The config's home without the entries of the joints locked here.
        home_src = np.concatenate([cfg_home[n] for n in joint_names]) \
            if all(n in cfg_home for n in joint_names) else home_src
    if home_src is None:
        home_q = proto.clip(_clipped_neutral(model))
    else:
        home_q = proto.check_configuration("home", home_src, limits=True)
    return Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                 upper, home_q, urdf_path, tuple(dirs), joint_names)


def _home_by_joint(model: pin.Model, home: Any, locked: set[str],
                   tangent: bool = False) -> dict[str, np.ndarray]:
    """A config's home (for the model without ``locked``) split by joint name; {} if none.

    ``tangent``: a per-tangent-joint vector (limits, nv entries) instead of a configuration.
    """
    if home is None or isinstance(home, int | float):
        return {}
    try:
        vals = np.asarray(home, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        return {}
    out: dict[str, np.ndarray] = {}
    i = 0
    for jid in range(1, model.njoints):
        jname = model.names[jid]
        if jname in locked:
            continue
        nq = model.joints[jid].nv if tangent else model.joints[jid].nq
        out[jname] = vals[i:i + nq]
        i += nq
    return out if i == vals.size else {}


def _lock_value(model: pin.Model, jid: int, val: Any) -> np.ndarray:
    """The configuration entries of joint ``jid`` locked at ``val`` (validated)."""
    jname = model.names[jid]
    jm = model.joints[jid]
    if jm.nq == 1:
        lo = float(model.lowerPositionLimit[jm.idx_q])
        hi = float(model.upperPositionLimit[jm.idx_q])
        valid = f"a finite value within the joint's limits [{lo:.6g}, {hi:.6g}] [rad or m]"
    else:
        lo, hi = -math.inf, math.inf
        valid = "a finite angle [rad] (continuous joint)"
    try:
        if isinstance(val, bool | np.bool_):
            raise TypeError
        x = float(val)
    except (TypeError, ValueError):
        raise InvalidInputError("locked_joints", val, valid,
                                detail=f"joint {jname!r}") from None
    if not math.isfinite(x) or not (lo <= x <= hi):
        raise InvalidInputError("locked_joints", x, valid, detail=f"joint {jname!r}")
    if jm.nq == 1:
        return np.array([x])
    return np.array([math.cos(x), math.sin(x)])


def _limit_array(name: str, value: Any, n: int,
                 joint_names: Sequence[str] = ()) -> np.ndarray:
    valid = f"a positive scalar or {n} positive values"
    try:
        if _find_not_a_number(value):  # numpy reads True as 1.0 and "1" as 1.0
            raise TypeError
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, valid, detail="real numbers, not booleans "
                                "or text") from None
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise InvalidInputError(name, value, f"a positive scalar or {n} positive values "
                                "(one per joint)", detail=f"got shape {arr.shape}")
    for i, x in enumerate(arr.tolist()):
        if not (x > 0.0 and math.isfinite(x)):
            raise InvalidInputError(name, x, "0 < value < inf", i,
                                    what=joint_names[i] if i < len(joint_names) else "joint")
    return arr.copy()


def _clipped_neutral(model: pin.Model) -> np.ndarray:
    q = np.array(pin.neutral(model), dtype=float)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 1:
            i = jm.idx_q
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            if np.isfinite(lo) and np.isfinite(hi) and not (lo <= q[i] <= hi):
                q[i] = 0.5 * (lo + hi)
    return q


def _build_models(urdf_path: pathlib.Path, dirs: Sequence[str]) -> tuple[
        pin.Model, pin.GeometryModel | None, pin.GeometryModel | None]:
    try:
        model, collision, visual = pin.buildModelsFromUrdf(str(urdf_path), package_dirs=list(dirs))
        return model, collision, visual
    except (ValueError, RuntimeError):
        pass
    # Geometry failed (e.g. a mesh that cannot be found): keep the kinematics, say so.
    try:
        model = pin.buildModelFromUrdf(str(urdf_path))
    except (ValueError, RuntimeError) as exc:
        raise InvalidInputError("name_or_urdf", str(urdf_path), "a URDF Pinocchio can parse",
                                detail=str(exc).strip()) from None
    import warnings

    warnings.warn(f"{urdf_path.name}: meshes could not be loaded (package dirs: "
                  f"{', '.join(dirs)}); visual_model and collision_model are None",
                  stacklevel=3)
    return model, None, None
