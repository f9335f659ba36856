"""The README's library example runs as written."""
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_python_example_runs(tmp_path):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no python example"
    script = tmp_path / "example.py"
    script.write_text(blocks[0])
    r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "mine" / "results.json").exists()


def test_import_does_not_load_dedalus_or_scenes_heavy_deps():
    r = subprocess.run([sys.executable, "-c", "import sys, shearband_spectral; "
                        "print('dedalus' in sys.modules)"], capture_output=True, text=True)
    assert r.stdout.strip() == "False", r.stderr
