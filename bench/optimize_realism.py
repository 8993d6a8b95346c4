"""A recipe that meets all twelve realism targets of issue 15 and the linear criterion at
P = 1500 (every multiplier within 0.9) — and why it is not the shipped gait: from the paper's
start (theta + 0.001 rad) at P = 1500 its full model does not return to x_r (docs/optimize.md,
"All twelve targets, and a basin too small").

    PYTHONPATH=python python3 bench/optimize_realism.py [-o GAIT.json] [--cycles 30] [--liftoff-share 0.7]

Five stages from the designed gait (optimize.normative_gait): the shipped recipe's first stage,
then its realism terms with the lift-off term, caps on the total (1.3 BW) and per-foot (1.2 BW)
vertical GRF and the vertical template at weight 1000; stability (<= 0.86 at 1500, >= 1.02 at
700); the lift-off limit at 0.7/c with the per-foot cap at weight 10000, from the stage
before's orbit; the bound at 1500 tightened to 0.82. About 5 minutes on the 2-core machine.
"""
import argparse
import time

import flexgait as fg
from flexgait import experiments
from flexgait import gait
from flexgait.design import optimize
from flexgait.protocol.paper import PAPER_D, STABLE_P, UNSTABLE_P

# stability_gradient: the shipped recipe's
_TERMS = dict(optimize.REALISM_TERMS, liftoff_weight=1000.0, total_grf_max=1.3, foot_grf_max=1.2,
              foot_grf_weight=3000.0, grf_weight=1000.0, stability_gradient=optimize.RECIPE_GRADIENT)
_INSTABILITY = (UNSTABLE_P, PAPER_D, 1.02, None)
_BASE = optimize.NORMATIVE_RECIPE


def realism_stages(liftoff_share: float = 0.7) -> tuple:
    """The five stages; ``liftoff_share``: the lift-off limit of stages 4 and 5 (/ c)."""
    slow_lift = dict(_TERMS, liftoff_share=liftoff_share, foot_grf_weight=10000.0)
    return (
        _BASE,
        _BASE.replace(max_iter=60, **_TERMS),
        _BASE.replace(max_iter=80, stability_weight=1000.0, **_TERMS,
                      multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86), _INSTABILITY)),
        _BASE.replace(max_iter=60, stability_weight=1000.0, from_orbit=True, **slow_lift,
                      multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86), _INSTABILITY)),
        _BASE.replace(max_iter=60, stability_weight=1000.0, from_orbit=True, **slow_lift,
                      multiplier_bounds=((STABLE_P, PAPER_D, None, 0.82), _INSTABILITY)),
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/optimize_realism.py")
    ap.add_argument("-o", "--output", help="write the gait file here")
    ap.add_argument("--cycles", type=int, default=30, help="cycles from the paper's start")
    ap.add_argument("--liftoff-share", type=float, default=0.7, help="the lift-off limit of stages 4 and 5 (/ c)")
    args = ap.parse_args(argv)
    model = fg.make_model()
    t0 = time.perf_counter()
    stages = realism_stages(args.liftoff_share)
    r, _, _ = optimize.normative_gait(model, gait.NORMATIVE_DATA, stages)
    print(f"{len(stages)} stages: {time.perf_counter() - t0:.1f} s")
    for line in r.log:
        print("   " + line)
    if optimize.report_and_save(model, r, gait.NORMATIVE_DATA, args.output, indent="   "):
        return 1
    for name, ref in (("this recipe's gait", r.reference), ("the shipped normative gait", gait.load_gait(gait.NORMATIVE_GAIT))):
        cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
        d = experiments.return_from_papers_start(model, cycle, STABLE_P, PAPER_D, args.cycles,
                                                 linear=False, rtol=1e-10, atol=1e-12).distances
        print(f"   {name}, P = {STABLE_P:g} from the paper's start: max |x - x_r| per cycle (x excluded) "
              + " ".join(f"{v:.2g}" for v in d))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
