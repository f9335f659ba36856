"""k_x ≠ 0 about the Couette state between Johnson–Jackson walls: does a
streamwise-varying mode beat the k_x = 0 one?  (gdl-disks, e = 0.6)

    python scripts/walls_streamwise_report.py [--figure-only]

At a few (φ0, H), for the sink walls JJ(0.5, 0.7), the balanced walls
JJ(0.5, e_w*(φ0)) of docs/walls.md and the idealized zero-heat-flux walls (the
USF, the JJ(∞, 1) limit), ``streamwise_dominant`` over k_x ∈ [0, 3] (64-point
mixed grid; every grid point resolved at N and N_check, the winner solved
again with the cross-check against the second discretization).  Writes
docs/walls_streamwise_data.json and docs/figures/walls_streamwise.png, then
re-renders docs/walls.md (``walls_record.render`` quotes the data).  About
5 CPU-minutes, serial.
"""
from __future__ import annotations

import json
import os
import sys
import time
import warnings
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG = ROOT / "docs" / "figures"
E, SPEC, SINK_EW = 0.6, 0.5, 0.7
KX_MAX, N_KX = 3.0, 64
POINTS = [(0.5, 16.0), (0.5, 20.0), (0.45, 30.0), (0.42, 36.0), (0.5, 40.0)]
PICTURE = (0.45, 30.0)            # the state whose growth curves and winning mode the figure shows
WALL_NAMES = ("idealized", "balanced", "sink")


def walls_for(name, phi):
    import shearband_spectral as sb
    from shearband_spectral.analysis.wall_stability import balanced_restitution
    if name == "sink":
        return sb.johnson_jackson(SPEC, SINK_EW)
    return sb.johnson_jackson(SPEC, balanced_restitution(phi, E, SPEC))


def state_for(name, phi, H):
    import shearband_spectral as sb
    from shearband_spectral.analysis.wall_stability import resolved_couette
    if name == "idealized":
        return sb.USF(phi, E, H, thermal_wall="flux")
    return resolved_couette(phi, E, H, walls_for(name, phi))


def point(name, phi, H):
    from shearband_spectral.analysis.couette import CouetteError
    import shearband_spectral as sb
    t0 = time.perf_counter()
    row = {"walls": name, "phi": phi, "H": H}
    try:
        st = state_for(name, phi, H)
    except CouetteError as exc:
        return {**row, "status": "no steady state", "note": str(exc).split(";")[0], "seconds": time.perf_counter() - t0}
    if name != "idealized":
        row.update(walls_label=st.walls.label(), state_N=int(st.N), drift=float(st.drift),
                   resolved=bool(st.resolved), slip=float(st.slip[1]))
        if not st.resolved:
            return {**row, "status": "base state unresolved", "seconds": time.perf_counter() - t0}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = sb.streamwise_dominant(st, kx_max=KX_MAX, n_kx=N_KX)
    grid_ok = r.resolved
    kx, g = r.kx_grid[grid_ok], r.omega_grid[grid_ok]
    j = int(np.argmax(g.real))
    row.update(status="ok" if r.ok else "unchecked", kind=r.kind, omega=[r.omega.real, r.omega.imag], kx=r.kx,
               phase_speed=None if np.isnan(r.phase_speed) else float(r.phase_speed), N=int(r.N),
               k0=[float(r.banding.omega.real), float(r.banding.omega.imag)], long_wave=bool(r.long_wave_limit),
               crosscheck=None if r.spectrum is None else float(r.spectrum.crosscheck),
               best_positive=[float(kx[j]), float(g[j].real), float(g[j].imag)], notes=r.notes,
               ratio=float(r.omega.real / r.banding.omega.real) if r.banding.omega.real > 0 else None,
               kx_grid=r.kx_grid.tolist(), growth_grid=r.omega_grid.real.tolist(), resolved_grid=r.resolved.tolist(),
               seconds=time.perf_counter() - t0)
    if (phi, H) == PICTURE and r.spectrum is not None and len(r.spectrum):
        i = int(np.argmin(np.abs(r.spectrum.eigenvalues - r.omega)))
        y = np.linspace(-0.5, 0.5, 121)
        ef = r.spectrum.eigenfunction(i)(y)
        row["mode"] = {"y": y.tolist(), **{f: [np.real(ef[f]).tolist(), np.imag(ef[f]).tolist()]
                                          for f in ("phi", "u", "v", "T")}}
        if name != "idealized":
            row["base"] = {f: st.profiles[f](y).tolist() for f in ("phi", "T")}
            from shearband_spectral.analysis.streamwise_sweep import track
            small = [1e-4, 3e-4, 1e-3]
            w, ok = track(st, small, r.N)
            row["small_kx"] = [[k, x.real, x.imag, bool(o)] for k, x, o in zip(small, w, ok)]
    print(f"{name:10s} phi={phi:g} H={H:g}: {row.get('kind', row['status'])} {row.get('omega')} "
          f"k_x={row.get('kx')} (k_x = 0: {row.get('k0')}) {row['seconds']:.1f} s", flush=True)
    return row


def figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from shearband_spectral._io import save_figure
    colours = {"idealized": "k", "balanced": "tab:green", "sink": "tab:blue"}
    labels = {"idealized": "idealized (no slip, zero heat flux: the USF)",
              "balanced": rf"balanced JJ ($\varphi'$ = {SPEC:g}, $e_w = e_w^*$)",
              "sink": rf"sink JJ ($\varphi'$ = {SPEC:g}, $e_w$ = {SINK_EW:g})"}
    at = [r for r in rows if (r["phi"], r["H"]) == PICTURE and r["status"] in ("ok", "unchecked")]
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [1.25, 1.1, 0.8]})
    for r in at:
        kx, g = np.array(r["kx_grid"]), np.array(r["growth_grid"])
        ok = np.array(r["resolved_grid"], bool)
        ax.plot(kx[ok], g[ok], "-", color=colours[r["walls"]], lw=1.6, label=labels[r["walls"]])
        ax.plot([kx[ok][0] / 2], [r["k0"][0]], "<", color=colours[r["walls"]], ms=8)
    ax.plot([], [], "<", color="0.4", label=r"its $k_x = 0$ mode (drawn at the left edge)")
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1e-5)
    ax.set_xlabel(r"streamwise wavenumber $k_x$ (units of $1/h$)")
    ax.set_ylabel(r"leading growth rate $\omega_r$ (units of $U_w/h$; symmetric log)")
    ax.set_title(rf"leading growth rate over $k_x$, $\phi_0$ = {PICTURE[0]:g}, $e$ = {E:g}, $H$ = {PICTURE[1]:g}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    ax.grid(alpha=0.3)
    sink = next((r for r in at if r["walls"] == "sink" and "mode" in r), None)
    if sink is not None:
        m, y = sink["mode"], np.array(sink["mode"]["y"])
        q = {f: np.array(m[f][0]) + 1j * np.array(m[f][1]) for f in ("phi", "u", "v", "T")}
        kx = sink["kx"]
        x = np.linspace(0, 2 * np.pi / kx, 97)
        ph = np.exp(1j * kx * x)[None, :]
        dens = np.real(q["phi"][:, None] * ph)
        dens /= np.max(np.abs(dens))
        mesh = bx.pcolormesh(x, y, dens, cmap="RdBu_r", vmin=-1, vmax=1, shading="auto")
        fig.colorbar(mesh, ax=bx, shrink=0.85, label=r"density perturbation $\phi'$ (normalised)")
        U, V = np.real(q["u"][:, None] * ph), np.real(q["v"][:, None] * ph)
        big = max(np.max(np.abs(U)), np.max(np.abs(V)))
        bx.quiver(x[::8], y[::10], (U / big)[::10, ::8], (V / big)[::10, ::8], scale=12, width=0.004)
        bx.set_xlabel(r"streamwise position $x/h$ (one wavelength; $x$ compressed)")
        bx.set_ylabel(r"wall-normal position $y/h$")
        w = sink["omega"]
        bx.set_title(rf"sink walls' winner: $\omega$ = {w[0]:.3e} {w[1]:+.3e}i at $k_x$ = {kx:.3g}" "\n"
                     rf"(phase speed {sink['phase_speed']:+.3f} $U_w$; arrows: $(u', v')$)", fontsize=9)
        for f, c, lab in (("phi", "tab:blue", r"$|\phi'|$"), ("T", "tab:red", r"$|T'|$"), ("u", "tab:green", r"$|u'|$"),
                          ("v", "tab:purple", r"$|v'|$")):
            a = np.abs(q[f])
            cx.plot(a / np.max(a), y, color=c, lw=1.5, label=lab)
        if "base" in sink:
            b = np.array(sink["base"]["phi"])
            cx.plot((b - b.min()) / np.ptp(b), y, "k--", lw=1, label=r"base $\phi_0(y)$ (rescaled to [0, 1])")
        cx.set_xlabel("amplitude across the channel (each normalised to 1)")
        cx.set_ylabel(r"wall-normal position $y/h$")
        cx.set_title("where the winning mode lives", fontsize=9)
        cx.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3)
        cx.grid(alpha=0.3)
    fig.suptitle(f"k_x ≠ 0 about the steady Couette state; closure gdl-disks (hard disks), e = {E:g}; walls: sink "
                 f"Johnson-Jackson (φ' = {SPEC:g}, e_w = {SINK_EW:g}), balanced Johnson-Jackson (φ' = {SPEC:g}, "
                 "e_w = e_w*), idealized", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def main():
    import shearband_spectral as sb
    if "--figure-only" in sys.argv:            # redraw from docs/walls_streamwise_data.json
        figure(json.loads((ROOT / "docs" / "walls_streamwise_data.json").read_text())["rows"],
               FIG / "walls_streamwise.png")
        return
    t0 = time.perf_counter()
    rows = [point(n, p, H) for p, H in POINTS for n in WALL_NAMES]
    from shearband_spectral.analysis.wall_stability import balanced_restitution
    data = {"closure": "gdl-disks", "e": E, "kx_max": KX_MAX, "n_kx": N_KX, "picture": list(PICTURE),
            "balanced_e_w": {str(p): balanced_restitution(p, E, SPEC) for p in sorted({p for p, _ in POINTS})},
            "sink": [SPEC, SINK_EW], "rows": rows, "seconds": time.perf_counter() - t0, "version": sb.__version__}
    sys.path.insert(0, str(Path(__file__).parent))
    import walls_record
    walls_record.publish(ROOT / "docs" / "walls_streamwise_data.json", data, lambda d, path: figure(d["rows"], path),
                         FIG / "walls_streamwise.png")
    print(f"done in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
