"""The shipped normative recipe (flexgait.design.optimize.NORMATIVE_STAGES, docs/optimize.md) or a variant
of it: the stability gradient in every stage and the iteration limit of stages 8 and 9. Prints
the time, each stage's report and the verdict on every check the shipped gait's test makes, and
writes the gait file if given one.

    PYTHONPATH=python python3 bench/optimize_recipe.py [--gradient adjoint|differences] [--iterations N]
        [--measure-stages] [-o gait.json]

Defaults: the recipe's own (the adjoint, 150 iterations): its output is gaits/normative.json
(431 s on the idle 2-core machine). ``--gradient differences --iterations 60`` is the recipe the
gait shipped before was found with (1531-1552 s; docs/optimize.md, "Time"); ``--iterations 60``
alone ends on a gait that misses two targets and the return (498 s).
"""

import argparse
import sys
import time

import numpy as np

import flexgait as fg
from flexgait import experiments
from flexgait import floquet, gait
from flexgait.design import optimize
from flexgait.gait import measures
from flexgait.protocol.paper import STABLE_P, UNSTABLE_P


def measure_stage(model, stage) -> str:
    if stage.orbit is None or not stage.orbit.converged:
        return "no converged orbit"
    m = measures.measure_walking(model, stage.reference, stage.orbit, gait.NORMATIVE_DATA)
    missed = [f"{target}: {value}" for target, value, met in measures.realism_checks(m) if not met]
    cycle = gait.reference_cycle(model, stage.reference, stage.orbit)
    mu = [floquet.floquet(model, cycle, P).max_multiplier for P in (STABLE_P, 1700.0, UNSTABLE_P)]
    return (f"{len(measures.REALISM_TARGETS) - len(missed)} of {len(measures.REALISM_TARGETS)} targets"
            + (f" (missed {'; '.join(missed)})" if missed else "")
            + f"; max |multiplier| at P = 1500, 1700, 700: {mu[0]:.3f}, {mu[1]:.3f}, {mu[2]:.3f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/optimize_recipe.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--gradient", choices=optimize.STABILITY_GRADIENTS, default=optimize.RECIPE_GRADIENT,
                    help="the stability terms' gradient (default: the recipe's, %(default)s)")
    ap.add_argument("--iterations", type=int, default=optimize.LAST_ITERATIONS,
                    help="iteration limit of stages 8 and 9 (default: the recipe's, %(default)s)")
    ap.add_argument("-o", "--output", help="write the gait file here")
    ap.add_argument("--measure-stages", action="store_true",
                    help="also measure each stage's gait: the realism targets it misses and the full model's "
                         "largest multiplier at P = 1500, 1700 and 700 on its own x_r")
    args = ap.parse_args(argv)
    if args.iterations < 1:
        ap.error(f"--iterations must be >= 1, got {args.iterations}")
    model = fg.make_model()
    t0 = time.perf_counter()
    r, phase, angles = optimize.normative_gait(model, gait.NORMATIVE_DATA,
                                               optimize.normative_stages(args.gradient, args.iterations))
    print(f"{time.perf_counter() - t0:.1f} s in all")
    for line in r.log:
        print(line)
    if args.measure_stages:
        for k, stage in enumerate(r.earlier_stages + [r], 1):
            print(f"stage {k}: " + measure_stage(model, stage))
    code = optimize.report_and_save(model, r, gait.NORMATIVE_DATA, args.output)
    # the shipped gait's test also asks for 1/100 of the first cycle's distance within 20 cycles
    cycle = gait.reference_cycle(model, r.reference, r.orbit)
    run = experiments.return_from_papers_start(model, cycle, STABLE_P, cycles=30)
    d = np.asarray(run.distances)
    print(f"from the paper's start, 30 cycles: {d[0]:.3g} -> {d[9]:.3g} (10) -> {d[19]:.3g} (20) -> {d[29]:.3g} (30); "
          f"1/100 of the first within 20 cycles: {'yes' if (d[:20] < d[0] / 100).any() else 'no'}")
    return code


if __name__ == "__main__":
    sys.exit(main())
