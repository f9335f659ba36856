"""The leading resolved eigenvalue along a sweep of k_x > 0 (``track``), and
the pieces the analyses share: the screen grid, candidate verification at N
and N_check, and following one branch by inverse iteration.

Every k_x gets the whole spectrum on a *screen* — the grid the solve itself
accepts at that k_x (the critical layer (ν/k_x)^{1/3} and the banding mode's
β) — and its least stable eigenvalues are converged at the sweep's N and
checked at N_check.  The dense solve of the whole spectrum costs N³, so
screening on the smallest trusted grid rather than at N is what makes a sweep
cheap; what the screen guarantees and what it does not is in ``track``.
"""
from __future__ import annotations

import numpy as np

from ..solvers.eig import dense_eigvals, nearest_eig, sparse_eigs
from ..solvers.solve import critical_layer_N, family, minimum_N, rate_scale
from .streamwise_base import band_line, banding_beta, continuum_band, grid_floor, off_continuum

RESOLVED = 1e-8     # drift between N and N_check accepted along a k_x sweep
SCREEN_MIN = 32     # the smallest screen grid


def _drift(a, b, scale):
    return abs(a - b) / max(abs(a), 1e-3 * scale)


def screen_N(state, kx: float, N: int, beta: int | None = None) -> int:
    """The screen's grid at k_x: what the solve itself accepts there — the
    critical layer at k_x (``critical_layer_N``) and the banding mode's β
    (``minimum_N``), at least 32 — rounded up to a multiple of 8 (a few
    assembled families per sweep), never above the sweep's N.  The critical
    layer thickens like k_x^{-1/3}, so most of a log-spaced sweep screens on
    a far smaller grid than N.  About a Couette state never below its
    degree + 2 (``streamwise_base.grid_floor``: a coarser grid would truncate
    the base profiles)."""
    n = max(SCREEN_MIN, critical_layer_N(state, kx), minimum_N(beta or 1))
    return int(min(N, max(8 * int(np.ceil(n / 8)), grid_floor(state))))


def _screen(fam, kx, sigma, essential, line, conjugate_pairs):
    """Every eigenvalue of the screen pencil at k_x (dense, eigenvalues only),
    least stable first; the continuous spectrum (Re ω = ω_∞ for the USF, the
    band ``essential`` = (lo, hi) of the local ω_∞ about a Couette state;
    never a resolved mode) dropped, and of each conjugate pair of the real
    form only the member with Im ω ≤ 0 (both have the same growth rate)."""
    lam = off_continuum(dense_eigvals(fam.pencil(kx), sigma), essential, line)
    if conjugate_pairs:
        lam = lam[lam.imag <= 0]
    return lam[np.argsort(-lam.real)]


class _Verifier:
    """Converges a candidate eigenvalue at N by inverse iteration and checks
    it at N_check; remembers what it accepted at this k_x (a candidate that
    converges to an accepted eigenvalue costs one iteration, not two), what
    failed, and the largest distance from a screen candidate to the
    eigenvalue it converged to (the screen's measured error)."""

    def __init__(self, coarse, fine, scale):
        self.coarse, self.fine, self.scale = coarse, fine, scale
        self.accepted, self.failed, self.error = [], [], 0.0

    def __call__(self, guess, x=None, x2=None, screen=True):
        size = max(abs(guess), self.scale)
        try:
            w, xn = nearest_eig(self.coarse, guess + 1e-7 * size, x)
        except (ArithmeticError, RuntimeError):
            # a real candidate equally near both members of a conjugate pair (the screen's
            # two real eigenvalues are N's pair past their collision): a shift off the axis
            try:
                w, xn = nearest_eig(self.coarse, guess + 1e-7 * size - 1e-3j * size, x)
            except (ArithmeticError, RuntimeError):
                if screen:             # an eigenvalue of the screen that N cannot place: counted against the point
                    self.failed.append(complex(guess))
                return None            # a followed branch's prediction with no eigenvalue near it: nothing lost
        if screen:
            self.error = max(self.error, abs(w - guess))
        for m in self.accepted:
            if _drift(w, m[0], self.scale) <= RESOLVED:
                return m
        try:
            w2, x2n = nearest_eig(self.fine, w + 1e-9 * max(abs(w), self.scale), x2)
        except (ArithmeticError, RuntimeError):
            w2, x2n = np.inf, None
        if _drift(w, w2, self.scale) > RESOLVED:
            self.failed.append(complex(w))
            return None
        m = (complex(w), xn, x2n)
        self.accepted.append(m)
        return m


def track(state, kx_values, N: int, method: str = "ultraspherical", dense_every: int = 0, follow: int = 6,
          band=None, stats: dict | None = None):
    """Leading resolved eigenvalue at each k_x > 0 of a sweep.

    What is guaranteed at every k_x: the reported ω is converged at N by
    inverse iteration and reproduced at N_check = N + max(8, N/2) to
    ``RESOLVED`` (1e-8 relative), and it is the least stable of

    * the eigenvalues of a *screen*: the whole spectrum (dense, eigenvalues
      only) on the grid the solve itself accepts at that k_x (``screen_N``:
      the critical layer and the banding β; its dense solve costs (N_s/N)³
      of one at N, a fifth at N_s = 48 against N = 80), whose ``follow``
      least stable members are converged at N and checked at N_check —
      down to ten times the screen's measured error below the leader (the
      first always);
    * the leading branch of the previous k_x, followed by inverse iteration
      from its eigenvectors at both resolutions (so no branch that led is
      dropped between points);
    * every ``dense_every`` points (0, the default: never), also the whole
      spectrum at N itself, its least stable members checked the same way.

    A point is *not resolved* (``resolved`` False, left out of a supremum)
    when no candidate passes the check, or when a candidate whose screen
    growth rate lies above the reported one fails it (an unresolved
    eigenvalue above the leader; the continuous spectrum on Re ω = ω_∞, which
    no grid resolves, excepted).  What is not guaranteed: a mode that the
    screen's grid misplaces by more than the eigenvalue gaps — the sweep's
    callers therefore confirm their maximizer with a whole-spectrum solve at
    N (``streamwise_dominant``), and docs/robustness.md audits the screen
    against the whole spectrum at N at every k_x over random states.

    ``state``: a USF or a steady Couette state (``streamwise_base``).
    ``band``: the state's k_x = 0 result (``streamwise_base.banding``), when
    the caller has it (its β sizes the screen).  ``stats``: a dict that receives the work done
    (screens by grid, dense solves at N, points).  Returns
    (ω, resolved) per k_x."""
    kx_values = np.asarray(kx_values, dtype=float)
    dense_every = int(dense_every)
    if dense_every < 0:
        raise ValueError(f"dense_every must be >= 0 (0: no whole-spectrum solve at N), got {dense_every!r}")
    follow = max(1, int(follow))
    N2 = N + max(8, N // 2)
    fams = (family(method, state, N, streamwise=True), family(method, state, N2, streamwise=True))
    beta = banding_beta(state, band)
    out = np.full(kx_values.size, np.nan + 0j)
    ok = np.zeros(kx_values.size, dtype=bool)
    scale = rate_scale(state)
    essential = continuum_band(state)
    line = band_line(essential, scale)
    pairs = fams[0].phase is not None          # a real form: the spectrum is closed under conjugation
    work = stats if stats is not None else {}
    work.setdefault("screens", {})
    for key in ("dense_N", "points"):
        work.setdefault(key, 0)
    lead, prev = None, None                    # the leading branch (ω, x, x2) at the previous point; its ω before
    sigma = 1e-3 * scale
    for i, kx in enumerate(kx_values):
        check = _Verifier(fams[0].pencil(kx), fams[1].pencil(kx), scale)
        if lead is not None:                   # the followed branch, predicted linearly
            guess = lead[0] if prev is None or i < 2 else lead[0] + (lead[0] - prev) * (kx - kx_values[i - 1]) / (
                kx_values[i - 1] - kx_values[i - 2])
            check(guess, lead[1], lead[2], screen=False)
        ns = screen_N(state, kx, N, beta)
        lists = [_screen(family(method, state, ns, streamwise=True), kx, sigma, essential, line, pairs)]
        work["screens"][ns] = work["screens"].get(ns, 0) + 1
        if dense_every and i % dense_every == 0 and ns < N:
            lists.append(_screen(fams[0], kx, sigma, essential, line, pairs))
            work["dense_N"] += 1
        for lam in lists:
            for j, cand in enumerate(lam[:follow]):
                top = max((m[0].real for m in check.accepted), default=-np.inf)
                if j and cand.real < top - 10.0 * check.error - 1e-8 * scale:
                    break                      # below the leader by more than ten times the screen's error
                check(cand)
        work["points"] += 1
        if not check.accepted:
            lead, prev = None, None
            continue
        best = max(check.accepted, key=lambda m: m[0].real)
        # a candidate that failed the check above the reported leader: an unresolved eigenvalue there
        clean = not any(f.real > best[0].real + 1e-8 * scale for f in check.failed)
        prev = lead[0] if lead is not None else None
        lead = best
        out[i], ok[i] = best[0], clean
        sigma = max(best[0].real, -10 * scale) + 1e-3 * scale
    return out, ok


def follow_branch(pencil, guess, x0, scale):
    """The mode continuing to the pencil's k_x: inverse iteration from the
    previous eigenvector, shifted a little off the predicted eigenvalue."""
    sigma = guess + 1e-7 * max(abs(guess), scale)
    try:
        return nearest_eig(pencil, sigma, x0)
    except (ArithmeticError, RuntimeError):
        lam, Z = sparse_eigs(pencil, 4, sigma, tol=1e-12)
        i = int(np.argmin(np.abs(lam - guess)))
        return lam[i], Z[:, i]
