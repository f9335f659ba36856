"""Nonlinear time integration of the streamwise-independent equations (issue 8).

What is integrated
------------------
Eq. 2deqs of the paper -- the full nonlinear, streamwise-independent balance
laws of mass, x- and y-momentum and granular energy -- with the complete
state-dependent transport coefficients of eq. dimlessTransCoeff evaluated at
the *local* density and temperature,

    p = f1(φ) T,  η = f2(φ) √T,  γ = f3(φ) √T,  λ = γ − η  (d = 2),
    κ = f4(φ) √T, μ = f4h(φ) T^{3/2},  D0 = f5(φ) T^{3/2},  D1 = f5u(φ) T,

(the f_i of the state's GDL variant) between walls at y = ±1/2 with no slip
u = ±1/2, impermeability v = 0 and adiabatic walls (below).  All fluxes are in
divergence form::

    ∂φ/∂t = −∂(φ v)/∂y
    ∂u/∂t = −v ∂u/∂y + (1/(φ H²)) ∂(η ∂u/∂y)/∂y
    ∂v/∂t = −v ∂v/∂y + (1/(φ H²)) ∂(−p + (λ + 2η) ∂v/∂y)/∂y
    ∂T/∂t = −v ∂T/∂y + (1/φ) [ (1/H²) ∂(κ ∂T/∂y + μ ∂φ/∂y)/∂y
                               − (p + D1) ∂v/∂y + Φ − D0 ],
    Φ = η (∂u/∂y)² + (λ + 2η)(∂v/∂y)²   (viscous heating).

The unknowns are the perturbations (φ − φ0, u − y, v, T − T0) of the USF, so
that the solver's absolute tolerance refers to the perturbation.

Effect switches (``state.effects``) act on the nonlinear equations so that
their linearisation about the USF is exactly eq. Loperator with the same
terms removed (``operators.terms``):

``dufour=False``
    the Dufour-like flux μ ∂φ/∂y is dropped from the heat flux (μ ≡ 0).
``bulk_viscosity=False``
    γ ≡ 0, hence λ = −η and λ + 2η = η, in the normal stress *and* in the
    (quadratic) normal-stress heating (λ + 2η)(∂v/∂y)².
``dissipation_divergence=False``
    D1 ∂v/∂y is dropped from the energy equation.
``viscous_heating=False``
    the viscous heating is frozen at its base value, Φ ≡ η0 = η(φ0, T0)·1².
    The base state still balances (η0 = D0(φ0, T0)), and every perturbation of
    Φ -- η_φ φ', η_T T' and 2η0 ∂u'/∂y at linear order, and all quadratic
    parts -- is removed, which is what the switch removes from L (the
    ``viscous_heating_*`` terms).  Replacing only η(φ, T) by η0 (keeping
    (∂u/∂y)²) would leave 2η0 ∂u'/∂y in L and would not match.

The thermal wall condition (``thermal_wall``)
---------------------------------------------
The paper writes the adiabatic wall as ∂T/∂y = 0 and calls it zero heat flux.
With the Dufour term the two differ away from the USF: the heat flux is
q = −(κ ∂T/∂y + μ ∂φ/∂y), and ∂T/∂y = 0 lets μ ∂φ/∂y cross the wall.

``"flux"`` (default)
    zero heat flux, κ ∂T/∂y + μ ∂φ/∂y = 0, i.e. f4 ∂T/∂y + f4h T ∂φ/∂y = 0
    (linear in T at given φ, solved for the two wall values of T).
``"neumann"``
    ∂T/∂y = 0 literally.

Both give the same linear problem (the exact eigenfunctions of L are
cos/sin(πβ(y + 1/2)), with ∂φ'/∂y = ∂T'/∂y = 0 at the walls, so they satisfy
both conditions; the discrete spectra agree to ~1e-8, the finite-difference
accuracy of our check) and the same steady states (v = 0 makes p uniform,
p_φ ∂φ/∂y + p_T ∂T/∂y = 0, which with either condition forces
∂φ/∂y = ∂T/∂y = 0 at the walls because f1_φ f4 − f1 f4h ∝ ξ2 ≠ 0).  They
differ in the transient: with "neumann", once the band is strong (φ ≳ 0.75,
T ≲ 0.05 in it) a wall-localised mode at the dilute wall becomes unstable
with a growth rate that increases with N (0.01, 0.09, 0.18, 0.27 at N = 48,
64, 96, 128 for the same state): the energy passed through the wall by
μ ∂φ/∂y is not controlled, and runs at N ≥ 96 blow up (T → 1e6 at the
wall).  With "flux" the same runs saturate at every N tried (48–128) and the
saturated amplitude converges (0.1835, 0.1836, 0.1837, 0.1837 at N = 48, 64,
96, 128 for φ0 = 0.5, e = 0.6, H = 20).  With dufour=False both are ∂T/∂y = 0.

The branch of χ at φ_f (``phi_f_smoothing``)
---------------------------------------------
χ(φ) of eq. eqn:chi_T is continuous at φ_f = 0.69 but its slope is not, so
f1_φ and -- through φ ∂lnχ/∂φ in μ_k* -- the Dufour coefficient f4h itself
jump there (f4h = 7.24 → 9.23 at e = 0.6).  Dense bands go beyond φ_f, so the
coefficient fields acquire a jump (Gibbs oscillations in a global spectral
method) and the right-hand side a kink, which BDF crosses with very small
steps (33592 steps and 110 s against 4176 steps and 30 s for φ0 = 0.5, H = 40,
t = 4e4).  By default the two branches of χ are blended by a C² quintic
smoothstep over |φ − φ_f| < 0.01 (``SmoothedPairCorrelation``; the paper's χ
elsewhere, bit for bit, dlnχ exact for the blend).  The saturated state changes
by ~1e-5 relative (amplitude 0.183715 with the exact kink vs 0.183717
smoothed, N = 96, H = 20); set
``phi_f_smoothing=0`` for the exact closure.  When φ0 itself is within the
window the exact closure is used (so that the USF stays a steady state).

Spatial discretization (method of lines)
----------------------------------------
Chebyshev collocation on the N + 1 Lobatto nodes, the grids of
``operators.collocation``: u', v', T' live on the nodes (wall values of u', v'
are zero; the two wall values of T are solved from the wall condition), and
the density lives on the N − 1 *interior* nodes, i.e. in P_{N−2} (the
P_N–P_{N−2} pair).  The density has no diffusion and enters the momentum
equations only through ∂p/∂y, so with equal order (φ ∈ P_N) the polynomial
T_N(2y), whose derivative vanishes at every interior node, would be an
undamped, invisible checkerboard (the spurious ω = 0 mode of the equal-order
eigenproblem); P_{N−2} has no such kernel and needs neither a filter nor
dealiasing.  Wherever the coefficients need φ at a wall node, its P_{N−2}
interpolant is evaluated there (exact).

Mass.  Continuity is collocated in flux form at the interior nodes,
∂φ_j/∂t = −(D F)_j with F = φ v on all nodes (F = 0 at the walls).  The mass
M = ∫φ dy is the exact integral of the P_{N−2} interpolant (Clenshaw–Curtis
weights composed with the interpolation).  For even N, DF has degree N − 1,
its interior interpolant differs from it by a multiple of U_{N−1}(2y) (odd, zero
integral), so dM/dt = −[F]_{−1/2}^{1/2} = 0 holds identically for the
semi-discrete system.  BDF, a linear multistep method, preserves linear
invariants (up to the Newton residual along w^T J ≈ 0), so M is conserved
to round-off (measured ≤ 1e-15 relative, also through the strongly nonlinear
transition; the check asks 1e-10).  N must therefore be even.

The linearisation of this semi-discrete system about the USF is, term by
term, the collocation matrix of ``operators.collocation`` (plus the neutral
mean-density mode, which the eigenproblem factors out), so the eigenvalues
of ``linearised_operator`` agree with ``solve`` (~1e-8, limited by the
finite-difference Jacobian) and the linear phase of a simulation grows at the
eigenvalue (measured within 5e-7 relative).

Time integration: why not Dedalus
---------------------------------
Dedalus 3.0.5 can evaluate arbitrary grid functions of the fields
(``GeneralFunction``/``UnaryGridFunction``), so the f_i(φ) could be written
as explicit nonlinear terms of an IMEX scheme (RK222/SBDF2) with the
linearisation about the USF on the implicit side.  We do not, for two
reasons measured on this problem:

* The remainder is stiff.  In the banded state the coefficients are far from
  their base values (η ranges over 0.44–3.3 against η0 = 0.46 for φ0 = 0.5,
  H = 40), so the explicit part holds diffusion operators (η − η0)/(φH²) ∂²:
  the spectral radius of J(saturated) − J(USF) is 1.7e4 at N = 64 (with
  eigenvalues up to Re = +5.5).  An IMEX step would need dt ≲ 1e-4, i.e.
  ~1e8 steps to reach t ~ 1e4, where the ω ~ 1e-3 dynamics happens, and the
  "implicit coefficient at least half the true one" rule of semi-implicit
  schemes is violated 7-fold.  Re-linearising Dedalus's implicit operator
  every step is not something its IVP solver supports.
* Exact mass conservation.  Dedalus's tau terms enter the continuity
  equation and their integral does not vanish in general, so ∫φ would be
  conserved only to the truncation error.

We therefore use ``scipy.integrate.BDF`` (variable-order, variable-step BDF
with Newton iterations): fully implicit, so the step is limited by accuracy
alone and follows the slow dynamics (it takes the cap ``dt`` in the linear
and saturated phases).  The Jacobian is ours (``ChannelModel.jacobian``,
central differences with a fixed step, one vectorised call): scipy's own
finite-difference Jacobian scales its step with |X| and atol, ~1e-18 on a
1e-4 perturbation, and Newton then stalls.  (``scipy.integrate.Radau``, an
L-stable method, gives the same trajectories, so the wall instability above
is not a time-stepping artefact.)

Checkpoints and outputs
-----------------------
The run is divided into segments of ``checkpoint_every`` (a multiple of dt);
BDF is restarted at every segment boundary, and the state, the time series
and the snapshots are written to ``out/checkpoint.npz`` atomically there.
Re-running ``simulate`` with the same ``out`` (and the same parameters) resumes
from the last checkpoint and gives the same numbers as an uninterrupted run
(the segment boundaries are the same); a larger ``t_end`` extends a run.
"""
from __future__ import annotations

import hashlib
import io
import json
import logging
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._io import atomic_write_bytes, atomic_write_with
from .._validation import positive_int, real_array
from ..discretization.chebyshev import (barycentric_matrix, chebyshev_nodes, clenshaw_curtis_weights,
                                        differentiation_matrices, interior_barycentric_weights)
from ..physics.base_state import USF
from ..physics.gdl import GDL
from ..physics.pair_correlation import PairCorrelation

logger = logging.getLogger(__name__)

MASS_TOL = 1e-10
DEFAULT_SMOOTHING = 0.01
DEFAULT_THERMAL_WALL = "flux"
GROWTH_TOL = 0.01
DEFAULT_INIT = {"mode": 1, "amplitude": 1e-4}
DEFAULT_FORMATS = ("json", "csv", "png", "hdf5")
CHECKPOINT = "checkpoint.npz"
_FORMAT_VERSION = 1
FIELD_NAMES = ("phi", "u", "v", "T")
JAC_STEP = 1e-6
MAX_RESTARTS = 3
THERMAL_WALLS = ("neumann", "flux")


# --------------------------------------------------------------------------- closure at φ_f

@dataclass(frozen=True)
class SmoothedPairCorrelation(PairCorrelation):
    """χ(φ) of eq. eqn:chi_T with its two branches blended by a C² quintic
    smoothstep over |φ − φ_f| < delta (identical to the paper's χ outside);
    ``dlnchi`` is the exact logarithmic derivative of the blend."""

    delta: float = 0.01

    def _blend(self, phi):
        """Smoothstep s(φ) (0 below φ_f − δ, 1 above φ_f + δ) and ds/dφ."""
        x = np.clip((np.real(phi) - self.phi_f + self.delta) / (2 * self.delta), 0.0, 1.0)
        s = x**3 * (10 - 15 * x + 6 * x**2)
        ds = 30 * x**2 * (1 - x)**2 / (2 * self.delta)
        return s, ds

    def _branches(self, phi):
        """Fluid and dense branches of eq. eqn:chi_T and their φ-derivatives,
        each continued across φ_f."""
        phi = np.asarray(phi)
        pf, pc = self.phi_f, self.phi_c
        fl = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
        dfl = fl * (-7.0 / (16.0 - 7.0 * phi) + 2.0 / (1.0 - phi))
        chi_f = (1.0 - 7.0 * pf / 16.0) / (1.0 - pf) ** 2
        de = chi_f * (pc - pf) / (pc - phi)
        dde = de / (pc - phi)
        return fl, dfl, de, dde

    def _inside(self, phi):
        return np.abs(np.real(phi) - self.phi_f) < self.delta

    def chi(self, phi):
        fl, _, de, _ = self._branches(phi)
        s, _ = self._blend(phi)
        return np.where(self._inside(phi), (1 - s) * fl + s * de, super().chi(phi))

    def dlnchi(self, phi):
        fl, dfl, de, dde = self._branches(phi)
        s, ds = self._blend(phi)
        c = (1 - s) * fl + s * de
        return np.where(self._inside(phi), ((1 - s) * dfl + s * dde + ds * (de - fl)) / c, super().dlnchi(phi))


@dataclass(frozen=True)
class SmoothedGDL(GDL):
    """The GDL model with ``SmoothedPairCorrelation`` (see "The branch at φ_f")."""

    delta: float = 0.01

    @property
    def pair(self):
        return SmoothedPairCorrelation(self.phi_f, self.phi_c, self.delta)


def closure_model(model: GDL, smoothing: float) -> GDL:
    """The constitutive model the simulation evaluates: ``model`` itself for
    smoothing = 0, else the same variant with χ blended over |φ − φ_f| < smoothing."""
    if smoothing == 0:
        return model
    return SmoothedGDL(model.variant, model.phi_f, model.phi_c, float(smoothing))


# --------------------------------------------------------------------------- discretization

class _OutOfDomain(RuntimeError):
    """The state left the domain of the transport coefficients."""


class ChannelModel:
    """Semi-discrete eq. 2deqs for one USF (see module docstring).

    The state vector X (length 4(N − 1)) holds the perturbations
    (φ', u', v', T') at the N − 1 interior Lobatto nodes ``y[1:N]``.
    ``smoothing`` is the half-width of the χ blend at φ_f (0: the exact
    closure; ``simulate`` passes ``phi_f_smoothing``), ``thermal_wall`` the wall
    condition for T ("flux" or "neumann", see the module docstring).
    ``rhs(X)`` accepts X of shape (n,) or (n, k) (columns evaluated at once,
    as ``BDF(vectorized=True)`` asks for its finite-difference Jacobian)."""

    def __init__(self, state: USF, N: int, smoothing: float = 0.0, thermal_wall: str = "flux"):
        if not isinstance(state, USF) or not state.scalar:
            raise ValueError(f"state must be a single (scalar) USF, got {state!r}")
        N = positive_int("N", N, minimum=8)
        if N % 2:
            raise ValueError(f"N must be even for exact mass conservation (see module docstring), got {N}")
        self.state, self.N = state, N
        smoothing = float(real_array("phi_f_smoothing", smoothing))
        if not 0 <= smoothing < 0.5 * min(state.model.phi_f, state.model.phi_c - state.model.phi_f):
            raise ValueError(f"phi_f_smoothing must be in [0, min(phi_f, phi_c - phi_f)/2), got {smoothing!r}")
        self.smoothing = smoothing
        if thermal_wall not in THERMAL_WALLS:
            raise ValueError(f"thermal_wall must be one of {THERMAL_WALLS}, got {thermal_wall!r}")
        self.thermal_wall = thermal_wall
        self.model = closure_model(state.model, smoothing)
        self.effects = state.effects
        self.phi0, self.T0, self.e, self.H = float(state.phi), float(state.T0), float(state.e), float(state.H)
        self.eta0 = float(state.eta)
        self.phi_c = float(self.model.phi_c)
        y = self.y = chebyshev_nodes(N)
        D = self.D = differentiation_matrices(N, order=1)[0]
        n = self.n = N - 1
        inner = self.inner = slice(1, N)
        self.yi = y[inner]
        self.E = barycentric_matrix(self.yi, interior_barycentric_weights(N), y)     # P_{N-2}: interior -> all
        self.P_dir = np.zeros((N + 1, n))
        self.P_dir[inner] = np.eye(n)
        self.P_T = self.P_dir.copy()
        self.P_T[[0, N]] = -np.linalg.solve(D[[0, N]][:, [0, N]], D[[0, N]][:, inner])
        self.Di = np.ascontiguousarray(D[inner])
        self.D_phi = D @ self.E
        self.D_dir = D @ self.P_dir
        self.D_T = D @ self.P_T
        self.Dww = D[[0, N]][:, [0, N]].copy()
        self.Dwi = np.ascontiguousarray(D[[0, N]][:, inner])
        self.walls = [0, N]
        self.w = clenshaw_curtis_weights(N)                 # ∫ over the degree-N interpolant
        self.w_phi = self.w @ self.E                        # exact ∫ of the P_{N-2} density
        self.Hm2 = self.H ** -2
        self.nfev = 0
        self.njev = 0

    # ---- state vector <-> fields --------------------------------------------------
    def split(self, X):
        n = self.n
        return X[:n], X[n:2 * n], X[2 * n:3 * n], X[3 * n:4 * n]

    def _wall_temperature(self, T_int, phi_wall, phiy_wall, f_wall=None):
        """Full T at the two wall nodes from the interior values.

        ``"neumann"``: ∂T/∂y = 0.  ``"flux"``: zero heat flux,
        κ ∂T/∂y + μ ∂φ/∂y = √T (f4 ∂T/∂y + f4h T ∂φ/∂y) = 0, i.e.
        ∂T/∂y + r T = 0 with r = (f4h/f4) ∂φ/∂y at the wall -- linear in T,
        so the two wall values solve a 2×2 system per column."""
        rhs = -(self.Dwi @ T_int)
        if self.thermal_wall == "neumann" or not self.effects.dufour:
            return np.linalg.solve(self.Dww, rhs)
        if f_wall is None:
            f_wall = self.model._evaluate(phi_wall, self.e)
        r = f_wall["f4h"] / f_wall["f4"] * phiy_wall            # (2, k)
        a11, a12 = self.Dww[0, 0] + r[0], self.Dww[0, 1]
        a21, a22 = self.Dww[1, 0], self.Dww[1, 1] + r[1]
        det = a11 * a22 - a12 * a21
        return np.stack([(a22 * rhs[0] - a12 * rhs[1]) / det, (a11 * rhs[1] - a21 * rhs[0]) / det])

    def _temperature(self, a, d, phi=None, f=None, phiy=None):
        """Full T on all nodes (columns of a, d)."""
        if self.thermal_wall == "neumann" or not self.effects.dufour:
            return self.T0 + self.P_T @ d
        if phi is None:
            phi = self.phi0 + self.E @ a
        w = self.walls
        phiy_w = (self.D_phi[w] @ a) if phiy is None else phiy[w]
        T = np.empty((self.N + 1,) + np.shape(d)[1:])
        T[self.inner] = self.T0 + d
        fw = None if f is None else {k: f[k][w] for k in ("f4", "f4h")}
        T[w] = self._wall_temperature(T[self.inner], phi[w], phiy_w, fw)
        return T

    def perturbation_fields(self, X) -> dict:
        """φ', u', v', T' on all N + 1 nodes."""
        a, b, c, d = self.split(np.asarray(X))
        return {"phi": self.E @ a, "u": self.P_dir @ b, "v": self.P_dir @ c,
                "T": self._temperature(a, d) - self.T0}

    def fields(self, X) -> dict:
        """Full fields φ, u, v, T on all N + 1 nodes."""
        p = self.perturbation_fields(X)
        yy = self.y if np.ndim(p["u"]) == 1 else self.y[:, None]
        return {"phi": self.phi0 + p["phi"], "u": yy + p["u"], "v": p["v"], "T": self.T0 + p["T"]}

    def base_fields(self) -> dict:
        one = np.ones_like(self.y)
        return {"phi": self.phi0 * one, "u": self.y.copy(), "v": 0 * one, "T": self.T0 * one}

    def pack(self, phi_i, u_i, v_i, T_i) -> np.ndarray:
        """State vector from perturbation values at the interior nodes."""
        return np.concatenate([np.asarray(a, dtype=float).ravel() for a in (phi_i, u_i, v_i, T_i)])

    @property
    def size(self) -> int:
        return 4 * self.n

    def mass(self, X) -> float:
        """M = ∫ φ dy (exact for the P_{N−2} density)."""
        return float(self.phi0 * np.sum(self.w_phi) + self.w_phi @ self.split(X)[0])

    # ---- right-hand side ------------------------------------------------------------
    def rhs(self, X) -> np.ndarray:
        X = np.asarray(X, dtype=float)
        vec = X.ndim == 1
        if vec:
            X = X[:, None]
        self.nfev += X.shape[1]
        a, b, c, d = self.split(X)
        phi = self.phi0 + self.E @ a
        bad = np.any((phi <= 0) | (phi >= self.phi_c) | ~np.isfinite(phi), axis=0)
        if np.any(bad):         # outside the model's domain: NaN makes BDF shrink the step
            phi = np.where(bad, self.phi0, phi)
        f = self.model._evaluate(phi, self.e)       # the f_i of the variant, real φ (no derivatives needed)
        phiy = self.D_phi @ a
        T = self._temperature(a, d, phi, f, phiy)
        badT = np.any((T <= 0) | ~np.isfinite(T), axis=0)
        if np.any(badT):
            bad = bad | badT
            T = np.where(badT, self.T0, T)
        v = self.P_dir @ c
        uy = 1.0 + self.D_dir @ b
        vy = self.D_dir @ c
        Ty = self.D @ T
        sT = np.sqrt(T)
        ef = self.effects
        p = f["f1"] * T
        eta = f["f2"] * sT
        gamma = f["f3"] * sT if ef.bulk_viscosity else 0.0
        lam = gamma - eta                                # λ = γ − (2/d) η, d = 2
        normal = lam + 2.0 * eta
        kappa = f["f4"] * sT
        D0 = f["f5"] * T * sT
        inner = self.inner
        phi_i = phi[inner]
        dphi = -(self.Di @ (phi * v))
        du = -(v * uy)[inner] + self.Hm2 * (self.Di @ (eta * uy)) / phi_i
        dv = -(v * vy)[inner] + self.Hm2 * (self.Di @ (normal * vy - p)) / phi_i
        flux = kappa * Ty
        if ef.dufour:
            flux = flux + f["f4h"] * T * sT * phiy
        heating = eta * uy**2 + normal * vy**2 if ef.viscous_heating else self.eta0
        work = p + f["f5u"] * T if ef.dissipation_divergence else p
        source = heating - D0 - work * vy
        dT = -(v * Ty)[inner] + (self.Hm2 * (self.Di @ flux) + source[inner]) / phi_i
        out = np.concatenate([dphi, du, dv, dT], axis=0)
        if np.any(bad):
            out[:, bad] = np.nan
        return out[:, 0] if vec else out

    def jacobian(self, X, h: float = JAC_STEP) -> np.ndarray:
        """∂rhs/∂X at X by central differences with a fixed absolute step h
        (the fields are O(1), so h = 1e-6 balances truncation, ~h², against
        round-off, ~1e-16/h; the columns are evaluated in one vectorised call).

        scipy's own finite-difference Jacobian scales its step with |X| and
        atol; on a perturbation vector of size ~1e-4 with atol ~1e-10 that step
        is ~1e-18 and the Jacobian is round-off noise (Newton then stalls)."""
        X = np.asarray(X, dtype=float)
        I = np.eye(self.size) * h
        plus, minus = self.rhs(X[:, None] + I), self.rhs(X[:, None] - I)
        J = (plus - minus) / (2 * h)
        bad = ~np.all(np.isfinite(J), axis=0)
        if np.any(bad):          # at the edge of the domain: one-sided where the other side is outside
            f0 = self.rhs(X)[:, None]
            fwd = (plus - f0) / h
            bwd = (f0 - minus) / h
            J[:, bad] = np.where(np.all(np.isfinite(fwd[:, bad]), axis=0), fwd[:, bad], bwd[:, bad])
        self.njev += 1
        if not np.all(np.isfinite(J)):
            raise _OutOfDomain("the Jacobian cannot be evaluated: the state is at the edge of the "
                               "model's domain (phi near 0 or phi_c, or T near 0)")
        return J

    def linearised_operator(self, h: float = JAC_STEP) -> np.ndarray:
        """Jacobian of ``rhs`` at the USF (X = 0) by central differences."""
        return self.jacobian(np.zeros(self.size), h)

    # ---- diagnostics -----------------------------------------------------------------
    def domain_violation(self, X) -> str | None:
        F = self.fields(X)
        phi, T = F["phi"], F["T"]
        if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(T))):
            return "non-finite density or temperature"
        if phi.min() <= 0 or phi.max() >= self.phi_c:
            return (f"the density left (0, phi_c = {self.phi_c:g}): min phi = {phi.min():.6g}, "
                    f"max phi = {phi.max():.6g}")
        if T.min() <= 0:
            return f"the temperature became non-positive: min T = {T.min():.6g}"
        return None


def linearised_operator(state: USF, N: int = 64) -> np.ndarray:
    """The linearisation of the simulated equations about the USF (a
    4(N − 1) square matrix on the interior-node perturbations).  Its nonzero
    eigenvalues are those of eq. Loperator with the state's effects; one
    eigenvalue is 0 (the neutral mean-density mode, ∫φ' ≠ 0)."""
    return ChannelModel(state, N).linearised_operator()


# --------------------------------------------------------------------------- initial state

def _normalise_init(init) -> dict:
    if isinstance(init, SimulationResult):
        init = {"kind": "state", "y": init.y, **{k: init.final[k] for k in FIELD_NAMES}}
    if isinstance(init, dict) and init.get("kind") == "state":
        return _normalise_state_init(init)
    if init is None:
        init = dict(DEFAULT_INIT)
    elif isinstance(init, str):
        if init != "noise":
            raise ValueError(f"init must be a mapping or 'noise', got {init!r}")
        init = {"kind": "noise"}
    elif not isinstance(init, dict):
        raise ValueError(f"init must be a mapping like {DEFAULT_INIT}, got {init!r}")
    init = dict(init)
    allowed = {"kind", "mode", "index", "amplitude", "n_modes"}
    unknown = set(init) - allowed
    if unknown:
        raise ValueError(f"unknown init key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
    kind = init.get("kind")
    if kind is None:
        kind = "index" if "index" in init else ("noise" if "n_modes" in init and "mode" not in init else "mode")
    if kind not in ("mode", "index", "noise"):
        raise ValueError(f"init.kind must be 'mode', 'index' or 'noise', got {kind!r}")
    amp = float(real_array("init.amplitude", init.get("amplitude", DEFAULT_INIT["amplitude"])))
    if not amp > 0:
        raise ValueError(f"init.amplitude must be > 0, got {amp!r}")
    out = {"kind": kind, "amplitude": amp}
    if kind == "mode":
        out["mode"] = positive_int("init.mode", init.get("mode", 1), minimum=1)
    elif kind == "index":
        out["index"] = positive_int("init.index", init["index"], minimum=0)
    else:
        out["n_modes"] = positive_int("init.n_modes", init.get("n_modes", 8), minimum=1)
    return out


def _normalise_state_init(init: dict) -> dict:
    """``{"kind": "state", "y", "phi", "u", "v", "T", "scale"}``: full fields on
    Chebyshev–Lobatto nodes ``y`` (any N'), e.g. a previous result's final state
    (continuation in H or φ0).  The start is the USF plus ``scale`` times
    (fields − USF), interpolated to this grid, with the density shifted by a
    constant so that its mean is this state's φ0."""
    allowed = {"kind", "y", "scale", *FIELD_NAMES}
    unknown = set(init) - allowed
    if unknown:
        raise ValueError(f"unknown init key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
    missing = {"y", *FIELD_NAMES} - set(init)
    if missing:
        raise ValueError(f"init of kind 'state' needs {sorted(missing)}")
    y = np.asarray(real_array("init.y", init["y"]), dtype=float)
    if y.ndim != 1 or y.size < 9 or not np.allclose(y, chebyshev_nodes(y.size - 1), rtol=0, atol=1e-12):
        raise ValueError("init.y must be the Chebyshev–Lobatto nodes of a simulation grid (result.y)")
    fields_ = {k: np.asarray(real_array(f"init.{k}", init[k]), dtype=float) for k in FIELD_NAMES}
    for k, v in fields_.items():
        if v.shape != y.shape:
            raise ValueError(f"init.{k} must have the shape of init.y {y.shape}, got {v.shape}")
    scale = float(real_array("init.scale", init.get("scale", 1.0)))
    digest = hashlib.sha1(np.concatenate([y, *fields_.values()]).tobytes()).hexdigest()
    return {"kind": "state", "y": y, **fields_, "scale": scale, "sha1": digest}


def _init_key(init: dict) -> dict:
    """The JSON-able identity of an initial condition (for checkpoints)."""
    if init["kind"] == "state":
        return {"kind": "state", "scale": init["scale"], "sha1": init["sha1"]}
    return init


def _initial_state(cm: ChannelModel, init: dict, seed: int):
    """(X0, info): the USF plus ε × an eigenmode (real part of the normalised
    eigenfunction, φ'(−1/2) = ε), ε × smooth random noise, or a given state."""
    yi = cm.yi
    if init["kind"] == "state":
        from ..discretization.chebyshev import barycentric_interpolate
        base = {"phi": cm.phi0, "u": init["y"], "v": 0.0, "T": cm.T0}
        pert = [init["scale"] * barycentric_interpolate(init[k] - base[k], yi) for k in FIELD_NAMES]
        # the mean density is this state's φ0 (a state from another φ0 is shifted by a constant)
        pert[0] = pert[0] - (cm.w_phi @ pert[0]) / np.sum(cm.w_phi)
        from ..solvers.solve import solve
        spec = solve(cm.state, cm.N, k=6)
        info = {"kind": "state", "scale": init["scale"], "sha1": init["sha1"], "eigenvalue": None,
                "leading": complex(spec.leading), "leading_beta": int(spec.beta[0]),
                "unstable": [(complex(w), int(b)) for w, b in zip(spec.eigenvalues, spec.beta) if w.real > 0]}
        return cm.pack(*pert), info
    eps = init["amplitude"]
    if init["kind"] in ("mode", "index"):
        from ..solvers.solve import solve
        spec = solve(cm.state, cm.N)
        if init["kind"] == "mode":
            idx = np.nonzero(spec.beta == init["mode"])[0]
            if idx.size == 0:
                raise ValueError(f"no resolved eigenmode with beta = {init['mode']} at N = {cm.N} "
                                 f"(resolved betas: {sorted(set(spec.beta.tolist()))})")
            i = int(idx[0])                          # least stable of that β
        else:
            i = init["index"]
            if i >= len(spec):
                raise ValueError(f"init.index must be < {len(spec)} (resolved modes), got {i}")
        ef = spec.eigenfunction(i)(cm.y)
        # Re-normalise robustly: the density value of largest modulus -> 1 (this is
        # solve's φ'(−1/2) = 1 for the cos(πβ(y + 1/2)) shapes).  Modes without
        # density (e.g. the pure shear-diffusion modes when viscous heating is
        # off, φ' = v' = T' = 0) are normalised by their dominant field instead.
        size = {k: np.max(np.abs(ef[k])) / ref for k, ref in
                zip(FIELD_NAMES, (cm.phi0, 1.0, 1.0, cm.T0))}
        has_density = size["phi"] >= 1e-8 * max(size.values())
        lead = "phi" if has_density else max(size, key=size.get)
        z = ef[lead][np.argmax(np.abs(ef[lead]))]
        X0 = eps * cm.pack(*(np.real(ef[k][cm.inner] / z) for k in FIELD_NAMES))
        if not has_density:
            X0[:cm.n] = 0.0                          # round-off density of a density-free mode
        info = {"kind": init["kind"], "index": i, "beta": int(spec.beta[i]),
                "eigenvalue": complex(spec.eigenvalues[i]), "leading": complex(spec.leading),
                "leading_beta": int(spec.beta[0]), "amplitude": eps, "normalised_by": lead,
                "growth_quantity": "amplitude" if has_density else "perturbation_norm",
                "unstable": [(complex(w), int(b)) for w, b in zip(spec.eigenvalues, spec.beta) if w.real > 0]}
        return X0, info
    rng = np.random.default_rng(seed)
    K = init["n_modes"]
    k = np.arange(1, K + 1)
    s = np.pi * (yi[:, None] + 0.5) * k[None, :]
    decay = 1.0 / k**2
    phi = np.cos(s) @ (rng.standard_normal(K) * decay)
    u = np.sin(s) @ (rng.standard_normal(K) * decay)
    v = np.sin(s) @ (rng.standard_normal(K) * decay)
    T = np.cos(s) @ (rng.standard_normal(K) * decay) + rng.standard_normal() * 0.5
    phi -= (cm.w_phi @ phi) / np.sum(cm.w_phi)       # zero mean density (exact quadrature)
    scale = eps / np.max(np.abs(cm.E @ phi))
    X0 = cm.pack(scale * phi, scale * u, scale * v, scale * cm.T0 * T)
    from ..solvers.solve import solve
    spec = solve(cm.state, cm.N, k=6)
    info = {"kind": "noise", "seed": int(seed), "n_modes": K, "amplitude": eps,
            "eigenvalue": complex(spec.leading), "beta": int(spec.beta[0]), "index": 0,
            "leading": complex(spec.leading), "leading_beta": int(spec.beta[0]),
            "unstable": [(complex(w), int(b)) for w, b in zip(spec.eigenvalues, spec.beta) if w.real > 0]}
    return X0, info


# --------------------------------------------------------------------------- result

SERIES = ("t", "mass", "mass_error", "amplitude", "amplitude_max", "perturbation_norm", "kinetic_energy",
          "thermal_energy", "phi_min", "phi_max", "T_min", "T_max", "shear_rate_min", "shear_rate_max")


@dataclass
class SimulationResult:
    """What ``simulate`` returns.

    Attributes
    ----------
    state, N, y
        The USF, the Chebyshev degree and the N + 1 Lobatto nodes (ascending).
    t : ndarray
        Sample times (every dt).
    series : dict of ndarray
        Time series at ``t``: ``mass`` (∫φ dy), ``mass_error`` (relative to the
        initial mass), ``amplitude`` = ‖φ − φ0‖₂ = (∫(φ − φ0)² dy)^{1/2},
        ``amplitude_max`` = max|φ − φ0|, ``perturbation_norm`` (L2 of all four
        perturbations), ``kinetic_energy`` = ∫ φ(u² + v²)/2 dy,
        ``thermal_energy`` = ∫ φ T dy, ``phi_min/max``, ``T_min/max``,
        ``shear_rate_min/max`` (∂u/∂y), and ``modes`` (shape (n_t, n_modes + 1)):
        a_β = 2∫(φ − φ0) cos(πβ(y + 1/2)) dy (a_0 = ∫(φ − φ0) dy), the
        amplitudes of the linear eigenfunctions' density shapes.
    snapshot_t, snapshots
        Snapshot times and {"phi", "u", "v", "T"} arrays (n_snap, N + 1).
    final : dict
        Last accepted state: ``t``, the four fields on ``y`` and ``X``.
    checks : dict
        ``mass`` (max relative error, tol 1e-10), ``growth`` (fitted linear
        growth rate vs the eigenvalue, tol 1 %), ``domain`` (φ in (0, φ_c),
        T > 0); each with ``ok``.
    band : dict
        The final state's structure: density contrast, dense/dilute positions,
        shear rate in the dense and dilute regions, saturation rate.
    status : {"completed", "left_domain", "solver_failed"}
    message : str
    init : dict
        Initial condition and the eigenvalue it is compared with.
    run_time : float
        Wall-clock seconds, summed over resumed sessions.
    steps, nfev : int
        BDF steps and right-hand-side evaluations (columns), summed.
    restarts : int
        BDF restarts with a looser atol after a failed step (see simulate).
    files : dict
        Written output files by kind.
    """

    state: USF
    N: int
    y: np.ndarray
    t: np.ndarray
    series: dict
    snapshot_t: np.ndarray
    snapshots: dict
    final: dict
    checks: dict
    band: dict
    status: str
    message: str
    init: dict
    run_time: float
    steps: int
    nfev: int
    restarts: int = 0
    options: dict = field(default_factory=dict)
    files: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """Every available check passed and the run completed."""
        return self.status == "completed" and all(c.get("ok") is not False for c in self.checks.values())

    @property
    def growth_rate(self) -> float | None:
        return self.checks.get("growth", {}).get("measured")

    @property
    def mass_error(self) -> float:
        return float(self.checks["mass"]["max_relative_error"])

    def summary(self) -> dict:
        """JSON-ready summary (no arrays of the time series)."""
        s = self.state
        return {
            "parameters": {"phi": float(s.phi), "e": float(s.e), "H": float(s.H), "variant": s.model.variant,
                           "effects": s.effects.as_dict()},
            "N": self.N, "status": self.status, "message": self.message,
            "t_end": float(self.final["t"]), "init": _jsonable_init(self.init),
            "checks": self.checks, "band": self.band, "run_time_s": self.run_time,
            "steps": self.steps, "nfev": self.nfev, "restarts": self.restarts, "options": self.options,
            "files": self.files,
        }


def _jsonable_init(info: dict) -> dict:
    out = {}
    for k, v in info.items():
        if isinstance(v, complex):
            out[k] = {"re": v.real, "im": v.imag}
        elif k == "unstable":
            out[k] = [{"re": w.real, "im": w.imag, "beta": b} for w, b in v]
        else:
            out[k] = v
    return out


# --------------------------------------------------------------------------- recording

class _Recorder:
    def __init__(self, cm: ChannelModel, n_modes: int):
        self.cm = cm
        self.n_modes = n_modes
        beta = np.arange(n_modes + 1)
        self.cos = np.cos(np.pi * beta[None, :] * (cm.y[:, None] + 0.5))
        wt = np.where(beta == 0, 1.0, 2.0)
        self.mode_weights = (cm.w[:, None] * self.cos) * wt[None, :]
        self.rows: list = []
        self.modes: list = []
        self.snap_t: list = []
        self.snaps: list = []
        self.mass0 = None

    def row(self, t, X) -> dict:
        cm = self.cm
        P = cm.perturbation_fields(X)
        F = cm.fields(X)
        uy = 1.0 + cm.D_dir @ cm.split(X)[1]
        M = cm.mass(X)
        if self.mass0 is None:
            self.mass0 = M
        w = cm.w
        return {
            "t": t, "mass": M, "mass_error": abs(M - self.mass0) / abs(self.mass0),
            "amplitude": math.sqrt(max(w @ P["phi"] ** 2, 0.0)),
            "amplitude_max": float(np.max(np.abs(P["phi"]))),
            "perturbation_norm": math.sqrt(max(sum(w @ P[k] ** 2 for k in FIELD_NAMES), 0.0)),
            "kinetic_energy": float(w @ (0.5 * F["phi"] * (F["u"] ** 2 + F["v"] ** 2))),
            "thermal_energy": float(w @ (F["phi"] * F["T"])),
            "phi_min": float(F["phi"].min()), "phi_max": float(F["phi"].max()),
            "T_min": float(F["T"].min()), "T_max": float(F["T"].max()),
            "shear_rate_min": float(uy.min()), "shear_rate_max": float(uy.max()),
        }

    def record(self, t, X, snapshot: bool):
        self.rows.append([self.row(t, X)[k] for k in SERIES])
        self.modes.append(self.cm.perturbation_fields(X)["phi"] @ self.mode_weights)
        if snapshot:
            F = self.cm.fields(X)
            self.snap_t.append(t)
            self.snaps.append(np.stack([F[k] for k in FIELD_NAMES]))

    def arrays(self):
        rows = np.array(self.rows, dtype=float).reshape(-1, len(SERIES))
        series = {k: rows[:, j].copy() for j, k in enumerate(SERIES)}
        series["modes"] = np.array(self.modes, dtype=float).reshape(-1, self.n_modes + 1)
        snaps = np.array(self.snaps, dtype=float).reshape(-1, 4, self.cm.N + 1)
        return series, np.array(self.snap_t, dtype=float), {k: snaps[:, j] for j, k in enumerate(FIELD_NAMES)}

    def restore(self, rows, modes, snap_t, snaps, mass0):
        self.rows = [list(r) for r in rows]
        self.modes = [m for m in modes]
        self.snap_t = list(snap_t)
        self.snaps = [s for s in snaps]
        self.mass0 = mass0


# --------------------------------------------------------------------------- checks

def growth_fit(t, amplitude, *, window=(1e-3, 10.0), t_min=0.0):
    """Least-squares slope of log(amplitude) over the linear phase: the samples
    from ``t_min`` on, up to the first one whose amplitude relative to the one
    at ``t_min`` leaves (window[0], window[1]).  Returns (rate, t0, t1, n)."""
    t = np.asarray(t, dtype=float)
    A = np.asarray(amplitude, dtype=float)
    start = int(np.searchsorted(t, t_min - 1e-12 * max(1.0, abs(t_min))))
    if start >= t.size or A[start] <= 0:
        return None, None, None, 0
    rel = A[start:] / A[start]
    outside = np.nonzero(~((rel > window[0]) & (rel < window[1])))[0]
    stop = start + (int(outside[0]) if outside.size else rel.size)
    n = stop - start
    if n < 5:
        return None, None, None, n
    tt, la = t[start:stop], np.log(A[start:stop])
    rate = float(np.polyfit(tt, la, 1)[0])
    return rate, float(tt[0]), float(tt[-1]), n


def _checks(t, series, init, status, message, window, noise_fit_start):
    checks = {}
    me = series["mass_error"]
    checks["mass"] = {"max_relative_error": float(np.max(me)) if me.size else 0.0, "tol": MASS_TOL,
                      "ok": bool(me.size == 0 or np.max(me) <= MASS_TOL)}
    ok_dom = status != "left_domain"
    checks["domain"] = {"ok": bool(ok_dom), "phi_min": float(np.min(series["phi_min"])) if t.size else None,
                        "phi_max": float(np.max(series["phi_max"])) if t.size else None,
                        "T_min": float(np.min(series["T_min"])) if t.size else None,
                        "message": "" if ok_dom else message}
    omega = init.get("eigenvalue")
    if omega is not None:
        t_min = 0.0 if init["kind"] != "noise" else noise_fit_start
        quantity = init.get("growth_quantity", "amplitude")
        rate, t0, t1, n = growth_fit(t, series[quantity], window=window, t_min=t_min)
        g = {"eigenvalue": {"re": omega.real, "im": omega.imag}, "beta": init.get("beta"), "quantity": quantity,
             "window": window, "t_fit": [t0, t1], "samples": n, "tol": GROWTH_TOL}
        if rate is None:
            g.update(measured=None, relative_error=None, ok=None,
                     note="linear phase too short for a fit (fewer than 5 samples)")
        else:
            rel = abs(rate - omega.real) / abs(omega.real)
            g.update(measured=rate, relative_error=rel, ok=bool(rel <= GROWTH_TOL))
            beta = init.get("beta")
            modes = series["modes"]
            if beta is not None and beta < modes.shape[1] and init["kind"] != "noise" and quantity == "amplitude":
                r2, *_ = growth_fit(t, np.abs(modes[:, beta]), window=window, t_min=t_min)
                g["measured_mode_amplitude"] = r2
        if init["kind"] == "noise":
            g["note"] = "noise start: fitted from t_fit[0] on, against the leading eigenvalue"
        checks["growth"] = g
    return checks


def _band(cm: ChannelModel, X, t, series, omega):
    """Structure of the final state (banding diagnostics)."""
    F = cm.fields(X)
    P = cm.perturbation_fields(X)
    uy = 1.0 + cm.D_dir @ cm.split(X)[1]
    phi = F["phi"]
    yq = np.linspace(-0.5, 0.5, 401)
    from ..discretization.chebyshev import barycentric_interpolate
    pq = barycentric_interpolate(phi, yq)
    uq = barycentric_interpolate(uy, yq)
    dense = pq > cm.phi0
    out = {
        "t": float(t), "phi_min": float(pq.min()), "phi_max": float(pq.max()),
        "contrast": float(pq.max() - pq.min()),
        "amplitude": float(math.sqrt(max(cm.w @ P["phi"] ** 2, 0.0))),
        "amplitude_max": float(np.max(np.abs(pq - cm.phi0))),
        "y_densest": float(yq[np.argmax(pq)]), "y_most_dilute": float(yq[np.argmin(pq)]),
        "shear_rate_at_densest": float(uq[np.argmax(pq)]),
        "shear_rate_at_most_dilute": float(uq[np.argmin(pq)]),
        "dense_fraction_of_width": float(np.mean(dense)),
        "n_dense_regions": int(np.count_nonzero(np.diff(dense.astype(int)) == 1) + (1 if dense[0] else 0)),
    }
    A, tt = series["amplitude"], series["t"]
    if tt.size >= 3 and A[-1] > 0 and A[-2] > 0:
        k = max(1, min(10, tt.size // 10))
        if A[-1 - k] > 0:
            rate = float(np.log(A[-1] / A[-1 - k]) / (tt[-1] - tt[-1 - k]))
            out["final_log_growth_rate"] = rate
            if omega is not None and omega.real != 0:
                out["final_rate_over_linear"] = rate / abs(omega.real)
    return out


# --------------------------------------------------------------------------- checkpoints

def _fingerprint(state, N, init, seed, dt, rtol, atol, m_snap, m_ckpt, n_modes, smoothing, wall) -> str:
    s = state
    return json.dumps({"version": _FORMAT_VERSION, "phi": float(s.phi), "e": float(s.e), "H": float(s.H),
                       "variant": s.model.variant, "phi_f": s.model.phi_f, "phi_c": s.model.phi_c,
                       "effects": s.effects.as_dict(), "N": N, "init": init, "seed": int(seed),
                       "dt": dt, "rtol": rtol, "atol": atol, "snapshot_samples": m_snap,
                       "checkpoint_samples": m_ckpt, "n_modes": n_modes, "phi_f_smoothing": smoothing, "thermal_wall": wall},
                      sort_keys=True)


def _atomic_bytes(path: Path, data: bytes):
    return atomic_write_bytes(path, data)


def _write_checkpoint(path: Path, meta: dict, X, rec: _Recorder, final_X):
    series, snap_t, snaps = rec.arrays()
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps(meta)), X=np.asarray(X), final_X=np.asarray(final_X),
             rows=np.array(rec.rows, dtype=float).reshape(-1, len(SERIES)), modes=series["modes"],
             snap_t=snap_t, snaps=np.array(rec.snaps, dtype=float).reshape(-1, 4, rec.cm.N + 1),
             mass0=np.array(np.nan if rec.mass0 is None else rec.mass0))
    _atomic_bytes(path, buf.getvalue())


def _read_checkpoint(path: Path):
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["meta"]))
        return meta, {k: z[k].copy() for k in z.files if k != "meta"}


# --------------------------------------------------------------------------- main entry

def _bdf(BDF, cm: ChannelModel, t0, X0, t_bound, dt, rtol, atol):
    return BDF(lambda _t, X: cm.rhs(X), t0, X0, t_bound, max_step=dt, rtol=rtol, atol=atol,
               jac=lambda _t, X: cm.jacobian(X), vectorized=True)



def _multiple(name, value, dt, default):
    """A cadence given in time units, rounded to a whole number (>= 1) of dt."""
    if value is None:
        return default
    v = float(real_array(name, value))
    if not v > 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return max(1, int(round(v / dt)))


def simulate(state: USF, t_end: float, dt: float, N: int = 64, init=None, *, seed: int = 0,
             snapshot_every: float | None = None, checkpoint_every: float | None = None, out=None,
             formats=DEFAULT_FORMATS, resume: bool = True, rtol: float = 1e-6, atol: float | None = None,
             n_modes: int = 8, growth_window=(1e-3, 10.0), noise_fit_start: float | None = None,
             phi_f_smoothing: float = DEFAULT_SMOOTHING, thermal_wall: str = DEFAULT_THERMAL_WALL,
             quiet: bool = False,
             progress: bool | None = None) -> SimulationResult:
    """Integrate the nonlinear eq. 2deqs from a perturbed USF (module docstring).

    Parameters
    ----------
    state : USF
        Base state (φ0, e, H, GDL variant, effects).  The effect switches act
        on the nonlinear equations as described in the module docstring.
    t_end : float
        Final time (units of the inverse shear rate).
    dt : float
        Sampling interval of the time series and maximum BDF step.  BDF is
        adaptive below dt (it takes small steps in the first, fast transient
        and dt wherever its error estimate allows).
    N : int
        Chebyshev degree (even, >= 8); N + 1 Lobatto nodes.
    init : mapping or "noise"
        ``{"mode": β, "amplitude": ε}`` (default β = 1, ε = 1e-4): the USF plus
        ε times the real part of the least stable eigenfunction of mode number
        β from ``solve(state, N)`` (normalised φ'(−1/2) = 1); ``{"index": i,
        "amplitude": ε}``: the i-th resolved eigenmode; ``{"kind": "noise",
        "amplitude": ε, "n_modes": K}``: smooth random noise (K sine/cosine
        modes per field with 1/k² weights, zero mean density, max|φ'| = ε),
        seeded by ``seed``.
    snapshot_every, checkpoint_every : float
        Cadences in time units, rounded to multiples of dt (defaults 20 dt and
        500 dt).  Checkpoints are written only with ``out``.
    out : path, optional
        Output directory: ``summary.json``, ``timeseries.csv``,
        ``final_profiles.csv``, ``simulation.h5`` (and ``simulation.nc`` with
        "netcdf"), ``spacetime.png``, ``profiles.png``, ``growth.png``, and
        ``checkpoint.npz`` (resume: a rerun continues from it).
    formats : iterable
        Any of "json", "csv", "png", "hdf5", "netcdf".
    resume : bool
        Continue from ``out/checkpoint.npz`` if present (it must come from the
        same parameters); False starts afresh and overwrites.
    rtol, atol : float
        BDF tolerances on the perturbation vector.  Each segment uses
        atol_seg = max(atol, rtol · max|X|) with X the perturbation at the
        segment start (atol default 1e-6 ε): absolute errors are judged against
        the perturbation's current size, so the linear phase is resolved to
        rtol of an ε-sized perturbation and a saturated state is not held to an
        atol below the round-off of its right-hand side (~1e-12 in a strong
        band, which with atol ~ 1e-9 made Newton's convergence test fail on
        noise in a steady state).  Should BDF still fail, it is restarted from
        the last accepted state with a 10× looser atol, up to 3 times
        (``restarts`` counts them); then the run stops as ``solver_failed``.
    n_modes : int
        Number of cos(πβ(y + 1/2)) density amplitudes recorded (β = 0..n_modes).
    growth_window : (lo, hi)
        The linear phase for the growth-rate fit: from the start until
        ‖φ − φ0‖₂ first leaves (lo, hi) × its initial value.
    noise_fit_start : float, optional
        For a noise start, when the fit begins (default t_end/4, after the
        fast modes have decayed).
    phi_f_smoothing : float
        Half-width of the blend of the two branches of χ at φ_f (default 0.01;
        0 = the paper's closure with its kink; module docstring).
    thermal_wall : {"flux", "neumann"}
        Zero heat flux κ ∂T/∂y + μ ∂φ/∂y = 0 (default) or ∂T/∂y = 0 at the walls
        (module docstring: same linear problem and steady states; "neumann" is
        unstable at high N once bands are strong).
    quiet : bool
        No progress bar and no INFO logging of segments.
    progress : bool, optional
        Force the tqdm progress bar (stderr) on or off; default: on when not
        quiet and stderr is a terminal.

    Returns
    -------
    SimulationResult
        If φ leaves (0, φ_c) or T becomes non-positive the run stops, the
        status says so (``left_domain``) with a clear message, and everything
        up to the last valid state is kept and written.
    """
    if not isinstance(state, USF) or not state.scalar:
        raise ValueError(f"state must be a single (scalar) USF, got {state!r}")
    t_end = float(real_array("t_end", t_end))
    dt = float(real_array("dt", dt))
    if not t_end > 0:
        raise ValueError(f"t_end must be > 0, got {t_end!r}")
    if not 0 < dt <= t_end:
        raise ValueError(f"dt must be in (0, t_end = {t_end:g}], got {dt!r}")
    init_spec = _normalise_init(init)
    n_modes = positive_int("n_modes", n_modes, minimum=1)
    seed = int(positive_int("seed", seed, minimum=0))
    rtol = float(real_array("rtol", rtol))
    eps = init_spec.get("amplitude", 1e-4)
    atol = float(1e-6 * eps if atol is None else real_array("atol", atol))
    if not (rtol > 0 and atol > 0):
        raise ValueError(f"rtol and atol must be > 0, got {rtol!r}, {atol!r}")
    formats = tuple(formats)
    bad = set(formats) - {"json", "csv", "png", "hdf5", "netcdf"}
    if bad:
        raise ValueError(f"unknown output format(s) {sorted(bad)}; allowed: json, csv, png, hdf5, netcdf")
    lo, hi = (float(x) for x in growth_window)
    if not 0 < lo < 1 < hi:
        raise ValueError(f"growth_window must be (lo, hi) with 0 < lo < 1 < hi, got {growth_window!r}")
    m_snap = _multiple("snapshot_every", snapshot_every, dt, 20)
    m_ckpt = _multiple("checkpoint_every", checkpoint_every, dt, 500)
    if noise_fit_start is None:
        noise_fit_start = 0.25 * t_end

    phi_f_smoothing = float(real_array("phi_f_smoothing", phi_f_smoothing))
    if abs(float(state.phi) - state.model.phi_f) <= phi_f_smoothing:
        logger.warning("simulate: phi0 = %g lies within phi_f_smoothing = %g of phi_f; using the unsmoothed "
                       "closure so that the USF stays an exact steady state", float(state.phi), phi_f_smoothing)
        phi_f_smoothing = 0.0
    cm = ChannelModel(state, N, phi_f_smoothing, thermal_wall)
    X0, info = _initial_state(cm, init_spec, seed)
    rec = _Recorder(cm, n_modes)
    n_samples = int(math.floor(t_end / dt + 1e-9))            # samples k dt, k = 0..n_samples, plus t_end
    sample_t = lambda k: min(k * dt, t_end)                     # noqa: E731
    last_k = n_samples if abs(n_samples * dt - t_end) <= 1e-9 * t_end else n_samples + 1

    fp = _fingerprint(state, cm.N, _init_key(init_spec), seed, dt, rtol, atol, m_snap, m_ckpt, n_modes, cm.smoothing, cm.thermal_wall)
    out_dir = Path(out) if out is not None else None
    ckpt = out_dir / CHECKPOINT if out_dir is not None else None
    t_cur, X_cur, k_next = 0.0, X0.copy(), 0
    status, message = "running", ""
    steps = nfev = restarts = 0
    run_time_before = 0.0
    final_t, final_X = 0.0, X0.copy()
    if ckpt is not None and ckpt.exists() and resume:
        meta, arr = _read_checkpoint(ckpt)
        if meta.get("fingerprint") != fp:
            raise ValueError(f"{ckpt} was written by a run with other parameters; use another out "
                             f"directory or resume=False to start afresh")
        if meta["t"] > t_end * (1 + 1e-12):
            raise ValueError(f"{ckpt} is at t = {meta['t']:g}, past t_end = {t_end:g}; use another out "
                             f"directory, resume=False, or t_end >= {meta['t']:g}")
        t_cur, k_next, X_cur = float(meta["t"]), int(meta["k_next"]), arr["X"]
        status, message = meta["status"], meta["message"]
        if status == "completed":
            status = "running"          # a longer t_end extends a completed run
        steps, nfev, run_time_before = int(meta["steps"]), int(meta["nfev"]), float(meta["run_time"])
        restarts = int(meta.get("restarts", 0))
        final_t, final_X = float(meta["final_t"]), arr["final_X"]
        rec.restore(arr["rows"], arr["modes"], arr["snap_t"], arr["snaps"],
                    None if np.isnan(arr["mass0"]) else float(arr["mass0"]))
        if not quiet:
            logger.info("resuming %s from t = %g", ckpt, t_cur)
    if k_next == 0 and status == "running":
        viol = cm.domain_violation(X0)
        if viol is not None:
            status = "left_domain"
            message = f"the initial state is outside the model's domain: {viol}; nothing integrated"
        else:
            rec.record(0.0, X0, snapshot=True)
            k_next = 1

    from scipy.integrate import BDF
    show = (not quiet and sys.stderr.isatty()) if progress is None else bool(progress)
    try:
        from tqdm import tqdm
        bar = tqdm(total=t_end, initial=min(t_cur, t_end), file=sys.stderr, disable=not show, unit="t",
                   desc=f"simulate phi={float(state.phi):g} H={float(state.H):g}", leave=False,
                   bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} [{elapsed}<{remaining}]")
    except ImportError:      # pragma: no cover - tqdm is a dependency
        bar = None
    t_start_wall = time.perf_counter()
    nfev0 = cm.nfev
    try:
        while status == "running" and k_next <= last_k:
            # segment end: the next checkpoint sample or the last one
            k_seg = min(((k_next - 1) // m_ckpt + 1) * m_ckpt, last_k)
            t_seg = sample_t(k_seg)
            # absolute tolerance: the user's (default 1e-6 ε) or rtol × the current
            # perturbation size, whichever is larger (see rtol, atol in the docstring)
            atol_seg = max(atol, rtol * float(np.max(np.abs(X_cur))))
            solver = _bdf(BDF, cm, t_cur, X_cur, t_seg, dt, rtol, atol_seg)
            t_prev = t_cur
            tries = 0
            while solver.status == "running":
                failure = None
                try:
                    msg = solver.step()
                    if solver.status == "failed":
                        failure = f"{msg}"
                except _OutOfDomain as exc:
                    status = "left_domain"
                    Fy = cm.fields(solver.y)
                    viol = cm.domain_violation(solver.y) or (
                        f"min phi = {Fy['phi'].min():.6g}, max phi = {Fy['phi'].max():.6g} "
                        f"(phi_c = {cm.phi_c:g}), min T = {Fy['T'].min():.6g}")
                    message = (f"stopped near t = {solver.t:.6g}: {exc} ({viol}); results up to the last "
                               f"valid state (t = {final_t:.6g}) are kept")
                    break
                except (ValueError, np.linalg.LinAlgError) as exc:
                    failure = f"{exc}"
                if failure is not None:
                    if tries < MAX_RESTARTS:
                        # restart BDF from the last accepted state with a 10x looser atol:
                        # Newton's convergence test fails on round-off alone when the
                        # residual noise of the right-hand side is not small against atol
                        tries += 1
                        restarts += 1
                        atol_seg *= 10.0
                        logger.info("BDF failed at t = %.6g (%s); restarting with atol = %.3g",
                                    solver.t, failure, atol_seg)
                        solver = _bdf(BDF, cm, final_t, final_X, t_seg, dt, rtol, atol_seg)
                        continue
                    status = "solver_failed"
                    message = (f"BDF failed at t = {solver.t:.6g} after {tries} restarts: {failure} (the state "
                               f"may be leaving the model's domain); last valid state kept, t = {final_t:.6g}")
                    break
                steps += 1
                viol = cm.domain_violation(solver.y)
                if viol is not None:
                    status = "left_domain"
                    message = (f"stopped at t = {solver.t:.6g}: {viol}; results up to the last valid "
                               f"state (t = {final_t:.6g}) are kept")
                    break
                t_new = solver.t
                times = []
                while k_next <= k_seg and sample_t(k_next) <= t_new + 1e-12 * max(1.0, t_new):
                    times.append(k_next)
                    k_next += 1
                if times:
                    dense = solver.dense_output() if sample_t(times[0]) < t_new else None
                    for k in times:
                        tk = sample_t(k)
                        Xk = solver.y if (dense is None or tk >= t_new) else dense(tk)
                        rec.record(tk, Xk, snapshot=(k % m_snap == 0 or k == last_k))
                final_t, final_X = t_new, solver.y.copy()
                if bar is not None:
                    bar.update(min(t_new, t_end) - min(t_prev, t_end))
                    t_prev = t_new
            if status != "running":
                break
            t_cur, X_cur = t_seg, solver.y.copy()
            if k_next > last_k:
                status = "completed"
            if ckpt is not None:
                meta = {"fingerprint": fp, "t": t_cur, "k_next": k_next, "status": status, "message": message,
                        "steps": steps, "nfev": nfev + cm.nfev - nfev0, "final_t": final_t, "restarts": restarts,
                        "run_time": run_time_before + time.perf_counter() - t_start_wall}
                _write_checkpoint(ckpt, meta, X_cur, rec, final_X)
            if not quiet:
                logger.info("t = %g: amplitude %.4g, mass error %.2g", t_cur, rec.rows[-1][3], rec.rows[-1][2])
    finally:
        if bar is not None:
            bar.close()
    if status == "running":       # nothing left to integrate (resumed at t_end)
        status = "completed"
    nfev += cm.nfev - nfev0
    run_time = run_time_before + time.perf_counter() - t_start_wall
    if status != "completed" and ckpt is not None:
        meta = {"fingerprint": fp, "t": t_cur, "k_next": k_next, "status": status, "message": message,
                "steps": steps, "nfev": nfev, "final_t": final_t, "run_time": run_time, "restarts": restarts}
        _write_checkpoint(ckpt, meta, X_cur, rec, final_X)
    if status != "completed":
        logger.warning("simulate: %s", message)

    series, snap_t, snaps = rec.arrays()
    t = series.pop("t")
    series["t"] = t
    checks = _checks(t, series, info, status, message, (lo, hi), noise_fit_start)
    final = {"t": float(final_t), "X": np.asarray(final_X), **cm.fields(final_X)}
    band = _band(cm, final_X, final_t, series, info.get("eigenvalue"))
    options = {"t_end": t_end, "dt": dt, "N": cm.N, "init": _init_key(init_spec), "seed": seed,
               "snapshot_every": m_snap * dt, "checkpoint_every": m_ckpt * dt, "rtol": rtol, "atol": atol,
               "n_modes": n_modes, "growth_window": [lo, hi], "phi_f_smoothing": cm.smoothing,
               "thermal_wall": cm.thermal_wall}
    result = SimulationResult(state=state, N=cm.N, y=cm.y.copy(), t=t, series=series, snapshot_t=snap_t,
                              snapshots=snaps, final=final, checks=checks, band=band, status=status,
                              message=message, init=info, run_time=run_time, steps=steps, nfev=nfev,
                              restarts=restarts, options=options)
    if out_dir is not None:
        result.files = write_outputs(result, out_dir, formats)
    return result


# --------------------------------------------------------------------------- outputs



def write_outputs(result: SimulationResult, out, formats=DEFAULT_FORMATS) -> dict:
    """Write the result's files into ``out`` (atomically); returns {kind: path}."""
    from .._io import write_csv, write_json
    out = Path(out)
    files = {}
    s = result.series
    base = {"phi": float(result.state.phi), "u": result.y, "v": 0.0 * result.y, "T": float(result.state.T0)}
    if "csv" in formats:
        cols = {k: s[k] for k in SERIES}
        for b in range(s["modes"].shape[1]):
            cols[f"mode_{b}"] = s["modes"][:, b]
        files["timeseries_csv"] = str(write_csv(out / "timeseries.csv", cols))
        prof = {"y": result.y}
        for k in FIELD_NAMES:
            prof[k] = result.final[k]
            prof[f"{k}_usf"] = np.broadcast_to(base[k], result.y.shape)
        files["profiles_csv"] = str(write_csv(out / "final_profiles.csv", prof))
    if "hdf5" in formats:
        files["hdf5"] = str(_write_hdf5(result, out / "simulation.h5"))
    if "netcdf" in formats:
        files["netcdf"] = str(_write_netcdf(result, out / "simulation.nc"))
    if "png" in formats:
        files.update(_plots(result, out))
    if "json" in formats:
        path = out / "summary.json"
        files["json"] = str(path)
        result.files = files
        write_json(path, result.summary())
    return files


def _write_hdf5(result: SimulationResult, path: Path):
    import h5py

    def writer(tmp):
        with h5py.File(tmp, "w") as h:
            h.attrs["summary"] = json.dumps(_plain(result.summary()))
            g = h.create_group("timeseries")
            for k, v in result.series.items():
                g.create_dataset(k, data=v)
            g = h.create_group("snapshots")
            g.create_dataset("t", data=result.snapshot_t)
            g.create_dataset("y", data=result.y)
            for k in FIELD_NAMES:
                g.create_dataset(k, data=result.snapshots[k])
            g = h.create_group("final")
            g.attrs["t"] = result.final["t"]
            g.create_dataset("y", data=result.y)
            for k in FIELD_NAMES:
                g.create_dataset(k, data=result.final[k])
    return atomic_write_with(path, writer)


def _write_netcdf(result: SimulationResult, path: Path):
    from scipy.io import netcdf_file

    def writer(tmp):
        f = netcdf_file(tmp, "w", version=2)
        try:
            f.summary = json.dumps(_plain(result.summary()))
            f.createDimension("time", result.t.size)
            f.createDimension("snapshot", result.snapshot_t.size)
            f.createDimension("y", result.y.size)
            f.createDimension("beta", result.series["modes"].shape[1])
            f.createVariable("y", "d", ("y",))[:] = result.y
            f.createVariable("snapshot_t", "d", ("snapshot",))[:] = result.snapshot_t
            for k, v in result.series.items():
                dims = ("time", "beta") if v.ndim == 2 else ("time",)
                f.createVariable(k if k != "t" else "time", "d", dims)[:] = v
            for k in FIELD_NAMES:
                f.createVariable(f"snapshot_{k}", "d", ("snapshot", "y"))[:] = result.snapshots[k]
                f.createVariable(f"final_{k}", "d", ("y",))[:] = result.final[k]
        finally:
            f.close()
    return atomic_write_with(path, writer)


def _plain(obj):
    from .._io import _jsonable
    return _jsonable(obj)


def _plots(result: SimulationResult, out: Path) -> dict:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .._io import save_figure
    files = {}
    s = result.state
    title = f"φ0={float(s.phi):g}, e={float(s.e):g}, H={float(s.H):g}"
    if result.snapshot_t.size >= 2:
        fig, ax = plt.subplots(figsize=(7, 4))
        m = ax.pcolormesh(result.snapshot_t, result.y, result.snapshots["phi"].T, shading="nearest",
                          cmap="viridis")
        fig.colorbar(m, ax=ax, label="φ")
        ax.set_xlabel("t (inverse shear rate)")
        ax.set_ylabel("y")
        ax.set_title(f"density space–time diagram, {title}")
        files["spacetime_png"] = str(save_figure(fig, out / "spacetime.png"))
    yq = np.linspace(-0.5, 0.5, 301)
    fig, axes = plt.subplots(1, 4, figsize=(12, 3.6), sharey=True)
    base = {"phi": float(s.phi) + 0 * yq, "u": yq, "v": 0 * yq, "T": float(s.T0) + 0 * yq}
    for ax, k in zip(axes, FIELD_NAMES):
        ax.plot(result.final[k], result.y, ".-", ms=2, lw=1, label=f"t = {result.final['t']:.4g}")
        ax.plot(base[k], yq, "k--", lw=1, label="USF")
        ax.set_xlabel(k)
    axes[0].set_ylabel("y")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"final profiles vs the USF, {title}")
    files["profiles_png"] = str(save_figure(fig, out / "profiles.png"))
    A = result.series["amplitude"]
    if A.size >= 2 and np.all(A > 0):
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.semilogy(result.t, A, label="‖φ − φ0‖₂")
        omega = result.init.get("eigenvalue")
        if omega is not None:
            ax.semilogy(result.t, A[0] * np.exp(omega.real * result.t), "k--", lw=1,
                        label=f"linear, Re ω = {omega.real:.4g}")
            ax.set_ylim(min(A.min(), A[0]) / 3, max(A.max(), A[0]) * 3)
        ax.set_xlabel("t")
        ax.set_ylabel("amplitude")
        ax.legend()
        ax.set_title(title)
        files["growth_png"] = str(save_figure(fig, out / "growth.png"))
    return files
