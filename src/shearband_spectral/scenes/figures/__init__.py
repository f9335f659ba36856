"""The paper's figures, regenerated from data (Shukla, Biswas & Gupta, Results).

``make_figure(name)`` computes the data of one figure (named by the paper's
``\\label``) as a :class:`FigureData`: named tables of equal-length 1-D columns
and a ``meta`` dict of the numbers worth reporting; ``plot_figure`` draws it
(matplotlib, Agg backend) and writes the PNG atomically.

Both paths.  Every figure built on ω^d (maps, growth-rate sweeps, neutral
curves) re-checks a coarse subset of its points with the wall-bounded operator
(``dominant(USF(...), method="ultraspherical")``, an independent
discretization of eq. matevp):

* map / sweep points: relative difference |ω_map − ω_wall| / max(|ω_map|, 1e-6 a30);
* neutral-curve points: |ω_wall| / a30 (a30 = the spectrum's natural rate,
  ``solvers.solve.rate_scale``) — the growth rate must vanish on the curve.

The worst of these is ``meta["wall_bounded_check"]``; neutral curves also
carry ``curve.crosscheck`` (closed form vs eigenvalue path), worst in
``meta["neutral_crosscheck"]``.

``quick=True`` makes every figure cheap (coarse grids, fewer curves).

One module per figure family, each holding the data builder and the plotter
of its figures and a ``FIGURES`` entry label -> (builder, plotter):
``contours`` (fig1:contours_ep5), ``solutions`` (fig:solutions), ``kinetic``
(fig_contour_kinetic), ``asymptotic`` (fig:asymptotic_analysis),
``restitution`` (fig:effect_restitution, fig:effect_restitution1,
fig2:effect_restitution), ``friction`` (fig:cf, fig:onset_phi_global),
``collisional`` (collisional_phase_diagram); shared pieces in ``common``,
the wall-bounded re-checks in ``checks``, the label registry and the entry
points in ``registry``.
"""
from .common import (PAPER_CUBIC, PAPER_E_LIST, PAPER_HC_PHI05_E06, PAPER_PHI_ONSET_E06, PAPER_POWER_LAW,
                     FigureData)
from .registry import FIGURE_NAMES, FIGURES, make_figure, plot_figure, write_figure_data

__all__ = ["FIGURE_NAMES", "FIGURES", "FigureData", "make_figure", "plot_figure", "write_figure_data",
           "PAPER_CUBIC", "PAPER_E_LIST", "PAPER_HC_PHI05_E06", "PAPER_PHI_ONSET_E06", "PAPER_POWER_LAW"]
