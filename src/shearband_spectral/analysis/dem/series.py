"""LAMMPS output files to labelled xarray data, and block averages.

Units on output: the project's (diameter d = 1, particle mass m = 1, shear
rate γ̇ = 1, so time is strain): T is the granular temperature T̄ = ⟨c²⟩/d
over (γ̇ d)², stresses are over ρ_p (γ̇ d)² with ρ_p = m/v1 the particle
material density (v1 = π/4 or π/6), i.e. the units of the closures' p = f1 T.
LAMMPS's P_ij = (Σ m c_i c_j + Σ r_i F_j)/V is a pressure (minus the
stress), so the shear stress is τ = −P_xy.

Block averages.  A stationary but correlated series x_1..x_n is cut into B
equal blocks; the blocks' means are nearly independent when a block is much
longer than the correlation time, and then the standard error of the mean is
their standard deviation over √B.  Derived quantities (τ/p, Z) are ratios
of means; their errors come from the delete-one-block jackknife.  Two checks
say when the blocks are too short or the series is not stationary: the lag-1
correlation of the block means, and the difference between the first- and
second-half means in units of its error.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .config import VOLUME
from .inputs import SERIES_COLUMNS


def read_ave_time(path) -> np.ndarray:
    """Rows (step, values...) of a ``fix ave/time`` file."""
    rows = [line.split() for line in Path(path).read_text().splitlines() if line and not line.startswith("#")]
    return np.array(rows, dtype=float).reshape(len(rows), -1)


def read_ave_chunk(path):
    """(steps (nt,), data (nt, nbins, ncols)) of a ``fix ave/chunk`` file: the
    columns after Chunk (Coord1, Ncount, then the averaged values)."""
    steps, blocks, cur = [], [], None
    for line in Path(path).read_text().splitlines():
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) == 3:                     # "Timestep Nchunks Total-count"
            steps.append(int(parts[0]))
            cur = []
            blocks.append(cur)
        else:
            cur.append([float(p) for p in parts[1:]])
    return np.array(steps), np.array(blocks, dtype=float)


def series_dataset(segment_dirs, d: int, N: int, volume: float, dt: float, shear_rate: float, attrs: dict):
    """The time series of every segment as one xarray Dataset (coordinate: strain γ̇ t)."""
    import xarray as xr
    data = np.concatenate([read_ave_time(Path(s) / "thermo.txt") for s in segment_dirs])
    t = data[:, 0] * dt
    g = shear_rate if shear_rate else 1.0
    rho_p = 1.0 / VOLUME[d]
    vals = dict(zip(SERIES_COLUMNS, data[:, 1:].T))
    T = vals["T"] / g**2                                  # m T̄ (extra/dof 0), m = 1
    P = {k: vals[k] / (rho_p * g**2) for k in ("Pxx", "Pyy", "Pzz", "Pxy", "Pxz", "Pyz")}
    p = (P["Pxx"] + P["Pyy"] + (P["Pzz"] if d == 3 else 0.0)) / d
    phi = N * VOLUME[d] / volume
    var = {"T": (T, "granular temperature <c^2>/d / (shear rate d)^2"),
           "p": (p, "pressure / (rho_p (shear rate d)^2)"),
           "tau": (-P["Pxy"], "shear stress -P_xy / (rho_p (shear rate d)^2)"),
           "Pxx": (P["Pxx"], "P_xx"), "Pyy": (P["Pyy"], "P_yy"),
           "N1": (P["Pxx"] - P["Pyy"], "first normal stress difference P_xx - P_yy")}
    if d == 3:
        var.update(Pzz=(P["Pzz"], "P_zz"), N2=(P["Pyy"] - P["Pzz"], "second normal stress difference P_yy - P_zz"))
    ds = xr.Dataset({k: ("strain", v, {"long_name": n}) for k, (v, n) in var.items()},
                    coords={"strain": ("strain", t * g, {"long_name": "strain (time x shear rate)"})},
                    attrs={**attrs, "phi": phi})
    ds["tau_over_p"] = ds.tau / ds.p
    ds["tau_over_p"].attrs["long_name"] = "tau/p (instantaneous; averages use the ratio of means)"
    ds["Z"] = ds.p / (phi * ds.T)
    ds["Z"].attrs["long_name"] = "compressibility factor p/(n m T)"
    return ds


def profile_dataset(segment_dirs, d: int, L: float, dt: float, shear_rate: float, attrs: dict):
    """Profiles across y in time: φ(y, t), u(y, t) − γ̇ y, T(y, t)."""
    import xarray as xr
    parts = [read_ave_chunk(Path(s) / "profile.txt") for s in segment_dirs if (Path(s) / "profile.txt").exists()]
    steps = np.concatenate([p[0] for p in parts])
    a = np.concatenate([p[1] for p in parts])            # (nt, nbins, [coord, count, dens, c.., cc..])
    g = shear_rate if shear_rate else 1.0
    y = a[0, :, 0] * L
    phi = a[:, :, 2] * VOLUME[d]
    first, second = a[:, :, 3:3 + d], a[:, :, 3 + d:3 + 2 * d]
    T = np.sum(second - first**2, axis=-1) / d / g**2
    ds = xr.Dataset({"phi": (("strain", "y"), phi, {"long_name": "solid fraction"}),
                     "u_dev": (("strain", "y"), first[:, :, 0] / g, {"long_name": "u - shear rate y (units shear rate d)"}),
                     "T": (("strain", "y"), T, {"long_name": "granular temperature / (shear rate d)^2"}),
                     "count": (("strain", "y"), a[:, :, 1], {"long_name": "particles in the bin (window mean)"})},
                    coords={"strain": steps * dt * g, "y": ("y", y, {"long_name": "bin centre (diameters)"})},
                    attrs=dict(attrs, L=L))
    return ds


def fourier_amplitude(profile, n: int = 1):
    """|φ̂_n|/φ0 of the binned density (a profile dataset, or the bin values themselves): the
    relative amplitude of the box mode exp(2πi n y/L)."""
    phi = np.asarray(getattr(profile, "phi", profile))
    nb = phi.shape[-1]
    k = np.exp(-2j * np.pi * n * (np.arange(nb) + 0.5) / nb)
    return 2 * np.abs(phi @ k) / nb / np.mean(phi, axis=-1)


def blocks(x, nblocks: int) -> np.ndarray:
    """Means of ``nblocks`` equal consecutive blocks of x (the tail that does not fill a block is dropped)."""
    x = np.asarray(x, float)
    m = len(x) // nblocks
    if m < 1:
        raise ValueError(f"blocks={nblocks} exceeds the {len(x)} samples of the series (run longer or use fewer blocks)")
    return x[:m * nblocks].reshape(nblocks, m).mean(axis=1)


def jackknife(func, *block_means):
    """(value, standard error) of func(means...) from the delete-one-block jackknife."""
    b = [np.asarray(x, float) for x in block_means]
    B = len(b[0])
    full = func(*[x.mean() for x in b])
    loo = np.array([func(*[(x.sum() - x[i]) / (B - 1) for x in b]) for i in range(B)])
    err = np.sqrt((B - 1) / B * np.sum((loo - loo.mean()) ** 2))
    return float(full), float(err)


def quality(x, nblocks: int) -> dict:
    """The block checks of one series: lag-1 correlation of the block means,
    first-half minus second-half mean over its error (|drift| > 3: not stationary)."""
    bm = blocks(x, nblocks)
    c = bm - bm.mean()
    r1 = float(np.sum(c[1:] * c[:-1]) / np.sum(c * c)) if np.sum(c * c) > 0 else 0.0
    h = nblocks // 2
    a, b = bm[:h], bm[h:2 * h]
    err = np.sqrt(a.var(ddof=1) / h + b.var(ddof=1) / h) if h > 1 else np.inf
    drift = float((b.mean() - a.mean()) / err) if err > 0 else 0.0
    return {"lag1": r1, "drift_sigma": drift}
