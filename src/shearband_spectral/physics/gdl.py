"""Garzó–Dufty–Lutsko (GDL) constitutive model for hard disks, d = 2.

The dimensionless functions f_i(φ, e) of eq. ConstRel:

* full model: eq. finGDL, with the cumulant ``c`` (below finGDL) and the
  starred quantities of eq. astQuantities;
* kinetic and collisional parts f_i = f_i^k + f_i^c for i in {1, 2, 3, 4, 4h}:
  eqs. finGDL_0 and finGDL_d;
* dilute dissipation f_5, f_5u: eq. f5dilute.

Variants, exactly as the paper defines them below eq. f5dilute:

``"full"``
    every f_i from eq. finGDL.
``"kinetic"`` (the paper's "dilute limit")
    f_i = f_i^k (eq. finGDL_0) for i in {1, 2, 3, 4, 4h}, f_5 and f_5u from
    eq. f5dilute.  As printed, f_i^k keep χ(φ) and G(φ) inside the starred
    quantities; we follow the printed formulas.
``"collisional"``
    f_i = f_i^c (eq. finGDL_d) for i in {1, 2, 3, 4, 4h}, f_5 and f_5u from
    eq. finGDL.

φ-derivatives are computed by the complex step ``f'(φ) = Im f(φ + i h)/h``
with h = 1e-30: no subtractive cancellation, so they are exact to round-off
(about 1e-15 relative).  Every formula here is a rational function of φ, hence
analytic, which is what the complex step needs.  At φ = φ_f the derivative is
one-sided: the dense branch of χ (see ``PairCorrelation``).
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .._validation import in_range
from .pair_correlation import PairCorrelation, PHI_FREEZING, PHI_CLOSE_PACKING

VARIANTS = ("full", "kinetic", "collisional")
F_NAMES = ("f1", "f2", "f3", "f4", "f4h", "f5", "f5u")
SQRT_PI = np.sqrt(np.pi)
_COMPLEX_STEP = 1e-30


def cumulant(e):
    """Fourth cumulant c(e) (van Noije & Ernst), the equation below finGDL.

    Vanishes at e = 1 and at e = 1/√2 (sign change)."""
    e = np.asarray(e, dtype=float)
    return 32.0 * (1.0 - e) * (1.0 - 2.0 * e**2) / (57.0 - 25.0 * e + 30.0 * e**2 - 30.0 * e**3)


def starred_quantities(phi, e, pair: PairCorrelation | None = None) -> dict:
    """ζ0*, ν_η*, κ_k*, μ_k*, ν_κ*, ω*, ν_ζ* of eq. astQuantities (d = 2)."""
    pair = pair or PairCorrelation()
    phi = np.asarray(phi)
    e = np.asarray(e, dtype=float)
    c = cumulant(e)
    chi = pair.chi(phi)
    G = phi * chi
    phi_dlnchi = phi * pair.dlnchi(phi)
    zeta0 = 0.5 * (1 - e**2) * (1 + 3 * c / 32) * chi
    nu_eta = 0.125 * (1 + e) * (7 - 3 * e) * (1 + 7 * c / 32) * chi
    nu_kappa = 0.25 * (1 + e) * (1 + 3.75 * (1 - e) + (365 - 273 * e) / 128 * c) * chi
    kappa_k = (1 + c + 0.375 * (1 + e) ** 2 * (2 * e - 1 + 0.5 * c * (1 + e)) * G) / (
        2 * (nu_kappa - 2 * zeta0))
    mu_k = (zeta0 * kappa_k * (1 + phi_dlnchi) + c / 4
            + 0.375 * (1 + e) * (1 + 0.5 * phi_dlnchi)
            * (e * (e - 1) + c / 12 * (14 - 3 * e + 3 * e**2)) * G) / (nu_kappa - 1.5 * zeta0)
    omega = (1 + e) * ((1 - e**2) * (5 * e - 1) + c / 12 * (41 - 69 * e + 3 * e**2 - 15 * e**3))
    nu_zeta = (1 + e) * (185 - 153 * e + 30 * e**2 - 30 * e**3) / 192
    return dict(zeta0=zeta0, nu_eta=nu_eta, kappa_k=kappa_k, mu_k=mu_k,
                nu_kappa=nu_kappa, omega=omega, nu_zeta=nu_zeta, c=c, chi=chi, G=G)


def _full(phi, e, pair):
    """f_i of eq. finGDL, written as printed (not as a sum of parts, so that
    the decomposition finGDL_0 + finGDL_d is an independent identity)."""
    s = starred_quantities(phi, e, pair)
    c, G = s["c"], s["G"]
    f1 = phi * (1 + (1 + e) * G)
    f3 = (1 + e) * (1 - c / 32) * phi * G / SQRT_PI
    f2 = (SQRT_PI / 8 * (1 - 0.25 * (1 + e) * (1 - 3 * e) * G) * (1 + 0.5 * (1 + e) * G)
          / (s["nu_eta"] - 0.5 * s["zeta0"]) + 0.5 * f3)
    f4 = (SQRT_PI / 2 * (1 + 0.75 * (1 + e) * G) * s["kappa_k"]
          + (1 + e) * (1 + 7 * c / 32) * phi * G / SQRT_PI)
    f4h = SQRT_PI / (2 * phi) * (1 + 0.75 * (1 + e) * G) * s["mu_k"]
    f5, f5u = _dissipation_dense(phi, e, s)
    return dict(f1=f1, f2=f2, f3=f3, f4=f4, f4h=f4h, f5=f5, f5u=f5u)


def _dissipation_dense(phi, e, s):
    """f_5, f_5u of eq. finGDL."""
    c, G = s["c"], s["G"]
    f5 = 4 / SQRT_PI * (1 - e**2) * (1 + 3 * c / 32) * phi * G
    f5u = 1.5 * (1 - e**2) * (
        3 / 32 * (s["omega"] / 8 - c / 3 * (1 + e) * (1 - 3 * e)) / (s["nu_zeta"] - 0.75 * (1 - e**2))
        - 1) * phi * G
    return f5, f5u


def _kinetic_parts(phi, e, pair):
    """f_i^k of eq. finGDL_0 for i in {1, 2, 3, 4, 4h}."""
    s = starred_quantities(phi, e, pair)
    G = s["G"]
    f2k = SQRT_PI / 8 * (1 - 0.25 * (1 + e) * (1 - 3 * e) * G) / (s["nu_eta"] - 0.5 * s["zeta0"])
    return dict(f1=phi + 0 * G, f2=f2k, f3=0 * G, f4=SQRT_PI / 2 * s["kappa_k"],
                f4h=SQRT_PI / (2 * phi) * s["mu_k"])


def _collisional_parts(phi, e, pair):
    """f_i^c of eq. finGDL_d for i in {1, 2, 3, 4, 4h}."""
    s = starred_quantities(phi, e, pair)
    c, G, chi = s["c"], s["G"], s["chi"]
    f2k = _kinetic_parts(phi, e, pair)["f2"]
    f3 = (1 + e) * (1 - c / 32) * phi * G / SQRT_PI
    return dict(
        f1=(1 + e) * phi * G,
        f2=0.5 * (1 + e) * G * f2k + 0.5 * f3,
        f3=f3,
        f4=3 * SQRT_PI / 8 * (1 + e) * G * s["kappa_k"] + (1 + e) * (1 + 7 * c / 32) * phi * G / SQRT_PI,
        f4h=3 * SQRT_PI / 8 * (1 + e) * chi * s["mu_k"],
    )


def _dissipation_dilute(phi, e):
    """f_5, f_5u of eq. f5dilute (χ → 1, and D_1 = 0 for a dilute gas)."""
    c = cumulant(e)
    f5 = 4 / SQRT_PI * (1 - e**2) * (1 + 3 * c / 32) * phi**2
    return f5, 0 * phi


@dataclass(frozen=True)
class GDLCoefficients:
    """f_i(φ, e) of eq. ConstRel for one variant, with their φ-derivatives
    (complex step, exact to round-off).  Arrays broadcast over φ and e."""

    phi: np.ndarray
    e: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    f3: np.ndarray
    f4: np.ndarray
    f4h: np.ndarray
    f5: np.ndarray
    f5u: np.ndarray
    f1_phi: np.ndarray
    f2_phi: np.ndarray
    f3_phi: np.ndarray
    f4_phi: np.ndarray
    f4h_phi: np.ndarray
    f5_phi: np.ndarray
    f5u_phi: np.ndarray

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class GDL:
    """The GDL model for hard disks.

    Parameters
    ----------
    variant : {"full", "kinetic", "collisional"}
        Which f_i to use (see module docstring).
    phi_f, phi_c : float
        Freezing and random-close-packing fractions of χ (eq. eqn:chi_T).
    """

    variant: str = "full"
    phi_f: float = PHI_FREEZING
    phi_c: float = PHI_CLOSE_PACKING

    def __post_init__(self):
        if self.variant not in VARIANTS:
            raise ValueError(f"variant must be one of {VARIANTS}, got {self.variant!r}")
        pair = PairCorrelation(self.phi_f, self.phi_c)  # validates phi_f, phi_c
        object.__setattr__(self, "phi_f", pair.phi_f)
        object.__setattr__(self, "phi_c", pair.phi_c)

    @property
    def pair(self) -> PairCorrelation:
        return PairCorrelation(self.phi_f, self.phi_c)

    def check(self, phi, e, *, e_max_open: bool = False):
        """Validate φ in (0, φ_c) and e in [0, 1] (``e_max_open``: [0, 1))."""
        phi = in_range("phi", phi, 0.0, self.phi_c, lo_open=True, hi_open=True,
                       note="0 < phi < phi_c, random close packing")
        e = in_range("e", e, 0.0, 1.0, lo_open=False, hi_open=e_max_open,
                     note="e = 1 has no uniform shear flow: T0 = f2/f5 is infinite" if e_max_open else "")
        return phi, e

    def _evaluate(self, phi, e) -> dict:
        pair = self.pair
        if self.variant == "full":
            return _full(phi, e, pair)
        if self.variant == "kinetic":
            f = _kinetic_parts(phi, e, pair)
            f["f5"], f["f5u"] = _dissipation_dilute(phi, e)
            return f
        f = _collisional_parts(phi, e, pair)
        f["f5"], f["f5u"] = _dissipation_dense(phi, e, starred_quantities(phi, e, pair))
        return f

    def coefficients(self, phi, e) -> GDLCoefficients:
        """f_i(φ, e) and ∂f_i/∂φ for this variant (eq. finGDL and its parts)."""
        phi, e = self.check(phi, e)
        phi, e = np.broadcast_arrays(phi, e)
        values = self._evaluate(phi + 1j * _COMPLEX_STEP, e)
        out = {"phi": phi, "e": e}
        for name in F_NAMES:
            v = np.broadcast_to(values[name], phi.shape)
            out[name] = np.real(v).copy()
            out[name + "_phi"] = np.imag(v) / _COMPLEX_STEP
        return GDLCoefficients(**out)

    def parts(self, phi, e) -> tuple[dict, dict]:
        """(kinetic, collisional) parts f_i^k, f_i^c for i in {1,2,3,4,4h}
        (eqs. finGDL_0, finGDL_d), independent of the variant."""
        phi, e = self.check(phi, e)
        phi, e = np.broadcast_arrays(phi, e)
        k = {n: np.broadcast_to(v, phi.shape).copy() for n, v in _kinetic_parts(phi, e, self.pair).items()}
        c = {n: np.broadcast_to(v, phi.shape).copy() for n, v in _collisional_parts(phi, e, self.pair).items()}
        return k, c
