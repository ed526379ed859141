"""Many joints: :func:`plan_joints` and the synchronised :class:`JointTrajectory`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from . import _validate as val
from ._cascade import cascade_scalar
from .axis import _CASE_OF, AxisProfile, Peaks, Phases, evaluate_table, piecewise_table
from .errors import InvalidInputError

_ZERO4 = (0.0, 0.0, 0.0, 0.0)
MAX_JOINT_SAMPLES = 2 * 10**7
"""Most joint-samples (samples x joints) :meth:`JointTrajectory.sample` makes; a larger
request is an :class:`~scurve_ptp.InvalidInputError` naming ``dt``. Its output arrays
(q, v, a, j, s) are 5 x 8 bytes per joint-sample: at most 800 MB; the evaluation itself needs
only a bounded ~1.5 MB more (:data:`scurve_ptp.axis.EVAL_CHUNK`)."""


def _duration(ph: tuple[float, float, float, float]) -> float:
    return 8.0 * ph[0] + 4.0 * ph[1] + 2.0 * ph[2] + ph[3]


@dataclass(frozen=True)
class JointTrajectory:
    """A synchronised rest-to-rest trajectory of n joints.

    Attributes:
        q0: Start positions, n values [u].
        q1: Goal positions [u].
        order: 4 (15-segment, snap-limited) or 3 (7-segment, jerk-limited).
        sync: ``"time"``, ``"phase"`` or ``"none"``.
        duration: Time at which the last joint arrives [s].
        phase_times: Per joint ``(Ts, Tj, Ta, Tv)`` as executed [s].
        peaks: Per joint reached ``(|v|, |a|, |j|, |s|)`` as executed.
        cases: Per joint profile type (see :func:`scurve_ptp.axis.case_name`) of that joint's
            own time-optimal profile under its own limits, *before* the synchronising
            stretch: which of its jerk, acceleration and velocity limits that profile reaches.
            With ``sync="time"`` a stretched joint (λ > 1) reaches none of its limits as
            executed (its peaks are ``peak/λ^k``), but it keeps the same phase structure,
            which is what the case names. With ``sync="phase"`` it is the type of the shared
            path profile (under the path limits); ``"zero"`` for a joint that does not move.
    """

    q0: tuple[float, ...]
    q1: tuple[float, ...]
    order: int
    sync: str
    duration: float
    phase_times: tuple[tuple[float, float, float, float], ...]
    peaks: tuple[tuple[float, float, float, float], ...]
    cases: tuple[str, ...]

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.q0)

    @property
    def phases(self) -> np.ndarray:
        """Phase times as executed, shape (n, 4) = (Ts, Tj, Ta, Tv) [s]."""
        return np.array(self.phase_times, dtype=float).reshape(self.n, 4)

    @cached_property
    def axes(self) -> tuple[AxisProfile, ...]:
        """Per-joint profiles as executed (synchronised): phases and peaks after the stretch.

        Each ``.case`` is the type of the joint's unstretched time-optimal profile (the
        limits that profile reaches), not of the limits reached as executed; see
        :attr:`cases`.
        """
        return tuple(
            AxisProfile(q0, q1, self.order, Phases(*ph), Peaks(*pk), c)
            for q0, q1, ph, pk, c in zip(
                self.q0, self.q1, self.phase_times, self.peaks, self.cases, strict=True
            )
        )

    @cached_property
    def _pw(self) -> tuple[np.ndarray, np.ndarray]:
        """Evaluation table of all joints (see :func:`scurve_ptp.axis.piecewise_table`)."""
        return piecewise_table(self.q0, self.q1, self.order, self.phase_times, self.peaks,
                               self.duration)

    def evaluate(self, t: Any) -> tuple[np.ndarray, ...]:
        """``(q, v, a, j, s)`` at times ``t`` [s], each shaped ``(len(t), n)``.

        Exact piecewise polynomials, evaluated for all joints in one vectorised pass. Each
        output has shape ``(*np.shape(t), n)``: a scalar ``t`` gives ``(n,)``. For ``t ≤ 0`` the
        start state; for ``t ≥`` a joint's own end, and for every joint at ``t ≥ duration``,
        exactly the goal state ``(q1, 0, 0, 0, 0)`` (a resting joint holds).

        Raises:
            InvalidInputError: ``t`` is NaN or not real.
        """
        t_arr = val.times("t", t)
        return self._evaluate(t_arr)

    def _evaluate(self, t_arr: np.ndarray) -> tuple[np.ndarray, ...]:
        starts, coef = self._pw
        out = evaluate_table(starts, coef, t_arr.reshape(-1), self.duration)
        shape = (*t_arr.shape, self.n)
        return tuple(x.reshape(shape) for x in out)

    def sample(self, dt: float) -> tuple[np.ndarray, ...]:
        """Sample every ``dt`` [s]: ``(t, q, v, a, j, s)``, t[0] = 0 and t[-1] = duration.

        The last interval is shorter than ``dt`` when the duration is not a multiple of it.

        Memory: the outputs take 5 x 8 bytes per joint-sample (plus 8 bytes per sample for
        ``t``); the evaluation needs only a bounded extra (it runs in chunks).

        Raises:
            InvalidInputError: ``dt`` is not in (0, inf), or it would give more than
                :data:`MAX_JOINT_SAMPLES` joint-samples (samples x joints).
        """
        dt = val.positive_float("dt", dt)
        n_samples = self.duration / dt + 2.0 if self.duration > 0.0 else 1.0  # may be inf
        if n_samples * self.n > MAX_JOINT_SAMPLES:
            dt_min = self.duration / (MAX_JOINT_SAMPLES // self.n - 2)
            e = 10.0 ** (math.floor(math.log10(dt_min)) - 2)
            dt_min = math.ceil(dt_min / e) * e  # 3 digits, rounded up: that dt is accepted
            raise InvalidInputError(
                "dt", dt,
                f"dt >= {dt_min:.3g} s for this {self.duration:.6g} s "
                f"move of {self.n} joints",
                detail=f"it would make {n_samples:.4g} samples x {self.n} joints = "
                f"{n_samples * self.n:.4g} joint-samples ({n_samples * self.n * 40 / 1e9:.3g} "
                f"GB of output); the cap is {MAX_JOINT_SAMPLES:.0e} joint-samples",
            )
        t = sample_times(self.duration, dt)
        return (t, *self._evaluate(t))


def sample_times(duration: float, dt: float) -> np.ndarray:
    """Times 0, dt, 2dt, … and exactly ``duration`` last (no near-duplicate at the end)."""
    if duration <= 0.0:
        return np.zeros(1)
    m = int(math.floor(duration / dt))
    t = np.arange(m + 1, dtype=float) * dt
    if duration - t[-1] <= 1e-9 * dt:
        t[-1] = duration
        if m == 0:
            t = np.array([0.0, duration])
        return t
    return np.append(t, duration)


def plan_joints(q0: Any, q1: Any, vmax: Any, amax: Any, jmax: Any, smax: Any = None,
                sync: str = "time") -> JointTrajectory:
    """Plan a synchronised rest-to-rest S-curve for n joints.

    Each joint gets the time-optimal profile of :func:`scurve_ptp.plan_axis`, then:

    * ``sync="time"`` — the paper's Algorithm 1: ``T_sync = max_k T_k``,
      ``λ_k = T_sync / T_k`` and limits ``(v/λ, a/λ², j/λ³, s/λ⁴)``. The time-optimal profile
      under those scaled limits is exactly the original profile stretched by ``λ`` in time
      (every phase time scales by λ), so no re-planning is done. All joints start and stop
      together, but their normalised profiles differ: a straight line in joint space bends.
    * ``sync="phase"`` — all joints share one normalised profile ``p(t) ∈ [0, 1]``,
      ``q_k(t) = q0_k + d_k p(t)``, planned under the path limits ``min_k(lim_k / |d_k|)``:
      the motion is a straight line in joint space. Never faster than ``"time"``.
    * ``sync="none"`` — each joint its own optimal profile, holding at its goal afterwards.

    Joints that do not move stay still.

    Args:
        q0: Start positions, n values [u].
        q1: Goal positions, n values [u].
        vmax: Velocity limits [u/s], scalar or n values, > 0.
        amax: Acceleration limits [u/s²].
        jmax: Jerk limits [u/s³].
        smax: Snap limits [u/s⁴], or ``None`` for the 3rd-order (7-segment) profile.
        sync: ``"time"`` (default), ``"phase"`` or ``"none"``.

    Returns:
        The :class:`JointTrajectory`.

    Raises:
        InvalidInputError: Non-finite positions, limits not in (0, inf), mismatched shapes,
            unknown ``sync``, or a move too long for double precision (~1e308).
    """
    p0 = val.position_vector("q0", q0)
    n = len(p0)
    p1 = val.position_vector("q1", q1, n)
    vs = val.limit_vector("vmax", vmax, n)
    as_ = val.limit_vector("amax", amax, n)
    js = val.limit_vector("jmax", jmax, n)
    order = 3 if smax is None else 4
    ss = [math.inf] * n if smax is None else val.limit_vector("smax", smax, n)
    mode = val.sync_mode(sync)
    dist = [abs(b - a) for a, b in zip(p0, p1, strict=True)]
    if not all(map(math.isfinite, dist)):
        k = next(k for k in range(n) if not math.isfinite(dist[k]))
        raise InvalidInputError("q1", p1[k], "|q1 - q0| < inf (the move overflows a float)", k)

    if mode == "phase":
        return _phase_sync(p0, p1, dist, vs, as_, js, ss, order)

    phase_times: list[tuple[float, float, float, float]] = []
    peaks: list[tuple[float, float, float, float]] = []
    cases: list[str] = []
    durations: list[float] = []
    for d, vk, ak, jk, sk in zip(dist, vs, as_, js, ss, strict=True):
        if d == 0.0:
            phase_times.append(_ZERO4)
            peaks.append(_ZERO4)
            cases.append("zero")
            durations.append(0.0)
            continue
        ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(d, vk, ak, jk, sk)
        phase_times.append((ts, tj, ta, tv))
        peaks.append((vm, am, jm, sk))
        cases.append(_CASE_OF[fj, fa, fv])
        durations.append(8.0 * ts + 4.0 * tj + 2.0 * ta + tv)
    t_sync = max(durations)
    if not all(map(math.isfinite, durations)):
        k = next(k for k in range(n) if not math.isfinite(durations[k]))
        raise val.overflow_error(dist[k], (vs[k], as_[k], js[k], ss[k]), k)
    if mode == "time" and t_sync > 0.0:
        for k, tk in enumerate(durations):
            if tk <= 0.0 or tk == t_sync:
                continue
            lam = t_sync / tk
            ts, tj, ta, tv = phase_times[k]
            vm, am, jm, sm = peaks[k]
            lam2 = lam * lam
            phase_times[k] = (ts * lam, tj * lam, ta * lam, tv * lam)
            peaks[k] = (vm / lam, am / lam2, jm / (lam2 * lam), sm / (lam2 * lam2))
    return JointTrajectory(
        tuple(p0), tuple(p1), order, mode, t_sync, tuple(phase_times), tuple(peaks),
        tuple(cases),
    )


def _phase_overflow(dist: list[float], lims: tuple[list[float], ...],
                    move: int | None = None) -> InvalidInputError:
    """The overflow error of a phase-synchronised move: the path limit (in units of the
    longest move D) with the largest time scale, blamed on the joint that sets it."""
    big_d = max(dist)
    moving = [k for k in range(len(dist)) if dist[k] > 0.0]
    path = [min(lim[k] * (big_d / dist[k]) for k in moving) for lim in lims]
    p = val.overflow_error(big_d, path).argument
    li = val.LIMIT_NAMES.index(p)
    k = min(moving, key=lambda k: lims[li][k] * (big_d / dist[k]))
    return InvalidInputError(
        p, lims[li][k], "a limit large enough for the move (duration < 1.8e+308 s)", k,
        detail=("" if move is None else f"move {move}: ")
        + f"too small for a move of |q1 - q0| = {dist[k]:g} (the longest is {big_d:g}) "
        "under phase sync: the duration would overflow a float",
    )


def _phase_sync(p0: list[float], p1: list[float], dist: list[float], vs: list[float],
                as_: list[float], js: list[float], ss: list[float],
                order: int) -> JointTrajectory:
    """One path profile p(t) for all joints, planned in units of the longest move D.

    Joint k moves d_k p(t) / D, so it needs path limits lim_k D / d_k; the path runs under
    the smallest. (Normalising by D rather than to a unit path keeps every ratio in
    [lim_k, inf]: no overflow to a NaN or underflow to 0 for very short or very long moves.)
    """
    n = len(p0)
    big_d = max(dist)
    if big_d == 0.0:
        return JointTrajectory(tuple(p0), tuple(p1), order, "phase", 0.0, (_ZERO4,) * n,
                               (_ZERO4,) * n, ("zero",) * n)
    moving = [k for k in range(n) if dist[k] > 0.0]
    ratio = [big_d / dist[k] for k in moving]  # >= 1, inf for a vanishing move
    vp = min(vs[k] * r for k, r in zip(moving, ratio, strict=True))
    ap = min(as_[k] * r for k, r in zip(moving, ratio, strict=True))
    jp = min(js[k] * r for k, r in zip(moving, ratio, strict=True))
    sp = min(ss[k] * r for k, r in zip(moving, ratio, strict=True))
    ts, tj, ta, tv, jm, am, vm, fj, fa, fv = cascade_scalar(big_d, vp, ap, jp, sp)
    ph = (ts, tj, ta, tv)
    t_path = _duration(ph)
    if not math.isfinite(t_path):
        raise _phase_overflow(dist, (vs, as_, js, ss))
    case = _CASE_OF[fj, fa, fv]
    sm = sp if order == 4 else math.inf
    peaks = []
    for k in range(n):
        f = dist[k] / big_d
        peaks.append((vm * f, am * f, jm * f, sm * f) if f > 0.0 else _ZERO4)
    phases = tuple(ph if dist[k] > 0.0 else _ZERO4 for k in range(n))
    cases = tuple(case if dist[k] > 0.0 else "zero" for k in range(n))
    return JointTrajectory(tuple(p0), tuple(p1), order, "phase", t_path, phases,
                           tuple(peaks), cases)
