"""Every wall mode of a USF: the zeros of the H-free wall function W(ω) of
``operators.determinant`` that are eigenvalues of the closed channel.

Enumeration.  W is rational in ω with poles only at the zeros ω_∞ of c3(ω),
the leading coefficient of the characteristic cubic in τ = σ² (where one root
runs to infinity); times (ω − ω_∞)^p, p the pole order there (a winding
number... from the growth of |W| toward ω_∞), it is a polynomial P.  P is sampled on one circle in the complex ω
plane, its coefficients follow by FFT and np.roots gives *all* its zeros:
nothing depends on a starting guess or on a grid in y.  The zero at ω = 0
(the mean-density mode, excluded by mass conservation) is divided out.

Screening and polishing.  A zero of P is a wall mode only if it is a zero of
the normalization-free test ``wall_degeneracy`` (W's adjugate normalization
adds zeros of its own, e.g. ω = +6.8195 at (φ, e) = (0.22, 0.45), which would be a fast-growing mode;
they are not eigenvalues) and no root τ_j vanishes there (τ_j = 0 is the
β = 0 thermal mode ω = −a30, an L1 member).  Candidates are polished by the
secant method on W, whose τ nodes follow the size of the roots at each
iterate (so it keeps its digits when the roots spread over decades).

With the registry's terms there is exactly one wall mode, ω_w of
``momentum_degeneracy_rate``, whenever the Dufour term is on (docs/wall_modes.md
for the derivation and the scan of the model's domain); the enumeration does
not assume it.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from .determinant import _T, _wall_parts, characteristic_coefficients, roots, symbol, wall_degeneracy
from .terms import slot_coefficients

DEGENERACY_TOL = 1e-7       # wall_degeneracy at a polished zero below this: a wall mode


@dataclass(frozen=True)
class WallMode:
    """A wall mode: an eigenvalue at every width, once in each parity class.

    ``sigma`` are the three roots at ω in inverse particle diameters
    (Re σ ≥ 0): the purely imaginary ones are waves through the whole channel
    (wavelength 2π/|σ| diameters), the others wall layers of thickness 1/Re σ.
    ``degeneracy`` is ``wall_degeneracy`` there (0 for an exact zero)."""

    omega: complex
    degeneracy: float
    tau: np.ndarray
    sigma: np.ndarray


def _scales(sym) -> tuple[float, float]:
    """(radius of the ω circle, a first τ size): the rate and root size where
    L̃0 ~ τ L̃2, i.e. every term of the symbol counts."""
    L = sym.L
    tau0 = np.max(np.abs(L[0])) / max(np.max(np.abs(L[2])), 1e-300)
    rate = float(np.max(np.abs(np.linalg.eigvals(sym.matrix(np.sqrt(tau0) * np.array([1.0, 1j]))))))
    return rate, float(tau0)


def _root_size(sym, omega: np.ndarray, tau0: float) -> np.ndarray:
    """|τ1 τ2 τ3|^(1/3) = |c0/c3|^(1/3) at each ω, from a first pass at ``tau0``:
    the coefficient form of W is accurate when its τ nodes are of the size of
    the roots."""
    c = characteristic_coefficients(sym, omega, tau0)
    rho = np.abs(c[:, 0] / c[:, 3]) ** (1 / 3)
    return np.where(np.isfinite(rho) & (rho > 0), rho, tau0)


def _cubic_roots(sym, omega: np.ndarray, tau0: float) -> np.ndarray:
    """The three roots τ_j at each ω (companion matrix of the cubic), shape (m, 3)."""
    c = characteristic_coefficients(sym, omega, _root_size(sym, omega, tau0))
    companion = np.zeros(c.shape[:1] + (3, 3), dtype=complex)
    companion[:, 0, :] = -c[:, [2, 1, 0]] / c[:, 3:4]
    companion[:, 1, 0] = companion[:, 2, 1] = 1.0
    return np.linalg.eigvals(companion)


def _coefficients(samples: np.ndarray):
    """Taylor coefficients (ascending) of a polynomial sampled at the n-th
    roots of unity, trimmed above the noise that a polynomial of degree < n/2
    leaves in the upper half; and the relative trim level."""
    p = np.fft.fft(samples) / samples.size
    big = np.max(np.abs(p))
    if big == 0:
        return np.zeros(0, dtype=complex), 1.0
    noise = np.max(np.abs(p[samples.size // 2:])) / big
    if noise > 1e-6:
        raise ValueError(f"the wall polynomial is not resolved by {samples.size} samples (tail {noise:.1e})")
    trim = max(100 * noise, 1e-14)
    keep = np.nonzero(np.abs(p) > trim * big)[0]
    return p[: keep[-1] + 1], trim


def _poles(sym, rate: float, tau0: float, c3: np.ndarray, weight):
    """Zeros ω_∞ of c3(ω) (from its samples on the circle) and W's pole order
    at each, from how fast |W| grows toward it."""
    coef, _ = _coefficients(c3)
    if coef.size < 2:
        return np.zeros(0, dtype=complex), np.zeros(0, dtype=int)
    k = np.arange(coef.size)
    z = np.roots(coef[::-1]).astype(complex)
    for _ in range(3):                                   # Newton on the polynomial c3
        f = np.sum(coef[None, :] * z[:, None] ** k, axis=1)
        df = np.sum((k[1:] * coef[1:])[None, :] * z[:, None] ** (k[1:] - 1), axis=1)
        z = z - f / df
    w_inf = rate * z
    orders = []
    for w0 in w_inf:
        # |W| ~ ε^-p at distance ε from a pole of order p: two distances give p
        eps = np.array([1e-5, 1e-6]) * max(abs(w0), 1e-3 * rate)
        near = w0 + eps * np.exp(0.3j)
        values = np.abs(_wall_parts(sym, near, weight, _root_size(sym, near, tau0))[0])
        orders.append(max(0, int(np.rint(np.log(values[1] / values[0]) / np.log(10.0)))))
    return w_inf, np.array(orders, dtype=int)


def _candidates(sym, rate: float, tau0: float, n_samples: int) -> np.ndarray:
    """All zeros of P (module docstring) except ω = 0."""
    z = rate * np.exp(2j * np.pi * np.arange(n_samples) / n_samples)
    weight = np.eye(4)[_T]
    W, c = _wall_parts(sym, z, weight, _root_size(sym, z, tau0))
    if not np.max(np.abs(W)) > 0:
        return np.zeros(0, dtype=complex)
    w_inf, orders = _poles(sym, rate, tau0, c[:, 3], weight)
    P = W * np.prod((z[:, None] - w_inf[None, :]) ** orders[None, :], axis=1)
    p, trim = _coefficients(P)
    lowest = np.nonzero(np.abs(p) > trim * np.max(np.abs(p)))[0][0]
    p = p[lowest:]
    return rate * np.roots(p[::-1]) if p.size > 1 else np.zeros(0, dtype=complex)


def _polish(sym, w0: np.ndarray, tau0: float, iterations: int = 8) -> np.ndarray:
    """Secant iteration on W (coefficient form, τ nodes at the size of the roots
    at each iterate: 1e-15 where the root form keeps 1e-13), all starts at
    once; each start's iterate of smallest |W| is returned (the steps wander
    once W is at its round-off floor).  Real starts stay real (W is real on
    the real axis)."""
    real = np.abs(w0.imag) <= 1e-9 * np.abs(w0)
    a = np.where(real, w0.real, w0).astype(complex)

    def f(w):
        v = _wall_parts(sym, w, np.eye(4)[_T], _root_size(sym, w, tau0))[0]
        return np.where(real, v.real, v)

    b = a * (1 + 1e-9)
    fa, fb = f(a), f(b)
    best = np.where(np.abs(fa) <= np.abs(fb), a, b)
    fbest = np.minimum(np.abs(fa), np.abs(fb))
    for _ in range(iterations):
        live = (fb != fa) & np.isfinite(fb)
        step = np.where(live, fb * (b - a) / np.where(live, fb - fa, 1.0), 0.0)
        live &= np.abs(step) <= 1e-3 * np.abs(b)          # no jumps on round-off noise
        live &= np.abs(step) > 4e-14 * np.abs(b)           # converged (the next step is noise)
        if not live.any():
            break
        a, fa = np.where(live, b, a), np.where(live, fb, fa)
        b = np.where(live, b - step, b)
        fb = np.where(live, f(b), fb)
        better = live & (np.abs(fb) < fbest)
        best, fbest = np.where(better, b, best), np.where(better, np.abs(fb), fbest)
    return best


_CACHE: "OrderedDict[tuple, tuple]" = OrderedDict()
CACHE_SIZE = 1024


def wall_modes(state, n_samples: int = 32, sym=None) -> tuple:
    """Every wall mode of a single USF, sorted by decreasing real part.

    Independent of H: the wall function holds no width (``operators.determinant``).
    So the result is kept per (φ, e, model, effects) and reused at another
    width — after checking that the symbol in particle diameters is the same
    (it holds no H for every registry term; a term that did would miss the
    cache instead of giving a wrong answer).  ``sym``: the state's
    ``determinant.symbol`` when the caller has it already."""
    sym = symbol(state) if sym is None else sym
    key = (float(state.phi), float(state.e), state.model, state.effects, state.thermal_wall, n_samples)
    hit = _CACHE.get(key)
    if hit is not None and np.allclose(hit[0], sym.L, rtol=1e-13, atol=0.0):
        _CACHE.move_to_end(key)
        return hit[1]
    found = _wall_modes(sym, n_samples)
    _CACHE[key] = (sym.L, found)
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return found


def clear_cache() -> None:
    _CACHE.clear()


def _wall_modes(sym, n_samples: int) -> tuple:
    rate, tau0 = _scales(sym)
    cand = _candidates(sym, rate, tau0, n_samples)
    cand = cand[np.isfinite(cand) & (np.abs(cand) > 1e-10 * rate)]
    if cand.size:
        # a root τ = 0 there: the β = 0 thermal mode ω = −a30, an L1 member
        tau = _cubic_roots(sym, cand, tau0)
        cand = cand[np.min(np.abs(tau), axis=1) > 1e-8 * np.max(np.abs(tau), axis=1)]
    found = []
    for w in (_polish(sym, cand, tau0) if cand.size else cand):
        w = complex(w)
        try:
            degeneracy = wall_degeneracy(sym, w)
            if degeneracy > DEGENERACY_TOL:
                continue                           # a zero of the normalization only
            r = roots(sym, w)
        except (ValueError, np.linalg.LinAlgError):
            continue                               # at the accumulation point: no eigenvalue
        if np.min(np.abs(r.tau)) <= 1e-8 * np.max(np.abs(r.tau)):
            continue
        if any(abs(w - m.omega) <= 1e-9 * max(abs(w), rate) for m in found):
            continue
        found.append(WallMode(w, degeneracy, r.tau, r.sigma))
    return tuple(sorted(found, key=lambda m: (-m.omega.real, -m.omega.imag)))


def momentum_degeneracy_rate(state):
    """ω_w = −c_φv c_vφ / c_vv from the registry (= −φ0 p_φ/(λ + 2η) with every
    term on): the ω at which the v'-momentum row, with φ' from continuity,
    loses its second derivative.  Arrays broadcast.  A wall mode where the
    Dufour slot (T, φ, 2) and the slot (v, T, 1) are nonzero; without the Dufour
    term the problem's order drops there instead (ω_w = ω_∞)."""
    s = slot_coefficients(state)
    c_phi_v = s.get(("phi", "v", 1, False), 0.0)
    c_v_phi = s.get(("v", "phi", 1, True), 0.0)
    return -c_phi_v * c_v_phi / s[("v", "v", 2, True)]
