"""Growth-rate maps ω^d over two of (φ, e, H), on the analytic path.

Speed: every (φ, e) row of widths costs one ``dominant_over_widths`` call
(a few hundred batched 4×4 eigen-solves, see ``analysis.dominant``) instead
of one solve per (H, β).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import real_array
from ..physics.gdl import GDL
from .dominant import dominant_over_widths as _dominant_over_widths

AXES = ("phi", "e", "H")


@dataclass
class GrowthRateMap:
    """ω^d on a grid: ``omega[i, j]`` at (axes[0] = x[i], axes[1] = y[j])."""

    axes: tuple
    x: np.ndarray
    y: np.ndarray
    fixed: dict
    omega: np.ndarray          # complex, dominant eigenvalue
    beta: np.ndarray           # int, dominant mode number (0 where at the accumulation point)
    at_limit: np.ndarray       # bool, supremum is ω_∞ (q → ∞)

    @property
    def growth_rate(self) -> np.ndarray:
        return self.omega.real


def growth_rate_map(phi, e, H, model: GDL | None = None, effects=None) -> GrowthRateMap:
    """ω^d on the grid spanned by the two array arguments (the third fixed).

    Example: ``growth_rate_map(np.linspace(0.05, 0.8, 300), 0.6, np.geomspace(2, 200, 300))``
    gives ω^d in the (φ, H) plane at e = 0.6 (fig1:contours_ep5 a)."""
    model = model if model is not None else GDL()
    vals = {"phi": real_array("phi", phi), "e": real_array("e", e), "H": real_array("H", H)}
    varying = [a for a in AXES if vals[a].ndim == 1 and vals[a].size > 1]
    if len(varying) != 2:
        raise ValueError(f"growth_rate_map needs exactly two of phi, e, H as 1-D arrays, got {varying}")
    fixed = {a: float(vals[a]) for a in AXES if a not in varying}
    ax0, ax1 = varying
    x, y = vals[ax0], vals[ax1]
    omega = np.empty((x.size, y.size), complex)
    beta = np.empty((x.size, y.size), int)
    lim = np.empty((x.size, y.size), bool)
    if "H" in varying:
        other = ax0 if ax1 == "H" else ax1
        for i, v in enumerate(vals[other]):
            pe = {**fixed, other: v}
            w, b, l = _dominant_over_widths(pe["phi"], pe["e"], vals["H"], model, effects)
            if ax0 == "H":
                omega[:, i], beta[:, i], lim[:, i] = w, b, l
            else:
                omega[i], beta[i], lim[i] = w, b, l
    else:
        for i, v in enumerate(x):
            for j, u in enumerate(y):
                pe = {**fixed, ax0: v, ax1: u}
                w, b, l = _dominant_over_widths(pe["phi"], pe["e"], np.array([pe["H"]]), model, effects)
                omega[i, j], beta[i, j], lim[i, j] = w[0], b[0], l[0]
    return GrowthRateMap((ax0, ax1), x, y, fixed, omega, beta, lim)
