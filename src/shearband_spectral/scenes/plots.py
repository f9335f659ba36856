"""Tables and plots of each analysis (CSV, PNG, optional NetCDF), written atomically."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .outputs import atomic_write_with, save_figure, write_csv


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def write_outputs(ai: int, entry: dict, out: Path, formats) -> list:
    kind, res = entry["type"], entry["results"]
    stem = out / f"{ai:02d}_{kind}"
    files = []
    writer = WRITERS.get(kind)
    if writer is not None:
        files += writer(stem, res, formats)
    return [str(f) for f in files]


def _spectrum(stem, res, formats):
    files = []
    rows = [(r["phi"], r["e"], r["H"], i, ev["re"], ev["im"], ev["beta"])
            for r in res for i, ev in enumerate(r["eigenvalues"])]
    if "csv" in formats and rows:
        cols = dict(zip(("phi", "e", "H", "index", "re", "im", "beta"), map(np.array, zip(*rows))))
        files.append(write_csv(f"{stem}.csv", cols))
    if "png" in formats and rows:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 4))
        for r in res[:6]:
            w = np.array([[ev["re"], ev["im"]] for ev in r["eigenvalues"]])
            ax.scatter(w[:, 0], w[:, 1], s=14, label=f"φ={r['phi']:.3g}, e={r['e']:.3g}, H={r['H']:.3g}")
        ax.axvline(0, color="k", lw=0.6)
        ax.set_xlabel(r"$\omega_r$")
        ax.set_ylabel(r"$\omega_i$")
        ax.set_title("least stable eigenvalues (resolution-checked)")
        ax.legend(fontsize=7)
        files.append(save_figure(fig, f"{stem}.png"))
    return files


def _dominant(stem, res, formats):
    files = []
    if "csv" in formats:
        cols = {k: np.array([r[k] for r in res]) for k in ("phi", "e", "H")}
        cols["omega_re"] = np.array([r["omega"]["re"] for r in res])
        cols["omega_im"] = np.array([r["omega"]["im"] for r in res])
        cols["beta"] = np.array([-1 if r["beta"] is None else r["beta"] for r in res])
        cols["at_accumulation_point"] = np.array([int(r["at_accumulation_point"]) for r in res])
        files.append(write_csv(f"{stem}.csv", cols))
    if "png" in formats and len(res) > 1:
        varying = [k for k in ("phi", "e", "H") if len({r[k] for r in res}) > 1]
        if len(varying) == 1:
            k = varying[0]
            plt = _plt()
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot([r[k] for r in res], [r["omega"]["re"] for r in res], "o-", ms=3)
            ax.axhline(0, color="k", lw=0.6)
            ax.set_xlabel(k)
            ax.set_ylabel(r"$\omega^d_r$")
            files.append(save_figure(fig, f"{stem}.png"))
    return files


def _map(stem, res, formats):
    files = []
    a0, a1 = res["axes"]
    x, y = np.array(res[a0]), np.array(res[a1])
    g = np.array(res["growth_rate"])
    if "csv" in formats:
        X, Y = np.meshgrid(x, y, indexing="ij")
        files.append(write_csv(f"{stem}.csv", {a0: X.ravel(), a1: Y.ravel(), "growth_rate": g.ravel(),
                                                "frequency": np.array(res["frequency"]).ravel(),
                                                "beta": np.array(res["beta"]).ravel(),
                                                "at_limit": np.array(res["at_limit"]).astype(int).ravel()}))
    if "png" in formats:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 4.5))
        lim = np.nanmax(np.abs(g))
        cs = ax.contourf(y, x, g, levels=np.linspace(-lim, lim, 41) if lim > 0 else 10, cmap="RdBu_r")
        ax.contour(y, x, g, levels=[0.0], colors="k", linewidths=1.5)
        fig.colorbar(cs, ax=ax, label=r"$\omega^d_r$")
        ax.set_xlabel(a1)
        ax.set_ylabel(a0)
        if a1 == "H" and y.min() > 0 and y.max() / y.min() > 20:
            ax.set_xscale("log")
        ax.set_title(f"dominant growth rate, {res['fixed']} (black: neutral)")
        files.append(save_figure(fig, f"{stem}.png"))
    if "netcdf" in formats:
        files.append(_netcdf(f"{stem}.nc", a0, x, a1, y, {"growth_rate": g, "frequency": np.array(res["frequency"]),
                                                            "beta": np.array(res["beta"], dtype=np.int32)}))
    return files


def _netcdf(path, a0, x, a1, y, variables):
    """NetCDF-3 through scipy.io (no extra dependency), atomically."""
    from scipy.io import netcdf_file

    def write(tmp):
        with netcdf_file(tmp, "w") as nc:
            nc.createDimension(a0, x.size)
            nc.createDimension(a1, y.size)
            for name, vals in ((a0, x), (a1, y)):
                v = nc.createVariable(name, "d", (name,))
                v[:] = vals
            for name, vals in variables.items():
                v = nc.createVariable(name, "i" if vals.dtype.kind == "i" else "d", (a0, a1))
                v[:] = vals
    return atomic_write_with(path, write)


def _neutral(stem, res, formats):
    files = []
    if "csv" in formats:
        for j, c in enumerate(res):
            files.append(write_csv(f"{stem}_{j}.csv", c["columns"]))
    if "png" in formats and res:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for c in res:
            cols = c["columns"]
            ax.plot(cols[c["variable"]], cols[c["parameter"]], ".", ms=3, label=str(c["fixed"]))
        c0 = res[0]
        ax.set_xlabel(c0["variable"])
        ax.set_ylabel(c0["parameter"])
        if c0["variable"] == "H":
            ax.set_xscale("log")
        ax.set_title(f"neutral curves ω^d_r = 0 ({c0['plane']})")
        ax.legend(fontsize=7)
        files.append(save_figure(fig, f"{stem}.png"))
    return files


def _onset(stem, res, formats):
    files = []
    if "csv" in formats:
        if res["by_e"]:
            files.append(write_csv(f"{stem}_e.csv", {k: np.array([r[k] for r in res["by_e"]])
                                                    for k in ("e", "phi_onset", "H_onset", "phi_at_H_onset")}))
        if res["by_H"]:
            files.append(write_csv(f"{stem}_H.csv", {k: np.array([r[k] for r in res["by_H"]]) for k in ("H", "e_onset")}))
    return files


def _eigenfunctions(stem, res, formats):
    files = []
    if "csv" in formats:
        for j, r in enumerate(res):
            cols = {"y": np.array(r["y"])}
            for i, m in enumerate(r["modes"]):
                for f in ("phi", "u", "v", "T"):
                    cols[f"mode{i}_{f}"] = np.array(m[f]["re"]) + 1j * np.array(m[f]["im"])
            files.append(write_csv(f"{stem}_{j}.csv", cols))
    if "png" in formats and res:
        plt = _plt()
        r = res[0]
        fig, axes = plt.subplots(1, 4, figsize=(12, 3.2), sharey=True)
        y = np.array(r["y"])
        for i, m in enumerate(r["modes"]):
            for ax, f in zip(axes, ("phi", "u", "v", "T")):
                ax.plot(np.array(m[f]["re"]), y, label=f"β={m['beta']}, ω={m['omega']['re']:.3g}")
                ax.set_xlabel(f"{f}'")
        axes[0].set_ylabel("y")
        axes[0].legend(fontsize=7)
        fig.suptitle(f"eigenfunctions at φ={r['phi']}, e={r['e']}, H={r['H']}")
        files.append(save_figure(fig, f"{stem}.png"))
    return files


def _friction(stem, res, formats):
    files = []
    if "csv" in formats:
        for r in res:
            files.append(write_csv(f"{stem}_e{r['e']:.4g}.csv", {k: np.array(r[k]) for k in ("phi", "C_f", "dC_f_dphi")}))
    if "png" in formats and res:
        plt = _plt()
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
        for r in res:
            a.plot(r["phi"], r["C_f"], label=f"e={r['e']}")
            b.plot(r["phi"], r["dC_f_dphi"], label=f"e={r['e']}")
            b.axvline(r["phi_onset"], ls=":", lw=0.8)
        b.axhline(0, color="k", lw=0.6)
        a.set_xlabel("φ"), b.set_xlabel("φ"), a.set_ylabel("C_f"), b.set_ylabel("∂C_f/∂φ")
        b.set_ylim(-2, 2)
        a.legend(fontsize=7)
        files.append(save_figure(fig, f"{stem}.png"))
    return files


def _convergence(stem, res, formats):
    files = []
    if "csv" in formats:
        files.append(write_csv(f"{stem}.csv", {k: np.array([r[k] for r in res]) for k in
                                               ("phi", "e", "H", "method", "N", "error", "seconds")}))
    if "png" in formats and res:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 4))
        for m in dict.fromkeys(r["method"] for r in res):
            rr = [r for r in res if r["method"] == m]
            ax.semilogy([r["N"] for r in rr], [max(r["error"], 1e-17) for r in rr], "o-", label=m)
        ax.set_xlabel("N")
        ax.set_ylabel("relative error vs L1")
        ax.legend()
        files.append(save_figure(fig, f"{stem}.png"))
    return files


WRITERS = {"spectrum": _spectrum, "dominant": _dominant, "growth_rate_map": _map, "neutral_curve": _neutral,
           "onset": _onset, "eigenfunctions": _eigenfunctions, "friction": _friction, "convergence": _convergence}
