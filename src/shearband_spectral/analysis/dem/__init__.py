"""The particle engine: LAMMPS simulations of smooth inelastic disks and
spheres under Lees–Edwards simple shear, against the kinetic theory.

- ``lammps``: find the ``lmp`` executable (installed by scripts/setup.sh), run one input;
- ``contact``: the linear spring-dashpot calibrated to a restitution e;
- ``config``, ``inputs``: the initial lattice (optionally with a density wave), the LAMMPS input;
- ``engine``: a run cut into restartable segments (progress, interrupts, resume);
- ``series``: the output files as xarray data, block averages;
- ``usf``: the USF measured (``dem_usf``), extrapolated to hard particles;
- ``equilibrium``: the elastic equation of state (``dem_equilibrium``);
- ``onset``: the banding onset in a periodic box (``dem_onset``);
- ``band``: a box started in the theory's steady band (``dem_band``);
- ``checks``: head-on collision and energy conservation.

Nothing here is imported by ``import shearband_spectral``'s core paths
beyond these pure-Python modules: LAMMPS itself is only looked for when a
simulation runs (``LammpsNotFound`` names the install step).
"""
from .checks import energy_conservation, head_on_collision
from .contact import ContactModel, damping_ratio
from .engine import DEMInterrupted
from .equilibrium import dem_equilibrium, theory_Z
from .lammps import LammpsError, LammpsNotFound, locate as locate_lammps
from .band import DemBand, dem_band
from .onset import DemOnset, dem_onset
from .usf import DemUSF, dem_usf, hard_particle_limit

__all__ = ["dem_usf", "dem_onset", "dem_band", "dem_equilibrium", "DemUSF", "DemOnset", "DemBand", "hard_particle_limit", "theory_Z",
           "ContactModel", "damping_ratio", "head_on_collision", "energy_conservation", "DEMInterrupted",
           "LammpsError", "LammpsNotFound", "locate_lammps"]
