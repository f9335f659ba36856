"""Physics layer: constitutive model (GDL), pair correlation, USF base state."""
from .pair_correlation import PairCorrelation, PHI_FREEZING, PHI_CLOSE_PACKING
from .gdl import GDL, GDLCoefficients, cumulant, starred_quantities, VARIANTS
from .effects import Effects, EFFECT_NAMES
from .base_state import USF

__all__ = [
    "PairCorrelation", "PHI_FREEZING", "PHI_CLOSE_PACKING",
    "GDL", "GDLCoefficients", "cumulant", "starred_quantities", "VARIANTS",
    "Effects", "EFFECT_NAMES", "USF",
]
