"""Scene analyses with particles (LAMMPS): ``dem_usf`` (the USF measured at
every (φ, e) against the scene's closure, disks or spheres by its d) and
``dem_onset`` (does a periodic shear box of height L band, against the
theory's L > 2 H_c) and ``dem_band`` (a box started in the theory's steady
band: does it hold, its late profiles against the band's).  The science is ``analysis.dem`` (docs/dem.md).

Each task runs its LAMMPS simulation in a work directory inside the output
directory (``.NN_dem_usf/<key>``): an interrupted scene resumes the particle
run where it stopped; the directory is removed once the task is stored.
A result whose own checks failed (correlated blocks, drift, a banded USF
box, an onset fit without samples) carries the reason in ``problem``.
"""
from __future__ import annotations

import shutil

import numpy as np

from .dem_plots import (band_amplitude_figure, band_profile_figure, closure_comparison_figure, onset_growth_figure,
                        onset_profile_figure, usf_series_figure)
from .outputs import save_figure, write_csv
from .plot_common import status_columns

WANTS_OUT = True


def _closure(model):
    from .tasks import model_of
    return model_of(model)


def _status(r, n_particles, problem):
    return {"method": "lammps", "N": n_particles, "crosscheck": None, "crosscheck_ok": not problem, "missing": 0,
            "problem": problem}


def _clean(workdir):
    """Remove a finished task's LAMMPS work directory (and the analysis's, once empty)."""
    import os
    shutil.rmtree(workdir, ignore_errors=True)
    try:
        os.rmdir(os.path.dirname(workdir))
    except OSError:
        pass


def usf_task(model, phi, e, options, workdir):
    from ..analysis.dem import dem_usf
    from ..physics.base_state import USF
    m = _closure(model)
    r = dem_usf(phi, e, m.d, model=m, workdir=workdir, progress=False, **options)
    out = r.to_dict()
    out.pop("runs", None)
    src = r.runs[-1] if r.runs else r
    s = src.series
    out["series"] = {"strain": s.strain.values[::5].tolist(), **{q: s[q].values[::5].tolist() for q in ("T", "p", "tau")}}
    if r.runs:
        out["settings"]["transient"] = src.settings["transient"]
        out["settings"]["box"] = src.settings["box"]
    st = USF(phi, e, 1.0, m)
    out["theory"] = {m.label: {"T": float(st.T0), "p": float(st.p), "tau": float(st.eta), "friction": float(st.friction)}}
    out.update(_status(out, src.settings["box"]["N"], r.problem))
    _clean(workdir)
    return out


def onset_task(model, phi, e, L, options, workdir):
    from ..analysis.dem import dem_onset
    from .plot_common import plt_  # noqa: F401  (matplotlib only in the writers)
    m = _closure(model)
    r = dem_onset(phi, e, L, m.d, model=m, workdir=workdir, progress=False, **options)
    out = r.to_dict()
    from ..analysis.dem.onset import coarse_profile
    out["profile"] = coarse_profile(r.profiles)
    out.update(_status(out, r.settings["box"]["N"], r.problem))
    _clean(workdir)
    return out


def band_task(model, phi, e, L, options, workdir):
    from ..analysis.dem import dem_band
    m = _closure(model)
    r = dem_band(phi, e, L, m.d, model=m, workdir=workdir, progress=False, **options)
    out = r.to_dict()
    from ..analysis.dem.onset import coarse_profile
    out["profile"] = coarse_profile(r.profiles)
    out.update(_status(out, r.settings["box"]["N"], ""))
    _clean(workdir)
    return out


TASKS = {"dem_usf_task": usf_task, "dem_onset_task": onset_task, "dem_band_task": band_task}


def plan(kind, o, params, model, points, out):
    from ..analysis.dem.lammps import locate
    locate()            # no LAMMPS: refuse before anything is written (the error names the install step)
    jobs = []
    seen = []
    for p, e, *_ in points:
        if (p, e) not in seen:
            seen.append((p, e))
    for j, (p, e) in enumerate(seen):
        if kind == "dem_usf":
            opts = {"N": o.N, "stiffness": o.stiffness, "steps_per_contact": o.steps_per_contact, "strain": o.strain,
                    "transient": o.transient, "blocks": o.blocks, "seed": o.seed}
            jobs.append((f"u{j:04d}", ("dem_usf_task", dict(model=model, phi=p, e=e, options=opts,
                                                            workdir=str(out / f"u{j:04d}")))))
        else:
            from ..analysis.critical import critical_width
            Hc = float(critical_width(p, e, _closure(model)))
            heights = o.L if o.L is not None else [2 * Hc * m for m in o.L_over_2Hc]
            opts = {"strain": o.strain, "aspect": o.aspect, "stiffness": o.stiffness, "seed": o.seed}
            if kind == "dem_onset":
                opts["amplitude"] = o.amplitude
            else:
                opts["late"] = o.late
                from ..analysis.dem.band import check_band_height
                for L in heights:       # refuse before any particle runs: a band needs L > 2 H_c
                    check_band_height(p, e, float(L), _closure(model))
            for i, L in enumerate(heights):
                key = f"{'o' if kind == 'dem_onset' else 'b'}{j:03d}-{i:03d}"
                jobs.append((key, (f"{kind}_task", dict(model=model, phi=p, e=e, L=float(L), options=opts,
                                                        workdir=str(out / key)))))
    return jobs


def assemble(kind, parts, params):
    return parts


def _write_usf(stem, res, formats):
    files = []
    if "csv" in formats and res:
        cols = {k: np.array([r[k] for r in res], float) for k in ("phi", "e")}
        for q in ("T", "p", "tau", "friction", "N1", "N2", "Z"):
            cols[q] = np.array([r[q] for r in res], float)
            cols[q + "_err"] = np.array([r[q + "_err"] for r in res], float)
        for q in ("T", "p", "tau", "friction"):
            th = np.array([next(iter(r["theory"].values()))[q] for r in res])
            cols[q + "_closure"] = th
            cols[q + "_deviation"] = th / cols[q] - 1
        files.append(write_csv(f"{stem}.csv", {**cols, **status_columns(res)}))
    if "png" in formats and res:
        for j, r in enumerate(res[:4]):
            files.append(save_figure(usf_series_figure(r, r["theory"]), f"{stem}_series_{j}.png"))
        label = next(iter(res[0]["theory"]))
        files.append(save_figure(closure_comparison_figure(res, f"particles against {label}"), f"{stem}_closure.png"))
    return files


def _write_onset(stem, res, formats):
    files = []
    if "csv" in formats and res:
        keys = ("phi", "e", "L", "H_c", "L_over_2Hc", "omega", "omega_err", "omega_theory", "noise_floor",
                "late_amplitude")
        cols = {k: np.array([r[k] for r in res], float) for k in keys}
        for k in ("predicted_bands", "bands", "agrees"):
            cols[k] = np.array([bool(r[k]) for r in res], dtype=object)
        files.append(write_csv(f"{stem}.csv", {**cols, **status_columns(res)}))
    if "png" in formats and res:
        groups = {}
        for r in res:
            groups.setdefault((r["phi"], r["e"]), []).append(r)
        for j, rows in enumerate(groups.values()):
            files.append(save_figure(onset_growth_figure(rows), f"{stem}_growth_{j}.png"))
            files.append(save_figure(onset_profile_figure(rows), f"{stem}_profiles_{j}.png"))
    return files


def _write_band(stem, res, formats):
    files = []
    if "csv" in formats and res:
        keys = ("phi", "e", "L", "H_c", "L_over_2Hc", "amplitude_theory", "late_amplitude", "noise_floor")
        cols = {k: np.array([r[k] for r in res], float) for k in keys}
        cols["verdict"] = np.array([r["verdict"] for r in res], dtype=object)
        for q in ("phi", "u_dev", "T"):
            cols[f"max_abs_difference_{q}"] = np.array([r["differences"][q] for r in res], float)
        cols["phi_max_particles"] = np.array([r["differences"]["phi_max"][0] for r in res], float)
        cols["phi_max_theory"] = np.array([r["differences"]["phi_max"][1] for r in res], float)
        files.append(write_csv(f"{stem}.csv", {**cols, **status_columns(res)}))
    if "png" in formats and res:
        files.append(save_figure(band_amplitude_figure(res), f"{stem}_amplitude.png"))
        for j, r in enumerate(res):
            files.append(save_figure(band_profile_figure(r), f"{stem}_profiles_{j}.png"))
    return files


WRITERS = {"dem_usf": _write_usf, "dem_onset": _write_onset, "dem_band": _write_band}
