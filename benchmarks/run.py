#!/usr/bin/env python
"""Accuracy and cost of every wall-bounded path, and of the parameter sweeps (issue 6).

    python benchmarks/run.py            # full run, ~10 min on 2 idle cores; writes benchmarks/results/
    python benchmarks/run.py --quick    # smoke run of ~10 s (tests/test_benchmarks_quick.py)
    python benchmarks/run.py --out DIR  # results elsewhere
    python benchmarks/run.py --sections convergence,race   # a subset (the report reads every CSV in --out)
    python benchmarks/run.py --report-only   # plots, summary.md (and docs tables) again from the CSVs

Sections (each writes its CSV; the report stage reads the CSVs back, draws the
PNGs, writes ``summary.md`` and, for a full run into benchmarks/results,
refreshes the generated tables of docs/accuracy.md):

convergence   relative error of the leading six eigenvalues against N for the
              six paths (ultraspherical / collocation / Dedalus, each dense and
              sparse shift-invert) on five states, with the raw and the checked
              solve time at every N; the "easy" state also gets the large-N
              cost points and the peak traced memory (``cost.csv``).
race          every path timed again at its own first N reaching 1e-10,
              round-robin, so that speed-ups compare solves under the same
              machine load (the goals use these).
shift         sparse solves with the shift moved off the dominant eigenvalue;
              dense QZ against shift-invert (``shift.csv``, ``qz.csv``).
issue3        the issue-3 benchmark of the default (ultraspherical) path: dense
              at N = 32..256, k = 6 sparse at N = 512..2048, time and peak
              memory (tracemalloc and the true peak RSS of a fresh process).
maps          the 300 x 300 analytic growth-rate map against a per-point loop,
              and a 20 x 20 map with the wall-bounded operator.

Reference values.  The error of an eigenvalue of mode β is measured against
the eigenvalue of the 4 x 4 L1(β) nearest to it (as ``reference_eigenvalues``
picks it), polished by Newton's method in 50-digit decimal arithmetic on the
exact (rational) characteristic polynomial of the double-precision L1 matrix:
the double-precision ``numpy.linalg.eigvals`` value is itself off by up to
~1e-12 (5e-12 near close packing) relative for the slow modes (``reference.csv``), which would otherwise
be the floor of every curve.

Error of a solve.  Its six leading eigenvalues (dense: largest real part;
sparse: the k = 6 returned nearest the shift, sorted by real part) are
identified (β from the eigenfunction) and compared with the exact value of that
β; independently, each of the six true leading eigenvalues (dense: the six
largest real parts of the whole analytic spectrum; sparse: the six nearest the
shift) must be found among the six computed ones.  ``err_max6`` is the worst of
both comparisons, ``err_lead`` the same for the first mode only, so a spurious
or a missing leading mode both count as errors.

Timing.  ``time.perf_counter`` around the call; one discarded warm-up call, then
7/5/3 repeats (warm-up below 0.02 s / 0.2 s / above; a warm-up over 2 s is kept as a repeat); medians with min-max and
IQR.  raw = pencil assembly + factorisation + eigen-solve (``dense_eigs`` /
``sparse_eigs`` / ``dedalus_eigs``), checked = the full ``solve`` (second
resolution, β identification, L1 cross-check).  Dedalus keeps its parsed
problem per N (as in a sweep over states) but rebuilds its matrices on every
timed call (as for a new state); its first call at each N, with the problem
built from scratch, is recorded as ``t_cold``.
"""
from __future__ import annotations

import argparse
import csv
import datetime as _dt
import gc
import importlib.metadata as _md
import json
import math
import os
import platform
import subprocess
import sys
import time
import tracemalloc
import warnings
from dataclasses import dataclass
from decimal import Decimal, getcontext
from fractions import Fraction
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.analysis.dominant import Q_MAX, dominant_brute_force  # noqa: E402
from shearband_spectral.analysis.maps import growth_rate_map  # noqa: E402
from shearband_spectral.operators.collocation import collocation_pencil  # noqa: E402
from shearband_spectral.operators.reduced import (homogeneous_modes, reduced_eigenvalues,  # noqa: E402
                                                  reduced_matrix, reduced_matrix_q)
from shearband_spectral.operators.ultraspherical import ultraspherical_pencil  # noqa: E402
from shearband_spectral.scenes.outputs import atomic_write_text, save_figure, write_csv  # noqa: E402
from shearband_spectral.solvers.eig import dense_eigs, sparse_eigs  # noqa: E402
from shearband_spectral.solvers.identify import identify_modes  # noqa: E402
from shearband_spectral.solvers.solve import rate_scale  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DEFAULT_OUT = HERE / "results"
TOL = 1e-10            # "resolved": relative error on the leading eigenvalue
FLOOR_GOAL = 1e-11     # round-off floor goal up to N = 512
K = 6                  # modes of a sparse solve / modes assessed

STATES = {             # (phi, e, H)
    "easy": (0.5, 0.6, 20.0),
    "large_channel": (0.6, 0.9, 1000.0),
    "close_packing": (0.81, 0.6, 50.0),
    "near_elastic": (0.6, 0.999, 200.0),
    "dilute": (0.01, 0.6, 20.0),
}
STATE_LABEL = {
    "easy": "easy (0.5, 0.6, 20)",
    "large_channel": "large channel (0.6, 0.9, 1000)",
    "close_packing": "near close packing (0.81, 0.6, 50)",
    "near_elastic": "near elastic (0.6, 0.999, 200)",
    "dilute": "dilute (0.01, 0.6, 20)",
}


@dataclass(frozen=True)
class SolvePath:
    family: str        # ultraspherical | collocation | dedalus
    sparse: bool

    @property
    def name(self) -> str:
        return f"{self.family}-{'sparse' if self.sparse else 'dense'}"

    @property
    def method(self) -> str:
        """``solve``'s method name."""
        if self.family == "dedalus":
            return "dedalus-sparse" if self.sparse else "dedalus"
        return self.family

    @property
    def ours(self) -> bool:
        return self.family != "dedalus"


ALL_PATHS = [SolvePath(f, s) for f in ("ultraspherical", "collocation", "dedalus") for s in (False, True)]
PATH_BY_NAME = {p.name: p for p in ALL_PATHS}
COLORS = {"ultraspherical-dense": "C0", "ultraspherical-sparse": "C9", "collocation-dense": "C1",
          "collocation-sparse": "C3", "dedalus-dense": "C2", "dedalus-sparse": "C4"}
BUILDERS = {"ultraspherical": ultraspherical_pencil, "collocation": collocation_pencil}


# ----------------------------------------------------------------- configuration

def config(quick: bool) -> dict:
    if quick:
        return dict(
            states=["easy", "large_channel"],
            N_dense=[32], N_sparse=[48], N_cost_sparse={},
            checked_cap={"dense": 32, "collocation-sparse": 48, "dedalus-sparse": 48, "ultraspherical-sparse": 48},
            memory_states=["easy"], memory_N=[32, 48], reps=1, dpi=40,
            issue3_dense=[32], issue3_sparse=[128], rss=[("ultraspherical-sparse", 128, "raw")],
            map_sizes=[10, 20], map_full=20, loop_subset=2, wall_sizes=[2], wall_reps=1,
            shift_states=["easy"], shift_N=48, shift_offsets=[0.0, 1e-3], qz_states=["easy"], qz_N=[32],
            race_rounds=2,
        )
    rss = ([("ultraspherical-dense", n, w) for n in (32, 64, 128, 256) for w in ("raw", "checked")]
           + [("ultraspherical-sparse", n, w) for n in (512, 1024, 2048) for w in ("raw", "checked")])
    return dict(
        states=list(STATES),
        N_dense=[12, 16, 24, 32, 48, 64, 80, 96, 128, 192, 256], N_dense_easy_only=[192],
        N_sparse=[12, 16, 24, 32, 48, 64, 80, 96, 128, 192, 256, 384, 512],
        # large-N cost points, "easy" state only
        N_cost_sparse={"ultraspherical-sparse": [768, 1024, 2048], "dedalus-sparse": [768, 1024, 2048]},
        # largest N with a timed checked solve (it solves at N and at 1.5 N);
        # the easy state (the cost curves) gets one more dense point
        checked_cap={"dense": 96, "dense-easy": 128, "collocation-sparse": 384, "dedalus-sparse": 512,
                     "ultraspherical-sparse": 4096},
        memory_states=["easy"], memory_N=[16, 32, 64, 128, 256, 512, 1024, 2048], reps=None,
        issue3_dense=[32, 64, 128, 256], issue3_sparse=[512, 1024, 2048], rss=rss,
        map_sizes=[50, 100, 200, 300], map_full=300, loop_subset=10, wall_sizes=[5, 10, 20], wall_reps=3,
        dpi=130, shift_states=list(STATES), shift_N=128, shift_offsets=SHIFT_OFFSETS,
        qz_states=["easy", "large_channel", "dilute"], qz_N=[32, 64, 128], race_rounds=7,
    )


# ----------------------------------------------------------------- small helpers

def log(msg: str) -> None:
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def dedalus_available() -> bool:
    try:
        from shearband_spectral.operators.dedalus_form import import_dedalus
        import_dedalus()
        return True
    except ImportError:
        return False


def dedalus_reset_matrices():
    """Force the next Dedalus solve to rebuild its matrices (new-state cost)."""
    from shearband_spectral.operators import dedalus_form as df
    for form in df._CACHE.values():
        form.values = None


def dedalus_cold():
    from shearband_spectral.operators import dedalus_form as df
    df.clear_cache()


def solve_sigma(state, target):
    """The shift ``solve`` factorises at for this target (same nudge)."""
    scale = rate_scale(state)
    sigma = 1e-3 * scale if target is None else complex(target)
    sigma = complex(sigma) + 1e-7 * max(abs(sigma), scale)
    return sigma.real if sigma.imag == 0 else sigma


def stats(ts) -> dict:
    ts = np.asarray(ts, float)
    if ts.size == 0:
        return dict(median=np.nan, min=np.nan, max=np.nan, q25=np.nan, q75=np.nan, n=0)
    q25, med, q75 = np.percentile(ts, [25, 50, 75])
    return dict(median=float(med), min=float(ts.min()), max=float(ts.max()), q25=float(q25), q75=float(q75),
                n=int(ts.size))


def measure(fn, reps=None, before=None, cold=None, warmup=True):
    """(t_first, repeat times, last output): one warm-up call (after ``cold``),
    then ``reps`` timed calls, each after ``before`` (not timed).  As in
    ``timeit``, the garbage collector is run once first and kept off while
    timing.  ``warmup=False`` (calls of many seconds) counts the first call
    as one of the repeats."""
    if cold is not None:
        cold()
    if before is not None:
        before()
    gc.collect()
    enabled = gc.isenabled()
    gc.disable()
    try:
        t0 = time.perf_counter()
        out = fn()
        first = time.perf_counter() - t0
        n = reps if reps is not None else (7 if first < 0.02 else 5 if first < 0.2 else 3)
        if first > 2.0 and cold is None:
            warmup = False             # a call of seconds is its own warm-up: count it
        ts = [] if warmup else [first]
        for _ in range(n - (0 if warmup else 1)):
            if before is not None:
                before()
            t0 = time.perf_counter()
            out = fn()
            ts.append(time.perf_counter() - t0)
    finally:
        if enabled:
            gc.enable()
    return first, ts, out


def traced_peak_mb(fn, before=None) -> float:
    """Peak of the memory allocated through Python's allocators during fn()
    (tracemalloc: numpy/scipy arrays included, C-library internals such as
    SuperLU's factors and LAPACK's Fortran workspace not)."""
    if before is not None:
        before()
    gc.collect()
    tracemalloc.start()
    try:
        fn()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak / 2**20


def fit_exponent(N, t):
    N, t = np.asarray(N, float), np.asarray(t, float)
    ok = np.isfinite(t) & (t > 0)
    if ok.sum() < 2:
        return np.nan
    return float(np.polyfit(np.log(N[ok]), np.log(t[ok]), 1)[0])


def rows_to_columns(rows: list[dict]) -> dict:
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    cols = {}
    for k in keys:
        vals = [r.get(k, np.nan) for r in rows]
        vals = [np.nan if v is None else v for v in vals]
        if any(isinstance(v, str) for v in vals):
            vals = ["" if (isinstance(v, float) and math.isnan(v)) else str(v) for v in vals]
        cols[k] = vals
    return cols


def save_rows(out: Path, name: str, rows: list[dict]) -> None:
    if rows:
        write_csv(out / name, rows_to_columns(rows))
        log(f"wrote {out / name} ({len(rows)} rows)")


def _parse(v: str):
    if v in ("True", "False"):
        return v == "True"
    try:
        return float(v) if any(c in v for c in ".eEn") else int(v)
    except ValueError:
        return v


def read_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [{k: _parse(v) for k, v in r.items()} for r in csv.DictReader(fh)]


# ----------------------------------------------------------------- exact reference

getcontext().prec = 50


def _charpoly(A) -> list:
    """Exact characteristic polynomial (Faddeev–LeVerrier in rationals) of the
    double-precision matrix A: p(x) = sum c[k] x^(n-k)."""
    n = A.shape[0]
    a = [[Fraction(float(x)) for x in row] for row in np.asarray(A)]
    M = [[Fraction(0)] * n for _ in range(n)]
    c = [Fraction(1)]
    for k in range(1, n + 1):
        AM = [[sum(a[i][l] * M[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
        M = [[AM[i][j] + (c[-1] if i == j else 0) for j in range(n)] for i in range(n)]
        AM = [[sum(a[i][l] * M[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
        c.append(-sum(AM[i][i] for i in range(n)) / k)
    return [Decimal(x.numerator) / Decimal(x.denominator) for x in c]


def _newton(c, z: complex) -> complex:
    zr, zi = Decimal(z.real), Decimal(z.imag)
    tiny = Decimal(10) ** -45
    for _ in range(80):
        pr = pi = dr = di = Decimal(0)
        for ck in c:
            dr, di = dr * zr - di * zi + pr, dr * zi + di * zr + pi
            pr, pi = pr * zr - pi * zi + ck, pr * zi + pi * zr
        den = dr * dr + di * di
        if den == 0:
            break
        sr, si = (pr * dr + pi * di) / den, (pi * dr - pr * di) / den
        zr, zi = zr - sr, zi - si
        if abs(sr) + abs(si) <= tiny * (abs(zr) + abs(zi)):
            break
    w = complex(float(zr), float(zi))
    # a polish that wanders off (never seen) falls back to the double value
    return w if abs(w - z) <= 1e-6 * max(abs(z), 1e-300) else z


class Reference:
    """Exact (polished) L1 eigenvalues of one state and its true leading modes."""

    def __init__(self, state, beta_max: int = 3000):
        self.state = state
        self.floor = 1e-6 * rate_scale(state)
        b = np.arange(1, beta_max + 1)
        w = reduced_eigenvalues(state, b)
        self._w = np.concatenate([w.ravel(), homogeneous_modes(state)[-1:]])
        self._b = np.concatenate([np.repeat(b, w.shape[-1]), [0]])
        self._roots = {}

    def roots(self, beta: int) -> np.ndarray:
        """Polished eigenvalues of L1(β) (β = 0: the thermal mode only)."""
        beta = int(beta)
        if beta not in self._roots:
            if beta == 0:
                A, w = reduced_matrix_q(self.state, 0.0), homogeneous_modes(self.state)[-1:]
            else:
                A, w = reduced_matrix(self.state, beta), reduced_eigenvalues(self.state, beta)
            c = _charpoly(A)
            self._roots[beta] = (np.asarray(w, complex), np.array([_newton(c, complex(z)) for z in w]))
        return self._roots[beta][1]

    def float_roots(self, beta: int) -> np.ndarray:
        self.roots(beta)
        return self._roots[int(beta)][0]

    def exact(self, lam, beta) -> np.ndarray:
        """Polished L1 eigenvalue of mode β nearest each λ."""
        out = np.empty(len(lam), complex)
        for i, (z, b) in enumerate(zip(lam, beta)):
            r = self.roots(b)
            out[i] = r[np.argmin(np.abs(r - z))]
        return out

    def true_set(self, sigma=None, n: int = K):
        """(ω, β) of the n true leading modes: the largest real parts, or the n
        nearest σ; sorted by decreasing real part, polished."""
        if sigma is None:
            idx = np.lexsort((-self._w.imag, -self._w.real))[:n]
        else:
            idx = np.argsort(np.abs(self._w - sigma), kind="stable")[:n]
        w, b = self._w[idx], self._b[idx]
        w = self.exact(w, b)
        o = np.lexsort((-w.imag, -w.real))
        return w[o], b[o]


def assess(ref: Reference, lam6, beta6, sigma_sparse) -> dict:
    """err_lead / err_max6 (see module docstring) of six computed eigenvalues
    (sorted by decreasing real part) with their identified β."""
    lam6 = np.asarray(lam6, complex)
    if lam6.size == 0:
        return dict(err_lead=np.inf, err_max6=np.inf)
    exact = ref.exact(lam6, beta6)
    e_id = np.abs(lam6 - exact) / np.maximum(np.abs(exact), ref.floor)
    true, _ = ref.true_set(sigma_sparse, n=K)
    pool = np.concatenate([lam6, lam6.conj()])
    e_miss = np.min(np.abs(true[:, None] - pool[None, :]), axis=1) / np.maximum(np.abs(true), ref.floor)
    if lam6.size < K:
        e_miss[lam6.size:] = np.maximum(e_miss[lam6.size:], np.inf)
    return dict(err_lead=float(max(e_id[0], e_miss[0])), err_max6=float(max(e_id.max(), e_miss.max())))


def leading_six(lam, Z):
    lam = np.asarray(lam)
    ok = np.isfinite(lam)
    lam, Z = lam[ok], Z[:, ok]
    o = np.lexsort((-lam.imag, -lam.real))[:K]
    return lam[o], Z[:, o]


# ----------------------------------------------------------------- solvers under test

def raw_solver(path: SolvePath, state, N: int, sigma):
    if path.family == "dedalus":
        from shearband_spectral.operators.dedalus_form import dedalus_eigs

        def run():
            return dedalus_eigs(state, N, k=K if path.sparse else None, sigma=sigma, sparse=path.sparse)
        return run
    build = BUILDERS[path.family]

    def run():
        pencil = build(state, N)
        lam, Z = sparse_eigs(pencil, K, sigma) if path.sparse else dense_eigs(pencil, sigma)
        return pencil, lam, Z
    return run


def checked_solver(path: SolvePath, state, N: int, target):
    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sb.CrossCheckWarning)
            return sb.solve(state, N, method=path.method, k=K if path.sparse else None, target=target)
    return run


def _timing_cols(prefix: str, first, ts) -> dict:
    s = stats(ts)
    return {f"{prefix}_median": s["median"], f"{prefix}_min": s["min"], f"{prefix}_max": s["max"],
            f"{prefix}_q25": s["q25"], f"{prefix}_q75": s["q75"], f"{prefix}_n": s["n"], f"{prefix}_first": first}


def run_point(path: SolvePath, name: str, state, ref: Reference, N: int, cfg: dict, *, checked: bool,
              memory: bool) -> dict:
    dominant_w = sb.dominant(state).omega
    target = dominant_w.real if path.sparse else None
    sigma = solve_sigma(state, target)
    row = dict(state=name, path=path.name, N=N, sigma=float(np.real(sigma)), status="ok")
    is_ded = path.family == "dedalus"
    before = dedalus_reset_matrices if is_ded else None
    cold = dedalus_cold if is_ded else None
    try:
        first, ts, (modes, lam, Z) = measure(raw_solver(path, state, N, sigma), cfg["reps"], before, cold)
        row["size"] = int(Z.shape[0])
        row.update(_timing_cols("t_raw", first, ts))
        if is_ded:
            row["t_cold"] = first
        lam6, Z6 = leading_six(lam, Z)
        beta6, purity, _ = identify_modes(modes, Z6)
        row.update(assess(ref, lam6, beta6, sigma if path.sparse else None))
        row["lead_re"], row["lead_im"] = float(lam6[0].real), float(lam6[0].imag)
        row["betas"] = ";".join(str(int(b)) for b in beta6)
        row["min_purity"] = float(np.min(purity))
        if memory:
            row["peak_traced_mb"] = traced_peak_mb(raw_solver(path, state, N, sigma), before)
    except Exception as exc:          # a failed solve is a data point, not a crash
        row["status"] = f"raw failed: {type(exc).__name__}: {exc}"[:200]
        log(f"  {path.name} {name} N={N}: {row['status']}")
        return row
    if checked:
        try:
            # the form at N is cached from the raw solve; the warm-up builds the one at N_check
            first, ts, spec = measure(checked_solver(path, state, N, target), cfg["reps"], before)
            row.update(_timing_cols("t_checked", first, ts))
            n = min(K, len(spec))
            a = assess(ref, spec.eigenvalues[:n], spec.beta[:n], sigma if path.sparse else None)
            row["checked_err_lead"], row["checked_err_max6"] = a["err_lead"], a["err_max6"]
            row["checked_kept"], row["checked_rejected"] = len(spec), spec.rejected
            row["checked_crosscheck"] = float(spec.crosscheck)
            if memory:
                row["peak_traced_mb_checked"] = traced_peak_mb(checked_solver(path, state, N, target), before)
        except Exception as exc:
            row["status"] = f"checked failed: {type(exc).__name__}: {exc}"[:200]
            log(f"  {path.name} {name} N={N}: {row['status']}")
    return row


def section_convergence(cfg: dict, paths, out: Path) -> None:
    rows = []
    for name in cfg["states"]:
        state = sb.USF(*STATES[name])
        ref = Reference(state)
        t_state = time.perf_counter()
        for path in paths:
            grid = list(cfg["N_sparse"] if path.sparse else cfg["N_dense"])
            if name != "easy" and not path.sparse:
                grid = [n for n in grid if n not in cfg.get("N_dense_easy_only", [])]
            if name == "easy":
                grid += cfg["N_cost_sparse"].get(path.name, [])
            caps = cfg["checked_cap"]
            cap = caps[path.name] if path.sparse else caps.get(f"dense-{name}", caps["dense"])
            for N in grid:
                t0 = time.perf_counter()
                row = run_point(path, name, state, ref, N, cfg, checked=N <= cap,
                                memory=name in cfg["memory_states"] and N in cfg["memory_N"])
                rows.append(row)
                log(f"  {name:14s} {path.name:22s} N={N:5d} err_lead={row.get('err_lead', np.nan):.1e} "
                    f"err6={row.get('err_max6', np.nan):.1e} raw={row.get('t_raw_median', np.nan):.4f}s "
                    f"checked={row.get('t_checked_median', np.nan):.4f}s ({time.perf_counter() - t0:.1f}s)")
        log(f"state {name} done in {time.perf_counter() - t_state:.1f}s")
        # the float reference the package uses, against the polished one
    save_rows(out, "convergence.csv", rows)
    ref_rows = []
    for name in cfg["states"]:
        ref = Reference(sb.USF(*STATES[name]))
        w, b = ref.true_set(None, n=8)
        for beta in sorted(set(int(x) for x in b)):
            fl, ex = ref.float_roots(beta), ref.roots(beta)
            for z, r in zip(fl, ex):
                ref_rows.append(dict(state=name, beta=beta, exact_re=r.real, exact_im=r.imag,
                                     float_rel_error=float(abs(z - r) / max(abs(r), ref.floor))))
    save_rows(out, "reference.csv", ref_rows)


# ----------------------------------------------------------------- head-to-head at the resolving N

def section_race(cfg: dict, paths, out: Path) -> None:
    """Every path at its own first N reaching TOL on the leading eigenvalue
    (from convergence.csv), timed round-robin: each round runs every path
    once (raw, then checked), the order rotating from round to round, so that
    all of them see the same machine load; speed-ups are taken per round."""
    conv = read_rows(out / "convergence.csv")
    rows = []
    for name in cfg["states"]:
        state = sb.USF(*STATES[name])
        target = sb.dominant(state).omega.real
        jobs = []
        for path in paths:
            rs = by_path(conv, name, path.name)
            for which, key in (("raw", "err_lead"), ("checked", "checked_err_lead")):
                r, _ = time_to_tol(rs, key=key)
                if r is None:
                    continue
                N = int(r["N"])
                if which == "raw":
                    fn = raw_solver(path, state, N, solve_sigma(state, target if path.sparse else None))
                else:
                    fn = checked_solver(path, state, N, target if path.sparse else None)
                jobs.append((path, which, N, fn))
        if not jobs:
            continue
        times = {(p.name, w): [] for p, w, _, _ in jobs}
        n_rounds = cfg["race_rounds"]
        for rnd in range(n_rounds + 1):                       # round 0: warm-up, discarded
            k = rnd % len(jobs)
            for path, which, N, fn in jobs[k:] + jobs[:k]:
                if path.family == "dedalus":
                    dedalus_reset_matrices()
                gc.collect()
                t0 = time.perf_counter()
                fn()
                dt = time.perf_counter() - t0
                if rnd:
                    times[(path.name, which)].append(dt)
        for path, which, N, _ in jobs:
            ts = np.asarray(times[(path.name, which)])
            ded = [np.asarray(times[(q.name, which)]) for q, w, _, _ in jobs if q.family == "dedalus" and w == which]
            row = dict(state=name, path=path.name, solve=which, N=N, **{f"t_{k}": v for k, v in stats(ts).items()})
            if ded:
                fastest = np.min(np.vstack(ded), axis=0)           # the faster Dedalus path, round by round
                sp = stats(fastest / ts)
                row.update(dedalus_t_median=float(np.median(fastest)), speedup_median=sp["median"],
                           speedup_min=sp["min"], speedup_max=sp["max"])
            rows.append(row)
        log(f"  head-to-head {name}: {n_rounds} rounds of {len(jobs)} solves")
    save_rows(out, "race.csv", rows)


# ----------------------------------------------------------------- where to put the shift

SHIFT_OFFSETS = [0.0, 1e-6, 1e-4, 1e-3, 1e-2, 1e-1]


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
                    beta6, _, _ = identify_modes(modes, Z6)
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
                        beta6, _, _ = identify_modes(modes, Z6)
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


# ----------------------------------------------------------------- issue 3 + true peak RSS

def _proc_status_mb(key: str) -> float:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return float(line.split()[1]) / 1024          # kB
    except OSError:
        pass
    return np.nan


def rss_probe(path_name: str, N: int, which: str) -> None:
    """Run in a fresh process: peak RSS of one solve of the easy state.

    ``ru_maxrss`` cannot be used: Linux carries the parent's high-water mark
    over fork + exec, so every child of a large benchmark process reports the
    parent's size.  The process's own mm high-water mark (VmHWM) is fresh
    after exec and is reset to the current RSS just before the solve
    (``/proc/self/clear_refs`` = 5), so VmHWM afterwards is the true peak
    during the solve."""
    path = PATH_BY_NAME[path_name]
    state = sb.USF(*STATES["easy"])
    target = sb.dominant(state).omega.real if path.sparse else None
    sigma = solve_sigma(state, target)
    small = 16
    # warm-up at a small N loads every library and code path first
    (raw_solver(path, state, small, sigma) if which == "raw" else checked_solver(path, state, small, target))()
    fn = raw_solver(path, state, N, sigma) if which == "raw" else checked_solver(path, state, N, target)
    gc.collect()
    base = _proc_status_mb("VmRSS")
    try:
        Path("/proc/self/clear_refs").write_text("5")
        reset = True
    except OSError:
        reset = False
    t0 = time.perf_counter()
    fn()
    dt = time.perf_counter() - t0
    peak = _proc_status_mb("VmHWM")
    print(json.dumps({"baseline_mb": base, "peak_mb": peak, "time": dt, "hwm_reset": reset}))


def run_rss(path_name: str, N: int, which: str) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--rss-probe", path_name, str(N), which]
    env = dict(os.environ, OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env, check=True)
        return json.loads(res.stdout.strip().splitlines()[-1])
    except Exception as exc:
        log(f"rss probe {path_name} N={N} {which} failed: {exc}")
        return {"baseline_mb": np.nan, "peak_mb": np.nan, "time": np.nan}


def section_issue3(cfg: dict, out: Path) -> None:
    state = sb.USF(*STATES["easy"])
    ref = Reference(state)
    rows = []
    # fresh processes, two at a time (memory only; nothing else is timed meanwhile)
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=2) as pool:
        res = list(pool.map(lambda a: run_rss(*a), cfg["rss"]))
    rss = dict(zip(map(tuple, cfg["rss"]), res))
    for sparse, grid in ((False, cfg["issue3_dense"]), (True, cfg["issue3_sparse"])):
        path = SolvePath("ultraspherical", sparse)
        target = sb.dominant(state).omega.real if sparse else None
        sigma = solve_sigma(state, target)
        for N in grid:
            row = dict(solve=f"{'k=6 sparse shift-invert' if sparse else 'dense shift-invert'}", path=path.name, N=N)
            first, ts, (pencil, lam, Z) = measure(raw_solver(path, state, N, sigma), cfg["reps"])
            row["size"] = int(pencil.size)
            row.update(_timing_cols("t_raw", first, ts))
            lam6, Z6 = leading_six(lam, Z)
            beta6, _, _ = identify_modes(pencil, Z6)
            row.update(assess(ref, lam6, beta6, sigma if sparse else None))
            first, ts, spec = measure(checked_solver(path, state, N, target), cfg["reps"])
            row.update(_timing_cols("t_checked", first, ts))
            row["N_check"] = spec.N_check
            row["peak_traced_mb_raw"] = traced_peak_mb(raw_solver(path, state, N, sigma))
            row["peak_traced_mb_checked"] = traced_peak_mb(checked_solver(path, state, N, target))
            for which in ("raw", "checked"):
                r = rss.get((path.name, N, which), {"baseline_mb": np.nan, "peak_mb": np.nan})
                row[f"rss_baseline_mb_{which}"] = r["baseline_mb"]
                row[f"rss_peak_mb_{which}"] = r["peak_mb"]
            rows.append(row)
            log(f"  issue3 {path.name} N={N}: raw {row['t_raw_median']:.4f}s checked {row['t_checked_median']:.4f}s "
                f"traced {row['peak_traced_mb_raw']:.1f}/{row['peak_traced_mb_checked']:.1f} MB")
    save_rows(out, "issue3.csv", rows)


# ----------------------------------------------------------------- sweeps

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


# ----------------------------------------------------------------- machine

def machine() -> dict:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def version(pkg):
        try:
            return _md.version(pkg)
        except _md.PackageNotFoundError:
            return "not installed"
    blas = "unknown"
    try:
        cfg = np.show_config(mode="dicts")
        b = cfg["Build Dependencies"]["blas"]
        blas = f"{b.get('name')} {b.get('version')}"
    except Exception:
        pass
    commit = "unknown"
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True,
                                timeout=10).stdout.strip() or "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "src"], cwd=REPO, capture_output=True,
                               text=True, timeout=10).stdout.strip()
        if dirty:
            commit += " (src/ with uncommitted changes)"
    except (OSError, subprocess.SubprocessError):
        pass
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    return {
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "platform": platform.platform(), "python": platform.python_version(), "cpu": cpu,
        "cores": os.cpu_count(), "cores_available": affinity,
        "memory_gb": round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1),
        "numpy": np.__version__, "scipy": version("scipy"), "dedalus": version("dedalus"),
        "matplotlib": version("matplotlib"), "shearband_spectral": sb.__version__, "blas": blas,
        "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", ""), "commit": commit,
        "load_start": " ".join(f"{x:.2f}" for x in os.getloadavg()),
    }


# ----------------------------------------------------------------- report: analysis of the CSVs

def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return np.nan
    return v


def by_path(rows, state, path):
    rs = [r for r in rows if r["state"] == state and r["path"] == path and r.get("status") == "ok"]
    return sorted(rs, key=lambda r: r["N"])


def time_to_tol(rs, tol=TOL, key="err_lead"):
    """First grid N with err <= tol at it and at the next grid N (or it is the
    last): (row or None, best row)."""
    ok = [r for r in rs if np.isfinite(_num(r.get(key)))]
    if not ok:
        return None, None
    best = min(ok, key=lambda r: _num(r[key]))
    for i, r in enumerate(ok):
        nxt = ok[i + 1] if i + 1 < len(ok) else None
        if _num(r[key]) <= tol and (nxt is None or _num(nxt[key]) <= tol):
            return r, best
    return None, best


def analyse(out: Path) -> dict:
    conv = read_rows(out / "convergence.csv")
    states = [s for s in STATES if any(r["state"] == s for r in conv)]
    paths = [p.name for p in ALL_PATHS if any(r["path"] == p.name for r in conv)]
    tta = []
    for s in states:
        hit = {p: time_to_tol(by_path(conv, s, p)) for p in paths}
        hitc = {p: time_to_tol(by_path(conv, s, p), key="checked_err_lead") for p in paths}

        def best_dedalus(h, which):
            vals = [_num(h[p][0].get(which)) for p in paths if p.startswith("dedalus") and h[p][0] is not None]
            vals = [v for v in vals if np.isfinite(v)]
            return min(vals) if vals else np.nan
        ded = {"t_raw_median": best_dedalus(hit, "t_raw_median"), "t_cold": best_dedalus(hit, "t_cold"),
               "t_checked_median": best_dedalus(hitc, "t_checked_median")}
        for p in paths:
            r, best = hit[p]
            rc, bestc = hitc[p]
            row = dict(state=s, path=p, reached=r is not None, N=r["N"] if r else np.nan,
                       err=_num(r["err_lead"]) if r else np.nan,
                       t_raw=_num(r.get("t_raw_median")) if r else np.nan,
                       t_raw_min=_num(r.get("t_raw_min")) if r else np.nan,
                       t_raw_max=_num(r.get("t_raw_max")) if r else np.nan,
                       best_err=_num(best["err_lead"]) if best else np.nan,
                       best_N=best["N"] if best else np.nan,
                       reached_checked=rc is not None, N_checked=rc["N"] if rc else np.nan,
                       t_checked=_num(rc.get("t_checked_median")) if rc else np.nan,
                       t_checked_min=_num(rc.get("t_checked_min")) if rc else np.nan,
                       t_checked_max=_num(rc.get("t_checked_max")) if rc else np.nan,
                       best_err_checked=_num(bestc["checked_err_lead"]) if bestc else np.nan,
                       best_N_checked=bestc["N"] if bestc else np.nan)
            row["speedup_raw_vs_dedalus"] = ded["t_raw_median"] / row["t_raw"]
            row["speedup_checked_vs_dedalus"] = ded["t_checked_median"] / row["t_checked"]
            row["speedup_raw_vs_dedalus_cold"] = ded["t_cold"] / row["t_raw"]
            row["dedalus_best_raw"] = ded["t_raw_median"]
            row["dedalus_best_checked"] = ded["t_checked_median"]
            tta.append(row)
    # round-off floor: worst error of the six leading modes from the first N
    # resolving them (two consecutive grid points <= TOL) up to N = 512
    floors = []
    for s in states:
        for p in paths:
            rs = by_path(conv, s, p)
            row = dict(state=s, path=p)
            for key, tag in (("err_lead", "lead"), ("err_max6", "max6")):
                r0, _ = time_to_tol(rs, key=key)
                n0 = r0["N"] if r0 else np.nan
                incl = [r for r in rs if r0 is not None and n0 <= r["N"] <= 512]
                # the plateau: from twice the resolving N (spectral convergence
                # has squared the truncation error by then) up to N = 512
                up = [r for r in rs if r0 is not None and 2 * n0 <= r["N"] <= 512]
                row[f"N_from_{tag}"] = n0
                row[f"plateau_N_from_{tag}"] = up[0]["N"] if up else np.nan
                row[f"N_to_{tag}"] = up[-1]["N"] if up else np.nan
                row[f"floor_{tag}"] = max(_num(r[key]) for r in up) if up else np.nan
                row[f"worst_from_resolving_{tag}"] = max(_num(r[key]) for r in incl) if incl else np.nan
            # growth of the leading error on the plateau (fitted only where it
            # rises above the 1e-12 noise level)
            n0 = row["plateau_N_from_lead"]
            big = [r for r in rs if np.isfinite(n0) and n0 <= r["N"] <= 512]
            errs = [max(_num(r["err_lead"]), 1e-17) for r in big]
            row["growth_exponent"] = (fit_exponent([r["N"] for r in big], errs)
                                      if len(big) >= 3 and max(errs) > 1e-12 else np.nan)
            floors.append(row)
    # cost vs N on the easy state
    fits = []
    for p in paths:
        rs = by_path(conv, "easy", p)
        lo = 96 if "dense" in p else 256
        for key in ("t_raw_median", "t_checked_median", "peak_traced_mb"):
            sel = [r for r in rs if r["N"] >= lo and np.isfinite(_num(r.get(key)))]
            if len(sel) >= 2:
                fits.append(dict(path=p, quantity=key, N_min=sel[0]["N"], N_max=sel[-1]["N"],
                                 exponent=fit_exponent([r["N"] for r in sel], [_num(r[key]) for r in sel])))
    return dict(conv=conv, states=states, paths=paths, tta=tta, floors=floors, fits=fits,
                issue3=read_rows(out / "issue3.csv"), maps=read_rows(out / "maps.csv"),
                shift=read_rows(out / "shift.csv"), qz=read_rows(out / "qz.csv"),
                race=read_rows(out / "race.csv"),
                reference=read_rows(out / "reference.csv"))


def goals(a: dict) -> list[dict]:
    tta, out = a["tta"], []

    def ours_fastest(state, key, family=None):
        flag = "reached" if key == "t_raw" else "reached_checked"
        rs = [r for r in tta if r["state"] == state and PATH_BY_NAME[r["path"]].ours and r[flag]
              and np.isfinite(r[key]) and (family is None or PATH_BY_NAME[r["path"]].family == family)]
        return min(rs, key=lambda r: r[key]) if rs else None

    race = a.get("race") or []

    def race_fastest(state, which, family=None):
        rs = [r for r in race if r["state"] == state and r["solve"] == which and PATH_BY_NAME[r["path"]].ours
              and (family is None or PATH_BY_NAME[r["path"]].family == family)]
        return min(rs, key=lambda r: r["t_median"]) if rs else None

    for s in ("easy", "large_channel"):
        for key, ded_key, label in (("t_raw", "dedalus_best_raw", "raw"), ("t_checked", "dedalus_best_checked",
                                                                           "checked")):
            goal = (f"fastest of our paths reaches 1e-10 on the leading eigenvalue >= 3x sooner than the faster "
                    f"Dedalus path: {STATE_LABEL[s]}, {label} solve")
            r = race_fastest(s, label)
            if r is not None and np.isfinite(_num(r.get("speedup_median"))):
                u = race_fastest(s, label, "ultraspherical")
                extra = (f"; fastest ultraspherical: {u['path']} N={int(u['N'])} {fmt_t(u['t_median'])}, "
                         f"{u['speedup_median']:.1f}x" if u is not None and u["path"] != r["path"] else "")
                out.append(dict(goal=goal, target=">= 3x",
                                measured=f"{r['speedup_median']:.1f}x [{r['speedup_min']:.1f}–{r['speedup_max']:.1f}] "
                                         f"head-to-head ({r['path']} N={int(r['N'])} {fmt_t(r['t_median'])} vs "
                                         f"Dedalus {fmt_t(r['dedalus_t_median'])}{extra})",
                                met=bool(r["speedup_median"] >= 3)))
                continue
            r = ours_fastest(s, key)
            if r is None or not np.isfinite(_num(r[ded_key])):
                out.append(dict(goal=goal, target=">= 3x", measured="not reached (or no Dedalus)", met=False))
                continue
            sp = r[ded_key] / r[key]
            nk = "N" if key == "t_raw" else "N_checked"
            out.append(dict(goal=goal, target=">= 3x",
                            measured=f"{sp:.1f}x ({r['path']} N={int(r[nk])} {fmt_t(r[key])} vs Dedalus "
                                     f"{fmt_t(r[ded_key])})",
                            met=bool(sp >= 3)))
    for key, label in (("t_checked", "checked"), ("t_raw", "raw")):
        goal = f"large channel resolved to 1e-10 in < 0.5 s ({label} solve)"
        r = race_fastest("large_channel", label)
        if r is not None:
            out.append(dict(goal=goal, target="< 0.5 s",
                            measured=f"{fmt_t(r['t_median'])} [{fmt_t(r['t_min'])}–{fmt_t(r['t_max'])}] "
                                     f"({r['path']}, N={int(r['N'])})", met=bool(r["t_median"] < 0.5)))
            continue
        r = ours_fastest("large_channel", key)
        out.append(dict(goal=goal, target="< 0.5 s",
                        measured=(f"{fmt_t(r[key])} ({r['path']}, N={int(r['N' if key == 't_raw' else 'N_checked'])})"
                                  if r else "not reached"),
                        met=bool(r is not None and r[key] < 0.5)))
    # round-off floor: every state is resolved by N = 80 (the large channel's
    # β = 22 needs 64-80), so N = 128-512 is the plateau of every curve
    conv = a["conv"]
    for key, what in (("err_lead", "leading eigenvalue"), ("err_max6", "six leading eigenvalues")):
        cand = []
        for p in [q.name for q in ALL_PATHS if q.ours]:
            worst, where, complete = 0.0, "", True
            for s in a["states"]:
                rs = [r for r in by_path(conv, s, p) if 128 <= r["N"] <= 512]
                if not rs or max(r["N"] for r in rs) < 512:
                    complete = False
                    break
                r = max(rs, key=lambda r: _num(r[key]))
                if _num(r[key]) > worst:
                    worst, where = _num(r[key]), f"{STATE_LABEL[s]}, N={int(r['N'])}"
            if complete:
                cand.append((worst, p, where))
        goal = f"one of our paths keeps the round-off floor < 1e-11 up to N = 512 ({what}, every state)"
        if cand:
            worst, p, where = min(cand)
            others = "; ".join(f"{q}: {fmt_e(w)}" for w, q, _ in sorted(cand) if q != p)
            out.append(dict(goal=goal, target="< 1e-11",
                            measured=f"{p}: worst {worst:.1e} over N = 128–512 and the five states ({where})"
                                     + (f"; {others}" if others else "") + "; dense paths stop at N = 256",
                            met=bool(worst < FLOOR_GOAL)))
        else:
            out.append(dict(goal=goal, target="< 1e-11", measured="no path measured up to N = 512 on every state",
                            met=False))
    maps = a["maps"]
    am = [r for r in maps if r["kind"].startswith("analytic")]
    big = max(am, key=lambda r: r["n_points"]) if am else None
    if big:
        n = int(big["n_side"])
        out.append(dict(goal=f"{n}x{n} analytic map <= 2 s", target="<= 2 s",
                        measured=f"{fmt_t(big['t_median'])} [{fmt_t(big['t_min'])}–{fmt_t(big['t_max'])}]",
                        met=bool(big["t_median"] <= 2.0)))
        loop = [r for r in maps if r["kind"].startswith("per-point loop") and r["n_side"] == big["n_side"]]
        if loop:
            sp = loop[0]["t_median"] / big["t_median"]
            out.append(dict(goal=f"{n}x{n} analytic map >= 20x faster than the per-point loop", target=">= 20x",
                            measured=f"{sp:.0f}x (loop {fmt_t(loop[0]['t_median'])}, extrapolated from "
                                     f"{int(loop[0]['measured_points'])} points)", met=bool(sp >= 20)))
    return out


# ----------------------------------------------------------------- report: formatting

def fmt_t(t) -> str:
    t = _num(t)
    if not np.isfinite(t):
        return "–"
    if t < 1e-3:
        return f"{t * 1e6:.0f} µs"
    if t < 1:
        return f"{t * 1e3:.3g} ms"
    if t < 100:
        return f"{t:.3g} s"
    return f"{t:.0f} s"


def fmt_e(e) -> str:
    e = _num(e)
    if not np.isfinite(e):
        return "–"
    return f"{e:.0e}" if e > 0 else "0"


def fmt_mb(v) -> str:
    v = _num(v)
    return f"{v:.3g}" if np.isfinite(v) else "–"


def fmt_spread(r, prefix) -> str:
    return f"{fmt_t(r.get(f'{prefix}_median'))} [{fmt_t(r.get(f'{prefix}_min'))}–{fmt_t(r.get(f'{prefix}_max'))}]"


def md_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def tables(a: dict, m: dict | None, fig_prefix: str) -> dict:
    conv, states, paths = a["conv"], a["states"], a["paths"]
    T = {}
    T["goals"] = md_table(["goal", "target", "measured", "met"],
                          [[g["goal"], g["target"], g["measured"], "**yes**" if g["met"] else "**no**"]
                           for g in goals(a)])
    for key, label in (("t_raw", "raw"), ("t_checked", "checked")):
        sfx = "" if key == "t_raw" else "_checked"
        body = []
        for p in paths:
            cells = [p]
            for s in states:
                r = next(x for x in a["tta"] if x["state"] == s and x["path"] == p)
                if not r[f"reached{sfx}"]:
                    bn = _num(r[f"best_N{sfx}"])
                    cells.append(f"never (best {fmt_e(r[f'best_err{sfx}'])}"
                                 + (f" at N={int(bn)})" if np.isfinite(bn) else ")"))
                    continue
                sp = r[f"speedup_{label}_vs_dedalus"]
                cells.append(f"N={int(r[f'N{sfx}'])}: {fmt_t(r[key])}" + (f" ({sp:.1f}×)" if np.isfinite(sp) else ""))
            body.append(cells)
        T[f"tta_{label}"] = md_table(["path"] + [STATE_LABEL[s] for s in states], body)
    race = a.get("race") or []
    for which in ("raw", "checked"):
        body = []
        for p in paths:
            cells = [p]
            for st in states:
                r = next((x for x in race if x["state"] == st and x["path"] == p and x["solve"] == which), None)
                if r is None:
                    cells.append("never")
                    continue
                sp = _num(r.get("speedup_median"))
                cells.append(f"N={int(r['N'])}: {fmt_t(r['t_median'])}"
                             + (f" ({sp:.1f}× [{r['speedup_min']:.1f}–{r['speedup_max']:.1f}])" if np.isfinite(sp)
                                else ""))
            body.append(cells)
        T[f"race_{which}"] = md_table(["path"] + [STATE_LABEL[x] for x in states], body) if race else ""
    # convergence: err_max6 at a few N
    Ns = [32, 64, 128, 256, 512]
    body = []
    for s in states:
        for p in paths:
            rs = {r["N"]: r for r in by_path(conv, s, p)}
            body.append([STATE_LABEL[s] if p == paths[0] else "", p]
                        + [fmt_e(rs[n]["err_max6"]) if n in rs else "" for n in Ns])
    T["convergence"] = md_table(["state", "path"] + [f"N={n}" for n in Ns], body)
    body = []
    for f in a["floors"]:
        cells = [STATE_LABEL[f["state"]], f["path"]]
        for tag in ("lead", "max6"):
            if np.isfinite(_num(f[f"plateau_N_from_{tag}"])):
                cells.append(f"{fmt_e(f[f'floor_{tag}'])} (N={int(f[f'plateau_N_from_{tag}'])}–"
                             f"{int(f[f'N_to_{tag}'])})")
            elif np.isfinite(_num(f[f"N_from_{tag}"])):
                cells.append(f"resolved at N={int(f[f'N_from_{tag}'])}, no plateau point ≤ 512")
            else:
                cells.append("not resolved")
        g = _num(f["growth_exponent"])
        cells.append(f"{g:.1f}" if np.isfinite(g) else
                     "flat (< 1e-12)" if np.isfinite(_num(f["plateau_N_from_lead"])) else "–")
        body.append(cells)
    T["floors"] = md_table(["state", "path", "round-off floor, leading (N range)",
                            "round-off floor, six leading (N range)", "leading error ∝ N^p on the plateau, p"], body)
    # cost on the easy state
    allN = sorted({r["N"] for r in conv if r["state"] == "easy"})
    showN = [n for n in (16, 32, 64, 128, 256, 512, 1024, 2048) if n in allN]
    body = []
    for p in paths:
        rs = {r["N"]: r for r in by_path(conv, "easy", p)}
        body.append([p, "raw"] + [fmt_t(rs[n]["t_raw_median"]) if n in rs else "" for n in showN])
        body.append(["", "checked"] + [fmt_t(rs[n].get("t_checked_median")) if n in rs else "" for n in showN])
        body.append(["", "peak traced MB"] + [f"{_num(rs[n].get('peak_traced_mb')):.2g}" if n in rs else ""
                                              for n in showN])
    T["cost"] = md_table(["path", ""] + [f"N={n}" for n in showN], body)
    body = []
    for p in paths:
        fr = {f["quantity"]: f for f in a["fits"] if f["path"] == p}
        cells = [p]
        for q in ("t_raw_median", "t_checked_median", "peak_traced_mb"):
            f = fr.get(q)
            cells.append(f"{f['exponent']:.2f} (N={int(f['N_min'])}–{int(f['N_max'])})" if f else "–")
        body.append(cells)
    T["fits"] = md_table(["path", "raw time ∝ N^p", "checked time ∝ N^p", "peak traced memory ∝ N^p"], body)
    body = []
    for r in a["issue3"]:
        body.append([r["solve"], int(r["N"]), int(r["size"]), fmt_spread(r, "t_raw"), fmt_spread(r, "t_checked"),
                     f"{fmt_mb(r['peak_traced_mb_raw'])} / {fmt_mb(r['peak_traced_mb_checked'])}",
                     " / ".join(fmt_mb(_num(r[f"rss_peak_mb_{w}"]) - _num(r[f"rss_baseline_mb_{w}"]))
                                for w in ("raw", "checked"))
                     + (f" (of {fmt_mb(np.nanmax([_num(r['rss_peak_mb_raw']), _num(r['rss_peak_mb_checked'])]))})"
                        if np.isfinite(_num(r['rss_peak_mb_raw'])) or np.isfinite(_num(r['rss_peak_mb_checked']))
                        else ""),
                     fmt_e(r["err_lead"])])
    dense = [r for r in a["issue3"] if str(r["solve"]).startswith("dense")]
    sparse = [r for r in a["issue3"] if not str(r["solve"]).startswith("dense")]

    def _line(rs):
        return ", ".join(f"{fmt_t(r['t_raw_median'])} (checked {fmt_t(r['t_checked_median'])}; peak RSS +"
                         f"{fmt_mb(_num(r['rss_peak_mb_raw']) - _num(r['rss_baseline_mb_raw']))} MB) at N = "
                         f"{int(r['N'])}" for r in rs)
    T["issue3_line"] = (("Issue-3 benchmark (reported, no target; default path, easy state): dense solve "
                         + _line(dense) + "; k = 6 iterative solve " + _line(sparse)
                         + ". Details below.") if a["issue3"] else "")
    T["issue3"] = md_table(["solve", "N", "unknowns", "raw solve", "checked solve (N and 1.5 N)",
                            "peak traced MB raw / checked", "peak RSS increment MB raw / checked (total)",
                            "error, leading"], body)
    body = []
    for r in a["maps"]:
        note = f"extrapolated from {int(r['measured_points'])} points" if r["extrapolated"] else "measured"
        if str(r["kind"]).startswith("wall"):
            note += f", {int(r['skipped_points'])} point(s) at the accumulation point skipped"
        body.append([r["kind"], f"{int(r['n_side'])}²", f"{fmt_t(r['t_median'])} [{fmt_t(r['t_min'])}–"
                                                       f"{fmt_t(r['t_max'])}]", note])
    T["maps"] = md_table(["map", "points", "time", "note"], body)
    body = []
    for r in a["reference"]:
        if r["float_rel_error"] > 1e-14:
            body.append([STATE_LABEL[r["state"]], int(r["beta"]), f"{r['exact_re']:.10g}{r['exact_im']:+.3g}j",
                         fmt_e(r["float_rel_error"])])
    T["reference"] = md_table(["state", "β", "exact ω", "error of numpy.linalg.eigvals"], body) if body else ""
    sh = [r for r in a["shift"] if r.get("status") == "ok"]
    if sh:
        offs = sorted({r["offset_a30"] for r in sh})
        body = []
        for st in [x for x in STATES if any(r["state"] == x for r in sh)]:
            for p in [q.name for q in ALL_PATHS if any(r["path"] == q.name and r["state"] == st for r in sh)]:
                cells = [STATE_LABEL[st], p]
                for o in offs:
                    r = next((r for r in sh if r["state"] == st and r["path"] == p and r["offset_a30"] == o), None)
                    cells.append(f"{fmt_e(r['err_lead'])} / {fmt_e(r['err_max6'])}" if r else "")
                body.append(cells)
        T["shift"] = md_table(["state", "path"] + [f"σ = ω_d + {o:g} a30" for o in offs], body)
        T["shift_N"] = int(sh[0]["N"])
    else:
        T["shift"] = ""
    qz = [r for r in a["qz"] if r.get("status") == "ok"]
    if qz:
        Ns = sorted({int(r["N"]) for r in qz})
        body = []
        for st in [x for x in STATES if any(r["state"] == x for r in qz)]:
            for fam in [f for f in ("ultraspherical", "collocation", "dedalus") if any(r["family"] == f for r in qz)]:
                for alg in ("qz", "shift-invert"):
                    cells = [STATE_LABEL[st], fam, alg]
                    for n in Ns:
                        r = next((r for r in qz if r["state"] == st and r["family"] == fam and r["algorithm"] == alg
                                  and int(r["N"]) == n), None)
                        cells.append(f"{fmt_e(r['err_lead'])} / {fmt_e(r['err_max6'])} ({fmt_t(r['t_median'])})"
                                     if r else "")
                    body.append(cells)
        T["qz"] = md_table(["state", "discretization", "dense algorithm"] + [f"N={n}" for n in Ns], body)
    else:
        T["qz"] = ""
    figs = ["convergence.png"] + [f"pareto_{s}.png" for s in states] + ["cost.png", "sweeps.png"]
    T["figures"] = "\n".join(f"- [{f}]({fig_prefix}{f})" for f in figs)
    return T


def summary_md(a: dict, mach: dict, T: dict, quick: bool) -> str:
    maps = a["maps"]
    am = {int(r["n_side"]): r for r in maps if str(r["kind"]).startswith("analytic")}
    sizes = sorted(am)
    growth = ""
    if len(sizes) >= 2:
        p = fit_exponent([s * s for s in sizes], [am[s]["t_median"] for s in sizes])
        growth = f"the analytic map's time grows like (points)^{p:.2f} from {sizes[0]}² to {sizes[-1]}²"
    wm = sorted([r for r in maps if str(r["kind"]).startswith("wall")], key=lambda r: r["n_points"])
    wall_note = ""
    if wm:
        w = wm[-1]
        grow = ""
        if len(wm) >= 2:
            grow = (f", the total growing like (points)^"
                    f"{fit_exponent([r['n_points'] for r in wm], [r['t_median'] for r in wm]):.2f}")
        wall_note = (f"; the wall-bounded map costs {fmt_t(w['per_point_median'])} per point (median, "
                     f"{fmt_t(w['per_point_min'])}–{fmt_t(w['per_point_max'])}){grow}, and agrees with the "
                     f"analytic ω^d to {fmt_e(w['max_rel_diff_vs_analytic'])} relative")
    loops = [r for r in maps if str(r["kind"]).startswith("per-point loop")]
    loop_note = ""
    if loops:
        loop_note = (f" The per-point loop (one `numpy.linalg.eigvals` per point and per β ≤ q_max H/π, "
                     f"q_max = {Q_MAX:g}) was timed on {int(loops[0]['measured_points'])} points (a strided "
                     f"subset of the {int(loops[0]['subset_of'])}² grid, {int(loops[0]['subset_betas'])} 4×4 "
                     f"solves in {fmt_t(loops[0]['subset_time'])}) and extrapolated linearly in the number of "
                     f"4×4 solves of each map; "
                     f"it agrees with the analytic map to {fmt_e(loops[0]['max_rel_diff_vs_analytic'])} relative "
                     f"where the supremum is attained.")
    race_text = ""
    if T.get("race_raw"):
        nr = int(max(r["t_n"] for r in a["race"]))
        race_text = (f"Head-to-head (used for the goals): every path at its own N from the tables below, timed "
                     f"round-robin, {nr} rounds each running every path once in rotating order, so all see the "
                     f"same machine load; median time and the median [min–max] over the rounds of the speed-up "
                     f"over the faster Dedalus path of the same round. Raw solve:\n\n{T['race_raw']}\n\n"
                     f"Checked solve:\n\n{T['race_checked']}\n\n")
    shift_text = ""
    if T["shift"]:
        shift_text = (f"Where the shift goes (sparse paths, N = {T['shift_N']}; error of the leading / worst of the "
                      f"six returned eigenvalues; `solve` adds its own 1e-7 a30 to every target):\n\n"
                      f"{T['shift']}\n\n")
    if T["qz"]:
        shift_text += ("Dense solves: QZ on (A, B) (`scipy.linalg.eig(A, B)`; Dedalus: its `solve_dense`) against the "
                       "shift-invert of `solvers.eig` (error of the leading / worst of the six leading eigenvalues, "
                       f"median time):\n\n{T['qz']}\n\n")
    ref_worst = fmt_e(max((_num(r["float_rel_error"]) for r in a["reference"]), default=np.nan))
    head = "## Accuracy and cost\n\n"
    if quick:
        head += "> **Smoke run (`--quick`)**: tiny grids, one repeat; not the published numbers.\n\n"
    s = head + f"""Measured by `benchmarks/run.py` on {mach['date']}: `{mach['platform']}`, {mach['cpu']},
{mach['cores']} cores ({mach['cores_available']} available), {mach['memory_gb']} GB, Python {mach['python']},
numpy {mach['numpy']} ({mach['blas']}), scipy {mach['scipy']}, Dedalus {mach['dedalus']},
`OMP_NUM_THREADS={mach['OMP_NUM_THREADS']}`, one process; package at commit `{mach.get('commit', 'unknown')}`.
The whole run took {mach.get('wall_time_s', '?')} s; load average (1, 5, 15 min) {mach.get('load_start', '?')} at the
start and {mach.get('load_end', '?')} at the end (other jobs shared the machine whenever these exceed ~1:
absolute times are then inflated, comparisons within one run less so).

Timings are medians of repeated calls (7, 5 or 3 after one discarded warm-up, for calls under 0.02 s,
under 0.2 s and longer; a warm-up of more than 2 s counts as the first of the 3; 2 after the warm-up
in the QZ comparison; 3 with no warm-up for the wall-bounded maps) with their min–max
range (IQR in the CSVs). *Raw* is the eigen-solve alone (assembly, factorisation, eigen-solve);
*checked* is the full `solve` (a second resolution 1.5 N, β identification, L1 cross-check).
Dedalus keeps its parsed problem per N but rebuilds its matrices at every timed call (a new state);
its cold first call is in `convergence.csv` (`t_cold`). Errors are relative to the L1 eigenvalue
of the identified β, polished to ~1e-30 (the double-precision 4×4 value is itself off by up to
{ref_worst}, see below). Memory: *traced* is the peak of `tracemalloc` (everything allocated through
Python, numpy/scipy arrays included; SuperLU's and LAPACK's internal workspace not); *RSS* is the
true peak resident set of a fresh process per measurement (its `VmHWM`, reset just before the solve,
after the imports and a warm-up solve at N = 16), minus its resident set at that moment; the total
in brackets is the whole process (interpreter, numpy, scipy and the package ≈ 90 MB).

### Goals

{T['goals']}

{T.get('issue3_line', '')}

### Time to 1e-10 on the leading eigenvalue

Smallest grid N at which the leading eigenvalue is within 1e-10 (relative) and stays so at the next
grid N, with the median raw-solve time there and, in brackets, the speed-up over the faster Dedalus
path on the same state (Dedalus time / this path's time). Sparse paths compute the k = 6 modes
nearest the L1 dominant ω; dense paths the full spectrum. The grid is N = 12, 16, 24, 32, 48, 64,
80, 96, 128, ...; nothing but the uniform β = 0 mode of the dilute state is resolved at N = 12.

{race_text}Raw solve, from the convergence sweep:

{T['tta_raw']}

Checked solve (`solve`; timed up to N = 96 for dense paths (128 on the easy state: the dense solve at
1.5 N beyond costs seconds), 384 for collocation-sparse and 512 for dedalus-sparse):

{T['tta_checked']}

### Convergence: worst relative error of the six leading eigenvalues

{T['convergence']}

Round-off floor: the worst error on the plateau, from twice the first N that resolves the mode(s) to
1e-10 (at it and at the next grid N) up to N = 512, and how the leading error grows with N there
(log–log fit, only where it exceeds 1e-12):

{T['floors']}

{shift_text}### Cost against N (easy state)

{T['cost']}

Fitted exponents (least squares on log–log, dense N ≥ 96, sparse N ≥ 256):

{T['fits']}

### Issue-3 benchmark (default path, easy state)

{T['issue3']}

### Parameter sweeps (ω^d in the (φ, H) plane, e = 0.6)

{T['maps']}

{growth}{wall_note}.{loop_note}

### Figures

{T['figures']}
"""
    if T["reference"]:
        s += f"""
### Accuracy of the double-precision L1 reference

{T['reference']}
"""
    return s


# ----------------------------------------------------------------- report: plots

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


def report(out: Path, quick: bool | None = None) -> None:
    a = analyse(out)
    mach_rows = read_rows(out / "machine.csv")
    mach = {r["key"]: r["value"] for r in mach_rows} if mach_rows else machine()
    if quick is None:
        quick = bool(mach.get("quick", False))
    save_rows(out, "time_to_accuracy.csv", a["tta"])
    save_rows(out, "roundoff_floor.csv", a["floors"])
    save_rows(out, "cost_fit.csv", a["fits"])
    save_rows(out, "cost.csv", [{k: v for k, v in r.items()} for r in a["conv"] if r["state"] == "easy"])
    save_rows(out, "goals.csv", goals(a))
    plots(a, out, dpi=40 if quick else 130)
    try:
        rel = out.resolve().relative_to(REPO)
        prefix = f"{rel.as_posix()}/"
    except ValueError:
        prefix = ""
    T = tables(a, mach, prefix)
    atomic_write_text(out / "summary.md", summary_md(a, mach, T, quick))
    log(f"wrote {out / 'summary.md'}")
    if not quick and out.resolve() == DEFAULT_OUT.resolve():
        update_docs(T, mach)


DOCS = REPO / "docs" / "accuracy.md"


def update_docs(T: dict, mach: dict) -> None:
    """Refresh the generated blocks of docs/accuracy.md (between
    ``<!-- bench:NAME -->`` and ``<!-- /bench:NAME -->``) from this run; the
    prose around them is written by hand."""
    if not DOCS.exists():
        return
    import re
    T = dict(T, machine=(f"{mach['date']}, `{mach['platform']}`, {mach['cpu']}, {mach['cores']} cores, "
                         f"Python {mach['python']}, numpy {mach['numpy']}, scipy {mach['scipy']}, "
                         f"Dedalus {mach['dedalus']}, package commit `{mach.get('commit', 'unknown')}`, "
                         f"load average {mach.get('load_start', '?')} → {mach.get('load_end', '?')}"))
    text = DOCS.read_text()

    def fill(m):
        name = m.group(1)
        if name not in T or not T[name]:
            return m.group(0)
        return f"<!-- bench:{name} -->\n{T[name]}\n<!-- /bench:{name} -->"
    new = re.sub(r"<!-- bench:(\w+) -->.*?<!-- /bench:\1 -->", fill, text, flags=re.S)
    if new != text:
        atomic_write_text(DOCS, new)
        log(f"updated the generated tables of {DOCS}")


# ----------------------------------------------------------------- main

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smoke run of a few seconds")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory (default benchmarks/results)")
    ap.add_argument("--sections", default="convergence,race,shift,issue3,maps",
                    help="comma-separated subset of convergence,race,shift,issue3,maps")
    ap.add_argument("--report-only", action="store_true", help="only redo plots and summary.md from the CSVs")
    ap.add_argument("--no-dedalus", action="store_true", help="leave out the Dedalus paths")
    ap.add_argument("--rss-probe", nargs=3, metavar=("PATH", "N", "WHICH"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.rss_probe:
        rss_probe(args.rss_probe[0], int(args.rss_probe[1]), args.rss_probe[2])
        return 0
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if not args.report_only:
        cfg = config(args.quick)
        paths = list(ALL_PATHS)
        if args.no_dedalus or not dedalus_available():
            log("Dedalus paths left out" + ("" if args.no_dedalus else " (Dedalus not importable)"))
            paths = [p for p in paths if p.ours]
        mach = machine()
        mach["quick"] = bool(args.quick)
        save_rows(out, "machine.csv", [dict(key=k, value=str(v)) for k, v in mach.items()])
        sections = [s.strip() for s in args.sections.split(",") if s.strip()]
        unknown = set(sections) - {"convergence", "race", "shift", "issue3", "maps"}
        if unknown:
            ap.error(f"unknown sections {sorted(unknown)}")
        if "convergence" in sections:
            log("convergence")
            section_convergence(cfg, paths, out)
        if "race" in sections:
            log("head-to-head at the resolving N")
            section_race(cfg, paths, out)
        if "shift" in sections:
            log("shift placement; QZ against shift-invert")
            section_shift(cfg, paths, out)
        if "issue3" in sections:
            log("issue-3 benchmark")
            section_issue3(cfg, out)
        if "maps" in sections:
            log("maps")
            section_maps(cfg, out)
        mach["load_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
        mach["wall_time_s"] = round(time.perf_counter() - t0, 1)
        save_rows(out, "machine.csv", [dict(key=k, value=str(v)) for k, v in mach.items()])
    report(out, None if args.report_only else args.quick)
    log(f"done in {time.perf_counter() - t0:.1f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
