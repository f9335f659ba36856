"""Benchmark: streamwise-varying perturbations against the Dedalus loop a user
would write, in one run (medians of repeats, ratios from the same run).

    python benchmarks/streamwise.py [--quick]

Writes benchmarks/results/streamwise.md.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from datetime import date
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.streamwise import track  # noqa: E402
from shearband_spectral.equations.evaluate import linear_terms  # noqa: E402
from shearband_spectral.operators.ultraspherical import ultraspherical_family  # noqa: E402
from shearband_spectral.solvers.eig import nearest_eig  # noqa: E402

OUT = Path(__file__).resolve().parent / "results" / "streamwise.md"


def median_time(fn, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


_FORMS = {}


def dedalus_loop(state, N, kxs, target):
    """The anchor: a Dedalus 3 EVP with the k_x terms (the problem parsed once,
    outside the timing), its matrices built and sparse-solved (its own
    ``solve_sparse``) at every k_x."""
    from shearband_spectral.operators.dedalus_form import DedalusForm
    if N not in _FORMS:
        _FORMS[N] = DedalusForm(N, linear_terms(state), streamwise=True)
    form = _FORMS[N]
    out = []
    for kx in kxs:
        form.values = None          # the anchor builds its matrices at every k_x (no reuse between repeats)
        form.set_state(state, kx)
        v0 = np.cos(np.arange(form.size) + 1.0).astype(complex)
        form.solver.solve_sparse(form.subproblem, N=6, target=target, v0=v0)
        lam = form.solver.eigenvalues
        lam = lam[np.isfinite(lam)]
        out.append(lam[np.argmax(lam.real)])
        target = out[-1]
    return np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    rep = 1 if a.quick else 3
    s = sb.USF(0.5, 0.6, 20.0)
    N = 64
    kxs = np.geomspace(1e-3, 3.0, 8 if a.quick else 64)
    fam = ultraspherical_family(s, N, streamwise=True)
    rows = []
    t0 = time.perf_counter()
    dedalus_loop(s, N, [0.5], 1e-4)
    t_parse = time.perf_counter() - t0
    # (a) one k_x, the leading mode to 1e-9: inverse iteration on our pencil vs a fresh Dedalus build + solve
    ref = sb.solve(s, N, kx=1.0, k=6, target=-0.03 + 0.45j, crosscheck=False)
    w_ref = ref.eigenvalues[0]
    t_ours = median_time(lambda: nearest_eig(fam.pencil(1.0), w_ref * (1 + 1e-7)), rep * 3)
    t_ded = median_time(lambda: dedalus_loop(s, N, [1.0], w_ref * (1 + 1e-7)), rep)
    w_ded = dedalus_loop(s, N, [1.0], w_ref * (1 + 1e-7))[0]
    rows.append(("one k_x = 1, leading mode (N = 64)", t_ours, t_ded,
                 f"agree to {abs(w_ded - w_ref) / abs(w_ref):.1e}"))
    # (b) a sweep of len(kxs) k_x: continuation only (fast), and the default (whole spectrum at every k_x)
    t_fast = median_time(lambda: track(s, kxs, N, dense_every=len(kxs)), rep)
    t_full = median_time(lambda: track(s, kxs, N), rep)
    t_dloop = median_time(lambda: dedalus_loop(s, N, kxs, 1e-4), 1)
    rows.append((f"{len(kxs)} k_x, continuation only", t_fast, t_dloop, "followed mode, resolution-checked"))
    rows.append((f"{len(kxs)} k_x, whole spectrum at every k_x (default)", t_full, t_dloop,
                 "every point: dense solve + check at N_check"))
    # (c) a (k_x, H) growth map through the scene runner (rows are jobs; --workers 2 spreads them)
    n_map = 20 if a.quick else 100
    scene = {"name": "bench_map", "parameters": {"phi": 0.5, "e": 0.6},
             "analyses": [{"streamwise_map": {"parameters": {
                 "phi": 0.5, "e": 0.6, "H": {"start": 10.0, "stop": 100.0, "num": n_map, "spacing": "log"},
                 "kx": {"start": 0.01, "stop": 3.0, "num": n_map, "spacing": "log"}}}}]}
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = sb.run_scene(scene, Path(tmp) / "map", workers=2)
        t_map = time.perf_counter() - t0
        m = res.analyses[0]["results"]
        resolved = float(np.mean(np.asarray(m["resolved"], dtype=bool))) if "resolved" in m else float("nan")
    map_row = (f"{n_map} × {n_map} (k_x, H) growth map, H ∈ [10, 100], k_x ∈ [0.01, 3], `--workers 2`",
               t_map, resolved)
    lines = [f"# Streamwise benchmark\n\n`python benchmarks/streamwise.py` on {platform.machine()} "
             f"({os.cpu_count()} cores), {date.today()}; (φ, e, H) = (0.5, 0.6, 20), N = 64; medians of "
             f"{rep} repeats (the Dedalus loop once per sweep). Anchor: a Dedalus 3 EVP with the k_x terms, built and "
             f"matrices rebuilt and sparse-solved (its own `solve_sparse`, 6 modes) at every k_x; parsing the Dedalus "
             f"problem once took {t_parse:.2f} s, not counted.\n",
             "| task | ours [s] | Dedalus loop [s] | ratio | note |", "|---|---|---|---|---|"]
    for name, t1, t2, note in rows:
        lines.append(f"| {name} | {t1:.4f} | {t2:.3f} | {t2 / t1:.1f}× | {note} |")
    lines += ["", "| map | wall time [s] | points resolved | goal |", "|---|---|---|---|",
              f"| {map_row[0]} | {map_row[1]:.1f} | {100 * map_row[2]:.1f} % | 100 × 100 in ≤ 60 s |"]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    from shearband_spectral._io import atomic_write_text
    atomic_write_text(OUT, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
