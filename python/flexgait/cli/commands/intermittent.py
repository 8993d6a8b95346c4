"""``flexgait intermittent``: figures 8-11: SMC and LCC runs, the (phi_on, w) map and the gain map."""

from __future__ import annotations


import numpy as np

from ... import results
from .. import experiments as ex
from ..output import Output

HELP = "figures 8-11: SMC and LCC runs, the (phi_on, w) map and the gain map"
SECTIONS = ("body", "gait", "gains", "integrator", "intermittent", "window_map", "gain_map", "sweep", "output")


def add_arguments(p) -> None:
    p.add_argument("--experiment", choices=["traces", "window-map", "gain-map"], default="traces",
                   help="traces: figures 8-9 (default); window-map: figure 10; gain-map: figure 11")


def run(args, config) -> int:
    out = Output(config, args, "intermittent")
    ex.check_intermittent_sizes(config, ex.context(config))
    P = ex.intermittent_P(config)
    if args.experiment == "traces":
        ds = ex.traces(config)
        for i, n in enumerate(ds["controller"].values):
            ft = float(ds["fall_time"].values[i])
            print(f"  {str(n):9s} at P = {P[0]:g}: " + (f"falls at {ft / ds.attrs['period']:.2f} T" if np.isfinite(ft)
                                                       else f"walks {int(ds['cycles'].values[i])} cycles"))
        out.save(ds, "traces")
    elif args.experiment == "window-map":
        ds, store = ex.window_map(config, out.cells("window_map"), not out.quiet)
        ws = results.window_study_from(ds)
        for n in ws.map.ratio:
            print(f"  {n:9s}: min stabilizing w {100 * ws.min_w_fraction(n):.1f} % T; "
                  f"{int((ws.map.ratio[n] >= 1).sum())}/{ws.map.ratio[n].size} cells walk")
        out.save(ds, "window_map")
        store.remove()
    else:
        ds, store = ex.gain_map(config, out.cells("gain_map"), not out.quiet)
        gs = results.gain_study_from(ds)
        for n in gs.results:
            print(f"  {n:9s}: walks {int(gs.stabilized(n).sum())}/{len(gs.gains)} unstable cells")
        out.save(ds, "gain_map")
        store.remove()
    return 0
