"""The linear problem about a Couette state between Johnson–Jackson walls: the
operator with its linearized wall conditions is the Jacobian of the nonlinear
equations and of the nonlinear wall conditions, the three discretizations
agree, and the idealized limit is the zero-flux USF."""
import numpy as np
import pytest
from numpy.polynomial import chebyshev as C

import shearband_spectral as sb
from shearband_spectral.discretization.chebyshev import chebyshev_nodes, differentiation_matrices
from shearband_spectral.equations.evaluate import linear_terms
from shearband_spectral.equations.nonlinear import right_hand_side
from shearband_spectral.equations.statement import FIELDS
from shearband_spectral.equations.walls import wall_residuals
from shearband_spectral.operators.collocation import collocation_family
from shearband_spectral.operators.ultraspherical import ultraspherical_family
from shearband_spectral.solvers.solve import rate_scale

H_STEP = 1e-30
WALLS = {"source": sb.johnson_jackson(0.5, 0.97), "sink": sb.johnson_jackson(0.5, 0.8),
         # Li & Benyahia's φ'(r): at (0.3, 0.8, 20) the slip ratio r = H|u_sl|/√(3T) is 1.8 < r* = 2.6 (the linear
         # branch; μ_w = 0.1 gives r = 6.7 > r* = 1.6, the 1/r branch)
         "li-benyahia": sb.johnson_jackson(0.5, 0.9, variable_specularity=True, mu_w=0.3),
         "li-benyahia-far": sb.johnson_jackson(0.5, 0.9, variable_specularity=True, mu_w=0.1),
         # a model per wall: no y -> -y symmetry, the per-wall rows each their own
         "pair": sb.wall_pair(sb.johnson_jackson(0.5, 0.97), sb.johnson_jackson(0.5, 0.8)),
         "idealized-pair": sb.wall_pair(sb.idealized("flux"), sb.johnson_jackson(0.5, 0.8))}


@pytest.fixture(scope="module")
def couette():
    # the operator of a declared-steady state leaves out the term ∝ its own residual (the inertia factor's
    # −ρ_φ S_E/ρ² φ'): the banded Li-Benyahia state needs N = 64 to make that round-off (drift 1.2e-11 at
    # N = 40, and the bulk rows then differ from the Jacobian by 1.9e-10 of the energy equation's size)
    return {k: sb.couette_state(0.3, 0.8, 20.0, walls=w, N=64 if k == "li-benyahia" else 40)
            for k, w in WALLS.items()}


def _rel(a, b, scale):
    return np.abs(a - b) / np.maximum(np.abs(b), 1e-3 * scale)


@pytest.mark.parametrize("kx", [0.0, 0.8])
@pytest.mark.parametrize("which", ["source", "sink", "li-benyahia", "pair"])
def test_bulk_operator_about_the_couette_state_is_the_jacobian(couette, which, kx):
    """Interior rows: the generated operator about the steady JJ state equals
    the complex-step Jacobian of the nonlinear right-hand side (a periodic x),
    each equation to 1e-10 of its own size (the complex step is exact to
    round-off; an equation of small terms is not judged on a larger one's
    scale)."""
    base = couette[which]
    ny, nx = 64, 8
    y = chebyshev_nodes(ny)
    Dy = differentiation_matrices(ny, order=1)[0]
    x = np.arange(nx) * (2 * np.pi / kx) / nx if kx else np.zeros(1)
    k = np.fft.rfftfreq(nx, d=1.0 / nx) * kx
    k[-1] = 0.0

    def dx(a):
        if not kx:
            return np.zeros_like(a)
        d = lambda r: np.fft.irfft(1j * k[None, :] * np.fft.rfft(r, axis=1), n=nx, axis=1)  # noqa: E731
        return d(np.real(a)) + 1j * d(np.imag(a))

    rng = np.random.default_rng(5)
    f = {w: rng.standard_normal(8) + 1j * rng.standard_normal(8) for w in FIELDS}
    phase = np.exp(1j * kx * x)[None, :]
    fields = {w: base.profiles[w](y)[:, None] + 1j * H_STEP * np.real(C.chebval(2 * y, f[w])[:, None] * phase)
              for w in FIELDS}
    rhs = right_hand_side(fields, dx, lambda a: Dy @ a, base.model, base.e, base.H, base.effects,
                          base.reference_usf())
    jac = {w: np.imag(rhs[w]) / H_STEP for w in FIELDS}
    lin = {w: np.zeros(y.size, dtype=complex) for w in FIELDS}
    for t in linear_terms(base):
        c = f[t.field]
        for _ in range(t.y_order):
            c = 2.0 * C.chebder(c)
        coef = t.coefficient if t.constant else t.coefficient(y)
        lin[t.equation] += coef * (1j * kx) ** t.kx_power * C.chebval(2 * y, c)
    worst = {w: np.max(np.abs(jac[w] - np.real(lin[w][:, None] * phase))) / np.max(np.abs(jac[w])) for w in FIELDS}
    assert max(worst.values()) < 1e-10, worst


@pytest.mark.parametrize("kx", [0.0, 0.8])
@pytest.mark.parametrize("family", [ultraspherical_family, collocation_family])
@pytest.mark.parametrize("which", ["source", "sink", "li-benyahia", "li-benyahia-far", "pair", "idealized-pair"])
def test_boundary_rows_are_the_jacobian_of_the_nonlinear_wall_conditions(couette, which, family, kx):
    """For a random trial vector z, each pencil's boundary rows A z equal the
    complex-step derivative of the nonlinear JJ wall residuals at the base
    state in the direction of the fields z represents (B is zero there), at
    k_x = 0 and in the streamwise family at k_x = 0.8 (the wall conditions
    hold no x-derivative: v' = 0 on the wall makes ∂v'/∂x vanish there)."""
    base = couette[which]
    fam = family(base, 32, streamwise=kx != 0)
    P = fam.pencil(kx)
    z = np.random.default_rng(9).standard_normal(P.size)
    co = P.coefficients(z[:, None])
    Az = np.asarray(P.A @ z).ravel()
    Bz = np.asarray(P.B @ z).ravel()
    off = P.offsets()
    for r in ("u", "T"):
        rows = np.arange(off[r].start, off[r].stop)[-2:]          # the two rows after the field's equation rows
        assert np.all(Bz[rows] == 0)
        for row, s in zip(rows, (-1, 1)):
            q, qy = {}, {}
            for g in FIELDS:
                cg = np.asarray(co[g])[:, 0]
                y = np.array([s / 2.0])
                b0, b1 = base.profiles[g](y)[0], base.profiles[g].derivative()(y)[0]
                q[g] = b0 + 1j * H_STEP * C.chebval(float(s), cg)
                qy[g] = b1 + 1j * H_STEP * 2.0 * C.chebval(float(s), C.chebder(cg))
            want = np.imag(wall_residuals(base.walls, base.model, base.e, base.H, s, q, qy)[r]) / H_STEP
            assert abs(Az[row] - want) <= 1e-12 * max(abs(want), np.max(np.abs(Az[rows]))), (r, s, Az[row], want)


@pytest.mark.parametrize("kx,paths,which", [(0.0, ("collocation",), "sink"), (0.7, ("collocation",), "sink"),
                                           (0.7, ("collocation", "dedalus"), "pair")])
def test_three_paths_agree_about_the_couette_state(couette, kx, paths, which):
    """The six leading modes of the other paths against ultraspherical.  Dedalus
    at k_x ≠ 0 only: its k_x ≠ 0 problem holds every k_x = 0 term and the same
    wall rows, and a second problem (its k_x = 0 real form, cross-checked on
    the USF in test_dedalus.py) would cost two more builds of ~5 s for no term
    the first lacks.  Dedalus about the state with a model per wall: with one
    model on both walls the state is mirror-symmetric, and wall rows put on
    the wrong wall would give the mirrored operator, with the same spectrum;
    only an asymmetric state tells."""
    if "dedalus" in paths:
        pytest.importorskip("dedalus")
    # Dedalus expands every variable coefficient as an NCC: its build grows with the state's degree (18 s
    # about the degree-40 state, 3 s about a degree-20 one); the paths are compared on one and the same
    # state, so the lower-degree state of the same walls checks the same rows
    base = couette[which] if "dedalus" not in paths else \
        sb.couette_state(0.3, 0.8, 20.0, walls=WALLS[which], N=20)
    lead = {m: sb.solve(base, 32, method=m, kx=kx, crosscheck=False, resolution_tol=1e-10).eigenvalues
            for m in ("ultraspherical", *paths)}
    ref = lead["ultraspherical"][:6]
    for m in paths:
        d = np.min(_rel(ref[:, None], lead[m][None, :], rate_scale(base)), axis=1)
        assert np.max(d) < 1e-9, (m, d)


def test_the_idealized_limit_is_the_zero_flux_usf():
    """JJ walls with no slip and e_w = 1 neither slip nor exchange energy: the
    base state is the USF and its spectrum, on every path, the zero-heat-flux
    USF's (the printed ∂T'/∂y = 0 differs from it by the Dufour flux)."""
    s = sb.USF(0.5, 0.6, 20.0, thermal_wall="flux")
    prof = sb.couette_state(0.5, 0.6, 20.0, walls=sb.johnson_jackson(np.inf, 1.0), N=32)
    y = np.linspace(-0.5, 0.5, 11)
    assert np.max(np.abs(prof.profiles["T"](y) - float(s.T0))) <= 1e-12 * float(s.T0)
    assert np.max(np.abs(prof.profiles["phi"](y) - 0.5)) <= 1e-12 and prof.slip == (0.0, 0.0)
    ref = sb.solve(s, 48).eigenvalues[:8]
    for m in ("ultraspherical", "collocation"):
        w = sb.solve(prof, 48, method=m, crosscheck=False).eigenvalues
        d = np.min(_rel(ref[:, None], w[None, :], rate_scale(s)), axis=1)
        assert np.max(d) < 1e-11, (m, d)


def test_a_couette_state_is_solved_with_its_walls_and_checked():
    prof = sb.couette_state(0.3, 0.8, 20.0, walls=WALLS["sink"], N=40)
    spec = sb.solve(prof, 48)
    assert spec.crosscheck_ok and spec.missing == 0
    assert "collocation" in spec.crosscheck_reference


@pytest.mark.parametrize("which", ["source", "sink", "pair"])
def test_newtons_jacobian_is_the_complex_step_jacobian_of_the_couette_residual(which):
    """The steady solver's Jacobian (interior rows from the generated linear
    operator, wall rows by the complex step) is the derivative of its residual:
    equal to the complex-step Jacobian up to the fluxes' Chebyshev tail beyond
    degree M − N, here below 1e-11 of each row's size, at the solution and at a
    point off it (the Jacobian is needed along the whole Newton path)."""
    from shearband_spectral.analysis.couette import CouetteProblem

    problem = CouetteProblem(0.3, 0.8, 20.0, 40, None, None, WALLS[which])
    z0 = problem.usf_guess()
    rng = np.random.default_rng(3)
    z = z0.copy()
    for f, size in zip(("phi", "u", "T"), (0.3, 1.0, float(problem.usf.T0))):
        n = problem.sizes[f]
        z[problem.slices[f]] += 0.02 * size * rng.standard_normal(n) * 0.6 ** np.arange(n)
    for zz in (z0, z):
        for lam in (0.3, 1.0):
            exact = problem.jacobian_complex_step(zz, lam)
            ours = problem.jacobian(zz, lam)
            rows = np.max(np.abs(ours - exact), axis=1) / np.max(np.abs(exact), axis=1)
            assert np.max(rows) < 1e-11, (lam, np.argmax(rows), np.max(rows))


def test_a_couette_state_that_reaches_the_freezing_kink_is_refused_with_the_reason():
    """Torquato's χ has a slope jump at φ_f = 0.69: a single Chebyshev domain
    across it is not spectrally accurate, so the continuation stops there and
    says why (a dense wide channel heated by rough elastic walls)."""
    with pytest.raises(sb.CouetteError, match=r"phi_f = 0\.69") as info:
        sb.couette_state(0.5, 0.6, 50.0, walls=sb.johnson_jackson(1.0, 1.0), N=48)
    assert info.value.partial.lam[-1] > 0.5


# ---- three dimensions about a sphere Couette state: w' and k_z -------------------------

SPHERE_WALLS = {"jj": sb.johnson_jackson(0.5, 0.9),
                "pair": sb.wall_pair(sb.johnson_jackson(0.5, 0.97), sb.johnson_jackson(0.5, 0.8))}


@pytest.fixture(scope="module")
def sphere_couette():
    model = sb.closure("gd99-spheres")
    # spheres freeze at φ_f = 0.494: a dilute, narrow state keeps the dense wall layer below it
    return {k: sb.couette_state(0.25, 0.6, 10.0, walls=w, model=model, N=40) for k, w in SPHERE_WALLS.items()}


def _periodic_d(k, n, axis):
    """Real-linear spectral derivative along ``axis`` over one wavelength 2π/k (0 where nothing varies)."""
    if k == 0:
        return lambda a: np.zeros_like(a)
    freq = np.fft.rfftfreq(n, d=1.0 / n) * k
    freq[-1] = 0.0
    shape = [1, 1, 1]
    shape[axis] = freq.size
    ik = 1j * freq.reshape(shape)
    d = lambda r: np.fft.irfft(ik * np.fft.rfft(r, axis=axis), n=n, axis=axis)  # noqa: E731
    return lambda a: d(np.real(a)) + 1j * d(np.imag(a))


@pytest.mark.parametrize("kx,kz", [(0.0, 0.8), (0.6, 0.8)])
@pytest.mark.parametrize("which", ["jj", "pair"])
def test_three_dimensional_operator_about_a_sphere_couette_state_is_the_jacobian(sphere_couette, which, kx, kz):
    """With w' and k_z (d = 3): the generated operator about the non-uniform
    Couette state equals the complex-step Jacobian of the nonlinear
    three-dimensional equations on a Chebyshev × Fourier(x) × Fourier(z)
    grid, each equation to 1e-10 of its own size."""
    from shearband_spectral.equations.statement import FIELDS_3D
    base = sphere_couette[which]
    ny, n = 64, 8
    y = chebyshev_nodes(ny)
    Dy = differentiation_matrices(ny, order=1)[0]
    nx, nz = (n if kx else 1), n
    x = np.arange(nx) * (2 * np.pi / kx) / nx if kx else np.zeros(1)
    z = np.arange(nz) * (2 * np.pi / kz) / nz
    phase = np.exp(1j * kx * x)[None, :, None] * np.exp(1j * kz * z)[None, None, :]
    rng = np.random.default_rng(7)
    f = {w: rng.standard_normal(8) + 1j * rng.standard_normal(8) for w in FIELDS_3D}
    b = {w: base.profiles[w](y) if w != "w" else 0 * y for w in FIELDS_3D}
    fields = {w: b[w][:, None, None] + 1j * H_STEP * np.real(C.chebval(2 * y, f[w])[:, None, None] * phase)
              for w in FIELDS_3D}
    dy = lambda a: np.einsum("ij,jkl->ikl", Dy, a)  # noqa: E731
    rhs = right_hand_side(fields, _periodic_d(kx, nx, 1), dy, base.model, base.e, base.H, base.effects,
                          base.reference_usf(), dz=_periodic_d(kz, nz, 2))
    jac = {w: np.imag(rhs[w]) / H_STEP for w in FIELDS_3D}
    lin = {w: np.zeros(y.size, dtype=complex) for w in FIELDS_3D}
    for t in linear_terms(base, spanwise=True):
        c = f[t.field]
        for _ in range(t.y_order):
            c = 2.0 * C.chebder(c)
        coef = t.coefficient if t.constant else t.coefficient(y)
        lin[t.equation] += coef * (1j * kx) ** t.kx_power * (1j * kz) ** t.kz_power * C.chebval(2 * y, c)
    worst = {w: np.max(np.abs(jac[w] - np.real(lin[w][:, None, None] * phase))) / np.max(np.abs(jac[w]))
             for w in FIELDS_3D}
    assert max(worst.values()) < 1e-10, worst


@pytest.mark.parametrize("which", ["jj", "pair"])
def test_spanwise_wall_rows_are_the_jacobian_of_the_nonlinear_wall_conditions(sphere_couette, which):
    """At (k_x, k_z) = (0.6, 0.8) both families' boundary rows of u', w' and T'
    equal the complex-step derivative of the nonlinear JJ wall residuals (w
    included: f2 w_y + s H φ' B w) at the base state, for a random trial
    vector; the paths agree on the leading modes to 1e-9."""
    base = sphere_couette[which]
    for family in (ultraspherical_family, collocation_family):
        fam = family(base, 32, streamwise=True, spanwise=True)
        P = fam.pencil(0.6, kz=0.8)
        zvec = np.random.default_rng(9).standard_normal(P.size)
        co = P.coefficients(zvec[:, None])
        Az = np.asarray(P.A @ zvec).ravel()
        Bz = np.asarray(P.B @ zvec).ravel()
        off = P.offsets()
        for r in ("u", "w", "T"):
            rows = np.arange(off[r].start, off[r].stop)[-2:]
            assert np.all(Bz[rows] == 0)
            for row, s in zip(rows, (-1, 1)):
                q, qy = {}, {}
                yy = np.array([s / 2.0])
                for g in ("phi", "u", "v", "w", "T"):
                    cg = np.asarray(co[g])[:, 0]
                    b0 = base.profiles[g](yy)[0] if g != "w" else 0.0
                    b1 = base.profiles[g].derivative()(yy)[0] if g != "w" else 0.0
                    q[g] = b0 + 1j * H_STEP * C.chebval(float(s), cg)
                    qy[g] = b1 + 1j * H_STEP * 2.0 * C.chebval(float(s), C.chebder(cg))
                want = np.imag(wall_residuals(base.walls, base.model, base.e, base.H, s, q, qy)[r]) / H_STEP
                assert abs(Az[row] - want) <= 1e-12 * max(abs(want), np.max(np.abs(Az[rows]))), (r, s, Az[row], want)
    a = sb.solve(base, 42, kx=0.6, kz=0.8, crosscheck=False).eigenvalues[:6]
    c = sb.solve(base, 42, kx=0.6, kz=0.8, method="collocation", crosscheck=False).eigenvalues
    d = np.min(_rel(a[:, None], c[None, :], rate_scale(base)), axis=1)
    assert np.max(d) < 1e-9, d
