"""Loading robots: :func:`load_robot` (bundled name or URDF), TOML configs and locked joints.

Bundled robots are TOML files in the package's ``_robots`` folder (the repository's
``robots/``); any URDF works too, with the limits given in Python (URDFs carry velocity
limits only). example-robot-data's wheel ships its URDFs and meshes as data only (no Python
module): :func:`erd_share_dir` finds them on disk.
"""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import math
import pathlib
import tomllib
from collections.abc import Mapping, Sequence
from functools import cache
from typing import Any

import numpy as np
import pinocchio as pin

from .._validate import find_not_a_number
from ..errors import InvalidInputError, ScurvePtpError
from .model import Robot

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
    name, urdf_path, dirs, cfg = _locate(name_or_urdf, package_dirs)
    ee = _ee_frame_name(ee_frame, cfg)
    full_model, collision, visual = _build_models(urdf_path, dirs)
    cfg_locks: dict[str, Any] = dict(cfg.get("locked_joints", {}))
    user_locks = _parse_locks(locked_joints)
    # The config's home (of the model reduced by the config's locks), by joint name.
    cfg_home = _home_by_joint(full_model, cfg.get("home"), set(cfg_locks)) if home is None \
        else {}
    model, visual, collision = _lock(full_model, visual, collision,
                                     {**cfg_locks, **user_locks}, cfg_home)
    fid = _check_joints(model, urdf_path, ee)
    lower, upper = _position_limits(model)
    joint_names = tuple(model.names[1:])
    given = {"velocity": velocity, "acceleration": acceleration, "jerk": jerk, "snap": snap}
    # Without the entries of the joints locked here, when the config's limits are per joint.
    reduce = (full_model, set(cfg_locks)) if user_locks else None
    vel, acc, jrk, snp = (_limit(k, given[k], _limit_default(k, given[k], cfg, model),
                                 joint_names, reduce) for k in given)
    data = model.createData()
    proto = Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                  upper, np.zeros(model.nq), urdf_path, tuple(dirs), joint_names)
    home_q = _home(proto, home, cfg, cfg_home, bool(user_locks))
    return Robot(name, model, data, visual, collision, ee, fid, vel, acc, jrk, snp, lower,
                 upper, home_q, urdf_path, tuple(dirs), joint_names)


def _locate(name_or_urdf: str | pathlib.Path, package_dirs: Any
            ) -> tuple[str, pathlib.Path, list[str], dict[str, Any]]:
    """``(name, urdf path, package dirs, config)`` of a bundled name or a URDF path."""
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
    return name, urdf_path, dirs, cfg


def _ee_frame_name(ee_frame: Any, cfg: dict[str, Any]) -> str:
    ee = ee_frame if ee_frame is not None else cfg.get("ee_frame")
    if ee is None:
        raise InvalidInputError("ee_frame", None, "the name of the end-effector frame "
                                "(required for a URDF path)")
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
    """The model (and its geometry) reduced by the locked joints."""
    if not lock_spec:
        return model, visual, collision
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
    if not geoms:
        return pin.buildReducedModel(model, ids, ref), None, None
    reduced, new_geoms = pin.buildReducedModel(model, geoms, ids, ref)
    it = iter(new_geoms)
    visual = next(it) if visual is not None else None
    collision = next(it) if collision is not None else None
    return reduced, visual, collision


def _check_joints(model: pin.Model, urdf_path: pathlib.Path, ee: str) -> int:
    """Supported joint types only; returns the end-effector frame's index."""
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
    return int(model.getFrameId(ee))


def _position_limits(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` (nq,): the URDF's, ±inf for a continuous joint's (cos, sin)."""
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
    return lower, upper


def _limit_default(kind: str, given: Any, cfg: dict[str, Any], model: pin.Model) -> Any:
    """The config's value of a limit; for the velocity the URDF's when there is none."""
    if kind != "velocity" or cfg.get("velocity") is not None:
        return cfg.get(kind)
    urdf_vel = np.array(model.velocityLimit, dtype=float)
    if given is None:
        bad = [k for k in range(model.nv) if not (np.isfinite(urdf_vel[k]) and urdf_vel[k] > 0)]
        if bad:
            raise InvalidInputError("velocity", float(urdf_vel[bad[0]]), "0 < value < inf",
                                    bad[0], what=str(model.names[1:][bad[0]]),
                                    detail="the URDF gives no usable velocity limit; pass "
                                    "velocity=")
    return urdf_vel


def _limit(arg_name: str, given: Any, default: Any, joint_names: tuple[str, ...],
           reduce: tuple[pin.Model, set[str]] | None) -> np.ndarray:
    """One kind of limit per joint: the value given, else the default (config or URDF)."""
    nv = len(joint_names)
    value = given if given is not None else default
    if given is None and reduce is not None and value is not None:
        # The config's per-joint limits without the entries of the joints locked here.
        split = _home_by_joint(reduce[0], value, reduce[1], tangent=True)
        if split and all(n in split for n in joint_names):
            value = np.concatenate([split[n] for n in joint_names])
    if value is None:
        raise InvalidInputError(
            arg_name, None, f"a positive limit per joint ({nv} values or a scalar)",
            detail="URDFs carry no acceleration, jerk or snap limits; pass them")
    return _limit_array(arg_name, value, nv, joint_names)


def _home(proto: Robot, home: Any, cfg: dict[str, Any], cfg_home: dict[str, np.ndarray],
          user_locked: bool) -> np.ndarray:
    """The home configuration: given, the config's (less the joints locked here), or the
    neutral configuration clipped into the limits."""
    home_src = home if home is not None else cfg.get("home")
    if home is None and cfg_home and user_locked:
        # The config's home without the entries of the joints locked here.
        names = proto.joint_names
        home_src = np.concatenate([cfg_home[n] for n in names]) \
            if all(n in cfg_home for n in names) else home_src
    if home_src is None:
        return proto.clip(_clipped_neutral(proto.model))
    return proto.check_configuration("home", home_src, limits=True)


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
