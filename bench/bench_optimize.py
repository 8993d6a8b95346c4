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
import sys
import time

import numpy as np

import flexgait as fg
from flexgait import floquet, gait, measures, optimize

NORMATIVE = gait.NORMATIVE_DATA  # shipped with the package


def extra_measures(model, reference, orbit, samples: int = 2000) -> list[str]:
    """The issue's targets that measure_walking does not give: the stance knee from mid-stance to
    heel-off (Perry's 12-31 % of the cycle), the HAT CoM's vertical excursion, the left foot's
    fore-aft GRF (braking and propulsion peaks, sign changes while the other foot is off)."""
    T = reference.period
    t = np.linspace(0.0, T, samples, endpoint=False)
    cycle = gait.reference_cycle(model, reference, orbit)
    q, qd, _ = cycle.evaluate(t)
    F = fg.contact_forces(model, q, qd) / model.body_weight  # (N, 4, 2)
    u = t / T
    knee = np.degrees(q[(u >= 0.12) & (u <= 0.31), 4])
    fx = F[:, 0, 0] + F[:, 1, 0]
    left_on = F[:, :2, 1].sum(axis=1) > 1e-3
    right_on = F[:, 2:, 1].sum(axis=1) > 1e-3
    single = left_on & ~right_on
    s = np.sign(fx[single])
    crossings = int(np.count_nonzero(np.diff(s[s != 0]) != 0))
    return [f"stance knee (phase 0.12-0.31): {knee.min():.1f} to {knee.max():.1f} deg (target <= 20)",
            f"HAT CoM vertical excursion {100 * np.ptp(q[:, 2]):.2f} cm peak to peak (target 2.5-5)",
            f"fore-aft GRF of the left foot: braking peak {-fx.min():.3f} BW, propulsion peak {fx.max():.3f} BW "
            f"(targets 0.1-0.25); {crossings} sign change(s) in single support (target 1)"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/bench_optimize.py")
    ap.add_argument("--normative", default=NORMATIVE)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--measure", metavar="GAIT", help="only measure a gait (file or name), no optimisation")
    args = ap.parse_args(argv)
    model = fg.make_model()
    if args.measure:
        ref = gait.gait_from_argument(model, args.measure)
        orbit = gait.constraint_orbit(model, ref)
        print(orbit.message)
        report(model, ref, orbit, args.normative)
        return 0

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
        report(model, r.reference, r.orbit, args.normative)
    return 0


def report(model, ref, orbit, normative) -> None:
    """measure_walking, the extra measures, eq. (2.8) on x_r and the full model's multipliers."""
    for line in measures.measure_walking(model, ref, orbit, normative).lines():
        print("   " + line)
    for line in extra_measures(model, ref, orbit):
        print("   " + line)
    cycle = gait.reference_cycle(model, ref, orbit)
    t = np.linspace(0.0, ref.period, 2000, endpoint=False)
    print(f"   eq. (2.8) on x_r: max |U_ff HAT rows| / BW = "
          f"{np.abs(cycle.feedforward(model, t)[:, :3]).max() / model.body_weight:.2e}")
    for P in (1500.0, 700.0):
        t1 = time.perf_counter()
        mult = floquet.floquet(model, cycle, P).multipliers
        # the unit multiplier of the x translation is not a stability property
        rest = np.delete(mult, np.argmin(np.abs(mult - 1.0)))
        m = rest[np.argmax(np.abs(rest))]
        print(f"   full model, P = {P:g}, D = 10: max |multiplier| (x translation excluded) {abs(m):.3f} "
              f"({m:.3f}); {time.perf_counter() - t1:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
