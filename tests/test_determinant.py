"""The exact k_x = 0 spectrum from the boundary determinant of the exponential
solutions (operators.determinant, operators.wall_modes, analysis.complete),
against three independent discretizations, high-precision L1 and identities."""
import mpmath as mp
import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.analysis.complete import complete_spectrum, wall_mode_report
from shearband_spectral.operators import determinant as det
from shearband_spectral.operators.collocation import collocation_pencil
from shearband_spectral.operators.dedalus_form import dedalus_eigs
from shearband_spectral.operators.ultraspherical import ultraspherical_pencil
from shearband_spectral.operators.wall_modes import momentum_degeneracy_rate, wall_modes
from shearband_spectral.solvers.eig import dense_eigs

STATES = {
    "full-0.22": sb.USF(0.22, 0.45, 9),
    "full-0.5": sb.USF(0.5, 0.6, 20),
    "kinetic-0.3": sb.USF(0.3, 0.8, 12, sb.GDL("kinetic")),
    "collisional-0.6": sb.USF(0.6, 0.3, 8, sb.GDL("collisional")),
}
N, N2 = 48, 64
SHIFT = 0.01


def _eigs(method, state, n):
    if method == "dedalus":
        return dedalus_eigs(state, n, sigma=SHIFT)[1]
    build = ultraspherical_pencil if method == "ultraspherical" else collocation_pencil
    return dense_eigs(build(state, n), SHIFT)[0]


def resolved(method, state):
    """Eigenvalues that agree between N and N2 to 1e-9 (relative)."""
    lam, mu = _eigs(method, state, N), _eigs(method, state, N2)
    d = np.min(np.abs(lam[:, None] - mu[None, :]), axis=1) / np.maximum(np.abs(lam), 1e-6)
    return lam[d < 1e-9]


def l1_members(state, beta_max):
    q = np.pi * np.arange(1, beta_max + 1) / float(state.H)
    w = sb.eigenvalues_at_wavenumber(state, q).ravel()
    return np.concatenate([w, sb.homogeneous_modes(state)[-1:]])


def closed_form(state):
    """−φ0 p_φ / (λ + 2η) from the state's attributes (not from the registry)."""
    return -state.phi * state.p_phi / (state.lam + 2 * state.eta)


# ------------------------------------------------------------------ wall modes
@pytest.mark.parametrize("name", list(STATES))
def test_one_wall_mode_equal_to_closed_form_and_width_free(name):
    s = STATES[name]
    modes = wall_modes(s)
    assert len(modes) == 1
    w = modes[0].omega
    assert w.imag == 0 and w.real == pytest.approx(float(closed_form(s)), rel=1e-12)
    assert float(momentum_degeneracy_rate(s)) == pytest.approx(float(closed_form(s)), rel=1e-14)
    for H in (3.0, 9.0, 100.0, 1e4):          # an eigenvalue of every width, in both classes
        eps, _ = det.relative_residuals(det.symbol(s.with_width(H)), [w, w], ["even", "odd"])
        assert np.all(eps < 1e-10), (H, eps)


@pytest.mark.parametrize("method", ["ultraspherical", "collocation",
                                    pytest.param("dedalus", marks=pytest.mark.dedalus)])
@pytest.mark.parametrize("name", list(STATES))
def test_wall_mode_is_a_resolved_double_eigenvalue_of_every_discretization(name, method):
    s = STATES[name]
    w = wall_modes(s)[0].omega
    lam = resolved(method, s)
    rel = np.sort(np.abs(lam - w) / abs(w))
    assert rel[1] < 1e-9 and rel[2] > 1e-3, rel[:3]     # exactly two copies
    assert det.wall_degeneracy(det.symbol(s), w) < 1e-12


def test_resolved_spectrum_is_l1_plus_wall_and_nothing_else():
    s = STATES["full-0.22"]
    lam = resolved("ultraspherical", s)
    exact = np.concatenate([l1_members(s, 80), [m.omega for m in wall_modes(s)]])
    d = np.min(np.abs(lam[:, None] - exact[None, :]), axis=1) / np.maximum(np.abs(lam), 1e-6)
    assert lam.size > 50 and d.max() < 1e-8
    low = l1_members(s, 10)                            # resolvable at N = 48: all present
    d = np.min(np.abs(low[:, None] - lam[None, :]), axis=1) / np.abs(low)
    assert d.max() < 1e-9


def test_wall_eigenfunctions_span_the_discrete_double_eigenspace():
    s = STATES["full-0.22"]
    pencil = ultraspherical_pencil(s, N2)
    lam, Z = dense_eigs(pencil, SHIFT)
    w = wall_modes(s)[0].omega
    pair = np.argsort(np.abs(lam - w))[:2]
    y = np.linspace(-0.5, 0.5, 41)
    scale = np.array([float(s.phi), 1.0, 1.0, float(s.T0)])
    vals = pencil.evaluate(Z[:, pair], y)
    basis = np.concatenate([vals[f] / c for f, c in zip(("phi", "u", "v", "T"), scale)])     # (4·41, 2)
    cs = complete_spectrum(s, 400)     # below ω_∞: ~150 L1 modes (β ≤ q_max H/π) are less stable
    walls = np.nonzero(cs.family == "wall")[0]
    assert sorted(cs.parity[walls]) == ["even", "odd"]
    for i in walls:
        ef = cs.eigenfunction(i)(y)
        ours = np.concatenate([ef[f] / c for f, c in zip(("phi", "u", "v", "T"), scale)])
        coef = np.linalg.lstsq(basis, ours, rcond=None)[0]
        assert np.linalg.norm(basis @ coef - ours) < 1e-8 * np.linalg.norm(ours)
        # v' = c_vT/(H² ω_w) ∂T'/∂y holds for the whole mode: v'(±1/2) = 0 comes with ∂T'/∂y = 0
        assert abs(ef["v"][0]) < 1e-12 * np.max(np.abs(ef["v"]))


# ------------------------------------------------------------------ L1 from the determinant
def _mp_eigenvalues(state, beta):
    mp.mp.dps = 40
    return np.array([complex(e) for e in mp.eig(mp.matrix(sb.reduced_matrix(state, beta).tolist()),
                                                 left=False, right=False)])


def _secant(f, x0, iterations=25):
    """Secant iteration; returns the iterate of smallest |f| (the steps wander
    once f is at its round-off floor)."""
    a, b = x0, x0 * (1 + 1e-7)
    fa, fb = f(a), f(b)
    best = min((abs(fa), a), (abs(fb), b), key=lambda t: t[0])
    for _ in range(iterations):
        if fb == fa:
            break
        step = fb * (b - a) / (fb - fa)
        if abs(step) > 1e-3 * abs(b):        # a jump on round-off noise, not a secant step
            break
        a, b = b, b - step
        fa, fb = fb, f(b)
        best = min(best, (abs(fb), b), key=lambda t: t[0])
        if abs(step) < 1e-15 * abs(b):
            break
    return best[1]


@pytest.mark.parametrize("state,betas", [(STATES["full-0.22"], (1, 2, 3, 4)), (STATES["full-0.5"], (1, 2, 5)),
                                         (sb.USF(0.6, 0.9, 1e4), (224, 225))])
def test_cos_sin_zeros_of_the_determinant_are_l1_eigenvalues(state, betas):
    sym = det.symbol(state)
    for beta in betas:
        parity = "odd" if beta % 2 else "even"
        for w in _mp_eigenvalues(state, beta):
            z = _secant(lambda x: det.boundary_determinant(sym, x, parity), w * (1 + 1e-6))
            assert abs(z - w) <= 1e-12 * max(abs(w), 1e-3 * abs(sym.L[0][3, 3])), (beta, w, z)
            other = "even" if parity == "odd" else "odd"
            assert det.boundary_residual(sym, w, parity) < 1e-11 < det.boundary_residual(sym, w, other)


def test_parity_split_and_full_6x6_agree():
    s = STATES["full-0.22"]
    sym = det.symbol(s)
    smin = lambda w: np.linalg.svd(det.boundary_matrix_full(sym, w), compute_uv=False)[-1]
    w_wall, w_odd = wall_modes(s)[0].omega, sb.reduced_eigenvalues(s, 1)[0]
    assert smin(w_wall) < 1e-13 and smin(w_odd) < 1e-13
    generic = -0.3 + 0.2j
    assert min(smin(generic), det.boundary_residual(sym, generic, "even"),
               det.boundary_residual(sym, generic, "odd")) > 1e-3


def test_symbol_from_the_registry_only():
    s = STATES["full-0.22"]
    a, b = det.symbol(s.with_width(3.0)), det.symbol(s.with_width(1e4))
    np.testing.assert_allclose(a.L, b.L, rtol=1e-14, atol=0)           # no H in particle-diameter units
    off = sb.USF(0.22, 0.45, 9, effects={"dufour": False})
    T, phi = 3, 0
    assert det.symbol(off).L[2][T, phi] == 0 != a.L[2][T, phi]
    nobulk = sb.USF(0.3, 0.3, 5, effects={"bulk_viscosity": False})
    assert wall_modes(nobulk)[0].omega.real == pytest.approx(float(-nobulk.phi * nobulk.p_phi / nobulk.eta), rel=1e-12)


def test_order_drop_is_the_accumulation_point_and_the_wall_mode_without_dufour():
    for s in STATES.values():
        assert det.accumulation_rate(det.symbol(s)) == pytest.approx(sb.accumulation_point(s), rel=1e-12)
    off = sb.USF(0.22, 0.45, 9, effects={"dufour": False})
    # without the Dufour term the problem's order drops exactly at ω_w: it is ω_∞, not an eigenvalue
    assert det.accumulation_rate(det.symbol(off)) == pytest.approx(float(closed_form(off)), rel=1e-13)
    on = STATES["full-0.22"]
    # ω_∞ − ω_w = φ0 μ p_T / (κ (λ + 2η)): the Dufour term moves the accumulation point off ω_w
    gap = on.phi * on.mu * on.p_T / (on.kappa * (on.lam + 2 * on.eta))
    assert sb.accumulation_point(on) - float(closed_form(on)) == pytest.approx(float(gap), rel=1e-12)


def test_wall_modes_are_kept_per_phi_e_and_equal_a_fresh_enumeration():
    from shearband_spectral.operators.wall_modes import clear_cache
    s = STATES["full-0.5"]
    clear_cache()
    fresh = wall_modes(s.with_width(7.0))[0].omega
    assert wall_modes(s.with_width(3000.0))[0].omega == fresh          # from the cache
    clear_cache()
    assert wall_modes(s.with_width(3000.0))[0].omega == pytest.approx(fresh, rel=1e-14)


# ------------------------------------------------------------------ Dufour off
@pytest.mark.parametrize("method", ["ultraspherical", "collocation",
                                    pytest.param("dedalus", marks=pytest.mark.dedalus)])
def test_no_wall_mode_without_the_dufour_term(method):
    s = sb.USF(0.22, 0.45, 9, effects={"dufour": False})
    assert wall_modes(s) == () and not wall_mode_report(s).exists
    lam = resolved(method, s)
    exact = l1_members(s, 80)
    d = np.min(np.abs(lam[:, None] - exact[None, :]), axis=1) / np.maximum(np.abs(lam), 1e-6)
    assert lam.size > 40 and d.max() < 1e-8                          # everything resolved is L1
    assert not np.any(np.abs(lam - closed_form(s)) < 1e-6 * abs(closed_form(s)))


# ------------------------------------------------------------------ complete spectrum
def test_complete_spectrum_wide_channel_equals_brute_force_over_beta():
    s = sb.USF(0.6, 0.9, 2000)
    cs = complete_spectrum(s, 10)
    betas = np.arange(1, int(np.ceil(50 * 2000 / np.pi)) + 1)
    w = sb.eigenvalues_at_wavenumber(s, np.pi * betas / 2000).ravel()
    top = np.sort(w.real)[::-1][:10]
    np.testing.assert_allclose(cs.eigenvalues.real, top, rtol=1e-12)
    assert cs.eigenvalues[0] == pytest.approx(sb.dominant(s).omega, rel=1e-12)
    assert cs.beta[0] == sb.dominant(s).beta and np.all(cs.residual < 1e-10)
    assert not wall_mode_report(s).is_least_stable


def test_complete_spectrum_labels_and_residuals():
    s = sb.USF(0.01, 0.6, 20)                      # thermal β = 0 mode first, then the crowd below it
    cs = complete_spectrum(s, 12)
    assert cs.family[0] == "L1" and cs.beta[0] == 0 and cs.parity[0] == "even"
    assert cs.eigenvalues[0].real == pytest.approx(-float(sb.dispersion_parts(s, 1)["a30"]), rel=1e-13)
    assert list(cs.beta[1:5]) == [1, 2, 3, 4] and list(cs.parity[1:5]) == ["odd", "even", "odd", "even"]
    assert np.all(cs.residual < 1e-10)
    ef = cs.eigenfunction(1)
    assert ef(-0.5)["phi"] == pytest.approx(1.0)
    np.testing.assert_allclose(ef(0.5)["phi"], -1.0, rtol=1e-10)  # β = 1: cos(π(y + 1/2))


def test_unattained_supremum_and_anti_diffusion_are_flagged():
    hadamard = complete_spectrum(sb.USF(0.5, 0.6, 2.0, sb.GDL("kinetic")), 3)    # ω_∞ = 0.742 > 0
    assert hadamard.at_accumulation_point and not hadamard.ill_posed
    assert hadamard.eigenvalues[0].real < hadamard.accumulation_point
    s = sb.USF(0.78, 0.3, 20.0, sb.GDL("kinetic"))                              # κ < 0 there
    assert float(s.kappa) < 0
    anti = complete_spectrum(s, 3)
    assert anti.ill_posed and anti.beta[0] == int(np.ceil(50 * 20 / np.pi))   # the largest β kept


# ------------------------------------------------------------------ bad input
def test_bad_input_names_the_parameter():
    s = STATES["full-0.22"]
    with pytest.raises(ValueError, match="state"):
        complete_spectrum("USF(0.2, 0.4, 9)")
    with pytest.raises(ValueError, match="state"):
        complete_spectrum(sb.USF([0.2, 0.3], 0.4, 9))
    with pytest.raises(ValueError, match="state"):
        wall_modes(sb.USF([0.2, 0.3], 0.4, 9))
    for bad in (0, -3, 2.5, "10", True):
        with pytest.raises(ValueError, match="n"):
            complete_spectrum(s, bad)
    for bad in (0.0, -1.0, np.inf, np.nan):
        with pytest.raises(ValueError, match="q_max"):
            complete_spectrum(s, 5, q_max=bad)
    cs = complete_spectrum(s, 3)
    with pytest.raises(ValueError, match="mode index i"):
        cs.eigenfunction(3)
    with pytest.raises(ValueError, match="y must lie"):
        cs.eigenfunction(0)(0.7)
    with pytest.raises(ValueError, match="parity"):
        det.boundary_residual(det.symbol(s), -1.0, "up")
    with pytest.raises(ValueError, match="state"):
        wall_mode_report(42)
