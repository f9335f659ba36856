"""The steady plane Couette flow between walls that slip and exchange energy:
the base state of real shear cells (Johnson–Jackson walls, ``physics.walls``).

With idealized walls the steady state is the USF (eq. baseState).  With
partial slip and wall energy exchange it is not uniform: boundary layers of
temperature and density of width O(1/H) and a slip velocity at each wall.
``couette_state`` finds it by Newton's method on the steady, x-independent
balance laws (``equations.nonlinear.right_hand_side`` with v = 0, which
impermeability and continuity force) and the wall conditions of
``equations.walls``, with the total mass fixed (∫φ dy = φ0), continued from
the idealized limit: a homotopy λ ∈ [0, 1] scales the JJ slip traction and the
wall's heat source, so that λ = 0 is no slip with zero heat flux — whose
steady state is the USF exactly — and λ = 1 the walls asked for.

Discretization: φ ∈ P_{N−1}, u, T ∈ P_N (Chebyshev in x = 2y); the u-, v- and
T-balances collocated at the N − 1 interior Lobatto nodes (the v-balance is
∂p/∂y = 0 there: the pressure is uniform), two wall rows for u and T, one mass
row — 3N + 2 equations for 3N + 2 unknowns.  Fluxes are differentiated on a
grid three times finer, as for the bands (``bands.discrete``).  The Jacobian's
interior rows are the generated linear operator about the iterate, its wall
and mass rows the complex-step derivative (``CouetteProblem.jacobian``);
Newton keeps a factorized Jacobian while the residual falls tenfold a step.
The continuation tries λ = 1 at once, halves the step on a failure and
predicts along the branch's tangent.  A density reaching the freezing point
φ_f of a χ with a slope jump stops it with that reason (a single domain is
not spectrally accurate across the kink).
Spectral convergence: the state at N and at N + 16 are compared (``drift``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sl
from numpy.polynomial import chebyshev as C

from .._validation import positive_int, real_array
from ..discretization.chebyshev import chebyshev_nodes
from ..discretization.profile import Profile, coefficients_to_values
from ..equations.base_flow import ChannelProfile
from ..equations.evaluate import linear_terms
from ..equations.nonlinear import right_hand_side
from ..equations.walls import wall_residuals
from ..physics.base_state import USF
from ..physics.walls import WallPair, Walls, idealized, is_wall_model
from .bands.discrete import derivative_matrix, domain_violation, dy_values
from .couette_profile import CouetteProfile, energy_budget      # noqa: F401  (energy_budget: its old home)

OVERSAMPLE = 3
COMPLEX_STEP = 1e-30
NEWTON_TOL = 1e-12


class CouetteError(ValueError):
    """No steady state was found; ``partial`` holds the continuation so far."""

    def __init__(self, message, partial=None):
        super().__init__(message)
        self.partial = partial


class CouetteProblem:
    """The discrete steady problem for (φ0, e, H, closure, walls) at degree N."""

    def __init__(self, phi0, e, H, N, model, effects, walls: Walls, spanwise_wall: str = "no-slip"):
        self.usf = USF(phi0, e, H, model, effects)
        self.phi0, self.e, self.H = float(phi0), float(e), float(H)
        self.model, self.effects, self.walls = self.usf.model, self.usf.effects, walls
        self.N = int(N)
        self.M = OVERSAMPLE * self.N
        self.yf = chebyshev_nodes(self.M)
        self.idx = OVERSAMPLE * np.arange(1, self.N)            # interior N-nodes inside the fine grid
        self.sizes = {"phi": self.N, "u": self.N + 1, "T": self.N + 1}
        self.slices, start = {}, 0
        for f, n in self.sizes.items():
            self.slices[f] = slice(start, start + n)
            start += n
        self.size = start
        k = np.arange(self.N).astype(float)
        even = k % 2 == 0
        self.mean_w = np.where(even, 1.0 / (1.0 - np.where(even, k, 0.0) ** 2), 0.0)    # ∫ T_k(2y) dy
        self.spanwise_wall = spanwise_wall
        # the coefficients Newton solves for (``_Step``): with one model on both walls the symmetric
        # states' (even Chebyshev degrees of φ and T, odd ones of u); with a model per wall all of them
        self.solved = np.concatenate([self.slices[f].start + np.arange(n)[np.arange(n) % 2 == (f == "u")]
                                         for f, n in self.sizes.items()]) if walls.symmetric else np.arange(self.size)
        # the trial functions' y-derivatives at the interior nodes, for the Jacobian
        xi = 2.0 * self.yf[self.idx]
        self._at_nodes = {}
        for f, n in self.sizes.items():
            D, Dk, vals = derivative_matrix(n - 1), np.eye(n), []
            for _ in range(3):
                vals.append(C.chebvander(xi, n - 1) @ Dk)
                Dk = D @ Dk
            self._at_nodes[f] = vals

    # ---- unknowns <-> fields ----------------------------------------------------------
    def coefficients(self, z) -> dict:
        return {f: np.asarray(z)[self.slices[f]] for f in self.sizes}

    def usf_guess(self) -> np.ndarray:
        z = np.zeros(self.size)
        z[self.slices["phi"].start] = self.phi0
        z[self.slices["u"].start + 1] = 0.5
        z[self.slices["T"].start] = float(self.usf.T0)
        return z

    def _wall(self, a, s):
        """(value, slope d/dy) of Chebyshev coefficients a (axis 0) at y = s/2."""
        n = np.arange(a.shape[0])
        sign = float(s) ** n
        val = np.tensordot(sign, a, axes=(0, 0))
        slope = 2.0 * np.tensordot(sign * float(s) * n**2, a, axes=(0, 0))
        return val, slope

    def residual(self, z, lam: float = 1.0) -> np.ndarray:
        """The 3N + 2 residuals (columns of z evaluated at once)."""
        z = np.asarray(z)
        vec = z.ndim == 1
        Z = z[:, None] if vec else z
        a = self.coefficients(Z)
        M = self.M
        D = derivative_matrix
        q = {f: coefficients_to_values(a[f], M) for f in a}
        qy = {f: coefficients_to_values(D(a[f].shape[0] - 1) @ a[f], M) for f in a}
        q["v"] = np.zeros_like(q["u"])
        exact = {id(q[f]): qy[f] for f in a}
        exact[id(q["v"])] = np.zeros_like(q["u"])

        def dy(values):          # the fields' own derivatives exactly; fluxes through their coefficients
            hit = exact.get(id(values))
            return hit if hit is not None else dy_values(values, M)

        r = right_hand_side(q, lambda x: 0 * x, dy, self.model, self.e, self.H, self.effects, self.usf)
        out = np.concatenate([r["u"][self.idx], r["v"][self.idx], r["T"][self.idx], self._boundary_rows(Z, lam)],
                             axis=0)
        return out[:, 0] if vec else out

    def _boundary_rows(self, Z, lam):
        """The two wall rows of u and T at each wall and the mass row (columns of Z)."""
        a = self.coefficients(Z)
        rows = []
        for s in (-1, 1):
            wq = {f: self._wall(a[f], s)[0] for f in a}
            wy = {f: self._wall(a[f], s)[1] for f in a}
            wq["v"] = wy["v"] = 0 * wq["u"]
            wall = self.walls.at(s)
            res = wall_residuals(wall, self.model, self.e, self.H, s, wq, wy)
            base = wall_residuals(idealized("flux"), self.model, self.e, self.H, s, wq, wy)
            if wall.idealized:
                rows += [res["u"][None], res["T"][None]]
            else:
                # the homotopy: λ blends the wall's traction and heat source into the idealized limit
                u_row = lam * res["u"] + (1 - lam) * s * base["u"] * _slip_scale(self, wall, wq)
                rows += [u_row[None], (lam * res["T"] + (1 - lam) * base["T"])[None]]
        rows.append((self.mean_w @ a["phi"] - self.phi0)[None])
        return np.concatenate(rows, axis=0)

    def jacobian_complex_step(self, z, lam: float = 1.0) -> np.ndarray:
        """∂residual/∂z by the complex step (exact to round-off; 3N + 2 residuals)."""
        z = np.asarray(z, float)
        return np.imag(self.residual(z[:, None] + 1j * COMPLEX_STEP * np.eye(self.size), lam)) / COMPLEX_STEP

    def jacobian(self, z, lam: float = 1.0) -> np.ndarray:
        """∂residual/∂z: the interior rows from the generated linear operator
        about the iterate (``equations.evaluate.linear_terms`` of a non-steady
        profile at k_x = 0, as the bands' Newton); the wall and mass rows, which
        see only wall values, by the complex step.  Equal to the complex-step
        Jacobian up to the Chebyshev tail of the fluxes beyond degree M − N
        (the bands' argument, ``bands.discrete``), ~1e-13 relative (tests)."""
        z = np.asarray(z, float)
        a = self.coefficients(z)
        state = ChannelProfile(Profile(np.concatenate([a["phi"], [0.0]])), Profile(a["u"]), Profile([0.0]),
                               Profile(a["T"]), self.e, self.H, self.model, self.effects, steady=False,
                               n_eval=self.M)
        blocks = {}
        for t in linear_terms(state, self.M):
            if t.kx_power or t.kz_power or t.field == "v" or t.equation == "phi":
                continue          # x-independent, v ≡ 0 (impermeability and continuity), mass fixed apart
            coef = t.coefficient if t.constant else t.coefficient.values(self.M)[self.idx][:, None]
            key = (t.equation, t.field)
            blocks[key] = blocks.get(key, 0.0) + coef * self._at_nodes[t.field][t.y_order]
        n = self.N - 1
        interior = np.vstack([np.hstack([np.broadcast_to(blocks.get((r, c), 0.0), (n, self.sizes[c]))
                                         for c in self.sizes]) for r in ("u", "v", "T")])
        wall = self._boundary_rows(z[:, None] + 1j * COMPLEX_STEP * np.eye(self.size), lam).imag / COMPLEX_STEP
        return np.vstack([interior, wall])

    def violation(self, z) -> str | None:
        a = self.coefficients(np.real(z))
        phi = coefficients_to_values(a["phi"], self.M)
        bad = domain_violation(phi, coefficients_to_values(a["T"], self.M), self.model.phi_max)
        if bad is None and self.model.pair.has_kink and phi.max() >= self.model.phi_kink:
            # χ's slope jumps at φ_f: a profile across it is not analytic, one Chebyshev domain
            # cannot converge spectrally (the bands split their domain there)
            bad = (f"the density reaches phi_f = {self.model.phi_kink:g}, where the pair correlation's slope jumps "
                   f"(max phi = {phi.max():.6g}); a single-domain state is not spectrally accurate across it — "
                   f"a narrower channel, other walls, or the closure with a smoothed chi (model.smoothed(delta))")
        return bad


def _slip_scale(problem, wall, wq):
    """The no-slip row (u − s/2) times s H φ' B is the JJ traction's slip part:
    the homotopy then only fades in the viscous traction f2 u_y (H B without slip)."""
    from ..equations.walls import _B
    spec = wall.specularity if np.isfinite(wall.specularity) else 1.0
    return problem.H * spec * _B(problem.model, wq["phi"])


class _Step:
    """The Newton matrix restricted to the coefficients solved for
    (``CouetteProblem.solved``), factorized once (QR of the row-equilibrated
    columns): when the walls are alike and move at ±1/2 the state is
    symmetric (φ, T even, u odd in y) and every step is restricted to those
    coefficients (with a model per wall there is no symmetry, and every
    coefficient is solved for).  This removes the antisymmetric kernel
    the steady Jacobian has wherever an antisymmetric stationary mode is
    neutral (a symmetry-breaking pitchfork of the Couette family), where the
    full matrix is singular; the restricted system is consistent, so its
    least-squares solution is exact."""

    def __init__(self, problem, J):
        self.cols, self.size = problem.solved, problem.size
        self.scale = np.maximum(np.max(np.abs(J), axis=1), 1e-300)
        self.Q, self.R = sl.qr(J[:, self.cols] / self.scale[:, None], mode="economic", check_finite=False)
        diag = np.abs(np.diag(self.R))
        self.singular = not (np.all(np.isfinite(diag)) and diag.min() > 1e-14 * diag.max())

    def solve(self, rhs) -> np.ndarray:
        out = np.zeros(self.size)
        out[self.cols] = sl.solve_triangular(self.R, self.Q.T @ (rhs / self.scale), check_finite=False)
        return out

    def size_of(self, r) -> float:
        return float(np.max(np.abs(r) / self.scale))


def _newton(problem, z, lam, maxiter=25):
    """Newton's method on the coefficients ``_Step`` solves for, keeping a
    factorized Jacobian while the residual falls at least tenfold per step (a
    fresh one otherwise).  Returns (z, converged, why, the last step matrix)."""
    z = np.where(np.isin(np.arange(problem.size), problem.solved), z, 0.0)
    bad = problem.violation(z)
    if bad:
        return z, False, f"the first guess: {bad}", None
    step, stalled = None, 0
    r = problem.residual(z, lam)
    for it in range(maxiter):
        fresh_step = step is None
        if step is None:
            step = _Step(problem, problem.jacobian(z, lam))
            if step.singular:
                return z, False, ("the Newton matrix is singular" + (" on the symmetric states"
                                                                      if problem.walls.symmetric else "")), step
        dz = step.solve(-r)
        z = z + dz
        bad = problem.violation(z)
        if bad:
            return z, False, bad, step
        r_new = problem.residual(z, lam)
        if not np.all(np.isfinite(r_new)):
            return z, False, "the residual is not finite", step
        small = np.max(np.abs(dz) / np.maximum(np.abs(z), 1e-300 + np.max(np.abs(z)) * 1e-12)) < NEWTON_TOL
        if small or step.size_of(r_new) < 1e-14:
            return z, True, "", step
        ratio = step.size_of(r_new) / max(step.size_of(r), 1e-300)
        if ratio > 0.1:
            if ratio > 1.0 and fresh_step:
                stalled += 1
                if stalled >= 3:            # three fresh Newton steps that did not lower the residual
                    return z, False, "Newton diverged (the residual grew at three fresh-Jacobian steps)", step
            step = None                     # slow contraction: refresh the Jacobian at the new iterate
        r = r_new
    return z, False, f"Newton did not converge in {maxiter} iterations", step


@dataclass
class Continuation:
    """The homotopy from the idealized walls: the λ reached and the state there."""

    lam: list = field(default_factory=list)
    states: list = field(default_factory=list)
    widths: list = field(default_factory=list)       # the continuation in H, when the homotopy needed it


def _tangent(problem, z, step):
    """dz/dλ along the branch: −J⁻¹ ∂r/∂λ, with ∂r/∂λ = r(z, 1) − r(z, 0) (the residual is affine in λ)."""
    return step.solve(problem.residual(z, 0.0) - problem.residual(z, 1.0))


def _continue(problem, z0, min_step=1e-3):
    """λ from 0 to 1, first in one step (most walls), halving the step on a
    failure; the guess at the next λ follows the branch's tangent."""
    path = Continuation([0.0], [z0.copy()])
    z, lam, step = z0.copy(), 0.0, 1.0
    step_matrix = _Step(problem, problem.jacobian(z, lam))
    tangent = _tangent(problem, z, step_matrix)
    while lam < 1.0:
        target = min(1.0, lam + step)
        guess = z + tangent * (target - lam)
        if problem.violation(guess):          # the tangent overshoots the domain: start from the state itself
            guess = z
        z_new, ok, why, matrix = _newton(problem, guess, target)
        if ok:
            z, lam, step_matrix = z_new, target, matrix
            path.lam.append(lam)
            path.states.append(z.copy())
            if lam < 1.0:
                tangent = _tangent(problem, z, step_matrix)
            step = min(2 * step, 0.5)
        else:
            step /= 2
            if step < min_step:
                raise CouetteError(f"no steady Couette state for {problem.walls!r} at (phi={problem.phi0:g}, "
                                   f"e={problem.e:g}, H={problem.H:g}): the continuation from the idealized walls "
                                   f"stopped at lambda = {lam:.4g} ({why}){_kink_note(problem, z)}", path)
    return z, path


def spans_kink(phi, model) -> bool:
    """Whether density values ``phi`` lie on both sides of the kink of χ at
    φ_f (where a state is not analytic and one Chebyshev domain converges
    only algebraically)."""
    kink = model.phi_kink
    phi = np.asarray(phi)
    return bool(np.isfinite(kink) and phi.min() < kink < phi.max())


def _kink_note(problem, z) -> str:
    """Why Newton may stall: the state's density reaching the kink of χ at φ_f."""
    kink = problem.model.phi_kink
    phi = coefficients_to_values(problem.coefficients(z)["phi"], problem.M)
    if spans_kink(phi, problem.model):
        return (f"; the last state's density spans [{phi.min():.4g}, {phi.max():.4g}] across phi_f = {kink:g}, "
                "where chi has a kink: the state is not analytic there and the Chebyshev Newton cannot converge")
    return ""


def couette_state(phi, e, H, walls: Walls | WallPair | None = None, model=None, effects=None, *, N: int = 48,
                  check: bool = True, start=None) -> CouetteProfile:
    """The steady Couette base state between ``walls`` (module docstring).

    ``start``: a nearby steady state (a ``CouetteProfile``, e.g. at another
    H or φ0 between the same walls) to start Newton from — continuation in a
    parameter; when Newton does not converge from it the homotopy from the
    idealized walls is used as without it.

    Raises ``CouetteError`` (a ValueError naming the parameters, with the
    partial continuation) when the continuation cannot reach the walls."""
    walls = idealized("flux") if walls is None else walls
    if not is_wall_model(walls):
        raise ValueError(f"walls must be sb.johnson_jackson(...), sb.idealized(...) or sb.wall_pair(bottom, top), "
                         f"got {walls!r}")
    N = positive_int("N", N, minimum=16)
    phi, e, H = (float(real_array(n, v)) for n, v in (("phi", phi), ("e", e), ("H", H)))
    problem = CouetteProblem(phi, e, H, N, model, effects, walls)
    if start is not None and not walls.idealized:
        z, ok, _, _ = _newton(problem, _from_profile(problem, start), 1.0)
        if ok:
            return _profile(problem, z, Continuation([1.0], [z]), check)
    if not walls.idealized:
        try:
            z, path = _continue(problem, problem.usf_guess())
        except CouetteError as exc:
            # the homotopy's intermediate walls can be harsher than the given ones (their state reaching
            # φ_f, say) while the given walls' state is mild: continue in the width from a narrower channel
            z, path = _continue_in_width(problem, exc)
        return _profile(problem, z, path, check)
    z, ok, why, _ = _newton(problem, problem.usf_guess(), 1.0)       # idealized walls: Newton from the USF
    if not ok:
        raise CouetteError(f"no steady state with {walls!r}: {why}")
    return _profile(problem, z, Continuation([1.0], []), check)


def _continue_in_width(problem, first: "CouetteError", ratio: float = 1.25, min_ratio: float = 1.005):
    """The state at H by continuation in the width: the λ-homotopy at a
    narrower channel (H/2, H/4, …: wall layers of width O(1/H) are milder
    there), then Newton at the given walls from each width's state to the
    next (ratio 1.25, shortened to 1.005 on a failure).  Raises ``first``,
    with what this path reached, when it fails too."""
    H, lo, z = problem.H, problem.H, None
    while z is None:
        lo /= 2.0
        if lo < 1.0:
            raise CouetteError(f"{first}; continuation in the width: no narrower channel (down to H = {2 * lo:g}) "
                               "has a steady state either", first.partial)
        narrow = CouetteProblem(problem.phi0, problem.e, lo, problem.N, problem.model, problem.effects,
                                problem.walls)
        try:
            z, _ = _continue(narrow, narrow.usf_guess())
        except CouetteError:
            continue
    h, step, widths = lo, ratio, [lo]
    while h < H:
        target = min(H, h * step)
        nxt = CouetteProblem(problem.phi0, problem.e, target, problem.N, problem.model, problem.effects,
                             problem.walls)
        z_new, ok, why, _ = _newton(nxt, z, 1.0)
        if ok:
            z, h = z_new, target
            widths.append(float(h))
            step = min(step * step, ratio)
        else:
            step = np.sqrt(step)
            if step < min_ratio:
                part = first.partial or Continuation()
                raise CouetteError(f"{first}; continuation in the width from H = {lo:g} stopped at H = {h:.5g} "
                                   f"({why}){_kink_note(nxt, z)}",
                                   Continuation(list(part.lam), list(part.states), widths=widths))
    return z, Continuation([1.0], [z.copy()], widths=widths)


def _from_profile(problem, start) -> np.ndarray:
    """The unknowns of ``problem`` from another steady state's Chebyshev
    coefficients (cut or padded to this degree), the density shifted to this
    mass."""
    if not isinstance(start, ChannelProfile):
        raise ValueError(f"start must be a CouetteProfile (sb.couette_state), got {start!r}")
    z = np.zeros(problem.size)
    for f, sl_ in problem.slices.items():
        c = np.asarray(start.profiles[f].coefficients, float)[:sl_.stop - sl_.start]
        z[sl_.start:sl_.start + c.size] = c
    z[problem.slices["phi"].start] += problem.phi0 - problem.mean_w @ z[problem.slices["phi"]]
    return z


def _profile(problem, z, path, check):
    a = problem.coefficients(z)
    phi_c = np.concatenate([a["phi"], [0.0]])
    prof = CouetteProfile(Profile(phi_c), Profile(a["u"]), Profile([0.0]), Profile(a["T"]), problem.e, problem.H,
                          problem.model, problem.effects, steady=True, walls=problem.walls)
    y = chebyshev_nodes(problem.N)
    prof.y = y
    prof.fields = {f: C.chebval(2 * y, a[f]) for f in ("phi", "u", "T")}
    prof.slip = tuple(float(problem._wall(a["u"], s)[0] - s / 2) for s in (-1, 1))
    flux = []
    for s in (-1, 1):
        q = {f: problem._wall(a[f], s)[0] for f in a}
        qy = {f: problem._wall(a[f], s)[1] for f in a}
        f = problem.model.evaluate(q["phi"], problem.e)
        flux.append(float(s * (f["f4"] * np.sqrt(q["T"]) * qy["T"] + f["f4h"] * q["T"] ** 1.5 * qy["phi"])))
    prof.wall_flux = tuple(flux)
    scale = np.maximum(np.max(np.abs(problem.jacobian(z)), axis=1), 1e-300)
    prof.residual = float(np.max(np.abs(problem.residual(z)) / scale))
    prof.N, prof.continuation = problem.N, list(path.lam)
    prof.widths = list(path.widths)          # non-empty when the state was continued in H
    prof.drift = np.nan
    if check:
        fine = CouetteProblem(problem.phi0, problem.e, problem.H, problem.N + 16, problem.model, problem.effects,
                              problem.walls)
        zf = np.zeros(fine.size)
        for f in a:
            zf[fine.slices[f].start:fine.slices[f].start + a[f].size] = a[f]
        zf, ok, _, _ = _newton(fine, zf, 1.0)
        af = fine.coefficients(zf)
        yy = np.linspace(-0.5, 0.5, 201)
        prof.drift = float(max(np.max(np.abs(C.chebval(2 * yy, af[f]) - C.chebval(2 * yy, a[f])))
                               / max(np.max(np.abs(C.chebval(2 * yy, a[f]))), 1e-300) for f in a)) if ok else np.inf
    return prof
