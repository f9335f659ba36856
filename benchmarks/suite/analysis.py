"""The report's analysis of the CSVs: time to 1e-10 per path and state, the
round-off floor, cost exponents, and the goals with their measured values."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .config import ALL_PATHS, FLOOR_GOAL, PATH_BY_NAME, STATE_LABEL, STATES, TOL
from .formatting import _num, fmt_e, fmt_t
from .rows import read_rows
from .timing import fit_exponent


def by_path(rows, state, path):
    rs = [r for r in rows if r["state"] == state and r["path"] == path and r.get("status") == "ok"]
    return sorted(rs, key=lambda r: r["N"])


def time_to_tol(rs, tol=TOL, key="err_lead"):
    """First grid N with err <= tol at it and at the next grid N (or it is the
    last): (row or None, best row)."""
    ok = [r for r in rs if np.isfinite(_num(r.get(key)))]
    if not ok:
        return None, None
    best = min(ok, key=lambda r: _num(r[key]))
    for i, r in enumerate(ok):
        nxt = ok[i + 1] if i + 1 < len(ok) else None
        if _num(r[key]) <= tol and (nxt is None or _num(nxt[key]) <= tol):
            return r, best
    return None, best


def analyse(out: Path) -> dict:
    conv = read_rows(out / "convergence.csv")
    states = [s for s in STATES if any(r["state"] == s for r in conv)]
    paths = [p.name for p in ALL_PATHS if any(r["path"] == p.name for r in conv)]
    tta = []
    for s in states:
        hit = {p: time_to_tol(by_path(conv, s, p)) for p in paths}
        hitc = {p: time_to_tol(by_path(conv, s, p), key="checked_err_lead") for p in paths}

        def best_dedalus(h, which):
            vals = [_num(h[p][0].get(which)) for p in paths if p.startswith("dedalus") and h[p][0] is not None]
            vals = [v for v in vals if np.isfinite(v)]
            return min(vals) if vals else np.nan
        ded = {"t_raw_median": best_dedalus(hit, "t_raw_median"), "t_cold": best_dedalus(hit, "t_cold"),
               "t_checked_median": best_dedalus(hitc, "t_checked_median")}
        for p in paths:
            r, best = hit[p]
            rc, bestc = hitc[p]
            row = dict(state=s, path=p, reached=r is not None, N=r["N"] if r else np.nan,
                       err=_num(r["err_lead"]) if r else np.nan,
                       t_raw=_num(r.get("t_raw_median")) if r else np.nan,
                       t_raw_min=_num(r.get("t_raw_min")) if r else np.nan,
                       t_raw_max=_num(r.get("t_raw_max")) if r else np.nan,
                       best_err=_num(best["err_lead"]) if best else np.nan,
                       best_N=best["N"] if best else np.nan,
                       reached_checked=rc is not None, N_checked=rc["N"] if rc else np.nan,
                       t_checked=_num(rc.get("t_checked_median")) if rc else np.nan,
                       t_checked_min=_num(rc.get("t_checked_min")) if rc else np.nan,
                       t_checked_max=_num(rc.get("t_checked_max")) if rc else np.nan,
                       best_err_checked=_num(bestc["checked_err_lead"]) if bestc else np.nan,
                       best_N_checked=bestc["N"] if bestc else np.nan)
            row["speedup_raw_vs_dedalus"] = ded["t_raw_median"] / row["t_raw"]
            row["speedup_checked_vs_dedalus"] = ded["t_checked_median"] / row["t_checked"]
            row["speedup_raw_vs_dedalus_cold"] = ded["t_cold"] / row["t_raw"]
            row["dedalus_best_raw"] = ded["t_raw_median"]
            row["dedalus_best_checked"] = ded["t_checked_median"]
            tta.append(row)
    # round-off floor: worst error of the six leading modes from the first N
    # resolving them (two consecutive grid points <= TOL) up to N = 512
    floors = []
    for s in states:
        for p in paths:
            rs = by_path(conv, s, p)
            row = dict(state=s, path=p)
            for key, tag in (("err_lead", "lead"), ("err_max6", "max6")):
                r0, _ = time_to_tol(rs, key=key)
                n0 = r0["N"] if r0 else np.nan
                incl = [r for r in rs if r0 is not None and n0 <= r["N"] <= 512]
                # the plateau: from twice the resolving N (spectral convergence
                # has squared the truncation error by then) up to N = 512
                up = [r for r in rs if r0 is not None and 2 * n0 <= r["N"] <= 512]
                row[f"N_from_{tag}"] = n0
                row[f"plateau_N_from_{tag}"] = up[0]["N"] if up else np.nan
                row[f"N_to_{tag}"] = up[-1]["N"] if up else np.nan
                row[f"floor_{tag}"] = max(_num(r[key]) for r in up) if up else np.nan
                row[f"worst_from_resolving_{tag}"] = max(_num(r[key]) for r in incl) if incl else np.nan
            # growth of the leading error on the plateau (fitted only where it
            # rises above the 1e-12 noise level)
            n0 = row["plateau_N_from_lead"]
            big = [r for r in rs if np.isfinite(n0) and n0 <= r["N"] <= 512]
            errs = [max(_num(r["err_lead"]), 1e-17) for r in big]
            row["growth_exponent"] = (fit_exponent([r["N"] for r in big], errs)
                                      if len(big) >= 3 and max(errs) > 1e-12 else np.nan)
            floors.append(row)
    # cost vs N on the easy state
    fits = []
    for p in paths:
        rs = by_path(conv, "easy", p)
        lo = 96 if "dense" in p else 256
        for key in ("t_raw_median", "t_checked_median", "peak_traced_mb"):
            sel = [r for r in rs if r["N"] >= lo and np.isfinite(_num(r.get(key)))]
            if len(sel) >= 2:
                fits.append(dict(path=p, quantity=key, N_min=sel[0]["N"], N_max=sel[-1]["N"],
                                 exponent=fit_exponent([r["N"] for r in sel], [_num(r[key]) for r in sel])))
    return dict(conv=conv, states=states, paths=paths, tta=tta, floors=floors, fits=fits,
                default_path=read_rows(out / "default_path.csv"), maps=read_rows(out / "maps.csv"),
                shift=read_rows(out / "shift.csv"), qz=read_rows(out / "qz.csv"),
                race=read_rows(out / "race.csv"),
                reference=read_rows(out / "reference.csv"))


def goals(a: dict) -> list[dict]:
    tta, out = a["tta"], []

    def ours_fastest(state, key, family=None):
        flag = "reached" if key == "t_raw" else "reached_checked"
        rs = [r for r in tta if r["state"] == state and PATH_BY_NAME[r["path"]].ours and r[flag]
              and np.isfinite(r[key]) and (family is None or PATH_BY_NAME[r["path"]].family == family)]
        return min(rs, key=lambda r: r[key]) if rs else None

    race = a.get("race") or []

    def race_fastest(state, which, family=None):
        rs = [r for r in race if r["state"] == state and r["solve"] == which and PATH_BY_NAME[r["path"]].ours
              and (family is None or PATH_BY_NAME[r["path"]].family == family)]
        return min(rs, key=lambda r: r["t_median"]) if rs else None

    for s in ("easy", "large_channel"):
        for key, ded_key, label in (("t_raw", "dedalus_best_raw", "raw"), ("t_checked", "dedalus_best_checked",
                                                                           "checked")):
            goal = (f"fastest of our paths reaches 1e-10 on the leading eigenvalue >= 3x sooner than the faster "
                    f"Dedalus path: {STATE_LABEL[s]}, {label} solve")
            r = race_fastest(s, label)
            if r is not None and np.isfinite(_num(r.get("speedup_median"))):
                u = race_fastest(s, label, "ultraspherical")
                extra = (f"; fastest ultraspherical: {u['path']} N={int(u['N'])} {fmt_t(u['t_median'])}, "
                         f"{u['speedup_median']:.1f}x" if u is not None and u["path"] != r["path"] else "")
                out.append(dict(goal=goal, target=">= 3x",
                                measured=f"{r['speedup_median']:.1f}x [{r['speedup_min']:.1f}–{r['speedup_max']:.1f}] "
                                         f"head-to-head ({r['path']} N={int(r['N'])} {fmt_t(r['t_median'])} vs "
                                         f"Dedalus {fmt_t(r['dedalus_t_median'])}{extra})",
                                met=bool(r["speedup_median"] >= 3)))
                continue
            r = ours_fastest(s, key)
            if r is None or not np.isfinite(_num(r[ded_key])):
                out.append(dict(goal=goal, target=">= 3x", measured="not reached (or no Dedalus)", met=False))
                continue
            sp = r[ded_key] / r[key]
            nk = "N" if key == "t_raw" else "N_checked"
            out.append(dict(goal=goal, target=">= 3x",
                            measured=f"{sp:.1f}x ({r['path']} N={int(r[nk])} {fmt_t(r[key])} vs Dedalus "
                                     f"{fmt_t(r[ded_key])})",
                            met=bool(sp >= 3)))
    for key, label in (("t_checked", "checked"), ("t_raw", "raw")):
        goal = f"large channel resolved to 1e-10 in < 0.5 s ({label} solve)"
        r = race_fastest("large_channel", label)
        if r is not None:
            out.append(dict(goal=goal, target="< 0.5 s",
                            measured=f"{fmt_t(r['t_median'])} [{fmt_t(r['t_min'])}–{fmt_t(r['t_max'])}] "
                                     f"({r['path']}, N={int(r['N'])})", met=bool(r["t_median"] < 0.5)))
            continue
        r = ours_fastest("large_channel", key)
        out.append(dict(goal=goal, target="< 0.5 s",
                        measured=(f"{fmt_t(r[key])} ({r['path']}, N={int(r['N' if key == 't_raw' else 'N_checked'])})"
                                  if r else "not reached"),
                        met=bool(r is not None and r[key] < 0.5)))
    # round-off floor: every state is resolved by N = 80 (the large channel's
    # β = 22 needs 64-80), so N = 128-512 is the plateau of every curve
    conv = a["conv"]
    for key, what in (("err_lead", "leading eigenvalue"), ("err_max6", "six leading eigenvalues")):
        cand = []
        for p in [q.name for q in ALL_PATHS if q.ours]:
            worst, where, complete = 0.0, "", True
            for s in a["states"]:
                rs = [r for r in by_path(conv, s, p) if 128 <= r["N"] <= 512]
                if not rs or max(r["N"] for r in rs) < 512:
                    complete = False
                    break
                r = max(rs, key=lambda r: _num(r[key]))
                if _num(r[key]) > worst:
                    worst, where = _num(r[key]), f"{STATE_LABEL[s]}, N={int(r['N'])}"
            if complete:
                cand.append((worst, p, where))
        goal = f"one of our paths keeps the round-off floor < 1e-11 up to N = 512 ({what}, every state)"
        if cand:
            worst, p, where = min(cand)
            others = "; ".join(f"{q}: {fmt_e(w)}" for w, q, _ in sorted(cand) if q != p)
            out.append(dict(goal=goal, target="< 1e-11",
                            measured=f"{p}: worst {worst:.1e} over N = 128–512 and the five states ({where})"
                                     + (f"; {others}" if others else "") + "; dense paths stop at N = 256",
                            met=bool(worst < FLOOR_GOAL)))
        else:
            out.append(dict(goal=goal, target="< 1e-11", measured="no path measured up to N = 512 on every state",
                            met=False))
    maps = a["maps"]
    am = [r for r in maps if r["kind"].startswith("analytic")]
    big = max(am, key=lambda r: r["n_points"]) if am else None
    if big:
        n = int(big["n_side"])
        out.append(dict(goal=f"{n}x{n} analytic map <= 2 s", target="<= 2 s",
                        measured=f"{fmt_t(big['t_median'])} [{fmt_t(big['t_min'])}–{fmt_t(big['t_max'])}]",
                        met=bool(big["t_median"] <= 2.0)))
        loop = [r for r in maps if r["kind"].startswith("per-point loop") and r["n_side"] == big["n_side"]]
        if loop:
            sp = loop[0]["t_median"] / big["t_median"]
            out.append(dict(goal=f"{n}x{n} analytic map >= 20x faster than the per-point loop", target=">= 20x",
                            measured=f"{sp:.0f}x (loop {fmt_t(loop[0]['t_median'])}, extrapolated from "
                                     f"{int(loop[0]['measured_points'])} points)", met=bool(sp >= 20)))
    return out
