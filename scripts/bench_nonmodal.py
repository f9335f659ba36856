"""Cost of the non-modal analyses (python scripts/bench_nonmodal.py); prints a
markdown table.  Goals (reported, not asserted): G(t) at 100 times and the
optimum in < 50 ms after the eigen-solve at N = 64; a 100 × 100
pseudospectrum grid at N = 64 in < 5 s.

* eigen-solve: ``modal_basis`` (``solve`` with its resolution check, the Gram
  factor, the QR of the kept modes) — not part of the goals.
* G(t), 100 times: ``ModalBasis.growth`` on t = linspace(0, 40, 100).
* optimum: grid maximum + bounded Brent + the optimal vector.
* pseudospectrum 100 × 100: ``pseudospectrum(..., basis=...)`` (batched
  Lanczos, dense SVD for unconverged points).
Times are medians of 5 repeats after one warm-up (one repeat for the solve).
"""
from __future__ import annotations

import os
import platform
import time
import warnings

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.nonmodal import energy_norm  # noqa: E402
from shearband_spectral.analysis.nonmodal.growth import _refine_max, modal_basis  # noqa: E402
from shearband_spectral.analysis.nonmodal.pseudospectra import pseudospectrum  # noqa: E402

CASES = [("kx = 0, cos/sin family", 0.0, "L1"), ("kx = 0, resolved", 0.0, "resolved"),
         ("kx = 1, resolved", 1.0, "resolved")]


def median_time(fn, repeats=5):
    fn()
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main():
    state = sb.USF(0.4, 0.6, 20)
    nrm = energy_norm(state)
    t = np.linspace(0.0, 40.0, 100)
    re, im = np.linspace(-3.0, 0.5, 100), np.linspace(-2.0, 2.0, 100)
    print(f"state {state!r}, N = 64, {platform.processor() or platform.machine()}, OMP_NUM_THREADS=1\n")
    print("| case | modes K | eigen-solve (s) | G(t), 100 t (ms) | G(t) + optimum (ms) | goal 50 ms | "
          "pseudospectrum 100x100 (s) | goal 5 s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, kx, modes in CASES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            basis, _ = modal_basis(state, 64, kx, nrm, modes)
            solve_s = time.perf_counter() - t0
        basis.growth(t)                                   # builds the real form / R⁻¹ once
        tg = median_time(lambda: basis.growth(t))

        def optimum():
            G = basis.growth(t)
            gm, tm, _ = _refine_max(basis, t, G)
            basis.optimal(tm)

        to = median_time(optimum)
        tp = median_time(lambda: pseudospectrum(state, re, im, kx=kx, basis=basis), repeats=1)
        print(f"| {name} | {basis.size} | {solve_s:.2f} | {1e3 * tg:.1f} | {1e3 * to:.1f} | "
              f"{'met' if to <= 0.05 else 'missed'} | {tp:.2f} | {'met' if tp <= 5 else 'missed'} |")


if __name__ == "__main__":
    main()
