"""Cost of the steady-band tools against reaching the same state by time
stepping (python scripts/bench_bands.py [--json PATH]); prints a markdown table.

* Newton: ``steady_band`` from the USF plus 0.1 × its β = 1 eigenmode at
  φ0 = 0.5, e = 0.6, H = 14, N = 64, to a scaled step of 1e-10 (the USF
  eigenmode solve is timed apart: it is ``solve``, not Newton).
* Branch: ``band_branch`` in H from the branch point to H = 27.5, about 200
  points with the k_x = 0 stability of each (N = 48; through φ_f, split there).
* Landau: ``landau_coefficient(0.5, 0.6)``, warm (the first call compiles the
  statement's pointwise functions once per process).
* Time-stepper: ``simulate`` from the USF plus 0.1 × the mode to its saturated
  state at H = 14 (N = 32, t = 1.2e4, dt = 50: 1e-8 from the steady state)
  and at H = 20 (N = 48, t = 2e4, dt = 20, a band across φ_f), against Newton
  (H = 14) and the split solve from the saturated state (H = 20).
Times are medians of repeats (5, or 3 for calls over 1 s), one core.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.bands import band_branch, landau_coefficient, split_band, steady_band  # noqa: E402
from shearband_spectral.analysis.bands.steady import problem_for, usf_mode  # noqa: E402
from shearband_spectral.analysis.simulation import simulate  # noqa: E402


def timed(fn, repeats=5):
    out, times = None, []
    for i in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
        if i == 0 and times[0] > 1.0:
            repeats = min(repeats, 3)
        if i + 1 >= repeats:
            break
    return float(np.median(times)), out


TIMES = ("eigenmode (solve, N=64)", "Newton from USF + mode, N=64", "  (of which the eigenmode)",
         "branch H 12.5 -> 27.5, stability at every point, N=48", "Landau coefficient (warm)",
         "time-stepper to the H=14 band (N=32)", "time-stepper to the H=20 band (N=48, across phi_f)",
         "split solve from that state (N=48 per subdomain)")


def run() -> dict:
    rows = {}
    state14 = sb.USF(0.5, 0.6, 14.0)
    landau_coefficient(0.5, 0.6)                                # compile once
    P = problem_for(state14, 64)
    rows["eigenmode (solve, N=64)"] = timed(lambda: usf_mode(P, 1))[0]
    t, band = timed(lambda: steady_band(state14, N=64, amplitude=0.1))
    rows["Newton from USF + mode, N=64"] = t
    rows["  (of which the eigenmode)"] = rows["eigenmode (solve, N=64)"]
    rows["Newton iterations"] = band.newton.iterations
    rows["Newton last scaled step"] = band.newton.step
    t, br = timed(lambda: band_branch(0.5, 0.6, (12.0, 27.5), N=48, ds_max=0.03, max_points=200), repeats=1)
    rows["branch H 12.5 -> 27.5, stability at every point, N=48"] = t
    rows["branch points / H reached"] = f"{len(br)} / {br.values[-1]:.4g} ({br.status})"
    rows["Landau coefficient (warm)"] = timed(lambda: landau_coefficient(0.5, 0.6))[0]
    t, sim = timed(lambda: simulate(state14, 1.2e4, 50.0, 32, init={"mode": 1, "amplitude": 0.1}, quiet=True,
                                    formats=()), repeats=1)
    rows["time-stepper to the H=14 band (N=32)"] = t
    F = band.fields(sim.y) if sim.band["y_densest"] < 0 else band.mirrored().fields(sim.y)
    rows["  its distance to the Newton band (max norm)"] = max(float(np.max(np.abs(F[k] - sim.final[k])))
                                                             for k in ("phi", "u", "T"))
    state20 = sb.USF(0.5, 0.6, 20.0)
    t, sim20 = timed(lambda: simulate(state20, 2e4, 20.0, 48, init={"mode": 1, "amplitude": 1e-3}, quiet=True,
                                      formats=()), repeats=1)
    rows["time-stepper to the H=20 band (N=48, across phi_f)"] = t
    t, sb20 = timed(lambda: split_band(state20, N=48, guess=sim20))
    rows["split solve from that state (N=48 per subdomain)"] = t
    rows["  amplitude: time-stepper / split (exact chi)"] = f"{sim20.band['amplitude']:.7f} / {sb20.amplitude:.10f}"
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", help="also write the numbers to this JSON file")
    args = ap.parse_args()
    rows = run()
    print(f"# steady-band benchmarks ({platform.processor() or platform.machine()}, one core)\n")
    print("| what | value |\n|---|---|")
    for k, v in rows.items():
        unit = " s" if k in TIMES else ""
        print(f"| {k} | {f'{v:.3g}' if isinstance(v, float) else v}{unit} |")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
