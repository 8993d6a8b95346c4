"""``flexgait floquet``: Floquet multipliers at gains.P (-> floquet.nc), and whether x_r is
left-right symmetric (what decides the kind of a +1 crossing on a root locus)."""

from __future__ import annotations


import numpy as np

from ...floquet.symmetry import asymmetry, symmetry_shift
from .. import experiments as ex
from ..output import Output

HELP = "Floquet multipliers at gains.P (-> floquet.nc) and x_r's left-right symmetry"
SECTIONS = ("body", "gait", "gains", "floquet", "output")


def _fmt(z) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}i" if abs(z.imag) > 1e-9 else f"{z.real:.4f}"


def symmetry_line(cycle) -> str:
    """x_r's left-right symmetry, or how far it is from one: without it the +1 crossings of a
    root locus are transcritical rather than pitchfork (docs/floquet.md)."""
    shift = symmetry_shift(cycle)
    if shift is not None:
        return f"left-right symmetry: x_r(t + {shift / cycle.period:g} T) = S x_r(t)"
    a = asymmetry(cycle)  # per state: theta, x, y, the six joints, then their rates
    return ("left-right symmetry: none; max |x_r(t + T/2) - S x_r(t)| ankle {:.2f}, knee {:.2f}, hip {:.2f}, HAT tilt "
            "{:.2f} deg; joint rates up to {:.2f} rad/s").format(
                *np.degrees([max(a[i], a[i + 3]) for i in (3, 4, 5)]), np.degrees(a[0]), a[12:18].max())


def run(args, config) -> int:
    out = Output(config, args, "floquet")
    ds = ex.floquet_at(config, {"P": config["gains"]["P"]})
    m = ds["multiplier_real"].values[0] + 1j * ds["multiplier_imag"].values[0]
    m = m[np.argsort(-np.abs(m))]
    mm = float(ds["max_multiplier"].values[0])
    print(f"P = {config['gains']['P']}, D = {config['gains']['D']:g}: {'stable' if mm < 1 else 'unstable'}, max |mu| "
          f"(unit one excluded) {mm:.4f}, {int(ds['n_unstable'].values[0])} unstable; largest: "
          + ", ".join(_fmt(z) for z in m[:5]))
    print(symmetry_line(ex.context(config).cycle))
    out.save(ds, "floquet", figures=False)
    return 0
