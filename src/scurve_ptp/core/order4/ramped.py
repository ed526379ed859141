"""Constructions over the 3rd-order solver one order up: the ramped 3rd order (every jerk
jump of a 3rd-order profile a full-snap ramp, re-targeted by a bounded fixed point) and the
3rd-order optimum's structure ramped (its jerk plateaus reached by full-snap ramps).
"""

from __future__ import annotations

import math

from ...errors import InvalidInputError
from ..order3 import Axis3, integ3
from .bangbang import arc_newton, bb_result, with_limit_arcs
from .profile_check import r4_check

R4_GRID = 12
_R4_FIXED_POINT_ITER = 6


# no ramped 3rd-order structure where bang-bang is within T3 + max(3 jmax/smax, 2 % T3)
RAMPED_SKIP = (3.0, 0.02)


_RAMPED_PHASES = 4  # phase lists up to this long also tried with one phase unreached


def _r4_segments(jerks3, durs3, h0, he, smax):
    """4th-order (duration, snap) list for the x3 = [hold h0] + P3 + [hold he] jerk sequence.
    Returns None when two ramps overlap."""
    seq = (
        [(h0, 0.0)]
        + [(d, jk) for d, jk in zip(durs3, jerks3, strict=False) if d > 0.0]
        + [(he, 0.0)]
    )
    # merge equal consecutive jerks
    m = []
    for d, jk in seq:
        if m and m[-1][1] == jk:
            m[-1] = (m[-1][0] + d, jk)
        else:
            m.append((d, jk))
    times = [0.0]
    for d, _ in m:
        times.append(times[-1] + d)
    jumps = []  # (time, dJ)
    prev = 0.0
    for i, (_d, jk) in enumerate(m):
        if jk != prev:
            jumps.append((times[i], jk - prev))
        prev = jk
    if prev != 0.0:
        jumps.append((times[-1], -prev))
    out = []
    t = 0.0
    for tk, dj in jumps:
        dl = abs(dj) / smax
        a, b = tk - dl / 2, tk + dl / 2
        if a < t - 1e-12 * max(1.0, tk):
            return None
        a = max(a, t)
        if a > t:
            out.append((a - t, 0.0))
        out.append((b - a, math.copysign(smax, dj)))
        t = b
    T = times[-1]
    if t < T:
        out.append((T - t, 0.0))
    return out


# centred on the jump. A centred ramp leaves the acceleration after it unchanged and only
# shifts the velocity by dJ*delta^2/24 (delta = |dJ|/smax); the small velocity / position
# shifts are removed by re-planning the 3rd-order part towards a corrected target (a fixed
# number of fixed-point steps). The first and last jumps are centred by holding the boundary
# acceleration for delta/2 before / after the 3rd-order part.
def r4_attempt(st, tg, lims, jp):
    """Time-optimal ramped plan (start jerk 0) under the 3rd-order jerk limit ``jp``:
    ``(duration, [(d, snap), ...])`` or None."""
    q0, v0, a0, _ = st
    q1, v1, a1 = tg
    vmax, amax, jmax, smax = lims
    d0 = de = jp / smax
    dv = dq = 0.0
    vlim3 = vmax
    for _ in range(_R4_FIXED_POINT_ITER):
        h0, he = d0 / 2, de / 2
        qs, vs, as_ = integ3(h0, q0, v0, a0, 0.0)
        v1s = v1 - a1 * he - dv
        q1s = q1 - (v1 - a1 * he) * he - a1 * he * he / 2 - dq
        if abs(v1s) > vlim3:
            return None
        try:
            ax = Axis3(qs, vs, as_, q1s, v1s, a1, vlim3, amax, jp)
        except InvalidInputError:
            return None
        if ax.brake:
            return None
        c = ax.block._profiles[ax.block.t_min]
        durs, jerks = list(c.t), list(c.j)
        js = [jk for d, jk in zip(durs, jerks, strict=True) if d > 0.0]
        if not js:
            return None
        nd0 = abs(js[0]) / smax
        nde = abs(js[-1]) / smax
        if nd0 != d0 or nde != de:
            d0, de = nd0, nde
            continue
        segs = _r4_segments(jerks, durs, h0, he, smax)
        if segs is None:
            return None
        end = r4_check(q0, v0, a0, 0.0, segs, vmax, amax, jmax, smax)
        if end is None:
            # a velocity overshoot at a ramp next to a cruise: plan with a lower 3rd-order
            # velocity limit once
            if vlim3 == vmax:
                vlim3 = vmax * (1.0 - 1e-3) - jp**3 / (24.0 * smax * smax)
                if vlim3 <= 0.0:
                    return None
                continue
            return None
        eq, ev, ea = end[0] - q1, end[1] - v1, end[2] - a1
        scale = max(1.0, abs(q1), abs(q0))
        if (
            abs(eq) <= 1e-11 * scale
            and abs(ev) <= 1e-12 * max(1.0, vmax)
            and abs(ea) <= 1e-12 * max(1.0, amax)
        ):
            return math.fsum(d for d, _ in segs), segs
        dv += ev
        dq += eq
    return None


def _phases3(durs3, jerks3, v0, a0, lims):
    """The 3rd-order jerk sequence as phases [duration, jerk, conditions on its plateau]:
    equal jerks merged; a zero-jerk phase at +-amax holds a, one at +-vmax also v (a = 0)."""
    vmax, amax = lims[0], lims[1]
    phases = []
    v, a = v0, a0
    for d, jk in zip(durs3, jerks3, strict=True):
        if d > 0.0:
            if phases and phases[-1][1] == jk:
                phases[-1][0] += d
            else:
                phases.append([d, jk, [(3, jk)]])
            if jk == 0.0 and len(phases[-1][2]) == 1:
                if abs(a) >= amax * (1 - 1e-9):
                    phases[-1][2].append((2, math.copysign(amax, a)))
                elif abs(v) >= vmax * (1 - 1e-9):
                    phases[-1][2] += [(2, 0.0), (1, math.copysign(vmax, v))]
            v, a = v + d * (a + 0.5 * d * jk), a + d * jk
    return phases


def _ramped_variants(phases, smax, j0):
    """Phase lists to try one order up: as they are, and with the zero-jerk a plateaus
    dropped (the active set adds them back where a is exceeded); each also with the phases
    shorter than the ramp to their jerk left unreached (a free snap arc towards it, no
    plateau) and an unreached first or last phase left out, and with one more phase
    unreached."""
    out = [phases]
    merged = []
    for ph in phases:
        if ph[1] == 0.0 and len(ph[2]) == 2:
            continue  # an a plateau
        if merged and merged[-1][1] == ph[1]:
            merged[-1] = [merged[-1][0] + ph[0], ph[1], merged[-1][2]]
        else:
            merged.append(list(ph))
    if len(merged) < len(phases):
        out.append(merged)
    for base in list(out):
        prev, short = j0, []
        for d, jk, _ in base:
            short.append(d < abs(jk - prev) / smax)
            prev = jk
        if any(short):
            out.append([[d, jk, None if sh else ev]
                        for (d, jk, ev), sh in zip(base, short, strict=True)])
    # an unreached first or last phase left out (the lead or trail arc takes its place:
    # measured, the 3rd order's short first jerk step the optimum does not take)
    for base in list(out):
        for cut in ((base[1:],) if base[0][2] is None else ()) + (
                (base[:-1],) if base[-1][2] is None else ()):
            if cut:
                out.append(cut)
    # one more phase unreached (measured: a phase longer than its ramp whose plateau the
    # optimum does not reach); at most _RAMPED_PHASES phases
    for base in list(out):
        if len(base) <= _RAMPED_PHASES:
            for i, (_, jk, ev) in enumerate(base):
                if ev is not None and jk != 0.0:
                    var = [list(ph) for ph in base]
                    var[i][2] = None
                    out.append(var)
    uniq = []  # (each variant solved once)
    for x in out:
        if x not in uniq:
            uniq.append(x)
    return uniq


def _ramped_arcs(st, smax, phases, extra):
    """The arc structure of 3rd-order phases one order up (unsolved): a phase with
    conditions is reached by a full-snap ramp (the conditions at its end) then held (a
    plateau, its guess the phase minus half of both ramps); one without (None) is a free
    snap arc towards its jerk; then a last ramp to j = 0. ``extra``: "lead" / "trail" adds an
    arc of the opposite snap before the first / after the last arc (the freedom a structure
    with fewer conditions than durations needs)."""
    arcs = []
    prev = st[3]
    for k, (d, jk, ev) in enumerate(phases):
        dl = abs(jk - prev) / smax
        u = math.copysign(smax, jk - prev)
        nxt = phases[k + 1][1] if k + 1 < len(phases) else 0.0
        if ev is None:
            arcs.append([u, min(d, dl) if d > 0.0 else dl, []])
            prev = prev + u * arcs[-1][1]
            continue
        if dl > 0.0:
            arcs.append([u, dl, list(ev)])
        elif ev[1:]:
            return None  # conditions with no ramp to carry them
        arcs.append([0.0, max(d - 0.5 * (dl + abs(nxt - jk) / smax), 0.1 * d), []])
        prev = jk
    if prev != 0.0:
        arcs.append([-math.copysign(smax, prev), abs(prev) / smax, []])
    joined = []
    for x in arcs:  # a free arc and the next of the same snap are one arc
        if joined and x[0] != 0.0 and joined[-1][0] == x[0] and not joined[-1][2]:
            joined[-1] = [x[0], joined[-1][1] + x[1], x[2]]
        else:
            joined.append(x)
    arcs = joined
    span = math.fsum(d for d, _, _ in phases)
    ramps = [x for x in arcs if x[0] != 0.0]
    if not ramps:
        return None
    if extra == "lead":
        arcs.insert(0, [-ramps[0][0], 0.01 * span, []])
    elif extra == "trail":
        arcs.append([-ramps[-1][0], 0.01 * span, []])
    return arcs


def ramped_solve(st, tg, lims, durs3, jerks3):
    """Where the bang-bang plan does not converge to a structure holding the limits: the
    structure of the 3rd-order optimum ramped one order up (:func:`_ramped_variants`,
    :func:`_ramped_arcs`), squared with a lead or trail arc where it has more conditions than
    durations, solved by Newton and the active set. Measured: in jerk-dominated moves the LP
    optimum has such a structure (a free snap arc first, then the jerk plateaus of the
    3rd-order profile), which the bang-bang plan's homotopy does not reach. The shortest
    (duration, segs, arcs) that holds the limits, or None."""
    smax = lims[3]
    best = None
    for phases in _ramped_variants(_phases3(durs3, jerks3, st[1], st[2], lims), smax, st[3]):
        for extra in (None, "lead", "trail"):
            arcs = _ramped_arcs(st, smax, phases, extra)
            if arcs is None or len(arcs) != 4 + sum(len(x[2]) for x in arcs):
                continue  # not square
            solved = arc_newton(st, tg, arcs, smax)
            if solved is None:
                continue
            r = bb_result(st, tg, lims, with_limit_arcs(st, tg, lims, smax, solved))
            if r is not None and (best is None or r[0] < best[0]):
                best = r
    return best
