"""Numerical values of the generated linear pieces for one base state.

``linear_terms(state)`` turns the symbolic pieces of ``equations.linearize``
into the coefficients of the linear operator

    ∂q'_E/∂t = Σ coefficient(y) · (i k_x)^kx_power · ∂^y_order q'_field / ∂y^y_order,

each a number (uniform base state) or a ``Profile`` (a coefficient varying
across the channel), with H^-2 and the division by the inertia ρ_E included.
Pieces that differ only in their origin inside a term (e.g. the two flux
components) are summed per (term, equation, field, kx_power, y_order).

A base state is anything ``base_values`` understands: the USF (constant φ0,
T0, u0 = y) or a ``physics.ChannelProfile`` (profiles on a Chebyshev grid).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from ..discretization.chebyshev import chebyshev_nodes
from ..discretization.profile import Profile, chop, values_to_coefficients
from .linearize import BASE_SYMBOLS, F_SLOPE, F_VALUE, base_fluxes, inertia_factors, linear_pieces
from .statement import EQUATIONS, FIELDS, H, active, dimension_of

USF_GRID = 8      # the USF's only non-constant base quantity is u0 = y (degree 1)


@dataclass(frozen=True)
class LinearTerm:
    """coefficient · (i k_x)^kx_power · (i k_z)^kz_power · ∂^y_order/∂y^y_order
    of ``field`` in the balance law of ``equation``; ``coefficient`` is a float
    or a ``Profile``."""

    name: str
    equation: str
    field: str
    kx_power: int
    y_order: int
    coefficient: object
    diffusive: bool
    kz_power: int = 0

    @property
    def label(self) -> str:
        return f"{self.name}[{self.field}]"

    @property
    def constant(self) -> bool:
        return not isinstance(self.coefficient, Profile)


@lru_cache(maxsize=None)
def _compiled(expr: sp.Expr):
    return sp.lambdify(BASE_SYMBOLS + (H,), expr, "numpy")


def _call(expr, vals):
    return _compiled(expr)(*vals)


def usf_values(state, y=None) -> tuple:
    """Base-symbol values of a USF in ``BASE_SYMBOLS`` order (u0 = y on the
    grid ``y`` if given; arrays of the state's shape otherwise)."""
    f = state.f
    zero = np.zeros_like(state.phi)
    one = np.ones_like(state.phi)
    u0 = zero if y is None else y
    vals = [state.phi, u0, zero, state.T0, zero, one, zero, zero]
    vals += [getattr(f, n) for n in F_VALUE]
    vals += [getattr(f, n + "_phi") for n in F_VALUE]
    return tuple(vals) + (state.H,)


def base_values(state, n: int | None = None):
    """(grid y, base-symbol values) of a base state; scalars where uniform."""
    if hasattr(state, "base_symbol_values"):
        return state.base_symbol_values(n)
    if not state.scalar:
        raise ValueError(f"the linear operator needs a single state (scalar phi, e, H), got shape {state.shape}")
    y = chebyshev_nodes(USF_GRID if n is None else n)
    vals = tuple(float(v) if np.ndim(v) == 0 else v for v in usf_values(state, y))
    return y, vals


def _profile_derivative(c, n):
    """dc/dy on the grid (0 for a constant)."""
    if np.ndim(c) == 0:
        return 0.0
    return Profile.from_values(c).derivative().values(n)


def _reference_values(state):
    """Base-symbol values of the reference USF (for switched-off terms)."""
    ref = state.reference_usf() if hasattr(state, "reference_usf") else state
    return tuple(float(v) for v in usf_values(ref))


def right_hand_side_at_base(state, y, vals) -> dict:
    """S_E(y) of each balance law at the base state: active terms at the base,
    switched-off terms at their reference-USF value (see ``statement``)."""
    n = len(y) - 1
    ref = None
    S = {eq: 0.0 for eq in EQUATIONS}
    for term, eq, pre, diffusive, direction, flux in base_fluxes(dimension_of(state.model)):
        if direction == "x":
            continue
        on = active(term, state.effects)
        if not on:
            if ref is None:
                ref = _reference_values(state)
            value = _call(flux, ref) if direction is None else 0.0
        else:
            value = _call(flux, vals)
            if direction == "y":
                value = _profile_derivative(value, n)
        scale = float(pre) * (float(vals[-1]) ** -2 if diffusive else 1.0)
        S[eq] = S[eq] + scale * value
    return S


def _as_coefficient(c):
    if np.ndim(c) == 0:
        return float(c) if np.isreal(c) else complex(c)
    prof = Profile.from_values(np.asarray(c))
    return float(prof.coefficients[0]) if prof.is_constant else prof


def _as_coefficients(values: list) -> list:
    """``_as_coefficient`` of each entry, the arrays (values on one grid)
    converted by one DCT per dtype instead of one each (an operator about a
    non-uniform state has about a hundred variable coefficients; their
    one-by-one transforms were most of its evaluation).  The same transform
    column by column, then the same chop."""
    out = [_as_coefficient(c) if np.ndim(c) == 0 else None for c in values]
    for kind in (False, True):
        idx = [i for i, c in enumerate(values) if np.ndim(c) != 0 and np.iscomplexobj(c) == kind]
        if not idx:
            continue
        coeffs = values_to_coefficients(np.stack([np.asarray(values[i]) for i in idx], axis=1))
        for j, i in enumerate(idx):
            prof = Profile(chop(coeffs[:, j]))
            out[i] = float(prof.coefficients[0]) if prof.is_constant else prof
    return out


def linear_terms(state, n: int | None = None, spanwise: bool = False) -> tuple[LinearTerm, ...]:
    """The linear operator about ``state`` (eq. Loperator for the USF at
    k_x = 0), piece by named piece; switched-off terms are absent.
    ``spanwise``: with the spanwise velocity w' and the k_z powers (d = 3).

    About a ``ChannelProfile`` the result is kept on the state, per (n,
    spanwise): one checked solve builds four discretizations about the same
    state (two grids, two methods), and the terms do not depend on the grid.
    A profile is not changed after it is built (its fields are the state)."""
    if hasattr(state, "profiles"):
        kept = state.__dict__.setdefault("_linear_terms", {})
        key = (n, bool(spanwise))
        if key not in kept:
            kept[key] = _linear_terms(state, n, spanwise)
        return kept[key]
    return _linear_terms(state, n, spanwise)


def _linear_terms(state, n, spanwise) -> tuple[LinearTerm, ...]:
    y, vals = base_values(state, n)
    n = len(y) - 1
    inv_H2 = float(vals[-1]) ** -2
    d = dimension_of(state.model)
    if spanwise:
        check_spanwise(state)
    rho = {eq: _call(r, vals) for eq, (r, _) in inertia_factors(d, spanwise).items()}
    acc: dict = {}
    for piece in linear_pieces(d, spanwise):
        if not all(state.effects.enabled(e) for e in piece.effects):
            continue
        c = _call(piece.coefficient, vals)
        if piece.differentiated:
            c = _profile_derivative(c, n)
            if np.ndim(c) == 0 and c == 0:
                continue
        if piece.term != "advection":
            c = c / rho[piece.equation]
        if piece.diffusive:
            c = c * inv_H2
        key = (piece.term, piece.equation, piece.field, piece.kx_power, piece.y_order, piece.diffusive,
               piece.kz_power)
        acc[key] = acc.get(key, 0.0) + c
    # A steady base state (the USF by construction, eq. baseState) has S_E = 0;
    # its round-off residual (η0 − D0 ~ 1e-17) is no term of the operator.
    steady = getattr(state, "steady", True)
    S = right_hand_side_at_base(state, y, vals) if not steady else {}
    for eq, (r, r_phi) in inertia_factors(d, spanwise).items():
        if eq in ("phi", "w") or steady:          # no spanwise base flow: S_w = 0
            continue
        c = -_call(r_phi, vals) * S[eq] / rho[eq] ** 2
        if np.ndim(c) == 0 and c == 0:
            continue
        key = ("inertia", eq, "phi", 0, 0, False, 0)
        acc[key] = acc.get(key, 0.0) + c
    out = []
    for (name, eq, f, b, m, diff, bz), c in zip(acc, _as_coefficients(list(acc.values()))):
        if isinstance(c, Profile) or c != 0:       # an exact zero (e.g. v0_y of the USF) is no term
            out.append(LinearTerm(name, eq, f, b, m, c, diff, bz))
    return tuple(out)


def check_spanwise(state):
    """Perturbations along z need a third dimension: refuse a disk closure."""
    if dimension_of(state.model) != 3:
        raise ValueError(f"spanwise (k_z, w') perturbations need d = 3; {state.model.label} is a d = "
                         f"{state.model.d} closure (disks have no z direction)")


_SLOT_CACHE: dict = {}


def slot_coefficients(state, spanwise: bool = False) -> dict:
    """{(equation, field, y_order, diffusive): coefficient without H^-2} of the
    USF operator at k_x = 0 (uniform, so these are numbers; arrays broadcast
    over a state of any shape).  This is what L1 (eq. Qmat) and the a_ij of
    eq. ai are built from.  ``spanwise``: the keys carry the power of i k_z as
    a fifth entry, (equation, field, y_order, diffusive, kz_power), fields with w.
    A scalar state's are kept (one solve's checks, the β families and the
    supremum over widths evaluate them dozens of times; each evaluation runs
    every closure function)."""
    key = None
    if np.ndim(state.phi) == 0 and np.ndim(state.e) == 0 and np.ndim(state.H) == 0:
        try:
            key = (float(state.phi), float(state.e), float(state.H), state.model, state.effects, bool(spanwise))
            hash(key)
        except TypeError:
            key = None
    if key is not None and key in _SLOT_CACHE:
        return dict(_SLOT_CACHE[key])
    out = _slot_coefficients(state, spanwise)
    if key is not None:
        if len(_SLOT_CACHE) > 256:
            _SLOT_CACHE.clear()
        _SLOT_CACHE[key] = out
    return dict(out)


def _slot_coefficients(state, spanwise: bool = False) -> dict:
    vals = usf_values(state)
    d = dimension_of(state.model)
    if spanwise:
        check_spanwise(state)
    out: dict = {}
    for piece in linear_pieces(d, spanwise):
        if piece.kx_power != 0 or piece.differentiated:
            continue          # uniform base: profile derivatives vanish
        if not all(state.effects.enabled(e) for e in piece.effects):
            continue
        c = _call(piece.coefficient, vals)
        if piece.term != "advection":
            c = c / _call(inertia_factors(d, spanwise)[piece.equation][0], vals)
        key = (piece.equation, piece.field, piece.y_order, piece.diffusive) + ((piece.kz_power,) if spanwise else ())
        out[key] = out.get(key, 0.0) + c * np.ones(np.shape(state.phi))
    return {k: v for k, v in out.items() if np.any(v != 0)}


def terms_in_use(state) -> tuple[str, ...]:
    """Names of the terms acting in the linear operator about ``state``."""
    return tuple(dict.fromkeys(t.name for t in linear_terms(state)))


__all__ = ["LinearTerm", "linear_terms", "slot_coefficients", "base_values", "usf_values",
           "right_hand_side_at_base", "terms_in_use", "check_spanwise", "FIELDS"]
