"""The k eigenpairs nearest a shift σ, one policy for every path (the
package's pencils in ``solvers.eig``, Dedalus's matrices in ``dedalus_form``).

ARPACK runs on the shift-inverted operator W = (A − σB)⁻¹B, whose largest |ν|
are the ω = σ + 1/ν nearest σ.  A cluster of nearly equal |ν| (many modes near
a neutral one) can make it restart thousands of times (measured: 9e4 solves,
17 s, at size 436; 7e4 solves, 27 s, at size 260), while below
``DENSE_FALLBACK`` the whole spectrum costs a fraction of that.  So below it
ARPACK gets max(60, n/4) restarts and then the whole spectrum answers, its k
eigenvalues nearest σ being ARPACK's answer; above it a larger Krylov space
separates the cluster.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

DENSE_FALLBACK = 2000


def nearest(lam, sigma, k: int) -> np.ndarray:
    """Positions of the k eigenvalues nearest σ (ARPACK's LM of 1/(ω − σ))."""
    return np.argsort(np.abs(np.asarray(lam) - sigma), kind="stable")[:k]


def nearest_eigenpairs(W, k: int, sigma, v0, whole, finish, *, tol: float = 0.0, maxiter: int | None = None):
    """The k eigenpairs of the pencil nearest σ.

    ``W``: the shift-inverted operator (n × n); ``whole()``: the pencil's whole
    spectrum as (ω, vectors); ``finish(ν, Z)``: ARPACK's (ν, Z) as (ω, vectors)."""
    n = W.shape[0]
    small = n <= DENSE_FALLBACK
    try:
        nu, Z = spla.eigs(W, k=k, which="LM", v0=v0, tol=tol,
                          maxiter=maxiter if maxiter is not None else (max(60, n // 4) if small else None))
    except spla.ArpackNoConvergence:
        if small:
            lam, V = whole()
            pick = nearest(lam, sigma, k)
            return lam[pick], V[:, pick]
        nu, Z = spla.eigs(W, k=k, which="LM", v0=v0, tol=tol, ncv=min(n - 1, max(4 * k + 1, 60)),
                          maxiter=max(maxiter or 0, 50 * n))
    return finish(nu, Z)


__all__ = ["DENSE_FALLBACK", "nearest", "nearest_eigenpairs"]
