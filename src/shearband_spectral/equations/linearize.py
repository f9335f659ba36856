"""Symbolic linearisation of the balance laws (``statement``) about an x- and
z-independent base state, for perturbations q'(y) exp(i k_x x + i k_z z + ω t).

About a base state q0(y) = (φ0, u0, v0, T0)(y) (w0 = 0, no x- or
z-dependence), with K = i k_x and Q = i k_z, a flux F(q, ∇q) perturbs as

    δF = Σ_f [∂F/∂f · f' + K ∂F/∂f_x · f' + ∂F/∂f_y · ∂f'/∂y + Q ∂F/∂f_z · f'],

every partial evaluated at the base state.  A piece P ∂_d F becomes P δF
(d = None), K P δF (d = "x"), Q P δF (d = "z") or P ∂/∂y δF (d = "y"); the
last is expanded by the product rule, c ∂^m f' ↦ c ∂^{m+1} f' + (dc/dy) ∂^m f',
where dc/dy is the y-derivative of the coefficient *profile* — computed from
the profile itself (spectrally), never by differentiating the f_i twice.
Each balance law is then divided by its inertia ρ_E(base); its perturbation
adds the named ``inertia`` term −(∂ρ_E/∂φ) φ' S_E / ρ_E², with S_E the
right-hand side at the base state (zero for a steady base state such as the
USF).

The in-plane problem (``spanwise=False``: fields φ, u, v, T; the paper's) is
generated from the restricted terms, the three-dimensional one from every
term with the spanwise velocity w; at k_z = 0 the latter is the former plus
a decoupled w' equation (its u, v, T rows carry w' only through Q).

The result is a list of ``LinearPiece``: (term, equation, field, powers of K
and Q, order in y, coefficient, whether the coefficient profile is
differentiated, whether it carries the H^-2 of a diffusive term).
Everything numerical (``equations.evaluate``) is lambdified from these.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from .cache import disk_cache
from .statement import (ADVECTED, ADVECTED_3D, EQUATIONS, EQUATIONS_3D, FIELDS, FIELDS_3D, INERTIA, H, Term,
                        advection, constitutive, for_dimension, terms, values, x_derivatives, y_derivatives,
                        z_derivatives)

# symbols standing for the base state's f_i(φ0) and ∂f_i/∂φ(φ0)
F_VALUE = {n: sp.Symbol(n) for n in constitutive}
F_SLOPE = {n: sp.Symbol(f"{n}_phi") for n in constitutive}
BASE_SYMBOLS = (tuple(values[f] for f in FIELDS) + tuple(y_derivatives[f] for f in FIELDS)
                + tuple(F_VALUE.values()) + tuple(F_SLOPE.values()))


@dataclass(frozen=True)
class LinearPiece:
    """coefficient · K^kx_power · Q^kz_power · ∂^y_order field' in the equation for ``equation``.

    ``coefficient`` is a sympy expression in ``BASE_SYMBOLS`` (the base state);
    ``differentiated``: the y-derivative of that profile is meant;
    ``diffusive``: the piece carries H^-2 (not included in ``coefficient``);
    the division by the inertia ρ_E is *not* included either (``evaluate``
    applies it), except for the ``inertia`` piece, which is complete."""

    term: str
    equation: str
    field: str
    kx_power: int
    y_order: int
    coefficient: sp.Expr
    differentiated: bool
    diffusive: bool
    effects: tuple[str, ...]
    kz_power: int = 0


def at_base(expr: sp.Expr) -> sp.Expr:
    """Evaluate a pointwise expression at an x- and z-independent base state
    with no spanwise flow: w, w_y → 0, every x- and z-derivative → 0,
    f_i(φ) → f_i, ∂f_i/∂φ → f_i_phi."""
    phi = values["phi"]
    subs = {}
    for n, fn in constitutive.items():
        subs[sp.Derivative(fn(phi), phi)] = F_SLOPE[n]
    expr = expr.subs(subs)
    expr = expr.subs({fn(phi): F_VALUE[n] for n, fn in constitutive.items()})
    expr = expr.subs({**{x_derivatives[f]: 0 for f in FIELDS_3D}, **{z_derivatives[f]: 0 for f in FIELDS_3D},
                      values["w"]: 0, y_derivatives["w"]: 0})
    return sp.expand(expr)


def _flux_variation(flux: sp.Expr, fields):
    """[(field, kx_power, kz_power, inner y-order, coefficient at the base)] of δF."""
    out = []
    for f in fields:
        for sym, a, b, order in ((values[f], 0, 0, 0), (x_derivatives[f], 1, 0, 0), (y_derivatives[f], 0, 0, 1),
                                 (z_derivatives[f], 0, 1, 0)):
            c = at_base(sp.diff(flux, sym))
            if c != 0:
                out.append((f, a, b, order, c))
    return out


def _split_prefactor(prefactor) -> tuple[sp.Expr, bool]:
    """(prefactor without H^-2, whether it carried H^-2)."""
    prefactor = sp.sympify(prefactor)
    if prefactor.has(H):
        rest = sp.expand(prefactor * H**2)
        if rest.has(H):
            raise ValueError(f"prefactor {prefactor} is not c·H^-2")
        return rest, True
    return prefactor, False


def _term_pieces(term: Term, fields) -> list[LinearPiece]:
    out = []
    for piece in term.pieces:
        pre, diffusive = _split_prefactor(piece.prefactor)
        for f, a, b, m, c in _flux_variation(piece.flux, fields):
            c = sp.expand(pre * c)
            mk = lambda a_, m_, dif: LinearPiece(term.name, term.equation, f, a_, m_, c, dif, diffusive,  # noqa: E731
                                                 term.effects, b + (piece.direction == "z"))
            if piece.direction in (None, "z"):
                out.append(mk(a, m, False))
            elif piece.direction == "x":
                out.append(mk(a + 1, m, False))
            else:   # ∂/∂y (c ∂^m f') = c ∂^{m+1} f' + (dc/dy) ∂^m f'
                out.append(mk(a, m + 1, False))
                if c.free_symbols:      # a constant coefficient has no derivative
                    out.append(mk(a, m, True))
    return out


def _advection_pieces(equation: str, fields, spanwise: bool) -> list[LinearPiece]:
    return [LinearPiece("advection", equation, f, a, m, c, False, False, (), b)
            for f, a, b, m, c in _flux_variation(advection(equation, spanwise), fields)]


@lru_cache(maxsize=None)
def linear_pieces(d: int, spanwise: bool = False) -> tuple[LinearPiece, ...]:
    """Every linear piece of every balance law in dimension ``d``, in-plane
    or with the spanwise velocity.  Cached in the process, and on disk
    (``disk_cache``): the sympy derivation takes 1.3 s (in-plane) and 2.2 s
    (three-dimensional) of every fresh process, its unpickling 10 ms."""
    return disk_cache(f"linear_pieces-d{int(d)}-{'3d' if spanwise else '2d'}",
                      lambda: derive_linear_pieces(d, spanwise))


def derive_linear_pieces(d: int, spanwise: bool = False) -> tuple[LinearPiece, ...]:
    """The derivation behind ``linear_pieces`` (sympy, no cache)."""
    fields = FIELDS_3D if spanwise else FIELDS
    advected = ADVECTED_3D if spanwise else ADVECTED
    out = []
    for eq in (EQUATIONS_3D if spanwise else EQUATIONS):
        if eq in advected:
            out += _advection_pieces(eq, fields, spanwise)
        for term in terms(spanwise):
            if term.equation == eq:
                out += _term_pieces(term, fields)
    return tuple(LinearPiece(p.term, p.equation, p.field, p.kx_power, p.y_order,
                             sp.expand(for_dimension(p.coefficient, d)), p.differentiated, p.diffusive, p.effects,
                             p.kz_power)
                 for p in out)


@lru_cache(maxsize=None)
def inertia_factors(d: int, spanwise: bool = False) -> dict:
    """{equation: (ρ_E at the base, ∂ρ_E/∂φ at the base)} as sympy expressions."""
    phi = values["phi"]
    return {eq: (at_base(for_dimension(INERTIA[eq], d)), at_base(sp.diff(for_dimension(INERTIA[eq], d), phi)))
            for eq in (EQUATIONS_3D if spanwise else EQUATIONS)}


@lru_cache(maxsize=None)
def base_fluxes(d: int) -> tuple:
    """[(term, equation, prefactor without H^-2, diffusive, direction, flux at the base)]
    for the right-hand side S_E at the base state (needed by the inertia term;
    the spanwise momentum balance vanishes identically there)."""
    out = []
    for term in terms(False):
        for piece in term.pieces:
            pre, diffusive = _split_prefactor(piece.prefactor)
            out.append((term, term.equation, pre, diffusive, piece.direction, at_base(for_dimension(piece.flux, d))))
    return tuple(out)
