"""Number formatting and Markdown tables for the report."""
from __future__ import annotations

import numpy as np


def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return np.nan
    return v


def fmt_t(t) -> str:
    t = _num(t)
    if not np.isfinite(t):
        return "–"
    if t < 1e-3:
        return f"{t * 1e6:.0f} µs"
    if t < 1:
        return f"{t * 1e3:.3g} ms"
    if t < 100:
        return f"{t:.3g} s"
    return f"{t:.0f} s"


def fmt_e(e) -> str:
    e = _num(e)
    if not np.isfinite(e):
        return "–"
    return f"{e:.0e}" if e > 0 else "0"


def fmt_mb(v) -> str:
    v = _num(v)
    return f"{v:.3g}" if np.isfinite(v) else "–"


def fmt_spread(r, prefix) -> str:
    return f"{fmt_t(r.get(f'{prefix}_median'))} [{fmt_t(r.get(f'{prefix}_min'))}–{fmt_t(r.get(f'{prefix}_max'))}]"


def md_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)
