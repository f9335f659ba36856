"""The complete k_x = 0 spectrum of a USF in the closed channel: exact, no grid.

The boundary determinant of the exponential solutions factorizes
(``operators.determinant``): for each parity class it is W(ω) · Π_j f(σ_j H),
so the spectrum is exactly

* the cos/sin family of eq. analyticalSol — L1's four eigenvalues (eq. Qmat)
  for every mode number β = 1, 2, … (β odd: parity "odd", φ', T' odd in y;
  β even: "even") and, for β = 0, the thermal relaxation ω = −a30 (uniform T';
  the mean-density mode ω = 0 is excluded by mass conservation), and
* the wall modes, the zeros of the H-free wall function W
  (``operators.wall_modes``), each once in both classes.

L1 over β is infinite: one branch accumulates at ω_∞ = −a06/a16 as
q = πβ/H → ∞.  As ``analysis.dominant`` does, β runs up to q_max H/π; when the
least stable branch still rises there, the supremum is the unattained ω_∞ and
``at_accumulation_point`` says so (infinitely many L1 eigenvalues then lie just
below ω_∞, above the reported ones' tail).

Every reported eigenvalue carries the relative residual of the wall condition
(``operators.determinant.relative_residuals``) at its own width: the distance
to the nearest zero of the boundary determinant, relative to |ω|.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import in_range, positive_int
from ..operators.determinant import (EVEN, accumulation_rate, basis_values, relative_residuals, roots, symbol,
                                     wall_matrix)
from ..operators.wall_modes import momentum_degeneracy_rate, wall_modes
from ..physics.base_state import USF
from .dominant import Q_MAX, accumulation_point, dominant

_DIRECT = 160          # up to this many β, every L1 matrix is solved; beyond, a log sample first


def _check(state, n, q_max):
    if not isinstance(state, USF):
        raise ValueError(f"state must be a USF, got {type(state).__name__}")
    if not state.scalar:
        raise ValueError(f"state must be a single USF (scalar phi, e, H), got shape {state.shape}")
    n = positive_int("n", n, minimum=1)
    q_max = float(in_range("q_max", q_max, 0.0, np.inf, lo_open=True, hi_open=True,
                           note="largest wavenumber pi*beta/H, inverse particle diameters"))
    return n, q_max


@dataclass
class CompleteSpectrum:
    """The n least stable modes of the exact k_x = 0 spectrum, least stable first.

    ``family`` "L1" (a cos/sin mode, ``beta`` its mode number, 0 for the
    thermal mode) or "wall" (``beta`` None); ``parity`` "even"/"odd" (of φ'
    and T' under y → −y; u', v' have the opposite); ``residual`` the relative
    residual of the wall condition at this width (ε of ``relative_residuals``);
    ``wall_modes`` every wall mode of the state (each listed twice in the
    spectrum, once per parity, when among the n).  ``at_accumulation_point``:
    the least stable L1 branch still rises toward ω_∞ at q_max (the supremum
    over β is not attained).  ``ill_posed``: a diffusivity of the symbol is
    negative (an eigenvalue of L̃2 below zero, e.g. κ < 0 in the kinetic
    variant near its no-USF boundary), so L1's eigenvalues grow like q² without
    bound; the reported ones are those up to q_max."""

    state: USF
    eigenvalues: np.ndarray
    family: np.ndarray
    beta: np.ndarray
    parity: np.ndarray
    residual: np.ndarray
    wall_violation: np.ndarray
    q_max: float
    at_accumulation_point: bool
    accumulation_point: float
    wall_modes: tuple
    ill_posed: bool = False
    _symbol: object = field(repr=False, default=None)

    def __len__(self) -> int:
        return int(self.eigenvalues.size)

    def eigenfunction(self, i: int):
        """Callable ``ef(y)`` -> {"phi", "u", "v", "T"} (complex arrays) of mode i
        at any y in [−1/2, 1/2] (see ``mode_function``)."""
        i = positive_int("i", i, minimum=0)
        if i >= len(self):
            raise ValueError(f"mode index i must be in [0, {len(self)}), got {i!r}")
        return mode_function(self._symbol, self.eigenvalues[i], str(self.parity[i]))

    def wall_eigenfunction(self, k: int = 0, parity: str = "even"):
        """Eigenfunction of wall mode k (of ``wall_modes``, listed or not among
        the n) in the given parity class; see ``mode_function``."""
        k = positive_int("k", k, minimum=0)
        if k >= len(self.wall_modes):
            raise ValueError(f"wall mode index k must be in [0, {len(self.wall_modes)}), got {k!r}")
        return mode_function(self._symbol, self.wall_modes[k].omega, parity)

    def rows(self) -> list[dict]:
        return [{"re": float(w.real), "im": float(w.imag), "family": str(f), "beta": b, "parity": str(p),
                 "residual": float(r)}
                for w, f, b, p, r in zip(self.eigenvalues, self.family, self.beta, self.parity, self.residual)]


def mode_function(sym, omega, parity: str):
    """Callable ``ef(y)`` -> {"phi", "u", "v", "T"} of the eigenvalue ω of one
    parity class: the null vector of its 3 × 3 wall matrix combining the three
    exponentials, each scaled to its size at the wall, so nothing overflows at
    any H.  Normalized as ``Spectrum`` does: φ'(−1/2) = 1, or T'(−1/2) = 1
    where φ' vanishes at the wall."""
    r = roots(sym, omega)
    # the wall matrix's columns carry 1/max(1, |σ_j|) on top of basis_values' scaling
    c = np.linalg.svd(wall_matrix(sym, r, parity))[2][-1].conj() / np.maximum(1.0, np.abs(r.sigma))

    def fields(y):
        y = np.atleast_1d(np.asarray(y, dtype=float))
        if np.any(np.abs(y) > 0.5):
            raise ValueError(f"y must lie in [-1/2, 1/2], got {y[np.abs(y) > 0.5][0]!r}")
        return (basis_values(sym, r, parity, y) @ c) / sym.scale[None, :]

    size = np.max(np.abs(fields(np.linspace(-0.5, 0.5, 65))) * sym.scale)
    wall = fields(-0.5)[0]
    norm = wall[0] if abs(wall[0]) * sym.scale[0] > 1e-8 * size else wall[3]

    def ef(y):
        scalar = np.ndim(y) == 0
        v = fields(y) / norm
        return {f: (v[0, j] if scalar else v[:, j]) for j, f in enumerate(("phi", "u", "v", "T"))}

    return ef


def _l1_at(sym, betas: np.ndarray) -> np.ndarray:
    """L1's four eigenvalues at each β, shape (nβ, 4)."""
    return np.linalg.eigvals(sym.real_reduced(np.pi * betas / sym.H)).astype(complex)


def _leading_l1(sym, n: int, beta_max: int):
    """(ω, β) of the n least stable L1 eigenvalues over β = 1..beta_max, and
    whether the least stable branch still rises at beta_max."""
    if beta_max <= _DIRECT:
        betas = np.arange(1, beta_max + 1)
        w = _l1_at(sym, betas)
    else:
        # exact at a log sample of β; then every β between two samples whose
        # eigenvalues can exceed the n-th largest sampled one is solved too.
        # The real parts are smooth in β and their upper envelope has only
        # convex kinks (a max of smooth branches), so inside an interval it
        # exceeds the larger endpoint by at most ~ its second difference there.
        sample = np.unique(np.concatenate([np.arange(1, 33),
                                           np.rint(np.geomspace(32, beta_max, 128)).astype(int)]))
        ws = _l1_at(sym, sample)
        top = ws.real.max(axis=1)
        level = np.sort(ws.real.ravel())[::-1][min(n, ws.size) - 1]
        d2 = np.abs(np.diff(top, 2))
        curv = np.maximum(np.concatenate([[0], d2, [0]])[:-1], np.concatenate([[0], d2, [0]])[1:])
        hi = np.maximum(top[:-1], top[1:]) + curv
        extra = [np.arange(a + 1, b) for a, b, h in zip(sample[:-1], sample[1:], hi) if b > a + 1 and h >= level]
        betas = np.concatenate([sample] + extra) if extra else sample
        w = np.concatenate([ws, _l1_at(sym, np.concatenate(extra))]) if extra else ws
    tail = w.real.max(axis=1)
    order = np.argsort(betas)
    rising = betas.size > 1 and tail[order[-1]] > tail[order[-2]]
    flat_w, flat_b = w.ravel(), np.repeat(betas, 4)
    keep = np.argsort(-flat_w.real, kind="stable")[:n]
    return flat_w[keep], flat_b[keep], bool(rising)


def _thermal(sym) -> complex:
    """The β = 0 mode: φ', T' uniform, u' = v' = 0; of the two eigenvalues of
    the (φ, T) block of L̃0 the one that is not the mean-density ω = 0."""
    even = np.nonzero(EVEN)[0]
    w = np.linalg.eigvals(sym.L[0][np.ix_(even, even)]).astype(complex)
    return complex(w[np.argmax(np.abs(w))])


def complete_spectrum(state, n: int = 10, q_max: float = Q_MAX) -> CompleteSpectrum:
    """The n least stable eigenvalues of the closed channel at k_x = 0, exact.

    L1 modes for β = 0 … q_max H/π and every wall mode, each with its
    relative residual of the wall condition at the state's own width.  Works at
    any H (nothing is discretized in y).  Ties in the real part are ordered by
    decreasing imaginary part."""
    n, q_max = _check(state, n, q_max)
    sym = symbol(state)
    H = float(state.H)
    walls = wall_modes(state, sym=sym)
    thermal = _thermal(sym)
    extra_w = [thermal] + [m.omega for m in walls for _ in range(2)]
    extra = [("L1", 0, "even")] + [("wall", None, p) for _ in walls for p in ("even", "odd")]
    beta_max = max(1, int(np.ceil(q_max * H / np.pi)))
    w1, b1, rising = _leading_l1(sym, n, beta_max)
    omega = np.concatenate([w1, np.array(extra_w, dtype=complex)])
    family = np.array(["L1"] * w1.size + [e[0] for e in extra], dtype=object)
    beta = np.array([int(b) for b in b1] + [e[1] for e in extra], dtype=object)
    parity = np.array(["odd" if b % 2 else "even" for b in b1] + [e[2] for e in extra], dtype=object)
    order = np.lexsort((-omega.imag, -omega.real))[:n]
    omega, family, beta, parity = omega[order], family[order], beta[order], parity[order]
    eps, violation = relative_residuals(sym, omega, parity.astype(str))
    # ω ~ −q² × (eigenvalues of L̃2) on the three diffusive branches as q → ∞
    ill_posed = bool(np.any(np.linalg.eigvals(sym.L[2]).real < -1e-12 * np.max(np.abs(sym.L[2]))))
    return CompleteSpectrum(state=state, eigenvalues=omega, family=family, beta=beta, parity=parity,
                            residual=eps, wall_violation=violation, q_max=q_max,
                            at_accumulation_point=rising and not ill_posed,
                            accumulation_point=accumulation_rate(sym), wall_modes=walls, ill_posed=ill_posed,
                            _symbol=sym)


@dataclass(frozen=True)
class WallModeReport:
    """Whether a state has wall modes, which, and whether one is its least
    stable mode.

    ``least_stable_l1`` is the largest of ω^d over β ≥ 1 (``analysis.dominant``;
    the accumulation point when the supremum is not attained) and the β = 0
    thermal mode −a30; ``is_least_stable`` compares the least stable wall mode
    with it (real parts); ``margin`` = Re ω_wall − Re least_stable_l1."""

    state: USF
    modes: tuple
    closed_form: float
    dominant: object
    thermal: float
    accumulation_point: float
    least_stable_l1: complex
    is_least_stable: bool
    margin: float

    @property
    def exists(self) -> bool:
        return len(self.modes) > 0

    @property
    def omega(self):
        """The least stable wall mode (None when there is none)."""
        return self.modes[0].omega if self.modes else None


def wall_mode_report(state) -> WallModeReport:
    """Wall modes of a single USF and how they rank against the L1 family
    (where a diffusivity is negative the L1 supremum is infinite and ω^d of
    ``analysis.dominant`` is not its supremum: see ``CompleteSpectrum.ill_posed``)."""
    _check(state, 1, Q_MAX)
    modes = wall_modes(state)
    dom = dominant(state)
    thermal = _thermal(symbol(state)).real
    lead = dom.omega if dom.omega.real >= thermal else complex(thermal)
    margin = (modes[0].omega.real - lead.real) if modes else -np.inf
    return WallModeReport(state=state, modes=modes, closed_form=float(momentum_degeneracy_rate(state)),
                          dominant=dom, thermal=thermal, accumulation_point=accumulation_point(state),
                          least_stable_l1=complex(lead), is_least_stable=bool(modes and margin > 0),
                          margin=float(margin))
