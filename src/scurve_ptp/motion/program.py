"""Program files: a TOML file of steps, read into the arguments of :func:`plan_sequence`.

Format (lengths [m], angles [rad]; every key but ``step`` optional)::

    robot = "panda"              # a bundled robot (the CLI's --robot overrides it)
    order = 4                    # 4 or 3
    collisions = "avoid"         # "avoid", "report" or "ignore"
    clearance = 0.0              # [m]
    scene = "scene.toml"         # obstacles: a scene file relative to this one, or a table
                                 # [scene] with [[scene.object]] entries (as a scene file)
    start = { joints = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785] }   # default: home

    [defaults.lin]               # options of every step of a kind (ptp, lin, circ)
    tcp_velocity = 0.5
    tcp_acceleration = 2.0
    tcp_jerk = 20.0

    [[step]]                     # one table per step, in order
    kind = "ptp"                 # "ptp", "lin" or "circ"
    xyz = [0.5, 0.0, 0.3]        # a pose: xyz with rpy or quat (x, y, z, w) ...
    rpy = [3.14159, 0.0, 0.0]
    blend = 0.05                 # blend radius at this step's goal [m] (default 0)

    [[step]]
    kind = "lin"
    joints = [...]               # ... or a configuration
    tcp_velocity = 0.3           # any other key: an option of the step's planner

    [[step]]
    kind = "circ"
    xyz = [0.4, 0.2, 0.3]
    via = [0.45, 0.1, 0.3]       # or center = [x, y, z]

A key the step's planner does not take, or a required one missing (a LIN's ``tcp_velocity``,
…), is an error naming it (``step[k] (lin).key``, or ``defaults.lin.key`` where it came from
the defaults). Numbers are TOML integers or floats (a string or a boolean is refused), a
``via`` or ``center`` exactly 3 of them; ``start`` takes only ``joints``, ``xyz``, ``rpy``,
``quat``.
"""

from __future__ import annotations

import os
import pathlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import toml_file
from ..errors import InvalidInputError, renamed
from ..robot.poses import pose
from .sequence import Step, circ, lin, ptp

__all__ = ["Program", "load_program", "program_from_dict"]

_TOP = {"robot", "order", "collisions", "clearance", "scene", "start", "defaults", "step"}
_POSE = {"xyz", "rpy", "quat", "joints"}
_MAKERS = {"ptp": ptp, "lin": lin, "circ": circ}


@dataclass(frozen=True, eq=False)
class Program:
    """A program read from a file.

    Attributes:
        steps: The steps (:class:`~scurve_ptp.motion.sequence.Step`).
        robot: The robot named in the file, or ``None``.
        start: The start (a pose or joint values), or ``None`` (the robot's home).
        options: The keywords of :func:`plan_sequence` given in the file (``order``,
            ``collisions``, ``clearance``, ``scene`` as a :class:`~scurve_ptp.Scene`).
        path: The file.
    """

    steps: tuple[Step, ...]
    robot: str | None = None
    start: Any = None
    options: dict[str, Any] = field(default_factory=dict)
    path: pathlib.Path | None = None


def _where(k: int, kind: str, key: str) -> str:
    return f"step[{k}] ({kind}).{key}"


def _numbers(name: str, value: Any, valid: str, n: int | None = None) -> np.ndarray:
    """A TOML array of numbers (integers or floats; not strings, booleans or arrays), of
    ``n`` entries if given."""
    if not (isinstance(value, list) and all(isinstance(x, int | float)
                                            and not isinstance(x, bool) for x in value)
            and (n is None or len(value) == n)):
        raise InvalidInputError(name, value, valid)
    return np.asarray(value, dtype=float)


def _target(table: dict[str, Any], name: str) -> Any:
    """A pose (``xyz`` with ``rpy`` or ``quat``) or joint values (``joints``)."""
    keys = set(table) & _POSE
    if "joints" in keys:
        if keys != {"joints"}:
            raise InvalidInputError(name, sorted(keys), "joints, or xyz with rpy or quat, "
                                    "not both")
        return _numbers(f"{name}.joints", table["joints"], "a list of joint values [rad or m]")
    if "xyz" not in keys:
        raise InvalidInputError(name, sorted(table), "a pose (xyz with rpy or quat) or "
                                "joints = [...]")
    xyz, quat, rpy = (None if table.get(key) is None else
                      _numbers(f"{name}.{key}", table[key], f"{n} numbers [{unit}]", n)
                      for key, n, unit in (("xyz", 3, "m"), ("quat", 4, "x, y, z, w"),
                                           ("rpy", 3, "rad")))
    try:
        return pose(xyz, quat=quat, rpy=rpy)
    except InvalidInputError as exc:
        raise renamed(exc, f"{name}.{exc.argument}") from None


def _step(k: int, table: Any, defaults: dict[str, dict[str, Any]]) -> Step:
    if not isinstance(table, dict):
        raise InvalidInputError(f"step[{k}]", table, "a table [[step]] with kind = ...")
    kind = table.get("kind")
    if kind not in _MAKERS:
        raise InvalidInputError(f"step[{k}].kind", kind, "'ptp', 'lin' or 'circ'")
    goal = _target(table, f"step[{k}] ({kind})")
    opts = dict(defaults.get(kind, {}))
    opts.update({key: v for key, v in table.items() if key not in _POSE | {"kind"}})

    def where(key: str) -> str:  # a key from [defaults.<kind>] is named there
        if key not in table and key in defaults.get(kind, {}):
            return f"defaults.{kind}.{key}"
        return _where(k, kind, key)

    for point in ("via", "center"):
        if point in opts:
            opts[point] = _numbers(where(point), opts[point], "a point [x, y, z] of 3 numbers "
                                   "[m]", 3)
    try:
        return _MAKERS[kind](goal, **opts)  # type: ignore[no-any-return]
    except InvalidInputError as exc:
        raise renamed(exc, where(exc.argument)) from None


def program_from_dict(doc: Any, base: str | pathlib.Path = ".") -> Program:
    """A program from the parsed TOML structure (format in the module docstring); a scene
    path is read relative to ``base``.

    Raises:
        InvalidInputError: An unknown top-level key, no steps, a bad step (named
            ``step[k] (kind).key``), a bad start or scene.
    """
    if not isinstance(doc, dict):
        raise InvalidInputError("program", doc, "a table with [[step]] entries")
    unknown = sorted(set(doc) - _TOP)
    if unknown:
        raise InvalidInputError("program", unknown[0], ", ".join(sorted(_TOP)),
                                detail=f"unknown top-level key {unknown[0]!r}")
    steps_doc = doc.get("step")
    if not isinstance(steps_doc, list) or not steps_doc:
        raise InvalidInputError("step", steps_doc, "one [[step]] table per step, at least one")
    defaults = doc.get("defaults", {})
    if not isinstance(defaults, dict) or not all(
            k in _MAKERS and isinstance(v, dict) for k, v in defaults.items()):
        raise InvalidInputError("defaults", defaults, "tables [defaults.ptp], "
                                "[defaults.lin], [defaults.circ] of planner options")
    steps = tuple(_step(k, t, defaults) for k, t in enumerate(steps_doc))
    opts: dict[str, Any] = {}
    for key in ("order", "collisions", "clearance"):
        if key in doc:
            opts[key] = doc[key]
    if "scene" in doc:
        from ..collision.world import Scene, load_scene
        sc = doc["scene"]
        if isinstance(sc, dict):
            opts["scene"] = Scene.from_dict(sc, base=base)
        elif isinstance(sc, str):
            opts["scene"] = load_scene(pathlib.Path(base) / sc)
        else:
            raise InvalidInputError("scene", sc, "the path of a scene TOML file, or a table "
                                    "[scene] with [[scene.object]] entries")
    start = None
    if "start" in doc:
        if not isinstance(doc["start"], dict):
            raise InvalidInputError("start", doc["start"], "a table { joints = [...] } or "
                                    "{ xyz = [...], rpy = [...] }")
        unknown = sorted(set(doc["start"]) - _POSE)
        if unknown:
            raise InvalidInputError(f"start.{unknown[0]}", doc["start"][unknown[0]],
                                    "no such key: start = { joints = [...] } or "
                                    "{ xyz = [...], rpy = [...] } (or quat = [...])")
        start = _target(doc["start"], "start")
    robot = doc.get("robot")
    if robot is not None and not isinstance(robot, str):
        raise InvalidInputError("robot", robot, "the name of a bundled robot")
    return Program(steps, robot, start, opts)


def load_program(path: str | pathlib.Path) -> Program:
    """Read a program file (TOML, format in the module docstring).

    Raises:
        InvalidInputError: A path that is not a str or path, a missing or unreadable file,
            invalid TOML or UTF-8, or a bad entry (named).
    """
    if not isinstance(path, str | os.PathLike) or isinstance(os.fspath(path), bytes):
        raise InvalidInputError("path", path, "the path of a TOML program file (str or "
                                "pathlib.Path)")
    doc, p = toml_file("program", path)
    prog = program_from_dict(doc, base=p.parent)
    return Program(prog.steps, prog.robot, prog.start, prog.options, p)
