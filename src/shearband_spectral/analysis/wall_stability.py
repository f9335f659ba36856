"""Streamwise-independent stability of the Couette flow between walls that
slip and exchange energy (Johnson–Jackson walls, ``physics.walls``): the
leading k_x = 0 mode about the steady state (``analysis.couette``), the
critical width and onset density where it turns unstable, and growth maps
over (H, φ0) and over the wall parameters.

With idealized walls the base state is the USF and all of this is the paper's
closed form (eq. eqn:criteria: H_c = π √(ξ2/ξ1), φ_onset where ξ1 = 0).  With
JJ walls the base is not uniform, there is no L1 and no mode number β: the
leading mode is the least stable *resolved* eigenvalue of the wall-bounded
operator about the Couette state (``solve``: resolution-checked and
cross-checked against a second discretization), and the critical width is a
root of its growth rate over H, each H with its own steady state (continued
in H from the previous one, ``couette_state(start=...)``).

Resolution.  The base state is taken at the first degree of ``N_LADDER``
(from the one asked) whose drift to N + 16 is below ``DRIFT_TOL``; a state
whose density crosses the kink of χ at φ_f converges only algebraically and
may reach none (``resolved`` False: reported, never silently used).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..physics.closures import as_closure
from ..physics.walls import Walls, collision_constant
from .couette import CouetteError, couette_state, spans_kink

DRIFT_TOL = 1e-8
N_LADDER = (48, 64, 96, 128)


def balanced_restitution(phi, e, specularity, model=None) -> float:
    """e_w* of the balanced wall: slip heating equals wall dissipation on the
    uniform state, which is then an exact solution with slip (γ = HBφ'/(2f2 +
    HBφ'), T = γ² f2/f5; docs/walls.md): 1 − e_w*² = 2 f2 f5/(d φ' B²),
    B = K_d (φ/φ_c) χ(φ), independent of H.  NaN where the right side ≥ 1
    (the walls are sources for every e_w)."""
    model = as_closure(model)
    f = model.coefficients(phi, e)
    B = collision_constant(model.d) * phi / model.phi_c * model.pair.chi(phi)
    x = 2.0 * f.f2 * f.f5 / (model.d * float(specularity) * B**2)
    return float(np.sqrt(1.0 - x)) if x < 1 else float("nan")


def resolved_couette(phi, e, H, walls: Walls, model=None, effects=None, *, N: int = 48, start=None,
                     drift_tol: float = DRIFT_TOL):
    """The Couette state at the first degree of ``N_LADDER`` ≥ ``N`` whose
    spectral drift is ≤ ``drift_tol`` (or the last one tried, with
    ``resolved`` False).  Sets ``profile.resolved`` and ``profile.tried``.
    Raises ``CouetteError`` when no steady state is found."""
    ladder = [n for n in N_LADDER if n > N]
    tried, prof = [], None
    for n in [N] + ladder:
        prof = couette_state(phi, e, H, walls, model, effects, N=n, start=start if prof is None else prof)
        tried.append((n, float(prof.drift)))
        if prof.drift <= drift_tol or crosses_kink(prof):
            break            # converged, or algebraic convergence across the kink: a finer grid will not do
    prof.resolved = bool(prof.drift <= drift_tol)
    prof.tried = tried
    return prof


def unresolved_reason(profile) -> str:
    """Why a state from ``resolved_couette`` cannot be used ("" when it is
    resolved): its drift at every degree tried."""
    if profile.resolved:
        return ""
    return (f"the Couette base state is not converged: drift {profile.drift:.2g} between N and N + 16 "
            f"(> {DRIFT_TOL:g}) at every N tried ({', '.join(str(n) for n, _ in profile.tried)}); its density "
            "may cross the kink of chi at phi_f")


def crosses_kink(profile) -> bool:
    """Whether the profile's density spans the kink of χ at φ_f (where the
    state is not analytic and its Chebyshev series converges algebraically)."""
    return spans_kink(profile.fields["phi"], profile.model)


@dataclass
class LeadingMode:
    """The least stable resolved k_x = 0 mode about one steady state (no
    mode number: ``beta`` is None about a non-uniform base)."""

    omega: complex
    profile: object
    spectrum: object
    N: int
    notes: list = field(default_factory=list)
    beta = None

    @property
    def ok(self) -> bool:
        resolved = getattr(self.profile, "resolved", self.profile.drift <= DRIFT_TOL)   # a couette_state of its own
        return bool(resolved and self.spectrum is not None and self.spectrum.crosscheck_ok)


def leading_mode(profile, N: int | None = None, method: str = "ultraspherical", kx: float = 0.0) -> LeadingMode:
    """The least stable resolved mode about ``profile`` (``solve`` at
    N ≥ the profile's degree + 2; a solve that cannot resolve a less stable
    reference mode, or whose leading modes fail the cross-check against the
    second discretization, is retried on a 1.5× finer grid, twice: the
    eigenmodes can need a finer grid than the state — about the sink state
    (0.42, 0.6, 36), resolved at N = 48, the collocation reference misses the
    leading mode at N = 50 and agrees to 4e-13 at N = 80; a check still
    failing is reported through ``ok``)."""
    import warnings
    from ..solvers.solve import CrossCheckWarning, UnresolvedModesError, solve
    n = max(int(N or 0), int(profile.N) + 2)
    notes = []
    for attempt in range(3):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CrossCheckWarning)        # reported through crosscheck_ok
                spec = solve(profile, n, method=method, kx=kx)
        except UnresolvedModesError as exc:
            notes.append(f"N={n}: {exc}")
            n = int(np.ceil(1.5 * n / 2) * 2)
            continue
        if spec.crosscheck_ok or attempt == 2:
            break
        notes.append(f"N={n}: the leading modes differ from the reference ({spec.crosscheck_reference}) by "
                     f"{spec.crosscheck:.2g}; refined")
        n = int(np.ceil(1.5 * n / 2) * 2)
    else:
        return LeadingMode(complex(np.nan, np.nan), profile, None, n, notes)
    omega = complex(spec.eigenvalues[0]) if len(spec) else complex(np.nan, np.nan)
    return LeadingMode(omega, profile, spec, n, notes)


def growth_at(phi, e, H, walls, model=None, effects=None, *, N: int = 48, start=None) -> LeadingMode:
    """The leading mode about the Couette state of (φ0, e, H) between
    ``walls`` (not solved when the state is not resolved: no number is
    better than one about the wrong base state)."""
    prof = resolved_couette(phi, e, H, walls, model, effects, N=N, start=start)
    if not prof.resolved:
        why = "its density crosses the kink of chi at phi_f" if crosses_kink(prof) else "drift above DRIFT_TOL"
        return LeadingMode(complex(np.nan, np.nan), prof, None, int(prof.N),
                           [f"base state unresolved (drift {prof.drift:.2g} at N={prof.N}; {why})"])
    return leading_mode(prof)


def critical_width(phi, e, walls: Walls, model=None, effects=None, *, H_start: float = 4.0, H_max: float = 80.0,
                   factor: float = 1.2, xtol: float = 1e-6, N: int = 48) -> dict:
    """H_c: the smallest width at which the leading k_x = 0 mode about the
    Couette state is neutral, found by a scan H_start·factor^k (each state
    continued from the previous one) up to the first growth-rate sign change,
    then the secant/bisection root (Brent) to ``xtol`` relative.

    Returns {"H_c" (nan if none), "status": "found" | "stable up to H_max" |
    "unstable from H_start" | "no steady state beyond H = …" | "unresolved",
    "scan": [(H, ω_r)], "omega_at_root", "omega_error" (its accuracy, from the
    resolution check), "N", "notes"}: H_c is within xtol·(lower bracket end)
    (Brent) plus omega_error/|dω/dH| of the root of the exact growth rate."""
    from scipy.optimize import brentq
    scan, notes = [], []
    H, prev, last = float(H_start), None, None
    while H <= H_max * (1 + 1e-12):
        try:
            lm = growth_at(phi, e, H, walls, model, effects, N=N, start=last)
        except CouetteError as exc:
            return _cw(np.nan, f"no steady state beyond H = {scan[-1][0]:g}" if scan else "no steady state",
                       scan, notes + [str(exc)])
        if not lm.ok:
            return _cw(np.nan, "unresolved", scan, notes + lm.notes + [f"H={H:g}: base drift "
                       f"{lm.profile.drift:.2g} or the solve's cross-check failed"])
        scan.append((H, lm.omega.real))
        if lm.omega.real > 0:
            if prev is None:
                return _cw(np.nan, "unstable from H_start", scan, notes)
            break
        prev, last = lm, lm.profile
        H = H * factor
    else:
        return _cw(np.nan, "stable up to H_max", scan, notes)
    cache = {}

    def f(h):
        lm2 = growth_at(phi, e, h, walls, model, effects, N=N, start=cache.get("last", last))
        cache["last"] = lm2.profile
        cache["lm"] = lm2
        if not lm2.ok:
            raise CouetteError(f"unresolved at H={h:g}")
        return lm2.omega.real
    a, b = scan[-2][0], scan[-1][0]
    try:
        root = brentq(f, a, b, xtol=xtol * a, rtol=4 * np.finfo(float).eps, maxiter=60)
    except CouetteError as exc:
        return _cw(np.nan, "unresolved", scan, notes + [str(exc)])
    lm = cache.get("lm")
    out = _cw(float(root), "found", scan, notes)
    out.update(bracket=[a, b], omega_at_root=float(lm.omega.real) if lm else None,
               omega_error=_omega_error(lm) if lm else None,
               N=int(lm.N) if lm else None, parity=str(lm.spectrum.parity[0]) if lm else None)
    return out


def _cw(Hc, status, scan, notes) -> dict:
    return {"H_c": Hc, "status": status, "scan": [list(s) for s in scan], "notes": notes, "bracket": None,
            "omega_at_root": None, "omega_error": None, "N": None, "parity": None}


def _omega_error(lm) -> float:
    """The leading growth rate's accuracy at the root: its drift between N
    and N_check (the solve's resolution check), absolute (the root's error
    in H is this over |dω/dH|, added to Brent's tolerance)."""
    from ..solvers.solve import rate_scale
    return float(lm.spectrum.drift[0] * max(abs(lm.omega), 1e-6 * rate_scale(lm.profile)))


def onset_density(e, walls: Walls, H: float, model=None, effects=None, *, phi_lo: float = 0.2,
                  phi_hi: float = 0.7, num: int = 11, xtol: float = 1e-6, N: int = 48) -> dict:
    """φ_onset at width H: the smallest φ0 whose leading k_x = 0 mode about
    the Couette state of width H grows (a scan of ``num`` densities, then
    Brent's root of the growth rate in φ0); the onset of a channel of width H
    (the closed form's analogue: φ where H_c(φ) = H)."""
    from scipy.optimize import brentq
    phis = np.linspace(phi_lo, phi_hi, num)
    scan, last, prev = [], None, None
    for p in phis:
        try:
            lm = growth_at(p, e, H, walls, model, effects, N=N, start=last)
        except CouetteError as exc:
            return {"phi_onset": np.nan, "status": f"no steady state at phi = {p:g}", "scan": scan,
                    "notes": [str(exc)]}
        if not lm.ok:
            return {"phi_onset": np.nan, "status": "unresolved", "scan": scan,
                    "notes": lm.notes + [f"phi={p:g}: drift {lm.profile.drift:.2g}"]}
        scan.append((float(p), lm.omega.real))
        if lm.omega.real > 0:
            break
        prev, last = p, lm.profile
    else:
        return {"phi_onset": np.nan, "status": f"stable up to phi = {phi_hi:g}", "scan": scan, "notes": []}
    if prev is None:
        return {"phi_onset": np.nan, "status": f"unstable from phi = {phi_lo:g}", "scan": scan, "notes": []}
    cache = {"last": last}

    def f(p):
        lm2 = growth_at(p, e, H, walls, model, effects, N=N, start=cache["last"])
        cache["last"] = lm2.profile
        return lm2.omega.real
    root = brentq(f, prev, scan[-1][0], xtol=xtol, maxiter=60)
    return {"phi_onset": float(root), "status": "found", "scan": scan, "notes": []}


def growth_map(points, walls_of, model=None, effects=None, *, N: int = 48) -> list:
    """The leading k_x = 0 growth rate at each (φ0, e, H, key) of ``points``
    with walls ``walls_of(key)``, each state continued from the previous one
    (its Newton starts there; where that fails, from the idealized walls);
    one dict per point (``omega``, ``ok``, ``status``)."""
    out, last = [], None
    for phi, e, H, key in points:
        walls = walls_of(key)
        row = {"phi": phi, "e": e, "H": H}
        try:
            lm = growth_at(phi, e, H, walls, model, effects, N=N, start=last)
        except CouetteError as exc:
            out.append({**row, "omega": None, "ok": False, "status": "no steady state", "note": str(exc)})
            continue
        last = lm.profile
        status = "ok" if lm.ok else ("base state unresolved" if not lm.profile.resolved else
                                     "solve unresolved or cross-check failed")
        out.append({**row, "omega": lm.omega, "ok": lm.ok, "status": status, "N": lm.N,
                    "drift": float(lm.profile.drift), "slip": float(lm.profile.slip[1]),
                    "parity": None if lm.spectrum is None or not len(lm.spectrum) else str(lm.spectrum.parity[0]),
                    "note": "; ".join(lm.notes)})
    return out
