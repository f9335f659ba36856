"""The wall-bounded operator of eq. Loperator by Chebyshev collocation.

Velocity and temperature live on the N + 1 Chebyshev–Lobatto nodes; the
density lives on the N − 1 interior nodes, i.e. in P_{N−2} (the P_N–P_{N−2}
pair of Stokes solvers).

Why a lower-degree density.  The continuity equation ∂φ'/∂t = −φ0 ∂v'/∂y
holds no derivative of φ', which is pressure-like: φ' enters the momentum
equations through its gradient only.  With equal order (φ' ∈ P_N) the
discrete gradient has a non-trivial kernel beyond the constants (the
polynomial whose derivative vanishes at every interior node), which shows up
as a spurious eigenvalue at ω = 0 that sits on the neutral line and hides the
true dominant mode of every stable state.  P_{N−2} removes that kernel: the
only density left with no discrete gradient is the constant.

The mean-density mode.  The walls conserve mass: d/dt ∫φ' dy =
−φ0 [v']_{−1/2}^{1/2} = 0, so every ω ≠ 0 mode has ∫φ' dy = 0, and φ' = const
(with the T' that balances it, ω = 0) is not a perturbation of this channel
but a change of base state (another φ0).  We restrict φ' to the zero-mean
subspace (Gauss-exact quadrature of its interpolant) and project the
continuity equation onto the same subspace (an orthonormal basis Q, Q^T Q = I,
so the projection is well conditioned).

Boundary conditions u' = v' = 0 and ∂T'/∂y = 0 at y = ±1/2 (eq. BCsPerturbed,
plus impermeability) are eliminated: the Dirichlet wall values are zero and
the two Neumann wall values of T' are solved from D T' = 0.  The result is a
standard problem A z = ω z (B = I) with no infinite eigenvalues.

Round-off: collocation derivative matrices have entries O(N^{2k}); the
leading eigenvalues keep ~1e-11 up to N ≈ 48 and lose accuracy roughly like
N^4 beyond (see docs/accuracy.md).  The ultraspherical discretization does
not; it is the default.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp

from ..discretization.chebyshev import (barycentric_differentiation, barycentric_matrix, barycentric_weights,
                                        chebyshev_nodes, clenshaw_curtis_weights, differentiation_matrices,
                                        interior_barycentric_weights)
from .pencil import Pencil, check_N
from .terms import FIELDS, active_terms


def collocation_pencil(state, N: int) -> Pencil:
    """Assemble the collocation problem for a scalar USF on N + 1 nodes."""
    N = check_N(N)
    if not state.scalar:
        raise ValueError(f"the wall-bounded operator needs a single state (scalar phi, e, H), got shape {state.shape}")
    y = chebyshev_nodes(N)
    D, D2 = differentiation_matrices(N, order=2)
    inner = slice(1, N)
    n = N - 1
    yi = y[inner]
    wi = interior_barycentric_weights(N)
    Dp = barycentric_differentiation(yi, wi)
    Dp2 = Dp @ Dp
    np.fill_diagonal(Dp2, 0.0)
    np.fill_diagonal(Dp2, -Dp2.sum(axis=1))

    # u', v': zero wall values; T': wall values from the Neumann rows.
    T_wall = -np.linalg.solve(D[[0, N]][:, [0, N]], D[[0, N]][:, inner])
    P_dir = np.zeros((N + 1, n))
    P_dir[inner] = np.eye(n)
    P_T = P_dir.copy()
    P_T[[0, N]] = T_wall
    prolong = {"u": P_dir, "v": P_dir, "T": P_T}
    Dk = {0: np.eye(N + 1), 1: D, 2: D2}
    Dphi = {0: np.eye(n), 1: Dp, 2: Dp2}

    # zero-mean density: weights integrate the P_{N-2} interpolant exactly
    w_mean = clenshaw_curtis_weights(N) @ barycentric_matrix(yi, wi, y)
    Q = sl.null_space(w_mean[None, :])                        # (n, n-1), orthonormal
    right = {"phi": Q, "u": np.eye(n), "v": np.eye(n), "T": np.eye(n)}
    left = {"phi": Q.T, "u": np.eye(n), "v": np.eye(n), "T": np.eye(n)}

    H2 = float(state.H) ** -2
    blocks = {}
    for t in active_terms(state):
        coef = float(t.coefficient(state)) * (H2 if t.diffusive else 1.0)
        M = Dphi[t.order] if t.field == "phi" else Dk[t.order][inner] @ prolong[t.field]
        key = (t.equation, t.field)
        blocks[key] = blocks.get(key, 0.0) + coef * M
    sizes = {f: right[f].shape[1] for f in FIELDS}
    A = np.block([[left[r] @ blocks[(r, c)] @ right[c] if (r, c) in blocks else np.zeros((sizes[r], sizes[c]))
                   for c in FIELDS] for r in FIELDS])

    bw = barycentric_weights(N)

    def evaluate(parts, yq):
        phi_int = Q @ parts["phi"]
        out = {"phi": barycentric_matrix(yi, wi, yq) @ phi_int}
        K = barycentric_matrix(y, bw, yq)
        for f in ("u", "v", "T"):
            out[f] = K @ (prolong[f] @ parts[f])
        return out

    return Pencil("collocation", N, A, sp.identity(A.shape[0], format="csr"), sizes, evaluate,
                  field_scale={"phi": float(state.phi), "u": 1.0, "v": 1.0, "T": float(state.T0)})
