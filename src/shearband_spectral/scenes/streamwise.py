"""Scene analyses for streamwise-varying perturbations: tasks, assembly,
tables and pictures (the science is in ``analysis.streamwise``/``streamwise_maps``).

``streamwise_dominant``: per point, which perturbation grows first over
k_x ∈ [0, kx_max], its growth curve, and a picture of the winning eigenmode as
density (colour) and velocity (arrows) in the (x, y) plane over one wavelength.
``streamwise_map``: with k_x among the swept parameters, the leading growth rate
on the (k_x, ·) plane (each row one continuation) and its zero contour; without,
the map of which instability comes first over two of (φ, e, H).
"""
from __future__ import annotations

import warnings

import numpy as np

from ..analysis.couette import CouetteError
from ..analysis.streamwise import KINDS, streamwise_dominant
from ..analysis.streamwise_maps import growth_row, winner_point
from ..physics.base_state import USF
from ..solvers.solve import CrossCheckWarning
from .outputs import save_figure, write_csv
from .plot_common import LABEL, SYMBOL, at, plt_, status_columns, symlog

KX_LABEL = r"streamwise wavenumber $k_x$ (units of $1/h$)"


def _state(model, phi, e, H):
    from .tasks import _state as state
    return state(model, phi, e, H)


def _picture(spec, i, kx, nx=48, ny=41) -> dict:
    """Re[q̂(y) e^{i k_x x}] of mode i over one wavelength (two channel widths at k_x = 0)."""
    y = np.linspace(-0.5, 0.5, ny)
    length = 2 * np.pi / kx if kx > 0 else 2.0
    x = np.linspace(0.0, length, nx)
    ef = spec.eigenfunction(i)(y)
    phase = np.exp(1j * kx * x)[None, :]
    f = {k: np.real(ef[k][:, None] * phase) for k in ("phi", "u", "v")}
    big = max(np.max(np.abs(f["u"])), np.max(np.abs(f["v"])), 1e-300)
    return {"x": x.tolist(), "y": y.tolist(), "phi": (f["phi"] / np.max(np.abs(f["phi"]) + 1e-300)).tolist(),
            "u": (f["u"] / big).tolist(), "v": (f["v"] / big).tolist()}


def streamwise_task(model, phi, e, H, kx_max, n_kx, N, method, picture=True):
    state = _state(model, phi, e, H)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CrossCheckWarning)
        r = streamwise_dominant(state, kx_max=kx_max, N=N, method=method, n_kx=n_kx)
    base, base_problem = {}, ""
    if not isinstance(state, USF):              # the Couette state between Johnson-Jackson walls
        from .walls import base_info, base_problem as why_base
        base, base_problem = base_info(state), why_base(state)
    out = {"phi": phi, "e": e, "H": H, **r.summary(),
           "kx_grid": r.kx_grid.tolist(), "growth_grid": r.omega_grid.real.tolist(),
           "frequency_grid": r.omega_grid.imag.tolist(), "resolved_grid": r.resolved.tolist(),
           "banding": {"re": float(r.banding.omega.real), "im": float(r.banding.omega.imag), "beta": r.banding.beta},
           "warnings": [str(w.message) for w in caught], **base}
    spec = r.spectrum
    why = [] if spec is not None and spec.crosscheck_ok else \
        ["the reported mode failed its cross-check" if spec is not None else "no checked solve"]
    if not r.ok:                                # unresolved k_x points, the k_x = 0 mode's checks (r.notes say)
        why.append("the sweep is not fully checked: " + "; ".join(r.notes))
    out.update(crosscheck=None if spec is None else float(spec.crosscheck), missing=0 if spec is None else spec.missing,
               crosscheck_ok=bool(spec is not None and spec.crosscheck_ok and r.ok and not base_problem),
               problem="; ".join(why + ([base_problem] if base_problem else [])))
    if picture and spec is not None and len(spec):
        i = int(np.argmin(np.abs(spec.eigenvalues - r.omega)))
        out["picture"] = _picture(spec, i, r.kx)
    return out


def map_row_task(model, fixed, other, value, kx_values, N, method):
    """One row of a (k_x, ·) growth map.  Between Johnson–Jackson walls a row
    without a steady state, or with one that is not converged, is a marked
    hole (NaN, ``hole`` says why), as in the walls map."""
    p = {**fixed, other: value}
    try:
        state = _state(model, p["phi"], p["e"], p["H"])
    except CouetteError as exc:
        return _hole_row(value, kx_values, method, f"no steady state ({str(exc).split(';')[0]})")
    if not isinstance(state, USF):
        from .walls import base_problem
        why = base_problem(state)
        if why:
            return _hole_row(value, kx_values, method, why)
    g, f, ok, n = growth_row(state, kx_values, N, method)
    return {"value": value, "growth": np.where(ok, g, np.nan).tolist(), "frequency": np.where(ok, f, np.nan).tolist(),
            "resolved": ok.tolist(), "N": [int(x) for x in n], "method": method, "hole": ""}


def _hole_row(value, kx_values, method, why):
    n = len(kx_values)
    return {"value": value, "growth": [np.nan] * n, "frequency": [np.nan] * n, "resolved": [False] * n, "N": [0] * n,
            "method": method, "hole": why}


NO_STATE = "no steady state"        # a winner-map point between Johnson-Jackson walls without a Couette state


def winner_task(model, phi, e, H, kx_max, n_kx, N, method):
    """One point of a winner map; between Johnson–Jackson walls a point
    without a (converged) steady state is a marked hole, as in the growth
    maps, not a failed check."""
    try:
        state = _state(model, phi, e, H)
    except CouetteError as exc:
        return _hole_point(phi, e, H, method, f"no steady state ({str(exc).split(';')[0]})")
    if not isinstance(state, USF):
        from .walls import base_problem
        why = base_problem(state)
        if why:
            return _hole_point(phi, e, H, method, why)
    r = winner_point(state, kx_max=kx_max, n_kx=n_kx, N=N, method=method)
    return {"phi": phi, "e": e, "H": H, **r, "method": method,
            "problem": "" if r["crosscheck_ok"] else "the reported mode failed its cross-check"}


def _hole_point(phi, e, H, method, why):
    return {"phi": phi, "e": e, "H": H, "kind": NO_STATE, "re": np.nan, "im": np.nan, "kx": np.nan,
            "banding": np.nan, "N": 0, "crosscheck_ok": False, "notes": [], "method": method, "problem": "",
            "hole": why}


TASKS = {"streamwise_task": streamwise_task, "streamwise_map_row_task": map_row_task,
         "streamwise_winner_task": winner_task}


# ----------------------------------------------------------------------------- planning

def plan(kind, o, params, model, points):
    """Jobs (key, (task name, kwargs)) of a streamwise analysis."""
    jobs = []
    if kind == "streamwise_dominant":
        for j, (p, e, H, *_) in enumerate(points):
            jobs.append((f"p{j:06d}", ("streamwise_task", dict(model=model, phi=p, e=e, H=H, kx_max=o.kx_max,
                         n_kx=o.n_kx, N=o.N, method=o.method, picture=o.picture))))
        return jobs
    axes = [a for a in ("phi", "e", "H", "kx") if params.is_sweep(a)]
    if "kx" in axes:
        other = [a for a in axes if a != "kx"][0]
        fixed = {a: params.values(a)[0] for a in ("phi", "e", "H") if a != other}
        for j, v in enumerate(params.values(other)):
            jobs.append((f"r{j:06d}", ("streamwise_map_row_task", dict(model=model, fixed=fixed, other=other, value=v,
                         kx_values=params.values("kx"), N=o.N, method=o.method))))
    else:
        for j, (p, e, H, *_) in enumerate(points):
            jobs.append((f"p{j:06d}", ("streamwise_winner_task", dict(model=model, phi=p, e=e, H=H, kx_max=o.kx_max,
                         n_kx=o.n_kx, N=o.N, method=o.method))))
    return jobs


def assemble(kind, parts, params):
    if kind == "streamwise_dominant":
        return parts
    axes = [a for a in ("phi", "e", "H", "kx") if params.is_sweep(a)]
    if "kx" in axes:
        other = [a for a in axes if a != "kx"][0]
        holes = [{"value": p["value"], "why": p["hole"]} for p in parts if p.get("hole")]
        unresolved = any(not all(p["resolved"]) for p in parts if not p.get("hole"))
        return {"type": "growth", "axes": [other, "kx"], other: params.values(other), "kx": params.values("kx"),
                "holes": holes,
                "fixed": {a: params.values(a)[0] for a in ("phi", "e", "H") if a != other},
                "growth_rate": [p["growth"] for p in parts], "frequency": [p["frequency"] for p in parts],
                "resolved": [p["resolved"] for p in parts], "N": [p["N"] for p in parts],
                "method": parts[0]["method"] if parts else None, "crosscheck": None, "missing": 0,
                # rows without a steady state are marked holes, not failed checks (as in the walls map)
                "crosscheck_ok": not unresolved,
                "problem": "" if not unresolved else
                "some points had no resolved leading mode (NaN in the map; increase N)"}
    a, b = axes
    va, vb = params.values(a), params.values(b)
    grid = {(p[a], p[b]): p for p in parts}
    rows = [[grid[(x, y)] for y in vb] for x in va]
    bad = [p for p in parts if p.get("problem")]
    holes = [{"value": [p[a], p[b]], "why": p["hole"]} for p in parts if p.get("hole")]
    return {"type": "winner", "axes": [a, b], a: va, b: vb, "holes": holes,
            "fixed": {k: params.values(k)[0] for k in ("phi", "e", "H") if k not in axes},
            "kind": [[r["kind"] for r in row] for row in rows], "growth_rate": [[r["re"] for r in row] for row in rows],
            "frequency": [[r["im"] for r in row] for row in rows], "kx_star": [[r["kx"] for r in row] for row in rows],
            "banding": [[r["banding"] for r in row] for row in rows], "N": [[r["N"] for r in row] for row in rows],
            "checked": [[bool(r["crosscheck_ok"]) for r in row] for row in rows],
            "method": parts[0]["method"] if parts else None, "crosscheck": None, "missing": 0,
            "crosscheck_ok": not bad, "problem": "; ".join(
                f"{a}={p[a]:g} {b}={p[b]:g}: {p['problem']}" for p in bad[:5])}


# ----------------------------------------------------------------------------- outputs

def dominant_figure(r):
    plt = plt_()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    kx, g = np.array(r["kx_grid"]), np.array(r["growth_grid"])
    ok = np.array(r["resolved_grid"], dtype=bool)
    ax.plot(kx[ok], g[ok], "-", color="tab:blue", label=r"least stable resolved mode, $k_x > 0$")
    ax.axhline(r["banding"]["re"], color="tab:red", ls="--", lw=1.2,
               label=r"banding mode, $k_x = 0$ (exact over $\beta$)" if "walls" not in r else
               r"least stable resolved $k_x = 0$ mode (no L1 about the Couette state)")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xscale("log")
    symlog(ax, "y", np.concatenate([g[ok], [r["banding"]["re"]]]))
    ax.set_xlabel(KX_LABEL)
    ax.set_ylabel(r"growth rate $\omega_r$ (symmetric log)")
    first = {"banding": r"the banding mode ($k_x = 0$)", "stationary": r"a stationary $k_x > 0$ mode",
             "travelling": r"a travelling $k_x > 0$ wave", "stable": "nothing (stable)"}[r["kind"]]
    ax.set_title(f"grows first: {first}; " + at({k: r[k] for k in ("phi", "e", "H")}), fontsize=10)
    ax.legend(fontsize=8, loc="lower left")
    pic = r.get("picture")
    if pic:
        x, y = np.array(pic["x"]), np.array(pic["y"])
        m = bx.pcolormesh(x, y, np.array(pic["phi"]), cmap="RdBu_r", vmin=-1, vmax=1, shading="auto")
        step = max(1, len(x) // 16)
        sy = max(1, len(y) // 12)
        bx.quiver(x[::step], y[::sy], np.array(pic["u"])[::sy, ::step], np.array(pic["v"])[::sy, ::step],
                  scale=14, width=0.004)
        fig.colorbar(m, ax=bx, shrink=0.7, label=r"density perturbation $\phi^\prime$ (normalised)")
        # true shape (one unit of x as long as one of y) unless the wavelength is so long that the channel
        # would be a sliver; then the compression is said on the axis
        ratio = float(np.ptp(x) / max(np.ptp(y), 1e-300))
        squeeze = max(1.0, ratio / 3.0)
        bx.set_aspect(squeeze, adjustable="box")
        note = "$h$: the channel width" + ("" if squeeze == 1.0 else rf"; $x$ drawn {squeeze:.2g}$\times$ compressed")
        bx.set_xlabel(r"streamwise position $x/h$")
        bx.set_ylabel(r"wall-normal position $y/h$")
        w = complex(r["omega"]["re"], r["omega"]["im"])
        if r.get("long_wave_limit"):
            # a stable state's supremum is the neutral long-wave density mode, approached as k_x -> 0+:
            # there is no winner, only the least stable mode at the grid's smallest k_x
            bx.set_title(r"least stable: the long-wave density mode ($\omega \to 0^-$ as $k_x \to 0^+$)," "\n"
                         rf"shown at $k_x$ = {r['kx']:.2g}: $\omega$ = {w.real:.2e} ({note})", fontsize=9)
        else:
            bx.set_title(rf"winning mode: $\omega$ = {w.real:.3e} {w.imag:+.3e}i, $k_x$ = {r['kx']:.3g}" "\n"
                         f"({note})", fontsize=9)
    fig.tight_layout()
    return fig


def _write_dominant(stem, res, formats):
    files = []
    if "csv" in formats and res:
        cols = {k: np.array([r[k] for r in res]) for k in ("phi", "e", "H")}
        cols.update(kind=np.array([r["kind"] for r in res]), kx=np.array([r["kx"] for r in res]),
                    re=np.array([r["omega"]["re"] for r in res]), im=np.array([r["omega"]["im"] for r in res]),
                    phase_speed=np.array([np.nan if r["phase_speed"] is None else r["phase_speed"] for r in res]),
                    banding_re=np.array([r["banding"]["re"] for r in res]))
        if "walls" in res[0]:                 # about the Couette state: which walls (every table says)
            cols["walls"] = np.array([r["walls"] for r in res])
        files.append(write_csv(f"{stem}.csv", {**cols, **status_columns(res)}))
    if "png" in formats:
        for j, r in enumerate(res[:6]):
            files.append(save_figure(dominant_figure(r), f"{stem}_{j}.png"))
    return files


def _log_axis(v) -> bool:
    v = np.asarray(v, float)
    return v.min() > 0 and v.max() / v.min() > 20


def map_figure(res):
    plt = plt_()
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import FuncFormatter
    from .map_plots import _edges, _norm_ticks, growth_norm
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    a, b = res["axes"]
    A, Bv = np.array(res[a], float), np.array(res[b], float)
    # k_x on a log axis (its grids are mostly log-spaced), unless the row includes k_x = 0 itself
    la, lb = _log_axis(A), _log_axis(Bv) or (b == "kx" and Bv.min() > 0)
    ex, ey = _edges(Bv, lb), _edges(A, la)
    handles = []
    ax.set_facecolor("0.6")                       # cells without a resolved mode show the background
    if res["type"] == "growth":
        g = np.array(res["growth_rate"], float)
        norm = growth_norm(g)
        m = ax.pcolormesh(ex, ey, np.ma.masked_invalid(g), cmap="RdBu_r", norm=norm, shading="flat")
        if np.nanmax(g) > 0 > np.nanmin(g):
            ax.contour(Bv, A, g, levels=[0.0], colors="k", linewidths=1.2)
            handles.append(Line2D([], [], color="k", lw=1.2, label=r"neutral: $\omega_r = 0$ (interpolated)"))
        cb = fig.colorbar(m, ax=ax)
        cb.set_label(r"leading growth rate $\omega_r$")
        cb.set_ticks(_norm_ticks(norm))
        cb.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: "0" if v == 0 else f"{v:.2g}".replace("-", "\u2212")))
        cb.ax.minorticks_off()
        if res.get("holes"):
            handles.append(Patch(color="0.6", label="no resolved leading mode, or no steady state (holes)"))
        elif np.any(~np.array(res["resolved"], bool)):
            handles.append(Patch(color="0.6", label="no resolved leading mode at this N"))
        title = "leading growth rate over the streamwise wavenumber"
    else:
        kinds = KINDS + (NO_STATE,)
        code = np.vectorize(lambda k: kinds.index(k))(np.array(res["kind"], dtype=object))
        labels = [r"banding ($k_x = 0$)", r"stationary, $k_x > 0$", r"travelling, $k_x > 0$", "stable"]
        colours = ["tab:red", "tab:purple", "tab:orange", "0.88"]
        if res.get("holes"):                      # points without a steady state (Johnson-Jackson walls)
            labels.append("no steady state")
            colours.append("0.45")
        n = len(labels)
        m = ax.pcolormesh(ex, ey, code, cmap=ListedColormap(colours), vmin=-0.5, vmax=n - 0.5, shading="flat")
        cb = fig.colorbar(m, ax=ax, ticks=range(n))
        cb.ax.set_yticklabels(labels)
        title = "which instability comes first"
    if lb:
        ax.set_xscale("log")
    if la:
        ax.set_yscale("log")
    ax.set_xlabel(KX_LABEL if b == "kx" else LABEL[b])
    ax.set_ylabel(LABEL[a])
    ax.set_title(f"{title}, {at(res['fixed'])}", fontsize=10)
    if handles:
        ax.legend(handles=handles, fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def _write_map(stem, res, formats):
    files = []
    a, b = res["axes"]
    if "csv" in formats:
        A, Bv = np.meshgrid(res[a], res[b], indexing="ij")
        cols = {a: A.ravel(), b: Bv.ravel(), "growth_rate": np.array(res["growth_rate"], float).ravel(),
                "frequency": np.array(res["frequency"], float).ravel()}
        if res["type"] == "winner":
            cols.update(kind=np.array(res["kind"], dtype=object).ravel(), kx_star=np.array(res["kx_star"]).ravel(),
                        banding_growth_rate=np.array(res["banding"]).ravel())
            checked = np.array(res["checked"]).ravel()
            if res.get("holes"):           # points without a (converged) steady state: say so on each
                why = {tuple(map(float, h["value"])): h["why"] for h in res["holes"]}
                cols["note"] = np.array([why.get((float(x), float(y)), "") for x, y in zip(A.ravel(), Bv.ravel())],
                                        dtype=object)
        else:
            checked = cols["resolved"] = np.array(res["resolved"]).ravel()
            if res.get("holes"):           # rows without a (converged) steady state: say so on every such row
                why = {float(h["value"]): h["why"] for h in res["holes"]}
                cols["note"] = np.array([why.get(float(v), "") for v in A.ravel()], dtype=object)
        # one row per point: its own grid and check (a growth point without a resolved mode is not verified)
        status = status_columns([{"method": res["method"], "N": int(n), "crosscheck_ok": bool(c)} for n, c in
                                 zip(np.array(res["N"]).ravel(), checked)])
        files.append(write_csv(f"{stem}.csv", {**cols, **status}))
    if "png" in formats:
        files.append(save_figure(map_figure(res), f"{stem}.png"))
    return files


WRITERS = {"streamwise_dominant": _write_dominant, "streamwise_map": _write_map}
SYMBOLS = SYMBOL
