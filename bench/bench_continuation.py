"""Wall time of the continuation of the full model's periodic orbits (not a test):

    PYTHONPATH=python python3 bench/bench_continuation.py [--points 100] [--repeat 3] [--diagram]

1. a branch of --points points from x_r along the diagonal on the default gait (P = 1500 down in
   steps of 10 N m/rad, no switching): target <= 60 s for 100 points on 2 cores; medians of
   --repeat, with the counts of stroboscopic runs and monodromies per point, beside the root
   locus (the gain-affine fast path) over the same gains measured in the same run: the price of
   following orbits off x_r (the locus only knows x_r);
2. with --diagram, once: the whole diagram `flexgait continuation` draws by default (P = 1500 to
   100, switching at every flip and branch point), its branches and events.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import flexgait as fg
from flexgait import gait
from flexgait.floquet.continuation import continuation
from flexgait.floquet.locus import root_locus

TARGET_BRANCH_S = 60.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench_continuation.py")
    ap.add_argument("--points", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--diagram", action="store_true")
    a = ap.parse_args(argv)
    model = fg.make_model()
    cycle = gait.reference_cycle(model, gait.default_gait())
    p_to = 10.0 * (a.points - 1)
    times, locus_times, c = [], [], None
    for _ in range(a.repeat):
        t = time.perf_counter()
        c = continuation(model, cycle, p_to=p_to, step=10.0, max_step=10.0, max_points=a.points, switch=False)
        times.append(time.perf_counter() - t)
        t = time.perf_counter()
        root_locus(model, cycle, p=c.branches[0].p)
        locus_times.append(time.perf_counter() - t)
    b = c.branches[0]
    med, loc = statistics.median(times), statistics.median(locus_times)
    print(f"branch from x_r, P = 1500 to {1500 - p_to:g} in steps of 10: {len(b.p)} points, median {med:.1f} s of "
          f"{a.repeat} (target <= {TARGET_BRANCH_S:g} s for 100: {'met' if med * 100 / len(b.p) <= TARGET_BRANCH_S else 'MISSED'}); "
          f"{med / len(b.p):.2f} s a point; {len(b.events)} events")
    print(f"  root locus over the same gains (fast path, 2000-step grid): median {loc:.2f} s; ratio {med / loc:.0f}x")
    if a.diagram:
        t = time.perf_counter()
        d = continuation(model, cycle)
        print(f"the default diagram (P = 1500 to 100, switching): {time.perf_counter() - t:.0f} s")
        for line in d.lines():
            print("  " + line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
