"""A different wall at each side: where does an asymmetric shear cell band?
(gdl-disks, e = 0.6)

    python scripts/walls_pair_report.py [--figure-only]

Pairs (bottom | top, ``sb.wall_pair``) of the walls of docs/walls.md: the
idealized zero-flux wall, the source wall JJ(0.5, 0.95) and the sink wall
JJ(0.5, 0.7).  For each pair: the critical width H_c at φ0 = 0.42 … 0.55
(``critical_width``: scan and Brent, each state continued from the previous
width, every growth rate from a resolved state and a checked solve), the base
state and the leading k_x = 0 mode at (0.45, 0.6, 16), and where that mode
lives (the share of ∫|φ'|² dy in the upper half, the sink side).  Writes
docs/walls_pair_data.json and docs/figures/walls_pair.png, then re-renders
docs/walls.md.  About 5 CPU-minutes on 2 workers.
"""
from __future__ import annotations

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
DATA = ROOT / "docs" / "walls_pair_data.json"
E = 0.6
PHIS = (0.42, 0.45, 0.5, 0.55)
PICTURE = (0.42, 12.0)
PAIRS = ("idealized | sink", "source | sink", "idealized | source")


def walls_of(name):
    import shearband_spectral as sb
    one = {"idealized": sb.idealized("flux"), "source": sb.johnson_jackson(0.5, 0.95),
           "sink": sb.johnson_jackson(0.5, 0.7)}
    bottom, top = (one[w.strip()] for w in name.split("|"))
    return sb.wall_pair(bottom, top)


def critical(args):
    from shearband_spectral.analysis.wall_stability import critical_width
    name, phi = args
    t0 = time.perf_counter()
    r = critical_width(phi, E, walls_of(name), H_start=6.0, H_max=60.0)
    return {"pair": name, "phi": phi, "H_c": None if np.isnan(r["H_c"]) else float(r["H_c"]), "status": r["status"],
            "omega_error": r.get("omega_error"), "N": r.get("N"), "scan": [list(map(float, s)) for s in r["scan"]],
            "seconds": time.perf_counter() - t0}


def widest(args):
    """``streamwise_dominant`` at the widest width of a pair's critical-width scan (every k_x resolved,
    the winner cross-checked): what grows there, if the k_x = 0 mode does not."""
    import warnings
    import shearband_spectral as sb
    from shearband_spectral.analysis.wall_stability import resolved_couette
    name, phi, H = args
    st = resolved_couette(phi, E, H, walls_of(name))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = sb.streamwise_dominant(st, kx_max=1.0, n_kx=64)
    return {"pair": name, "phi": phi, "H": H, "kind": r.kind, "omega": [float(r.omega.real), float(r.omega.imag)],
            "kx": float(r.kx), "k0": float(r.banding.omega.real), "ok": bool(r.ok),
            "phase_speed": None if np.isnan(r.phase_speed) else float(r.phase_speed),
            "phi_max": float(st.fields["phi"].max())}


def picture(name):
    import shearband_spectral as sb
    from shearband_spectral.analysis.couette import energy_budget
    from shearband_spectral.analysis.wall_stability import leading_mode, resolved_couette
    phi, H = PICTURE
    st = resolved_couette(phi, E, H, walls_of(name))
    lm = leading_mode(st)
    y = np.linspace(-0.5, 0.5, 201)
    ef = lm.spectrum.eigenfunction(0)(y)
    d = np.abs(ef["phi"]) ** 2
    upper = float(np.trapezoid(d[y > 0], y[y > 0]) / np.trapezoid(d, y))
    P = st.profiles
    scale = np.max(np.abs(ef["phi"]))
    return {"pair": name, "walls": st.walls.label(), "omega": [float(lm.omega.real), float(lm.omega.imag)],
            "ok": bool(lm.ok), "N": int(lm.N), "state_N": int(st.N), "drift": float(st.drift),
            "residual": float(st.residual), "slip": list(st.slip), "wall_flux": list(st.wall_flux),
            "budget": float(energy_budget(st)["relative_error"]), "upper_share": upper, "y": y.tolist(),
            "phi": P["phi"](y).tolist(), "T": P["T"](y).tolist(), "u": P["u"](y).tolist(),
            "mode_phi": np.real(ef["phi"] * np.conj(ef["phi"][np.argmax(np.abs(ef["phi"]))]) / scale ** 2).tolist(),
            "T_usf": float(sb.USF(phi, E, H).T0)}


def figure(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(15, 4.3))
    colours = dict(zip(PAIRS, ("tab:blue", "tab:red", "tab:green")))
    for p in data["pictures"]:
        c = colours[p["pair"]]
        y = np.array(p["y"])
        axes[0].plot(p["phi"], y, color=c, label=p["pair"])
        axes[1].plot(np.array(p["T"]) / p["T_usf"], y, color=c, label=p["pair"])
        axes[2].plot(p["mode_phi"], y, color=c, label=f"{p['pair']}: $\\omega$ = {p['omega'][0]:+.2e}")
    for ax, lab in zip(axes[:3], (r"solid fraction $\phi$", r"$T/T_{USF}$",
                                  r"leading $k_x = 0$ mode: $\phi'$ (normalised, real)")):
        ax.set_xlabel(lab)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(r"wall-normal position $y$ (units of $h$; bottom wall at $-1/2$)")
    axes[0].set_title(f"base states at $\\phi_0$ = {PICTURE[0]:g}, $H$ = {PICTURE[1]:g}", fontsize=10)
    axes[1].set_title("temperature over the USF's", fontsize=10)
    axes[2].set_title("where the leading mode lives", fontsize=10)
    axes[0].legend(fontsize=7, title="walls: bottom | top", title_fontsize=7)
    axes[2].legend(fontsize=7)
    ax = axes[3]
    ideal = data["reference"]["idealized"]
    ax.plot(PHIS, [ideal[str(p)] for p in PHIS], "k--", marker="x", label="idealized | idealized (closed form)")
    for sym, mk in (("sink", "v"), ("source", "^")):
        ref = data["reference"].get(sym, {})
        pts = [(p, ref.get(str(p))) for p in PHIS if ref.get(str(p))]
        if pts:
            ax.plot(*zip(*pts), ":", color="0.4", marker=mk, label=f"{sym} | {sym}")
    for name in PAIRS:
        pts = [(r["phi"], r["H_c"]) for r in data["critical"] if r["pair"] == name and r["H_c"]]
        if pts:
            ax.plot(*zip(*pts), "-", color=colours[name], marker="o", label=f"{name}: $H_c$")
        # no H_c: the widest width of the scan with a steady state (the next one, 1.2x wider, had none)
        ends = [(r["phi"], r["scan"][-1][0]) for r in data["critical"] if r["pair"] == name and not r["H_c"]
                and r["scan"]]
        if ends:
            ax.plot(*zip(*ends), "--", color=colours[name], marker="o", mfc="none",
                    label=f"{name}: widest steady state (stable at $k_x = 0$)")
    ax.set_xlabel(r"mean solid fraction $\phi_0$")
    ax.set_ylabel(r"width $H$ (particle diameters)")
    ax.set_title("critical widths, and where the pairs' states end", fontsize=10)
    top = max(line.get_ydata().max() for line in ax.get_lines())
    ax.set_ylim(0, 1.75 * top)                   # room above the curves for the legend
    ax.legend(fontsize=6.5, loc="upper right")
    fig.suptitle(r"a different wall at each side (source JJ(0.5, $e_w$ = 0.95), sink JJ(0.5, $e_w$ = 0.7), "
                 f"idealized: no slip, zero heat flux); gdl-disks (d=2), e = {E:g}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _reference():
    """The symmetric walls' H_c from docs/walls_data.json (the same critical_width, one model on both walls)."""
    d = json.loads((ROOT / "docs" / "walls_data.json").read_text())
    out = {"idealized": {str(x["phi"]): x["H_c_idealized"] for x in d["critical_width"]}}
    for x in d["critical_width"]:
        out.setdefault(x["wall"], {})[str(x["phi"])] = x["H_c"]
    return out


def main():
    import shearband_spectral as sb
    if "--figure-only" in sys.argv:
        figure(json.loads(DATA.read_text()), FIG / "walls_pair.png")
        return
    t0 = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        crit = list(pool.map(critical, [(n, p) for n in PAIRS for p in PHIS]))
        pics = list(pool.map(picture, PAIRS))
        last = [(r["pair"], r["phi"], r["scan"][-1][0]) for r in crit if r["phi"] == PHIS[0] and r["scan"]]
        wide = list(pool.map(widest, last))
    data = {"closure": "gdl-disks", "e": E, "picture": list(PICTURE), "critical": crit, "pictures": pics, "widest": wide,
            "reference": _reference(), "seconds": time.perf_counter() - t0, "version": sb.__version__}
    sys.path.insert(0, str(Path(__file__).parent))
    import walls_record
    walls_record.publish(DATA, data, figure, FIG / "walls_pair.png")
    print(f"done in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
