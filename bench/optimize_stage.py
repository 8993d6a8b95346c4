"""One more optimisation stage on a gait: stage 4 of optimize.NORMATIVE_STAGES (its settings,
bounds — 0.86 at 1500, 0.9 at 1700, >= 1.02 at 700 — and realism terms), started from GAIT (a
name or a gait file: its constraint-model orbit refitted), with settings changed, then the result
measured (optimize.walking_report: the realism targets, the multipliers at 1500 and 700). Stages
5 to 9 of the shipped recipe are this with their --set. The extra stage of docs/optimize.md ("All
twelve targets, and a basin too small"), from bench/optimize_realism.py's gait:

    PYTHONPATH=python python3 bench/optimize_stage.py /tmp/realism.json --set liftoff_weight=1000 \\
        --set liftoff_share=0.7 --set total_grf_max=1.3 --set foot_grf_max=1.2 \\
        --set foot_grf_weight=10000 --set grf_weight=1000 \\
        --set 'multiplier_bounds=[[1500,10,null,0.8],[1600,10,null,0.95],[700,10,1.02,null]]'

The growth stage of docs/optimize.md ("Transient growth and the basin"), from the same gait:

    PYTHONPATH=python python3 bench/optimize_stage.py /tmp/realism.json --set liftoff_weight=1000 \\
        --set liftoff_share=0.7 --set total_grf_max=1.3 --set foot_grf_max=1.2 \\
        --set foot_grf_weight=10000 --set grf_weight=1000 \\
        --set 'multiplier_bounds=[[1500,10,null,0.86],[700,10,1.02,null]]' \\
        --set 'growth_bounds=[[1500,10,10,60]]' -o /tmp/growth.json

--set KEY=VALUE takes a JSON value (null for None) of a setting of optimize.OPTIONS (a bad one is
refused before the solve, naming it); multiplier_bounds is a list of [P, D, low, high],
growth_bounds of [P, D, cycles, high].
"""
import argparse
import json
import time

import flexgait as fg
from flexgait import gait
from flexgait.design import optimize
from flexgait.protocol.paper import PAPER_PERIOD


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/optimize_stage.py")
    ap.add_argument("gait", help="the warm start: a shipped gait's name or a gait file")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change one of the stage's settings (optimize.OPTIONS; a JSON value)")
    ap.add_argument("--normative", default=gait.NORMATIVE_DATA)
    ap.add_argument("-o", "--output", help="write the result's gait file here")
    args = ap.parse_args(argv)
    stage = optimize.NORMATIVE_STAGES[3]  # stage 4: the band; the warm start is a gait, its orbit refitted
    changes = {}
    for item in args.set:
        key, sep, text = item.partition("=")
        if not sep:
            ap.error(f"--set wants KEY=VALUE, got {item!r}")
        try:
            changes[key] = json.loads(text)
        except json.JSONDecodeError as e:
            ap.error(f"--set {key}: not a JSON value ({e})")
    try:
        options = stage.options.replace(**changes)
    except (TypeError, ValueError) as e:
        ap.error(f"--set: {e}")
    model = fg.make_model()
    phase, angles = gait.read_normative_csv(args.normative)
    target = optimize.target_from_samples(phase, angles, PAPER_PERIOD, stage.target_order, "normative", args.normative)
    t0 = time.perf_counter()
    r = optimize.optimize(model, target, options, name="normative", source=f"bench/optimize_stage.py {args.gait}",
                          warm_start=gait.gait_from_argument(model, args.gait))
    print(f"one stage from {args.gait}: {time.perf_counter() - t0:.1f} s")
    for line in r.lines():
        print("   " + line)
    return optimize.report_and_save(model, r, args.normative, args.output, indent="   ")


if __name__ == "__main__":
    raise SystemExit(main())
