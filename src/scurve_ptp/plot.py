"""Profile plots: q, v, a, j and snap of every joint over time (matplotlib).

The look of the paper's Figures 3, 6 and 8: five rows of subplots sharing the time axis, one
colour per joint, the limits as dashed horizontal lines, and an optional overlay (another
trajectory drawn dashed and thinner, e.g. unsynchronised vs synchronised, 3rd vs 4th order).

Limits: one pair of lines (±) per *distinct* limit value of a row, labelled with the value
and the joints it belongs to (``"±3.14 rad/s (joints 1–6)"``) in that row's legend — never
one line per joint, so a joint with limit 6 crossing another joint's 3 does not read as a
violation. A value of a single joint is drawn in that joint's colour, a shared one in grey.
For a plan whose q row is positions, the bounded joints' position limits (``robot.lower`` /
``robot.upper``) are drawn the same way in the q row.

Rows are scaled to the data, not to the limits: a limit far above what the motion reaches
(a LIN move's joint jerk and snap, a wide position range) would flatten the curves to a
line. A limit is drawn only where it is in view — within :data:`IN_VIEW` times the row's
peak (v, a, j, s; the axis symmetric about 0), or within the q row's data range widened by
half its span on each side — and every limit value is listed in the row's legend, the ones
not drawn marked "off scale".

The figure is built with :class:`matplotlib.figure.Figure` directly — pyplot is never
imported, so the user's backend is left alone and the function works headless.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from .core.trajectory import StateTrajectory
from .errors import InvalidInputError
from .motion.base import is_motion_plan
from .outputs import check_output_path, output_file

_ROWS = ("position", "velocity", "acceleration", "jerk", "snap")
_SYMBOLS = ("q", "v", "a", "j", "s")
_POWERS = ("", "/s", "/s²", "/s³", "/s⁴")
_N_SAMPLES = 1500
#: A ±limit of the v, a, j or s row is drawn when it is at most this many times the row's peak.
IN_VIEW = 1.5
_Q_SLACK = 0.5   # q row: bounds drawn within the data range widened by this share of its span
_PAD = 0.06      # axis margin beyond the data and the drawn limits, share of the range
# file formats of ``path``, chosen by its extension (matplotlib writes each natively)
FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg", ".jpg": "jpg", ".jpeg": "jpg"}


def figure_path(path: str | os.PathLike[str]) -> tuple[pathlib.Path, str]:
    """Check an output path of :func:`plot_profiles` and return it with its file format.

    Args:
        path: The file to write; its extension picks the format (``.png``, ``.pdf``,
            ``.svg``, ``.jpg`` / ``.jpeg``, any case).

    Returns:
        ``(path, format)``, e.g. ``(PosixPath("fig.pdf"), "pdf")``.

    Raises:
        InvalidInputError: ``path`` is an existing folder or under a file (see
            :func:`scurve_ptp.outputs.check_output_path`), or its extension is not one of
            the supported ones.
    """
    p = check_output_path(path)
    fmt = FORMATS.get(p.suffix.lower())
    if fmt is None:
        raise InvalidInputError("path", str(path), "a file name ending in "
                                + ", ".join(FORMATS), detail="the extension picks the format")
    return p, fmt


class _View(NamedTuple):
    """What the plot needs of a motion plan or a core trajectory."""

    n: int
    duration: float
    order: int
    knots: np.ndarray
    names: list[str]
    unit: str
    limits: tuple[Any, ...] | None
    displacement: bool  # q row is Δq (continuous joints), not positions
    bounds: tuple[np.ndarray, np.ndarray] | None  # (lower, upper) per joint of the q row
    label: str
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, ...]]
    jerk_scale: np.ndarray  # per joint, the size of a jerk step worth drawing


def _view(obj: Any, arg: str) -> _View:
    """A :class:`MotionPlan` or a core trajectory (any :class:`StateTrajectory`: a
    ``plan_joints`` result), seen by the plot."""
    if isinstance(obj, StateTrajectory):
        kn = [ax.knots for ax in obj.axes if ax.duration > 0.0]
        return _View(obj.n, float(obj.duration), obj.order,
                     np.unique(np.concatenate(kn)) if kn else np.zeros(1),
                     [f"joint {k + 1}" for k in range(obj.n)], "u", None, False, None,
                     _describe(obj.order, obj.sync), obj.evaluate,
                     np.maximum(obj.peaks[:, 2], 1e-300))
    if is_motion_plan(obj):
        robot = obj.robot
        displacement = robot.nq != robot.nv

        def evaluate(t: np.ndarray) -> tuple[np.ndarray, ...]:
            q, v, a, j, s = obj.evaluate(t)
            if displacement:
                q = robot.difference(obj.q_start, q)
            return q, v, a, j, s

        bounds = None
        if not displacement:  # nq == nv: every joint is 1-DoF, q entries are its positions
            bounds = (np.asarray(robot.lower, dtype=float), np.asarray(robot.upper, dtype=float))
        return _View(robot.nv, float(obj.duration), obj.order, np.asarray(obj.knots),
                     list(robot.joint_names), _unit(robot), tuple(obj.limits), displacement,
                     bounds, obj.label, evaluate, np.maximum(np.asarray(obj.limits.j), 1e-300))
    raise InvalidInputError(arg, type(obj).__name__,
                            "a motion plan (e.g. a PTPPlan) or a core trajectory (plan_joints)")


def _unit(robot: Any) -> str:
    model = robot.model
    kinds = {model.joints[i].shortname() for i in range(1, model.njoints)}
    if any("Prismatic" in k or k.startswith("JointModelP") for k in kinds):
        return "rad | m"
    return "rad"


def _limit_rows(limits: Any, n: int) -> list[np.ndarray | None]:
    """Limits of v, a, j, s as (n,) arrays (None where there is none to draw)."""
    if limits is None:
        return [None, None, None, None]
    if len(limits) not in (3, 4):
        raise InvalidInputError("limits", limits, "a tuple (v, a, j[, s]) of scalars or n-vectors")
    out: list[np.ndarray | None] = []
    for name, lim in zip(("v", "a", "j", "s"), (*limits, None, None)[:4], strict=True):
        if lim is None:
            out.append(None)
            continue
        arr = np.broadcast_to(np.asarray(lim, dtype=float), (n,)).copy() \
            if np.ndim(lim) == 0 else np.asarray(lim, dtype=float).reshape(-1)
        if arr.size != n:
            raise InvalidInputError(f"limits[{name}]", lim, f"a scalar or {n} values")
        arr[~np.isfinite(arr)] = np.nan  # an infinite snap limit (3rd order) is not drawn
        out.append(arr)
    return out


def _times(view: _View) -> np.ndarray:
    """Dense sample times plus each knot and its two near neighbours (crisp jerk steps)."""
    T = view.duration
    if T <= 0.0:
        return np.array([0.0, 1.0])
    t = np.linspace(0.0, T, _N_SAMPLES)
    eps = 1e-7 * T
    k = view.knots
    t = np.unique(np.clip(np.concatenate([t, k, k - eps, k + eps]), 0.0, T))
    # frame the motion by a short rest before and after, so the steps at 0 and T show
    pad = 0.03 * T
    return np.concatenate([[-pad, -eps], t, [T + eps, T + pad]])


def _jerk_steps(view: _View) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per joint, the times at which the jerk jumps and the jumps [u/s³]."""
    if view.duration <= 0.0:
        return [(np.empty(0), np.empty(0)) for _ in range(view.n)]
    k = np.unique(view.knots)
    eps = 1e-9 * max(view.duration, 1.0)
    dj = view.evaluate(k + eps)[3] - view.evaluate(k - eps)[3]
    out = []
    for m in range(view.n):
        keep = np.abs(dj[:, m]) > 1e-6 * view.jerk_scale[m]
        out.append((k[keep], dj[keep, m]))
    return out


def plot_profiles(traj_or_plan: Any, path: str | os.PathLike[str] | None = None, *,
                  overlay: Any = None, labels: Sequence[str] | None = None,
                  limits: Sequence[Any] | None = None, title: str | None = None,
                  unit: str | None = None,
                  joint_names: Sequence[str] | None = None) -> Figure:
    """Plot position, velocity, acceleration, jerk and snap of every joint over time.

    Five rows of subplots sharing the time axis [s], one colour per joint. Limits are drawn
    as dashed horizontal lines, one pair at ±value per distinct value of a row, labelled
    with the joints it applies to: for a motion plan
    (:class:`~scurve_ptp.motion.base.MotionPlan`, e.g. a ``PTPPlan``) from ``plan.limits``
    (and the position limits of its bounded joints in the q row), for a bare
    :class:`~scurve_ptp.JointTrajectory` from ``limits``. A 3rd-order profile's
    snap is a Dirac impulse at each jerk step: the snap row marks those instants with
    vertical ticks and says so, instead of plotting a made-up finite value.

    Args:
        traj_or_plan: A ``JointTrajectory`` or a motion plan (``PTPPlan``, ...).
        path: If given, the figure is also saved there (100 dpi for the raster formats),
            in the format its extension names: ``.png``, ``.pdf``, ``.svg``, ``.jpg`` or
            ``.jpeg``. Missing parent folders are created (as
            :func:`~scurve_ptp.viz.save_html` does). The file is written to a temporary file
            beside it and renamed when complete: on any error no file, and no folder made
            by this call, is left behind.
        overlay: Another ``JointTrajectory`` / motion plan with the same number of joints,
            drawn dashed and thinner (e.g. the unsynchronised or the 3rd-order version).
        labels: Legend names of the main and the overlay trajectory; default from their
            order and synchronisation (e.g. ``"4th order, time sync"``).
        limits: ``(v, a, j)`` or ``(v, a, j, s)`` — each a scalar or n values, ``None`` or
            ``inf`` for none — in [u/s], [u/s²], [u/s³], [u/s⁴]. Overrides a plan's limits.
            Only the main trajectory's limits are drawn (not the overlay's).
        title: Figure title.
        unit: Position unit for the axis labels; default ``"rad"`` for a plan, ``"u"``
            otherwise.
        joint_names: Legend names of the joints; default the robot's joint names for a
            plan, ``"joint 1"``, … otherwise.

    Returns:
        The :class:`matplotlib.figure.Figure` (not registered with pyplot).

    Raises:
        InvalidInputError: Not a trajectory or plan, overlay with another number of joints,
            limits of the wrong shape, ``path`` an existing folder, under a file, or with an
            unsupported extension (checked before anything is drawn).
        OSError: ``path`` cannot be written (disk full, read-only, …); the message names it.
    """
    target = figure_path(path) if path is not None else None
    main = _view(traj_or_plan, "traj_or_plan")
    n = main.n
    over = None
    if overlay is not None:
        over = _view(overlay, "overlay")
        if over.n != n:
            raise InvalidInputError("overlay", f"{over.n} joints", f"a trajectory of {n} joints")
    lim_rows = _limit_rows(limits if limits is not None else main.limits, n)
    if main.order == 3:
        lim_rows[3] = None  # a 7-segment profile has no snap limit (its snap is a Dirac)
    names = list(joint_names) if joint_names is not None else main.names
    if len(names) != n:
        raise InvalidInputError("joint_names", joint_names, f"{n} names")
    u = unit if unit is not None else main.unit
    if labels is None:
        labels = (main.label, over.label if over is not None else "")
    if len(labels) != 2:
        raise InvalidInputError("labels", labels, "two strings (main, overlay)")

    colours = [f"C{k % 10}" for k in range(n)]
    fig = Figure(figsize=(9.0, 11.0), layout="constrained")
    axs = fig.subplots(5, 1, sharex=True)
    ranges = _draw_curves(axs, main, over, names, colours)
    limit_lines = _draw_limits(axs, lim_rows, main.bounds, colours, u, ranges)
    for r, ax in enumerate(axs):
        sym = "Δq" if r == 0 and main.displacement else _SYMBOLS[r]
        ax.set_ylabel(f"{sym} [{u}{_POWERS[r]}]")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.axhline(0.0, color="0.3", lw=0.5)
        if r > 0 and limit_lines[r]:
            ax.legend(handles=limit_lines[r], loc="center left", bbox_to_anchor=(1.01, 0.5),
                      fontsize=7, frameon=False, title="limits", title_fontsize=7)
    _draw_diracs(axs[4], main, over, labels, colours)
    axs[-1].set_xlabel("t [s]")
    _legend(axs[0], labels, over is not None, limit_lines[0])
    if title is None:
        title = f"{labels[0]}: T = {main.duration:.4f} s"
        if over is not None:
            title += f"   (dashed — {labels[1]}: T = {over.duration:.4f} s)"
    fig.suptitle(title)
    if target is not None:
        p, fmt = target
        with output_file(p) as fh:
            fig.savefig(fh, dpi=100, format=fmt)
    return fig


def _draw_curves(axs: Any, main: _View, over: _View | None, names: list[str],
                 colours: list[str]) -> list[tuple[float, float] | None]:
    """q, v, a, j, s of every joint (the overlay dashed and thinner); per row the (min, max)
    of what was drawn (``None`` for a row without curves)."""
    t = _times(main)
    curves = main.evaluate(t)
    if over is not None:
        t_o = _times(over)
        curves_o = over.evaluate(t_o)
    ranges: list[tuple[float, float] | None] = []
    for r, ax in enumerate(axs):
        drawn = []
        for k in range(main.n):
            if r == 4 and main.order == 3:
                continue
            ax.plot(t, curves[r][:, k], color=colours[k], lw=1.6,
                    label=names[k] if r == 0 else None)
            drawn.append(curves[r][:, k])
            if over is not None and not (r == 4 and over.order == 3):
                ax.plot(t_o, curves_o[r][:, k], color=colours[k], lw=1.0, ls=(0, (4, 2)),
                        alpha=0.85)
                drawn.append(curves_o[r][:, k])
        vals = np.concatenate(drawn) if drawn else np.empty(0)
        vals = vals[np.isfinite(vals)]
        ranges.append((float(vals.min()), float(vals.max())) if vals.size else None)
    return ranges


#: Line styles of the distinct limit values of one row, in order.
_LIMIT_STYLES = ("--", "-.", ":", (0, (6, 2, 1, 2, 1, 2)), (0, (1, 1)), (0, (8, 3)))


def _joint_list(idx: Sequence[int]) -> str:
    """``"joint 4"``, ``"joints 1–6"``, ``"joints 1, 3–5"`` (1-based)."""
    nums = sorted(int(i) + 1 for i in idx)
    runs: list[list[int]] = []
    for k in nums:
        if runs and k == runs[-1][1] + 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    text = ", ".join(f"{a}" if a == b else f"{a}–{b}" for a, b in runs)
    return f"joint {text}" if len(nums) == 1 else f"joints {text}"


def _distinct(keys: list[tuple[float, ...]]) -> list[tuple[tuple[float, ...], list[int]]]:
    """Distinct keys (equal to 12 significant digits) with the joints having each."""
    groups: dict[tuple[float, ...], list[int]] = {}
    for k, key in enumerate(keys):
        if all(np.isfinite(key)):
            groups.setdefault(tuple(float(f"{x:.12g}") for x in key), []).append(k)
    return sorted(groups.items(), key=lambda kv: kv[0])


def _view_range(r: int, data: tuple[float, float] | None) -> tuple[float, float] | None:
    """Where a limit line of row ``r`` is in view (see the module docstring), or None."""
    if data is None:
        return None
    lo, hi = data
    if r == 0:
        span = hi - lo
        return (lo - _Q_SLACK * span, hi + _Q_SLACK * span) if span > 0.0 else None
    peak = max(abs(lo), abs(hi))
    return (-IN_VIEW * peak, IN_VIEW * peak) if peak > 0.0 else None


def _scale_row(ax: Any, r: int, data: tuple[float, float] | None, drawn: list[float]) -> None:
    """The row's y range: its data and the limit lines drawn, with a small margin (v … s
    symmetric about 0)."""
    if data is None:
        return
    vals = [*data, *drawn] if r == 0 else [0.0, *data, *drawn]
    lo, hi = min(vals), max(vals)
    if r > 0:
        lo, hi = -max(abs(lo), abs(hi)), max(abs(lo), abs(hi))
    if hi > lo:
        pad = _PAD * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)


def _draw_limits(axs: Any, lim_rows: list[np.ndarray | None],
                 bounds: tuple[np.ndarray, np.ndarray] | None, colours: list[str],
                 unit: str, ranges: list[tuple[float, float] | None]) -> list[list[Line2D]]:
    """One pair of dashed lines per distinct limit of each row (q: lower and upper; v, a,
    j, s: ±limit), each line only where it is in view (:func:`_view_range`); returns per
    row the labelled handle of each pair (for the legends): a drawn line, or for a pair
    not drawn a legend-only handle marked "off scale". Then scales the rows."""
    out: list[list[Line2D]] = [[] for _ in range(5)]
    rows: list[tuple[int, list[tuple[float, ...]]]] = []
    if bounds is not None:
        lo, hi = bounds
        rows.append((0, [(float(a), float(b)) for a, b in zip(lo, hi, strict=True)]))
    for r in range(1, 5):
        lim = lim_rows[r - 1]
        if lim is not None:
            rows.append((r, [(-float(x), float(x)) for x in lim]))
    drawn: list[list[float]] = [[] for _ in range(5)]
    for r, keys in rows:
        view = _view_range(r, ranges[r])
        for i, ((low, high), joints) in enumerate(_distinct(keys)):
            colour = colours[joints[0]] if len(joints) == 1 else "0.35"
            style = {"color": colour, "lw": 0.9, "ls": _LIMIT_STYLES[i % len(_LIMIT_STYLES)],
                     "alpha": 0.8}
            u = f"{unit}{_POWERS[r]}"
            if r == 0:
                label = f"q ∈ [{low:.4g}, {high:.4g}] {u} ({_joint_list(joints)})"
            else:
                label = f"±{high:.4g} {u} ({_joint_list(joints)})"
            shown = [y for y in (high, low)
                     if view is not None and view[0] - 1e-12 * abs(y) <= y
                     <= view[1] + 1e-12 * abs(y)]
            if not shown:
                out[r].append(Line2D([], [], label=label + ", off scale", **style))
                continue
            first = axs[r].axhline(shown[0], label=label, **style)
            for y in shown[1:]:
                axs[r].axhline(y, **style)
            drawn[r] += shown
            out[r].append(first)
    for r, ax in enumerate(axs):
        _scale_row(ax, r, ranges[r], drawn[r])
    return out


def _draw_diracs(ax: Any, main: _View, over: _View | None, labels: Sequence[str],
                 colours: list[str]) -> None:
    """Snap row of 3rd-order trajectories: the jerk steps, so the snap is a Dirac impulse
    there; each is an arrow on the zero line (up for a positive step, length ∝ the step)
    instead of a made-up finite value."""
    notes = []
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for view, lab, lw in ((main, labels[0], 1.4), (over, labels[1], 0.9)):
        if view is None or view.order != 3:
            continue
        steps = _jerk_steps(view)
        biggest = max((float(np.abs(dj).max()) for _, dj in steps if dj.size), default=1.0)
        for k, (times, jumps) in enumerate(steps):
            for tk, dj in zip(times, jumps, strict=True):
                tip = 0.5 + 0.45 * dj / biggest
                ax.plot([tk, tk], [0.5, tip], color=colours[k], lw=lw, transform=trans)
                ax.plot([tk], [tip], color=colours[k], marker="^" if dj > 0 else "v",
                        ms=4, transform=trans)
        notes.append(f"{lab or '3rd order'}: jerk steps, snap = Dirac impulses "
                     "(arrows, length ∝ jerk step)")
    if notes:
        ax.set_title("; ".join(notes), fontsize=8, loc="left")
        if all(view is None or view.order == 3 for view in (main, over)):
            ax.set_yticks([])


def _legend(ax: Any, labels: Sequence[str], has_overlay: bool,
            limit_lines: list[Line2D]) -> None:
    """Legend of the q row: joints (colours), line styles, and the q row's limit lines."""
    handles, texts = ax.get_legend_handles_labels()
    keep = [(h, t) for h, t in zip(handles, texts, strict=True) if h not in limit_lines]
    handles, texts = [h for h, _ in keep], [t for _, t in keep]
    handles.append(Line2D([], [], color="0.2", lw=1.6))
    texts.append(labels[0] or "trajectory")
    if has_overlay:
        handles.append(Line2D([], [], color="0.2", lw=1.0, ls=(0, (4, 2))))
        texts.append(labels[1] or "overlay")
    for line in limit_lines:
        handles.append(line)
        texts.append(str(line.get_label()))
    ax.legend(handles, texts, loc="center left", bbox_to_anchor=(1.01, 0.5),
              fontsize=8, frameon=False)


def _describe(order: int, sync: str) -> str:
    name = "4th order" if order == 4 else "3rd order"
    words = {"time": "time sync", "phase": "phase sync", "none": "unsynchronised"}
    return f"{name}, {words.get(sync, str(sync))}"


__all__ = ["FORMATS", "figure_path", "plot_profiles"]
