"""The desired-gait machinery on a reference: constraint-model orbit, x_r, U_ff and the checks
of eq. (2.8) and of the full model started on and near x_r; figures to a folder.

    python -m flexgait.reference_report [--gait FILE.json | knee-bend] [--normative CSV] [--figures DIR]
                                        [--compare NAME_OR_FILE ...]

With no gait file it uses flexgait's default walking gait (docs/optimize.md); ``knee-bend``
is the provisional reference of rhythmic knee bends with both feet planted
(flexgait.gait.knee_bend_reference). ``--normative`` overlays normative joint-angle curves. ``--compare`` draws this gait and the
named ones (``gait.NAMED_GAITS`` or gait files) side by side against the normative curves
(plots.compare_gaits) into ``compare.png``.
"""

from __future__ import annotations

import os
import sys

from ... import _core, gait, plots
from ..oldargs import (ArgumentParser, InputError, add_reference_arguments, check_file, check_reference_arguments,
                   check_writable_dir, checked, reference_orbit, run)


def main(argv=None) -> int:
    ap = ArgumentParser(prog="python -m flexgait.reference_report")
    add_reference_arguments(ap)
    ap.add_argument("--figures", default="figures/reference", help="folder for the figures")
    ap.add_argument("--hat-samples", type=int, default=4096, help="knots of the HAT table per period")
    ap.add_argument("--no-euler", action="store_true", help="skip the forward-Euler runs (CVODE only)")
    ap.add_argument("--normative", help="normative joint-angle curves (CSV) to draw over the joint angles")
    ap.add_argument("--compare", nargs="+", metavar="GAIT", default=(),
                    help="gaits (names or files) to draw beside this one in compare.png")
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
    others = {}
    for name in args.compare:
        try:
            others[str(name)] = gait.gait_from_argument(model, name)
        except (OSError, ValueError) as err:
            raise InputError(f"--compare {name}: {err}") from None
    if len(others) + 1 > len(plots._GAIT_COLORS):
        raise InputError(f"--compare: at most {len(plots._GAIT_COLORS) - 1} gaits, got {len(others)}")
    orbit = reference_orbit(model, ref, args)
    if isinstance(orbit, int):
        return orbit
    cycle = gait.reference_cycle(model, ref, orbit, samples=args.hat_samples)
    checks = gait.check_reference(model, cycle, orbit, methods=("cvode",) if args.no_euler else ("cvode", "euler"))
    for line in checks.lines():
        print(line)
    for path in plots.save_reference_figures(model, cycle, args.figures, normative):
        print(f"figure: {path}")
    if others:
        cycles = {str(args.gait) if args.gait else "default": cycle}
        for name, other in others.items():
            o = gait.constraint_orbit(model, other)
            if not o.converged:
                print(f"--compare {name}: its constraint-model orbit did not converge ({o})", file=sys.stderr)
                return 1
            cycles[name] = gait.reference_cycle(model, other, o, samples=args.hat_samples)
        fig = plots.compare_gaits(model, cycles, args.normative)
        path = os.path.join(args.figures, "compare.png")
        fig.savefig(path, dpi=150)
        print(f"figure: {path}")
    return 0


