"""Export a plan's samples to files: :data:`FORMATS` by suffix and :func:`write`.

Each format is a function ``writer(plan, samples, fh)`` writing to a binary file handle;
:func:`write` samples the plan once at ``dt``, picks the writer by the path's suffix, and
writes to a temporary file in the target folder that is renamed onto the path only when it
is complete (a failing disk leaves no partial file). A new format is one function and one
entry in :data:`FORMATS`.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import pathlib
import tempfile
from collections.abc import Callable
from typing import IO, Any

import numpy as np

from . import _validate as val
from .core.profile import Samples
from .errors import InvalidInputError
from .motion.base import MotionPlan, as_motion_plan

__all__ = ["FORMATS", "coordinate_names", "write"]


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
    """One object: robot, frame, duration, dt, coordinate names, units and the arrays."""
    t, q, v, a, j, s = samples
    qn, vn = coordinate_names(plan.robot)
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    doc = {
        "robot": plan.robot.name, "ee_frame": plan.robot.ee_frame,
        "duration": float(plan.duration), "dt": dt,
        "q_names": qn, "v_names": vn,
        "units": {"t": "s", "q": "rad | m", "v": "/s", "a": "/s^2", "j": "/s^3", "s": "/s^4"},
        "t": t.tolist(), "q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
        "j": j.tolist(), "s": s.tolist(),
    }
    fh.write(json.dumps(doc).encode("utf-8"))


def write_npz(plan: MotionPlan, samples: Samples, fh: IO[bytes]) -> None:
    """numpy's ``.npz``: arrays t, q, v, a, j, s, q_names, v_names, duration."""
    t, q, v, a, j, s = samples
    qn, vn = coordinate_names(plan.robot)
    np.savez(fh, t=t, q=q, v=v, a=a, j=j, s=s, q_names=np.array(qn), v_names=np.array(vn),
             duration=np.array(plan.duration))


Writer = Callable[[MotionPlan, Samples, IO[bytes]], None]

FORMATS: dict[str, Writer] = {".csv": write_csv, ".json": write_json, ".npz": write_npz}
"""The export formats by file suffix (lower case)."""


def write(plan: MotionPlan, path: str | os.PathLike[str], *, dt: float,
          fmt: str | None = None, samples: Samples | None = None) -> pathlib.Path:
    """Write ``plan`` sampled every ``dt`` [s] to ``path`` in the format its suffix names
    (or ``fmt``, a key of :data:`FORMATS` such as ``".csv"``, whatever the suffix).

    The file is written to a temporary file beside it and renamed onto ``path`` when
    complete; on any error nothing is left behind. ``samples``: already made samples of
    the plan at ``dt`` (to write several formats from one sampling).

    Raises:
        InvalidInputError: Unknown suffix, ``dt`` not positive.
        OSError: The file cannot be written (the partial temporary file is removed).
    """
    plan = as_motion_plan(plan)
    out = pathlib.Path(path)
    writer = FORMATS.get(fmt if fmt is not None else out.suffix.lower())
    if writer is None:
        raise InvalidInputError("path", str(path), "a file name ending in " + ", ".join(FORMATS))
    dt = val.positive_float("dt", dt)
    if samples is None:
        samples = plan.sample(dt)
    with atomic_file(out) as fh:
        writer(plan, samples, fh)
    return out


@contextlib.contextmanager
def atomic_file(path: pathlib.Path) -> Any:
    """A binary file handle on a temporary file in ``path``'s folder, renamed onto ``path``
    when the block ends without error, removed otherwise.

    A ``path`` that exists and is not a regular file (a device such as ``/dev/null``, a
    FIFO) cannot be replaced by a rename: it is opened and written directly.
    """
    if path.exists() and not path.is_file():
        with path.open("wb") as fh:
            yield fh
        return
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                               prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
