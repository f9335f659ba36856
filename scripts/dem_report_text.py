"""The text of docs/dem.md, generated from docs/dem_data.json (tables) with the findings written beside them."""
from __future__ import annotations

import numpy as np

CLOSURE_TOL = 0.05


def pm(v, e, digits=4):
    if v is None or e is None or not np.isfinite(v):
        return "–"
    return f"{v:.{digits}g} ± {e:.2g}"


def pct(x):
    return "–" if x is None or not np.isfinite(x) else f"{100 * x:+.1f} %"


def head(cols):
    return "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n"


def row(cells):
    return "| " + " | ".join(str(c) for c in cells) + " |\n"


def contact_section(c):
    s = head(["e", "t_c/Δt", "mean e error", "worst e error (4 contact phases)", "worst t_c error"])
    for r in c["collisions"]:
        s += row([r["e"], r["steps_per_contact"], f"{r['mean_de']:+.1e}", f"{r['max_de']:.1e}", f"{r['max_dtc']:.1e}"])
    s += "\n" + head(["t_c/Δt", "(E_end − E0)/E0", "max |E − E0|/E0"])
    for r in c["energy"]:
        s += row([r["steps_per_contact"], f"{r['drift']:+.1e}", f"{r['max']:.1e}"])
    return s


def eos_section(eos):
    s = head(["d", "φ", "closure Z", "Z at k d²/(mT) = 1e4", "4e4", "1.6e5", "hard-particle limit", "deviation",
              "in σ"])
    for r in sorted(eos, key=lambda r: (r["d"], r["phi"])):
        dev = r["Z"] / r["Z_theory"] - 1
        sig = (r["Z"] - r["Z_theory"]) / r["Z_err"]
        s += row([r["d"], r["phi"], f"{r['Z_theory']:.4f}"] + [pm(x["Z"], x["Z_err"]) for x in r["runs"]]
                 + [pm(r["Z"], r["Z_err"]), pct(dev), f"{sig:+.1f}"])
    return s


def convergence_section(conv):
    names = {"base": "base: N = 576, k d²/(mT) = 2e4, t_c/Δt = 50", "N256": "N = 256", "N1296": "N = 1296",
             "dt25": "t_c/Δt = 25", "dt100": "t_c/Δt = 100", "k10000": "k d²/(mT) = 1e4", "k40000": "4e4",
             "k160000": "1.6e5"}
    s = head(["run", "T", "T_local", "p", "τ", "τ/p", "N1/p", "softness", "flags"])
    for k, lab in names.items():
        r = conv[k]
        s += row([lab, pm(r["T"], r["T_err"]), pm(r.get("T_local"), r.get("T_local_err")), pm(r["p"], r["p_err"]),
                  pm(r["tau"], r["tau_err"]),
                  pm(r["friction"], r["friction_err"]), f"{r['N1'] / r['p']:.3f}", f"{r['softness']:.4f}",
                  r["problem"] or "–"])
    ex = conv["extrapolated"]
    s += row(["**hard-particle limit** (linear in softness, 3 stiffnesses)", pm(ex["T"], ex["T_err"]),
              pm(ex.get("T_local"), ex.get("T_local_err")), pm(ex["p"], ex["p_err"]), pm(ex["tau"], ex["tau_err"]), pm(ex["friction"], ex["friction_err"]),
              "", "0", f"χ² of the fit (1 dof): T {ex['T_chi2']:.1f}, τ/p {ex['friction_chi2']:.1f}"])
    return s


def grid_section(grid):
    s = head(["d", "(φ, e)", "T", "T_local", "p", "τ", "τ/p", "N1/p", "closure", "T", "p", "τ", "τ/p", "within 5 %"])
    summary = {}
    for r in grid:
        first = True
        for m, th in r["theory"].items():
            devs = {q: th[q] / r[q] - 1 for q in ("T", "p", "tau", "friction")}
            ok = [q for q, v in devs.items() if abs(v) <= CLOSURE_TOL]
            summary.setdefault(m, []).append((r, devs))
            lead = [r["d"], f"({r['phi']:g}, {r['e']:g})", pm(r["T"], r["T_err"]),
                    pm(r.get("T_local"), r.get("T_local_err")), pm(r["p"], r["p_err"]),
                    pm(r["tau"], r["tau_err"]), pm(r["friction"], r["friction_err"]),
                    f"{r['N1'] / r['p']:.3f}"] if first else [""] * 8
            s += row(lead + [m] + [pct(devs[q]) for q in ("T", "p", "tau", "friction")]
                     + [", ".join({"T": "T", "p": "p", "tau": "τ", "friction": "τ/p"}[q] for q in ok) or "none"])
            first = False
    return s, summary


def closure_summary(summary):
    lines = []
    for m, items in summary.items():
        counts = {q: sum(abs(d[q]) <= CLOSURE_TOL for _, d in items) for q in ("T", "p", "tau", "friction")}
        n = len(items)
        lines.append(f"- **{m}** ({n} points): within 5 % for T at {counts['T']}, p at {counts['p']}, τ at "
                     f"{counts['tau']}, τ/p at {counts['friction']} of them; T deviates by "
                     f"{min(d['T'] for _, d in items) * 100:+.0f} … {max(d['T'] for _, d in items) * 100:+.0f} %, "
                     f"τ/p by {min(d['friction'] for _, d in items) * 100:+.1f} … "
                     f"{max(d['friction'] for _, d in items) * 100:+.1f} %.")
    return "\n".join(lines) + "\n"


def onset_section(onset):
    s = head(["(φ, e)", "2H_c", "L", "L/2H_c", "N", "ω theory (n = 1)", "ω fitted", "L1: A1 at the end",
              "late A1", "noise A1", "theory", "particles", "agree"])
    for r in onset:
        fit = pm(r["omega"], r["omega_err"], 2) + f" (strain {r['fit_window'][0]:.0f}–{r['fit_window'][1]:.0f})" \
            if r["omega"] is not None and np.isfinite(r["omega"]) else f"none: seed in the noise by strain {r['fit_window'][1]:.0f}"
        s += row([f"({r['phi']:g}, {r['e']:g})", f"{2 * r['H_c']:.2f}", f"{r['L']:.3g}", f"{r['L_over_2Hc']:.2f}",
                  r["settings"]["box"]["N"], f"{r['omega_theory']:+.2e}", fit,
                  f"{r['amplitude_theory'][-1]:.3g}" if r.get("amplitude_theory") else "–", f"{r['late_amplitude']:.3f}",
                  f"{r['noise_floor']:.3f}", "bands" if r["predicted_bands"] else "none",
                  "bands" if r["bands"] else "none", "yes" if r["agrees"] else "**no**"])
    return s


def band_section(band):
    s = head(["(φ, e)", "2H_c", "L", "L/2H_c", "N", "strain", "band A1", "late A1", "noise A1",
              "late trend of ln A1 (per strain)", "band φ max / min", "particles φ max / min", "verdict"])
    for r in band:
        d = r["differences"]
        s += row([f"({r['phi']:.4g}, {r['e']:g})", f"{2 * r['H_c']:.2f}", f"{r['L']:.3g}", f"{r['L_over_2Hc']:.2f}",
                  r["settings"]["box"]["N"], f"{r['settings']['strain']:g}", f"{r['amplitude_theory']:.3f}",
                  f"{r['late_amplitude']:.3f}", f"{r['noise_floor']:.3f}", pm(r["trend"], r["trend_err"], 2),
                  f"{d['phi_max'][1]:.3f} / {d['phi_min'][1]:.3f}", f"{d['phi_max'][0]:.3f} / {d['phi_min'][0]:.3f}",
                  f"**{r['verdict']}**"])
    return s


def bench_section(data):
    s = head(["d", "N", "µs per particle-step", "particle-steps per second"])
    for r in data["bench"]:
        s += row([r["d"], r["N"], f"{r['us_per_particle_step']:.3f}", f"{1e6 / r['us_per_particle_step']:.2e}"])
    s += ("\nTime to one USF point with 1 % error bars, scaled from the runs above (the error falls as "
          "1/√(strain)): LAMMPS seconds × (relative error / 1 %)².\n\n")
    s += head(["run", "LAMMPS s", "T rel. error", "τ/p rel. error", "s to 1 % on T", "s to 1 % on τ/p"])
    runs = []
    if "convergence" in data:
        runs.append(("(0.5, 0.6) disks, N = 576, one stiffness (2e4)", data["convergence"]["base"]))
    for r in data.get("grid", []):
        runs.append((f"({r['phi']:g}, {r['e']:g}) {'disks' if r['d'] == 2 else 'spheres'}, N = 256, "
                     "hard-particle limit from 2 stiffnesses", r))
    for lab, r in runs:
        sec = r["lammps_seconds"]
        eT, ef = r["T_err"] / r["T"], r["friction_err"] / r["friction"]
        s += row([lab, f"{sec:.0f}", f"{100 * eT:.2f} %", f"{100 * ef:.2f} %", f"{sec * (eT / 0.01) ** 2:.0f}",
                  f"{sec * (ef / 0.01) ** 2:.0f}"])
    if "band" in data:
        tot = sum(r["lammps_seconds"] or 0 for r in data["band"])
        s += (f"\nThe band test: {len(data['band'])} boxes, {tot / 60:.0f} LAMMPS minutes in all "
              f"(largest: {max(r['settings']['box']['N'] for r in data['band'])} disks).\n")
    if "onset" in data:
        tot = sum(r["lammps_seconds"] or 0 for r in data["onset"])
        s += (f"\nThe onset test: {len(data['onset'])} boxes, {tot / 60:.0f} LAMMPS minutes in all "
              f"(largest: {max(r['settings']['box']['N'] for r in data['onset'])} disks).\n")
    return s


def page(data) -> str:
    from dem_report_prose import PROSE
    parts = [PROSE["intro"].format(lammps=data.get("lammps", "?"))]
    if "contact" in data:
        parts += ["## 1. The contact model\n\n", PROSE["contact"], contact_section(data["contact"]),
                  "\n![contact](figures/dem_contact.png)\n\n"]
    if "eos" in data:
        parts += ["## 2. Elastic equilibrium: the equation of state\n\n", PROSE["eos"], eos_section(data["eos"]),
                  PROSE.get("eos_after", ""), "\n![equation of state](figures/dem_eos.png)\n\n"]
    if "convergence" in data:
        parts += ["## 3. Convergence of one USF measurement\n\n", PROSE["convergence"],
                  convergence_section(data["convergence"]), PROSE.get("convergence_after", ""),
                  "\n![convergence](figures/dem_convergence.png)\n\n![series](figures/dem_series.png)\n\n"]
    if "grid" in data:
        table, summary = grid_section(data["grid"])
        parts += ["## 4. The USF rheology against every closure\n\n", PROSE["grid"], table, "\n",
                  closure_summary(summary), "\n", PROSE.get("grid_after", ""),
                  "\n![disks](figures/dem_usf_disks.png)\n\n![spheres](figures/dem_usf_spheres.png)\n\n"]
    if "onset" in data:
        n = len({(r["phi"], r["e"]) for r in data["onset"]})
        parts += ["## 5. The banding onset in a periodic shear box\n\n", PROSE["onset"], onset_section(data["onset"]),
                  "\n", PROSE.get("onset_after", ""), "\n"]
        parts += [f"![growth {j}](figures/dem_onset_growth_{j}.png)\n\n![profiles {j}](figures/dem_onset_profiles_{j}.png)\n\n"
                  for j in range(n)]
    parts += ["## 6. The bands themselves\n\n",
              PROSE["bands"].replace("{band_lammps}", data.get("lammps_by_study", {}).get("band", data.get("lammps", "?")))]
    if "band" in data:
        parts += [band_section(data["band"]), "\n", PROSE.get("bands_after", ""),
                  "\n![band amplitude](figures/dem_band_amplitude.png)\n\n"]
        parts += [f"![band profiles {j}](figures/dem_band_profiles_{j}.png)\n\n" for j in range(len(data["band"]))]
    if "bench" in data:
        parts += ["## 7. Cost\n\n", PROSE["bench"], bench_section(data), "\n", PROSE.get("bench_after", "")]
    parts += ["## Reproduce\n\n", PROSE["reproduce"]]
    return "".join(parts)
