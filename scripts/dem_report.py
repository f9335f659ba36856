#!/usr/bin/env python
"""Regenerate docs/dem.md, docs/dem_data.json and docs/figures/dem_*.png: the
kinetic theory against particles (LAMMPS, shearband_spectral.analysis.dem).

usage: PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 .venv/bin/python scripts/dem_report.py [--cache DIR]
       [--workers N] [--only contact,eos,convergence,grid,onset,band,bench] [--write-only]

Every particle run keeps its work directory under --cache (default
/tmp/shearband-dem-report): a rerun reuses finished runs and resumes
unfinished ones, so the report is regenerated from the same numbers.  The
whole study takes about an hour of one core.  --write-only rewrites the
page and the figures from docs/dem_data.json without running anything.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "scripts"))

import shearband_spectral as sb                                   # noqa: E402
from shearband_spectral.analysis.dem import checks                # noqa: E402
from shearband_spectral.analysis.dem.equilibrium import theory_Z  # noqa: E402
from shearband_spectral.analysis.dem.series import fourier_amplitude  # noqa: E402

CACHE = Path("/tmp/shearband-dem-report")
DATA = ROOT / "docs" / "dem_data.json"
QUANT = ("T", "p", "tau", "friction", "N1", "N2", "Z", "T_local")

# the studies ---------------------------------------------------------------------------------------
EOS_DISKS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
EOS_SPHERES = (0.1, 0.3, 0.45)
EOS_STIFF = (1e4, 4e4, 1.6e5)
CONV_POINT = (0.5, 0.6)
GRID_DISKS = ((0.2, 0.6), (0.2, 0.95), (0.3, 0.9), (0.5, 0.6), (0.5, 0.9), (0.6, 0.6), (0.6, 0.8))
GRID_SPHERES = ((0.2, 0.6), (0.2, 0.9), (0.4, 0.6), (0.4, 0.9))
GRID_STIFF = (1e4, 1.6e5)
DISK_CLOSURES = ("gdl-disks",)
SPHERE_CLOSURES = ("gdl-spheres", "gd99-spheres", "lun-spheres")
# (phi, e): (box height L, run length in strain); 2 H_c (gdl-disks) = 12.83, 20.22, 25.08.  At (0.5, 0.6)
# L = 23 lies between our 2 H_c and the paper's printed 2 x 10.446 = 20.9.
ONSET = {(0.6, 0.4): ((8.0, 300.0), (19.0, 800.0), (40.0, 1000.0)), (0.6, 0.6): ((12.0, 300.0), (30.0, 1000.0)),
         (0.5, 0.6): ((15.0, 300.0), (23.0, 1000.0), (38.0, 1000.0))}
# (phi, e): (box height L, run length in strain) of the boxes started in the theory's band (L > 2 H_c)
BAND = {(0.6, 0.4): ((20.0, 800.0),), (0.6, 0.6): ((25.5, 400.0),), (0.5, 0.6): ((32.0, 1000.0), (44.0, 1500.0))}
BENCH = ((2, 256), (2, 1024), (2, 4096), (3, 256), (3, 1000), (3, 4000))


def _usf(kw):
    kw = dict(kw)
    what = kw.pop("what")
    t0 = time.time()
    if what == "usf":
        r = sb.dem_usf(**kw)
    else:
        r = sb.dem_equilibrium(**kw)
    out = r.to_dict()
    out["wall"] = time.time() - t0
    out["softness"] = r.checks.get("softness")
    out["rate"] = [x.series.attrs.get("us_per_particle_step") for x in (r.runs or [r])]
    out["lammps_seconds"] = sum(x.series.attrs.get("lammps_seconds", 0.0) for x in (r.runs or [r]))
    if r.series is not None:
        s = r.series
        out["series"] = {"strain": s.strain.values[::5].tolist(), "T": s.T.values[::5].tolist(),
                         "p": s.p.values[::5].tolist(), "tau": s.tau.values[::5].tolist()}
    return out


def _onset(kw):
    t0 = time.time()
    r = sb.dem_onset(**kw)
    out = r.to_dict()
    out["wall"] = time.time() - t0
    out["amplitude2"] = fourier_amplitude(r.profiles, 2).tolist()
    from shearband_spectral.analysis.dem.onset import coarse_profile
    out["profile"] = coarse_profile(r.profiles)
    s = r.series
    out["T_mean"] = float(s.T.where(s.strain > 50).mean())
    out["lammps_seconds"] = s.attrs.get("lammps_seconds")
    return out


def _band(kw):
    t0 = time.time()
    r = sb.dem_band(**kw)
    out = r.to_dict()
    out["wall"] = time.time() - t0
    from shearband_spectral.analysis.dem.onset import coarse_profile
    out["profile"] = coarse_profile(r.profiles)
    out["lammps_seconds"] = r.series.attrs.get("lammps_seconds")
    return out


def pmap(fn, jobs, workers):
    if workers <= 1:
        return [fn(j) for j in jobs]
    with ProcessPoolExecutor(workers) as ex:
        return list(ex.map(fn, jobs))


def contact_study():
    rows = []
    for e in (0.6, 0.9):
        for nper in (25, 50, 100, 200, 400, 1000):
            r = [checks.head_on_collision(e, kn=1e5, steps_per_contact=nper, phase=ph) for ph in (0.1, 0.37, 0.63, 0.9)]
            de = np.array([x["e_measured"] - e for x in r])
            dt = np.array([x["contact_time_measured"] / x["contact_time"] - 1 for x in r])
            rows.append({"e": e, "steps_per_contact": nper, "mean_de": float(de.mean()), "max_de": float(np.abs(de).max()),
                         "max_dtc": float(np.abs(dt).max())})
    energy = [dict(checks.energy_conservation(phi=0.3, N=400, kn=1e4, steps_per_contact=n, nsteps=10000, every=250),
                   steps_per_contact=n) for n in (50, 100, 200)]
    return {"collisions": rows, "energy": energy}


def eos_study(workers):
    jobs = []
    for d, phis, N in ((2, EOS_DISKS, 400), (3, EOS_SPHERES, 500)):
        for phi in phis:
            jobs.append(dict(what="eq", phi=phi, d=d, N=N, stiffness=list(EOS_STIFF), time=30.0, transient=3.0,
                             progress=False, workdir=str(CACHE / f"eos_d{d}_phi{phi}")))
    res = pmap(_usf, jobs, workers)
    for r in res:
        r["Z_theory"] = theory_Z(r["phi"], r["d"])
    return res


def convergence_study(workers):
    phi, e = CONV_POINT
    base = dict(what="usf", phi=phi, e=e, d=2, N=576, stiffness=2e4, steps_per_contact=50.0, strain=150.0,
                transient=30.0, progress=False)
    jobs = {"base": base}
    for N in (256, 1296):
        jobs[f"N{N}"] = dict(base, N=N)
    for n in (25.0, 100.0):
        jobs[f"dt{n:g}"] = dict(base, steps_per_contact=n)
    for k in (1e4, 4e4, 1.6e5):
        jobs[f"k{k:g}"] = dict(base, stiffness=k)
    for key, j in jobs.items():
        j["workdir"] = str(CACHE / f"conv_{key}")
    keys = list(jobs)
    res = dict(zip(keys, pmap(_usf, [jobs[k] for k in keys], workers)))
    # the hard-particle limit from the three stiffnesses
    runs = [res[f"k{k:g}"] for k in (1e4, 4e4, 1.6e5)]
    res["extrapolated"] = _extrapolate(runs)
    return res


def _extrapolate(runs):
    s = np.array([r["softness"] for r in runs])
    out = {}
    for q in QUANT:
        y = np.array([r[q] for r in runs], float)
        w = np.array([r[q + "_err"] for r in runs], float)
        if not np.all(np.isfinite(y)):
            out[q] = out[q + "_err"] = None
            continue
        A = np.column_stack([np.ones_like(s), s]) / w[:, None]
        cov = np.linalg.inv(A.T @ A)
        coef = cov @ A.T @ (y / w)
        chi2 = float(np.sum(((A @ coef) - y / w) ** 2))
        out[q], out[q + "_err"], out[q + "_chi2"] = float(coef[0]), float(np.sqrt(cov[0, 0])), chi2
    return out


def grid_study(workers):
    jobs = []
    for d, pts in ((2, GRID_DISKS), (3, GRID_SPHERES)):
        for phi, e in pts:
            jobs.append(dict(what="usf", phi=phi, e=e, d=d, N=256, stiffness=list(GRID_STIFF), strain=120.0,
                             transient=30.0, progress=False, workdir=str(CACHE / f"grid_d{d}_{phi}_{e}")))
    res = pmap(_usf, jobs, workers)
    for r in res:
        r["theory"] = {}
        for m in (DISK_CLOSURES if r["d"] == 2 else SPHERE_CLOSURES):
            s = sb.USF(r["phi"], r["e"], 1.0, m)
            r["theory"][m] = {"T": float(s.T0), "p": float(s.p), "tau": float(s.eta), "friction": float(s.friction)}
    return res


def onset_study(workers):
    jobs = []
    for (phi, e), boxes in ONSET.items():
        for L, strain in boxes:
            jobs.append(dict(phi=phi, e=e, L=L, d=2, amplitude=0.1, strain=strain, stiffness=2e4,
                             progress=False, workdir=str(CACHE / f"onset_{phi}_{e}_L{L}")))
    return pmap(_onset, jobs, workers)


def band_study(workers):
    jobs = [dict(phi=phi, e=e, L=L, d=2, strain=strain, progress=False, workdir=str(CACHE / f"band_{phi}_{e}_L{L}"))
            for (phi, e), boxes in BAND.items() for L, strain in boxes]
    return pmap(_band, jobs, workers)


def bench_study():
    out = []
    for d, N in BENCH:
        phi, e = (0.5, 0.6) if d == 2 else (0.3, 0.6)
        r = sb.dem_usf(phi, e, d, N=N, strain=4.0, transient=0.0, nbins=0, stiffness=2e4, segments=1, progress=False)
        a = r.series.attrs
        out.append({"d": d, "N": r.settings["box"]["N"], "us_per_particle_step": a["us_per_particle_step"],
                    "steps": a["steps"], "lammps_seconds": a["lammps_seconds"]})
    return out


def main():
    global CACHE, DATA
    ap = argparse.ArgumentParser()
    ap.add_argument("--cache", default=str(CACHE))
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", default="contact,eos,convergence,grid,onset,band,bench")
    ap.add_argument("--write-only", action="store_true")
    ap.add_argument("--data", default=str(DATA), help="the numbers' JSON (default docs/dem_data.json)")
    a = ap.parse_args()
    CACHE = Path(a.cache)
    DATA = Path(a.data)
    data = json.loads(DATA.read_text()) if DATA.exists() else {}
    if not a.write_only:
        studies = {"contact": contact_study, "eos": lambda: eos_study(a.workers),
                   "convergence": lambda: convergence_study(a.workers), "grid": lambda: grid_study(a.workers),
                   "onset": lambda: onset_study(a.workers), "band": lambda: band_study(a.workers),
                   "bench": bench_study}
        for name in a.only.split(","):
            t0 = time.time()
            print(f"[dem_report] {name} ...", flush=True)
            data[name] = studies[name]()
            data.setdefault("wall", {})[name] = time.time() - t0
            # the release each study ran with (the page's intro names the first one's)
            version = sb.analysis.dem.lammps.describe(sb.analysis.dem.locate_lammps())["version"]
            data.setdefault("lammps", version)
            data.setdefault("lammps_by_study", {})[name] = version
            from shearband_spectral._io import write_json
            write_json(DATA, data)
            print(f"[dem_report] {name}: {time.time() - t0:.0f} s", flush=True)
    if DATA.resolve() == (ROOT / "docs" / "dem_data.json").resolve():
        import dem_report_write
        dem_report_write.write(data, ROOT)


if __name__ == "__main__":
    main()
