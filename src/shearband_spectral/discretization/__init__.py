"""Discretization layer: Chebyshev grids, differentiation, quadrature, interpolation."""
from .chebyshev import (chebyshev_nodes, differentiation_matrices, clenshaw_curtis_weights,
                        barycentric_weights, barycentric_interpolate, interior_nodes,
                        interior_barycentric_weights, barycentric_differentiation, barycentric_matrix)

__all__ = ["chebyshev_nodes", "differentiation_matrices", "clenshaw_curtis_weights",
           "barycentric_weights", "barycentric_interpolate", "interior_nodes",
           "interior_barycentric_weights", "barycentric_differentiation", "barycentric_matrix"]
