"""The wall conditions, stated once, symbolically (``physics.walls`` says what
they are).

At each wall y = s/2 (s = ±1, the outward normal) a wall model imposes one
residual per velocity component and one for the energy, functions of the wall
values of the fields and their y-derivatives::

    u:  no slip        u − s/2
        JJ             f2 u_y + s H φ' B (u − s/2)
    v:                 v                                            (impermeable)
    w:  no slip        w;   stress-free  w_y;   JJ  f2 w_y + s H φ' B w
    T:  neumann        T_y
        flux           F = f4 √T T_y + f4h T^{3/2} φ_y              (zero heat flux)
        JJ             F − s H B [H² φ' √T (u − s/2)² − (d/2)(1 − e_w²) T^{3/2}]

with B = K_d (φ/φ_c) χ(φ) (the √T of the JJ traction cancels on both sides).
JJ with φ' = ∞ is no slip with a dissipating wall (the slip heating
H τ²/(φ' B √T) vanishes).  Li & Benyahia's variable φ'(r), r = H |u_sl|/√(3T)
(``physics.walls.li_benyahia_specularity``), enters as a function of the wall
values.

``wall_residuals`` evaluates them (complex values allowed: their complex-step
derivatives are exact), for the steady base state and the time-stepper;
``linearized_walls`` gives the linear wall conditions about a base state,
{field: (value coefficient, slope coefficient)} per residual and wall, that
every discretization turns into its boundary rows.
"""
from __future__ import annotations

import numpy as np

from ..physics.walls import collision_constant, li_benyahia_specularity
from .statement import dimension_of

WALL_FIELDS = ("phi", "u", "v", "w", "T")
COMPLEX_STEP = 1e-30


def _B(model, phi):
    return collision_constant(model.d) * phi / model.phi_c * model.pair.chi(phi)


def wall_residuals(walls, model, e, H, s: int, q: dict, qy: dict, spanwise_wall: str = "no-slip") -> dict:
    """{"u", "v", "T" (and "w" when ``q`` holds it)}: the residuals of the
    wall at y = s/2 (module docstring) from the wall values ``q`` and
    y-derivatives ``qy`` (arrays broadcast; complex allowed)."""
    walls = walls.at(s)               # a model per wall (``physics.walls.WallPair``)
    d = dimension_of(model)
    phi, u, T = q["phi"], q["u"], q["T"]
    f = model.evaluate(phi, e)
    sT = np.sqrt(T)
    flux = f["f4"] * sT * qy["T"] + f["f4h"] * T * sT * qy["phi"]
    slip = u - s / 2.0
    out = {"v": q["v"] + 0 * phi}
    if walls.idealized:
        out["u"] = slip + 0 * phi
        out["T"] = qy["T"] + 0 * phi if walls.thermal == "neumann" else flux
        if "w" in q:
            out["w"] = q["w"] + 0 * phi if spanwise_wall == "no-slip" else qy["w"] + 0 * phi
        return out
    B = _B(model, phi)
    dissipation = s * H * B * (d / 2.0) * (1 - walls.e_w ** 2) * T * sT
    if walls.no_slip:
        out["u"] = slip + 0 * phi
        out["T"] = flux + dissipation
        if "w" in q:
            out["w"] = q["w"] + 0 * phi
        return out
    spec = _specularity(walls, H, slip, T)
    out["u"] = f["f2"] * qy["u"] + s * H * spec * B * slip
    out["T"] = flux - s * H * B * H**2 * spec * sT * slip**2 + dissipation
    if "w" in q:
        out["w"] = f["f2"] * qy["w"] + s * H * spec * B * q["w"]
    return out


def _specularity(walls, H, slip, T):
    if not walls.variable_specularity:
        return walls.specularity
    r = H * np.sqrt(slip**2) / np.sqrt(3.0 * T)          # |u_sl|/√(3T̄) in the paper's units
    return li_benyahia_specularity(r, walls.mu_w, walls.e_w)


def linearized_walls(walls, model, e, H, base: dict, spanwise: bool = False, spanwise_wall: str = "no-slip") -> dict:
    """The linear wall conditions about a base state.

    ``base[s]`` = (values, y-derivatives) of the base fields at y = s/2
    (s = −1, +1; w0 = 0).  Returns {s: {residual: {field: (c_value, c_slope)}}}:
    residual' = Σ_f c_value f'(s/2) + c_slope ∂f'/∂y(s/2), the coefficients
    the complex-step derivatives of ``wall_residuals`` (exact)."""
    fields = WALL_FIELDS if spanwise else tuple(f for f in WALL_FIELDS if f != "w")
    out = {}
    for s in (-1, 1):
        q0, qy0 = base[s]
        q0 = {f: complex(q0.get(f, 0.0)) for f in fields}
        qy0 = {f: complex(qy0.get(f, 0.0)) for f in fields}
        coeffs = {}
        for f in fields:
            for which in (0, 1):
                q, qy = dict(q0), dict(qy0)
                (q if which == 0 else qy)[f] = (q if which == 0 else qy)[f] + 1j * COMPLEX_STEP
                r = wall_residuals(walls, model, e, H, s, q, qy, spanwise_wall)
                for name, val in r.items():
                    c = np.imag(val) / COMPLEX_STEP
                    if c != 0:
                        coeffs.setdefault(name, {}).setdefault(f, [0.0, 0.0])[which] = float(c)
        out[s] = {name: {f: tuple(v) for f, v in row.items()} for name, row in coeffs.items()}
    return out


def usf_wall_values(state) -> dict:
    """The USF's wall values and slopes (φ0, ±1/2, 0, 0, T0; u_y = 1)."""
    q = {"phi": float(state.phi), "v": 0.0, "w": 0.0, "T": float(state.T0)}
    qy = {"phi": 0.0, "u": 1.0, "v": 0.0, "w": 0.0, "T": 0.0}
    return {s: ({**q, "u": s / 2.0}, qy) for s in (-1, 1)}
