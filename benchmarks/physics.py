"""Benchmark: the cost of the physics beyond the paper — closures, three-
dimensional perturbations and Johnson–Jackson walls (medians of repeats, the
Dedalus loop in the same run).

    python benchmarks/physics.py [--quick] [--only custom]

Writes benchmarks/results/physics.md (``--only custom``: only the custom-closure
rows).  Goals (reported, not asserted): a closure built from expressions plus
its first checked solve < 1 s, cold (fresh interpreter, empty cache, sympy's
import included) and warm; a sphere
state's checked solve costs what a disk state's does at the same N; the
supremum over a 32 × 32 (k_x, k_z) grid at N = 48 ≤ 10 s on one core; Newton
for a JJ Couette state at N = 64 < 0.3 s; a 50 × 50 (H, φ0) map with JJ walls
on 2 workers ≤ 60 s.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from datetime import date
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from streamwise import median_time  # noqa: E402  (the benchmarks' one timer; this file runs as a script beside it)

OUT = Path(__file__).resolve().parent / "results" / "physics.md"
ROOT = Path(__file__).resolve().parents[1]


def _custom_first_solve(cache: str):
    """A fresh interpreter with the derived-linearization cache at ``cache``:
    (import of shearband_spectral with numpy, scipy and sympy; building the
    closure from expressions: sympy parsing, lambdify, validation; the first
    checked solve, which derives the linearization when the cache is empty).
    The expressions are passed as literals (no test module imported)."""
    import subprocess
    sys.path.insert(0, str(ROOT / "tests"))
    from test_closures import GDL_DEFINITIONS, GDL_FUNCTIONS
    code = ("import time; t0=time.perf_counter(); import shearband_spectral as sb; t1=time.perf_counter(); "
            f"m=sb.custom_closure(d=2, definitions={GDL_DEFINITIONS!r}, **{GDL_FUNCTIONS!r}); t2=time.perf_counter(); "
            "s=sb.solve(sb.USF(0.5, 0.6, 20, model=m), 48); t3=time.perf_counter(); "
            "assert s.crosscheck_ok; print(t1-t0, t2-t1, t3-t2)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "SHEARBAND_CACHE": cache})
    return tuple(float(x) for x in out.stdout.split())


def _startup():
    """The interpreter's own start (``python -c pass``), excluded from the rows above."""
    import subprocess
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    return time.perf_counter() - t0


def custom_rows(rep: int) -> list:
    """Cold (empty cache) and warm (cache filled by the cold run) first solves
    of a closure typed as expressions, each in a fresh interpreter; medians."""
    import tempfile
    cold, warm = [], []
    for _ in range(rep):
        with tempfile.TemporaryDirectory() as cache:
            cold.append(_custom_first_solve(cache))
            warm.append(_custom_first_solve(cache))
    start = statistics.median(_startup() for _ in range(rep))
    rows = []
    for tag, runs in (("cold: fresh interpreter, empty SHEARBAND_CACHE (the linearization derived)", cold),
                      ("warm: fresh interpreter, the linearization cached on disk", warm)):
        imp, build, solve = (statistics.median(r[i] for r in runs) for i in range(3))
        rows.append((f"custom closure from expressions (the paper's GDL typed out) + first checked solve, N = 48, "
                     f"{tag}; excluded: the interpreter's own start ({start * 1e3:.0f} ms) and cold-disk reads",
                     f"{imp + build + solve:.2f} s (import of shearband_spectral with numpy, scipy, sympy "
                     f"{imp:.2f} s + closure built {build:.2f} s + solve {solve:.2f} s)", "< 1 s"))
    return rows


def _replace_rows(rows: list, prefix: str, note: str):
    """Rewrite the rows of physics.md that start with ``prefix`` (the other rows kept)."""
    from shearband_spectral._io import atomic_write_text
    lines = OUT.read_text().splitlines()
    keep = [ln for ln in lines if not ln.startswith(f"| {prefix}") and not ln.startswith(note.strip()[:20])]
    while keep and not keep[-1].strip():
        keep.pop()
    at = next(i for i, ln in enumerate(lines) if ln.startswith(f"| {prefix}"))
    new = [f"| {a_} | {b_} | {c_} |" for a_, b_, c_ in rows]
    keep[at:at] = new
    keep.append(note)
    atomic_write_text(OUT, "\n".join(keep) + "\n")


def _map_row(args):
    """One row of the (H, φ0) map at fixed φ0: the library's ``growth_map``
    (each state continued from the previous width, resolved to a drift of
    1e-8, its leading mode solved with the resolution check and the
    cross-check against the second discretization)."""
    from shearband_spectral.analysis.wall_stability import growth_map
    import shearband_spectral as sb
    phi, Hs = args
    walls = sb.johnson_jackson(0.5, 0.9)
    rows = growth_map([(phi, 0.6, H, None) for H in Hs], lambda _: walls, N=32)
    return [np.nan if r["omega"] is None else (r["omega"].real if r["ok"] else np.inf) for r in rows]


def main(argv=None):
    import shearband_spectral as sb
    from shearband_spectral.analysis.three_d import wavevector_growth_map
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--map-size", type=int, default=50, help="the (H, phi0) map is map-size x map-size")
    ap.add_argument("--only", choices=["custom"], help="rerun one piece and rewrite only its rows")
    a = ap.parse_args(argv)
    rep = 1 if a.quick else 3
    if a.only == "custom":
        rows = custom_rows(rep)
        _replace_rows(rows, "custom closure",
                      f"\nThe custom-closure rows: `python benchmarks/physics.py --only custom`, {date.today()}, "
                      f"medians of {rep} repeats, load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores "
                      "(the machine shared).")
        return
    rows = custom_rows(rep)
    disk, sphere = sb.USF(0.5, 0.6, 20.0), sb.USF(0.4, 0.6, 20.0, model="gd99-spheres")
    for s in (disk, sphere):
        sb.solve(s, 48)
    t_disk = median_time(lambda: sb.solve(disk, 48), 3 * rep)
    t_sphere = median_time(lambda: sb.solve(sphere, 48), 3 * rep)
    rows.append(("checked solve N = 48: disks (gdl-disks) / spheres (gd99-spheres)",
                 f"{t_disk * 1e3:.1f} ms / {t_sphere * 1e3:.1f} ms (ratio {t_sphere / t_disk:.2f})", "ratio ≈ 1"))
    n = 8 if a.quick else 32
    k = np.linspace(0.0, 2.5, n)
    wavevector_growth_map(sphere, k[:2], k[:2], N=48)
    t0 = time.perf_counter()
    wavevector_growth_map(sphere, k, k, N=48)
    t_grid = time.perf_counter() - t0
    t_ded = np.nan
    try:
        from shearband_spectral.operators.dedalus_form import dedalus_eigs
        pts = [(kx, kz) for kx in k[:4] for kz in k[:4] if (kx, kz) != (0.0, 0.0)]
        t0 = time.perf_counter()
        for kx, kz in pts:
            dedalus_eigs(sphere, 48, kx=kx, kz=kz)
        t_ded = (time.perf_counter() - t0) / len(pts) * (n * n - 1)
    except ImportError:
        pass
    rows.append((f"leading growth on a {n} × {n} (k_x, k_z) grid, N = 48, whole spectrum checked at every point",
                 f"{t_grid:.1f} s (Dedalus dense loop, extrapolated from 15 points: {t_ded:.0f} s, "
                 f"{t_ded / t_grid:.1f}×)", "≤ 10 s (32 × 32)"))
    walls = sb.johnson_jackson(0.5, 0.9)
    sb.couette_state(0.3, 0.8, 20.0, walls=walls, N=64, check=False)
    t_newton = median_time(lambda: sb.couette_state(0.3, 0.8, 20.0, walls=walls, N=64, check=False), rep)
    prof = sb.couette_state(0.3, 0.8, 20.0, walls=walls, N=64)
    t_solve = median_time(lambda: sb.solve(prof, 64), rep)
    rows.append(("JJ Couette state (φ0, e, H) = (0.3, 0.8, 20), N = 64: Newton with the continuation",
                 f"{t_newton:.2f} s", "< 0.3 s"))
    rows.append(("its checked stability solve, N = 64 (resolution check + collocation cross-check)",
                 f"{t_solve:.2f} s", "—"))
    m = 10 if a.quick else a.map_size
    Hs = np.geomspace(5, 80, m)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        growth = np.array(list(pool.map(_map_row, [(phi, Hs) for phi in np.linspace(0.1, 0.6, m)])))
    t_map = time.perf_counter() - t0
    rows.append((f"{m} × {m} (H, φ0) map of the leading k_x = 0 growth with JJ(0.5, 0.9) walls, e = 0.6, "
                 "2 workers, one row of widths per task (``growth_map``: each state continued from the previous "
                 "width, resolved, its leading mode with the resolution check and the cross-check)",
                 f"{t_map:.0f} s ({int(np.isnan(growth).sum())} points without a steady state, "
                 f"{int(np.isinf(growth).sum())} whose checks failed, "
                 f"{int((np.isfinite(growth) & (growth > 0)).sum())} unstable; "
                 f"{t_map * 2500 / (m * m):.0f} s scaled to 50 × 50)", "≤ 60 s (50 × 50)"))
    lines = [f"# Physics benchmark\n\n`python benchmarks/physics.py` on {platform.machine()} ({os.cpu_count()} cores), "
             f"{date.today()}; medians of {rep} repeats.\n", "| task | measured | goal |", "|---|---|---|"]
    lines += [f"| {a_} | {b_} | {c_} |" for a_, b_, c_ in rows]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    from shearband_spectral._io import atomic_write_text
    atomic_write_text(OUT, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
