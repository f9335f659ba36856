"""The scene schema's building blocks (pydantic v2): the error type, strict
models, parameter sweeps, the model block (closure, variant, effects, walls).
``analysis_specs`` holds one spec per analysis, ``schema`` the scene and its
loader."""
from __future__ import annotations

from typing import Annotated, Literal, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..physics.effects import EFFECT_NAMES


class SceneError(ValueError):
    """A scene that cannot run: bad YAML, unknown key, wrong type or value."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False, validate_default=True)


FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]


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


class WallSpec(_Strict):
    """One wall model (``physics.walls``): ``idealized`` (the paper's, with
    ``model.thermal_wall``) or ``johnson-jackson`` with a specularity in
    (0, 1] (or inf: no slip) and a wall restitution e_w in (0, 1], optionally
    Li & Benyahia's variable specularity (``variable_specularity: true`` with
    the friction coefficient ``mu_w``)."""

    kind: Literal["idealized", "johnson-jackson"] = "johnson-jackson"
    specularity: float | None = None
    e_w: float | None = None
    variable_specularity: bool = False
    mu_w: PositiveFloat | None = None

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

    def build(self, thermal: str = "neumann"):
        from ..physics.walls import idealized, johnson_jackson
        if self.kind == "idealized":
            return idealized(thermal)
        return johnson_jackson(self.specularity, self.e_w, variable_specularity=self.variable_specularity,
                               mu_w=self.mu_w)

    def wall_spec(self) -> dict:
        return {"kind": self.kind, "specularity": None if self.specularity is None else float(self.specularity),
                "e_w": None if self.e_w is None else float(self.e_w),
                "variable_specularity": bool(self.variable_specularity), "mu_w": self.mu_w}


class WallsSpec(WallSpec):
    """The walls: one model for both (the fields of ``WallSpec``), or a model
    per wall (``bottom`` at y = −1/2 and ``top`` at y = +1/2, each a
    ``WallSpec``; at least one Johnson–Jackson; an idealized wall in a pair
    has zero heat flux).  ``N``: the Chebyshev degree the steady Couette state
    starts at (raised until it is converged)."""

    kind: Literal["idealized", "johnson-jackson", "pair"] = "johnson-jackson"
    bottom: WallSpec | None = None
    top: WallSpec | None = None
    N: Annotated[int, Field(ge=16, le=512)] = 48

    @model_validator(mode="before")
    @classmethod
    def _pair_or_one(cls, data):
        if isinstance(data, dict) and ("bottom" in data or "top" in data or data.get("kind") == "pair"):
            if "bottom" not in data or "top" not in data:
                raise ValueError("a model per wall needs both bottom (y = -1/2) and top (y = +1/2)")
            one = sorted(k for k in data if k not in ("bottom", "top", "N", "kind"))
            if one:
                raise ValueError(f"{one} describe one model for both walls: with bottom and top, give them inside "
                                 "each of those")
            return {**data, "kind": "pair"}
        return data

    @model_validator(mode="after")
    def _physical(self):
        if self.kind == "pair":
            self.build()        # two idealized walls refused, named, from the physics
            return self
        return WallSpec._physical(self)

    @property
    def pair(self) -> bool:
        return self.kind == "pair"

    @property
    def kind_of_channel(self) -> str:
        return "johnson-jackson" if self.pair else self.kind

    def build(self, thermal: str = "neumann"):
        from ..physics.walls import wall_pair
        if self.pair:
            return wall_pair(self.bottom.build("flux"), self.top.build("flux"))
        return WallSpec.build(self, thermal)

    def task_spec(self) -> dict | None:
        """What the tasks get (None for idealized walls: the USF, as without ``walls``)."""
        if self.pair:
            return {"pair": {"bottom": self.bottom.wall_spec(), "top": self.top.wall_spec()}, "N": int(self.N)}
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
        return self.walls is not None and self.walls.kind_of_channel == "johnson-jackson"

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
# the in-house discretizations, for the analyses that work on their pencils directly (branches followed
# over k_x and k_z, the non-modal norms)
PencilMethod = Literal["ultraspherical", "collocation"]
