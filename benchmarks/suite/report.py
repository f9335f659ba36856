"""The report stage: the CSVs read back, the derived CSVs, plots, ``summary.md``
and, for a full run into benchmarks/results, the generated tables of
docs/accuracy.md."""
from __future__ import annotations

from pathlib import Path

from shearband_spectral.scenes.outputs import atomic_write_text

from .analysis import analyse, goals
from .config import DEFAULT_OUT, REPO
from .machine import machine
from .plots import plots
from .rows import log, read_rows, save_rows
from .summary import summary_md
from .tables import tables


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
