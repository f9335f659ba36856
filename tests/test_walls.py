"""Johnson–Jackson walls beyond the linear operators: the time-stepper between
them (its Jacobian at the Couette state is the spectrum of ``solve`` about it,
its linear phase grows and decays at the eigenvalue, mass is conserved, the
idealized limit is the flux-wall time-stepper), the steady state itself
against what does not share its code (the balanced wall's exact uniform
shear with slip, the USF limit, spectral convergence, the integrated energy
balance), and the scene / CLI behaviour (``walls:`` in the model block, the
couette and walls_map analyses, refusals, bad input).

The operator-vs-Jacobian and three-path checks of the linear operators about
a Couette state are in tests/test_walls_operator.py and are not repeated here."""
import numpy as np
import pytest
import scipy.linalg as sla

import shearband_spectral as sb
from shearband_spectral.analysis.simulation import ChannelModel, simulate
from shearband_spectral.analysis.simulation.walls import WalledChannelModel

GROWS = ((0.5, 0.6, 20.0), sb.johnson_jackson(1.0, 0.95))       # leading k_x = 0 mode ω = +5.017e-4
DECAYS = ((0.3, 0.6, 20.0), sb.johnson_jackson(0.5, 0.9))       # ω = −3.357e-3


@pytest.fixture(scope="module")
def grows():
    return sb.couette_state(*GROWS[0], walls=GROWS[1], N=38)


@pytest.fixture(scope="module")
def decays():
    return sb.couette_state(*DECAYS[0], walls=DECAYS[1], N=38)


# ------------------------------------------------------------------ the time-stepper

def _first_order_check(J, ref):
    """|ω_ref − ω_J| ≤ κ_i ε ‖J‖₂ + 1e-12 |ω_ref| for each reference eigenvalue:
    the complex-step Jacobian is exact to round-off, so each of its eigenvalues
    is off by at most its first-order perturbation bound (κ_i = 1/|y_iᴴ x_i|,
    unit left and right eigenvectors); the reference (the checked
    ultraspherical solve) adds its own round-off (test_thermal_wall)."""
    w, vl, vr = sla.eig(J, left=True, right=True)
    kappa = 1.0 / np.abs(np.sum(vl.conj() * vr, axis=0))
    j = np.argmin(np.abs(ref[:, None] - w[None, :]), axis=1)
    bound = kappa[j] * np.finfo(float).eps * np.linalg.norm(J, 2) + 1e-12 * np.maximum(np.abs(ref), 1e-3)
    err = np.abs(ref - w[j])
    return err, bound, w


@pytest.mark.parametrize("state,walls", [
    ((0.5, 0.6, 20.0), sb.johnson_jackson(1.0, 0.95)),
    ((0.3, 0.8, 20.0), sb.johnson_jackson(np.inf, 0.9)),                     # no slip, dissipating walls
    ((0.3, 0.8, 20.0), sb.johnson_jackson(0.5, 0.9, variable_specularity=True, mu_w=0.3)),
    ((0.4, 0.6, 12.0), sb.wall_pair(sb.johnson_jackson(0.5, 0.95), sb.johnson_jackson(0.5, 0.7))),   # per wall
], ids=["jj", "no-slip-cold", "li-benyahia", "pair"])
def test_time_steppers_jacobian_is_the_spectrum_about_the_couette_state(state, walls):
    """The time-stepper solves the four wall values from the wall residuals
    (a Newton iteration inside every right-hand side); its complex-step
    Jacobian at the Couette state has the eigenvalues of ``solve`` about that
    state, each within its first-order round-off bound, plus the neutral
    mass mode (0).  At N = 64 both discretizations are converged (the
    profile, degree ≤ 62, is represented exactly)."""
    p = sb.couette_state(*state, walls=walls, N=62)
    cm = WalledChannelModel(p, 64)
    J = cm.linearised_operator()
    ref = sb.solve(p, 64).eigenvalues[:8]
    err, bound, w = _first_order_check(J, ref)
    assert np.all(err <= bound), (err, bound)
    assert np.min(np.abs(w)) < 1e-10                    # the mass mode: another steady state nearby
    assert cm.mass(np.zeros(cm.size)) == pytest.approx(state[0], abs=1e-13)


def test_walled_run_grows_at_the_eigenvalue_and_conserves_mass(grows):
    """From the Couette state plus ε × its leading eigenmode (ε = 1e-5) the
    density perturbation grows at Re ω of ``solve`` about the state (measured
    5.8e-6 relative here).  ε = 1e-5 keeps the nonlinear correction, ∝ ε,
    small also about strongly non-uniform states (2.3e-3, 2.3e-4, 2.1e-5
    at ε = 1e-3, 1e-4, 1e-5 for (0.6, 0.6, 30) with φ' = 1, e_w = 0.95);
    the base residual on the run's grid (~1e-11) forces a drift ~1e-8 of ε."""
    r = simulate(grows, 800.0, 20.0, 40, init={"index": 0, "amplitude": 1e-5}, quiet=True)
    omega = sb.solve(grows, 40).eigenvalues[0]
    g = r.checks["growth"]
    assert omega.real > 0 and r.status == "completed" and r.ok
    assert g["eigenvalue"]["re"] == pytest.approx(omega.real, rel=1e-12)
    assert abs(g["measured"] - omega.real) / omega.real < 1e-4, g
    assert r.mass_error < 1e-12                          # v = 0 at the walls: the continuity flux vanishes there
    assert r.summary()["parameters"]["walls"]["kind"] == "johnson-jackson"
    assert r.init["beta"] is None and r.init["base_residual"] < 1e-9


def test_walled_run_decays_at_the_eigenvalue(decays):
    r = simulate(decays, 600.0, 20.0, 40, init={"index": 0, "amplitude": 1e-5}, quiet=True)
    omega = sb.solve(decays, 40).eigenvalues[0]
    g = r.checks["growth"]
    assert omega.real < 0 and r.status == "completed"
    A = r.series["amplitude"]
    assert A[-1] < 0.2 * A[0] and np.all(np.diff(A) < 0)
    assert abs(g["measured"] - omega.real) / abs(omega.real) < 1e-4, g
    assert r.mass_error < 1e-12


def test_no_slip_adiabatic_jj_walls_are_the_flux_wall_time_stepper():
    """JJ walls with φ' = ∞ and e_w = 1 impose u = ±1/2 and zero heat flux:
    the Couette state is the USF and the walled right-hand side (wall values
    by Newton on the JJ residuals) equals the flux-wall time-stepper's (wall
    temperature from its own 2 × 2 solve) at an arbitrary state, to round-off,
    and so do their Jacobians."""
    state = sb.USF(0.5, 0.6, 20.0)
    p = sb.couette_state(0.5, 0.6, 20.0, walls=sb.johnson_jackson(np.inf, 1.0), N=30)
    a = WalledChannelModel(p, 32)
    b = ChannelModel(state, 32, thermal_wall="flux")
    X = 1e-3 * np.random.default_rng(1).standard_normal(a.size)
    ra, rb = a.rhs(X), b.rhs(X)
    assert np.max(np.abs(ra - rb)) <= 1e-9 * np.max(np.abs(rb))
    Ja, Jb = a.jacobian(X), b.jacobian(X)
    assert np.max(np.abs(Ja - Jb)) <= 1e-9 * np.max(np.abs(Jb))
    Fa, Fb = a.fields(X), b.fields(X)
    for k in Fa:
        assert np.max(np.abs(Fa[k] - Fb[k])) < 1e-13, k


def test_idealized_walls_keep_the_time_stepper_unchanged():
    """walls=sb.idealized(thermal) is thermal_wall=thermal, bit for bit."""
    kw = dict(init={"mode": 1, "amplitude": 1e-4}, quiet=True)
    a = simulate(sb.USF(0.5, 0.6, 20.0), 40.0, 20.0, 16, thermal_wall="neumann", **kw)
    b = simulate(sb.USF(0.5, 0.6, 20.0), 40.0, 20.0, 16, walls=sb.idealized("neumann"), **kw)
    assert np.array_equal(a.final["X"], b.final["X"]) and a.options == b.options


def test_walled_simulate_bad_input(grows):
    s = sb.USF(0.5, 0.6, 20.0)
    with pytest.raises(ValueError, match="walls must be"):
        simulate(s, 40.0, 20.0, 16, walls="johnson-jackson", quiet=True)
    with pytest.raises(ValueError, match="contradicts"):
        simulate(s, 40.0, 20.0, 16, walls=sb.idealized("neumann"), thermal_wall="neumann_x", quiet=True)
    with pytest.raises(ValueError, match="only the USF's modes have"):
        simulate(grows, 40.0, 20.0, 40, init={"mode": 1}, quiet=True)
    with pytest.raises(ValueError, match="differ from the base state's own walls"):
        simulate(grows, 40.0, 20.0, 40, walls=sb.johnson_jackson(0.5, 0.9), quiet=True)
    with pytest.raises(ValueError, match="specularity must lie in"):
        sb.johnson_jackson(1.5, 0.9)
    with pytest.raises(ValueError, match="e_w"):
        sb.johnson_jackson(0.5, 0.0)


NAN, INF = float("nan"), float("inf")
BAD_WALLS = [   # (johnson_jackson keywords, the parameter named, its value as shown, what is allowed)
    (dict(specularity=NAN, e_w=0.9), "specularity", "nan", "(0, 1]"),
    (dict(specularity=-INF, e_w=0.9), "specularity", "-inf", "or inf for no slip"),
    (dict(specularity=-0.5, e_w=0.9), "specularity", "-0.5", "(0, 1]"),
    (dict(specularity=0.0, e_w=0.9), "specularity", "0.0", "(0, 1]"),
    (dict(specularity=0.5, e_w=1.2), "e_w", "1.2", "(0, 1]"),
    (dict(specularity=0.5, e_w=0.0), "e_w", "0.0", "(0, 1]"),
    (dict(specularity=0.5, e_w=-0.3), "e_w", "-0.3", "(0, 1]"),
    (dict(specularity=0.5, e_w=NAN), "e_w", "nan", "(0, 1]"),
    (dict(specularity=0.5, e_w=INF), "e_w", "inf", "(0, 1]"),
    (dict(specularity=0.5, e_w=-INF), "e_w", "-inf", "(0, 1]"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity=True, mu_w=NAN), "mu_w", "nan", "(0, 1.45114]"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity=True, mu_w=INF), "mu_w", "inf", "(0, 1.45114]"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity=True, mu_w=-0.1), "mu_w", "-0.1", "(0, 1.45114]"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity=True, mu_w=2.0), "mu_w", "2.0", "turning negative"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity=True), "mu_w", "variable_specularity", "needs"),
    (dict(specularity=0.5, e_w=0.9, mu_w=0.3), "mu_w", "0.3", "only with variable_specularity=True"),
    (dict(specularity=0.5, e_w=0.9, variable_specularity="yes", mu_w=0.3), "variable_specularity", "'yes'",
     "True or False"),
]


@pytest.mark.parametrize("kw,name,value,allowed", BAD_WALLS, ids=[f"{b[1]}={b[2]}" for b in BAD_WALLS])
def test_every_wall_parameter_is_finite_and_in_range(kw, name, value, allowed):
    """NaN and −inf are not no slip (+inf is), a restitution outside (0, 1]
    and a friction coefficient outside the range where Li & Benyahia's fitted
    φ'_0(k) rises (k = 3.5 μ_w (1 + e_w) ≤ 9.65; it turns negative at 12.9,
    which MFIX refuses) are refused: a ValueError naming the parameter, its
    value and what is allowed."""
    with pytest.raises(ValueError) as info:
        sb.johnson_jackson(**kw)
    msg = str(info.value)
    for w in (name, value, allowed):
        assert w in msg, (w, msg)


def test_the_li_benyahia_range_is_where_the_fit_rises():
    """The refused friction coefficients start where φ'_0(k) stops rising
    (its derivative's root) and it turns negative later: the two numbers of
    the messages, from the polynomial itself."""
    from shearband_spectral.physics.walls import LB_COEFFICIENTS, LB_K_MAX, LB_K_ZERO
    p0 = np.polynomial.Polynomial(LB_COEFFICIENTS)
    h = 1e-4
    assert p0(LB_K_MAX - h) < p0(LB_K_MAX) > p0(LB_K_MAX + h) and p0(LB_K_MAX) > 0
    assert p0(LB_K_ZERO - h) > 0 > p0(LB_K_ZERO + h)
    mu = LB_K_MAX / 7.0
    assert sb.johnson_jackson(0.5, 1.0, variable_specularity=True, mu_w=mu).mu_w == mu
    with pytest.raises(ValueError, match="mu_w must lie"):
        sb.johnson_jackson(0.5, 1.0, variable_specularity=True, mu_w=mu * (1 + 1e-12))


SCENE_BAD_WALLS = [(w, n, v) for w, n, v, _ in BAD_WALLS if n != "variable_specularity"]


@pytest.mark.parametrize("kw,name,value", SCENE_BAD_WALLS, ids=[f"{b[1]}={b[2]}" for b in SCENE_BAD_WALLS])
def test_a_scene_refuses_the_same_wall_parameters_and_writes_nothing(tmp_path, kw, name, value):
    from shearband_spectral.scenes.runner import run_scene
    from shearband_spectral.scenes.schema import SceneError
    scene = {"name": "bad", "model": {"walls": {"kind": "johnson-jackson", **kw}}, "analyses": ["couette"]}
    with pytest.raises(SceneError) as info:
        run_scene(scene, tmp_path / "out")
    msg = str(info.value)
    assert "model.walls" in msg and name in msg and value in msg, msg
    assert not (tmp_path / "out").exists()


def test_cli_exits_2_on_a_nan_specularity_and_writes_nothing(tmp_path, capsys, monkeypatch):
    """YAML .nan and -.inf are floats: the CLI (``cli.main``, what the
    entry point calls) refuses them with exit 2, names both keys, and writes
    nothing."""
    from shearband_spectral import cli
    (tmp_path / "s.yaml").write_text("name: nanwall\nmodel:\n  walls: {kind: johnson-jackson, specularity: .nan, "
                                     "e_w: -.inf}\nanalyses: [couette]\n")
    monkeypatch.chdir(tmp_path)
    assert cli.main(["run", "s.yaml", "--out", "out", "--quiet"]) == cli.EXIT_USAGE == 2
    err = capsys.readouterr().err
    for w in ("model.walls.specularity", "nan", "model.walls.e_w", "-inf", "(0, 1]"):
        assert w in err, (w, err)
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------ the steady state

@pytest.mark.parametrize("phi,e,H,spec", [(0.3, 0.8, 20.0, 0.5), (0.1, 0.9, 50.0, 0.2), (0.5, 0.6, 16.0, 1.0)])
def test_balanced_wall_gives_exact_uniform_shear_with_slip(phi, e, H, spec):
    """At e_w = e_w*, 1 − e_w*² = 2 f2 f5/(d φ' B²), slip heating balances the
    wall dissipation on the uniform state, which is then exact with slip:
    γ = H B φ'/(2 f2 + H B φ'), T = γ² f2/f5, u_sl = ∓(1 − γ)/2 (docs/walls.md),
    a closed form from the f_i alone; the Newton state reproduces it to 1e-12
    (a uniform state is a polynomial of degree ≤ 1: no truncation)."""
    from shearband_spectral.analysis.wall_stability import balanced_restitution
    from shearband_spectral.physics.walls import collision_constant
    model = sb.closure("gdl-disks")
    e_w = balanced_restitution(phi, e, spec, model)
    assert 0 < e_w < 1
    f = model.coefficients(phi, e)
    B = collision_constant(2) * phi / model.phi_c * model.pair.chi(phi)
    gamma = H * B * spec / (2 * f.f2 + H * B * spec)
    p = sb.couette_state(phi, e, H, walls=sb.johnson_jackson(spec, e_w), N=32)
    y = np.linspace(-0.5, 0.5, 101)
    P = p.profiles
    assert np.max(np.abs(P["phi"](y) - phi)) < 1e-12
    assert np.max(np.abs(P["T"](y) / (gamma**2 * f.f2 / f.f5) - 1)) < 1e-12
    assert np.max(np.abs(P["u"](y) - gamma * y)) < 1e-12
    np.testing.assert_allclose(p.slip, [(1 - gamma) / 2, -(1 - gamma) / 2], rtol=1e-12)
    # the samples on the state's own grid (phi stays the mean: the solvers' phi0)
    assert p.y.size == p.N + 1 and p.y[0] == -0.5 and p.y[-1] == 0.5
    assert np.max(np.abs(p.density - phi)) < 1e-12 and abs(p.phi - phi) < 1e-14
    assert np.max(np.abs(p.u - gamma * p.y)) < 1e-12
    assert np.max(np.abs(p.T / (gamma**2 * f.f2 / f.f5) - 1)) < 1e-12
    # no net flux (heating = wall dissipation): the exact flux is 0, so the computed one is the gradient of the
    # state's own error, bounded by Markov's inequality |p'| <= (N-1)^2 max|p| on [-1, 1] (times 2 in y)
    T0 = gamma**2 * f.f2 / f.f5
    yy = np.linspace(-0.5, 0.5, 2001)
    dT, dphi = np.max(np.abs(P["T"](yy) - T0)), np.max(np.abs(P["phi"](yy) - phi))
    markov = 2 * (p.N - 1) ** 2 * (abs(f.f4) * np.sqrt(T0) * dT + abs(f.f4h) * T0**1.5 * dphi)
    assert np.max(np.abs(p.wall_flux)) <= 1.01 * markov + 1e-15 * f.f2 * T0**1.5


def test_the_state_tends_to_the_usf_linearly_in_one_minus_e_w():
    """No slip, e_w → 1 at (0.5, 0.6, 20): the wall dissipation, ∝ 1 − e_w²,
    is the only departure from the zero-flux wall, so the state is analytic in
    ε = 1 − e_w about the USF and d(ε) = max|φ − φ0| = c1 ε + c2 ε² + …
    (3.10e-2, 3.25e-3, 3.26e-4, 3.26e-5 at ε = 1e-2 … 1e-5).  Then r = d/ε has a
    limit, and its successive differences over decades shrink tenfold
    (c2 · 0.9 ε): their ratio is 0.1 (1 + O(ε)), asserted within a factor 2 —
    a slower approach (d ∝ √ε, or ε log ε) would give ratios ≥ 1."""
    eps = np.array([1e-2, 1e-3, 1e-4, 1e-5])
    y = np.linspace(-0.5, 0.5, 401)
    d = np.array([np.max(np.abs(sb.couette_state(0.5, 0.6, 20.0, walls=sb.johnson_jackson(np.inf, 1 - x), N=32)
                                .profiles["phi"](y) - 0.5)) for x in eps])
    r = d / eps
    steps = np.abs(np.diff(r))
    assert np.all((0.05 < steps[1:] / steps[:-1]) & (steps[1:] / steps[:-1] < 0.2)), (d, r)
    assert d[-1] < 4e-5 and steps[-1] < 1e-3 * r[-1]


@pytest.mark.parametrize("state", [(0.3, 0.8, 20.0), (0.5, 0.6, 40.0)])
def test_no_slip_adiabatic_jj_walls_give_the_usf(state):
    """φ' = ∞ (no slip) with e_w = 1 (no wall dissipation, no slip heating) is
    no slip with zero heat flux: the USF, u = y, φ = φ0, T = T0 = f2/f5, to 1e-12."""
    p = sb.couette_state(*state, walls=sb.johnson_jackson(np.inf, 1.0), N=32)
    s = sb.USF(*state)
    y = np.linspace(-0.5, 0.5, 101)
    P = p.profiles
    assert np.max(np.abs(P["phi"](y) - state[0])) < 1e-12
    assert np.max(np.abs(P["u"](y) - y)) < 1e-12
    assert np.max(np.abs(P["T"](y) / float(s.T0) - 1)) < 1e-12
    assert p.slip == (0.0, 0.0)


@pytest.mark.parametrize("state,walls", [
    ((0.3, 0.8, 20.0), sb.johnson_jackson(0.5, 0.9)),
    ((0.3, 0.8, 20.0), sb.johnson_jackson(0.1, 0.97)),              # hot dilute walls around a dense core
    ((0.5, 0.6, 20.0), sb.johnson_jackson(np.inf, 0.9)),            # cold dense walls, no slip
], ids=["jj", "source", "sink"])
def test_base_state_converges_spectrally_and_balances_its_energy(state, walls):
    """The Newton residual is round-off, the state at N and N + 16 agree
    (``drift``), and the energy equation integrated across the channel —
    the work of the wall tractions τ = the bulk dissipation ∫ f5 T^{3/2} dy
    plus the wall dissipation Σ (1/H) B (d/2)(1 − e_w²) T_w^{3/2} — holds to
    spectral accuracy, with τ = f2 √T u_y uniform across the channel.  On
    coarse grids the budget error decreases with the drift (source walls:
    6.6e-6, 6.0e-7, 6.7e-8 at N = 16, 20, 24, the drift 1.6e-5, 1.3e-6,
    1.5e-7); at N = 48 both are round-off."""
    from shearband_spectral.analysis.couette import energy_budget
    p = sb.couette_state(*state, walls=walls, N=48)
    assert p.residual <= 1e-12 and p.drift <= 1e-11
    b = energy_budget(p)
    assert b["relative_error"] < 1e-12 and b["shear_stress_spread"] < 1e-11, b
    assert b["wall_dissipation"] > 0 and b["bulk_dissipation"] > 0
    for n in (16, 24):          # the identity measures the discretization: never better than the state
        c = sb.couette_state(*state, walls=walls, N=n)
        assert energy_budget(c)["relative_error"] <= max(c.drift, 1e-13), (n, c.drift)


def test_couette_error_keeps_the_partial_continuation():
    """A state the continuation cannot reach: a CouetteError (a ValueError)
    naming the walls and the point, with the path so far."""
    with pytest.raises(sb.CouetteError, match=r"stopped at lambda = 0\.0") as info:
        sb.couette_state(0.65, 0.6, 20.0, walls=sb.johnson_jackson(1.0, 0.95), N=16)
    path = info.value.partial
    assert path.lam[0] == 0.0 and 0 < path.lam[-1] < 1 and len(path.states) == len(path.lam)


def test_a_state_the_homotopy_misses_is_reached_by_continuation_in_the_width():
    """Sink walls JJ(0.5, 0.7) at (0.5, 0.6, 20): the homotopy from the
    idealized walls passes through intermediate walls whose state reaches φ_f
    (λ ≈ 0.59), though the state at the given walls stays below it; the
    continuation in H from a narrower channel reaches it, and it is a steady
    state (round-off residual, spectral drift, the integrated energy balance).
    At H = 24 the state itself would reach φ_f near the walls (at H ≈ 23.6):
    refused with both paths' reasons."""
    from shearband_spectral.analysis.couette import energy_budget
    walls = sb.johnson_jackson(0.5, 0.7)
    p = sb.couette_state(0.5, 0.6, 20.0, walls=walls, N=48)
    assert p.widths and p.widths[-1] == 20.0 and p.widths[0] < 20.0
    y = np.linspace(-0.5, 0.5, 1001)
    assert p.profiles["phi"](y).max() < sb.closure("gdl-disks").phi_kink
    assert p.residual <= 1e-12 and p.drift <= 1e-11
    assert energy_budget(p)["relative_error"] < 1e-12
    with pytest.raises(sb.CouetteError, match=r"stopped at lambda.*continuation in the width from H = .* stopped "
                                              r"at H = 23\.[56].*phi_f"):
        sb.couette_state(0.5, 0.6, 24.0, walls=walls, N=48)


def test_critical_width_of_no_slip_adiabatic_walls_is_the_closed_form():
    """The root-find over H (a Couette state at each width) with JJ(∞, 1)
    reproduces the paper's H_c = π √(ξ2/ξ1) (eq. eqn:criteria) within the
    method's bound: Brent's tolerance, xtol·a + 4ε·H_c (a the bracket's lower
    end), plus the growth rate's accuracy at the root (its drift between N
    and N_check) over the slope dω/dH — the bracket's secant, doubled for the
    difference to the tangent at the root (measured: 5e-15 relative, the
    bound 1e-10)."""
    from shearband_spectral.analysis.critical import critical_width as closed
    from shearband_spectral.analysis.wall_stability import critical_width
    xtol = 1e-10
    r = critical_width(0.5, 0.6, sb.johnson_jackson(np.inf, 1.0), H_start=10.0, N=32, xtol=xtol)
    assert r["status"] == "found" and r["parity"] == "odd"
    (a, wa), (b, wb) = r["scan"][-2:]
    slope = abs(wb - wa) / (b - a)
    Hc = closed(0.5, 0.6)
    bound = (xtol * a + 4 * np.finfo(float).eps * Hc + 2 * r["omega_error"] / slope) / Hc
    assert abs(r["H_c"] / Hc - 1) <= bound, (abs(r["H_c"] / Hc - 1), bound, r)


# ------------------------------------------------------------------ scenes and the CLI

JJ_MODEL = {"closure": "gdl-disks", "walls": {"kind": "johnson-jackson", "specularity": 0.5, "e_w": 0.9, "N": 32}}


def test_walls_scene_runs_every_wall_analysis_and_writes_its_files(tmp_path):
    """With model.walls every task's state is the Couette state: couette
    (profiles, slip, wall fluxes, the energy balance), dominant (the least
    stable resolved mode: no β), spectrum at k_x = 0 and k_x > 0,
    eigenfunctions; each table and picture names the walls."""
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "jj", "model": JJ_MODEL, "parameters": {"phi": 0.5, "e": 0.6, "H": 16.0},
             "analyses": ["couette", "dominant", {"spectrum": {"N": 40}},
                          {"spectrum": {"N": 48, "parameters": {"phi": 0.5, "e": 0.6, "H": 16.0, "kx": 0.5}}},
                          {"eigenfunctions": {"N": 40, "modes": 1}}]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    couette, dom, spec, spec_kx, ef = (a["results"] for a in res.analyses)
    c = couette[0]
    assert c["slip"][1] < 0 < c["slip"][0] and c["energy_budget"]["relative_error"] < 1e-12
    assert c["base_state"]["resolved"] and c["walls"].startswith("Johnson-Jackson")
    p = sb.couette_state(0.5, 0.6, 16.0, walls=sb.johnson_jackson(0.5, 0.9), N=32)
    omega = sb.solve(p, 40).eigenvalues[0]          # the scene's solve, repeated
    assert spec[0]["N"] == 40 and spec[0]["eigenvalues"][0]["re"] == pytest.approx(omega.real, rel=1e-12)
    assert dom[0]["beta"] is None and "no L1" in dom[0]["note"] and dom[0]["N"] == 34      # the state's N + 2
    assert dom[0]["omega"]["re"] == pytest.approx(sb.solve(p, 34).eigenvalues[0].real, rel=1e-12)
    assert spec_kx[0]["kx"] == 0.5 and spec_kx[0]["crosscheck_ok"]
    assert ef[0]["modes"][0]["beta"] is None
    names = {f.split("/")[-1] for f in res.files}
    assert {"00_couette_0.csv", "00_couette_0.png", "02_spectrum.csv", "results.json"} <= names
    csv = (tmp_path / "out" / "00_couette_0.csv").read_text().splitlines()
    assert csv[0].startswith("y,phi,u,T") and "Johnson-Jackson walls" in csv[1]


def test_walls_map_over_widths_and_densities_has_the_neutral_line(tmp_path):
    """walls_map over (H, φ0): the leading k_x = 0 growth rate about each
    Couette state; it changes sign between the widths that bracket H_c."""
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "map", "model": JJ_MODEL, "parameters": {"phi": [0.5, 0.55], "e": 0.6, "H": [10.0, 16.0]},
             "analyses": ["walls_map"]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    rows = res.analyses[0]["results"]["rows"]
    g = {(r["phi"], r["H"]): r["growth_rate"] for r in rows}
    assert g[(0.5, 10.0)] < 0 < g[(0.5, 16.0)] and g[(0.55, 16.0)] > 0
    assert (tmp_path / "out" / "00_walls_map.png").exists() and (tmp_path / "out" / "00_walls_map.csv").exists()


@pytest.mark.parametrize("model,analyses,words", [
    (JJ_MODEL, ["onset"], ["analyses[0].onset", "needs the uniform shear flow", "Couette"]),
    (JJ_MODEL, ["growth_rate_map"], ["growth_rate_map", "needs the uniform shear flow"]),
    ({"walls": {"kind": "johnson-jackson", "specularity": 1.5, "e_w": 0.9}}, ["couette"],
     ["model.walls.specularity", "(0, 1]", "1.5"]),
    ({"walls": {"kind": "johnson-jackson", "specularity": 0.5, "e_w": 0.0}}, ["couette"], ["model.walls.e_w", "(0, 1]"]),
    ({"walls": {"kind": "johnson-jackson", "specularity": 0.5}}, ["couette"], ["model.walls", "e_w"]),
    ({}, ["walls_map"], ["walls_map", "needs Johnson-Jackson walls"]),
    ({"thermal_wall": "flux", "walls": {"kind": "johnson-jackson", "specularity": 0.5, "e_w": 0.9}}, ["couette"],
     ["thermal_wall", "idealized walls"]),
], ids=["onset", "map", "specularity", "e_w", "missing-e_w", "map-idealized", "thermal-wall"])
def test_walls_scene_refusals_name_the_key_and_write_nothing(tmp_path, model, analyses, words):
    from shearband_spectral.scenes.runner import run_scene
    from shearband_spectral.scenes.schema import SceneError
    with pytest.raises(SceneError) as info:
        run_scene({"name": "bad", "model": model, "analyses": analyses}, tmp_path / "out")
    for w in words:
        assert w in str(info.value), (w, str(info.value))
    assert not (tmp_path / "out").exists()


def test_cli_exits_2_without_a_steady_state_and_writes_nothing(tmp_path):
    """No steady Couette state for the walls: exit 2, the message names the
    walls and the point and says how far the continuation got; no files."""
    import yaml
    from cli_inprocess import shearband
    scene = {"name": "nostate", "parameters": {"phi": 0.65, "e": 0.6, "H": 20.0},
             "model": {"walls": {"kind": "johnson-jackson", "specularity": 1.0, "e_w": 0.95, "N": 16}},
             "analyses": ["couette"]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(scene))
    r = shearband(["run", "s.yaml", "--out", "out"], cwd=tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    for w in ("model.walls", "no steady Couette state", "phi=0.65", "lambda", "continuation kept"):
        assert w in r.stderr, (w, r.stderr)
    assert not (tmp_path / "out").exists()


def test_a_less_stable_mode_the_grid_does_not_resolve_is_never_dropped():
    """About the Couette state JJ(0.5, 0.9) at (0.54, 0.6, 40) the three
    least stable modes (ω ≈ 7.2e-4, 5.0e-4, 3.0e-4) drift by 4e-7 between
    N = 66 and its check grid: not resolved to 1e-8, yet plainly physical
    (a spurious mode drifts by O(1)).  Dropping them would make a stable
    travelling mode (−0.022 + 0.25i) the leading one while both
    discretizations agree on it.  The solve refines instead, and its leading
    mode is the one a twice finer grid finds; without recovery it is
    flagged, never reported as checked."""
    p = sb.couette_state(0.54, 0.6, 40.0, walls=sb.johnson_jackson(0.5, 0.9), N=64)
    assert p.drift <= 1e-8
    coarse = sb.solve(p, 66)
    fine = sb.solve(p, 132, k=6)          # shift-invert near the neutral line
    assert coarse.N > 66 and "not resolved at N=66" in coarse.notes[0]
    assert coarse.eigenvalues[0].real > 0
    assert abs(coarse.eigenvalues[0] - fine.eigenvalues[0]) <= 1e-8 * abs(fine.eigenvalues[0])
    with pytest.warns(sb.CrossCheckWarning):
        flagged = sb.solve(p, 66, recover=False)
    assert not flagged.crosscheck_ok and flagged.missing >= 1
