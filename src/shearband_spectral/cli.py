"""``shearband``: run, validate and list scenes.  No science here: parsing,
exit codes, progress display; the work is ``scenes.run_scene``."""
from __future__ import annotations

import argparse
import json
import sys

from . import __version__

EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="shearband", description="Shear-banding instability of granular uniform shear flow "
                "(GDL model): run YAML scenes of spectra, growth-rate maps, neutral curves and onset criteria.")
    p.add_argument("--version", action="version", version=f"shearband-spectral {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("run", help="run a scene (default: the embedded default scene)")
    r.add_argument("scene", nargs="?", help="scene YAML file, or the name of a shipped scene (see `shearband scenes`)")
    r.add_argument("--out", help="output directory (default: the scene's output.dir, else out/<name>)")
    r.add_argument("--workers", type=int, help="spread sweep points over N local processes")
    r.add_argument("--executor", choices=["serial", "processes", "dask"], help="override the scene's executor")
    r.add_argument("--address", help="dask scheduler address (default: a LocalCluster)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing output directory")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    v = sub.add_parser("validate", help="check a scene without running it")
    v.add_argument("scene")
    sub.add_parser("scenes", help="list the scenes shipped with the package")
    return p


def _resolve(name):
    from .scenes.runner import shipped_scenes
    if name is None:
        return shipped_scenes()["default"]
    shipped = shipped_scenes()
    if name in shipped and not name.endswith((".yaml", ".yml")):
        return shipped[name]
    return name


def _summary(res) -> str:
    lines = [f"wrote {len(res.files)} files to {res.out} ({res.computed} tasks computed, {res.reused} reused)"]
    for a in res.analyses:
        t, r = a["type"], a["results"]
        if t == "dominant":
            for x in r[:5]:
                beta = "sup (q->inf)" if x["beta"] is None else x["beta"]
                check = "" if "crosscheck" not in x else (
                    f"  ({x['method']}, N={x['N']}: crosscheck vs L1 {x['crosscheck']:.1e}"
                    + ("" if x["crosscheck_ok"] else " — NOT within tolerance") + ")")
                lines.append(f"  dominant  phi={x['phi']:g} e={x['e']:g} H={x['H']:g}: "
                             f"omega_d = {x['omega']['re']:.10g}{x['omega']['im']:+.3g}i  beta={beta}{check}")
        elif t == "spectrum":
            for x in r[:3]:
                ev = x["eigenvalues"][0]
                lines.append(f"  spectrum  phi={x['phi']:g} e={x['e']:g} H={x['H']:g} ({x['method']}, N={x['N']}): "
                             f"leading {ev['re']:.10g}{ev['im']:+.3g}i beta={ev['beta']}; crosscheck vs L1 "
                             f"{x['crosscheck']:.1e}" + ("" if x["crosscheck_ok"] else " — NOT within tolerance")
                             + f"; rejected {x['rejected']}")
        elif t == "onset":
            for x in r["by_e"][:5]:
                lines.append(f"  onset     e={x['e']:g}: phi_onset = {x['phi_onset']:.6f}, "
                             f"H_onset = {x['H_onset']:.4f} at phi = {x['phi_at_H_onset']:.4f}")
        elif t == "growth_rate_map":
            worst = r.get("wall_bounded_worst")
            lines.append(f"  map       {r['axes'][0]} x {r['axes'][1]} at {r['fixed']}: "
                         f"wall-bounded re-check worst relative difference {worst if worst is None else f'{worst:.1e}'}")
        elif t == "neutral_curve":
            for c in r:
                lines.append(f"  neutral   {c['plane']} at {c['fixed']}: {len(c['columns'][c['parameter']])} points, "
                             f"closed form vs eigenvalue path {c['crosscheck']:.1e}")
        elif t == "simulate":
            for x in r:
                g = x["checks"].get("growth", {})
                grow = (f"linear growth {g['measured']:.6g} vs eigenvalue {g['eigenvalue']['re']:.6g} "
                        f"({g['relative_error']:.1e})") if g.get("measured") is not None else "no linear fit"
                lines.append(f"  simulate  phi={x['phi']:g} e={x['e']:g} H={x['H']:g}: {x['status']}; {grow}; "
                             f"mass error {x['checks']['mass']['max_relative_error']:.1e}; files in {x['dir']}")
        elif t == "figure":
            lines.append(f"  figure    {r[0]['name']}: {json.dumps(r[0]['meta'], default=str)[:200]}")
    return "\n".join(lines)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .scenes.schema import SceneError, load_scene
    try:
        if args.command == "scenes":
            from .scenes.runner import shipped_scenes
            for name, path in shipped_scenes().items():
                desc = (load_scene(path).description or "").strip().splitlines()
                print(f"{name:34s} {desc[0] if desc else ''}")
            return EXIT_OK
        if args.command == "validate":
            scene = load_scene(_resolve(args.scene))
            print(f"{args.scene}: valid scene {scene.name!r} with {len(scene.analyses)} analyses: "
                  + ", ".join(a.kind for a in scene.analyses))
            return EXIT_OK
        from .scenes.runner import run_scene
        if args.workers is not None and args.workers < 1:
            raise SceneError(f"--workers must be >= 1, got {args.workers}")
        res = run_scene(_resolve(args.scene), args.out, workers=args.workers, overwrite=args.overwrite,
                        quiet=args.quiet, executor=args.executor, address=args.address)
        if not args.quiet:
            print(_summary(res))
        return EXIT_OK
    except SceneError as exc:
        print(f"shearband: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ValueError as exc:   # bad input reaching the library (names the parameter)
        print(f"shearband: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("shearband: interrupted; finished points are kept, rerun the same command to resume",
              file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
