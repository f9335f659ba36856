"""Pair correlation function at contact for hard disks (eq. eqn:chi_T).

Torquato's form: the Henderson-like fluid branch ``(1 - 7φ/16)/(1 - φ)^2`` for
``φ < φ_f`` and a free-volume branch that diverges at random close packing
``φ_c`` for ``φ_f <= φ <= φ_c``.  The two branches are continuous at ``φ_f`` but
their slopes are not, so ``dχ/dφ`` jumps there; at ``φ = φ_f`` exactly we return
the dense-branch (right-hand, one-sided) derivative, matching the closed
interval ``φ_f <= φ`` of eq. eqn:chi_T.

All functions accept complex ``phi`` (branch chosen on the real part) so that
the complex-step derivative of every quantity built on χ is exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import in_range, real_array

PHI_FREEZING = 0.69
PHI_CLOSE_PACKING = 0.82


@dataclass(frozen=True)
class PairCorrelation:
    """χ(φ) of eq. eqn:chi_T with freezing fraction ``phi_f`` and random
    close packing ``phi_c`` (defaults 0.69 and 0.82, hard disks)."""

    phi_f: float = PHI_FREEZING
    phi_c: float = PHI_CLOSE_PACKING

    def __post_init__(self):
        phi_f = float(real_array("phi_f", self.phi_f))
        phi_c = float(in_range("phi_c", self.phi_c, 0.0, 1.0, lo_open=True, hi_open=False))
        in_range("phi_f", phi_f, 0.0, phi_c, lo_open=True, hi_open=True, note="0 < phi_f < phi_c")
        object.__setattr__(self, "phi_f", phi_f)
        object.__setattr__(self, "phi_c", phi_c)

    def _dense(self, phi):
        return np.real(phi) >= self.phi_f

    def chi(self, phi):
        """χ(φ), eq. eqn:chi_T."""
        phi = np.asarray(phi)
        pf, pc = self.phi_f, self.phi_c
        fluid = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
        chi_f = (1.0 - 7.0 * pf / 16.0) / (1.0 - pf) ** 2
        dense = chi_f * (pc - pf) / (pc - phi)
        return np.where(self._dense(phi), dense, fluid)

    def dlnchi(self, phi):
        """∂ ln χ / ∂φ (dense branch at φ = φ_f), needed by μ_k* (astQuantities)."""
        phi = np.asarray(phi)
        fluid = -7.0 / (16.0 - 7.0 * phi) + 2.0 / (1.0 - phi)
        dense = 1.0 / (self.phi_c - phi)
        return np.where(self._dense(phi), dense, fluid)
