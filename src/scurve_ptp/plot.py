"""Profile plots: q, v, a, j and snap of every joint over time (matplotlib).

The look of the paper's Figures 3, 6 and 8: five rows of subplots sharing the time axis, one
colour per joint, the limits as dashed horizontal lines, and an optional overlay (another
trajectory drawn dashed and thinner, e.g. unsynchronised vs synchronised, 3rd vs 4th order).

The figure is built with :class:`matplotlib.figure.Figure` directly — pyplot is never
imported, so the user's backend is left alone and the function works headless.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from .errors import InvalidInputError

_ROWS = ("position", "velocity", "acceleration", "jerk", "snap")
_SYMBOLS = ("q", "v", "a", "j", "s")
_POWERS = ("", "/s", "/s²", "/s³", "/s⁴")
_N_SAMPLES = 1500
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
        InvalidInputError: ``path`` is an existing folder, or its extension is not one of
            the supported ones.
    """
    p = pathlib.Path(path).expanduser()
    if p.is_dir():
        raise InvalidInputError("path", str(path), "a file path (it is an existing folder)")
    fmt = FORMATS.get(p.suffix.lower())
    if fmt is None:
        raise InvalidInputError("path", str(path), "a file name ending in "
                                + ", ".join(FORMATS), detail="the extension picks the format")
    return p, fmt


def _is_plan(obj: Any) -> bool:
    return hasattr(obj, "trajectory") and hasattr(obj, "limits") and hasattr(obj, "robot")


def _trajectory(obj: Any) -> Any:
    traj = obj.trajectory if _is_plan(obj) else obj
    if not (hasattr(traj, "evaluate") and hasattr(traj, "duration") and hasattr(traj, "axes")):
        raise InvalidInputError(
            "traj_or_plan", type(obj).__name__, "a JointTrajectory or a PTPPlan"
        )
    return traj


def _joint_names(obj: Any, n: int) -> list[str]:
    if _is_plan(obj):
        try:
            model = obj.robot.model
            names = [str(model.names[i]) for i in range(1, model.njoints)
                     if model.joints[i].nv > 0]
            if len(names) == n and all(model.joints[i].nv == 1
                                       for i in range(1, model.njoints)
                                       if model.joints[i].nv > 0):
                return names
        except AttributeError:
            pass
    return [f"joint {k + 1}" for k in range(n)]


def _unit(obj: Any) -> str:
    if not _is_plan(obj):
        return "u"
    try:
        model = obj.robot.model
        kinds = {model.joints[i].shortname() for i in range(1, model.njoints)}
    except AttributeError:
        return "rad"
    if any("Prismatic" in k or k.startswith("JointModelP") for k in kinds):
        return "rad | m"
    return "rad"


def _limit_rows(obj: Any, limits: Any, n: int) -> list[np.ndarray | None]:
    """Limits of v, a, j, s as (n,) arrays (None where there is none to draw)."""
    if limits is None and _is_plan(obj):
        limits = obj.limits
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


def _q_is_displacement(obj: Any) -> bool:
    """A plan whose configuration is not its tangent vector (continuous joints): plot Δq."""
    if not _is_plan(obj):
        return False
    return int(obj.robot.nq) != int(obj.robot.nv)


def _evaluate(obj: Any, traj: Any, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """(q, v, a, j, s) at t; for a plan q is the joint position q_start + δ(t)."""
    q, v, a, j, s = traj.evaluate(t)
    if _is_plan(obj) and not _q_is_displacement(obj):
        q = q + np.asarray(obj.q_start, dtype=float)[None, :]
    return q, v, a, j, s


def _times(traj: Any) -> np.ndarray:
    """Dense sample times plus each knot and its two near neighbours (crisp jerk steps)."""
    T = float(traj.duration)
    if T <= 0.0:
        return np.array([0.0, 1.0])
    t = np.linspace(0.0, T, _N_SAMPLES)
    eps = 1e-7 * T
    extra = []
    for ax in traj.axes:
        if ax.duration <= 0.0:
            continue
        k = ax.knots
        extra.extend([k, k - eps, k + eps])
    if extra:
        t = np.concatenate([t, *extra])
    t = np.unique(np.clip(t, 0.0, T))
    # frame the motion by a short rest before and after, so the steps at 0 and T show
    pad = 0.03 * T
    return np.concatenate([[-pad, -eps], t, [T + eps, T + pad]])


def _jerk_steps(traj: Any) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per joint, the times at which the jerk jumps and the jumps [u/s³]."""
    out = []
    for ax in traj.axes:
        if ax.duration <= 0.0:
            out.append((np.empty(0), np.empty(0)))
            continue
        k = np.unique(ax.knots)
        eps = 1e-9 * max(ax.duration, 1.0)
        dj = ax.evaluate(k + eps)[3] - ax.evaluate(k - eps)[3]
        keep = np.abs(dj) > 1e-6 * max(ax.peak.j, 1e-300)
        out.append((k[keep], dj[keep]))
    return out


def plot_profiles(traj_or_plan: Any, path: str | os.PathLike[str] | None = None, *,
                  overlay: Any = None, labels: Sequence[str] | None = None,
                  limits: Sequence[Any] | None = None, title: str | None = None,
                  unit: str | None = None,
                  joint_names: Sequence[str] | None = None) -> Figure:
    """Plot position, velocity, acceleration, jerk and snap of every joint over time.

    Five rows of subplots sharing the time axis [s], one colour per joint. Limits are drawn
    as dashed horizontal lines at ±limit in the joint's colour: for a
    :class:`~scurve_ptp.ptp.PTPPlan` from ``plan.limits``, for a bare
    :class:`~scurve_ptp.joints.JointTrajectory` from ``limits``. A 3rd-order profile's
    snap is a Dirac impulse at each jerk step: the snap row marks those instants with
    vertical ticks and says so, instead of plotting a made-up finite value.

    Args:
        traj_or_plan: A ``JointTrajectory`` or a ``PTPPlan``.
        path: If given, the figure is also saved there (100 dpi for the raster formats),
            in the format its extension names: ``.png``, ``.pdf``, ``.svg``, ``.jpg`` or
            ``.jpeg``. Missing parent folders are created (as
            :func:`~scurve_ptp.viz.save_html` does).
        overlay: Another ``JointTrajectory`` / ``PTPPlan`` with the same number of joints,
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
            limits of the wrong shape, ``path`` an existing folder or with an unsupported
            extension (checked before anything is drawn).
        OSError: ``path`` cannot be written.
    """
    target = figure_path(path) if path is not None else None
    traj = _trajectory(traj_or_plan)
    n = traj.n
    over = None
    if overlay is not None:
        over = _trajectory(overlay)
        if over.n != n:
            raise InvalidInputError("overlay", f"{over.n} joints", f"a trajectory of {n} joints")
    lim_rows = _limit_rows(traj_or_plan, limits, n)
    if traj.order == 3:
        lim_rows[3] = None  # a 7-segment profile has no snap limit (its snap is a Dirac)
    names = list(joint_names) if joint_names is not None else _joint_names(traj_or_plan, n)
    if len(names) != n:
        raise InvalidInputError("joint_names", joint_names, f"{n} names")
    u = unit if unit is not None else _unit(traj_or_plan)
    if labels is None:
        labels = (_describe(traj), _describe(over) if over is not None else "")
    if len(labels) != 2:
        raise InvalidInputError("labels", labels, "two strings (main, overlay)")

    colours = [f"C{k % 10}" for k in range(n)]
    fig = Figure(figsize=(9.0, 11.0), layout="constrained")
    axs = fig.subplots(5, 1, sharex=True)

    t = _times(traj)
    curves = _evaluate(traj_or_plan, traj, t)
    if over is not None:
        t_o = _times(over)
        curves_o = _evaluate(overlay, over, t_o)

    for r, ax in enumerate(axs):
        for k in range(n):
            if r == 4 and traj.order == 3:
                continue
            ax.plot(t, curves[r][:, k], color=colours[k], lw=1.6,
                    label=names[k] if r == 0 else None)
            if over is not None and not (r == 4 and over.order == 3):
                ax.plot(t_o, curves_o[r][:, k], color=colours[k], lw=1.0, ls=(0, (4, 2)),
                        alpha=0.85)
        if r >= 1:
            lim = lim_rows[r - 1]
            if lim is not None:
                for k in range(n):
                    if np.isfinite(lim[k]):
                        for sgn in (1.0, -1.0):
                            ax.axhline(sgn * lim[k], color=colours[k], lw=0.8, ls="--",
                                       alpha=0.45)
        sym = "Δq" if r == 0 and _q_is_displacement(traj_or_plan) else _SYMBOLS[r]
        ax.set_ylabel(f"{sym} [{u}{_POWERS[r]}]")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.axhline(0.0, color="0.3", lw=0.5)

    # snap row of 3rd-order trajectories: the jerk steps, so the snap is a Dirac impulse
    # there; draw each as an arrow on the zero line (up for a positive jerk step) instead
    # of a made-up finite value
    notes = []
    trans = blended_transform_factory(axs[4].transData, axs[4].transAxes)
    for tr, lab, lw in ((traj, labels[0], 1.4), (over, labels[1], 0.9)):
        if tr is None or tr.order != 3:
            continue
        steps = _jerk_steps(tr)
        biggest = max((float(np.abs(dj).max()) for _, dj in steps if dj.size), default=1.0)
        for k, (times, jumps) in enumerate(steps):
            for tk, dj in zip(times, jumps, strict=True):
                tip = 0.5 + 0.45 * dj / biggest  # arrow length ∝ the impulse's weight Δj
                axs[4].plot([tk, tk], [0.5, tip], color=colours[k], lw=lw, transform=trans)
                axs[4].plot([tk], [tip], color=colours[k], marker="^" if dj > 0 else "v",
                            ms=4, transform=trans)
        notes.append(f"{lab or '3rd order'}: jerk steps, snap = Dirac impulses "
                     "(arrows, length ∝ jerk step)")
    if notes:
        axs[4].set_title("; ".join(notes), fontsize=8, loc="left")
        if all(tr is None or tr.order == 3 for tr in (traj, over)):
            axs[4].set_yticks([])

    axs[-1].set_xlabel("t [s]")
    # legend: joints (colours) and line styles
    handles, texts = axs[0].get_legend_handles_labels()
    handles.append(Line2D([], [], color="0.2", lw=1.6))
    texts.append(labels[0] or "trajectory")
    if over is not None:
        handles.append(Line2D([], [], color="0.2", lw=1.0, ls=(0, (4, 2))))
        texts.append(labels[1] or "overlay")
    if any(lim is not None for lim in lim_rows):
        handles.append(Line2D([], [], color="0.2", lw=0.8, ls="--", alpha=0.45))
        texts.append("±limit")
    axs[0].legend(handles, texts, loc="center left", bbox_to_anchor=(1.01, 0.5),
                  fontsize=8, frameon=False)
    if title is None:
        title = f"{labels[0]}: T = {traj.duration:.4f} s"
        if over is not None:
            title += f"   (dashed — {labels[1]}: T = {over.duration:.4f} s)"
    fig.suptitle(title)
    if target is not None:
        p, fmt = target
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, dpi=100, format=fmt)
    return fig


def _describe(traj: Any) -> str:
    order = "4th order" if traj.order == 4 else "3rd order"
    sync = {"time": "time sync", "phase": "phase sync", "none": "unsynchronised"}.get(
        traj.sync, str(traj.sync))
    return f"{order}, {sync}"


__all__ = ["FORMATS", "figure_path", "plot_profiles"]
