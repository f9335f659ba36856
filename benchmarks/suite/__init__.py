"""The accuracy-and-cost benchmarks behind ``benchmarks/run.py`` (its docstring
lists the sections and the command line).

config         states, solve paths, grids of the full and the quick run
reference      exact (polished) L1 eigenvalues; the error of a solve
solvers        the raw and the checked solve of each path, as callables to time
timing         medians of repeated calls; traced peak memory
rows           logging; CSV rows written and read back
convergence    section ``convergence`` (and ``reference.csv``)
race           section ``race``: the head-to-head at the resolving N
shift          section ``shift``: where to put the shift; QZ against shift-invert
default_path   section ``default_path``: the default path at large N, with the true peak RSS
sweeps         section ``maps``: growth-rate maps against per-point loops
machine        the machine and software of a run
analysis       the report's analysis of the CSVs and the goals
formatting     number formats and Markdown tables
tables, summary, plots, report   the report stage (``summary.md``, PNGs, docs tables)
cli            the command line
"""
import os

# one BLAS thread and a file-only matplotlib backend, before numpy is imported
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
