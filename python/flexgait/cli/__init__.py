"""``flexgait``: one command for every study.

    flexgait reproduce --quick --out reproduction/      # the paper's figures and the claims table
    flexgait simulate [STUDY.toml] [--set gains.P=700]   # one run -> results/simulation.nc
    flexgait floquet | stability-map | root-locus | intermittent [STUDY.toml] [--set ...]
    flexgait check-reference | below-edge [STUDY.toml] [--set ...]  # x_r's checks; below the edge
    flexgait report RESULTS/ [--out DIR]                 # figures and tables from result files
    flexgait animate RESULT.nc -o walk.gif               # a stick-figure animation of a simulation
    flexgait design-gait [-o gait.json] [--set design.step_length=0.6] | fit-gait ...  # the gait tools

Every study command takes a TOML study file and ``--set section.key=value`` overrides (keys,
units and defaults: ``flexgait <command> --help``); ``--print-config`` writes the resolved
configuration, which every result file also stores. Errors are one line and a non-zero exit
(2: bad input; 1: a failed computation; 130: interrupted — a sweep resumes when run again);
``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import sys

from . import study
from .commands import COMMANDS
from .errors import InputError

__all__ = ["main", "parser"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's hook)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _study_arguments(p, sections):
    keys = {s.key for s in study.of(sections)}
    p.add_argument("study", nargs="?", help="TOML study file (sections and keys below)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a study key, e.g. --set gains.P=700 (a TOML value)")
    if "output.folder" in keys:
        p.add_argument("--out", help="output folder (output.folder)")
    p.add_argument("--print-config", action="store_true", help="print the resolved configuration (TOML) and exit")
    if "sweep.workers" in keys:
        p.add_argument("--workers", type=int, help="local worker processes (sweep.workers; 0: every core)")
        p.add_argument("--scheduler", help="run the cells on the Dask scheduler at this address (sweep.scheduler)")
        p.add_argument("--dask", choices=["local"], help="run the cells on a Dask LocalCluster (sweep.dask)")


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="flexgait", description=__doc__.split("\n\n")[0],
                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--version", action="version", version=f"flexgait {_version()}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, command in COMMANDS.items():
        sections = command.SECTIONS
        epilog = "study keys [unit] = default:\n" + study.help_table(sections) if sections else None
        p = sub.add_parser(name, help=command.HELP, description=command.HELP,
                           formatter_class=argparse.RawDescriptionHelpFormatter, epilog=epilog)
        if sections:
            _study_arguments(p, sections)
        if hasattr(command, "add_arguments"):
            command.add_arguments(p)
        p.add_argument("--quiet", action="store_true", help="no progress bars")
        p.add_argument("--debug", action="store_true", help="show the traceback of an error")
    return ap


def _version() -> str:
    from .. import __version__

    return __version__


def _config(args, sections) -> dict:
    over = list(args.set)
    if getattr(args, "out", None) is not None:  # --out '' is refused by output.folder's rule, not dropped
        over.append(f"output.folder={study.toml_value(args.out)}")
    for flag, key in (("workers", "sweep.workers"), ("scheduler", "sweep.scheduler"), ("dask", "sweep.dask")):
        v = getattr(args, flag, None)
        if v is not None:
            over.append(f"{key}={study.toml_value(v)}")
    config = study.resolve(args.study, over)
    # a valid --set key the command does not read would be silently ignored: refuse it (a study
    # file may carry other commands' sections, so one file serves a whole study)
    reads = {s.key for s in study.of(sections)}
    for item in args.set:
        key = item.partition("=")[0].strip()
        if key not in reads:
            raise InputError(f"--set {key}: flexgait {args.command} does not read this key (its keys: "
                             f"flexgait {args.command} --help)")
    return config


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    ap = parser()
    args = ap.parse_args(argv)
    if args.command is None:
        ap.print_help()
        return 2
    command = COMMANDS[args.command]
    debug = getattr(args, "debug", False)
    from ..results import sweeps

    try:
        config = _config(args, command.SECTIONS) if command.SECTIONS else None
        if config is not None and args.print_config:
            print(study.to_toml(config), end="")
            return 0
        return command.run(args, config)
    except InputError as err:
        if debug:
            raise
        print(f"flexgait {args.command}: error: {err}", file=sys.stderr)
        return 2
    except sweeps.SweepInterrupted as err:
        print(f"flexgait {args.command}: {err}", file=sys.stderr)
        return 130
    except KeyboardInterrupt as err:
        keep = ("; the finished steps' result files are kept: run the same command again to resume"
                if args.command == "reproduce" else "")
        said = f" ({err})" if str(err) else ""  # what an interrupted command kept, in its own words
        print(f"flexgait {args.command}: interrupted{said}{keep}", file=sys.stderr)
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
