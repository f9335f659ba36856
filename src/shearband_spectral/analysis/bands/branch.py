"""``BandBranch``: a branch of steady banded states, point by point.

Each point records the parameter λ, the representation ("single": one
Chebyshev series per field; "split": subdomains cut where φ = φ_f, with their
χ branches), the unknowns, the arclength tangent's λ-component (a fold where
it changes sign), the signs of det ∂R/∂z and of the bordered determinant (a
branch point where only the latter changes sign), the band's structure and
checks (``state.structure_of``/``checks_of``) and its stability to
streamwise-independent (k_x = 0) perturbations -- the bands stable there can
still be unstable at k_x ≠ 0 (``stability.band_stability``, docs/bands.md):

* "eigenvalues": the spectrum of the pencil (A, B) of the collocation problem
  about the state -- A is the Newton Jacobian itself, the generated operator
  (``linear_terms``) about the band -- for single-domain states;
* "parity": for split states, whose linearization is not that of a smooth
  base state (χ's kink moves with the perturbation), the number of unstable
  real eigenvalues is carried over from the last single-domain point and
  changed by one at every sign change of det ∂R/∂z (a real eigenvalue
  through zero: folds, branch points); "unknown" where the direction of that
  change is ambiguous.  (A Hopf bifurcation would not show there.)
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

FIELDS_STRUCT = ("amplitude", "amplitude_max", "contrast", "a1", "phi_min", "phi_max", "T_min", "T_max",
                 "shear_rate_at_densest", "shear_rate_at_most_dilute", "y_densest")


@dataclass
class BandBranch:
    """Steady banded states along one parameter (``band_branch``).

    Attributes
    ----------
    parameter : "H", "phi" or "e"; values : its values along the branch.
    fixed : the other two parameters; N; closure; mode (β of the branch point); sign.
    points : list of dicts (module docstring); ``states(i)`` rebuilds a SteadyBand.
    branch_point : the USF branch point: closed form (eq. eqn:criteria), the
        discrete operator's, their difference.
    folds : [{"index", "value", "amplitude", ...}] located folds.
    bifurcations : secondary branch points detected along the branch.
    status : "completed" (reached the end of the window), "max_points",
        "left_domain", "failed", "returned_to_usf", "topology"; message says more.
    """

    parameter: str
    fixed: dict
    N: int
    closure: str
    mode: int
    sign: int
    model: object = field(repr=False, default=None)
    effects: object = field(repr=False, default=None)
    points: list = field(default_factory=list, repr=False)
    branch_point: dict = field(default_factory=dict)
    folds: list = field(default_factory=list)
    bifurcations: list = field(default_factory=list)
    status: str = "running"
    message: str = ""
    run_time: float = 0.0
    files: list = field(default_factory=list)

    def __len__(self):
        return len(self.points)

    def _col(self, key):
        return np.array([p["structure"][key] if key in p["structure"] else np.nan for p in self.points], float)

    @property
    def values(self) -> np.ndarray:
        return np.array([p["lam"] for p in self.points], float)

    H = property(lambda self: self._param("H"))
    phi = property(lambda self: self._param("phi"))
    e = property(lambda self: self._param("e"))

    def _param(self, name):
        return self.values if self.parameter == name else np.full(len(self), float(self.fixed[name]))

    @property
    def amplitude(self) -> np.ndarray:
        """‖φ − φ0‖₂ (the time-stepper's amplitude)."""
        return self._col("amplitude")

    @property
    def amplitude_max(self) -> np.ndarray:
        """max|φ − φ0|."""
        return self._col("amplitude_max")

    @property
    def contrast(self) -> np.ndarray:
        """Band contrast max φ − min φ."""
        return self._col("contrast")

    @property
    def stable(self) -> np.ndarray:
        """True / False, or None where the stability is unknown (object array)."""
        return np.array([p["stability"].get("stable") for p in self.points], dtype=object)

    @property
    def n_unstable(self) -> np.ndarray:
        return np.array([np.nan if p["stability"].get("n_unstable") is None else p["stability"]["n_unstable"]
                         for p in self.points], float)

    @property
    def leading(self) -> np.ndarray:
        """Leading k_x = 0 eigenvalue (NaN for split points)."""
        return np.array([complex(*p["stability"]["leading"]) if p["stability"].get("leading") else np.nan
                         for p in self.points], complex)

    def state(self, i: int):
        """Point i as a ``SteadyBand``."""
        from .tracing import rebuild_problem
        from .state import make_state
        p = self.points[i]
        return make_state(rebuild_problem(self, p), p["z"], None, self.closure if p["kind"] == "single"
                          else "exact (split at phi_f)")

    def to_dict(self, states: bool = False) -> dict:
        from ..._io import _jsonable
        rows = []
        for i, p in enumerate(self.points):
            row = {"index": i, "value": p["lam"], "kind": p["kind"], "branches": p.get("branches"),
                   "fold": p.get("fold", False), "tangent_lambda": p["tangent_mu"],
                   "det_sign": p["det_sign"], "det_J_sign": p["det_J_sign"], "iterations": p["iterations"],
                   "structure": p["structure"], "checks": p["checks"], "stability": p["stability"]}
            if states:
                row["z"] = np.asarray(p["z"]).tolist()
            rows.append(row)
        return _jsonable({
            "parameter": self.parameter, "fixed": self.fixed, "N": self.N, "closure": self.closure,
            "mode": self.mode, "sign": self.sign, "variant": getattr(self.model, "variant", None),
            "effects": self.effects.as_dict() if self.effects is not None else None,
            "branch_point": self.branch_point, "folds": self.folds, "bifurcations": self.bifurcations,
            "status": self.status, "message": self.message, "run_time": self.run_time, "n_points": len(self),
            "points": rows})

    def summary(self) -> str:
        stable = self.stable
        fold = ", ".join(f"{self.parameter} = {f['value']:.6g} (A = {f['amplitude']:.4g})" for f in self.folds)
        return (f"band branch in {self.parameter} ({', '.join(f'{k}={v:g}' for k, v in self.fixed.items())}; "
                f"beta={self.mode}, N={self.N}, {self.closure}): {len(self)} points, "
                f"{self.parameter} in [{np.nanmin(self.values):.6g}, {np.nanmax(self.values):.6g}], "
                f"max amplitude {np.nanmax(self.amplitude):.4g}; folds: {fold or 'none'}; "
                f"stable points {sum(s is True for s in stable)}/{len(self)}; status {self.status}: {self.message}")

    def plot(self, ax=None, quantity: str = "amplitude", **kw):
        from .plots import plot_branch
        return plot_branch(self, ax, quantity, **kw)
