"""x-independent base flows other than the USF: profiles across the channel.

A ``ChannelProfile`` is any base state q0(y) = (φ0, u0, v0, T0)(y) given as
Chebyshev series — a steady banded state found by Newton, a snapshot of a
simulation, or a test profile — closed with any closure at one (e, H).  The
generated linear operator (``equations.evaluate.linear_terms``) about it has
variable coefficients; the USF is the special case of constant φ0, T0 and
u0 = y (``physics.USF``, for which everything is also known in closed form).
"""
from __future__ import annotations

import numpy as np

from .._validation import real_array
from ..discretization.chebyshev import chebyshev_nodes
from ..discretization.profile import Profile
from ..physics.base_state import USF
from ..physics.effects import Effects
from ..physics.closures import as_closure
from .linearize import F_VALUE


def _profile(name, p):
    if isinstance(p, Profile):
        return p
    arr = real_array(name, p)
    if arr.ndim != 1 or arr.size < 1:
        raise ValueError(f"{name} must be a Profile or the Chebyshev coefficients of one (1-D), got shape {arr.shape}")
    return Profile(arr)


class ChannelProfile:
    """A base state (φ0, u0, v0, T0)(y) on y ∈ [−1/2, 1/2].

    Parameters
    ----------
    phi, u, v, T : Profile or 1-D Chebyshev coefficients (in x = 2y)
    e, H : restitution and width (scalars)
    model : Closure (default the paper's GDL for disks); effects : Effects or mapping
    steady : bool
        Declared steady (a converged steady state): the operator then has no
        ``inertia`` term (it multiplies the residual of the steady equations).
    n_eval : int, optional
        Points on which the variable coefficients are sampled (default: enough
        for twice the profiles' degree, at least 64).
    walls : Walls or WallPair, optional
        The wall model the perturbations obey (default: the printed walls,
        no slip and ∂T'/∂y = 0, eq. BCsPerturbed); a Johnson–Jackson base
        state (``analysis.couette``) carries its own.
    spanwise_wall : {"no-slip", "stress-free"}
        w' at the walls for three-dimensional perturbations (idealized walls).
    """

    scalar = True
    shape = ()

    def __init__(self, phi, u, v, T, e, H, model=None, effects=None, *, steady: bool = False,
                 n_eval: int | None = None, walls=None, spanwise_wall: str = "no-slip"):
        from ..physics.base_state import check_spanwise_wall
        from ..physics.walls import idealized, is_wall_model
        self.walls = idealized("neumann") if walls is None else walls
        if not is_wall_model(self.walls):
            raise ValueError(f"walls must be a wall model (sb.idealized(...), sb.johnson_jackson(...)), got {walls!r}")
        # the perturbation's thermal wall as the USF names it ("johnson-jackson" for JJ walls)
        self.thermal_wall = self.walls.thermal
        self.spanwise_wall = check_spanwise_wall(spanwise_wall)
        self.model = as_closure(model)
        self.effects = Effects.from_mapping(effects)
        self.profiles = {"phi": _profile("phi", phi), "u": _profile("u", u), "v": _profile("v", v),
                         "T": _profile("T", T)}
        self.e = float(real_array("e", e))
        self.H = float(real_array("H", H))
        if not self.H > 0:
            raise ValueError(f"H must be > 0, got {H!r}")
        deg = max(p.degree for p in self.profiles.values())
        self.n_eval = int(n_eval) if n_eval is not None else max(64, 2 * deg + 2)
        y = chebyshev_nodes(self.n_eval)
        phi_y, T_y = self.profiles["phi"](y), self.profiles["T"](y)
        if np.any(phi_y <= 0) or np.any(phi_y >= self.model.phi_max) or np.any(T_y <= 0):
            raise ValueError("the profile leaves the model's domain: need 0 < phi < phi_max and T > 0 across the "
                             f"channel, got phi in [{phi_y.min():.6g}, {phi_y.max():.6g}], "
                             f"T in [{T_y.min():.6g}, {T_y.max():.6g}]")
        self.steady = bool(steady)
        w = np.polynomial.chebyshev.chebint(self.profiles["phi"].coefficients, lbnd=-1, scl=0.5)
        self.mean_phi = float(np.polynomial.chebyshev.chebval(1.0, w))
        Tw = np.polynomial.chebyshev.chebint(self.profiles["T"].coefficients, lbnd=-1, scl=0.5)
        self.mean_T = float(np.polynomial.chebyshev.chebval(1.0, Tw))

    # what the solvers read off a base state
    @property
    def phi(self) -> float:
        return self.mean_phi

    @property
    def T0(self) -> float:
        return self.mean_T

    @property
    def eta(self) -> float:
        """A representative shear viscosity (of the reference USF), for grid rules."""
        return float(self.reference_usf().eta)

    def scales(self) -> tuple:
        return self.mean_phi, self.mean_T

    def reference_usf(self) -> USF:
        """The USF with the same mass, e and H (what switched-off terms keep)."""
        return USF(self.mean_phi, self.e, self.H, self.model, self.effects)

    @classmethod
    def from_usf(cls, state: USF, **kw) -> "ChannelProfile":
        return cls(Profile([float(state.phi)]), Profile.identity(), Profile([0.0]), Profile([float(state.T0)]),
                   float(state.e), float(state.H), state.model, state.effects, steady=True, **kw)

    def base_symbol_values(self, n: int | None = None):
        """(grid y, values of ``linearize.BASE_SYMBOLS`` on it, then H)."""
        n = self.n_eval if n is None else max(int(n), self.n_eval)
        y = chebyshev_nodes(n)
        vals = [self.profiles[w](y) for w in ("phi", "u", "v", "T")]
        vals += [self.profiles[w].derivative()(y) for w in ("phi", "u", "v", "T")]
        f = self.model.coefficients(vals[0], self.e)
        vals += [getattr(f, name) for name in F_VALUE]
        vals += [getattr(f, name + "_phi") for name in F_VALUE]
        return y, tuple(vals) + (self.H,)

    def __repr__(self) -> str:
        walls = "" if self.walls == type(self.walls)() else f", walls={self.walls!r}"
        return (f"{type(self).__name__}(mean phi={self.mean_phi:.6g}, e={self.e!r}, H={self.H!r}, "
                f"model={self.model!r}, steady={self.steady}{walls})")
