"""Non-modal growth of the wall-bounded USF: energy norm, optimal transient
growth and pseudospectra (docs/nonmodal.md).

The paper (eqs. dimlessBalEqs, Loperator) studies eigenvalues only; the
operator is non-normal (the mean shear couples u' to v'; density and
temperature are coupled through the dissipation; at k_x ≠ 0 the base flow
advects), so a linearly stable USF can amplify perturbations transiently.

* ``norms``: Chu's energy for the GDL equation of state (the norm in which the
  inviscid, elastic part of the operator is skew-adjoint), the completed
  kinetic energy, their Gram factor on a pencil; ``definiteness``.
* ``modes``: the operator on a set of kept modes in orthonormal coordinates.
* ``growth``: ``transient_growth``.
* ``reduced``: the same at k_x = 0 on the cos/sin family from the 4 × 4 L1.
* ``maps``: G_max over (H, φ) and (k_x, H).
* ``pseudospectra``: ε-pseudospectra, numerical abscissa, Kreiss constant.
* ``conservative``: the non-dissipative part of the generated operator.
"""
from .norms import NORMS, Norm, energy_norm, definiteness, Definiteness
from .growth import MODES, NonmodalWarning, TransientGrowth, transient_growth, modal_basis
from .modes import ModalBasis
from .reduced import reduced_growth, reduced_optimum
from .pseudospectra import Pseudospectrum, pseudospectrum, kreiss_constant
from .maps import GrowthMap, growth_map_H_phi, growth_map_kx_H

__all__ = ["NORMS", "Norm", "energy_norm", "definiteness", "Definiteness", "MODES", "NonmodalWarning",
           "TransientGrowth", "transient_growth", "modal_basis", "ModalBasis", "reduced_growth", "reduced_optimum",
           "Pseudospectrum", "pseudospectrum", "kreiss_constant", "GrowthMap", "growth_map_H_phi", "growth_map_kx_H"]
