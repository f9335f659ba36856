"""Shear bands as steady states: Newton, continuation, stability, Landau theory.

Every check is against something independent of the code under test: the
complex-step derivative of the residual (the Jacobian), the steady balance
laws in integrated form (the solution), the closed-form critical width of
eq. eqn:criteria (the branch point), the eigenvalue solvers (the growth
derivative, the stability), the weakly nonlinear theory against the
continuation and vice versa, the time-stepper with its own hand-written
discretization (the saturated states), and the exact half-channel symmetry
(the β = 2 branches).
"""
import json

import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.analysis.bands import (NewtonError, band_branch, band_stability, landau_coefficient,
                                               split_band, steady_band, tricritical_point)
from shearband_spectral.analysis.bands.discrete import BandProblem
from shearband_spectral.analysis.bands.multidomain import SplitProblem, crossings
from shearband_spectral.analysis.simulation import simulate

E = 0.6
H_STEP = 1e-30


def complex_step_jacobian(problem, z):
    J = np.empty((problem.size, problem.size))
    for j in range(problem.size):
        zc = z.astype(complex)
        zc[j] += 1j * H_STEP
        J[:, j] = np.imag(problem.residual(zc)) / H_STEP
    return J


@pytest.fixture(scope="module")
def band14():
    """The supercritical band at φ0 = 0.5, H = 14 (below φ_f), N = 48."""
    return steady_band(sb.USF(0.5, E, 14.0), N=48, amplitude=0.1)


@pytest.fixture(scope="module")
def branch_super():
    """β = 1 branch in H at φ0 = 0.5 up to H = 14 (it ends exactly there)."""
    return band_branch(0.5, E, (12.0, 14.0), N=40)


@pytest.fixture(scope="module")
def branch_sub():
    """β = 1 branch in φ0 at H = 20: subcritical, through its fold, up to φ0 = 0.44."""
    return band_branch((0.42, 0.44), E, 20.0, N=40)


@pytest.fixture(scope="module")
def branch_to_20():
    """β = 1 branch in H at φ0 = 0.5 through φ_f (split from there) up to H = 20."""
    return band_branch(0.5, E, (12.0, 20.0), N=24, ds_max=0.3)


def test_jacobian_is_the_complex_step_derivative_of_the_residual(band14):
    P = BandProblem(0.5, E, 14.0, 24, sb.GDL(), sb.Effects())
    z = P.from_values(band14.y, band14.fields())
    J = P.jacobian(z)
    assert np.max(np.abs(J - complex_step_jacobian(P, z))) < 1e-11 * np.max(np.abs(J))


def test_split_jacobian_is_the_complex_step_derivative(branch_to_20):
    band = branch_to_20.state(len(branch_to_20) - 1)
    P = SplitProblem(band.phi0, E, band.H, 16, band.model, band.effects, band.problem.branches)
    z = P.from_function(band.fields, band.interfaces)
    J = P.jacobian(z)
    assert np.max(np.abs(J - complex_step_jacobian(P, z))) < 1e-11 * np.max(np.abs(J))


def test_steady_state_meets_the_steady_equations_and_converges_spectrally(band14):
    c = band14.checks
    assert c["pressure_uniformity"] < 1e-10 and c["normal_stress_balance"] < 1e-10
    assert c["shear_stress_uniformity"] < 1e-10 and c["shear_stress_balance"] < 1e-10
    assert c["energy_balance"] < 1e-10
    assert c["mass_error"] < 1e-12
    assert c["max_v"] < 1e-12 and c["wall_heat_flux"] < 1e-9     # ∂T/∂y = 0 walls are zero-flux walls here
    y = np.linspace(-0.5, 0.5, 801)
    ref = steady_band(sb.USF(0.5, E, 14.0), N=64, guess=band14).fields(y)
    err = []
    for N in (12, 16, 20, 24, 32):
        F = steady_band(sb.USF(0.5, E, 14.0), N=N, guess=band14).fields(y)
        err.append(max(np.max(np.abs(F[k] - ref[k])) for k in ("phi", "u", "T")))
    err = np.array(err)
    assert np.all(np.diff(np.log(err)) < 0) and err[-1] < 1e-8
    assert err[-1] / err[0] < 1e-4            # geometric: from N = 12 to 32 four orders and more


def test_branch_leaves_the_usf_at_the_closed_form_critical_width(branch_super, branch_sub):
    for br, expected in ((branch_super, sb.critical_width(0.5, E)), (branch_sub, None)):
        bp = br.branch_point
        assert bp["difference"] < 1e-8
        if expected is not None:
            assert abs(bp["closed_form"] - expected) < 1e-12 * expected
        assert br.points[0]["structure"]["amplitude"] == 0.0
        assert abs(br.values[0] - bp["discrete"]) == 0.0
    assert abs(sb.critical_width(branch_sub.branch_point["closed_form"], E) - 20.0) < 1e-9


def test_landau_amplitude_and_growth_derivative(band14):
    L = landau_coefficient(0.5, E)
    assert L.kind == "supercritical" and L.coefficient < 0
    H = L.H_c * (1 + 1e-3)
    sigma = sb.reduced_eigenvalues(sb.USF(0.5, E, H), 1)[0].real
    band = steady_band(sb.USF(0.5, E, H), N=32, amplitude=np.sqrt(-2 * sigma / L.coefficient))
    assert abs(band.amplitude ** 2 / (-sigma / L.coefficient) - 1) < 0.01
    h = 1e-4 * L.H_c
    for method in ("analytic", "ultraspherical"):
        w = [sb.dominant(sb.USF(0.5, E, L.H_c + s * h), method=method, N=48)[0].real for s in (1, -1)]
        assert abs((w[0] - w[1]) / (2 * h) / L.growth_derivative - 1) < 1e-6
    assert L.checks["radius_check"] < 1e-7 and L.checks["mean_density_forcing"] < 1e-14


def test_landau_sign_agrees_with_the_branch_direction():
    tc = tricritical_point(E)
    assert tc.below == "subcritical" and tc.above == "supercritical"
    assert 0.435 < tc.phi < 0.5               # docs/simulation.md: subcritical at (0.435, 20), supercritical at 0.5
    for phi in (tc.phi - 0.02, tc.phi + 0.02):
        L = landau_coefficient(phi, E)
        br = band_branch(phi, E, (L.H_c * 0.97, L.H_c * 1.03), N=32, max_points=4)
        first = br.values[1] - br.values[0]
        assert np.sign(first) == (1 if L.kind == "supercritical" else -1)
        assert br.stable[1] == (L.kind == "supercritical")         # a subcritical branch leaves unstable


SPHERES = sb.closure("gd99-spheres")


def test_landau_coefficient_of_a_sphere_closure():
    """d = 3 (GD99, φ0 = 0.4, e = 0.6): the Landau point is the sphere
    closure's closed-form H_c; dσ/dH equals the central difference of L1's
    leading eigenvalue (h = 1e-4 H_c: O(h²) ≈ 1e-8 relative); the steady band
    just above H_c has the amplitude √(−σ/ℓ) to 1 % (the O(H − H_c) correction
    of weakly nonlinear theory)."""
    L = landau_coefficient(0.4, E, SPHERES)
    assert L.H_c == sb.critical_width(0.4, E, model=SPHERES)
    assert L.kind == "supercritical" and L.coefficient < 0
    h = 1e-4 * L.H_c
    w = [sb.reduced_eigenvalues(sb.USF(0.4, E, L.H_c + s * h, SPHERES), 1)[0].real for s in (1, -1)]
    assert abs((w[0] - w[1]) / (2 * h) / L.growth_derivative - 1) < 1e-6
    assert L.checks["radius_check"] < 1e-7 and L.checks["mean_density_forcing"] < 1e-14
    H = L.H_c * (1 + 1e-3)
    sigma = sb.reduced_eigenvalues(sb.USF(0.4, E, H, SPHERES), 1)[0].real
    band = steady_band(sb.USF(0.4, E, H, SPHERES), N=32, amplitude=np.sqrt(-2 * sigma / L.coefficient))
    assert band.model == SPHERES
    assert abs(band.amplitude ** 2 / (-sigma / L.coefficient) - 1) < 0.01


def test_sphere_band_branch_leaves_the_usf_at_its_closed_form_critical_width():
    """d = 3: the branch of steady bands of a sphere closure starts on the USF
    (amplitude 0) at the closure's closed-form H_c (eq. eqn:criteria), its
    discrete branch point within 1e-8, and leaves toward H > H_c, stable, as
    the negative Landau coefficient of the previous test says."""
    Hc = sb.critical_width(0.4, E, model=SPHERES)
    br = band_branch(0.4, E, (0.98 * Hc, 1.02 * Hc), model=SPHERES, N=32, max_points=3)
    bp = br.branch_point
    assert abs(bp["closed_form"] - Hc) < 1e-12 * Hc and bp["difference"] < 1e-8
    assert br.points[0]["structure"]["amplitude"] == 0.0
    assert br.values[1] > br.values[0] and br.stable[1] is True


def test_stable_branch_agrees_with_the_time_stepper(branch_super, branch_sub):
    cases = [(branch_super, sb.USF(0.5, E, 14.0), 1.2e4, 50.0), (branch_sub, sb.USF(0.44, E, 20.0), 3e4, 100.0)]
    assert branch_sub.folds and branch_sub.folds[0]["value"] < 0.434       # the branch came through its fold
    for br, state, t_end, dt in cases:
        end = br.state(len(br) - 1)
        assert br.status == "completed" and abs(br.values[-1] - (14.0 if br.parameter == "H" else 0.44)) < 1e-12
        assert br.stable[-1] is True
        r = simulate(state, t_end, dt, 32, init={"mode": 1, "amplitude": 0.1}, quiet=True, formats=())
        assert r.status == "completed"
        if r.band["y_densest"] > 0:          # the start's sign put the band at the upper wall: the mirror image
            end = end.mirrored()
        F = end.fields(r.y)
        assert max(np.max(np.abs(F[k] - r.final[k])) for k in ("phi", "u", "v", "T")) < 1e-6


def test_split_band_converges_spectrally_across_phi_f(branch_to_20):
    last = branch_to_20.state(len(branch_to_20) - 1)
    assert last.split and last.structure["phi_max"] > 0.79 and len(last.interfaces) == 1
    assert branch_to_20.values[-1] == 20.0
    y = np.linspace(-0.5, 0.5, 1201)
    ref = split_band(sb.USF(0.5, E, 20.0), N=48, guess=last)
    err = []
    for N in (12, 16, 24, 32):
        F = split_band(sb.USF(0.5, E, 20.0), N=N, guess=last).fields(y)
        err.append(max(np.max(np.abs(F[k] - ref.fields(y)[k])) for k in ("phi", "u", "T")))
    assert err[-1] < 1e-9 and err[-1] / err[0] < 1e-5
    c = ref.checks
    assert c["pressure_uniformity"] < 1e-10 and c["energy_balance"] < 1e-10 and c["mass_error"] < 1e-12
    # one global polynomial of the kinked density converges only algebraically
    from shearband_spectral.discretization.chebyshev import chebyshev_nodes
    from shearband_spectral.discretization.profile import values_to_coefficients
    from numpy.polynomial import chebyshev as C
    gerr = []
    for n in (32, 64, 128):
        a = values_to_coefficients(ref.fields(chebyshev_nodes(n))["phi"])
        gerr.append(np.max(np.abs(C.chebval(2 * y, a) - ref.fields(y)["phi"])))
    assert gerr[2] > 1e-6 and gerr[1] / gerr[2] < 16
    assert abs(crossings(lambda yy: ref.fields(yy)["phi"], 0.69)[0][0] - ref.interfaces[0]) < 1e-10
    with pytest.raises(NewtonError, match="split_band"):          # one domain cannot hold the kink
        steady_band(sb.USF(0.5, E, 20.0), N=32, guess=ref)


def test_beta2_branches_are_the_half_channel_band(branch_super):
    walls = band_branch(0.5, E, (24.0, 26.0), N=40, mode=2, sign=1)
    centre = band_branch(0.5, E, (24.0, 26.0), N=40, mode=2, sign=-1)
    for br in (walls, centre):
        assert br.status == "completed" and br.values[-1] == 26.0
        assert br.stable[-1] is False and br.n_unstable[-1] == 1         # coarsening: one band empties into the other
    # polished by Newton at H = 26 on a finer grid: the centre band sits where the Chebyshev nodes are
    # sparsest, its N = 40 discretization error is 2e-10 in the amplitude
    a, b = (steady_band(sb.USF(0.5, E, 26.0), N=64, guess=br.state(-1)) for br in (walls, centre))
    assert abs(a.amplitude - b.amplitude) < 1e-12
    assert a.structure["n_dense_regions"] == 2 and abs(b.structure["y_densest"]) < 1e-9
    # the β = 1 band at H = 13 (the half channel of H = 26), polished from the nearest point of the β = 1
    # branch to H = 14 (H = 12.993; Newton at H = 13 lands on the band the branch to H = 13 ended on, to 1e-11)
    near = int(np.argmin(np.abs(branch_super.values - 13.0)))
    half = steady_band(sb.USF(0.5, E, 13.0), N=64, guess=branch_super.state(near))
    y = np.linspace(-0.5, 0.0, 301)
    assert np.max(np.abs(a.fields(y)["phi"] - half.fields(2 * y + 0.5)["phi"])) < 1e-9
    assert np.max(np.abs(b.fields(y)["phi"] - half.mirrored().fields(2 * y + 0.5)["phi"])) < 1e-9


@pytest.fixture(scope="module")
def stability14(band14):
    return band_stability(band14, N=48)


def test_band_stability_from_solve_agrees_with_the_pencil(stability14):
    s = stability14
    assert s.crosscheck_ok and s.stable and s.n_unstable == 0
    assert s.pencil_difference < 1e-8
    assert -2e-3 < s.leading.real < -1e-3 and s.leading.imag == 0


def test_resumed_branch_equals_the_uninterrupted_one(tmp_path):
    kw = dict(N=24, ds_max=0.2)
    full = band_branch(0.5, E, (12.0, 16.0), max_points=14, **kw)
    part = band_branch(0.5, E, (12.0, 16.0), max_points=7, out=tmp_path, **kw)
    assert part.status == "max_points" and len(part) == 7
    rest = band_branch(0.5, E, (12.0, 16.0), max_points=14, out=tmp_path, **kw)
    assert len(rest) == 14
    assert np.max(np.abs(rest.values - full.values)) < 1e-12
    assert np.max(np.abs(rest.amplitude - full.amplitude)) < 1e-12
    with pytest.raises(ValueError, match="other arguments"):
        band_branch(0.5, E, (12.0, 16.0), max_points=14, out=tmp_path, N=32)
    saved = json.loads((tmp_path / "branch.json").read_text())
    assert saved["n_points"] == 14 and saved["status"] == rest.status


def test_results_are_json(band14, branch_super, stability14):
    for obj in (band14.to_dict(), branch_super.to_dict(), landau_coefficient(0.5, E).to_dict(),
                stability14.to_dict()):
        json.dumps(obj, allow_nan=False)


def test_bad_input_gives_clear_messages_and_keeps_the_partial_branch():
    # no band exists where the USF is far from onset and stable: the start goes nowhere
    with pytest.raises(NewtonError, match="no banded steady state"):
        steady_band(sb.USF(0.3, E, 20.0), N=24)
    with pytest.raises(NewtonError, match="did not converge in 2 iterations"):
        steady_band(sb.USF(0.5, E, 14.0), N=24, amplitude=0.1, maxiter=2)
    with pytest.raises(NewtonError, match="outside the model's domain"):
        steady_band(sb.USF(0.5, E, 14.0), N=24, amplitude=0.3)        # T < 0 in the start
    with pytest.raises(ValueError, match="exactly one of phi, e, H"):
        band_branch(0.5, E, 14.0)
    with pytest.raises(ValueError, match="does not contain the branch point"):
        band_branch(0.5, E, (14.0, 20.0))
    with pytest.raises(ValueError, match="N must be even"):
        steady_band(sb.USF(0.5, E, 14.0), N=25)
    with pytest.raises(ValueError, match="does not cross phi_f"):
        split_band(sb.USF(0.5, E, 14.0), N=24, guess=steady_band(sb.USF(0.5, E, 14.0), N=24, amplitude=0.1))
    # leaving the model's domain: the band approaches random close packing
    br = band_branch(0.5, E, (12.0, 60.0), N=16, ds_max=0.5, phi_margin=0.03)
    assert br.status == "left_domain" and "phi_c" in br.message and len(br) > 5
    assert br.points[-1]["structure"]["phi_max"] >= 0.82 - 0.03


def test_solve_refuses_a_grid_that_truncates_the_base_profile(band14):
    """Below the profile's degree the operator's coefficients are truncated:
    measured on the band at (0.5, 0.6, 14) of degree 64, a solve at N = 32 passed its resolution
    check yet lost the leading mode (reported −0.161 ± 0.650i, true −0.00132);
    it must refuse, naming the minimum, and the band's own degree must work."""
    deg = band14.N
    with pytest.raises(ValueError, match=f"N >= {deg}"):
        sb.solve(band14.profile, N=deg // 2, crosscheck=False)
    ok = sb.solve(band14.profile, N=deg, crosscheck=False)
    fine = sb.solve(band14.profile, N=deg + 16, crosscheck=False)
    assert abs(ok.eigenvalues[0] - fine.eigenvalues[0]) <= 1e-9 * max(abs(fine.eigenvalues[0]), 1e-3)


@pytest.mark.parametrize("model, kink", [("gdl-disks", 0.69), ("gd99-spheres", 0.494),
                                         (sb.closure("gdl-spheres", pair="carnahan-starling"), None)])
def test_landau_and_tricritical_figures_mark_the_closures_own_kink(model, kink):
    """The φ_f line of the Landau and tricritical figures is the closure's own
    χ kink (Torquato: 0.69 for disks, 0.494 for spheres; none for
    Carnahan–Starling, whose supercritical region then ends at φ_c), and each
    figure names the closure."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from shearband_spectral.analysis.bands.plots import figure_landau, figure_tricritical

    m = sb.closure(model) if isinstance(model, str) else model
    scan = [{"phi": p, "H_c": 10 + p, "coefficient": c, "kind": "x"} for p, c in ((0.3, 0.1), (0.4, -0.1), (0.6, -0.2))]
    rows = [{"e": e, "phi": 0.3, "H_c": 10.0, "onset": 0.25} for e in (0.5, 0.6, 0.7)]
    fl, ft = figure_landau(scan, m), figure_tricritical(rows, m)
    vertical = {float(x[0]) for ax in fl.axes for x in (ln.get_xdata() for ln in ax.lines)
                if len(x) == 2 and x[0] == x[1]}
    assert vertical == ({kink} if kink else set())
    assert m.label in fl._suptitle.get_text() and m.label in ft.axes[0].get_title()
    edge = kink if kink else m.phi_max
    assert ft.axes[0].get_xlim()[1] == pytest.approx(edge + 0.01)
    plt.close(fl)
    plt.close(ft)
