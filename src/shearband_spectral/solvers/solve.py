"""``solve``: the wall-bounded eigenproblem of the USF, checked.

Every solve (1) computes at N and at a second resolution N_check and keeps
only the eigenvalues that agree (``solvers.resolution``), (2) labels each kept
mode with its β from the eigenfunction (``solvers.identify``) and (3) compares
the leading modes with the analytic L1 eigenvalues of that β
(``operators.reduced``), recording the worst relative difference; above
``crosscheck_tol`` it warns and marks the result.
"""
from __future__ import annotations

import warnings

import numpy as np

from .._validation import positive_int
from ..operators.collocation import collocation_pencil
from ..operators.pencil import check_N
from ..operators.reduced import dispersion_parts, homogeneous_modes, reduced_eigenvalues
from ..operators.ultraspherical import ultraspherical_pencil
from ..physics.base_state import USF
from .eig import dense_eigs, sparse_eigs
from .identify import identify_modes
from .resolution import drift_ratios
from .spectrum import Spectrum

BUILDERS = {"ultraspherical": ultraspherical_pencil, "collocation": collocation_pencil}
DEDALUS_METHODS = ("dedalus", "dedalus-sparse")
METHODS = tuple(BUILDERS) + DEDALUS_METHODS


class CrossCheckWarning(UserWarning):
    """A solve disagrees with the analytic L1 reduction beyond its tolerance."""


def rate_scale(state) -> float:
    """The spectrum's natural rate a30 = f5 √T0 / φ0 (thermal relaxation of a
    uniform T'), used to judge |ω| near 0 on an absolute footing."""
    return float(dispersion_parts(state, 1)["a30"])


def reference_eigenvalues(state, omega: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """The L1 eigenvalue of mode β nearest each ω (β = 0: the β = 0 block)."""
    ref = np.empty(omega.shape, dtype=complex)
    for b in np.unique(beta):
        sel = beta == b
        cand = homogeneous_modes(state)[-1:] if b == 0 else reduced_eigenvalues(state, int(b))
        ref[sel] = cand[np.argmin(np.abs(omega[sel, None] - cand[None, :]), axis=1)]
    return ref


def _check_state(state):
    if not isinstance(state, USF):
        raise ValueError(f"state must be a USF, got {type(state).__name__}")
    if not state.scalar:
        raise ValueError(f"solve needs a single state (scalar phi, e, H), got shape {state.shape}")


def _eigs(method, state, N, k, sigma):
    if method in DEDALUS_METHODS:
        from ..operators.dedalus_form import dedalus_eigs  # imports Dedalus lazily
        return dedalus_eigs(state, N, k=k, sigma=sigma, sparse=(method == "dedalus-sparse" or k is not None))
    pencil = BUILDERS[method](state, N)
    lam, Z = dense_eigs(pencil, sigma) if k is None else sparse_eigs(pencil, k, sigma)
    return pencil, lam, Z


def solve(state, N: int = 64, method: str = "ultraspherical", k: int | None = None, target=None, *,
          N_check: int | None = None, resolution_tol: float = 1e-8, crosscheck_tol: float = 1e-8,
          min_purity: float = 0.9, n_check: int = 6) -> Spectrum:
    """Eigenvalues of the wall-bounded problem (eq. matevp) for a USF.

    Parameters
    ----------
    state : USF
        A single base state.
    N : int
        Chebyshev degree (N + 1 nodes or coefficients), at least 8.
    method : {"ultraspherical", "collocation", "dedalus", "dedalus-sparse"}
        Discretization.  "ultraspherical" (default) is sparse and well
        conditioned; "collocation" is Chebyshev collocation on grids (its
        round-off grows like N^4); the Dedalus paths need Dedalus installed.
    k : int, optional
        Compute only the k modes nearest ``target`` (sparse shift-invert);
        default: the whole spectrum (dense).
    target : complex, optional
        Shift σ (default 1e-3 a30, just on the unstable side of the neutral
        line, where the leading modes of the USF lie; shift-inverted solves
        are most accurate near σ).
    N_check : int, optional
        Second resolution of the resolution check (default N + max(8, N // 2)).
    resolution_tol : float
        Largest nearest-drift ratio kept.
    min_purity : float
        Modes whose eigenfunction puts less than this share of its energy in
        one β are not resolved sin/cos shapes and are rejected too.
    crosscheck_tol : float
        Largest relative difference to L1 on the ``n_check`` leading modes
        before a ``CrossCheckWarning``.
    """
    _check_state(state)
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    N = check_N(N)
    N2 = check_N(N_check if N_check is not None else N + max(8, N // 2), "N_check")
    if N2 <= N:
        raise ValueError(f"N_check must exceed N={N}, got {N2}")
    if k is not None:
        k = positive_int("k", k, minimum=1)
    scale = rate_scale(state)
    floor = 1e-6 * scale          # |ω| below this is judged absolutely in the cross-check
    drift_floor = 1e-3 * scale    # ... and below this in the resolution check
    # The shift must not sit on an eigenvalue: an LU singular to round-off
    # (e.g. a target equal to the exact dominant ω, or σ = 0 on the neutral
    # curve) ruins the neighbouring modes.  Default: a little to the unstable
    # side of the neutral line; any target is moved by 1e-7 of the rate scale.
    sigma = 1e-3 * scale if target is None else complex(target)
    sigma = complex(sigma) + 1e-7 * max(abs(sigma), scale)
    if sigma.imag == 0:
        sigma = sigma.real
    kk = None if k is None else k + max(4, k // 2)
    pencil, lam, Z = _eigs(method, state, N, kk, sigma)
    _, mu, _ = _eigs(method, state, N2, None if kk is None else kk + 4, sigma)
    order = np.lexsort((-lam.imag, -lam.real))
    lam, Z = lam[order], Z[:, order]
    mu = mu[np.lexsort((-mu.imag, -mu.real))]
    _, near = drift_ratios(lam, mu, drift_floor)
    keep = near <= resolution_tol
    rejected = int(np.count_nonzero(~keep))
    lam, Z, near = lam[keep], Z[:, keep], near[keep]
    beta, purity, fields = identify_modes(pencil, Z)
    sel = np.nonzero(purity >= min_purity)[0]
    rejected += int(purity.size - sel.size)
    if k is not None and sel.size > k:
        sel = sel[np.sort(np.argsort(np.abs(lam[sel] - sigma), kind="stable")[:k])]
    lam, Z, near, beta, purity = lam[sel], Z[:, sel], near[sel], beta[sel], purity[sel]
    fields = {f: v[:, sel] for f, v in fields.items()}

    ref = reference_eigenvalues(state, lam, beta)
    rel = np.abs(lam - ref) / np.maximum(np.abs(ref), floor)
    worst = float(rel[:n_check].max()) if lam.size else np.inf
    missing = _missing_leading(state, lam, N, floor) if k is None else 0
    ok = bool(worst <= crosscheck_tol and missing == 0)
    if not ok:
        why = (f"leading modes differ from L1 by {worst:.3g} (> {crosscheck_tol:g})" if worst > crosscheck_tol
               else f"{missing} L1 mode(s) less stable than the reported leading one were not resolved")
        warnings.warn(f"{method} solve of {state!r} at N={N}: {why}; treat these eigenvalues with care",
                      CrossCheckWarning, stacklevel=2)
    scale_vec = _normalisation(fields)
    return Spectrum(state=state, method=method, N=N, N_check=N2, eigenvalues=lam, beta=beta, purity=purity,
                    reference=ref, relative_difference=rel, crosscheck=worst, crosscheck_ok=ok,
                    crosscheck_tol=crosscheck_tol, rejected=rejected, drift=near, target=sigma, k=k, missing=missing,
                    _vectors=Z, _pencil=pencil, _scale=scale_vec)


def _missing_leading(state, lam, N, floor) -> int:
    """How many L1 eigenvalues (β = 0..N/3, the resolvable range) are less
    stable than the reported leading one but absent from the spectrum: a
    rejected or lost near-neutral mode must never leave a more stable mode
    posing as the dominant one."""
    if lam.size == 0:
        return 1
    from ..operators.reduced import eigenvalues_at_wavenumber
    betas = np.arange(1, max(2, N // 3) + 1)
    ref = eigenvalues_at_wavenumber(state, np.pi * betas / float(state.H)).ravel()
    ref = np.concatenate([ref, homogeneous_modes(state)[-1:]])
    above = ref[ref.real > lam[0].real + floor]
    if above.size == 0:
        return 0
    dist = np.min(np.abs(above[:, None] - lam[None, :]), axis=1)
    return int(np.count_nonzero(dist > 1e-6 * np.maximum(np.abs(above), floor)))


def _normalisation(fields) -> np.ndarray:
    """Per-mode divisor making φ'(−1/2) = 1 (T'(−1/2) = 1 when φ' ≡ 0), from
    the eigenfunctions on the identification grid (row 0 is y = −1/2)."""
    size = {f: np.max(np.abs(v), axis=0) if v.size else np.zeros(v.shape[1]) for f, v in fields.items()}
    total = sum(size.values())
    use_phi = size["phi"] >= 1e-8 * total
    return np.where(use_phi, fields["phi"][0], fields["T"][0]).astype(complex)


def minimum_N(beta: int) -> int:
    """Smallest Chebyshev degree that resolves mode β to near round-off
    (about 2.5 points per half-wavelength beyond a base of 24)."""
    return int(np.ceil(24 + 2.5 * beta))


def mode_eigenvalues(state, beta: int, N: int | None = None, method: str = "ultraspherical", **kw):
    """The wall-bounded eigenvalues identified as mode ``beta`` (up to four),
    computed near L1's eigenvalues of that β with a sparse shift-invert solve.

    N defaults to the minimum that resolves β; a smaller N is an error naming it."""
    beta = positive_int("beta", beta, minimum=1)
    need = minimum_N(beta)
    if N is None:
        N = need
    elif N < need:
        raise ValueError(f"N={N} is too small for mode beta={beta}: the minimum is N={need}")
    ref = reduced_eigenvalues(state, beta)
    target = ref[0].real
    spec = solve(state, N, method=method, k=kw.pop("k", 12), target=target, **kw)
    return spec.eigenvalues[spec.beta == beta], spec
