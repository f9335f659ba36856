"""Failed checks are loud: exit status 3, named in the summary, in every table and in results.json."""
import csv
import json
import os
import subprocess
import sys
import warnings

import pytest
import yaml

import shearband_spectral as sb
from cli_inprocess import shearband
from shearband_spectral.scenes import run_scene
from shearband_spectral.scenes import tasks
from shearband_spectral.scenes.runner import SceneCheckWarning

BIN = [sys.executable, "-m", "shearband_spectral.cli"]
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}

# N = 8 cannot resolve the near-neutral modes of the fig. 1 state; told not to
# recover them on a finer grid, the solve reports L1 modes less stable than its
# leading one as missing.
UNDER = {"name": "under", "parameters": {"phi": 0.5, "e": 0.6, "H": 20},
         "analyses": [{"spectrum": {"N": 8, "recover": False}}, {"spectrum": {"N": 32}}, "dominant"],
         "output": {"formats": ["json", "csv"]}}


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_the_under_resolved_solve_really_fails_its_check():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sb.CrossCheckWarning)
        bad = sb.solve(sb.USF(0.5, 0.6, 20), 8, recover=False)
        good = sb.solve(sb.USF(0.5, 0.6, 20), 32)
        strict = sb.solve(sb.USF(0.5, 0.6, 20), 32, crosscheck_tol=1e-15)
    assert not bad.crosscheck_ok and bad.missing > 0 and bad.N == 8
    assert good.crosscheck_ok and good.missing == 0
    assert not strict.crosscheck_ok and strict.missing == 0 and strict.crosscheck > 1e-15


def test_exit_3_names_the_failed_result_and_accept_unverified_exits_0(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(UNDER))
    r = subprocess.run(BIN + ["run", str(f), "--out", str(tmp_path / "a")], env=ENV, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 3, r.stderr
    assert "1 result(s) FAILED" in r.stderr and "--accept-unverified" in r.stderr
    failed = [ln for ln in r.stderr.splitlines() if "analyses[" in ln]
    assert len(failed) == 1 and "analyses[0] spectrum" in failed[0] and "N=8" in failed[0]
    assert "not resolved" in failed[0] and "phi=0.5 e=0.6 H=20" in failed[0]
    assert "FAILED" in r.stdout          # the summary line of that spectrum says so too
    assert (tmp_path / "a" / "results.json").exists()      # it finished: everything is written

    # the exit status 3 above is the real process's; the flag that turns it into 0 is cli.main's, in this
    # process (what the entry point calls)
    r = shearband(["run", str(f), "--out", str(tmp_path / "b"), "--accept-unverified", "--quiet"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "accepted 1 unverified result(s)" in r.stderr and "analyses[0] spectrum" in r.stderr


def test_run_help_documents_the_exit_statuses(monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")           # argparse's width, as in a process without a terminal
    r = shearband(["run", "--help"])              # in this process: argparse's exit 0 is the command's
    assert r.returncode == 0
    for w in ("exit status", "\n  2 ", "\n  3 ", "\n  130", "--accept-unverified"):
        assert w in r.stdout, w


def test_tables_and_results_json_carry_the_check_status(tmp_path):
    with pytest.warns(SceneCheckWarning, match="analyses\\[0\\] spectrum"):
        res = run_scene(UNDER, tmp_path / "o")
    assert not res.ok and len(res.failed) == 1
    f = res.failed[0]
    assert (f["analysis"], f["type"], f["method"], f["N"]) == (0, "spectrum", "ultraspherical", 8)
    assert "not resolved" in f["problem"]

    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["ok"] is False and doc["failed"] == res.failed
    bad, good = doc["analyses"][0]["results"][0], doc["analyses"][1]["results"][0]
    assert bad["crosscheck_ok"] is False and bad["missing"] > 0 and bad["problem"]
    assert good["crosscheck_ok"] is True and good["missing"] == 0 and good["problem"] == ""
    dom = doc["analyses"][2]["results"][0]
    assert dom["method"] == "analytic" and dom["N"] is None and dom["crosscheck_ok"] is True and dom["missing"] == 0

    for name, ok, N in (("00_spectrum.csv", "False", "8"), ("01_spectrum.csv", "True", "32")):
        rows = _rows(tmp_path / "o" / name)
        assert rows and all(r["method"] == "ultraspherical" and r["N"] == N and r["crosscheck_ok"] == ok
                            for r in rows)
        assert all(set(("crosscheck", "missing")) <= set(r) for r in rows)
    rows = _rows(tmp_path / "o" / "02_dominant.csv")
    assert rows[0]["method"] == "analytic" and rows[0]["N"] == "" and rows[0]["crosscheck_ok"] == "True"
    assert rows[0]["missing"] == "0"


def test_every_kind_of_table_has_the_check_columns(tmp_path):
    scene = {"name": "all", "parameters": {"phi": 0.5, "e": 0.6, "H": 20},
             "analyses": [{"growth_rate_map": {"parameters": {"phi": [0.4, 0.5, 0.6], "e": 0.6, "H": [10.0, 20.0, 40.0]},
                                               "check_points": 2}},
                          {"neutral_curve": {"num": 6}}, {"onset": {"parameters": {"e": [0.6, 0.8], "H": [20, 40]}}},
                          {"eigenfunctions": {"N": 32, "modes": 2, "points": 11}}, {"friction": {"num": 5}},
                          {"convergence": {"methods": ["ultraspherical"], "N": [16, 24], "k": 4}}],
             "output": {"formats": ["json", "csv"]}}
    res = run_scene(scene, tmp_path / "o")
    assert res.ok, res.failed
    tables = sorted((tmp_path / "o").glob("*.csv"))
    assert len(tables) >= 8
    for t in tables:
        rows = _rows(t)
        assert rows, t
        for c in ("method", "N", "crosscheck_ok", "missing"):
            assert c in rows[0], (t.name, c)
        if rows[0]["method"] == "analytic":
            assert all(r["N"] == "" and r["crosscheck_ok"] == "True" and r["missing"] == "0" for r in rows), t.name
        else:
            assert all(r["N"].isdigit() for r in rows), t.name
    checks = _rows(tmp_path / "o" / "00_growth_rate_map_wall_check.csv")
    assert {r["method"] for r in checks} == {"ultraspherical"} and all(r["within_tol"] == "True" for r in checks)


def test_a_map_whose_wall_recheck_exceeds_its_tolerance_fails(tmp_path, monkeypatch):
    # with a tolerance of 0 no re-check can pass: the map must be reported as failed
    monkeypatch.setattr(tasks, "WALL_CHECK_TOL", 0.0)
    scene = {"name": "m", "parameters": {"phi": [0.45, 0.55], "e": 0.6, "H": [15.0, 30.0]},
             "analyses": [{"growth_rate_map": {"check_points": 1}}], "output": {"formats": ["json", "csv"]}}
    with pytest.warns(SceneCheckWarning):
        res = run_scene(scene, tmp_path / "o")
    assert not res.ok and res.failed[0]["type"] == "growth_rate_map"
    assert "differs from the analytic map" in res.failed[0]["problem"]
    rows = _rows(tmp_path / "o" / "00_growth_rate_map.csv")
    assert {r["wall_recheck_ok"] for r in rows} == {"False"}


def test_a_simulation_whose_checks_failed_is_named():
    checks = {"mass": {"max_relative_error": 1e-3, "tol": 1e-10, "ok": False},
              "domain": {"ok": True, "message": ""},
              "growth": {"measured": 1e-3, "eigenvalue": {"re": 2e-3, "im": 0.0}, "relative_error": 0.5,
                         "tol": 0.01, "ok": False}}
    p = tasks.simulation_problem("completed", "", checks)
    assert "mass check failed" in p and "growth check failed" in p and "0.5" in p
    assert tasks.simulation_problem("left_domain", "phi < 0 at t = 3", {"domain": {"ok": False, "message": "x"}})
    assert tasks.simulation_problem("completed", "", {"mass": {"ok": True}, "growth": {"ok": None}}) == ""


@pytest.mark.parametrize("meta,failed", [
    ({"wall_bounded_check": 1e-12, "wall_bounded_crosscheck_warnings": 0}, False),
    ({"wall_bounded_check": 1e-12, "wall_bounded_crosscheck_warnings": 2}, True),
    ({"wall_bounded_check": 3e-6}, True),
    ({"neutral_crosscheck": 1e-4, "wall_bounded_check": float("nan")}, True),
    ({}, False),
])
def test_figure_checks(meta, failed):
    assert bool(tasks._figure_status(meta)["problem"]) == failed


def test_a_tolerance_tighter_than_round_off_fails_loudly(tmp_path):
    scene = {"name": "strict", "analyses": [{"spectrum": {"N": 32, "crosscheck_tol": 1e-15}}],
             "output": {"formats": ["json"]}}
    with pytest.warns(SceneCheckWarning):
        res = run_scene(scene, tmp_path / "o")
    assert [f["type"] for f in res.failed] == ["spectrum"]
    assert "differ from their exact reference (L1)" in res.failed[0]["problem"] and "1e-15" in res.failed[0]["problem"]


def test_a_refused_solve_is_a_failed_result_not_bad_input(tmp_path, monkeypatch, capsys):
    """A solve that refuses (it cannot resolve modes it must report) fails that
    result; the rest of the scene still runs and the exit status is 3, not 2."""
    from shearband_spectral import cli

    def refuse(*args, **kw):
        raise tasks.UnresolvedModesError("2 reference mode(s) less stable than the leading one could not be resolved")
    monkeypatch.setattr(tasks, "solve", refuse)
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump({"name": "r", "analyses": [{"spectrum": {"N": 16}}, "dominant"],
                                 "output": {"formats": ["json", "csv"]}}))
    assert cli.main(["run", str(f), "--out", str(tmp_path / "o")]) == 3
    err = capsys.readouterr().err
    assert "analyses[0] spectrum" in err and "the solve refused" in err
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["analyses"][0]["results"][0]["crosscheck_ok"] is False
    assert doc["analyses"][1]["results"][0]["crosscheck_ok"] is True     # the analytic dominant mode still ran
