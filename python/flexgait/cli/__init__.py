"""``flexgait``: one command for every study.

    flexgait reproduce --quick --out reproduction/      # the paper's figures and the claims table
    flexgait simulate [STUDY.toml] [--set gains.P=700]   # one run -> results/simulation.nc
    flexgait floquet | stability-map | root-locus | intermittent [STUDY.toml] [--set ...]
    flexgait report RESULTS/ [--out DIR]                 # figures and tables from result files
    flexgait animate RESULT.nc -o walk.gif               # a stick-figure animation of a simulation
    flexgait design-gait ... | fit-gait ...              # the gait tools (their own flags)

Every study command takes a TOML study file and ``--set section.key=value`` overrides (keys,
units and defaults: ``flexgait <command> --help``); ``--print-config`` writes the resolved
configuration, which every result file also stores. Errors are one line and a non-zero exit
(2: bad input; 1: a failed computation; 130: interrupted — a sweep resumes when run again);
``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import sys

from .._cli import InputError
from . import study

# Sections each study command reads (its --help lists their keys).
SECTIONS = {
    "simulate": ("body", "gait", "gains", "integrator", "simulate", "intermittent", "output"),
    "floquet": ("body", "gait", "gains", "floquet", "output"),
    "stability-map": ("body", "gait", "gains", "floquet", "stability_map", "sweep", "output"),
    "root-locus": ("body", "gait", "gains", "floquet", "root_locus", "output"),
    "intermittent": ("body", "gait", "gains", "integrator", "intermittent", "window_map", "gain_map", "sweep",
                     "output"),
    "reproduce": ("body", "gait", "gains", "intermittent", "sweep", "reproduce", "output"),
}
HELP = {
    "simulate": "one run from x_r(0) + perturbation under a controller (-> simulation.nc)",
    "floquet": "Floquet multipliers at gains.P (-> floquet.nc)",
    "stability-map": "figure 3: max multiplier over (Pa, Pk, Ph), a resumable sweep (-> stability_map.nc)",
    "root-locus": "figure 4: multipliers along start - p * direction (-> root_locus.nc)",
    "intermittent": "figures 8-11: SMC and LCC runs, the (phi_on, w) map and the gain map",
    "reproduce": "every figure of the paper we can and the report of CLAIMS.md items 1-7",
    "report": "figures (and, for a reproduction folder, the report) from result files, no recomputation",
    "animate": "stick-figure animation of a simulation result (GIF; MP4 with ffmpeg)",
    "design-gait": "design a walking gait (python -m flexgait.design; its own flags)",
    "fit-gait": "fit a gait file to joint-angle samples (python -m flexgait.fit_gait; its own flags)",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's hook)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _study_arguments(p, sections):
    p.add_argument("study", nargs="?", help="TOML study file (sections and keys below)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a study key, e.g. --set gains.P=700 (a TOML value)")
    p.add_argument("--out", help="output folder (output.folder)")
    p.add_argument("--print-config", action="store_true", help="print the resolved configuration (TOML) and exit")
    if "sweep" in sections:
        p.add_argument("--workers", type=int, help="local worker processes (sweep.workers; 0: every core)")
        p.add_argument("--scheduler", help="run the cells on the Dask scheduler at this address (sweep.scheduler)")
        p.add_argument("--dask", choices=["local"], help="run the cells on a Dask LocalCluster (sweep.dask)")


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="flexgait", description=__doc__.split("\n\n")[0],
                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--version", action="version", version=f"flexgait {_version()}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    for name, sections in SECTIONS.items():
        p = sub.add_parser(name, help=HELP[name], description=HELP[name],
                           formatter_class=argparse.RawDescriptionHelpFormatter,
                           epilog="study keys [unit] = default:\n" + study.help_table(sections))
        _study_arguments(p, sections)
        p.add_argument("--quiet", action="store_true", help="no progress bars")
        p.add_argument("--debug", action="store_true", help="show the traceback of an error")
        if name == "intermittent":
            p.add_argument("--experiment", choices=["traces", "window-map", "gain-map"], default="traces",
                           help="traces: figures 8-9 (default); window-map: figure 10; gain-map: figure 11")
        if name == "reproduce":
            size = p.add_mutually_exclusive_group()
            size.add_argument("--quick", action="store_true", help="coarse grids, CVODE (within 3 minutes on 2 cores)")
            size.add_argument("--full", action="store_true", help="the paper's grid sizes (long; the time is printed)")
            p.add_argument("--fresh", action="store_true",
                           help="recompute every step (default: reuse the result files of an earlier run of the "
                                "same study and sizes in --out, so an interrupted reproduction resumes)")
    p = sub.add_parser("report", help=HELP["report"], description=HELP["report"])
    p.add_argument("results", nargs="+", help="result files (.nc) or folders of them")
    p.add_argument("--out", help="folder for the figures (default: beside the results)")
    p.add_argument("--svg", action="store_true", help="also SVG figures")
    p.add_argument("--debug", action="store_true")
    p.add_argument("--quiet", action="store_true")
    p = sub.add_parser("animate", help=HELP["animate"], description=HELP["animate"])
    p.add_argument("result", help="a simulation result file (flexgait simulate)")
    p.add_argument("-o", "--output", default="animation.gif", help="GIF, or MP4 when ffmpeg is present")
    p.add_argument("--fps", type=float, default=25.0, help="frames per second of simulated time")
    p.add_argument("--debug", action="store_true")
    p.add_argument("--quiet", action="store_true")
    for name in ("design-gait", "fit-gait"):
        p = sub.add_parser(name, help=HELP[name], add_help=False)
        p.add_argument("args", nargs=argparse.REMAINDER)
    return ap


def _version() -> str:
    from .. import __version__

    return __version__


def _config(args, command: str) -> dict:
    over = list(args.set)
    if getattr(args, "out", None):
        over.append(f"output.folder={study._toml(args.out)}")
    for flag, key in (("workers", "sweep.workers"), ("scheduler", "sweep.scheduler"), ("dask", "sweep.dask")):
        v = getattr(args, flag, None)
        if v is not None:
            over.append(f"{key}={study._toml(v)}")
    return study.resolve(args.study, over)


def main(argv=None) -> int:
    ap = parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in ("design-gait", "fit-gait"):
        from .. import design_command, fit_gait

        return (design_command if argv[0] == "design-gait" else fit_gait).main(argv[1:])
    args = ap.parse_args(argv)
    if args.command is None:
        ap.print_help()
        return 2
    debug = getattr(args, "debug", False)
    from .. import sweeps

    try:
        from . import commands

        return commands.run(args, _config(args, args.command) if args.command in SECTIONS else None)
    except InputError as err:
        if debug:
            raise
        print(f"flexgait {args.command}: error: {err}", file=sys.stderr)
        return 2
    except sweeps.SweepInterrupted as err:
        print(f"flexgait {args.command}: {err}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        keep = ("; the finished steps' result files are kept: run the same command again to resume"
                if args.command == "reproduce" else "")
        print(f"flexgait {args.command}: interrupted{keep}", file=sys.stderr)
        return 130
    except (sweeps.SweepFailed, OSError) as err:
        if debug:
            raise
        print(f"flexgait {args.command}: error: {err}", file=sys.stderr)
        return 1
    except Exception as err:  # noqa: BLE001 - one line unless --debug
        if debug:
            raise
        print(f"flexgait {args.command}: error: {type(err).__name__}: {err} (rerun with --debug for the traceback)",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
