"""``flexgait animate``: a stick-figure animation of a simulation result (GIF; MP4 with ffmpeg)."""

from __future__ import annotations

import numpy as np

from ... import results
from ...report import animate_result
from ..errors import InputError

HELP = "stick-figure animation of a simulation result (GIF; MP4 with ffmpeg)"
SECTIONS = None


def add_arguments(p) -> None:
    p.add_argument("result", help="a simulation result file (flexgait simulate)")
    p.add_argument("-o", "--output", default="animation.gif", help="GIF, or MP4 when ffmpeg is present")
    p.add_argument("--fps", type=float, default=25.0, help="frames per second of simulated time [1/s]")


def run(args, config) -> int:
    try:
        ds = results.load(args.result)
    except (FileNotFoundError, ValueError) as err:
        raise InputError(str(err)) from None
    if ds.attrs["kind"] != "simulation":
        raise InputError(f"{args.result}: an animation needs a simulation result, this one is a {ds.attrs['kind']}")
    if not (np.isfinite(args.fps) and args.fps > 0):
        raise InputError(f"--fps must be > 0, got {args.fps}")
    try:
        path = animate_result(ds, args.output, fps=args.fps)
    except (KeyError, IndexError, TypeError) as err:  # a simulation file flexgait did not write as it reads
        raise InputError(f"{args.result}: a simulation result this flexgait cannot animate "
                         f"({type(err).__name__}: {err})") from None
    except ValueError as err:
        raise InputError(str(err)) from None
    print(f"animation: {path}")
    return 0

