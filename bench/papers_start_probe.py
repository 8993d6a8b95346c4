"""How a gait answers the paper's start, linearly and not: at P = 1500, D = 10 (or --P), for
GAIT (a shipped name or a gait file) print

- the largest multiplier modulus and the transient growth ||S^n||_2, n = 1..CYCLES
  (floquet.transient_growth: S the Floquet monodromy without the x translation's row and
  column; states in SI units): what the optimiser's growth_bounds bound;
- the run from theta + tilt per cycle, max |x - x_r| (x excluded) divided by the tilt, for tilts
  from 1e-7 rad (the linear response: the rows agree while the run is linear) up to the
  paper's 1e-3 rad: where the rows part is where the linear regime ends.

    PYTHONPATH=python python3 bench/papers_start_probe.py GAIT [GAIT ...] [--cycles 10] [--P 1500]

docs/optimize.md, "Transient growth and the basin", quotes its output.
"""
import argparse

import flexgait as fg
from flexgait import experiments, protocol
from flexgait import floquet, gait
from flexgait.design import optimize
from flexgait.protocol.paper import PAPER_D, STABLE_P

TILTS = (1e-7, 1e-5, 1e-4, 3e-4, protocol.PAPERS_START_TILT)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/papers_start_probe.py")
    ap.add_argument("gaits", nargs="+", help="shipped gait names or gait files")
    ap.add_argument("--cycles", type=int, default=optimize.GROWTH_CYCLES)
    ap.add_argument("--P", type=float, default=STABLE_P, help="P on every joint (N m/rad); D = 10")
    args = ap.parse_args(argv)
    model = fg.make_model()
    for name in args.gaits:
        ref = gait.gait_from_argument(model, name)
        cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
        fl = floquet.floquet(model, cycle, args.P)
        growth = floquet.transient_growth(fl, args.cycles)
        print(f"{name}: P = {args.P:g}, D = {PAPER_D:g}: max |multiplier| {fl.max_multiplier:.3f}; "
              f"||S^n||_2, n = 1..{args.cycles}: " + " ".join(f"{g:.3g}" for g in growth))
        for tilt in TILTS:
            back = experiments.return_from_papers_start(model, cycle, args.P, PAPER_D, args.cycles, tilt=tilt,
                                                        linear=False, rtol=1e-10, atol=1e-12)
            tail = f" (falls at t = {back.result.t_final:.2f} s)" if back.fell else ""
            print(f"   tilt {tilt:.0e} rad: max |x - x_r| / tilt per cycle "
                  + " ".join(f"{d / tilt:.3g}" for d in back.distances) + tail)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
