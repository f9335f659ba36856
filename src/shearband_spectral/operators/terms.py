"""The terms of the linearised equations (eq. Loperator), one named piece each.

Every operator of the package (analytic L1, Chebyshev collocation, Dedalus) is
assembled from this single list, so an effect switch removes exactly the same
physics everywhere.

A term contributes ``coefficient * H**(-2 if diffusive else 0) * ∂^order/∂y^order``
applied to ``field`` in the equation for ``equation``; the coefficient is a
function of the base state (``USF``).  Fields are ordered (φ', u', v', T').
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

FIELDS = ("phi", "u", "v", "T")
INDEX = {name: i for i, name in enumerate(FIELDS)}


@dataclass(frozen=True)
class Term:
    name: str
    equation: str
    field: str
    order: int
    diffusive: bool           # carries the 1/H^2 of eq. dimlessBalEqs
    coefficient: Callable     # USF -> array
    effect: str | None = None  # switch in Effects, None = always present


# eq. Loperator, row by row.  λ + 2η = γ + η for d = 2 is split so that the
# bulk-viscosity switch removes γ alone.
TERMS: tuple[Term, ...] = (
    Term("mass_flux", "phi", "v", 1, False, lambda s: -s.phi),
    Term("shear_stress_density", "u", "phi", 1, True, lambda s: s.eta_phi / s.phi),
    Term("shear_viscosity", "u", "u", 2, True, lambda s: s.eta / s.phi),
    Term("mean_shear_advection", "u", "v", 0, False, lambda s: -np.ones_like(s.phi)),
    Term("shear_stress_temperature", "u", "T", 1, True, lambda s: s.eta_T / s.phi),
    Term("pressure_density", "v", "phi", 1, True, lambda s: -s.p_phi / s.phi),
    Term("normal_viscosity", "v", "v", 2, True, lambda s: (s.lam - s.gamma + 2 * s.eta) / s.phi),
    Term("bulk_viscosity", "v", "v", 2, True, lambda s: s.gamma / s.phi, "bulk_viscosity"),
    Term("pressure_temperature", "v", "T", 1, True, lambda s: -s.p_T / s.phi),
    Term("dufour", "T", "phi", 2, True, lambda s: s.mu / s.phi, "dufour"),
    Term("viscous_heating_density", "T", "phi", 0, False, lambda s: s.eta_phi / s.phi, "viscous_heating"),
    Term("dissipation_density", "T", "phi", 0, False, lambda s: -s.D0_phi / s.phi),
    Term("viscous_heating_shear", "T", "u", 1, False, lambda s: 2 * s.eta / s.phi, "viscous_heating"),
    Term("compression_work", "T", "v", 1, False, lambda s: -s.p / s.phi),
    Term("dissipation_divergence", "T", "v", 1, False, lambda s: -s.D1 / s.phi, "dissipation_divergence"),
    Term("conduction", "T", "T", 2, True, lambda s: s.kappa / s.phi),
    Term("viscous_heating_temperature", "T", "T", 0, False, lambda s: s.eta_T / s.phi, "viscous_heating"),
    Term("dissipation_temperature", "T", "T", 0, False, lambda s: -s.D0_T / s.phi),
)

TERM_NAMES = tuple(t.name for t in TERMS)


def active_terms(state) -> tuple[Term, ...]:
    """The terms the state's effects call for (switched-off terms are not
    assembled at all)."""
    return tuple(t for t in TERMS if state.effects.enabled(t.effect))


def slot_coefficients(state) -> dict:
    """Sum of active coefficients per (equation, field, order, diffusive) slot,
    without the H^-2 factor."""
    slots: dict = {}
    for t in active_terms(state):
        key = (t.equation, t.field, t.order, t.diffusive)
        slots[key] = slots.get(key, 0.0) + t.coefficient(state)
    return slots
