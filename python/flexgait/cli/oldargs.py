"""(Being replaced by the study vocabulary.) What the argparse-style commands share: the argument parser, choosing the model and the reference,
checking the inputs before any computation, finding the orbit."""

from __future__ import annotations

import argparse
import math
import os
import sys

from .. import gait
from ..core import make_model
from .errors import InputError, check_file, check_writable_dir, check_writable_file  # noqa: F401


class ArgumentParser(argparse.ArgumentParser):
    """argparse with one-line errors: ``error: ...`` to stderr and exit code 2."""

    def error(self, message):  # noqa: D401 - argparse's hook
        print(f"error: {message}", file=sys.stderr)
        raise SystemExit(2)


def add_reference_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--gait", help="gait file (JSON), or a named gait: 'impact-landing' (the heel-strike variant, "
                    "docs/gait.md), 'normative' (optimised from the normative curves, docs/optimize.md), 'designed' "
                    "(flexgait.design's, the default before), 'knee-bend' (the provisional knee-bend reference); "
                    "default: flexgait's default walking gait")
    ap.add_argument("--parameters", help="body/contact parameter file (JSON or TOML)")
    ap.add_argument("--speed", type=float, default=0.0, help="initial forward speed of the orbit guess (m/s)")


def check_reference_arguments(args) -> tuple:
    """(model, reference) from the parsed arguments, after checking them; InputError if not."""
    if not math.isfinite(args.speed):
        raise InputError(f"--speed must be finite, got {args.speed}")
    try:
        model = make_model(args.parameters)
        ref = gait.gait_from_argument(model, args.gait)
    except (ValueError, TypeError, FileNotFoundError) as err:
        raise InputError(str(err)) from None
    return model, ref


def checked(check, *args, option: str):
    """Runs one of the core's own checks (e.g. _core._require_grid_steps) on an option's value."""
    try:
        check(*args)
    except ValueError as err:
        raise InputError(f"{option}: {err}") from None


def run(main_body, argv, ap: ArgumentParser) -> int:
    """Parses, then runs main_body(args); an InputError becomes ``error: ...`` and exit code 2."""
    args = ap.parse_args(argv)
    try:
        return main_body(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def reference_orbit(model, ref, args):
    """The constraint model's orbit of ``ref``, or exit code 1 after printing why not."""
    print(f"reference: {ref.name or args.gait} (T = {ref.period} s)")
    orbit = gait.constraint_orbit(model, ref, start_speed=args.speed)
    if not orbit.converged:
        print(f"no periodic orbit of the constraint model: {orbit.message}")
        return 1
    return orbit

