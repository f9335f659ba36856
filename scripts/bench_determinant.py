"""Cost of the exact k_x = 0 spectrum (analysis.complete) against the
wall-bounded ultraspherical solve that resolves the wall modes
(python scripts/bench_determinant.py [--quick]); prints a markdown table.

* complete: ``complete_spectrum(state, 10)`` — the 10 least stable modes with
  their residuals, the wall modes by full enumeration; nothing is cached
  between calls (a new state every time costs the same).
* complete, warm: the same call once the state's wall modes are cached (they
  hold no H: a sweep over widths at one (φ, e) pays the enumeration once).
* ultraspherical: the smallest N (from a fixed list) at which a sparse
  shift-invert solve (k = 6 nearest ω_w, raw: assembly, LU, ARPACK) finds both
  copies of the wall mode within 1e-9 of ω_w — what a grid needs to see the
  mode at all; its bulk wave has a fixed wavelength in diameters, so N grows
  with H.
Times are medians of repeats (7 after one warm-up; 3 for calls over 0.2 s).
"""
from __future__ import annotations

import argparse
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.complete import complete_spectrum  # noqa: E402
from shearband_spectral.operators.ultraspherical import ultraspherical_pencil  # noqa: E402
from shearband_spectral.operators.wall_modes import clear_cache, wall_modes  # noqa: E402
from shearband_spectral.solvers.eig import sparse_eigs  # noqa: E402

STATES = [("easy", (0.5, 0.6, 20.0)), ("lead's state", (0.22, 0.45, 9.0)), ("narrow", (0.5, 0.6, 3.0)),
          ("large channel", (0.6, 0.9, 1000.0)), ("huge channel", (0.6, 0.9, 1e4)),
          ("near close packing", (0.81, 0.6, 50.0)), ("near elastic", (0.6, 0.999, 200.0)),
          ("dilute", (0.01, 0.6, 20.0))]
GRID = (32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024, 1536, 2048, 3072, 4096, 6144, 8192)


def median_time(f, repeats=7, setup=None):
    """Median of repeated calls after one warm-up; ``setup`` runs untimed before each."""
    ts = []
    for k in range(repeats + 1):
        if setup is not None:
            setup()
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
        if k == 1 and ts[-1] > 0.2:
            repeats = 3
        if k >= repeats:
            break
    return float(np.median(ts[1:]))


def grid_solve(state, w, n_max):
    """(N, time, error) of the cheapest ultraspherical solve resolving both copies of ω_w."""
    sigma = w * (1 + 1e-6)
    for N in GRID:
        if N > n_max:
            break
        try:
            lam = sparse_eigs(ultraspherical_pencil(state, N), 6, sigma)[0]
        except Exception:          # noqa: BLE001 - ARPACK failures count as not resolved
            continue
        err = np.sort(np.abs(lam - w) / abs(w))[1]
        if err < 1e-9:
            t = median_time(lambda: sparse_eigs(ultraspherical_pencil(state, N), 6, sigma))
            return N, t, err
    return None, np.nan, np.nan


def fmt(t):
    return "–" if not np.isfinite(t) else (f"{t * 1e3:.2f} ms" if t < 1 else f"{t:.2f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="grid solves only up to N = 512")
    args = ap.parse_args()
    n_max = 512 if args.quick else GRID[-1]
    print(f"{platform.platform()}, {os.cpu_count()} cores, numpy {np.__version__}, "
          f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the start\n")
    print("| state | (φ, e, H) | complete, 10 modes: cold | of which wall modes | warm | leading ω (family, β) "
          "| wall mode ω_w | worst residual | ultraspherical resolving ω_w: N, time | its error |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, p in STATES:
        s = sb.USF(*p)
        t_all = median_time(lambda: complete_spectrum(s, 10), setup=clear_cache)
        t_wall = median_time(lambda: wall_modes(s), setup=clear_cache)
        t_warm = median_time(lambda: complete_spectrum(s, 10))
        cs = complete_spectrum(s, 10)
        w = cs.wall_modes[0].omega.real
        N, t_grid, err = grid_solve(s, w, n_max)
        lead = f"{cs.eigenvalues[0].real:.6g} ({cs.family[0]}, {cs.beta[0]})"
        grid = f"N = {N}, {fmt(t_grid)}" if N else f"not resolved at N ≤ {n_max}"
        print(f"| {name} | {p} | {fmt(t_all)} | {fmt(t_wall)} | {fmt(t_warm)} | {lead} | {w:.10g} "
              f"| {cs.residual.max():.1e} | {grid} | {err:.1e} |")
    print(f"\nload average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the end")


if __name__ == "__main__":
    main()
