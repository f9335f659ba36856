"""Section ``convergence``: relative error of the leading six eigenvalues
against N for the six paths on the five states, with the raw and the checked
solve time at every N; the easy state also gets the large-N cost points and
the peak traced memory (``convergence.csv``; ``reference.csv`` compares the
double-precision L1 eigenvalues with the polished ones)."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import shearband_spectral as sb
from shearband_spectral.solvers.identify import identify_modes

from .config import K, STATES, SolvePath
from .reference import Reference, assess, leading_six
from .rows import log, save_rows
from .solvers import checked_solver, dedalus_cold, dedalus_reset_matrices, raw_solver, solve_sigma
from .timing import _timing_cols, measure, traced_peak_mb


def run_point(path: SolvePath, name: str, state, ref: Reference, N: int, cfg: dict, *, checked: bool,
              memory: bool) -> dict:
    dominant_w = sb.dominant(state).omega
    target = dominant_w.real if path.sparse else None
    sigma = solve_sigma(state, target)
    row = dict(state=name, path=path.name, N=N, sigma=float(np.real(sigma)), status="ok")
    is_ded = path.family == "dedalus"
    before = dedalus_reset_matrices if is_ded else None
    cold = dedalus_cold if is_ded else None
    try:
        first, ts, (modes, lam, Z) = measure(raw_solver(path, state, N, sigma), cfg["reps"], before, cold)
        row["size"] = int(Z.shape[0])
        row.update(_timing_cols("t_raw", first, ts))
        if is_ded:
            row["t_cold"] = first
        lam6, Z6 = leading_six(lam, Z)
        beta6, purity = identify_modes(modes, Z6)[:2]         # (β, purity[, fields])
        row.update(assess(ref, lam6, beta6, sigma if path.sparse else None))
        row["lead_re"], row["lead_im"] = float(lam6[0].real), float(lam6[0].imag)
        row["betas"] = ";".join(str(int(b)) for b in beta6)
        row["min_purity"] = float(np.min(purity))
        if memory:
            row["peak_traced_mb"] = traced_peak_mb(raw_solver(path, state, N, sigma), before)
    except Exception as exc:          # a failed solve is a data point, not a crash
        row["status"] = f"raw failed: {type(exc).__name__}: {exc}"[:200]
        log(f"  {path.name} {name} N={N}: {row['status']}")
        return row
    if checked:
        try:
            # the form at N is cached from the raw solve; the warm-up builds the one at N_check
            first, ts, spec = measure(checked_solver(path, state, N, target), cfg["reps"], before)
            row.update(_timing_cols("t_checked", first, ts))
            n = min(K, len(spec))
            a = assess(ref, spec.eigenvalues[:n], spec.beta[:n], sigma if path.sparse else None)
            row["checked_err_lead"], row["checked_err_max6"] = a["err_lead"], a["err_max6"]
            row["checked_kept"], row["checked_rejected"] = len(spec), spec.rejected
            row["checked_crosscheck"] = float(spec.crosscheck)
            if memory:
                row["peak_traced_mb_checked"] = traced_peak_mb(checked_solver(path, state, N, target), before)
        except Exception as exc:
            row["status"] = f"checked failed: {type(exc).__name__}: {exc}"[:200]
            log(f"  {path.name} {name} N={N}: {row['status']}")
    return row


def section_convergence(cfg: dict, paths, out: Path) -> None:
    rows = []
    for name in cfg["states"]:
        state = sb.USF(*STATES[name])
        ref = Reference(state)
        t_state = time.perf_counter()
        for path in paths:
            grid = list(cfg["N_sparse"] if path.sparse else cfg["N_dense"])
            if name != "easy" and not path.sparse:
                grid = [n for n in grid if n not in cfg.get("N_dense_easy_only", [])]
            if name == "easy":
                grid += cfg["N_cost_sparse"].get(path.name, [])
            caps = cfg["checked_cap"]
            cap = caps[path.name] if path.sparse else caps.get(f"dense-{name}", caps["dense"])
            for N in grid:
                t0 = time.perf_counter()
                row = run_point(path, name, state, ref, N, cfg, checked=N <= cap,
                                memory=name in cfg["memory_states"] and N in cfg["memory_N"])
                rows.append(row)
                log(f"  {name:14s} {path.name:22s} N={N:5d} err_lead={row.get('err_lead', np.nan):.1e} "
                    f"err6={row.get('err_max6', np.nan):.1e} raw={row.get('t_raw_median', np.nan):.4f}s "
                    f"checked={row.get('t_checked_median', np.nan):.4f}s ({time.perf_counter() - t0:.1f}s)")
        log(f"state {name} done in {time.perf_counter() - t_state:.1f}s")
        # the float reference the package uses, against the polished one
    save_rows(out, "convergence.csv", rows)
    ref_rows = []
    for name in cfg["states"]:
        ref = Reference(sb.USF(*STATES[name]))
        w, b = ref.true_set(None, n=8)
        for beta in sorted(set(int(x) for x in b)):
            fl, ex = ref.float_roots(beta), ref.roots(beta)
            for z, r in zip(fl, ex):
                ref_rows.append(dict(state=name, beta=beta, exact_re=r.real, exact_im=r.imag,
                                     float_rel_error=float(abs(z - r) / max(abs(r), ref.floor))))
    save_rows(out, "reference.csv", ref_rows)
