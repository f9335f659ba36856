"""File writing (no science): JSON, CSV, PNG and any library writer, atomically: every file appears whole or not at all —
a temp file in the same directory, flushed and fsynced, then ``os.replace``.
Used by every layer that writes (simulation checkpoints, scene outputs).

The temp file is created with mode 0o666 filtered by the process umask, like
any ``open(path, "w")``: the finished file gets the permissions the user
asked for (``tempfile.mkstemp`` would make every output private, 0o600)."""
from __future__ import annotations

import csv
import io
import json
import os
import secrets
from pathlib import Path

import numpy as np


def atomic_write_with(path, writer) -> Path:
    """Call ``writer(tmp_path)`` (a library that writes by file name: HDF5,
    NetCDF, numpy), then move the finished file into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _new_temp(path)
    try:
        writer(tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def _new_temp(path: Path) -> str:
    """Create an empty, unique ``.NAME.XXXX.tmp`` next to ``path`` (O_EXCL, so
    never someone else's file) with the umask's permissions."""
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return str(tmp)
    raise FileExistsError(f"could not create a unique temporary file next to {str(path)!r}")


def atomic_write_bytes(path, data: bytes) -> Path:
    def write(tmp):
        with open(tmp, "wb") as fh:
            fh.write(data)
    return atomic_write_with(path, write)


def atomic_write_text(path, text: str) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"))


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (complex, np.complexfloating)):
        return {"re": _float(obj.real), "im": _float(obj.imag)}
    if isinstance(obj, (np.floating, float)):
        return _float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def _float(x):
    x = float(x)
    if np.isnan(x):
        return None
    if np.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def write_json(path, obj) -> Path:
    return atomic_write_text(path, json.dumps(_jsonable(obj), indent=2, allow_nan=False) + "\n")


def write_csv(path, columns: dict) -> Path:
    """Columns of equal length; complex columns are split into _re and _im;
    floats written with repr precision (17 significant digits); None as an
    empty field (e.g. no grid N for an analytic result)."""
    cols = {}
    for name, values in columns.items():
        arr = np.asarray(values)
        if np.iscomplexobj(arr):
            cols[f"{name}_re"], cols[f"{name}_im"] = arr.real, arr.imag
        else:
            cols[name] = arr
    lengths = {len(np.atleast_1d(v)) for v in cols.values()}
    if len(lengths) > 1:
        raise ValueError(f"CSV columns of unequal length: { {k: len(np.atleast_1d(v)) for k, v in cols.items()} }")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    fmt = lambda v: "" if v is None else repr(float(v)) if isinstance(v, (float, np.floating)) else str(v)
    for row in zip(*(np.atleast_1d(v).tolist() for v in cols.values())):
        w.writerow([fmt(v) for v in row])
    return atomic_write_text(path, buf.getvalue())


def save_figure(fig, path, dpi: int = 130) -> Path:
    """Save a matplotlib figure as PNG atomically and close it."""
    import matplotlib.pyplot as plt
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())
