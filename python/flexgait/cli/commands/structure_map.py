"""``flexgait structure-map``: where the paper's structure comes from — for every gait of
structure.gaits and every value of one or two contact or foot parameters, x_r's first loss of
stability on the diagonal (P, kind), its dominant multiplier at 700, whether PD falls just below
the loss and at 700, the realism targets met, and whether all of it is the paper's structure
(experiments.structure; a resumable sweep -> structure.nc, the map figure)."""

from __future__ import annotations

import time

from ... import results
from .. import experiments as ex
from ..output import Output

HELP = "first loss of stability against contact/foot parameters and gaits: the paper's structure? (-> structure.nc)"
SECTIONS = ("body", "gains.D", "structure", "sweep", "output")


def run(args, config) -> int:
    out = Output(config, args, "structure-map")
    t0 = time.time()
    ds, store = ex.structure_map(config, out.cells("structure"), not out.quiet)
    for line in results.structure_from(ds).lines():
        print("  " + line)
    print(f"  {time.time() - t0:.1f} s")
    out.save(ds, "structure")
    store.remove()
    return 0
