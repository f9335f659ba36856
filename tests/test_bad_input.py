"""Bad input: a ValueError naming the parameter, its value and what is allowed."""
import numpy as np
import pytest

import shearband_spectral as sb


@pytest.mark.parametrize("kw,words", [
    (dict(phi=0.5, e=1.0, H=20), ["e", "1.0", "[0, 1)"]),
    (dict(phi=0.5, e=-0.1, H=20), ["e", "-0.1", "[0, 1)"]),
    (dict(phi=0.5, e=1.2, H=20), ["e", "1.2"]),
    (dict(phi=0.0, e=0.6, H=20), ["phi", "0.0", "(0, 0.82)"]),
    (dict(phi=0.82, e=0.6, H=20), ["phi", "0.82"]),
    (dict(phi=0.9, e=0.6, H=20), ["phi", "0.9"]),
    (dict(phi=0.5, e=0.6, H=0), ["H", "0", "(0, inf)"]),
    (dict(phi=0.5, e=0.6, H=-3), ["H", "-3"]),
    (dict(phi=np.nan, e=0.6, H=20), ["phi", "nan", "finite"]),
    (dict(phi=0.5, e=np.inf, H=20), ["e", "inf", "finite"]),
    (dict(phi=0.5, e=0.6, H=np.inf), ["H", "inf"]),
    (dict(phi="0.5", e=0.6, H=20), ["phi", "'0.5'", "real number"]),
    (dict(phi=0.5, e=0.6, H=None), ["H", "None"]),
])
def test_usf_rejects(kw, words):
    with pytest.raises(ValueError) as err:
        sb.USF(**kw)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


@pytest.mark.parametrize("beta", [0, -1, 1.5, np.nan, "2", None, True])
def test_beta_must_be_positive_integer(beta):
    s = sb.USF(0.5, 0.6, 20)
    with pytest.raises(ValueError, match="beta"):
        sb.reduced_matrix(s, beta)


def test_model_parameters_checked():
    with pytest.raises(ValueError, match="variant"):
        sb.GDL("dilute")
    with pytest.raises(ValueError, match="phi_f"):
        sb.GDL(phi_f=0.9)
    with pytest.raises(ValueError, match="phi_c"):
        sb.GDL(phi_c=1.5)
    with pytest.raises(ValueError, match="unknown effect"):
        sb.USF(0.5, 0.6, 20, effects={"dufur": False})
    with pytest.raises(ValueError, match="effects.dufour"):
        sb.Effects(dufour="no")


def test_coefficients_allow_elastic_limit_but_usf_does_not():
    sb.GDL().coefficients(0.3, 1.0)
    with pytest.raises(ValueError, match="T0"):
        sb.USF(0.3, 1.0, 10)


def test_outside_the_variant_domain_is_an_error_not_a_number():
    with pytest.raises(ValueError, match="kinetic.*f2"):
        sb.USF(0.8, 0.0, 20, sb.GDL("kinetic"))


@pytest.mark.parametrize("kw,words", [
    (dict(N=3), ["N", "3", ">= 8"]),
    (dict(N=-4), ["N", "-4"]),
    (dict(N="64"), ["N", "'64'"]),
    (dict(N=40.5), ["N", "40.5"]),
    (dict(N=32, N_check=20), ["N_check", "exceed"]),
    (dict(N=32, k=0), ["k", "0"]),
    (dict(N=32, method="spectral"), ["method", "spectral", "ultraspherical"]),
])
def test_solve_rejects(kw, words):
    with pytest.raises(ValueError) as err:
        sb.solve(sb.USF(0.5, 0.6, 20), **kw)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_solve_needs_a_single_usf():
    with pytest.raises(ValueError, match="USF"):
        sb.solve((0.5, 0.6, 20), 32)
    with pytest.raises(ValueError, match="single state"):
        sb.solve(sb.USF([0.5, 0.6], 0.6, 20), 32)


def test_N_too_small_for_beta_gives_minimum():
    with pytest.raises(ValueError, match=r"too small for mode beta=200: the minimum is N=524"):
        sb.mode_eigenvalues(sb.USF(0.5, 0.6, 20), 200, N=128)
    with pytest.raises(ValueError, match=r"the minimum is N="):
        sb.dominant(sb.USF(0.6, 0.9, 1e4), method="ultraspherical", N=64)


def test_map_and_curve_inputs_checked():
    with pytest.raises(ValueError, match="exactly two"):
        sb.growth_rate_map([0.3, 0.5], 0.6, 20.0)
    with pytest.raises(ValueError, match="plane"):
        sb.neutral_curve("phi-H", {"e": 0.6})
    with pytest.raises(ValueError, match="fixed"):
        sb.neutral_curve("H-phi", {"phi": 0.6})
    with pytest.raises(ValueError, match="e"):
        sb.onset_density(1.0)
    with pytest.raises(ValueError, match="H"):
        sb.onset_restitution(-2.0)
