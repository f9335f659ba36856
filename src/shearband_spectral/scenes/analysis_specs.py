"""The options of every scene analysis, one pydantic model each (``ANALYSES``),
and which of them run about a base state with real walls (``WALL_ANALYSES``)."""
from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from .schema_base import (FiniteFloat, GridN, Parameters, ParamValue, PositiveFloat, PencilMethod, WallMethod,
                          _Strict, _values)


class _Analysis(_Strict):
    parameters: Parameters | None = None     # local override of the scene's parameters


class SpectrumSpec(_Analysis):
    method: WallMethod = "ultraspherical"
    N: GridN = 48
    k: Annotated[int, Field(ge=1)] | None = None
    target: FiniteFloat | None = None
    n_report: Annotated[int, Field(ge=1)] = 12
    # the solve's own check: tolerance on the leading modes against L1, and
    # whether modes missing at N are recovered on a finer grid (else reported)
    crosscheck_tol: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 1e-8
    recover: bool = True


class DominantSpec(_Analysis):
    method: Literal["analytic", "ultraspherical", "collocation", "dedalus", "dedalus-sparse"] = "analytic"
    N: GridN | None = None


class GrowthRateMapSpec(_Analysis):
    check_points: Annotated[int, Field(ge=0, le=200)] = 6
    check_method: WallMethod = "ultraspherical"


class NeutralCurveSpec(_Analysis):
    plane: Literal["H-phi", "H-e", "e-phi"] = "H-phi"
    num: Annotated[int, Field(ge=3, le=5000)] = 80
    method: Literal["closed-form", "eigenvalue"] = "closed-form"


class OnsetSpec(_Analysis):
    pass


class EigenfunctionsSpec(_Analysis):
    method: WallMethod = "ultraspherical"
    N: GridN = 48
    modes: Annotated[int, Field(ge=1, le=50)] = 3
    points: Annotated[int, Field(ge=2, le=10000)] = 201


class StreamwiseDominantSpec(_Analysis):
    """sup over k_x ∈ [0, kx_max] of the growth rate: which perturbation grows first."""
    kx_max: PositiveFloat | None = None
    n_kx: Annotated[int, Field(ge=4, le=4096)] = 64
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"
    picture: bool = True


class StreamwiseMapSpec(_Analysis):
    """A (k_x, ·) growth map (k_x swept) or the which-mode-wins map (two of φ, e, H swept)."""
    kx_max: PositiveFloat | None = None
    n_kx: Annotated[int, Field(ge=4, le=4096)] = 32
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"


class WavevectorDominantSpec(_Analysis):
    """sup over (k_x, k_z) ∈ [0, kx_max] × [0, kz_max]: which wavevector grows first (spheres)."""
    kx_max: PositiveFloat = 3.0
    kz_max: PositiveFloat = 3.0
    n_kx: Annotated[int, Field(ge=4, le=512)] = 12
    n_kz: Annotated[int, Field(ge=4, le=512)] = 12
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"
    picture: bool = True


class SpanwiseDominantSpec(_Analysis):
    """sup over k_z ∈ [0, kz_max] at k_x = 0 (spheres; exact over β with stress-free spanwise walls)."""
    kz_max: PositiveFloat | None = None
    n_kz: Annotated[int, Field(ge=4, le=4096)] = 48
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"
    picture: bool = True


class SpanwiseMapSpec(_Analysis):
    """The leading growth rate at k_x = 0 over (k_z, H), both swept (spheres)."""
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"


class TransientGrowthSpec(_Analysis):
    """Optimal transient growth G(t) (docs/nonmodal.md)."""
    t: Annotated[list[Annotated[float, Field(ge=0, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    norm: Literal["energy", "kinetic"] = "energy"
    modes: Literal["resolved", "L1", "all"] | None = None      # default: "L1" at k_x = 0, else "resolved"
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"


class PseudospectrumSpec(_Analysis):
    """ε-pseudospectra of the operator in the energy norm on a grid of z."""
    re: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] = [-0.2, 0.05]
    im: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] = [-0.5, 0.5]
    n: Annotated[int, Field(ge=2, le=400)] = 60
    norm: Literal["energy", "kinetic"] = "energy"
    modes: Literal["resolved", "L1", "all"] | None = None
    N: GridN | None = None
    method: PencilMethod = "ultraspherical"


class BranchSpec(_Analysis):
    """The branch of steady bands from its branch point on the neutral curve (docs/bands.md)."""
    parameter: Literal["H", "phi", "e"] = "H"
    window: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)]
    N: Annotated[int, Field(ge=12, le=256)] = 48
    mode: Annotated[int, Field(ge=1, le=8)] = 1
    sign: Literal[1, -1] = 1
    max_points: Annotated[int, Field(ge=2, le=5000)] = 200


class LandauSpec(_Analysis):
    """The Landau coefficient of the stationary pitchfork at (φ0, e, H_c) (docs/bands.md)."""
    tricritical: bool = False


class FrictionSpec(_Analysis):
    num: Annotated[int, Field(ge=3, le=100000)] = 200


class ConvergenceSpec(_Analysis):
    methods: list[WallMethod] = ["ultraspherical", "collocation"]
    N: list[GridN] = [12, 16, 24, 32, 48, 64, 96, 128]
    k: Annotated[int, Field(ge=1)] = 6


class FigureSpec(_Strict):
    name: str
    quick: bool = False


class CouetteSpec(_Analysis):
    """The steady Couette state between the walls: profiles, slip, wall fluxes, checks."""
    points: Annotated[int, Field(ge=2, le=10000)] = 201


class WallsMapSpec(_Analysis):
    """The leading k_x = 0 growth rate over (H, φ0) (both swept in the
    parameters) or over the wall parameters (specularity and e_w swept here)."""
    plane: Literal["H-phi", "specularity-e_w"] = "H-phi"
    specularity: ParamValue | None = None
    e_w: ParamValue | None = None
    N: Annotated[int, Field(ge=16, le=512)] | None = None

    @model_validator(mode="after")
    def _sweeps(self):
        if self.plane == "specularity-e_w":
            if self.specularity is None or self.e_w is None:
                raise ValueError("plane specularity-e_w needs specularity and e_w (lists or sweeps)")
            for name in ("specularity", "e_w"):
                bad = [v for v in _values(getattr(self, name)) if not 0 < v <= 1]
                if bad:
                    raise ValueError(f"{name} values must lie in (0, 1], got {bad[0]!r}")
        elif self.specularity is not None or self.e_w is not None:
            raise ValueError("specularity and e_w are swept only in plane specularity-e_w (plane H-phi takes "
                             "them from model.walls)")
        return self

    def values(self, name: str) -> list[float]:
        return _values(getattr(self, name))


class SimulateInit(_Strict):
    kind: Literal["mode", "noise"] = "mode"
    mode: Annotated[int, Field(ge=1)] | None = None
    index: Annotated[int, Field(ge=0)] | None = None
    amplitude: PositiveFloat = 1e-4
    n_modes: Annotated[int, Field(ge=1, le=64)] | None = None


class SimulateSpec(_Analysis):
    t_end: PositiveFloat
    dt: PositiveFloat
    N: GridN = 64
    init: SimulateInit = SimulateInit()
    seed: Annotated[int, Field(ge=0)] = 0
    snapshot_every: PositiveFloat | None = None
    checkpoint_every: PositiveFloat | None = None

    @model_validator(mode="after")
    def _steps(self):
        if self.dt > self.t_end:
            raise ValueError(f"dt={self.dt} must not exceed t_end={self.t_end}")
        if self.N % 2:
            raise ValueError(f"N={self.N} must be even for the simulation grid")
        return self

    def init_mapping(self) -> dict:
        i = self.init
        if i.kind == "noise":
            return {"kind": "noise", "amplitude": i.amplitude, **({"n_modes": i.n_modes} if i.n_modes else {})}
        if i.index is not None:
            return {"index": i.index, "amplitude": i.amplitude}
        if i.mode is not None:
            return {"mode": i.mode, "amplitude": i.amplitude}
        return {"amplitude": i.amplitude}       # simulate's default: beta = 1 of the USF, the leading mode otherwise


class DemUsfSpec(_Analysis):
    """The USF measured with particles (LAMMPS; docs/dem.md) at every (phi, e), against the scene's closure
    (disks or spheres by its d).  A list of stiffnesses extrapolates to hard particles."""
    N: Annotated[int, Field(ge=16, le=10**6)] = 400
    stiffness: Union[PositiveFloat,
                     Annotated[list[PositiveFloat], Field(min_length=2)]] = 2e4
    steps_per_contact: Annotated[float, Field(ge=10, allow_inf_nan=False)] = 50.0
    strain: PositiveFloat = 200.0
    transient: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 50.0
    blocks: Annotated[int, Field(ge=4, le=1000)] = 10
    seed: Annotated[int, Field(ge=0)] = 1


class _DemBoxSpec(_Analysis):
    """A periodic particle shear box: its height L as box heights or as multiples of 2 H_c (L_over_2Hc)."""
    L: Annotated[list[Annotated[float, Field(ge=2, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    L_over_2Hc: Annotated[list[PositiveFloat], Field(min_length=1)] | None = None
    strain: PositiveFloat = 1000.0
    aspect: Annotated[float, Field(ge=0.1, le=10, allow_inf_nan=False)] = 1.0
    stiffness: PositiveFloat = 2e4
    seed: Annotated[int, Field(ge=0)] = 1

    @model_validator(mode="after")
    def _one_of(self):
        if (self.L is None) == (self.L_over_2Hc is None):
            raise ValueError("give exactly one of L (box heights) and L_over_2Hc (multiples of 2 H_c)")
        return self


class DemOnsetSpec(_DemBoxSpec):
    """Banding in a periodic particle shear box of height L against the theory's L > 2 H_c (docs/dem.md);
    L as box heights or as multiples of 2 H_c (L_over_2Hc), at every (phi, e)."""
    amplitude: Annotated[float, Field(ge=0, le=0.9, allow_inf_nan=False)] = 0.1


class DemBandSpec(_DemBoxSpec):
    """A periodic particle shear box started in the theory's steady band of the same (phi, e, L) (docs/dem.md):
    does it hold, and how do its late profiles compare; L as box heights or multiples of 2 H_c (> 1)."""
    L_over_2Hc: Annotated[list[Annotated[float, Field(gt=1, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    strain: PositiveFloat = 400.0
    late: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 0.5


ANALYSES = {
    "spectrum": SpectrumSpec, "dominant": DominantSpec, "growth_rate_map": GrowthRateMapSpec,
    "neutral_curve": NeutralCurveSpec, "onset": OnsetSpec, "eigenfunctions": EigenfunctionsSpec,
    "friction": FrictionSpec, "convergence": ConvergenceSpec, "figure": FigureSpec, "simulate": SimulateSpec,
    "streamwise_dominant": StreamwiseDominantSpec, "streamwise_map": StreamwiseMapSpec,
    "transient_growth": TransientGrowthSpec, "pseudospectrum": PseudospectrumSpec,
    "branch": BranchSpec, "landau": LandauSpec,
    "wavevector_dominant": WavevectorDominantSpec, "spanwise_dominant": SpanwiseDominantSpec,
    "spanwise_map": SpanwiseMapSpec, "couette": CouetteSpec, "walls_map": WallsMapSpec,
    "dem_usf": DemUsfSpec, "dem_onset": DemOnsetSpec, "dem_band": DemBandSpec,
}

# what Johnson-Jackson walls allow: the analyses about any steady base state (streamwise_dominant: its k_x
# sweep is valid about any x-independent steady state; analysis.streamwise_base holds what differs)
WALL_ANALYSES = ("spectrum", "eigenfunctions", "dominant", "couette", "walls_map", "simulate", "streamwise_dominant",
                 "streamwise_map")
