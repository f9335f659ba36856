"""Sparse ultraspherical (Olver–Townsend) operators for Chebyshev-T series on
y ∈ [−1/2, 1/2] (x = 2y ∈ [−1, 1]).

A field is f(y) = Σ_{n<M} a_n T_n(2y).  Differentiation maps T-coefficients
to C^(λ)-coefficients and conversion maps C^(λ) to C^(λ+1); both are banded,
so an equation of differential order K written in the C^(K) basis is a sparse,
well-conditioned matrix whose round-off does not grow like the N^(2K) of
collocation differentiation matrices.

    d^λ T_n / dx^λ = 2^(λ−1) (λ−1)! n C^(λ)_{n−λ}            (λ ≥ 1)
    T_n = (U_n − U_{n−2}) / 2,  T_0 = U_0,  T_1 = U_1 / 2     (S_0)
    C^(λ)_n = λ/(n+λ) (C^(λ+1)_n − C^(λ+1)_{n−2})              (S_λ, λ ≥ 1)
"""
from __future__ import annotations

from functools import lru_cache
from math import factorial

import numpy as np
import scipy.sparse as sp


@lru_cache(maxsize=64)
def derivative(M: int, lam: int) -> sp.csr_matrix:
    """d^λ/dy^λ from T coefficients to C^(λ) coefficients (M × M, includes 2^λ of y = x/2)."""
    if lam == 0:
        return sp.identity(M, format="csr")
    n = np.arange(lam, M)
    vals = 2.0 ** (lam - 1) * factorial(lam - 1) * n * 2.0**lam
    return sp.csr_matrix((vals, (n - lam, n)), shape=(M, M))


@lru_cache(maxsize=64)
def conversion(M: int, lam: int) -> sp.csr_matrix:
    """S_λ: C^(λ) → C^(λ+1) coefficients (λ = 0 means T → U)."""
    n = np.arange(M)
    if lam == 0:
        diag = np.where(n == 0, 1.0, 0.5)
        off = -0.5 * np.ones(M - 2)
    else:
        diag = lam / (n + lam)
        off = -lam / (n[2:] + lam)
    return sp.csr_matrix(sp.diags([diag, off], [0, 2], shape=(M, M)))


@lru_cache(maxsize=64)
def convert(M: int, frm: int, to: int) -> sp.csr_matrix:
    """S_{to−1} ··· S_{frm}: C^(frm) → C^(to) (frm = 0 is the T basis)."""
    out = sp.identity(M, format="csr")
    for lam in range(frm, to):
        out = conversion(M, lam) @ out
    return out.tocsr()


def operator(M: int, order: int, level: int) -> sp.csr_matrix:
    """d^order/dy^order from T coefficients to the C^(level) basis."""
    if order > level:
        raise ValueError(f"derivative order {order} exceeds the equation level {level}")
    return (convert(M, max(order, 0), level) @ derivative(M, order)).tocsr()


def boundary_rows(M: int, order: int) -> np.ndarray:
    """Rows evaluating d^order f/dy^order at y = −1/2 and y = +1/2 (order 0 or 1)."""
    n = np.arange(M)
    if order == 0:
        return np.vstack([(-1.0) ** n, np.ones(M)])
    if order == 1:
        return 2.0 * np.vstack([(-1.0) ** (n + 1) * n**2, n**2.0])
    raise ValueError("only Dirichlet (0) and Neumann (1) boundary rows are needed")


def jacobi(M: int, lam: int) -> sp.csr_matrix:
    """Multiplication by x in the C^(λ) basis (λ ≥ 1), M × M (the last column
    is truncated): x C_n = [(n + 1) C_{n+1} + (n + 2λ − 1) C_{n−1}] / (2(n + λ))."""
    n = np.arange(M)
    sub = (n[:-1] + 1.0) / (2.0 * (n[:-1] + lam))            # row n+1, column n
    sup = (n[1:] + 2.0 * lam - 1.0) / (2.0 * (n[1:] + lam))  # row n−1, column n
    return sp.csr_matrix(sp.diags([sub, sup], [-1, 1], shape=(M, M)))


# up to this size the recurrence runs on dense arrays (vectorized row shifts): measured 4-6x faster than
# the sparse products at every size up to 601 (36.8 against 209 ms at 218, 795 against 2899 ms at 601),
# at 4 arrays of size² numbers (41 MB complex at 800)
DENSE_CLENSHAW = 800


def _multiplication_dense(M, Mp, K, a, lam):
    """The Clenshaw recurrence of ``multiplication`` on dense arrays: X is
    tridiagonal, so X @ B is two shifted, scaled copies of B's rows — O(Mp²)
    per step with no sparse-matrix overhead (the sparse products cost 78 ms
    per coefficient of degree 64 at N = 48, most of a banded state's
    assembly).  The entries are the same sums in the same order."""
    n = np.arange(Mp)
    sub = (n[:-1] + 1.0) / (2.0 * (n[:-1] + lam))            # X[i+1, i]
    sup = (n[1:] + 2.0 * lam - 1.0) / (2.0 * (n[1:] + lam))  # X[i−1, i]
    dtype = np.result_type(a, float)
    b1 = np.zeros((Mp, Mp), dtype=dtype)
    b2 = np.zeros((Mp, Mp), dtype=dtype)
    XB = np.empty_like(b1)
    diag = np.arange(Mp)
    for k in range(K, -1, -1):
        XB[0] = 0.0
        XB[1:] = sub[:, None] * b1[:-1]
        XB[:-1] += sup[:, None] * b1[1:]
        b = (2.0 * (k + lam) / (k + 1.0)) * XB - ((k + 2.0 * lam) / (k + 2.0)) * b2
        b[diag, diag] += a[k]
        b2, b1 = b1, b
    return sp.csr_matrix(b1[:M, :M])


# the operators of T_0 … T_K at size M are kept when they hold at most this many numbers (64 MB)
BASIS_LIMIT = 8_000_000


@lru_cache(maxsize=8)
def _chebyshev_products(M: int, lam: int, K: int) -> np.ndarray:
    """The (K + 1, M, M) operators of multiplication by T_k(2y), k ≤ K, in
    C^(λ): T_{k+1} = 2x T_k − T_{k−1} on the Jacobi operator X at size
    M + K + 1, where the truncated X reproduces each exact product (bandwidth
    k ≤ K) in the leading M × M block, then cut — the whole basis for the cost
    of one Clenshaw recurrence.  Read-only."""
    Mp = M + K + 1
    n = np.arange(Mp)
    sub = (n[:-1] + 1.0) / (2.0 * (n[:-1] + lam))            # X[i+1, i]
    sup = (n[1:] + 2.0 * lam - 1.0) / (2.0 * (n[1:] + lam))  # X[i−1, i]

    def times_x(B):
        out = np.zeros_like(B)
        out[1:] = sub[:, None] * B[:-1]
        out[:-1] += sup[:, None] * B[1:]
        return out

    out = np.empty((K + 1, M, M))
    prev, cur = None, np.eye(Mp)
    for k in range(K + 1):
        out[k] = cur[:M, :M]
        nxt = times_x(cur) if k == 0 else 2.0 * times_x(cur) - prev
        prev, cur = cur, nxt
    out.setflags(write=False)
    return out


def multiplication(M: int, coefficients, lam: int) -> sp.csr_matrix:
    """Multiplication by c(y) = Σ a_k T_k(2y) acting on C^(λ) coefficients
    (λ ≥ 1), M × M, exact in every row for a polynomial of degree < M.

    Clenshaw's recurrence on the Jacobi operator with c expanded in C^(λ):
    B_k = a_k I + (2(k + λ)/(k + 1)) X B_{k+1} − ((k + 2λ)/(k + 2)) B_{k+2},
    c(X) = B_0 (Olver & Townsend, SIAM Review 2013).  Built at size
    M + deg(c) + 1, where the truncated X reproduces the exact product in the
    leading M × M block, then cut to M × M.  Banded with bandwidth deg(c)."""
    if lam < 1:
        raise ValueError("multiplication is built in C^(λ) with λ >= 1")
    a_T = np.atleast_1d(np.asarray(coefficients))
    K = a_T.size - 1
    if K == 0:
        return (a_T[0] * sp.identity(M, format="csr", dtype=a_T.dtype)).tocsr()
    Mp = M + K + 1
    Kb = 16 * (K // 16 + 1) - 1            # the cached basis in steps of 16 degrees (few bases per grid)
    if (Kb + 1) * M * M <= BASIS_LIMIT:
        # c(X) = Σ a_k T_k(X): linear in the coefficients, so one contraction with the cached products
        # (a banded state's assembly spent most of its time in one recurrence per coefficient)
        return sp.csr_matrix(np.tensordot(a_T, _chebyshev_products(M, lam, Kb)[: K + 1], axes=(0, 0)))
    a = convert(K + 2 * lam + 1, 0, lam)[: K + 1, : K + 1] @ a_T      # C^(λ) coefficients of c (same degree)
    if Mp <= DENSE_CLENSHAW:
        return _multiplication_dense(M, Mp, K, a, lam)
    X = jacobi(Mp, lam)
    I = sp.identity(Mp, format="csr", dtype=np.result_type(a, float))
    b1 = sp.csr_matrix((Mp, Mp), dtype=I.dtype)
    b2 = b1
    for k in range(K, -1, -1):
        b = a[k] * I + (2.0 * (k + lam) / (k + 1.0)) * (X @ b1) - ((k + 2.0 * lam) / (k + 2.0)) * b2
        b2, b1 = b1, b
    return b1[:M, :M].tocsr()
