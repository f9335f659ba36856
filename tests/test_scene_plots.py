"""Every kind of scene plot, checked for what can be checked without eyes:
the growth-rate colour scale is centred on 0 and its positive half is set by
the positive data; titles and labels are words and mathtext, never a Python
dict or string repr; no offset text; the unstable eigenvalue is off the
ω_r = 0 line."""
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import QuadMesh  # noqa: E402

import shearband_spectral as sb  # noqa: E402
from shearband_spectral.scenes import plots, run_scene  # noqa: E402

SCENE = {"name": "plots", "parameters": {"phi": 0.5, "e": 0.6, "H": 20},
         "analyses": [{"spectrum": {"N": 32, "n_report": 10}},
                      {"dominant": {"parameters": {"phi": 0.5, "e": 0.6, "H": [5.0, 10.0, 20.0, 40.0, 80.0]}}},
                      {"growth_rate_map": {"parameters": {"phi": {"start": 0.05, "stop": 0.81, "num": 24}, "e": 0.6,
                                                          "H": {"start": 2, "stop": 200, "num": 20, "spacing": "log"}},
                                           "check_points": 2}},
                      {"neutral_curve": {"num": 16, "parameters": {"phi": 0.5, "e": [0.6, 0.8], "H": 20}}},
                      {"eigenfunctions": {"N": 32, "modes": 3, "points": 41}},
                      {"friction": {"num": 30, "parameters": {"phi": 0.5, "e": [0.6, 0.9], "H": 20}}},
                      {"convergence": {"methods": ["ultraspherical"], "N": [12, 16, 24], "k": 4}}],
         "output": {"formats": ["json"]}}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    res = run_scene(SCENE, tmp_path_factory.mktemp("plots") / "o")
    assert res.ok, res.failed
    return {a["type"]: a["results"] for a in res.analyses}


def _figures(r):
    yield "spectrum", plots.spectrum_figure(r["spectrum"])
    yield "dominant", plots.dominant_figure(r["dominant"], "H")
    yield "map", plots.map_figure(r["growth_rate_map"])
    yield "neutral", plots.neutral_figure(r["neutral_curve"])
    yield "eigenfunctions", plots.eigenfunction_figure(r["eigenfunctions"][0])
    yield "friction", plots.friction_figure(r["friction"])
    yield "convergence", plots.convergence_figure(r["convergence"])


def _words(fig):
    """Every title, axis label, legend entry, annotation and colour-bar label."""
    out = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    for ax in fig.axes:
        out += [ax.get_title(loc=loc) for loc in ("left", "center", "right")]
        out += [ax.get_xlabel(), ax.get_ylabel()] + [t.get_text() for t in ax.texts]
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
    return [w for w in out if w]


def test_titles_and_labels_are_text_not_python(results):
    for kind, fig in _figures(results):
        words = _words(fig)
        assert any("$" in w for w in words), (kind, words)          # mathtext symbols
        for w in words:
            assert "{" not in w and "'" not in w, (kind, w)
            assert "^" not in re.sub(r"\$[^$]*\$", "", w), (kind, w)    # exponents only in mathtext
        fig.canvas.draw()
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                assert axis.get_offset_text().get_text() == "", (kind, axis.get_offset_text().get_text())
        plt.close(fig)


def test_map_norm_is_centred_on_zero_and_set_by_the_positive_data(results):
    r = results["growth_rate_map"]
    g = np.array(r["growth_rate"])
    assert g.max() > 0 > g.min() and g.max() < 1e-2 < -g.min()      # tiny growth, fast decay: the hard case
    fig = plots.map_figure(r)
    mesh = [c for c in fig.axes[0].collections if isinstance(c, QuadMesh)][0]
    norm = mesh.norm
    assert norm(0.0) == pytest.approx(0.5, abs=1e-15)
    assert norm.vmax == g.max() and norm(g.max()) == pytest.approx(1.0)
    assert norm(g.min()) == pytest.approx(0.0, abs=1e-12)
    # the unstable growth rates fill the whole red half: half the largest is three quarters up
    assert norm(0.5 * g.max()) == pytest.approx(0.75)
    # a just-stable point (decaying as slowly as the fastest growth) is visibly blue, not white
    assert norm(-g.max()) < 0.45
    np.testing.assert_allclose(norm.inverse(norm(np.array([g.min(), -1e-3, 0.0, g.max()]))),
                               [g.min(), -1e-3, 0.0, g.max()], rtol=1e-12, atol=1e-18)
    # the neutral curve is drawn from the map itself, over its whole range
    lines = [c for c in fig.axes[0].collections if c is not mesh and hasattr(c, "get_paths") and
             type(c).__name__ in ("QuadContourSet", "ContourSet")]
    assert lines
    plt.close(fig)


@pytest.mark.parametrize("g", [np.linspace(-3, -1e-4, 12).reshape(3, 4), np.linspace(1e-5, 2e-3, 12).reshape(3, 4)])
def test_one_signed_maps_keep_zero_in_the_middle(g):
    norm = plots.growth_norm(g)
    assert norm(0.0) == pytest.approx(0.5)
    assert norm(g.max()) <= 1.0 + 1e-12 and norm(g.min()) >= -1e-12
    if g.max() > 0:
        assert norm.vmax == g.max()


def test_spectrum_plot_separates_the_unstable_mode_and_labels_beta(results):
    spec = results["spectrum"][0]
    lead = spec["eigenvalues"][0]
    assert lead["re"] > 0 and lead["beta"] == 1                        # fig. 1 state: β = 1 grows, ω_r ~ 9e-4
    fig = plots.spectrum_figure(results["spectrum"])
    ax = fig.axes[0]
    assert ax.get_xscale() == "symlog"
    # in display space the unstable eigenvalue is clearly right of the ω_r = 0 line
    x0 = ax.transData.transform((0.0, 0.0))[0]
    x1 = ax.transData.transform((lead["re"], 0.0))[0]
    width = ax.bbox.width
    assert (x1 - x0) / width > 0.05
    labels = [t.get_text() for t in ax.texts]
    assert r"$\beta$ = 1" in labels and r"$\beta$ = 2" in labels
    plt.close(fig)


def test_the_default_scene_map_resolves_its_unstable_region():
    """The default scene's map (e = 0.6, 0.05 <= phi <= 0.81, 2 <= H <= 200) has
    ω^d_r <= 3e-3 where unstable but -16 near close packing; on the old ±16
    linear scale the unstable region had 1e-4 of the colour range."""
    m = sb.growth_rate_map(np.linspace(0.05, 0.81, 40), 0.6, np.geomspace(2, 200, 40))
    g = m.growth_rate
    norm = plots.growth_norm(g)
    unstable = g[g > 0]
    assert np.median(np.asarray(norm(unstable))) > 0.55 and norm(unstable.max()) == pytest.approx(1.0)


def test_pngs_are_written_for_each_kind(tmp_path, results):
    for kind, fig in _figures(results):
        p = tmp_path / f"{kind}.png"
        plots.save_figure(fig, p)
        assert p.read_bytes()[:4] == b"\x89PNG" and p.stat().st_size > 5000, kind
