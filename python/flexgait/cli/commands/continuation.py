"""``flexgait continuation``: the full model's periodic orbits followed along
continuation.start - p * continuation.direction from x_r, the branches leaving its flips and
branch points, every crossing's kind and criticality (-> continuation.nc, the bifurcation
diagram; after Ctrl-C what was found so far, marked interrupted)."""

from __future__ import annotations

from ... import results
from ...floquet.continuation import ContinuationInterrupted
from .. import experiments as ex
from ..output import Output

HELP = "periodic orbits followed in the gains: branches, crossings, criticality (-> continuation.nc)"
SECTIONS = ("body", "gait", "gains.D", "floquet.phi0", "continuation", "output")


def run(args, config) -> int:
    out = Output(config, args, "continuation")
    try:
        ds = ex.continuation(config)
    except ContinuationInterrupted as err:  # Ctrl-C: what was found is written, marked interrupted
        ds = ex.partial_continuation(err)
        if ds is not None:
            out.save(ds, "continuation", figures=False)
        raise KeyboardInterrupt(f"{err}; written to {out.folder}/continuation.nc (attribute interrupted = 1)"
                                if ds is not None else str(err)) from None
    for line in results.continuation_from(ds).lines():
        print("  " + line)
    out.save(ds, "continuation")
    return 0
