"""Scene schema (pydantic v2).  A scene says what to compute and nothing more:
only the analyses it lists run, with the effects it names.

Errors name the key path, the offending value and what is allowed
(``SceneError``); YAML is read with ``yaml.safe_load`` only, so tags cannot
construct Python objects.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..physics.effects import EFFECT_NAMES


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
    """φ, e, H: a number, a list, or {start, stop, num, spacing}."""

    phi: ParamValue = 0.5
    e: ParamValue = 0.6
    H: ParamValue = 20.0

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


class ModelSpec(_Strict):
    constitutive: Literal["gdl"] = "gdl"
    variant: Literal["full", "kinetic", "collisional"] = "full"
    phi_f: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.69
    phi_c: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 0.82
    effects: EffectsSpec = EffectsSpec()

    @model_validator(mode="after")
    def _order(self):
        if not self.phi_f < self.phi_c:
            raise ValueError(f"phi_f={self.phi_f} must be smaller than phi_c={self.phi_c}")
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


class FrictionSpec(_Analysis):
    num: Annotated[int, Field(ge=3, le=100000)] = 200


class ConvergenceSpec(_Analysis):
    methods: list[WallMethod] = ["ultraspherical", "collocation"]
    N: list[GridN] = [12, 16, 24, 32, 48, 64, 96, 128]
    k: Annotated[int, Field(ge=1)] = 6


class FigureSpec(_Strict):
    name: str
    quick: bool = False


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
        return {"mode": i.mode or 1, "amplitude": i.amplitude}


ANALYSES = {
    "spectrum": SpectrumSpec, "dominant": DominantSpec, "growth_rate_map": GrowthRateMapSpec,
    "neutral_curve": NeutralCurveSpec, "onset": OnsetSpec, "eigenfunctions": EigenfunctionsSpec,
    "friction": FrictionSpec, "convergence": ConvergenceSpec, "figure": FigureSpec, "simulate": SimulateSpec,
}


class AnalysisEntry(_Strict):
    kind: str
    options: Any

    @classmethod
    def parse(cls, raw, where: str):
        if isinstance(raw, str):
            kind, opts = raw, {}
        elif isinstance(raw, dict) and len(raw) == 1:
            kind, opts = next(iter(raw.items()))
            opts = {} if opts is None else opts
        else:
            raise SceneError(f"{where}: each analysis is a name or a one-key mapping {{name: {{options}}}}, "
                             f"got {raw!r}; allowed names: {sorted(ANALYSES)}")
        if kind not in ANALYSES:
            raise SceneError(f"{where}: unknown analysis {kind!r}; allowed: {sorted(ANALYSES)}")
        if not isinstance(opts, dict):
            raise SceneError(f"{where}.{kind}: options must be a mapping, got {opts!r}")
        return cls(kind=kind, options=_validate(ANALYSES[kind], opts, f"{where}.{kind}"))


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


_BRANCH_TAGS = {"float", "int", "str", "bool", "list[float]", "list[int]", "Sweep", "none"}


def _is_branch(part) -> bool:
    return isinstance(part, str) and (part in _BRANCH_TAGS or part.startswith("function-") or "[" in part)


def _fmt_loc(loc) -> str:
    out = ""
    for part in loc:
        if _is_branch(part):
            continue
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


UNION_HELP = "must be a number, a list of numbers, or a sweep {start, stop, num, spacing: lin|log}"


def _validate(model_cls, data, where: str = ""):
    try:
        return model_cls.model_validate(data)
    except ValidationError as exc:
        by_loc: dict = {}
        for err in exc.errors():
            loc = _fmt_loc(err["loc"])
            loc = f"{where}.{loc}" if where and loc else (where or loc)
            msg = err["msg"]
            if err["type"] == "extra_forbidden":
                allowed = sorted(model_cls_at(model_cls, [p for p in err["loc"][:-1] if not _is_branch(p)]).model_fields)
                msg = f"unknown key; allowed keys: {allowed}"
            by_loc.setdefault(loc, []).append((msg, err.get("input"), any(_is_branch(p) for p in err["loc"])))
        lines = []
        for loc, errs in by_loc.items():
            if len(errs) > 1 and all(b for _, _, b in errs):
                lines.append(f"{loc}: {UNION_HELP} (got {errs[0][1]!r})")
            else:
                lines.extend(f"{loc}: {m} (got {v!r})" for m, v, _ in errs)
        raise SceneError("invalid scene:\n  " + "\n  ".join(dict.fromkeys(lines))) from None


def model_cls_at(model_cls, loc):
    """The pydantic model class reached by following ``loc`` (for 'allowed keys')."""
    cls = model_cls
    for part in loc:
        field = cls.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            continue
        ann = field.annotation
        for cand in getattr(ann, "__args__", (ann,)):
            if isinstance(cand, type) and issubclass(cand, BaseModel):
                cls = cand
                break
    return cls


def _check_ranges(scene: Scene, mapping: dict):
    """Physical ranges of parameters (need φ_c from the model)."""
    def check(params: Parameters, where: str):
        for v in params.values("phi"):
            if not 0 < v < scene.model.phi_c:
                raise SceneError(f"{where}.phi: must lie in (0, phi_c={scene.model.phi_c}) (got {v!r})")
        for v in params.values("e"):
            if not 0 <= v < 1:
                raise SceneError(f"{where}.e: must lie in [0, 1); e = 1 has no uniform shear flow (got {v!r})")
        for v in params.values("H"):
            if not v > 0:
                raise SceneError(f"{where}.H: must be > 0, the channel width in particle diameters (got {v!r})")
    check(scene.parameters, "parameters")
    for i, a in enumerate(scene.analyses):
        p = getattr(a.options, "parameters", None)
        if p is not None:
            check(p, f"analyses[{i}].{a.kind}.parameters")


def load_scene(source) -> Scene:
    """A Scene from a path, YAML text or a mapping (validated; SceneError on failure)."""
    if isinstance(source, Scene):
        return source
    if isinstance(source, dict):
        data = source
    else:
        path = Path(source)
        try:
            text = path.read_text()
        except OSError as exc:
            raise SceneError(f"cannot read scene file {str(path)!r}: {exc.strerror}") from None
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise SceneError(f"{path}: not valid YAML (safe_load): {exc}") from None
    if not isinstance(data, dict):
        raise SceneError(f"a scene must be a YAML mapping of keys (name, model, parameters, analyses, output), "
                         f"got {type(data).__name__}: {data!r}"[:300])
    data = dict(data)
    raw = data.pop("analyses", None)
    if raw is None:
        raise SceneError("analyses: missing; list at least one of " + str(sorted(ANALYSES)))
    if not isinstance(raw, list) or not raw:
        raise SceneError(f"analyses: must be a non-empty list, got {raw!r}")
    entries = [AnalysisEntry.parse(r, f"analyses[{i}]") for i, r in enumerate(raw)]
    scene = _validate(Scene, {**data, "analyses": []})
    scene.analyses = entries
    _check_ranges(scene, data)
    return scene
