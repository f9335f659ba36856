"""Plots, tables and labelled data of the (two-parameter) planes: growth-rate
maps and neutral curves.

Growth-rate maps use ``GrowthNorm``: diverging, centred on 0, its positive
side linear up to the largest growth rate of the data, its negative side
logarithmic.  Decay rates span many decades while the unstable growth rates
are tiny (ω^d_r <= 3e-3 against -16 near close packing at e = 0.6): on a
symmetric linear scale the unstable region would be invisible.
"""
from __future__ import annotations

import numpy as np

from .outputs import save_figure, write_csv
from .plot_common import LABEL, SYMBOL, at as _at, netcdf as _netcdf, plt_ as _plt, status_columns as _status

# --------------------------------------------------------------------------- growth-rate maps

def _growth_norm_class():
    from matplotlib.colors import Normalize

    class GrowthNorm(Normalize):
        """0 -> 0.5; [0, vmax] linear onto [0.5, 1]; [vmin, 0] onto [0, 0.5]
        logarithmically in |x|/linthresh (log10(1 + |x|/linthresh))."""

        vcenter = 0.0

        def __init__(self, vmin, vmax, linthresh):
            super().__init__(vmin=vmin, vmax=vmax, clip=False)
            self.linthresh = float(linthresh)
            self._decades = np.log10(1.0 + abs(vmin) / self.linthresh)

        def __call__(self, value, clip=None):
            x = np.ma.asarray(value, dtype=float)
            d = np.ma.getdata(x)
            with np.errstate(invalid="ignore", divide="ignore"):
                y = np.where(d >= 0, 0.5 + 0.5 * d / self.vmax,
                             0.5 - 0.5 * np.log10(1.0 + np.abs(d) / self.linthresh) / self._decades)
            out = np.ma.array(y, mask=np.ma.getmaskarray(x))
            return out if np.ndim(value) else out[()]

        def inverse(self, value):
            y = np.asarray(value, dtype=float)
            return np.where(y >= 0.5, (y - 0.5) * 2 * self.vmax,
                            -self.linthresh * (10.0 ** ((0.5 - y) * 2 * self._decades) - 1.0))

        def autoscale_None(self, A):   # limits are set by the data in growth_norm, never rescaled
            pass

    return GrowthNorm


def growth_norm(g):
    """The colour norm of a growth-rate map: centred on 0, the positive range
    exactly the positive data (so ω^d_r ~ 1e-3 fills the red half), the
    negative range logarithmic down to the most stable point."""
    g = np.asarray(g, float)
    gmax, gmin = np.nanmax(g), np.nanmin(g)
    pos = gmax if gmax > 0 else None
    floor = 1e-6 * max(abs(gmin), abs(gmax), 1e-300)
    # decay rates of the size of the growth rates stay visibly blue (a tenth of
    # the largest growth rate is where the logarithmic part starts)
    lin = max(0.1 * pos if pos else 1e-3 * abs(gmin), floor)
    return _growth_norm_class()(vmin=min(gmin, -lin), vmax=pos if pos else 10 * lin, linthresh=lin)


def _edges(v, log):
    v = np.asarray(v, float)
    if v.size == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    m = np.sqrt(v[1:] * v[:-1]) if log else 0.5 * (v[1:] + v[:-1])
    first = v[0] ** 2 / m[0] if log else 2 * v[0] - m[0]
    last = v[-1] ** 2 / m[-1] if log else 2 * v[-1] - m[-1]
    return np.concatenate([[first], m, [last]])


def map_figure(res):
    plt = _plt()
    from matplotlib.lines import Line2D
    a0, a1 = res["axes"]
    x, y = np.array(res[a0]), np.array(res[a1])
    g = np.array(res["growth_rate"])
    log1 = a1 == "H" and y.min() > 0 and y.max() / y.min() > 20
    fig, ax = plt.subplots(figsize=(7, 5))
    norm = growth_norm(g)
    mesh = ax.pcolormesh(_edges(y, log1), _edges(x, False), g, norm=norm, cmap="RdBu_r", shading="flat")
    handles = []
    if np.nanmin(g) < 0 < np.nanmax(g):
        ax.contour(y, x, g, levels=[0.0], colors="k", linewidths=1.4)   # over the map's whole range
        handles.append(Line2D([], [], color="k", lw=1.4, label=r"neutral curve $\omega^d_r = 0$"))
    checks = [c for c in res.get("wall_bounded_checks", []) if not c["skipped"]]
    if checks:
        bad = [bool(c.get("problem")) for c in checks]
        ax.scatter([c[a1] for c in checks], [c[a0] for c in checks], s=28, zorder=4,
                   c=["tab:red" if b else "white" for b in bad], edgecolors="k", linewidths=0.8)
        worst = res.get("wall_bounded_worst")
        handles.append(Line2D([], [], ls="", marker="o", mfc="white", mec="k",
                              label=f"wall-bounded re-check (worst {worst:.0e})"
                              + (", FAILED in red" if any(bad) else "")))
    if log1:
        ax.set_xscale("log")
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label(r"dominant growth rate $\omega^d_r$")
    from matplotlib.ticker import FuncFormatter
    cb.set_ticks(_norm_ticks(norm))
    cb.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: "0" if v == 0 else f"{v:.2g}".replace("-", "\u2212")))
    cb.ax.minorticks_off()
    ax.set_xlabel(LABEL[a1])
    ax.set_ylabel(LABEL[a0])
    gmax = np.nanmax(g)
    state = (f"largest growth rate {gmax:.2e}" if gmax > 0 else "stable everywhere")
    ax.set_title(f"dominant growth rate at {_at(res['fixed'])}: {state}", fontsize=10)
    if handles:
        ax.legend(handles=handles, fontsize=7, loc="lower right")
    return fig


def _norm_ticks(norm):
    """0, a few linear ticks on the positive side, powers of ten on the negative side."""
    from matplotlib.ticker import MaxNLocator
    pos = [t for t in MaxNLocator(4).tick_values(0, norm.vmax) if 0 < t <= norm.vmax * (1 + 1e-9)]
    k_hi = int(np.floor(np.log10(abs(norm.vmin))))
    k_lo = int(np.ceil(np.log10(norm.linthresh)))
    step = max(1, (k_hi - k_lo + 1) // 5)
    neg = [-(10.0 ** k) for k in range(k_hi, k_lo - 1, -step)]
    ticks = [0.0] + pos + neg
    if all(abs(float(norm(norm.vmin)) - float(norm(t))) > 0.04 for t in ticks):
        ticks.append(norm.vmin)          # the most stable value, unless a tick is next to it
    return sorted(set(ticks))


def _map(stem, res, formats):
    files = []
    a0, a1 = res["axes"]
    x, y = np.array(res[a0]), np.array(res[a1])
    g = np.array(res["growth_rate"])
    if "csv" in formats:
        X, Y = np.meshgrid(x, y, indexing="ij")
        cols = {a0: X.ravel(), a1: Y.ravel(), "growth_rate": g.ravel(), "frequency": np.array(res["frequency"]).ravel(),
                "beta": np.array(res["beta"]).ravel(), "at_limit": np.array(res["at_limit"]).astype(int).ravel()}
        files.append(write_csv(f"{stem}.csv", {**cols, **_status(res, g.size),
                                               "wall_recheck_ok": np.full(g.size, bool(res["wall_recheck_ok"]))}))
        checks = res.get("wall_bounded_checks", [])
        if checks:
            files.append(write_csv(f"{stem}_wall_check.csv", {
                **{k: np.array([c[k] for c in checks]) for k in ("phi", "e", "H")},
                "omega_analytic": np.array([c["analytic"]["re"] + 1j * c["analytic"]["im"] for c in checks]),
                "omega_wall": np.array([c["wall"]["re"] + 1j * c["wall"]["im"] if "wall" in c else np.nan
                                        for c in checks]),
                "relative_difference": np.array([c.get("relative_difference", np.nan) for c in checks]),
                "skipped": np.array([bool(c["skipped"]) for c in checks]), **_status(checks),
                "within_tol": np.array([not c.get("problem") for c in checks])}))
    if "png" in formats:
        files.append(save_figure(map_figure(res), f"{stem}.png"))
    if "netcdf" in formats:
        files.append(_netcdf(f"{stem}.nc", map_dataset(res)))
    return files


def map_dataset(res):
    """The stored map as ``GrowthRateMap.to_xarray()``, plus the scene's
    wall-bounded re-check as attributes."""
    from ..analysis.maps import GrowthRateMap
    a0, a1 = res["axes"]
    m = GrowthRateMap((a0, a1), np.array(res[a0]), np.array(res[a1]), dict(res["fixed"]),
                      np.array(res["growth_rate"]) + 1j * np.array(res["frequency"]), np.array(res["beta"]),
                      np.array(res["at_limit"], bool))
    ds = m.to_xarray()
    n = sum(not c["skipped"] for c in res.get("wall_bounded_checks", []))
    worst = res.get("wall_bounded_worst")
    ds.attrs.update(wall_recheck_points=np.int32(n), wall_recheck_worst=float("nan" if worst is None else worst),
                    wall_recheck_tol=float(res.get("wall_bounded_tol") or float("nan")),
                    wall_recheck_ok=np.int8(bool(res["wall_recheck_ok"])), wall_recheck_problem=res.get("problem", ""))
    return ds


# --------------------------------------------------------------------------- neutral curves

def neutral_figure(res):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    c0 = res[0]
    for c in res:
        cols = c["columns"]
        p, v = np.array(cols[c["parameter"]]), np.array(cols[c["variable"]])
        o = np.argsort(p, kind="stable")
        fail = " — FAILED its check" if c.get("problem") else ""
        line, = ax.plot(v[o], p[o], ".-", ms=3, lw=1, label=f"{_at(c['fixed'])}{fail}")
        up = np.array(cols["unstable_above"], bool)[o]
        if p.size and np.unique(p).size == p.size and up.all():
            ax.fill_betweenx(p[o], v[o], np.nanmax(v) * 10, color=line.get_color(), alpha=0.08, lw=0)
    if c0["variable"] == "H":
        ax.set_xscale("log")
        ax.set_xlim(right=max(np.nanmax(np.array(c["columns"][c["variable"]], float), initial=1.0)
                              for c in res) * 1.5)
    ax.set_xlabel(LABEL[c0["variable"]])
    ax.set_ylabel(LABEL[c0["parameter"]])
    ax.set_title(rf"neutral curve $\omega^d_r = 0$ in the ({SYMBOL[c0['variable']]}, {SYMBOL[c0['parameter']]}) "
                 "plane (shaded: unstable)", fontsize=10)
    ax.legend(fontsize=7)
    return fig


def _neutral(stem, res, formats):
    files = []
    for j, c in enumerate(res):
        n = len(c["columns"][c["parameter"]])
        if "csv" in formats:
            files.append(write_csv(f"{stem}_{j}.csv", {**c["columns"], **_status(c, n),
                                                       "root_method": np.array([c.get("root_method", "")] * n)}))
        if "netcdf" in formats:
            files.append(_netcdf(f"{stem}_{j}.nc", neutral_dataset(c)))
    if "png" in formats and res:
        files.append(save_figure(neutral_figure(res), f"{stem}.png"))
    return files


def neutral_dataset(c):
    """The stored curve as ``NeutralCurve.to_xarray()``."""
    from ..analysis.neutral import NeutralCurve
    cols = c["columns"]
    curve = NeutralCurve(c["plane"], dict(c["fixed"]), c["parameter"], c["variable"], np.array(cols[c["parameter"]]),
                         np.array(cols[c["variable"]]), np.array(cols["unstable_above"], bool),
                         c.get("root_method", "closed-form"), float(c["crosscheck"] if c["crosscheck"] is not None
                                                                    else np.nan), int(c["checked_points"]))
    return curve.to_xarray(c.get("crosscheck_tol", 1e-8))
