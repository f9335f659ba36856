"""Wall-bounded operator: against the exact sin/cos solution (L1), a second
discretization, and the structure the walls impose."""
import functools
import warnings

import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.solvers import solve
from shearband_spectral.operators.ultraspherical import ultraspherical_pencil
from shearband_spectral.operators.collocation import collocation_pencil

METHODS = ["ultraspherical", "collocation"]


def l1_spectrum(state, beta_max=400):
    w = np.concatenate([sb.reduced_eigenvalues(state, b) for b in range(1, beta_max)]
                       + [sb.homogeneous_modes(state)[-1:]])
    return w[np.lexsort((-w.imag, -w.real))]


@functools.lru_cache(maxsize=None)
def l1_spectrum_of(phi, e, H, beta_max=400):
    """``l1_spectrum`` of the default USF at (φ0, e, H), computed once per
    state: each state's reference is shared by both paths' tests (the 2000
    β of test_no_eigenvalue_near_zero take ~1.7 s a state).  Read-only, so
    that no test can change another's reference."""
    w = l1_spectrum(sb.USF(phi, e, H), beta_max)
    w.flags.writeable = False
    return w


@pytest.mark.parametrize("method", METHODS)
def test_six_leading_equal_L1_at_N48(method):
    s = sb.USF(0.5, 0.6, 20)
    spec = solve(s, 48, method=method)
    ref = l1_spectrum_of(0.5, 0.6, 20)
    np.testing.assert_allclose(spec.eigenvalues[:6], ref[:6], rtol=1e-10)
    assert spec.crosscheck < 1e-10 and spec.crosscheck_ok
    assert list(spec.beta[:6]) == [1, 2, 3, 1, 1, 4]


@pytest.mark.parametrize("method,N", [("ultraspherical", 48), ("collocation", 32)])
def test_stable_state_dominant_is_L1_not_zero(method, N):
    s = sb.USF(0.3, 0.6, 20)
    spec = solve(s, N, method=method)
    ref = l1_spectrum_of(0.3, 0.6, 20)[0]
    assert ref == pytest.approx(-0.0046256, abs=5e-7)
    assert spec.leading == pytest.approx(ref, rel=1e-10)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("state", [(0.3, 0.6, 20), (0.5, 0.6, 20), (0.6, 0.9, 1000), (0.05, 0.9, 5)])
def test_no_eigenvalue_near_zero(method, state):
    s = sb.USF(*state)
    ref = l1_spectrum_of(*state, 2000)
    scale = sb.dispersion_parts(s, 1)["a30"]
    assert np.min(np.abs(ref)) > 1e-9 * scale  # L1 has none there
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sb.CrossCheckWarning)  # the dilute state's accumulation point
        spec = solve(s, 64, method=method)
    assert np.min(np.abs(spec.eigenvalues)) > 1e-9 * scale
    if method == "ultraspherical":  # and nothing is lost: the smallest |ω| is L1's
        assert np.min(np.abs(spec.eigenvalues)) == pytest.approx(np.min(np.abs(ref)), rel=1e-10)


def test_pencil_has_no_infinite_eigenvalues_and_no_mean_density_mode():
    s = sb.USF(0.5, 0.6, 20)
    for build in (ultraspherical_pencil, collocation_pencil):
        p = build(s, 32)
        A = p.A.toarray() if p.sparse else p.A
        B = p.B.toarray() if hasattr(p.B, "toarray") else p.B
        assert np.linalg.matrix_rank(B) == B.shape[0]          # regular: no infinite eigenvalues
        w = np.linalg.eigvals(np.linalg.solve(B, A))
        assert np.all(np.isfinite(w))
        assert A.shape[0] == 4 * 32 - 5                         # P_N^3 × zero-mean P_{N-2}


def test_thermal_beta0_mode_is_found():
    s = sb.USF(0.5, 0.6, 20)
    spec = solve(s, 48)
    a30 = sb.dispersion_parts(s, 1)["a30"]
    i = np.nonzero(spec.beta == 0)[0]
    assert i.size == 1
    assert spec.eigenvalues[i[0]] == pytest.approx(-a30, rel=1e-11)


def test_conjugate_pairs_and_order():
    spec = solve(sb.USF(0.45, 0.4, 30), 48)
    w = spec.eigenvalues
    assert np.all(np.diff(w.real) <= 1e-15)
    cw = np.sort_complex(w.conj())
    np.testing.assert_allclose(np.sort_complex(w), cw, rtol=1e-9, atol=1e-12)


def test_two_discretizations_agree():
    s = sb.USF(0.62, 0.75, 35)
    a = solve(s, 40, method="ultraspherical")
    b = solve(s, 40, method="collocation")
    np.testing.assert_allclose(a.eigenvalues[:8], b.eigenvalues[:8], rtol=1e-9)


@pytest.mark.parametrize("H,beta", [(20, 1), (40, 2), (50, 3)])
def test_eigenfunctions_match_analytic_shapes(H, beta):
    """fig:solutions: φ' = cos, u' v' ∝ sin, T' ∝ cos of πβ(y + 1/2), amplitudes from L1."""
    s = sb.USF(0.5, 0.6, H)
    spec = solve(s, 48)
    i = 0
    assert spec.beta[i] == beta
    w, V = np.linalg.eig(sb.reduced_matrix(s, beta))
    j = np.argmin(np.abs(w - spec.eigenvalues[i]))
    X = V[:, j] / V[0, j]                                     # φ1 = 1, as our normalisation
    y = np.linspace(-0.5, 0.5, 301)
    ef = spec.eigenfunction(i)(y)
    c, sn = np.cos(np.pi * beta * (y + 0.5)), np.sin(np.pi * beta * (y + 0.5))
    exact = {"phi": X[0] * c, "u": X[1] * sn, "v": X[2] * sn, "T": X[3] * c}
    for f in exact:
        err = np.max(np.abs(ef[f] - exact[f])) / np.max(np.abs(exact[f]))
        assert err < 1e-8, (f, err)
    assert spec.eigenfunction(i)(-0.5)["phi"] == pytest.approx(1.0, abs=1e-13)


def test_convergence_geometric_then_flat():
    s = sb.USF(0.5, 0.6, 20)
    ref = l1_spectrum_of(0.5, 0.6, 20)[0]
    Ns = [8, 12, 16, 20, 24, 64, 128, 256, 512]
    err = {}
    for N in Ns:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sb.CrossCheckWarning)
            lead = solve(s, N, k=4, resolution_tol=np.inf, min_purity=0.0).eigenvalues  # raw, unfiltered
        err[N] = np.min(np.abs(lead - ref)) / abs(ref)
    # geometric decrease while resolution limits
    pre = [err[N] for N in (8, 12, 16, 20)]
    assert all(b < 0.2 * a for a, b in zip(pre, pre[1:])), pre
    # round-off floor: no more than 10x growth from 64 to 512
    assert err[512] <= 10 * max(err[64], 1e-15), err
    assert max(err[N] for N in (64, 128, 256, 512)) < 1e-11


def test_sparse_and_dense_agree_and_report_checks():
    s = sb.USF(0.6, 0.9, 200)
    dense = solve(s, 64)
    sparse = solve(s, 64, k=6, target=dense.leading.real)
    np.testing.assert_allclose(sparse.leading, dense.leading, rtol=1e-11)
    assert dense.rejected > 0 and dense.N_check > dense.N
    assert np.all(dense.purity[:6] > 0.99)


def test_dilute_state_needs_and_gets_equilibration():
    """φ0 = 1e-3: T'/φ' ~ 1e8 within one mode; the field-scaled, row-equilibrated
    pencil keeps the six leading modes (a cluster near ω_∞) at L1's values."""
    s = sb.USF(1e-3, 0.6, 20)
    spec = solve(s, 48)
    assert spec.crosscheck < 1e-10
    assert spec.beta[0] == 0 and list(spec.beta[1:4]) == [1, 2, 3]


def test_effect_switch_changes_only_its_term():
    s = sb.USF(0.5, 0.6, 20)
    off = sb.USF(0.5, 0.6, 20, effects={"dufour": False})
    spec = solve(off, 48)
    assert spec.crosscheck < 1e-10   # checked against L1 without μ
    assert abs(spec.leading - solve(s, 48).leading) > 1e-6


@pytest.mark.parametrize("dense", [True, False])
@pytest.mark.parametrize("lam", [1, 2])
def test_multiplication_operator_is_the_chebyshev_product(dense, lam, monkeypatch):
    """c(y)·g(y) in the C^(λ) basis equals the product computed by numpy's
    Chebyshev multiplication and converted, for both forms of the Clenshaw
    recurrence (dense row shifts at small size, sparse products above)."""
    from numpy.polynomial import chebyshev as C
    import shearband_spectral.discretization.ultraspherical as us
    monkeypatch.setattr(us, "DENSE_CLENSHAW", 10**9 if dense else 0)
    rng = np.random.default_rng(7)
    M, K = 60, 17
    c = rng.standard_normal(K + 1) / (1.0 + np.arange(K + 1)) ** 2
    g = np.zeros(M)
    g[: M - K] = rng.standard_normal(M - K)
    S = us.convert(M, 0, lam)
    got = us.multiplication(M, c, lam) @ (S @ g)
    want = S @ C.chebmul(c, g)[:M]
    assert np.max(np.abs(got - want)) < 1e-13 * np.max(np.abs(want))


def test_a_k_mode_solve_arpack_cannot_converge_is_the_dense_answer(monkeypatch):
    """Below size 2000 a k-mode solve that ARPACK does not converge falls back to the whole dense
    spectrum: its k eigenpairs must be the k nearest σ of that spectrum, each a true eigenpair."""
    import scipy.sparse.linalg as spla
    from shearband_spectral.solvers import eig
    from shearband_spectral.solvers.solve import family
    state = sb.USF(0.5, 0.6, 20.0)
    pencil = family("ultraspherical", state, 48, streamwise=True).pencil(0.7)
    sigma = 0.01
    ref, _ = eig.dense_eigs(pencil, sigma)
    want = ref[np.argsort(np.abs(ref - sigma))[:6]]

    def no_convergence(*a, **kw):
        raise spla.ArpackNoConvergence("forced", np.zeros(0), np.zeros((0, 0)))
    monkeypatch.setattr(eig.spla, "eigs", no_convergence)
    lam, Z = eig.sparse_eigs(pencil, 6, sigma)
    assert np.allclose(lam, want, rtol=0, atol=1e-12 * np.max(np.abs(want)))
    A, B = pencil.A.toarray(), pencil.B.toarray()
    for w, z in zip(lam, Z.T):
        r = A @ z - w * (B @ z)
        assert np.linalg.norm(r) <= 1e-9 * (np.linalg.norm(A) + abs(w) * np.linalg.norm(B)) * np.linalg.norm(z)
