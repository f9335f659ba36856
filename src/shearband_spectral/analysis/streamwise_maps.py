"""Maps and neutral curves with a streamwise-wavenumber axis, and the map of
which instability comes first.

* ``growth_row`` / ``streamwise_growth_map``: the leading resolved growth rate
  on a (k_x, H) or (k_x, φ) grid — each row one continuation in k_x
  (``streamwise.track``), each k_x on the grid it needs (``point_N``);
* ``streamwise_neutral_curve``: for each k_x the width H (or φ) where the
  leading growth rate changes sign, bracketed on a grid and polished by Brent's
  method on the followed eigenvalue;
* ``winner_map``: ``streamwise_dominant`` at every point of a (φ, e, H) plane —
  banding, stationary, travelling or stable, with the winning k_x.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from .._validation import real_array, shown
from ..physics.base_state import USF
from ..physics.closures import as_closure
from ..solvers.solve import critical_layer_N, minimum_N
from .streamwise import KINDS, streamwise_dominant, track
from .streamwise_base import banding, check_base, grid_floor, is_couette

AXES = ("phi", "e", "H", "kx")
UNITS = {"phi": "1", "e": "1", "H": "particle diameters", "kx": "1/h (h: channel width)"}
LONG = {"phi": "mean solid fraction", "e": "restitution coefficient", "H": "channel width",
        "kx": "streamwise wavenumber"}


def _values(name, v):
    arr = np.atleast_1d(real_array(name, v)).astype(float)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a number or a 1-D list of numbers, got {shown(v)!r}")
    return arr


def _base_N(state, band=None) -> int:
    """The least grid of a row: the banding β's (USF; ``band`` its
    ``dominant`` result, computed when not given), or the Couette state's
    degree + 2 (``streamwise_base.grid_floor``: no k_x = 0 solve needed); at
    least 48."""
    if is_couette(state):
        return max(grid_floor(state), 48)
    b = banding(state) if band is None else band
    return max(minimum_N(b.beta or (b.beta_range[0] if b.beta_range else 1)), 48)


def row_N(state, kx_max: float) -> int:
    """Grid for k_x up to ``kx_max``: the banding β at k_x = 0 (the Couette
    state's degree + 2) and twice the critical layer at ``kx_max``; even."""
    n = max(_base_N(state), 2 * critical_layer_N(state, kx_max))
    return int(n + n % 2)


def point_N(state, kx_values, band=None) -> np.ndarray:
    """The grid each k_x of a row gets when none is given: ``row_N`` at that
    k_x, rounded up to a multiple of 16 (a few assembled families per row).
    The critical layer thickens like k_x^{-1/3}, so the small-k_x half of a
    log-spaced row needs a far smaller grid than its largest k_x; the dense
    solve at every point costs N³, and one grid for the whole row spent most
    of a wide channel's time on points that did not need it.  ``band``: the
    state's ``dominant`` result, when the caller has it."""
    base = _base_N(state, band)
    kx = np.asarray(kx_values, dtype=float)
    n = np.maximum(base, [2 * critical_layer_N(state, k) for k in kx])
    return (16 * np.ceil(n / 16)).astype(int)


def growth_row(state, kx_values, N: int | None = None, method: str = "ultraspherical"):
    """(growth, frequency, resolved, N) of the leading mode along a k_x row
    (``N`` per point: the given grid, or ``point_N``); k_x = 0 entries are the
    banding result: for the USF exact (L1 over β, N = 0), about a Couette
    state the checked least stable mode (``streamwise_base.banding``, its
    solve's N, resolved when its checks pass).  Every k_x > 0 gets the whole
    spectrum on its screen grid and its leader checked at N and N_check
    (``streamwise_sweep.track``, which says what that guarantees)."""
    check_base(state, "growth_row")
    kx = np.asarray(kx_values, dtype=float)
    if np.any(kx < 0):
        raise ValueError(f"kx values must be >= 0, got {kx[kx < 0][0]!r}")
    if N is not None and int(N) < grid_floor(state):
        raise ValueError(f"N={N} is below the Couette state's degree + 2 ({grid_floor(state)}): its profiles would "
                         f"be truncated; use N >= {grid_floor(state)}")
    zero = kx == 0
    couette = is_couette(state)
    # the k_x = 0 result once per row, where it is needed: the entries at k_x = 0, or the USF's β for the grids
    band = banding(state, method) if np.any(zero) or (N is None and not couette) else None
    grid = point_N(state, kx, band) if N is None else np.full(kx.size, int(N))
    grid[zero] = int(band.N) if couette else 0
    w = np.full(kx.size, np.nan + 0j)
    ok = np.zeros(kx.size, dtype=bool)
    if np.any(zero):
        w[zero], ok[zero] = band.omega, (band.ok if couette else True)
    for n in np.unique(grid[~zero]):
        idx = np.nonzero((grid == n) & ~zero)[0]          # a Couette state's k_x = 0 entry has a grid too
        idx = idx[np.argsort(kx[idx])]
        ww, rr = track(state, kx[idx], int(n), method, band=band)
        w[idx], ok[idx] = ww, rr
    return w.real, w.imag, ok, grid


@dataclass
class StreamwiseMap:
    """Leading growth rate on a grid with a k_x axis (``axes`` = (row axis,
    column axis)); NaN growth where the leading mode was not resolved."""

    axes: tuple
    coords: dict
    fixed: dict
    growth: np.ndarray
    frequency: np.ndarray
    resolved: np.ndarray
    N: np.ndarray
    method: str
    model: str = "gdl-disks (d=2)"         # the closure's label
    walls: str = "idealized"               # the walls' label (about Couette states between Johnson-Jackson walls)
    notes: list = field(default_factory=list)      # rows without a (converged) steady state

    def to_xarray(self):
        import xarray as xr
        a, b = self.axes
        dims = (a, b)
        ds = xr.Dataset(
            {"growth_rate": (dims, np.where(self.resolved, self.growth, np.nan),
                             {"long_name": "leading growth rate Re ω", "units": "U_w/h"}),
             "frequency": (dims, np.where(self.resolved, self.frequency, np.nan),
                           {"long_name": "leading frequency Im ω", "units": "U_w/h"}),
             "resolved": (dims, self.resolved.astype(np.int8),
                          {"long_name": "passed the resolution check (N vs N_check)"}),
             "N": (dims, np.asarray(self.N, dtype=np.int32),
                   {"long_name": "Chebyshev degree of the solve (0: exact k_x = 0 result)"})},
            coords={k: (k, np.asarray(v), {"long_name": LONG[k], "units": UNITS[k]})
                    for k, v in self.coords.items()})
        ds.attrs.update({f"fixed_{k}": v for k, v in self.fixed.items()})
        ds.attrs.update(method=self.method, closure=self.model, walls=self.walls, notes="; ".join(self.notes))
        return ds


def streamwise_growth_map(kx, other: str, values, fixed: dict, model=None, effects=None,
                          thermal_wall: str = "neumann", N=None,
                          method: str = "ultraspherical", walls=None, base_N: int = 48) -> StreamwiseMap:
    """Leading growth on the (k_x, ``other``) grid, ``other`` ∈ {"H", "phi", "e"};
    ``fixed`` holds the two remaining parameters.  ``walls``: Johnson–Jackson
    walls (or a pair): each row is about the resolved steady Couette state
    of its point, continued from the previous row's; a row without a steady
    state, or whose state is not converged, is NaN and unresolved, and
    ``notes`` say why.  ``base_N``: the degree the Couette states start at
    (raised until they are converged, ``wall_stability.resolved_couette``);
    a given ``N`` must be at least a state's degree + 2."""
    if other not in ("phi", "e", "H"):
        raise ValueError(f"other must be one of 'phi', 'e', 'H', got {other!r}")
    kx = _values("kx", kx)
    values = _values(other, values)
    rows, notes, prev = [], [], None
    for v in values:
        p = {**fixed, other: float(v)}
        if walls is None or walls.idealized:
            state = USF(p["phi"], p["e"], p["H"], model, effects, walls.thermal if walls is not None else thermal_wall)
        else:
            state, why = _couette_row(p, walls, model, effects, prev, base_N)
            if why:
                notes.append(f"{other}={float(v):g}: {why}")
                rows.append((np.full(kx.size, np.nan), np.full(kx.size, np.nan), np.zeros(kx.size, bool),
                             np.zeros(kx.size, int)))
                continue
            prev = state
        rows.append(growth_row(state, kx, N, method))
    g = np.array([r[0] for r in rows])
    f = np.array([r[1] for r in rows])
    ok = np.array([r[2] for r in rows])
    return StreamwiseMap((other, "kx"), {other: values, "kx": kx}, dict(fixed), g, f, ok,
                         np.array([r[3] for r in rows]), method, as_closure(model).label,
                         "idealized" if walls is None else walls.label(), notes)


def _couette_row(p, walls, model, effects, prev, base_N):
    """(the resolved Couette state of a map row, why there is none)."""
    from .couette import CouetteError
    from .wall_stability import resolved_couette, unresolved_reason
    try:
        state = resolved_couette(p["phi"], p["e"], p["H"], walls, model, effects, N=base_N, start=prev)
    except CouetteError as exc:
        return None, f"no steady state ({str(exc).split(';')[0]})"
    why = unresolved_reason(state)
    return (None, why) if why else (state, "")


def streamwise_neutral_curve(kx, fixed: dict, H_range=(2.0, 400.0), n_H: int = 24, model=None, effects=None,
                             thermal_wall: str = "neumann",
                             method: str = "ultraspherical", N: int | None = None) -> dict:
    """For each k_x > 0: the widths H in ``H_range`` where the leading growth
    rate at that k_x changes sign (bracketed on a log grid of ``n_H`` widths,
    polished by Brent's method).  Returns {"kx": [...], "H": [[roots], ...]}."""
    kx = _values("kx", kx)
    if np.any(kx <= 0):
        raise ValueError("kx values must be > 0 for a streamwise neutral curve (k_x = 0: analysis.neutral)")
    lo, hi = (float(x) for x in H_range)
    if not 0 < lo < hi:
        raise ValueError(f"H_range must be (lo, hi) with 0 < lo < hi, got {H_range!r}")
    grid = np.geomspace(lo, hi, n_H)

    def growth(k, H):
        s = USF(fixed["phi"], fixed["e"], H, model, effects, thermal_wall)
        g, _, ok, _ = growth_row(s, [k], N, method)
        return g[0] if ok[0] else np.nan

    out = {"kx": kx.tolist(), "H": [], "fixed": dict(fixed)}
    for k in kx:
        g = np.array([growth(k, H) for H in grid])
        roots = []
        for i in range(n_H - 1):
            if np.isfinite(g[i]) and np.isfinite(g[i + 1]) and g[i] * g[i + 1] < 0:
                roots.append(float(brentq(lambda H: growth(k, H), grid[i], grid[i + 1], xtol=1e-10, rtol=1e-12)))
        out["H"].append(roots)
    return out


@dataclass
class WinnerMap:
    """``streamwise_dominant`` over a plane of (φ, e, H)."""

    axes: tuple
    coords: dict
    fixed: dict
    kind: np.ndarray
    growth: np.ndarray
    frequency: np.ndarray
    kx: np.ndarray
    banding_growth: np.ndarray
    checked: np.ndarray
    notes: list = field(default_factory=list)

    def to_xarray(self):
        import xarray as xr
        dims = self.axes
        code = np.vectorize(lambda k: KINDS.index(k) if k in KINDS else -1)(self.kind)
        ds = xr.Dataset(
            {"kind": (dims, code.astype(np.int8), {"long_name": "first instability: " + ", ".join(
                f"{i} = {k}" for i, k in enumerate(KINDS))}),
             "growth_rate": (dims, self.growth, {"long_name": "sup over k_x of Re ω", "units": "U_w/h"}),
             "frequency": (dims, self.frequency, {"long_name": "Im ω at the supremum", "units": "U_w/h"}),
             "kx": (dims, self.kx, {"long_name": "k_x of the supremum", "units": UNITS["kx"]}),
             "banding_growth_rate": (dims, self.banding_growth, {"long_name": "k_x = 0 growth rate (L1 over β)"}),
             "crosscheck_ok": (dims, self.checked.astype(np.int8), {"long_name": "reported mode cross-checked"})},
            coords={k: (k, np.asarray(v), {"long_name": LONG[k], "units": UNITS[k]})
                    for k, v in self.coords.items()})
        ds.attrs.update({f"fixed_{k}": v for k, v in self.fixed.items()})
        return ds


def winner_point(state, **kw) -> dict:
    """One point of a winner map (JSON-able)."""
    r = streamwise_dominant(state, **kw)
    return {"kind": r.kind, "re": float(r.omega.real), "im": float(r.omega.imag), "kx": float(r.kx),
            "banding": float(r.banding.omega.real), "N": int(r.N),
            "crosscheck_ok": bool(r.spectrum.crosscheck_ok) if r.spectrum is not None else False,
            "notes": list(r.notes)}


def winner_map(axes: dict, fixed: dict, model=None, effects=None, thermal_wall: str = "neumann", **kw) -> WinnerMap:
    """``axes``: two of {"phi", "e", "H"} → values; ``fixed``: the third."""
    names = tuple(axes)
    if len(names) != 2 or not set(names) <= {"phi", "e", "H"}:
        raise ValueError(f"axes must name two of 'phi', 'e', 'H', got {names!r}")
    a, b = (_values(n, axes[n]) for n in names)
    shape = (a.size, b.size)
    kind = np.empty(shape, dtype=object)
    g, f, k, band = (np.full(shape, np.nan) for _ in range(4))
    chk = np.zeros(shape, dtype=bool)
    for i, va in enumerate(a):
        for j, vb in enumerate(b):
            p = {**fixed, names[0]: float(va), names[1]: float(vb)}
            r = winner_point(USF(p["phi"], p["e"], p["H"], model, effects, thermal_wall), **kw)
            kind[i, j], g[i, j], f[i, j], k[i, j], band[i, j], chk[i, j] = (
                r["kind"], r["re"], r["im"], r["kx"], r["banding"], r["crosscheck_ok"])
    return WinnerMap(names, {names[0]: a, names[1]: b}, dict(fixed), kind, g, f, k, band, chk)
