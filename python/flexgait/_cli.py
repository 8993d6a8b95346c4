"""What the report commands share: choosing the model and the reference, finding its orbit."""

from __future__ import annotations

import argparse
import sys

from . import gait, make_model


def add_reference_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--gait", help="gait file (JSON), or a named gait: 'impact-landing' (the heel-strike variant, "
                    "docs/gait.md), 'knee-bend' (the provisional knee-bend reference); default: flexgait's "
                    "default walking gait")
    ap.add_argument("--parameters", help="body/contact parameter file (JSON or TOML)")
    ap.add_argument("--speed", type=float, default=0.0, help="initial forward speed of the orbit guess (m/s)")


def reference_orbit(args):
    """(model, reference, orbit) from the parsed arguments, or an exit code after printing why
    not: 2 for bad input, 1 when the constraint model has no periodic orbit from the guess."""
    try:
        model = make_model(args.parameters)
        ref = gait.gait_from_argument(model, args.gait)
    except (ValueError, FileNotFoundError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"reference: {ref.name or args.gait} (T = {ref.period} s)")
    orbit = gait.constraint_orbit(model, ref, start_speed=args.speed)
    if not orbit.converged:
        print(f"no periodic orbit of the constraint model: {orbit.message}")
        return 1
    return model, ref, orbit
