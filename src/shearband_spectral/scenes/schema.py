"""Scene schema (pydantic v2).  A scene says what to compute and nothing more:
only the analyses it lists run, with the effects it names.

Errors name the key path (and the line of the file), the offending value
and what is allowed, all problems of a scene at once (``SceneError``); YAML
is read with ``yaml.safe_load`` only, so tags cannot construct Python objects.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..physics.effects import EFFECT_NAMES
from .problems import did_you_mean, fmt_loc, line_of, validate, yaml_error_message


class SceneError(ValueError):
    """A scene that cannot run: bad YAML, unknown key, wrong type or value."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False, validate_default=True)


FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]


class Sweep(_Strict):
    start: FiniteFloat
    stop: FiniteFloat
    num: Annotated[int, Field(ge=1, le=100000)]
    spacing: Literal["lin", "log"] = "lin"

    @model_validator(mode="after")
    def _log_positive(self):
        if self.spacing == "log" and (self.start <= 0 or self.stop <= 0):
            raise ValueError("a log sweep needs start > 0 and stop > 0")
        return self

    def values(self) -> list[float]:
        f = np.geomspace if self.spacing == "log" else np.linspace
        return [float(v) for v in f(self.start, self.stop, self.num)]


ParamValue = Union[FiniteFloat, Annotated[list[FiniteFloat], Field(min_length=1)], Sweep]


def _values(v) -> list[float]:
    if isinstance(v, Sweep):
        return v.values()
    if isinstance(v, list):
        return [float(x) for x in v]
    return [float(v)]


class Parameters(_Strict):
    """φ, e, H and the streamwise and spanwise wavenumbers k_x, k_z (units of
    1/h): a number, a list, or {start, stop, num, spacing}.  k_x is used by
    the analyses that take it (spectrum, eigenfunctions, streamwise_map), k_z
    (spheres, d = 3) by spectrum, eigenfunctions and spanwise_map; 0 is the
    paper's in-plane, streamwise-independent problem."""

    phi: ParamValue = 0.5
    e: ParamValue = 0.6
    H: ParamValue = 20.0
    kx: ParamValue = 0.0
    kz: ParamValue = 0.0

    def values(self, name: str) -> list[float]:
        return _values(getattr(self, name))

    def is_sweep(self, name: str) -> bool:
        return len(self.values(name)) > 1


class EffectsSpec(_Strict):
    dufour: bool = True
    dissipation_divergence: bool = True
    bulk_viscosity: bool = True
    viscous_heating: bool = True


assert tuple(EffectsSpec.model_fields) == EFFECT_NAMES


Fraction = Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)]
CUSTOM_FUNCTIONS = ("f1", "f2", "f3", "f4", "f4h", "f5", "f5u")


WALL_KINDS = ("idealized", "johnson-jackson")


class WallsSpec(_Strict):
    """The walls (``physics.walls``): ``idealized`` (the paper's, with
    ``model.thermal_wall``) or ``johnson-jackson`` with a specularity in
    (0, 1] (or inf: no slip) and a wall restitution e_w in (0, 1], optionally
    Li & Benyahia's variable specularity (``variable_specularity: true`` with
    the friction coefficient ``mu_w``).  ``N``: the Chebyshev degree the
    steady Couette state starts at (raised until it is converged)."""

    kind: Literal["idealized", "johnson-jackson"] = "johnson-jackson"
    specularity: float | None = None
    e_w: float | None = None
    variable_specularity: bool = False
    mu_w: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    N: Annotated[int, Field(ge=16, le=512)] = 48

    @field_validator("specularity")
    @classmethod
    def _specularity(cls, v):
        if v is not None and not (v == float("inf") or 0 < v <= 1):
            raise ValueError(f"must lie in (0, 1] (0 would be a specular wall with no traction: no Couette flow), "
                             f"or be inf (.inf in YAML) for no slip")
        return v

    @field_validator("e_w")
    @classmethod
    def _e_w(cls, v):
        if v is not None and not 0 < v <= 1:
            raise ValueError("the particle-wall restitution must lie in (0, 1]")
        return v

    @model_validator(mode="after")
    def _physical(self):
        if self.kind == "idealized":
            given = [k for k in ("specularity", "e_w", "mu_w") if getattr(self, k) is not None]
            if given or self.variable_specularity:
                raise ValueError(f"{given or ['variable_specularity']} apply to johnson-jackson walls, not to "
                                 "idealized ones (whose thermal wall is model.thermal_wall)")
            return self
        missing = [k for k in ("specularity", "e_w") if getattr(self, k) is None]
        if missing:
            raise ValueError(f"johnson-jackson walls need {missing} (specularity in (0, 1], or inf for no slip; "
                             "e_w, the particle-wall restitution, in (0, 1])")
        self.build()          # the ranges, named, from the physics
        return self

    def build(self):
        from ..physics.walls import idealized, johnson_jackson
        if self.kind == "idealized":
            return idealized()
        return johnson_jackson(self.specularity, self.e_w, variable_specularity=self.variable_specularity,
                               mu_w=self.mu_w)

    def task_spec(self) -> dict | None:
        """What the tasks get (None for idealized walls: the USF, as without ``walls``)."""
        if self.kind == "idealized":
            return None
        return {"specularity": float(self.specularity), "e_w": float(self.e_w),
                "variable_specularity": bool(self.variable_specularity), "mu_w": self.mu_w, "N": int(self.N)}


class ModelSpec(_Strict):
    """The closure (``closure`` and its options; ``custom`` with d, chi or
    pair, the f_i and definitions as expressions), the effect switches and
    the perturbation's thermal wall."""

    closure: str = "gdl-disks"
    variant: str | None = None
    pair: str | None = None
    phi_f: Fraction | None = None
    phi_c: Fraction | None = None
    phi_mu: Fraction | None = None
    nu_zeta: Literal["printed", "derived"] | None = None
    zeta_u: Literal["first-sonine", "mfix"] | None = None
    alpha: FiniteFloat | None = None
    # a user-defined closure (closure: custom)
    d: Literal[2, 3] | None = None
    chi: str | None = None
    f1: str | None = None
    f2: str | None = None
    f3: str | None = None
    f4: str | None = None
    f4h: str | None = None
    f5: str | None = None
    f5u: str | None = None
    definitions: dict[str, str] | None = None
    name: str | None = None          # the custom closure's label on tables and figures
    effects: EffectsSpec = EffectsSpec()
    # the perturbation's thermal wall: dT'/dy = 0 as printed, or zero heat flux (docs/wall_modes.md)
    thermal_wall: Literal["neumann", "flux"] = "neumann"
    # the spanwise velocity's wall condition (spheres, k_z != 0): w' = 0 or dw'/dy = 0 (docs/three_d.md)
    spanwise_wall: Literal["no-slip", "stress-free"] = "no-slip"
    # the walls: idealized (default) or Johnson-Jackson (docs/walls.md)
    walls: WallsSpec | None = None

    @property
    def jj(self) -> bool:
        """Johnson–Jackson walls: every task's state is the steady Couette state."""
        return self.walls is not None and self.walls.kind == "johnson-jackson"

    def closure_spec(self) -> dict:
        """``{"closure": name, **options}``: what ``physics.closures.as_closure`` builds."""
        keys = [k for k in type(self).model_fields
                if k not in ("closure", "effects", "thermal_wall", "spanwise_wall", "walls")]
        return {"closure": self.closure, **{k: getattr(self, k) for k in keys if getattr(self, k) is not None}}

    def build(self):
        """The closure itself (validated on construction)."""
        from ..physics.closures import as_closure
        return as_closure(self.closure_spec())

    @model_validator(mode="after")
    def _valid_closure(self):
        from ..physics.closures import closures
        if self.closure not in closures():
            raise ValueError(f"closure={self.closure!r} is not known; choose one of {list(closures())}")
        custom = [k for k in ("d", "chi", "definitions", "name") + CUSTOM_FUNCTIONS if getattr(self, k) is not None]
        if self.closure != "custom" and custom:
            raise ValueError(f"{custom} define a user-defined closure: give closure: custom (got {self.closure!r})")
        self.build()            # every other problem (options, expressions, the USF's existence) from the closure
        if self.jj and self.thermal_wall != "neumann":
            raise ValueError(f"thermal_wall={self.thermal_wall!r} applies to idealized walls; Johnson-Jackson "
                             "walls set their own energy flux (model.walls)")
        return self


WallMethod = Literal["ultraspherical", "collocation", "dedalus", "dedalus-sparse"]
GridN = Annotated[int, Field(ge=8, le=8192)]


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
    kx_max: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    n_kx: Annotated[int, Field(ge=4, le=4096)] = 64
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"
    picture: bool = True


class StreamwiseMapSpec(_Analysis):
    """A (k_x, ·) growth map (k_x swept) or the which-mode-wins map (two of φ, e, H swept)."""
    kx_max: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    n_kx: Annotated[int, Field(ge=4, le=4096)] = 32
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"


class WavevectorDominantSpec(_Analysis):
    """sup over (k_x, k_z) ∈ [0, kx_max] × [0, kz_max]: which wavevector grows first (spheres)."""
    kx_max: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 3.0
    kz_max: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 3.0
    n_kx: Annotated[int, Field(ge=4, le=512)] = 12
    n_kz: Annotated[int, Field(ge=4, le=512)] = 12
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"
    picture: bool = True


class SpanwiseDominantSpec(_Analysis):
    """sup over k_z ∈ [0, kz_max] at k_x = 0 (spheres; exact over β with stress-free spanwise walls)."""
    kz_max: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    n_kz: Annotated[int, Field(ge=4, le=4096)] = 48
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"
    picture: bool = True


class SpanwiseMapSpec(_Analysis):
    """The leading growth rate at k_x = 0 over (k_z, H), both swept (spheres)."""
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"


class TransientGrowthSpec(_Analysis):
    """Optimal transient growth G(t) (docs/nonmodal.md)."""
    t: Annotated[list[Annotated[float, Field(ge=0, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    norm: Literal["energy", "kinetic"] = "energy"
    modes: Literal["resolved", "L1", "all"] | None = None      # default: "L1" at k_x = 0, else "resolved"
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"


class PseudospectrumSpec(_Analysis):
    """ε-pseudospectra of the operator in the energy norm on a grid of z."""
    re: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] = [-0.2, 0.05]
    im: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] = [-0.5, 0.5]
    n: Annotated[int, Field(ge=2, le=400)] = 60
    norm: Literal["energy", "kinetic"] = "energy"
    modes: Literal["resolved", "L1", "all"] | None = None
    N: GridN | None = None
    method: Literal["ultraspherical", "collocation"] = "ultraspherical"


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
    amplitude: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 1e-4
    n_modes: Annotated[int, Field(ge=1, le=64)] | None = None


class SimulateSpec(_Analysis):
    t_end: Annotated[float, Field(gt=0, allow_inf_nan=False)]
    dt: Annotated[float, Field(gt=0, allow_inf_nan=False)]
    N: GridN = 64
    init: SimulateInit = SimulateInit()
    seed: Annotated[int, Field(ge=0)] = 0
    snapshot_every: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    checkpoint_every: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None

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
    stiffness: Union[Annotated[float, Field(gt=0, allow_inf_nan=False)],
                     Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False)]], Field(min_length=2)]] = 2e4
    steps_per_contact: Annotated[float, Field(ge=10, allow_inf_nan=False)] = 50.0
    strain: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 200.0
    transient: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 50.0
    blocks: Annotated[int, Field(ge=4, le=1000)] = 10
    seed: Annotated[int, Field(ge=0)] = 1


class _DemBoxSpec(_Analysis):
    """A periodic particle shear box: its height L as box heights or as multiples of 2 H_c (L_over_2Hc)."""
    L: Annotated[list[Annotated[float, Field(ge=2, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    L_over_2Hc: Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False)]], Field(min_length=1)] | None = None
    strain: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 1000.0
    aspect: Annotated[float, Field(ge=0.1, le=10, allow_inf_nan=False)] = 1.0
    stiffness: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 2e4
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
    strain: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 400.0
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

# what Johnson-Jackson walls allow: the analyses about any steady base state
WALL_ANALYSES = ("spectrum", "eigenfunctions", "dominant", "couette", "walls_map", "simulate")


class AnalysisEntry(_Strict):
    kind: str
    options: Any

    @classmethod
    def parse(cls, raw, where: tuple):
        """(entry or None, problems); problems are (location, message) pairs."""
        if isinstance(raw, str):
            kind, opts = raw, {}
        elif isinstance(raw, dict) and len(raw) == 1:
            kind, opts = next(iter(raw.items()))
            opts = {} if opts is None else opts
        else:
            return None, [(where, f"each analysis is a name or a one-key mapping {{name: {{options}}}}, "
                                  f"got {raw!r}; allowed names: {sorted(ANALYSES)}")]
        if kind not in ANALYSES:
            return None, [(where, f"unknown analysis {kind!r}{did_you_mean(kind, ANALYSES)}; "
                                  f"allowed: {sorted(ANALYSES)}")]
        if not isinstance(opts, dict):
            return None, [((*where, kind), f"options must be a mapping, got {opts!r}")]
        options, problems = validate(ANALYSES[kind], opts, (*where, kind))
        return (None if problems else cls(kind=kind, options=options)), problems


class Output(_Strict):
    dir: str | None = None
    formats: list[Literal["json", "csv", "png", "netcdf"]] = ["json", "csv", "png"]

    @field_validator("formats")
    @classmethod
    def _json_always(cls, v):
        return ["json"] + [f for f in dict.fromkeys(v) if f != "json"]


class ExecutorSpec(_Strict):
    kind: Literal["serial", "processes", "dask"] = "serial"
    workers: Annotated[int, Field(ge=1, le=1024)] = 1
    address: str | None = None


class Scene(_Strict):
    name: str = "scene"
    description: str = ""
    model: ModelSpec = ModelSpec()
    parameters: Parameters = Parameters()
    analyses: list[AnalysisEntry]
    output: Output = Output()
    executor: ExecutorSpec = ExecutorSpec()


def _range_problems(params: Parameters, where: tuple, phi_c: float) -> list:
    """Physical ranges of φ, e, H (φ's needs the closure's φ_c, or φ_μ)."""
    rules = {"phi": (lambda v: 0 < v < phi_c, f"must lie in (0, phi_c={phi_c:g}) of the closure"),
             "e": (lambda v: 0 <= v < 1, "must lie in [0, 1); e = 1 has no uniform shear flow"),
             "H": (lambda v: v > 0, "must be > 0, the channel width in particle diameters"),
             "kx": (lambda v: v >= 0, "must be >= 0 (the spectrum at -kx is the conjugate of that at kx)"),
             "kz": (lambda v: v >= 0, "must be >= 0 (the spectrum at -kz is the one at kz)")}
    out = []
    for name, (ok, allowed) in rules.items():
        vals = params.values(name)
        bad = [v for v in vals if not ok(v)]
        if bad:
            count = f"; {len(bad)} of {len(vals)} values" if len(vals) > 1 else ""
            out.append(((*where, name), f"{allowed} (got {bad[0]!r}{count})"))
    return out


def _combination_problems(entry: AnalysisEntry, params: Parameters, where: tuple) -> list:
    """What a single analysis needs of its (local or scene) parameters."""
    if entry.kind == "growth_rate_map":
        axes = [a for a in ("phi", "e", "H") if params.is_sweep(a)]
        if len(axes) != 2:
            return [(where, f"needs exactly two swept parameters (of phi, e, H), got {axes or 'none'}")]
    if entry.kind == "streamwise_map":
        axes = [a for a in ("phi", "e", "H", "kx") if params.is_sweep(a)]
        if len(axes) != 2:
            return [(where, f"needs exactly two swept parameters (of phi, e, H, kx), got {axes or 'none'}")]
    if entry.kind in ("growth_rate_map", "dominant", "onset", "neutral_curve", "friction", "streamwise_dominant",
                      "simulate", "convergence", "wavevector_dominant", "spanwise_dominant", "couette",
                      "walls_map") and params.is_sweep("kx"):
        return [(where, "does not take a swept kx (k_x enters spectrum, eigenfunctions and streamwise_map)")]
    if entry.kind == "walls_map":
        axes = [a for a in ("phi", "e", "H") if params.is_sweep(a)]
        want = ["phi", "H"] if entry.options.plane == "H-phi" else []
        if axes != want:
            return [(where, f"plane {entry.options.plane} needs {'phi and H swept' if want else 'a single (phi, e, H)'} "
                            f"in the parameters, got swept {axes or 'none'}")]
    if entry.kind == "spanwise_map":
        axes = [a for a in ("phi", "e", "H", "kz") if params.is_sweep(a)]
        if not {"kz", "H"} <= set(axes):
            return [(where, f"needs kz and H swept (the (k_z, H) plane), got {axes or 'none'}")]
    elif entry.kind not in ("spectrum", "eigenfunctions") and params.is_sweep("kz"):
        return [(where, "does not take a swept kz (k_z enters spectrum, eigenfunctions and spanwise_map)")]
    elif entry.kind not in ("spectrum", "eigenfunctions") and any(v != 0 for v in params.values("kz")):
        # a k_z the analysis would not use must not pass as if it had been
        return [(where, f"does not take kz (got {params.values('kz')[0]:g}; k_z enters spectrum, eigenfunctions "
                        "and spanwise_map; wavevector_dominant and spanwise_dominant take their own kz range)")]
    return []


def _grid_problems(entry: AnalysisEntry, params: Parameters, model: ModelSpec, where: tuple) -> list:
    """A grid the run would refuse, found by validate: a wall-bounded
    ``dominant`` needs N >= minimum_N of the dominant β at every point (the
    exact L1 result says which β; the library's own rule, ``analysis.dominant``)."""
    o = entry.options
    if entry.kind != "dominant" or o.N is None:
        return []
    if o.method == "analytic":
        return [((*where, "N"), f"N={o.N} is given, but method 'analytic' (L1 over every beta, exact) uses no grid; "
                                "give a wall-bounded method (method: ultraspherical, collocation, dedalus) to solve "
                                "on N, or leave N out")]
    from ..analysis.dominant import dominant_analytic
    from ..physics.base_state import USF
    from ..solvers.solve import minimum_N
    closure, effects = model.build(), model.effects.model_dump()
    worst = None
    points = [(p, e, H) for p in params.values("phi") for e in params.values("e") for H in params.values("H")]
    for p, e, H in points[:2000]:
        try:
            d = dominant_analytic(USF(p, e, H, closure, effects))
        except ValueError:
            continue                   # no USF or ill-posed there: the range checks or the run say so
        beta = d.beta if d.beta is not None else (d.beta_range[0] if d.beta_range else None)
        if beta is not None and minimum_N(beta) > o.N and (worst is None or minimum_N(beta) > worst[0]):
            worst = (minimum_N(beta), beta, p, e, H)
    if worst is None:
        return []
    need, beta, p, e, H = worst
    return [((*where, "N"), f"N={o.N} is too small: the dominant mode at phi={p:g}, e={e:g}, H={H:g} has "
                            f"beta={beta}, which needs N >= {need} (or leave N out: the minimum is chosen)")]


def _try(model_cls, raw, default):
    try:
        return model_cls.model_validate(raw if raw is not None else {})
    except ValidationError:
        return default          # its problems are reported with the scene's


def _partial(model_cls, raw):
    """``model_cls`` from the keys of ``raw`` that are valid on their own (the
    others are reported already), so that the checks of the good values still
    run: one wrong-typed value must not hide the rest of a file's problems."""
    if not isinstance(raw, dict):
        return None
    good = {k: v for k, v in raw.items() if _try(model_cls, {k: v}, None) is not None}
    return _try(model_cls, good, None)


_KINDS = {list: "a list", str: "a string", int: "a number", float: "a number", bool: "true/false"}


def load_scene(source) -> Scene:
    """A Scene from a YAML file (path), a mapping, or a Scene (validated).

    Every problem of the scene is reported at once in one ``SceneError``: key
    path (and, for a file, its line), the value, what is allowed."""
    if isinstance(source, Scene):
        return source
    path, root = None, None
    if isinstance(source, dict):
        data = source
    else:
        path = Path(source)
        try:
            text = path.read_text()
        except OSError as exc:
            raise SceneError(f"cannot read scene file {str(path)!r}: {exc.strerror}") from None
        try:
            root = yaml.compose(text, Loader=yaml.SafeLoader)
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise SceneError(yaml_error_message(path, exc)) from None
        if data is None:
            raise SceneError(f"{path}: the scene file is empty (nothing but blanks or comments); a scene needs "
                             "at least a list of analyses, e.g.\n  name: mine\n  analyses: [dominant]")
    if not isinstance(data, dict):
        raise SceneError((f"{path}: " if path else "") + "a scene must be a YAML mapping of keys (name, model, "
                         f"parameters, analyses, output), got {_KINDS.get(type(data), type(data).__name__)}: "
                         f"{data!r}"[:300])
    data = dict(data)
    raw = raw_analyses = data.pop("analyses", None)
    problems, entries = [], []
    if raw is None:
        problems.append((("analyses",), "missing; list at least one of " + str(sorted(ANALYSES))))
    elif not isinstance(raw, list) or not raw:
        problems.append((("analyses",), f"must be a non-empty list, got {raw!r}"))
    else:
        for i, r in enumerate(raw):
            entry, errs = AnalysisEntry.parse(r, ("analyses", i))
            entries.append(entry)
            problems += errs
    scene, errs = validate(Scene, {**data, "analyses": []})
    problems += errs
    # ranges and combinations, checked even when other keys are wrong
    model = scene.model if scene else _try(ModelSpec, data.get("model"), None)
    if model is None and isinstance(data.get("model"), dict):
        # a wrong effect or wall key must not hide the closure's domain from the range checks
        raw = {k: v for k, v in data["model"].items() if k not in ("effects", "thermal_wall", "walls")}
        model = _try(ModelSpec, raw, None)
    built = model.build() if model is not None else (None if data.get("model") else ModelSpec().build())
    phi_max = built.phi_max if built is not None else 1.0
    dimension = built.d if built is not None else 3          # unknown closure: its own problem is reported
    model = model or ModelSpec()
    params = scene.parameters if scene else (_try(Parameters, data.get("parameters"), None)
                                             or _partial(Parameters, data.get("parameters")))
    if params is not None:
        problems += _range_problems(params, ("parameters",), phi_max)
    for i, entry in enumerate(entries):
        if entry is None:
            # its options failed; the good values of its local parameters are still range-checked
            r = raw_analyses[i] if isinstance(raw_analyses, list) else None
            if isinstance(r, dict) and len(r) == 1:
                kind, opts = next(iter(r.items()))
                local = _partial(Parameters, (opts or {}).get("parameters")) if isinstance(opts, dict) else None
                if local is not None:
                    problems += _range_problems(local, ("analyses", i, kind, "parameters"), phi_max)
            continue
        where = ("analyses", i, entry.kind)
        local = getattr(entry.options, "parameters", None)
        if local is not None:
            problems += _range_problems(local, (*where, "parameters"), phi_max)
        if (local or params) is not None:
            problems += _combination_problems(entry, local or params, where)
            if not problems:
                problems += _grid_problems(entry, local or params, model, where)
        wants_z = entry.kind in ("wavevector_dominant", "spanwise_dominant", "spanwise_map") or \
            any(v != 0 for v in (local or params or Parameters()).values("kz"))
        if wants_z and dimension != 3:
            problems.append(((*where,), f"spanwise perturbations (k_z, w') need a sphere closure (d = 3); the "
                             f"model is {model.closure!r} (d = {dimension}): disks have no z direction"))
        if model.jj and entry.kind not in WALL_ANALYSES:
            problems.append(((*where,), f"needs the uniform shear flow (closed-form L1, USF-only machinery), but "
                             f"with Johnson-Jackson walls (model.walls) the base state is the non-uniform Couette "
                             f"state; with these walls use {', '.join(WALL_ANALYSES)}"))
        if entry.kind == "walls_map" and not model.jj:
            problems.append(((*where,), "needs Johnson-Jackson walls in model.walls (kind: johnson-jackson); "
                             "with idealized walls the k_x = 0 growth map is growth_rate_map"))
        if model.jj and (any(v != 0 for v in (local or params or Parameters()).values("kz"))):
            problems.append(((*where,), "Johnson-Jackson walls take in-plane perturbations (k_z = 0) only here"))
        if model.thermal_wall == "flux" and entry.kind in ("branch", "landau"):
            problems.append((("model", "thermal_wall"), f"'flux' applies to the linear operators about the USF; "
                             f"{entry.kind} does not take it (the band solver keeps eq. BCsPerturbed)"))
    kinds = [e.kind for e in entries if e is not None]
    if "parameters" in data and kinds and all(k == "figure" for k in kinds):
        problems.append((("parameters",), "a figure draws the paper's own states (each fixes its phi, e, H and "
                         "sweeps); these parameters would be ignored: remove them"))
    if problems:
        found = [(line_of(root, loc) if root is not None else None, loc, msg) for loc, msg in dict.fromkeys(problems)]
        found.sort(key=lambda f: f[0] or 0)      # file order (stable: key order without a file)
        lines = [(f"line {line}: " if line else "") + (f"{fmt_loc(loc)}: " if loc else "") + msg
                 for line, loc, msg in found]
        head = f"invalid scene {str(path)!r}" if path else "invalid scene"
        n = len(lines)
        raise SceneError(f"{head} ({n} problem{'s' if n > 1 else ''}):\n  " + "\n  ".join(lines))
    scene.analyses = entries
    return scene
