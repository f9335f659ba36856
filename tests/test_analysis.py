"""Stability maps and onset criteria against independent evaluations."""
import numpy as np
import pytest
from scipy.optimize import brentq

import shearband_spectral as sb
from shearband_spectral.analysis.critical import criterion_xi, critical_width, onset_width, onset_restitution
from shearband_spectral.analysis.dominant import dominant_brute_force, dominant_analytic
from shearband_spectral.analysis.maps import growth_rate_map
from shearband_spectral.analysis.neutral import neutral_curve

RNG = np.random.default_rng(2024)


def test_dominant_matches_brute_force_over_every_beta():
    limits = 0
    for _ in range(150):
        s = sb.USF(RNG.uniform(0.01, 0.81), RNG.uniform(0, 0.999), 10 ** RNG.uniform(0, 3.3))
        a, b = dominant_analytic(s), dominant_brute_force(s)
        if a.at_accumulation_point:
            limits += 1
            assert a.omega.real >= b.omega.real
            assert a.omega == pytest.approx(sb.accumulation_point(s), rel=1e-14)
        else:
            assert a.omega == pytest.approx(b.omega, rel=1e-12, abs=1e-15)
            assert a.beta == b.beta
    assert limits < 150


def test_accumulation_point_is_the_large_q_limit():
    s = sb.USF(0.05, 0.9, 5)
    w_inf = sb.accumulation_point(s)
    wl = sb.eigenvalues_at_wavenumber(sb.USF(0.05, 0.9, 1.0), np.array([1e1, 1e2, 1e3]))[:, 0].real
    assert np.all(np.diff(np.abs(wl - w_inf)) < 0)
    assert abs(wl[-1] - w_inf) < 1e-7 * abs(w_inf)


def test_narrow_channel_supremum_is_flagged():
    s = sb.USF(0.3, 0.76, 1.24)
    d = sb.dominant(s)
    assert d.at_accumulation_point and d.beta is None
    assert d.omega == pytest.approx(sb.accumulation_point(s))


def test_wall_bounded_dominant_equals_analytic():
    for state in [(0.5, 0.6, 20), (0.3, 0.6, 20), (0.6, 0.9, 1000)]:
        s = sb.USF(*state)
        a = sb.dominant(s)
        w = sb.dominant(s, method="ultraspherical")
        assert w.beta == a.beta
        assert w.omega == pytest.approx(a.omega, rel=1e-10)


def test_wall_bounded_dominant_needs_enough_N():
    with pytest.raises(ValueError, match="minimum is N="):
        sb.dominant(sb.USF(0.6, 0.9, 1000), method="ultraspherical", N=32)


def test_map_matches_pointwise_dominant():
    m = growth_rate_map(np.linspace(0.1, 0.8, 12), 0.6, np.geomspace(2, 500, 15))
    assert m.axes == ("phi", "H") and m.omega.shape == (12, 15)
    for i in range(0, 12, 3):
        for j in range(0, 15, 4):
            d = dominant_brute_force(sb.USF(m.x[i], 0.6, m.y[j]))
            if not m.at_limit[i, j]:
                assert m.omega[i, j] == pytest.approx(d.omega, rel=1e-12, abs=1e-15)


def test_critical_width_identities():
    phi, e = np.linspace(0.45, 0.8, 8), 0.6
    xi1, xi2 = criterion_xi(phi, e)
    Hc = critical_width(phi, e)
    np.testing.assert_allclose(Hc, np.pi * np.sqrt(xi2 / xi1), rtol=1e-12)  # eq. eqn:criteria
    for p, h in zip(phi, Hc):  # the eigenvalue path crosses zero there, for β = 1
        root = brentq(lambda H: sb.reduced_eigenvalues(sb.USF(p, e, H), 1)[0].real, 0.5 * h, 2 * h, xtol=1e-13)
        assert root == pytest.approx(h, rel=1e-10)
    # mode β turns neutral at β H_c
    s = sb.USF(0.5, 0.6, 3 * critical_width(0.5, 0.6))
    assert abs(sb.reduced_eigenvalues(s, 3)[0].real) < 1e-14


def test_stable_below_onset_density():
    e = 0.6
    phi_on = sb.onset_density(e)
    assert np.isinf(critical_width(phi_on - 1e-4, e))
    assert np.isfinite(critical_width(phi_on + 1e-4, e))


@pytest.mark.parametrize("e", [0.6, 0.9])
def test_onset_density_is_the_large_H_limit_of_the_lower_branch(e):
    """eqn:onset_density (H → ∞ of the neutral curve's lower branch, on the
    eigenvalue path) equals the C_f criterion (eq. cond)."""
    phi_cf = sb.onset_density(e)
    Hs = np.array([1e2, 1e3, 1e4])
    phi_c = np.array([brentq(lambda p: sb.dominant(sb.USF(p, e, H)).omega.real, phi_cf * (1 - 1e-6), 0.68,
                             xtol=1e-15) for H in Hs])
    gaps = phi_c - phi_cf
    assert np.all(gaps > 0)
    assert np.all(gaps[1:] / gaps[:-1] < 0.02)   # φ_c(H) − φ_onset ∝ H^-2
    # Richardson extrapolation in H^-2 of the last two widths
    limit = (Hs[2] ** 2 * phi_c[2] - Hs[1] ** 2 * phi_c[1]) / (Hs[2] ** 2 - Hs[1] ** 2)
    assert abs(limit - phi_cf) < 1e-8


@pytest.mark.parametrize("plane,fixed", [("H-phi", {"e": 0.6}), ("H-e", {"phi": 0.5}), ("e-phi", {"H": 40.0})])
def test_neutral_curves_both_methods_agree_and_know_the_unstable_side(plane, fixed):
    c = neutral_curve(plane, fixed, num=25, method="closed-form")
    assert c.param.size > 5
    assert c.crosscheck < 1e-9 and c.checked_points >= 5
    for p, v, above in zip(c.param[::5], c.value[::5], c.unstable_above[::5]):
        vals = {**fixed, c.parameter: p}
        grow = lambda x: sb.dominant(sb.USF(**{**vals, c.variable: x})).omega.real
        assert abs(grow(v)) < 1e-12
        assert (grow(v * (1 + 1e-3)) > 0) == above
        assert (grow(v * (1 - 1e-3)) > 0) == (not above)


def test_onset_width_and_restitution_are_inverse():
    H_on, phi_at = onset_width(0.7)
    assert np.all(critical_width(np.linspace(0.4, 0.81, 200), 0.7) >= H_on * (1 - 1e-12))
    assert onset_restitution(H_on) == pytest.approx(0.7, abs=1e-9)
    assert critical_width(phi_at, 0.7) == pytest.approx(H_on, rel=1e-12)


def test_onset_width_increases_with_e():
    Hs = [onset_width(e)[0] for e in (0.3, 0.6, 0.9, 0.99)]
    assert np.all(np.diff(Hs) > 0)
