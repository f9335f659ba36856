"""What every wall-bounded discretization hands to the solvers.

A ``Pencil`` is the regular generalized eigenproblem A z = ω B z on the free
unknowns (boundary conditions and the mass constraint already eliminated, so
there are no infinite eigenvalues), plus a map from z back to the four
perturbation fields at any y.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse as sp

from .terms import FIELDS

# The smallest degree for which the P_N–P_{N−2} density space is non-trivial
# after the zero-mean constraint and every field keeps interior freedom.
MIN_N = 8


def check_N(N, name: str = "N") -> int:
    from .._validation import positive_int
    return positive_int(name, N, minimum=MIN_N)


@dataclass
class Pencil:
    method: str
    N: int
    A: object                    # ndarray or scipy.sparse matrix
    B: object
    sizes: dict                  # field -> number of free unknowns
    _evaluate: Callable = field(repr=False)
    field_scale: dict = field(default_factory=lambda: {f: 1.0 for f in FIELDS})

    @property
    def size(self) -> int:
        return self.A.shape[0]

    @property
    def sparse(self) -> bool:
        return sp.issparse(self.A)

    def offsets(self) -> dict:
        out, start = {}, 0
        for f in FIELDS:
            out[f] = slice(start, start + self.sizes[f])
            start += self.sizes[f]
        return out

    def column_scale(self) -> np.ndarray:
        """Per-unknown scale: the natural size of its field (φ0 for φ', T0 for
        T', 1 for u', v').  In a dilute gas T'/φ' ~ 1e8 for the same mode and
        an unscaled pencil loses ~5 digits to it (docs/robustness.md)."""
        return np.concatenate([np.full(self.sizes[f], float(self.field_scale[f])) for f in FIELDS])

    def evaluate(self, z: np.ndarray, y) -> dict:
        """Fields (φ', u', v', T') at points ``y`` for eigenvector(s) ``z``
        (shape (size,) or (size, m)); returns arrays of shape (len(y), m)."""
        z = np.asarray(z).reshape(self.size, -1)
        sl = self.offsets()
        return self._evaluate({f: z[sl[f]] for f in FIELDS}, np.atleast_1d(np.asarray(y, float)))
