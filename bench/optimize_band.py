"""A gait's stability band on the diagonal P = (P, P, P), D = 10, by the gain-affine fast path
(floquet.root_locus; its crossings of the unit circle on a finer path), and the cost of one
stability evaluation of a candidate gait: orbit, x_r table, grid and fast path.

    PYTHONPATH=python python3 bench/optimize_band.py [GAIT]     # default: the shipped normative gait
"""
import argparse
import time

import numpy as np

import flexgait as fg
from flexgait import floquet, gait
from flexgait.protocol.paper import STABLE_P


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/optimize_band.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("gait", nargs="?", default="normative", help="a shipped gait's name or a gait file")
    args = ap.parse_args(argv)
    m = fg.make_model()
    ref = gait.gait_from_argument(m, args.gait)
    orb = gait.constraint_orbit(m, ref)
    cyc = gait.reference_cycle(m, ref, orb)
    # p is the step down the diagonal from STABLE_P: P = STABLE_P - p on every joint
    t0 = time.time()
    rl = floquet.root_locus(m, cyc, p=np.linspace(-1500.0, 1400.0, 59))
    print("root locus, 59 gain sets: %.1f s" % (time.time() - t0))
    mu = np.abs(np.asarray(rl.multipliers))
    mu = np.delete(mu, rl.unit_column, axis=1).max(axis=1)
    P = STABLE_P - np.asarray(rl.p)
    print(" ".join(f"{a:.0f}:{b:.2f}" for a, b in zip(P, mu)))
    t0 = time.perf_counter()
    orb = gait.constraint_orbit(m, ref)
    t1 = time.perf_counter()
    cyc = gait.reference_cycle(m, ref, orb)
    t2 = time.perf_counter()
    one = floquet.root_locus(m, cyc, p=np.array([0.0]))
    t3 = time.perf_counter()
    print(f"one evaluation at P = {STABLE_P:g}: orbit {t1 - t0:.2f} s, reference_cycle {t2 - t1:.2f} s, grid + fast "
          f"path {t3 - t2:.2f} s; max |multiplier| (x excluded) "
          f"{np.delete(np.abs(np.asarray(one.multipliers)), one.unit_column, axis=1).max():.3f}")
    for e in floquet.root_locus(m, cyc, p=np.linspace(-1500.0, 1450.0, 591)).events:
        print(f"P = {e['gains'][0]:.0f}: {e['kind']} ({e['detail']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
