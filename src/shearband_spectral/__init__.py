"""shearband-spectral: when does a sheared granular flow break into shear bands?

Linear stability of the uniform shear flow of inelastic hard disks and spheres
(Shukla, Biswas & Gupta, for disks with the Garzó–Dufty–Lutsko closure), for
any Navier–Stokes-level closure (``closure``, ``closures``, ``custom_closure``).
Dedalus is optional at import time; it is only loaded by the Dedalus solver
paths.  LAMMPS (the particle simulations, ``dem_usf``, ``dem_onset``, ``dem_band``) is
looked for only when a particle simulation runs.
"""
__version__ = "0.1.0"

from .physics import (GDL, GDLCoefficients, USF, Effects, EFFECT_NAMES, PairCorrelation, cumulant, starred_quantities,
                      Closure, Coefficients, closure, closures, custom_closure, pair_correlation, PAIR_CORRELATIONS)
from .physics.friction import friction_coefficient
from .operators.reduced import (
    reduced_matrix, reduced_eigenvalues, dispersion_coefficients, dispersion_parts,
    asymptotic_eigenvalues, eigenvalues_at_wavenumber, homogeneous_modes,
)
from .solvers import Spectrum, solve, mode_eigenvalues, CrossCheckWarning
from .analysis.onset import onset_density
from .analysis.dominant import dominant, DominantMode, accumulation_point, minimum_N
from .analysis.critical import critical_width, onset_width, onset_restitution, criterion_xi
from .analysis.neutral import neutral_curve, NeutralCurve
from .analysis.maps import growth_rate_map, GrowthRateMap
from .solvers.solve import UnresolvedModesError
from .equations.base_flow import ChannelProfile
from .discretization.profile import Profile
from .analysis.complete import complete_spectrum, wall_mode_report
from .analysis.streamwise import streamwise_dominant, StreamwiseDominant, classify, essential_spectrum
from .analysis.streamwise_maps import streamwise_growth_map, streamwise_neutral_curve, winner_map
from .analysis.nonmodal import transient_growth, pseudospectrum, energy_norm, TransientGrowth, Pseudospectrum
from .analysis.bands import (
    steady_band, split_band, band_branch, band_stability, landau_coefficient, tricritical_point,
    SteadyBand, BandBranch, BandStability, LandauCoefficient, TricriticalPoint, NewtonError,
)
from .analysis.simulation import simulate, SimulationResult, SimulationInterrupted
from .analysis.three_d import (spanwise_dominant, wavevector_dominant, wavevector_growth_map, spanwise_growth_map,
                               classify_wavevector, mode_slices, WavevectorDominant)
from .operators.reduced import spanwise_matrix, spanwise_eigenvalues
from .physics.walls import WallPair, Walls, idealized, johnson_jackson, wall_pair
from .analysis.couette import couette_state, CouetteError
from .analysis.couette_profile import CouetteProfile, energy_budget
from .analysis import wall_stability       # critical width, onset density and maps with real walls
from .analysis.wall_stability import balanced_restitution
from .analysis.dem import (dem_usf, dem_onset, dem_band, dem_equilibrium, DemUSF, DemOnset, DemBand, ContactModel,
                           LammpsError, LammpsNotFound, DEMInterrupted)


def run_scene(source, out=None, *, workers: int | None = None, overwrite: bool = False, quiet: bool = True,
              executor: str | None = None, address: str | None = None):
    """Do what ``shearband run`` does and return the results.

    Parameters
    ----------
    source : path, mapping or Scene
        A scene YAML file, the mapping it would load to, or a ``Scene``.
    out : path, optional
        Output directory; default the scene's ``output.dir``, else ``out/<name>``.
        An unfinished run of the same scene there is resumed.
    workers : int, optional
        Local worker processes; default the scene's ``executor.workers``.
    overwrite : bool
        Replace an existing output directory of an earlier run.
    quiet : bool
        No progress bar (the bar only ever shows on a terminal).
    executor : {"serial", "processes", "dask"}, optional
        Overrides the scene's ``executor.kind``.
    address : str, optional
        dask scheduler address (default: a LocalCluster).

    Returns
    -------
    SceneResults
        Its ``ok`` is False and ``failed`` names every result that failed its
        own check (a ``SceneCheckWarning`` says so too); see
        ``scenes.runner.run_scene``.
    """
    from .scenes.runner import run_scene as _run
    return _run(source, out, workers=workers, overwrite=overwrite, quiet=quiet, executor=executor, address=address)

__all__ = [
    "GDL", "GDLCoefficients", "USF", "Effects", "EFFECT_NAMES", "PairCorrelation", "cumulant",
    "Closure", "Coefficients", "closure", "closures", "custom_closure", "pair_correlation", "PAIR_CORRELATIONS",
    "starred_quantities", "friction_coefficient", "reduced_matrix", "reduced_eigenvalues",
    "dispersion_coefficients", "dispersion_parts", "asymptotic_eigenvalues",
    "eigenvalues_at_wavenumber", "homogeneous_modes", "Spectrum", "solve", "mode_eigenvalues", "CrossCheckWarning",
    "onset_density", "dominant", "DominantMode", "accumulation_point", "minimum_N",
    "critical_width", "onset_width", "onset_restitution", "criterion_xi", "neutral_curve", "NeutralCurve",
    "growth_rate_map", "GrowthRateMap", "run_scene", "UnresolvedModesError", "ChannelProfile", "Profile",
    "complete_spectrum", "wall_mode_report", "streamwise_dominant", "StreamwiseDominant", "classify",
    "essential_spectrum", "streamwise_growth_map", "streamwise_neutral_curve", "winner_map", "transient_growth",
    "pseudospectrum", "energy_norm", "TransientGrowth", "Pseudospectrum",
    "steady_band", "split_band", "band_branch", "band_stability", "landau_coefficient", "tricritical_point",
    "SteadyBand", "BandBranch", "BandStability", "LandauCoefficient", "TricriticalPoint", "NewtonError",
    "simulate", "SimulationResult", "SimulationInterrupted",
    "spanwise_dominant", "wavevector_dominant", "wavevector_growth_map", "spanwise_growth_map",
    "classify_wavevector", "mode_slices", "WavevectorDominant", "spanwise_matrix", "spanwise_eigenvalues",
    "Walls", "WallPair", "idealized", "johnson_jackson", "wall_pair", "couette_state", "CouetteProfile", "CouetteError",
    "energy_budget", "balanced_restitution",
    "dem_usf", "dem_onset", "dem_band", "dem_equilibrium", "DemUSF", "DemOnset", "DemBand", "ContactModel", "LammpsError", "LammpsNotFound",
    "DEMInterrupted",
]
