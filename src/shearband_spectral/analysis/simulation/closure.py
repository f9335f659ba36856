"""The constitutive closure the simulation evaluates: the GDL model with the
kink of χ at φ_f optionally smoothed.

The branch of χ at φ_f (``phi_f_smoothing``)
---------------------------------------------
χ(φ) of eq. eqn:chi_T is continuous at φ_f = 0.69 but its slope is not, so
f1_φ and -- through φ ∂lnχ/∂φ in μ_k* -- the Dufour coefficient f4h itself
jump there (f4h = 7.24 → 9.23 at e = 0.6).  Dense bands go beyond φ_f, so the
coefficient fields acquire a jump (Gibbs oscillations in a global spectral
method) and the right-hand side a kink, which BDF crosses with very small
steps (33592 steps and 110 s against 4176 steps and 30 s for φ0 = 0.5, H = 40,
t = 4e4).  By default the two branches of χ are blended by a C² quintic
smoothstep over |φ − φ_f| < 0.01 (``SmoothedPairCorrelation``; the paper's χ
elsewhere, bit for bit, dlnχ exact for the blend).  The saturated state changes
by ~1e-5 relative (amplitude 0.183715 with the exact kink vs 0.183717
smoothed, N = 96, H = 20); set ``phi_f_smoothing=0`` for the exact closure.  When φ0 itself is within the
window the exact closure is used (so that the USF stays a steady state).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...physics.gdl import GDL
from ...physics.pair_correlation import PairCorrelation

DEFAULT_SMOOTHING = 0.01


@dataclass(frozen=True)
class SmoothedPairCorrelation(PairCorrelation):
    """χ(φ) of eq. eqn:chi_T with its two branches blended by a C² quintic
    smoothstep over |φ − φ_f| < delta (identical to the paper's χ outside);
    ``dlnchi`` is the exact logarithmic derivative of the blend."""

    delta: float = 0.01

    def _blend(self, phi):
        """Smoothstep s(φ) (0 below φ_f − δ, 1 above φ_f + δ) and ds/dφ;
        analytic in φ inside the window, so the complex-step derivative of
        every quantity built on it is exact (clipping the real part alone
        would drop the imaginary step)."""
        x = (np.asarray(phi) - self.phi_f + self.delta) / (2 * self.delta)
        xr = np.real(x)
        x = np.where((xr > 0) & (xr < 1), x, np.clip(xr, 0.0, 1.0))
        s = x**3 * (10 - 15 * x + 6 * x**2)
        ds = 30 * x**2 * (1 - x)**2 / (2 * self.delta)
        return s, ds

    def _branches(self, phi):
        """Fluid and dense branches of eq. eqn:chi_T and their φ-derivatives,
        each continued across φ_f."""
        phi = np.asarray(phi)
        pf, pc = self.phi_f, self.phi_c
        fl = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
        dfl = fl * (-7.0 / (16.0 - 7.0 * phi) + 2.0 / (1.0 - phi))
        chi_f = (1.0 - 7.0 * pf / 16.0) / (1.0 - pf) ** 2
        de = chi_f * (pc - pf) / (pc - phi)
        dde = de / (pc - phi)
        return fl, dfl, de, dde

    def _inside(self, phi):
        return np.abs(np.real(phi) - self.phi_f) < self.delta

    def chi(self, phi):
        fl, _, de, _ = self._branches(phi)
        s, _ = self._blend(phi)
        return np.where(self._inside(phi), (1 - s) * fl + s * de, super().chi(phi))

    def dlnchi(self, phi):
        fl, dfl, de, dde = self._branches(phi)
        s, ds = self._blend(phi)
        c = (1 - s) * fl + s * de
        return np.where(self._inside(phi), ((1 - s) * dfl + s * dde + ds * (de - fl)) / c, super().dlnchi(phi))


@dataclass(frozen=True)
class SmoothedGDL(GDL):
    """The GDL model with ``SmoothedPairCorrelation`` (module docstring)."""

    delta: float = 0.01

    @property
    def pair(self):
        return SmoothedPairCorrelation(self.phi_f, self.phi_c, self.delta)


def closure_model(model: GDL, smoothing: float) -> GDL:
    """The constitutive model the simulation evaluates: ``model`` itself for
    smoothing = 0, else the same variant with χ blended over |φ − φ_f| < smoothing."""
    if smoothing == 0:
        return model
    return SmoothedGDL(model.variant, model.phi_f, model.phi_c, float(smoothing))
