"""Eigen-solves of a regular pencil A z = ω B z.

Both solvers work on the shift-inverted operator W = (A − σB)^{-1} B, whose
eigenvalues ν = 1/(ω − σ) are largest for the modes nearest the shift.  This
is what makes the leading (slowest, |ω| ≪ ‖A‖) eigenvalues accurate: QZ on
(A, B) has a backward error relative to ‖A‖, ‖B‖ and loses several digits on
them (measured: 1e-9 instead of 1e-13 at N = 64), while the LU of A − σB
resolves them to round-off.  Eigenvalues far from σ come out less accurate;
the resolution check discards any that do not converge.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def _dense(M):
    return M.toarray() if sp.issparse(M) else np.asarray(M)


def _dtype(sigma):
    return complex if np.iscomplexobj(sigma) and np.imag(sigma) != 0 else float


def _factor(pencil, sigma):
    """A solver for (A − σB) x = b.  Sparse pencils: SuperLU in the natural
    (banded) order with partial pivoting — measured flat at 1e-13 on the
    leading eigenvalue up to N = 1024, where the default COLAMD order with
    threshold pivoting loses three digits.  Dense pencils: LAPACK getrf."""
    dtype = _dtype(sigma)
    if pencil.sparse:
        # interleave the fields coefficient by coefficient: the four banded
        # blocks become one banded matrix, so the natural order has no fill
        perm = _interleaving(pencil)
        M = sp.csr_matrix(pencil.A, dtype=dtype) - sigma * sp.csr_matrix(pencil.B, dtype=dtype)
        lu = spla.splu(M[perm][:, perm].tocsc(), permc_spec="NATURAL", diag_pivot_thresh=1.0)
        inverse = np.argsort(perm)

        def solve(b):
            return lu.solve(np.ascontiguousarray(b[perm]))[inverse]
        return solve
    M = _dense(pencil.A).astype(dtype) - sigma * _dense(pencil.B).astype(dtype)
    lu = sla.lu_factor(M, check_finite=True)
    return lambda b: sla.lu_solve(lu, b)


def _interleaving(pencil) -> np.ndarray:
    sizes = list(pencil.sizes.values())
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    order = [start + j for j in range(max(sizes)) for start, n in zip(starts, sizes) if j < n]
    return np.asarray(order)


def dense_eigs(pencil, sigma: complex = 0.0):
    """All eigenpairs via the dense shift-invert W = (A − σB)^{-1}B (LAPACK geev).

    Returns (ω, Z) with Z[:, i] the eigenvector of ω[i]."""
    solve = _factor(pencil, sigma)
    W = solve(_dense(pencil.B).astype(_dtype(sigma)))
    nu, Z = sla.eig(W, check_finite=False)
    keep = nu != 0
    return sigma + 1.0 / nu[keep], Z[:, keep]


def sparse_eigs(pencil, k: int, sigma: complex = 0.0, *, tol: float = 0.0, maxiter: int | None = None):
    """k eigenpairs nearest σ: sparse LU of A − σB (SuperLU) + ARPACK on
    W = (A − σB)^{-1} B."""
    n = pencil.size
    if k >= n - 1:
        raise ValueError(f"k={k} must be smaller than the problem size minus one ({n - 1}); use the dense solve")
    dtype = _dtype(sigma)
    solve = _factor(pencil, sigma)
    B = sp.csr_matrix(pencil.B, dtype=dtype)
    W = spla.LinearOperator((n, n), matvec=lambda x: solve(B @ x), dtype=dtype)
    # a deterministic start vector makes repeated solves reproducible
    v0 = np.cos(np.arange(n) + 1.0).astype(dtype)
    nu, Z = spla.eigs(W, k=k, which="LM", v0=v0, tol=tol, maxiter=maxiter)
    return sigma + 1.0 / nu, Z
