"""Bang-bang snap with limit plateaus: the arc durations by bounded Newton, the active set
of a and j (and v) plateaus, the limit homotopy, the stretched plan of a longer duration.
"""

from __future__ import annotations

import math

import numpy as np

from .cruise import cruise4_ok
from .profile_check import integ4, plan_peaks, state_after, violations, worst_violation

_HOMOTOPY_STEPS = 8  # limits lowered from the bang-bang plan's peaks to the real ones
BB_STEPS = 8  # continuation steps (of at most 25 %) of the stretched bang-bang plan


# integrators is bang-bang with at most three switches (Feldbaum: n - 1 for real eigenvalues):
# snap +s, -s, +s, -s (or the mirror) on four arcs. The four durations that reach the target
# state (q1, v1, a1, 0) solve four polynomial equations: damped Newton from a few starts (at
# most BB_NEWTON_ITER steps each), the Jacobian exact (d x_end / d t_k = Phi(rest) f(x_k)).
# Kept where the limits hold: then it is the optimum the LP oracle approaches. A smaller snap
# magnitude s' <= smax gives longer durations (the construction's curve for given durations).
BB_NEWTON_ITER = 40


BB_STARTS = ((0.25, 0.25, 0.25, 0.25), (0.15, 0.35, 0.35, 0.15), (0.35, 0.15, 0.15, 0.35),
              (0.1, 0.4, 0.1, 0.4), (0.4, 0.1, 0.4, 0.1), (0.05, 0.45, 0.45, 0.05))


def bb_arcs(ts, st, s):
    """States after each arc of snap s, -s, s, -s from ``st``."""
    out = []
    x = st
    for k, t in enumerate(ts):
        x = integ4(t, *x, s if k % 2 == 0 else -s)
        out.append(x)
    return out


def _solve_n(m, r):
    """Gaussian elimination with partial pivoting (n x n, small); None when singular. From
    n = 6 on LAPACK (numpy) is faster than the Python loops."""
    if len(r) >= 6:
        try:
            x = np.linalg.solve(np.array(m), np.array(r))
        except np.linalg.LinAlgError:
            return None
        return x.tolist() if np.isfinite(x).all() else None
    a = [list(row) + [ri] for row, ri in zip(m, r, strict=True)]
    n = len(a)
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(a[i][c]))
        if abs(a[p][c]) < 1e-300:
            return None
        a[c], a[p] = a[p], a[c]
        for i in range(c + 1, n):
            f = a[i][c] / a[c][c]
            for k in range(c, n + 1):
                a[i][k] -= f * a[c][k]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (a[i][n] - sum(a[i][k] * x[k] for k in range(i + 1, n))) / a[i][i]
    return x


def bb_newton(st, tg, s, ts):
    """:func:`_bb_newton_raw`, None where the iteration overflows (durations growing without
    bound from a poor start)."""
    try:
        return _bb_newton_raw(st, tg, s, ts)
    except (OverflowError, ZeroDivisionError):
        return None


def _bb_newton_raw(st, tg, s, ts):
    """Arc durations reaching (q1, v1, a1, 0) from the guess ``ts``, or None."""
    goal = (tg[0], tg[1], tg[2], 0.0)

    def resid(ts):
        x = bb_arcs(ts, st, s)
        T = max(sum(ts), 1e-300)
        sc = (abs(s) * T**4, abs(s) * T**3, abs(s) * T * T, abs(s) * T)  # natural scales
        return x, [(x[-1][i] - goal[i]) / sc[i] for i in range(4)]

    ts = list(ts)
    xs, f = resid(ts)
    for _ in range(BB_NEWTON_ITER):
        err = max(abs(e) for e in f)
        if err <= 1e-15:
            return ts
        T = sum(ts)
        sc = (abs(s) * T**4, abs(s) * T**3, abs(s) * T * T, abs(s) * T)
        cols = []
        rest = 0.0
        for k in reversed(range(4)):  # d x_end / d t_k = Phi(rest after k) f(x_k, u_k)
            q, v, a, j = xs[k]
            u = s if k % 2 == 0 else -s
            cols.append((v + rest * (a + rest * (j / 2 + rest * u / 6)),
                         a + rest * (j + rest * u / 2), j + rest * u, u))
            rest += ts[k]
        cols.reverse()
        jac = [[cols[k][i] / sc[i] for k in range(4)] for i in range(4)]
        dt = _solve_n(jac, [-e for e in f])
        if dt is None:
            return None
        lam = 1.0
        for _ in range(12):  # damping: the scaled residual must shrink
            nt = [max(0.0, t + lam * d) for t, d in zip(ts, dt, strict=True)]
            if sum(nt) > 0.0:
                nxs, nf = resid(nt)
                if max(abs(e) for e in nf) < err:
                    break
            lam *= 0.5
        else:
            return None
        ts, xs, f = nt, nxs, nf
    return ts if max(abs(e) for e in f) <= 1e-13 else None


def arc_newton(st, tg, arcs, s, T_fixed=None):
    """:func:`_arc_newton_raw`, None where the iteration overflows (durations growing without
    bound from a poor start)."""
    try:
        return _arc_newton_raw(st, tg, arcs, s, T_fixed)
    except (OverflowError, ZeroDivisionError):
        return None


def _arc_newton_raw(st, tg, arcs, s, T_fixed=None):
    """Damped Newton on the durations of ``arcs`` ([u, t, events]: snap, duration, and
    (component, value) conditions on the state at the arc's end) so that the end state is
    (q1, v1, a1, 0) and every condition holds (a square system). Returns the arcs or None.
    (The hot loop of the 4th-order planner: the integration of :func:`integ4` and the
    Jacobian columns written out, the same expressions.)"""
    g = (tg[0], tg[1], tg[2], 0.0)
    n = len(arcs)
    us = [a[0] for a in arcs]
    ev = [(k, c, val) for k, a in enumerate(arcs) for c, val in a[2]]
    if len(ev) + 4 + (T_fixed is not None) != n:
        return None
    sa = abs(s)
    q0, v0, a0, j0 = st
    fixed = T_fixed is not None

    def resid(ts):
        xs = []
        q, v, a, j = q0, v0, a0, j0
        for u, t in zip(us, ts, strict=True):
            q, v, a, j = (q + t * (v + t * (a / 2 + t * (j / 6 + t * u / 24))),
                          v + t * (a + t * (j / 2 + t * u / 6)), a + t * (j + t * u / 2),
                          j + t * u)
            xs.append((q, v, a, j))
        T = max(sum(ts), 1e-300)
        sc = (sa * T ** 4, sa * T ** 3, sa * T ** 2, sa * T ** 1)
        f = [(q - g[0]) / sc[0], (v - g[1]) / sc[1], (a - g[2]) / sc[2], (j - g[3]) / sc[3]]
        f += [(xs[k][c] - val) / sc[c] for k, c, val in ev]
        if fixed:
            f.append((math.fsum(ts) - T_fixed) / T_fixed)
        return xs, f, sc

    ts = [a[1] for a in arcs]
    xs, f, sc = resid(ts)
    for _ in range(BB_NEWTON_ITER):
        err = max(map(abs, f))
        if err <= 1e-15:
            break
        # d x_K / d t_m = Phi(t_{m+1} + ... + t_K) f(x_m, u_m) for m <= K
        cum = [0.0]
        for t in ts:
            cum.append(cum[-1] + t)
        r0, r1, r2, r3 = [], [], [], []
        end = cum[n]
        for m in range(n):
            x = xs[m]
            q, v, a, u = x[1], x[2], x[3], us[m]  # (v, a, j) after arc m and its snap
            r = end - cum[m + 1]
            r0.append((q + r * (v + r * (a / 2 + r * u / 6))) / sc[0])
            r1.append((v + r * (a + r * u / 2)) / sc[1])
            r2.append((a + r * u) / sc[2])
            r3.append(u / sc[3])
        rows = [r0, r1, r2, r3]
        for k, c, _ in ev:
            row = []
            ck = cum[k + 1]
            for m in range(n):
                if m > k:
                    row.append(0.0)
                    continue
                q, v, a, u = xs[m][1], xs[m][2], xs[m][3], us[m]
                r = ck - cum[m + 1]
                if c == 1:
                    d = v + r * (a + r * u / 2)
                elif c == 2:
                    d = a + r * u
                elif c == 3:
                    d = u
                else:
                    d = q + r * (v + r * (a / 2 + r * u / 6))
                row.append(d / sc[c])
            rows.append(row)
        if fixed:
            rows.append([1.0 / T_fixed] * n)
        dt = _solve_n(rows, [-e for e in f])
        if dt is None:
            return None
        lam = 1.0
        for _ in range(12):
            nt = [max(0.0, t + lam * d) for t, d in zip(ts, dt, strict=True)]
            if sum(nt) > 0.0:
                nxs, nf, nsc = resid(nt)
                if max(map(abs, nf)) < err:
                    break
            lam *= 0.5
        else:
            return None
        ts, xs, f, sc = nt, nxs, nf, nsc
    if max(map(abs, f)) > 1e-13:
        return None
    return [[u, t, a[2]] for u, t, a in zip(us, ts, arcs, strict=True)]


def _limit_options(st, arcs, w, lims):
    """Arc structures that hold the limit ``w`` exceeds: a j plateau at the arc end, an a
    plateau where j = 0, a v touch (v = vmax, a = 0) with one more switch (three places)."""
    vmax, amax, jmax, _ = lims
    k, c, tau, sg = w
    arcs = [list(a) for a in arcs]
    if c == 3:  # j plateau at the arc end (or start) where the excess is
        at = k if tau > 0.0 else k - 1
        if at < 0:
            return []  # the start jerk itself is out: a brake case
        # the jerk tip above the limit cut off: both ramps shortened by d, a plateau of d
        j_end = integ4(arcs[at][1], *state_after(st, arcs[:at]), arcs[at][0])[3]
        d = (abs(j_end) - jmax) / abs(arcs[at][0]) if arcs[at][0] != 0.0 else 0.0
        plain = [list(a) for a in arcs]
        plain[at][2] = [*plain[at][2], (3, sg * jmax)]
        plain.insert(at + 1, [0.0, 0.0, []])
        cut = [list(a) for a in plain]
        if 0.0 < d < cut[at][1] and at + 2 < len(cut) and d < cut[at + 2][1]:
            cut[at][1] -= d
            cut[at + 2][1] -= d
            cut[at + 1][1] = d
            return [cut, plain]
        return [plain]
    u, t, evs = arcs[k]
    if c == 2:  # a plateau inside arc k, where j = 0
        return [arcs[:k] + [[u, tau, [(3, 0.0), (2, sg * amax)]], [0.0, 0.0, []],
                            [u, t - tau, evs]] + arcs[k + 1:]]
    split = arcs[:k] + [[u, tau, [(1, sg * vmax), (2, 0.0)]], [u, t - tau, evs]] + arcs[k + 1:]
    ends = [a for a in split if a[0] != 0.0]
    out = [[*split, [-ends[-1][0], 0.0, []]], [[-ends[0][0], 0.0, []], *split]]
    if u != 0.0:
        out.insert(0, split[: k + 1] + [[-u, 0.0, []]] + split[k + 1:])
    else:
        # inside a j plateau: a dip of the jerk, the touch where it is lowest, back onto the
        # plateau (measured: the LP optimum dips, once or more, where v nears vmax there)
        jp = state_after(st, arcs[:k])[3]
        sm = abs(ends[0][0])
        d = min(0.25 * jmax / sm, 0.25 * t)
        out.insert(0, arcs[:k] + [[0.0, max(tau - d, 0.0), []],
                                  [-math.copysign(sm, jp), d, [(1, sg * vmax), (2, 0.0)]],
                                  [math.copysign(sm, jp), d, [(3, jp)]],
                                  [0.0, max(t - tau - d, 0.0), evs]] + arcs[k + 1:])
    # the touch may also belong on a snap arc next to the one with the excess (measured: the
    # LP optimum touches vmax on the arc after a j plateau with the excess, or at the end of
    # the arc before one of opposite snap)
    for nb, f in ((k + 1, 0.1), (k - 1, 0.9)):
        if 0 <= nb < len(arcs) and arcs[nb][0] != 0.0:
            un, tn, evn = arcs[nb]
            out.append(arcs[:nb] + [[un, f * tn, [(1, sg * vmax), (2, 0.0)]], [-un, 0.0, []],
                                    [un, (1.0 - f) * tn, evn]] + arcs[nb + 1:])
    return out


def with_limit_arcs(st, tg, lims, s, arcs, T_fixed=None, depth=4, each=False):
    """Active set: where the bang-bang plan exceeds a limit the structures of
    :func:`_limit_options` are solved again (at most ``depth`` levels, one path from the
    largest excess); with ``each``, one path from each violated component (measured: a j
    excess that the optimum's v touch removes, and a path from the largest excess that holds
    the limits 11 % above the one from the v excess). The shortest found that holds every
    limit, or None."""
    ws = violations(st, arcs, lims)
    if not ws:
        return arcs
    best, t_best = None, math.inf
    for w in ws if each else ws[:1]:
        r = _limit_path(st, tg, lims, s, arcs, w, T_fixed, depth)
        if r is not None and (t := math.fsum(x[1] for x in r)) < t_best:
            best, t_best = r, t
    return best


def _limit_path(st, tg, lims, s, arcs, w, T_fixed, depth):
    """One path of :func:`with_limit_arcs`, its first step the options of violation ``w``."""
    best, t_best = None, math.inf
    for _ in range(depth):
        if w is None:
            return arcs if math.fsum(x[1] for x in arcs) < t_best else best
        # the options solved; the shortest one that holds the limits is kept, and the search
        # goes on from the shortest one that does not while that is shorter (a structure
        # with one more limit active is not shorter; measured: the option that holds at once
        # can be a detour, e.g. a velocity touch inside a j plateau) — bounded work
        solved = [(math.fsum(x[1] for x in a), a) for a in (
            arc_newton(st, tg, o, s, T_fixed) for o in _limit_options(st, arcs, w, lims))
            if a is not None]
        solved.sort(key=lambda x: x[0])
        seen = {}  # the violations found, by option (each option's scan done once)
        for t, a in solved:
            if t < t_best:
                seen[id(a)] = wa = worst_violation(st, a, lims)
                if wa is None:
                    best, t_best = a, t
                    break
        shorter = [a for t, a in solved if t < t_best and a is not best]
        if not shorter or (best is not None and T_fixed is not None):
            return best  # (with T fixed every option has that duration)
        arcs = shorter[0]
        w = seen[id(arcs)] if id(arcs) in seen else worst_violation(st, arcs, lims)
    if w is None and math.fsum(x[1] for x in arcs) < t_best:
        return arcs
    return best


def bb_solve(st, tg, lims, s, T0, starts=BB_STARTS):
    """The 4-arc bang-bang durations with snap s, -s, s, -s (Newton from the ``starts``
    scaled by ``T0``): the first Newton finds, or None."""
    for g in ([T0 * c for c in f] for f in starts):  # the first found (measured: shortest)
        ts = bb_newton(st, tg, s, g)
        if ts is not None:
            return ts
    return None


def bb_plan(st, tg, lims, ts, s, homotopy=True):
    """(duration, segs) of the bang-bang plan ``ts`` with the limit plateaus it needs, or
    None."""
    arcs = [[s if k % 2 == 0 else -s, t, []] for k, t in enumerate(ts)]
    r = with_limit_arcs(st, tg, lims, s, arcs, each=homotopy)
    if r is None and homotopy:
        r = _limit_homotopy(st, tg, lims, s, arcs)
    return bb_result(st, tg, lims, r)


def _drop_options(arcs):
    """The structure without one of its plateaus (shortest first): an a plateau merged back
    into the arc it split, a j plateau and its condition removed."""
    out = []
    for i, (u, t, _) in enumerate(arcs):
        if u != 0.0 or i == 0:
            continue
        pu, pt, pev = arcs[i - 1]
        conds = dict(pev)
        if conds.get(3) == 0.0 and 2 in conds and i + 1 < len(arcs) and arcs[i + 1][0] == pu:
            nu, nt, nev = arcs[i + 1]
            new = [*arcs[: i - 1], [pu, pt + nt, nev], *arcs[i + 2:]]
        elif conds.get(3, 0.0) != 0.0:
            new = [*arcs[: i - 1], [pu, pt, [e for e in pev if e[0] != 3]], *arcs[i + 1:]]
        else:
            continue
        out.append((t, [list(a) for a in new]))
    return [a for _, a in sorted(out, key=lambda x: x[0])]


def _limit_homotopy(st, tg, lims, s, arcs, steps=_HOMOTOPY_STEPS):
    """Where the bang-bang plan exceeds a limit by far, the active set from it does not
    converge: the limits are lowered from the plan's own peaks to the real ones in ``steps``
    geometric steps, the structure solved again at each (its plateau values moved along)."""
    peaks = plan_peaks(st, arcs)
    if all(p <= lim for p, lim in zip(peaks, lims[:3], strict=False)):
        return None
    for k in range(1, steps + 1):
        f = k / steps
        lk = tuple(lim if p <= lim else p ** (1.0 - f) * lim**f
                   for p, lim in zip(peaks, lims[:3], strict=False)) + (lims[3],)
        moved = [[u, t, [(c, math.copysign(lk[c - 1], val) if val != 0.0 else 0.0)
                         for c, val in ev]] for u, t, ev in arcs]
        solved = arc_newton(st, tg, moved, s)
        for fewer in [] if solved is not None else _drop_options(moved):
            solved = arc_newton(st, tg, fewer, s)  # a plateau that has run out, removed
            if solved is not None:
                break
        if solved is None:
            return None
        arcs = with_limit_arcs(st, tg, lk, s, solved)
        if arcs is None:
            return None
    return arcs


def bb_result(st, tg, lims, arcs):
    """(duration, segs, arcs) of solved arcs that reach the target within the limits."""
    if arcs is None:
        return None
    segs = [(t, u) for u, t, _ in arcs if t > 0.0]
    if not cruise4_ok(st, tg, lims, segs):
        return None
    return math.fsum(t for t, _ in segs), segs, arcs


def bb_longer(st, tg, lims, s, arcs, T):
    """The bang-bang plan ``arcs`` stretched to the duration ``T`` by one more arc (of the
    opposite snap, appended or prepended; the limit plateaus kept and added as needed):
    (duration, segs, arcs) or None. ``arcs`` may already have it (continuation)."""
    tries = [arcs]
    if len(arcs) - sum(len(a[2]) for a in arcs) == 4:  # not extended yet
        tries = [[*arcs, [-arcs[-1][0], 0.0, []]], [[-arcs[0][0], 0.0, []], *arcs]]
    for a in tries:
        a = arc_newton(st, tg, a, s, T)
        if a is None:
            continue
        r = bb_result(st, tg, lims, with_limit_arcs(st, tg, lims, s, a, T))
        if r is not None and abs(r[0] - T) <= 1e-12 * max(1.0, T):
            return r
    return None
