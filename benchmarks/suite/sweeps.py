"""Section ``maps``: the 300 x 300 analytic growth-rate map against a
per-point loop, and a 20 x 20 map with the wall-bounded operator (``maps.csv``)."""
from __future__ import annotations

import time
import warnings
from pathlib import Path

import numpy as np

import shearband_spectral as sb
from shearband_spectral.analysis.dominant import Q_MAX, dominant_brute_force
from shearband_spectral.analysis.maps import growth_rate_map
from shearband_spectral.operators.reduced import reduced_matrix

from .rows import log, save_rows
from .timing import measure, stats


MAP_E = 0.6


def map_axes(n: int):
    return np.linspace(0.05, 0.8, n), np.geomspace(2.0, 200.0, n)


def n_beta(H) -> np.ndarray:
    return np.ceil(Q_MAX * np.asarray(H, float) / np.pi).astype(int)


def loop_point(phi, H) -> complex:
    """Per-point loop baseline: every β up to q_max H/π, one numpy.linalg.eigvals
    call per β (the 4 x 4 matrices assembled in one vectorised call per point)."""
    state = sb.USF(phi, MAP_E, H)
    L = reduced_matrix(state, np.arange(1, n_beta(H) + 1))
    best = -np.inf + 0j
    for j in range(L.shape[0]):
        w = np.linalg.eigvals(L[j])
        i = int(np.argmax(w.real))
        if w[i].real > best.real:
            best = complex(w[i])
    return best


def section_maps(cfg: dict, out: Path) -> None:
    rows = []
    for n in cfg["map_sizes"]:
        phis, Hs = map_axes(n)
        first, ts, m = measure(lambda: growth_rate_map(phis, MAP_E, Hs), cfg["reps"])
        s = stats(ts)
        rows.append(dict(kind="analytic (growth_rate_map)", n_side=n, n_points=n * n, measured_points=n * n,
                         extrapolated=False, t_median=s["median"], t_min=s["min"], t_max=s["max"], t_n=s["n"],
                         at_limit=int(m.at_limit.sum())))
        log(f"  analytic map {n}x{n}: {s['median']:.3f}s")
    # baselines on a strided subset of the full grid, extrapolated linearly in
    # the number of 4 x 4 solves (sum of q_max H/π over the points)
    n = cfg["map_full"]
    phis, Hs = map_axes(n)
    m_sub = cfg["loop_subset"]
    ii = np.unique(np.linspace(0, n - 1, m_sub).round().astype(int))
    pts = [(phis[i], Hs[j]) for i in ii for j in ii]
    work_sub = int(n_beta([h for _, h in pts]).sum())
    full_map = growth_rate_map(phis, MAP_E, Hs)
    for kind, fn in (("per-point loop (eigvals per point and beta)", lambda: [loop_point(p, h) for p, h in pts]),
                     ("per-point brute force (dominant_brute_force)",
                      lambda: [dominant_brute_force(sb.USF(p, MAP_E, h)).omega for p, h in pts])):
        first, ts, vals = measure(fn, 3 if cfg["reps"] is None else cfg["reps"])
        s = stats(ts)
        # agreement with the analytic map where its supremum is attained
        diff = []
        for (p, h), v in zip(pts, vals):
            i, j = int(np.argmin(np.abs(phis - p))), int(np.argmin(np.abs(Hs - h)))
            if not full_map.at_limit[i, j]:
                diff.append(abs(v - full_map.omega[i, j]) / max(abs(full_map.omega[i, j]), 1e-300))
        for size in cfg["map_sizes"]:
            ph, hs = map_axes(size)
            work = size * int(n_beta(hs).sum())
            scale = work / work_sub
            rows.append(dict(kind=kind, n_side=size, n_points=size * size, measured_points=len(pts),
                             extrapolated=True, t_median=s["median"] * scale, t_min=s["min"] * scale,
                             t_max=s["max"] * scale, t_n=s["n"], subset_of=n, subset_time=s["median"],
                             subset_betas=work_sub,
                             max_rel_diff_vs_analytic=float(max(diff)) if diff else np.nan))
        log(f"  {kind}: subset of {len(pts)} points ({work_sub} betas) {s['median']:.3f}s")
    # wall-bounded operator per point
    for n in cfg["wall_sizes"]:
        phis, Hs = map_axes(n)
        info = {}

        def wall_map():
            skipped, per_point, vals = 0, [], []
            for p in phis:
                for h in Hs:
                    t0 = time.perf_counter()
                    try:
                        with warnings.catch_warnings():
                            warnings.simplefilter("ignore", sb.CrossCheckWarning)
                            d = sb.dominant(sb.USF(p, MAP_E, h), method="ultraspherical")
                        vals.append((p, h, d.omega))
                    except ValueError:
                        skipped += 1       # supremum at the accumulation point: no finite grid
                    per_point.append(time.perf_counter() - t0)
            info.update(skipped=skipped, per_point=per_point, vals=vals)
        first, ts, _ = measure(wall_map, cfg["wall_reps"], warmup=False)
        s = stats(ts)
        diff = []
        for p, h, w in info["vals"]:
            a = sb.dominant(sb.USF(p, MAP_E, h))
            diff.append(abs(w - a.omega) / max(abs(a.omega), 1e-300))
        pp = stats(info["per_point"])
        rows.append(dict(kind="wall-bounded (dominant, ultraspherical)", n_side=n, n_points=n * n,
                         measured_points=n * n, extrapolated=False, t_median=s["median"], t_min=s["min"],
                         t_max=s["max"], t_n=s["n"], skipped_points=info["skipped"],
                         per_point_median=pp["median"], per_point_min=pp["min"], per_point_max=pp["max"],
                         max_rel_diff_vs_analytic=float(max(diff)) if diff else np.nan))
        log(f"  wall-bounded map {n}x{n}: {s['median']:.2f}s ({info['skipped']} skipped)")
    save_rows(out, "maps.csv", rows)
