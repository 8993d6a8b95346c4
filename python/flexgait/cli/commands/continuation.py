"""``flexgait continuation``: the full model's periodic orbits followed along
continuation.start - p * continuation.direction from x_r, the branches leaving its flips and
branch points, every crossing's kind and criticality (-> continuation.nc, the bifurcation
diagram)."""

from __future__ import annotations

from ... import results
from .. import experiments as ex
from ..output import Output

HELP = "periodic orbits followed in the gains: branches, crossings, criticality (-> continuation.nc)"
SECTIONS = ("body", "gait", "gains.D", "floquet.phi0", "continuation", "output")


def run(args, config) -> int:
    out = Output(config, args, "continuation")
    ds = ex.continuation(config)
    for line in results.continuation_from(ds).lines():
        print("  " + line)
    out.save(ds, "continuation")
    return 0
