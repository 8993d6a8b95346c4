"""The desired-gait machinery on a reference: constraint-model orbit, x_r, U_ff and the checks
of eq. (2.8) and of the full model started on and near x_r; figures to a folder.

    python -m flexgait.reference_report [--gait FILE.json | knee-bend] [--normative CSV] [--figures DIR]

With no gait file it uses flexgait's default walking gait (docs/default_gait.md); ``knee-bend``
is the provisional reference of rhythmic knee bends with both feet planted
(flexgait.gait.knee_bend_reference). ``--normative`` overlays normative joint-angle curves.
"""

from __future__ import annotations

import sys

from . import _core, gait, plots
from ._cli import (ArgumentParser, InputError, add_reference_arguments, check_file, check_reference_arguments,
                   check_writable_dir, checked, reference_orbit, run)


def main(argv=None) -> int:
    ap = ArgumentParser(prog="python -m flexgait.reference_report")
    add_reference_arguments(ap)
    ap.add_argument("--figures", default="figures/reference", help="folder for the figures")
    ap.add_argument("--hat-samples", type=int, default=4096, help="knots of the HAT table per period")
    ap.add_argument("--no-euler", action="store_true", help="skip the forward-Euler runs (CVODE only)")
    ap.add_argument("--normative", help="normative joint-angle curves (CSV) to draw over the joint angles")
    return run(_report, argv, ap)


def _report(args) -> int:
    # Every input first: nothing is computed with one that cannot be used.
    model, ref = check_reference_arguments(args)
    checked(_core._require_table_samples, args.hat_samples, option="--hat-samples")
    check_file(args.normative, "--normative")
    try:
        normative = gait.read_normative_csv(args.normative) if args.normative else None
    except ValueError as err:
        raise InputError(f"--normative: {err}") from None
    check_writable_dir(args.figures, "--figures")
    orbit = reference_orbit(model, ref, args)
    if isinstance(orbit, int):
        return orbit
    cycle = gait.reference_cycle(model, ref, orbit, samples=args.hat_samples)
    checks = gait.check_reference(model, cycle, orbit, methods=("cvode",) if args.no_euler else ("cvode", "euler"))
    for line in checks.lines():
        print(line)
    for path in plots.save_reference_figures(model, cycle, args.figures, normative):
        print(f"figure: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
