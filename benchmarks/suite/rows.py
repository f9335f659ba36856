"""Rows of results: logging, and CSV tables written (atomically) and read back."""
from __future__ import annotations

import csv
import math
import sys
import time
from pathlib import Path

import numpy as np

from shearband_spectral.scenes.outputs import write_csv


def log(msg: str) -> None:
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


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
