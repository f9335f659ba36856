"""Section ``shift``: sparse solves with the shift moved off the dominant
eigenvalue (``shift.csv``); dense QZ against shift-invert (``qz.csv``)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

import shearband_spectral as sb
from shearband_spectral.solvers.identify import identify_modes
from shearband_spectral.solvers.solve import rate_scale

from .config import BUILDERS, STATES, SolvePath
from .reference import Reference, assess, leading_six
from .rows import log, save_rows
from .solvers import dedalus_reset_matrices, raw_solver, solve_sigma
from .timing import _timing_cols, measure


def section_shift(cfg: dict, paths, out: Path) -> None:
    """Sparse solves at one N with the shift at the L1 dominant ω + offset·a30
    (offset 0: on the dominant, as ``dominant`` and this benchmark do; ``solve``
    nudges it by 1e-7 a30)."""
    rows = []
    N = cfg["shift_N"]
    for name in cfg["shift_states"]:
        state = sb.USF(*STATES[name])
        ref = Reference(state)
        scale = rate_scale(state)
        w = sb.dominant(state).omega.real
        for path in [p for p in paths if p.sparse]:
            for off in cfg["shift_offsets"]:
                sigma = solve_sigma(state, w + off * scale)
                row = dict(state=name, path=path.name, N=N, offset_a30=off, sigma=float(np.real(sigma)))
                try:
                    modes, lam, Z = raw_solver(path, state, N, sigma)()
                    lam6, Z6 = leading_six(lam, Z)
                    beta6 = identify_modes(modes, Z6)[0]
                    row.update(assess(ref, lam6, beta6, sigma))
                    row["betas"] = ";".join(str(int(b)) for b in beta6)
                    row["status"] = "ok"
                except Exception as exc:
                    row["status"] = f"failed: {type(exc).__name__}: {exc}"[:200]
                rows.append(row)
        log(f"  shift study {name} done")
    save_rows(out, "shift.csv", rows)
    # QZ on the unshifted pencil against shift-invert, dense, same N
    rows = []
    for name in cfg["qz_states"]:
        state = sb.USF(*STATES[name])
        ref = Reference(state)
        sigma = solve_sigma(state, None)
        for N in cfg["qz_N"]:
            for family in [p.family for p in paths if not p.sparse]:
                for algorithm in ("qz", "shift-invert"):
                    fn = _qz_solver(family, state, N, sigma, algorithm)
                    row = dict(state=name, family=family, algorithm=algorithm, N=N)
                    try:
                        first, ts, (modes, lam, Z) = measure(fn, 2 if cfg["reps"] is None else cfg["reps"],
                                                             dedalus_reset_matrices if family == "dedalus" else None)
                        lam6, Z6 = leading_six(lam, Z)
                        beta6 = identify_modes(modes, Z6)[0]
                        row.update(assess(ref, lam6, beta6, None))
                        row.update(_timing_cols("t", first, ts))
                        row["status"] = "ok"
                    except Exception as exc:
                        row["status"] = f"failed: {type(exc).__name__}: {exc}"[:200]
                    rows.append(row)
        log(f"  QZ study {name} done")
    save_rows(out, "qz.csv", rows)


def _qz_solver(family, state, N, sigma, algorithm):
    """Dense eigen-solve of one discretization by QZ (``scipy.linalg.eig(A, B)``;
    Dedalus: its own ``solve_dense``) or by the shift-invert the package uses."""
    if family == "dedalus":
        from shearband_spectral.operators.dedalus_form import dedalus_eigs
        return lambda: dedalus_eigs(state, N, sigma=sigma, algorithm=algorithm)
    if algorithm == "shift-invert":
        return raw_solver(SolvePath(family, False), state, N, sigma)
    import scipy.linalg as sla
    import scipy.sparse as sps

    def run():
        pencil = BUILDERS[family](state, N)
        A = pencil.A.toarray() if sps.issparse(pencil.A) else np.asarray(pencil.A)
        B = pencil.B.toarray() if sps.issparse(pencil.B) else np.asarray(pencil.B)
        lam, Z = sla.eig(A, B)
        ok = np.isfinite(lam)
        return pencil, lam[ok], Z[:, ok]
    return run
