"""``flexgait floquet``: Floquet multipliers at gains.P (-> floquet.nc)."""

from __future__ import annotations


import numpy as np

from .. import experiments as ex
from ..output import Output

HELP = "Floquet multipliers at gains.P (-> floquet.nc)"
SECTIONS = ("body", "gait", "gains", "floquet", "output")


def _fmt(z) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}i" if abs(z.imag) > 1e-9 else f"{z.real:.4f}"


def run(args, config) -> int:
    out = Output(config, args, "floquet")
    ds = ex.floquet_at(config, {"P": config["gains"]["P"]})
    m = ds["multiplier_real"].values[0] + 1j * ds["multiplier_imag"].values[0]
    m = m[np.argsort(-np.abs(m))]
    mm = float(ds["max_multiplier"].values[0])
    print(f"P = {config['gains']['P']}, D = {config['gains']['D']:g}: {'stable' if mm < 1 else 'unstable'}, max |mu| "
          f"(unit one excluded) {mm:.4f}, {int(ds['n_unstable'].values[0])} unstable; largest: "
          + ", ".join(_fmt(z) for z in m[:5]))
    out.save(ds, "floquet", figures=False)
    return 0
