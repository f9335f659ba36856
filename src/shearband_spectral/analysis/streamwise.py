"""Which perturbation grows first: the banding mode (k_x = 0) or a streamwise-
varying one (k_x ≠ 0)?

``streamwise_dominant`` finds sup over k_x ∈ [0, k_x,max] of the leading growth
rate.  k_x = 0 is the paper's problem, solved exactly over β (L1,
``analysis.dominant``).  For k_x > 0 the base flow u0 = y advects the
perturbation and only the wall-bounded operator answers: the leading mode is
followed along a grid of k_x by continuation (each solve is a sparse
shift-invert about the previous leading eigenvalue, with a dense solve every
``dense_every`` points so that no other branch overtakes unseen), the maximum
is polished by Brent's method, and the winner is solved once more with every
check (resolution, second discretization).

Two parts of the k_x ≠ 0 spectrum are not isolated modes, and the result says
when one of them is the supremum:

* the long-wave density mode: at k_x = 0 the walls conserve the mean of φ'
  (ω = 0, excluded); for k_x → 0⁺ that mode continues as ω ≈ −D k_x² + …,
  so every stable state has sup_{k_x > 0} Re ω = 0⁻, approached but never
  attained (``long_wave_limit``);
* the continuous spectrum of the undiffused density equation: the segment
  Re ω = ω_∞ (the accumulation point of L1, −φ0(p_φκ − p_Tμ)/(κ(λ + 2η))),
  Im ω ∈ [−k_x/2, k_x/2] (``essential_spectrum``).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from .._validation import positive_int, real_array
from ..operators.supremum import accumulation_point
from ..physics.base_state import USF
from ..solvers.eig import dense_eigs, dense_eigvals, nearest_eig, sparse_eigs
from ..solvers.solve import CrossCheckWarning, critical_layer_N, family, minimum_N, rate_scale, solve
from .dominant import dominant

KINDS = ("banding", "stationary", "travelling", "stable")
MAX_N = 512            # the finest grid a k_x sweep refines to on its own


def default_N(state, kx_max: float, beta: int | None) -> int:
    """Resolution for a k_x sweep up to kx_max: the banding mode's β and the
    critical layer at kx_max, with a 30 % margin; even.  Points the sweep
    cannot resolve at this N are reported (``resolved``), not used."""
    n = max(minimum_N(beta or 1), int(np.ceil(1.3 * critical_layer_N(state, kx_max))), 48)
    return int(n + n % 2)


def essential_spectrum(state, kx: float):
    """(Re ω, Im range) of the continuous spectrum at k_x: the undiffused
    density equation (∂/∂t + i k_x y) φ' = −φ0 ∇·u' + … has singular
    solutions φ' = δ(y − y0); the pressure they exert compresses the flow at
    the rate that makes Re ω = ω_∞, the accumulation point of L1."""
    return accumulation_point(state), (-abs(kx) / 2.0, abs(kx) / 2.0)


@dataclass
class StreamwiseDominant:
    """The least stable perturbation over k_x ∈ [0, kx_max].

    Attributes
    ----------
    omega, kx
        The supremum of the growth rate and where it is attained.
    phase_speed
        −Im ω / k_x (NaN at k_x = 0).
    stationary
        Im ω = 0 (within tolerance).
    kind
        "banding" (k_x = 0 wins, ω_r > 0), "stationary" or "travelling"
        (a k_x > 0 mode wins, ω_r > 0), or "stable" (ω_r ≤ 0 everywhere).
    spectrum
        The checked ``Spectrum`` at the maximizer.
    banding
        The k_x = 0 result (``dominant``).
    kx_grid, omega_grid, resolved
        The leading eigenvalue along the continuation and whether each
        passed the resolution check.
    long_wave_limit
        True when the supremum over k_x > 0 is the neutral long-wave density
        mode (Re ω → 0⁻ as k_x → 0⁺, not attained).
    """

    omega: complex
    kx: float
    phase_speed: float
    stationary: bool
    kind: str
    spectrum: object
    banding: object
    kx_grid: np.ndarray
    omega_grid: np.ndarray
    resolved: np.ndarray
    N: int
    method: str
    long_wave_limit: bool = False
    essential: float = np.nan
    notes: list = field(default_factory=list)

    def summary(self) -> dict:
        return {"omega": {"re": float(self.omega.real), "im": float(self.omega.imag)}, "kx": float(self.kx),
                "phase_speed": None if np.isnan(self.phase_speed) else float(self.phase_speed),
                "stationary": bool(self.stationary), "kind": self.kind, "N": int(self.N), "method": self.method,
                "long_wave_limit": bool(self.long_wave_limit), "essential_spectrum_re": float(self.essential),
                "crosscheck_ok": None if self.spectrum is None else bool(self.spectrum.crosscheck_ok),
                "notes": list(self.notes)}


RESOLVED = 1e-8     # drift between N and N_check accepted along a k_x sweep


def _drift(a, b, scale):
    return abs(a - b) / max(abs(a), 1e-3 * scale)


def _resolved_modes(fams, kx, sigma, scale, essential, m, vectors=True):
    """The m least stable eigenpairs at k_x that the finer grid reproduces —
    a dense solve at N, each candidate checked at N_check by inverse iteration
    from it — and whether the set is *clean*: no unresolved eigenvalue lies
    above its leader (other than the continuous spectrum on Re ω = ω_∞, which
    no grid resolves)."""
    coarse = fams[0].pencil(kx)
    lam = dense_eigvals(coarse, sigma)
    order = np.argsort(-lam.real)
    fine = fams[1].pencil(kx)
    picked, clean = [], True
    line = 0.1 * max(abs(essential), 1e-3 * scale)
    for i in order[: max(4 * m, 16)]:
        if abs(lam[i].real - essential) <= line:
            continue                       # the continuous spectrum: never a resolved mode
        shift = lam[i] + 1e-9 * max(abs(lam[i]), scale)
        try:
            w, x = nearest_eig(coarse, shift) if vectors else (lam[i], None)
            w2, x2 = nearest_eig(fine, shift)
        except ArithmeticError:
            w, w2 = lam[i], np.inf
        if _drift(w, w2, scale) <= RESOLVED:
            picked.append((w, x, x2))
            if len(picked) == m:
                break
        elif not picked:
            clean = False                  # an unresolved eigenvalue above the leader
    return picked, clean


def _follow(pencil, guess, x0, scale):
    """The mode continuing to the pencil's k_x: inverse iteration from the
    previous eigenvector, shifted a little off the predicted eigenvalue."""
    sigma = guess + 1e-7 * max(abs(guess), scale)
    try:
        return nearest_eig(pencil, sigma, x0)
    except ArithmeticError:
        lam, Z = sparse_eigs(pencil, 4, sigma, tol=1e-12)
        i = int(np.argmin(np.abs(lam - guess)))
        return lam[i], Z[:, i]


def track(state, kx_values, N: int, method: str = "ultraspherical", dense_every: int = 1, follow: int = 3):
    """Leading eigenvalue along increasing k_x > 0 by continuation.

    Every ``dense_every`` points (default: every point) a dense solve at N
    selects the ``follow`` least stable modes that N_check = N + max(8, N/2)
    reproduces; in between they are followed by inverse iteration from their
    previous eigenvectors at both resolutions.  Following alone is fast but can
    miss a branch that rises from deeper in the spectrum between dense points
    (seen: a travelling wave at (0.8, 0.6, 160) emerging near k_x ≈ 1), which
    is why the default looks at the whole spectrum at every k_x.  Returns (ω, resolved): the least stable followed mode
    at each k_x and whether it passed the check (at the dense points also that
    no unresolved eigenvalue lies above it)."""
    N2 = N + max(8, N // 2)
    fams = (family(method, state, N, streamwise=True), family(method, state, N2, streamwise=True))
    kx_values = np.asarray(kx_values, dtype=float)
    out = np.full(kx_values.size, np.nan + 0j)
    ok = np.zeros(kx_values.size, dtype=bool)
    scale = rate_scale(state)
    essential = accumulation_point(state)
    modes, last = [], {}          # followed (ω, vector at N, vector at N2); previous ω per branch
    for i, kx in enumerate(kx_values):
        if not modes or i % dense_every == 0:
            # a real shift keeps the dense solve in real arithmetic (real form of the USF operator)
            sigma = 1e-3 * scale if not modes else max(m[0].real for m in modes)
            modes, clean = _resolved_modes(fams, kx, sigma, scale, essential, follow, vectors=dense_every > 1)
            last = {}
            if modes:
                out[i], ok[i] = modes[0][0], clean
            continue
        kept = []
        coarse, fine = fams[0].pencil(kx), fams[1].pencil(kx)
        for b, (w0, x, x2) in enumerate(modes):
            guess = w0 if b not in last else w0 + (w0 - last[b]) * (kx - kx_values[i - 1]) / (
                kx_values[i - 1] - kx_values[i - 2])
            w, xn = _follow(coarse, guess, x, scale)
            w2, x2n = _follow(fine, w, x2, scale)
            if _drift(w, w2, scale) <= RESOLVED:
                kept.append(((w, xn, x2n), w0))
        if not kept:                 # every branch lost: re-select at the next point
            modes = []
            continue
        kept.sort(key=lambda t: -t[0][0].real)
        modes = [k[0] for k in kept]
        last = {b: k[1] for b, k in enumerate(kept)}
        out[i], ok[i] = modes[0][0], True
    return out, ok


def _check_kx_max(kx_max):
    v = float(real_array("kx_max", kx_max))
    if not v > 0:
        raise ValueError(f"kx_max must be > 0 (k_x = 0 is always included), got {kx_max!r}")
    return v


def streamwise_dominant(state, kx_max=None, N: int | None = None, method: str = "ultraspherical", *,
                        n_kx: int = 128, kx_min: float | None = None, dense_every: int = 1, follow: int = 6,
                        check: bool = True) -> StreamwiseDominant:
    """sup over k_x ∈ [0, kx_max] of the leading growth rate of a USF.

    Parameters
    ----------
    state : USF
    kx_max : float, optional
        Largest streamwise wavenumber (in units of 1/h, the channel width).
        Default: min(H/2, 10): no shorter wavelength than 4π particle
        diameters (the continuum description is not meant to go further), and
        at most 10 (wavelengths down to 0.6 h), past which every state we
        scanned is strongly damped (docs/streamwise.md); the grid needed grows
        like kx_max^{1/3} H^{2/3}.
    N : int, optional
        Chebyshev degree (default ``default_N``); a value below what the
        critical layer at kx_max needs is an error naming the minimum.
    method : wall-bounded discretization for k_x > 0.
    n_kx : number of k_x grid points on (0, kx_max]: half log-spaced from
        kx_min (default kx_max·1e-4), half evenly spaced — the unstable windows
        of k_x > 0 branches can be narrow (0.05 wide at (0.3, 0.6, 160)), and
        every local maximum is polished by Brent's method.  A window narrower
        than the spacing can still be missed: the supremum is over the grid.
    dense_every, follow : the whole spectrum (dense solve, checked at N_check)
        every ``dense_every`` points (default: every point), the ``follow``
        least stable modes followed in between (``track``).  Following alone
        is faster but missed branches that rise from deeper in the spectrum
        between dense points (a stationary mode growing at 0.021 at
        (0.6, 0.6, 80), k_x = 0.84, behind one decaying at −0.14).
    check : solve the maximizer once more with the full checks (resolution,
        second discretization); the result's ``spectrum``.
    """
    if not isinstance(state, USF) or not state.scalar:
        raise ValueError(f"state must be a single USF, got {state!r}")
    H = float(state.H)
    kx_max = _check_kx_max(min(H / 2, 10.0) if kx_max is None else kx_max)
    n_kx = positive_int("n_kx", n_kx, minimum=4)
    kx_min = kx_max * 1e-4 if kx_min is None else float(real_array("kx_min", kx_min))
    if not 0 < kx_min < kx_max:
        raise ValueError(f"kx_min must lie in (0, kx_max={kx_max:g}), got {kx_min!r}")
    band = dominant(state)
    need = critical_layer_N(state, kx_max)
    if N is None:
        N = default_N(state, kx_max, band.beta)
    elif N < need:
        raise ValueError(f"N={N} is too small for kx_max={kx_max:g} at H={H:g}: the critical layer "
                         f"(ν/k_x)^(1/3) needs N >= {need}")
    grid = np.unique(np.concatenate([np.geomspace(kx_min, kx_max, n_kx - n_kx // 2),
                                     np.linspace(kx_max / (n_kx // 2), kx_max, n_kx // 2)]))
    n_kx = grid.size
    notes = []
    for attempt in range(4):
        omega_grid, resolved = track(state, grid, N, method, dense_every, follow)
        if np.all(resolved) or N >= MAX_N:
            break
        notes.append(f"N={N} left {np.count_nonzero(~resolved)} of {n_kx} k_x points unresolved; refined")
        N = min(MAX_N, int(1.5 * N) + (int(1.5 * N) % 2))
    if not np.any(resolved):
        raise ValueError(f"no resolved mode on the k_x grid at N={N} for {state!r}; increase N")
    if not np.all(resolved):
        notes.append(f"{np.count_nonzero(~resolved)} of {n_kx} k_x points had no resolved leading mode at N={N} "
                     "(left out of the supremum)")
    g = np.where(resolved, omega_grid.real, -np.inf)
    i = int(np.argmax(g))
    kx_star, w_star = float(grid[i]), complex(omega_grid[i])
    # polish every local maximum (the branches leading in different windows)
    peaks = [j for j in range(1, n_kx - 1) if resolved[j - 1] and resolved[j + 1] and g[j] >= g[j - 1]
             and g[j] >= g[j + 1]]
    peaks = sorted(peaks, key=lambda j: -g[j])[:4]
    fam = family(method, state, N, streamwise=True)
    scale = rate_scale(state)
    for j in peaks:
        lam, Z = dense_eigs(fam.pencil(grid[j]), omega_grid[j])
        x0 = Z[:, int(np.argmin(np.abs(lam - omega_grid[j])))]
        w0 = complex(omega_grid[j])
        # bounded Brent: the grid values beside a peak may belong to other branches,
        # so the followed branch need not be bracketed by them
        res = minimize_scalar(lambda k: -_follow(fam.pencil(k), w0, x0, scale)[0].real,
                              bounds=(grid[j - 1], grid[j + 1]), method="bounded", options={"xatol": 1e-10})
        if -res.fun > w_star.real:
            kx_star = float(res.x)
            w_star = complex(_follow(fam.pencil(kx_star), w0, x0, scale)[0])
            i = j
    # the long-wave density mode: sup approached as k_x → 0⁺
    long_wave = i == 0 and abs(omega_grid[0]) < 1e-2 * rate_scale(state) and omega_grid[0].real < 0
    essential = accumulation_point(state)
    banding_wins = band.omega.real >= w_star.real
    spec = None
    if banding_wins:
        kx_star, w_star, kind = 0.0, complex(band.omega), "banding"
        if check and band.beta is not None:
            spec = _checked(state, 0.0, max(N, minimum_N(band.beta)), method)
    else:
        if check:
            spec = _checked(state, kx_star, N, method, target=w_star)
            j = int(np.argmin(np.abs(spec.eigenvalues - w_star))) if len(spec) else None
            if j is None or abs(spec.eigenvalues[j] - w_star) > 1e-6 * max(abs(w_star), rate_scale(state)):
                notes.append("the continuation's leading mode did not pass the checked solve; increase N")
            else:
                w_star = complex(spec.eigenvalues[j])
        kind = "stationary" if abs(w_star.imag) <= 1e-9 * max(abs(w_star), 1e-12) else "travelling"
    if max(w_star.real, essential) <= 0:
        kind = "stable"
    if essential > w_star.real:
        notes.append(f"the continuous spectrum at Re ω = ω_∞ = {essential:.6g} lies above every mode")
    if long_wave and not banding_wins:
        notes.append("the supremum over k_x > 0 is the neutral long-wave density mode (Re ω → 0⁻ as k_x → 0⁺)")
    phase = np.nan if kx_star == 0 else -w_star.imag / kx_star
    stationary = kx_star == 0 or abs(w_star.imag) <= 1e-9 * max(abs(w_star), 1e-12)
    return StreamwiseDominant(w_star, kx_star, phase, stationary, kind, spec, band, grid, omega_grid, resolved,
                              N, method,
                              long_wave_limit=bool(long_wave and not banding_wins), essential=essential, notes=notes)


def _checked(state, kx, N, method, target=None):
    """The reported mode solved with every check (the cross-check judges the
    leading mode, the one reported)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        return solve(state, N, method, k=8 if target is not None else None, target=target, kx=kx, n_check=1)


def classify(state, **kw) -> str:
    """Which instability comes first at a state: "banding", "stationary",
    "travelling" or "stable" (see ``streamwise_dominant``)."""
    return streamwise_dominant(state, **kw).kind
