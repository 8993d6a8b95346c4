"""``flexgait root-locus``: figure 4: multipliers along start - p * direction (-> root_locus.nc)."""

from __future__ import annotations

from ... import results
from .. import experiments as ex
from ..output import Output

HELP = "figure 4: multipliers along start - p * direction (-> root_locus.nc)"
SECTIONS = ("body", "gait", "gains", "floquet", "root_locus", "output")


def run(args, config) -> int:
    out = Output(config, args, "root-locus")
    ds = ex.root_locus(config)
    for e in results.root_locus_from(ds).events:
        print(f"  P = {e.gains[0]:7.1f}: {e.describe()}")
    out.save(ds, "root_locus")
    return 0
