"""The Markdown tables of the report (also spliced into docs/accuracy.md)."""
from __future__ import annotations

import numpy as np

from .analysis import by_path, goals
from .config import ALL_PATHS, STATE_LABEL, STATES
from .formatting import _num, fmt_e, fmt_mb, fmt_spread, fmt_t, md_table


def tables(a: dict, m: dict | None, fig_prefix: str) -> dict:
    conv, states, paths = a["conv"], a["states"], a["paths"]
    T = {}
    T["goals"] = md_table(["goal", "target", "measured", "met"],
                          [[g["goal"], g["target"], g["measured"], "**yes**" if g["met"] else "**no**"]
                           for g in goals(a)])
    for key, label in (("t_raw", "raw"), ("t_checked", "checked")):
        sfx = "" if key == "t_raw" else "_checked"
        body = []
        for p in paths:
            cells = [p]
            for s in states:
                r = next(x for x in a["tta"] if x["state"] == s and x["path"] == p)
                if not r[f"reached{sfx}"]:
                    bn = _num(r[f"best_N{sfx}"])
                    cells.append(f"never (best {fmt_e(r[f'best_err{sfx}'])}"
                                 + (f" at N={int(bn)})" if np.isfinite(bn) else ")"))
                    continue
                sp = r[f"speedup_{label}_vs_dedalus"]
                cells.append(f"N={int(r[f'N{sfx}'])}: {fmt_t(r[key])}" + (f" ({sp:.1f}×)" if np.isfinite(sp) else ""))
            body.append(cells)
        T[f"tta_{label}"] = md_table(["path"] + [STATE_LABEL[s] for s in states], body)
    race = a.get("race") or []
    for which in ("raw", "checked"):
        body = []
        for p in paths:
            cells = [p]
            for st in states:
                r = next((x for x in race if x["state"] == st and x["path"] == p and x["solve"] == which), None)
                if r is None:
                    cells.append("never")
                    continue
                sp = _num(r.get("speedup_median"))
                cells.append(f"N={int(r['N'])}: {fmt_t(r['t_median'])}"
                             + (f" ({sp:.1f}× [{r['speedup_min']:.1f}–{r['speedup_max']:.1f}])" if np.isfinite(sp)
                                else ""))
            body.append(cells)
        T[f"race_{which}"] = md_table(["path"] + [STATE_LABEL[x] for x in states], body) if race else ""
    # convergence: err_max6 at a few N
    Ns = [32, 64, 128, 256, 512]
    body = []
    for s in states:
        for p in paths:
            rs = {r["N"]: r for r in by_path(conv, s, p)}
            body.append([STATE_LABEL[s] if p == paths[0] else "", p]
                        + [fmt_e(rs[n]["err_max6"]) if n in rs else "" for n in Ns])
    T["convergence"] = md_table(["state", "path"] + [f"N={n}" for n in Ns], body)
    body = []
    for f in a["floors"]:
        cells = [STATE_LABEL[f["state"]], f["path"]]
        for tag in ("lead", "max6"):
            if np.isfinite(_num(f[f"plateau_N_from_{tag}"])):
                cells.append(f"{fmt_e(f[f'floor_{tag}'])} (N={int(f[f'plateau_N_from_{tag}'])}–"
                             f"{int(f[f'N_to_{tag}'])})")
            elif np.isfinite(_num(f[f"N_from_{tag}"])):
                cells.append(f"resolved at N={int(f[f'N_from_{tag}'])}, no plateau point ≤ 512")
            else:
                cells.append("not resolved")
        g = _num(f["growth_exponent"])
        cells.append(f"{g:.1f}" if np.isfinite(g) else
                     "flat (< 1e-12)" if np.isfinite(_num(f["plateau_N_from_lead"])) else "–")
        body.append(cells)
    T["floors"] = md_table(["state", "path", "round-off floor, leading (N range)",
                            "round-off floor, six leading (N range)", "leading error ∝ N^p on the plateau, p"], body)
    # cost on the easy state
    allN = sorted({r["N"] for r in conv if r["state"] == "easy"})
    showN = [n for n in (16, 32, 64, 128, 256, 512, 1024, 2048) if n in allN]
    body = []
    for p in paths:
        rs = {r["N"]: r for r in by_path(conv, "easy", p)}
        body.append([p, "raw"] + [fmt_t(rs[n]["t_raw_median"]) if n in rs else "" for n in showN])
        body.append(["", "checked"] + [fmt_t(rs[n].get("t_checked_median")) if n in rs else "" for n in showN])
        body.append(["", "peak traced MB"] + [f"{_num(rs[n].get('peak_traced_mb')):.2g}" if n in rs else ""
                                              for n in showN])
    T["cost"] = md_table(["path", ""] + [f"N={n}" for n in showN], body)
    body = []
    for p in paths:
        fr = {f["quantity"]: f for f in a["fits"] if f["path"] == p}
        cells = [p]
        for q in ("t_raw_median", "t_checked_median", "peak_traced_mb"):
            f = fr.get(q)
            cells.append(f"{f['exponent']:.2f} (N={int(f['N_min'])}–{int(f['N_max'])})" if f else "–")
        body.append(cells)
    T["fits"] = md_table(["path", "raw time ∝ N^p", "checked time ∝ N^p", "peak traced memory ∝ N^p"], body)
    body = []
    for r in a["default_path"]:
        body.append([r["solve"], int(r["N"]), int(r["size"]), fmt_spread(r, "t_raw"), fmt_spread(r, "t_checked"),
                     f"{fmt_mb(r['peak_traced_mb_raw'])} / {fmt_mb(r['peak_traced_mb_checked'])}",
                     " / ".join(fmt_mb(_num(r[f"rss_peak_mb_{w}"]) - _num(r[f"rss_baseline_mb_{w}"]))
                                for w in ("raw", "checked"))
                     + (f" (of {fmt_mb(np.nanmax([_num(r['rss_peak_mb_raw']), _num(r['rss_peak_mb_checked'])]))})"
                        if np.isfinite(_num(r['rss_peak_mb_raw'])) or np.isfinite(_num(r['rss_peak_mb_checked']))
                        else ""),
                     fmt_e(r["err_lead"])])
    dense = [r for r in a["default_path"] if str(r["solve"]).startswith("dense")]
    sparse = [r for r in a["default_path"] if not str(r["solve"]).startswith("dense")]

    def _line(rs):
        return ", ".join(f"{fmt_t(r['t_raw_median'])} (checked {fmt_t(r['t_checked_median'])}; peak RSS +"
                         f"{fmt_mb(_num(r['rss_peak_mb_raw']) - _num(r['rss_baseline_mb_raw']))} MB) at N = "
                         f"{int(r['N'])}" for r in rs)
    T["default_path_line"] = (("Default path at large N (reported, no target; easy state): dense solve "
                         + _line(dense) + "; k = 6 iterative solve " + _line(sparse)
                         + ". Details below.") if a["default_path"] else "")
    T["default_path"] = md_table(["solve", "N", "unknowns", "raw solve", "checked solve (N and 1.5 N)",
                            "peak traced MB raw / checked", "peak RSS increment MB raw / checked (total)",
                            "error, leading"], body)
    body = []
    for r in a["maps"]:
        note = f"extrapolated from {int(r['measured_points'])} points" if r["extrapolated"] else "measured"
        if str(r["kind"]).startswith("wall"):
            note += f", {int(r['skipped_points'])} point(s) at the accumulation point skipped"
        body.append([r["kind"], f"{int(r['n_side'])}²", f"{fmt_t(r['t_median'])} [{fmt_t(r['t_min'])}–"
                                                       f"{fmt_t(r['t_max'])}]", note])
    T["maps"] = md_table(["map", "points", "time", "note"], body)
    body = []
    for r in a["reference"]:
        if r["float_rel_error"] > 1e-14:
            body.append([STATE_LABEL[r["state"]], int(r["beta"]), f"{r['exact_re']:.10g}{r['exact_im']:+.3g}j",
                         fmt_e(r["float_rel_error"])])
    T["reference"] = md_table(["state", "β", "exact ω", "error of numpy.linalg.eigvals"], body) if body else ""
    sh = [r for r in a["shift"] if r.get("status") == "ok"]
    if sh:
        offs = sorted({r["offset_a30"] for r in sh})
        body = []
        for st in [x for x in STATES if any(r["state"] == x for r in sh)]:
            for p in [q.name for q in ALL_PATHS if any(r["path"] == q.name and r["state"] == st for r in sh)]:
                cells = [STATE_LABEL[st], p]
                for o in offs:
                    r = next((r for r in sh if r["state"] == st and r["path"] == p and r["offset_a30"] == o), None)
                    cells.append(f"{fmt_e(r['err_lead'])} / {fmt_e(r['err_max6'])}" if r else "")
                body.append(cells)
        T["shift"] = md_table(["state", "path"] + [f"σ = ω_d + {o:g} a30" for o in offs], body)
        T["shift_N"] = int(sh[0]["N"])
    else:
        T["shift"] = ""
    qz = [r for r in a["qz"] if r.get("status") == "ok"]
    if qz:
        Ns = sorted({int(r["N"]) for r in qz})
        body = []
        for st in [x for x in STATES if any(r["state"] == x for r in qz)]:
            for fam in [f for f in ("ultraspherical", "collocation", "dedalus") if any(r["family"] == f for r in qz)]:
                for alg in ("qz", "shift-invert"):
                    cells = [STATE_LABEL[st], fam, alg]
                    for n in Ns:
                        r = next((r for r in qz if r["state"] == st and r["family"] == fam and r["algorithm"] == alg
                                  and int(r["N"]) == n), None)
                        cells.append(f"{fmt_e(r['err_lead'])} / {fmt_e(r['err_max6'])} ({fmt_t(r['t_median'])})"
                                     if r else "")
                    body.append(cells)
        T["qz"] = md_table(["state", "discretization", "dense algorithm"] + [f"N={n}" for n in Ns], body)
    else:
        T["qz"] = ""
    figs = ["convergence.png"] + [f"pareto_{s}.png" for s in states] + ["cost.png", "sweeps.png"]
    T["figures"] = "\n".join(f"- [{f}]({fig_prefix}{f})" for f in figs)
    return T
