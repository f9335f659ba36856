"""Scenes beyond the paper: streamwise-varying perturbations and non-modal
growth run from YAML, write their tables and pictures, and say how each
result was checked."""
import json

import numpy as np
import pytest
import shearband_spectral as sb

from shearband_spectral.cli import main
from shearband_spectral.scenes.runner import run_scene


def test_streamwise_dominant_and_map_scene(tmp_path):
    scene = {"name": "sw", "parameters": {"phi": 0.02, "e": 0.6, "H": 5.0},
             "analyses": [{"streamwise_dominant": {"kx_max": 2.0, "n_kx": 12}},
                          {"streamwise_map": {"parameters": {"phi": 0.02, "e": 0.6, "H": [4.0, 8.0],
                                                             "kx": [0.3, 0.9]}, "N": 48}}]}
    res = run_scene(scene, tmp_path / "out")
    sd = res.analyses[0]["results"][0]
    assert sd["kind"] == "stationary" and 0.5 < sd["kx"] < 1.5 and sd["omega"]["re"] > 0
    assert sd["crosscheck_ok"] and "picture" in sd
    m = res.analyses[1]["results"]
    assert m["type"] == "growth" and np.array(m["growth_rate"]).shape == (2, 2)
    for f in ("00_streamwise_dominant.csv", "00_streamwise_dominant_0.png", "01_streamwise_map.csv",
              "01_streamwise_map.png"):
        assert (tmp_path / "out" / f).exists()
    header = (tmp_path / "out" / "00_streamwise_dominant.csv").read_text().splitlines()[0]
    assert {"method", "N", "crosscheck_ok", "missing", "kind", "kx"} <= set(header.split(","))
    import csv
    with open(tmp_path / "out" / "01_streamwise_map.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4                      # one row per (H, k_x) point, each with its own grid and check
    assert all(r["N"] == "48" and r["crosscheck_ok"] == "True" and r["method"] == "ultraspherical" for r in rows)


def test_spectrum_at_kx_scene(tmp_path):
    scene = {"name": "kx", "parameters": {"phi": 0.5, "e": 0.6, "H": 20.0, "kx": [0.0, 0.5]},
             "analyses": [{"spectrum": {"N": 40, "n_report": 4}}]}
    res = run_scene(scene, tmp_path / "out")
    rows = res.analyses[0]["results"]
    assert [r["kx"] for r in rows] == [0.0, 0.5]
    assert rows[0]["crosscheck_reference"].startswith("exact") and rows[1]["crosscheck_reference"].startswith("method")
    assert all(r["crosscheck_ok"] for r in rows)


def test_nonmodal_scene(tmp_path):
    scene = {"name": "nm", "parameters": {"phi": 0.3, "e": 0.6, "H": 50.0},
             "analyses": ["transient_growth", {"pseudospectrum": {"n": 12}}]}
    res = run_scene(scene, tmp_path / "out")
    g = res.analyses[0]["results"][0]
    assert g["modes"] == "L1" and g["crosscheck_ok"] and 5 < g["G_max"] < 9
    p = res.analyses[1]["results"][0]
    assert np.array(p["log10_sigma_min"]).shape == (12, 12)
    assert (tmp_path / "out" / "00_transient_growth_0.png").exists()


@pytest.mark.parametrize("bad", [{"kx": -1.0}, {"kx": "x"}])
def test_bad_kx_in_a_scene_exits_2_and_writes_nothing(tmp_path, bad):
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps({"name": "bad", "parameters": {"phi": 0.5, "e": 0.6, "H": 20.0, **bad},
                                "analyses": ["spectrum"]}))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    assert not out.exists()


def test_swept_kx_where_it_does_not_belong_is_an_error(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps({"name": "bad", "parameters": {"phi": 0.5, "e": 0.6, "H": 20.0, "kx": [0.1, 0.2]},
                                "analyses": ["dominant"]}))
    assert main(["validate", str(path)]) == 2


def test_bands_scene(tmp_path):
    scene = {"name": "bands", "parameters": {"phi": 0.5, "e": 0.6, "H": 20.0},
             "analyses": ["landau", {"branch": {"parameter": "H", "window": [12.0, 14.0], "N": 24,
                                                "max_points": 12}}]}
    res = run_scene(scene, tmp_path / "out")
    ell = res.analyses[0]["results"][0]
    assert ell["kind"] == "supercritical" and ell["coefficient"] < 0
    br = res.analyses[1]["results"][0]
    assert br["branch_point"]["closed_form"] == pytest.approx(ell["H_c"], rel=1e-10)
    assert len(br["profiles"]) >= 2 and (tmp_path / "out" / "01_branch.png").exists()


def test_winner_map_scene_one_checked_row_per_point(tmp_path):
    """The which-mode-wins map: every CSV row is one (phi, H) point with its
    own grid and check status; the dilute narrow channel is won by a
    stationary k_x > 0 mode, the fig. 1 state by banding at the exact
    k_x = 0 growth rate (L1 over beta)."""
    import csv
    scene = {"name": "wm", "parameters": {"phi": [0.02, 0.5], "e": 0.6, "H": [5.0, 20.0]},
             "analyses": [{"streamwise_map": {"kx_max": 2.0, "n_kx": 16}}]}
    res = run_scene(scene, tmp_path / "out")
    m = res.analyses[0]["results"]
    assert m["type"] == "winner"
    with open(tmp_path / "out" / "00_streamwise_map.csv") as fh:
        rows = {(float(r["phi"]), float(r["H"])): r for r in csv.DictReader(fh)}
    assert len(rows) == 4 and all(r["N"].isdigit() and r["crosscheck_ok"] in ("True", "False") for r in rows.values())
    assert rows[(0.02, 5.0)]["kind"] == "stationary" and float(rows[(0.02, 5.0)]["growth_rate"]) > 0
    fig1 = rows[(0.5, 20.0)]
    assert fig1["kind"] == "banding"
    assert abs(float(fig1["growth_rate"]) - sb.dominant(sb.USF(0.5, 0.6, 20.0)).omega.real) < 1e-12
