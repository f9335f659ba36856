"""Scene analyses between Johnson–Jackson walls (the science is in
``analysis.couette`` and ``analysis.wall_stability``).

With ``model.walls`` of kind johnson-jackson the state of every task is the
steady Couette state of its (φ0, e, H) between those walls, built once per
point and process (``couette_of``, cached) at the first degree whose spectral
drift is below 1e-8.  ``couette``: that state — a CSV of y, φ, u, T and a
picture of u, φ, T across the channel with the slip marked, the wall heat
fluxes and the checks (Newton residual, drift, the integrated energy
balance).  ``walls_map``: the leading k_x = 0 growth rate over (H, φ0) or
over the wall parameters (specularity, e_w), with the neutral line.

A point without a steady state (the continuation from the idealized walls
stops, ``CouetteError``) is bad input for the single-point analyses (the CLI
exits 2 and writes nothing; the message says how far the continuation got)
and a marked hole ("no steady state") in a map.
"""
from __future__ import annotations

import json
from functools import lru_cache

import numpy as np

from ..analysis.couette import CouetteError, energy_budget
from ..analysis.wall_stability import (balanced_restitution, growth_map, leading_mode, resolved_couette,
                                       unresolved_reason)
from ..physics.walls import johnson_jackson, wall_pair
from .outputs import save_figure, write_csv
from .plot_common import LABEL, at, plt_, status_columns

BUDGET_TOL = 1e-8      # the integrated energy balance of a converged state (measured ≤ 1e-13)
# map points without a number, and why: no steady state found (the continuation stopped), or one that is not
# converged (its density crosses the kink of chi at phi_f); holes are marked, not failed checks
HOLES = ("no steady state", "base state unresolved")


def walls_of(spec: dict, specularity=None, e_w=None):
    """The task's walls: one Johnson–Jackson model (its specularity and e_w
    replaced when given: the wall-parameter plane), or a model per wall."""
    w = spec["walls"]
    if "pair" in w:
        if specularity is not None or e_w is not None:
            raise ValueError("the wall-parameter plane sweeps one model on both walls; model.walls has a model "
                             "per wall (bottom, top)")
        return wall_pair(*(_one_wall(w["pair"][side]) for side in ("bottom", "top")))
    return johnson_jackson(w["specularity"] if specularity is None else specularity,
                           w["e_w"] if e_w is None else e_w, variable_specularity=w["variable_specularity"],
                           mu_w=w["mu_w"])


def _one_wall(w: dict):
    """One wall of a pair from its task spec (``WallSpec.wall_spec``); an idealized wall in a pair has
    zero heat flux."""
    from .schema_base import WallSpec
    return WallSpec.model_validate(w).build("flux")


def couette_of(spec: dict, phi, e, H, specularity=None, e_w=None):
    """The resolved steady Couette state of (φ0, e, H) between the model's
    walls (cached per process; ``CouetteError`` names the walls, the point
    and how far the continuation got)."""
    key = json.dumps({k: v for k, v in spec.items()}, sort_keys=True)
    return _couette(key, float(phi), float(e), float(H), specularity, e_w)


@lru_cache(maxsize=64)
def _couette(key, phi, e, H, specularity, e_w):
    from .tasks import model_of
    spec = json.loads(key)
    walls = walls_of(spec, specularity, e_w)
    try:
        return resolved_couette(phi, e, H, walls, model_of(spec), spec["effects"], N=spec["walls"]["N"])
    except CouetteError as exc:
        path = exc.partial
        reached = "" if path is None else (f"; the continuation kept {len(path.lam)} states, at lambda = "
                                           + ", ".join(f"{x:.4g}" for x in path.lam))
        raise CouetteError(f"model.walls: {exc}{reached}. Try other wall parameters (a specularity or e_w "
                           f"closer to the idealized limit inf, 1) or another (phi, e, H)", path) from None


def base_info(profile) -> dict:
    """What every result about a Couette state says of it."""
    from ..analysis.simulation.result import couette_summary
    return {"walls": profile.walls.label(), "base_state": {**couette_summary(profile),
                                                           "resolved": bool(profile.resolved),
                                                           "tried": [list(t) for t in profile.tried]}}


base_problem = unresolved_reason        # what every result about a Couette state says of an unconverged one


def join(*why) -> str:
    return "; ".join(w for w in why if w)


# ----------------------------------------------------------------------------- tasks

def dominant_walls(model, phi, e, H, method, N):
    """The least stable resolved k_x = 0 mode about the Couette state."""
    prof = couette_of(model, phi, e, H)
    method = "ultraspherical" if method == "analytic" else method
    lm = leading_mode(prof, N, method)
    from .tasks import _status
    out = {"phi": phi, "e": e, "H": H, "omega": None if lm.spectrum is None else _c(lm.omega), "beta": None,
           "at_accumulation_point": False, "method": method, **base_info(prof),
           "note": "non-uniform base (Johnson-Jackson walls): no L1 and no mode number beta; the least stable "
                   "resolved mode of the wall-bounded operator about the Couette state, cross-checked against "
                   "a second discretization"}
    if lm.spectrum is None:
        return {**out, "N": lm.N, "crosscheck": None, "crosscheck_ok": False, "missing": None,
                "problem": join("the solve refused: " + "; ".join(lm.notes), base_problem(prof))}
    st = _status(lm.spectrum)
    st["problem"] = join(st["problem"], base_problem(prof))
    st["crosscheck_reference"] = lm.spectrum.crosscheck_reference
    return {**out, **st, "parity": str(lm.spectrum.parity[0]), "rejected": lm.spectrum.rejected}


def _c(z) -> dict:
    return {"re": float(np.real(z)), "im": float(np.imag(z))}


def couette_task(model, phi, e, H, points):
    prof = couette_of(model, phi, e, H)
    y = np.linspace(-0.5, 0.5, points)
    P = prof.profiles
    budget = energy_budget(prof)
    budget_ok = not budget["relative_error"] > BUDGET_TOL        # NaN (viscous heating off): not checked
    from ..physics.base_state import USF
    usf = USF(phi, e, H, prof.model, prof.effects)
    out = {"phi": phi, "e": e, "H": H, "y": y.tolist(), "phi_profile": P["phi"](y).tolist(), "u": P["u"](y).tolist(),
           "T": P["T"](y).tolist(),
           "T0_usf": float(usf.T0), "slip": list(prof.slip), "wall_flux": list(prof.wall_flux),
           "residual": float(prof.residual), "drift": float(prof.drift), "energy_budget": budget,
           **base_info(prof), "method": "newton", "N": int(prof.N), "crosscheck": float(prof.drift),
           "crosscheck_ok": bool(prof.resolved and budget_ok), "missing": 0}
    if not prof.walls.idealized and prof.walls.symmetric:
        out["balanced_e_w"] = balanced_restitution(phi, e, prof.walls.specularity, prof.model) \
            if np.isfinite(prof.walls.specularity) and not prof.walls.variable_specularity else None
    out["problem"] = join(base_problem(prof), "" if budget_ok else
                          f"the integrated energy balance is off by {budget['relative_error']:.2g} (> {BUDGET_TOL:g})")
    return out


def walls_map_task(model, plane, points):
    """One row of a walls map: [(φ, e, H, specularity, e_w)], continued along the row."""
    from .tasks import model_of
    keyed = [(p, e, H, (sp, ew)) for p, e, H, sp, ew in points]
    rows = growth_map(keyed, lambda k: walls_of(model, *k), model_of(model), model["effects"],
                      N=model["walls"]["N"])
    out = []
    for (p, e, H, sp, ew), r in zip(points, rows):
        omega = r.pop("omega")
        out.append({**r, "specularity": sp, "e_w": ew, "growth_rate": None if omega is None else float(omega.real),
                    "frequency": None if omega is None else float(omega.imag)})
    from .tasks import MODEL_KEYS
    failed = [r for r in out if not r["ok"] and r["status"] not in HOLES]
    return {"plane": plane, "rows": out, "walls": walls_of(model).label(),
            "closure_spec": {k: v for k, v in model.items() if k not in MODEL_KEYS}, "method": "ultraspherical",
            "N": max([r.get("N") or 0 for r in out]), "crosscheck": None, "missing": 0, "crosscheck_ok": not failed,
            "problem": "; ".join(f"phi={r['phi']:g} H={r['H']:g}"
                                 + ("" if r["specularity"] is None else
                                    f" specularity={r['specularity']:g} e_w={r['e_w']:g}")
                                 + f": {r['status']}" for r in failed)}


TASKS = {"couette_task": couette_task, "walls_map_task": walls_map_task}


def plan(kind, o, params, model, points):
    seen, jobs = [], []
    for p, e, H, *_ in points:
        if (p, e, H) not in seen:
            seen.append((p, e, H))
    if kind == "couette":
        return [(f"p{j:06d}", ("couette_task", dict(model=model, phi=p, e=e, H=H, points=o.points)))
                for j, (p, e, H) in enumerate(seen)]
    mdl = dict(model, walls={**model["walls"], **({"N": o.N} if o.N else {})})
    w = model["walls"]
    if o.plane == "H-phi":
        for j, phi in enumerate(params.values("phi")):
            # a model per wall has no single (specularity, e_w): None, and walls_of builds the pair
            pts = [(phi, params.values("e")[0], H, w.get("specularity"), w.get("e_w")) for H in params.values("H")]
            jobs.append((f"r{j:05d}", ("walls_map_task", dict(model=mdl, plane=o.plane, points=pts))))
    else:
        (p, e, H), = seen
        for j, sp in enumerate(o.values("specularity")):
            pts = [(p, e, H, sp, ew) for ew in o.values("e_w")]
            jobs.append((f"r{j:05d}", ("walls_map_task", dict(model=mdl, plane=o.plane, points=pts))))
    return jobs


def assemble(kind, parts, params):
    if kind == "couette":
        return parts
    rows = [r for part in parts for r in part["rows"]]
    plane = parts[0]["plane"]
    bad = [part["problem"] for part in parts if part["problem"]]
    holes = sum(r["status"] in HOLES for r in rows)
    return {"plane": plane, "rows": rows, "walls": parts[0]["walls"], "closure_spec": parts[0]["closure_spec"],
            "method": "ultraspherical", "N": max(p["N"] for p in parts),
            "crosscheck": None, "missing": 0, "crosscheck_ok": not bad, "problem": "; ".join(bad),
            "no_steady_state": holes, "fixed": _fixed(rows, plane)}


def _fixed(rows, plane):
    keys = ("e",) if plane == "H-phi" else ("phi", "e", "H")
    return {k: rows[0][k] for k in keys} if rows else {}


# ----------------------------------------------------------------------------- outputs

ROUND_OFF = 1e-12       # a slip or wall flux this small is the round-off of a zero (a no-slip or adiabatic wall)


def _shown(x, fmt="+.4g") -> str:
    """A wall value for a label: 0 where it is the round-off of an exact zero (|x| < ROUND_OFF; the slip
    and the flux are O(1) in these units)."""
    return "0" if abs(x) < ROUND_OFF else format(x, fmt)


def couette_figure(r):
    plt = plt_()
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.3), sharey=True)
    y = np.array(r["y"])
    usf = {"u": y, "phi": np.full_like(y, r["phi"]), "T": np.full_like(y, r["T0_usf"])}
    names = {"u": r"streamwise velocity $u$ (units of $U_w$)", "phi": r"solid fraction $\phi$",
             "T": r"granular temperature $T$ (units of $(U_w/H)^2$)"}
    prof = {"u": r["u"], "phi": r["phi_profile"], "T": r["T"]}
    for ax, f in zip(axes, ("u", "phi", "T")):
        ax.plot(prof[f], y, "-", color="tab:blue", lw=1.8, label="Couette state")
        ax.plot(usf[f], y, "k--", lw=1, label="USF (idealized walls)")
        ax.set_xlabel(names[f])
        ax.grid(alpha=0.3)
    ax = axes[0]
    for s, slip in zip((-1, 1), r["slip"]):
        ax.plot([s / 2.0], [s / 2.0], "ks", ms=6)
        ax.plot([s / 2.0 + slip], [s / 2.0], "o", color="tab:red", ms=6)
        ax.annotate(f"slip {_shown(slip, '+.3g')}", (s / 2.0 + slip, s / 2.0), textcoords="offset points",
                    xytext=(8 if s < 0 else -70, 6 if s < 0 else -14), fontsize=8, color="tab:red")
    ax.plot([], [], "ks", label=r"wall speed $\pm 1/2$")
    ax.plot([], [], "o", color="tab:red", label="grain velocity at the wall")
    axes[0].set_ylabel(r"wall-normal position $y$ (units of $h$)")
    axes[0].legend(fontsize=7, loc="upper left")
    flux = r["wall_flux"]
    b = r["energy_budget"]
    fig.suptitle(f"steady Couette state, {at({k: r[k] for k in ('phi', 'e', 'H')})}; {r['walls']}\n"
                 f"heat flux into the grains at the walls {_shown(flux[0])} (lower), {_shown(flux[1])} (upper; units of "
                 f"$\\rho_p U_w^3/H^4$); "
                 f"energy balance error {b['relative_error']:.1e}, drift {r['drift']:.1e} (N = {r['N']})",
                 fontsize=9)
    fig.tight_layout()
    return fig


def _write_couette(stem, res, formats):
    files = []
    for j, r in enumerate(res):
        if "csv" in formats:
            n = len(r["y"])
            cols = {"y": np.array(r["y"]), "phi": np.array(r["phi_profile"]), "u": np.array(r["u"]), "T": np.array(r["T"]),
                    "phi0": np.full(n, r["phi"]), "e": np.full(n, r["e"]), "H": np.full(n, r["H"]),
                    "slip_lower": np.full(n, r["slip"][0]), "slip_upper": np.full(n, r["slip"][1]),
                    "wall_flux_lower": np.full(n, r["wall_flux"][0]), "wall_flux_upper": np.full(n, r["wall_flux"][1]),
                    "energy_balance_error": np.full(n, r["energy_budget"]["relative_error"]),
                    "walls": np.array([r["walls"]] * n)}
            files.append(write_csv(f"{stem}_{j}.csv", {**cols, **status_columns(r, n)}))
        if "png" in formats:
            files.append(save_figure(couette_figure(r), f"{stem}_{j}.png"))
    return files


def walls_map_figure(r):
    plt = plt_()
    from matplotlib.colors import SymLogNorm
    rows = r["rows"]
    xk, yk = ("H", "phi") if r["plane"] == "H-phi" else ("e_w", "specularity")
    xs = sorted({row[xk] for row in rows})
    ys = sorted({row[yk] for row in rows})
    G = np.full((len(ys), len(xs)), np.nan)
    for row in rows:
        if row["ok"] and row["growth_rate"] is not None:
            G[ys.index(row[yk]), xs.index(row[xk])] = row["growth_rate"]
    fig, ax = plt.subplots(figsize=(7.8, 5.4))
    ax.set_facecolor("0.65")
    big = np.nanmax(np.abs(G)) if np.any(np.isfinite(G)) else 1.0
    lin = max(1e-7, 1e-3 * big)
    m = ax.pcolormesh(xs, ys, np.ma.masked_invalid(G), cmap="RdBu_r", shading="nearest",
                      norm=SymLogNorm(lin, vmin=-big, vmax=big))
    k0, k1 = int(np.floor(np.log10(lin))) + 1, int(np.ceil(np.log10(big)))
    ticks = sorted([0.0] + [s * 10.0 ** k for k in range(k0, k1 + 1) for s in (-1, 1) if 10.0 ** k <= big * 1.0001])
    fig.colorbar(m, ax=ax, ticks=ticks, label=r"leading growth rate $\omega_r$ at $k_x = 0$ (units of $U_w/h$; "
                 "symmetric log)")
    if np.nanmax(G) > 0 > np.nanmin(G) and len(xs) > 1 and len(ys) > 1:
        ax.contour(xs, ys, G, levels=[0.0], colors="k", linewidths=1.4)
    ax.plot([], [], "k-", label="neutral (Johnson-Jackson walls)")
    if r["plane"] == "H-phi":
        from ..analysis.critical import critical_width
        from .tasks import _closure
        phis = np.linspace(min(ys), max(ys), 200)
        model = _closure(json.dumps(r.get("closure_spec", {"closure": "gdl-disks"}), sort_keys=True))
        Hc = np.array([critical_width(p, r["fixed"]["e"], model) for p in phis])
        ok = np.isfinite(Hc) & (Hc >= min(xs)) & (Hc <= max(xs))
        ax.plot(Hc[ok], phis[ok], "--", color="tab:green", lw=1.5, label=r"neutral, idealized walls ($H_c$, closed form)")
        ax.set_xlabel(LABEL["H"] + r" (units of the particle diameter)")
        ax.set_ylabel(r"mean solid fraction $\phi_0$")
        title = f"{r['walls']}, {at(r['fixed'])}"
    else:
        f = r["fixed"]
        sp = np.linspace(min(ys), max(ys), 200)
        from .tasks import _closure
        model = _closure(json.dumps(r.get("closure_spec", {"closure": "gdl-disks"}), sort_keys=True))
        ew = np.array([balanced_restitution(f["phi"], f["e"], s, model) for s in sp])
        ok = np.isfinite(ew) & (ew >= min(xs)) & (ew <= max(xs))
        ax.plot(ew[ok], sp[ok], ":", color="tab:green", lw=1.8, label=r"balanced wall $e_w^*$ (uniform base state)")
        ax.set_xlabel(r"particle-wall restitution $e_w$")
        ax.set_ylabel(r"specularity $\varphi'$")
        title = f"Johnson-Jackson walls, {at(f)}"
    holes = r.get("no_steady_state", 0)
    ax.set_title(title + (f"\n(grey: {holes} point{'s' if holes > 1 else ''} without a converged steady state: none found, or its "
                          r"density crosses the kink of $\chi$ at $\phi_f$)" if holes else ""), fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def _write_map(stem, r, formats):
    files = []
    rows = r["rows"]
    if "csv" in formats and rows:
        cols = {k: np.array([row[k] for row in rows], dtype=object if k in ("growth_rate", "frequency") else None)
                for k in ("phi", "e", "H", "specularity", "e_w", "growth_rate", "frequency")}
        cols.update(status=np.array([row["status"] for row in rows]),
                    parity=np.array([row.get("parity") or "" for row in rows]),
                    drift=np.array([row.get("drift", np.nan) for row in rows], float),
                    slip_upper=np.array([row.get("slip", np.nan) for row in rows], float))
        st = status_columns([{"method": "ultraspherical", "N": row.get("N"), "crosscheck_ok": row["ok"]}
                             for row in rows])
        files.append(write_csv(f"{stem}.csv", {**cols, **st}))
    if "png" in formats and rows:
        files.append(save_figure(walls_map_figure(r), f"{stem}.png"))
    return files


WRITERS = {"couette": _write_couette, "walls_map": _write_map}

