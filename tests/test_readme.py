"""The README's example runs as written and prints what the README says it
prints; the README stays a front door (short, no generated tables)."""
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _example():
    """The first python block and the text block that follows it (its output)."""
    m = re.search(r"```python\n(.*?)```\s*\n(?:[^`]*?\n)?```text\n(.*?)```", README, flags=re.S)
    assert m, "README has no python example followed by its output"
    return m.group(1), m.group(2)


def test_readme_python_example_runs_and_prints_its_output(tmp_path):
    code, expected = _example()
    script = tmp_path / "example.py"
    script.write_text(code)
    r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines() == expected.strip().splitlines(), r.stdout
    assert (tmp_path / "out" / "mine" / "results.json").exists()


def test_readme_is_a_front_door():
    assert len(README) < 15_000, f"README has {len(README)} characters; the details belong in docs/"
    assert "<!-- bench:" not in README, "benchmark tables belong in docs/accuracy.md, not the README"
    for link in re.findall(r"\]\(((?!https?:|#)[^)]+)\)", README):
        assert (ROOT / link).exists(), f"README links to {link}, which does not exist"


def test_import_does_not_load_dedalus_or_scenes_heavy_deps():
    r = subprocess.run([sys.executable, "-c", "import sys, shearband_spectral; "
                        "print('dedalus' in sys.modules)"], capture_output=True, text=True)
    assert r.stdout.strip() == "False", r.stderr
