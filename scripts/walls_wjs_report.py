"""Wang, Jackson & Sundaresan's "new mode": does a mode with no unbounded
analogue take over beyond some thickness, its growth rate peaking there?
(sink walls JJ(0.5, 0.7), φ0 = 0.42, e = 0.6)

    python scripts/walls_wjs_report.py [--figure-only]

With the paper's χ (Torquato's, a slope jump at φ_f = 0.69) the sink walls'
steady states end where the dense wall layer reaches φ_f (H ≈ 38.8 here), so
the question cannot be followed in width.  The same question with a χ that
has no freezing point — Henderson's fluid branch everywhere (``pair:
henderson``; it equals Torquato's below φ_f and, like the χ of Lun et al. that
WJS used, is analytic; in the wall factor B = K_d (φ/φ_c) χ the closure's
φ_c is then 1, not 0.82) — lets the family of steady states continue.  At
each width: the resolved Couette state (continued from the previous width),
``streamwise_dominant`` over k_x ∈ [0, 1] (64 points, every point resolved
at N and N_check, maxima polished, the winner solved with the cross-check),
the k_x = 0 mode, the least stable travelling wave on the grid and the
densest point of the state.  Writes docs/walls_wjs_data.json and
docs/figures/walls_wjs.png, then re-renders docs/walls.md.  About 20
CPU-minutes, serial (the widest channels need N ≈ 100).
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
DATA = ROOT / "docs" / "walls_wjs_data.json"
E, PHI, SINK = 0.6, 0.42, (0.5, 0.7)
KX_MAX, N_KX = 1.0, 64
WIDTHS = {"torquato": np.arange(20.0, 40.0, 2.0), "henderson": np.arange(20.0, 68.0, 2.0)}
LABELS = {"torquato": "Torquato's chi (the paper's; kink at phi_f = 0.69)",
          "henderson": "Henderson's chi (no freezing point)"}


def model_of(name):
    import shearband_spectral as sb
    return sb.closure("gdl-disks") if name == "torquato" else sb.closure("gdl-disks", pair="henderson")


def scan(name):
    import shearband_spectral as sb
    from shearband_spectral.analysis.couette import CouetteError
    from shearband_spectral.analysis.wall_stability import resolved_couette
    walls, model = sb.johnson_jackson(*SINK), model_of(name)
    rows, prev = [], None
    for H in WIDTHS[name]:
        t0 = time.perf_counter()
        row = {"chi": name, "H": float(H)}
        try:
            st = resolved_couette(PHI, E, float(H), walls, model, start=prev)
        except CouetteError as exc:
            rows.append({**row, "status": "no steady state", "note": str(exc).split(";")[0]})
            break
        if not st.resolved:
            rows.append({**row, "status": "base state unresolved", "drift": float(st.drift)})
            break
        prev = st
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = sb.streamwise_dominant(st, kx_max=KX_MAX, n_kx=N_KX)
        ok = r.resolved
        kx, g = r.kx_grid[ok], r.omega_grid[ok]
        wave = np.abs(g.imag) > 1e-8 * max(abs(r.banding.omega.real), 1e-12)
        j = int(np.argmax(np.where(wave, g.real, -np.inf))) if wave.any() else None
        row.update(status="ok" if r.ok else "unchecked", kind=r.kind, winner=[float(r.omega.real),
                   float(r.omega.imag)], kx=float(r.kx), k0=float(r.banding.omega.real),
                   wave=None if j is None else [float(kx[j]), float(g[j].real), float(g[j].imag)],
                   phase_speed=None if np.isnan(r.phase_speed) else float(r.phase_speed),
                   phi_max=float(st.fields["phi"].max()), state_N=int(st.N), N=int(r.N), notes=r.notes,
                   seconds=time.perf_counter() - t0)
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def figure(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(14, 4.4))
    style = {"torquato": ("tab:blue", "o"), "henderson": ("tab:red", "s")}
    for name in ("henderson", "torquato"):
        rows = [r for r in data["rows"] if r["chi"] == name and r["status"] == "ok"]
        if not rows:
            continue
        c, m = style[name]
        H = np.array([r["H"] for r in rows])
        ax.plot(H, [r["k0"] for r in rows], "--", color=c, marker=m, mfc="none", ms=5,
                label=f"$k_x = 0$ mode, {LABELS[name]}")
        ax.plot(H, [r["winner"][0] for r in rows], "-", color=c, marker=m, ms=5,
                label=f"supremum over $k_x$, {LABELS[name]}")
        waves = [r for r in rows if r["kind"] in ("travelling", "stationary")]       # k_x > 0 winners only
        bx.plot([r["H"] for r in waves], [r["kx"] for r in waves], "-", color=c, marker=m, ms=5, label=LABELS[name])
        cx.plot(H, [r["phi_max"] for r in rows], "-", color=c, marker=m, ms=5, label=LABELS[name])
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("channel width $H$ (particle diameters)")
    ax.set_ylabel(r"growth rate $\omega_r$ (units of $U_w/h$)")
    ax.set_title("the leading growth rate against the width", fontsize=10)
    ax.legend(fontsize=7)
    bx.set_yscale("log")
    bx.set_xlabel("channel width $H$ (particle diameters)")
    bx.set_ylabel(r"winning $k_x$ (units of $1/h$)")
    bx.set_title("where a $k_x > 0$ wave wins (a travelling wall wave)", fontsize=10)
    bx.legend(fontsize=7, loc="upper left")
    cx.axhline(0.69, color="k", ls=":", lw=1, label=r"$\phi_f = 0.69$ (Torquato's kink)")
    cx.axhline(0.82, color="0.4", ls="--", lw=1, label=r"$\phi_c = 0.82$ (random close packing)")
    cx.set_xlabel("channel width $H$ (particle diameters)")
    cx.set_ylabel(r"densest solid fraction $\phi_{max}$ (at the walls)")
    cx.set_title("how dense the wall layer gets", fontsize=10)
    cx.legend(fontsize=7, loc="lower right")
    fig.suptitle(f"sink walls JJ(specularity {SINK[0]:g}, $e_w$ = {SINK[1]:g}), $\\phi_0$ = {PHI:g}, $e$ = {E:g}; "
                 "closure gdl-disks (d=2) with two pair correlations", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    import shearband_spectral as sb
    if "--figure-only" in sys.argv:
        figure(json.loads(DATA.read_text()), FIG / "walls_wjs.png")
        return
    t0 = time.perf_counter()
    rows = scan("torquato") + scan("henderson")
    data = {"closure": "gdl-disks", "e": E, "phi": PHI, "sink": list(SINK), "kx_max": KX_MAX, "n_kx": N_KX,
            "rows": rows, "seconds": time.perf_counter() - t0, "version": sb.__version__}
    sys.path.insert(0, str(Path(__file__).parent))
    import walls_record
    walls_record.publish(DATA, data, figure, FIG / "walls_wjs.png")
    print(f"done in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
