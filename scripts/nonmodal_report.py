"""Numbers and figures of docs/nonmodal.md (python scripts/nonmodal_report.py [--quick]).

Figures go to docs/figures/nonmodal_*.png; the numbers are printed (markdown).
Everything is the energy norm (Chu) unless a line says otherwise.
"""
from __future__ import annotations

import argparse
import os
import time
import warnings
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401
import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.nonmodal import (NonmodalWarning, definiteness, energy_norm,  # noqa: E402
                                                  transient_growth)
from shearband_spectral.analysis.nonmodal.growth import modal_basis  # noqa: E402
from shearband_spectral.analysis.nonmodal.maps import growth_map_H_phi, growth_map_kx_H  # noqa: E402
from shearband_spectral.analysis.nonmodal.modes import ModalBasis  # noqa: E402
from shearband_spectral.analysis.nonmodal.pseudospectra import kreiss_constant, pseudospectrum  # noqa: E402
from shearband_spectral.analysis.nonmodal.reduced import reduced_optimum  # noqa: E402
from shearband_spectral.solvers.solve import solve  # noqa: E402

FIG = Path(__file__).resolve().parents[1] / "docs" / "figures"
warnings.simplefilter("ignore", NonmodalWarning)


def save(fig, name):
    fig.tight_layout()
    fig.savefig(FIG / f"nonmodal_{name}.png", dpi=130)
    plt.close(fig)
    print(f"  -> docs/figures/nonmodal_{name}.png")


def section(title):
    print(f"\n## {title}\n")


def fig_definiteness(quick):
    section("Positive definiteness of Chu's energy (d = 0)")
    phi = np.linspace(1e-3, 0.819, 80 if quick else 300)
    e = np.linspace(0.0, 0.999, 40 if quick else 200)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4), sharey=True)
    for ax, v in zip(axes, ("full", "kinetic", "collisional")):
        s = definiteness(sb.GDL(v), phi, e)
        ratio = np.where(s.exists, s.p_phi / s.T0, np.nan)           # = f1_φ
        print(f"| {v} | {s.exists.size} points | USF exists at {s.exists.sum()} | definite at "
              f"{(s.definite & s.exists).sum()} | min f1_phi = {np.nanmin(ratio):.4g} |")
        pm = ax.pcolormesh(phi, e, np.log10(ratio).T, shading="nearest", cmap="viridis")
        ax.contourf(phi, e, (~s.exists).T.astype(float), levels=[0.5, 1.5], colors=["0.75"])
        ax.set_title(f"{v}: log10 p_φ/T0 = log10 f1_φ (grey: no USF)", fontsize=8)
        ax.set_xlabel("φ0")
        plt.colorbar(pm, ax=ax)
    axes[0].set_ylabel("e")
    save(fig, "definiteness")


def fig_growth_curves(quick):
    section("G(t): k_x = 0, cos/sin family, e = 0.6")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    print("| φ0 | H | norm | G_max | t_max | ω0 | abscissa | Kreiss bound | κ(ω0) | share of φ', u', v', T' at t=0 | at t_max |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (phi, H), c in zip([(0.3, 20), (0.3, 100), (0.3, 500), (0.1, 500)], ["C0", "C1", "C2", "C3"]):
        st = sb.USF(phi, 0.6, H)
        N = 64 if H <= 100 else 96
        for norm, ls in (("energy", "-"), ("kinetic", ":")):
            r = transient_growth(st, None, modes="L1", N=N, norm=norm)
            k = kreiss_constant(r.basis, n_re=16, n_im=9)["kreiss"] if norm == "energy" else np.nan
            p0, p1 = r.partition["initial"], r.partition["response"]
            print(f"| {phi} | {H} | {r.norm.name} | {r.G_max:.4g} | {r.t_max:.4g} | {r.leading.real:.3g} | "
                  f"{r.abscissa:.3g} | {k:.3g} | {r.eigenvalue_condition:.3g} | "
                  + ", ".join(f"{p0[f]:.2f}" for f in ("phi", "u", "v", "T")) + " | "
                  + ", ".join(f"{p1[f]:.2f}" for f in ("phi", "u", "v", "T")) + " |")
            pos = r.t > 0
            ax = axes[0] if norm == "energy" else axes[1]
            ax.loglog(r.t[pos], r.G[pos], ls, color=c, label=f"φ0={phi}, H={H}")
            ax.loglog(r.t[pos], np.exp(r.leading.real * r.t[pos]), "--", color=c, lw=0.6)
    for ax, title in zip(axes, ("energy (Chu)", "kinetic (+0.01 × energy weights of φ', T')")):
        ax.set_ylim(1e-2, None)
        ax.set_xlabel("t (h/U_w)")
        ax.set_ylabel("G(t)")
        ax.set_title(f"k_x = 0, cos/sin family, {title}; dashed: exp(Re ω0 t)", fontsize=8)
        ax.legend(fontsize=7)
    save(fig, "growth_curves")


def fig_optimal():
    section("Optimal perturbation, φ0 = 0.3, e = 0.6, H = 100, k_x = 0")
    r = transient_growth(sb.USF(0.3, 0.6, 100), None, modes="L1", N=64)
    print(f"G_max = {r.G_max:.5g} at t_max = {r.t_max:.5g}; converged {r.converged} "
          f"(resolution {r.resolution:.2g}, modes {r.mode_convergence:.2g})")
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.4), sharey=True)
    r.plot_optimal(axes)
    fig.suptitle(f"optimal initial perturbation and its response (energy norm; G_max = {r.G_max:.3g})", fontsize=9)
    save(fig, "optimal")


def fig_unbounded(quick):
    section("Where G is not bounded: the Dufour flux through the ∂T'/∂y = 0 wall")
    st, off = sb.USF(0.4, 0.6, 20), sb.USF(0.4, 0.6, 20, effects={"dufour": False})
    Ns = [32, 48, 64, 96] if quick else [32, 48, 64, 96, 128]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    print("| N | G(1), all modes, Dufour on | G(20) | G(1), Dufour off | G(20) |")
    print("|---|---|---|---|---|")
    on, of = [], []
    for N in Ns:
        a = modal_basis(st, N, 0.0, energy_norm(st), "all")[0].growth([1.0, 20.0])
        b = modal_basis(off, N, 0.0, energy_norm(off), "all")[0].growth([1.0, 20.0])
        on.append(a)
        of.append(b)
        print(f"| {N} | {a[0]:.4g} | {a[1]:.4g} | {b[0]:.6g} | {b[1]:.6g} |")
    on, of = np.array(on), np.array(of)
    axes[0].loglog(Ns, on[:, 0], "o-", label="Dufour on, t = 1")
    axes[0].loglog(Ns, on[:, 1], "s-", label="Dufour on, t = 20")
    axes[0].loglog(Ns, of[:, 0], "o--", label="Dufour off, t = 1")
    axes[0].loglog(Ns, on[0, 0] * (np.array(Ns) / Ns[0]) ** 3, "k:", lw=0.8, label="∝ N³")
    axes[0].set_xlabel("N")
    axes[0].set_ylabel("G(t) over every discrete mode")
    axes[0].legend(fontsize=7)
    axes[0].set_title("φ0 = 0.4, e = 0.6, H = 20, k_x = 0", fontsize=8)
    spec = solve(st, 128)
    nrm = energy_norm(st)
    betas = [2, 5, 10, 20, 30, 40, 50, 60]
    t = np.concatenate([[0.0], np.geomspace(1e-3, 200, 300)])
    g_l1, g_w = [], []
    print("\n| β_max | G_max, cos/sin modes β ≤ β_max | with the two wall modes |")
    print("|---|---|---|")
    for bm in betas:
        sel = (spec.family == "L1") & (spec.beta <= bm)
        selw = sel | (spec.family == "wall")
        g1 = ModalBasis.from_modes(spec._pencil, nrm, spec.eigenvalues[sel], spec._vectors[:, sel]).growth(t).max()
        g2 = ModalBasis.from_modes(spec._pencil, nrm, spec.eigenvalues[selw], spec._vectors[:, selw]).growth(t).max()
        g_l1.append(g1)
        g_w.append(g2)
        print(f"| {bm} | {g1:.6g} | {g2:.6g} |")
    axes[1].loglog(betas, g_l1, "o-", label="cos/sin modes (L1)")
    axes[1].loglog(betas, g_w, "s-", label="cos/sin + wall modes")
    tail = np.array([b for b in betas if b >= 30])
    axes[1].loglog(tail, g_w[-1] * (tail / betas[-1]) ** 1.5, "k:", lw=0.8, label="∝ β_max^1.5")
    axes[1].set_xticks(betas, [str(b) for b in betas])
    axes[1].xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    axes[1].set_xlabel("β_max (N = 128)")
    axes[1].set_ylabel("G_max")
    axes[1].legend(fontsize=7)
    axes[1].set_title("same state: growth on the modes kept", fontsize=8)
    save(fig, "unbounded")
    print("\nk_x = 1, resolved modes (all resolved, crosscheck off): G_max against N")
    print("| N | K | G_max Dufour on | G_max Dufour off |")
    print("|---|---|---|---|")
    for N in ([64, 96] if quick else [64, 96, 128, 160]):
        a = transient_growth(st, None, kx=1.0, N=N, check=False, crosscheck=False)
        b = transient_growth(off, None, kx=1.0, N=N, check=False, crosscheck=False)
        print(f"| {N} | {a.n_modes} | {a.G_max:.6g} | {b.G_max:.7g} |")


def fig_maps(quick):
    section("G_max over (H, φ0), k_x = 0, cos/sin family")
    phi = np.linspace(0.02, 0.8, 14 if quick else 40)
    H = np.geomspace(2, 3000, 12 if quick else 40)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, e in zip(axes, (0.6, 0.9)):
        t0 = time.time()
        m = growth_map_H_phi(phi, H, e=e)
        m.plot(ax, vmax=3)
        ax.set_title(f"e = {e}: log10 G_max, energy norm (grey: linearly unstable)", fontsize=8)
        print(f"e = {e} ({time.time() - t0:.0f} s): stable points {m.stable.sum()}/{m.stable.size}, "
              f"G >= 10 at {m.amplifies(10).sum()}, G >= 100 at {m.amplifies(100).sum()}")
        for j in range(0, phi.size, max(1, phi.size // 8)):
            col = m.G_max[:, j]
            h10 = H[np.argmax(m.amplifies(10)[:, j])] if m.amplifies(10)[:, j].any() else None
            h100 = H[np.argmax(m.amplifies(100)[:, j])] if m.amplifies(100)[:, j].any() else None
            stab = H[m.stable[:, j]]
            print(f"  φ0 = {phi[j]:.3f}: stable up to H = {stab.max() if stab.size else 0:.4g}, "
                  f"G = 10 from H ≈ {h10}, 100 from H ≈ {h100}; max stable G {np.max(col[m.stable[:, j]], initial=1):.4g}")
    save(fig, "map_H_phi")

    section("G_max over (k_x, H), φ0 = 0.3, e = 0.6 (resolved modes; k_x = 0: cos/sin family)")
    kx = np.array([0.0, 0.03, 0.1, 0.3, 1.0, 3.0] if not quick else [0.0, 0.1, 1.0])
    Hs = np.array([10.0, 20.0, 50.0, 100.0] if not quick else [10.0, 50.0])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, eff, title in zip(axes, ({}, {"dufour": False}), ("all terms", "Dufour off")):
        t0 = time.time()
        m = growth_map_kx_H(kx, Hs, phi=0.3, e=0.6, effects=eff, tol=1e-2)
        print(f"{title} ({time.time() - t0:.0f} s):")
        print("| kx \\ H | " + " | ".join(f"{h:g}" for h in Hs) + " |")
        print("|---" * (Hs.size + 1) + "|")
        for i, k in enumerate(kx):
            cells = [f"{m.G_max[i, j]:.4g}" + ("" if m.extra["converged"][i, j] else
                                               f" (±{m.extra['mode_convergence'][i, j]:.1g})") for j in range(Hs.size)]
            print(f"| {k:g} | " + " | ".join(cells) + " |")
        X, Y = np.meshgrid(np.arange(kx.size), Hs, indexing="ij")
        pm = ax.pcolormesh(X, Y, np.log10(m.G_max), shading="nearest", cmap="magma_r", vmin=0, vmax=1.2)
        for i in range(kx.size):
            for j in range(Hs.size):
                mark = "" if m.extra["converged"][i, j] else "*"
                ax.text(i, Hs[j], f"{m.G_max[i, j]:.2f}{mark}", ha="center", va="center", fontsize=7,
                        color="k" if np.log10(m.G_max[i, j]) < 0.7 else "w")
        ax.set_xticks(np.arange(kx.size), [f"{k:g}" for k in kx])
        ax.set_yscale("log")
        ax.set_xlabel("k_x")
        ax.set_ylabel("H")
        ax.set_title(f"φ0 = 0.3, e = 0.6, {title}: G_max (* not converged to 1e-2)", fontsize=8)
        plt.colorbar(pm, ax=ax, label="log10 G_max")
    save(fig, "map_kx_H")


def fig_pseudospectra(quick):
    section("Pseudospectra, φ0 = 0.3, e = 0.6, H = 50")
    st = sb.USF(0.3, 0.6, 50)
    n = 60 if quick else 120
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, kx, modes in zip(axes, (0.0, 1.0), ("L1", "resolved")):
        re = np.linspace(-1.0, 0.2, n)
        im = np.linspace(-0.8, 0.8, n) if kx == 0 else np.linspace(-0.2, 1.2, n)
        t0 = time.time()
        ps = pseudospectrum(st, re, im, kx=kx, modes=modes, N=96)
        k = kreiss_constant(ps.basis, n_re=16, n_im=9)
        print(f"k_x = {kx}, modes {modes}: {time.time() - t0:.1f} s, numerical abscissa {ps.abscissa:.4g}, "
              f"spectral abscissa {ps.spectral_abscissa:.4g}, Kreiss lower bound {k['kreiss']:.4g} at z = "
              f"{k['z']:.3g}, dense-SVD points {ps.exact_points}")
        ps.plot(ax, levels=np.arange(-4, 0.5, 0.5))
        ax.set_title(f"k_x = {kx} ({modes}): log10 ε, energy norm", fontsize=8)
    save(fig, "pseudospectra")


def subcritical():
    section("The subcritical window of docs/simulation.md (H = 20, e = 0.6)")
    print("| φ0 | ω0 (β = 1) | G_max | t_max | κ(ω0) | G(t) at t = 1/|ω0| |")
    print("|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for phi in (0.40, 0.43, 0.432, 0.433, 0.434):
        st = sb.USF(phi, 0.6, 20)
        r = transient_growth(st, None, modes="L1", N=64)
        tw = 1 / abs(r.leading.real)
        g = r.basis.growth([tw])[0]
        print(f"| {phi} | {r.leading.real:.4g} | {r.G_max:.5g} | {r.t_max:.4g} | {r.eigenvalue_condition:.4g} | {g:.4g} |")
        pos = r.t > 0
        ax.loglog(r.t[pos], r.G[pos], label=f"φ0 = {phi}")
    ax.set_ylim(1e-2, 10)
    ax.set_xlabel("t (h/U_w)")
    ax.set_ylabel("G(t), energy norm")
    ax.set_title("H = 20, e = 0.6, k_x = 0 (cos/sin family): bistable window 0.4325–0.4349", fontsize=8)
    ax.legend(fontsize=7)
    save(fig, "subcritical")
    best = reduced_optimum(sb.USF(0.433, 0.6, 20))
    print(f"exact 4x4 check at φ0 = 0.433: G_max = {best['G_max']:.6g}, t_max = {best['t_max']:.5g}, β = {best['beta']}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", nargs="*", default=None, help="sections: definiteness growth optimal subcritical "
                    "pseudospectra unbounded maps")
    args = ap.parse_args()
    FIG.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    sections = {"definiteness": lambda: fig_definiteness(args.quick), "growth": lambda: fig_growth_curves(args.quick),
                "optimal": fig_optimal, "subcritical": subcritical,
                "pseudospectra": lambda: fig_pseudospectra(args.quick), "unbounded": lambda: fig_unbounded(args.quick),
                "maps": lambda: fig_maps(args.quick)}
    for name, run in sections.items():
        if args.only is None or name in args.only:
            run()
    print(f"\ntotal {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
