"""The report's PNGs: convergence, accuracy against time per state, cost, sweeps."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shearband_spectral.scenes.outputs import save_figure

from .analysis import by_path
from .config import COLORS, STATE_LABEL, TOL
from .formatting import _num


def plots(a: dict, out: Path, dpi: int = 130) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    conv, states, paths = a["conv"], a["states"], a["paths"]
    clip = lambda v: max(_num(v), 1e-17)  # noqa: E731
    if states:
        _plot_convergence(plt, conv, states, paths, out, dpi, clip)
    if a["maps"]:
        _plot_sweeps(plt, a, out, dpi)


def _plot_convergence(plt, conv, states, paths, out, dpi, clip):
    ncol = 3
    nrow = math.ceil(len(states) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5 * ncol, 3.8 * nrow), squeeze=False)
    for ax, s in zip(axes.flat, states):
        for p in paths:
            rs = by_path(conv, s, p)
            if not rs:
                continue
            N = [r["N"] for r in rs]
            ax.loglog(N, [clip(r["err_max6"]) for r in rs], "-o", ms=3, color=COLORS[p], label=f"{p}, six leading")
            ax.loglog(N, [clip(r["err_lead"]) for r in rs], ":", color=COLORS[p], lw=1)
        ax.axhline(TOL, color="k", lw=0.6, ls="--")
        ax.set_xscale("log", base=2)
        ax.set_title(STATE_LABEL[s], fontsize=10)
        ax.set_xlabel("N")
        ax.set_ylabel("relative error")
        ax.grid(True, which="major", alpha=0.3)
    for ax in list(axes.flat)[len(states):]:
        ax.axis("off")
    h, lab = axes.flat[0].get_legend_handles_labels()
    (list(axes.flat)[len(states)] if len(states) < nrow * ncol else fig).legend(
        h, lab + [], loc="center", fontsize=8, title="solid: worst of six leading\ndotted: leading")
    fig.suptitle("Convergence of the leading eigenvalues against N", fontsize=12)
    fig.tight_layout()
    save_figure(fig, out / "convergence.png", dpi=dpi)
    for s in states:
        fig, ax = plt.subplots(figsize=(8.6, 4.6))
        for p in paths:
            rs = by_path(conv, s, p)
            rs_t = [r for r in rs if np.isfinite(_num(r.get("t_raw_median")))]
            ax.loglog([r["t_raw_median"] for r in rs_t], [clip(r["err_lead"]) for r in rs_t], "-o", ms=3,
                      color=COLORS[p], label=f"{p} (raw)")
            rc = [r for r in rs if np.isfinite(_num(r.get("t_checked_median")))]
            if rc:
                ax.loglog([r["t_checked_median"] for r in rc], [clip(r["checked_err_lead"]) for r in rc], "--s",
                          ms=3, mfc="none", color=COLORS[p], lw=0.8, label=f"{p} (checked)")
        ax.axhline(TOL, color="k", lw=0.6, ls="--")
        ax.set_xlabel("wall time [s] (median)")
        ax.set_ylabel("relative error of the leading eigenvalue")
        ax.set_title(f"Accuracy against time: {STATE_LABEL[s]}", fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
        fig.tight_layout()
        save_figure(fig, out / f"pareto_{s}.png", dpi=dpi)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6))
    for p in paths:
        rs = by_path(conv, "easy", p)
        if not rs:
            continue
        N = [r["N"] for r in rs]
        ax1.loglog(N, [_num(r["t_raw_median"]) for r in rs], "-o", ms=3, color=COLORS[p], label=f"{p} raw")
        rc = [r for r in rs if np.isfinite(_num(r.get("t_checked_median")))]
        ax1.loglog([r["N"] for r in rc], [r["t_checked_median"] for r in rc], "--", color=COLORS[p], lw=0.8,
                   label=f"{p} checked")
        rm = [r for r in rs if np.isfinite(_num(r.get("peak_traced_mb")))]
        ax2.loglog([r["N"] for r in rm], [r["peak_traced_mb"] for r in rm], "-o", ms=3, color=COLORS[p], label=p)
    for ax in (ax1, ax2):
        ax.set_xscale("log", base=2)
        ax.set_xlabel("N")
        ax.grid(True, which="major", alpha=0.3)
    ax1.set_ylabel("wall time [s] (median)")
    ax1.set_title("Solve time against N (easy state)", fontsize=10)
    ax2.set_ylabel("peak traced memory [MB] (raw solve)")
    ax2.set_title("Peak memory (tracemalloc) against N", fontsize=10)
    ax1.legend(fontsize=7, ncol=2)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out / "cost.png", dpi=dpi)


def _plot_sweeps(plt, a, out, dpi):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    kinds = []
    for r in a["maps"]:
        if r["kind"] not in kinds:
            kinds.append(r["kind"])
    for i, k in enumerate(kinds):
        rs = sorted([r for r in a["maps"] if r["kind"] == k], key=lambda r: r["n_points"])
        ext = bool(rs[0]["extrapolated"])
        x = [r["n_points"] for r in rs]
        ax.loglog(x, [r["t_median"] for r in rs], "--o" if ext else "-o", ms=4, color=f"C{i}",
                  label=k + (" (extrapolated)" if ext else ""))
        ax.fill_between(x, [r["t_min"] for r in rs], [r["t_max"] for r in rs], color=f"C{i}", alpha=0.2)
    ax.set_xlabel("points in the map")
    ax.set_ylabel("wall time [s]")
    ax.set_title("Growth-rate map cost (φ ∈ [0.05, 0.8], H ∈ [2, 200], e = 0.6)", fontsize=10)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out / "sweeps.png", dpi=dpi)
