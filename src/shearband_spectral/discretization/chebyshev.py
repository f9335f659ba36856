"""Chebyshev–Gauss–Lobatto grids on the channel y ∈ [−1/2, 1/2].

Short, exact programs in the spirit of Trefethen's *Spectral Methods in
MATLAB* (``cheb``), with the two refinements that keep round-off small at
large N: node differences from the trigonometric identity
x_i − x_j = 2 sin(π(i+j)/2N) sin(π(j−i)/2N), and diagonals from the
negative-sum trick (each row of a differentiation matrix annihilates
constants).  Nodes are ascending: y_0 = −1/2 (lower wall), y_N = +1/2.
"""
from __future__ import annotations

import numpy as np

from .._validation import positive_int


def _check_N(N) -> int:
    return positive_int("N", N, minimum=2)


def chebyshev_nodes(N) -> np.ndarray:
    """y_j = −cos(πj/N)/2, j = 0..N, on [−1/2, 1/2] (ascending)."""
    N = _check_N(N)
    j = np.arange(N + 1)
    # sin form is symmetric to round-off: y_{N-j} = -y_j exactly
    return 0.5 * np.sin(np.pi * (2 * j - N) / (2 * N))


def differentiation_matrices(N, order: int = 2) -> list[np.ndarray]:
    """[D, D², ...] up to ``order`` for d/dy on [−1/2, 1/2] (D_y = 2 D_x)."""
    N = _check_N(N)
    j = np.arange(N + 1)
    c = np.where((j == 0) | (j == N), 2.0, 1.0) * (-1.0) ** j
    # x_i - x_j for x = -cos(πj/N) (ascending), via the sine identity
    i_, j_ = np.meshgrid(j, j, indexing="ij")
    dx = 2.0 * np.sin(np.pi * (i_ + j_) / (2 * N)) * np.sin(np.pi * (i_ - j_) / (2 * N))
    np.fill_diagonal(dx, 1.0)
    Dx = (c[:, None] / c[None, :]) / dx
    np.fill_diagonal(Dx, 0.0)
    np.fill_diagonal(Dx, -Dx.sum(axis=1))
    D = 2.0 * Dx
    mats = [D]
    for _ in range(order - 1):
        M = D @ mats[-1]
        np.fill_diagonal(M, 0.0)
        np.fill_diagonal(M, -M.sum(axis=1))
        mats.append(M)
    return mats


def clenshaw_curtis_weights(N) -> np.ndarray:
    """Quadrature weights on the nodes for ∫_{−1/2}^{1/2} f dy (exact for
    polynomials of degree ≤ N)."""
    N = _check_N(N)
    theta = np.pi * np.arange(N + 1) / N
    w = np.zeros(N + 1)
    v = np.ones(N - 1)
    ii = np.arange(1, N)
    if N % 2 == 0:
        w[0] = w[N] = 1.0 / (N**2 - 1)
        for k in range(1, N // 2):
            v -= 2 * np.cos(2 * k * theta[ii]) / (4 * k**2 - 1)
        v -= np.cos(N * theta[ii]) / (N**2 - 1)
    else:
        w[0] = w[N] = 1.0 / N**2
        for k in range(1, (N - 1) // 2 + 1):
            v -= 2 * np.cos(2 * k * theta[ii]) / (4 * k**2 - 1)
    w[ii] = 2 * v / N
    return 0.5 * w  # [−1, 1] → [−1/2, 1/2]; symmetric so ordering is irrelevant


def barycentric_weights(N) -> np.ndarray:
    """Barycentric weights for Chebyshev–Lobatto nodes: (−1)^j, halved at the ends."""
    N = _check_N(N)
    w = (-1.0) ** np.arange(N + 1)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def barycentric_interpolate(values: np.ndarray, y) -> np.ndarray:
    """Evaluate the degree-N interpolant of ``values`` (shape (N+1, ...)) at
    points ``y`` (second barycentric formula; exact at the nodes)."""
    values = np.asarray(values)
    N = values.shape[0] - 1
    K = barycentric_matrix(chebyshev_nodes(N), barycentric_weights(N), y)
    return (K @ values.reshape(N + 1, -1)).reshape((K.shape[0],) + values.shape[1:])


def interior_nodes(N) -> np.ndarray:
    """The N − 1 interior Chebyshev–Lobatto nodes (zeros of U_{N−1}(2y)):
    the staggered, lower-degree grid of the density (P_N–P_{N−2})."""
    return chebyshev_nodes(N)[1:-1]


def interior_barycentric_weights(N) -> np.ndarray:
    """Barycentric weights for ``interior_nodes(N)``: w_j ∝ (−1)^j sin²(πj/N),
    from 1/U'_{N−1} at its zeros."""
    N = _check_N(N)
    j = np.arange(1, N)
    return (-1.0) ** j * np.sin(np.pi * j / N) ** 2


def barycentric_differentiation(nodes: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """d/dy on arbitrary nodes from barycentric weights (Berrut & Trefethen),
    diagonal by the negative-sum trick."""
    dx = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(dx, 1.0)
    Dm = (weights[None, :] / weights[:, None]) / dx
    np.fill_diagonal(Dm, 0.0)
    np.fill_diagonal(Dm, -Dm.sum(axis=1))
    return Dm


def barycentric_matrix(nodes: np.ndarray, weights: np.ndarray, y) -> np.ndarray:
    """Interpolation matrix from values on ``nodes`` to points ``y``."""
    y = np.atleast_1d(np.asarray(y, dtype=float))
    diff = y[:, None] - nodes[None, :]
    exact = diff == 0
    diff[exact] = 1.0
    K = weights[None, :] / diff
    K /= K.sum(axis=1)[:, None]
    rows, cols = np.nonzero(exact)
    K[rows] = 0.0
    K[rows, cols] = 1.0
    return K
