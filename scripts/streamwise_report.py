"""Regenerate the numbers and figures of docs/streamwise.md: which instability
comes first when streamwise-varying perturbations (k_x ≠ 0) are allowed.

    python scripts/streamwise_report.py [--workers 2] [--quick] [--thermal-wall flux]

Writes docs/figures/streamwise_*.png and docs/streamwise_data.json (the
tables the doc quotes); with ``--thermal-wall flux`` (zero heat flux at the
walls instead of the printed ∂T'/∂y = 0) the winner maps only, to
docs/streamwise_data_flux.json and docs/figures/streamwise_winner_flux_e*.png.  Every reported mode passed its resolution check and
its cross-check against the second discretization (``streamwise_dominant``).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG = ROOT / "docs" / "figures"
KX_MAX, N_KX = 3.0, 128


def _point(args):
    import warnings
    import shearband_spectral as sb
    from shearband_spectral.analysis.streamwise_maps import winner_point
    phi, e, H, variant, wall = args
    warnings.simplefilter("ignore")
    t0 = time.perf_counter()
    try:
        r = winner_point(sb.USF(phi, e, H, sb.GDL(variant), thermal_wall=wall), kx_max=min(KX_MAX, H / 2),
                         n_kx=N_KX)
    except ValueError as exc:
        r = {"kind": "refused", "re": np.nan, "im": np.nan, "kx": np.nan, "banding": np.nan, "N": 0,
             "crosscheck_ok": False, "notes": [str(exc)[:200]]}
    return {"phi": phi, "e": e, "H": H, "variant": variant, "thermal_wall": wall, **r,
            "seconds": time.perf_counter() - t0}


def winner_maps(phis, Hs, es, variant, workers, wall="neumann"):
    jobs = [(float(p), float(e), float(H), variant, wall) for e in es for p in phis for H in Hs]
    with ProcessPoolExecutor(workers) as pool:
        rows = list(pool.map(_point, jobs, chunksize=1))
    return rows


def plot_winner(rows, e, path, wall="neumann"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from shearband_spectral.analysis.streamwise import KINDS
    sel = [r for r in rows if r["e"] == e]
    phis = sorted({r["phi"] for r in sel})
    Hs = sorted({r["H"] for r in sel})
    code = np.full((len(phis), len(Hs)), np.nan)
    kx = np.full_like(code, np.nan)
    for r in sel:
        i, j = phis.index(r["phi"]), Hs.index(r["H"])
        code[i, j] = KINDS.index(r["kind"]) if r["kind"] in KINDS else np.nan
        kx[i, j] = r["kx"]
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    cmap = ListedColormap(["tab:red", "tab:purple", "tab:orange", "0.88"])
    H_edges = np.concatenate([[Hs[0] ** 1.5 / Hs[1] ** 0.5], np.sqrt(np.array(Hs[1:]) * Hs[:-1]),
                              [Hs[-1] ** 1.5 / Hs[-2] ** 0.5]])
    p = np.array(phis)
    p_edges = np.concatenate([[p[0] - (p[1] - p[0]) / 2], (p[1:] + p[:-1]) / 2, [p[-1] + (p[-1] - p[-2]) / 2]])
    m = ax.pcolormesh(H_edges, p_edges, np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5, vmax=3.5)
    for r in sel:
        if r["kind"] in ("stationary", "travelling"):
            ax.text(r["H"], r["phi"], f"{r['kx']:.2g}", ha="center", va="center", fontsize=7, color="w")
    ax.set_xscale("log")
    cb = fig.colorbar(m, ax=ax, ticks=range(4))
    cb.ax.set_yticklabels([r"banding ($k_x = 0$)", r"stationary, $k_x > 0$", r"travelling, $k_x > 0$", "stable"])
    ax.set_xlabel(r"channel width $H$")
    ax.set_ylabel(r"solid fraction $\phi$")
    where = (r"walls $\partial T'/\partial y = 0$ (as printed)" if wall == "neumann"
             else r"zero-heat-flux walls $\kappa\,\partial T'/\partial y + \mu\,\partial\phi'/\partial y = 0$")
    ax.set_title(rf"which perturbation grows first, $e$ = {e:g}; {where}" "\n"
                 r"(numbers: the winning $k_x$, units of $1/h$)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def essential_figure(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import shearband_spectral as sb
    from shearband_spectral.operators.ultraspherical import ultraspherical_family
    from shearband_spectral.solvers.eig import dense_eigs
    s = sb.USF(0.5, 0.6, 20.0)
    kx = 3.0
    w_inf = sb.accumulation_point(s)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for N, mk in ((48, "o"), (96, "x")):
        lam, _ = dense_eigs(ultraspherical_family(s, N, streamwise=True).pencil(kx), 0.0)
        lam = lam[(lam.real > -6) & (np.abs(lam.imag) < 3)]
        ax.plot(lam.real, lam.imag, mk, ms=4, mfc="none", label=f"all eigenvalues, N = {N}")
    spec = sb.solve(s, 96, kx=kx, crosscheck=False)
    ax.plot(spec.eigenvalues.real, spec.eigenvalues.imag, ".", color="k", ms=6, label="resolved (N = 96 vs 144)")
    ax.axvline(w_inf, color="tab:red", lw=1, ls="--")
    ax.plot([w_inf, w_inf], [-kx / 2, kx / 2], color="tab:red", lw=3, alpha=0.4,
            label=r"continuous spectrum $\omega_\infty - i k_x y_0$, $|y_0| \leq 1/2$")
    ax.set_xlabel(r"growth rate $\omega_r$")
    ax.set_ylabel(r"frequency $\omega_i$")
    ax.set_title(r"$k_x$ = 3 at $\phi$ = 0.5, $e$ = 0.6, $H$ = 20: the undiffused density equation", fontsize=10)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def mode_figure(phi, e, H, path, kx_max=5.0):
    import warnings
    import shearband_spectral as sb
    from shearband_spectral.scenes.streamwise import dominant_figure, streamwise_task
    warnings.simplefilter("ignore")
    model = {"variant": "full", "phi_f": 0.69, "phi_c": 0.82,
             "effects": {"dufour": True, "dissipation_divergence": True, "bulk_viscosity": True,
                         "viscous_heating": True}}
    r = streamwise_task(model, phi, e, H, kx_max, 32, None, "ultraspherical", True)
    fig = dominant_figure(r)
    fig.savefig(path, dpi=130)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="a coarse grid (smoke test)")
    ap.add_argument("--thermal-wall", choices=("neumann", "flux"), default="neumann")
    a = ap.parse_args(argv)
    FIG.mkdir(parents=True, exist_ok=True)
    if a.quick:
        phis, Hs = [0.05, 0.5], [5.0, 40.0]
    else:
        phis = [0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.78]
        Hs = [2.0, 5.0, 10.0, 20.0, 40.0, 80.0, 160.0]
    es = [0.6, 0.9]
    t0 = time.perf_counter()
    rows = winner_maps(phis, Hs, es, "full", a.workers, a.thermal_wall)
    print(f"winner maps: {len(rows)} states in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if a.thermal_wall == "flux":
        data = ROOT / "docs" / "streamwise_data_flux.json"
        data.write_text(json.dumps({"kx_max": KX_MAX, "n_kx": N_KX, "thermal_wall": "flux", "rows": rows},
                                   indent=1, default=float))
        for e in es:
            plot_winner(rows, e, FIG / f"streamwise_winner_flux_e{e:g}.png", "flux")
        return
    out = {"kx_max": KX_MAX, "n_kx": N_KX, "rows": rows}
    data = ROOT / "docs" / "streamwise_data.json"
    data.write_text(json.dumps(out, indent=1, default=float))          # the maps first: they are the cost
    for e in es:
        plot_winner(rows, e, FIG / f"streamwise_winner_e{e:g}.png")
    dilute = [r for r in rows if r["phi"] <= 0.1]
    essential_figure(FIG / "streamwise_essential_spectrum.png")
    out["modes"] = {
        "dilute_stationary": mode_figure(0.02, 0.6, 5.0, FIG / "streamwise_mode_dilute.png"),
        "dense_travelling": mode_figure(0.8, 0.6, 160.0, FIG / "streamwise_mode_dense.png", kx_max=3.0),
    }
    for m in out["modes"].values():
        m.pop("picture", None)
    data.write_text(json.dumps(out, indent=1, default=float))
    print(f"dilute states: {sum(r['kind'] == 'stationary' for r in dilute)} of {len(dilute)} stationary-first",
          file=sys.stderr)


if __name__ == "__main__":
    main()
