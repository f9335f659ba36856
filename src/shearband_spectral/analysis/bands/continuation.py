"""Pseudo-arclength continuation of steady states in one parameter λ ∈ {H, φ0, e}.

Variables X = (x, μ): the unknowns scaled by their natural sizes, x = z/s, and
μ = λ/λ_s (λ_s the starting |λ|), so that one arclength unit is a change of
order one in both.  Each step:

* predictor X + ds τ along the unit tangent τ;
* corrector: Newton on the bordered system

      [ W J S    W R_λ λ_s ] [δx]     [ W R               ]
      [   τ_xᵀ       τ_μ   ] [δμ] = − [ τ·(X − X_pred)    ],

  J = ∂R/∂z from the generated operator (``BandProblem.jacobian``), R_λ =
  ∂R/∂λ (``BandProblem.dresidual``), W fixed row weights;
* the new tangent solves the same matrix with right-hand side (0, 1),
  oriented along the old one.

Step control (``tracing``): the step grows by 1.5 after a corrector of ≤ 4
(chord) iterations, shrinks by 0.6 after ≥ 8 and by 0.5 after a failure (no
convergence in ``MAX_CORRECTOR``, the domain left, or a turn of the tangent
by more than ``MAX_TURN``) down to ``ds_min``.

Test functions, recorded at every point: τ_μ (a fold where it changes sign)
and the sign of the determinant of the bordered matrix (a branch point where it
changes sign while τ_μ does not).  A fold is located by regula falsi on τ_μ
along the arclength from the last point before it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .newton import row_weights

MAX_CORRECTOR = 12
MAX_TURN = 0.35          # radians between consecutive tangents
CORRECTOR_TOL = 1e-9       # scaled step; the bordered matrix near a branch point has condition ~1e7
RESIDUAL_TOL = 1e-12       # weighted residual (each row relative to its largest Jacobian entry)


@dataclass
class Point:
    lam: float
    z: np.ndarray
    tangent: np.ndarray          # in the scaled variables (x, μ)
    det_sign: float
    iterations: int
    ds: float
    det_J_sign: float = 1.0


@dataclass
class Engine:
    """Continuation of ``problem``'s steady states in ``parameter``."""

    problem: object
    parameter: str
    scale: np.ndarray = None
    lam_scale: float = None
    W: np.ndarray = None
    cache: dict = field(default_factory=dict)

    def __post_init__(self):
        self.scale = self.problem.column_scale()
        lam0 = self.problem.parameter(self.parameter)
        self.lam_scale = abs(lam0) if lam0 != 0 else 1.0

    def at(self, lam):
        key = float(lam)
        hit = self.cache.get(key)
        if hit is None:
            if len(self.cache) > 8:
                self.cache.clear()
            hit = self.cache[key] = self.problem.at(self.parameter, lam)
        return hit

    # ---- scaled residual and Jacobian -------------------------------------------------
    def parts(self, z, lam):
        P = self.at(lam)
        J = P.jacobian(z)
        if self.W is None:
            self.W = row_weights(J, self.scale)
        A = self.W[:, None] * J * self.scale[None, :]
        b = self.W * P.dresidual(z, self.parameter) * self.lam_scale
        self.last = (float(lam), np.array(z, copy=True), J)
        return P, A, b

    def jacobian_at(self, z, lam):
        """J = ∂R/∂z at (z, λ), reusing the last assembly when it is that point."""
        last = getattr(self, "last", None)
        if last is not None and last[0] == float(lam) and np.array_equal(last[1], z):
            return last[2]
        return self.at(lam).jacobian(z)

    def bordered(self, A, b, tau):
        return np.block([[A, b[:, None]], [tau[None, :-1], tau[-1:][None, :]]])

    def tangent(self, z, lam, tau_old):
        """(unit tangent, sign of det of the bordered matrix, sign of det ∂R/∂z)."""
        _, A, b = self.parts(z, lam)
        self.frozen = (A, b)                            # the next corrector starts from this matrix
        M = self.bordered(A, b, tau_old)
        lu, piv = sla.lu_factor(M)
        rhs = np.zeros(M.shape[0])
        rhs[-1] = 1.0
        t = sla.lu_solve((lu, piv), rhs)
        t /= np.linalg.norm(t)
        if t @ tau_old < 0:
            t = -t
        det_sign = _det_sign(lu, piv)
        det_J = _det_sign(*sla.lu_factor(A))         # W, S positive: the sign of det ∂R/∂z
        return t, det_sign, det_J

    def correct(self, z_pred, lam_pred, tau):
        """Newton on the bordered system; (z, λ, iterations) or None.

        Chord iterations: the matrix of the last tangent (the previous point)
        is reused while the corrections shrink by at least half per iteration,
        and reassembled at the current iterate otherwise (the generated
        operator is the expensive part of an iteration)."""
        x = z_pred / self.scale
        mu = lam_pred / self.lam_scale
        X_pred = np.append(x, mu)
        X = X_pred.copy()
        frozen = getattr(self, "frozen", None)
        lu, last_step = None, None
        if frozen is not None:
            lu = _factor(self.bordered(frozen[0], frozen[1], tau))
        for it in range(1, MAX_CORRECTOR + 1):
            z, lam = X[:-1] * self.scale, X[-1] * self.lam_scale
            P = self.at(lam)
            if P.in_domain(z) is not None:
                return None
            R = P.residual(z)
            if not np.all(np.isfinite(R)):
                return None
            g = np.append(self.W * R if self.W is not None else R, tau @ (X - X_pred))
            if lu is None:
                try:
                    _, A, b = self.parts(z, lam)
                except ValueError:          # the profile left the model's domain
                    return None
                g[:-1] = self.W * R
                lu = _factor(self.bordered(A, b, tau))
                if lu is None:
                    return None
            dX = sla.lu_solve(lu, -g)
            if not np.all(np.isfinite(dX)):
                return None
            step = np.max(np.abs(dX))
            X = X + dX
            if step < CORRECTOR_TOL or (it >= 2 and np.max(np.abs(g)) < RESIDUAL_TOL):
                z, lam = X[:-1] * self.scale, X[-1] * self.lam_scale
                if self.at(lam).in_domain(z) is not None:
                    return None
                return z, lam, it
            if last_step is not None and step > 0.5 * last_step:
                lu = None                   # slow chord convergence: a fresh matrix at the next iterate
            last_step = step
        return None

    def step(self, point: Point, ds: float):
        """One predictor-corrector step of length ds; a new Point or None."""
        tau = point.tangent
        z_pred = point.z + ds * tau[:-1] * self.scale
        lam_pred = point.lam + ds * tau[-1] * self.lam_scale
        out = self.correct(z_pred, lam_pred, tau)
        if out is None:
            return None
        z, lam, it = out
        try:
            t_new, det_sign, det_J = self.tangent(z, lam, tau)
        except (ValueError, np.linalg.LinAlgError):
            return None
        if np.arccos(np.clip(t_new @ tau, -1.0, 1.0)) > MAX_TURN:
            return None
        return Point(lam, z, t_new, det_sign, it, ds, det_J)

    def locate_fold(self, before: Point, after: Point, iterations: int = 12):
        """The point between ``before`` and ``after`` where τ_μ = 0 (regula
        falsi in the arclength from ``before``); None if it cannot be found."""
        lo, hi = 0.0, after.ds
        f_lo, f_hi = before.tangent[-1], after.tangent[-1]
        best = None
        for _ in range(iterations):
            s = hi - f_hi * (hi - lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
            if not (lo < s < hi):
                s = 0.5 * (lo + hi)
            p = self.step(before, s)
            if p is None:
                return best
            best = p
            f = p.tangent[-1]
            if abs(f) < 1e-9:
                break
            if np.sign(f) == np.sign(f_lo):
                lo, f_lo = s, f
            else:
                hi, f_hi = s, f
        return best


def _det_sign(lu, piv) -> float:
    parity = np.count_nonzero(piv != np.arange(piv.size)) % 2
    return float(np.prod(np.sign(np.diag(lu))) * (-1.0) ** parity)


def _factor(M):
    try:
        return sla.lu_factor(M, check_finite=True)
    except (ValueError, np.linalg.LinAlgError):
        return None
