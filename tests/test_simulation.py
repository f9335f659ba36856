"""Nonlinear simulation of eq. 2deqs: the linear phase grows at the
eigenvalue, mass is conserved to round-off, a stable USF decays, the effect
switches act on the nonlinear equations consistently with eq. Loperator,
out-of-domain states stop cleanly, checkpoints resume exactly, and SIGINT /
SIGTERM stop a run leaving only whole files and a checkpoint that resumes to
the uninterrupted result.

None of these tests needs Dedalus (the integrator is scipy's BDF on a
Chebyshev collocation; ``analysis.simulation.stepping`` says why)."""
import json

import h5py
import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.analysis.simulation import (ChannelModel, SimulationResult, growth_fit,
                                                    linearised_operator, simulate)

N = 32          # resolves the slow β = 1 mode to ~1e-10 and keeps every run well under a second or two
UNSTABLE = (0.5, 0.6, 20.0)      # ω = 8.87e-4 (β = 1)
STABLE = (0.3, 0.6, 20.0)        # ω = −4.63e-3 (β = 1)


def leading_of_beta(state, beta=1, n=N):
    spec = sb.solve(state, n)
    return complex(spec.eigenvalues[np.nonzero(spec.beta == beta)[0][0]])


@pytest.fixture(scope="module")
def unstable_run():
    return simulate(sb.USF(*UNSTABLE), 800.0, 20.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True)


# ------------------------------------------------------------- linear phase

def test_growth_rate_equals_eigenvalue(unstable_run):
    r = unstable_run
    omega = leading_of_beta(sb.USF(*UNSTABLE))
    g = r.checks["growth"]
    assert r.status == "completed" and r.ok
    assert g["ok"] and g["samples"] == r.t.size            # the whole run is linear
    assert abs(g["measured"] - omega.real) / omega.real < 0.01
    assert abs(g["measured"] - omega.real) / omega.real < 1e-5      # what it actually achieves
    assert abs(g["measured_mode_amplitude"] - omega.real) / omega.real < 1e-5
    assert r.series["amplitude"][-1] > r.series["amplitude"][0] * np.exp(0.99 * omega.real * 800)


def test_a_sphere_state_grows_at_its_eigenvalue():
    """d = 3 (GD99 at (0.4, 0.6, 12), above its H_c = 8.59): the time-stepper's
    growth over e² equals the leading eigenvalue of the same sphere state
    from ``solve`` (another discretization) to 1e-5, as for disks, and mass
    holds to round-off."""
    state = sb.USF(0.4, 0.6, 12.0, model="gd99-spheres")
    omega = leading_of_beta(state)
    r = simulate(state, 1500.0, 100.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True, formats=())
    g = r.checks["growth"]
    assert omega.real > 0 and omega.real * 1500 > 2
    assert r.status == "completed" and g["ok"] and g["samples"] == r.t.size
    assert abs(g["measured"] - omega.real) / omega.real < 1e-5
    assert r.mass_error < 1e-10


def test_mass_conserved_in_the_linear_phase(unstable_run):
    assert unstable_run.checks["mass"]["ok"]
    assert unstable_run.mass_error < 1e-10


def test_mass_conserved_through_a_strongly_nonlinear_transient():
    """Large, rough start (noise, max|φ'| = 0.15): the density changes by O(1)
    of its perturbation and mass still holds to round-off."""
    r = simulate(sb.USF(*UNSTABLE), 400.0, 10.0, N, init={"kind": "noise", "amplitude": 0.15, "n_modes": 6},
                 seed=3, quiet=True)
    assert r.status == "completed"
    phi_range = r.series["phi_max"] - r.series["phi_min"]
    assert phi_range[0] > 0.2                               # nonlinear, not a small perturbation
    assert np.max(r.series["mass_error"]) < 1e-10
    assert r.checks["mass"]["ok"]


def test_stable_state_decays_at_its_eigenvalue():
    state = sb.USF(*STABLE)
    r = simulate(state, 800.0, 20.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True)
    omega = leading_of_beta(state)
    assert omega.real < 0
    A = r.series["amplitude"]
    assert A[-1] < 0.05 * A[0]
    assert np.all(np.diff(A) < 0)
    assert r.checks["growth"]["ok"] and r.checks["growth"]["relative_error"] < 0.01
    assert r.mass_error < 1e-10


# ------------------------------------------------------------- effect switches

def test_linearisation_is_the_linear_operator_for_every_effect_switch():
    """The Jacobian of the simulated equations at the USF has the eigenvalues
    of eq. Loperator with the same effect off (plus the neutral mean-density
    mode), for the default and for each switch in turn, and both walls."""
    for effects in [None, {"dufour": False}, {"bulk_viscosity": False}, {"dissipation_divergence": False},
                    {"viscous_heating": False}]:
        state = sb.USF(0.5, 0.6, 30.0, effects=effects)
        ref = sb.solve(state, N).eigenvalues[:6]
        for wall in ("flux", "neumann"):
            J = ChannelModel(state, N, thermal_wall=wall).linearised_operator()
            w = np.linalg.eigvals(J)
            # relative to max(|ω|, 1e-3): at H = 30 with dufour off β = 2 is nearly neutral (ω = 4e-6)
            d = np.min(np.abs(ref[:, None] - w[None, :]), axis=1) / np.maximum(np.abs(ref), 1e-3)
            assert np.max(d) < 1e-6, (effects, wall, d)
            assert np.sum(np.abs(w) < 1e-9) == 1              # the mean-density mode, nothing spurious
    np.testing.assert_allclose(linearised_operator(sb.USF(*UNSTABLE), N),
                               ChannelModel(sb.USF(*UNSTABLE), N).linearised_operator())


def test_dufour_off_differs_from_default_and_matches_its_own_eigenvalue(unstable_run):
    off = sb.USF(*UNSTABLE, effects={"dufour": False})
    omega_off = leading_of_beta(off)
    omega_on = leading_of_beta(sb.USF(*UNSTABLE))
    assert abs(omega_off.real - omega_on.real) > 0.1 * omega_on.real   # the switch matters
    r = simulate(off, 800.0, 20.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True)
    g = r.checks["growth"]
    assert g["ok"] and abs(g["measured"] - omega_off.real) / abs(omega_off.real) < 0.01
    assert abs(g["measured"] - omega_on.real) / omega_on.real > 0.1       # not the default's rate
    assert r.mass_error < 1e-10
    # and the trajectories differ
    assert not np.allclose(r.series["amplitude"], unstable_run.series["amplitude"], rtol=1e-3)


def test_viscous_heating_off_matches_its_own_eigenvalue():
    """viscous_heating=False freezes Φ at η0: the USF stays steady, the banding
    mode is gone (the state is stable) and u' no longer feeds the energy
    equation, so the least stable β = 1 mode is pure shear diffusion
    (φ' = v' = T' = 0, ω = −η0 π²/(φ0 H²)); the simulation keeps it pure and
    decays at that eigenvalue."""
    state = sb.USF(*UNSTABLE, effects={"viscous_heating": False})
    cm = ChannelModel(state, N)
    assert np.max(np.abs(cm.rhs(np.zeros(cm.size)))) < 1e-12
    omega = leading_of_beta(state)
    assert abs(omega.real + float(state.eta) * np.pi**2 / (0.5 * 20.0**2)) < 1e-8
    r = simulate(state, 300.0, 10.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True)
    g = r.checks["growth"]
    assert g["quantity"] == "perturbation_norm" and g["ok"]
    assert abs(g["measured"] - omega.real) / abs(omega.real) < 0.01
    assert np.max(r.series["amplitude"]) < 1e-12                 # no density is ever created
    # with viscous heating on, the same u' start heats the gas and makes density
    on = simulate(sb.USF(*UNSTABLE), 100.0, 10.0, N, init={"kind": "state", "y": r.y, "scale": 1.0,
                  **{k: r.snapshots[k][0] for k in ("phi", "u", "v", "T")}}, quiet=True)
    assert np.max(on.series["amplitude"]) > 1e-9


# ------------------------------------------------------------- domain, closure, input

def test_leaving_the_domain_stops_with_a_clear_message(tmp_path):
    # a start that is already outside (φ < 0 somewhere): nothing is integrated
    r = simulate(sb.USF(*UNSTABLE), 100.0, 10.0, N, init={"mode": 1, "amplitude": 0.7}, quiet=True,
                 out=tmp_path / "bad")
    assert r.status == "left_domain" and not r.ok
    assert "outside the model's domain" in r.message and "phi" in r.message
    assert not r.checks["domain"]["ok"]
    summary = json.loads((tmp_path / "bad" / "summary.json").read_text())
    assert summary["status"] == "left_domain"


def test_leaving_the_domain_mid_run_keeps_what_it_has(monkeypatch, tmp_path):
    """The stop-and-keep plumbing, with the domain narrowed artificially to
    φ < φ0 + 2e-4 (the real case, a band jamming at φ_c, takes ~6.9e4 time
    units at H = 40; docs/simulation.md)."""
    real = ChannelModel.domain_violation

    def narrow(self, X):
        phi = self.fields(X)["phi"]
        return f"max phi = {phi.max():.6g} beyond the test limit" if phi.max() > 0.5002 else real(self, X)

    monkeypatch.setattr(ChannelModel, "domain_violation", narrow)
    r = simulate(sb.USF(*UNSTABLE), 2000.0, 20.0, N, init={"mode": 1, "amplitude": 1e-4}, quiet=True,
                 out=tmp_path / "stop")
    assert r.status == "left_domain" and "beyond the test limit" in r.message
    assert 0 < r.final["t"] < 2000.0 and r.t[-1] <= r.final["t"]
    assert np.all(r.series["phi_max"] <= 0.5002) and r.final["phi"].max() <= 0.5002
    assert r.checks["growth"]["ok"]                                  # the linear phase before the stop is kept
    assert json.loads((tmp_path / "stop" / "summary.json").read_text())["status"] == "left_domain"


def test_smoothed_closure_equals_the_paper_away_from_phi_f():
    exact = sb.GDL()
    smooth = exact.smoothed(0.01)
    phi = np.array([0.05, 0.3, 0.5, 0.6, 0.679, 0.701, 0.75, 0.81])
    a, b = exact.coefficients(phi, 0.6), smooth.coefficients(phi, 0.6)
    for name in ("f1", "f2", "f3", "f4", "f4h", "f5", "f5u", "f1_phi", "f4h_phi"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    # inside the window: continuous f4h (the exact closure jumps by ~2 at φ_f)
    lo, hi = smooth.coefficients(0.69 - 1e-9, 0.6).f4h, smooth.coefficients(0.69 + 1e-9, 0.6).f4h
    assert abs(hi - lo) < 1e-6
    lo, hi = exact.coefficients(0.69 - 1e-9, 0.6).f4h, exact.coefficients(0.69 + 1e-9, 0.6).f4h
    assert abs(hi - lo) > 1.0


def test_bad_input_is_refused():
    s = sb.USF(*UNSTABLE)
    with pytest.raises(ValueError, match="even"):
        simulate(s, 100.0, 10.0, 33, quiet=True)
    with pytest.raises(ValueError, match="dt"):
        simulate(s, 100.0, 0.0, N, quiet=True)
    with pytest.raises(ValueError, match="unknown init"):
        simulate(s, 100.0, 10.0, N, init={"mode": 1, "amp": 1e-4}, quiet=True)
    with pytest.raises(ValueError, match="beta = 40"):
        simulate(s, 100.0, 10.0, N, init={"mode": 40}, quiet=True)
    with pytest.raises(ValueError, match="thermal_wall"):
        simulate(s, 100.0, 10.0, N, thermal_wall="dirichlet", quiet=True)


def test_growth_fit_window():
    t = np.linspace(0, 100, 101)
    A = 1e-4 * np.exp(0.01 * t)
    rate, t0, t1, n = growth_fit(t, A, window=(1e-3, 10.0))
    assert abs(rate - 0.01) < 1e-12 and n == 101
    A2 = np.minimum(A, 3e-4)                           # saturation: the fit stops when A leaves the window
    rate, t0, t1, n = growth_fit(t, np.where(t > 50, A2 + 1e-3, A), window=(1e-3, 10.0))
    assert abs(rate - 0.01) < 1e-9 and t1 <= 50


# ------------------------------------------------------------- outputs and resume

def test_outputs_checkpoint_and_resume_are_exact(tmp_path):
    state = sb.USF(*UNSTABLE)
    kw = dict(init={"mode": 1, "amplitude": 1e-4}, checkpoint_every=200.0, snapshot_every=100.0, quiet=True)
    # the files are checked on the full run only; the interrupted, resumed and repeated runs are compared in
    # memory, so they skip the three PNGs (0.5 s each; ``formats`` is not part of a checkpoint's fingerprint)
    no_png = ("json", "csv", "hdf5")
    full = simulate(state, 600.0, 20.0, N, out=tmp_path / "full", **kw)
    part = simulate(state, 400.0, 20.0, N, out=tmp_path / "part", formats=no_png, **kw)
    assert part.final["t"] == 400.0
    resumed = simulate(state, 600.0, 20.0, N, out=tmp_path / "part", formats=no_png, **kw)   # continues from 400
    assert resumed.steps > part.steps
    np.testing.assert_array_equal(resumed.t, full.t)
    for k in ("amplitude", "mass", "modes", "kinetic_energy"):
        np.testing.assert_array_equal(resumed.series[k], full.series[k])
    for k in ("phi", "u", "v", "T"):
        np.testing.assert_array_equal(resumed.final[k], full.final[k])
        np.testing.assert_array_equal(resumed.snapshots[k], full.snapshots[k])
    again = simulate(state, 600.0, 20.0, N, out=tmp_path / "full", formats=no_png, **kw)   # nothing left to do
    assert again.steps == full.steps
    np.testing.assert_array_equal(again.final["phi"], full.final["phi"])
    with pytest.raises(ValueError, match="other parameters"):
        simulate(state, 600.0, 10.0, N, out=tmp_path / "full", **kw)
    # the files
    out = tmp_path / "full"
    for name in ("summary.json", "timeseries.csv", "final_profiles.csv", "simulation.h5", "spacetime.png",
                 "profiles.png", "growth.png", "checkpoint.npz"):
        assert (out / name).is_file(), name
    assert not list(out.glob(".*.tmp"))
    with h5py.File(out / "simulation.h5") as h:
        np.testing.assert_array_equal(h["timeseries/amplitude"][()], full.series["amplitude"])
        assert h["snapshots/phi"].shape == (full.snapshot_t.size, N + 1)
        assert json.loads(h.attrs["summary"])["status"] == "completed"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["checks"]["growth"]["ok"] and summary["checks"]["mass"]["ok"]
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"t", "mass", "amplitude", "mode_1"} <= set(header)


def test_netcdf_output_and_continuation_from_a_result(tmp_path):
    from scipy.io import netcdf_file
    state = sb.USF(*UNSTABLE)
    first = simulate(state, 200.0, 20.0, N, init={"mode": 1, "amplitude": 1e-3}, quiet=True,
                     out=tmp_path / "a", formats=("json", "netcdf"))
    with netcdf_file(tmp_path / "a" / "simulation.nc", "r", mmap=False) as f:
        np.testing.assert_array_equal(f.variables["amplitude"][:], first.series["amplitude"])
    # continue the same trajectory on a finer grid from the final state
    nxt = simulate(state, 200.0, 20.0, N + 8, init=first, quiet=True)
    assert nxt.init["kind"] == "state" and "growth" not in nxt.checks
    assert abs(nxt.series["amplitude"][0] - first.series["amplitude"][-1]) < 1e-9
    assert nxt.series["amplitude"][-1] > nxt.series["amplitude"][0]


def test_result_summary_is_json(unstable_run):
    assert isinstance(unstable_run, SimulationResult)
    s = unstable_run.summary()
    from shearband_spectral.scenes.outputs import _jsonable
    json.dumps(_jsonable(s), allow_nan=False)
    assert s["status"] == "completed" and s["N"] == N


@pytest.mark.parametrize("name", ["simulate_past_onset", "simulate_stable"])
def test_shipped_configs_map_onto_simulate(name):
    """The scene option shape {t_end, dt, N, init: {mode, amplitude}} is
    simulate's signature; run each config briefly (t_end cut to 10 dt, N to 16)."""
    import pathlib
    import yaml
    scene = yaml.safe_load((pathlib.Path(__file__).parents[1] / "configs" / f"{name}.yaml").read_text())
    (entry,) = scene["analyses"]
    opts = dict(entry["simulate"])
    assert set(opts) == {"t_end", "dt", "N", "init"} and set(opts["init"]) == {"mode", "amplitude"}
    state = sb.USF(**scene["parameters"], model=sb.GDL(scene["model"]["variant"]))
    full_omega = leading_of_beta(state, opts["init"]["mode"], opts["N"])
    assert (full_omega.real > 0) == (name == "simulate_past_onset")
    opts.update(t_end=10 * opts["dt"], N=16)
    r = simulate(state, **opts, quiet=True)
    assert r.status == "completed" and r.mass_error < 1e-10


def test_no_dedalus_needed():
    """The simulation never imports Dedalus (it is optional)."""
    import subprocess
    import sys
    code = ("import sys, shearband_spectral as sb; from shearband_spectral.analysis.simulation import simulate; "
            "simulate(sb.USF(0.5, 0.6, 20.0), 40.0, 20.0, 16, quiet=True); print('dedalus' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# ------------------------------------------------------------- interrupts (SIGINT, SIGTERM)

# 10 checkpoint segments of ~0.1 s each at N = 16, so a signal sent when the first
# checkpoint appears lands mid-run; formats without PNG keep the reruns short
STOP_ARGS = dict(t_end=200.0, dt=2.0, N=16)
STOP_KW = dict(init={"mode": 1, "amplitude": 1e-3}, checkpoint_every=20.0, snapshot_every=40.0,
               formats=("json", "csv", "hdf5", "netcdf"))
DRIVER = ("import json, sys\n"
          "import shearband_spectral as sb\n"
          "from shearband_spectral.analysis.simulation import simulate\n"
          "a, kw = json.loads(sys.argv[2]), json.loads(sys.argv[3])\n"
          "simulate(sb.USF(0.5, 0.6, 20.0), a['t_end'], a['dt'], a['N'], out=sys.argv[1], quiet=True, **kw)\n"
          "print('finished')\n")


def run_stop(out, **extra):
    return simulate(sb.USF(*UNSTABLE), STOP_ARGS["t_end"], STOP_ARGS["dt"], STOP_ARGS["N"], out=out, quiet=True,
                    **STOP_KW, **extra)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    return run_stop(tmp_path_factory.mktemp("uninterrupted"))


def assert_same_run(r, ref):
    """Bit for bit: samples, every series, snapshots, final state, counts."""
    assert r.status == ref.status == "completed"
    np.testing.assert_array_equal(r.t, ref.t)
    assert set(r.series) == set(ref.series)
    for k in ref.series:
        np.testing.assert_array_equal(r.series[k], ref.series[k])
    np.testing.assert_array_equal(r.snapshot_t, ref.snapshot_t)
    for k in ("phi", "u", "v", "T"):
        np.testing.assert_array_equal(r.snapshots[k], ref.snapshots[k])
        np.testing.assert_array_equal(r.final[k], ref.final[k])
    np.testing.assert_array_equal(r.final["X"], ref.final["X"])
    assert r.final["t"] == ref.final["t"]
    assert (r.steps, r.nfev, r.restarts) == (ref.steps, ref.nfev, ref.restarts)


def assert_only_whole_files(out, expected):
    names = sorted(p.name for p in out.iterdir())
    assert not [n for n in names if n.startswith(".") or n.endswith(".tmp")], names    # no temporary file
    assert names == sorted(expected), names
    for n in names:                                                      # every file opens completely
        p = out / n
        if n.endswith(".npz"):
            with np.load(p) as z:
                [z[k] for k in z.files]
        elif n.endswith(".h5"):
            with h5py.File(p) as h:
                h["final/phi"][()]
        elif n.endswith(".json"):
            json.loads(p.read_text())


def checkpoint_meta(out):
    with np.load(out / "checkpoint.npz") as z:
        return json.loads(str(z["meta"]))


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_signal_stops_the_run_cleanly_and_the_rerun_resumes_exactly(signame, tmp_path, uninterrupted):
    """A real signal to a simulation in its own process, once its first
    checkpoint exists: the process stops before finishing, by that signal
    (simulate hands it on to Python's default handling: KeyboardInterrupt for
    SIGINT, termination for SIGTERM), after saying where to resume; it leaves
    only the complete checkpoint of a segment boundary, and rerunning the same
    call gives the uninterrupted run bit for bit."""
    import signal
    import subprocess
    import sys
    import time
    sig = getattr(signal, signame)
    out = tmp_path / "run"

    def default_signals():              # as from an interactive shell (a background job inherits SIGINT ignored)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)

    p = subprocess.Popen([sys.executable, "-c", DRIVER, str(out), json.dumps(STOP_ARGS), json.dumps(STOP_KW)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_signals)
    deadline = time.time() + 60
    while not (out / "checkpoint.npz").exists() and p.poll() is None and time.time() < deadline:
        time.sleep(0.005)
    assert p.poll() is None, p.communicate()
    p.send_signal(sig)
    sent = time.time()
    stdout, stderr = p.communicate(timeout=60)
    assert time.time() - sent < 10
    assert p.returncode == -sig, (p.returncode, stderr)       # ended by the signal itself
    assert "finished" not in stdout
    assert f"interrupted by {signame}" in stderr and "rerun with the same arguments to resume" in stderr
    if signame == "SIGINT":
        assert stderr.rstrip().endswith("KeyboardInterrupt")
    # stopped mid-run: a checkpoint at a segment boundary, no output file written yet
    assert_only_whole_files(out, ["checkpoint.npz"])
    meta = checkpoint_meta(out)
    assert meta["status"] == "running" and 0 < meta["t"] < STOP_ARGS["t_end"]
    assert meta["t"] % STOP_KW["checkpoint_every"] == 0
    resumed = run_stop(out)
    assert resumed.steps > meta["steps"]                     # it did continue from the checkpoint
    assert_same_run(resumed, uninterrupted)
    assert_only_whole_files(out, ["checkpoint.npz", "summary.json", "timeseries.csv", "final_profiles.csv",
                                  "simulation.h5", "simulation.nc"])
    with h5py.File(out / "simulation.h5") as h:
        np.testing.assert_array_equal(h["timeseries/amplitude"][()], uninterrupted.series["amplitude"])
        np.testing.assert_array_equal(h["final/phi"][()], uninterrupted.final["phi"])


class _CallerStop(Exception):
    """What the caller's own SIGTERM handler raises in the tests below."""


@pytest.fixture
def caller_sigterm_handler():
    import signal

    def handler(signum, frame):
        raise _CallerStop(signum)
    old = signal.signal(signal.SIGTERM, handler)
    yield
    signal.signal(signal.SIGTERM, old)


def test_a_signal_during_a_checkpoint_write_waits_for_the_file(tmp_path, monkeypatch, uninterrupted,
                                                               caller_sigterm_handler):
    """SIGTERM raised in the middle of writing the second checkpoint: the file
    is finished and moved into place first, then the run stops and the signal
    reaches the caller's handler; the rerun resumes from that checkpoint."""
    import signal
    from shearband_spectral.analysis.simulation import checkpoints
    real, calls = checkpoints._atomic_bytes, []

    def write(path, data):
        calls.append(path)
        if len(calls) == 2:
            signal.raise_signal(signal.SIGTERM)      # delivered now, inside the write
        return real(path, data)

    monkeypatch.setattr(checkpoints, "_atomic_bytes", write)
    out = tmp_path / "run"
    with pytest.raises(_CallerStop):
        run_stop(out)
    assert len(calls) == 2
    assert_only_whole_files(out, ["checkpoint.npz"])
    meta = checkpoint_meta(out)
    assert meta["t"] == 2 * STOP_KW["checkpoint_every"] and meta["status"] == "running"
    monkeypatch.setattr(checkpoints, "_atomic_bytes", real)
    assert_same_run(run_stop(out), uninterrupted)


def test_a_signal_during_an_output_write_waits_for_the_file(tmp_path, monkeypatch, uninterrupted,
                                                            caller_sigterm_handler):
    """SIGTERM while simulation.h5 is written after the last segment: the HDF5
    file is completed, nothing after it is started, and the rerun (nothing left
    to integrate) writes the rest with the same numbers."""
    import signal
    from shearband_spectral.analysis.simulation import outputs
    real = outputs._write_hdf5

    def write(result, path):
        signal.raise_signal(signal.SIGTERM)
        return real(result, path)

    monkeypatch.setattr(outputs, "_write_hdf5", write)
    out = tmp_path / "run"
    with pytest.raises(_CallerStop):
        run_stop(out)
    # the CSVs and the HDF5 file are whole; NetCDF and the summary were not begun
    assert_only_whole_files(out, ["checkpoint.npz", "timeseries.csv", "final_profiles.csv", "simulation.h5"])
    assert checkpoint_meta(out)["status"] == "completed"
    with h5py.File(out / "simulation.h5") as h:
        np.testing.assert_array_equal(h["timeseries/amplitude"][()], uninterrupted.series["amplitude"])
    monkeypatch.setattr(outputs, "_write_hdf5", real)
    again = run_stop(out)
    assert_same_run(again, uninterrupted)
    assert (out / "summary.json").is_file() and (out / "simulation.nc").is_file()


def test_handlers_are_restored_and_ignored_signals_stay_ignored():
    """simulate's handlers exist only while it runs, never replace an
    ignored signal, and are not installed outside the main thread (where
    Python delivers no signals)."""
    import signal
    import threading
    from shearband_spectral.analysis.simulation.interrupts import interruptible
    # a shell's background job starts with SIGINT ignored: begin from Python's own handler wherever it runs
    outer_int = signal.signal(signal.SIGINT, signal.default_int_handler)
    old_int, old_term = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    try:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        with interruptible():
            assert signal.getsignal(signal.SIGTERM) is signal.SIG_IGN
            assert signal.getsignal(signal.SIGINT) is not old_int
        assert signal.getsignal(signal.SIGINT) is old_int and signal.getsignal(signal.SIGTERM) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGTERM, old_term)
    seen = []

    def in_thread():
        seen.append(simulate(sb.USF(*UNSTABLE), 40.0, 20.0, 16, quiet=True).status)
    t = threading.Thread(target=in_thread)
    t.start()
    t.join()
    assert seen == ["completed"]
    assert signal.getsignal(signal.SIGINT) is old_int and signal.getsignal(signal.SIGTERM) is old_term
    signal.signal(signal.SIGINT, outer_int)
