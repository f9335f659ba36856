"""Every resolved mode of a k_x = 0 solve is a member of the exact spectrum:
an L1 mode with its β or a wall mode of the boundary determinant — nothing
unlabelled, nothing dropped for its shape."""
import numpy as np
import pytest

import shearband_spectral as sb


def _random_states(n, seed=20261215):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        p, e, H = rng.uniform(0.02, 0.8), rng.uniform(0.0, 0.99), 10 ** rng.uniform(0.0, 2.5)
        try:
            out.append(sb.USF(p, e, H))
        except ValueError:           # outside the model's domain: not a state
            continue
    return out


STATES = _random_states(24)


@pytest.mark.parametrize("state", STATES, ids=lambda s: f"{float(s.phi):.3f}-{float(s.e):.3f}-{float(s.H):.1f}")
def test_every_resolved_mode_is_one_family_member(state):
    spec = sb.solve(state, 48)
    assert len(spec) > 0
    assert set(spec.family) <= {"L1", "wall"}
    assert np.all(spec.relative_difference <= 1e-8)
    l1 = spec.family == "L1"
    assert np.all((spec.beta[l1] >= 0) | ~spec.beta_determined[l1])
    assert np.all(spec.beta[~l1] == -1)
    # nothing dropped: kept + rejected = every finite eigenvalue of the pencil at the solved N
    assert len(spec) + spec.rejected == 4 * spec.N - 5


def test_wall_modes_are_labelled_and_their_reference_is_the_closed_form():
    s = sb.USF(0.22, 0.45, 9.0)
    spec = sb.solve(s, 48)
    walls = spec.eigenvalues[spec.family == "wall"]
    w = -float(s.phi * s.p_phi / (s.lam + 2 * s.eta))
    assert walls.size == 2 and np.allclose(walls, w, rtol=1e-12, atol=0)
    off = sb.solve(sb.USF(0.22, 0.45, 9.0, effects={"dufour": False}), 48)
    assert not np.any(off.family == "wall")


def test_ill_posed_state_is_refused_not_answered():
    """κ < 0 (kinetic variant near its no-USF boundary): L1's growth rate rises
    like q² without bound, so there is no dominant mode — every path says so."""
    from shearband_spectral.analysis.complete import complete_spectrum
    from shearband_spectral.operators.supremum import dominant_over_widths, ill_posed
    s = sb.USF(0.78, 0.3, 20.0, sb.GDL("kinetic"))
    assert float(s.kappa) < 0 and ill_posed(s) and complete_spectrum(s, 2).ill_posed
    w = sb.eigenvalues_at_wavenumber(s, np.array([1.0, 10.0, 50.0]))[:, 0].real
    assert w[2] > w[1] > w[0]                                 # unbounded growth with q
    with pytest.raises(ValueError, match="ill-posed"):
        sb.dominant(s)
    with pytest.raises(ValueError, match="ill-posed"):
        sb.solve(s, 32)
    omega, beta, lim = dominant_over_widths(0.78, 0.3, np.array([20.0]), sb.GDL("kinetic"))
    assert np.isnan(omega[0]) and lim[0]
    assert not ill_posed(sb.USF(0.5, 0.3, 20.0, sb.GDL("kinetic")))
