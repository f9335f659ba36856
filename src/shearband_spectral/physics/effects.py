"""Effect switches: which physical terms of the perturbation equations
(eq. Loperator) are assembled.

A switched-off term is removed from every operator (analytic L1, the
wall-bounded discretizations, Dedalus, the boundary determinant) and from the
nonlinear right-hand side, because all of them are generated from the one
statement of the equations (``shearband_spectral.equations.statement``).  A
switched-off term keeps its value at the reference USF (zero for all but the
viscous heating), so the USF of eq. baseState stays the base state.
"""
from __future__ import annotations

from dataclasses import dataclass, fields, asdict

EFFECT_NAMES = ("dufour", "dissipation_divergence", "bulk_viscosity", "viscous_heating")


@dataclass(frozen=True)
class Effects:
    """Named switches (all on by default = every term of the variant).

    dufour
        the Dufour-like heat flux μ ∂φ'/∂y (the μ ∂²/∂y² entry of L_41).
    dissipation_divergence
        the first-order dissipation D_1 ∂v'/∂y in the energy equation.
    bulk_viscosity
        the bulk viscosity γ in λ + 2η = γ + η (d = 2) of the v-momentum row.
    viscous_heating
        the perturbed viscous heating of the energy equation: 2η ∂u'/∂y and
        the η_φ φ', η_T T' parts of L_41 and L_44.
    """

    dufour: bool = True
    dissipation_divergence: bool = True
    bulk_viscosity: bool = True
    viscous_heating: bool = True

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, bool):
                raise ValueError(f"effects.{f.name} must be true or false, got {v!r}")

    @classmethod
    def from_mapping(cls, mapping) -> "Effects":
        if mapping is None:
            return cls()
        if isinstance(mapping, Effects):
            return mapping
        unknown = set(mapping) - set(EFFECT_NAMES)
        if unknown:
            raise ValueError(f"unknown effect name(s) {sorted(unknown)}; allowed: {list(EFFECT_NAMES)}")
        return cls(**dict(mapping))

    def as_dict(self) -> dict:
        return asdict(self)

    def enabled(self, name: str | None) -> bool:
        """Whether a term governed by switch ``name`` is on (None: always on)."""
        return True if name is None else bool(getattr(self, name))
