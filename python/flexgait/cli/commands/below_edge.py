"""``flexgait below-edge``: the full model from the paper's start at gains where x_r is unstable,
just below the stability edge (docs/floquet.md, "Below the edge"): for each P of below_edge.P
whether the run falls or settles onto another cycle, when, and how that cycle sits (its
distance from x_r, its symmetry, its HAT tilt at heel contact)."""

from __future__ import annotations

from ...experiments.below_edge import below_edge_run
from .. import experiments as ex

HELP = "runs from the paper's start below the stability edge: fall, or settle onto which cycle"
SECTIONS = ("body", "gait", "gains.D", "simulate.perturbation", "below_edge")


def run(args, config) -> int:
    ctx = ex.context(config)
    D, tilt, cycles = config["gains"]["D"], config["simulate"]["perturbation"], config["below_edge"]["cycles"]
    print(f"from x_r(0) + {tilt:g} rad on theta, D = {D:g}, {cycles} cycles (CVODE), T = {ctx.cycle.period:g} s; "
          "distances: |x - x_r| at t = kT, x excluded")
    for P in config["below_edge"]["P"]:
        print("  " + below_edge_run(ctx.model, ctx.cycle, P, D, cycles, tilt).line(), flush=True)
    return 0
