"""Smooth profiles across the channel as Chebyshev series in x = 2y.

A ``Profile`` is f(y) = Σ_n a_n T_n(2y) on y ∈ [−1/2, 1/2]: the variable
coefficients of the linear operator about a non-uniform base state (and the
base flow u0 = y of the USF, a degree-1 profile).  Values on the
Chebyshev–Lobatto points convert to coefficients with one DCT; trailing
coefficients below round-off of the largest are chopped (as chebfun does), so a
constant stays a degree-0 series and y stays degree 1.
"""
from __future__ import annotations

import numpy as np
import scipy.fft as sfft
from numpy.polynomial import chebyshev as C

from .chebyshev import chebyshev_nodes

CHOP = 1e-15


def values_to_coefficients(values: np.ndarray) -> np.ndarray:
    """Chebyshev-T coefficients (in x = 2y) of the interpolant through values
    on the ascending Lobatto nodes ``chebyshev_nodes(n)`` (axis 0)."""
    values = np.asarray(values)
    n = values.shape[0] - 1
    # ascending nodes are x_j = −cos(πj/n): reverse to the DCT-I order cos(πj/n)
    a = sfft.dct(values[::-1], type=1, axis=0) / n
    a[0] /= 2
    a[-1] /= 2
    return a


def coefficients_to_values(coefficients: np.ndarray, n: int | None = None) -> np.ndarray:
    """Values at the ascending Lobatto nodes of degree n (default: the series length − 1)."""
    a = np.asarray(coefficients)
    m = a.shape[0]
    n = m - 1 if n is None else n
    if n + 1 > m:
        a = np.concatenate([a, np.zeros((n + 1 - m,) + a.shape[1:], dtype=a.dtype)])
    elif n + 1 < m:
        raise ValueError(f"cannot sample a degree-{m - 1} series exactly on {n + 1} points")
    if n == 0:
        return a.copy()
    b = a / 2
    b[0] = a[0]
    b[-1] = a[-1]
    return sfft.dct(b, type=1, axis=0)[::-1]


def chop(coefficients: np.ndarray, tol: float = CHOP) -> np.ndarray:
    """Drop trailing coefficients below tol × the largest (at least one kept)."""
    a = np.asarray(coefficients)
    big = np.max(np.abs(a)) if a.size else 0.0
    if big == 0:
        return a[:1] * 0
    keep = np.nonzero(np.abs(a) > tol * big)[0]
    return a[: keep[-1] + 1].copy()


class Profile:
    """A smooth function of y on the channel, as a Chebyshev series."""

    __slots__ = ("coefficients",)

    def __init__(self, coefficients):
        a = np.atleast_1d(np.asarray(coefficients))
        if a.ndim != 1 or a.size == 0:
            raise ValueError("a profile needs a non-empty 1-D coefficient vector")
        self.coefficients = a

    @classmethod
    def from_values(cls, values, tol: float = CHOP) -> "Profile":
        """From values on the ascending Lobatto nodes (chopped)."""
        return cls(chop(values_to_coefficients(np.asarray(values)), tol))

    @classmethod
    def from_function(cls, f, n: int = 64, tol: float = CHOP) -> "Profile":
        return cls.from_values(f(chebyshev_nodes(n)), tol)

    @classmethod
    def identity(cls) -> "Profile":
        """y itself (= T_1(2y)/2)."""
        return cls(np.array([0.0, 0.5]))

    @property
    def degree(self) -> int:
        return self.coefficients.size - 1

    @property
    def is_constant(self) -> bool:
        return self.degree == 0

    def __call__(self, y):
        return C.chebval(2.0 * np.asarray(y, dtype=float), self.coefficients)

    def derivative(self) -> "Profile":
        """d/dy (the factor 2 of x = 2y included)."""
        if self.degree == 0:
            return Profile(self.coefficients[:1] * 0)
        return Profile(2.0 * C.chebder(self.coefficients))

    def values(self, n: int) -> np.ndarray:
        """Values on the ascending Lobatto nodes of degree n ≥ degree."""
        return coefficients_to_values(self.coefficients, n)

    def __repr__(self) -> str:
        return f"Profile(degree={self.degree})"
