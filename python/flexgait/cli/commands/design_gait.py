"""``flexgait design-gait``: the ground-frame design (flexgait.design, docs/designed_gait.md) of
the inputs design.* (GaitDesign's fields), its constraint-model orbit, the walking measures of
the gait (flexgait.gait.measures; against compare.normative if given), optionally its
full-model Floquet multipliers, and the gait file (-o) with hat_start on the orbit."""

from __future__ import annotations

import numpy as np

from ...design import GaitDesign, design_reference
from .. import experiments as ex
from ...gait.files import read_normative_csv
from ..errors import InputError, check_file, check_writable_file

HELP = "design a walking gait in the ground frame (design.*) and write its gait file (-o)"
SECTIONS = ("body", "gains.D", "compare.normative", "design", "design_gait")

NAME = "flexgait walking (ground-frame design)"  # the name the shipped designed gait carries


def add_arguments(p) -> None:
    p.add_argument("-o", "--output", help="gait file to write (JSON, docs/gait.md); checked before any work")


def run(args, config) -> int:
    from ...floquet import floquet
    from ...gait import OrbitOptions, constraint_orbit, reference_cycle
    from ...gait.measures import measure_walking

    # Every input first: the output path, the normative file and the model before any design work.
    if args.output:
        check_writable_file(args.output, "-o")
    normative = config["compare"]["normative"] or None
    check_file(normative, "compare.normative")
    if normative:  # read now: a file that does not parse is refused before the design, not after
        try:
            read_normative_csv(normative)
        except (ValueError, TypeError, OSError) as err:
            raise InputError(f"compare.normative: {err}") from None
    model = ex.model(config)
    design = GaitDesign(**config["design"])  # study.resolve has checked the combination
    ref, hat, g = design_reference(model, design, name=NAME)
    print(f"design: largest ZMP error {1e3 * g.zmp_error:.4f} mm")
    opt = OrbitOptions()
    opt.transient_cycles = 0  # the design's HAT state is on the orbit already
    orbit = constraint_orbit(model, ref, hat_guess=hat, options=opt)
    print(f"constraint-model orbit: {orbit.message}")
    if not orbit.converged:
        raise RuntimeError("the design has no constraint-model orbit" + ("; no gait file written" if args.output else ""))
    for line in measure_walking(model, ref, orbit, normative).lines():
        print("  " + line)
    D = config["gains"]["D"]
    if config["design_gait"]["P"]:
        cycle = reference_cycle(model, ref, orbit)
        for P in config["design_gait"]["P"]:
            f = floquet(model, cycle, P, D)
            top = ", ".join(f"{z.real:.4g}{z.imag:+.3g}i" if abs(z.imag) > 1e-9 else f"{z.real:.4g}"
                            for z in f.multipliers[:4])
            print(f"  full model, P = {P:g}, D = {D:g}: max |multiplier| {f.max_multiplier:.4g} "
                  f"({'stable' if f.stable else 'unstable'}); largest: {top}")
    if args.output:
        ref.hat_start = np.asarray(orbit.x0)[[0, 1, 2, 9, 10, 11]]
        ref.save(args.output)
        print(f"wrote {args.output}")
    return 0
