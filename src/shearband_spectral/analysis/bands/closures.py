"""Closures for bands that cross φ_f: the time-stepper's smoothed χ made safe
for complex steps, and χ locked to one of its two branches.

Smoothed χ
----------

``simulation.closure.SmoothedPairCorrelation`` blends the two branches of χ
(eq. eqn:chi_T) by a C² quintic smoothstep s(x), x = (φ − φ_f + δ)/(2δ), over
|φ − φ_f| < δ.  It evaluates s on the *real part* of φ, which is right for the
time-stepper (real states, finite-difference Jacobians) but makes the
complex-step derivatives of ``GDL.coefficients`` -- the f_i_φ every generated
linear operator uses -- miss s'(φ)(χ_dense − χ_fluid) inside the window (the
Newton Jacobian of a band crossing φ_f was then wrong and continuation
stalled there).  Here s is the same polynomial evaluated on complex x inside
the window (clipped to 0 or 1 outside, as before), so for real φ the values
are those of the time-stepper bit for bit and the complex step is exact.

Locked χ
--------
On one side of a point where a band crosses φ_f the closure is one branch of
eq. eqn:chi_T, which is analytic; ``split_band`` evaluates each subdomain
with its own branch continued across φ_f (``LockedGDL``), so the residual
and its complex-step derivatives are smooth inside every subdomain and the
one-sided values at the interface are exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...physics.gdl import GDL
from ...physics.pair_correlation import PairCorrelation
from ..simulation.closure import SmoothedGDL, SmoothedPairCorrelation

BRANCHES = ("fluid", "dense")


@dataclass(frozen=True)
class AnalyticSmoothedPairCorrelation(SmoothedPairCorrelation):
    """``SmoothedPairCorrelation`` with a complex-analytic blend."""

    def _blend(self, phi):
        x = (np.asarray(phi) - self.phi_f + self.delta) / (2 * self.delta)
        xr = np.real(x)
        inside = (xr > 0) & (xr < 1)
        x = np.where(inside, x, np.clip(xr, 0.0, 1.0))
        s = x**3 * (10 - 15 * x + 6 * x**2)
        ds = 30 * x**2 * (1 - x) ** 2 / (2 * self.delta)
        return s, ds


@dataclass(frozen=True)
class AnalyticSmoothedGDL(SmoothedGDL):
    """The GDL model with ``AnalyticSmoothedPairCorrelation``."""

    @property
    def pair(self):
        return AnalyticSmoothedPairCorrelation(self.phi_f, self.phi_c, self.delta)


def smoothed_model(model, smoothing: float):
    """``model`` itself for smoothing = 0, else the same variant with χ blended
    over |φ − φ_f| < smoothing (values as the time-stepper's closure)."""
    if smoothing == 0:
        return model
    return AnalyticSmoothedGDL(model.variant, model.phi_f, model.phi_c, float(smoothing))


@dataclass(frozen=True)
class LockedPairCorrelation(PairCorrelation):
    """One branch of χ (eq. eqn:chi_T) for every φ: ``branch`` "fluid"
    (1 − 7φ/16)/(1 − φ)² or "dense" χ_f (φ_c − φ_f)/(φ_c − φ)."""

    branch: str = "fluid"

    def _dense(self, phi):
        return np.full(np.shape(phi), self.branch == "dense")


@dataclass(frozen=True)
class LockedGDL(GDL):
    """The GDL model with χ locked to one branch (``LockedPairCorrelation``)."""

    branch: str = "fluid"

    def __post_init__(self):
        super().__post_init__()
        if self.branch not in BRANCHES:
            raise ValueError(f"branch must be one of {BRANCHES}, got {self.branch!r}")

    @property
    def pair(self):
        return LockedPairCorrelation(self.phi_f, self.phi_c, self.branch)


def locked_model(model: GDL, branch: str) -> LockedGDL:
    return LockedGDL(model.variant, model.phi_f, model.phi_c, branch)
