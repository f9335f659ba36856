"""The Dedalus form of eq. Loperator: a third, independent
discretization that must agree with L1 and with our ultraspherical solve,
have a clean spectrum (no ω = 0), reuse its problem across states, stay quiet
and keep Dedalus an optional, lazily imported dependency."""
import itertools
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import shearband_spectral as sb
from shearband_spectral.operators import dedalus_form as df
from shearband_spectral.equations.evaluate import linear_terms
from shearband_spectral.operators.ultraspherical import ultraspherical_pencil
from shearband_spectral.solvers.eig import dense_eigs

TOL = 1e-9


def l1_spectrum(state, beta_max=400):
    w = np.concatenate([sb.reduced_eigenvalues(state, b) for b in range(1, beta_max)]
                       + [sb.homogeneous_modes(state)[-1:]])
    return w[np.lexsort((-w.imag, -w.real))]


def worst_match(got, ref, n=6):
    """Largest relative distance from each of the n leading ``ref`` to the
    nearest ``got`` (a conjugate pair's order is a matter of round-off)."""
    ref = np.asarray(ref)[:n]
    d = np.min(np.abs(ref[:, None] - np.asarray(got)[None, :]), axis=1)
    return float(np.max(d / np.abs(ref)))


# ---------------------------------------------------------------- agreement

@pytest.mark.dedalus
@pytest.mark.parametrize("state, N", [((0.5, 0.6, 20), 48),     # easy
                                      ((0.3, 0.6, 20), 48),     # stable
                                      ((0.81, 0.6, 50), 64)])   # near close packing
def test_six_leading_agree_with_L1_and_ultraspherical(state, N):
    s = sb.USF(*state)
    ref = l1_spectrum(s)
    with warnings.catch_warnings():
        warnings.simplefilter("error", sb.CrossCheckWarning)
        ded = sb.solve(s, N, method="dedalus")
    us = sb.solve(s, N, method="ultraspherical")
    assert ded.crosscheck_ok and ded.crosscheck < TOL
    assert worst_match(ded.eigenvalues, ref) < TOL
    assert worst_match(ded.eigenvalues, us.eigenvalues[:6]) < TOL
    assert worst_match(us.eigenvalues, ded.eigenvalues[:6]) < TOL
    assert sorted(ded.beta[:6]) == sorted(us.beta[:6])
    assert np.all(ded.purity[:6] > 1 - 1e-9)


@pytest.mark.dedalus
def test_large_channel_sparse_targeted_at_L1_dominant():
    s = sb.USF(0.6, 0.9, 1000)
    dom = sb.dominant(s)
    assert dom.beta == 22
    with warnings.catch_warnings():
        warnings.simplefilter("error", sb.CrossCheckWarning)
        ded = sb.solve(s, 96, method="dedalus-sparse", k=6, target=dom.omega.real)
    us = sb.solve(s, 96, method="ultraspherical")
    ref = l1_spectrum(s)
    assert len(ded) == 6 and ded.crosscheck < TOL
    assert ded.beta[0] == 22 and ded.leading == pytest.approx(dom.omega, rel=TOL)
    assert worst_match(ded.eigenvalues, ref) < TOL
    assert worst_match(ded.eigenvalues, us.eigenvalues[:6]) < TOL
    assert sorted(ded.beta) == [20, 21, 22, 23, 24, 25]


# ------------------------------------------------------------ clean spectrum

@pytest.mark.dedalus
def test_stable_state_dominant_is_L1_not_zero():
    s = sb.USF(0.3, 0.6, 20)
    dom = sb.dominant(s)[0]
    assert dom.real == pytest.approx(-0.0046256, abs=5e-7)
    a30 = sb.dispersion_parts(s, 1)["a30"]
    _, lam, _ = df.dedalus_eigs(s, 48)            # every finite eigenvalue
    assert lam.size == 4 * 48 - 5
    assert np.min(np.abs(lam)) > 1e-9 * a30
    assert lam[np.argmax(lam.real)] == pytest.approx(dom, rel=TOL)
    spec = sb.solve(s, 48, method="dedalus")
    assert spec.leading == pytest.approx(dom, rel=TOL)
    assert np.min(np.abs(spec.eigenvalues)) > 1e-9 * a30


@pytest.mark.dedalus
def test_naive_equal_order_problem_has_the_two_zero_modes():
    """The reason for the gauge and the lower-degree density: without them
    Dedalus returns ω = 0 twice (mean-density and spurious density modes)."""
    s = sb.USF(0.3, 0.6, 20)
    a30 = sb.dispersion_parts(s, 1)["a30"]
    naive = df.DedalusForm(32, linear_terms(s), naive=True)
    naive.set_state(s)
    lam, _ = naive.eigs_dense(algorithm="qz")
    assert np.count_nonzero(np.abs(lam) < 1e-9 * a30) == 2
    _, clean, _ = df.dedalus_eigs(s, 32)
    assert np.count_nonzero(np.abs(clean) < 1e-9 * a30) == 0


@pytest.mark.dedalus
def test_qz_path_is_solve_dense_and_agrees_less_tightly():
    s = sb.USF(0.5, 0.6, 20)
    form = df.dedalus_form(s, 48)
    lam_qz, _ = form.eigs_dense(algorithm="qz")
    lam_si, _ = form.eigs_dense()
    assert lam_qz.size == lam_si.size == 4 * 48 - 5
    ref = l1_spectrum(s)
    assert worst_match(lam_si, ref) < 1e-11
    assert worst_match(lam_qz, ref) < 1e-8       # QZ's backward error is relative to ‖L‖ ~ N^4


# ---------------------------------------------------------- physics switches

@pytest.mark.dedalus
def test_effect_switch_removes_the_term_from_the_problem():
    on = sb.USF(0.5, 0.6, 20)
    off = sb.USF(0.5, 0.6, 20, effects={"dufour": False})
    names = lambda form: {sig[0] for sig in form.params}   # noqa: E731
    assert "dufour" not in names(df.dedalus_form(off, 40)) and "dufour" in names(df.dedalus_form(on, 40))
    spec = sb.solve(off, 40, method="dedalus")
    assert spec.crosscheck < TOL        # against L1 without μ
    assert abs(spec.leading - sb.solve(on, 40, method="dedalus").leading) > 1e-6


@pytest.mark.dedalus
@pytest.mark.parametrize("switches", list(itertools.product([True, False], repeat=len(sb.EFFECT_NAMES))),
                         ids=lambda c: "".join("1" if x else "0" for x in c))
def test_every_effect_combination_matches_ultraspherical_pencil(switches):
    """Same pencil row for row: the slowest 12 eigenvalues of the raw
    spectra agree to round-off, and so does their number."""
    s = sb.USF(0.5, 0.6, 20, effects=dict(zip(sb.EFFECT_NAMES, switches)))
    _, lam, _ = df.dedalus_eigs(s, 32)
    ref, _ = dense_eigs(ultraspherical_pencil(s, 32), 0.0)
    assert lam.size == ref.size == 4 * 32 - 5
    slow = ref[np.argsort(np.abs(ref))][:12]
    assert worst_match(lam, slow, 12) < 1e-11


# ------------------------------------------------------------------ reuse

@pytest.mark.dedalus
def test_cached_problem_is_reused_and_matches_fresh_builds():
    s1, s2 = sb.USF(0.5, 0.6, 20), sb.USF(0.3, 0.7, 35)
    N = 40
    df.clear_cache()
    _, a1, _ = df.dedalus_eigs(s1, N)
    form = df.dedalus_form(s1, N)
    _, a2, _ = df.dedalus_eigs(s2, N)
    assert df.dedalus_form(s2, N) is form            # one problem, new parameter values
    _, a1_again, _ = df.dedalus_eigs(s1, N)
    for s, got in ((s1, a1), (s2, a2), (s1, a1_again)):
        fresh = df.DedalusForm(N, linear_terms(s))
        fresh.set_state(s)
        want, _ = fresh.eigs_dense()
        assert got.size == want.size
        np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(want), rtol=1e-12, atol=0)
    assert worst_match(a2, l1_spectrum(s2)) < TOL and worst_match(a2, a1) > 1e-3


# --------------------------------------------------------------- real space

@pytest.mark.dedalus
def test_evaluate_reproduces_known_polynomials():
    s = sb.USF(0.5, 0.6, 20)
    form = df.dedalus_form(s, 24)
    funcs = {"phi": lambda y: 3 * y ** 5 - y ** 2 + 0.25, "u": lambda y: y ** 7 - 2 * y,
             "v": lambda y: 1 - 4 * y ** 2, "T": lambda y: 5 * y ** 3 + 1j * y ** 8}
    for var in form.solver.state:
        var["c"] = 0
    for name, fn in funcs.items():
        fld = form.fields[name]
        y = np.real(form.dist.local_grid(fld.domain.bases[0])).ravel()
        fld["g"] = fn(y)
        fld.change_layout("c")          # gather copies the coefficient data
    z = form.subproblem.subsystems[0].gather(form.solver.state).copy()
    yq = np.linspace(-0.5, 0.5, 37)
    vals = df.DedalusModes(form).evaluate(z, yq)
    for name, fn in funcs.items():
        assert vals[name].shape == (yq.size, 1)
        np.testing.assert_allclose(vals[name][:, 0], fn(yq), rtol=0, atol=1e-13)


@pytest.mark.dedalus
def test_eigenfunction_is_the_analytic_cosine():
    s = sb.USF(0.5, 0.6, 20)
    spec = sb.solve(s, 48, method="dedalus")
    beta = int(spec.beta[0])
    y = np.linspace(-0.5, 0.5, 41)
    ef = spec.eigenfunction(0)(y)
    np.testing.assert_allclose(ef["phi"], np.cos(np.pi * beta * (y + 0.5)), atol=1e-9)
    assert abs(ef["u"][0]) < 1e-12 and abs(ef["v"][-1]) < 1e-12


# --------------------------------------------------------- quiet and optional

@pytest.mark.dedalus
def test_solve_prints_nothing(capfd):
    df.clear_cache()
    sb.solve(sb.USF(0.5, 0.6, 20), 32, method="dedalus")
    sb.solve(sb.USF(0.5, 0.6, 20), 32, method="dedalus-sparse", k=4)
    out, _ = capfd.readouterr()
    assert out == ""
    import logging
    assert logging.getLogger("subsystems").getEffectiveLevel() >= logging.WARNING
    assert not any(getattr(h, "stream", None) is sys.stdout for h in logging.getLogger().handlers)


SUBPROCESS_SOLVE = """
import sys, logging
import shearband_spectral as sb
assert "dedalus" not in sys.modules, "core import loaded dedalus"
spec = sb.solve(sb.USF(0.5, 0.6, 20), 32, method="dedalus")
assert "dedalus" in sys.modules and spec.crosscheck_ok
assert logging.getLogger().level == logging.WARNING
sys.stderr.write("done")
"""


@pytest.mark.dedalus
def test_fresh_process_solve_is_silent_without_omp_setting():
    env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    r = subprocess.run([sys.executable, "-c", SUBPROCESS_SOLVE], capture_output=True, text=True, env=env,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    assert r.stderr.endswith("done") and "Threading" not in r.stderr


def test_core_import_does_not_load_dedalus():
    code = "import sys, shearband_spectral, shearband_spectral.solvers; print('dedalus' in sys.modules)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False"


def test_missing_dedalus_names_the_install_step(monkeypatch):
    monkeypatch.setitem(sys.modules, "dedalus", None)
    monkeypatch.setitem(sys.modules, "dedalus.public", None)
    s = sb.USF(0.5, 0.6, 20)
    for call in (lambda: df.dedalus_eigs(s, 32), lambda: sb.solve(s, 32, method="dedalus"),
                 lambda: sb.solve(s, 32, method="dedalus-sparse", k=4)):
        with pytest.raises(ImportError) as info:
            call()
        assert "Dedalus is not installed; run `bash scripts/setup.sh` (builds dedalus==3.0.5 with CC=mpicc)" \
            in str(info.value)
