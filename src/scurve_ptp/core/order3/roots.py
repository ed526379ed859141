"""Real roots of quadratics and quartics (Ferrari, companion matrix, a bounded polish)
and the bracketed scalar searches (bisection, Illinois) of the 3rd-order solver: every one
with a fixed iteration cap (:data:`NEWTON_MAX_ITER`, :data:`BISECT_MAX_ITER`).
"""

from __future__ import annotations

import math

import numpy as np

EPS = 2.220446049250313e-16
NEWTON_MAX_ITER = 4  # polishing steps on a polynomial root (fixed bound)
BISECT_MAX_ITER = 200  # bracketed searches: hard bound on iterations


def real_roots(coeffs, scale, lo=None):
    """Real roots of the polynomial ``coeffs`` (highest degree first).

    Companion-matrix eigenvalues (LAPACK, bounded), nearly-real roots kept (imag part small
    against ``scale``), then at most NEWTON_MAX_ITER Newton steps each, a step only kept if it
    reduces |p|. ``lo``: roots below it (before polishing) are dropped (a caller that needs
    a root >= 0 passes a small negative margin: a polish moves a root by far less).
    """
    if len(coeffs) == 5:
        # the quartics of step 1: the same as the general path below, without the list
        c0, c1, c2, c3, c4 = c = (float(coeffs[0]), float(coeffs[1]), float(coeffs[2]),
                                  float(coeffs[3]), float(coeffs[4]))
        e4, e1, e2, e3, e0 = abs(c0), abs(c1), abs(c2), abs(c3), abs(c4)
        mag = max(e4, e1, e2, e3, e0)
        if mag == 0.0 or not math.isfinite(mag):
            return []
        if e4 <= 1e-14 * mag:
            c = list(c)
        else:
            return _quartic_polished(c, scale, lo)
    elif len(coeffs) == 3:
        # the quadratics of step 1 (ACC0_ACC1): the general path below, written out
        a, b, cc = float(coeffs[0]), float(coeffs[1]), float(coeffs[2])
        mag = max(abs(a), abs(b), abs(cc))
        if mag == 0.0 or not math.isfinite(mag):
            return []
        if abs(a) > 1e-14 * mag:
            return _quadratic_polished(a, b, cc, lo)
        c = [a, b, cc]
    else:
        c = list(map(float, coeffs))
    # strip (numerically) vanishing leading coefficients
    mag = max(map(abs, c)) if c else 0.0
    if mag == 0.0 or not math.isfinite(mag):
        return []
    while len(c) > 1 and abs(c[0]) <= 1e-14 * mag:
        c.pop(0)
    n = len(c) - 1
    if n < 1:
        return []
    if n == 4:
        return _quartic_polished(c, scale, lo)
    if n == 2:
        return _quadratic_polished(c[0], c[1], c[2], lo)
    if n == 1:
        r = [-c[1] / c[0]]
    else:
        r = _eig_roots(c, scale)
    out = []
    dc = [c[i] * (n - i) for i in range(n)]
    for x in r:
        if lo is not None and x < lo:
            continue
        px = horner(c, x)
        for _ in range(NEWTON_MAX_ITER):
            d = horner(dc, x)
            if d == 0.0 or px == 0.0:
                break
            xn = x - px / d
            pn = horner(c, xn)
            if abs(pn) < abs(px):
                x, px = xn, pn
            else:
                break
        out.append(x)
    return out


def _quadratic_polished(a, b, cc, lo):
    """The real roots of a x^2 + b x + cc (a not vanishing) for :func:`real_roots`,
    polished by Newton as there."""
    disc = b * b - 4 * a * cc
    if disc < 0:
        if disc > -1e-12 * (b * b + abs(4 * a * cc)):
            disc = 0.0
        else:
            return []
    qq = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    r = (qq / a, cc / qq) if qq != 0.0 else (0.0,)
    out = []
    a2 = a * 2
    for x in r:
        if lo is not None and x < lo:
            continue
        px = (a * x + b) * x + cc
        for _ in range(NEWTON_MAX_ITER):
            d = a2 * x + b
            if d == 0.0 or px == 0.0:
                break
            xn = x - px / d
            pn = (a * xn + b) * xn + cc
            if abs(pn) < abs(px):
                x, px = xn, pn
            else:
                break
        out.append(x)
    return out


def _quartic_polished(c, scale, lo):
    """The real roots of the quartic ``c`` (5 floats, leading one not vanishing) for
    :func:`real_roots`: Ferrari's (eigenvalues where it is not trusted or a residual is
    too large), polished."""
    c0, c1, c2, c3, c4 = c
    d0, d1, d2 = 4.0 * c0, 3.0 * c1, 2.0 * c2
    e4, e1, e2, e3, e0 = abs(c0), abs(c1), abs(c2), abs(c3), abs(c4)
    fr = _ferrari(c)
    if fr is None:
        r, verify = _eig_roots(c, scale), False
    else:
        r, verify = fr
    while True:
        out = []
        for x in r:
            px = (((c0 * x + c1) * x + c2) * x + c3) * x + c4
            if verify:
                # every root's relative residual at most 1e-9, else the eigenvalues
                ax = abs(x)
                if abs(px) > 1e-9 * ((((e4 * ax + e1) * ax + e2) * ax + e3) * ax + e0):
                    break
            if lo is not None and x < lo:
                continue
            for _ in range(NEWTON_MAX_ITER):
                d = ((d0 * x + d1) * x + d2) * x + c3
                if d == 0.0 or px == 0.0:
                    break
                xn = x - px / d
                pn = (((c0 * xn + c1) * xn + c2) * xn + c3) * xn + c4
                if abs(pn) < abs(px):
                    x, px = xn, pn
                else:
                    break
            out.append(x)
        else:
            return out
        r, verify = _eig_roots(c, scale), False


def _eig_roots(c, scale):
    """Nearly-real roots via the companion-matrix eigenvalues (LAPACK, bounded work)."""
    z = np.roots(c)
    return [float(x.real) for x in z if abs(x.imag) <= 1e-5 * max(scale, abs(x.real))]


def _ferrari(c):
    """Ferrari's real roots of the quartic ``c`` (5 coefficients) and whether they still
    need the residual check (not for a biquadratic); None where the closed form is not
    trusted (a quadratic factor or the resolvent near a double root).
    (The resolvent's largest real root: closed form and two Newton steps.)"""
    a4, c1, c2, c3, c4 = c
    b, cc, d, e = c1 / a4, c2 / a4, c3 / a4, c4 / a4
    # depress x = y - b/4: y^4 + p y^2 + q y + r
    b2 = b * b
    p = cc - 3.0 * b2 / 8.0
    q = d - b * cc / 2.0 + b2 * b / 8.0
    r = e - b * d / 4.0 + b2 * cc / 16.0 - 3.0 * b2 * b2 / 256.0
    sh = -b / 4.0
    mag = abs(p) + math.sqrt(abs(r)) + abs(q) ** (2.0 / 3.0) + 1e-300
    if abs(q) <= 1e-14 * mag**1.5:
        # biquadratic
        disc = p * p - 4.0 * r
        if disc < -1e-10 * p * p:
            return [], False
        if disc < 1e-3 * (p * p + abs(4 * r)):
            return None
        sq = math.sqrt(max(disc, 0.0))
        out = []
        for z in ((-p + sq) / 2.0, (-p - sq) / 2.0):
            if z >= 0.0:
                w = math.sqrt(z)
                out += [sh + w, sh - w]
        return out, False
    # resolvent: 8m^3 + 8p m^2 + (2p^2 - 8r) m - q^2 = 0, root m > 0: the largest real root
    # of m^3 + B m^2 + C m + D (closed form + 2 Newton steps; None near a double root)
    B_, C_, D_ = p, (p * p / 4.0 - r), -q * q / 8.0
    pp = C_ - B_ * B_ / 3.0
    qc = 2.0 * B_ * B_ * B_ / 27.0 - B_ * C_ / 3.0 + D_
    q4, p27 = qc * qc / 4.0, pp * pp * pp / 27.0
    disc = q4 + p27
    if abs(disc) <= 1e-6 * (q4 + abs(p27)):
        return None
    if disc > 0.0:
        sq = math.sqrt(disc)
        u = -qc / 2.0 + (sq if qc <= 0 else -sq)
        cu = math.copysign(abs(u) ** (1.0 / 3.0), u)
        y = cu - pp / (3.0 * cu) if cu != 0.0 else 0.0
    elif pp < 0.0:
        m = 2.0 * math.sqrt(-pp / 3.0)
        arg = 3.0 * qc / (pp * m)
        arg = min(1.0, max(-1.0, arg))
        y = m * math.cos(math.acos(arg) / 3.0)
    else:
        y = 0.0
    m = y - B_ / 3.0
    for _ in range(2):
        f = ((m + B_) * m + C_) * m + D_
        df = (3.0 * m + 2.0 * B_) * m + C_
        if df == 0.0:
            break
        m -= f / df
    if not (m > 1e-6 * mag):
        return None
    s2m = math.sqrt(2.0 * m)
    # y^2 + sg*s2m*y + (p/2 + m - sg*q/(2 s2m)) = 0 for sg = +1, -1
    BB = s2m * s2m
    pm = p / 2.0 + m
    h = q / (2.0 * s2m)
    out = []
    C = pm - h
    disc = BB - 4.0 * C
    if abs(disc) <= 1e-3 * (BB + abs(4.0 * C)):
        return None
    if disc >= 0.0:
        qq = -0.5 * (s2m + math.sqrt(disc))
        out.append(sh + qq)
        if qq != 0.0:
            out.append(sh + C / qq)
    C = pm + h
    disc = BB - 4.0 * C
    if abs(disc) <= 1e-3 * (BB + abs(4.0 * C)):
        return None
    if disc >= 0.0:
        qq = 0.5 * (s2m + math.sqrt(disc))
        out.append(sh + qq)
        if qq != 0.0:
            out.append(sh + C / qq)
    return out, True


def horner(c, x):
    s = 0.0
    for ci in c:
        s = s * x + ci
    return s


def bisect(f, lo, hi, flo, fhi):
    """Bracketed root of f on [lo, hi] (f(lo), f(hi) of opposite signs); at most
    BISECT_MAX_ITER halvings (floating point exhausts far earlier: <= ~1100 for any
    double interval, ~60 for a positive one)."""
    for _ in range(BISECT_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        fm = f(mid)
        if fm is None:
            return None
        if (fm < 0.0) == (flo < 0.0):
            lo, flo = mid, fm
        else:
            hi, fhi = mid, fm
    return lo if abs(flo) <= abs(fhi) else hi


def illinois(f, lo, hi, flo, fhi, ftol, max_iter=BISECT_MAX_ITER):
    """Bracketed root (Illinois regula falsi with a bisection safeguard): at most
    ``max_iter`` (BISECT_MAX_ITER) evaluations; stops when |f| <= ftol or the bracket is one
    ulp wide (then, or at the cap, the end with the smaller |f|)."""
    side = 0
    for it in range(max_iter):
        if flo == fhi:
            x = 0.5 * (lo + hi)
        else:
            x = hi - fhi * (hi - lo) / (fhi - flo)
        # safeguard: every third step, or outside the bracket, bisect
        if it % 3 == 2 or not (min(lo, hi) < x < max(lo, hi)):
            x = 0.5 * (lo + hi)
        if x == lo or x == hi:
            break
        fx = f(x)
        if fx is None:
            return None
        if abs(fx) <= ftol:
            return x
        if (fx < 0.0) == (fhi < 0.0):
            hi, fhi = x, fx
            if side == -1:
                flo *= 0.5
            side = -1
        else:
            lo, flo = x, fx
            if side == 1:
                fhi *= 0.5
            side = 1
    return lo if abs(flo) <= abs(fhi) else hi
