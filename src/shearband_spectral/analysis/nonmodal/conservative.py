"""The non-dissipative part of the generated linear operator, and a Galerkin
discretization of it in which the energy norm's skew-adjointness is exact.

The inviscid, elastic part (``nonmodal.norms``) consists of the generated
pieces (``equations.evaluate.linear_terms``) named ``mass_flux``,
``pressure_gradient`` and ``compression_work``, and the transport by the base
flow −i k_x y q' (the ``advection`` pieces of order (i k_x)¹ on the field's own
equation).  The other advection piece, −v' du0/dy in the u'-equation, is the
mean-shear coupling (lift-up): it is not skew in any norm and stays out, like
every viscous, conductive, Dufour, heating and dissipation piece.

``galerkin(state, N, kx, norm)`` projects that part on polynomials: φ', u',
T' ∈ P_N, v' ∈ P_N with v' = 0 at the walls (the only condition the
integration by parts of ``norms`` needs), tested against the same functions
in the norm's inner product.  The result (W, K), W ċ = K c, has K + Kᴴ = 0
exactly when the weights make the part skew-adjoint, so cᴴWc is conserved by
the exact flow c(t) = exp(t W⁻¹K) c(0); with any other weights it is not.
"""
from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev as C
from numpy.polynomial.legendre import leggauss

from ...equations.evaluate import linear_terms
from ...equations.statement import FIELDS
from .norms import energy_norm

CONSERVATIVE_TERMS = ("mass_flux", "pressure_gradient", "compression_work")


def is_conservative(term) -> bool:
    """Whether a generated ``LinearTerm`` belongs to the inviscid, elastic part."""
    if term.name in CONSERVATIVE_TERMS:
        return True
    return term.name == "advection" and term.kx_power == 1 and term.field == term.equation


def conservative_terms(state) -> tuple:
    return tuple(t for t in linear_terms(state) if is_conservative(t))


def _basis_values(N: int, x: np.ndarray, order: int, dirichlet: bool) -> np.ndarray:
    """d^order/dy^order of the trial functions at x = 2y: columns T_n(2y)
    (n = 0..N), or T_n − T_{n+2} (n = 0..N−2) for a field vanishing at the walls."""
    eye = np.eye(N + 1)
    coef = eye[:, : N - 1] - eye[:, 2:] if dirichlet else eye
    if order:
        coef = C.chebder(coef, m=order, axis=0) * 2.0**order      # d/dy = 2 d/dx
    return C.chebvander(x, coef.shape[0] - 1) @ coef


def galerkin(state, N: int, kx: float = 0.0, norm="energy", terms=None):
    """(W, K, sizes): Gram and projected-operator matrices of the
    non-dissipative part (or of ``terms``) on the polynomial trial space."""
    nrm = energy_norm(state, norm)
    M = nrm.matrix()
    terms = conservative_terms(state) if terms is None else tuple(terms)
    x, w = leggauss(N + 4)
    y = 0.5 * x
    wq = 0.5 * w
    dirichlet = {f: f == "v" for f in FIELDS}
    vals = {f: _basis_values(N, x, 0, dirichlet[f]) for f in FIELDS}
    sizes = {f: vals[f].shape[1] for f in FIELDS}
    start = np.cumsum([0] + [sizes[f] for f in FIELDS])
    sl = {f: slice(start[i], start[i + 1]) for i, f in enumerate(FIELDS)}
    n = start[-1]
    W = np.zeros((n, n))
    K = np.zeros((n, n), dtype=complex)
    for i, g in enumerate(FIELDS):
        for j, f in enumerate(FIELDS):
            if M[i, j] != 0:
                W[sl[g], sl[f]] = M[i, j] * vals[g].T @ (wq[:, None] * vals[f])
    for t in terms:
        coef = t.coefficient(y) if not t.constant else np.full(y.size, t.coefficient)
        applied = ((1j * kx) ** t.kx_power * coef)[:, None] * _basis_values(N, x, t.y_order, dirichlet[t.field])
        e = FIELDS.index(t.equation)
        for i, g in enumerate(FIELDS):           # test function of field g, weight M[g, equation]
            if M[i, e] != 0:
                K[sl[g], sl[t.field]] += M[i, e] * vals[g].T @ (wq[:, None] * applied)
    return W, K, sizes
