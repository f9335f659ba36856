"""Replace the README's "Accuracy and cost" section (between the bench
markers) with benchmarks/results/summary.md; run by `make bench`."""
from pathlib import Path
import sys

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- bench:summary:start -->", "<!-- bench:summary:end -->"


def main():
    readme = ROOT / "README.md"
    text = readme.read_text()
    summary = (ROOT / "benchmarks" / "results" / "summary.md").read_text().strip()
    if START not in text or END not in text:
        sys.exit("README.md has no bench markers")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    new = f"{head}{START}\n{summary}\n{END}{tail}"
    tmp = readme.with_suffix(".md.tmp")
    tmp.write_text(new)
    tmp.replace(readme)


if __name__ == "__main__":
    main()
