"""The shipped normative recipe with the adjoint stability gradient (docs/optimize.md, "Time"):
the nine stages of flexgait.optimize.NORMATIVE_STAGES with stability_gradient="adjoint" in every
stage and stages 8 and 9 allowed ITER iterations (default 150; the shipped recipe, found with
forward differences, stops them at 60). Prints the time, each stage's report and the verdict on
every target the shipped gait's test asks for, and writes the gait file if given one.

    PYTHONPATH=python python3 bench/optimize_adjoint.py [--iterations 150] [-o gait.json]

Measured (the idle 2-core machine): 414 s (stages 8 and 9: 112 and 91 s); all twelve realism
targets met (fore-aft 0.12 / 0.11 BW, slip 0.5 mm, double support 8.2 %), 0.720 at P = 1500,
1.402 at 700, growth 59.9, returns from the paper's start (0.182 -> 1.05e-3 in 20 cycles). With
stages 8-9 at 60 iterations (python -m flexgait.optimize CSV --stability-gradient adjoint) it
ends on a gait that misses two targets and the return.
"""

import argparse
import sys
import time

import numpy as np

import flexgait as fg
from flexgait import gait, optimize


def stages(iterations: int) -> tuple:
    return tuple(optimize.NORMATIVE_STAGES[:7]) + tuple(dict(s, max_iter=iterations)
                                                       for s in optimize.NORMATIVE_STAGES[7:])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--iterations", type=int, default=150, help="iteration limit of stages 8 and 9")
    ap.add_argument("-o", "--output", help="write the gait file here")
    args = ap.parse_args(argv)
    model = fg.make_model()
    t0 = time.perf_counter()
    r, phase, angles = optimize.normative_gait(model, gait.NORMATIVE_DATA, stages(args.iterations),
                                               stability_gradient="adjoint")
    print(f"{time.perf_counter() - t0:.1f} s in all")
    for line in r.log:
        print(line)
    code = optimize.report_and_save(model, r, gait.NORMATIVE_DATA, args.output)
    # the shipped gait's test also asks for 1/100 of the first cycle's distance within 20 cycles
    cycle = gait.reference_cycle(model, r.reference, r.orbit)
    run = gait.return_from_papers_start(model, cycle, optimize.STABLE_P, cycles=30)
    d = np.asarray(run.distances)
    print(f"from the paper's start, 30 cycles: {d[0]:.3g} -> {d[9]:.3g} (10) -> {d[19]:.3g} (20) -> {d[29]:.3g} (30); "
          f"1/100 of the first within 20 cycles: {'yes' if (d[:20] < d[0] / 100).any() else 'no'}")
    return code


if __name__ == "__main__":
    sys.exit(main())
