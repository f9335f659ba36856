"""A particle box started in the theory's steady band (``analysis.dem.band``).

Without LAMMPS: the channel band is one period of a Lees–Edwards state (φ' = T'
= 0 at its walls, from the equations, so the mirror image continues it
smoothly), the start has the band's density row by row and no overlaps, bad
boxes are refused.  With LAMMPS (marked, a few seconds): the scene writes its
table and figures, and the first profile window carries the band's amplitude."""
import csv

import numpy as np
import pytest
from numpy.polynomial import chebyshev as C
from scipy.spatial import cKDTree

import shearband_spectral as sb
from shearband_spectral.analysis.dem import band as B
from shearband_spectral.physics.closures import as_closure

from test_dem import needs_lammps

DISKS = as_closure("gdl-disks")


@pytest.fixture(scope="module")
def band():
    # (0.5, 0.6) at H = 13.5 > H_c = 12.54: one Chebyshev series (the band stays below φ_f)
    b = B.theory_band(0.5, 0.6, 27.0, DISKS, N=48)
    assert not b.split and abs(b.H - 13.5) < 1e-12
    return b


def test_the_band_has_no_density_or_temperature_slope_at_its_walls(band):
    """p uniform (y-momentum) and zero heat flux at an adiabatic wall are two
    independent linear conditions on (φ', T'): both vanish there.  Markov's
    inequality bounds the derivative of a degree-N series by N² times its
    size, so Newton's 1e-10 on the coefficients allows N² · 1e-10 · max|f|."""
    co = band.coefficients()
    for name in ("phi", "T"):
        c = co[name]
        slope = 2 * C.chebval(np.array([-1.0, 1.0]), C.chebder(c))            # d/dy on [-1/2, 1/2]
        bound = band.N ** 2 * 1e-10 * np.max(np.abs(C.chebval(np.linspace(-1, 1, 201), c)))
        assert np.all(np.abs(slope) <= bound), (name, slope, bound)
        inner = 2 * np.max(np.abs(C.chebval(np.linspace(-1, 1, 201), C.chebder(c))))
        assert inner > 1e4 * bound                                              # a real band, not the USF


def test_the_mirrored_band_is_a_periodic_state_with_mean_shear_one(band):
    L = 2 * band.H
    y = np.linspace(0.0, L, 2001)
    P = B.periodic_band(band, y, L)
    # φ and T even, u − y odd about both mirror points (y = L/2: the dense wall; y = 0 ≡ L)
    for centre in (L / 2, 0.0):
        s = np.linspace(0.0, L / 2, 301)
        up, down = B.periodic_band(band, centre + s, L), B.periodic_band(band, centre - s, L)
        for q in ("phi", "T"):
            assert np.max(np.abs(up[q] - down[q])) <= 1e-13 * np.max(np.abs(up[q]))
        assert np.max(np.abs(up["u_dev"] + down["u_dev"])) <= 1e-12 * L
    # periodic: the deviation from the mean shear returns to its value after one period
    assert abs(P["u_dev"][0] - P["u_dev"][-1]) <= 1e-12 * L
    # the channel's fields, scaled: φ at the dense wall is the band's φ(−1/2), T likewise
    F = band.fields(np.array([-0.5, 0.5]))
    here = B.periodic_band(band, np.array([L / 2, 0.0]), L)
    assert np.allclose(here["phi"], F["phi"], rtol=1e-14) and np.allclose(here["T"], F["T"], rtol=1e-14)


def test_the_start_has_the_band_density_row_by_row_and_no_overlaps(band):
    L = 2 * band.H
    x, v, phi_lat = B.banded_configuration(band, (L, L), 2, seed=3)
    dist, _ = cKDTree(np.mod(x[:, :2], L), boxsize=[L, L]).query(np.mod(x[:, :2], L), k=2)
    assert dist[:, 1].min() >= 1.0                                # hard disks of diameter 1 do not overlap
    # systematic sampling: the kept count up to the end of every lattice row is within one particle
    # of the expected count Σ φ(y_row)/φ_lattice over the sites so far
    sites = B.dense_lattice((L, L), 2, phi_lat)
    phi_site = len(sites) * np.pi / 4 / L**2
    rows = np.unique(np.round(sites[:, 1], 6))
    expected = np.array([np.sum(sites[:, 1].round(6) == r) for r in rows]) \
        * np.interp(rows, np.linspace(0, L, 4001), B.periodic_band(band, np.linspace(0, L, 4001), L)["phi"]) / phi_site
    kept = np.array([np.sum(x[:, 1].round(6) == r) for r in rows])
    assert np.max(np.abs(np.cumsum(kept) - np.cumsum(expected))) < 1.0
    # the velocities: zero mean peculiar momentum, the band's streaming profile
    P = B.periodic_band(band, x[:, 1], L)
    assert abs(np.mean(v[:, 1])) < 1e-12
    assert abs(np.mean(v[:, 0] - x[:, 1] - P["u_dev"] + np.mean(P["u_dev"]))) < 1e-12


def test_a_box_without_a_band_is_refused_naming_L():
    Hc = sb.critical_width(0.5, 0.6)
    with pytest.raises(ValueError, match=r"L=20\.0 is not allowed.*2 H_c = 25\.08"):
        sb.dem_band(0.5, 0.6, 20.0)
    assert 2 * Hc > 20.0
    from shearband_spectral.scenes.schema import SceneError, load_scene
    with pytest.raises(SceneError, match="greater than 1"):
        load_scene({"analyses": [{"dem_band": {"L_over_2Hc": [0.8]}}]})


@pytest.mark.lammps
@needs_lammps
def test_band_scene_starts_in_the_band_and_writes_its_table(tmp_path):
    """A short run (a few strains) of the smallest band box at (0.6, 0.4): the first profile
    window still carries the band's n = 1 amplitude (the start is the band, not the USF)."""
    scene = {"name": "b", "parameters": {"phi": 0.6, "e": 0.4},
             "analyses": [{"dem_band": {"L": [14.0], "strain": 3, "stiffness": 1e4}}]}
    res = sb.run_scene(scene, out=tmp_path / "out")
    r = res.analyses[0]["results"][0]
    A1, theory, noise = np.array(r["amplitude"]), r["amplitude_theory"], r["noise_floor"]
    assert abs(A1[0] - theory) < 0.5 * theory + 3 * noise
    rows = list(csv.DictReader(open(tmp_path / "out" / "00_dem_band.csv")))
    assert {"verdict", "amplitude_theory", "late_amplitude", "max_abs_difference_phi", "closure",
            "crosscheck_ok"} <= set(rows[0])
    assert rows[0]["verdict"] in ("held", "weakened", "decaying", "growing", "dissolved", "undetermined")
    # three strains cannot show a band that holds (no trend can be fitted to three windows)
    assert r["verdict"] not in ("held", "weakened"), r["verdict"]
    assert (tmp_path / "out" / "00_dem_band_amplitude.png").exists()
    assert (tmp_path / "out" / "00_dem_band_profiles_0.png").exists()
    assert not [p for p in (tmp_path / "out").iterdir() if p.name.startswith(".")]
