"""The wall-bounded operator in Chebyshev-coefficient space: the sparse,
well-conditioned ultraspherical (Olver–Townsend) tau method.  The default
wall-bounded discretization.

Fields are T-series in x = 2y: u', v', T' of degree N; the density φ' of
degree N − 2 (the P_N–P_{N−2} pair, for the reasons given in
``operators.collocation``).  Each equation is written in the C^(K) basis with K
its highest derivative order (K = 1 for continuity, 2 for the others), so
every block is banded and entries stay O(N) instead of O(N^{2K}); we measured
the leading eigenvalues to stay at the 1e-13 level up to N = 512 with a
shift-invert solve (docs/accuracy.md).

* Boundary conditions (u' = v' = 0, ∂T'/∂y = 0 at y = ±1/2) are built into
  the trial basis (Shen's banded recombinations of T_n, which satisfy them
  exactly); those equations drop their two highest rows (the tau rows).
* Mass: ∫φ' dy = 0 is built in the same way (ψ_n = T_n + α_n T_{n−2}),
  and continuity drops its row 0.  For even N this loses nothing: the mean
  of the continuity equation is ω∫φ' + φ0[v'] = 0 identically, a combination of
  the kept rows.  It excludes the mean-density mode (see collocation).

The result is a regular pencil A z = ω B z with B nonsingular: no infinite
eigenvalues and no spurious ω = 0.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.polynomial import chebyshev as C

from ..discretization import ultraspherical as us
from .pencil import Pencil, check_N
from .terms import FIELDS, active_terms

BC_ORDER = {"u": 0, "v": 0, "T": 1}          # Dirichlet, Dirichlet, Neumann
LEVEL = {"phi": 1, "u": 2, "v": 2, "T": 2}   # basis C^(K) of each equation


def _bc_lift(M: int, order: int) -> sp.csr_matrix:
    """(M × (M−2)) banded basis satisfying the wall conditions (Shen's bases):
    Dirichlet T_n − T_{n+2}; Neumann T_n − (n/(n+2))² T_{n+2}, n = 0..M−3.
    Banded, so the pencil stays banded and its LU has no fill."""
    n = np.arange(M - 2)
    upper = -np.ones(M - 2) if order == 0 else -(n / (n + 2.0)) ** 2
    return sp.csr_matrix((np.concatenate([np.ones(M - 2), upper]),
                          (np.concatenate([n, n + 2]), np.concatenate([n, n]))), shape=(M, M - 2))


def _mean_free_lift(M: int) -> sp.csr_matrix:
    """(M × (M−3)) banded basis of zero-mean φ' of degree M − 3 = N − 2:
    ψ_n = T_n + α_n T_{n−2}, n = 1..M−3, with α_n = −∫T_n/∫T_{n−2} for even n
    (∫T_n = 2/(1 − n²)) and α_n = 0 for odd n (∫T_n = 0)."""
    n = np.arange(1, M - 2)
    alpha = np.zeros(n.size)
    even = n % 2 == 0
    alpha[even] = -(1.0 - (n[even] - 2.0) ** 2) / (1.0 - n[even] ** 2.0)
    cols = n - 1
    rows = np.concatenate([n, n[n >= 2] - 2])
    vals = np.concatenate([np.ones(n.size), alpha[n >= 2]])
    return sp.csr_matrix((vals, (rows, np.concatenate([cols, cols[n >= 2]]))), shape=(M, M - 3))


def ultraspherical_pencil(state, N: int) -> Pencil:
    """Assemble (A, B) (sparse CSR) for a scalar USF, Chebyshev degree N."""
    N = check_N(N)
    if not state.scalar:
        raise ValueError(f"the wall-bounded operator needs a single state (scalar phi, e, H), got shape {state.shape}")
    M = N + 1
    lift = {"phi": _mean_free_lift(M), **{f: _bc_lift(M, o) for f, o in BC_ORDER.items()}}
    lift_sp = lift
    rows = {"phi": slice(1, M - 2), "u": slice(0, M - 2), "v": slice(0, M - 2), "T": slice(0, M - 2)}

    H2 = float(state.H) ** -2
    blocks = {}
    for t in active_terms(state):
        coef = float(t.coefficient(state)) * (H2 if t.diffusive else 1.0)
        op = coef * us.operator(M, t.order, LEVEL[t.equation])
        key = (t.equation, t.field)
        blocks[key] = op if key not in blocks else blocks[key] + op
    A = sp.bmat([[(blocks[(r, c)][rows[r]] @ lift_sp[c]) if (r, c) in blocks else None for c in FIELDS]
                 for r in FIELDS], format="csr")
    B = sp.block_diag([us.convert(M, 0, LEVEL[f])[rows[f]] @ lift_sp[f] for f in FIELDS], format="csr")
    sizes = {f: lift[f].shape[1] for f in FIELDS}
    if A.shape != B.shape:
        raise AssertionError("pencil blocks are inconsistent")  # every block row has a diagonal term

    def evaluate(parts, yq):
        x = 2.0 * yq
        return {f: C.chebval(x, lift[f] @ parts[f]).T.reshape(len(yq), -1) for f in FIELDS}

    return Pencil("ultraspherical", N, A, B, sizes, evaluate,
                  field_scale={"phi": float(state.phi), "u": 1.0, "v": 1.0, "T": float(state.T0)})
