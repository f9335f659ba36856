"""The exact reference eigenvalues and the error of a solve.

Reference values.  The error of an eigenvalue of mode β is measured against
the eigenvalue of the 4 x 4 L1(β) nearest to it (as ``reference_eigenvalues``
picks it), polished by Newton's method in 50-digit decimal arithmetic on the
exact (rational) characteristic polynomial of the double-precision L1 matrix:
the double-precision ``numpy.linalg.eigvals`` value is itself off by up to
~1e-12 (5e-12 near close packing) relative for the slow modes
(``reference.csv``), which would otherwise be the floor of every curve.

Error of a solve.  Its six leading eigenvalues (dense: largest real part;
sparse: the k = 6 returned nearest the shift, sorted by real part) are
identified (β from the eigenfunction) and compared with the exact value of that
β; independently, each of the six true leading eigenvalues (dense: the six
largest real parts of the whole analytic spectrum; sparse: the six nearest the
shift) must be found among the six computed ones.  ``err_max6`` is the worst of
both comparisons, ``err_lead`` the same for the first mode only, so a spurious
or a missing leading mode both count as errors.
"""
from __future__ import annotations

from decimal import Decimal, getcontext
from fractions import Fraction

import numpy as np

from shearband_spectral.operators.reduced import (homogeneous_modes, reduced_eigenvalues, reduced_matrix,
                                                  reduced_matrix_q)
from shearband_spectral.solvers.solve import rate_scale

from .config import K


getcontext().prec = 50


def _charpoly(A) -> list:
    """Exact characteristic polynomial (Faddeev–LeVerrier in rationals) of the
    double-precision matrix A: p(x) = sum c[k] x^(n-k)."""
    n = A.shape[0]
    a = [[Fraction(float(x)) for x in row] for row in np.asarray(A)]
    M = [[Fraction(0)] * n for _ in range(n)]
    c = [Fraction(1)]
    for k in range(1, n + 1):
        AM = [[sum(a[i][l] * M[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
        M = [[AM[i][j] + (c[-1] if i == j else 0) for j in range(n)] for i in range(n)]
        AM = [[sum(a[i][l] * M[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
        c.append(-sum(AM[i][i] for i in range(n)) / k)
    return [Decimal(x.numerator) / Decimal(x.denominator) for x in c]


def _newton(c, z: complex) -> complex:
    zr, zi = Decimal(z.real), Decimal(z.imag)
    tiny = Decimal(10) ** -45
    for _ in range(80):
        pr = pi = dr = di = Decimal(0)
        for ck in c:
            dr, di = dr * zr - di * zi + pr, dr * zi + di * zr + pi
            pr, pi = pr * zr - pi * zi + ck, pr * zi + pi * zr
        den = dr * dr + di * di
        if den == 0:
            break
        sr, si = (pr * dr + pi * di) / den, (pi * dr - pr * di) / den
        zr, zi = zr - sr, zi - si
        if abs(sr) + abs(si) <= tiny * (abs(zr) + abs(zi)):
            break
    w = complex(float(zr), float(zi))
    # a polish that wanders off (never seen) falls back to the double value
    return w if abs(w - z) <= 1e-6 * max(abs(z), 1e-300) else z


class Reference:
    """Exact (polished) L1 eigenvalues of one state and its true leading modes."""

    def __init__(self, state, beta_max: int = 3000):
        self.state = state
        self.floor = 1e-6 * rate_scale(state)
        b = np.arange(1, beta_max + 1)
        w = reduced_eigenvalues(state, b)
        self._w = np.concatenate([w.ravel(), homogeneous_modes(state)[-1:]])
        self._b = np.concatenate([np.repeat(b, w.shape[-1]), [0]])
        self._roots = {}

    def roots(self, beta: int) -> np.ndarray:
        """Polished eigenvalues of L1(β) (β = 0: the thermal mode only)."""
        beta = int(beta)
        if beta not in self._roots:
            if beta == 0:
                A, w = reduced_matrix_q(self.state, 0.0), homogeneous_modes(self.state)[-1:]
            else:
                A, w = reduced_matrix(self.state, beta), reduced_eigenvalues(self.state, beta)
            c = _charpoly(A)
            self._roots[beta] = (np.asarray(w, complex), np.array([_newton(c, complex(z)) for z in w]))
        return self._roots[beta][1]

    def float_roots(self, beta: int) -> np.ndarray:
        self.roots(beta)
        return self._roots[int(beta)][0]

    def exact(self, lam, beta) -> np.ndarray:
        """Polished L1 eigenvalue of mode β nearest each λ."""
        out = np.empty(len(lam), complex)
        for i, (z, b) in enumerate(zip(lam, beta)):
            r = self.roots(b)
            out[i] = r[np.argmin(np.abs(r - z))]
        return out

    def true_set(self, sigma=None, n: int = K):
        """(ω, β) of the n true leading modes: the largest real parts, or the n
        nearest σ; sorted by decreasing real part, polished."""
        if sigma is None:
            idx = np.lexsort((-self._w.imag, -self._w.real))[:n]
        else:
            idx = np.argsort(np.abs(self._w - sigma), kind="stable")[:n]
        w, b = self._w[idx], self._b[idx]
        w = self.exact(w, b)
        o = np.lexsort((-w.imag, -w.real))
        return w[o], b[o]


def assess(ref: Reference, lam6, beta6, sigma_sparse) -> dict:
    """err_lead / err_max6 (see module docstring) of six computed eigenvalues
    (sorted by decreasing real part) with their identified β."""
    lam6 = np.asarray(lam6, complex)
    if lam6.size == 0:
        return dict(err_lead=np.inf, err_max6=np.inf)
    exact = ref.exact(lam6, beta6)
    e_id = np.abs(lam6 - exact) / np.maximum(np.abs(exact), ref.floor)
    true, _ = ref.true_set(sigma_sparse, n=K)
    pool = np.concatenate([lam6, lam6.conj()])
    e_miss = np.min(np.abs(true[:, None] - pool[None, :]), axis=1) / np.maximum(np.abs(true), ref.floor)
    if lam6.size < K:
        e_miss[lam6.size:] = np.maximum(e_miss[lam6.size:], np.inf)
    return dict(err_lead=float(max(e_id[0], e_miss[0])), err_max6=float(max(e_id.max(), e_miss.max())))


def leading_six(lam, Z):
    lam = np.asarray(lam)
    ok = np.isfinite(lam)
    lam, Z = lam[ok], Z[:, ok]
    o = np.lexsort((-lam.imag, -lam.real))[:K]
    return lam[o], Z[:, o]
