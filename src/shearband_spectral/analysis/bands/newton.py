"""Damped Newton for the steady band equations (``discrete.BandProblem``).

Globalisation: the Newton direction is a descent direction of the merit
½‖W R‖² (W: one row scaling per equation, the inverse largest entry of the
equilibrated Jacobian row at the start), so the step is halved until the merit
decreases (Armijo) and the iterate stays inside the model's domain (0 < φ < φ_c,
T > 0 on the fine grid).  Convergence: a Newton correction whose size, scaled by
each unknown's natural size (φ0, 1, 1, T0), is below ``tol`` (it is then
applied in full).  The residual itself
has a round-off floor that grows with N (nested differentiation of fluxes), so
it is reported, not used as the criterion.

Deflation (Farrell, Birkisson & Funke 2015).  Started from the USF plus an
eigenmode, plain Newton often returns to the USF, which is a steady state too.
With ``deflate=[z*]`` the residual is multiplied by m(z) = ‖z − z*‖⁻² + 1
(scaled norm), which keeps the same zeros except z*, where it blows up: the
deflated step is the Newton step divided by 1 − ∇m·δ/m (Sherman–Morrison), so
the cost is unchanged; the merit is m² ½‖W R‖².  The converged state solves
the undeflated equations (m is finite there).

A Newton that does not converge raises ``NewtonError`` (a ValueError) saying
why, with the last iterate and the history attached -- never a silent point.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla


class NewtonError(ValueError):
    """Newton did not converge; ``.z`` is the last iterate, ``.history`` the
    (merit, step) per iteration."""

    def __init__(self, message, z=None, history=None):
        super().__init__(message)
        self.z = z
        self.history = history or []


@dataclass
class NewtonInfo:
    iterations: int
    step: float                       # last scaled step
    residual: float                   # max |R| at the solution
    history: list = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"iterations": self.iterations, "step": float(self.step), "residual": float(self.residual),
                "history": [[float(a), float(b), float(c)] for a, b, c in self.history]}


def row_weights(J, scale) -> np.ndarray:
    big = np.abs(J * scale[None, :]).max(axis=1)
    return 1.0 / np.where(big > 0, big, 1.0)


def _line_search(evaluate, z, dz, merit, max_halvings=30):
    """(step length, z, R, merit) of the first Armijo step inside the domain."""
    lam = 1.0
    for _ in range(max_halvings):
        zt = z + lam * dz
        out = evaluate(zt)
        if out is not None:
            Rt, ft = out
            if ft <= (1.0 - 1e-4 * lam) * merit:
                return lam, zt, Rt, ft
        lam *= 0.5
    return 0.0, z, None, merit


def _deflation(deflate, s):
    """m(z) and ∇m(z) for the deflated residual m R (module docstring)."""
    if not deflate:
        return None
    stars = [np.asarray(d, float) / s for d in deflate]

    def m_and_grad(z):
        x = z / s
        m, grad = 1.0, np.zeros_like(z)
        for xs in stars:
            d = x - xs
            n2 = float(d @ d)
            m += 1.0 / n2
            grad += -2.0 * d / n2 ** 2 / s
        return m, grad

    return m_and_grad


def newton(problem, z0, *, tol: float = 1e-10, maxiter: int = 40, deflate=None):
    """Solve ``problem.residual(z) = 0`` from ``z0``; returns (z, NewtonInfo).

    Raises ``NewtonError`` when the start is outside the domain, the Jacobian
    is singular, the line search fails (a start far from any steady state: the
    merit has a non-zero local minimum) or ``maxiter`` is reached."""
    z = np.asarray(z0, dtype=float).copy()
    why = problem.in_domain(z)
    if why is not None:
        raise NewtonError(f"the start is outside the model's domain: {why}", z)
    s = problem.column_scale()
    J = problem.jacobian(z)
    W = row_weights(J, s)

    deflation = _deflation(deflate, s)

    def evaluate(zt):
        if problem.in_domain(zt) is not None:
            return None
        R = problem.residual(zt)
        if not np.all(np.isfinite(R)):
            return None
        m = 1.0 if deflation is None else deflation(zt)[0]
        return R, 0.5 * m ** 2 * float(np.sum((W * R) ** 2))

    R, merit = evaluate(z)
    history = []
    for it in range(1, maxiter + 1):
        try:
            lu = sla.lu_factor(J * s[None, :], check_finite=True)
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise NewtonError(f"Newton iteration {it}: the Jacobian cannot be factorised ({exc})", z, history)
        dz = s * sla.lu_solve(lu, -R)
        if deflation is not None:
            m, grad = deflation(z)
            dz = dz / (1.0 - float(grad @ dz) / m)
        if not np.all(np.isfinite(dz)):
            raise NewtonError(f"Newton iteration {it}: singular Jacobian (a fold or bifurcation point, "
                              "where the steady state is not locally unique)", z, history)
        full = float(np.max(np.abs(dz / s)))
        if full < tol:                     # the Newton correction is the error estimate: converged
            z = z + dz
            history.append((np.sqrt(2 * merit), full, 1.0))
            R = problem.residual(z)
            return z, NewtonInfo(it, full, float(np.max(np.abs(R))), history)
        lam, z_new, R_new, merit_new = _line_search(evaluate, z, dz, merit)
        step = lam * full if lam else full
        history.append((np.sqrt(2 * merit), step, lam))
        if lam == 0.0 and full < 100 * tol:
            # at the round-off floor of an ill-conditioned Jacobian (near a fold): the reported step says so
            R = problem.residual(z + dz)
            return z + dz, NewtonInfo(it, full, float(np.max(np.abs(R))), history)
        if lam == 0.0:
            raise NewtonError(f"Newton failed after {it} iteration(s): no step along the Newton direction "
                              f"lowers the residual (scaled residual {np.sqrt(2 * merit):.3g}, step {full:.3g}); "
                              "the start is too far from a steady state", z, history)
        z, R, merit = z_new, R_new, merit_new
        J = problem.jacobian(z)
    raise NewtonError(f"Newton did not converge in {maxiter} iterations (last scaled step {step:.3g}, "
                      f"scaled residual {np.sqrt(2 * merit):.3g}, step length {lam:g})", z, history)
