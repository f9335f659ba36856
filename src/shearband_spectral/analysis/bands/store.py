"""Resumable branch output: one checkpoint file, rewritten atomically after
every point (``_io.atomic_write_with``: a whole file or none), and the final
``branch.json`` (every point's structure, checks, stability), ``branch.npz``
(the unknowns, for ``BandBranch.state``) and ``branch.csv``.

The checkpoint holds the arguments' fingerprint, the points (their unknowns
and tangents as arrays, the rest as JSON) and the continuation's state (the
representation, the base parameter of its continuation engine, its row
weights and step), so that a rerun with the same arguments and ``out``
continues after the last point as if it had not been stopped."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from ..._io import _jsonable, atomic_write_text, atomic_write_with

CHECKPOINT = "branch_checkpoint.npz"
VERSION = 1


def _npz_writer(arrays):
    def write(tmp):
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
    return write


def fingerprint(args: dict) -> str:
    return hashlib.sha1(json.dumps(_jsonable(args), sort_keys=True).encode()).hexdigest()


def _meta_rows(points):
    return [{k: v for k, v in p.items() if k not in ("z", "tangent")} for p in points]


def save_checkpoint(out, fp: str, points: list, engine_state: dict, branch_meta: dict):
    arrays = {}
    for i, p in enumerate(points):
        arrays[f"z{i}"] = np.asarray(p["z"], float)
        arrays[f"t{i}"] = np.asarray(p["tangent"], float)
    if engine_state.get("W") is not None:
        arrays["W"] = np.asarray(engine_state["W"], float)
    meta = {"version": VERSION, "fingerprint": fp, "rows": _meta_rows(points),
            "engine": {k: v for k, v in engine_state.items() if k != "W"}, "branch": branch_meta}
    arrays["meta"] = np.array(json.dumps(_jsonable(meta)))
    path = Path(out) / CHECKPOINT
    atomic_write_with(path, _npz_writer(arrays))
    return path


def load_checkpoint(out, fp: str):
    """(points, engine state, branch meta) or None when there is no checkpoint;
    ValueError when it belongs to other arguments."""
    path = Path(out) / CHECKPOINT
    if not path.exists():
        return None
    with np.load(path, allow_pickle=False) as data:
        meta = json.loads(str(data["meta"]))
        if meta.get("version") != VERSION or meta.get("fingerprint") != fp:
            raise ValueError(f"{path} holds a branch computed with other arguments; use another out, "
                             "or resume=False to start afresh")
        points = []
        for i, row in enumerate(meta["rows"]):
            p = dict(row)
            p["z"] = data[f"z{i}"]
            p["tangent"] = data[f"t{i}"]
            if p.get("branches") is not None:
                p["branches"] = tuple(p["branches"])
            points.append(p)
        engine = dict(meta["engine"])
        engine["W"] = data["W"] if "W" in data.files else None
    return points, engine, meta["branch"]


def write_outputs(branch, out) -> list:
    out = Path(out)
    files = [atomic_write_text(out / "branch.json", json.dumps(branch.to_dict(), indent=1))]
    arrays = {"values": branch.values}
    for i, p in enumerate(branch.points):
        arrays[f"z{i}"] = np.asarray(p["z"], float)
    files.append(atomic_write_with(out / "branch.npz", _npz_writer(arrays)))
    cols = ["value", "amplitude", "amplitude_max", "contrast", "a1", "phi_min", "phi_max", "T_min", "stable",
            "n_unstable", "kind", "fold"]
    lines = [",".join(cols)]
    for p in branch.points:
        s, st = p["structure"], p["stability"]
        vals = [p["lam"], s["amplitude"], s["amplitude_max"], s["contrast"], s["a1"], s["phi_min"], s["phi_max"],
                s["T_min"], st.get("stable"), st.get("n_unstable"), p["kind"], p.get("fold", False)]
        lines.append(",".join("" if v is None else (f"{v:.12g}" if isinstance(v, float) else str(v)) for v in vals))
    files.append(atomic_write_text(out / "branch.csv", "\n".join(lines) + "\n"))
    return [str(f) for f in files]
