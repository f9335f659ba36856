"""Mode identification: read β from an eigenfunction.

Exact eigenfunctions are φ', T' ∝ cos(πβ(y + 1/2)) and u', v' ∝ sin(πβ(y + 1/2))
(eq. analyticalSol).  We project each computed field on these shapes with
Clenshaw–Curtis quadrature on a grid twice as fine as the discretization and
take the β carrying the largest share of the total energy; that share
(1 for an exact mode) is returned as the mode's *purity*.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..discretization.chebyshev import chebyshev_nodes, clenshaw_curtis_weights

COS_FIELDS = ("phi", "T")
SIN_FIELDS = ("u", "v")


@lru_cache(maxsize=8)
def _projections(N: int):
    """Quadrature grid, weights and the normalised cos/sin projections for β ≤ N
    (cached: sweeps reuse one N)."""
    Nq = 2 * N + 8
    y = chebyshev_nodes(Nq)
    w = clenshaw_curtis_weights(Nq)
    b = np.arange(N + 1)
    arg = np.pi * b[:, None] * (y[None, :] + 0.5)
    # ∫cos² = ∫sin² = 1/2 for β ≥ 1, ∫cos(0)² = 1
    inv = 1.0 / np.sqrt(np.where(b == 0, 1.0, 0.5))[:, None]
    cos = np.cos(arg) * w * inv
    sin = np.sin(arg) * w * inv
    sin[0] = 0.0
    return y, w, {"cos": cos, "sin": sin}


def identify_modes(pencil, Z: np.ndarray):
    """(β, purity, fields) for each column of Z, β searched in 0..N.

    ``fields`` are the eigenfunctions on the quadrature grid (ascending, its
    first node the lower wall y = −1/2), returned so that callers need not
    evaluate them again."""
    y, w, proj = _projections(pencil.N)
    fields = pencil.evaluate(Z, y)
    energy = np.zeros((pencil.N + 1, Z.shape[1]))
    total = np.zeros(Z.shape[1])
    for f, vals in fields.items():
        kind = "cos" if f in COS_FIELDS else "sin"
        energy += np.abs(proj[kind] @ vals) ** 2
        total += w @ np.abs(vals) ** 2
    share = energy / np.where(total > 0, total, 1.0)
    beta = np.argmax(share, axis=0)
    return beta.astype(int), share[beta, np.arange(Z.shape[1])], fields
