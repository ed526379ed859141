"""The exact retiming stretch: the smallest λ ≥ 1 of ``u(t)`` that holds the joint limits.

With ``q̇ = q' u̇``, ``q̈ = q'' u̇² + q' ü``, ``q⃛ = q''' u̇³ + 3 q'' u̇ ü + q' u⃛``,
``q⁗ = q'''' u̇⁴ + 6 q''' u̇² ü + q'' (3 ü² + 4 u̇ u⃛) + q' u⁗``, stretching u(t) by λ
(:meth:`AxisProfile.time_scaled`, the core's :func:`~scurve_ptp.core.profile.stretch`)
divides every term of the k-th derivative by λᵏ, so ``λ = max(1, max_k,joint
(peak_k / limit_k)^(1/k))`` with the peaks of the unstretched plan (sampled densely, then
each joint's largest sample refined by golden-section search). The stretched plan is then
evaluated densely, at its knots and at the refined peak times; a peak still above its limit
by more than :data:`VERIFY_RTOL` (the bound from discrete samples can miss peaks between
them) multiplies λ by ``(peak / limit)^(1/k)`` (at most :data:`VERIFY_ROUNDS` rounds). A λ
above ``max_stretch`` is a :class:`~scurve_ptp.errors.PathError` (a singular or nearly
singular path: the plan would crawl).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...core.axis import AxisProfile
from ...errors import PathError
from ...robot.model import Limits, Robot
from .base import Path
from .follower import path_error
from .series import Series

__all__ = ["GOLDEN_ITERATIONS", "PEAK_SAMPLES", "VERIFY_ROUNDS", "VERIFY_RTOL", "peak_search",
           "stretch"]

PEAK_SAMPLES = 1024  # uniform samples of the peak search (plus the knots and their sides)
GOLDEN_ITERATIONS = 20  # golden-section refinement of each peak (bracket x 0.618^20)
VERIFY_ROUNDS = 4
VERIFY_RTOL = 1e-9
_NAMES = ("velocity", "acceleration", "jerk", "snap")


def peak_search(evaluate: Any, duration: float, knots: np.ndarray, kinds: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Peak |d_k| per joint (nv, 4) and the times of the peaks, of ``evaluate(t) -> (v, a, j,
    s)``: dense samples (plus the knots and their sides), then golden-section refinement of
    each joint's largest sample over its two neighbouring intervals (all joints and
    derivatives at once)."""
    eps = 1e-9 * duration
    t = np.unique(np.clip(np.concatenate([np.linspace(0.0, duration, PEAK_SAMPLES), knots,
                                          knots - eps, knots + eps]), 0.0, duration))
    vals = evaluate(t)
    nv = vals[0].shape[1]
    mag = np.stack([np.abs(vals[k]) for k in range(kinds)], axis=1)  # (N, kinds, nv)
    i = np.argmax(mag, axis=0)  # (kinds, nv)
    best = np.take_along_axis(mag, i[None], axis=0)[0]
    best_t = t[i]
    lo = t[np.maximum(i - 1, 0)]
    hi = t[np.minimum(i + 1, len(t) - 1)]
    kk, jj = np.meshgrid(np.arange(kinds), np.arange(nv), indexing="ij")
    rows, kf, jf = np.arange(kinds * nv), kk.reshape(-1), jj.reshape(-1)

    def at(x: np.ndarray) -> np.ndarray:
        out = evaluate(x.reshape(-1))  # each (kinds * nv, nv)
        sel = np.stack([out[k] for k in range(kinds)], axis=1)  # (P, kinds, nv)
        return np.abs(sel[rows, kf, jf]).reshape(kinds, nv)

    def keep(f_: np.ndarray, t_: np.ndarray) -> None:
        nonlocal best, best_t
        better = f_ > best
        best = np.where(better, f_, best)
        best_t = np.where(better, t_, best_t)

    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c = hi - gr * (hi - lo)
    d = lo + gr * (hi - lo)
    fc, fd = at(c), at(d)
    for _ in range(GOLDEN_ITERATIONS):
        keep(fc, c)
        keep(fd, d)
        left = fc > fd
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        c_next = np.where(left, hi - gr * (hi - lo), d)
        d_next = np.where(left, c, lo + gr * (hi - lo))
        fx = at(np.where(left, c_next, d_next))
        fc, fd = np.where(left, fx, fd), np.where(left, fc, fx)
        c, d = c_next, d_next
    keep(fc, c)
    keep(fd, d)
    peaks = np.full((nv, 4), np.inf)
    where = np.zeros((nv, 4))
    peaks[:, :kinds] = best.T
    where[:, :kinds] = best_t.T
    return peaks, where


def stretch(robot: Robot, series: Series, prof: AxisProfile, limits: Limits, order: int,
             max_stretch: float, path: Path) -> tuple[float, np.ndarray]:
    """The smallest λ ≥ 1 that holds the joint limits, verified; and the plan's peaks (nv, 4).

    λ from the refined peaks of the unstretched plan; then the stretched plan is evaluated
    at its own dense grid, its knots and the refined peak times (× λ), and a peak still over
    its limit by more than :data:`VERIFY_RTOL` raises λ by its ``(peak / limit)^(1/k)``
    (at most :data:`VERIFY_ROUNDS` rounds).
    """
    nv = robot.nv
    kinds = 4 if order == 4 else 3
    lim = np.stack(limits, axis=1)  # (nv, 4)
    if prof.duration <= 0.0:
        peaks = np.zeros((nv, 4))
        peaks[:, kinds:] = np.inf
        return 1.0, peaks

    def evaluate_on(p: AxisProfile) -> Any:
        def evaluate(t: np.ndarray) -> tuple[np.ndarray, ...]:
            return series.joint_derivatives(*p.evaluate(t))
        return evaluate

    def needed(peaks: np.ndarray) -> tuple[float, int, int]:
        ratio = peaks[:, :kinds] / lim[:, :kinds]
        lam_k = ratio ** (1.0 / np.arange(1, kinds + 1))[None, :]
        jnt, k = np.unravel_index(int(np.argmax(lam_k)), lam_k.shape)
        return float(lam_k[jnt, k]), int(jnt), int(k)

    def too_slow(lam: float, t_peak: float, jnt: int, k: int) -> PathError:
        u = float(prof.evaluate(t_peak)[0])
        return path_error(robot, path, u, f"the joint {_NAMES[k]} limit needs a time "
                           f"stretch λ = {lam:.4g} > max_stretch = {max_stretch:g} (a "
                          f"singular or nearly singular {path.noun}: the plan would crawl)",
                          jnt, lam)

    peaks, where = peak_search(evaluate_on(prof), prof.duration, prof.knots, kinds)
    lam0, jnt, k = needed(peaks)
    lam = lam0 * (1.0 + 1e-12) if lam0 > 1.0 else 1.0
    if lam > max_stretch:
        raise too_slow(lam, float(where[jnt, k]), jnt, k)
    t_peaks = where[:, :kinds].reshape(-1)
    for _ in range(VERIFY_ROUNDS):
        p = prof.time_scaled(lam) if lam != 1.0 else prof
        kn = p.knots
        eps = 1e-9 * p.duration
        t = np.unique(np.clip(np.concatenate([np.linspace(0.0, p.duration, PEAK_SAMPLES),
                                              kn, kn - eps, kn + eps, t_peaks * lam]),
                              0.0, p.duration))
        vals = evaluate_on(p)(t)
        peaks = np.full((nv, 4), np.inf)
        for c in range(kinds):
            peaks[:, c] = np.max(np.abs(vals[c]), axis=0)
        over, jnt, k = needed(peaks)
        if over <= (1.0 + VERIFY_RTOL) ** (1.0 / (k + 1)):
            break
        lam *= over * (1.0 + 1e-12)
    if lam > max_stretch:
        raise too_slow(lam, float(where[jnt, k]), jnt, k)
    return lam, peaks
