"""Scene schema (pydantic v2).  A scene says what to compute and nothing more:
only the analyses it lists run, with the effects it names.

Errors name the key path (and the line of the file), the offending value
and what is allowed, all problems of a scene at once (``SceneError``); YAML
is read with ``yaml.safe_load`` only, so tags cannot construct Python objects.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import Field, ValidationError, field_validator

from .analysis_specs import ANALYSES, WALL_ANALYSES
from .problems import did_you_mean, fmt_loc, line_of, validate, yaml_error_message
from .schema_base import ModelSpec, Parameters, SceneError, _Strict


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
    if entry.kind in WAVEVECTOR_KINDS:
        return _wavevector_problems(entry, params, model, where)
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


# analyses whose N must resolve the thinnest layer of a wavevector (the checks the run itself makes)
WAVEVECTOR_KINDS = ("spectrum", "eigenfunctions", "streamwise_dominant", "wavevector_dominant", "spanwise_dominant",
                    "spanwise_map")


def _wavevector_problems(entry: AnalysisEntry, params: Parameters, model: ModelSpec, where: tuple) -> list:
    """A grid N too small for the wavevectors an analysis solves at, found by
    validate with the library's own rules: ``solve`` refuses N below
    ``critical_layer_N`` at a spectrum's (k_x, k_z), and the sweeps below it at
    their far corner (with the banding mode's β, ``minimum_wavevector_N``)."""
    o = entry.options
    N = getattr(o, "N", None)
    if N is None or model.jj:
        return []
    if entry.kind in ("spanwise_dominant", "spanwise_map") and model.spanwise_wall == "stress-free":
        return []                     # the exact L1(beta, k_z): no grid
    from ..analysis.dominant import dominant_analytic
    from ..analysis.three_d_grid import minimum_wavevector_N
    from ..physics.base_state import USF
    from ..solvers.solve import critical_layer_N
    closure, effects = model.build(), model.effects.model_dump()
    worst = None
    points = [(p, e, H) for p in params.values("phi") for e in params.values("e") for H in params.values("H")]
    for p, e, H in points[:2000]:
        try:
            s = USF(p, e, H, closure, effects)
            if entry.kind in ("spectrum", "eigenfunctions"):
                needs = [(critical_layer_N(s, kx, kz), f"(kx, kz)=({kx:g}, {kz:g})") for kx in params.values("kx")
                         for kz in params.values("kz") if kx or kz]
            else:
                kx_max = {"streamwise_dominant": o.kx_max if getattr(o, "kx_max", None) is not None else
                          min(H / 2, 10.0), "wavevector_dominant": getattr(o, "kx_max", 0.0)}.get(entry.kind, 0.0)
                kz_max = (max(params.values("kz")) if entry.kind == "spanwise_map" else
                          0.0 if entry.kind == "streamwise_dominant" else
                          o.kz_max if o.kz_max is not None else min(H / 2, 10.0))
                beta = dominant_analytic(s).beta
                needs = [(minimum_wavevector_N(s, kx_max, kz_max, beta) if entry.kind != "streamwise_dominant" else
                          critical_layer_N(s, kx_max), f"(kx, kz) up to ({kx_max:g}, {kz_max:g})")]
        except ValueError:
            continue                   # no USF or ill-posed there: the range checks or the run say so
        for need, at in needs:
            if need > N and (worst is None or need > worst[0]):
                worst = (need, at, p, e, H)
    if worst is None:
        return []
    need, at, p, e, H = worst
    return [((*where, "N"), f"N={N} is too small for {at} at phi={p:g}, e={e:g}, H={H:g}: the thinnest layer there "
                            f"(critical layer (ν/k_x)^(1/3), spanwise layer 1/|k_z|)"
                            f"{'' if entry.kind in ('spectrum', 'eigenfunctions', 'streamwise_dominant') else ' and the banding mode'}"
                            f" need N >= {need} (or leave N out where the analysis chooses it)")]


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
        if entry.kind == "walls_map" and model.jj and model.walls.pair and \
                getattr(entry.options, "plane", None) == "specularity-e_w":
            problems.append(((*where,), "the plane specularity-e_w sweeps one model on both walls; model.walls "
                             "has a model per wall (bottom, top): use plane H-phi"))
        if entry.kind == "walls_map" and not model.jj:
            problems.append(((*where,), "needs Johnson-Jackson walls in model.walls (kind: johnson-jackson); "
                             "with idealized walls the k_x = 0 growth map is growth_rate_map"))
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
