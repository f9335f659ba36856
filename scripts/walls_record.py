"""The prose and tables of docs/walls.md, rendered from docs/walls_data.json
(``scripts/walls_report.py`` computes the data and calls ``render``)."""
from __future__ import annotations

import math

MODEL = (__doc__ or "") and None


def _f(x, fmt=".4g", none="—"):
    return none if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def _wall_label(data, name):
    sp, ew = data["walls"][name]
    return f"φ' = {sp}, e_w = " + ("e_w*(φ0)" if ew is None else f"{ew:g}")


def _base_table(data):
    bs = data["base_states"]
    out = [f"Base states at (φ0, e, H) = ({bs['phi']:g}, {bs['e']:g}, {bs['H']:g}); T_USF = f2/f5 = {bs['T0']:.4f}.",
           "",
           "| walls | slip u − 1/2 at y = +1/2 | heat flux into the grains | φ at wall / centre | T/T_USF at wall / centre "
           "| work dissipated at the walls | N, drift, energy balance | leading k_x = 0 growth |",
           "|---|---|---|---|---|---|---|---|"]
    for k, v in bs["states"].items():
        out.append(f"| {k} ({_wall_label(data, k)}) | {v['slip'][1]:+.4f} | {v['wall_flux'][1]:+.3g} | "
                   f"{v['phi_wall']:.4f} / {v['phi_mid']:.4f} | {v['T_wall_over_T0']:.3f} / {v['T_mid_over_T0']:.3f} | "
                   f"{100 * v['wall_dissipation_share']:.1f} % | {v['N']}, {v['drift']:.1e}, {v['energy_balance']:.1e} | "
                   f"{v['leading']:+.3e} |")
    return "\n".join(out)


def _crit(data):
    crit = {}
    for c in data["critical_width"]:
        crit.setdefault(c["wall"], {})[c["phi"]] = c
    return crit


def _crit_table(data):
    crit = _crit(data)
    phis = sorted({c["phi"] for c in data["critical_width"]})
    ideal = {c["phi"]: c["H_c_idealized"] for c in data["critical_width"]}
    widest = {(w["wall"], w["phi"]): w for w in data.get("widest", [])}
    out = ["| walls | " + " | ".join(f"φ0 = {p:g}" for p in phis) + " |", "|---|" + "---|" * len(phis),
           "| idealized (closed form, eq. criteria) | " + " | ".join(f"{ideal[p]:.2f}" for p in phis) + " |"]
    for w, m in crit.items():
        cells = []
        for p in phis:
            c = m[p]
            if c.get("H_c") is not None and c["status"] == "found":
                cells.append(f"**{c['H_c']:.2f}** ({c['H_c'] / ideal[p]:.2f}×)")
            else:
                hw = widest.get((w, p), {}).get("H_max")
                cells.append(c["status"] + ("" if hw is None else f" (a steady state up to H = {hw:.1f})"))
        out.append(f"| {w} ({_wall_label(data, w)}) | " + " | ".join(cells) + " |")
    return "\n".join(out)


def _widest_table(data):
    ws = data.get("widest", [])
    if not ws:
        return ""
    phis = sorted({w["phi"] for w in ws})
    by = {(w["wall"], w["phi"]): w for w in ws}
    walls = list(dict.fromkeys(w["wall"] for w in ws))
    out = ["| walls | " + " | ".join(f"φ0 = {p:g}" for p in phis) + " |", "|---|" + "---|" * len(phis)]
    for w in walls:
        out.append(f"| {w} ({_wall_label(data, w)}) | " + " | ".join(
            ("≥ 400" if by[(w, p)]["H_max"] is None else f"{by[(w, p)]['H_max']:.1f}") for p in phis) + " |")
    return "\n".join(out)


def _onset_lines(data):
    out = []
    for o in data["onset_H40"]:
        scan = ", ".join(f"{p:.2f}: {g:+.2e}" for p, g in o.get("scan", []))
        out.append(f"- {o['wall']} ({_wall_label(data, o['wall'])}): " +
                   (f"**φ_onset = {o['phi_onset']:.4f}**" if o.get("phi_onset") is not None and o["status"] == "found"
                    else o["status"]) + (f" (scan φ0: growth {scan})" if scan else ""))
    return "\n".join(out)


def _parameter_map(data):
    rows = [r for m in data["maps"] if m["kind"] == "wall-parameters" for r in m["rows"]]
    by = {}
    for r in rows:
        by.setdefault(r["specularity"], []).append(r)
    out = []
    for sp in sorted(by):
        rs = sorted(by[sp], key=lambda r: r["e_w"])
        unstable = [r["e_w"] for r in rs if r["ok"] and r["growth_rate"] is not None and r["growth_rate"] > 0]
        missing = [r["e_w"] for r in rs if not r["ok"]]
        out.append(f"| {sp:g} | " + (", ".join(f"{x:g}" for x in unstable) or "none") + " | " +
                   (", ".join(f"{x:g}" for x in missing) or "—") + " |")
    return "\n".join(["| specularity φ' | e_w where the flow bands (H = 16, φ0 = 0.5) | e_w without a steady state |",
                      "|---|---|---|"] + out)


def _shapes(data):
    out = []
    for s in data["mode_shapes"]:
        got = [x for x in s["shapes"] if x.get("omega") is not None]
        if got:
            out.append(f"- {s['wall']}: " + "; ".join(
                f"H = {x['H']:g}: ω = {x['omega']:+.2e}, {x['parity']}, overlap with cos π(y + 1/2) "
                f"{x['beta1_overlap']:.3f}, density share in the two-diameter wall layers {100 * x['wall_layer_share']:.0f} %"
                for x in got))
    return "\n".join(out)


def _onset_summary(data):
    ref = data["onset_idealized"]["H_40"]
    found = [f"{o['wall']} walls from φ0 = {o['phi_onset']:.4f} ({o['phi_onset'] - ref:+.4f})"
             for o in data["onset_H40"] if o["status"] == "found"]
    early = [o["wall"] for o in data["onset_H40"] if o["status"].startswith("unstable from")]
    none = [o["wall"] for o in data["onset_H40"] if o["status"].startswith("no steady state")]
    out = "At H = 40 the flow bands with " + "; ".join(found) + " against the idealized walls' " + f"{ref:.4f}."
    if early:
        out += " The " + ", ".join(early) + " walls are unstable already at the lowest density scanned (0.38)."
    if none:
        out += (" With " + " and ".join(none) + " walls the dense layer reaches φ_f before the flow bands, so "
                "there is no steady state to be unstable.")
    return out


def _streamwise(data) -> str:
    """The k_x ≠ 0 section, when scripts/walls_streamwise_report.py has been run."""
    import walls_streamwise_record as sw
    s = sw.load()
    return "" if s is None else sw.render_section(s, data)


def _more() -> str:
    """The sections of scripts/walls_pair_report.py and scripts/walls_wjs_report.py, when they have been run."""
    import walls_pair_record as pr
    return pr.pairs_section() + pr.wjs_section()


def render(data) -> str:
    crit = _crit(data)
    c = lambda w, p: crit.get(w, {}).get(p, {}).get("H_c")   # noqa: E731
    ideal = {x["phi"]: x["H_c_idealized"] for x in data["critical_width"]}
    bs = data["base_states"]
    ew = bs["e_w_balanced"]
    t = data["timings"]
    widest = {(w["wall"], w["phi"]): w["H_max"] for w in data.get("widest", [])}
    ratios = [c(w, p) / ideal[p] for w in ("balanced", "sink", "no-slip, cold") for p in ideal if c(w, p)]
    bal = [c("balanced", p) / ideal[p] for p in sorted(ideal) if c("balanced", p)]
    near = [c("near-idealized", p) / ideal[p] for p in sorted(ideal) if c("near-idealized", p)]
    return f"""# Johnson–Jackson walls: the Couette base state and its stability

Regenerated by `python scripts/walls_report.py` ({data['seconds']:.0f} s on {data.get('workers', 2)} worker{'s' if data.get('workers', 2) != 1 else ''}; every number below is in
`docs/walls_data.json`; the k_x ≠ 0 section by `python scripts/walls_streamwise_report.py`). Closure {data['closure']} (hard disks), e = {data['e']:g}. The paper's walls (no slip,
∂T/∂y = 0) make the base state uniform; real walls let the grains slip and exchange fluctuation energy with
them, and then the base state has wall layers of density and temperature, and its stability has no
analytic reduction: every growth rate here is the leading eigenvalue of the Chebyshev operator about a
resolved Couette state (drift ≤ 1e-8 between N and N + 16), with its linearized wall conditions as
boundary rows, from a solve that passed its resolution check and its cross-check against the second
discretization (`analysis.wall_stability`). Points without such a state are listed, not plotted.

## The walls

`sb.johnson_jackson(specularity, e_w)` are Johnson & Jackson's (JFM 176, 67, 1987) walls, moving at ±1/2,
stated once in `equations.walls` (the steady problem, the linearized wall conditions of every discretization
and the time-stepper use the same statement). In the paper's units, with s = ±1 the outward normal at
y = s/2 and B(φ) = K_d (φ/φ_c) χ(φ):

    f2 u_y                      = − s H φ' B (u − s/2)                                      (traction)
    f4 √T T_y + f4h T^(3/2) φ_y = s H B [ H² φ' √T (u − s/2)²  −  (d/2)(1 − e_w²) T^(3/2) ]   (energy)

φ' is the specularity coefficient (1 diffuse; `inf` no slip; 0, a frictionless wall that transmits no traction
and drives no Couette flow, is refused), e_w ∈ (0, 1] the particle–wall restitution coefficient. The energy
condition says: the heat flux into the grains is slip heating minus collisional dissipation at the wall. A wall
is a **source** of fluctuation energy where the first wins and a **sink** where the second does; at the
**balanced** restitution 1 − e_w*² = 2 f2 f5 / (d φ' B²) (independent of H; e_w* = {ew['0.25']:.4f}, {ew['0.5']:.4f},
{ew['1.0']:.4f} at φ' = 0.25, 0.5, 1 for φ0 = 0.5) they cancel on the uniform state, which is then an exact solution
with slip: u = γy, γ = HBφ'/(2f2 + HBφ'), T = γ² f2/f5. With `variable_specularity=True` the specularity is
Li & Benyahia's (AIChE J. 58, 2058, 2012) function φ'(r) of the slip, r = H|u_sl|/√(3T), with a particle–wall
friction coefficient μ_w.

Which form, and why (the sources disagree in places):

- K_3 = π√3/6 and the (φ/φ_max) g0 structure agree between the JJ derivation, MFIX (`model/calc_grbdry.f`,
  `model/bc_theta.f`) and OpenFOAM's JJ patch fields. No published disk form exists: the same collision-rate
  argument in d dimensions gives K_d = V_d √d (K_2 = π√2/4) and the d/2 of the wall dissipation. That is a
  derivation, and we record it as one.
- g0 and φ_max: JJ used an Ogawa-type g0 with its own ν_max, and MFIX the bulk Carnahan–Starling g0 (diverging
  at φ = 1) with ε_max = 1 − EP_STAR. We use the closure's own χ and φ_c, which diverge together, so that the bulk
  and the wall use one pair correlation.
- The wall heat flux: MFIX balances only the conductive part κ ∂T/∂n; `bc_theta.f` comments out the Dufour part.
  GDL has μ ≠ 0, so the balance must be on the whole normal flux κ ∂T/∂n + μ ∂φ/∂n, and that is what we impose.
- Li & Benyahia's φ'(r) is derived for spheres (the 7/2 = (1 + K)/K of a solid sphere, and 3-D Maxwellian
  factors). We implement it as MFIX's `PHIP_JJ` states it and claim no disk version.

## The base state

`sb.couette_state(phi, e, H, walls=..., model=...)` solves the steady equations (τ = f2 √T u_y and p = f1 T
uniform, the energy balance) with the mass fixed, ∫φ dy = φ0. It uses Newton on Chebyshev coefficients,
continued from the idealized walls (λ = 0, the zero-flux USF) to the given ones (λ = 1). Where the homotopy's
intermediate walls are harsher than the given ones, it continues in the width from a narrower channel instead.
The state is symmetric (φ and T even, u odd in y), and Newton works on the symmetric coefficients only: at a
symmetry-breaking pitchfork of the Couette family the full Newton matrix is singular, the symmetric one is not.
Newton's Jacobian is generated from the same statement as the linear operator. Every state reports its Newton
residual, its spectral drift and the integrated energy balance (`sb.energy_budget`: the work of the wall
tractions equals bulk dissipation plus wall dissipation). A state whose density reaches φ_f, where Torquato's χ
has a kink in its slope, is refused with that reason: it is not analytic there and no Chebyshev series
converges.

The state is a `CouetteProfile`, a `ChannelProfile` that `solve` and the analyses accept. On its Lobatto nodes
`.y` it carries `.density` (φ(y)), `.u` and `.T`; `.slip`, `.wall_flux`, `.residual` and `.drift` are its
checks, and `.profiles[...]` evaluates the Chebyshev series anywhere. One deviation from the interface first
asked for (`.phi` sampled on the grid): `.phi` is the mean density φ0 = ∫φ dy, as for every base state
including the USF, because the solvers read `state.phi` as the state's density scale (grid rules, the rate
scale, the reference USF). The sampled density is `.density`.

![base states](figures/walls_base_states.png)

{_base_table(data)}

Source walls heat the wall layers; the heated grains there spread out and the density piles up at the centre.
Sink walls do the opposite: cold, dense wall layers around a hot, dilute core, the layering Wang, Jackson &
Sundaresan describe. The balanced wall keeps the state uniform, with a slip of {100 * abs(bs['states']['balanced']['slip'][1]):.1f} % of the wall
speed. Even the walls closest to idealized (φ' = 1, e_w = 0.99) leave a clearly non-uniform state:
T at the wall is {bs['states']['near-idealized']['T_wall_over_T0']:.2f} T_USF.

**How wide a channel has a steady state.** Continued in H, the dense layer (the centre for source walls, the
walls for sink walls) reaches φ_f = 0.69 at a finite width. Beyond it the single-domain Navier–Stokes state does
not exist with this χ: it would need the dense branch of χ beyond φ_f, that is, a two-domain solution. The table
gives the widest state reached when asking for H = 400. The path is the λ-homotopy at H = 400, 200, 100, … until
one succeeds, then continuation up in H.

{_widest_table(data)}

Two caveats. The uniform balanced state exists at every width, but Newton's continuation in H can leave it, so
an entry below 400 there is where the continuation stopped, not a property of the state. For the near-idealized
walls at φ0 = 0.45 and 0.5, the homotopy finds states at H = 50–100, wider than the widest one that
continuation from narrow channels reaches (the critical-width column below). That points to more than one
branch of steady states (a fold of the Couette family), which this record does not follow.

## How the walls move the critical width and the onset density

![critical width](figures/walls_critical_width.png)

Critical width H_c (the width at which the leading k_x = 0 mode turns unstable), found by scan and Brent
with continuation in H:

{_crit_table(data)}

- **Slip alone moves H_c.** The balanced wall's base state is the USF itself, at the shear rate γ < 1 and
  T = γ²f2/f5, so in its own shear units it is the paper's state. Yet H_c is {min(bal):.2f}–{max(bal):.2f}× the idealized one. The
  difference lies entirely in the perturbation's wall conditions: partial slip, and a wall energy flux that
  responds to the perturbation.
- **Wall energy exchange in either direction raises H_c further** at φ0 ≥ 0.45 (sink walls: up to
  {max([c('sink', p) / ideal[p] for p in ideal if c('sink', p)] or [float('nan')]):.2f}×). Over all the JJ walls with a found H_c, the ratio to the idealized one spans
  {min(ratios):.2f}–{max(ratios):.2f}×. The one exception is cold no-slip walls at the lowest density (φ0 = 0.42), which band a
  little *earlier* than the idealized walls.
- **Source walls suppress banding** until their state ceases to exist. At φ0 = 0.5 the flow is stable at
  every width up to H = {_f(widest.get(('source', 0.5)), '.1f')}, where the centre reaches φ_f; the idealized H_c is 12.54.
- **Idealized walls are a good model** of walls with little slip and little dissipation: φ' = 1 with
  e_w = 0.99 gives H_c within {100 * max(abs(r - 1) for r in near):.0f} % of the closed form where it is found. This holds although that
  base state is far from uniform.

Onset density at H = 40 (idealized: φ_onset(H = 40) = {data['onset_idealized']['H_40']:.4f}; infinite H:
{data['onset_idealized']['infinite_H']:.4f}):

{_onset_lines(data)}

{_onset_summary(data)}

![growth along lines](figures/walls_growth_lines.png)

## Over the wall parameters

![wall parameter map](figures/walls_parameter_map.png)

{_parameter_map(data)}

At H = 16, φ0 = 0.5 (idealized: unstable, H_c = 12.54), the unstable region hugs the balanced line e_w*(φ'):
walls that neither heat nor cool the grains band, and walls that clearly do, in either direction, do not.
Strongly dissipating walls at low specularity have no steady state, because the cold wall layer reaches φ_f.
This is the map's main result: the density and temperature layers that wall energy exchange creates
*stabilize* gradient banding at this state. Why, this record does not establish. A plausible reading is that
banding needs the whole channel on the unstable side of eq. cond, and a layered state puts part of it on the
stable side. That is a hypothesis, not a computation.

![(H, phi0) map](figures/walls_H_phi_map.png)

## The questions of Wang, Jackson & Sundaresan (1996)

- *Does the marginal state depend only on the plate separation and the mean density?* In these equations that
  is automatic, not a finding. The wall speed is the unit of velocity, and rapid flow has no other time scale:
  U_w → γU_w with T → γ²T maps solutions onto solutions. So the dimensionless problem has no wall-speed parameter.
  For given particles (e) and walls (φ', e_w) only the separation H (in particle diameters) and the mean density
  φ0 are left, and any marginal state is a curve in (H, φ0). The neutral curves above are such curves. They are
  consistent with WJS's statement by construction and test nothing beyond this scaling.
- *Are thin layers stable?* Yes, for every wall here: no JJ wall bands below H ≈ {min(x for w in crit for x in [c(w, p) for p in ideal] if x):.1f}.
- *Does a new dominant mode, with no analogue in unbounded shear, take over beyond some thickness, with a
  growth-rate maximum?* At k_x = 0, not within the widths where a steady state exists. Up to the width where the
  dense layer reaches φ_f, the leading k_x = 0 mode stays the odd, β = 1-like mode of the USF:

{_shapes(data)}

  The question could not be answered where it would matter, and this is what limits it. Every family of steady
  states ends at a finite width, where its dense layer (the walls' for sink walls, the centre's for source
  walls) reaches φ_f = 0.69 (the table of widest states above). There Torquato's χ has a kink in its slope. A
  single Chebyshev domain does not represent a state across the kink: it converges only algebraically, and the
  continuation is refused with that reason. Beyond it the state would need the dense branch of χ, a solution
  split at φ_f into two domains, which is not built here. A smoothed χ (`model.smoothed(delta)`) gives a state
  whose drift does not fall below 1e-8 at the widths tried (sink walls, H = 24: drift 2e-4), so it is not used
  for the record. The thicknesses where WJS's new mode takes over, if it does for this closure, are therefore
  not reached. At k_x ≠ 0 the sink walls do have a mode with no unbounded analogue, the wall wave of the next
  section. Its growth-rate maximum in H, if it has one, lies beyond the same limit. With a χ that has no
  freezing point the family continues, and the question is answered for that closure (the section "Wang,
  Jackson & Sundaresan's new mode, with a χ without a freezing point" below).

{_streamwise(data)}
{_more()}
## What is checked (tests/test_walls.py, tests/test_walls_operator.py, tests/test_walls_streamwise.py, tests/test_wall_pair.py, tests/test_li_benyahia.py)

- **A different wall at each side.** Swapping the walls gives the reflected state (φ(−y), −u(−y), T(−y)) from two
  independent Newton solves, to 1e-12, with the slips and fluxes exchanged; the two states' spectra are equal at
  k_x = 0 and complex conjugate at k_x = 0.7, to 1e-10 of the rate scale. The energy balance holds with each
  wall's own e_w. An idealized wall facing JJ(∞, 1) gives the USF to 1e-12. The operator's bulk and boundary rows
  equal the complex-step Jacobians about an asymmetric state, and Dedalus agrees with the in-house paths there
  (a symmetric state could not tell wall rows put on the wrong wall: the mirrored operator has the same
  spectrum). The time-stepper decays at the eigenvalue to 1e-4 and its Jacobian has the spectrum of `solve`.
- **Maps over k_x.** `streamwise_growth_map(..., walls=)` equals the brute-force QZ leader at every resolved
  k_x > 0, and its k_x = 0 entry the checked least stable mode; a row without a steady state is a NaN row with
  its reason.

- **Limits.** JJ(∞, 1), no slip and no wall dissipation, is the USF to 1e-12. Its H_c is the closed form of
  eq. criteria within the root-finder's bound: Brent's tolerance (1e-10 relative) plus the growth rate's
  accuracy over its slope in H; measured 5e-15. With no slip and e_w → 1 the state tends to the USF linearly in
  1 − e_w: max|φ − φ0| = 3.10e-2, 3.25e-3, 3.26e-4, 3.26e-5 at 1 − e_w = 1e-2 … 1e-5, at (0.5, 0.6, 20). At the
  balanced e_w* the state is the exact uniform shear with slip, to 1e-12, and so are its samples `.density`,
  `.u`, `.T`.
- **The base state.** The Newton residual is round-off, spectral drift, and the integrated energy balance to
  1e-12. Newton's Jacobian equals the complex-step Jacobian of the residual. A state that the λ-homotopy misses
  is reached in H, and a state that would cross φ_f is refused with the reason.
- **The operator.** The operator about the Couette state equals the complex-step Jacobian of the nonlinear
  equations, each equation to 1e-10 of its own size, at k_x = 0 and 0.8, with source, sink and Li–Benyahia walls.
  Its boundary rows equal the complex-step Jacobian of the nonlinear wall conditions, in both families, at
  k_x = 0 and 0.8, and on both branches of Li & Benyahia's φ'(r). The three discretizations agree. The bulk check
  found one thing: the operator of a declared-steady state leaves out the term proportional to its own residual.
  A banded Li–Benyahia state at N = 40 (drift 1.2e-11) therefore differs from the Jacobian by 1.9e-10 of the
  energy equation, and at N = 64 by round-off.
- **The k_x sweep.** About the Couette state, the sweep's supremum and maximizer agree with a brute-force scan:
  every eigenvalue of the dense pencil (QZ) on a fine k_x grid, within the Taylor bound of the grid's spacing.
  Where the k_x = 0 mode wins, no k_x of the scan beats it.
- **Li & Benyahia's φ'(r)** equals an independent transcription of MFIX's `PHIP_JJ` and `phip0` to round-off at
  nine points on both branches. Its limits hold: 2k/(7π) for small k to ten digits, continuity at r*, Coulomb
  sliding far out. A Couette state between such walls meets its wall traction with the transcribed φ'(r).
- **The time-stepper.** With the same walls, its Jacobian has the eigenvalues of `solve`, and a small leading
  eigenmode grows or decays at the computed rate.
- **No skipped modes.** The solve never skips a physical mode it does not yet resolve. About the state
  (0.54, 0.6, 40) with JJ(0.5, 0.9), the three least stable modes (+7.2e-4 …) drift by 4e-7 between N = 66 and
  its check grid. An earlier solve dropped them and reported a stable travelling mode (−0.022 + 0.25i) as
  leading, with both discretizations agreeing on it. Such a mode now makes the solve refine, or flag the
  result.
- **Bad input.** A specularity outside (0, 1] ∪ {{+∞}} (NaN and −∞ included), an
  e_w outside (0, 1] (NaN and ±∞ too), and a friction coefficient μ_w outside the range where Li & Benyahia's
  fitted φ'_0(k) rises (k = 3.5 μ_w (1 + e_w) ≤ 9.65; it turns negative at 12.9) are refused. So are μ_w without
  `variable_specularity` and a state without a steady solution. Each gives an error naming the parameter, its
  value and what is allowed; for a state without a solution, the partial continuation is kept. This holds in
  Python and in a scene, where the CLI exits 2 and writes nothing.

## Cost

Newton for the state (0.5, 0.6, 20) with JJ(0.5, 0.9) at N = 64 took {t['newton_cold_s']:.2f} s from the idealized
walls and {t['newton_warm_s']:.2f} s from a neighbouring width. The checked stability solve at N = {t['solve_N']} took
{t['solve_s']:.2f} s (cross-check {t['crosscheck']:.1e}). Both were measured in this run, alongside the other
jobs. `benchmarks/physics.py` times them alone.
"""


def publish(data_path, data, figure, figure_path) -> None:
    """What each walls report does last: its data written (atomically), its figure drawn, and
    docs/walls.md rendered again from docs/walls_data.json (which includes every section whose
    data exist)."""
    import json
    from pathlib import Path
    from shearband_spectral._io import atomic_write_text, write_json
    write_json(data_path, data)
    Path(figure_path).parent.mkdir(parents=True, exist_ok=True)
    figure(data, figure_path)
    docs = Path(__file__).resolve().parents[1] / "docs"
    atomic_write_text(docs / "walls.md", render(json.loads((docs / "walls_data.json").read_text())))
