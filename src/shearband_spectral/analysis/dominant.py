"""Dominant growth rate ω^d = max_β ω^l(β) (definitions in Sec. Results).

Analytic path.  L1's spectrum depends on β and H only through the wavenumber
q = πβ/H (``operators.reduced``).  So ω^l is one function of q per (φ, e),
evaluated for many β at once as a stack of 4×4 eigenproblems; a sweep over H
reuses it (``growth_rate_map``).  The β searched are 1..B with
q_B = πB/H ≥ ``q_max``; beyond, ω^l(q) approaches the accumulation point
ω_∞ = −a06/a16 of the spectrum (the large-q root of a1 ω + a0 = 0).  When
ω^l still rises at q_max toward a larger ω_∞, the supremum over β is that
limit and is not attained: we report ω_∞ and flag it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..operators.reduced import dispersion_parts, eigenvalues_at_wavenumber

Q_MAX = 50.0          # inverse particle diameters: far beyond any continuum scale
DENSE_BETA_LIMIT = 20000


class DominantMode(tuple):
    """(ω, β) of the least stable mode over all β, unpacks as a pair.

    ``at_accumulation_point`` is True when the supremum over β is the limit
    ω_∞ (q = πβ/H → ∞), not attained by any finite β; then ``beta`` is None.
    ``method`` records the path that produced it."""

    def __new__(cls, omega, beta, at_accumulation_point=False, method="analytic", spectrum=None):
        obj = super().__new__(cls, (omega, beta))
        obj.at_accumulation_point = bool(at_accumulation_point)
        obj.method = method
        obj.spectrum = spectrum
        return obj

    @property
    def omega(self):
        return self[0]

    @property
    def beta(self):
        return self[1]


def accumulation_point(state) -> float:
    """ω_∞ = −a06/a16: where the least stable eigenvalue goes as q → ∞."""
    a = dispersion_parts(state, 1)
    return float(-a["a06"] / a["a16"])


def least_stable(state, beta) -> np.ndarray:
    """ω^l(β): the eigenvalue of L1(β) with the largest real part (complex)."""
    q = np.pi * np.asarray(beta, dtype=float) / float(state.H)
    return eigenvalues_at_wavenumber(state, q)[..., 0]


def _beta_candidates(H: float, q_max: float) -> np.ndarray:
    B = int(np.ceil(q_max * H / np.pi))
    if B <= DENSE_BETA_LIMIT:
        return np.arange(1, B + 1)
    # very wide channels: every β up to the dense limit, then a log grid
    tail = np.unique(np.round(np.geomspace(DENSE_BETA_LIMIT, B, 4000)).astype(np.int64))
    return np.concatenate([np.arange(1, DENSE_BETA_LIMIT), tail])


def dominant_analytic(state, q_max: float = Q_MAX) -> DominantMode:
    if not state.scalar:
        raise ValueError(f"dominant needs a single state, got shape {state.shape}")
    H = float(state.H)
    betas = _beta_candidates(H, q_max)
    wl = least_stable(state, betas)
    i = int(np.argmax(wl.real))
    if betas.size > DENSE_BETA_LIMIT - 1 and i >= DENSE_BETA_LIMIT - 1:
        # refine between the neighbouring log-grid points
        lo, hi = betas[max(i - 1, 0)], betas[min(i + 1, betas.size - 1)]
        fine = np.arange(lo, hi + 1)
        wf = least_stable(state, fine)
        j = int(np.argmax(wf.real))
        betas, wl, i = fine, wf, j
    w_inf = accumulation_point(state)
    rising = i == betas.size - 1 and betas.size > 1 and wl[-1].real > wl[-2].real
    if rising and w_inf > wl[i].real:
        return DominantMode(complex(w_inf), None, True)
    return DominantMode(complex(wl[i]), int(betas[i]), False)


def minimum_N(beta: int) -> int:
    """Smallest Chebyshev degree that resolves mode β to near round-off
    (about 2.5 points per half-wavelength beyond a base of 24)."""
    return int(np.ceil(24 + 2.5 * beta))


def dominant(state, method: str = "analytic", N: int | None = None, **solve_kw) -> DominantMode:
    """(ω^d, β) of a USF.

    ``method="analytic"`` uses L1 over all β (see module docstring); any
    wall-bounded method ("ultraspherical", "collocation", "dedalus", ...)
    solves the full operator and returns its least stable resolved mode.
    For a wall-bounded method N defaults to ``minimum_N`` of the analytic
    dominant β; a given N below that minimum is an error that names it.
    """
    if method == "analytic":
        return dominant_analytic(state)
    from ..solvers.solve import solve
    guide = dominant_analytic(state)
    if guide.beta is None:
        raise ValueError("the supremum over beta is the accumulation point (q -> infinity); "
                         "no finite grid resolves it — use method='analytic'")
    need = minimum_N(guide.beta)
    if N is None:
        N = need
    elif N < need:
        raise ValueError(f"N={N} is too small for the dominant mode beta={guide.beta} of {state!r}: "
                         f"the minimum is N={need}")
    if N <= 160 and "k" not in solve_kw:
        spec = solve(state, N, method=method, **solve_kw)
    else:
        # large grids: the k modes nearest the analytic dominant (shift-invert)
        solve_kw.setdefault("k", 6)
        solve_kw.setdefault("target", guide.omega.real)
        spec = solve(state, N, method=method, **solve_kw)
    return DominantMode(spec.leading, int(spec.beta[0]), False, method, spec)
