"""Benchmark: collocation conditioning and mode-labelling cost, before and after, in one run.

    python benchmarks/trust.py [--before PATH_TO_AN_OLDER_CHECKOUT/src] [--quick]

1. Collocation's leading-eigenvalue error against L1 at N = 64, 128, 256, 512
   (integration-preconditioned now; nodal-value collocation before).
2. The time of a checked solve at N = 2048 (huge channel, dominant β = 868,
   k = 6 modes), split into the eigen-solve and the labelling (DCT now, dense
   projection tables before).
"Before" runs the given older source tree in a subprocess (the numbers of the
old code, measured on this machine in the same run); without --before only the
current code is measured.  Writes benchmarks/results/trust.md.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
from datetime import date
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

OUT = Path(__file__).resolve().parent / "results" / "trust.md"
STATES = {"easy": (0.5, 0.6, 20.0), "dilute": (1e-3, 0.6, 20.0), "close packing": (0.81, 0.6, 50.0),
          "mild": (0.3, 0.4, 5.0)}

PROBE = r'''
import json, sys, time, warnings, cProfile, pstats, io
import numpy as np
sys.path.insert(0, SRC)
warnings.simplefilter("ignore")
import shearband_spectral as sb
from shearband_spectral.operators.collocation import collocation_pencil
from shearband_spectral.solvers.eig import sparse_eigs
out = {"collocation": {}, "n2048": None}
for name, (p, e, H) in STATES.items():
    s = sb.USF(p, e, H)
    d = sb.dominant(s)
    scale = float(sb.dispersion_parts(s, 1)["a30"])
    row = {}
    for N in NS:
        lam, _ = sparse_eigs(collocation_pencil(s, N), 6, d.omega.real * (1 + 1e-6) + 1e-9)
        row[N] = float(np.min(np.abs(lam - d.omega)) / max(abs(d.omega), 1e-6 * scale))
    out["collocation"][name] = row
s = sb.USF(0.6, 0.5, 1e4)
d = sb.dominant(s)
sb.solve(sb.USF(0.5, 0.6, 20), 32)
pr = cProfile.Profile(); t0 = time.perf_counter(); pr.enable()
spec = sb.solve(s, 2048, k=6, target=d.omega.real)
pr.disable(); total = time.perf_counter() - t0
st = pstats.Stats(pr)
def cum(fn):
    return sum(v[3] for k, v in st.stats.items() if k[2] == fn)
out["n2048"] = {"total": total, "eigensolve": cum("sparse_eigs"), "labelling": cum("identify_modes"),
                "leading": [float(spec.eigenvalues[0].real), float(spec.eigenvalues[0].imag)]}
print(json.dumps(out))
'''


def probe(src: str, Ns) -> dict:
    code = f"SRC = {src!r}\nSTATES = {STATES!r}\nNS = {list(Ns)!r}\n" + PROBE
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "OMP_NUM_THREADS": "1"})
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", help="src/ directory of an older checkout to compare with")
    ap.add_argument("--before-label", default=None, help="what the older checkout is (e.g. a commit)")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    Ns = (64, 128) if a.quick else (64, 128, 256, 512)
    here = str(Path(__file__).resolve().parents[1] / "src")
    now = probe(here, Ns)
    before = probe(a.before, Ns) if a.before else None
    lines = [f"# Collocation conditioning and labelling cost, before and after\n\n`python benchmarks/trust.py` on {platform.machine()} ({os.cpu_count()} cores), "
             f"{date.today()}" + (f"; before = {a.before_label or a.before} (nodal-value collocation, dense "
                                  "projection-table labelling), run in the same session" if a.before else "") + ".\n",
             "## Collocation: leading-eigenvalue error against L1\n",
             "| state | N | " + ("before | " if before else "") + "now |",
             "|---|---|" + ("---|" if before else "") + "---|"]
    for name in STATES:
        for N in Ns:
            b = f"{before['collocation'][name][str(N)]:.1e} | " if before else ""
            lines.append(f"| {name} {STATES[name]} | {N} | {b}{now['collocation'][name][str(N)]:.1e} |")
    lines += ["", "## A checked solve at N = 2048 (φ, e, H) = (0.6, 0.5, 1e4), k = 6\n",
              "| | total [s] | eigen-solve [s] | labelling [s] |", "|---|---|---|---|"]
    for tag, r in (("before", before), ("now", now)):
        if r:
            x = r["n2048"]
            lines.append(f"| {tag} | {x['total']:.2f} | {x['eigensolve']:.2f} | {x['labelling']:.3f} |")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    from shearband_spectral._io import atomic_write_text
    atomic_write_text(OUT, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
