"""Initial configurations: a periodic box of N equal particles of diameter 1
and mass 1 at solid fraction φ, on a lattice (square in 2-D, fcc in 3-D) with
Maxwellian peculiar velocities on top of the shear profile u = γ̇ y, and
optionally a density wave φ(y) ∝ 1 + A cos(2π n y/L) across the shear
direction (the seed of the onset test); written as a LAMMPS data file.

The box is [0, Lx) × [0, L) (× [0, Lz)) with y the velocity-gradient
direction; particles per area or volume n = φ/v1, v1 = π/4 (disks) or π/6
(spheres).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..._validation import in_range

VOLUME = {2: math.pi / 4.0, 3: math.pi / 6.0}      # particle area or volume at d = 1
PER_CELL = {2: 1, 3: 4}                            # square lattice, fcc


@dataclass(frozen=True)
class Box:
    """A lattice box: ``d``, ``phi``, cell counts and side lengths (y is the gradient direction)."""

    d: int
    phi: float
    cells: tuple
    lengths: tuple
    count: int = 0          # the particles when not every lattice site is filled (``band``); 0: the lattice's

    @property
    def N(self) -> int:
        return int(self.count) if self.count else int(np.prod(self.cells)) * PER_CELL[self.d]

    @property
    def L(self) -> float:
        """The box height across the shear (y)."""
        return self.lengths[1]

    @property
    def volume(self) -> float:
        return float(np.prod(self.lengths))

    def to_dict(self) -> dict:
        return {"d": self.d, "phi": self.phi, "N": self.N, "cells": list(self.cells), "lengths": list(self.lengths),
                "count": int(self.count)}


def check_dimension(d) -> int:
    if d not in (2, 3):
        raise ValueError(f"d must be 2 (disks) or 3 (spheres), got {d!r}")
    return int(d)


def lattice_box(phi, d=2, *, N=None, L=None, aspect=1.0) -> Box:
    """The box nearest to ``N`` particles (or of height ``L``), streamwise
    (and spanwise) sides ``aspect`` times the height, at exactly φ."""
    d = check_dimension(d)
    phi = float(in_range("phi", phi, 0.0, 0.7 if d == 2 else 0.6, lo_open=True, hi_open=True,
                         note="the lattice start needs room: phi < 0.7 (disks), < 0.6 (spheres)"))
    aspect = float(in_range("aspect", aspect, 0.1, 10.0, lo_open=False, hi_open=False, note="box sides over height"))
    cell = PER_CELL[d] * VOLUME[d] / phi               # area/volume per lattice cell
    a = cell ** (1.0 / d)
    if L is not None:
        L = float(in_range("L", L, 2.0, 1e4, lo_open=False, hi_open=True, note="box height in diameters"))
        ny = max(1, round(L / a))
    else:
        N = int(in_range("N", N if N is not None else 900, 4, 10**7, lo_open=False, hi_open=True,
                         note="number of particles"))
        ny = max(1, round((N / PER_CELL[d] / aspect ** (d - 1)) ** (1.0 / d)))
        L = ny * a
    nx = max(1, round(aspect * L / a))
    ay = L / ny
    if d == 2:
        ax = cell / ay
        cells, lengths = (nx, ny), (nx * ax, L)
    else:
        ax = math.sqrt(cell / ay)
        cells, lengths = (nx, ny, nx), (nx * ax, L, nx * ax)
    return Box(d=d, phi=phi, cells=cells, lengths=tuple(float(x) for x in lengths))


def _lattice(box: Box) -> np.ndarray:
    """Lattice sites (N, 3); z = 0 in 2-D."""
    steps = [ln / c for ln, c in zip(box.lengths, box.cells)]
    grids = np.meshgrid(*[np.arange(c) for c in box.cells], indexing="ij")
    corner = np.stack([g.ravel() for g in grids], axis=1).astype(float)
    basis = np.array([[0.5, 0.5]]) if box.d == 2 else np.array(
        [[0.25, 0.25, 0.25], [0.75, 0.75, 0.25], [0.75, 0.25, 0.75], [0.25, 0.75, 0.75]])
    x = (corner[:, None, :] + basis[None, :, :]).reshape(-1, box.d) * np.array(steps)
    return np.column_stack([x, np.zeros(len(x))]) if box.d == 2 else x


def density_wave(y, L, amplitude, mode=1):
    """Map uniformly spaced y to positions whose number density is ∝
    1 + A cos(2π n y/L): invert s(y) = y + A L/(2π n) sin(2π n y/L) (Newton;
    s is monotone for |A| < 1)."""
    amplitude = float(in_range("amplitude", amplitude, -0.9, 0.9, lo_open=False, hi_open=False,
                               note="relative density-wave amplitude"))
    k = 2 * math.pi * mode / L
    s = np.asarray(y, float)
    out = s.copy()
    for _ in range(50):
        f = out + amplitude / k * np.sin(k * out) - s
        out = out - f / (1 + amplitude * np.cos(k * out))
        if np.max(np.abs(f)) < 1e-13 * L:
            break
    return out


def initial_configuration(box: Box, T: float, shear_rate: float, seed: int, amplitude: float = 0.0, mode: int = 1):
    """(positions (N, 3), velocities (N, 3)): lattice sites, the density wave,
    Gaussian peculiar velocities at exactly temperature T (zero mean) plus u = γ̇ y.
    Raises ValueError if two particles would overlap."""
    x = _lattice(box)
    if amplitude:
        x[:, 1] = density_wave(x[:, 1], box.L, amplitude, mode)
    _check_overlaps(box, x, amplitude)
    rng = np.random.default_rng(seed)
    c = rng.standard_normal((box.N, box.d))
    c -= c.mean(axis=0)
    c *= math.sqrt(T * box.d * box.N / np.sum(c**2))
    v = np.zeros((box.N, 3))
    v[:, :box.d] = c
    v[:, 0] += shear_rate * x[:, 1]
    return x, v


def _check_overlaps(box, x, amplitude):
    from scipy.spatial import cKDTree
    pts = np.mod(x[:, :box.d], np.array(box.lengths))
    tree = cKDTree(pts, boxsize=np.array(box.lengths))
    if tree.query_pairs(1.0, output_type="ndarray").size:
        raise ValueError(f"amplitude={amplitude!r} packs particles into overlap at phi={box.phi!r} (lattice cells "
                         f"{[round(ln / c, 4) for ln, c in zip(box.lengths, box.cells)]}): use a smaller amplitude")


def write_data(path, box: Box, x, v) -> None:
    """A LAMMPS data file (atom_style sphere, triclinic box with zero tilt)."""
    Lx, Ly = box.lengths[:2]
    zlo, zhi = (-0.5, 0.5) if box.d == 2 else (0.0, box.lengths[2])
    lines = ["LAMMPS data file (shearband-spectral particle engine)", "", f"{box.N} atoms", "1 atom types",
             f"0.0 {Lx!r} xlo xhi", f"0.0 {Ly!r} ylo yhi", f"{zlo!r} {zhi!r} zlo zhi", "0.0 0.0 0.0 xy xz yz", "",
             "Atoms # sphere", ""]
    dens = 6.0 / math.pi          # mass 1 for a sphere of diameter 1 (the input sets the mass to 1 in any case)
    ids = np.arange(1, box.N + 1)
    lines += [f"{i} 1 1.0 {dens!r} {a!r} {b!r} {c!r}" for i, (a, b, c) in zip(ids, x.tolist())]
    lines += ["", "Velocities", ""]
    lines += [f"{i} {a!r} {b!r} {c!r} 0.0 0.0 0.0" for i, (a, b, c) in zip(ids, v.tolist())]
    from ..._io import atomic_write_text
    atomic_write_text(path, "\n".join(lines) + "\n")
