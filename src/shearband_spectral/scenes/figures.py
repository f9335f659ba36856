"""The paper's figures, regenerated from data (Shukla, Biswas & Gupta, Results).

``make_figure(name)`` computes the data of one figure (named by the paper's
``\\label``) as a :class:`FigureData`: named tables of equal-length 1-D columns
and a ``meta`` dict of the numbers worth reporting; ``plot_figure`` draws it
(matplotlib, Agg backend) and writes the PNG atomically.

Both paths.  Every figure built on ω^d (maps, growth-rate sweeps, neutral
curves) re-checks a coarse subset of its points with the wall-bounded operator
(``dominant(USF(...), method="ultraspherical")``, an independent
discretization of eq. matevp):

* map / sweep points: relative difference |ω_map − ω_wall| / max(|ω_map|, 1e-6 a30);
* neutral-curve points: |ω_wall| / a30 (a30 = the spectrum's natural rate,
  ``solvers.solve.rate_scale``) — the growth rate must vanish on the curve.

The worst of these is ``meta["wall_bounded_check"]``; neutral curves also
carry ``curve.crosscheck`` (closed form vs eigenvalue path), worst in
``meta["neutral_crosscheck"]``.

``quick=True`` makes every figure cheap (coarse grids, fewer curves).
"""
from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, curve_fit

from ..analysis.critical import critical_width, onset_restitution, onset_width
from ..analysis.dominant import accumulation_point, dominant, dominant_over_widths, least_stable
from ..analysis.maps import growth_rate_map
from ..analysis.neutral import neutral_curve
from ..analysis.onset import onset_density
from ..operators.reduced import asymptotic_eigenvalues, dispersion_parts, reduced_eigenvalues, reduced_matrix
from ..physics.base_state import USF
from ..physics.friction import friction_coefficient
from ..physics.gdl import GDL
from ..solvers.solve import CrossCheckWarning, rate_scale, solve

# --- the paper's fitted relations ------------------------------------------------
PAPER_CUBIC = (-0.1350, 0.2144, -0.2208, 0.4768)      # eqn:rel_onsetphi_e, α1..α4 (highest power first)
PAPER_POWER_LAW = (115.0, 17.0, 12.86)                 # eqn:onsetH_e, (α, γ, δ)
PAPER_HC_PHI05_E06 = 10.446                            # text below fig1:contours_ep5
PAPER_PHI_ONSET_E06 = 0.38                             # text: "φ_onset ≈ 0.38" at e = 0.6
PAPER_E_LIST = (0.6, 0.7, 0.8, 0.9, 0.99)              # fig:effect_restitution (a)

FIGURE_NAMES: tuple[str, ...] = (
    "fig1:contours_ep5",
    "fig:solutions",
    "fig_contour_kinetic",
    "fig:asymptotic_analysis",
    "fig:effect_restitution",
    "fig:effect_restitution1",
    "fig2:effect_restitution",
    "fig:cf",
    "fig:onset_phi_global",
    "collisional_phase_diagram",
)


@dataclass
class FigureData:
    """Data of one figure: ``tables`` maps a table name to equal-length 1-D
    columns (complex allowed); ``meta`` holds scalars worth reporting."""

    name: str
    tables: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)


# --- small helpers -----------------------------------------------------------------

def _py(v):
    """Plain Python scalar for meta (JSON-able)."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, (complex, np.complexfloating)):
        return complex(v)
    return v


def _variant(model, variant):
    """``model`` with its χ parameters but the given variant."""
    base = model if model is not None else GDL()
    return GDL(variant, base.phi_f, base.phi_c)


def _power_law(e, alpha, gamma, delta):
    return alpha * np.asarray(e, dtype=float) ** gamma + delta


def _wall_map_check(points, model, effects):
    """Wall-bounded dominant at (φ, e, H, ω_ref) points; ω_ref is the analytic
    value being checked.  Returns (table, worst relative difference, β all equal)."""
    rows = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CrossCheckWarning)
        for phi, e, H, w_ref, b_ref in points:
            s = USF(phi, e, H, model, effects)
            dw = dominant(s, method="ultraspherical")
            scale = rate_scale(s)
            rel = abs(complex(w_ref) - dw.omega) / max(abs(complex(w_ref)), 1e-6 * scale)
            rows.append((phi, e, H, complex(w_ref), dw.omega, int(b_ref), int(dw.beta), dw.spectrum.N, rel))
    n_warn = sum(issubclass(w.category, CrossCheckWarning) for w in caught)
    if not rows:
        return None, np.nan, True, n_warn
    cols = list(zip(*rows))
    table = {"phi": np.array(cols[0], float), "e": np.array(cols[1], float), "H": np.array(cols[2], float),
             "omega_analytic": np.array(cols[3], complex), "omega_wall": np.array(cols[4], complex),
             "beta_analytic": np.array(cols[5], int), "beta_wall": np.array(cols[6], int),
             "N": np.array(cols[7], int), "relative_difference": np.array(cols[8], float)}
    return table, float(np.max(cols[8])), bool(np.all(table["beta_analytic"] == table["beta_wall"])), n_warn


def _wall_neutral_check(points, model, effects):
    """|Re ω_wall| / a30 at neutral points (φ, e, H): the growth rate of the
    wall-bounded dominant mode must vanish there (for the stationary modes of
    the full model ω itself vanishes; an oscillatory neutral mode keeps ω_i)."""
    rows = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CrossCheckWarning)
        for phi, e, H in points:
            s = USF(phi, e, H, model, effects)
            dw = dominant(s, method="ultraspherical")
            rows.append((phi, e, H, dw.omega, int(dw.beta), dw.spectrum.N, abs(dw.omega.real) / rate_scale(s)))
    n_warn = sum(issubclass(w.category, CrossCheckWarning) for w in caught)
    if not rows:
        return None, np.nan, n_warn
    cols = list(zip(*rows))
    table = {"phi": np.array(cols[0], float), "e": np.array(cols[1], float), "H": np.array(cols[2], float),
             "omega_wall": np.array(cols[3], complex), "beta_wall": np.array(cols[4], int),
             "N": np.array(cols[5], int), "neutral_residual": np.array(cols[6], float)}
    return table, float(np.max(cols[6])), n_warn


def _curve_points(curve, n=3, H_max=300.0):
    """(φ, e, H) of ``n`` points spread along a neutral curve, moderate H only."""
    if curve.param.size == 0:
        return []
    fix_name = next(iter(curve.fixed))
    pts = []
    for p, v in zip(curve.param, curve.value):
        d = {fix_name: float(curve.fixed[fix_name]), curve.parameter: float(p), curve.variable: float(v)}
        if d["H"] <= H_max:
            pts.append((d["phi"], d["e"], d["H"]))
    if not pts:
        return []
    idx = np.unique(np.round(np.linspace(0, len(pts) - 1, n + 2)[1:-1]).astype(int))
    return [pts[i] for i in idx]


def _map_points(m, e_or_phi_fixed, n=8, H_range=(4.0, 60.0), beta_max=24):
    """About ``n`` grid points of an (φ, H) growth-rate map with moderate H,
    a finite dominant β (not the accumulation point), spread over φ and H."""
    ax0, ax1 = m.axes
    phis = m.x if ax0 == "phi" else m.y
    Hs = m.y if ax1 == "H" else m.x
    om = m.omega if ax0 == "phi" else m.omega.T
    be = m.beta if ax0 == "phi" else m.beta.T
    lim = m.at_limit if ax0 == "phi" else m.at_limit.T
    jH = [j for j in range(Hs.size) if H_range[0] <= Hs[j] <= H_range[1]]
    if not jH:
        jH = list(range(Hs.size))
    jH = [jH[int(round(k))] for k in np.linspace(0, len(jH) - 1, 4)]
    out = []
    for k, i in enumerate(np.unique(np.round(np.linspace(0, phis.size - 1, n + 2)[1:-1]).astype(int))):
        for shift in range(len(jH)):
            j = jH[(k + shift) % len(jH)]
            if not lim[i, j] and 1 <= be[i, j] <= beta_max:
                out.append((float(phis[i]), float(e_or_phi_fixed), float(Hs[j]), complex(om[i, j]), int(be[i, j])))
                break
    return out


def _flat_map(m, e_fixed):
    """Flatten an (φ, H) GrowthRateMap to columns (φ major)."""
    if m.axes == ("phi", "H"):
        om, be, lim = m.omega, m.beta, m.at_limit
        P, Hh = np.meshgrid(m.x, m.y, indexing="ij")
    else:
        om, be, lim = m.omega.T, m.beta.T, m.at_limit.T
        P, Hh = np.meshgrid(m.y, m.x, indexing="ij")
    return {"phi": P.ravel(), "H": Hh.ravel(), "omega": om.ravel(), "beta": be.ravel(),
            "at_limit": lim.ravel().astype(int)}


def _finish_checks(meta, map_worst=np.nan, neutral_worst=np.nan, beta_ok=True, n_warn=0, n_points=0):
    vals = [v for v in (map_worst, neutral_worst) if np.isfinite(v)]
    meta["wall_bounded_check"] = float(max(vals)) if vals else float("nan")
    meta["wall_bounded_map_check"] = float(map_worst)
    meta["wall_bounded_neutral_residual"] = float(neutral_worst)
    meta["wall_bounded_beta_agree"] = bool(beta_ok)
    meta["wall_bounded_points"] = int(n_points)
    meta["wall_bounded_crosscheck_warnings"] = int(n_warn)


def _cf_slope_range(model, e):
    """(min, max) of ∂C_f/∂φ over 0.01 <= φ < min(φ_f, φ_c): the C_f criterion
    (eq. cond) needs a − to + sign change."""
    phi = np.linspace(0.01, min(model.phi_f, model.phi_c) - 1e-6, 300)
    d = friction_coefficient(phi, e, model, derivative=True)[1]
    return float(d.min()), float(d.max())


def _kinks(phi, e, H, beta, model, effects):
    """H where the dominant β changes (β → β'), polished by Brent on
    Re ω^l(β') − Re ω^l(β)."""
    s = USF(phi, e, 1.0, model, effects)
    out = []
    for i in np.nonzero(np.diff(beta) != 0)[0]:
        b0, b1 = int(beta[i]), int(beta[i + 1])
        if b0 < 1 or b1 < 1:
            continue
        g = lambda h: (least_stable(s.with_width(h), b1) - least_stable(s.with_width(h), b0)).real
        try:
            h = brentq(g, H[i], H[i + 1], xtol=1e-13, rtol=1e-15)
        except ValueError:
            h = 0.5 * (H[i] + H[i + 1])
        out.append((h, b0, b1))
    return out


# --- figure builders ---------------------------------------------------------------

def _fig1(model, effects, quick):
    model = model if model is not None else GDL()
    e, phi0 = 0.6, 0.5
    n = 40 if quick else 200
    phis = np.linspace(0.02, 0.80, n)
    Hs = np.geomspace(1.0, 100.0, n)
    m = growth_rate_map(phis, e, Hs, model, effects)
    tables = {"map": _flat_map(m, e)}
    # closed-form H_c(φ) over the same densities (the zero contour)
    Hc_phi = np.asarray(critical_width(phis, e, model, effects), float)
    ok = np.isfinite(Hc_phi) & (Hc_phi > 0)
    tables["critical_width"] = {"phi": phis[ok], "H_c": Hc_phi[ok]}
    # (b) growth rate against H at φ = 0.5
    Hb = np.geomspace(1.0, 100.0, 600 if quick else 4000)
    w, b, lim = dominant_over_widths(phi0, e, Hb, model, effects)
    tables["growth_vs_H"] = {"H": Hb, "omega": w, "beta": b, "at_limit": lim.astype(int)}
    Hc = float(critical_width(phi0, e, model, effects))
    s = USF(phi0, e, 1.0, model, effects)
    f = lambda h: dominant(s.with_width(h))[0].real
    i = np.nonzero(np.diff(np.sign(w.real)) != 0)[0]
    H_root = float(brentq(f, Hb[i[0]], Hb[i[0] + 1], xtol=1e-14, rtol=1e-15)) if i.size else float("nan")
    kinks = _kinks(phi0, e, Hb, b, model, effects)
    tables["kinks"] = {"H": np.array([k[0] for k in kinks]), "beta_from": np.array([k[1] for k in kinks], int),
                       "beta_to": np.array([k[2] for k in kinks], int)}
    meta = {"e": e, "phi_b": phi0, "variant": model.variant, "map_n_phi": phis.size, "map_n_H": Hs.size,
            "H_c_closed_form": Hc, "H_c_root": H_root, "H_c_relative_difference": abs(Hc - H_root) / Hc,
            "H_c_paper": PAPER_HC_PHI05_E06,
            "phi_onset": float(onset_density(e, model)), "phi_onset_paper": PAPER_PHI_ONSET_E06,
            "H_onset": float(onset_width(e, model, effects)[0]),
            "unstable_max_abs_imag": float(np.max(np.abs(m.omega.imag[m.omega.real > 0]), initial=0.0)),
            "map_at_limit_points": int(m.at_limit.sum()),
            "growth_max_phi05": float(w.real.max())}
    for k, (h, b0, b1) in enumerate(kinks[:6], start=1):
        meta[f"kink_{k}_H"] = float(h)
        meta[f"kink_{k}_beta"] = f"{b0}->{b1}"
        meta[f"kink_{k}_over_H_c"] = float(h / Hc)
    # both paths: map points and growth-sweep points, plus the neutral point H_c
    pts = _map_points(m, e, n=6 if quick else 8)
    for h in (15.0, 35.0, 55.0):
        ww, bb, ll = dominant_over_widths(phi0, e, np.array([h]), model, effects)
        pts.append((phi0, e, h, complex(ww[0]), int(bb[0])))
    tab, worst, beta_ok, nw = _wall_map_check(pts, model, effects)
    ntab, nworst, nw2 = _wall_neutral_check([(phi0, e, Hc)], model, effects)
    tables["wall_bounded_check"] = tab
    tables["wall_bounded_neutral"] = ntab
    _finish_checks(meta, worst, nworst, beta_ok, nw + nw2, len(pts) + 1)
    return tables, meta


def _fig_solutions(model, effects, quick):
    model = model if model is not None else GDL()
    phi, e, N = 0.5, 0.6, 48
    y = np.linspace(-0.5, 0.5, 101 if quick else 401)
    tables, meta = {}, {"phi": phi, "e": e, "N": N, "variant": model.variant}
    worst_rel = 0.0
    for H in (20.0, 40.0, 50.0):
        s = USF(phi, e, H, model, effects)
        wd, bd = dominant(s)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CrossCheckWarning)
            spec = solve(s, N, method="ultraspherical")
        i = int(np.nonzero(spec.beta == bd)[0][0])
        ef = spec.eigenfunction(i)(y)
        # analytic eigenvector of L1(β) for the same eigenvalue, φ1 = 1
        lam, V = np.linalg.eig(reduced_matrix(s, bd))
        k = int(np.argmin(np.abs(lam - wd)))
        X = V[:, k] / V[0, k]
        arg = np.pi * bd * (y + 0.5)
        ana = {"phi": X[0] * np.cos(arg), "u": X[1] * np.sin(arg), "v": X[2] * np.sin(arg), "T": X[3] * np.cos(arg)}
        tag = f"H{int(H)}"
        cols = {"y": y}
        for fld in ("phi", "u", "v", "T"):
            cols[f"{fld}_wall"] = ef[fld]
            cols[f"{fld}_analytic"] = ana[fld]
            d = float(np.max(np.abs(ef[fld] - ana[fld])))
            nrm = float(np.max(np.abs(ana[fld])))
            meta[f"{tag}_maxdiff_{fld}"] = d
            meta[f"{tag}_maxdiff_rel_{fld}"] = d / nrm if nrm > 0 else d
            meta[f"{tag}_amplitude_{fld}"] = nrm
            worst_rel = max(worst_rel, d / nrm if nrm > 0 else d)
        tables[tag] = cols
        rel = abs(spec.eigenvalues[i] - wd) / max(abs(wd), 1e-6 * rate_scale(s))
        meta[f"{tag}_beta"] = int(bd)
        meta[f"{tag}_beta_wall"] = int(spec.beta[i])
        meta[f"{tag}_omega"] = float(wd.real)
        meta[f"{tag}_omega_wall"] = float(spec.eigenvalues[i].real)
        meta[f"{tag}_omega_relative_difference"] = float(rel)
        meta[f"{tag}_wall_mode_index"] = i
        meta["wall_bounded_check"] = max(meta.get("wall_bounded_check", 0.0), float(rel))
    meta["eigenfunction_max_relative_difference"] = worst_rel
    meta["wall_bounded_points"] = 3
    return tables, meta


def _fig_kinetic(model, effects, quick):
    model = _variant(model, "kinetic")
    e = 0.6
    n = 30 if quick else 150
    phis = np.linspace(0.02, 0.80, n)
    Hs = np.geomspace(1.0, 1000.0, n)
    m = growth_rate_map(phis, e, Hs, model, effects)
    tables = {"map": _flat_map(m, e)}
    # short-wave threshold: a06(φ) = 0  <=>  ω_∞ = −a06/a16 = 0
    a06 = lambda p: float(dispersion_parts(USF(p, e, 1.0, model, effects), 1)["a06"])
    grid = np.linspace(0.02, 0.80, 200)
    sg = np.sign([a06(p) for p in grid])
    ch = np.nonzero(np.diff(sg) != 0)[0]
    phi_inf = float(brentq(a06, grid[ch[0]], grid[ch[0] + 1], xtol=1e-14)) if ch.size else float("nan")
    # neutral curve ω^d_r = 0 traced in φ at fixed H (the dominant includes ω_∞)
    H_line = np.geomspace(1.0, 1000.0, 8 if quick else 25)
    g = lambda p, h: dominant(USF(p, e, h, model, effects))[0].real
    pg = np.linspace(0.02, 0.80, 40 if quick else 80)
    cp, cH = [], []
    for h in H_line:
        vals = np.array([g(p, h) for p in pg])
        for j in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
            cp.append(brentq(g, pg[j], pg[j + 1], args=(h,), xtol=1e-13, rtol=1e-15))
            cH.append(h)
    cp, cH = np.array(cp), np.array(cH)
    tables["neutral_curve"] = {"H": cH, "phi": cp}
    # β = 1 closed form (a0 = 0): for φ > φ_∞ the β = 1 mode is unstable *below* H_c
    Hc, above = critical_width(phis, e, model, effects, with_side=True)
    Hc = np.asarray(Hc, float)
    ok = np.isfinite(Hc) & (Hc > 0)
    tables["beta1_critical_width"] = {"phi": phis[ok], "H_c": Hc[ok], "unstable_above": above[ok].astype(int)}
    unstable = m.omega.real > 0
    above_inf = grid[grid > phi_inf + 1e-3] if np.isfinite(phi_inf) else grid[:0]
    w_inf_nodufour = [accumulation_point(USF(p, e, 1.0, model, {"dufour": False})) for p in above_inf[::10]]
    try:
        onset_cf = float(onset_density(e, model))
    except ValueError:
        onset_cf = float("nan")
    meta = {"e": e, "variant": model.variant, "map_n_phi": phis.size, "map_n_H": Hs.size,
            "phi_short_wave_threshold": phi_inf,
            "neutral_phi_min": float(cp.min()) if cp.size else float("nan"),
            "neutral_phi_max": float(cp.max()) if cp.size else float("nan"),
            "neutral_phi_spread": float(np.ptp(cp)) if cp.size else float("nan"),
            "neutral_points": int(cp.size),
            "stable_below_threshold_all_H": bool(np.all(m.omega.real[phis < phi_inf - 1e-3] < 0)),
            "unstable_above_threshold_all_H": bool(np.all(m.omega.real[phis > phi_inf + 1e-3] > 0)),
            "unstable_points_at_accumulation_point": bool(np.all(m.at_limit[unstable])) if unstable.any() else False,
            "unstable_max_abs_imag": float(np.max(np.abs(m.omega.imag[unstable]), initial=0.0)),
            "dilute_stable": bool(np.all(m.omega.real[phis < 0.1] < 0)),
            "short_wave_needs_dufour": bool(np.all(np.array(w_inf_nodufour) < 0)) if w_inf_nodufour else False,
            "phi_onset_Cf": onset_cf,
            "Cf_criterion_has_onset": bool(np.isfinite(onset_cf)),
            "dCf_dphi_min": _cf_slope_range(model, e)[0], "dCf_dphi_max": _cf_slope_range(model, e)[1],
            "beta1_H_c_max": float(Hc[ok].max()) if ok.any() else float("nan")}
    # both paths: stable-side map points (finite β) and the unstable side, where
    # the wall-bounded leading modes must match L1 of their β and grow with β
    pts = _map_points(m, e, n=6 if quick else 8, H_range=(4.0, 60.0))
    tab, worst, beta_ok, nw = _wall_map_check(pts, model, effects)
    tables["wall_bounded_check"] = tab
    # H = 4 > H_c(β = 1) ≈ 2.3: β = 1 decays, β >= 2 grow
    s = USF(0.5, e, 4.0, model, effects)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        spec = solve(s, 48, method="ultraspherical")
    # least stable wall-bounded mode of each β = 1..8 (well resolved at N = 48)
    # against L1(β): the growth rises with β toward ω_∞ (a short-wave instability)
    betas = np.arange(1, 9)
    rel_b, grow_b = [], []
    for b in betas:
        j = np.nonzero(spec.beta == b)[0]
        if j.size:
            rel_b.append(float(spec.relative_difference[j[0]]))
            grow_b.append(float(spec.eigenvalues[j[0]].real))
    tables["unstable_side_wall_modes"] = {"beta": betas[:len(grow_b)], "growth_wall": np.array(grow_b),
                                          "growth_L1": np.array([least_stable(s, b).real for b in betas[:len(grow_b)]]),
                                          "relative_difference": np.array(rel_b)}
    side = float(max(rel_b)) if rel_b else float("nan")
    meta["unstable_side_phi"], meta["unstable_side_H"] = 0.5, 4.0
    meta["unstable_side_wall_check_beta_1_8"] = side
    meta["unstable_side_growth_increases_with_beta"] = bool(len(grow_b) > 1 and np.all(np.diff(grow_b) > 0))
    meta["unstable_side_growth_beta1"] = grow_b[0] if grow_b else float("nan")
    meta["unstable_side_growth_beta8"] = grow_b[-1] if grow_b else float("nan")
    meta["unstable_side_wall_leading_beta"] = int(spec.beta[0])
    meta["unstable_side_accumulation_point"] = float(accumulation_point(s))
    _finish_checks(meta, max(worst, side), np.nan, beta_ok, nw, len(pts) + len(rel_b))
    return tables, meta


def _match(ref, cand):
    """Permute ``cand`` (…, 4) to best match ``ref`` (…, 4) (minimum total distance)."""
    perms = np.array(list(itertools.permutations(range(4))))
    cost = np.abs(cand[:, perms] - ref[:, None, :]).sum(axis=-1)
    best = perms[np.argmin(cost, axis=1)]
    return np.take_along_axis(cand, best, axis=1)


def _label_asymptotic(w):
    """Order asymptotic roots as (ω^(1), ω^(2), ω^(3), ω^(4)) at each H:
    ω^(2) the most negative real root (≈ −a30), ω^(1) the other real one,
    ω^(3) the root with positive imaginary part, ω^(4) its conjugate."""
    out = np.empty_like(w)
    for k in range(w.shape[0]):
        r = w[k]
        cplx = np.abs(r.imag) > 1e-14 * np.max(np.abs(r))
        if np.count_nonzero(cplx) == 2:
            re = r[~cplx]
            pair = r[cplx]
            out[k] = [re[np.argmax(re.real)], re[np.argmin(re.real)],
                      pair[np.argmax(pair.imag)], pair[np.argmin(pair.imag)]]
        else:  # all real: by decreasing real part, ω^(2) last
            srt = r[np.argsort(-r.real)]
            out[k] = [srt[0], srt[3], srt[1], srt[2]]
    return out


def _fig_asymptotic(model, effects, quick):
    model = model if model is not None else GDL()
    phi, e, beta = 0.6, 0.5, 1
    H_sym = np.geomspace(5.0, 1000.0, 12 if quick else 30)
    H_line = np.geomspace(5.0, 1000.0, 60 if quick else 400)
    asy_line = _label_asymptotic(asymptotic_eigenvalues(USF(phi, e, H_line, model, effects), beta))
    asy_sym = _label_asymptotic(asymptotic_eigenvalues(USF(phi, e, H_sym, model, effects), beta))
    l1 = _match(asy_sym, reduced_eigenvalues(USF(phi, e, H_sym, model, effects), beta))
    err = np.abs(l1 - asy_sym)
    tables = {"L1": {"H": H_sym, **{f"omega{j + 1}": l1[:, j] for j in range(4)},
                     **{f"error{j + 1}": err[:, j] for j in range(4)}},
              "asymptotic": {"H": H_line, **{f"omega{j + 1}": asy_line[:, j] for j in range(4)}}}
    meta = {"phi": phi, "e": e, "beta": beta, "variant": model.variant, "H_min": H_sym[0], "H_max": H_sym[-1]}
    big = H_sym >= 50.0
    for j in range(4):
        meta[f"error{j + 1}_at_H_min"] = float(err[0, j])
        meta[f"error{j + 1}_at_H_max"] = float(err[-1, j])
        meta[f"relative_error{j + 1}_at_H_max"] = float(err[-1, j] / abs(l1[-1, j]))
        # log-log slope of the absolute error over H >= 50 (theory: O(H^-4))
        ok = big & (err[:, j] > 1e-300)
        meta[f"error{j + 1}_slope"] = float(np.polyfit(np.log(H_sym[ok]), np.log(err[ok, j]), 1)[0]) \
            if np.count_nonzero(ok) >= 2 else float("nan")
        meta[f"omega{j + 1}_at_H_max"] = complex(l1[-1, j])
    worst = err.max(axis=1)
    meta["max_error_decreasing_for_H_ge_50"] = bool(np.all(np.diff(worst[big]) < 0))
    Hc = float(critical_width(phi, e, model, effects))
    meta["H_c"] = Hc
    meta["omega1_positive_for_H_gt_H_c"] = bool(np.all(l1[H_sym > Hc, 0].real > 0))
    meta["omega1_negative_for_H_lt_H_c"] = bool(np.all(l1[H_sym < Hc, 0].real < 0))
    meta["omega34_oscillatory"] = bool(np.all(np.abs(l1[:, 2].imag) > 0))
    meta["others_negative_real"] = bool(np.all(l1[:, 1:].real < 0))
    return tables, meta


def _nc(plane, fixed, model, effects, num, **kw):
    return neutral_curve(plane, fixed, num=num, model=model, effects=effects, **kw)


def _curve_checks(curves, model, effects, n_each):
    pts = []
    for c in curves:
        pts += _curve_points(c, n_each)
    tab, worst, nw = _wall_neutral_check(pts, model, effects)
    return tab, worst, nw, len(pts)


def _fig_effect_restitution(model, effects, quick):
    model = model if model is not None else GDL()
    e_list = (0.6, 0.9) if quick else PAPER_E_LIST
    num = 30 if quick else 150
    tables, curves = {}, []
    meta = {"variant": model.variant, "e_values": ",".join(str(v) for v in e_list)}
    for e in e_list:
        c = _nc("H-phi", {"e": e}, model, effects, num, var_range=(1.0, 1e4))
        curves.append(c)
        tables[f"neutral_e{e}"] = {"phi": c.param, "H": c.value, "unstable_above": c.unstable_above.astype(int)}
        Ho, po = onset_width(e, model, effects)
        meta[f"e{e}_H_onset"] = Ho
        meta[f"e{e}_phi_at_H_onset"] = po
        meta[f"e{e}_H_min_on_curve"] = float(c.value.min())
        meta[f"e{e}_phi_min_on_curve"] = float(c.param.min())
        meta[f"e{e}_phi_onset"] = pon = float(onset_density(e, model))
        # lower branch φ_c(H) at large H: approaches φ_onset as H → ∞ (eq. eqn:onset_density)
        for Hbig in (1e4, 1e6):
            gfun = lambda p, Hb=Hbig: float(critical_width(p, e, model, effects)) - Hb
            try:
                meta[f"e{e}_phi_c_H{Hbig:.0e}"] = float(brentq(gfun, pon * (1 + 1e-12), po, xtol=1e-15))
            except ValueError:
                meta[f"e{e}_phi_c_H{Hbig:.0e}"] = float("nan")
        meta[f"e{e}_unstable_above_all"] = bool(np.all(c.unstable_above))
    meta["neutral_crosscheck"] = float(max(c.crosscheck for c in curves))
    # (b) φ_onset(e) from the C_f criterion vs the paper's cubic
    eb = np.linspace(0.5, 0.99, 12 if quick else 50)
    po = np.asarray(onset_density(eb, model), float)
    cubic = np.polyval(PAPER_CUBIC, eb)
    tables["phi_onset"] = {"e": eb, "phi_onset": po, "paper_cubic": cubic}
    meta["paper_cubic_max_deviation"] = float(np.max(np.abs(cubic - po)))
    meta["phi_onset_decreasing"] = bool(np.all(np.diff(po) < 0))
    Hos = [meta[f"e{e}_H_onset"] for e in e_list]
    meta["H_onset_increasing_with_e"] = bool(np.all(np.diff(Hos) > 0))
    tab, worst, nw, npts = _curve_checks(curves, model, effects, 1 if quick else 2)
    tables["wall_bounded_neutral"] = tab
    _finish_checks(meta, np.nan, worst, True, nw, npts)
    return tables, meta


def _fig_effect_restitution1(model, effects, quick):
    model = model if model is not None else GDL()
    H_list = (20.0, 80.0) if quick else (20.0, 40.0, 80.0)
    num = 30 if quick else 120
    tables, curves = {}, []
    meta = {"variant": model.variant}
    for H in H_list:
        c = _nc("e-phi", {"H": H}, model, effects, num)
        curves.append(c)
        tables[f"neutral_H{int(H)}"] = {"phi": c.param, "e": c.value, "unstable_above": c.unstable_above.astype(int)}
        eo = onset_restitution(H, model, effects)
        meta[f"H{int(H)}_e_onset"] = eo
        meta[f"H{int(H)}_e_max_on_curve"] = float(c.value.max())
        meta[f"H{int(H)}_points"] = int(c.param.size)
        meta[f"H{int(H)}_phi_min_on_curve"] = float(c.param.min())
    meta["neutral_crosscheck"] = float(max(c.crosscheck for c in curves))
    # (b) H_onset(e): the paper's five e values (its circles) and a dense grid
    e5 = np.array(PAPER_E_LIST)
    H5 = np.array([onset_width(e, model, effects)[0] for e in e5])
    ed = np.linspace(0.6, 0.99, 10 if quick else 40)
    Hd = np.array([onset_width(e, model, effects)[0] for e in ed])
    tables["H_onset_paper_e"] = {"e": e5, "H_onset": H5, "paper_law": _power_law(e5, *PAPER_POWER_LAW)}
    p5, _ = curve_fit(_power_law, e5, H5, p0=PAPER_POWER_LAW, maxfev=20000)
    pd, _ = curve_fit(_power_law, ed, Hd, p0=PAPER_POWER_LAW, maxfev=20000)
    tables["H_onset"] = {"e": ed, "H_onset": Hd, "paper_law": _power_law(ed, *PAPER_POWER_LAW),
                         "refit_law": _power_law(ed, *p5), "refit_dense_law": _power_law(ed, *pd)}
    # inset: e_onset(H)
    Hi = np.array([15.0, 20.0, 40.0, 80.0] if quick else [12.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 100.0])
    ei = np.array([onset_restitution(h, model, effects) for h in Hi])
    tables["e_onset"] = {"H": Hi, "e_onset": ei}
    meta.update({
        "paper_alpha": PAPER_POWER_LAW[0], "paper_gamma": PAPER_POWER_LAW[1], "paper_delta": PAPER_POWER_LAW[2],
        "refit_alpha": float(p5[0]), "refit_gamma": float(p5[1]), "refit_delta": float(p5[2]),
        "refit_data": "H_onset at e = 0.6, 0.7, 0.8, 0.9, 0.99 (the paper's fig:effect_restitution values)",
        "refit_max_residual": float(np.max(np.abs(_power_law(e5, *p5) - H5))),
        "refit_dense_alpha": float(pd[0]), "refit_dense_gamma": float(pd[1]), "refit_dense_delta": float(pd[2]),
        "refit_dense_range": f"{ed[0]}..{ed[-1]} ({ed.size} points)",
        "refit_dense_max_residual": float(np.max(np.abs(_power_law(ed, *pd) - Hd))),
        "paper_law_max_deviation": float(np.max(np.abs(_power_law(ed, *PAPER_POWER_LAW) - Hd))),
        "paper_law_max_deviation_paper_e": float(np.max(np.abs(_power_law(e5, *PAPER_POWER_LAW) - H5))),
        "e_onset_increasing_with_H": bool(np.all(np.diff(ei) > 0)),
    })
    for e, h in zip(e5, H5):
        meta[f"H_onset_e{e}"] = float(h)
    # consistency: e_onset(H) inverts H_onset(e)
    meta["e_onset_inverse_residual"] = float(max(abs(onset_width(x, model, effects)[0] - h) / h for x, h in zip(ei, Hi)))
    tab, worst, nw, npts = _curve_checks(curves, model, effects, 1 if quick else 2)
    tables["wall_bounded_neutral"] = tab
    _finish_checks(meta, np.nan, worst, True, nw, npts)
    return tables, meta


def _fig2_effect_restitution(model, effects, quick):
    model = model if model is not None else GDL()
    phi_list = (0.3, 0.5, 0.69) if quick else (0.3, 0.36, 0.4, 0.5, 0.6, 0.69, 0.75, 0.8)
    num = 30 if quick else 150
    tables, curves = {}, []
    meta = {"variant": model.variant, "phi_values": ",".join(str(v) for v in phi_list)}
    stable_everywhere = []
    for phi in phi_list:
        c = _nc("H-e", {"phi": phi}, model, effects, num, var_range=(1.0, 1e4))
        meta[f"phi{phi}_points"] = int(c.param.size)
        if c.param.size == 0:
            stable_everywhere.append(phi)
            continue
        curves.append(c)
        tables[f"neutral_phi{phi}"] = {"e": c.param, "H": c.value, "unstable_above": c.unstable_above.astype(int)}
        meta[f"phi{phi}_H_min"] = float(c.value.min())
        meta[f"phi{phi}_e_max"] = float(c.param.max())
        meta[f"phi{phi}_H_c_e0.6"] = float(critical_width(phi, 0.6, model, effects))
        meta[f"phi{phi}_unstable_above_all"] = bool(np.all(c.unstable_above))
    meta["stable_everywhere_phi"] = ",".join(str(p) for p in stable_everywhere)
    meta["phi_onset_min_e0.995"] = float(onset_density(0.995, model))
    meta["neutral_crosscheck"] = float(max(c.crosscheck for c in curves)) if curves else float("nan")
    # the density of widest instability: argmin_φ H_c(φ, e)
    for e in (0.0, 0.3, 0.6, 0.9):
        Ho, po = onset_width(e, model, effects)
        meta[f"phi_most_unstable_e{e}"] = float(po)
        meta[f"H_onset_e{e}"] = float(Ho)
    tab, worst, nw, npts = _curve_checks(curves, model, effects, 1 if quick else 2)
    tables["wall_bounded_neutral"] = tab
    _finish_checks(meta, np.nan, worst, True, nw, npts)
    return tables, meta


def _fig_cf(model, effects, quick):
    model = model if model is not None else GDL()
    phi = np.linspace(0.01, 0.80, 80 if quick else 400)
    tables, meta = {}, {"variant": model.variant}
    for e in (0.5, 0.7, 0.9, 0.95):
        cf, dcf = friction_coefficient(phi, e, model, derivative=True)
        po = float(onset_density(e, model))
        cfo, dcfo = friction_coefficient(po, e, model, derivative=True)
        tables[f"e{e}"] = {"phi": phi, "C_f": cf, "dC_f_dphi": dcf}
        meta[f"e{e}_phi_onset"] = po
        meta[f"e{e}_C_f_min"] = float(cfo)
        meta[f"e{e}_dC_f_at_onset"] = float(dcfo)
        # the onset is the minimum of C_f below φ_f
        below = phi < model.phi_f
        meta[f"e{e}_onset_is_C_f_min"] = bool(cfo <= cf[below].min() + 1e-12)
        meta[f"e{e}_paper_cubic"] = float(np.polyval(PAPER_CUBIC, e))
    return tables, meta


def _fig_onset_phi_global(model, effects, quick):
    model = model if model is not None else GDL()
    n = 25 if quick else 100
    e = np.linspace(0.0, 0.99, n)
    po = np.asarray(onset_density(e, model), float)
    tables = {"phi_onset": {"e": e, "phi_onset": po, "paper_cubic": np.polyval(PAPER_CUBIC, e)}}
    meta = {"variant": model.variant}
    for lo, tag in ((0.3, ""), (0.5, "_e05")):
        sel = (e >= lo - 1e-12)
        fit = np.polyfit(e[sel], po[sel], 3)
        for k in range(4):
            meta[f"refit{tag}_alpha{k + 1}"] = float(fit[k])
        meta[f"refit{tag}_range"] = f"{lo}..0.99"
        meta[f"refit{tag}_max_residual"] = float(np.max(np.abs(np.polyval(fit, e[sel]) - po[sel])))
        meta[f"paper_cubic_max_deviation{tag}"] = float(np.max(np.abs(np.polyval(PAPER_CUBIC, e[sel]) - po[sel])))
        if not tag:
            tables["phi_onset"]["refit_cubic"] = np.polyval(fit, e)
    for k in range(4):
        meta[f"paper_alpha{k + 1}"] = PAPER_CUBIC[k]
    meta["paper_cubic_max_deviation_full_range"] = float(np.max(np.abs(np.polyval(PAPER_CUBIC, e) - po)))
    meta["phi_onset_e0"] = float(po[0])
    meta["phi_onset_e0.99"] = float(po[-1])
    meta["phi_onset_e0.6"] = float(onset_density(0.6, model))
    meta["phi_onset_decreasing"] = bool(np.all(np.diff(po) < 0))
    # the C_f criterion is the neutral curve's large-H asymptote: H_c → ∞ there
    return tables, meta


def _fig_collisional(model, effects, quick):
    model = _variant(model, "collisional")
    e = 0.6
    n = 30 if quick else 150
    phis = np.linspace(0.005, 0.80, n)
    Hs = np.geomspace(1.0, 1000.0, n)
    m = growth_rate_map(phis, e, Hs, model, effects)
    tables = {"map": _flat_map(m, e)}
    c = _nc("H-phi", {"e": e}, model, effects, 30 if quick else 120, method="eigenvalue", check_points=0,
            param_range=(0.005, 0.8), var_range=(1.0, 1e3))
    tables["neutral_curve"] = {"phi": c.param, "H": c.value, "unstable_above": c.unstable_above.astype(int)}
    Hc = np.asarray(critical_width(phis, e, model, effects), float)
    un = m.omega.real > 0
    P = np.broadcast_to(phis[:, None], m.omega.shape)
    Hg = np.broadcast_to(Hs[None, :], m.omega.shape)
    meta = {"e": e, "variant": model.variant, "map_n_phi": phis.size, "map_n_H": Hs.size,
            "unstable_region_exists": bool(un.any()),
            "unstable_at_high_density": bool(np.any(un[phis >= 0.3])),
            "unstable_phi_max": float(P[un].max()) if un.any() else float("nan"),
            "unstable_H_min": float(Hg[un].min()) if un.any() else float("nan"),
            "unstable_max_growth": float(m.omega.real[un].max()) if un.any() else float("nan"),
            "unstable_min_abs_imag": float(np.abs(m.omega.imag[un]).min()) if un.any() else float("nan"),
            "unstable_oscillatory": bool(np.all(np.abs(m.omega.imag[un]) > 0)) if un.any() else False,
            "stationary_mode_never_unstable": bool(np.all(~np.isfinite(Hc) | (Hc == np.inf))),
            "neutral_points": int(c.param.size),
            "neutral_phi_max": float(c.param.max()) if c.param.size else float("nan"),
            "neutral_H_min": float(c.value.min()) if c.param.size else float("nan"),
            "neutral_phi_at_H_min": float(c.param[np.argmin(c.value)]) if c.param.size else float("nan")}
    full_un = growth_rate_map(phis[phis >= 0.4][:: max(1, n // 15)], e, Hs[:: max(1, n // 15)],
                              _variant(model, "full"), effects).omega.real > 0
    meta["full_model_unstable_at_high_density"] = bool(full_un.any())
    try:
        meta["phi_onset_Cf"] = float(onset_density(e, model))
    except ValueError:
        meta["phi_onset_Cf"] = float("nan")
    meta["Cf_criterion_has_onset"] = bool(np.isfinite(meta["phi_onset_Cf"]))
    meta["dCf_dphi_min"], meta["dCf_dphi_max"] = _cf_slope_range(model, e)
    # both paths: map points (stable and the oscillatory unstable side) and neutral points
    pts = _map_points(m, e, n=5 if quick else 7, H_range=(4.0, 120.0))
    # one point inside the oscillatory unstable region, if any
    if un.any():
        cand = np.argwhere(un & (Hg <= 150.0) & (m.beta >= 1) & (m.beta <= 24) & ~m.at_limit)
        if cand.size:
            i, j = cand[len(cand) // 2]
            pts.append((float(phis[i]), e, float(Hs[j]), complex(m.omega[i, j]), int(m.beta[i, j])))
    tab, worst, beta_ok, nw = _wall_map_check(pts, model, effects)
    tables["wall_bounded_check"] = tab
    npts = _curve_points(c, 2, H_max=150.0)
    ntab, nworst, nw2 = _wall_neutral_check(npts, model, effects)
    tables["wall_bounded_neutral"] = ntab
    _finish_checks(meta, worst, nworst, beta_ok, nw + nw2, len(pts) + len(npts))
    return tables, meta


_BUILDERS = {
    "fig1:contours_ep5": _fig1,
    "fig:solutions": _fig_solutions,
    "fig_contour_kinetic": _fig_kinetic,
    "fig:asymptotic_analysis": _fig_asymptotic,
    "fig:effect_restitution": _fig_effect_restitution,
    "fig:effect_restitution1": _fig_effect_restitution1,
    "fig2:effect_restitution": _fig2_effect_restitution,
    "fig:cf": _fig_cf,
    "fig:onset_phi_global": _fig_onset_phi_global,
    "collisional_phase_diagram": _fig_collisional,
}


def make_figure(name: str, *, model=None, effects=None, quick: bool = False) -> FigureData:
    """Compute the data of figure ``name`` (one of ``FIGURE_NAMES``).

    ``model`` (a GDL) sets the variant and χ parameters; the kinetic and
    collisional figures force their variant and keep only χ's parameters.
    ``effects`` switches terms of the perturbation equations (``Effects``).
    ``quick=True``: coarse grids and fewer curves (seconds per figure)."""
    if name not in _BUILDERS:
        raise ValueError(f"unknown figure {name!r}; known: {list(FIGURE_NAMES)}")
    if model is not None and not isinstance(model, GDL):
        raise ValueError(f"model must be a GDL instance, got {model!r}")
    tables, meta = _BUILDERS[name](model, effects, bool(quick))
    tables = {k: {c: np.asarray(v) for c, v in t.items()} for k, t in tables.items() if t is not None}
    for tname, cols in tables.items():
        lengths = {c: v.shape for c, v in cols.items()}
        if any(v.ndim != 1 for v in cols.values()) or len({v.size for v in cols.values()}) > 1:
            raise RuntimeError(f"table {tname!r} of {name!r} has unequal or non-1-D columns: {lengths}")
    meta = {k: _py(v) for k, v in meta.items()}
    meta["quick"] = bool(quick)
    return FigureData(name=name, tables=tables, meta=meta)


# --- plotting ----------------------------------------------------------------------

def _signed_levels(z, n_pos=5, n_neg=7):
    """Contour levels spaced logarithmically on each side of zero, with the
    smallest magnitude set by the positive side (the interesting one)."""
    z = z[np.isfinite(z)]
    neg, pos = z[z < 0], z[z > 0]
    lv = []
    small = pos.max() / 30.0 if pos.size else (abs(neg.max()) if neg.size else 1.0)
    if neg.size:
        lo = abs(neg.min())
        lv += list(-np.geomspace(lo, min(small, 1e-3 * lo), n_neg))
    if pos.size:
        lv += list(np.geomspace(small, pos.max(), n_pos))
    if neg.size and pos.size:
        lv.append(0.0)
    return np.unique(np.array(lv))


def _map_panel(ax, fig, tab, meta, title, zero_label=r"$\omega^d_r=0$"):
    from matplotlib.colors import BoundaryNorm
    nphi, nH = meta["map_n_phi"], meta["map_n_H"]
    P = tab["phi"].reshape(nphi, nH)
    Hh = tab["H"].reshape(nphi, nH)
    Z = np.real(tab["omega"]).reshape(nphi, nH)
    lv = _signed_levels(Z)
    if lv.size >= 2:
        import matplotlib.pyplot as plt
        cmap = plt.get_cmap("RdBu_r")
        norm = BoundaryNorm(lv, cmap.N, extend="both")
        cs = ax.contourf(Hh, P, Z, levels=lv, cmap=cmap, norm=norm, extend="both")
        cb = fig.colorbar(cs, ax=ax, ticks=lv, format="%.1e")
        cb.ax.tick_params(labelsize=7)
        cb.set_label(r"$\omega^d_r$")
    if Z.min() < 0 < Z.max():
        ax.contour(Hh, P, Z, levels=[0.0], colors="k", linewidths=2.2)
        ax.plot([], [], "k-", lw=2.2, label=zero_label)
    ax.set_xscale("log")
    ax.set_xlim(Hh.min(), Hh.max())
    ax.set_ylim(P.min(), P.max())
    ax.set_xlabel(r"$H$")
    ax.set_ylabel(r"$\phi^0$")
    ax.set_title(title, fontsize=10)


def _plot_fig1(d, fig):
    ax1, ax2 = fig.subplots(1, 2)
    fig.set_size_inches(13, 5)
    m = d.meta
    _map_panel(ax1, fig, d.tables["map"], m, rf"(a) $\omega^d_r$ in the $(H,\phi^0)$-plane, $e={m['e']}$")
    cw = d.tables["critical_width"]
    sel = cw["H_c"] <= d.tables["map"]["H"].max()
    ax1.plot(cw["H_c"][sel], cw["phi"][sel], "y--", lw=1.2, label=r"closed form $H_c(\phi^0)$")
    ax1.axhline(m["phi_onset"], color="g", ls=":", lw=1.2, label=rf"$\phi^0_{{onset}}={m['phi_onset']:.4f}$")
    ax1.text(40, 0.65, "unstable\n" + r"$\omega^d_r>0$", ha="center", fontsize=10)
    ax1.text(2.0, 0.2, "stable\n" + r"$\omega^d_r<0$", ha="center", fontsize=10)
    ax1.legend(loc="lower right", fontsize=8)
    g = d.tables["growth_vs_H"]
    w = np.real(g["omega"])
    beta = g["beta"]
    for b in np.unique(beta):
        sel = beta == b
        lab = rf"$\beta={b}$" if b > 0 else r"$\omega_\infty$"
        ax2.plot(g["H"][sel], w[sel], ".", ms=2.5, label=lab)
    ax2.plot(g["H"], w, "-", color="0.6", lw=0.5, zorder=0)
    ax2.axhline(0, color="gray", lw=0.8)
    ax2.axvline(m["H_c_closed_form"], color="r", ls="--", lw=1,
                label=rf"$H_c={m['H_c_closed_form']:.4f}$")
    for k in d.tables["kinks"]["H"]:
        ax2.axvline(k, color="gray", ls=":", lw=0.8)
    ax2.set_xscale("log")
    pos = w[w > 0]
    if pos.size:
        ax2.set_ylim(-3 * pos.max(), 1.6 * pos.max())
    ax2.set_xlabel(r"$H$")
    ax2.set_ylabel(r"$\omega^d_r$")
    ax2.set_title(rf"(b) $\phi^0={m['phi_b']}$, $e={m['e']}$ (dotted: mode crossings)", fontsize=10)
    ax2.legend(fontsize=8, ncol=2, loc="lower right")


def _plot_solutions(d, fig):
    axes = fig.subplots(3, 2)
    fig.set_size_inches(11, 11)
    for r, tag in enumerate(("H20", "H40", "H50")):
        t = d.tables[tag]
        y = t["y"]
        b = d.meta[f"{tag}_beta"]
        axl, axr = axes[r]
        for fld, col, lab in (("phi", "C0", r"\hat\phi"), ("T", "C3", r"\hat T")):
            axl.plot(y, np.real(t[f"{fld}_wall"]), "-", color=col, label=rf"${lab}$ wall-bounded")
            axl.plot(y[::8], np.real(t[f"{fld}_analytic"])[::8], "o", mfc="none", color=col, ms=4,
                     label=rf"${lab}$ analytic")
        for fld, col, lab in (("u", "C2", r"\hat u"), ("v", "C1", r"\hat v")):
            axr.plot(y, np.real(t[f"{fld}_wall"]), "-", color=col, label=rf"${lab}$ wall-bounded")
            axr.plot(y[::8], np.real(t[f"{fld}_analytic"])[::8], "o", mfc="none", color=col, ms=4,
                     label=rf"${lab}$ analytic")
        for ax in (axl, axr):
            ax.axhline(0, color="gray", lw=0.6)
            ax.set_xlabel(r"$y$")
            ax.legend(fontsize=7)
        axl.set_ylabel(rf"$H={tag[1:]}$, $\beta={b}$")
        axl.set_title(r"density and temperature", fontsize=9)
        axr.set_title(r"velocity", fontsize=9)
    fig.suptitle(rf"Dominant eigenfunctions, $\phi^0={d.meta['phi']}$, $e={d.meta['e']}$ "
                 rf"(normalised $\hat\phi(-1/2)=1$; wall-bounded N={d.meta['N']})", fontsize=10)


def _plot_kinetic(d, fig):
    ax = fig.subplots()
    fig.set_size_inches(7.5, 5.5)
    m = d.meta
    _map_panel(ax, fig, d.tables["map"], m,
               rf"Kinetic (dilute) GDL limit, $e={m['e']}$: $\omega^d_r$ and neutral curve")
    nc = d.tables["neutral_curve"]
    ax.plot(nc["H"], nc["phi"], "wo", mec="k", ms=4, label=r"neutral points ($\omega^d_r=0$)")
    b1 = d.tables["beta1_critical_width"]
    ax.plot(b1["H_c"], b1["phi"], "m--", lw=1.2, label=r"$\beta=1$: $a_0=0$ ($\beta=1$ unstable for $H<H_c$)")
    ax.axhline(m["phi_short_wave_threshold"], color="k", ls=":", lw=1,
               label=rf"$a_{{06}}=0$: $\phi^0={m['phi_short_wave_threshold']:.4f}$")
    ax.text(30, 0.6, "unstable (short waves,\n" + r"$\omega^d=\omega_\infty>0$)", ha="center", fontsize=9)
    ax.text(30, 0.15, "stable", ha="center", fontsize=10)
    ax.legend(fontsize=7, loc="lower left")


def _plot_asymptotic(d, fig):
    axes = fig.subplots(2, 2).ravel()
    fig.set_size_inches(11, 8)
    L, A = d.tables["L1"], d.tables["asymptotic"]
    panels = ((r"$\omega^{(1)}$", "omega1", np.real), (r"$\omega^{(2)}$", "omega2", np.real),
              (r"$\omega^{(3,4)}_r$", "omega3", np.real), (r"$\omega^{(3,4)}_i$", "omega3", np.imag))
    for ax, (lab, key, part) in zip(axes, panels):
        ax.plot(A["H"], part(A[key]), "-", color="C0", label="asymptotic, eqs. (omega1)-(omega_23)")
        ax.plot(L["H"], part(L[key]), "o", mfc="none", color="C3", label=r"$L_1$ eigenvalues")
        if part is np.imag:
            ax.plot(A["H"], np.imag(A["omega4"]), "-", color="C0")
            ax.plot(L["H"], np.imag(L["omega4"]), "o", mfc="none", color="C3")
        ax.set_xscale("log")
        ax.set_xlabel(r"$H$")
        ax.set_ylabel(lab)
        ax.legend(fontsize=8)
    fig.suptitle(rf"$\phi^0={d.meta['phi']}$, $e={d.meta['e']}$, $\beta={d.meta['beta']}$", fontsize=10)


def _plot_curve_set(ax, d, prefix, xkey, ykey, labfmt):
    keys = [k for k in d.tables if k.startswith(prefix)]
    for i, k in enumerate(keys):
        t = d.tables[k]
        x, y = t[xkey], t[ykey]
        ax.plot(x, y, "-", color=f"C{i}", lw=1.5, label=labfmt(k[len(prefix):]))
    return keys


def _plot_effect_restitution(d, fig):
    ax1, ax2 = fig.subplots(1, 2)
    fig.set_size_inches(12, 5)
    keys = _plot_curve_set(ax1, d, "neutral_e", "H", "phi", lambda s: rf"$e={s}$")
    ax1.set_xscale("log")
    ax1.set_xlabel(r"$H$")
    ax1.set_ylabel(r"$\phi^0$")
    ax1.set_title(r"(a) neutral curves; unstable inside (right of) each curve", fontsize=10)
    ax1.legend(fontsize=8)
    t = d.tables["phi_onset"]
    ax2.plot(t["e"], t["paper_cubic"], "-", label="paper cubic (eqn:rel_onsetphi_e)")
    ax2.plot(t["e"], t["phi_onset"], "o", mfc="none", ms=4, label=r"$\partial C_f/\partial\phi^0=0$ (eq. cond)")
    es = [float(k[len("neutral_e"):]) for k in keys]
    ax2.plot(es, [d.meta[f"e{e}_phi_c_H1e+04"] for e in es], "k^", ms=5,
             label=r"lower branch $\phi^0_c(H=10^4)$ of the neutral curves")
    ax2.set_xlabel(r"$e$")
    ax2.set_ylabel(r"$\phi^0_{onset}$")
    ax2.set_title(r"(b) unstable for $\phi^0>\phi^0_{onset}$", fontsize=10)
    ax2.legend(fontsize=8)


def _plot_effect_restitution1(d, fig):
    ax1, ax2 = fig.subplots(1, 2)
    fig.set_size_inches(12, 5)
    keys = [k for k in d.tables if k.startswith("neutral_H")]
    for i, k in enumerate(keys):
        t = d.tables[k]
        ax1.plot(t["e"], t["phi"], ".", ms=3, color=f"C{i}", label=rf"$H={k[len('neutral_H'):]}$")
    ax1.set_xlabel(r"$e$")
    ax1.set_ylabel(r"$\phi^0$")
    ax1.set_title(r"(a) neutral curves; unstable inside (left), stable right", fontsize=10)
    ax1.legend(fontsize=8)
    t, t5 = d.tables["H_onset"], d.tables["H_onset_paper_e"]
    m = d.meta
    ax2.plot(t["e"], t["H_onset"], "o", mfc="none", ms=4, label=r"$H_{onset}(e)$ (this work)")
    ax2.plot(t5["e"], t5["H_onset"], "ks", ms=5, label="the paper's five $e$ (fit data)")
    el = np.linspace(t["e"].min(), t["e"].max(), 300)
    ax2.plot(el, _power_law(el, m["paper_alpha"], m["paper_gamma"], m["paper_delta"]), "-",
             label=rf"paper: ${m['paper_alpha']:g}e^{{{m['paper_gamma']:g}}}+{m['paper_delta']:g}$")
    ax2.plot(el, _power_law(el, m["refit_alpha"], m["refit_gamma"], m["refit_delta"]), "--",
             label=rf"refit (5 pts): ${m['refit_alpha']:.2f}e^{{{m['refit_gamma']:.2f}}}+{m['refit_delta']:.2f}$")
    ax2.plot(el, _power_law(el, m["refit_dense_alpha"], m["refit_dense_gamma"], m["refit_dense_delta"]), ":",
             label=rf"refit (dense): ${m['refit_dense_alpha']:.2f}e^{{{m['refit_dense_gamma']:.2f}}}"
                   rf"+{m['refit_dense_delta']:.2f}$")
    ax2.set_xlabel(r"$e_{onset}$")
    ax2.set_ylabel(r"$H_{onset}$")
    ax2.set_title(r"(b) unstable for $H>H_{onset}(e)$; inset: $e_{onset}(H)$", fontsize=10)
    ax2.legend(fontsize=7, loc="center left", bbox_to_anchor=(0.0, 0.42))
    ins = ax2.inset_axes([0.09, 0.70, 0.36, 0.26])
    te = d.tables["e_onset"]
    ins.plot(te["H"], te["e_onset"], "o", mfc="none", ms=3)
    Hl = np.linspace(te["H"].min(), te["H"].max(), 200)
    for (a, g, dl), st in (((m["paper_alpha"], m["paper_gamma"], m["paper_delta"]), "-"),
                           ((m["refit_alpha"], m["refit_gamma"], m["refit_delta"]), "--")):
        ins.plot(Hl, np.clip((Hl - dl) / a, 0, None) ** (1 / g), st, lw=1)
    ins.set_xlabel(r"$H$", fontsize=7, labelpad=0)
    ins.set_ylabel(r"$e_{onset}$", fontsize=7)
    ins.tick_params(labelsize=6)


def _plot_fig2(d, fig):
    ax = fig.subplots()
    fig.set_size_inches(7, 5)
    _plot_curve_set(ax, d, "neutral_phi", "H", "e", lambda s: rf"$\phi^0={s}$")
    ax.set_xscale("log")
    ax.set_xlabel(r"$H$")
    ax.set_ylabel(r"$e$")
    extra = d.meta.get("stable_everywhere_phi", "")
    ttl = r"Neutral curves in the $(H,e)$-plane: stable left, unstable right"
    if extra:
        ttl += "\n" + rf"($\phi^0={extra}$: stable for every $H$ and $e$)"
    ax.set_title(ttl, fontsize=10)
    ax.legend(fontsize=8)


def _plot_cf(d, fig):
    ax1, ax2 = fig.subplots(1, 2)
    fig.set_size_inches(12, 5)
    styles = {"0.5": ":", "0.7": "-.", "0.9": "--", "0.95": "-"}
    for k, t in d.tables.items():
        es = k[1:]
        ls = styles.get(es, "-")
        po = d.meta[f"e{es}_phi_onset"]
        l, = ax1.plot(t["phi"], t["C_f"], ls, label=rf"$e={es}$")
        ax1.plot(po, d.meta[f"e{es}_C_f_min"], "o", color=l.get_color())
        ax2.plot(t["phi"], t["dC_f_dphi"], ls, color=l.get_color(), label=rf"$e={es}$")
        ax2.plot(po, 0.0, "o", color=l.get_color())
    ax1.set_xlabel(r"$\phi^0$")
    ax1.set_ylabel(r"$C_f$")
    ax1.set_title(r"(a) dynamic friction coefficient (dots: $\phi^0_{onset}$)", fontsize=10)
    ax2.axhline(0, color="gray", lw=0.8)
    ax2.set_xlabel(r"$\phi^0$")
    ax2.set_ylabel(r"$\partial C_f/\partial\phi^0$")
    ax2.set_title(r"(b) slope; instability needs $\partial C_f/\partial\phi^0>0$", fontsize=10)
    for ax in (ax1, ax2):
        ax.legend(fontsize=8)


def _plot_onset_phi(d, fig):
    ax = fig.subplots()
    fig.set_size_inches(7, 5)
    t, m = d.tables["phi_onset"], d.meta
    ax.plot(t["e"], t["phi_onset"], "o", mfc="none", ms=4, label=r"criterion eq. cond ($\partial C_f/\partial\phi^0=0$)")
    ax.plot(t["e"], t["paper_cubic"], "-", label=r"paper cubic, $\alpha=(%.4f, %.4f, %.4f, %.4f)$" % PAPER_CUBIC)
    ax.plot(t["e"], t["refit_cubic"], "--",
            label=r"refit (%s), $\alpha=(%.4f, %.4f, %.4f, %.4f)$" % (
                m["refit_range"], m["refit_alpha1"], m["refit_alpha2"], m["refit_alpha3"], m["refit_alpha4"]))
    ax.set_xlabel(r"$e$")
    ax.set_ylabel(r"$\phi^0_{onset}$")
    ax.set_title(r"Onset density; unstable for $\phi^0>\phi^0_{onset}$", fontsize=10)
    ax.legend(fontsize=7)


def _plot_collisional(d, fig):
    ax = fig.subplots()
    fig.set_size_inches(7.5, 5.5)
    m = d.meta
    _map_panel(ax, fig, d.tables["map"], m,
               rf"Collisional GDL limit, $e={m['e']}$: $\omega^d_r$ (stable at high density)")
    nc = d.tables["neutral_curve"]
    if nc["H"].size:
        ax.plot(nc["H"], nc["phi"], "wo", mec="k", ms=3.5, label=r"neutral points (eigenvalue path)")
        ax.text(300, max(0.02, 0.5 * m["neutral_phi_max"]), "unstable\n(oscillatory)", ha="center", fontsize=8)
    ax.text(30, 0.55, "stable", ha="center", fontsize=11)
    ax.legend(fontsize=7, loc="upper left")


_PLOTTERS = {
    "fig1:contours_ep5": _plot_fig1,
    "fig:solutions": _plot_solutions,
    "fig_contour_kinetic": _plot_kinetic,
    "fig:asymptotic_analysis": _plot_asymptotic,
    "fig:effect_restitution": _plot_effect_restitution,
    "fig:effect_restitution1": _plot_effect_restitution1,
    "fig2:effect_restitution": _plot_fig2,
    "fig:cf": _plot_cf,
    "fig:onset_phi_global": _plot_onset_phi,
    "collisional_phase_diagram": _plot_collisional,
}


def plot_figure(data: FigureData, path) -> None:
    """Draw ``data`` with matplotlib (Agg backend) and write a PNG to ``path``
    atomically (``scenes.outputs.save_figure``)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .outputs import save_figure
    if data.name not in _PLOTTERS:
        raise ValueError(f"unknown figure {data.name!r}; known: {list(FIGURE_NAMES)}")
    fig = plt.figure()
    try:
        _PLOTTERS[data.name](data, fig)
        fig.tight_layout()
    except BaseException:
        plt.close(fig)
        raise
    save_figure(fig, Path(path))


def write_figure_data(data: FigureData, directory) -> list:
    """Write every table as ``<name>_<table>.csv`` and the meta as JSON in
    ``directory`` (``:`` in the name replaced by ``_``); returns the paths."""
    from .outputs import write_csv, write_json
    stem = data.name.replace(":", "_")
    d = Path(directory)
    out = [write_csv(d / f"{stem}_{t}.csv", cols) for t, cols in data.tables.items()]
    out.append(write_json(d / f"{stem}_meta.json", data.meta))
    return out
