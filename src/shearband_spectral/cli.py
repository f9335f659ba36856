"""``shearband``: run, validate and list scenes.  No science here: parsing,
exit statuses, the summary; the work is ``scenes.run_scene``."""
from __future__ import annotations

import argparse
import difflib
import os
import re
import shutil
import sys
import warnings
from pathlib import Path

from . import __version__

EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_UNVERIFIED, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

EXIT_STATUS_HELP = """\
exit status:
  0    every result passed its own check (or --accept-unverified was given)
  1    unexpected error (a bug, or an output file that cannot be written), or
       LAMMPS missing or failing in a particle analysis (the message names
       the install step)
  2    bad input or usage: invalid scene, bad option, unusable output
       directory; nothing is written
  3    finished, but some results failed their own checks (a spectrum whose
       leading modes disagree with L1 or miss a less stable mode, a map whose
       wall-bounded re-check exceeds its tolerance, a simulation whose checks
       failed, ...); the summary on stderr names each one and why
  130  interrupted (Ctrl-C, SIGTERM); rerun the same command to resume"""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="shearband", description="Shear-banding instability of granular uniform shear flow "
                "(GDL model): run YAML scenes of spectra, growth-rate maps, neutral curves and onset criteria.",
                epilog="`shearband run --help` lists the exit statuses.")
    p.add_argument("--version", action="version", version=f"shearband-spectral {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("run", help="run a scene (default: the shipped default scene)",
                       description="Run a scene: compute its analyses, write results.json, CSV tables, plots\n"
                       "(and NetCDF) to the output directory and print a summary saying how each\n"
                       "result was checked.",
                       epilog=EXIT_STATUS_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scene", nargs="?", help="scene YAML file, or the name of a shipped scene (see `shearband scenes`)")
    r.add_argument("--out", help="output directory (default: the scene's output.dir, else out/<name>)")
    r.add_argument("--workers", type=_positive_int, help="spread sweep points over N local processes")
    r.add_argument("--executor", choices=["serial", "processes", "dask"], help="override the scene's executor")
    r.add_argument("--address", help="dask scheduler address (default: a LocalCluster)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing output directory")
    r.add_argument("--accept-unverified", action="store_true",
                   help="exit 0 even if some results failed their own checks (they are still listed)")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary (failed checks are still reported)")
    v = sub.add_parser("validate", help="check a scene without running it (all problems at once)")
    v.add_argument("scene", help="scene YAML file or shipped scene name")
    sub.add_parser("scenes", help="list the scenes shipped with the package")
    return p


def _resolve(name):
    from .scenes.runner import shipped_scenes
    shipped = shipped_scenes()
    if name is None:
        return shipped["default"]
    if name in shipped and not name.endswith((".yaml", ".yml")):
        return shipped[name]
    if Path(name).exists() or name.endswith((".yaml", ".yml")):
        return name          # load_scene reports a file it cannot read
    from .scenes.schema import SceneError
    close = difflib.get_close_matches(name, list(shipped), n=1, cutoff=0.6)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise SceneError(f"{name!r} is neither a scene file nor a shipped scene{hint}; `shearband scenes` lists "
                     "the shipped ones")


def one_line(description: str, width: int) -> str:
    """The first sentence of a description, cut at a clause to fit ``width``."""
    text = " ".join((description or "").split())
    text = re.split(r"(?<=[a-z0-9)])\.\s+(?=[A-Z])", text)[0].rstrip(".")
    if len(text) <= width:
        return text
    depth, clauses, words = 0, [], []          # breaks outside parentheses
    for i, ch in enumerate(text[:width - 1]):
        depth += (ch == "(") - (ch == ")")
        if depth == 0 and text.startswith(("; ", ": ", ", "), i):
            clauses.append(i)
        if depth == 0 and ch == " ":
            words.append(i)
    cut = max([i for i in clauses if i > width // 3], default=None) or max(
        [i for i in words if i > width // 3], default=None) or text.rfind(" ", 0, width - 1)
    return text[:cut].rstrip(",;: ") + "…"


def _list_scenes() -> int:
    from .scenes.runner import shipped_scenes
    from .scenes.schema import load_scene
    scenes = shipped_scenes()
    w = max(map(len, scenes))
    cols = shutil.get_terminal_size((110, 24)).columns if sys.stdout.isatty() else 110
    for name, path in scenes.items():
        print(f"{name:{w}s}  {one_line(load_scene(path).description, max(cols - w - 2, 40))}")
    print(f"\n{len(scenes)} scenes; run one with `shearband run NAME`, copy {Path(next(iter(scenes.values()))).parent}"
          "/NAME.yaml (or configs/NAME.yaml of the repository) to change it.")
    return EXIT_OK


def _at_hole(axes, value) -> str:
    """Where a map hole is: a growth map's row value, or a winner map's point."""
    if isinstance(value, (list, tuple)):
        return " ".join(f"{a}={v:g}" for a, v in zip(axes, value))
    return f"{axes[0]}={value:g}"


def _fmt_c(z) -> str:
    return "none (refused)" if z is None else f"{z['re']:.10g}{z['im']:+.3g}i"


def _check(r) -> str:
    """How one result was checked, for the summary."""
    if r.get("problem"):
        return f"FAILED: {r['problem']}"
    if r.get("method") == "analytic":
        return "exact (analytic L1)"
    if r.get("crosscheck") is not None:
        ref = r.get("crosscheck_reference") or "L1"
        ref = "L1" if ref.startswith("exact") else ref.replace("method: ", "")
        return f"crosscheck vs {ref} {r['crosscheck']:.1e}, ok"
    return "ok"


def _summary(res) -> str:
    lines = [f"wrote {len(res.files)} files to {res.out} ({res.computed} tasks computed, {res.reused} reused)"]
    model = res.scene.get("model") or {}
    if model.get("thermal_wall", "neumann") != "neumann":
        lines.append("  thermal wall: zero heat flux (kappa dT'/dy + mu dphi'/dy = 0), not the printed dT'/dy = 0")
    if model.get("closure", "gdl-disks") != "gdl-disks":
        lines.append(f"  closure: {model['closure']}")
    walls = model.get("walls") or {}
    if walls.get("kind") == "pair":
        sides = ", ".join(f"{side}: " + ("idealized (zero heat flux)" if w["kind"] == "idealized" else
                                         "Johnson-Jackson (" + ("Li-Benyahia" if w.get("variable_specularity") else
                                                                f"specularity {w['specularity']:g}")
                                         + f", e_w {w['e_w']:g})") for side, w in
                          (("bottom", walls["bottom"]), ("top", walls["top"])))
        lines.append(f"  walls: a model per wall ({sides}); every state is the steady Couette state between them, "
                     "not the USF")
    elif walls.get("kind") == "johnson-jackson":
        spec = "Li-Benyahia" if walls.get("variable_specularity") else f"specularity {walls['specularity']:g}"
        lines.append(f"  walls: Johnson-Jackson ({spec}, e_w {walls['e_w']:g}); every state is the steady "
                     "Couette state between them, not the USF")
    for a in res.analyses:
        t, r = a["type"], a["results"]
        if t == "dominant":
            for x in r[:5]:
                beta = ("none (non-uniform base)" if x.get("walls") else "sup (q->inf)") if x["beta"] is None \
                    else x["beta"]
                how = "analytic" if x.get("N") is None else f"{x['method']}, N={x['N']}"
                lines.append(f"  dominant  phi={x['phi']:g} e={x['e']:g} H={x['H']:g} ({how}): "
                             f"omega_d = {_fmt_c(x['omega'])}  beta={beta}; {_check(x)}")
        elif t == "spectrum":
            for x in r[:3]:
                lead = (f"leading {_fmt_c(x['eigenvalues'][0])} beta={x['eigenvalues'][0]['beta']}"
                        if x["eigenvalues"] else "no mode kept")
                rej = "" if x.get("rejected") is None else f"rejected {x['rejected']}; "
                k = "".join(f" {n}={x[n]:g}" for n in ("kx", "kz") if x.get(n) is not None)
                lines.append(f"  spectrum  phi={x['phi']:g} e={x['e']:g} H={x['H']:g}{k} ({x['method']}, N={x['N']}): "
                             f"{lead}; {rej}{_check(x)}")
        elif t == "onset":
            for x in r["by_e"][:5]:
                lines.append(f"  onset     e={x['e']:g}: phi_onset = {x['phi_onset']:.6f}, "
                             f"H_onset = {x['H_onset']:.4f} at phi = {x['phi_at_H_onset']:.4f}")
        elif t == "growth_rate_map":
            fixed = " ".join(f"{k}={v:g}" for k, v in r["fixed"].items())
            n = sum(not c["skipped"] for c in r["wall_bounded_checks"])
            worst = r.get("wall_bounded_worst")
            recheck = (f"wall-bounded re-check at {n} points, worst relative difference {worst:.1e}"
                       if worst is not None else "no wall-bounded re-check")
            lines.append(f"  map       {r['axes'][0]} x {r['axes'][1]} at {fixed} (analytic): {recheck}; "
                         + (f"FAILED: {r['problem']}" if r.get("problem") else "ok"))
        elif t == "neutral_curve":
            for c in r:
                fixed = " ".join(f"{k}={v:g}" for k, v in c["fixed"].items())
                lines.append(f"  neutral   {c['plane']} at {fixed}: {len(c['columns'][c['parameter']])} points, "
                             f"closed form vs eigenvalue path {c['crosscheck']:.1e}; "
                             + (f"FAILED: {c['problem']}" if c.get("problem") else "ok"))
                if c.get("note"):
                    lines.append(f"            ({c['note']})")
        elif t == "eigenfunctions":
            for x in r[:3]:
                lines.append(f"  eigenfun  phi={x['phi']:g} e={x['e']:g} H={x['H']:g} ({x.get('method')}, "
                             f"N={x.get('N')}): {len(x['modes'])} modes; {_check(x)}")
        elif t == "simulate":
            for x in r:
                g = x["checks"].get("growth", {})
                grow = (f"linear growth {g['measured']:.6g} vs eigenvalue {g['eigenvalue']['re']:.6g} "
                        f"({g['relative_error']:.1e})") if g.get("measured") is not None else "no linear fit"
                lines.append(f"  simulate  phi={x['phi']:g} e={x['e']:g} H={x['H']:g}: {x['status']}; {grow}; "
                             f"mass error {x['checks']['mass']['max_relative_error']:.1e}; files in {x['dir']}; "
                             + (f"FAILED: {x['problem']}" if x.get("problem") else "ok"))
        elif t == "couette":
            for x in r[:5]:
                b = x["energy_budget"]["relative_error"]
                sym = x["slip"][0] == -x["slip"][1] and x["wall_flux"][0] == x["wall_flux"][1]
                slip, flux = ((f"{x['slip'][1]:+.4g}", f"{x['wall_flux'][1]:+.4g}") if sym else
                              (f"{x['slip'][0]:+.4g} (bottom) / {x['slip'][1]:+.4g} (top)",
                               f"{x['wall_flux'][0]:+.4g} / {x['wall_flux'][1]:+.4g}"))
                lines.append(f"  couette   phi={x['phi']:g} e={x['e']:g} H={x['H']:g} (Newton, N={x['N']}): slip "
                             f"{slip}, phi in [{min(x['phi_profile']):.4g}, {max(x['phi_profile']):.4g}], "
                             f"wall heat flux {flux}; drift {x['drift']:.1e}, energy balance "
                             f"{b:.1e}; " + (f"FAILED: {x['problem']}" if x.get("problem") else "ok"))
        elif t == "walls_map":
            n = len(r["rows"])
            un = sum(1 for row in r["rows"] if (row.get("growth_rate") or 0) > 0)
            holes = (f", {r['no_steady_state']} without a converged steady state (status column)"
                     if r.get("no_steady_state") else "")
            lines.append(f"  walls map {r['plane']}: {n} points, {un} unstable{holes}; "
                         + (f"FAILED: {r['problem']}" if r.get("problem") else "every point checked"))
        elif t == "figure":
            m = r[0]["meta"]
            chk = m.get("wall_bounded_check")
            wall = (f"wall-bounded re-check {chk:.1e}" if isinstance(chk, float) and chk == chk
                    else m.get("check") or "no wall-bounded re-check")
            lines.append(f"  figure    {r[0]['name']}: {wall}; " + (f"FAILED: {r[0]['problem']}" if r[0].get("problem")
                                                                      else "ok"))
        elif t == "streamwise_dominant":
            for x in r[:5]:
                w = x["omega"]
                where = ("(sup Re omega -> 0- as kx -> 0+: the long-wave density mode) "
                         if x.get("long_wave_limit") else
                         f"at kx={x['kx']:.4g}, omega = {w['re']:.6g}{w['im']:+.3g}i ")
                lines.append(f"  streamwise phi={x['phi']:g} e={x['e']:g} H={x['H']:g}: first instability "
                             f"{x['kind']} {where}"
                             f"(banding {x['banding']['re']:.6g}; {x['method']}, N={x['N']}): "
                             + (f"FAILED: {x['problem']}" if x.get("problem") else "ok"))
        elif t in ("wavevector_dominant", "spanwise_dominant"):
            for x in r[:5]:
                w = x["omega"]
                lines.append(f"  {'wavevector' if t == 'wavevector_dominant' else 'spanwise  '} phi={x['phi']:g} "
                             f"e={x['e']:g} H={x['H']:g}: first {x['kind']} at (kx, kz)=({x['kx']:.4g}, {x['kz']:.4g}), "
                             f"omega = {w['re']:.6g}{w['im']:+.3g}i (gradient banding {x['banding']:.6g}; "
                             f"{x['method']}, N={x['N']}): " + (f"FAILED: {x['problem']}" if x.get("problem") else "ok"))
        elif t == "spanwise_map":
            for x in r[:3]:
                lines.append(f"  spanwise map kz x H at phi={x['phi']:g} e={x['e']:g}: "
                             + (f"FAILED: {x['problem']}" if x.get("problem") else "every point resolved"))
        elif t == "streamwise_map":
            holes = r.get("holes") or []
            lines.append(f"  streamwise map {r['axes'][0]} x {r['axes'][1]} ({r['type']}): "
                         + (f"FAILED: {r['problem']}" if r.get("problem") else
                            "every other point checked" if holes else "every point checked")
                         + (f"; {len(holes)} {'row' if r['type'] == 'growth' else 'point'}(s) without a steady "
                            "state (holes): " + "; ".join(f"{_at_hole(r['axes'], h['value'])}: {h['why']}"
                                                          for h in holes[:3]) if holes else ""))
        elif t == "transient_growth":
            for x in r[:5]:
                lines.append(f"  growth    phi={x['phi']:g} e={x['e']:g} H={x['H']:g} kx={x['kx']:g}: G_max = "
                             f"{x['G_max']:.4g} at t = {x['t_max']:.4g} ({x['norm']['name']}, modes {x['modes']}, "
                             f"N={x['N']}): " + (f"FAILED: {x['problem']}" if x.get("problem") else "converged"))
        elif t == "branch":
            for x in r[:1]:
                lines.append(f"  branch    {x['summary']}")
        elif t == "landau":
            for x in r[:5]:
                if "coefficient" in x:
                    tri = (f"; tricritical phi0 = {x['tricritical']['phi']:.6g}" if x.get("tricritical") else "")
                    lines.append(f"  landau    phi={x['phi']:g} e={x['e']:g}: H_c = {x['H_c']:.6g}, l = "
                                 f"{x['coefficient']:.5g} ({x['kind']}){tri}")
                else:
                    lines.append(f"  landau    phi={x['phi']:g} e={x['e']:g}: {x['skipped']}")
        elif t == "pseudospectrum":
            for x in r[:5]:
                lines.append(f"  pseudo    phi={x['phi']:g} e={x['e']:g} H={x['H']:g} kx={x['kx']:g}: numerical "
                             f"abscissa {x['numerical_abscissa']:.4g}, spectral abscissa {x['spectral_abscissa']:.4g}")
        elif t in ("friction", "convergence"):
            lines.append(f"  {t:9s} {len(r)} {'curves' if t == 'friction' else 'solves'}"
                         + ("; exact (analytic)" if t == "friction" else
                            f"; smallest error {min(float(x['error']) for x in r):.1e}"))
    return "\n".join(lines)


def _report_failures(res, accepted: bool) -> None:
    from .scenes.runner import describe_failure
    n = len(res.failed)
    head = (f"shearband: accepted {n} unverified result(s) (--accept-unverified); they failed their own checks:"
            if accepted else
            f"shearband: {n} result(s) FAILED their own checks (exit status {EXIT_UNVERIFIED}; "
            "--accept-unverified accepts them):")
    print(head + "".join(f"\n  {describe_failure(f)}" for f in res.failed), file=sys.stderr)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .scenes.schema import SceneError, load_scene
    try:
        if args.command == "scenes":
            return _list_scenes()
        if args.command == "validate":
            scene = load_scene(_resolve(args.scene))
            print(f"{args.scene}: valid scene {scene.name!r} with {len(scene.analyses)} analyses: "
                  + ", ".join(a.kind for a in scene.analyses))
            return EXIT_OK
        from .scenes.runner import SceneCheckWarning, run_scene
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SceneCheckWarning)   # reported below, with the exit status
            res = run_scene(_resolve(args.scene), args.out, workers=args.workers, overwrite=args.overwrite,
                            quiet=args.quiet, executor=args.executor, address=args.address)
        if not args.quiet:
            print(_summary(res))
        if res.failed:
            _report_failures(res, args.accept_unverified)
            return EXIT_OK if args.accept_unverified else EXIT_UNVERIFIED
        return EXIT_OK
    except SceneError as exc:
        print(f"shearband: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError as exc:
        from .analysis.dem.lammps import LammpsError
        if not isinstance(exc, LammpsError):   # the particle engine: LAMMPS missing (names the install step) or failing
            raise
        print(f"shearband: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except ValueError as exc:   # bad input reaching the library (names the parameter)
        print(f"shearband: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:    # `shearband scenes | head`
        sys.stdout = open(os.devnull, "w")
        return EXIT_OK
    except OSError as exc:     # e.g. an output directory without write permission
        print(f"shearband: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("shearband: interrupted; finished points are kept, rerun the same command to resume",
              file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
