"""Benchmark of flexgait.optimize (docs/optimize.md): problem size, IPOPT iterations and time.

    PYTHONPATH=python python3 bench/bench_optimize.py [--normative CSV] [--quick]

Two solves, each from the default gait as the warm start:
1. the default gait's own curves as the target (how far from consistent its series are at the
   optimiser's orders, and how fast a warm start converges);
2. the normative curves (the shipped "normative" gait's recipe, flexgait.optimize.NORMATIVE_RECIPE).
Each prints the NLP size, IPOPT's status, iterations and time, the HAT residual between
collocation times, the constraint-model orbit from the result's hat_start and, for 2, the
departure table and measure_walking. ``--quick`` runs only 1.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

import flexgait as fg
from flexgait import floquet, gait, measures, optimize

HERE = os.path.dirname(os.path.abspath(__file__))
NORMATIVE = os.path.join(HERE, "..", "..", "shared", "data", "normative-sagittal-gait.csv")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/bench_optimize.py")
    ap.add_argument("--normative", default=NORMATIVE if os.path.isfile(NORMATIVE) else
                    "/work/shared/data/normative-sagittal-gait.csv")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    model = fg.make_model()

    t0 = time.perf_counter()
    r = optimize.optimize(model, gait.default_gait(), order=16, hat_order=60)
    print(f"1. target = default gait, warm start = default gait ({time.perf_counter() - t0:.1f} s in all)")
    for line in r.lines():
        print("   " + line)
    if args.quick:
        return 0

    t0 = time.perf_counter()
    r, phase, angles = optimize.normative_gait(model, args.normative)
    print(f"2. target = normative curves, warm start = default gait ({time.perf_counter() - t0:.1f} s in all)")
    for line in r.lines():
        print("   " + line)
    for line in optimize.departure_lines(optimize.departure_table(r.reference, phase, angles)):
        print("   " + line)
    if r.orbit is not None and r.orbit.converged:
        for line in measures.measure_walking(model, r.reference, r.orbit, args.normative).lines():
            print("   " + line)
        cycle = gait.reference_cycle(model, r.reference, r.orbit)
        for P in (1500.0, 700.0):
            t1 = time.perf_counter()
            mult = floquet.floquet(model, cycle, P).multipliers
            # the unit multiplier of the x translation is not a stability property
            rest = np.delete(mult, np.argmin(np.abs(mult - 1.0)))
            m = rest[np.argmax(np.abs(rest))]
            print(f"   full model, P = {P:g}, D = 10: max |multiplier| (x translation excluded) {abs(m):.3f} "
                  f"({m:.3f}); {time.perf_counter() - t1:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
