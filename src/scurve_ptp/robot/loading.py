"""Loading robots: :func:`load_robot` (bundled name, URDF, ``pin.Model`` or
``RobotWrapper``), TOML configs, locked and mimic joints, SRDF and MoveIt joint limits.

Bundled robots are TOML files in the package's ``_robots`` folder (the repository's
``robots/``); any URDF works too, with the limits given in Python (URDFs carry velocity
limits only). example-robot-data's wheel ships its URDFs and meshes as data only (no Python
module): :func:`erd_share_dir` finds them on disk.
"""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import math
import os
import pathlib
import sys
import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from functools import cache
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from .._validate import find_not_a_number
from ..errors import InvalidInputError, ScurvePtpError
from .model import MimicJoint, Robot, find_frame

__all__ = ["bundled_robots", "erd_share_dir", "load_robot", "robots_dir"]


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
    return pathlib.Path(__file__).resolve().parents[3] / "robots"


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


def _bundled_configs() -> dict[str, pathlib.Path]:
    folder = robots_dir()
    if not folder.is_dir():
        return {}
    return {p.stem: p for p in sorted(folder.glob("*.toml"))}


def bundled_robots() -> dict[str, dict[str, Any]]:
    """The bundled robots: name -> summary (dof, ee_frame, limits, home, urdf, srdf,
    description)."""
    out: dict[str, dict[str, Any]] = {}
    for name, path in _bundled_configs().items():
        cfg = _read_toml(path)
        dof = len(cfg.get("acceleration", []))
        out[name] = {
            "dof": dof,
            "ee_frame": cfg.get("ee_frame"),
            "urdf": cfg.get("urdf"),
            "srdf": cfg.get("srdf"),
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


def _resolve_package_path(url: str, package_dirs: Sequence[str],
                          argument: str = "urdf") -> pathlib.Path:
    rel = url[len("package://"):]
    for d in package_dirs:
        cand = pathlib.Path(d) / rel
        if cand.is_file():
            return cand
    raise InvalidInputError(argument, url, "a file found under the package dirs: "
                            + ", ".join(package_dirs))


def load_robot(
    name_or_urdf: str | os.PathLike[str] | pin.Model | Any,
    *,
    ee_frame: str | None = None,
    package_dirs: Sequence[str | pathlib.Path] | None = None,
    locked_joints: Sequence[str] | Mapping[str, float] = (),
    velocity: Any = None,
    acceleration: Any = None,
    jerk: Any = None,
    snap: Any = None,
    home: Any = None,
    srdf: str | os.PathLike[str] | None = None,
    joint_limits: str | os.PathLike[str] | None = None,
    collision_model: pin.GeometryModel | None = None,
    visual_model: pin.GeometryModel | None = None,
) -> Robot:
    """Load a bundled robot by name, any URDF file, a ``pin.Model`` or a ``RobotWrapper``.

    Bundled names: see :func:`bundled_robots` (``"ur5"``, ``"panda"``, ``"paper5dof"``;
    case-insensitive).
    For a URDF path or a model, ``ee_frame`` and the acceleration and jerk limits are
    required (URDFs carry none; keywords or a ``joint_limits`` file); velocity defaults to
    the URDF's (the model's ``velocityLimit``). For a bundled robot, any argument given
    overrides its config. Scalars broadcast to every joint.

    Limits, per joint and kind, come from the first of (precedence keyword > file >
    config/URDF): the keyword (``velocity=`` …, for every joint), the ``joint_limits``
    file's entry for that joint, the bundled config, the URDF (velocity only). The snap
    limit is optional: with none of them (URDFs and MoveIt files carry no snap)
    :attr:`Robot.snap` is ``+inf`` and only 3rd-order plans (``order=3``) can be made; a
    4th-order plan is refused with a message naming ``snap``.

    Mimic joints (URDF ``<mimic>``) are honoured as Pinocchio's ``JointModelMimic``
    (``buildModelFromUrdf(..., mimic=True)``): a mimic joint is not a planning joint, has
    no entry in configurations, limits or :attr:`Robot.joint_names`, and every pose
    follows ``q_mimic = multiplier · q_mimicked + offset`` exactly (listed in
    :attr:`Robot.mimic_joints`). From a URDF the mimic joint's own position range
    narrows the mimicked joint's (``lower``/``upper`` of the joint it follows, mapped
    through the relation), and its velocity limit / ``|multiplier|`` caps the URDF
    velocity default. Locking a mimicked joint locks its mimics; a mimic joint can be
    locked only with the joint it mimics (its value, if given, must follow the relation).
    A mimicked joint is never moved by 2π to shorten a move (its mimic would not follow).
    Mimicking a continuous joint is refused.

    Frame names: a name shared by several frames (a joint and a link) means the BODY
    frame, else the single OP_FRAME of that name; otherwise it is ambiguous (an error
    listing the candidates and their types).

    Args:
        name_or_urdf: Bundled name; path to a ``.urdf`` file; a ``pin.Model`` (copied;
            its geometry from ``collision_model`` / ``visual_model``); or a
            ``pinocchio.RobotWrapper`` (its ``model``, ``collision_model`` and
            ``visual_model``, copied; the keywords replace its geometry). A robot from a
            model has ``urdf_path = None`` and is named after ``model.name``.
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
        snap: Snap limits [rad/s⁴]; optional (see above: needed by 4th-order plans only).
        home: Home configuration of the reduced model (nq); default the config's (without
            the entries of joints locked here), else the SRDF's ``group_state`` called
            ``"home"``, ``"ready"`` or ``"default"`` (the first present, in that order),
            else the neutral configuration clipped into the limits. An explicit or
            configured home always wins over the SRDF.
        srdf: An SRDF file (a path or ``package://...``; default the bundled config's
            ``srdf``). Its ``group_state`` entries become
            :attr:`Robot.named_configurations` (name -> configuration of the reduced
            model): the joints a state names take its values (a continuous joint's value is
            its angle), the others their neutral value (0, or the middle of the limits);
            values of locked and mimic joints are ignored, and a state naming only such
            joints is left out. Its ``<disable_collisions>`` become
            :attr:`Robot.srdf_disabled_pairs`. Read with the standard library's XML parser
            (not ``pin.loadReferenceConfigurations``), so that every error names the
            state and the joint or link; a joint or link the URDF does not have is an
            error.
        joint_limits: A MoveIt ``joint_limits.yaml`` (path or ``package://...``): its
            ``joint_limits:`` mapping, per joint ``has_velocity_limits`` /
            ``max_velocity``, ``has_acceleration_limits`` / ``max_acceleration``,
            ``has_jerk_limits`` / ``max_jerk`` [rad/s … or m/s …]. A limit whose ``has_``
            flag is false or absent is not read (MoveIt has no snap); entries of locked
            and mimic joints are ignored; position limits (``has_position_limits``) and
            other keys are not read (the URDF's positions apply). Needs PyYAML.
        collision_model: Collision geometry of a ``pin.Model`` given as
            ``name_or_urdf`` (not with a name or a URDF path).
        visual_model: Visual geometry of a ``pin.Model``.

    Returns:
        The :class:`Robot`.

    Raises:
        InvalidInputError: Unknown name, missing file, or a ``name_or_urdf`` of another
            type (the message gives its type name); unknown or ambiguous ``ee_frame`` (the
            message lists the frames, or the candidates with their types); unknown locked
            joint or a locked value that is not finite or outside the joint's limits; a
            mimic joint locked alone; missing or invalid limits; unsupported joint types
            or a model with no movable joint (only fixed joints); a home outside the
            limits; an unreadable SRDF or joint-limits file, one naming a joint (or link)
            the model does not have, or a value that is not a positive number (a
            ``group_state`` value outside the joint's limits).
    """
    src = _source(name_or_urdf, package_dirs, collision_model, visual_model)
    name, urdf_path, dirs, cfg = src.name, src.urdf_path, src.dirs, src.cfg
    ee = _ee_frame_name(ee_frame, cfg, src.describe)
    full_model, collision, visual = src.model, src.collision, src.visual
    srdf_path = _srdf_path(srdf, cfg, src)
    srdf_doc = _read_srdf(srdf_path, full_model) if srdf_path is not None else None
    file_limits = _read_joint_limits(joint_limits, full_model, dirs) \
        if joint_limits is not None else {}
    cfg_locks: dict[str, Any] = dict(cfg.get("locked_joints", {}))
    user_locks = _parse_locks(locked_joints)
    # The config's home (of the model reduced by the config's locks), by joint name.
    cfg_home = _home_by_joint(full_model, cfg.get("home"), set(cfg_locks)) if home is None \
        else {}
    lock_spec = {**cfg_locks, **user_locks}
    model, visual, collision = _lock(full_model, visual, collision, lock_spec, cfg_home)
    fid = _check_joints(model, src.describe, ee)
    mimics = _mimic_joints(model)
    lower, upper = _position_limits(model, mimics, src.mimic_limits, src.describe)
    joint_names = _planning_joints(model)
    given = {"velocity": velocity, "acceleration": acceleration, "jerk": jerk, "snap": snap}
    # Without the entries of the joints locked here, when the config's limits are per joint.
    reduce = (full_model, set(cfg_locks)) if user_locks else None
    vel, acc, jrk, snp = (
        _limit(k, given[k], _limit_default(k, cfg, model, mimics, src.mimic_limits),
               joint_names, reduce, file_limits.get(k, {}), cfg.get(k) is None)
        for k in given)
    data = model.createData()
    proto = Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                  upper, np.zeros(model.nq), urdf_path, tuple(dirs), joint_names,
                  mimic_joints=mimics)
    named = _named_configurations(proto, full_model, srdf_doc, srdf_path, set(lock_spec)) \
        if srdf_doc is not None else {}
    home_q = _home(proto, home, cfg, cfg_home, bool(user_locks), named)
    return Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                 upper, home_q, urdf_path, tuple(dirs), joint_names, srdf_path, named,
                 srdf_doc.pairs if srdf_doc is not None else (), mimics)


class _Source(NamedTuple):
    """Where a robot comes from: its full model and geometry, before any lock."""

    name: str
    urdf_path: pathlib.Path | None
    dirs: list[str]
    cfg: dict[str, Any]
    model: pin.Model
    collision: pin.GeometryModel | None
    visual: pin.GeometryModel | None
    describe: str  # for messages: the URDF path or "pin.Model 'name'"
    base: pathlib.Path | None  # folder of relative config paths (srdf = "x.srdf")
    # Position and velocity limits of the URDF's mimic joints: name -> (lower, upper, v).
    mimic_limits: dict[str, tuple[float, float, float]]


def _source(obj: Any, package_dirs: Any, collision_model: Any, visual_model: Any) -> _Source:
    """The robot's source: a bundled name or URDF path, a pin.Model or a RobotWrapper."""
    geoms = {"collision_model": collision_model, "visual_model": visual_model}
    for key, g in geoms.items():
        if g is not None and not isinstance(g, pin.GeometryModel):
            raise _type_error(key, g, "a pin.GeometryModel or None")
    wrapper = getattr(pin, "RobotWrapper", None)
    if wrapper is not None and isinstance(obj, wrapper):
        model = obj.model
        collision_model = collision_model if collision_model is not None \
            else getattr(obj, "collision_model", None)
        visual_model = visual_model if visual_model is not None \
            else getattr(obj, "visual_model", None)
        if not isinstance(model, pin.Model):
            raise _type_error("name_or_urdf", obj, "a RobotWrapper with a pin.Model")
        obj = model
    if isinstance(obj, pin.Model):
        dirs = _extra_dirs(package_dirs)
        share = erd_share_dir()
        if share and share not in dirs:
            dirs.append(share)
        name = str(obj.name) or "robot"

        def copied(g: Any) -> pin.GeometryModel | None:
            return g.copy() if isinstance(g, pin.GeometryModel) else None

        return _Source(name, None, dirs, {}, pin.Model(obj), copied(collision_model),
                       copied(visual_model), f"pin.Model {name!r}", None, {})
    if not isinstance(obj, str | os.PathLike):
        raise _type_error("name_or_urdf", obj, "a bundled robot name (str), a .urdf path, "
                          "a pin.Model or a pinocchio RobotWrapper")
    for key, g in geoms.items():
        if g is not None:
            raise InvalidInputError(key, f"<{type(g).__name__}>", "None with a robot name "
                                    "or a URDF path (the URDF's geometry is loaded); given "
                                    "only with a pin.Model")
    name, urdf_path, dirs, cfg = _locate(obj, package_dirs)
    model, collision, visual = _build_models(urdf_path, dirs)
    base = urdf_path.parent if not cfg else pathlib.Path(str(cfg["_config"])).parent
    return _Source(name, urdf_path, dirs, cfg, model, collision, visual, str(urdf_path),
                   base, _mimic_urdf_limits(urdf_path, model))


def _type_error(argument: str, value: Any, valid: str) -> InvalidInputError:
    """An InvalidInputError whose message names the value's type only (one line, not the
    object's text); the error's ``value`` is the object itself."""
    err = InvalidInputError(argument, _TypeName(type(value)), valid,
                            detail=f"got a {type(value).__module__}.{type(value).__qualname__}")
    err.value = value
    return err


class _TypeName(str):
    """Shown as ``<TypeName object>`` in an error message."""

    def __new__(cls, tp: type) -> _TypeName:
        return super().__new__(cls, f"<{tp.__name__} object>")

    def __repr__(self) -> str:
        return str(self)


def _extra_dirs(package_dirs: Any) -> list[str]:
    if isinstance(package_dirs, str | pathlib.Path):
        package_dirs = (package_dirs,)  # one folder, not a sequence of characters
    try:
        return [str(pathlib.Path(p)) for p in (package_dirs or ())]
    except TypeError:
        raise InvalidInputError("package_dirs", package_dirs,
                                "a folder or a sequence of folders") from None


def _locate(name_or_urdf: str | os.PathLike[str], package_dirs: Any
            ) -> tuple[str, pathlib.Path, list[str], dict[str, Any]]:
    """``(name, urdf path, package dirs, config)`` of a bundled name or a URDF path."""
    configs = _bundled_configs()
    cfg: dict[str, Any] = {}
    key = os.fspath(name_or_urdf)
    extra_dirs = _extra_dirs(package_dirs)
    share = erd_share_dir()
    by_lower = {k.lower(): k for k in configs}
    if key.lower() in by_lower and not key.lower().endswith(".urdf"):
        key = by_lower[key.lower()]
        cfg = _read_toml(configs[key])
        cfg["_config"] = str(configs[key])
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
    return name, urdf_path, dirs, cfg


def _ee_frame_name(ee_frame: Any, cfg: dict[str, Any], describe: str) -> str:
    ee = ee_frame if ee_frame is not None else cfg.get("ee_frame")
    if ee is None:
        raise InvalidInputError("ee_frame", None, "the name of the end-effector frame "
                                f"(required for a URDF path or a model: {describe})")
    if not isinstance(ee, str):
        raise InvalidInputError("ee_frame", ee, "a frame name (str)")
    return ee


def _parse_locks(locked_joints: Any) -> dict[Any, Any]:
    """``locked_joints`` as a mapping joint name -> value (``None``: no value given)."""
    if isinstance(locked_joints, Mapping):
        return dict(locked_joints)
    if isinstance(locked_joints, str):
        return {locked_joints: None}
    try:
        return dict.fromkeys(locked_joints or ())
    except TypeError:
        raise InvalidInputError("locked_joints", locked_joints,
                                "joint names, or a mapping name -> value") from None


def _lock(model: pin.Model, visual: pin.GeometryModel | None,
          collision: pin.GeometryModel | None, lock_spec: dict[Any, Any],
          cfg_home: dict[str, np.ndarray]
          ) -> tuple[pin.Model, pin.GeometryModel | None, pin.GeometryModel | None]:
    """The model (and its geometry) reduced by the locked joints.

    A mimicked joint's mimics are locked with it (Pinocchio cannot keep a mimic of a
    locked joint); a mimic joint may be named only together with the joint it mimics.
    """
    if not lock_spec:
        return model, visual, collision
    mimics = {m.name: m for m in _mimic_joints(model)}
    ref = _clipped_neutral(model)
    ids = []
    values: dict[str, float] = {}
    for jname, val in lock_spec.items():
        if not isinstance(jname, str) or not model.existJointName(jname):
            raise InvalidInputError("locked_joints", jname, "joint names of the URDF: "
                                    + ", ".join(model.names[1:]))
        if jname in mimics:
            continue  # checked below, once every lock value is known
        jid = model.getJointId(jname)
        jm = model.joints[jid]
        if val is None:
            if jname in cfg_home:
                ref[jm.idx_q:jm.idx_q + jm.nq] = cfg_home[jname]
        else:
            ref[jm.idx_q:jm.idx_q + jm.nq] = _lock_value(model, jid, val)
        if jm.nq == 1:
            values[jname] = float(ref[jm.idx_q])
        ids.append(jid)
    for jname, val in lock_spec.items():
        if jname not in mimics:
            continue
        mim = mimics[jname]
        if mim.mimicked not in lock_spec:
            raise InvalidInputError(
                "locked_joints", jname, "joints that are not mimic joints, or a mimic joint "
                "together with the joint it mimics",
                detail=f"{jname!r} mimics {mim.mimicked!r} (q = {mim.multiplier:g} q_"
                f"{mim.mimicked} + {mim.offset:g}): lock {mim.mimicked!r}, its mimics follow")
        follows = mim.multiplier * values.get(mim.mimicked, 0.0) + mim.offset
        if val is not None and not isinstance(val, bool) and isinstance(val, int | float) \
                and abs(float(val) - follows) > 1e-9:
            raise InvalidInputError(
                "locked_joints", val, f"{follows:.9g} (= {mim.multiplier:g} · "
                f"{values.get(mim.mimicked, 0.0):.9g} + {mim.offset:g}), or no value",
                detail=f"mimic joint {jname!r} follows {mim.mimicked!r}")
    locked_names = {model.names[j] for j in ids}
    ids += [model.getJointId(m.name) for m in mimics.values() if m.mimicked in locked_names]
    if len(set(ids)) == model.njoints - 1:
        raise InvalidInputError("locked_joints", sorted(lock_spec),
                                "at least one joint must stay free",
                                detail=f"the URDF has {model.njoints - 1} joints, all locked")
    geoms = [g for g in (visual, collision) if g is not None]
    if not geoms:
        return pin.buildReducedModel(model, ids, ref), None, None
    reduced, new_geoms = pin.buildReducedModel(model, geoms, ids, ref)
    it = iter(new_geoms)
    visual = next(it) if visual is not None else None
    collision = next(it) if collision is not None else None
    return reduced, visual, collision


def _mimic_joints(model: pin.Model) -> tuple[MimicJoint, ...]:
    """The mimic joints of ``model`` (Pinocchio's ``JointModelMimic``), in model order."""
    out = []
    for jid, prim in zip(model.mimicking_joints, model.mimicked_joints, strict=True):
        mj = model.joints[int(jid)].extract()
        out.append(MimicJoint(str(model.names[int(jid)]), str(model.names[int(prim)]),
                              float(mj.scaling), float(mj.offset)))
    return tuple(out)


def _planning_joints(model: pin.Model) -> tuple[str, ...]:
    """Names of the joints with a tangent entry (not mimic), in model order."""
    return tuple(str(model.names[j]) for j in range(1, model.njoints) if model.joints[j].nv > 0)


def _mimic_urdf_limits(urdf_path: pathlib.Path, model: pin.Model
                       ) -> dict[str, tuple[float, float, float]]:
    """The URDF's own position and velocity limits of its mimic joints (the mimic model has
    none: the joints have no entry): name -> (lower, upper, velocity)."""
    names = [m.name for m in _mimic_joints(model)]
    if not names:
        return {}
    plain = pin.buildModelFromUrdf(str(urdf_path))  # parsed without mimic: joints of their own
    out = {}
    for n in names:
        jm = plain.joints[plain.getJointId(n)]
        i, k = jm.idx_q, jm.idx_v
        out[n] = (float(plain.lowerPositionLimit[i]), float(plain.upperPositionLimit[i]),
                  float(plain.velocityLimit[k]))
    return out


def _check_joints(model: pin.Model, describe: str, ee: str) -> int:
    """Supported joint types only, at least one of them; returns the end-effector frame's
    index (see :func:`~scurve_ptp.robot.model.find_frame`)."""
    if model.nv == 0:
        raise InvalidInputError(
            "name_or_urdf", describe, "a model with at least one movable joint (revolute, "
            "prismatic or continuous)", detail="it has no joint but fixed ones (nq = 0)")
    mimicked = {m.mimicked for m in _mimic_joints(model)}
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 0 and jm.nv == 0 and jm.shortname() == "JointModelMimic":
            continue
        if not ((jm.nq == 1 and jm.nv == 1) or (jm.nq == 2 and jm.nv == 1)):
            raise InvalidInputError(
                "name_or_urdf", describe,
                "a model of revolute, prismatic and continuous joints (and mimic joints)",
                detail=f"joint {model.names[jid]!r} is {jm.shortname()}")
        if jm.nq == 2 and model.names[jid] in mimicked:
            raise InvalidInputError(
                "name_or_urdf", describe, "mimic joints of bounded joints only",
                detail=f"continuous joint {model.names[jid]!r} is mimicked (its angle is "
                "defined up to 2π, so m·θ + offset is not)")
    return find_frame(model, ee, "ee_frame")


def _position_limits(model: pin.Model, mimics: tuple[MimicJoint, ...],
                     mimic_limits: dict[str, tuple[float, float, float]], describe: str
                     ) -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` (nq,): the URDF's, ±inf for a continuous joint's (cos, sin); a
    mimicked joint's range narrowed to where its mimics stay within theirs."""
    lower = np.array(model.lowerPositionLimit, dtype=float)
    upper = np.array(model.upperPositionLimit, dtype=float)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        if jm.nq == 0:
            continue  # a mimic joint
        if jm.nq == 2:
            lower[jm.idx_q:jm.idx_q + 2] = -np.inf
            upper[jm.idx_q:jm.idx_q + 2] = np.inf
        else:
            i = jm.idx_q
            if not (np.isfinite(lower[i]) and np.isfinite(upper[i]) and lower[i] <= upper[i]):
                raise InvalidInputError("urdf limits", (float(lower[i]), float(upper[i])),
                                        "finite lower <= upper", i, what=str(model.names[jid]))
    for mim in mimics:
        if mim.name not in mimic_limits:
            continue
        lo_m, hi_m, _ = mimic_limits[mim.name]
        i = model.joints[model.getJointId(mim.mimicked)].idx_q
        m, off = mim.multiplier, mim.offset
        if m == 0.0:
            ok = lo_m <= off <= hi_m
        else:
            a, b = sorted(((lo_m - off) / m, (hi_m - off) / m))
            lower[i], upper[i] = max(lower[i], a), min(upper[i], b)
            ok = lower[i] <= upper[i]
        if not ok:
            raise InvalidInputError(
                "name_or_urdf", describe, "mimic joints whose range can be followed",
                detail=f"{mim.name!r} = {m:g} {mim.mimicked} + {off:g} never lies within "
                f"its limits [{lo_m:.6g}, {hi_m:.6g}]")
    return lower, upper


def _limit_default(kind: str, cfg: dict[str, Any], model: pin.Model,
                   mimics: tuple[MimicJoint, ...],
                   mimic_limits: dict[str, tuple[float, float, float]]) -> Any:
    """The config's value of a limit; for the velocity the URDF's when there is none (a
    mimicked joint's capped by its mimics' velocity / |multiplier|). Not validated."""
    if kind != "velocity" or cfg.get("velocity") is not None:
        return cfg.get(kind)
    urdf_vel = np.array(model.velocityLimit, dtype=float)
    for mim in mimics:
        v_m = mimic_limits.get(mim.name, (0.0, 0.0, math.inf))[2]
        if mim.multiplier != 0.0 and math.isfinite(v_m) and v_m > 0.0:
            k = model.joints[model.getJointId(mim.mimicked)].idx_v
            urdf_vel[k] = min(urdf_vel[k], v_m / abs(mim.multiplier))
    return urdf_vel


def _limit(arg_name: str, given: Any, default: Any, joint_names: tuple[str, ...],
           reduce: tuple[pin.Model, set[str]] | None, from_file: dict[str, float],
           urdf_default: bool) -> np.ndarray:
    """One kind of limit per joint: the value given (every joint), else the joint-limits
    file's entry, else the default (config, or the URDF for the velocity). No snap anywhere
    is +inf ("none given": 3rd-order plans only)."""
    nv = len(joint_names)
    if given is not None:
        return _limit_array(arg_name, given, nv, joint_names)
    value = default
    if reduce is not None and value is not None:
        # The config's per-joint limits without the entries of the joints locked here.
        split = _home_by_joint(reduce[0], value, reduce[1], tangent=True)
        if split and all(n in split for n in joint_names):
            value = np.concatenate([split[n] for n in joint_names])
    urdf_vel = arg_name == "velocity" and urdf_default
    from_file = {n: v for n, v in from_file.items() if n in joint_names}
    if value is None and from_file:
        missing = [k for k, n in enumerate(joint_names) if n not in from_file]
        if missing:
            k = missing[0]
            raise InvalidInputError(
                arg_name, None, "a positive limit per joint", k, what=joint_names[k],
                detail=f"the joint-limits file has none for {joint_names[k]!r} and URDFs "
                f"carry no {arg_name} limits; pass {arg_name}= or add it to the file")
        # The file gives every joint's: nothing of the (absent) default is left.
        return _limit_array(arg_name, [from_file[n] for n in joint_names], nv, joint_names)
    if value is None and arg_name == "snap":
        return np.full(nv, math.inf)  # none given: Robot.snap documents it
    if value is None:
        raise InvalidInputError(
            arg_name, None, f"a positive limit per joint ({nv} values or a scalar)",
            detail="URDFs carry no acceleration or jerk limits; pass them, or give a "
            "joint_limits file with them")
    arr = np.array(value, dtype=float) if urdf_vel else _limit_array(arg_name, value, nv,
                                                                       joint_names)
    for k, n in enumerate(joint_names):
        if n in from_file:
            arr[k] = from_file[n]
    if urdf_vel:
        bad = [k for k in range(nv) if not (np.isfinite(arr[k]) and arr[k] > 0)]
        if bad:
            raise InvalidInputError("velocity", float(arr[bad[0]]), "0 < value < inf",
                                    bad[0], what=joint_names[bad[0]],
                                    detail="the URDF gives no usable velocity limit; pass "
                                    "velocity=")
    return _limit_array(arg_name, arr, nv, joint_names)


def _home(proto: Robot, home: Any, cfg: dict[str, Any], cfg_home: dict[str, np.ndarray],
          user_locked: bool, named: Mapping[str, np.ndarray]) -> np.ndarray:
    """The home configuration: given, the config's (less the joints locked here), the
    SRDF's home / ready / default state, or the neutral configuration clipped into the
    limits."""
    home_src = home if home is not None else cfg.get("home")
    if home is None and cfg_home and user_locked:
        # The config's home without the entries of the joints locked here.
        names = proto.joint_names
        home_src = np.concatenate([cfg_home[n] for n in names]) \
            if all(n in cfg_home for n in names) else home_src
    if home_src is None:
        for key in SRDF_HOME_STATES:
            if key in named:
                return np.array(named[key], dtype=float)
        return proto.clip(_clipped_neutral(proto.model))
    return proto.check_configuration("home", home_src, limits=True)


#: SRDF ``group_state`` names used as the home (the first present), when none is given.
SRDF_HOME_STATES = ("home", "ready", "default")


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
        if find_not_a_number(value):  # numpy reads True as 1.0 and "1" as 1.0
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
        if x < sys.float_info.min:  # subnormal: no precision left, and its powers underflow
            raise InvalidInputError(name, x, f"{sys.float_info.min:.3g} <= value < inf (a "
                                    "normal float; subnormal limits lose their precision)", i,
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
        model, collision, visual = pin.buildModelsFromUrdf(str(urdf_path), package_dirs=list(dirs),
                                                           mimic=True)
        return model, collision, visual
    except (ValueError, RuntimeError):
        pass
    # Geometry failed (e.g. a mesh that cannot be found): keep the kinematics, say so.
    try:
        model = pin.buildModelFromUrdf(str(urdf_path), mimic=True)
    except (ValueError, RuntimeError) as exc:
        raise InvalidInputError("name_or_urdf", str(urdf_path), "a URDF Pinocchio can parse",
                                detail=str(exc).strip()) from None
    import warnings

    warnings.warn(f"{urdf_path.name}: meshes could not be loaded (package dirs: "
                  f"{', '.join(dirs)}); visual_model and collision_model are None",
                  stacklevel=3)
    return model, None, None


def _file_path(argument: str, value: Any, dirs: Sequence[str],
               base: pathlib.Path | None) -> pathlib.Path:
    """An existing file given as a path (relative: to ``base``, else the working folder)
    or ``package://...``."""
    if not isinstance(value, str | os.PathLike):
        raise _type_error(argument, value, "a file path (str or path) or package://...")
    text = os.fspath(value)
    if isinstance(text, bytes):
        raise _type_error(argument, value, "a file path (str or path) or package://...")
    if text.startswith("package://"):
        return _resolve_package_path(text, dirs, argument)
    path = pathlib.Path(text).expanduser()
    if not path.is_absolute() and base is not None and (base / path).is_file():
        path = base / path
    if not path.is_file():
        raise InvalidInputError(argument, text, "an existing file")
    return path.resolve()


def _srdf_path(srdf: Any, cfg: dict[str, Any], src: _Source) -> pathlib.Path | None:
    """The SRDF to read: given, else the bundled config's ``srdf``, else none."""
    if srdf is not None:
        return _file_path("srdf", srdf, src.dirs, None)
    if cfg.get("srdf") is not None:
        return _file_path("srdf", str(cfg["srdf"]), src.dirs, src.base)
    return None


class _Srdf(NamedTuple):
    """What the robot layer reads from an SRDF."""

    states: dict[str, dict[str, list[float]]]  # group_state name -> joint -> values
    pairs: tuple[tuple[str, str, str], ...]  # disable_collisions (link_a, link_b, reason)


def _read_srdf(path: pathlib.Path, model: pin.Model) -> _Srdf:
    """``group_state`` and ``disable_collisions`` of an SRDF, checked against the (full)
    model: every joint named must be one of its joints, every link one of its links."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise InvalidInputError("srdf", str(path), "an SRDF (XML) file",
                                detail=str(exc)) from None
    if root.tag != "robot":
        raise InvalidInputError("srdf", str(path), "an SRDF file (root element <robot>)",
                                detail=f"root element <{root.tag}>")
    links = {f.name for f in model.frames if f.type == pin.FrameType.BODY}
    joints = set(model.names[1:])
    states: dict[str, dict[str, list[float]]] = {}
    for gs in root.iter("group_state"):
        sname = gs.get("name")
        if not sname:
            raise InvalidInputError("srdf", str(path), "group_state elements with a name")
        values: dict[str, list[float]] = {}
        for j in gs.iter("joint"):
            jname = str(j.get("name"))
            if jname not in joints:
                raise InvalidInputError(
                    "srdf", jname, "joints of the model: " + ", ".join(model.names[1:]),
                    detail=f"{path}: group_state {sname!r}")
            try:
                values[jname] = [float(x) for x in (j.get("value") or "").split()]
            except ValueError:
                values[jname] = []
            if len(values[jname]) != 1 or not math.isfinite(values[jname][0]):
                raise InvalidInputError(
                    "srdf", j.get("value"), "one finite number [rad or m]",
                    detail=f"{path}: group_state {sname!r}, joint {jname!r}")
        states[sname] = values
    pairs = []
    for dc in root.iter("disable_collisions"):
        a, b = dc.get("link1"), dc.get("link2")
        for link in (a, b):
            if link not in links:
                raise InvalidInputError("srdf", link, "links of the model: "
                                        + ", ".join(sorted(links)),
                                        detail=f"{path}: disable_collisions")
        pairs.append((str(a), str(b), dc.get("reason") or ""))
    return _Srdf(states, tuple(pairs))


def _named_configurations(proto: Robot, full_model: pin.Model, srdf: _Srdf,
                          path: pathlib.Path | None, locked: set[Any]
                          ) -> dict[str, np.ndarray]:
    """The SRDF's group states as configurations of the reduced model (see load_robot)."""
    model = proto.model
    mimic = {m.name for m in _mimic_joints(full_model)}
    out: dict[str, np.ndarray] = {}
    for sname, values in srdf.states.items():
        q = proto.clip(_clipped_neutral(model))
        named = False
        for jname, (x,) in values.items():
            if jname in locked or jname in mimic or not model.existJointName(jname):
                continue  # locked (or following a locked joint), or a mimic: not planned
            jm = model.joints[model.getJointId(jname)]
            i = jm.idx_q
            if jm.nq == 2:
                q[i], q[i + 1] = math.cos(x), math.sin(x)
            else:
                lo, hi = proto.lower[i], proto.upper[i]
                if not (lo - 1e-9 <= x <= hi + 1e-9):
                    raise InvalidInputError(
                        "srdf", x, f"[{lo:.6g}, {hi:.6g}] (the joint's limits)", i,
                        what=jname, detail=f"{path}: group_state {sname!r}")
                q[i] = min(max(x, lo), hi)
            named = True
        if named:
            out[sname] = q
    return out


#: MoveIt joint_limits.yaml keys of each limit kind: (flag, value).
MOVEIT_KEYS = {"velocity": ("has_velocity_limits", "max_velocity"),
               "acceleration": ("has_acceleration_limits", "max_acceleration"),
               "jerk": ("has_jerk_limits", "max_jerk")}


def _read_joint_limits(value: Any, model: pin.Model, dirs: Sequence[str]
                       ) -> dict[str, dict[str, float]]:
    """A MoveIt ``joint_limits.yaml``: kind -> joint -> limit, for the limits whose
    ``has_<kind>_limits`` flag is true. Every joint must be one of ``model``'s."""
    path = _file_path("joint_limits", value, dirs, None)
    import yaml  # PyYAML, a dependency: imported only when a file is read

    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, OSError, UnicodeDecodeError) as exc:
        raise InvalidInputError("joint_limits", str(path), "a MoveIt joint_limits.yaml "
                                "(YAML)", detail=" ".join(str(exc).split())) from None
    table = doc.get("joint_limits") if isinstance(doc, dict) else None
    if not isinstance(table, dict):
        raise InvalidInputError("joint_limits", str(path), "a YAML file with a "
                                "'joint_limits:' mapping joint name -> limits (MoveIt)")
    out: dict[str, dict[str, float]] = {k: {} for k in MOVEIT_KEYS}
    for jname, entry in table.items():
        if not isinstance(jname, str) or not model.existJointName(jname) \
                or jname == "universe":
            raise InvalidInputError("joint_limits", jname, "joints of the model: "
                                    + ", ".join(model.names[1:]), detail=str(path))
        if not isinstance(entry, dict):
            raise InvalidInputError("joint_limits", entry, "a mapping of has_*_limits / "
                                    "max_* keys", detail=f"{path}: joint {jname!r}")
        for kind, (flag, key) in MOVEIT_KEYS.items():
            has = entry.get(flag, False)
            if not isinstance(has, bool):
                raise InvalidInputError("joint_limits", has, "true or false",
                                        detail=f"{path}: joint {jname!r}, {flag}")
            if not has:
                continue
            x = entry.get(key)
            try:  # an int too large for a float (400 digits) overflows here
                finite = not isinstance(x, bool) and isinstance(x, int | float) \
                    and math.isfinite(float(x)) and x > 0
            except OverflowError:
                finite = False
            if not finite:
                x = x if not isinstance(x, int) or abs(x) < 10**20 else \
                    f"an integer of {len(str(abs(x)))} digits"
                raise InvalidInputError("joint_limits", x, f"{key}: 0 < value < inf (a "
                                        f"number, since {flag} is true)",
                                        detail=f"{path}: joint {jname!r}")
            out[kind][jname] = float(x)
    return out
