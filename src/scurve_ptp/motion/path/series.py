"""The series fit of the joint path: ``q'(u)`` as a Chebyshev series per joint.

``q'`` at the even points of the follower's Lobatto grid (exact: ``J⁺ ξ(u)`` at the walk's
configurations) is interpolated by a Chebyshev series in ``x = 2u − 1``; the odd points
validate it (error ≤ :data:`FIT_RTOL` × max |q'|). ``q'', q''', q''''`` are the series' exact
derivatives (spectral differentiation: smooth and continuous everywhere, so the joint jerk
is continuous; their accuracy is the fit's, amplified by differentiation), and ``q(u)`` is
``integrate(q_start, ∫₀ᵘ q')``. :meth:`Series.joint_derivatives` is the chain rule from the
path parameter's ``(u, u̇, ü, u⃛, u⁗)`` to the joints' velocity … snap.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft
from numpy.polynomial import chebyshev as cheb

__all__ = ["FIT_RTOL", "Series", "chop", "coefficients", "lobatto", "next_degree",
           "values_to_coefficients"]

FIT_RTOL = 1e-10  # q' fit error at the odd (validation) points, relative to max |q'|
MATRIX_DEGREE = 256  # coefficients by the cached matrix up to this degree, above by the DCT
_BLAS_CHUNK = 150_000  # rows x terms x columns of one matrix product (single-threaded BLAS)
_VANDER_BLOCK = 4_000_000  # entries of the Vandermonde matrix built at once (32 MB)


class Series:
    """Chebyshev series (in x = 2u − 1) of q'(u) per joint: its integral and derivatives."""

    def __init__(self, coef: np.ndarray) -> None:
        n, nv = coef.shape
        self.nv = nv
        self.d0 = cheb.chebint(coef, lbnd=-1.0, scl=0.5)  # ∫₀ᵘ q'(s) ds, n + 1 terms
        ders = [coef]
        for _ in range(3):
            prev = ders[-1]
            ders.append(cheb.chebder(prev, scl=2.0) if len(prev) > 1 else np.zeros((1, nv)))
        # the four derivative series side by side, padded to n terms: one matrix product
        self.stack = np.zeros((n, 4 * nv))
        for k, c in enumerate(ders):
            self.stack[: len(c), k * nv:(k + 1) * nv] = c

    def displacement(self, u: np.ndarray) -> np.ndarray:
        """``∫₀ᵘ q'`` (N, nv) [rad or m]."""
        return np.asarray(cheb.chebval(2.0 * np.asarray(u) - 1.0, self.d0)).T

    def path_derivatives(self, u: np.ndarray) -> tuple[np.ndarray, ...]:
        """The 1st to 4th derivatives of q(u) at ``u``, each (N, nv) [per unit u^k]."""
        x = 2.0 * np.asarray(u, dtype=float).reshape(-1) - 1.0
        n = self.stack.shape[0]
        vals = np.empty((x.size, self.stack.shape[1]))
        rows = max(1, _BLAS_CHUNK // (n * self.stack.shape[1]))
        # the Vandermonde matrix by blocks of ~_VANDER_BLOCK entries (a series of thousands
        # of terms, an arc of many turns, over 10⁵ samples would be gigabytes at once)
        block = max(rows, _VANDER_BLOCK // n)
        for b0 in range(0, x.size, block):
            vander = cheb.chebvander(x[b0:b0 + block], n - 1)
            for r0 in range(0, len(vander), rows):  # small products: no BLAS threads
                part = vander[r0:r0 + rows]
                vals[b0 + r0:b0 + r0 + len(part)] = part @ self.stack
        nv = self.nv
        return tuple(vals[:, k * nv:(k + 1) * nv] for k in range(4))

    def joint_derivatives(self, u: np.ndarray, ud: np.ndarray, udd: np.ndarray,
                          uddd: np.ndarray, udddd: np.ndarray) -> tuple[np.ndarray, ...]:
        """Joint velocity … snap (N, nv) by the chain rule at the path states."""
        q1, q2, q3, q4 = self.path_derivatives(u)
        ud, udd, uddd, udddd = (np.asarray(x).reshape(-1, 1) for x in (ud, udd, uddd, udddd))
        ud2 = ud * ud
        v = q1 * ud
        a = q2 * ud2 + q1 * udd
        j = q3 * (ud2 * ud) + 3.0 * q2 * (ud * udd) + q1 * uddd
        s = (q4 * (ud2 * ud2) + 6.0 * q3 * (ud2 * udd) + q2 * (3.0 * udd * udd + 4.0 * ud * uddd)
             + q1 * udddd)
        return v, a, j, s


_BASIS: dict[int, np.ndarray] = {}


def values_to_coefficients(m: int) -> np.ndarray:
    """(m+1, m+1) matrix: values at u_k = (1 − cos(πk/m))/2 → Chebyshev coefficients in x."""
    if m not in _BASIS:
        k = np.arange(m + 1)
        w = np.ones(m + 1)
        w[0] = w[-1] = 0.5
        sign = np.where(k % 2 == 0, 1.0, -1.0)  # x_k = −cos(πk/m): T_n(x_k) = (−1)ⁿ cos(πnk/m)
        mat = (2.0 / m) * sign[:, None] * np.cos(np.pi * np.outer(k, k) / m) * w[None, :]
        mat[0] *= 0.5
        mat[-1] *= 0.5
        _BASIS[m] = mat
    return _BASIS[m]


def coefficients(values: np.ndarray) -> np.ndarray:
    """The Chebyshev coefficients in x of the values (m+1, k) at the Lobatto points
    ``u_j = (1 − cos(πj/m))/2``: :func:`values_to_coefficients` ``(m) @ values``, the
    matrix up to degree :data:`MATRIX_DEGREE` (the results of before to the last bit), above
    it the DCT-I in O(m log m) (no cached (m+1)² matrix: arcs of several turns fit degrees
    of thousands; the two agree to 2e-14 at degree 1024)."""
    values = np.asarray(values, dtype=float)
    m = values.shape[0] - 1
    if m <= MATRIX_DEGREE:
        return values_to_coefficients(m) @ values
    y = scipy.fft.dct(values, type=1, axis=0)  # f_0 + (−1)ⁿ f_m + 2 Σ f_j cos(πnj/m)
    sign = np.where(np.arange(m + 1) % 2 == 0, 1.0, -1.0)  # x_j = −cos(πj/m)
    c = (sign / m)[:, None] * y
    c[0] *= 0.5
    c[-1] *= 0.5
    return c


def lobatto(n: int) -> np.ndarray:
    """The Chebyshev–Lobatto grid of ``n`` intervals of [0, 1]: ``(1 − cos(πk/n)) / 2``."""
    return (1.0 - np.cos(np.pi * np.arange(n + 1) / n)) / 2.0


def next_degree(coef: np.ndarray, scale: float, m: int, m_max: int,
                fit_rtol: float = FIT_RTOL) -> int:
    """The next degree to try: the power of two (at least 2m) beyond 1.25 × the degree at
    which the coefficients' envelope, extrapolated log-linearly from its second half,
    falls to ``fit_rtol`` / 10 (just 2m when it does not decay)."""
    env = np.log10(np.maximum(np.max(np.abs(coef), axis=1) / scale, 1e-300))
    n = np.arange(len(env), dtype=float)
    half = n >= len(env) // 2
    slope, icpt = np.polyfit(n[half], env[half], 1)
    m_new = 2 * m
    if slope < -1e-3:
        need = (math.log10(fit_rtol) - 1.0 - icpt) / slope
        while m_new < 1.25 * need and m_new < m_max:
            m_new *= 2
    return m_new


def chop(coef: np.ndarray, scale: float, fit_rtol: float = FIT_RTOL) -> np.ndarray:
    """The series without its tail of coefficients below 1e-3 × ``fit_rtol`` × scale."""
    mags = np.max(np.abs(coef), axis=1)
    big = np.flatnonzero(mags > 1e-3 * fit_rtol * scale)
    n = int(big[-1]) + 1 if big.size else 1
    return coef[:n].copy()
