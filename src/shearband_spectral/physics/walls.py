"""Wall models: what the walls at y = ±1/2 do to the grains.

``Walls`` names one model for both walls (they move at ±U_w/2); ``wall_pair``
puts a different one on each (``WallPair``):

``idealized(thermal="neumann"|"flux")``
    the paper's walls (eq. BCseothoutdimensions): no slip, u = ±1/2, and
    ∂T/∂y = 0 as printed ("neumann") or zero heat flux κ∂T/∂y + μ∂φ/∂y = 0
    ("flux").  The base state is the USF.
``johnson_jackson(specularity, e_w, ...)``
    Johnson & Jackson (JFM 176, 67, 1987): the grains slip, and the walls
    exchange pseudo-thermal energy — slip heating minus collisional
    dissipation with a wall restitution coefficient e_w.  In the paper's
    units (outward normal s = ±1 at y = s/2, u_sl = u − s/2, B(φ) = K_d
    (φ/φ_c) χ(φ), K_3 = π√3/6 as in JJ1987, K_2 = π√2/4 its disk analogue by
    the same collision-rate argument)::

        f2 u_y = −s H φ' B (u − s/2)                                     (traction)
        f4 √T T_y + f4h T^{3/2} φ_y = s H B [H² φ' √T (u − s/2)²
                                             − (d/2)(1 − e_w²) T^{3/2}]  (energy flux)

    φ' is the specularity coefficient (0: specular, 1: diffuse; inf: no
    slip); with ``variable_specularity`` the Li & Benyahia (AIChE J. 58,
    2058, 2012) form φ'(r), r = H|u_sl|/√(3T), with a particle–wall friction
    coefficient μ_w (derived for spheres).  g0 = χ and φ_max = φ_c are the
    closure's own (they diverge together; MFIX uses Carnahan–Starling and its
    ε* instead, docs/walls.md).  The limit φ' → ∞, e_w → 1 is the idealized
    zero-flux wall.

The equations the walls impose are stated once, symbolically, in
``equations.walls``: the steady base state, its linearized wall conditions
and the time-stepper all use them.
"""
from __future__ import annotations

from dataclasses import dataclass
from math import gamma as _gamma

import numpy as np

from .._validation import in_range, real_array, shown

WALL_KINDS = ("idealized", "johnson-jackson")
THERMAL = ("neumann", "flux")


SPECULARITY_ALLOWED = ("in (0, 1] (0 would be a frictionless, specular wall with no traction: no Couette flow), "
                       "or inf for no slip")


def _specularity(value) -> float:
    """φ' as a float: a real number in (0, 1], or +inf (no slip); NaN, −inf,
    strings and booleans refused with what is allowed."""
    try:
        v = float(real_array("specularity", value, finite=False))
    except (ValueError, TypeError) as exc:
        raise ValueError(f"specularity must be a real number {SPECULARITY_ALLOWED}, got {shown(value)!r}") from exc
    if v == np.inf or 0 < v <= 1:          # NaN and −inf fail both
        return v
    raise ValueError(f"specularity must lie {SPECULARITY_ALLOWED}, got {shown(value)!r}")


def collision_constant(d: int) -> float:
    """K_d = V_d √d (V_d the volume of a unit-diameter particle): π√3/6 for
    spheres (Johnson & Jackson 1987), π√2/4 for disks."""
    return float(np.pi ** (d / 2) / (2**d * _gamma(d / 2 + 1)) * np.sqrt(d))


@dataclass(frozen=True)
class Walls:
    """A wall model (module docstring); build it with ``idealized`` or
    ``johnson_jackson``."""

    kind: str = "idealized"
    thermal: str = "neumann"
    specularity: float = np.inf
    e_w: float = 1.0
    variable_specularity: bool = False
    mu_w: float | None = None

    def __post_init__(self):
        if self.kind not in WALL_KINDS:
            raise ValueError(f"wall kind must be one of {WALL_KINDS}, got {self.kind!r}")
        if self.kind == "idealized":
            if self.thermal not in THERMAL:
                raise ValueError(f"thermal must be one of {THERMAL} (neumann: dT/dy = 0 as printed; flux: zero heat "
                                 f"flux kappa dT/dy + mu dphi/dy = 0), got {self.thermal!r}")
            return
        object.__setattr__(self, "specularity", _specularity(self.specularity))
        e_w = float(in_range("e_w", self.e_w, 0.0, 1.0, lo_open=True, hi_open=False,
                             note="the particle-wall restitution coefficient"))
        object.__setattr__(self, "e_w", e_w)
        if not isinstance(self.variable_specularity, (bool, np.bool_)):
            raise ValueError(f"variable_specularity must be True or False (Li & Benyahia's specularity as a "
                             f"function of the slip), got {shown(self.variable_specularity)!r}")
        object.__setattr__(self, "variable_specularity", bool(self.variable_specularity))
        if self.variable_specularity:
            if self.mu_w is None:
                raise ValueError("variable_specularity (Li & Benyahia 2012) needs the particle-wall friction "
                                 "coefficient mu_w")
            mu_max = LB_K_MAX / (3.5 * (1 + e_w))
            mu = float(in_range("mu_w", self.mu_w, 0.0, mu_max, lo_open=True, hi_open=False,
                                note=f"the particle-wall friction coefficient, at e_w={e_w:g}: Li & Benyahia's fitted "
                                     f"phi'_0(k), k = 3.5 mu_w (1 + e_w), rises up to k = {LB_K_MAX:.4g} and then "
                                     f"falls, turning negative at k = {LB_K_ZERO:.4g}, outside its fit"))
            object.__setattr__(self, "mu_w", mu)
        elif self.mu_w is not None:
            raise ValueError(f"mu_w={shown(self.mu_w)!r} is the friction coefficient of Li & Benyahia's variable "
                             "specularity: it applies only with variable_specularity=True")
        object.__setattr__(self, "thermal", "johnson-jackson")

    @property
    def idealized(self) -> bool:
        return self.kind == "idealized"

    @property
    def symmetric(self) -> bool:
        """One model on both walls: the channel is symmetric under y → −y, u → −u."""
        return True

    def at(self, s: int) -> "Walls":
        """The model of the wall at y = s/2 (the same at both)."""
        return self

    @property
    def no_slip(self) -> bool:
        return self.idealized or (self.specularity == np.inf and not self.variable_specularity)

    def label(self) -> str:
        if self.idealized:
            return "no slip, " + ("dT/dy = 0" if self.thermal == "neumann" else "zero heat flux")
        spec = ("Li-Benyahia specularity (mu_w={:g})".format(self.mu_w) if self.variable_specularity
                else "no slip" if self.specularity == np.inf else f"specularity {self.specularity:g}")
        return f"Johnson-Jackson walls: {spec}, e_w={self.e_w:g}"

    def spec(self) -> dict:
        return {"kind": self.kind, "thermal": self.thermal, "specularity": float(self.specularity),
                "e_w": self.e_w, "variable_specularity": self.variable_specularity, "mu_w": self.mu_w}

    def __repr__(self) -> str:
        if self.idealized:
            return f"idealized(thermal={self.thermal!r})"
        tail = f", variable_specularity=True, mu_w={self.mu_w!r}" if self.variable_specularity else ""
        return f"johnson_jackson(specularity={self.specularity!r}, e_w={self.e_w!r}{tail})"


@dataclass(frozen=True)
class WallPair:
    """A different wall model at each wall: ``bottom`` at y = −1/2 (moving at
    −U_w/2), ``top`` at y = +1/2.  At least one of them is a Johnson–Jackson
    wall (two idealized walls have the USF as their base state, whatever
    their thermal condition, and are given as one ``idealized``).  The
    channel then has no y → −y symmetry: its steady state is not symmetric,
    and neither are its modes.  Build it with ``wall_pair``."""

    bottom: Walls
    top: Walls

    def __post_init__(self):
        for name in ("bottom", "top"):
            w = getattr(self, name)
            if not isinstance(w, Walls):
                raise ValueError(f"{name} must be a wall model (sb.idealized(...) or sb.johnson_jackson(...)), "
                                 f"got {shown(w)!r}")
        if self.bottom.idealized and self.top.idealized:
            raise ValueError(f"two idealized walls ({self.bottom!r}, {self.top!r}) keep the USF as the base state: "
                             "give one wall model for both (sb.idealized('neumann') or sb.idealized('flux')); a pair "
                             "needs at least one Johnson-Jackson wall")

    kind = "johnson-jackson"
    thermal = "johnson-jackson"
    idealized = False
    symmetric = False

    def at(self, s: int) -> Walls:
        """The model of the wall at y = s/2 (s = −1: bottom, +1: top)."""
        return self.bottom if s < 0 else self.top

    @property
    def no_slip(self) -> bool:
        return self.bottom.no_slip and self.top.no_slip

    def label(self) -> str:
        return f"bottom (y = -1/2): {self.bottom.label()}; top (y = +1/2): {self.top.label()}"

    def spec(self) -> dict:
        return {"kind": "pair", "bottom": self.bottom.spec(), "top": self.top.spec()}

    def __repr__(self) -> str:
        return f"wall_pair(bottom={self.bottom!r}, top={self.top!r})"


def wall_pair(bottom: Walls, top: Walls):
    """The walls of a channel with a model per wall: ``bottom`` at y = −1/2,
    ``top`` at y = +1/2 (``WallPair``).  The same model twice is that model."""
    pair = WallPair(bottom, top)
    return bottom if bottom == top else pair


def is_wall_model(walls) -> bool:
    """Whether ``walls`` is a wall model: one for both walls, or a pair."""
    return isinstance(walls, (Walls, WallPair))


def idealized(thermal: str = "neumann") -> Walls:
    """The paper's walls: no slip and ∂T/∂y = 0 ("neumann") or zero heat flux ("flux")."""
    return Walls("idealized", thermal)


def johnson_jackson(specularity: float = 0.5, e_w: float = 0.9, *, variable_specularity: bool = False,
                    mu_w: float | None = None) -> Walls:
    """Johnson–Jackson walls (module docstring): specularity φ' in (0, 1] (or
    inf: no slip), wall restitution e_w in (0, 1]; ``variable_specularity``
    with μ_w: Li & Benyahia's φ'(slip/thermal speed)."""
    return Walls("johnson-jackson", "johnson-jackson", specularity, e_w, variable_specularity, mu_w)


LB_COEFFICIENTS = (-0.0012596340709032689, 0.10645510095633175, -0.04281476447854031, 0.009759402181229842,
                   -0.0012508257938705263, 0.00008369829630479206, -0.000002269550565981776)


def _lb_range():
    """Where the fitted φ'_0(k) stops rising (its first maximum beyond the
    small-k branch) and where it turns negative."""
    P = np.polynomial.Polynomial(LB_COEFFICIENTS)
    real = lambda roots: np.sort(roots[np.abs(roots.imag) < 1e-12].real)  # noqa: E731
    peak = min(r for r in real(P.deriv().roots()) if r > 0.2)
    zero = min(r for r in real(P.roots()) if r > peak)
    return float(peak), float(zero)


LB_K_MAX, LB_K_ZERO = _lb_range()


def li_benyahia_specularity(r, mu_w: float, e_w: float):
    """φ'(r) of Li & Benyahia (2012) as MFIX codes it (``bc_theta.f``
    PHIP_JJ): k = 3.5 μ_w (1 + e_w), φ'_0(k) a fitted polynomial (0.0909 k for
    k ≤ 0.2), φ' = φ'_0 − (7√(6π) φ'_0²/(8k)) r for r ≤ r* = 4k/(7√(6π) φ'_0),
    else 2k/(7√(6π) r); r = |u_sl|/√(3T) (complex r allowed: the branch is
    chosen on its real part)."""
    k = 3.5 * mu_w * (1 + e_w)
    if k <= 0.2:
        p0 = 0.09094568176225006 * k          # 2k/(7π) to ten digits: the small-k limit
    else:
        p0 = sum(ci * k**i for i, ci in enumerate(LB_COEFFICIENTS))
    a = 7 * np.sqrt(6 * np.pi)
    r = np.asarray(r)
    r_star = 4 * k / (a * p0)
    near = p0 - a * p0**2 / (8 * k) * r
    far = 2 * k / (a * np.where(np.real(r) > 0, r, 1.0))
    return np.where(np.real(r) <= r_star, near, far)
