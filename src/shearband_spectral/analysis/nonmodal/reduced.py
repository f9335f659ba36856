"""Transient growth at k_x = 0 on the cos/sin family, from the 4 × 4 L1.

On the span of the modes of eq. analyticalSol (φ', T' ∝ cos πβ(y + ½),
u', v' ∝ sin πβ(y + ½)) the operator is block diagonal: each β ≥ 1 is the
4 × 4 L1(β) of eq. Qmat acting on (φ1, u1, v1, T1), and the β = 0 block (a
uniform T'; a uniform φ' is the excluded mean-density change) is the scalar
thermal relaxation.  With constant weights cos and sin of different β are
orthogonal and ∫cos² = ∫sin² = ½, so the norm of a combination is Σ_β ‖P X_β‖²
up to a common factor, with P the 4 × 4 factor of the weight matrix, and

    G(t) = max( e^{ω_0 t}, max_{β ≥ 1} ‖P e^{t L1(β)} P⁻¹‖₂ ).

This is exactly what ``transient_growth(..., modes="L1")`` computes from the
wall-bounded pencil's resolved cos/sin modes, obtained here without any grid.

q-scaling.  L1(β) = S⁻¹ L̃(q) S with S = diag(1, H, H, 1), q = πβ/H
(``operators.reduced``), and the energy weights of φ', T' scale as 1/H², so
P S⁻¹ = H⁻¹ P̃ with P̃ free of H: each block's G depends on β and H only
through q, like its eigenvalues.  ``optimum_over_widths`` samples
g(q) = sup_t G_q(t) once per (φ, e) and serves every width.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from ...operators.reduced import homogeneous_modes, reduced_matrix_q
from .norms import energy_norm

Q_GRID = np.geomspace(1e-3, 50.0, 120)
T_SAMPLE = np.geomspace(1e-4, 1e9, 500)       # guide only: the optimum is then polished per block


def scaled_factor(state, norm="energy") -> np.ndarray:
    """P̃ = H · P S⁻¹ (4 × 4, independent of H for the named norms)."""
    nrm = energy_norm(state, norm)
    H = float(state.H)
    return H * nrm.field_factor() @ np.diag([1.0, 1.0 / H, 1.0 / H, 1.0])


def weighted_blocks(state, q, norm="energy") -> np.ndarray:
    """P̃ L̃(q) P̃⁻¹ for each q (shape (..., 4, 4))."""
    P = scaled_factor(state, norm)
    L = reduced_matrix_q(state, q)
    return P @ L @ np.linalg.inv(P)


def block_growth(M: np.ndarray, t: np.ndarray) -> np.ndarray:
    """‖exp(t M_j)‖₂ for blocks M (m, 4, 4) and times t: shape (m, len(t)).
    By the eigendecomposition of each block (4 × 4, distinct eigenvalues
    away from exceptional points; the blocks here are far from defective)."""
    lam, V = np.linalg.eig(M)
    Vi = np.linalg.inv(V)
    t = np.asarray(t, dtype=float)
    out = np.full((M.shape[0], t.size), np.inf)
    with np.errstate(over="ignore", invalid="ignore"):
        E = np.exp(lam[:, None, :] * t[None, :, None])                         # (m, nt, 4)
        P = (V[:, None, :, :] * E[:, :, None, :]) @ Vi[:, None, :, :]
    ok = np.all(np.isfinite(P), axis=(-1, -2)) & np.all(np.abs(E) < 1e150, axis=-1)
    if np.any(ok):
        out[ok] = np.linalg.svd(P[ok], compute_uv=False)[..., 0]       # overflowing (unstable) blocks stay inf
    return out


def reduced_growth(state, t, beta_max: int = 64, norm="energy"):
    """(G(t), β(t)): the growth on the cos/sin family with β ≤ beta_max and
    the β that attains it (0: the uniform-T' block)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    H = float(state.H)
    betas = np.arange(1, int(beta_max) + 1)
    G = block_growth(weighted_blocks(state, np.pi * betas / H, norm), t)          # (nβ, nt)
    g0 = np.exp(homogeneous_modes(state)[-1].real * t)
    j = np.argmax(G, axis=0)
    best = G[j, np.arange(t.size)]
    beta = np.where(best >= g0, betas[j], 0)
    return np.maximum(best, g0), beta


def _block_optimum(M, t_grid):
    """(sup_t G, t at the sup) of one block: grid, then bounded Brent."""
    G = block_growth(M[None], t_grid)[0]
    i = int(np.argmax(G))
    if not np.isfinite(G[i]) or i == t_grid.size - 1:
        return np.inf, np.inf
    if i == 0:
        return float(G[0]), float(t_grid[0])
    lo, hi = t_grid[i - 1], t_grid[i + 1]
    res = minimize_scalar(lambda s: -block_growth(M[None], np.array([s]))[0, 0], bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-9 * hi})
    return (float(-res.fun), float(res.x)) if -res.fun >= G[i] else (float(G[i]), float(t_grid[i]))


def time_grid(M) -> np.ndarray:
    """Times covering every block's transient: from 1e-3 of the fastest
    rate to well past ln(κ)/|Re λ_slowest|, beyond which G < 1."""
    lam = np.linalg.eigvals(M)
    fast = np.max(np.abs(lam))
    slow = np.min(np.abs(lam.real))
    cond = np.linalg.cond(np.linalg.eig(M)[1])
    t_end = max(10.0, 4.0 * np.log(max(cond, np.e))) / max(slow, 1e-300)
    return np.geomspace(1e-3 / fast, min(t_end, 1e12), 800)


def reduced_optimum(state, beta_max: int = 64, norm="energy") -> dict:
    """sup over t > 0 and β ≤ beta_max of the cos/sin-family growth: G_max,
    t_max, beta (inf where some block is unstable)."""
    H = float(state.H)
    best = {"G_max": 1.0, "t_max": 0.0, "beta": 0}
    M = weighted_blocks(state, np.pi * np.arange(1, int(beta_max) + 1) / H, norm)
    for b, Mb in enumerate(M, start=1):
        g, tm = _block_optimum(Mb, time_grid(Mb))
        if g > best["G_max"]:
            best = {"G_max": g, "t_max": tm, "beta": b}
    return best


def optimum_over_widths(state, H, norm="energy", q_grid=Q_GRID):
    """G_max, t_max, β of the cos/sin family for one (φ, e) and many widths:
    g(q) = sup_t G_q(t) is sampled on ``q_grid`` once; for each H the exact
    optimum is taken at the integer β next to the best sampled q = πβ/H (and
    at β = 1, the longest wave, which most often wins)."""
    H = np.atleast_1d(np.asarray(H, dtype=float))
    g = np.max(block_growth(weighted_blocks(state, q_grid, norm), T_SAMPLE), axis=1)
    out = {k: np.empty(H.size) for k in ("G_max", "t_max")}
    out["beta"] = np.empty(H.size, dtype=int)
    for i, h in enumerate(H):
        q_max_here = q_grid[-1]
        allowed = q_grid >= np.pi / h
        cands = {1}
        if np.any(allowed):
            qs = q_grid[allowed][np.argmax(g[allowed])]
            b = qs * h / np.pi
            cands |= {max(1, int(np.floor(b))), max(1, int(np.ceil(b)))}
        cands = {c for c in cands if np.pi * c / h <= q_max_here} or {1}
        res = []
        for c in sorted(cands):
            Mq = weighted_blocks(state, np.array([np.pi * c / h]), norm)[0]
            res.append((*_block_optimum(Mq, time_grid(Mq)), c))
        gbest, tbest, bbest = max(res, key=lambda r: r[0])
        out["G_max"][i], out["t_max"][i], out["beta"][i] = gbest, tbest, bbest
    return out
