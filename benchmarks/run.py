#!/usr/bin/env python
"""Accuracy and cost of every wall-bounded path, and of the parameter sweeps.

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
default_path  the default (ultraspherical) path at large N: dense
              at N = 32..256, k = 6 sparse at N = 512..2048, time and peak
              memory (tracemalloc and the true peak RSS of a fresh process).
maps          the 300 x 300 analytic growth-rate map against a per-point loop,
              and a 20 x 20 map with the wall-bounded operator.

The code is in the package ``benchmarks/suite`` (one module per section, plus
the exact reference, the timing, the report's analysis, tables, text and
plots); how errors, times and memory are measured is in the docstrings of
``suite.reference``, ``suite.timing`` and ``suite.solvers``.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))    # the ``suite`` package next to this file

from suite.cli import main  # noqa: E402  (suite sets OMP_NUM_THREADS=1, MPLBACKEND=Agg before numpy)

if __name__ == "__main__":
    sys.exit(main())
