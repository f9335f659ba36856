"""The units of work a scene is cut into.  Each task is a module-level
function of plain (picklable, JSON-able) arguments returning a JSON-able
dict, so it runs the same in this process, in a worker process or on a dask
worker, and its result can be stored for resuming."""
from __future__ import annotations

import time
import warnings

import numpy as np

from ..analysis.critical import onset_restitution, onset_width
from ..analysis.dominant import dominant, dominant_over_widths
from ..analysis.neutral import neutral_curve
from ..analysis.onset import onset_density
from ..physics.base_state import USF
from ..physics.friction import friction_coefficient
from ..physics.gdl import GDL
from ..solvers.solve import CrossCheckWarning, reference_eigenvalues, solve


def model_of(spec: dict) -> GDL:
    return GDL(spec["variant"], spec["phi_f"], spec["phi_c"])


def _state(spec, phi, e, H):
    return USF(phi, e, H, model_of(spec), spec["effects"])


def _c(z) -> dict:
    return {"re": float(np.real(z)), "im": float(np.imag(z))}


def spectrum_task(model, phi, e, H, method, N, k, target, n_report):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CrossCheckWarning)
        spec = solve(_state(model, phi, e, H), N, method=method, k=k, target=target)
    out = spec.to_dict()
    out["eigenvalues"] = out["eigenvalues"][:n_report]
    out.update(phi=phi, e=e, H=H, warnings=[str(w.message) for w in caught])
    return out


def dominant_task(model, phi, e, H, method, N):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CrossCheckWarning)
        d = dominant(_state(model, phi, e, H), method=method, N=N)
    out = {"phi": phi, "e": e, "H": H, "omega": _c(d.omega), "beta": d.beta,
           "at_accumulation_point": d.at_accumulation_point, "method": d.method,
           "warnings": [str(w.message) for w in caught]}
    if d.spectrum is not None:
        out.update(crosscheck=d.spectrum.crosscheck, crosscheck_ok=d.spectrum.crosscheck_ok, N=d.spectrum.N,
                   rejected=d.spectrum.rejected, missing=d.spectrum.missing)
    return out


def map_row_task(model, fixed, axis_values, H_values):
    """One row of a growth-rate map: all widths for one (φ, e), or (when H is
    fixed) a list of (φ, e) points at that width."""
    gdl, eff = model_of(model), model["effects"]
    if H_values is not None:
        w, b, lim = dominant_over_widths(fixed["phi"], fixed["e"], np.asarray(H_values), gdl, eff)
    else:
        res = [dominant_over_widths(p, e, np.array([fixed["H"]]), gdl, eff) for p, e in axis_values]
        w = np.array([r[0][0] for r in res])
        b = np.array([r[1][0] for r in res])
        lim = np.array([r[2][0] for r in res])
    return {"re": w.real.tolist(), "im": w.imag.tolist(), "beta": b.tolist(), "at_limit": lim.tolist()}


def wall_check_task(model, phi, e, H, method, beta_max=40):
    """Re-check one map point with the wall-bounded operator (skipped when the
    dominant mode needs a very fine grid or is the accumulation point)."""
    state = _state(model, phi, e, H)
    a = dominant(state)
    out = {"phi": phi, "e": e, "H": H, "analytic": _c(a.omega), "beta": a.beta}
    if a.beta is None or a.beta > beta_max:
        return {**out, "skipped": True}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        w = dominant(state, method=method)
    scale = max(abs(a.omega), 1e-6 * float(reference_scale(model, phi, e)))
    return {**out, "skipped": False, "wall": _c(w.omega), "relative_difference": abs(w.omega - a.omega) / scale}


def reference_scale(model, phi, e):
    from ..solvers.solve import rate_scale
    return rate_scale(_state(model, phi, e, 1.0))


def neutral_task(model, plane, fixed, num, method):
    c = neutral_curve(plane, fixed, num=num, method=method, model=model_of(model), effects=model["effects"])
    cols = c.as_columns()
    return {"plane": plane, "fixed": fixed, "parameter": c.parameter, "variable": c.variable,
            "columns": {k: np.asarray(v).tolist() for k, v in cols.items()},
            "crosscheck": c.crosscheck, "checked_points": c.checked_points, "method": method}


def onset_e_task(model, e):
    gdl, eff = model_of(model), model["effects"]
    phi_on = onset_density(e, gdl)
    try:
        H_on, phi_at = onset_width(e, gdl, eff)
    except ValueError:
        H_on, phi_at = float("inf"), float("nan")
    return {"e": e, "phi_onset": phi_on, "H_onset": H_on, "phi_at_H_onset": phi_at}


def onset_H_task(model, H):
    try:
        e_on = onset_restitution(H, model_of(model), model["effects"])
    except ValueError:
        e_on = float("nan")
    return {"H": H, "e_onset": e_on}


def eigenfunction_task(model, phi, e, H, method, N, modes, points):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        spec = solve(_state(model, phi, e, H), N, method=method)
    y = np.linspace(-0.5, 0.5, points)
    out = {"phi": phi, "e": e, "H": H, "y": y.tolist(), "modes": []}
    for i in range(min(modes, len(spec))):
        ef = spec.eigenfunction(i)(y)
        out["modes"].append({"omega": _c(spec.eigenvalues[i]), "beta": int(spec.beta[i]),
                             **{f: {"re": np.real(v).tolist(), "im": np.imag(v).tolist()} for f, v in ef.items()}})
    return out


def friction_task(model, e, num):
    gdl = model_of(model)
    phi = np.linspace(0.01, gdl.phi_c * 0.995, num)
    cf, dcf = friction_coefficient(phi, e, gdl, derivative=True)
    return {"e": e, "phi": phi.tolist(), "C_f": cf.tolist(), "dC_f_dphi": dcf.tolist(),
            "phi_onset": onset_density(e, gdl)}


def convergence_task(model, phi, e, H, method, N, k):
    state = _state(model, phi, e, H)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        spec = solve(state, N, method=method, k=k, resolution_tol=np.inf, min_purity=0.0)
    elapsed = time.perf_counter() - t0
    lam = spec.eigenvalues[:k]
    ref = reference_eigenvalues(state, lam, spec.beta[:k])
    err = float(np.max(np.abs(lam - ref) / np.abs(ref))) if lam.size else float("nan")
    return {"phi": phi, "e": e, "H": H, "method": method, "N": N, "error": err, "seconds": elapsed}


def figure_task(model, name, quick, out_dir, formats):
    from .figures import make_figure, plot_figure
    from .outputs import write_csv
    data = make_figure(name, model=model_of(model), effects=model["effects"], quick=quick)
    files = []
    stem = name.replace(":", "_")
    if "csv" in formats:
        for tname, cols in data.tables.items():
            files.append(str(write_csv(f"{out_dir}/{stem}_{tname}.csv", cols)))
    if "png" in formats:
        plot_figure(data, f"{out_dir}/{stem}.png")
        files.append(f"{out_dir}/{stem}.png")
    return {"name": name, "meta": data.meta, "files": files}


def simulate_task(model, phi, e, H, options, out_dir, formats):
    """One nonlinear run (``analysis.simulation.simulate``) in its own
    directory; an interrupted run resumes from its checkpoint there."""
    from ..analysis.simulation import simulate
    o = dict(options)
    res = simulate(_state(model, phi, e, H), o["t_end"], o["dt"], N=o["N"], init=o["init"], seed=o["seed"],
                   snapshot_every=o.get("snapshot_every"), checkpoint_every=o.get("checkpoint_every"),
                   out=out_dir, formats=[f for f in formats if f in ("json", "csv", "png", "netcdf")] + ["hdf5"],
                   quiet=True)
    return {"phi": phi, "e": e, "H": H, "dir": out_dir, **res.summary()}


TASKS = {f.__name__: f for f in (simulate_task, spectrum_task, dominant_task, map_row_task, wall_check_task, neutral_task,
                                 onset_e_task, onset_H_task, eigenfunction_task, friction_task,
                                 convergence_task, figure_task)}


def run_task(name: str, kwargs: dict) -> dict:
    return TASKS[name](**kwargs)
