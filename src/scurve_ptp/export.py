"""Export a plan's samples to files: :data:`FORMATS` by suffix and :func:`write`.

Formats: our CSV, JSON (samples, limits, check result) and NPZ, and ROS 2
``trajectory_msgs/JointTrajectory`` as YAML (``.yaml``) and JSON (``.ros2.json``), dense at
the given dt. Each format is a function ``writer(plan, samples, fh)`` writing to a binary
file handle; :func:`write` samples the plan once at ``dt``, picks the writer by the path's
suffix (or ``fmt``), and writes through :func:`scurve_ptp.outputs.output_file` (missing
folders made, a temporary file renamed onto the path only when it is complete: a failing
disk leaves no partial file). A new format is one function and one
entry in :data:`FORMATS`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import pathlib
from collections.abc import Callable
from typing import IO, Any

import numpy as np

from . import _validate as val
from .core.profile import Samples
from .errors import InvalidInputError
from .motion.base import MotionPlan, as_motion_plan
from .outputs import atomic_file, check_output_path, output_file  # atomic_file: lived here

__all__ = ["FORMATS", "atomic_file", "check_summary", "coordinate_names", "format_of",
           "ros2_points", "write"]


def coordinate_names(robot: Any) -> tuple[list[str], list[str]]:
    """Names of the nq configuration and nv velocity coordinates of a robot."""
    model = robot.model
    qn: list[str] = []
    vn: list[str] = []
    for i in range(1, model.njoints):
        name = str(model.names[i])
        nq_i, nv_i = model.joints[i].nq, model.joints[i].nv
        if nq_i == 2 and nv_i == 1:  # continuous joint: Pinocchio stores (cos, sin)
            qn += [f"{name}_cos", f"{name}_sin"]
        else:
            qn += [name] if nq_i == 1 else [f"{name}_{k}" for k in range(nq_i)]
        vn += [name] if nv_i == 1 else [f"{name}_{k}" for k in range(nv_i)]
    return qn, vn


def write_csv(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """One row per sample: ``t``, ``q_<coordinate>``…, then ``v_``, ``a_``, ``j_``, ``s_``
    per joint; numbers as Python's shortest round-trip repr."""
    t, q, v, a, j, s = samples
    qn, vn = coordinate_names(plan.robot)
    text = io.TextIOWrapper(fh, encoding="utf-8", newline="")
    w = csv.writer(text)
    w.writerow(["t"] + [f"q_{n}" for n in qn]
               + [f"{p}_{n}" for p in ("v", "a", "j", "s") for n in vn])
    for i in range(t.size):
        w.writerow([repr(float(t[i]))]
                   + [repr(float(x)) for x in np.concatenate([q[i], v[i], a[i], j[i], s[i]])])
    text.flush()
    text.detach()


def write_json(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """One object: robot, frame, duration, dt, coordinate names, units, the arrays, the
    limits the plan was planned under (per joint) and its check result."""
    t, q, v, a, j, s = samples
    qn, vn = coordinate_names(plan.robot)
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    doc = {
        "robot": plan.robot.name, "ee_frame": plan.robot.ee_frame, "motion": plan.label,
        "duration": float(plan.duration), "dt": dt,
        "q_names": qn, "v_names": vn,
        "units": {"t": "s", "q": "rad | m", "v": "/s", "a": "/s^2", "j": "/s^3", "s": "/s^4"},
        "limits": {k: _json_floats(x) for k, x in plan.limits._asdict().items()},
        "check": check_summary(plan),
        "t": t.tolist(), "q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
        "j": j.tolist(), "s": s.tolist(),
    }
    fh.write(json.dumps(doc, allow_nan=False).encode("utf-8"))


def _json_floats(x: Any) -> Any:
    """Numbers and arrays of any shape for JSON: inf and NaN (a 3rd-order plan's snap limit,
    its peak-snap fraction) as null at every depth, never NaN text."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        v = float(arr)
        return v if math.isfinite(v) else None
    return [_json_floats(row) for row in arr]


def check_summary(plan: MotionPlan) -> dict[str, Any]:
    """The plan's check report as plain JSON values (arrays as lists, inf as null)."""
    rep = plan.check
    out: dict[str, Any] = {}
    for name, value in rep.as_dict().items():
        if isinstance(value, np.ndarray) or isinstance(value, float):
            out[name] = _json_floats(value)
        elif isinstance(value, tuple):
            out[name] = list(value)
        else:
            out[name] = value
    return out


def ros2_points(plan: MotionPlan, samples: Samples) -> tuple[list[str], list[dict[str, Any]]]:
    """``joint_names`` and ``points`` of a ROS 2 ``trajectory_msgs/JointTrajectory``.

    One point per sample (dense: a controller re-interpolating sparse points with its own
    spline would replace the S-curve). Positions are one value per joint (nv): a continuous
    joint's angle, unwrapped from the start; velocities and accelerations per joint;
    ``time_from_start`` as ``{sec, nanosec}``.
    """
    robot = plan.robot
    t, q, v, a = samples[:4]
    model = robot.model
    start = np.zeros(robot.nv)
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        qs = plan.q_start[jm.idx_q:jm.idx_q + jm.nq]
        start[jm.idx_v] = math.atan2(qs[1], qs[0]) if jm.nq == 2 else qs[0]
    positions = start[None, :] + robot.difference(plan.q_start, q) if robot.nq != robot.nv \
        else q
    points = []
    for k in range(t.size):
        ns = int(round(float(t[k]) * 1e9))
        points.append({
            "positions": [float(x) for x in positions[k]],
            "velocities": [float(x) for x in v[k]],
            "accelerations": [float(x) for x in a[k]],
            "effort": [],
            "time_from_start": {"sec": ns // 10**9, "nanosec": ns % 10**9},
        })
    return list(robot.joint_names), points


def write_ros2_json(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """ROS 2 ``trajectory_msgs/JointTrajectory`` as JSON (rosbridge / ``ros2 topic pub``)."""
    names, points = ros2_points(plan, samples)
    doc = {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
           "joint_names": names, "points": points}
    fh.write(json.dumps(doc, allow_nan=False).encode("utf-8"))


def write_ros2_yaml(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """ROS 2 ``trajectory_msgs/JointTrajectory`` as YAML (``ros2 topic pub -f`` style);
    written directly (flow-style lists), no YAML library needed."""
    names, points = ros2_points(plan, samples)

    def flow(xs: list[Any]) -> str:
        return "[" + ", ".join(repr(x) if isinstance(x, float) else json.dumps(x)
                               for x in xs) + "]"

    lines = ["header:", "  stamp: {sec: 0, nanosec: 0}", "  frame_id: ''",
             f"joint_names: {flow(names)}", "points:"]
    for p in points:
        tfs = p["time_from_start"]
        lines += [f"- positions: {flow(p['positions'])}",
                  f"  velocities: {flow(p['velocities'])}",
                  f"  accelerations: {flow(p['accelerations'])}",
                  "  effort: []",
                  f"  time_from_start: {{sec: {tfs['sec']}, nanosec: {tfs['nanosec']}}}"]
    fh.write(("\n".join(lines) + "\n").encode("utf-8"))


def write_npz(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """numpy's ``.npz``: arrays t, q, v, a, j, s, q_names, v_names, duration."""
    t, q, v, a, j, s = samples
    qn, vn = coordinate_names(plan.robot)
    np.savez(fh, t=t, q=q, v=v, a=a, j=j, s=s, q_names=np.array(qn), v_names=np.array(vn),
             duration=np.array(plan.duration))


Writer = Callable[[MotionPlan, Samples, IO[bytes]], None]

FORMATS: dict[str, Writer] = {
    ".csv": write_csv, ".json": write_json, ".npz": write_npz,
    ".ros2.json": write_ros2_json, ".yaml": write_ros2_yaml, ".yml": write_ros2_yaml,
}
"""The export formats by file-name ending (lower case; the longest ending that matches wins,
so ``traj.ros2.json`` is ROS 2 JSON and ``traj.json`` our own)."""


def format_of(path: pathlib.Path) -> str | None:
    """The key of :data:`FORMATS` that ``path``'s name ends with (the longest), or None."""
    name = path.name.lower()
    matches = [k for k in FORMATS if name.endswith(k)]
    return max(matches, key=len) if matches else None


def _format_key(fmt: Any) -> str:
    """The key of :data:`FORMATS` that ``fmt`` names (any case, the leading dot optional)."""
    if isinstance(fmt, str):
        key = fmt.lower() if fmt.startswith(".") else "." + fmt.lower()
        if key in FORMATS:
            return key
    raise InvalidInputError("fmt", fmt, "None (the path's ending picks the format) or one "
                            "of " + ", ".join(FORMATS))


def write(plan: MotionPlan, path: str | os.PathLike[str], *, dt: float,
          fmt: str | None = None, samples: Samples | None = None) -> pathlib.Path:
    """Write ``plan`` sampled every ``dt`` [s] to ``path`` in the format its suffix names
    (or ``fmt``, a key of :data:`FORMATS` such as ``".csv"``, any case, whatever the
    suffix).

    Missing parent folders are created. The file is written to a temporary file beside it
    and renamed onto ``path`` when complete; on any error nothing is left behind (neither
    the file nor a folder made by this call; :func:`scurve_ptp.outputs.output_file`).
    ``samples``: already made samples of the plan at ``dt`` (to write several formats from
    one sampling).

    Example::

        from scurve_ptp import load_robot, plan_ptp, write
        plan = plan_ptp(load_robot("ur5"), [0.3, -1.2, 1.4, -1.7, -1.5, 0.2])
        write(plan, "out/traj.csv", dt=0.01)       # our CSV: t, q, v, a, j, s
        write(plan, "out/traj.ros2.json", dt=0.01)  # trajectory_msgs/JointTrajectory

    Raises:
        InvalidInputError: ``path`` not a file path (its type, empty, an existing folder,
            under a file) or with an unknown suffix (and no ``fmt``); ``fmt`` not a format;
            ``dt`` not positive.
        OSError: The file cannot be written (the message names it; the partial temporary
            file and the folders made are removed).
    """
    plan = as_motion_plan(plan)
    out = check_output_path(path)
    key = _format_key(fmt) if fmt is not None else format_of(out)
    if key is None:
        raise InvalidInputError("path", str(path), "a file name ending in "
                                + ", ".join(FORMATS), detail="or give fmt=")
    writer = FORMATS[key]
    dt = val.positive_float("dt", dt)
    if samples is None:
        samples = plan.sample(dt)
    with output_file(out) as fh:
        writer(plan, samples, fh)
    return out
