"""Resolution check by drift ratios (Boyd, *Chebyshev and Fourier Spectral
Methods*, ch. 7): an eigenvalue computed at resolution N is trusted only if
the computation at a second, larger resolution reproduces it.

For eigenvalue λ_j at N and the list μ at N2 (both sorted by decreasing real
part), with scale s_j = max(|λ_j|, floor):

* ordinal drift   δ_ord,j  = |λ_j − μ_j| / s_j
* nearest drift   δ_near,j = min_k |λ_j − μ_k| / s_j

Boyd plots 1/δ; we keep λ_j when δ_near,j ≤ tol.  The floor (a small
fraction of the spectrum's natural rate) keeps a neutral eigenvalue, |λ| ≈ 0,
from being judged on a relative scale it cannot have.
"""
from __future__ import annotations

import numpy as np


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
