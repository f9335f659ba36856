"""``summary.md``: the report's text around the tables."""
from __future__ import annotations

import numpy as np

from shearband_spectral.analysis.dominant import Q_MAX

from .formatting import _num, fmt_e, fmt_t
from .timing import fit_exponent


def summary_md(a: dict, mach: dict, T: dict, quick: bool) -> str:
    maps = a["maps"]
    am = {int(r["n_side"]): r for r in maps if str(r["kind"]).startswith("analytic")}
    sizes = sorted(am)
    growth = ""
    if len(sizes) >= 2:
        p = fit_exponent([s * s for s in sizes], [am[s]["t_median"] for s in sizes])
        growth = f"the analytic map's time grows like (points)^{p:.2f} from {sizes[0]}² to {sizes[-1]}²"
    wm = sorted([r for r in maps if str(r["kind"]).startswith("wall")], key=lambda r: r["n_points"])
    wall_note = ""
    if wm:
        w = wm[-1]
        grow = ""
        if len(wm) >= 2:
            grow = (f", the total growing like (points)^"
                    f"{fit_exponent([r['n_points'] for r in wm], [r['t_median'] for r in wm]):.2f}")
        wall_note = (f"; the wall-bounded map costs {fmt_t(w['per_point_median'])} per point (median, "
                     f"{fmt_t(w['per_point_min'])}–{fmt_t(w['per_point_max'])}){grow}, and agrees with the "
                     f"analytic ω^d to {fmt_e(w['max_rel_diff_vs_analytic'])} relative")
    loops = [r for r in maps if str(r["kind"]).startswith("per-point loop")]
    loop_note = ""
    if loops:
        loop_note = (f" The per-point loop (one `numpy.linalg.eigvals` per point and per β ≤ q_max H/π, "
                     f"q_max = {Q_MAX:g}) was timed on {int(loops[0]['measured_points'])} points (a strided "
                     f"subset of the {int(loops[0]['subset_of'])}² grid, {int(loops[0]['subset_betas'])} 4×4 "
                     f"solves in {fmt_t(loops[0]['subset_time'])}) and extrapolated linearly in the number of "
                     f"4×4 solves of each map; "
                     f"it agrees with the analytic map to {fmt_e(loops[0]['max_rel_diff_vs_analytic'])} relative "
                     f"where the supremum is attained.")
    race_text = ""
    if T.get("race_raw"):
        nr = int(max(r["t_n"] for r in a["race"]))
        race_text = (f"Head-to-head (used for the goals): every path at its own N from the tables below, timed "
                     f"round-robin, {nr} rounds each running every path once in rotating order, so all see the "
                     f"same machine load; median time and the median [min–max] over the rounds of the speed-up "
                     f"over the faster Dedalus path of the same round. Raw solve:\n\n{T['race_raw']}\n\n"
                     f"Checked solve:\n\n{T['race_checked']}\n\n")
    shift_text = ""
    if T["shift"]:
        shift_text = (f"Where the shift goes (sparse paths, N = {T['shift_N']}; error of the leading / worst of the "
                      f"six returned eigenvalues; `solve` adds its own 1e-7 a30 to every target):\n\n"
                      f"{T['shift']}\n\n")
    if T["qz"]:
        shift_text += ("Dense solves: QZ on (A, B) (`scipy.linalg.eig(A, B)`; Dedalus: its `solve_dense`) against the "
                       "shift-invert of `solvers.eig` (error of the leading / worst of the six leading eigenvalues, "
                       f"median time):\n\n{T['qz']}\n\n")
    ref_worst = fmt_e(max((_num(r["float_rel_error"]) for r in a["reference"]), default=np.nan))
    head = "## Accuracy and cost\n\n"
    if quick:
        head += "> **Smoke run (`--quick`)**: tiny grids, one repeat; not the published numbers.\n\n"
    s = head + f"""Measured by `benchmarks/run.py` on {mach['date']}: `{mach['platform']}`, {mach['cpu']},
{mach['cores']} cores ({mach['cores_available']} available), {mach['memory_gb']} GB, Python {mach['python']},
numpy {mach['numpy']} ({mach['blas']}), scipy {mach['scipy']}, Dedalus {mach['dedalus']},
`OMP_NUM_THREADS={mach['OMP_NUM_THREADS']}`, one process; package at commit `{mach.get('commit', 'unknown')}`.
The whole run took {mach.get('wall_time_s', '?')} s; load average (1, 5, 15 min) {mach.get('load_start', '?')} at the
start and {mach.get('load_end', '?')} at the end (other jobs shared the machine whenever these exceed ~1:
absolute times are then inflated, comparisons within one run less so).

Timings are medians of repeated calls (7, 5 or 3 after one discarded warm-up, for calls under 0.02 s,
under 0.2 s and longer; a warm-up of more than 2 s counts as the first of the 3; 2 after the warm-up
in the QZ comparison; 3 with no warm-up for the wall-bounded maps) with their min–max
range (IQR in the CSVs). *Raw* is the eigen-solve alone (assembly, factorisation, eigen-solve);
*checked* is the full `solve` (a second resolution 1.5 N, β identification, L1 cross-check).
Dedalus keeps its parsed problem per N but rebuilds its matrices at every timed call (a new state);
its cold first call is in `convergence.csv` (`t_cold`). Errors are relative to the L1 eigenvalue
of the identified β, polished to ~1e-30 (the double-precision 4×4 value is itself off by up to
{ref_worst}, see below). Memory: *traced* is the peak of `tracemalloc` (everything allocated through
Python, numpy/scipy arrays included; SuperLU's and LAPACK's internal workspace not); *RSS* is the
true peak resident set of a fresh process per measurement (its `VmHWM`, reset just before the solve,
after the imports and a warm-up solve at N = 16), minus its resident set at that moment; the total
in brackets is the whole process (interpreter, numpy, scipy and the package ≈ 90 MB).

### Goals

{T['goals']}

{T.get('default_path_line', '')}

### Time to 1e-10 on the leading eigenvalue

Smallest grid N at which the leading eigenvalue is within 1e-10 (relative) and stays so at the next
grid N, with the median raw-solve time there and, in brackets, the speed-up over the faster Dedalus
path on the same state (Dedalus time / this path's time). Sparse paths compute the k = 6 modes
nearest the L1 dominant ω; dense paths the full spectrum. The grid is N = 12, 16, 24, 32, 48, 64,
80, 96, 128, ...; nothing but the uniform β = 0 mode of the dilute state is resolved at N = 12.

{race_text}Raw solve, from the convergence sweep:

{T['tta_raw']}

Checked solve (`solve`; timed up to N = 96 for dense paths (128 on the easy state: the dense solve at
1.5 N beyond costs seconds), 384 for collocation-sparse and 512 for dedalus-sparse):

{T['tta_checked']}

### Convergence: worst relative error of the six leading eigenvalues

{T['convergence']}

Round-off floor: the worst error on the plateau, from twice the first N that resolves the mode(s) to
1e-10 (at it and at the next grid N) up to N = 512, and how the leading error grows with N there
(log–log fit, only where it exceeds 1e-12):

{T['floors']}

{shift_text}### Cost against N (easy state)

{T['cost']}

Fitted exponents (least squares on log–log, dense N ≥ 96, sparse N ≥ 256):

{T['fits']}

### Default path at large N (easy state)

{T['default_path']}

### Parameter sweeps (ω^d in the (φ, H) plane, e = 0.6)

{T['maps']}

{growth}{wall_note}.{loop_note}

### Figures

{T['figures']}
"""
    if T["reference"]:
        s += f"""
### Accuracy of the double-precision L1 reference

{T['reference']}
"""
    return s
