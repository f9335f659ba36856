"""The steady Couette state as a result (``couette_state`` returns it) and
its integrated energy balance: the sampled fields, the slip and wall fluxes,
and the check that the work of the wall tractions equals the bulk and wall
dissipation."""
from __future__ import annotations

import numpy as np

from ..discretization.chebyshev import chebyshev_nodes, clenshaw_curtis_weights
from ..equations.base_flow import ChannelProfile


class CouetteProfile(ChannelProfile):
    """A steady Couette state (``couette_state``): a ``ChannelProfile`` with its
    walls, grid samples and checks.

    Attributes (besides those of ``ChannelProfile``): ``walls``; ``y``, the
    N + 1 Lobatto nodes, and on them ``density`` (φ(y)), ``u`` and ``T``
    (also as ``fields`` {"phi", "u", "T"}); ``slip`` (u − s/2 at y = −1/2 and
    +1/2); ``wall_flux`` (the heat flux into the flow κ∂T/∂y + μ∂φ/∂y · s
    there, H⁻⁴ ρ_p U_w³ units); ``residual`` (max of the scaled residual);
    ``drift`` (max difference of the fields at N and N + 16, the
    spectral-convergence check); ``N``; ``continuation`` (the λ reached).
    ``phi`` is not the sampled density: as for every base state (the USF
    included) it is the mean solid fraction φ0 = ∫φ dy, which the solvers
    read as the state's density scale; the sampled one is ``density``, and
    ``profiles["phi"]`` evaluates it anywhere."""

    @property
    def density(self) -> np.ndarray:
        """φ(y) on ``y`` (``phi`` is its mean φ0)."""
        return self.fields["phi"]

    @property
    def u(self) -> np.ndarray:
        """The streamwise velocity u(y) on ``y`` (units of U_w)."""
        return self.fields["u"]

    @property
    def T(self) -> np.ndarray:
        """The granular temperature T(y) on ``y`` (units of (U_w/H)²)."""
        return self.fields["T"]


def energy_budget(profile, n: int | None = None) -> dict:
    """The integrated energy balance of a steady Couette state (the energy
    equation integrated across the channel, its wall fluxes replaced by the
    wall conditions): the work of the wall tractions, τ·(u_w(½) − u_w(−½)) = τ,
    equals the bulk dissipation ∫ f5 T^{3/2} dy plus the wall dissipation
    Σ_walls (1/H) B (d/2)(1 − e_w²) T_w^{3/2} — the traction's work on the slip
    is the slip heating, which the walls return to the grains.  τ = f2 √T u_y
    is uniform (the steady x-momentum balance); its spread across the channel
    is reported too.  Evaluated from the solution's Chebyshev series with
    Clenshaw–Curtis on 4N + 1 nodes (exact for the polynomial parts); with
    the viscous heating switched off the identity does not hold (NaN)."""
    from ..equations.walls import _B
    from ..equations.statement import dimension_of
    model, e, H = profile.model, profile.e, profile.H
    if not profile.effects.viscous_heating:
        return {"work": np.nan, "bulk_dissipation": np.nan, "wall_dissipation": np.nan, "relative_error": np.nan,
                "shear_stress_spread": np.nan}
    n = 4 * int(getattr(profile, "N", 48)) if n is None else int(n)
    y = chebyshev_nodes(n)
    w = clenshaw_curtis_weights(n)
    P = profile.profiles
    phi, T, uy = P["phi"](y), P["T"](y), P["u"].derivative()(y)
    f = model.evaluate(phi, e)
    tau = f["f2"] * np.sqrt(T) * uy
    bulk = float(w @ (f["f5"] * T**1.5))
    walls = profile.walls
    e_w = {s: 1.0 if walls.at(s).idealized else walls.at(s).e_w for s in (-1, 1)}      # a model per wall allowed
    d = dimension_of(model)
    wall = float(sum(_B(model, P["phi"](np.array([s / 2.0]))[0]) * (d / 2.0) * (1 - e_w[s]**2)
                     * P["T"](np.array([s / 2.0]))[0] ** 1.5 / H for s in (-1, 1)))
    work = float(w @ tau)            # ∫τ dy = τ (uniform); times the wall speed difference 1
    return {"work": work, "bulk_dissipation": bulk, "wall_dissipation": wall,
            "relative_error": abs(work - bulk - wall) / abs(work),
            "shear_stress_spread": float(np.ptp(tau) / abs(work))}
