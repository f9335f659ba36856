"""Resolution check by drift ratios (Boyd, *Chebyshev and Fourier Spectral
Methods*, ch. 7): an eigenvalue computed at resolution N is trusted only if
the computation at a second, larger resolution reproduces it.

For eigenvalue λ_j at N and the list μ at N2 (both sorted by decreasing real
part), with scale s_j = max(|λ_j|, floor):

* ordinal drift   δ_ord,j  = |λ_j − μ_j| / s_j
* nearest drift   δ_near,j = min_k |λ_j − μ_k| / s_j

Boyd plots 1/δ; we keep λ_j when δ_near,j ≤ tol, where tol is the larger of
the requested tolerance and the method's own round-off floor at N2: a mode
that agrees between N and N2 to within what the method can resolve at all is
resolved; only a drift above that floor means under-resolution.  The floor (a small
fraction of the spectrum's natural rate) keeps a neutral eigenvalue, |λ| ≈ 0,
from being judged on a relative scale it cannot have.
"""
from __future__ import annotations

import numpy as np

# Measured round-off floors of the leading eigenvalues, relative to
# max(|ω|, 1e-3 a30), as c · ε · N^p (benchmarks/results/roundoff_floor.csv,
# docs/accuracy.md).  A drift between N and N_check below the floor at N_check
# is round-off, not under-resolution, so the resolution check accepts it.
EPS = np.finfo(float).eps
FLOORS = {"ultraspherical": (2e3, 0.0), "dedalus": (2e4, 0.0), "dedalus-sparse": (2e4, 0.0),
          "collocation": (2e-3, 4.0)}


def roundoff_floor(method: str, N: int) -> float:
    """The method's measured round-off floor at degree N (relative)."""
    c, p = FLOORS[method]
    return float(c * EPS * float(N) ** p)


def drift_ratios(lam: np.ndarray, mu: np.ndarray, floor: float):
    lam = np.asarray(lam)
    mu = np.asarray(mu)
    scale = np.maximum(np.abs(lam), floor)
    if mu.size == 0:
        return np.full(lam.shape, np.inf), np.full(lam.shape, np.inf)
    near = np.min(np.abs(lam[:, None] - mu[None, :]), axis=1) / scale
    ordinal = np.full(lam.shape, np.inf)
    m = min(lam.size, mu.size)
    ordinal[:m] = np.abs(lam[:m] - mu[:m]) / scale[:m]
    return ordinal, near
