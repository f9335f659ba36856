"""docs/dem.md and docs/figures/dem_*.png from docs/dem_data.json (called by dem_report.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from shearband_spectral._io import atomic_write_text, save_figure
from shearband_spectral.scenes.dem_plots import (band_amplitude_figure, band_profile_figure, closure_comparison_figure, onset_growth_figure, onset_profile_figure,
                                                 usf_series_figure)
from shearband_spectral.scenes.plot_common import plt_

import dem_report_text as TEXT


def pm(v, e, digits=3):
    if v is None or e is None or not np.isfinite(v):
        return "–"
    return f"{v:.{digits}g} ± {e:.1g}"


def pct(x):
    return f"{100 * x:+.1f} %"


# ---- figures ---------------------------------------------------------------------------------------

def fig_contact(c):
    plt = plt_()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    for e, col in ((0.6, "tab:blue"), (0.9, "tab:orange")):
        rows = [r for r in c["collisions"] if r["e"] == e]
        n = np.array([r["steps_per_contact"] for r in rows])
        ax.loglog(n, [r["max_de"] for r in rows], "o-", color=col, label=f"e = {e}: worst of 4 contact phases")
        ax.loglog(n, np.abs([r["mean_de"] for r in rows]), "s--", color=col, mfc="none", label=f"e = {e}: |mean|")
    ax.axhline(1e-3, color="k", lw=0.8, ls=":")
    ax.text(30, 1.15e-3, "1e-3", fontsize=8)
    ax.set_xlabel(r"time steps per contact $t_c/\Delta t$")
    ax.set_ylabel(r"$|e_{measured} - e|$")
    ax.set_title("head-on collision of two particles (LAMMPS, hooke + velocity damping)", fontsize=9)
    ax.legend(fontsize=7)
    en = c["energy"]
    bx.loglog([r["steps_per_contact"] for r in en], [r["max"] for r in en], "o-", label=r"max $|E(t)-E_0|/E_0$")
    bx.loglog([r["steps_per_contact"] for r in en], np.abs([r["drift"] for r in en]), "s--", mfc="none",
              label=r"$|E_{end}-E_0|/E_0$")
    bx.axhline(1e-5, color="k", lw=0.8, ls=":")
    bx.set_xlabel(r"time steps per contact $t_c/\Delta t$")
    bx.set_ylabel("relative energy error over 1e4 steps")
    bx.set_title(r"elastic disks, no shear, $\phi$ = 0.3, N = 400, k = 1e4", fontsize=9)
    bx.legend(fontsize=7)
    fig.tight_layout()
    return fig


def fig_eos(eos):
    plt = plt_()
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex="col", gridspec_kw={"height_ratios": [2, 1]})
    for j, d in enumerate((2, 3)):
        rows = sorted([r for r in eos if r["d"] == d], key=lambda r: r["phi"])
        if not rows:
            continue
        ax, bx = axes[0, j], axes[1, j]
        phi = np.array([r["phi"] for r in rows])
        ZT = np.array([r["Z_theory"] for r in rows])
        grid = np.linspace(0.02, phi.max() + 0.02, 200)
        from shearband_spectral.analysis.dem.equilibrium import theory_Z
        ax.plot(grid, [theory_Z(p, d) - 1 for p in grid], "k-", lw=1,
                label="closure EOS f1(φ,1)/φ − 1 (" + ("Henderson" if d == 2 else "Carnahan–Starling") + ")")
        for k, mk in zip(range(len(rows[0]["runs"])), ("v", "^", "s")):
            z = np.array([r["runs"][k]["Z"] for r in rows])
            stiff = rows[0]["runs"][k]["settings"]["stiffness"]
            ax.plot(phi, z - 1, mk, mfc="none", ms=5, label=f"particles, k d²/(mT) = {stiff:g}")
            bx.plot(phi, (z - 1) / (ZT - 1) - 1, mk, mfc="none", ms=5)
        z = np.array([r["Z"] for r in rows])
        ze = np.array([r["Z_err"] for r in rows])
        ax.errorbar(phi, z - 1, ze, fmt="o", color="tab:red", ms=4, capsize=3, label="extrapolated to hard particles")
        bx.errorbar(phi, (z - 1) / (ZT - 1) - 1, ze / (ZT - 1), fmt="o", color="tab:red", ms=4, capsize=3)
        bx.axhline(0, color="k", lw=0.6)
        ax.set_ylabel(r"$Z - 1 = p/(n m T) - 1$")
        bx.set_ylabel(r"$(Z-1)/(Z_{closure}-1) - 1$")
        bx.set_xlabel(r"solid fraction $\phi$")
        ax.set_title(f"elastic equilibrium (e = 1, no shear), {'disks' if d == 2 else 'spheres'}", fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def fig_convergence(conv):
    plt = plt_()
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    base = conv["base"]
    for i, q in enumerate(("T", "friction")):
        lab = {"T": r"$T/(\dot\gamma d)^2$", "friction": r"$\tau/p$"}[q]
        ax = axes[i, 0]
        Ns = [("N256", 256), ("base", 576), ("N1296", 1296)]
        x = [n for _, n in Ns]
        ax.errorbar(x, [conv[k][q] for k, _ in Ns], [conv[k][q + "_err"] for k, _ in Ns], fmt="o-", capsize=3)
        ax.set_xscale("log")
        ax.set_xticks(x)
        ax.set_xticklabels([f"{n}\n(L = {(n * 3.14159 / 4 / base['phi']) ** 0.5:.0f})" for n in x], fontsize=8)
        ax.minorticks_off()
        ax.set_xlabel(r"particles $N$ (box side $L$; $2H_c$ = 25.1)")
        ax.set_ylabel(lab)
        ax = axes[i, 1]
        ks = [k for k in ("k10000", "k40000", "k160000")]
        s = np.array([conv[k]["softness"] for k in ks])
        ax.errorbar(s, [conv[k][q] for k in ks], [conv[k][q + "_err"] for k in ks], fmt="o", capsize=3,
                    label="particles")
        ex = conv["extrapolated"]
        ax.errorbar([0], [ex[q]], [ex[q + "_err"]], fmt="s", color="tab:red", capsize=3, label="hard-particle limit")
        y = np.array([conv[k][q] for k in ks])
        w = 1 / np.array([conv[k][q + "_err"] for k in ks]) ** 2
        c = np.polyfit(s, y, 1, w=np.sqrt(w))
        ss = np.linspace(0, s.max() * 1.05, 20)
        ax.plot(ss, np.polyval(c, ss), "--", color="tab:red", lw=0.8)
        ax.set_xlabel(r"softness $\sqrt{mT/(k d^2)}$")
        ax.set_ylabel(lab)
        ax.legend(fontsize=7)
        ax = axes[i, 2]
        ds = [("dt25", 25), ("base", 50), ("dt100", 100)]
        ax.errorbar([1 / n for _, n in ds], [conv[k][q] for k, _ in ds], [conv[k][q + "_err"] for k, _ in ds],
                    fmt="o-", capsize=3)
        ax.set_xlabel(r"$\Delta t/t_c$")
        ax.set_ylabel(lab)
    fig.suptitle(f"convergence of one USF measurement, disks, φ = {base['phi']:g}, e = {base['e']:g} "
                 f"(base: N = 576, k d²/(mT) = 2e4, t_c/Δt = 50, 150 strains after 30)", fontsize=10)
    fig.tight_layout()
    return fig


# ---- the page --------------------------------------------------------------------------------------

def write(data, root: Path):
    figs = root / "docs" / "figures"
    out = []
    if "contact" in data:
        save_figure(fig_contact(data["contact"]), figs / "dem_contact.png")
    if "eos" in data:
        save_figure(fig_eos(data["eos"]), figs / "dem_eos.png")
    if "convergence" in data:
        save_figure(fig_convergence(data["convergence"]), figs / "dem_convergence.png")
        b = data["convergence"]["base"]
        import shearband_spectral as sb
        s = sb.USF(b["phi"], b["e"], 1.0, "gdl-disks")
        th = {"gdl-disks": {"T": float(s.T0), "p": float(s.p), "tau": float(s.eta)}}
        save_figure(usf_series_figure(b, th), figs / "dem_series.png")
    if "grid" in data:
        for d, name in ((2, "disks"), (3, "spheres")):
            rows = [r for r in data["grid"] if r["d"] == d]
            if rows:
                save_figure(closure_comparison_figure(rows, f"USF of {name}: each shipped closure against the particles "
                                                            "(hard-particle limit, N = 256)"), figs / f"dem_usf_{name}.png")
    if "onset" in data:
        groups = {}
        for r in data["onset"]:
            groups.setdefault((r["phi"], r["e"]), []).append(r)
        for j, rows in enumerate(groups.values()):
            save_figure(onset_growth_figure(rows), figs / f"dem_onset_growth_{j}.png")
            save_figure(onset_profile_figure(rows), figs / f"dem_onset_profiles_{j}.png")
    if "band" in data:
        save_figure(band_amplitude_figure(data["band"]), figs / "dem_band_amplitude.png")
        for j, r in enumerate(data["band"]):
            save_figure(band_profile_figure(r), figs / f"dem_band_profiles_{j}.png")
    atomic_write_text(root / "docs" / "dem.md", TEXT.page(data))
