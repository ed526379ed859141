"""Closed-form phase times of the rest-to-rest S-curve (Wu & Zhang 2023, §2.2, errata corrected).

The four-step nested saturation: T_s (snap), then T_j (constant jerk), then T_a (constant
acceleration), then T_v (cruise). Every step is a closed form — the cubic of eq. (15) by
Cardano (eq. 16) — with no iteration and no root finder.

Two implementations of the same formulas: :func:`cascade_scalar` branches like the paper's
flowchart (Figure 5) and serves one joint fast; :func:`cascade_array` is its branch-free numpy
twin for the batch path. ``tests/test_cascade.py`` checks that they agree to 1e-12 in every
case. The 3rd-order (7-segment) profile is the limit ``s → ∞`` of the same cascade:
T_s = 0 and the remaining steps reduce to the classic jerk-limited formulas.

Derivations (see ``docs/errata.md``):

* step 1, T_j = T_a = T_v = 0: d = 8 s T_s^4, v = 2 s T_s^3, a = s T_s^2, j = s T_s.
* step 2, T_s = j/s, T_a = T_v = 0:
  d = 2 j (T_s + T_j)(2 T_s + T_j)^2 (eq. 15), i.e. with T_j = x - 5 T_s / 3 the depressed cubic
  x^3 - (T_s^2/3) x - (2 T_s^3/27 + d/(2j)) = 0 with one real root
  x = c + T_s^2 / (9 c),  c = cbrt(T_s^3/27 + d/(4j) + sqrt(d T_s^3/(54 j) + d^2/(16 j^2)))
  (the second Cardano term is written as T_s^2/(9c), their product being -p/3, which avoids
  the cancellation of the printed difference form);
  v = j (2 T_s^2 + 3 T_s T_j + T_j^2) gives T_j^v = sqrt(T_s^2/4 + v/j) - 3 T_s/2, written as
  (v/j - 2 T_s^2) / (sqrt(T_s^2/4 + v/j) + 3 T_s/2) to avoid cancellation;
  a = j (T_s + T_j) gives T_j^a = a/j - T_s.
* step 3, A = 2 T_s + T_j: d = a (A + T_a)(2A + T_a) gives
  T_a^d = -3A/2 + sqrt(A^2/4 + d/a) = (d/a - 2 A^2) / (sqrt(A^2/4 + d/a) + 3A/2);
  v = a (A + T_a) gives T_a^v = v/a - A.
* step 4: T_v = d/v - (4 T_s + 2 T_j + T_a).

Ties are resolved towards the later step (a limit that is reached exactly goes on to the
next step, whose time then comes out zero), and every phase time is clamped at zero against
round-off only (never against a genuine negative value: the cascade cannot produce one).
"""

from __future__ import annotations

import math

import numpy as np

Result = tuple[float, float, float, float, float, float, float, bool, bool, bool]


def cascade_scalar(d: float, v: float, a: float, j: float, s: float) -> Result:
    """Phase times and reached peaks of a rest-to-rest S-curve over a distance ``d``.

    Args:
        d: Distance |q1 - q0| ≥ 0 [u].
        v: Velocity limit > 0 [u/s].
        a: Acceleration limit > 0 [u/s²].
        j: Jerk limit > 0 [u/s³].
        s: Snap limit > 0 [u/s⁴], or ``inf`` for the 3rd-order (7-segment) profile.

    Returns:
        ``(Ts, Tj, Ta, Tv, jm, am, vm, jerk, acc, vel)``: the four phase times [s], the
        reached peak jerk, acceleration and velocity, and whether the jerk, acceleration and
        velocity limits are reached. For ``d = 0`` everything is zero / False.
    """
    if not d > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False, False, False
    sqrt, cbrt = math.sqrt, math.cbrt
    # Step 1: T_s (eqs. 7-14).
    tsj = j / s
    tsa = sqrt(a / s)
    tsv = cbrt(v / (2.0 * s))
    tsd = sqrt(sqrt(d / (8.0 * s)))
    jerk = acc = vel = False
    tj = 0.0
    if tsj <= min(tsa, tsv, tsd):
        # Step 2: jerk saturates; T_j (eqs. 15-21).
        jerk = True
        ts, jm = tsj, j
        dd = d / (2.0 * j)
        ts3 = ts * ts * ts
        c = cbrt(ts3 / 27.0 + 0.5 * dd + sqrt(dd * ts3 / 27.0 + 0.25 * dd * dd))
        tjd = c + (ts * ts / (9.0 * c) if c > 0.0 else 0.0) - 5.0 * ts / 3.0
        tjv = (v / j - 2.0 * ts * ts) / (sqrt(0.25 * ts * ts + v / j) + 1.5 * ts)
        tja = a / j - ts
        if tja <= min(tjd, tjv):
            acc, tj = True, max(tja, 0.0)
        elif tjv <= tjd:
            vel, tj = True, max(tjv, 0.0)
        else:
            tj = max(tjd, 0.0)
        am = a if acc else jm * (ts + tj)
    elif tsa <= min(tsv, tsd):
        acc, ts = True, tsa
        jm, am = s * ts, a
    else:
        vel = tsv <= tsd
        ts = tsv if vel else tsd
        jm = s * ts
        am = jm * ts
    # Step 3: T_a (eqs. 22-26, eqs. 22 and 23 corrected).
    big_a = 2.0 * ts + tj
    ta = 0.0
    if acc:
        tad = (d / a - 2.0 * big_a * big_a) / (sqrt(0.25 * big_a * big_a + d / a) + 1.5 * big_a)
        tav = v / a - big_a
        if tav <= tad:
            vel, ta = True, max(tav, 0.0)
        else:
            ta = max(tad, 0.0)
    # Step 4: T_v (eq. 27, sign corrected).
    if vel:
        return ts, tj, ta, max(d / v - (4.0 * ts + 2.0 * tj + ta), 0.0), jm, am, v, jerk, acc, vel
    return ts, tj, ta, 0.0, jm, am, am * (big_a + ta), jerk, acc, vel


def cascade_array(d: np.ndarray, v: np.ndarray, a: np.ndarray, j: np.ndarray,
                  s: np.ndarray) -> tuple[np.ndarray, ...]:
    """Branch-free numpy twin of :func:`cascade_scalar` over broadcastable arrays."""
    sqrt, cbrt, mn, mx, where = np.sqrt, np.cbrt, np.minimum, np.maximum, np.where
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        tsj = j / s
        tsa = sqrt(a / s)
        tsv = cbrt(v / (2.0 * s))
        tsd = sqrt(sqrt(d / (8.0 * s)))
        ts = mn(mn(tsj, tsa), mn(tsv, tsd))
        jerk = tsj <= mn(mn(tsa, tsv), tsd)
        acc0 = tsa <= mn(tsv, tsd)
        vel0 = tsv <= tsd
        jm = where(jerk, j, s * ts)  # s*ts is inf*0 only where jerk holds; not taken there

        dd = d / (2.0 * j)
        ts3 = ts * ts * ts
        c = cbrt(ts3 / 27.0 + 0.5 * dd + sqrt(dd * ts3 / 27.0 + 0.25 * dd * dd))
        tjd = c + where(c > 0.0, ts * ts / (9.0 * c), 0.0) - 5.0 * ts / 3.0
        tjv = (v / j - 2.0 * ts * ts) / (sqrt(0.25 * ts * ts + v / j) + 1.5 * ts)
        tja = a / j - ts
        acc1 = tja <= mn(tjd, tjv)
        vel1 = ~acc1 & (tjv <= tjd)
        tj = where(jerk, mx(where(acc1, tja, where(vel1, tjv, tjd)), 0.0), 0.0)
        acc = where(jerk, acc1, acc0)
        am = where(acc, a, jm * (ts + tj))

        big_a = 2.0 * ts + tj
        tad = (d / a - 2.0 * big_a * big_a) / (sqrt(0.25 * big_a * big_a + d / a) + 1.5 * big_a)
        tav = v / a - big_a
        vel2 = tav <= tad
        ta = where(acc, mx(where(vel2, tav, tad), 0.0), 0.0)
        vel = where(acc, vel2, where(jerk, vel1, ~acc0 & vel0))
        vm = where(vel, v, am * (big_a + ta))
        tv = where(vel, mx(d / v - (4.0 * ts + 2.0 * tj + ta), 0.0), 0.0)
    moving = d > 0.0
    z = np.zeros_like(ts)
    return (
        where(moving, ts, z), where(moving, tj, z), where(moving, ta, z), where(moving, tv, z),
        where(moving, jm, z), where(moving, am, z), where(moving, vm, z),
        jerk & moving, acc & moving, vel & moving,
    )


def _regime_constants(v: float, a: float, j: float, s: float) -> tuple[float, ...]:
    """What the cascade of :func:`cascade_scalar` gives for fixed limits as d grows.

    For fixed limits the cascade's decisions depend on d only through three thresholds
    ``d0 <= d1 <= d2``: below d0 only the snap saturates (T_s = (d/8s)^(1/4)); in
    [d0, d1) the jerk phase is distance-limited (T_j by Cardano); in [d1, d2) the
    acceleration phase (T_a by its quadratic); from d2 on the velocity limit is reached and
    only T_v = d/v - K grows. (T_s^d, T_j^d and T_a^d increase with d.) Returns
    ``(ts, tj, ta, A, jm, am, d0, d1, d2, K, jerk, acc)`` of the large-d branch, with the
    same formulas and tie rules as :func:`cascade_scalar`.
    """
    sqrt, cbrt = math.sqrt, math.cbrt
    tsj, tsa, tsv = j / s, sqrt(a / s), cbrt(v / (2.0 * s))
    jerk = acc = False
    tj = ta = 0.0
    if tsj <= min(tsa, tsv):
        jerk, ts, jm = True, tsj, j
        tja = a / j - ts
        tjv = (v / j - 2.0 * ts * ts) / (sqrt(0.25 * ts * ts + v / j) + 1.5 * ts)
        if tja <= tjv:
            acc, tj = True, max(tja, 0.0)
        else:
            tj = max(tjv, 0.0)
        am = a if acc else jm * (ts + tj)
    elif tsa <= tsv:
        acc, ts = True, tsa
        jm, am = s * ts, a
    else:
        ts = tsv
        jm = s * ts
        am = jm * ts
    big_a = 2.0 * ts + tj
    if acc:
        ta = max(v / a - big_a, 0.0)
    d0 = 8.0 * s * ts**4 if ts > 0.0 else 0.0
    d1 = 2.0 * j * (ts + tj) * (2.0 * ts + tj) ** 2 if jerk else d0
    d2 = a * (big_a + ta) * (2.0 * big_a + ta) if acc else d1
    return (ts, tj, ta, big_a, jm, am, d0, d1, d2, 4.0 * ts + 2.0 * tj + ta, float(jerk),
            float(acc))


CHUNK = 8192
"""Moves per block in the batch kernels: the temporaries stay small (cache-resident and
recycled by the allocator instead of fresh pages); measured best of 1024..1e5 here."""


def cascade_rows(d: np.ndarray, v: np.ndarray, a: np.ndarray, j: np.ndarray,
                 s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cascade for many distances per joint with limits shared by all moves.

    The batch path: ``d`` has shape (n, N) (joint k's N distances in row k), the limits
    shape (n,). Per joint the cascade reduces to three distance thresholds
    (:func:`_regime_constants`), so each element evaluates only the closed form of its own
    regime: the same formulas as :func:`cascade_scalar`, to which it agrees to 1e-12
    (``tests/test_cascade.py``). Vectorised over the moves (in blocks of :data:`CHUNK`);
    the Python loops run over joints and blocks, never over moves.

    Returns:
        ``(phases, peaks, flags)``: planes of shape (4, n, N) ``Ts, Tj, Ta, Tv`` [s] and
        ``vm, am, jm, sm`` (sm = s where d > 0, else 0), and (3, n, N) whether the jerk,
        acceleration and velocity limits are reached.
    """
    n, m = d.shape
    phases = np.empty((4, n, m))
    peaks = np.empty((4, n, m))
    flags = np.empty((3, n, m), dtype=bool)
    consts = regime_table(v, a, j, s)
    for c0 in range(0, m, CHUNK):
        sl = slice(c0, c0 + CHUNK)
        cascade_rows_into(d[:, sl], consts, phases[:, :, sl], peaks[:, :, sl], flags[:, :, sl])
    return phases, peaks, flags


def regime_table(v: np.ndarray, a: np.ndarray, j: np.ndarray,
                 s: np.ndarray) -> list[tuple[float, ...]]:
    """Per joint ``(v, a, j, s, *_regime_constants(v, a, j, s))`` as Python floats."""
    out = []
    for vk, ak, jk, sk in zip(np.asarray(v, dtype=float).tolist(),
                              np.asarray(a, dtype=float).tolist(),
                              np.asarray(j, dtype=float).tolist(),
                              np.asarray(s, dtype=float).tolist(), strict=True):
        out.append((vk, ak, jk, sk, *_regime_constants(vk, ak, jk, sk)))
    return out


def cascade_rows_into(d: np.ndarray, consts: list[tuple[float, ...]], phases: np.ndarray,
                      peaks: np.ndarray, flags: np.ndarray) -> None:
    """Kernel of :func:`cascade_rows` for one block: fill the given (k, n, C) planes."""
    sqrt, cbrt = np.sqrt, np.cbrt
    for k, cst in enumerate(consts):
        vk, ak, jk, sk, ts, tj, ta, big_a, jm, am, d0, d1, d2, kk, jerk_b, acc_b = cst
        x = d[k]
        o_ts, o_tj, o_ta, o_tv = phases[:, k]
        o_vm, o_am, o_jm, o_sm = peaks[:, k]
        # the large-d (velocity-limited) regime everywhere, then the shorter moves
        o_ts.fill(ts)
        o_tj.fill(tj)
        o_ta.fill(ta)
        np.multiply(x, 1.0 / vk, out=o_tv)
        o_tv -= kk
        np.maximum(o_tv, 0.0, out=o_tv)
        o_vm.fill(vk)
        o_am.fill(am)
        o_jm.fill(jm)
        o_sm.fill(sk)
        f0, f1, f2 = flags[0, k], flags[1, k], flags[2, k]
        np.greater_equal(x, d0, out=f0)
        np.greater_equal(x, d1, out=f1)
        np.greater_equal(x, d2, out=f2)
        # Shorter moves by integer index sets (random boolean masks are ~10x slower in numpy).
        # d < d0: only the snap saturates, T_s from d = 8 s T_s^4.
        idx = np.flatnonzero(~f0)
        if idx.size:
            t_s = sqrt(sqrt(x[idx] * (0.125 / sk)))
            o_ts[idx] = t_s
            for o in (o_tj, o_ta, o_tv):
                o[idx] = 0.0
            j_m = sk * t_s
            a_m = j_m * t_s
            o_jm[idx] = j_m
            o_am[idx] = a_m
            o_vm[idx] = 2.0 * a_m * t_s
        # d0 <= d < d1: distance-limited jerk phase, T_j by Cardano (eq. 16).
        idx = np.flatnonzero(f0 & ~f1)
        if idx.size:
            dd = x[idx] * (0.5 / jk)
            ts3 = ts * ts * ts / 27.0
            c = cbrt(ts3 + 0.5 * dd + sqrt(dd * (ts3 + 0.25 * dd)))
            corr = np.divide(ts * ts / 9.0, c, out=np.zeros_like(c), where=c > 0.0)
            t_j = np.maximum(c + corr - (5.0 / 3.0) * ts, 0.0)
            o_tj[idx] = t_j
            o_ta[idx] = 0.0
            o_tv[idx] = 0.0
            a_m = jm * (ts + t_j)
            o_am[idx] = a_m
            o_vm[idx] = a_m * (2.0 * ts + t_j)
        # d1 <= d < d2: distance-limited acceleration phase, T_a by eq. 23 (corrected).
        idx = np.flatnonzero(f1 & ~f2)
        if idx.size:
            da = x[idx] * (1.0 / ak)
            t_a = np.maximum((da - 2.0 * big_a * big_a)
                             / (sqrt(0.25 * big_a * big_a + da) + 1.5 * big_a), 0.0)
            o_ta[idx] = t_a
            o_tv[idx] = 0.0
            o_vm[idx] = am * (big_a + t_a)
        if not jerk_b:
            f0.fill(False)
        if not acc_b:
            f1.fill(False)
        zero = np.flatnonzero(x <= 0.0)
        if zero.size:
            phases[:, k, zero] = 0.0
            peaks[:, k, zero] = 0.0
            flags[:, k, zero] = False


def consistent(d: float, vm: float, T: float) -> bool:
    """Whether a rest-to-rest profile of length ``d``, peak velocity ``vm`` and duration
    ``T`` describes its move: for every S-curve of this family ``d <= vm T <= 2 d`` (the
    velocity is unimodal and symmetric about T/2 with peak vm; measured on 200,000 random
    moves over 24 decades: 1 ... 2.000000000000003). A ratio far outside, beyond [0.5, 4], is
    the closed form losing double precision at extreme limits (7e100 s for a 0.3 move); the
    margin lets through the small losses of very short moves (2.002 at 1e-160 with unit
    limits). Moves shorter than 1e-290 are not judged (their peaks are subnormal or 0:
    rounding noise, planned as before)."""
    if d < 1e-290:
        return True
    x = vm * T
    return 0.5 * d <= x <= 4.0 * d
