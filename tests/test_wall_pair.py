"""A different wall model at each wall (``sb.wall_pair``): the channel has no
y → −y symmetry, so these tests check the wall assignment against the one
identity left, the reflection (x, y, u, v) → (−x, −y, −u, −v) that swaps the
walls, and against the limits and balances that hold wall by wall."""
import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.analysis.couette import energy_budget
from shearband_spectral.analysis.simulation import simulate
from shearband_spectral.solvers.solve import rate_scale

SOURCE, SINK = sb.johnson_jackson(0.5, 0.95), sb.johnson_jackson(0.5, 0.7)
STATE = (0.4, 0.6, 12.0)          # source + sink: φ from 0.24 at the source wall to 0.63 at the sink wall


@pytest.fixture(scope="module")
def both():
    """The state with the source wall below and the sink wall above, and its mirror image."""
    return {"ab": sb.couette_state(*STATE, walls=sb.wall_pair(SOURCE, SINK), N=40),
            "ba": sb.couette_state(*STATE, walls=sb.wall_pair(SINK, SOURCE), N=40)}


def _mirror(coefficients, odd: bool):
    """Chebyshev coefficients of f(−y) (even field) or −f(−y) (u): T_k(−x) = (−1)^k T_k(x)."""
    c = np.asarray(coefficients, float)
    sign = (-1.0) ** np.arange(c.size)
    return -sign * c if odd else sign * c


def test_swapping_the_walls_is_the_reflection_of_the_state(both):
    """Two independent Newton solves: the walls swapped give the state
    reflected (φ(−y), −u(−y), T(−y)), to round-off, with the slips and the
    wall heat fluxes exchanged.  A sign or a wall mixed up anywhere in the
    per-wall conditions (normal, wall speed, slip) breaks this."""
    ab, ba = both["ab"], both["ba"]
    for f in ("phi", "u", "T"):
        a = _mirror(ab.profiles[f].coefficients, odd=f == "u")
        b = np.asarray(ba.profiles[f].coefficients, float)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), f
    assert ab.slip[0] == pytest.approx(-ba.slip[1], abs=1e-13) and ab.slip[1] == pytest.approx(-ba.slip[0], abs=1e-13)
    assert ab.wall_flux[0] == pytest.approx(ba.wall_flux[1], rel=1e-11)
    # the source wall heats the grains, the sink wall cools them; the state is far from symmetric
    assert ab.wall_flux[0] > 0 > ab.wall_flux[1]
    assert ab.density[-1] - ab.density[0] > 0.3         # dense at the sink wall (nodes run from y = +1/2)


def test_the_asymmetric_state_converges_and_balances_its_energy_wall_by_wall(both):
    """Newton's residual is round-off, the state at N and N + 16 agree, and the
    integrated energy balance — the tractions' work = the bulk dissipation +
    each wall's dissipation with its own e_w — holds to round-off (with the
    same e_w at both walls the balance would be off by the difference of the
    two walls' terms, 8e-3 of the work here)."""
    p = both["ab"]
    assert p.residual <= 1e-12 and p.drift <= 1e-11
    b = energy_budget(p)
    assert b["relative_error"] < 1e-12 and b["shear_stress_spread"] < 1e-11, b
    coarse = sb.couette_state(*STATE, walls=sb.wall_pair(SOURCE, SINK), N=16)
    assert coarse.drift > 1e3 * p.drift           # spectral convergence: the drift falls by orders from N = 16


def test_the_mirror_states_have_the_same_spectrum_and_conjugate_waves(both):
    """The reflection maps modes of one state onto modes of the other: at
    k_x = 0 the spectra are equal, at k_x ≠ 0 complex conjugate (a mode at
    k_x maps to one at −k_x with the same ω, and the real equations give
    ω(−k_x) = conj ω(k_x)); each to 1e-10 of the rate scale, the two solves'
    round-off being ~1e-13."""
    scale = rate_scale(both["ab"])
    for kx in (0.0, 0.7):
        a = sb.solve(both["ab"], 40, kx=kx).eigenvalues[:6]
        b = sb.solve(both["ba"], 40, kx=kx).eigenvalues
        d = np.min(np.abs(np.conj(a)[:, None] - b[None, :]), axis=1) / scale
        assert np.max(d) < 1e-10, (kx, d)


def test_an_idealized_wall_facing_the_no_slip_adiabatic_limit_gives_the_usf():
    """Zero heat flux on one wall and JJ(∞, 1) — its limit — on the other:
    the USF exactly (to 1e-12), with no slip at either wall."""
    p = sb.couette_state(0.5, 0.6, 20.0, walls=sb.wall_pair(sb.idealized("flux"), sb.johnson_jackson(np.inf, 1.0)),
                         N=24)
    usf = sb.USF(0.5, 0.6, 20.0)
    assert np.max(np.abs(p.density - 0.5)) < 1e-12 and np.max(np.abs(p.T - usf.T0)) < 1e-12 * usf.T0
    assert np.max(np.abs(p.u - p.y)) < 1e-12 and max(map(abs, p.slip)) < 1e-12


def test_an_idealized_wall_in_a_pair_keeps_no_slip_and_zero_flux():
    p = sb.couette_state(*STATE, walls=sb.wall_pair(sb.idealized("flux"), SINK), N=40)
    assert abs(p.slip[0]) < 1e-13 and abs(p.wall_flux[0]) < 1e-12
    assert p.slip[1] < 0 and p.wall_flux[1] < 0
    assert energy_budget(p)["relative_error"] < 1e-12


def test_the_time_stepper_takes_each_wall_and_decays_at_the_eigenvalue():
    """The time-stepper solves each wall's own residuals: from the asymmetric
    state plus ε × its leading mode the perturbation decays at Re ω of
    ``solve`` (to 1e-4), mass conserved."""
    p = sb.couette_state(0.3, 0.6, 12.0, walls=sb.wall_pair(sb.johnson_jackson(0.5, 0.9), SINK), N=36)
    omega = sb.solve(p, 36).eigenvalues[0]
    r = simulate(p, 300.0, 20.0, 36, init={"index": 0, "amplitude": 1e-5}, quiet=True)
    g = r.checks["growth"]
    assert omega.real < 0 and r.status == "completed"
    assert abs(g["measured"] - omega.real) / abs(omega.real) < 1e-4, g
    assert r.mass_error < 1e-12
    assert r.summary()["parameters"]["walls"]["kind"] == "pair"
    # the same run from the USF and the pair: the time-stepper builds the Couette state itself
    q = simulate(sb.USF(0.3, 0.6, 12.0), 20.0, 10.0, 36, walls=p.walls, init={"index": 0, "amplitude": 1e-5},
                 quiet=True)
    assert q.status == "completed" and q.summary()["parameters"]["walls"]["kind"] == "pair"


def test_bad_pairs_name_what_is_wrong():
    with pytest.raises(ValueError, match=r"two idealized walls .* one wall model for both"):
        sb.wall_pair(sb.idealized("neumann"), sb.idealized("flux"))
    with pytest.raises(ValueError, match=r"bottom must be a wall model .*'sink'"):
        sb.wall_pair("sink", SINK)
    with pytest.raises(ValueError, match=r"top must be a wall model"):
        sb.wall_pair(SINK, 0.5)
    assert sb.wall_pair(SINK, sb.johnson_jackson(0.5, 0.7)) is SINK          # one model twice is that model
    assert repr(sb.wall_pair(SOURCE, SINK)).startswith("wall_pair(bottom=johnson_jackson(")


# ------------------------------------------------------------------ scenes and the CLI

PAIR_MODEL = {"walls": {"bottom": {"kind": "idealized"}, "top": {"specularity": 0.5, "e_w": 0.7}, "N": 32}}


def test_a_scene_with_a_model_per_wall(tmp_path):
    """couette, dominant and a walls map over (H, φ0) between an idealized
    wall and a sink wall; every table names both walls."""
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "pair", "model": PAIR_MODEL, "parameters": {"phi": 0.4, "e": 0.6, "H": 12.0},
             "analyses": ["couette", "dominant",
                          {"walls_map": {"parameters": {"phi": [0.4, 0.45], "e": 0.6, "H": [10.0, 12.0]}}}]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    couette, dom, wmap = (a["results"] for a in res.analyses)
    c = couette[0]
    assert abs(c["slip"][0]) < 1e-13 and c["slip"][1] < 0 and c["walls"].startswith("bottom (y = -1/2): no slip")
    p = sb.couette_state(0.4, 0.6, 12.0, walls=sb.wall_pair(sb.idealized("flux"), SINK), N=32)
    assert dom[0]["omega"]["re"] == pytest.approx(sb.solve(p, 34).eigenvalues[0].real, rel=1e-12)
    assert len(wmap["rows"]) == 4 and all(r["ok"] for r in wmap["rows"])
    at = {(r["phi"], r["H"]): r["growth_rate"] for r in wmap["rows"]}
    assert at[(0.4, 12.0)] == pytest.approx(dom[0]["omega"]["re"], rel=1e-9)     # the same state
    assert all(r["specularity"] is None for r in wmap["rows"])
    csv = (tmp_path / "out" / "00_couette_0.csv").read_text()
    assert "top (y = +1/2): Johnson-Jackson" in csv


@pytest.mark.parametrize("walls,analyses,words", [
    ({"bottom": {"kind": "idealized"}}, ["couette"], ["model.walls", "bottom", "top"]),
    ({"bottom": {"kind": "idealized"}, "top": {"specularity": 0.5, "e_w": 0.7}, "e_w": 0.9}, ["couette"],
     ["model.walls", "['e_w']", "inside each"]),
    ({"bottom": {"kind": "idealized"}, "top": {"kind": "idealized"}}, ["couette"], ["two idealized walls"]),
    ({"bottom": {"kind": "idealized"}, "top": {"specularity": 1.5, "e_w": 0.7}}, ["couette"],
     ["model.walls.top.specularity", "(0, 1]"]),
    (PAIR_MODEL["walls"], [{"walls_map": {"plane": "specularity-e_w", "specularity": [0.5], "e_w": [0.9]}}],
     ["analyses[0]", "specularity-e_w", "a model per wall"]),
], ids=["no-top", "one-model-key", "two-idealized", "top-specularity", "parameter-plane"])
def test_scene_refusals_for_pairs_name_the_key_and_write_nothing(tmp_path, walls, analyses, words):
    from shearband_spectral.scenes.runner import run_scene
    from shearband_spectral.scenes.schema import SceneError
    with pytest.raises(SceneError) as info:
        run_scene({"name": "bad", "model": {"walls": walls}, "parameters": {"phi": 0.4, "e": 0.6, "H": 12.0},
                   "analyses": analyses}, tmp_path / "out")
    for w in words:
        assert w in str(info.value), (w, str(info.value))
    assert not (tmp_path / "out").exists()


def test_cli_runs_a_pair_and_exits_2_on_a_bad_one(tmp_path):
    import yaml
    from cli_inprocess import shearband
    good = {"name": "pair", "model": PAIR_MODEL, "parameters": {"phi": 0.4, "e": 0.6, "H": 12.0},
            "analyses": ["couette"]}
    (tmp_path / "good.yaml").write_text(yaml.safe_dump(good))
    r = shearband(["run", "good.yaml", "--out", "out"], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "a model per wall (bottom: idealized (zero heat flux), top: Johnson-Jackson" in r.stdout
    assert "(bottom) /" in r.stdout               # both slips and both fluxes reported
    bad = dict(good, model={"walls": {"bottom": {"kind": "idealized"}, "top": {"kind": "idealized"}}})
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
    r = shearband(["run", "bad.yaml", "--out", "badout"], cwd=tmp_path)
    assert r.returncode == 2 and "two idealized walls" in r.stderr, (r.stdout, r.stderr)
    assert not (tmp_path / "badout").exists()


def test_a_scene_solves_oblique_perturbations_about_a_sphere_couette_state(tmp_path):
    """k_z ≠ 0 between Johnson–Jackson walls (spheres): the scene's spectrum
    is the Python solve about the same Couette state, cross-checked."""
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "kz", "model": {"closure": "gd99-spheres", "walls": {"specularity": 0.5, "e_w": 0.9, "N": 32}},
             "parameters": {"phi": 0.25, "e": 0.6, "H": 10.0},
             "analyses": [{"spectrum": {"N": 40, "parameters": {"phi": 0.25, "e": 0.6, "H": 10.0, "kx": 0.6,
                                                                 "kz": 0.8}}}]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    r = res.analyses[0]["results"][0]
    p = sb.couette_state(0.25, 0.6, 10.0, walls=sb.johnson_jackson(0.5, 0.9), model=sb.closure("gd99-spheres"), N=32)
    lead = sb.solve(p, 40, kx=0.6, kz=0.8).eigenvalues[0]
    assert r["kz"] == 0.8 and r["crosscheck_ok"]
    assert complex(r["eigenvalues"][0]["re"], r["eigenvalues"][0]["im"]) == pytest.approx(lead, rel=1e-12)
