"""Solvers layer: dense and sparse shift-invert solves, resolution check,
mode identification, cross-check; ``Spectrum``."""
from .spectrum import Spectrum
from .solve import solve, mode_eigenvalues, CrossCheckWarning, METHODS, reference_eigenvalues, rate_scale

__all__ = ["Spectrum", "solve", "mode_eigenvalues", "CrossCheckWarning", "METHODS", "reference_eigenvalues", "rate_scale"]
