"""A catalogue of hard states and the check every solver path must pass on
them (docs/robustness.md is generated from it by scripts/robustness_report.py
and tests/test_hard_cases.py asserts it).

For each case and path: eigenvalues finite, the dominant mode within the
stated tolerance of L1 (relative, with |ω| < 1e-6 a30 judged absolutely),
the same β, the right sign of ω^d, and no spurious neutral mode.  A path
marked ``"flagged"`` is known to be inaccurate there: it must say so itself
(its cross-check fails and warns) rather than pass a wrong number as good.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..operators.reduced import reduced_eigenvalues
from ..physics.base_state import USF
from ..solvers.solve import CrossCheckWarning, mode_eigenvalues, rate_scale
from .critical import critical_width
from .dominant import dominant

PATHS = ("ultraspherical", "collocation", "dedalus")


@dataclass(frozen=True)
class HardCase:
    name: str
    phi: float
    e: float
    H: float
    why: str
    tolerance: dict                     # path -> relative tolerance, or "error"
    beta: int | None = None             # check this mode instead of the dominant one
    not_run: dict = field(default_factory=dict)   # path -> reason

    def state(self) -> USF:
        return USF(self.phi, self.e, self.H)


def _neutral_width(sign: float) -> float:
    return float(critical_width(0.5, 0.6)) * (1 + sign * 1e-9)


# One tolerance, every path.  The error is relative to max(|ω|, 1e-6 a30), so
# on the two neutral cases (|ω| ≈ 7e-12) 1e-9 is an absolute error of
# ~1.7e-15 ≈ 8 ε a30 — a few units of double precision on the operator's own
# rate scale, which a collocation matrix with O(N²) entries just meets
# (measured 1.1e-10 at N = 27, 2.9e-10 at N = 48).  The ultraspherical path
# is also held to its own measured floor, 1e-10 (tests/test_hard_cases.py).
TOLERANCE = 1e-9
T10 = {p: TOLERANCE for p in PATHS}
CASES = (
    HardCase("close packing 0.81", 0.81, 0.6, 50, "χ large, near φ_c", T10),
    HardCase("close packing 0.819", 0.819, 0.6, 50, "χ ≈ 100: stiff coefficients", T10),
    HardCase("just below φ_f", 0.6899, 0.6, 40, "fluid branch of χ", T10),
    HardCase("at φ_f", 0.69, 0.6, 40, "one-sided (dense) derivative of χ", T10),
    HardCase("just above φ_f", 0.6901, 0.6, 40, "dense branch of χ", T10),
    HardCase("near elastic 0.999", 0.6, 0.999, 200, "T0 large, weak dissipation", T10),
    HardCase("near elastic 0.99999", 0.6, 0.99999, 200, "T0 ≈ 1e5 × its e = 0.6 value", T10),
    HardCase("perfectly inelastic", 0.6, 0.0, 20, "e = 0", T10),
    HardCase("cumulant sign change", 0.6, 1 / np.sqrt(2), 30, "c(e) = 0 at e = 1/√2", T10),
    HardCase("dilute 1e-3", 1e-3, 0.6, 20, "T'/φ' ~ 1e8: needs the equilibrated pencil on every path", T10),
    HardCase("huge channel, e = 0.9", 0.6, 0.9, 1e4, "dominant β = 225, N = 587", T10),
    HardCase("huge channel, e = 0.5", 0.6, 0.5, 1e4, "dominant β = 868, N = 2194", T10,
             not_run={"collocation": "dense N = 2194 LU (8772², 600 MB): about a minute; "
                                     "`scripts/robustness_report.py --all-cases` runs it",
                      "dedalus": "N = 2194 build: minutes; `scripts/robustness_report.py --all-cases` runs it"}),
    HardCase("narrow channel", 0.5, 0.6, 0.5, "H = 0.5: strongly damped, β = 1", T10),
    HardCase("high mode β = 200", 0.5, 0.6, 20, "mode β = 200 at H = 20, N = 524", T10, beta=200),
    HardCase("neutral, stable side", 0.5, 0.6, _neutral_width(-1), "H = H_c (1 − 1e-9): ω^d ≈ −7e-12", T10),
    HardCase("neutral, unstable side", 0.5, 0.6, _neutral_width(+1), "H = H_c (1 + 1e-9): ω^d ≈ +7e-12", T10),
)


def check(case: HardCase, path: str) -> dict:
    """Run one case on one path; returns the measured numbers and ``ok``."""
    state = case.state()
    scale = rate_scale(state)
    tol = case.tolerance.get(path)
    t0 = time.perf_counter()
    out = {"case": case.name, "path": path, "tolerance": tol}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CrossCheckWarning)
        try:
            if case.beta is not None:
                ref = complex(reduced_eigenvalues(state, case.beta)[0])
                got, spec = mode_eigenvalues(state, case.beta, method="dedalus-sparse" if path == "dedalus" else path)
                if got.size == 0:
                    raise ValueError(f"mode beta={case.beta} not resolved")
                w = complex(got[np.argmax(got.real)])
                beta_ok, lam = True, spec.eigenvalues
            else:
                a = dominant(state)
                ref = a.omega
                d = dominant(state, method=path)
                w, beta_ok, lam = d.omega, d.beta == a.beta, d.spectrum.eigenvalues
                spec = d.spectrum
        except ValueError as exc:
            out.update(seconds=time.perf_counter() - t0, error=str(exc), ok=False)
            return out
    err = abs(w - ref) / max(abs(ref), 1e-6 * scale)
    finite = bool(np.all(np.isfinite(lam)))
    no_spurious = bool(np.min(np.abs(lam)) > 1e-9 * scale) or abs(ref) < 1e-9 * scale
    sign_ok = np.sign(w.real) == np.sign(ref.real)
    if tol == "flagged":
        ok = finite and not spec.crosscheck_ok
    else:
        ok = err <= tol and beta_ok and finite and no_spurious and sign_ok
    out.update(seconds=time.perf_counter() - t0, reference=ref, omega=w, error=err, beta_ok=beta_ok,
               finite=finite, no_spurious_neutral=no_spurious, sign_ok=bool(sign_ok),
               crosscheck_ok=bool(spec.crosscheck_ok), ok=bool(ok))
    return out
