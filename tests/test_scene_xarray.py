"""Labelled data: maps and neutral curves as xarray Datasets, through NetCDF (h5netcdf) and back."""
import numpy as np
import pytest
import xarray as xr

import shearband_spectral as sb
from shearband_spectral.scenes import run_scene


def test_growth_rate_map_round_trip(tmp_path):
    m = sb.growth_rate_map(phi=np.linspace(0.3, 0.75, 5), e=0.6, H=np.geomspace(5, 200, 7))
    ds = m.to_xarray()
    assert ds.growth_rate.dims == ("phi", "H") and float(ds.e) == 0.6
    assert ds.phi.attrs["units"] == "1" and ds.H.attrs["units"] == "particle diameters"
    assert "long_name" in ds.growth_rate.attrs and ds.attrs["method"] == "analytic"
    assert ds.attrs["crosscheck_ok"] == 1 and ds.attrs["missing"] == 0
    # labelled selection gives the same number as the array
    np.testing.assert_array_equal(ds.growth_rate.sel(phi=m.x[2], H=m.y[4]).values, m.growth_rate[2, 4])
    ds.to_netcdf(tmp_path / "m.nc", engine="h5netcdf")
    with xr.open_dataset(tmp_path / "m.nc", engine="h5netcdf") as back:
        back.load()
    xr.testing.assert_identical(back, ds)
    np.testing.assert_array_equal(back.beta.values, m.beta)
    np.testing.assert_array_equal(back.frequency.values, m.omega.imag)
    assert back.attrs["check"].startswith("exact")


@pytest.mark.parametrize("plane,fixed", [("H-phi", {"e": 0.6}), ("e-phi", {"H": 40.0})])
def test_neutral_curve_round_trip(tmp_path, plane, fixed):
    c = sb.neutral_curve(plane, fixed, num=12)
    ds = c.to_xarray()
    assert ds[c.variable].dims == ("point",) and ds[c.parameter].dims == ("point",)
    assert float(ds[next(iter(fixed))]) == next(iter(fixed.values()))
    assert ds.attrs["plane"] == plane and ds.attrs["crosscheck"] == c.crosscheck
    assert ds.attrs["crosscheck_ok"] == int(c.crosscheck <= 1e-8) == 1
    ds.to_netcdf(tmp_path / "c.nc", engine="h5netcdf")
    with xr.open_dataset(tmp_path / "c.nc", engine="h5netcdf") as back:
        back.load()
    xr.testing.assert_identical(back, ds)
    np.testing.assert_array_equal(back[c.variable].values, c.value)
    np.testing.assert_array_equal(back.unstable_above.values.astype(bool), c.unstable_above)


def test_scene_writes_netcdf_that_matches_results_json(tmp_path):
    scene = {"name": "nc", "parameters": {"phi": [0.4, 0.5, 0.6], "e": 0.6, "H": [10.0, 20.0, 40.0, 80.0]},
             "analyses": [{"growth_rate_map": {"check_points": 2}}, {"neutral_curve": {"num": 8}}],
             "output": {"formats": ["json", "netcdf"]}}
    res = run_scene(scene, tmp_path / "o")
    assert res.ok
    with xr.open_dataset(tmp_path / "o" / "00_growth_rate_map.nc", engine="h5netcdf") as ds:
        ds.load()
    m = res.analyses[0]["results"]
    np.testing.assert_array_equal(ds.growth_rate.values, np.array(m["growth_rate"]))
    np.testing.assert_array_equal(ds.H.values, m["H"])
    assert ds.attrs["wall_recheck_ok"] == 1 and ds.attrs["wall_recheck_points"] == 2
    assert ds.attrs["wall_recheck_worst"] == m["wall_bounded_worst"] <= ds.attrs["wall_recheck_tol"]
    direct = sb.growth_rate_map(phi=[0.4, 0.5, 0.6], e=0.6, H=[10.0, 20.0, 40.0, 80.0]).to_xarray()
    xr.testing.assert_allclose(ds[["growth_rate", "frequency", "beta"]], direct[["growth_rate", "frequency", "beta"]],
                               rtol=0, atol=0)
    with xr.open_dataset(tmp_path / "o" / "01_neutral_curve_0.nc", engine="h5netcdf") as nc:
        nc.load()
    assert nc.attrs["crosscheck_ok"] == 1 and nc.H.size == len(res.analyses[1]["results"][0]["columns"]["H"])
