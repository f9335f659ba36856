"""What a k_x sweep needs to know of its base state: the USF, or the steady
Couette state between Johnson–Jackson walls (``analysis.couette``).

The sweep itself (``streamwise_sweep.track``, ``streamwise.streamwise_dominant``)
only assembles the wall-bounded operator at each k_x and checks its
eigenvalues at two resolutions, which is valid about any x-independent steady
state.  Three things are specific to the base state, and are here:

``banding``
    the k_x = 0 result: for the USF the exact supremum over β (L1,
    ``analysis.dominant``); about a Couette state there is no L1 and no β —
    the least stable resolved mode of the wall-bounded operator, solved with
    its resolution check and its cross-check against the second
    discretization (``wall_stability.leading_mode``).
``continuum_band``
    where the continuous spectrum of the undiffused density equation lies.
    For the USF it is the segment Re ω = ω_∞ (the accumulation point of L1).
    About a non-uniform state the singular solutions φ' = δ(y − y0) see the
    local state at y0: ω = ω_∞(y0) − i k_x u0(y0), with ω_∞(y0) the
    accumulation point of the USF of density φ0(y0), scaled by
    √(T0(y0)/T_USF(φ0(y0))) (every term of −φ(p_φκ − p_Tμ)/(κ(λ + 2η)) is
    ∝ √T at fixed φ); so Re ω spans [min ω_∞(y), max ω_∞(y)].  No grid
    resolves it; the sweeps leave eigenvalues there out (a mode there is
    dropped too — the same convention as for the USF, where the band is a line).
``grid_floor``
    the least degree a solve about the state accepts: a Couette state's
    profiles have degree N, and a coarser grid would truncate its
    coefficients (the spectrum of another base state).
"""
from __future__ import annotations

import numpy as np

from ..operators.reduced import dispersion_parts
from ..operators.supremum import accumulation_point
from ..physics.base_state import USF


def is_couette(state) -> bool:
    from .couette import CouetteProfile
    return isinstance(state, CouetteProfile)


def check_base(state, who: str = "streamwise_dominant"):
    """A single USF or a steady Couette state (``sb.couette_state``)."""
    if isinstance(state, USF) and state.scalar:
        return
    if is_couette(state):
        return
    raise ValueError(f"{who}: state must be a single USF or a steady Couette state (sb.couette_state), got {state!r}")


def grid_floor(state) -> int:
    """The least N a solve about ``state`` takes (0 for the USF): the
    Couette state's degree + 2, as ``wall_stability.leading_mode``."""
    return 0 if isinstance(state, USF) else int(state.N) + 2


def continuum_band(state, n: int = 201) -> tuple:
    """(lowest, highest) Re ω of the continuous spectrum (module docstring);
    equal for the USF.  About a Couette state sampled on ``n`` points of
    [−1/2, 1/2] (the walls included)."""
    if isinstance(state, USF):
        w = accumulation_point(state)
        return w, w
    y = np.linspace(-0.5, 0.5, n)
    phi, T = state.profiles["phi"](y), state.profiles["T"](y)
    local = USF(phi, state.e, state.H, state.model, state.effects)
    a = dispersion_parts(local, 1)
    w = -a["a06"] / a["a16"] * np.sqrt(T / np.asarray(local.T0, float))
    return float(np.min(w)), float(np.max(w))


def off_continuum(lam, band, line):
    """The eigenvalues farther than ``line`` from the band's real range."""
    lo, hi = band
    return lam[(lam.real < lo - line) | (lam.real > hi + line)]


def band_line(band, scale) -> float:
    """The half-width left out around the band: a tenth of its size (as for the USF's ω_∞)."""
    return 0.1 * max(max(abs(band[0]), abs(band[1])), 1e-3 * scale)


def banding_beta(state, band=None):
    """The banding mode number that sizes a sweep's grids: the USF's β (from
    ``band``, or ``banding`` when not given), None about a Couette state —
    which has no β, so no k_x = 0 solve is needed to say so."""
    if is_couette(state):
        return None
    return (band if band is not None else banding(state)).beta


def banding(state, method: str = "ultraspherical"):
    """The k_x = 0 result (module docstring): ``dominant`` of the USF, or
    the ``LeadingMode`` about a Couette state (β None, its checked
    ``spectrum``, ``ok``)."""
    if isinstance(state, USF):
        from .dominant import dominant
        return dominant(state)
    from .wall_stability import leading_mode
    return leading_mode(state, method=method)
