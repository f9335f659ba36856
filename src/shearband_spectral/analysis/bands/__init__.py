"""Shear bands as steady states of the streamwise-independent equations.

What the time-stepper (``analysis.simulation``) reaches by integrating in
time, found directly: Newton on the steady equations generated from
``equations.statement`` (the residual from ``right_hand_side``, the Jacobian
the generated linear operator about the iterate), continuation of the banded
branch from its branch point on the USF, the branch's stability, and the
weakly nonlinear (Landau) theory of the onset.  docs/bands.md has the
findings.

``steady.steady_band``
    Newton from the USF plus an eigenmode, a previous band or a simulation.
``split.split_band``
    a band crossing φ_f (χ's slope jump) on subdomains cut at the crossings.
``tracing.band_branch`` -> ``branch.BandBranch``
    pseudo-arclength continuation in H, φ0 or e: folds, the branch point,
    stability, resumable output.
``stability.band_stability``
    the spectrum about a band (``solve`` with a ``ChannelProfile``, any k_x).
``landau.landau_coefficient``, ``landau.tricritical_point``
    ℓ, dσ/dH, super/subcritical, and where ℓ changes sign on the onset curve.

Internals: ``discrete`` (the collocation problem), ``multidomain`` (the split
problem), ``newton``, ``continuation`` (the arclength engine), ``origin`` (the
branch point), ``closures`` (χ locked to a branch; the smoothed χ made
complex-step safe), ``state`` (checks and structure), ``store`` (files).
"""
from .branch import BandBranch
from .landau import LandauCoefficient, TricriticalPoint, landau_coefficient, tricritical_point
from .newton import NewtonError
from .split import split_band
from .stability import BandStability, band_stability, pencil_eigenvalues
from .state import SteadyBand
from .steady import steady_band
from .tracing import band_branch

__all__ = ["steady_band", "split_band", "band_branch", "band_stability", "pencil_eigenvalues", "landau_coefficient",
           "tricritical_point", "SteadyBand", "BandBranch", "BandStability", "LandauCoefficient",
           "TricriticalPoint", "NewtonError"]
