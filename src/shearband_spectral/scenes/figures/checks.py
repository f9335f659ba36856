"""Both paths: every figure built on ω^d (maps, growth-rate sweeps, neutral
curves) re-checks a coarse subset of its points with the wall-bounded operator
(``dominant(USF(...), method="ultraspherical")``, an independent
discretization of eq. matevp):

* map / sweep points: relative difference |ω_map − ω_wall| / max(|ω_map|, 1e-6 a30);
* neutral-curve points: |ω_wall| / a30 (a30 = the spectrum's natural rate,
  ``solvers.solve.rate_scale``) — the growth rate must vanish on the curve.

The worst of these is ``meta["wall_bounded_check"]`` (``_finish_checks``)."""
from __future__ import annotations

import warnings

import numpy as np

from ...analysis.dominant import dominant
from ...physics.base_state import USF
from ...solvers.solve import CrossCheckWarning, rate_scale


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


def _finish_checks(meta, map_worst=np.nan, neutral_worst=np.nan, beta_ok=True, n_warn=0, n_points=0):
    vals = [v for v in (map_worst, neutral_worst) if np.isfinite(v)]
    meta["wall_bounded_check"] = float(max(vals)) if vals else float("nan")
    meta["wall_bounded_map_check"] = float(map_worst)
    meta["wall_bounded_neutral_residual"] = float(neutral_worst)
    meta["wall_bounded_beta_agree"] = bool(beta_ok)
    meta["wall_bounded_points"] = int(n_points)
    meta["wall_bounded_crosscheck_warnings"] = int(n_warn)


def _curve_checks(curves, model, effects, n_each):
    pts = []
    for c in curves:
        pts += _curve_points(c, n_each)
    tab, worst, nw = _wall_neutral_check(pts, model, effects)
    return tab, worst, nw, len(pts)
