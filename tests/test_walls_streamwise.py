"""k_x ≠ 0 about the Couette state between Johnson–Jackson walls: the sweep
over k_x (``streamwise_dominant``: screens, followed branches, Brent's polish,
a checked solve at the winner) against a brute-force whole-spectrum scan on a
fine k_x grid — every eigenvalue of the dense pencil (scipy's QZ, none of the
sweep's shift-invert machinery) at every grid point — and the scene with
``walls:``.  The operator itself (the Jacobian of the nonlinear equations and
wall conditions at k_x = 0.8) is checked in tests/test_walls_operator.py."""
import numpy as np
import pytest
import scipy.linalg as sla

import shearband_spectral as sb
from shearband_spectral.analysis.streamwise_base import band_line, continuum_band
from shearband_spectral.solvers.solve import family, rate_scale

N = 30          # the sweeps' and the scans' grid (the states' degree + 2 at most)


@pytest.fixture(scope="module")
def peak():
    """Near-idealized source walls at a dilute, elastic state: k_x = 0 decays
    (−0.32) while a stationary mode near k_x = 0.15 grows."""
    return sb.couette_state(0.1, 0.9, 10.0, walls=sb.johnson_jackson(1.0, 0.99), N=28)


@pytest.fixture(scope="module")
def banding_state():
    """The balanced wall at (0.5, 0.6, 16): uniform shear with slip; k_x = 0 grows (+2.5e-4)."""
    from shearband_spectral.analysis.wall_stability import balanced_restitution
    return sb.couette_state(0.5, 0.6, 16.0, walls=sb.johnson_jackson(0.5, balanced_restitution(0.5, 0.6, 0.5)),
                            N=16)


def _all_eigenvalues(p, kx, n):
    P = family("ultraspherical", p, n, streamwise=kx != 0).pencil(kx)
    dense = lambda M: M.toarray() if hasattr(M, "toarray") else np.asarray(M)  # noqa: E731
    # each unknown in its field's natural size and each row at unit size (a dilute state's T'/φ' ~ 1e4 would
    # cost QZ that many digits); the eigenvalues are those of the pencil as assembled
    cols = P.column_scale()
    A, B = dense(P.A) * cols[None, :], dense(P.B) * cols[None, :]
    rows = 1.0 / np.maximum(np.max(np.abs(A), axis=1), np.max(np.abs(B), axis=1))
    lam = sla.eigvals(A * rows[:, None], B * rows[:, None])
    lam = lam[np.isfinite(lam)]
    band = continuum_band(p)             # the undiffused density's continuous spectrum, never a mode
    return lam[(np.abs(lam) < 1e6) & ((lam.real < band[0] - band_line(band, rate_scale(p)))
                                      | (lam.real > band[1] + band_line(band, rate_scale(p))))]


def _leader(p, kx, n=N):
    lam = _all_eigenvalues(p, kx, n)
    return lam[np.argmax(lam.real)]


def _resolved_leader(p, kx):
    """The least stable eigenvalue at N that N + 17 reproduces to 1e-8 (the sweep's own acceptance)."""
    a, b = _all_eigenvalues(p, kx, N), _all_eigenvalues(p, kx, N + 17)
    scale = rate_scale(p)
    drift = np.min(np.abs(a[:, None] - b[None, :]), axis=1) / np.maximum(np.abs(a), 1e-3 * scale)
    a = a[drift <= 1e-8]
    return a[np.argmax(a.real)]


def test_the_sweeps_maximizer_is_the_brute_force_scans(peak):
    """The supremum over k_x ∈ [0, 0.4] and where it is attained, against the
    least stable eigenvalue of the whole dense spectrum on 13 evenly spaced
    k_x.  The sweep maximizes over the continuum, the scan over its grid:
    max_grid ≤ sup (to round-off), and sup − max_grid ≤ ½ max|g''| (h/2)²
    (Taylor about the maximizer, which lies within h/2 of a grid point), g''
    from the scan's own second differences; the maximizers lie within one
    spacing h.  The winner is the resolved eigenvalue the scan finds at the
    sweep's k_x (N against N + 17)."""
    r = sb.streamwise_dominant(peak, kx_max=0.4, n_kx=8, N=N)
    assert r.ok and r.kind == "stationary" and r.spectrum.crosscheck_ok and not r.long_wave_limit, r
    assert r.banding.omega.real < 0 < r.omega.real and r.banding.beta is None
    kx = np.linspace(0.03, 0.39, 13)
    h = kx[1] - kx[0]
    g = np.array([_leader(peak, k).real for k in kx])
    j = int(np.argmax(g))
    assert 0 < j < kx.size - 1                        # an interior maximum: the polish, not a grid end, decides
    curvature = np.max(np.abs(np.diff(g, 2)[max(j - 2, 0):j + 1])) / h**2
    tiny = 1e-8 * max(abs(r.omega), 1e-3 * rate_scale(peak))
    assert g[j] <= r.omega.real + tiny, (g[j], r.omega)
    assert r.omega.real - g[j] <= 0.5 * curvature * (h / 2) ** 2 + tiny, (r.omega.real - g[j], curvature)
    assert abs(r.kx - kx[j]) <= h, (r.kx, kx[j])
    w = _resolved_leader(peak, r.kx)
    assert abs(w - r.omega) <= tiny + 1e-8 * abs(w), (w, r.omega)


def test_the_k_x_zero_mode_wins_where_the_scan_finds_nothing_faster(banding_state):
    """Balanced walls: the sweep reports the k_x = 0 mode (its checked solve,
    no β), which is the least stable resolved eigenvalue of the whole k_x = 0
    spectrum; no k_x > 0 of a fine scan (log-spaced near 0, where the k_x > 0
    branch continues it, and evenly spaced to 2) has one above it."""
    r = sb.streamwise_dominant(banding_state, kx_max=2.0, n_kx=8, N=N)
    assert r.ok and r.kind == "banding" and r.kx == 0.0 and r.spectrum.kx == 0, r
    w0 = _resolved_leader(banding_state, 0.0)
    assert w0.real > 0 and abs(r.omega - w0) <= 1e-8 * abs(w0), (r.omega, w0)
    kx = np.concatenate([np.geomspace(1e-4, 0.05, 6), np.linspace(0.1, 2.0, 12)])
    g = np.array([_leader(banding_state, k).real for k in kx])
    assert np.all(g < r.omega.real), (kx[np.argmax(g)], g.max(), r.omega)


def test_a_sweep_about_a_couette_state_refuses_a_grid_below_its_degree(peak):
    with pytest.raises(ValueError, match=r"N=28 is below the Couette state's degree \+ 2 \(30\)"):
        sb.streamwise_dominant(peak, kx_max=0.4, N=28)
    with pytest.raises(ValueError, match="single USF or a steady Couette state"):
        sb.streamwise_dominant(sb.ChannelProfile.from_usf(sb.USF(0.5, 0.6, 16.0)), kx_max=0.4)


def test_walls_scene_runs_streamwise_dominant(tmp_path, peak):
    """``streamwise_dominant`` with ``walls:``: the table names the walls and
    the base state, and its winner is the leading eigenvalue of a solve at
    its k_x about the same state (the picture,
    2 s of matplotlib, is the USF scenes'; its k_x = 0 label says "no L1")."""
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "sw", "model": {"walls": {"kind": "johnson-jackson", "specularity": 1.0, "e_w": 0.99, "N": 28}},
             "parameters": {"phi": 0.1, "e": 0.9, "H": 10.0}, "output": {"formats": ["csv"]},
             "analyses": [{"streamwise_dominant": {"kx_max": 0.4, "n_kx": 8, "N": N}}]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    row = res.analyses[0]["results"][0]
    assert row["walls"].startswith("Johnson-Jackson walls") and row["base_state"]["resolved"]
    assert row["kind"] == "stationary" and row["crosscheck_ok"] and row["problem"] == ""
    assert row["banding"]["beta"] is None and row["banding"]["re"] < 0 < row["omega"]["re"]
    w = sb.solve(peak, N, kx=row["kx"]).eigenvalues[0]          # the same state, solved at the scene's k_x
    assert abs(complex(row["omega"]["re"], row["omega"]["im"]) - w) <= 1e-8 * abs(w), (row["omega"], w)
    assert "walls" in (tmp_path / "out" / "00_streamwise_dominant.csv").read_text().splitlines()[0]


def test_a_growth_map_about_couette_states_is_the_brute_force_leader_row_by_row():
    """``streamwise_growth_map(..., walls=)``: each row about the resolved
    Couette state of its point; every resolved entry at k_x > 0 is the least
    stable resolved eigenvalue of the dense pencil at the map's grid (QZ, to
    1e-8 of the rate scale: the two-resolution acceptance), the k_x = 0 entry
    the checked least stable mode; a density without a steady state (above
    φ_f, where the single-domain state does not exist) is a NaN row,
    unresolved, with the reason in ``notes``."""
    walls = sb.johnson_jackson(1.0, 0.99)
    m = sb.streamwise_growth_map([0.0, 0.1, 0.15], "phi", [0.1, 0.7], {"H": 10.0, "e": 0.9}, walls=walls, N=N,
                                 base_N=28)
    assert m.walls == walls.label() and m.axes == ("phi", "kx")
    p = sb.couette_state(0.1, 0.9, 10.0, walls=walls, N=28)
    scale = rate_scale(p)
    for j, kx in enumerate((0.1, 0.15), start=1):
        assert m.resolved[0, j]
        assert abs(m.growth[0, j] - _resolved_leader(p, kx).real) < 1e-8 * scale, kx
    zero = sb.solve(p, 30).eigenvalues[0]
    assert m.resolved[0, 0] and m.N[0, 0] == 30 and abs(m.growth[0, 0] - zero.real) < 1e-10 * scale
    assert m.growth[0, 2] > 0 > m.growth[0, 0]              # the stationary k_x > 0 mode grows, k_x = 0 decays
    assert np.all(np.isnan(m.growth[1])) and not m.resolved[1].any()
    assert len(m.notes) == 1 and m.notes[0].startswith("phi=0.7: no steady state")
    ds = m.to_xarray()
    assert ds.attrs["walls"] == walls.label() and "phi=0.7" in ds.attrs["notes"]


def test_a_streamwise_map_scene_with_walls_marks_rows_without_a_steady_state(tmp_path):
    from shearband_spectral.scenes.runner import run_scene
    scene = {"name": "swmap", "model": {"walls": {"specularity": 1.0, "e_w": 0.99, "N": 28}},
             "parameters": {"phi": [0.1, 0.7], "e": 0.9, "H": 10.0, "kx": [0.0, 0.15]},
             "analyses": [{"streamwise_map": {"N": N}}]}
    res = run_scene(scene, tmp_path / "out")
    assert res.ok, res.failed
    r = res.analyses[0]["results"]
    assert [h["value"] for h in r["holes"]] == [0.7] and r["crosscheck_ok"]
    csv = (tmp_path / "out" / "00_streamwise_map.csv").read_text().splitlines()
    assert "note" in csv[0] and "no steady state" in csv[-1] and "Johnson-Jackson walls" in csv[1]


def test_a_winner_map_scene_with_walls_marks_points_without_a_steady_state(tmp_path):
    """Without a k_x sweep, streamwise_map is the winner map: between
    Johnson–Jackson walls a point without a steady state is a marked hole
    (its kind "no steady state", the reason in the CSV's note column and the
    CLI summary), not bad input; the other point is the sweep about its
    Couette state."""
    import yaml
    from cli_inprocess import shearband
    scene = {"name": "winners", "model": {"walls": {"specularity": 1.0, "e_w": 0.99, "N": 28}},
             "parameters": {"phi": [0.1, 0.7], "e": 0.9, "H": [10.0, 10.5]},
             "analyses": [{"streamwise_map": {"N": N, "kx_max": 0.3, "n_kx": 16}}]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(scene))
    r = shearband(["run", "s.yaml", "--out", "out"], cwd=tmp_path)
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert "point(s) without a steady state (holes): phi=0.7 H=10" in r.stdout
    csv = (tmp_path / "out" / "00_streamwise_map.csv").read_text().splitlines()
    assert "note" in csv[0] and sum("no steady state" in line for line in csv[1:]) == 2
    got = {tuple(line.split(",")[:2]): line for line in csv[1:]}
    assert "stationary" in got[("0.1", "10.0")]          # the k_x > 0 mode of the peak state grows
