"""Neutral stability curves ω^d_r = 0 in the (H, φ), (H, e) and (e, φ) planes.

Each curve is traced along a parameter (φ, e or φ) and, at every parameter
value, the neutral value of the other variable is *bracketed* on a grid
(sign change of a continuous function) and *polished* with Brent's method —
never read off contour pixels.  Two smooth functions are available:

* ``method="closed-form"``: the stationary root a0 = 0 (``critical``), i.e.
  H = H_c(φ, e), or H_c(φ, e) − H = 0 solved for e;
* ``method="eigenvalue"``: ω^d_r itself (max over β of the least stable L1
  eigenvalue; continuous in every variable, kinks at mode crossings do not
  hurt a bracketing root finder).

``crosscheck`` reruns the other method at a subset of points and records the
worst relative disagreement; ``unstable_above`` tells, per point, whether the
USF is unstable when the root variable exceeds the root (read from the sign
of ω^d_r just beyond it).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..physics.base_state import USF
from ..physics.closures import as_closure
from .critical import critical_width
from .dominant import dominant_analytic, dominant_over_widths

PLANES = {  # plane: (parameter traced, root variable, fixed variable)
    "H-phi": ("phi", "H", "e"),
    "H-e": ("e", "H", "phi"),
    "e-phi": ("phi", "e", "H"),
}
DEFAULT_RANGE = {"phi": (0.02, 0.815), "e": (0.0, 0.995), "H": (1.0, 1e4)}


@dataclass
class NeutralCurve:
    plane: str
    fixed: dict
    parameter: str              # traced variable
    variable: str               # root variable
    param: np.ndarray           # one entry per point
    value: np.ndarray           # neutral value of ``variable`` at ``param``
    unstable_above: np.ndarray  # bool per point
    method: str
    crosscheck: float = np.nan  # worst relative difference to the other method
    checked_points: int = 0
    extra: dict = field(default_factory=dict)

    def as_columns(self) -> dict:
        """The curve as table columns, the fixed variable repeated on every row
        (a CSV of the curve names all three of φ, e, H)."""
        n = np.asarray(self.param).size
        return {self.parameter: self.param, self.variable: self.value,
                **{k: np.full(n, float(v)) for k, v in self.fixed.items()},
                "unstable_above": self.unstable_above.astype(int)}

    @property
    def note(self) -> str:
        """Why the curve has fewer points than the ``num`` parameter values
        traced, and where the cross-check found no matching root (empty when
        every value gave one point and every check matched)."""
        empty = self.extra.get("no_root", [])
        unmatched = self.extra.get("crosscheck_unmatched", [])
        other = (f"at {self.parameter} = {', '.join(f'{v:.4g}' for v in unmatched[:6])} the other method has no "
                 f"root near this curve's (another mode grows on both sides of it): the cross-check fails"
                 if unmatched else "")
        if not empty:
            return other
        lo, hi = self.extra.get("var_range", (np.nan, np.nan))
        return (other + "; " if other else "") + (f"{len(empty)} of {self.extra.get('num', len(empty))} {self.parameter} values have no neutral "
                f"{self.variable} in [{lo:g}, {hi:g}] (the flow is stable, or unstable, over the whole range "
                f"there): {self.parameter} = {', '.join(f'{v:.4g}' for v in empty[:6])}"
                + (" ..." if len(empty) > 6 else ""))

    def to_xarray(self, crosscheck_tol: float = 1e-8):
        """An ``xarray.Dataset`` of the curve along a dimension ``point``: the
        traced parameter (e.g. ``phi``) as a coordinate, the neutral value of
        the root variable (e.g. ``H``) and ``unstable_above`` as variables, the
        fixed parameter as a scalar coordinate.  Attributes record the plane,
        the root method and its check: ``crosscheck`` (worst relative
        difference to the other method at ``checked_points`` points) and
        ``crosscheck_ok`` (1 when within ``crosscheck_tol``, or when there is
        no point to check)."""
        import xarray as xr
        from .maps import COORD_ATTRS
        coords = {self.parameter: ("point", np.asarray(self.param, float), dict(COORD_ATTRS[self.parameter])),
                  **{a: ((), float(v), dict(COORD_ATTRS[a])) for a, v in self.fixed.items()}}
        attrs_v = {**COORD_ATTRS[self.variable],
                   "long_name": f"neutral {COORD_ATTRS[self.variable]['long_name']} (omega^d_r = 0)"}
        data = {self.variable: ("point", np.asarray(self.value, float), attrs_v),
                "unstable_above": ("point", np.asarray(self.unstable_above).astype(np.int8),
                                   {"long_name": f"1 where the flow is unstable for {self.variable} above the "
                                                 "neutral value", "units": "1"})}
        checked = bool(self.checked_points) and np.isfinite(self.crosscheck)
        ok = (not checked and self.param.size == 0) or (checked and self.crosscheck <= crosscheck_tol)
        attrs = {"title": f"neutral curve omega^d_r = 0 in the ({self.variable}, {self.parameter}) plane",
                 "plane": self.plane, "parameter": self.parameter, "variable": self.variable,
                 "method": "analytic", "root_method": self.method,
                 "crosscheck": float(self.crosscheck), "checked_points": np.int32(self.checked_points),
                 "crosscheck_tol": float(crosscheck_tol), "crosscheck_ok": np.int8(ok), "missing": np.int32(0)}
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _growth(vals, model, effects):
    s = USF(vals["phi"], vals["e"], vals["H"], model, effects)
    return dominant_analytic(s)[0].real


def _closed_function(var, vals, model, effects):
    if var == "H":
        return None  # explicit: H = H_c
    # e-phi: H_c(φ, e) − H, with H_c = ∞ mapped to a large positive number; H_c broadcasts, so a whole
    # bracketing grid of e is one evaluation (a float for brentq's scalar e)
    def g(e):
        Hc = critical_width(vals["phi"], e, model, effects)
        out = np.where(np.isfinite(Hc), np.minimum(Hc, 1e300), 1e300) - vals["H"]
        return float(out) if np.ndim(out) == 0 else out
    return g


def _roots(fun, grid, xtol, grid_values=None):
    vals = np.array([fun(x) for x in grid]) if grid_values is None else grid_values
    out = []
    for i in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
        out.append(brentq(fun, grid[i], grid[i + 1], xtol=xtol, rtol=1e-15))
    return out


def neutral_curve(plane: str, fixed: dict, *, num: int = 120, param_range=None, var_range=None,
                  method: str = "closed-form", model=None, effects=None,
                  n_grid: int = 160, check_points: int = 8) -> NeutralCurve:
    """Trace ω^d_r = 0 in ``plane`` ("H-phi", "H-e" or "e-phi") with the third
    variable given in ``fixed`` (e.g. ``{"e": 0.6}``)."""
    if plane not in PLANES:
        raise ValueError(f"plane must be one of {list(PLANES)}, got {plane!r}")
    param, var, fix = PLANES[plane]
    if set(fixed) != {fix}:
        raise ValueError(f"plane {plane!r} needs fixed={{{fix!r}: value}}, got {fixed!r}")
    if method not in ("closed-form", "eigenvalue"):
        raise ValueError(f"method must be 'closed-form' or 'eigenvalue', got {method!r}")
    model = as_closure(model)
    p_lo, p_hi = param_range or DEFAULT_RANGE[param]
    v_lo, v_hi = var_range or DEFAULT_RANGE[var]
    params = np.linspace(p_lo, p_hi, num)
    grid = np.geomspace(v_lo, v_hi, n_grid) if var == "H" else np.linspace(v_lo, v_hi, n_grid)
    xtol = 1e-12 * (v_hi if var != "H" else 1.0)

    pts, vals_out, no_root = [], [], []
    for p in params:
        base = {fix: float(fixed[fix]), param: float(p)}
        if method == "closed-form" and var == "H":
            Hc = critical_width(base["phi"], base["e"], model, effects)
            roots = [Hc] if np.isfinite(Hc) and v_lo <= Hc <= v_hi and Hc > 0 else []
        elif method == "closed-form":
            g = _closed_function(var, base, model, effects)
            roots = _roots(g, grid, xtol, g(grid))
        else:
            f = lambda x, base=base: _growth({**base, var: x}, model, effects)
            gv = None
            if var == "H":  # one sample of ω^l(q) serves the whole grid of widths
                gv = dominant_over_widths(base["phi"], base["e"], grid, model, effects)[0].real
            roots = _roots(f, grid, xtol, gv)
        if not roots:
            no_root.append(float(p))
        for r in roots:
            pts.append(p)
            vals_out.append(r)
    param_arr, value_arr = np.array(pts), np.array(vals_out)
    above = np.array([_growth({fix: fixed[fix], param: p, var: v * (1 + 1e-6)}, model, effects) > 0
                      for p, v in zip(param_arr, value_arr)], dtype=bool)
    curve = NeutralCurve(plane, dict(fixed), param, var, param_arr, value_arr, above, method,
                         extra={"no_root": no_root, "num": int(num), "var_range": (float(v_lo), float(v_hi))})
    if check_points and param_arr.size:
        idx = np.unique(np.linspace(0, param_arr.size - 1, min(check_points, param_arr.size)).astype(int))
        worst, unmatched = 0.0, []
        for i in idx:
            # the other method at the same parameter: the growth rate must vanish at the root
            vals = {fix: fixed[fix], param: param_arr[i]}
            f = lambda x: _growth({**vals, var: x}, model, effects)
            v = value_arr[i]
            try:
                r = brentq(f, v * (1 - 1e-3), v * (1 + 1e-3), xtol=xtol, rtol=1e-15) if method == "closed-form" \
                    else _closed_root(var, vals, v, model, effects, xtol)
            except ValueError:
                # no sign change of the other method's function across the root: the β = 1 mode is
                # neutral there but another mode grows on both sides (or H_c has no root) — the two
                # curves disagree, which the cross-check must say, not crash on
                r = np.nan
                unmatched.append(float(param_arr[i]))
            worst = max(worst, abs(r - v) / abs(v)) if np.isfinite(r) else np.inf
        curve.crosscheck, curve.checked_points = worst, int(idx.size)
        if unmatched:
            curve.extra["crosscheck_unmatched"] = unmatched
    return curve


def _closed_root(var, vals, guess, model, effects, xtol):
    if var == "H":
        return float(critical_width(vals["phi"], vals["e"], model, effects))
    g = _closed_function(var, vals, model, effects)
    return brentq(g, guess * (1 - 1e-3), min(guess * (1 + 1e-3), 0.99999), xtol=xtol, rtol=1e-15)
