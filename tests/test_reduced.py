"""Analytic reduction L1: dispersion relation, asymptotics, β/H scaling."""
import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.operators.reduced import appendix_dispersion_parts, reduced_matrix_q

RNG = np.random.default_rng(7)


def random_states(n, variant):
    phi = RNG.uniform(0.02, 0.8, n)
    e = RNG.uniform(0.0, 0.99, n)
    H = 10 ** RNG.uniform(0.5, 3, n)
    f = sb.GDL(variant).coefficients(phi, e)
    ok = (f.f2 > 0) & (f.f5 > 0)  # the kinetic variant has f2 < 0 when dense and very inelastic
    return sb.USF(phi[ok], e[ok], H[ok], sb.GDL(variant))


def exact_characteristic_polynomial(L):
    """Coefficients of det(ωI − L) in exact rational arithmetic
    (Faddeev–LeVerrier on the float entries read as exact fractions)."""
    from fractions import Fraction
    n = L.shape[0]
    A = [[Fraction(float(x)) for x in row] for row in L]
    M = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    coeffs = [Fraction(1)]
    for k in range(1, n + 1):
        AM = [[sum(A[i][m] * M[m][j] for m in range(n)) for j in range(n)] for i in range(n)]
        c = -sum(AM[i][i] for i in range(n)) / k
        coeffs.append(c)
        M = [[AM[i][j] + (c if i == j else 0) for j in range(n)] for i in range(n)]
    return np.array([float(c) for c in coeffs])


@pytest.mark.parametrize("variant", sb.physics.VARIANTS)
@pytest.mark.parametrize("effects", [{}, {"dufour": False}, {"viscous_heating": False, "bulk_viscosity": False},
                                     {"dissipation_divergence": False}])
def test_dispersion_coefficients_are_the_characteristic_polynomial(variant, effects):
    s0 = random_states(12, variant)
    s = sb.USF(s0.phi, s0.e, s0.H, s0.model, effects)
    checked = 0
    for beta in (1, 2, 5):
        L = sb.reduced_matrix(s, beta)
        a3, a2, a1, a0 = sb.dispersion_coefficients(s, beta)
        for i in range(L.shape[0]):
            w = np.abs(np.linalg.eigvals(L[i]))
            if w.min() < 1e-6 * w.max():
                continue  # near neutrality a0 is a cancellation; not the claim
            ref = exact_characteristic_polynomial(L[i])
            ours = np.array([1.0, a3[i], a2[i], a1[i], a0[i]])
            np.testing.assert_allclose(ours, ref, rtol=1e-10, err_msg=f"{variant} {effects} beta={beta}")
            checked += 1
    assert checked >= 20


def test_generic_dispersion_parts_equal_the_printed_appendix():
    s = random_states(50, "full")
    for beta in (1, 3):
        ours, printed = sb.dispersion_parts(s, beta), appendix_dispersion_parts(s, beta)
        for name in printed:
            np.testing.assert_allclose(ours[name], printed[name], rtol=1e-12, err_msg=name)


def test_roots_of_dispersion_relation_are_the_eigenvalues():
    s = sb.USF(0.5, 0.6, 20)
    for beta in (1, 2, 7):
        coeffs = [1.0, *sb.dispersion_coefficients(s, beta)]
        roots = np.sort_complex(np.roots(coeffs))
        eig = np.sort_complex(sb.reduced_eigenvalues(s, beta))
        np.testing.assert_allclose(roots, eig, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("phi,e", [(0.6, 0.5), (0.75, 0.2)])
def test_asymptotic_roots_converge_like_H_minus_4(phi, e):
    H = np.array([50, 100, 200, 400, 800.0])
    s = sb.USF(phi, e, H)
    err = np.abs(sb.reduced_eigenvalues(s, 1) - sb.asymptotic_eigenvalues(s, 1)).max(axis=1)
    slope = np.polyfit(np.log(H), np.log(err), 1)[0]
    assert slope <= -3.95
    assert np.all(err[1:] / err[:-1] <= 2.0**-3.9)


def test_spectrum_depends_on_beta_over_H_only():
    for (phi, e) in [(0.5, 0.6), (0.1, 0.9), (0.78, 0.3)]:
        for beta, H in [(1, 20.0), (3, 7.0)]:
            w1 = sb.reduced_eigenvalues(sb.USF(phi, e, H), beta)
            w2 = sb.reduced_eigenvalues(sb.USF(phi, e, 4 * H), 4 * beta)
            wq = sb.eigenvalues_at_wavenumber(sb.USF(phi, e, 1.0), np.pi * beta / H)
            np.testing.assert_allclose(w1, w2, rtol=1e-11, atol=1e-14)
            np.testing.assert_allclose(w1, wq, rtol=1e-11, atol=1e-14)


def test_homogeneous_block():
    s = sb.USF(0.5, 0.6, 20)
    w = sb.homogeneous_modes(s)
    a30 = sb.dispersion_parts(s, 1)["a30"]
    assert np.count_nonzero(np.abs(w) < 1e-14) == 3  # φ'-mode plus the empty u', v' rows
    assert np.min(w.real) == pytest.approx(-a30, rel=1e-13)
    # a30 = f5 √T0 / φ0 > 0
    assert a30 == pytest.approx(s.f.f5 * np.sqrt(s.T0) / s.phi, rel=1e-13)


def test_stable_state_dominant_value_reference():
    s = sb.USF(0.3, 0.6, 20)
    wmax = max(sb.reduced_eigenvalues(s, b)[0].real for b in range(1, 200))
    assert wmax == pytest.approx(-0.0046256, abs=5e-7)


def test_critical_width_closed_form_equals_eigenvalue_root():
    from scipy.optimize import brentq
    phi, e = 0.5, 0.6
    a = sb.dispersion_parts(sb.USF(phi, e, 1.0), 1)
    closed = np.sqrt(-a["a06"] / a["a04"])
    root = brentq(lambda H: sb.reduced_eigenvalues(sb.USF(phi, e, H), 1)[0].real, 5, 50, xtol=1e-14)
    assert closed == pytest.approx(root, rel=1e-11)
