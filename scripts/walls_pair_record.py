"""Two sections of docs/walls.md: a different wall at each side
(docs/walls_pair_data.json, ``scripts/walls_pair_report.py``) and Wang,
Jackson & Sundaresan's new mode with a χ that has no freezing point
(docs/walls_wjs_data.json, ``scripts/walls_wjs_report.py``).
``walls_record.render`` includes them when their data exist."""
from __future__ import annotations

import json
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"
SHORT_KX = 0.15          # the WJS scan's two winning waves: k_x ≲ 0.08 and k_x ≈ 0.27


def _load(name):
    p = DOCS / name
    return json.loads(p.read_text()) if p.exists() else None


def _hc(r, ref):
    if r["H_c"] is None:
        tail = f" (k_x = 0 growth there {r['scan'][-1][1]:+.2e})" if r["scan"] else ""
        return r["status"] + tail
    return f"**{r['H_c']:.2f}**" + (f" ({r['H_c'] / ref:.2f}×)" if ref else "")


def _w(x, fmt="+.4f"):
    return "0" if abs(x) < 1e-12 else format(x, fmt)


def _with_the_dense_wall(wide, pic) -> str:
    """Whether each winning wave travels with the wall beside the dense layer (its phase speed has the sign of
    that wall's velocity, ±1/2)."""
    same = []
    for r in wide:
        p = pic.get(r["pair"])
        if r["kind"] != "travelling" or p is None or r["phase_speed"] is None:
            continue
        dense_top = p["phi"][-1] > p["phi"][0]
        same.append((r["phase_speed"] > 0) == dense_top)
    if not same:
        return ""
    if all(same):
        return ("\nIn every pair the winner is a wave travelling with the wall beside the dense layer (its phase "
                "speed has the sign of that wall's velocity, ±1/2): the sink walls' wall wave of the k_x ≠ 0 "
                "section, which an asymmetric cell meets at a third of the width.\n")
    return "\nNot every winning wave travels with the wall beside the dense layer.\n"


def pairs_section() -> str:
    d = _load("walls_pair_data.json")
    if d is None:
        return ""
    phis = sorted({r["phi"] for r in d["critical"]})
    ideal = d["reference"]["idealized"]
    head = "| walls (bottom \\| top) | " + " | ".join(f"φ0 = {p:g}" for p in phis) + " |"
    lines = [head, "|---" * (len(phis) + 1) + "|",
             "| idealized \\| idealized (closed form) | " + " | ".join(f"{ideal[str(p)]:.2f}" for p in phis) + " |"]
    for sym in ("sink", "source"):
        ref = d["reference"].get(sym, {})
        lines.append(f"| {sym} \\| {sym} | " + " | ".join("no steady state first" if ref.get(str(p)) is None
                                                       else f"{ref[str(p)]:.2f}" for p in phis) + " |")
    for name in dict.fromkeys(r["pair"] for r in d["critical"]):
        rows = {r["phi"]: r for r in d["critical"] if r["pair"] == name}
        lines.append(f"| {name.replace('|', chr(92) + '|')} | "
                     + " | ".join(_hc(rows[p], ideal[str(p)]) for p in phis) + " |")
    pic = {p["pair"]: p for p in d["pictures"]}
    phi0, H = d["picture"]
    bullets = []
    for name, p in pic.items():
        bullets.append(f"- {name}: slip {_w(p['slip'][0])} (bottom) / {_w(p['slip'][1])} (top), heat flux into "
                       f"the grains {_w(p['wall_flux'][0], '+.3g')} / {_w(p['wall_flux'][1], '+.3g')}; φ from {p['phi'][0]:.3f} "
                       f"(bottom) to {p['phi'][-1]:.3f} (top); leading k_x = 0 mode ω = {p['omega'][0]:+.3e} "
                       f"({'checked' if p['ok'] else 'NOT checked'}, N = {p['N']}), "
                       f"{100 * p['upper_share']:.0f} % of its ∫|φ'|² in the upper (top-wall) half; drift "
                       f"{p['drift']:.1e}, energy balance {p['budget']:.1e}")
    found = [r for r in d["critical"] if r["H_c"] is not None]
    record = _load("walls_data.json")
    sink_hc = d["reference"]["sink"][str(phis[0])]
    sink_wide = next(w["H_max"] for w in record["widest"] if w["wall"] == "sink" and w["phi"] == phis[0])
    wide = d.get("widest", [])
    wl = []
    for r in wide:
        what = {"banding": "the k_x = 0 mode", "stationary": "a stationary mode", "travelling": "a travelling wave",
                "stable": "nothing (stable)"}[r["kind"]]
        tail = "" if r["kind"] == "stable" else (f": ω = {r['omega'][0]:+.3e} at k_x = {r['kx']:.3g}"
                                                 + (f", phase speed {r['phase_speed']:+.3f}" if r["phase_speed"]
                                                    is not None else ""))
        wl.append(f"- {r['pair']}, H = {r['H']:.4g} (φ_max = {r['phi_max']:.3f}): the fastest is {what}{tail} "
                  f"(k_x = 0: {r['k0']:+.2e}){'' if r['ok'] else '; NOT fully checked'}")
    verdict = ("No pair bands at k_x = 0 before its dense layer reaches φ_f = 0.69: at every density the family of "
               "steady states ends while the k_x = 0 mode still decays (the growth rate at the widest state is in "
               "brackets). Piling the mass up at one wall, an asymmetric cell reaches φ_f at a width where the "
               f"symmetric cell of the same walls is far from it (sink | sink at φ0 = {phis[0]:g} bands from "
               f"H_c = {sink_hc:.1f} and reaches φ_f only at H = {sink_wide:.1f})." if not found else "")
    return f"""## A different wall at each side

Regenerated by `python scripts/walls_pair_report.py` ({d['seconds']:.0f} s on 2 workers; the data are in
`docs/walls_pair_data.json`). `sb.wall_pair(bottom, top)` puts one model at y = −1/2 and another at y = +1/2
(in a scene, `walls: {{bottom: {{...}}, top: {{...}}}}`). The channel then has no mirror symmetry. Newton solves for
every Chebyshev coefficient, not only the symmetric ones, and the modes have no parity. The walls are those of the
sections above: the idealized zero-heat-flux wall, the source wall JJ(0.5, 0.95) and the sink wall JJ(0.5, 0.7).
The symmetric rows are quoted from the critical-width table above.

Critical width H_c (in brackets: over the idealized one), closure {d['closure']}, e = {d['e']:g}:

{chr(10).join(lines)}

{verdict}

At the widest state of each pair at φ0 = {phis[0]:g}, over k_x ∈ [0, 1]:

{chr(10).join(wl)}
{_with_the_dense_wall(wide, pic)}

At (φ0, e, H) = ({phi0:g}, {d['e']:g}, {H:g}):

{chr(10).join(bullets)}

![wall pairs](figures/walls_pair.png)

*Left to right: the base density, the temperature over the USF's, the leading k_x = 0 mode's density
perturbation at (φ0, H) = ({phi0:g}, {H:g}), and against φ0 the symmetric walls' H_c beside the widest steady state of each pair (none of which bands at k_x = 0).*

"""


def _last(rows) -> str:
    return f"{rows[-1]['H']:g}" if rows else "—"


def _widest_sink(phi) -> float:
    record = _load("walls_data.json")
    return next(w["H_max"] for w in record["widest"] if w["wall"] == "sink" and w["phi"] == phi)


def wjs_section() -> str:
    d = _load("walls_wjs_data.json")
    if d is None:
        return ""
    rows = {c: [r for r in d["rows"] if r["chi"] == c] for c in ("torquato", "henderson")}
    ok = {c: [r for r in v if r["status"] == "ok"] for c, v in rows.items()}
    table = ["| H | " + " | ".join(f"{c}: k_x = 0 mode | {c}: supremum (k_x) | {c}: φ_max" for c in ok) + " |",
             "|---" * (1 + 3 * len(ok)) + "|"]
    widths = sorted({r["H"] for v in ok.values() for r in v})
    for H in widths:
        cells = []
        for c in ok:
            r = next((x for x in ok[c] if x["H"] == H), None)
            cells += (["—"] * 3 if r is None else
                      [f"{r['k0']:+.3e}", f"{r['winner'][0]:+.3e} ({r['kind']}, {r['kx']:.3g})", f"{r['phi_max']:.3f}"])
        table.append(f"| {H:g} | " + " | ".join(cells) + " |")
    ends = {c: (v[-1]["status"] if v and v[-1]["status"] != "ok" else "") for c, v in rows.items()}
    h = ok["henderson"]
    if h:
        k0max = max(h, key=lambda r: r["k0"])
        waves = [r for r in h if r["kind"] == "travelling"]
        first = waves[0]["H"] if waves else None
        wmax = max(waves, key=lambda r: r["winner"][0]) if waves else None
    else:
        k0max = wmax = first = None
    summary = ""
    if k0max:
        summary = (f"With Henderson's χ the k_x = 0 mode's growth rate peaks at H = {k0max['H']:g} "
                   f"({k0max['k0']:+.3e}) and falls beyond it. ")
    if first is not None:
        summary += (f"A travelling wall wave is the fastest from H = {first:g} on; the largest supremum on the "
                    f"scan is {wmax['winner'][0]:+.3e} at H = {wmax['H']:g}, k_x = {wmax['kx']:.3g}. ")
        long = [r for r in waves if r["kx"] < SHORT_KX]
        short = [r for r in waves if r["kx"] >= SHORT_KX]
        if long:
            lmax = max(long, key=lambda r: r["winner"][0])
            peak = lmax is not long[-1] or short
            summary += (f"Two waves take turns. The long one (k_x < {SHORT_KX:g}, wavelengths of tens of widths) "
                        f"wins from H = {long[0]['H']:g} to {long[-1]['H']:g}; its growth rate "
                        + (f"peaks at H ≈ {lmax['H']:g} ({lmax['winner'][0]:+.3e}, k_x = {lmax['kx']:.3g})"
                           if peak else f"still rises at the last width ({lmax['winner'][0]:+.3e})") + ". ")
        if short:
            summary += (f"A shorter one (k_x ≈ {short[0]['kx']:.2g}, phase speed ±{abs(short[0]['phase_speed']):.2f}) "
                        f"takes over from H = {short[0]['H']:g} and still grows with H at the last width "
                        f"({short[-1]['winner'][0]:+.3e} at H = {short[-1]['H']:g}).")
    return f"""## Wang, Jackson & Sundaresan's new mode, with a χ without a freezing point

Regenerated by `python scripts/walls_wjs_report.py` ({d['seconds']:.0f} s, serial; the data are in
`docs/walls_wjs_data.json`). Sink walls JJ({d['sink'][0]:g}, {d['sink'][1]:g}), φ0 = {d['phi']:g}, e = {d['e']:g}; at
every width the resolved Couette state (continued from the previous width) and `streamwise_dominant` over
k_x ∈ [0, {d['kx_max']:g}] ({d['n_kx']} points, every point resolved, the winner cross-checked). Two pair
correlations in gdl-disks: Torquato's (the paper's), and Henderson's fluid branch everywhere (`pair: henderson`).
Henderson's χ equals Torquato's below φ_f, is analytic, and, like the χ of Lun et al. that WJS used, has no
kink. With it the wall factor B = K_d (φ/φ_c) χ(φ) takes the closure's φ_c = 1 instead of 0.82, so the walls
dissipate less than with Torquato's χ at the same e_w, and the states differ even below φ_f.

{chr(10).join(table)}

Where the scans stop: Torquato's at H = {_last(rows['torquato'])}, {ends['torquato'] or
f"next to the width where its states end (H = {_widest_sink(d['phi']):.1f}, the widest-state table above)"};
Henderson's at H = {_last(rows['henderson'])}, {ends['henderson'] or 'the last width asked for'}.

{summary}

- **What this answers.** With a χ that lets the family of steady states continue, the WJS picture appears in
  part: beyond some thickness a mode with no analogue in unbounded shear, a wave travelling with one wall, takes
  over from the k_x = 0 banding mode, and the k_x = 0 mode's growth rate and the long wave's have maxima in H.
  The supremum over all k_x has none on the scan: a shorter wall wave takes over where the long one declines.
- **What it does not.** The dense wall layer passes φ_f = 0.69 (Torquato's kink) and approaches φ_c = 0.82, random
  close packing of disks (the last column). Henderson's fluid χ is not a description of disks there. So this is the
  answer for a closure without freezing, not for the paper's. The paper's closure would need the Couette state
  split at φ_f into two domains, with a linear operator whose interface moves with the perturbation. That is not
  built here.

![WJS scan](figures/walls_wjs.png)

"""
