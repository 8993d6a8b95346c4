"""``flexgait simulate``: one run from x_r(0) + perturbation under a controller (-> simulation.nc)."""

from __future__ import annotations

from .. import experiments as ex
from ..output import Output

HELP = "one run from x_r(0) + perturbation under a controller (-> simulation.nc)"
SECTIONS = ("body", "gait", "gains", "integrator", "simulate", "intermittent", "output")


def run(args, config) -> int:
    out = Output(config, args, "simulate")
    ds = ex.simulation(config)
    T = ds.attrs["period"]
    what = (f"falls at t = {ds.attrs['t_final']:.3f} s ({ds.attrs['t_final'] / T:.2f} T)" if ds.attrs["status"] == "fall"
            else f"walks {ds.attrs['cycles']} cycle{'s' if ds.attrs['cycles'] != 1 else ''}, dist(x, x_r) over the last "
                 f"{ds.attrs['dist']:.2e}")
    print(f"{ds.attrs['law']} at P = {config['gains']['P']}, D = {config['gains']['D']:g}: {what}; "
          f"{ds.attrs['n_steps']} steps in {ds.attrs['sim_wall_time_s']:.2f} s")
    out.save(ds, "simulation")
    return 0
