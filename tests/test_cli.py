"""The CLI through real subprocesses; scenes, effects, resume, executors."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.optimize import brentq

import shearband_spectral as sb
from cli_inprocess import shearband
from shearband_spectral.scenes import run_scene

BIN = [sys.executable, "-m", "shearband_spectral.cli"]
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}


def run(args, cwd, timeout=300):
    return subprocess.run(BIN + args, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=timeout)


def write_scene(path, scene):
    path.write_text(yaml.safe_dump(scene) if not isinstance(scene, str) else scene)
    return path


BASE = {"name": "t", "parameters": {"phi": 0.5, "e": 0.6, "H": 20}, "analyses": ["dominant"]}
SPHERES = {"name": "t", "model": {"closure": "gdl-spheres"}, "parameters": {"phi": 0.3, "e": 0.6, "H": 20, "kz": 1.0},
           "analyses": [{"spectrum": {"N": 24}}]}


@pytest.mark.parametrize("scene,words", [
    ({**BASE, "colour": "red"}, ["colour", "unknown key", "allowed keys"]),
    ({**BASE, "parameters": {"phi": 0.5, "e": 1.2, "H": 20}}, ["parameters.e", "1.2", "[0, 1)"]),
    ({**BASE, "parameters": {"phi": 0.5, "e": 0.6, "H": -3}}, ["parameters.H", "-3", "> 0"]),
    ({**BASE, "analyses": [{"spectrum": {"N": 3}}]}, ["analyses[0].spectrum.N", "3", "greater than or equal to 8"]),
    ("name: t\nanalyses: [dominant\n", ["not valid YAML"]),
    ("- dominant\n- spectrum\n", ["must be a YAML mapping", "list"]),
    ("!!python/object/apply:os.system ['echo hacked']\n", ["not valid YAML"]),
    ({**BASE, "model": {"effects": {"dufur": False}}}, ["model.effects.dufur", "unknown key"]),
    ({**BASE, "analyses": ["banding"]}, ["unknown analysis", "banding"]),
    # spanwise perturbations: k_z NaN or inf, k_z of disks, N too small for the wavevector (the minimum given)
    ({**SPHERES, "parameters": {**SPHERES["parameters"], "kz": float("nan")}}, ["parameters.kz", "nan"]),
    ({**SPHERES, "parameters": {**SPHERES["parameters"], "kz": float("inf")}}, ["parameters.kz", "inf"]),
    ({**SPHERES, "model": {"closure": "gdl-disks"}}, ["need a sphere closure", "d = 2"]),
    ({**SPHERES, "parameters": {**SPHERES["parameters"], "kz": 40.0}}, ["spectrum.N", "N=24", "N >= 126"]),
    ({**SPHERES, "parameters": {"phi": 0.3, "e": 0.6, "H": 20}, "analyses": [{"wavevector_dominant": {"N": 16,
                                                                                     "kz_max": 20.0}}]},
     ["wavevector_dominant.N", "N=16", "N >= 63"]),
])
def test_bad_scenes_exit_2_and_write_nothing(tmp_path, scene, words, capfd):
    """In this process (``cli.main``, what the ``shearband`` entry point calls;
    the entry point itself is run by test_help_scenes_and_validate): the exit
    status, the messages on stderr, nothing written, and no YAML tag executed
    (its ``echo`` would reach this process's stdout)."""
    from shearband_spectral import cli
    f = write_scene(tmp_path / "bad.yaml", scene)
    out = tmp_path / "out"
    for cmd in (["validate", str(f)], ["run", str(f), "--out", str(out)]):
        code = cli.main(cmd)
        captured = capfd.readouterr()
        assert code == 2, (cmd, captured.out, captured.err)
        for w in words:
            assert w in captured.err, (w, captured.err)
        assert "hacked" not in captured.out
    assert not out.exists()


def test_help_scenes_and_validate(tmp_path):
    r = run(["--help"], tmp_path)              # the entry point, in a real process
    assert r.returncode == 0 and "run" in r.stdout and "validate" in r.stdout
    r = shearband(["scenes"], tmp_path)
    assert r.returncode == 0 and "default" in r.stdout
    r = shearband(["validate", "default"], tmp_path)
    assert r.returncode == 0


def test_run_writes_results_and_refuses_to_clobber(tmp_path):
    f = write_scene(tmp_path / "s.yaml", {**BASE, "analyses": [{"spectrum": {"N": 32}}, "dominant"]})
    out = tmp_path / "o"
    # in this process (cli.main, as the entry point calls it): a whole run through the entry point in a real
    # process is test_progress_bar_on_a_terminal's
    r = shearband(["run", str(f), "--out", str(out), "--quiet"], tmp_path)
    assert r.returncode == 0, r.stderr
    doc = json.loads((out / "results.json").read_text())
    assert doc["scene"]["parameters"]["phi"] == 0.5 and "shearband_spectral_version" in doc
    ev = doc["analyses"][0]["results"][0]["eigenvalues"][0]
    assert {"re", "im", "beta"} <= set(ev) and ev["beta"] == 1
    assert ev["re"] == pytest.approx(sb.dominant(sb.USF(0.5, 0.6, 20)).omega.real, rel=1e-10)
    assert (out / "00_spectrum.csv").exists() and (out / "00_spectrum.png").read_bytes()[:4] == b"\x89PNG"
    assert not (out / ".progress").exists()
    assert not list(out.glob(".*.tmp"))
    r = shearband(["run", str(f), "--out", str(out)], tmp_path)
    assert r.returncode == 2 and "--overwrite" in r.stderr
    assert shearband(["run", str(f), "--out", str(out), "--overwrite", "--quiet"], tmp_path).returncode == 0


def _hc_without_mu_from_printed_L1(phi, e):
    """Independent of our term registry: eq. Qmat typed out with μ = 0."""
    def L1(H):
        s = sb.USF(phi, e, H)
        k, h, p0 = np.pi, H**-2.0, s.phi
        return np.array([
            [0, 0, -k * p0, 0],
            [-k * s.eta_phi * h / p0, -k**2 * s.eta * h / p0, -1, -k * s.eta_T * h / p0],
            [k * s.p_phi * h / p0, 0, -k**2 * (s.lam + 2 * s.eta) * h / p0, k * s.p_T * h / p0],
            [(s.eta_phi - s.D0_phi) / p0, 2 * k * s.eta / p0, -k * (s.p + s.D1) / p0,
             (-k**2 * s.kappa * h + s.eta_T - s.D0_T) / p0]])
    return brentq(lambda H: np.max(np.linalg.eigvals(L1(H)).real), 2, 200, xtol=1e-13)


def test_dufour_off_changes_Hc_as_dropping_mu_predicts(tmp_path):
    scene = {"name": "nod", "model": {"effects": {"dufour": False}},
             "parameters": {"phi": 0.5, "e": 0.6, "H": 20},
             "analyses": [{"neutral_curve": {"plane": "H-phi", "num": 6}}]}
    res = run_scene(scene, tmp_path / "o")
    cols = res.analyses[0]["results"][0]["columns"]
    on = sb.analysis.critical.critical_width(np.array(cols["phi"]), 0.6)
    for phi, H in list(zip(cols["phi"], cols["H"]))[:3]:
        assert H == pytest.approx(_hc_without_mu_from_printed_L1(phi, 0.6), rel=1e-9)
    assert np.all(np.abs(np.array(cols["H"]) - on) > 1e-3)


@pytest.mark.parametrize("effect", sb.EFFECT_NAMES)
def test_each_effect_changes_only_its_terms(effect):
    from printed_loperator import ENTRIES            # eq. Loperator as printed, with its effect tags
    from shearband_spectral.operators.terms import INDEX
    from shearband_spectral.operators.ultraspherical import ultraspherical_pencil
    on, off = sb.USF(0.55, 0.7, 30), sb.USF(0.55, 0.7, 30, effects={effect: False})
    d = sb.reduced_matrix(on, 2) - sb.reduced_matrix(off, 2)
    touched = {(INDEX[eq], INDEX[field]) for eq, field, _, _, _, tag in ENTRIES if tag == effect}
    assert touched
    for i in range(4):
        for j in range(4):
            assert (d[i, j] != 0) == ((i, j) in touched), (effect, i, j)
    A_on, A_off = ultraspherical_pencil(on, 16).A.toarray(), ultraspherical_pencil(off, 16).A.toarray()
    assert np.any(A_on != A_off)
    np.testing.assert_array_equal(ultraspherical_pencil(on, 16).B.toarray(), ultraspherical_pencil(off, 16).B.toarray())


SWEEP = {"name": "sweep", "parameters": {"phi": {"start": 0.35, "stop": 0.75, "num": 8}, "e": 0.6,
                                         "H": [15.0, 30.0]},
         "analyses": [{"spectrum": {"N": 40, "n_report": 4}}, "dominant"], "output": {"formats": ["json", "csv"]}}


def _numbers(out):
    doc = json.loads((Path(out) / "results.json").read_text())
    return [(r["phi"], r["H"], e["re"], e["im"]) for r in doc["analyses"][0]["results"] for e in r["eigenvalues"]] + \
           [(r["phi"], r["H"], r["omega"]["re"]) for r in doc["analyses"][1]["results"]]


def test_resume_after_kill_gives_identical_numbers(tmp_path):
    f = write_scene(tmp_path / "s.yaml", SWEEP)
    ref = tmp_path / "ref"
    assert shearband(["run", str(f), "--out", str(ref), "--quiet"], tmp_path).returncode == 0
    out = tmp_path / "o"
    p = subprocess.Popen(BIN + ["run", str(f), "--out", str(out), "--quiet"], cwd=tmp_path, env=ENV,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while time.time() < deadline and len(list((out / ".progress").glob("a*.json"))) < 4:
        time.sleep(0.02)
    p.send_signal(signal.SIGKILL)
    p.wait()
    partial = len(list((out / ".progress").glob("a*.json")))
    assert 0 < partial < 32 and not (out / "results.json").exists()
    r = shearband(["run", str(f), "--out", str(out)], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "reused" in r.stdout and f"{partial} reused" in r.stdout
    assert _numbers(out) == _numbers(ref)


def test_sigterm_keeps_complete_files_and_resumes(tmp_path):
    f = write_scene(tmp_path / "s.yaml", SWEEP)
    out = tmp_path / "o"
    p = subprocess.Popen(BIN + ["run", str(f), "--out", str(out), "--quiet"], cwd=tmp_path, env=ENV,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(list((out / ".progress").glob("a*.json"))) < 3:
        time.sleep(0.02)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130 and "resume" in err
    for g in (out / ".progress").glob("a*.json"):
        json.loads(g.read_text())            # every stored file is complete
    assert not list(out.rglob("*.tmp"))
    assert shearband(["run", str(f), "--out", str(out), "--quiet"], tmp_path).returncode == 0


def test_process_and_dask_executors_match_serial(tmp_path):
    # a quarter of the sweep: 8 tasks are enough to be split between two workers of each executor
    small = {**SWEEP, "parameters": {**SWEEP["parameters"], "phi": {"start": 0.35, "stop": 0.75, "num": 2}}}
    serial = run_scene(small, tmp_path / "serial")
    procs = run_scene(small, tmp_path / "procs", workers=2)
    dask = run_scene({**small, "executor": {"kind": "dask", "workers": 2}}, tmp_path / "dask")
    assert _numbers(tmp_path / "serial") == _numbers(tmp_path / "procs") == _numbers(tmp_path / "dask")
    assert serial.computed == procs.computed == dask.computed == 8


def test_no_progress_bar_when_stderr_is_not_a_terminal(tmp_path):
    f = write_scene(tmp_path / "s.yaml", {**SWEEP, "parameters": {**SWEEP["parameters"],
                                          "phi": {"start": 0.35, "stop": 0.75, "num": 4}}})
    r = shearband(["run", str(f), "--out", str(tmp_path / "o")], tmp_path)
    assert r.returncode == 0
    assert "%|" not in r.stderr and "task/s" not in r.stderr, r.stderr


def test_progress_bar_on_a_terminal(tmp_path):
    """Through a pseudo-terminal the same sweep shows tqdm's bar on stderr."""
    import pty
    # long enough that the reader sees the bar while the run lasts (a pty's buffered output can be lost
    # once the child closes it: with 8 tasks the read came back empty in 2 of 3 runs; 40 tasks of about
    # 40 ms keep it open a second and a half after start-up)
    f = write_scene(tmp_path / "s.yaml", {**SWEEP, "parameters": {**SWEEP["parameters"],
                                          "phi": {"start": 0.35, "stop": 0.75, "num": 10}}})
    import fcntl
    import struct
    import termios
    master, slave = pty.openpty()
    # a new pty is 0 columns wide, where tqdm draws nothing; give it a size
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    p = subprocess.Popen(BIN + ["run", str(f), "--out", str(tmp_path / "o")], cwd=tmp_path, env=ENV,
                         stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    p.wait(timeout=300)
    assert p.returncode == 0
    assert b"task" in b"".join(chunks)


def test_simulate_analysis_through_a_scene(tmp_path):
    scene = {"name": "sim", "parameters": {"phi": 0.3, "e": 0.6, "H": 20},
             "analyses": [{"simulate": {"t_end": 600, "dt": 10, "N": 32, "init": {"mode": 1, "amplitude": 1e-4}}}],
             "output": {"formats": ["json", "csv"]}}
    res = run_scene(scene, tmp_path / "o")
    r = res.analyses[0]["results"][0]
    assert r["status"] == "completed"
    assert r["checks"]["mass"]["ok"] and r["checks"]["growth"]["ok"]
    assert r["checks"]["growth"]["measured"] < 0   # a stable state decays
    assert (tmp_path / "o" / "00_simulate_0" / "timeseries.csv").exists()


@pytest.mark.parametrize("opts,words", [
    ({"t_end": 10, "dt": 20}, ["dt=20", "t_end=10"]),
    ({"t_end": 10, "dt": 1, "N": 33}, ["N=33", "even"]),
    ({"dt": 1}, ["t_end", "Field required"]),
])
def test_simulate_options_checked(tmp_path, opts, words, capsys):
    from shearband_spectral import cli
    f = write_scene(tmp_path / "s.yaml", {**BASE, "analyses": [{"simulate": opts}]})
    assert cli.main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err, err


def _custom_gdl(**change):
    """The paper's closure (eqs. finGDL, astQuantities) typed as expressions in
    a scene's model block, as in test_closures."""
    from test_closures import GDL_DEFINITIONS, GDL_FUNCTIONS
    return {"closure": "custom", "d": 2, "name": "typed-gdl", "definitions": dict(GDL_DEFINITIONS),
            **GDL_FUNCTIONS, **change}


@pytest.mark.parametrize("change,words", [
    ({"f2": "phi*(1 + G"}, ["f2 = 'phi*(1 + G'", "not a valid expression"]),
    ({"f4": "-phi"}, ["f4 = '-phi'", "must be > 0", "thermal conductivity", "phi=", "e="]),
    ({"f5": "0*phi"}, ["f5 = '0*phi'", "must be > 0", "no uniform shear flow"]),
])
def test_a_broken_custom_closure_in_a_scene_exits_2_and_writes_nothing(tmp_path, change, words, capfd):
    """A typo, a negative conductivity, no USF: validate and run exit 2 with the
    closure's own message, and run writes nothing (no output directory, no
    file beside the scene)."""
    from shearband_spectral import cli
    f = write_scene(tmp_path / "bad.yaml", {**BASE, "model": _custom_gdl(**change)})
    out = tmp_path / "out"
    for cmd in (["validate", str(f)], ["run", str(f), "--out", str(out), "--quiet"]):
        code = cli.main(cmd)
        err = capfd.readouterr().err
        assert code == 2, (cmd, err)
        for w in words:
            assert w in err, (w, err)
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_a_custom_closure_typed_as_gdl_runs_with_the_numbers_of_gdl_disks(tmp_path):
    """The same scene with the typed closure and with gdl-disks: every
    eigenvalue of the checked spectrum and the dominant growth rate agree to
    1e-12 (the typed f_i equal the built-in ones to 1e-13, test_closures),
    relative to max(|ω|, 1e-3 |ω_lead|) as in that test; the tables name
    each closure."""
    from shearband_spectral import cli
    analyses = [{"spectrum": {"N": 32}}, "dominant"]
    got = {}
    for tag, model in (("typed", _custom_gdl()), ("disks", {"closure": "gdl-disks"})):
        f = write_scene(tmp_path / f"{tag}.yaml", {**BASE, "model": model, "analyses": analyses,
                                                   "output": {"formats": ["json", "csv"]}})
        assert cli.main(["run", str(f), "--out", str(tmp_path / tag), "--quiet"]) == 0
        doc = json.loads((tmp_path / tag / "results.json").read_text())
        spec, dom = (a["results"][0] for a in doc["analyses"])
        assert spec["crosscheck_ok"] and spec["missing"] == 0
        got[tag] = (np.array([complex(v["re"], v["im"]) for v in spec["eigenvalues"]]),
                    complex(dom["omega"]["re"], dom["omega"]["im"]),
                    (tmp_path / tag / "01_dominant.csv").read_text())
    (w, d, csv), (w0, d0, csv0) = got["typed"], got["disks"]
    assert w.size == w0.size >= 8
    assert np.max(np.abs(w - w0) / np.maximum(np.abs(w0), 1e-3 * abs(w0[0]))) < 1e-12
    assert abs(d - d0) / abs(d0) < 1e-12
    assert "typed-gdl" in csv and "gdl-disks (d=2)" in csv0
