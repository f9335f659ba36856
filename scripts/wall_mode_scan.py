"""Where the wall modes of the closed channel exist, what they look like and
whether one is ever the least stable mode: the numbers and figures of
docs/wall_modes.md (python scripts/wall_mode_scan.py [--quick]).

Over a dense (φ, e) grid of each GDL variant (φ ∈ (0, φ_c), e ∈ [0, 1), every
point where the USF exists) it
* enumerates the wall modes with the boundary determinant (operators.wall_modes,
  no closed form used) and compares them with ω_w = −φ0 p_φ/(λ + 2η);
* classifies the three roots σ_j at ω_w (waves through the channel vs wall
  layers, their wavelength / thickness in particle diameters);
* compares ω_w with the least stable L1 mode — ω^d over β ≥ 1 (the supremum of
  analysis.dominant, the accumulation point when not attained) and the β = 0
  thermal mode −a30 — at several widths H, and where ω_w lies above the
  accumulation point ω_∞ (μ < 0), finds the width H* below which it would lead.
Then it checks the width independence against the three discretizations and
draws the eigenfunctions.  Figures go to docs/figures/wall_modes_*.png.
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
import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.complete import complete_spectrum  # noqa: E402
from shearband_spectral.operators import determinant as det  # noqa: E402
from shearband_spectral.operators.supremum import dominant_over_widths  # noqa: E402
from shearband_spectral.operators.terms import slot_coefficients  # noqa: E402
from shearband_spectral.operators.wall_modes import momentum_degeneracy_rate, wall_modes  # noqa: E402

FIG = Path(__file__).resolve().parents[1] / "docs" / "figures"
VARIANTS = ("full", "kinetic", "collisional")
WIDTHS = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 100.0])
CLASSES = ["1 wave + 2 layers", "3 waves", "3 layers (1 monotone)", "3 monotone layers", "1 wave + 2 monotone"]


def root_class(sigma):
    s = np.asarray(sigma)
    wave = np.abs(s.real) < 1e-7 * np.abs(s)
    mono = ~wave & (np.abs(s.imag) < 1e-7 * np.abs(s))
    key = (int(wave.sum()), int(mono.sum()))
    return {(1, 0): 0, (3, 0): 1, (0, 1): 2, (0, 3): 3, (1, 2): 4}.get(key, -1)


def scan_variant(variant, n_phi, n_e):
    model = sb.GDL(variant)
    phi = np.linspace(0.005, model.phi_c - 0.001, n_phi)
    e = np.linspace(0.0, 0.995, n_e)
    P, E = np.meshgrid(phi, e, indexing="ij")
    f = model.coefficients(P, E)
    ok = (f.f2 > 0) & (f.f5 > 0)
    out = {k: np.full(P.shape, np.nan) for k in
           ("w_closed", "w_found", "count", "degeneracy", "w_inf", "thermal", "cls", "layer", "wave", "H_star")}
    out["lead"] = np.full(P.shape + (WIDTHS.size,), np.nan)
    states = sb.USF(np.where(ok, P, 0.5), np.where(ok, E, 0.5), 1.0, model)
    out["w_closed"] = np.where(ok, momentum_degeneracy_rate(states), np.nan)
    a = sb.dispersion_parts(states, 1)
    out["w_inf"] = np.where(ok, -a["a06"] / a["a16"], np.nan)
    out["thermal"] = np.where(ok, -a["a30"], np.nan)
    out["mu"] = np.where(ok, states.mu, np.nan)
    out["kappa"] = np.where(ok, states.kappa, np.nan)
    for i, j in zip(*np.nonzero(ok)):
        s = sb.USF(P[i, j], E[i, j], 10.0, model)
        modes = wall_modes(s)
        out["count"][i, j] = len(modes)
        if modes:
            m = modes[0]
            out["w_found"][i, j] = m.omega.real
            out["degeneracy"][i, j] = m.degeneracy
            out["cls"][i, j] = root_class(m.sigma)
            sig = m.sigma
            layer = np.abs(sig.real) >= 1e-7 * np.abs(sig)
            out["layer"][i, j] = 1 / np.min(sig.real[layer]) if layer.any() else np.nan
            out["wave"][i, j] = 2 * np.pi / np.max(np.abs(sig[~layer])) if (~layer).any() else np.nan
        w, _, _ = dominant_over_widths(P[i, j], E[i, j], WIDTHS, model)
        out["lead"][i, j] = np.maximum(w.real, out["thermal"][i, j])
        if modes and out["w_closed"][i, j] > out["w_inf"][i, j]:
            out["H_star"][i, j] = critical_width(s, modes[0].omega.real)
    return phi, e, ok, out


def critical_width(state, w_wall):
    """Width below which the wall mode would be the least stable: L1's β = 1
    (the least stable for narrow channels) falls below ω_w at q = π/H*."""
    q = np.geomspace(1.0, 1e5, 400)
    top = sb.eigenvalues_at_wavenumber(state.with_width(1.0), q)[:, 0].real
    below = np.nonzero(top < w_wall)[0]
    return np.pi / q[below[0]] if below.size else np.nan


def summarize(variant, phi, e, ok, o):
    has = o["count"] == 1
    rel = np.abs(o["w_found"] - o["w_closed"]) / np.abs(o["w_closed"])
    print(f"\n## {variant}: {int(ok.sum())} states of {ok.size} in the domain")
    print(f"  wall modes per state: {dict(zip(*np.unique(o['count'][ok], return_counts=True)))}")
    print(f"  |ω_found − ω_w|/|ω_w|: max {np.nanmax(rel[has]):.1e}; "
          f"wall_degeneracy max {np.nanmax(o['degeneracy']):.1e}")
    print(f"  ω_w range [{np.nanmin(o['w_closed']):.4g}, {np.nanmax(o['w_closed']):.4g}] (always < 0)")
    above = ok & (o["w_closed"] > o["w_inf"])
    print(f"  κ ≤ 0 (anti-diffusion: L1 unbounded above as q → ∞) at {int(np.sum(ok & (o['kappa'] <= 0)))} "
          f"states; μ < 0 at {int(np.sum(ok & (o['mu'] < 0)))}")
    print(f"  ω_w > ω_∞ at {int(above.sum())} states"
          + (f": φ ∈ [{P_(phi, above, 0).min():.4f}, {P_(phi, above, 0).max():.4f}],"
             f" e ∈ [{P_(e, above, 1).min():.3f}, {P_(e, above, 1).max():.3f}]" if above.any() else ""))
    for k, H in enumerate(WIDTHS):
        lead = o["lead"][..., k]
        win = ok & has & (o["w_found"] > lead)
        margin = np.nanmin(lead[ok & has] - o["w_found"][ok & has])
        print(f"  H = {H:g}: wall mode least stable at {int(win.sum())} states; "
              f"smallest (least stable L1 − ω_w) {margin:.3g}")
    if np.isfinite(o["H_star"]).any():
        print(f"  where ω_w > ω_∞ (and κ > 0) the wall mode would lead only for H < H*, "
              f"H* ≤ {np.nanmax(o['H_star']):.3g} diameters")
    cls = o["cls"][ok & has]
    print("  roots at ω_w: " + ", ".join(f"{CLASSES[c]} {100 * np.mean(cls == c):.1f} %" for c in range(5)
                                        if np.any(cls == c)))
    print(f"  layer thickness 1/Re σ: {np.nanmin(o['layer']):.3g} … {np.nanmax(o['layer']):.3g} diameters; "
          f"wavelength 2π/|σ|: {np.nanmin(o['wave']):.3g} … {np.nanmax(o['wave']):.3g} diameters")


def P_(axis, mask, k):
    idx = np.nonzero(mask)
    return axis[idx[k]]


def figure_maps(results):
    fig, ax = plt.subplots(3, 3, figsize=(14, 11.5), constrained_layout=True)
    cmap = matplotlib.colors.ListedColormap(["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"])
    for c, (variant, (phi, e, ok, o)) in enumerate(results.items()):
        ext = [e[0], e[-1], phi[0], phi[-1]]
        im = ax[0, c].imshow(np.log10(-o["w_found"]), origin="lower", aspect="auto", extent=ext, cmap="viridis")
        fig.colorbar(im, ax=ax[0, c], label="log10(−ω_w)")
        ax[0, c].set_title(f"{variant}: wall mode ω_w (hatched: ω_w > ω_∞)")
        ax[1, c].imshow(o["cls"], origin="lower", aspect="auto", extent=ext, cmap=cmap, vmin=-0.5, vmax=4.5,
                        interpolation="nearest")
        ax[1, c].set_title(f"{variant}: the three roots σ_j at ω_w")
        gap = o["lead"][..., 0] - o["w_found"]
        im = ax[2, c].imshow(np.log10(np.maximum(gap, 1e-16)), origin="lower", aspect="auto", extent=ext,
                             cmap="magma")
        fig.colorbar(im, ax=ax[2, c], label="log10(Re ω of least stable L1 − ω_w)")
        ax[2, c].set_title(f"{variant}: ω_w below the least stable L1 mode, H = 1")
        for r in range(3):
            above = np.where(ok & (o["w_closed"] > o["w_inf"]), 1.0, np.nan)
            ax[r, c].contourf(e, phi, above, levels=[0.5, 1.5], colors="none", hatches=["xxxx"])
            ax[r, c].contourf(e, phi, np.where(ok, np.nan, 1.0), levels=[0.5, 1.5], colors="0.6")
            ax[r, c].set_xlabel("e")
            ax[r, c].set_ylabel("φ")
    handles = [matplotlib.patches.Patch(color=cmap(k), label=CLASSES[k]) for k in range(5)]
    handles.append(matplotlib.patches.Patch(color="0.6", label="no USF (f2 ≤ 0)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=6, fontsize=9,
               title="roots at ω_w: waves (Re σ = 0) through the channel, layers (Re σ > 0) at the walls")
    fig.savefig(FIG / "wall_modes_map.png", dpi=110)
    plt.close(fig)


def width_independence():
    """ω_w from the determinant vs the resolved eigenvalues of three
    discretizations at several H; the residual of ω_w at H up to 1e4."""
    from shearband_spectral.operators.collocation import collocation_pencil
    from shearband_spectral.operators.dedalus_form import dedalus_eigs
    from shearband_spectral.operators.ultraspherical import ultraspherical_pencil
    from shearband_spectral.solvers.eig import dense_eigs
    s0 = sb.USF(0.22, 0.45, 9.0)
    w = wall_modes(s0)[0].omega.real
    rows = []
    for H in (1.0, 2.0, 5.0, 9.0, 20.0, 50.0):
        s = s0.with_width(H)
        N = 48 if H <= 20 else 72
        found = {}
        for name in ("ultraspherical", "collocation", "dedalus"):
            if name == "dedalus":
                lam = dedalus_eigs(s, N, sigma=0.01)[1]
            else:
                build = ultraspherical_pencil if name == "ultraspherical" else collocation_pencil
                lam = dense_eigs(build(s, N), 0.01)[0]
            d = np.sort(np.abs(lam - w) / abs(w))
            found[name] = d[:2]
        lead = complete_spectrum(s, 1).eigenvalues[0].real
        rows.append((H, N, found, lead))
    Hs = np.geomspace(0.5, 1e4, 40)
    eps = np.array([det.relative_residuals(det.symbol(s0.with_width(H)), [w, w], ["even", "odd"])[0].max()
                    for H in Hs])
    return w, rows, Hs, eps


def figure_width(w, rows, Hs, eps):
    s0 = sb.USF(0.22, 0.45, 9.0)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.4), constrained_layout=True)
    for name, mk in (("ultraspherical", "o"), ("collocation", "s"), ("dedalus", "^")):
        ax[0].semilogy([r[0] for r in rows], [max(r[2][name][1], 1e-17) for r in rows], mk,
                       label=f"{name}: 2nd nearest eigenvalue")
    ax[0].semilogy(Hs, np.maximum(eps, 1e-17), "k-", label="determinant: relative residual of ω_w")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("H (particle diameters)")
    ax[0].set_ylabel("|ω − ω_w| / |ω_w|")
    ax[0].set_title(f"(0.22, 0.45): the double eigenvalue ω_w = {w:.10f}")
    ax[0].legend(fontsize=8)
    lead = [complete_spectrum(s0.with_width(H), 1).eigenvalues[0].real for H in Hs]
    walls = [wall_modes(s0.with_width(H))[0].omega.real for H in Hs]
    ax[1].plot(Hs, walls, "k-", label="wall mode ω_w (boundary determinant, both parities)")
    ax[1].plot(Hs, lead, "-", label="least stable L1 mode")
    ax[1].axhline(sb.accumulation_point(s0), color="0.5", ls="--", label="accumulation point ω_∞ of L1")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("H (particle diameters)")
    ax[1].set_ylabel("ω")
    ax[1].legend(fontsize=8)
    fig.savefig(FIG / "wall_modes_width.png", dpi=110)
    plt.close(fig)


def figure_eigenfunctions(layer_state):
    fig, ax = plt.subplots(2, 3, figsize=(15, 7.5), constrained_layout=True)
    cases = [(sb.USF(0.22, 0.45, 9.0), "(0.22, 0.45), H = 9"), (sb.USF(0.22, 0.45, 50.0), "(0.22, 0.45), H = 50"),
             (layer_state, f"({float(layer_state.phi):.3g}, {float(layer_state.e):.3g}), H = "
                           f"{float(layer_state.H):g}: wall layers only")]
    for c, (s, title) in enumerate(cases):
        # the layer-only mode is drawn against the distance from the lower wall in diameters
        near_wall = c == 2
        y = -0.5 + np.linspace(0.0, 12.0, 1201) / float(s.H) if near_wall else np.linspace(-0.5, 0.5, 1201)
        x = (y + 0.5) * float(s.H) if near_wall else y
        cs = complete_spectrum(s, 1)
        w = cs.wall_modes[0].omega.real
        c_vT = float(slot_coefficients(s)[("v", "T", 1, True)])
        for r, parity in enumerate(("even", "odd")):
            ef = cs.wall_eigenfunction(0, parity)(y)
            scale = {"phi": float(s.phi), "u": 1.0, "v": 1.0, "T": float(s.T0)}
            big = max(np.max(np.abs(ef[f] / scale[f])) for f in ef)
            for f in ("phi", "u", "v", "T"):
                label = {"phi": "φ'/φ0", "u": "u'", "v": "v'", "T": "T'/T0"}[f]
                ax[r, c].plot(x, ef[f].real / scale[f] / big, label=label)
            # v' = c_vT/(H² ω_w) ∂T'/∂y for the whole mode
            dT = np.gradient(ef["T"].real, y)
            ax[r, c].plot(x, c_vT / (float(s.H) ** 2 * w) * dT / big, "k:", lw=1,
                          label="c_vT ∂T'/∂y / (H² ω_w)")
            ax[r, c].set_title(f"{title}, {parity}")
            ax[r, c].set_xlabel("(y + 1/2) H: diameters from the lower wall" if near_wall else "y")
        ax[0, c].legend(fontsize=7)
    fig.savefig(FIG / "wall_modes_eigenfunctions.png", dpi=110)
    plt.close(fig)


def main():
    global FIG
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="coarse grid (smoke run; figures to a temporary directory)")
    ap.add_argument("--figures", type=Path, default=None, help=f"figure directory (default {FIG})")
    args = ap.parse_args()
    if args.figures is not None:
        FIG = args.figures
    elif args.quick:
        import tempfile
        FIG = Path(tempfile.mkdtemp(prefix="wall_modes_"))
    n_phi, n_e = (20, 16) if args.quick else (120, 90)
    FIG.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    warnings.simplefilter("ignore", RuntimeWarning)
    results = {v: scan_variant(v, n_phi, n_e) for v in VARIANTS}
    print(f"# wall-mode scan, {n_phi} x {n_e} (φ, e) grid per variant, H = {list(WIDTHS)}, "
          f"{time.perf_counter() - t0:.0f} s")
    for v, r in results.items():
        summarize(v, *r)
    figure_maps(results)
    phi, e, ok, o = results["full"]
    pick = np.argwhere(ok & (o["cls"] == 2))
    i, j = pick[len(pick) // 2] if len(pick) else (0, 0)
    layer_state = sb.USF(phi[i], e[j], 60.0)
    w, rows, Hs, eps = width_independence()
    print("\n## width independence at (0.22, 0.45): ω_w =", repr(w))
    for H, N, found, lead in rows:
        print(f"  H = {H:5g} (N = {N}): " + ", ".join(f"{k} {v[0]:.1e}/{v[1]:.1e}" for k, v in found.items())
              + f"; least stable mode {lead:.6g}")
    print(f"  determinant residual of ω_w for H in [0.5, 1e4]: max {eps.max():.1e}")
    figure_width(w, rows, Hs, eps)
    figure_eigenfunctions(layer_state)
    m = wall_modes(layer_state)[0]
    print(f"\n## eigenfunction states: layer-only state {layer_state!r}: ω_w = {m.omega.real:.6g}, "
          f"σ = {np.round(m.sigma, 4)} (1/Re σ = {np.round(1 / m.sigma.real, 3)} diameters)")
    m = wall_modes(sb.USF(0.22, 0.45, 9))[0]
    print(f"  (0.22, 0.45): σ = {np.round(m.sigma, 4)}")
    print(f"\nfigures in {FIG}; total {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
