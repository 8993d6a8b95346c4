"""``flexgait check-reference``: the reference machinery on a gait (docs/gait.md): its
constraint-model orbit, the HAT table, eq. (2.8) (U_ff keeps the unactuated HAT rows at zero),
that x_r solves the full model, runs started on x_r and from the paper's start; the figures of
one cycle (against normative curves with compare.normative) and, with compare.gaits, the gaits
side by side (compare.png)."""

from __future__ import annotations

import os

from ... import gait, plots
from ...experiments.returns import check_reference
from .. import experiments as ex
from ..errors import InputError, check_file, check_writable_dir

HELP = "the reference machinery's checks on a gait: eq. (2.8), x_r in the full model, the paper's start; figures"
SECTIONS = ("body", "gait", "check_reference", "compare", "output.folder", "output.figures")


def _normative(path: str, both: bool):
    """The normative curves of compare.normative (None for ""), read now: a file that cannot be
    used stops the command before any work. ``both``: compare.png needs the SD columns too."""
    if not path:
        return None
    check_file(path, "compare.normative")
    try:
        curves = gait.read_normative_csv(path)
        if both:
            gait.read_normative_sd(path)
    except ValueError as err:
        raise InputError(f"compare.normative: {err}") from None
    return curves


def run(args, config) -> int:
    # Every input first: nothing is computed with one that cannot be used.
    c = config["compare"]
    figures = os.path.join(config["output"]["folder"], "figures")
    draw = config["output"]["figures"]
    if draw:
        check_writable_dir(figures, "output.folder")
    normative = _normative(c["normative"], bool(c["gaits"]))
    model = ex.model(config)
    others = {}
    for name in c["gaits"]:
        try:
            others[name] = gait.gait_from_argument(model, name)
        except (OSError, ValueError) as err:
            raise InputError(f"compare.gaits: {name!r}: {err}") from None
    ctx = ex.context(config)
    print(f"reference: {ctx.reference.name or config['gait']['name']} (T = {ctx.cycle.period:g} s)")
    checks = check_reference(ctx.model, ctx.cycle, ctx.orbit, gains=config["check_reference"]["P"],
                             methods=config["check_reference"]["methods"])
    for line in checks.lines():
        print(line)
    if not draw:
        return 0
    for path in plots.save_reference_figures(ctx.model, ctx.cycle, figures, normative):
        print(f"figure: {path}")
    if others:
        cycles = {config["gait"]["name"]: ctx.cycle}
        for name, other in others.items():
            orbit = gait.constraint_orbit(ctx.model, other)
            if not orbit.converged:
                raise InputError(f"compare.gaits: {name!r}: no periodic orbit of the constraint model: {orbit.message}")
            cycles[name] = gait.reference_cycle(ctx.model, other, orbit, samples=config["gait"]["hat_samples"])
        fig = plots.compare_gaits(ctx.model, cycles, c["normative"] or None)
        path = os.path.join(figures, "compare.png")
        fig.savefig(path, dpi=150)
        plots.style.pyplot().close(fig)
        print(f"figure: {path}")
    return 0
