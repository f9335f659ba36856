"""Three-dimensional perturbations of sheared spheres: q'(y) exp(i k_x x + i k_z z + ω t)
with the spanwise velocity w'.

Checked against what does not share the wall-bounded code: the exact reduction
L1(β, k_z) of stress-free spanwise walls and the wall modes of the boundary
determinant, the in-plane operator at k_z = 0, perturbation theory in k_z,
the symmetries of the USF, and the three discretizations against each other.
(The operator itself is the Jacobian of the nonlinear 3-D equations:
tests/test_linearization.py.)"""
import numpy as np
import pytest
import scipy.linalg as sla

import shearband_spectral as sb
from shearband_spectral.operators.collocation import collocation_family
from shearband_spectral.operators.reduced import spanwise_eigenvalues, spanwise_matrix
from shearband_spectral.operators.ultraspherical import ultraspherical_family
from shearband_spectral.solvers.eig import _equilibrated, dense_eigs
from shearband_spectral.solvers.solve import critical_layer_N, rate_scale

SPHERE = ("gd99-spheres", 0.4, 0.6, 20.0)


def _state(model=SPHERE[0], phi=SPHERE[1], e=SPHERE[2], H=SPHERE[3], **kw):
    return sb.USF(phi, e, H, model=model, **kw)


def _all(family, kx, kz, sigma=1e-4):
    lam, _ = dense_eigs(family.pencil(kx, kz), sigma)
    return lam[np.argsort(-lam.real)]


def _rel(a, b, scale):
    return np.abs(a - b) / np.maximum(np.abs(b), 1e-3 * scale)


def _dense(P):
    return (P.A.toarray(), P.B.toarray()) if P.sparse else (np.asarray(P.A), np.asarray(P.B))


def _error_bounds(A, B, sigma):
    """(ω, first-order error bound) of every eigenvalue of the shift-invert
    solve ``solvers.eig.dense_eigs`` does on an equilibrated pencil (A, B),
    from its two backward-stable steps (LAPACK Users' Guide, sec. 4.8):
    the LU of M = A − σB (backward error ε‖M‖₂) moves ω by at most
    ε‖M‖₂‖ŷ‖‖x‖/|ŷᴴBx| (x, ŷ the pencil's right and left eigenvectors), and
    QR on W = M⁻¹B moves ν = 1/(ω − σ) by at most ε‖W‖₂/s, s = |yᴴx|/(‖x‖‖y‖)
    with W's left eigenvector y, that is ω by ε‖W‖₂/(s|ν|²)."""
    M = A - sigma * B
    W = np.linalg.solve(M, B)
    nu, VL, VR = sla.eig(W, left=True, right=True)
    keep = nu != 0
    nu, VL, VR = nu[keep], VL[:, keep], VR[:, keep]
    nx, ny = np.linalg.norm(VR, axis=0), np.linalg.norm(VL, axis=0)
    s = np.abs(np.sum(VL.conj() * VR, axis=0)) / (nx * ny)
    Y = np.linalg.solve(M.conj().T, VL)                          # ŷᴴ = yᴴM⁻¹: the pencil's left vectors
    lu = np.linalg.norm(M, 2) * np.linalg.norm(Y, axis=0) * nx / np.abs(np.sum(Y.conj() * (B @ VR), axis=0))
    eps = np.finfo(float).eps
    return sigma + 1.0 / nu, eps * (lu + np.linalg.norm(W, 2) / (s * np.abs(nu) ** 2))


def _rows_equilibrated(A, B):
    big = np.maximum(np.abs(A).max(axis=1), np.abs(B).max(axis=1))
    return A / big[:, None], B / big[:, None]


@pytest.mark.parametrize("method", ["ultraspherical", "collocation"])
@pytest.mark.parametrize("kx", [0.0, 0.8])
def test_kz_zero_is_the_in_plane_spectrum_plus_the_decoupled_w_modes(kx, method):
    """At k_z = 0 the spanwise pencil is the in-plane pencil (φ' unconstrained,
    as at k_z ≠ 0) and its own w'-block, uncoupled — bit for bit, so the
    spectra are the same mathematically.  What two eigen-solves of pencils of
    sizes 5N and 4N (equilibrated and factorized apart) can then differ by is
    each one's round-off, bounded per eigenvalue by ε times its condition
    number (``_error_bounds``): the 24 least stable in-plane eigenvalues, and
    the w'-block's 8, agree within the sum of the two solves' bounds plus a
    few ulps of their size.  Measured: at most 5 % of that on either path
    (collocation's leading mode needs the LU term: its dense, N⁴-conditioned
    factorization, not the QR, is what moves it).  A flat 1e-13 holds for
    the leading modes only: the most sensitive of the 24, ω ≈ −0.17 ± 0.79i
    at k_x = 0, far from the shift, are bounded by ~1e-10 relative and differ
    by 1.8e-13 (ultraspherical) and 1e-12 (collocation)."""
    s = _state()
    N = 40
    family = {"ultraspherical": ultraspherical_family, "collocation": collocation_family}[method]
    P3 = family(s, N, streamwise=True, spanwise=True).pencil(kx, 0.0)
    P2 = family(s, N, streamwise=True).pencil(kx, 0.0)
    sl = P3.offsets()
    plane_rows = np.concatenate([np.arange(sl[f].start, sl[f].stop) for f in P2.fields])
    w_rows = np.arange(sl["w"].start, sl["w"].stop)
    (A3, B3), (A2, B2) = _dense(P3), _dense(P2)
    for M3, M2 in ((A3, A2), (B3, B2)):
        assert np.array_equal(M3[np.ix_(plane_rows, plane_rows)], M2)        # the in-plane operator, exactly
        assert not np.any(M3[np.ix_(plane_rows, w_rows)]) and not np.any(M3[np.ix_(w_rows, plane_rows)])
    sigma = 1e-4
    scale = rate_scale(s)
    eps = np.finfo(float).eps
    bounds = {n: _error_bounds(*[m.toarray() for m in _equilibrated(P)[:2]], sigma) for n, P in (("3", P3), ("2", P2))}
    w_block = _error_bounds(*_rows_equilibrated(A3[np.ix_(w_rows, w_rows)], B3[np.ix_(w_rows, w_rows)]), sigma)
    got = dense_eigs(P3, sigma)[0]
    plane = dense_eigs(P2, sigma)[0]
    plane = plane[np.argsort(-plane.real)][:24]
    w_top = np.argsort(-w_block[0].real)[:8]

    def bound_of(which, lam):
        om, err = which
        return err[np.argmin(np.abs(om[None, :] - lam[:, None]), axis=1)]

    for want, own in ((plane, bound_of(bounds["2"], plane)), (w_block[0][w_top], w_block[1][w_top])):
        j = np.argmin(np.abs(got[None, :] - want[:, None]), axis=1)
        bound = own + bound_of(bounds["3"], got[j]) + 4 * eps * np.maximum(np.abs(want), 1e-3 * scale)
        assert np.all(np.abs(got[j] - want) <= bound), np.max(np.abs(got[j] - want) / bound)
    assert got.size == P3.size


@pytest.mark.parametrize("thermal_wall", ["neumann", "flux"])
@pytest.mark.parametrize("method", ["ultraspherical", "collocation", "dedalus"])
@pytest.mark.parametrize("model, phi, e, H, kz", [("gd99-spheres", 0.4, 0.6, 20.0, 1.0),
                                                  ("lun-spheres", 0.05, 0.9, 40.0, 2.5)])
def test_stress_free_spanwise_walls_give_exactly_L1_beta_kz_and_the_wall_modes(method, thermal_wall, model, phi,
                                                                                 e, H, kz):
    """k_x = 0, stress-free spanwise walls: every eigenvalue a path resolves
    to 1e-10 (N against N_check) is an eigenvalue of the 5 × 5 L1(β, k_z) or a
    wall mode of the boundary determinant, to 1e-10; none of the exact modes
    less stable than the leading one is missing."""
    if method == "dedalus":
        pytest.importorskip("dedalus")
    s = _state(model, phi, e, H, spanwise_wall="stress-free", thermal_wall=thermal_wall)
    spec = sb.solve(s, 64, method=method, kz=kz, resolution_tol=1e-10)
    assert spec.crosscheck_ok and spec.missing == 0
    assert len(spec) > 40
    assert set(np.asarray(spec.family)) <= {"L1", "wall"}
    assert np.max(spec.relative_difference) <= 1e-10
    # an independent count: the exact members of the resolved range are all there
    top_beta = int(np.max(spec.beta))
    exact = np.concatenate([spanwise_eigenvalues(s, b, kz) for b in range(top_beta // 2)])
    exact = exact[~np.isnan(exact)]
    exact = exact[exact.real > spec.eigenvalues.real.min()]
    near = np.min(_rel(exact[:, None], spec.eigenvalues[None, :], rate_scale(s)), axis=1)
    assert np.all(near <= 1e-9), np.sort(near)[-4:]


def test_the_spanwise_reduction_needs_stress_free_walls():
    with pytest.raises(ValueError, match="stress-free"):
        spanwise_matrix(_state(), 1, 1.0)
    # and it reduces to L1 (eq. Qmat) at k_z = 0, w' decoupled
    s = _state(spanwise_wall="stress-free")
    L5 = spanwise_matrix(s, 3, 0.0)
    L4 = sb.reduced_matrix(s, 3)
    keep = [0, 1, 2, 4]
    np.testing.assert_allclose(L5[np.ix_(keep, keep)], L4, rtol=0, atol=1e-15 * np.max(np.abs(L4)))
    assert np.all(L5[3, keep] == 0) and np.all(L5[keep, 3] == 0)


def test_no_slip_spectrum_tends_to_the_in_plane_one_as_second_order_perturbation_theory():
    """No-slip spanwise walls (no reduction exists): the leading eigenvalue at
    small k_z is λ0 + λ2 k_z², λ2 from the k_z = 0 left and right eigenvectors
    (A(k_z) = A0 + (ik_z)A1 + (ik_z)²A2; λ1 = 0 by the z-reflection symmetry)."""
    s = _state()
    fam = ultraspherical_family(s, 40, streamwise=True, spanwise=True)
    A0 = fam.parts[(0, 0)].toarray()
    A1 = fam.parts[(0, 1)].toarray()
    A2 = fam.parts[(0, 2)].toarray()
    B = fam.B.toarray()
    lam, VL, VR = sla.eig(A0, B, left=True, right=True)
    i = int(np.argmax(lam.real))              # the in-plane banding mode: simple, isolated
    l0, x, y = lam[i], VR[:, i], VL[:, i]
    yBx = y.conj() @ B @ x
    l1 = (y.conj() @ (1j * A1) @ x) / yBx
    assert abs(l1) <= 1e-10 * np.linalg.norm(A1, 2) * np.linalg.norm(x) * np.linalg.norm(y) / abs(yBx)
    # first-order correction of the vector: (A0 − λ0 B) x1 = −(i A1) x, x1 ⟂ y in the B-inner product
    M = A0 - l0 * B
    rhs = -(1j * A1) @ x
    bordered = np.block([[M, (B @ x)[:, None]], [(y.conj() @ B)[None, :], np.zeros((1, 1))]])
    x1 = np.linalg.solve(bordered, np.concatenate([rhs, [0.0]]))[:-1]
    l2 = (y.conj() @ ((1j) ** 2 * A2 @ x + (1j * A1) @ x1)) / yBx
    err = []
    for kz in (1e-2, 3e-2):
        w = _all(fam, 0.0, kz)
        got = w[np.argmin(np.abs(w - (l0 + l2 * kz**2)))]
        err.append(abs(got - (l0 + l2 * kz**2)))
        assert err[-1] <= 1e-5 * abs(l0), (kz, got, l0, l2)
        assert err[-1] <= 1e-2 * abs(l2) * kz**2           # the k_z² term is right, not just small
    # what is left is the fourth-order term (odd orders vanish): 3⁴ = 81 times larger at 3 k_z
    assert 40 < err[1] / err[0] < 160, err


@pytest.mark.parametrize("kx, kz", [(0.0, 1.3), (0.6, 1.1)])
def test_symmetries_of_the_spectrum(kx, kz):
    """z → −z: the spectrum at −k_z is the one at k_z; conjugation: at
    (−k_x, −k_z) it is the complex conjugate; the inversion (x, y, z) → (−x,
    −y, −z) gives each pencil a real form (eigenvalues real or in conjugate
    pairs)."""
    s = _state()
    fam = collocation_family(s, 36, streamwise=True, spanwise=True)     # no real form used: an honest test
    scale = rate_scale(s)
    base = _all(fam, kx, kz)[:30]
    for other, conj in (((kx, -kz), False), ((-kx, -kz), True), ((-kx, kz), True)):
        w = _all(fam, *other)
        w = np.conj(w) if conj else w
        assert np.max(np.min(_rel(base[:, None], w[None, :], scale), axis=1)) < 1e-11, other
    assert np.max(np.min(_rel(base[:, None], np.conj(base)[None, :], scale), axis=1)) < 1e-11


@pytest.mark.parametrize("model, phi, e, H, kx, kz", [
    ("gd99-spheres", 0.4, 0.6, 20.0, 0.7, 1.3),       # dense
    ("lun-spheres", 0.03, 0.9, 30.0, 0.5, 2.0),       # dilute
    ("gdl-spheres", 0.5, 0.7, 100.0, 0.1, 0.8),       # wide channel
])
def test_three_paths_agree_on_the_six_leading_eigenvalues_at_oblique_wavevectors(model, phi, e, H, kx, kz):
    pytest.importorskip("dedalus")
    s = _state(model, phi, e, H)
    N = max(48, 8 * int(np.ceil(1.3 * critical_layer_N(s, kx, kz) / 8)))
    # modes each path resolves to 1e-10 (N against N_check): their differences are then the paths' own.
    # The grid is the one on which the first path resolves its six leading modes (no note of a mode left
    # out between them), so that every path is asked for the same, resolvable, set.
    for _ in range(4):
        first = sb.solve(s, N, kx=kx, kz=kz, crosscheck=False, resolution_tol=1e-10)
        if first.N == N and not any("left out" in n for n in first.notes):
            break
        N = int(1.5 * max(N, first.N))
    else:
        first = None
    # once the loop stopped at N, ``first`` is the ultraspherical (default) solve at N with these options:
    # it is not solved twice
    methods = ("ultraspherical", "collocation", "dedalus")
    lead = {m: (first.eigenvalues if m == "ultraspherical" and first is not None else
                sb.solve(s, N, method=m, kx=kx, kz=kz, crosscheck=False, resolution_tol=1e-10).eigenvalues)
            for m in methods}
    # both ways round: each path's six leading eigenvalues are among every other path's resolved ones (a mode
    # one path finds and another misses fails in one of the two directions)
    for a in lead:
        assert lead[a].size >= 6, (a, lead[a].size)
        for b in lead:
            if a != b:
                d = np.min(_rel(lead[a][:6, None], lead[b][None, :], rate_scale(s)), axis=1)
                assert np.max(d) < 1e-9, (a, b, d)


def test_bad_wavevectors_are_refused_with_clear_errors():
    s = _state()
    for bad in (np.nan, np.inf, "1"):
        with pytest.raises(ValueError, match="kz"):
            sb.solve(s, 48, kz=bad)
    with pytest.raises(ValueError, match="need d = 3"):
        sb.solve(sb.USF(0.5, 0.6, 20), 48, kz=1.0)
    with pytest.raises(ValueError, match=r"N >= \d+"):
        sb.solve(s, 24, kz=40.0)
    with pytest.raises(ValueError, match="spanwise_wall"):
        _state(spanwise_wall="slip")


# ---- the analyses ------------------------------------------------------------------------

def test_spanwise_supremum_with_stress_free_walls_is_the_exact_one_over_beta():
    """Stress-free spanwise walls: spanwise_dominant uses L1(β, k_z) (no grid);
    the same supremum from the wall-bounded solve at its k_z agrees."""
    from shearband_spectral.analysis.three_d import spanwise_dominant
    s = _state("gd99-spheres", 0.1, 0.6, 10.0, spanwise_wall="stress-free")
    r = spanwise_dominant(s, kz_max=4.0, n_kz=16)
    assert r.exact and r.kind == "spanwise banding" and r.omega.real > 0 > r.banding.omega.real
    spec = sb.solve(s, 64, kz=r.kz)
    assert abs(spec.eigenvalues[0] - r.omega) <= 1e-9 * abs(r.omega)
    # a maximum: a little off the polished k_z the growth is smaller
    for dk in (-1e-3, 1e-3):
        assert sb.solve(s, 64, kz=r.kz + dk).eigenvalues[0].real < r.omega.real


def test_wavevector_supremum_finds_the_spanwise_winner_and_checks_it():
    """A dilute narrow sphere channel: a spanwise (vorticity-direction) density
    band grows while gradient banding decays; the (k_x, k_z) supremum is on
    the k_x = 0 axis, its checked solve passes, and no grid point beats it."""
    from shearband_spectral.analysis.three_d import wavevector_dominant
    s = _state("gd99-spheres", 0.1, 0.6, 10.0)
    r = wavevector_dominant(s, kx_max=2.0, kz_max=3.0, n_kx=6, n_kz=8)
    assert r.kind == "spanwise banding" and r.kx == 0 and r.kz > 0
    assert r.spectrum is not None and r.spectrum.crosscheck_ok and not r.notes
    assert np.nanmax(r.growth) <= r.omega.real * (1 + 1e-9)
    assert r.omega.real > 0 > r.banding.omega.real


def test_classify_names_every_corner_of_wavevector_space():
    from shearband_spectral.analysis.three_d import classify_wavevector
    assert classify_wavevector(0, 0, 1e-3) == "gradient banding"
    assert classify_wavevector(0, 1, 1e-3) == "spanwise banding"
    assert classify_wavevector(1, 0, 1e-3 + 0j) == "streamwise stationary"
    assert classify_wavevector(1, 0, 1e-3 + 0.1j) == "streamwise travelling"
    assert classify_wavevector(1, 1, 1e-3 + 0.1j) == "oblique travelling"
    assert classify_wavevector(1, 1, -1e-3) == "stable"


def test_no_slip_spanwise_walls_move_the_wall_modes_as_kz_squared():
    """With no-slip spanwise walls the boundary determinant does not factorize
    (docs/three_d.md): the double wall mode ω_w of the plane is no eigenvalue
    at k_z ≠ 0 — its even and odd members move, by the z-reflection as
    k_z² (first order vanishes), so from k_z = 0.1 to 0.3 nine times (the
    fourth-order remainder measured 2 %); resolved (N = 56 against 72)."""
    from shearband_spectral.operators.wall_modes import momentum_degeneracy_rate
    s = _state()
    ww = complex(momentum_degeneracy_rate(s))
    shifts = {}
    for N in (56, 72):             # the shifts converge at N = 56 (N = 40 is 2 % off)
        fam = ultraspherical_family(s, N, streamwise=True, spanwise=True)
        for kz in (0.1, 0.3):
            lam = dense_eigs(fam.pencil(0.0, kz), ww)[0]
            shifts[N, kz] = np.sort(np.abs(lam[np.argsort(np.abs(lam - ww))[:2]] - ww)) / abs(ww)
    np.testing.assert_allclose(shifts[56, 0.1], shifts[72, 0.1], rtol=1e-6)
    np.testing.assert_allclose(shifts[56, 0.3], shifts[72, 0.3], rtol=1e-6)
    assert np.all(shifts[56, 0.1] > 1e-6)                  # moved: far above round-off (4e-15 stress-free)
    ratio = shifts[56, 0.3] / shifts[56, 0.1]
    assert np.all((8.5 < ratio) & (ratio < 9.8)), ratio


def test_spanwise_supremum_with_no_slip_walls_flags_the_edge_and_finds_the_interior_maximum():
    """Dilute wide channel, no-slip spanwise walls: over k_z ≤ 2.5 the growth
    still rises at the end, so the result is flagged (edge, a note) and is no
    supremum; over k_z ≤ 5 the maximum is interior, larger, checked, and a
    maximum of the wall-bounded solve (less growth on either side)."""
    from shearband_spectral.analysis.three_d import spanwise_dominant
    s = _state("gd99-spheres", 0.05, 0.6, 40.0)
    short = spanwise_dominant(s, kz_max=2.5, n_kz=4, check=False)
    assert short.edge and short.kz == 2.5 and any("edge" in n for n in short.notes)
    assert short.summary()["edge"] is True
    wide = spanwise_dominant(s, kz_max=5.0, n_kz=4)
    assert not wide.edge and 2.5 < wide.kz < 5.0 and wide.omega.real > short.omega.real
    assert wide.kind == "spanwise banding" and wide.spectrum.crosscheck_ok
    for dk in (-1e-2, 1e-2):
        near = sb.solve(s, wide.N, kz=wide.kz + dk, k=4, target=wide.omega, crosscheck=False).eigenvalues
        assert near[0].real < wide.omega.real


@pytest.mark.parametrize("analysis", ["wavevector_dominant", "spanwise_dominant"])
def test_an_explicit_N_below_the_minimum_is_refused_with_the_minimum(analysis):
    from shearband_spectral.analysis import three_d
    from shearband_spectral.analysis.three_d_grid import minimum_wavevector_N
    s = _state("gd99-spheres", 0.05, 0.6, 40.0)
    need = minimum_wavevector_N(s, 0.0 if analysis == "spanwise_dominant" else 3.0, 3.0)
    with pytest.raises(ValueError, match=rf"N=20 is too small .* need N >= {need}"):
        getattr(three_d, analysis)(s, **({"kz_max": 3.0} if analysis == "spanwise_dominant" else {}), N=20)


@pytest.mark.parametrize("wall", ["no-slip", "stress-free"])
def test_spanwise_growth_map_is_the_leading_mode_of_the_wall_bounded_solve(wall):
    """Each point of the (k_z, H) map is the leading eigenvalue of ``solve``
    at that k_z (its own resolution check and cross-check, a code path the
    map does not use); k_z = 0 is the exact banding mode.  With stress-free
    walls the map is the exact L1(β, k_z) and ``solve`` the wall-bounded
    operator: they agree to the resolution tolerance."""
    from shearband_spectral.analysis.three_d import spanwise_growth_map
    H, kz = [10.0, 20.0], [0.0, 1.2]
    g, f, ok = spanwise_growth_map(0.1, 0.6, H, kz, "gd99-spheres", wall, N=48)
    assert g.shape == (2, 2) and ok.all()
    for j, h in enumerate(H):
        s = _state("gd99-spheres", 0.1, 0.6, h, spanwise_wall=wall)
        assert g[0, j] == sb.dominant(s).omega.real
        for i in (1,):
            lead = sb.solve(s, 48, kz=kz[i], crosscheck=False).eigenvalues[0]
            assert abs(complex(g[i, j], f[i, j]) - lead) <= 1e-9 * max(abs(lead), 1e-3 * rate_scale(s)), (h, kz[i])


def test_mode_slices_are_the_eigenfunction_on_the_two_planes():
    """A spanwise mode (k_x = 0) does not vary along x and is one wavelength of
    Re[q(y) exp(2πi s)] along z: its (x, y) slice is the real profile at
    every x, its (z, y) slice the profile at phase s (real part at s = 0,
    minus the imaginary part at s = 1/4); max |φ'| = 1."""
    from shearband_spectral.analysis.three_d import mode_slices
    s = _state()
    spec = sb.solve(s, 48, kz=1.0)
    n = 64
    sl = mode_slices(spec, 0, n)
    ef = spec.eigenfunction(0)(sl["y"])
    big = np.max(np.abs(ef["phi"]))
    assert set(sl["xy"]) == set(sl["zy"]) == set(ef) and "w" in ef
    for name, v in ef.items():
        xy, zy = sl["xy"][name], sl["zy"][name]
        assert xy.shape == zy.shape == (n, n)
        np.testing.assert_allclose(xy, np.repeat(np.real(v)[:, None] / big, n, axis=1), rtol=0, atol=1e-14)
        np.testing.assert_allclose(zy[:, 0], np.real(v) / big, rtol=0, atol=1e-14)
        q = n // 4                        # s = q/(n - 1): the phase 2πs, not exactly π/2 on this grid
        np.testing.assert_allclose(zy[:, q], np.real(v * np.exp(2j * np.pi * sl["s"][q])) / big, rtol=0, atol=1e-14)
        np.testing.assert_allclose(zy[:, -1], zy[:, 0], rtol=0, atol=1e-13)      # one wavelength
    # max |φ'| = 1 over the slice up to the phase sampling: cos(π/(n − 1)) at worst
    assert np.cos(np.pi / (n - 1)) - 1e-12 <= np.max(np.abs(sl["zy"]["phi"])) <= 1 + 1e-14
