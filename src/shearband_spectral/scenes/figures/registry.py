"""The figures by label: ``FIGURE_NAMES`` (the paper's order), the registry
label -> (data builder, plotter) collected from the figure modules, and the
three entry points ``make_figure``, ``plot_figure``, ``write_figure_data``."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ...physics.closures import GDL
from . import asymptotic, collisional, contours, friction, kinetic, restitution, solutions
from .common import FigureData, _py

FIGURE_NAMES: tuple[str, ...] = (
    "fig1:contours_ep5",
    "fig:solutions",
    "fig_contour_kinetic",
    "fig:asymptotic_analysis",
    "fig:effect_restitution",
    "fig:effect_restitution1",
    "fig2:effect_restitution",
    "fig:cf",
    "fig:onset_phi_global",
    "collisional_phase_diagram",
)

# label -> (data builder (model, effects, quick) -> (tables, meta), plotter (FigureData, fig))
FIGURES: dict = {}
for _module in (contours, solutions, kinetic, asymptotic, restitution, friction, collisional):
    FIGURES.update(_module.FIGURES)
if set(FIGURES) != set(FIGURE_NAMES):      # every label has exactly one builder and plotter
    raise RuntimeError(f"figure registry {sorted(FIGURES)} does not match FIGURE_NAMES {sorted(FIGURE_NAMES)}")
_BUILDERS = {name: FIGURES[name][0] for name in FIGURE_NAMES}
_PLOTTERS = {name: FIGURES[name][1] for name in FIGURE_NAMES}


def make_figure(name: str, *, model=None, effects=None, quick: bool = False) -> FigureData:
    """Compute the data of figure ``name`` (one of ``FIGURE_NAMES``).

    ``model`` (a GDL) sets the variant and χ parameters; the kinetic and
    collisional figures force their variant and keep only χ's parameters.
    ``effects`` switches terms of the perturbation equations (``Effects``).
    ``quick=True``: coarse grids and fewer curves (seconds per figure)."""
    if name not in _BUILDERS:
        raise ValueError(f"unknown figure {name!r}; known: {list(FIGURE_NAMES)}")
    if model is not None and not isinstance(model, GDL):
        raise ValueError(f"model must be a GDL instance, got {model!r}")
    if model is None and effects is None and os.environ.get(SHARE):
        return _shared(name, bool(quick))
    return _make(name, model, effects, quick)


# A directory where the processes of one session share the data of the default figures: the test
# suite's workers and the docs build it runs compute the same ten quick figures (tests/conftest.py sets
# a fresh directory per session).  The file name holds the digest of the whole package's source, so a
# changed package never reads another's data; files are written atomically (``equations.cache``).
SHARE = "SHEARBAND_FIGURE_SHARE"


def _shared(name: str, quick: bool) -> FigureData:
    from ...equations.cache import disk_cache, package_digest
    return disk_cache(f"{name.replace(':', '_')}-{'quick' if quick else 'full'}",
                      lambda: _make(name, None, None, quick), directory=os.environ[SHARE], digest=package_digest())


def _make(name, model, effects, quick) -> FigureData:
    tables, meta = _BUILDERS[name](model, effects, bool(quick))
    tables = {k: {c: np.asarray(v) for c, v in t.items()} for k, t in tables.items() if t is not None}
    for tname, cols in tables.items():
        lengths = {c: v.shape for c, v in cols.items()}
        if any(v.ndim != 1 for v in cols.values()) or len({v.size for v in cols.values()}) > 1:
            raise RuntimeError(f"table {tname!r} of {name!r} has unequal or non-1-D columns: {lengths}")
    meta = {k: _py(v) for k, v in meta.items()}
    meta["quick"] = bool(quick)
    return FigureData(name=name, tables=tables, meta=meta)


def plot_figure(data: FigureData, path) -> None:
    """Draw ``data`` with matplotlib (Agg backend) and write a PNG to ``path``
    atomically (``scenes.outputs.save_figure``)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..outputs import save_figure
    if data.name not in _PLOTTERS:
        raise ValueError(f"unknown figure {data.name!r}; known: {list(FIGURE_NAMES)}")
    fig = plt.figure()
    try:
        _PLOTTERS[data.name](data, fig)
        fig.tight_layout()
    except BaseException:
        plt.close(fig)
        raise
    save_figure(fig, Path(path))


def write_figure_data(data: FigureData, directory) -> list:
    """Write every table as ``<name>_<table>.csv`` and the meta as JSON in
    ``directory`` (``:`` in the name replaced by ``_``); returns the paths."""
    from ..outputs import write_csv, write_json
    stem = data.name.replace(":", "_")
    d = Path(directory)
    out = [write_csv(d / f"{stem}_{t}.csv", cols) for t, cols in data.tables.items()]
    out.append(write_json(d / f"{stem}_meta.json", data.meta))
    return out
