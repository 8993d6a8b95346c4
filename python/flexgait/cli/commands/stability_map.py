"""``flexgait stability-map``: figure 3: max multiplier over (Pa, Pk, Ph), a resumable sweep (-> stability_map.nc)."""

from __future__ import annotations

import time

import numpy as np

from ... import results
from .. import experiments as ex
from ..output import Output

HELP = "figure 3: max multiplier over (Pa, Pk, Ph), a resumable sweep (-> stability_map.nc)"
SECTIONS = ("body", "gait", "gains", "floquet", "stability_map", "sweep", "output")


def run(args, config) -> int:
    out = Output(config, args, "stability-map")
    n = config["stability_map"]["points"]
    print(f"stability map {n}^3 over [{config['stability_map']['lower']:g}, {config['stability_map']['upper']:g}]^3 "
          f"N m/rad on {ex.executor(config, preload=False).kind}")
    t0 = time.time()
    ds, store = ex.stability_map(config, out.cells("stability_map"), not out.quiet)
    smap = results.stability_map_from(ds)
    pa, pk, ph, mm = smap.most_stable() if np.isfinite(smap.max_multiplier).all() else (np.nan,) * 4
    print(f"{100 * smap.stable.mean():.1f} % stable; most stable at (Pa, Pk, Ph) = ({pa:g}, {pk:g}, {ph:g}), max |mu| "
          f"{mm:.4f}; {time.time() - t0:.1f} s")
    # where the stable region lies: its share of each section, by the third gain
    for plane, by, gains, axes in (("(Pa, Pk)", "Ph", smap.Ph, (0, 1)), ("(Pa, Ph)", "Pk", smap.Pk, (0, 2))):
        share = smap.stable.mean(axis=axes)
        print(f"  stable share of {plane} at each {by}: "
              + ", ".join(f"{g:g}: {100 * s:.0f} %" for g, s in zip(gains, share)))
    out.save(ds, "stability_map")
    store.remove()
    return 0
