"""Write the benchmark tables into docs/accuracy.md; run by `make bench`.

The tables of the accuracy-and-cost benchmarks live in two places:
benchmarks/results/summary.md (written by benchmarks/run.py) and the
generated blocks of docs/accuracy.md (between ``<!-- bench:NAME -->`` and
``<!-- /bench:NAME -->``; the prose around them is written by hand).  The
README carries none of them: it quotes a few headline numbers and links to
docs/accuracy.md.

This script rebuilds the docs/accuracy.md blocks from benchmarks/results/*.csv
alone (no solves, no plots), so that it also refreshes the docs after a
partial run (``benchmarks/run.py --sections ...``).  It refuses the results
of a smoke run (``--quick``), whose numbers are not the published ones, and
fails if the README has grown benchmark markers again.

    python scripts/splice_readme.py [--results DIR]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))            # the ``suite`` package of benchmarks/run.py

README_MARKER = "<!-- bench:"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, default=ROOT / "benchmarks" / "results",
                    help="directory of the benchmark CSVs (default benchmarks/results)")
    args = ap.parse_args(argv)

    if README_MARKER in (ROOT / "README.md").read_text():
        sys.exit("README.md has benchmark markers: the tables belong in docs/accuracy.md, "
                 "the README only links to them")

    from suite.analysis import analyse      # noqa: E402  (after the sys.path entry above)
    from suite.report import update_docs
    from suite.rows import read_rows
    from suite.tables import tables

    machine_rows = read_rows(args.results / "machine.csv")
    if not machine_rows:
        sys.exit(f"no benchmark results in {args.results} (machine.csv missing): run `make bench` first")
    mach = {r["key"]: r["value"] for r in machine_rows}
    if str(mach.get("quick", "False")) == "True":
        sys.exit(f"{args.results} holds a smoke run (--quick): its numbers are not written into docs/accuracy.md")
    update_docs(tables(analyse(args.results), mach, ""), mach)
    return 0


if __name__ == "__main__":
    sys.exit(main())
