"""``flexgait simulate``: one run from x_r(0) + perturbation under a controller (-> simulation.nc).
Ctrl-C keeps the run so far: simulation.nc marked status "interrupted", partial = 1 (exit 130)."""

from __future__ import annotations

import sys

from ... import results
from ...core import SimulationInterrupted
from .. import experiments as ex
from ..output import Output

HELP = "one run from x_r(0) + perturbation under a controller (-> simulation.nc)"
SECTIONS = ("body", "gait", "gains", "integrator", "simulate", "intermittent", "output")


def load_writer() -> None:
    """Imports what writing a result needs (xarray, h5netcdf: seconds of lazy imports) before the
    run rather than after it, so that a Ctrl-C's partial result is written within a fraction of a
    second; a finished run pays the same, at its start instead of its end."""
    import h5netcdf  # noqa: F401
    import numpy as np
    import xarray as xr

    xr.Dataset({"x": (("time", "state"), np.zeros((1, 1)))}, coords={"time": ("time", np.zeros(1), {"units": "s"})})


def save_partial(out: Output, config, stop: SimulationInterrupted) -> str:
    """The interrupted run's samples so far as simulation.nc, marked partial (no figures: a
    figure of a cut run would read as a finished one): experiments.simulation's dataset of it,
    or the bare samples if the stop came before it could build one."""
    ds = getattr(stop, "dataset", None)
    if ds is None:
        ds = results.simulation_dataset(stop.result, config["gains"]["P"], config["gains"]["D"],
                                        config["simulate"]["controller"])
        ds.attrs.update(partial=1, cycles=int(config["simulate"]["cycles"]))
    return out.save(ds, "simulation", figures=False)


def run(args, config) -> int:
    out = Output(config, args, "simulate")
    load_writer()
    try:
        ds = ex.simulation(config)
    except SimulationInterrupted as stop:
        path = save_partial(out, config, stop)
        print(f"flexgait simulate: interrupted at t = {stop.result.t_final:.3f} s; the partial run "
              f"({len(stop.result.t)} samples) is in {path}", file=sys.stderr)
        return 130
    T = ds.attrs["period"]
    what = (f"falls at t = {ds.attrs['t_final']:.3f} s ({ds.attrs['t_final'] / T:.2f} T)" if ds.attrs["status"] == "fall"
            else f"walks {ds.attrs['cycles']} cycle{'s' if ds.attrs['cycles'] != 1 else ''}, dist(x, x_r) over the last "
                 f"{ds.attrs['dist']:.2e}")
    print(f"{ds.attrs['law']} at P = {config['gains']['P']}, D = {config['gains']['D']:g}: {what}; "
          f"{ds.attrs['n_steps']} steps in {ds.attrs['sim_wall_time_s']:.2f} s")
    out.save(ds, "simulation")
    return 0
