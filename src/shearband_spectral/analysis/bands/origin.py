"""Where a band branch leaves the USF: the branch point and its critical mode.

Mode β of the USF is neutral where (πβ/H)² = ξ1/ξ2 (eq. eqn:criteria), i.e.
at H = β H_c(φ0, e) with H_c from ``analysis.critical.critical_width``.  In
H that is the branch point itself; in φ0 (or e) at fixed H it is the root of
β H_c(φ0, e) = H in the window (bracketed on a grid, Brent-polished).  The
discrete branch point -- where the critical eigenvalue of the steady problem's
own operator (the pencil of ``BandProblem`` at the USF, z = 0) vanishes -- is
found by secant iteration from the closed form, and the two are compared
(``difference``: the test asks 1e-8).  The bifurcation is a pitchfork: the
y → −y reflection maps a band to its mirror image (β odd), and for β even the
problem on each half channel is the β = 1 problem at width H/2, whose own
reflection maps the two-wall-band state to the centre-band one.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..critical import critical_width
from .discrete import BandProblem

FIELDS = ("phi", "u", "v", "T")


def closed_form(parameter: str, window, fixed: dict, model, effects, mode: int) -> float:
    """The branch point of mode β = ``mode`` in the window from eq. eqn:criteria."""
    lo, hi = sorted(window)
    if parameter == "H":
        Hc = float(critical_width(fixed["phi"], fixed["e"], model, effects))
        lam = mode * Hc
        if not np.isfinite(lam) or not lo <= lam <= hi:
            raise ValueError(f"H={tuple(window)!r} does not contain the branch point: mode beta={mode} of the "
                             f"USF at phi={fixed['phi']:g}, e={fixed['e']:g} turns unstable at H = {lam:.6g} "
                             f"(beta H_c, eq. eqn:criteria)")
        return lam

    def g(x):
        kw = {"phi": fixed.get("phi"), "e": fixed.get("e"), parameter: x}
        Hc = float(critical_width(kw["phi"], kw["e"], model, effects))
        return mode * Hc - fixed["H"] if np.isfinite(Hc) else np.inf

    grid = np.linspace(lo, hi, 201)
    vals = np.array([g(x) for x in grid])
    # start from the window's first end: the root met first when going from window[0]
    order = range(len(grid) - 1) if window[0] <= window[1] else range(len(grid) - 2, -1, -1)
    for i in order:
        a, b = vals[i], vals[i + 1]
        if np.isfinite(a) and np.isfinite(b) and a * b <= 0:
            return float(brentq(g, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-15))
    raise ValueError(f"{parameter}={tuple(window)!r} contains no branch point: beta H_c = H has no root there "
                     f"(H = {fixed['H']:g}, beta = {mode})")


def problem_at(parameter: str, lam: float, fixed: dict, N: int, model, effects) -> BandProblem:
    kw = dict(fixed)
    kw[parameter] = lam
    return BandProblem(kw["phi"], kw["e"], kw["H"], N, model, effects)


def critical_mode(problem: BandProblem, mode: int):
    """(eigenvalue nearest 0, eigenvector z) of the pencil at the USF, checked
    to have mode number ``mode`` (its density is closest to cos(πβ(y + 1/2)))."""
    z0 = np.zeros(problem.size)
    J, B = problem.jacobian(z0), problem.mass_matrix()
    w, V = np.linalg.eig(np.linalg.solve(B, J))
    i = int(np.argmin(np.abs(w)))
    v = np.real(V[:, i] * np.exp(-1j * np.angle(V[np.argmax(np.abs(V[:, i])), i])))
    y = np.linspace(-0.5, 0.5, 401)
    phi = problem.fields_on(v, y)["phi"] - problem.phi0
    proj = [abs(np.trapezoid(phi * np.cos(np.pi * b * (y + 0.5)), y)) for b in range(1, 6)]
    beta = int(np.argmax(proj)) + 1
    if beta != mode:
        raise ValueError(f"the neutral mode at the branch point has beta={beta}, not {mode}: another mode is "
                         "closer to neutral (check the window)")
    return complex(w[i]), v


def discrete_point(parameter, lam0, fixed, N, model, effects, mode, iterations: int = 8):
    """Secant iteration on the critical eigenvalue of the discrete operator."""
    def sigma(lam):
        return critical_mode(problem_at(parameter, lam, fixed, N, model, effects), mode)[0].real

    a, fa = lam0, sigma(lam0)
    if fa == 0.0:
        return lam0, 0.0
    b = lam0 * (1 + 1e-7)
    fb = sigma(b)
    for _ in range(iterations):
        if fb == fa:
            break
        c = b - fb * (b - a) / (fb - fa)
        a, fa, b = b, fb, c
        fb = sigma(b)
        if abs(b - a) <= 1e-15 * abs(b):
            break
    return b, fb


def branch_point(parameter, window, fixed, N, model, effects, mode, sign):
    """(info dict, problem at the branch point, unit critical direction z)."""
    lam_cf = closed_form(parameter, window, fixed, model, effects, mode)
    lam_d, sig = discrete_point(parameter, lam_cf, fixed, N, model, effects, mode)
    problem = problem_at(parameter, lam_d, fixed, N, model, effects)
    _, v = critical_mode(problem, mode)
    if problem.fields_on(v, np.array([-0.5]))["phi"][0] - problem.phi0 < 0:
        v = -v
    v = sign * v / np.linalg.norm(v / problem.column_scale())
    info = {"closed_form": lam_cf, "discrete": lam_d, "difference": abs(lam_d - lam_cf) / abs(lam_cf),
            "sigma_at_discrete": sig, "mode": mode, "parameter": parameter}
    return info, problem, v
