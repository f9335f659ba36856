"""Linear stability of a steady band.

Two independent routes for a single-domain band (the generated linear
operator about the band has variable coefficients):

* the pencil (A, B) of the steady problem's own collocation discretization,
  A the Newton Jacobian at the solution (``linear_terms`` about the band on
  the same trial space; k_x = 0, mean-free density) -- cheap, used at every
  point of a branch;
* ``solvers.solve.solve(band.profile, N, method, kx=...)``: the framework's
  resolution-checked solve (default ultraspherical, cross-checked against
  collocation), for k_x = 0 and k_x ≠ 0.

``band_stability`` runs the second and, at k_x = 0, compares its leading
eigenvalues with the first.

A band that crosses φ_f has no linearization of that kind: χ's kink moves
with the perturbation (the Dufour coefficient f4h jumps at φ_f, so the
perturbed heat flux carries a term concentrated at the crossing), which a
linear operator with the one-sided coefficients of the kinked base state
misses.  Both functions refuse such a band; along a branch its stability is
carried by the parity of real eigenvalues through zero (``branch``).  (The
time-stepper's regularisation, χ blended over |φ − φ_f| < δ, would give a
smooth operator, but its steady states need grids that resolve the blend:
at δ = 0.01 and N = 128 the smoothed branch still shows spurious folds where
the band passes through the blend, docs/bands.md.)
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .state import SteadyBand


@dataclass
class BandStability:
    """Spectrum of a band's perturbations ∝ exp(i k_x x + ω t)."""

    kx: float
    N: int
    method: str
    eigenvalues: np.ndarray
    n_unstable: int
    stable: bool
    crosscheck: float = np.nan
    crosscheck_ok: bool = True
    pencil: np.ndarray | None = None           # the steady problem's own operator (k_x = 0)
    pencil_difference: float = np.nan          # max relative difference of the leading modes
    notes: list = field(default_factory=list)

    @property
    def leading(self) -> complex:
        return complex(self.eigenvalues[0])

    def to_dict(self) -> dict:
        from ..._io import _jsonable
        return _jsonable({"kx": self.kx, "N": self.N, "method": self.method, "leading": self.leading,
                          "eigenvalues": self.eigenvalues[:8], "n_unstable": self.n_unstable, "stable": self.stable,
                          "crosscheck": self.crosscheck, "crosscheck_ok": self.crosscheck_ok,
                          "pencil": None if self.pencil is None else self.pencil[:8],
                          "pencil_difference": self.pencil_difference, "notes": self.notes})


def pencil_eigenvalues(band: SteadyBand) -> np.ndarray:
    """Eigenvalues of the steady problem's own k_x = 0 pencil about ``band``,
    least stable first (single-domain bands)."""
    if band.split:
        raise ValueError("a band crossing phi_f has no smooth linearization; use smoothed_stability")
    P = band.problem
    w = np.linalg.eigvals(np.linalg.solve(P.mass_matrix(), P.jacobian(band.z)))
    return w[np.lexsort((-w.imag, -w.real))]


def band_stability(band: SteadyBand, *, kx: float = 0.0, N: int | None = None, method: str = "ultraspherical",
                   k: int | None = None, crosscheck: bool = True, n_compare: int = 3,
                   tol: float = 1e-10) -> BandStability:
    """Stability of a single-domain band by ``solve`` (module docstring).

    ``N`` defaults to the band's own degree (a smaller N truncates the base
    profile and is refused); ``k``: the k modes nearest the default shift
    (sparse), e.g. for k_x ≠ 0."""
    from ...solvers.solve import solve
    if band.split:
        raise ValueError("band_stability needs a band below phi_f (one smooth profile); a band crossing phi_f "
                         "has no smooth linearization: use smoothed_stability")
    N = band.N if N is None else int(N)
    if N < band.N:
        raise ValueError(f"N={N} is below the band's degree {band.N}: the base profile would be truncated")
    spec = solve(band.profile, N=N, method=method, kx=kx, k=k, crosscheck=crosscheck)
    w = spec.eigenvalues
    if not w.size:
        raise ValueError(f"{method} solve about the band at N={N}, kx={kx:g} resolved no eigenvalue (all "
                         f"{spec.rejected} rejected by its resolution check); increase N")
    n = int(np.count_nonzero(w.real > tol))
    out = BandStability(float(kx), N, method, w, n, n == 0, float(spec.crosscheck), bool(spec.crosscheck_ok),
                        notes=list(spec.notes))
    if kx == 0:
        p = pencil_eigenvalues(band)
        m = min(n_compare, len(w))
        d = [np.min(np.abs(p - w[i])) / max(abs(w[i]), 1e-12) for i in range(m)]
        out.pencil = p
        out.pencil_difference = float(max(d)) if d else np.nan
    return out
