"""Property-based tests (hypothesis) over (φ, e, H, β)."""
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import shearband_spectral as sb

phis = st.floats(0.02, 0.815)
es = st.floats(0.0, 0.995)
Hs = st.floats(3.0, 300.0)
betas = st.integers(1, 12)
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(max_examples=20, **SETTINGS)
@given(phis, es, Hs)
def test_wall_bounded_leading_modes_match_L1(phi, e, H):
    s = sb.USF(phi, e, H)
    d = sb.dominant(s)
    if d.at_accumulation_point or d.beta > 30:
        return  # the supremum is not a resolvable mode; covered by tests/test_analysis.py
    with warnings.catch_warnings():
        warnings.simplefilter("error", sb.CrossCheckWarning)
        w = sb.dominant(s, method="ultraspherical")
    assert w.beta == d.beta
    assert abs(w.omega - d.omega) <= 1e-9 * max(abs(d.omega), 1e-6 * sb.solvers.rate_scale(s))
    assert w.spectrum.missing == 0


@settings(max_examples=60, **SETTINGS)
@given(phis, es, Hs, betas)
def test_L1_spectrum_is_closed_under_conjugation_and_finite(phi, e, H, beta):
    w = sb.reduced_eigenvalues(sb.USF(phi, e, H), beta)
    assert np.all(np.isfinite(w))
    np.testing.assert_allclose(np.sort_complex(w), np.sort_complex(w.conj()), rtol=1e-10, atol=1e-13)
    a = sb.asymptotic_eigenvalues(sb.USF(phi, e, H), beta)
    assert np.all(np.isfinite(a))


@settings(max_examples=15, **SETTINGS)
@given(phis, es, st.floats(5.0, 60.0))
def test_wall_bounded_spectrum_conjugate_pairs_no_nan(phi, e, H):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sb.CrossCheckWarning)
        spec = sb.solve(sb.USF(phi, e, H), 32)
    w = spec.eigenvalues
    assert np.all(np.isfinite(w))
    for z in w[np.abs(w.imag) > 1e-8 * np.abs(w)]:
        assert np.min(np.abs(w - z.conj())) <= 1e-7 * abs(z)


@settings(max_examples=30, **SETTINGS)
@given(st.lists(st.tuples(phis, es, Hs), min_size=1, max_size=6), betas)
def test_results_do_not_depend_on_argument_order_or_shape(points, beta):
    phi, e, H = map(np.array, zip(*points))
    vec = sb.reduced_eigenvalues(sb.USF(phi, e, H), beta)
    col = sb.reduced_eigenvalues(sb.USF(phi[:, None], e[:, None], H[:, None]), beta)[:, 0]
    kw = sb.reduced_eigenvalues(sb.USF(H=H, e=e, phi=phi), beta)
    np.testing.assert_array_equal(kw, vec)  # keywords in another order: bit for bit
    for i, (p, ee, h) in enumerate(points):
        # one point vs a stacked batch: the same to round-off (numpy's SIMD
        # kernels for arrays and for 0-d values may differ in the last bit)
        one = sb.reduced_eigenvalues(sb.USF(p, ee, h), beta)
        scale = np.abs(one).max()
        assert np.max(np.abs(vec[i] - one)) <= 1e-13 * scale
        assert np.max(np.abs(col[i] - one)) <= 1e-13 * scale
    f = sb.GDL().coefficients(phi, e)
    g = sb.GDL().coefficients(e=e, phi=phi)
    np.testing.assert_array_equal(f.f4h_phi, g.f4h_phi)


@settings(max_examples=40, **SETTINGS)
@given(st.one_of(st.just(np.nan), st.just(np.inf), st.just(-np.inf), st.floats(-10, 0.0), st.floats(0.82, 10)))
def test_bad_phi_always_named(bad):
    with pytest.raises(ValueError, match="phi"):
        sb.USF(bad, 0.6, 20)
