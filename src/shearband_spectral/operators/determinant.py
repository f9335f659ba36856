"""The exact k_x = 0 spectrum of the closed channel from its exponential
solutions: symbol, roots, wall matrices and the wall function.

The USF has constant coefficients, so every solution of eq. matevp
(operator eq. Loperator) is a sum of exponentials X_j exp(s_j y), where s_j
are the roots of det(L(s) − ω I) = 0 and X_j its null vectors.  In particle
diameters, Y = H y and σ = s/H, with the fields scaled as
X̃ = (φ'/φ0, H u', H v', T'/T0), the symbol

    L̃(σ) = L̃0 + σ L̃1 + σ² L̃2                                    (1)

holds no H (every registry term has H-power order − 2·diffusive, balanced by
the H of u', v'); H is left only in the walls at Y = ±H/2.  The symbol has
the y → −y parity: L̃(−σ) = S L̃(σ) S, S = diag(1, −1, −1, 1).  So the roots
come in pairs ±σ_j, j = 1, 2, 3, functions of τ = σ² only, and the
solutions split into the class "even" (φ', T' even in y, u', v' odd:
cosh/sinh(σ_j Y)) and "odd" (the opposite).  Each class has three basis
solutions and three wall conditions at Y = H/2 (u' = v' = ∂T'/∂Y = 0, or
zero heat flux ∂(T' + (μ/κ) φ')/∂Y = 0 for ``thermal_wall="flux"``; the
wall at −H/2 follows by symmetry): the 6 × 6 boundary determinant is the
product of two 3 × 3 ones.

τ-pencil.  Writing b̂ = σ (u, v), the null-vector equations become linear in
τ: K(τ) x = (K0(ω) + τ K1) x = 0 with x = (φ, b̂_u, b̂_v, T).  det K(τ) is a
cubic in τ (K1 has the empty φ row: φ' is algebraic), so there are 3 roots
τ_j and, in σ, the 6 of the task; at the ω where the cubic's leading
coefficient vanishes one root runs to infinity (ω_∞, the accumulation point of
L1's eigenvalues).  The wall values of basis solution j are
g(x_j, τ_j) · f(σ_j) with g = (b̂_u, b̂_v, τ T), f = sinh(σH/2)/σ (even class)
or cosh(σH/2) (odd class).  Hence, with Vand the Vandermonde of the τ_j,

    det[g_j f_j] / Vand = W(ω) · Π_j f(σ_j),   W = det[g_j] / Vand          (2)

exactly: **the boundary determinant factorizes**.  Π_j f vanishes iff some
σ_j H = iπβ — the cos/sin family of eq. analyticalSol, L1's eigenvalues
(β even in the even class, odd in the odd class).  W holds no H at all (no
wall position enters it) and is the same for both classes: its zeros are
eigenvalues of every width, each double (one even and one odd eigenfunction).
Those are the wall modes.  W is a polynomial in the coefficients of the cubic
(a symmetric function of the τ_j), computed here without roots by reducing
g(τ) modulo the characteristic cubic (``wall_function``), so coincident roots
(where the exponential basis degenerates and det[g_j f_j] has spurious zeros)
are deflated exactly by the division by Vand.

What the zeros are (docs/wall_modes.md): at ω_w = −φ0 p_φ/(λ + 2η) the v'
row, with φ' from continuity, loses its second derivative, so v' ∝ ∂T'/∂y for
every solution and two wall conditions coincide: with the Dufour term (order
six) a double eigenvalue at every H; without it ω_w is ω_∞.
``operators.wall_modes`` finds every zero of W, so other families would show.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..physics.base_state import USF
from .terms import FIELDS, INDEX, slot_coefficients

EVEN = np.array([f in ("phi", "T") for f in FIELDS])       # φ', T': the cosh class of "even"
PARITIES = ("even", "odd")
_PHI, _U, _V, _T = INDEX["phi"], INDEX["u"], INDEX["v"], INDEX["T"]
_SAME = EVEN[:, None] == EVEN[None, :]


def _check_state(state) -> USF:
    if not isinstance(state, USF):
        raise ValueError(f"state must be a USF, got {type(state).__name__}")
    if not state.scalar:
        raise ValueError(f"state must be a single USF (scalar phi, e, H), got shape {state.shape}")
    return state


def _check_parity(parity: str) -> str:
    if parity not in PARITIES:
        raise ValueError(f"parity must be one of {PARITIES}, got {parity!r}")
    return parity


@dataclass(frozen=True)
class Symbol:
    """L̃(σ) of eq. (1) of the module docstring for one state.

    ``L[k]`` multiplies σ^k; ``scale`` maps fields to the scaled unknowns,
    X̃ = scale · (φ', u', v', T'); ``H`` is the width (only the walls use it).
    ``K0``, ``K1``: the τ-pencil K(τ) = K0 − ω I + τ K1 (module docstring)."""

    L: np.ndarray
    H: float
    scale: np.ndarray
    # r̃ of the thermal wall row ∂(x_T + r̃ x_φ)/∂Y = 0 in the scaled fields:
    # 0 for ∂T'/∂y = 0 (eq. BCsPerturbed), (μ/κ) φ0/T0 for zero heat flux
    wall_phi: float = 0.0

    def __post_init__(self):
        odd_row = ~EVEN[:, None]
        K0 = np.where(_SAME, self.L[0], 0.0) + np.where(~_SAME & ~odd_row, self.L[1], 0.0)
        K1 = np.where(_SAME, self.L[2], 0.0) + np.where(~_SAME & odd_row, self.L[1], 0.0)
        object.__setattr__(self, "K0", K0.astype(complex))
        object.__setattr__(self, "K1", K1.astype(complex))

    def thermal(self, X, axis: int = 0):
        """The thermal wall functional x_T + r̃ x_φ of scaled field vectors
        (fields along ``axis``)."""
        X = np.moveaxis(np.asarray(X), axis, 0)
        return X[_T] + self.wall_phi * X[_PHI] if self.wall_phi else X[_T]

    def matrix(self, sigma) -> np.ndarray:
        """L̃(σ), shape (..., 4, 4) for σ of shape (...)."""
        s = np.asarray(sigma)[..., None, None]
        return self.L[0] + s * self.L[1] + s**2 * self.L[2]

    def pencil(self, omega):
        """(K0 − ω I, K1) of the τ-pencil, the first of shape (..., 4, 4)."""
        w = np.asarray(omega, dtype=complex)[..., None, None]
        return self.K0 - w * np.eye(4), self.K1

    def real_reduced(self, q) -> np.ndarray:
        """The real matrix similar to L̃(iq) (conjugated by diag(1, i, i, 1)):
        L1 of eq. Qmat at wavenumber q = πβ/H, in these units."""
        q = np.asarray(q, dtype=float)[..., None, None]
        sign = np.where(_SAME, 0.0, np.where(EVEN[:, None], -1.0, 1.0))
        return self.L[0] - q**2 * self.L[2] + q * sign * self.L[1]


def symbol(state) -> Symbol:
    """The symbol of a single USF, built only from the registry
    (``terms.slot_coefficients``), so effect switches act on it."""
    _check_state(state)
    H = float(state.H)
    scale = np.array([1.0 / float(state.phi), H, H, 1.0 / float(state.T0)])
    L = np.zeros((3, 4, 4))
    for (eq, field, order, diffusive), coef in slot_coefficients(state).items():
        if order > 2:
            raise ValueError(f"term ({eq}, {field}) of order {order}: the symbol handles derivatives up to 2")
        i, j = INDEX[eq], INDEX[field]
        L[order, i, j] += float(coef) * H ** (order - 2.0 * diffusive) * scale[i] / scale[j]
    # the y -> -y parity the class split relies on: even orders inside a class, odd across
    parity_ok = np.all(L[1][_SAME] == 0) and np.all(L[0][~_SAME] == 0) and np.all(L[2][~_SAME] == 0)
    if not parity_ok:
        raise ValueError("the registry's operator has no y -> -y parity (phi, T even with u, v odd)")
    return Symbol(L, H, scale, float(state.wall_flux_ratio) * float(state.phi) / float(state.T0))


@dataclass(frozen=True)
class Roots:
    """The three roots τ_j = σ_j² (Re σ_j ≥ 0) at ω and their unit null vectors.

    ``X[:, j]`` is the null vector of L̃(σ_j) − ω (scaled fields);
    ``separation`` = min |τ_i − τ_j| / max |τ|: near 0 the exponential basis
    degenerates (``boundary_residual`` then loses its meaning)."""

    omega: complex
    tau: np.ndarray
    sigma: np.ndarray
    X: np.ndarray
    separation: float


def _finite_generalized(K0, K1):
    """(α, β, vr, finite mask) of K0 x = τ (−K1) x with the one infinite
    eigenvalue (the empty φ row of K1) removed."""
    (a, b), vr = sla.eig(K0, -K1, homogeneous_eigvals=True, check_finite=False)
    r = np.abs(b) / np.hypot(np.abs(a), np.abs(b))
    order = np.argsort(r)
    if r[order[1]] < 1e-13:
        raise ValueError("two roots are infinite: omega is where the order of the problem drops "
                         "(the accumulation point)")
    finite = np.ones(4, dtype=bool)
    finite[order[0]] = False
    return a, b, vr, finite


def roots(sym: Symbol, omega) -> Roots:
    """The roots of det(L̃(σ) − ω) = 0 at one ω (QZ of the 4 × 4 τ-pencil) with
    null vectors from the SVD of L̃(σ_j) − ω (robust at σ_j → 0)."""
    omega = complex(omega)
    K0, K1 = sym.pencil(omega)
    a, b, _, finite = _finite_generalized(K0, K1)
    tau = a[finite] / b[finite]
    sigma = np.sqrt(tau.astype(complex))
    _, _, vh = np.linalg.svd(sym.matrix(sigma) - omega * np.eye(4))
    X = vh[:, -1, :].conj().T                                   # (4, 3), unit columns
    big = max(np.max(np.abs(tau)), 1e-300)
    d = np.where(np.eye(3, dtype=bool), np.inf, np.abs(tau[:, None] - tau[None, :]))
    return Roots(omega, tau, sigma, X, float(np.min(d) / big))


def roots_batch(sym: Symbol, omega):
    """(τ, σ, X) for many ω at once, shapes (m, 3), (m, 3), (m, 4, 3): the roots
    from the characteristic cubic (coefficients from nodes of the size of the
    roots) and unit null vectors from batched SVDs.  ``roots`` (QZ) is the
    one-ω reference; this is what residuals of a whole spectrum use."""
    w = np.atleast_1d(np.asarray(omega, dtype=complex))
    rho = np.ones(w.shape)
    for _ in range(2):
        c = characteristic_coefficients(sym, w, rho)
        rho = np.abs(c[:, 0] / c[:, 3]) ** (1 / 3)
        rho = np.where(np.isfinite(rho) & (rho > 0), rho, 1.0)
    companion = np.zeros(w.shape + (3, 3), dtype=complex)
    companion[:, 0, :] = -c[:, [2, 1, 0]] / c[:, 3:4]
    companion[:, 1, 0] = companion[:, 2, 1] = 1.0
    tau = np.linalg.eigvals(companion)
    # two Newton steps on det K(τ) itself (the derivative from the cubic): the
    # companion roots carry the coefficients' error, det K at the root does not
    k = np.arange(1, 4)
    for _ in range(2):
        f = np.linalg.det(sym.K0 + tau[..., None, None] * sym.K1 - w[:, None, None, None] * np.eye(4))
        df = np.sum((k * c[:, 1:4])[:, None, :] * tau[..., None] ** (k - 1), axis=-1)
        tau = tau - np.where(df != 0, f / np.where(df != 0, df, 1.0), 0.0)
    sigma = np.sqrt(tau)
    A = sym.matrix(sigma) - w[:, None, None, None] * np.eye(4)           # (m, 3, 4, 4)
    vh = np.linalg.svd(A)[2]
    X = np.moveaxis(vh[:, :, -1, :].conj(), 1, 2)                         # (m, 4, 3)
    return tau, sigma, X


def boundary_residuals(sym: Symbol, omega, parity) -> np.ndarray:
    """``boundary_residual`` for many (ω, parity) pairs at once."""
    w = np.atleast_1d(np.asarray(omega, dtype=complex))
    parity = np.broadcast_to(np.asarray(parity), w.shape)
    for p in np.unique(parity):
        _check_parity(str(p))
    tau, sigma, X = roots_batch(sym, w)
    z = sigma * sym.H / 2
    f = np.where((parity == "even")[:, None], wall_factor(z, "sinh"), wall_factor(z, "cosh"))
    g = np.stack([X[:, _U], X[:, _V], sigma * sym.thermal(X, 1)], axis=1)           # (m, 3, 3)
    M = g * (f / np.maximum(1.0, np.abs(sigma)))[:, None, :]
    return np.linalg.svd(M, compute_uv=False)[:, -1]


def wall_factor(z, kind: str) -> np.ndarray:
    """sinh(z) or cosh(z) divided by cosh(Re z), Re z ≥ 0, without overflow."""
    a, b = np.real(z), np.imag(z)
    e = np.exp(-2.0 * a - 1j * b)
    sign = -1.0 if kind == "sinh" else 1.0
    return (np.exp(1j * b) + sign * e) / (1.0 + np.exp(-2.0 * a))


def wall_matrix(sym: Symbol, r: Roots, parity: str) -> np.ndarray:
    """3 × 3 wall values (rows H u', H v', ∂(T'/T0)/∂Y at Y = H/2) of the
    class's three basis solutions, each of unit size: unit null vector, the
    exponential divided by its size at the wall, columns by max(1, |σ_j|)."""
    _check_parity(parity)
    f = wall_factor(r.sigma * sym.H / 2, "sinh" if parity == "even" else "cosh")
    g = np.array([r.X[_U], r.X[_V], r.sigma * sym.thermal(r.X)])
    return g * (f / np.maximum(1.0, np.abs(r.sigma)))[None, :]


def boundary_residual(sym: Symbol, omega, parity: str) -> float:
    """Smallest singular value of ``wall_matrix``: how far the best unit
    combination of basis solutions is from meeting the walls (0 at an
    eigenvalue; ≤ ~1.4).  Meaningful while ``roots(...).separation`` is not
    tiny (coincident roots make two columns equal)."""
    r = roots(sym, omega)
    return float(np.linalg.svd(wall_matrix(sym, r, parity), compute_uv=False)[-1])


def relative_residuals(sym: Symbol, omega, parity, h: float = 1e-6):
    """(ε, r) for many (ω, parity): r = ``boundary_residual`` at ω and
    ε = r / (|ω| · slope), slope = r(ω(1 + h)) / (h |ω|), the relative distance
    from ω to the zero of the wall condition (at a simple zero r grows like
    slope · |ω − ω*|).  "ε = 1e-10" means: ω is an eigenvalue to 1e-10 relative."""
    w = np.atleast_1d(np.asarray(omega, dtype=complex))
    parity = np.broadcast_to(np.asarray(parity), w.shape)
    r = boundary_residuals(sym, np.concatenate([w, w * (1 + h)]), np.concatenate([parity, parity]))
    r0, r1 = r[: w.size], r[w.size:]
    return r0 / np.maximum(r1, 1e-300) * h, r0


def boundary_matrix_full(sym: Symbol, omega) -> np.ndarray:
    """The 6 × 6 boundary matrix without the parity split: the six solutions
    X_j e^{σ_j(Y − H/2)} and S X_j e^{−σ_j(Y + H/2)} (each of size ≤ 1 in the
    channel), rows (H u', H v', ∂(T'/T0)/∂Y) at Y = +H/2 then Y = −H/2."""
    r = roots(sym, omega)
    H, s, X = sym.H, r.sigma, r.X
    far = np.exp(-s * H)                        # the other wall
    top = np.array([X[_U], X[_V], s * sym.thermal(X)])
    plus = np.vstack([top, top * far])          # e^{σ(Y − H/2)}: 1 at +H/2
    minus = np.vstack([np.array([-X[_U], -X[_V], -s * sym.thermal(X)]) * far,
                       np.array([-X[_U], -X[_V], -s * sym.thermal(X)])])
    return np.hstack([plus, minus]) / np.maximum(1.0, np.abs(np.concatenate([s, s])))[None, :]


def basis_values(sym: Symbol, r: Roots, parity: str, y) -> np.ndarray:
    """Scaled fields of the class's basis solutions at y (channel units):
    shape (len(y), 4, 3), each exponential divided by its size at the wall."""
    _check_parity(parity)
    Y = sym.H * np.atleast_1d(np.asarray(y, dtype=float))[:, None]
    s = r.sigma[None, :]
    a = np.real(s) * sym.H / 2
    ep, em = np.exp(s * Y - a), np.exp(-s * Y - a)     # |.| ≤ 1 for |Y| ≤ H/2, Re σ ≥ 0
    norm = 1.0 + np.exp(-2 * a)
    ch, sh = (ep + em) / norm, (ep - em) / norm
    cosh_fields = EVEN if parity == "even" else ~EVEN
    return np.where(cosh_fields[None, :, None], ch[:, None, :], sh[:, None, :]) * r.X[None, :, :]


def _wall_parts(sym: Symbol, omega, weight, rho):
    """(W(ω), coefficients c0..c4 of det K(τ)) for an array of ω; ``rho`` (scalar
    or one per ω) is the radius of the τ nodes, best near the size of the roots."""
    w = np.atleast_1d(np.asarray(omega, dtype=complex))
    rho = np.broadcast_to(np.asarray(rho, dtype=float), w.shape)
    n = 5
    nodes = rho[:, None] * np.exp(2j * np.pi * np.arange(n) / n)[None, :]          # (nω, 5)
    K = sym.K0 + nodes[..., None, None] * sym.K1 - w[:, None, None, None] * np.eye(4)  # (nω, 5, 4, 4)
    det = np.linalg.det(K)
    rhs = np.broadcast_to(np.asarray(weight, dtype=complex), K.shape[:-1])[..., None]
    x = det[..., None] * np.linalg.solve(K, rhs)[..., 0]              # adj K · weight
    g = np.stack([x[..., _U], x[..., _V], nodes * sym.thermal(x, -1)], axis=-1)  # (nω, 5, 3)
    powers = rho[:, None] ** np.arange(n)[None, :]
    G = np.fft.fft(g, axis=1) / n / powers[..., None]                 # coefficients of τ^m
    c = np.fft.fft(det, axis=1) / n / powers
    G = np.moveaxis(G, 1, 2).copy()                                    # (nω, 3 rows, 5 coefficients)
    for m in (4, 3):                                                   # g mod χ (χ is a cubic)
        lead = G[:, :, m] / c[:, None, 3]
        G[:, :, m - 3:m + 1] -= lead[..., None] * c[:, None, 0:4]
    return np.linalg.det(G[:, :, :3]), c


def wall_function(sym: Symbol, omega, weight=None, rho: float = 1.0) -> np.ndarray:
    """W(ω) = det[g(x_j, τ_j)] / Vand(τ) of eq. (2), analytic in ω, without roots.

    x(τ) = adj K(τ) · weight (a null vector at every root, polynomial in τ),
    g(τ) = (x_u, x_v, τ x_T) has degree ≤ 4; reduced modulo the characteristic
    cubic χ(τ) = det K(τ) it becomes R(τ) of degree ≤ 2 with R(τ_j) = g(τ_j),
    so W = det of R's 3 × 3 coefficient matrix.  Polynomials come from five
    samples on |τ| = rho (inverse DFT, exact).  W has poles where χ's leading
    coefficient vanishes and zeros where x(τ_j) = 0 for the chosen weight
    (normalization artefacts; ``wall_degeneracy`` has none)."""
    weight = np.eye(4)[_T] if weight is None else weight
    return _wall_parts(sym, omega, weight, rho)[0]


def characteristic_coefficients(sym: Symbol, omega, rho=1.0) -> np.ndarray:
    """c0..c4 of det K(τ) = det(L̃(σ) − ω) = Σ c_m τ^m, shape (nω, 5), from five
    samples on |τ| = rho (scalar or one per ω); c4 = 0 and c3(ω) vanishes where
    the order drops (ω_∞)."""
    w = np.atleast_1d(np.asarray(omega, dtype=complex))
    rho = np.broadcast_to(np.asarray(rho, dtype=float), w.shape)
    nodes = rho[:, None] * np.exp(2j * np.pi * np.arange(5) / 5)[None, :]
    det = np.linalg.det(sym.K0 + nodes[..., None, None] * sym.K1 - w[:, None, None, None] * np.eye(4))
    return np.fft.fft(det, axis=1) / 5 / rho[:, None] ** np.arange(5)[None, :]


def boundary_determinant(sym: Symbol, omega, parity: str, ell=(0.7, 0.4, -0.3, 1.0)) -> complex:
    """Φ(ω) = W(ω) · Π_j f(σ_j H/2) of eq. (2) for one class: analytic in ω, the
    parity's 3 × 3 boundary determinant with the Vandermonde of the roots
    divided out (f = sinh(z)/z·H/2 for "even", cosh(z) for "odd"; both even in
    σ, so the branch of σ_j does not matter).  A root with Re σ_j H/2 > 20 has
    its factor divided by e^{σ_j H/2}/2 (analytic too): no overflow at any H.
    W is the root form (``wall_function_at_roots``, null vectors normalized by
    ``ell``), so the normalization adds poles, not zeros: the zeros of Φ are
    exactly the class's eigenvalues (away from coincident roots)."""
    _check_parity(parity)
    r = roots(sym, omega)
    z = r.sigma * sym.H / 2
    big = z.real > 20
    zs = np.where(big, 0.0, z)
    if parity == "even":
        f = np.where(big, (1 - np.exp(-2 * z)) / np.where(big, z, 1.0),
                     np.where(np.abs(zs) > 1e-8, np.sinh(zs) / np.where(zs == 0, 1.0, zs), 1.0))
    else:
        f = np.where(big, 1 + np.exp(-2 * z), np.cosh(zs))
    return complex(wall_function_at_roots(sym, omega, ell) * np.prod(f))


def accumulation_rate(sym: Symbol) -> float:
    """ω_∞, where the leading coefficient c3(ω) of the characteristic cubic
    vanishes and the problem's order drops from six to four: the accumulation
    point of L1's eigenvalues (q → ∞; −a06/a16 of eq. ai).  K1's φ row is
    empty (φ' is algebraic), so c3 = det of K1 with that row taken from
    K0 − ω I, linear in ω."""
    empty = np.nonzero(~np.any(sym.K1 != 0, axis=1))[0]
    if empty.size != 1:
        raise ValueError("the tau-pencil must have exactly one algebraic row")
    M = sym.K1.copy()
    M[empty[0]] = sym.K0[empty[0]]
    a = np.linalg.det(M)
    M[empty[0], empty[0]] -= 1.0
    b = np.linalg.det(M) - a
    return float(np.real(-a / b))


def wall_degeneracy(sym: Symbol, omega) -> float:
    """Normalization-free form of W(ω) = 0: σ_min/σ_max of the wall functionals
    (u, v, τ T) on the deflating subspace of the three finite roots (ordered
    QZ), where τ acts as the 3 × 3 matrix T.  0 at a wall mode; no artefacts, no
    Vandermonde (coincident roots are fine); holds no H."""
    K0, K1 = sym.pencil(complex(omega))
    _finite_generalized(K0, K1)                            # raises at the accumulation point

    def keep(al, be):                                       # all but the one infinite root
        r = np.abs(be) / np.hypot(np.abs(al), np.abs(be))
        return r > np.min(r)

    AA, BB, al, be, _, Z = sla.ordqz(K0, -K1, sort=keep, output="complex")
    if np.count_nonzero(keep(al, be)) != 3:
        raise ValueError(f"expected three finite roots at omega={omega!r}")
    Z1 = Z[:, :3]
    T = np.linalg.solve(BB[:3, :3], AA[:3, :3])
    M = np.array([Z1[_U], Z1[_V], sym.thermal(Z1) @ T])
    s = np.linalg.svd(M, compute_uv=False)
    return float(s[-1] / s[0])


def wall_function_at_roots(sym: Symbol, omega, ell) -> complex:
    """W(ω) from the roots: det[g(x̂_j, τ_j)] / Vand(τ) with the null vectors x_j
    of K(τ_j) normalized by a fixed functional, x̂ = x/(ell·x).  Analytic in ω
    (a symmetric function of the τ_j; the normalization makes poles, not
    zeros) and accurate when the roots are spread over decades, where the
    coefficient form loses digits; inaccurate only near coincident roots."""
    K0, K1 = sym.pencil(complex(omega))
    a, b, _, finite = _finite_generalized(K0, K1)
    tau = a[finite] / b[finite]
    _, _, vh = np.linalg.svd(K0[None] + tau[:, None, None] * K1[None])
    x = vh[:, -1, :].conj().T
    x = x / (np.asarray(ell) @ x)[None, :]
    g = np.array([x[_U], x[_V], tau * sym.thermal(x)])
    vand = (tau[1] - tau[0]) * (tau[2] - tau[0]) * (tau[2] - tau[1])
    return complex(np.linalg.det(g) / vand)


def wall_mode_eigenvalues(state) -> np.ndarray:
    """The distinct wall-mode eigenvalues of a single USF (each is double: one
    even and one odd eigenfunction, at every width); empty when there are none
    (``operators.wall_modes``)."""
    from .wall_modes import wall_modes
    return np.array([m.omega for m in wall_modes(state)], dtype=complex)
