"""Eigen-solves of a regular pencil A z = ω B z.

Both solvers work on the shift-inverted operator W = (A − σB)^{-1} B, whose
eigenvalues ν = 1/(ω − σ) are largest for the modes nearest the shift.  This
is what makes the leading (slowest, |ω| ≪ ‖A‖) eigenvalues accurate: QZ on
(A, B) has a backward error relative to ‖A‖, ‖B‖ and loses several digits on
them (measured: 1e-9 instead of 1e-13 at N = 64), while the LU of A − σB
resolves them to round-off.  Eigenvalues far from σ come out less accurate;
the resolution check discards any that do not converge.

Equilibration.  Before factorizing, the unknowns are scaled by the natural
size of their field (φ0 for φ', T0 for T', 1 for u', v') and every row by its
largest entry.  Eigenvalues are unchanged; without it a dilute state
(φ0 = 1e-3, where T'/φ' ~ 1e8 within one mode) loses five digits.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.linalg import lapack
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..operators.pencil import band_parts, interleaving
from ..operators.shift_invert import nearest_eigenpairs


def _dtype(sigma, *mats):
    """complex when the shift or any matrix is complex (k_x ≠ 0), else real
    (real LAPACK/SuperLU is several times faster)."""
    if (np.iscomplexobj(sigma) and np.imag(sigma) != 0) or any(np.iscomplexobj(m.data if sp.issparse(m) else m)
                                                                for m in mats):
        return complex
    return float


def _equilibrated(pencil):
    """(A', B', c) with A' = R A diag(c), B' = R B diag(c); z = c · z'.

    A pencil with a real form (``Pencil.phase`` D, the centro-symmetric k_x ≠ 0
    problem) is first brought to it, D⁻¹ A D and D⁻¹ B D real, and c carries D."""
    pre = getattr(pencil, "equilibrated", None)
    if pre is not None:
        return pre
    c = pencil.column_scale().astype(float)
    A = sp.csr_matrix(pencil.A)
    B = sp.csr_matrix(pencil.B)
    phase = getattr(pencil, "phase", None)
    if phase is not None:
        A = sp.diags(1.0 / phase) @ A @ sp.diags(phase)
        B = sp.diags(1.0 / phase) @ B @ sp.diags(phase)
        big = max(abs(A).max(), abs(B).max())
        if max(abs(A.imag).max(), abs(B.imag).max()) > 1e-14 * big:
            raise AssertionError("the pencil has no real form under its phase")
        A, B = sp.csr_matrix(A.real), sp.csr_matrix(B.real)
        c = c * phase
    A = A @ sp.diags(c.real if phase is None else np.abs(c))
    B = B @ sp.diags(c.real if phase is None else np.abs(c))
    big = np.maximum(abs(A).max(axis=1).toarray().ravel(), abs(B).max(axis=1).toarray().ravel())
    R = sp.diags(1.0 / np.where(big > 0, big, 1.0))
    return (R @ A).tocsr(), (R @ B).tocsr(), c


def _interleaving(pencil) -> np.ndarray:
    return interleaving(pencil.sizes)


def _real_if_possible(sigma):
    """A complex shift with zero imaginary part as a float: the factorization's
    arithmetic (real or complex) must match the operator ARPACK is given."""
    return complex(sigma).real if complex(sigma).imag == 0 else complex(sigma)


def _interleaved(pencil, A, B):
    """(P A Pᵀ, P B Pᵀ, P, P⁻¹) in CSC for the interleaving permutation P,
    kept on the pencil: repeated factorizations of one pencil (inverse
    iteration re-shifts, several followed modes) permute it once."""
    cache = pencil.__dict__.setdefault("_interleaved_cache", {})
    key = (id(A), id(B))
    hit = cache.get(key)
    if hit is None or hit[0] is not A or hit[1] is not B:
        perm = _interleaving(pencil)
        hit = cache[key] = (A, B, sp.csc_matrix(A[perm][:, perm]), sp.csc_matrix(B[perm][:, perm]), perm,
                            np.argsort(perm))
    return hit[2:]


def _band_storage(pencil, A, B):
    """(A_band, B_band, kl, ku, perm, inverse) of the interleaved pencil: the
    family's (``Pencil.band``) when A, B are the family's equilibrated
    matrices, else built here and kept on the pencil; None when not narrow."""
    own = getattr(pencil, "band", None)
    if own is not None and pencil.equilibrated is not None and A is pencil.equilibrated[0]:
        return own
    cache = pencil.__dict__.setdefault("_band_cache", {})
    key = (id(A), id(B))
    if key not in cache or cache[key][0] is not A:
        cache[key] = (A, band_parts(pencil.sizes, {0: A}, B))
    hit = cache[key][1]
    return None if hit is None else (hit[0][0], *hit[1:])


def _factor(pencil, A, B, sigma, dtype=None):
    """A solver for (A − σB) x = b.  Sparse pencils: LU with partial pivoting
    in the natural order after interleaving the fields coefficient by
    coefficient (the four banded blocks become one banded matrix, so there is
    no fill) — measured flat at 1e-13 on the leading eigenvalue up to
    N = 4096, where a fill-reducing order with threshold pivoting loses three
    digits.  A narrow band (every ultraspherical pencil: kl + ku = 32 at any N)
    goes to LAPACK's band LU (gbtrf, the same partial pivoting at a tenth of
    SuperLU's cost at N = 80); anything wider to SuperLU.  Dense pencils
    (collocation): LAPACK getrf."""
    sigma = _real_if_possible(sigma)
    dtype = dtype or _dtype(sigma, A, B)
    if pencil.sparse:
        banded = _band_storage(pencil, A, B)
        if banded is not None:
            Ab, Bb, kl, ku, perm, inverse = banded
            M = Ab.astype(dtype) - sigma * Bb if sigma != 0 else Ab.astype(dtype)
            trf, trs = (lapack.dgbtrf, lapack.dgbtrs) if dtype is float else (lapack.zgbtrf, lapack.zgbtrs)
            lu, piv, info = trf(M, kl, ku, overwrite_ab=1)
            if info > 0:
                raise RuntimeError(f"Factor is exactly singular (band LU pivot {info} at sigma={sigma!r})")

            def solve(b):
                if dtype is float and np.iscomplexobj(b):
                    return solve(b.real) + 1j * solve(b.imag)
                x, _ = trs(lu, kl, ku, b[perm], piv)
                return x[inverse]
            return solve
        Ap, Bp, perm, inverse = _interleaved(pencil, A, B)
        M = Ap.astype(dtype, copy=False) - sigma * Bp.astype(dtype, copy=False) if sigma != 0 else \
            Ap.astype(dtype)
        lu = spla.splu(sp.csc_matrix(M), permc_spec="NATURAL", diag_pivot_thresh=1.0)
        return lambda b: lu.solve(np.ascontiguousarray(b[perm]))[inverse]
    M = A.astype(dtype) - sigma * B.astype(dtype)
    lu = sla.lu_factor(M.toarray(), check_finite=True)
    return lambda b: sla.lu_solve(lu, b)


def dense_eigs(pencil, sigma: complex = 0.0):
    """All eigenpairs via the dense shift-invert W = (A − σB)^{-1}B (LAPACK geev).

    Returns (ω, Z) with Z[:, i] the eigenvector of ω[i]."""
    sigma = _real_if_possible(sigma)
    A, B, c = _equilibrated(pencil)
    solve = _factor(pencil, A, B, sigma)
    W = solve(B.toarray().astype(_dtype(sigma, A, B)))
    nu, Z = sla.eig(W, check_finite=False)
    keep = _finite(nu, pencil)
    return sigma + 1.0 / nu[keep], c[:, None] * Z[:, keep]


def _finite(nu, pencil) -> np.ndarray:
    """The finite eigenvalues' positions: ν ≠ 0, and without the ``n_infinite``
    smallest |ν| of a pencil with boundary rows (zero rows of B: ω = ∞, whose
    ν are round-off, not zero)."""
    keep = nu != 0
    infinite = int(getattr(pencil, "n_infinite", 0) or 0)
    if infinite:
        keep &= np.argsort(np.argsort(np.abs(nu))) >= infinite
    return keep


def dense_eigvals(pencil, sigma: complex = 0.0) -> np.ndarray:
    """All eigenvalues (no vectors, about half the cost) via the dense
    shift-invert operator; pair with ``nearest_eig`` for the vectors wanted."""
    sigma = _real_if_possible(sigma)
    A, B, _ = _equilibrated(pencil)
    solve = _factor(pencil, A, B, sigma)
    W = solve(B.toarray().astype(_dtype(sigma, A, B)))
    nu = sla.eigvals(W, check_finite=False)
    return sigma + 1.0 / nu[_finite(nu, pencil)]


def sparse_eigs(pencil, k: int, sigma: complex = 0.0, *, tol: float = 0.0, maxiter: int | None = None):
    """k eigenpairs nearest σ: sparse LU of A − σB + ARPACK on W = (A − σB)^{-1} B."""
    sigma = _real_if_possible(sigma)
    n = pencil.size
    if k >= n - 1:
        raise ValueError(f"k={k} must be smaller than the problem size minus one ({n - 1}); use the dense solve")
    A, B, c = _equilibrated(pencil)
    dtype = _dtype(sigma, A, B)
    solve = _factor(pencil, A, B, sigma)
    Bd = B.astype(dtype)
    W = spla.LinearOperator((n, n), matvec=lambda x: solve(Bd @ x), dtype=dtype)
    # a deterministic start vector makes repeated solves reproducible
    v0 = np.cos(np.arange(n) + 1.0).astype(dtype)
    # a cluster of nearly equal |ν| that ARPACK cannot split cheaply: the whole spectrum (``shift_invert``)
    return nearest_eigenpairs(W, k, sigma, v0, lambda: dense_eigs(pencil, sigma),
                              lambda nu, Z: (sigma + 1.0 / nu, c[:, None] * Z), tol=tol, maxiter=maxiter)


def nearest_eig(pencil, sigma: complex, x0=None, *, tol: float = 1e-13, maxiter: int = 12):
    """The eigenpair nearest σ by inverse iteration on the equilibrated pencil,
    started from ``x0`` (e.g. the eigenvector at the previous point of a
    continuation, in the unscaled unknowns), with one Rayleigh-quotient
    re-shift after the first iterations (one more LU, then convergence is
    cubic).

    Returns (ω, z); raises ``ArithmeticError`` if it does not converge (two
    eigenvalues equally near σ)."""
    A, B, c = _equilibrated(pencil)
    n = pencil.size
    x = np.cos(np.arange(n) + 1.0).astype(complex) if x0 is None else np.asarray(x0, complex) / c
    # real arithmetic (half the work) when the shift, the pencil and the start are real
    dtype = float if _dtype(sigma, A, B) is float and not np.any(x.imag) else complex
    sigma = _real_if_possible(sigma) if dtype is float else complex(sigma)
    x = x.real.copy() if dtype is float else x
    x /= np.linalg.norm(x)
    omega = None
    for restart in range(2):
        solve = _factor(pencil, A, B, sigma, dtype)
        step = None
        for it in range(maxiter):
            y = solve(B @ x)
            new = sigma + 1.0 / np.vdot(x, y)           # Rayleigh quotient of W = (A − σB)^{-1} B
            x = y / np.linalg.norm(y)
            if omega is not None and abs(new - omega) <= tol * max(abs(new), 1e-300):
                return complex(new), c * x
            change = None if omega is None else abs(new - omega)
            omega = new
            # keep the first factorization while it contracts fast (a good predicted shift,
            # as in a continuation); re-shift (one more LU) when it is slow
            if restart == 0 and it >= 2 and (step is None or change > 1e-2 * step):
                break
            step = change
        # re-shift next to the current estimate, never exactly on it
        sigma = omega + 1e-9 * max(abs(omega), 1e-300)
    raise ArithmeticError(f"inverse iteration at sigma={sigma!r} did not converge")
