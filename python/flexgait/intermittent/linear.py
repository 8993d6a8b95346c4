"""The intermittently controlled cycle linearised about x_r (beyond the paper): its monodromy,
the product of the on- and off-window transition matrices, predicts a run's verdict in
milliseconds; figure 10's whole (phi_on, w) map of it in one call."""

from __future__ import annotations

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, IntermittentLaw, TrackingLaw
from ..core import checks
from ..core.checks import choice, count
from ..floquet.analysis import FloquetAnalysis, monodromy
from ..protocol.paper import PAPER_SETTINGS, WINDOW_GRID
from .controllers import check_cycle, check_window

__all__ = ["linear_monodromy", "linear_window_map", "window_axes"]


def linear_monodromy(model, cycle, law: IntermittentLaw, method: str = "fast", grid=None, **monodromy_options):
    """Floquet analysis of the intermittently controlled cycle linearised about x_r: the product
    of the on- and off-window transition matrices. ``method="fast"``: the gain-affine grid
    (``grid``, or one built along the law's phase) split at the switching times; ``"variational"``:
    CVODES sensitivities through the switched law. Returns a flexgait.floquet.FloquetAnalysis."""
    check_cycle(cycle)
    if not isinstance(law, IntermittentLaw):
        raise TypeError(f"law must be an IntermittentLaw (SMC or LCC), got {type(law).__name__}")
    choice(method, "method", ("fast", "variational"))
    if method == "fast":
        grid = grid if grid is not None else _core.variational_grid(model, cycle, law.base.phi0, VARIATIONAL_GRID_STEPS)
        return FloquetAnalysis(_core.monodromy_intermittent(grid, law), law.base.P, law.base.D, law.base.phi0)
    x0 = cycle.state(0.0, law.base.phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, "variational", **monodromy_options)
    return FloquetAnalysis(Phi, law.base.P, law.base.D, law.base.phi0, info)


def window_axes(cycle, phi_on, w):
    """Figure 10's (phi_on, w) grid: the given axes, or WINDOW_GRID's (phi_on over the whole
    cycle, w from 0.01 T to 0.15 T)."""
    T = cycle.period
    phi_on = (np.linspace(0.0, 1.0, WINDOW_GRID["phi_points"], endpoint=False) if phi_on is None
              else checks.grid(phi_on, "phi_on"))
    w = (np.linspace(WINDOW_GRID["w_from"] * T, WINDOW_GRID["w_to"] * T, WINDOW_GRID["w_points"]) if w is None
         else checks.grid(w, "w"))
    return phi_on, w


def linear_window_map(model, cycle, P, D=PAPER_D, phi_on=None, w=None, controller: str = "SMC",
                      P_plus=PAPER_SETTINGS["P_plus"], D_plus=PAPER_SETTINGS["D_plus"], basis: str = "onset",
                      phi0: float = 0.0, grid=None, sub_windows: int = 8, steps: int = VARIATIONAL_GRID_STEPS,
                      workers: int = 2) -> np.ndarray:
    """Figure 10's linear prediction: the max multiplier of ``linear_monodromy`` for every
    (phi_on[i], w[j]) of ``controller`` ("SMC" or "LCC", as built by SMC() / LCC() with these
    arguments), shape (len(phi_on), len(w)); axes as window_map's. One call shares what the
    cells have in common (the SMC projectors by phase, the off-window and LCC-window step
    products): the same values as the cell-by-cell route to round-off, in a fraction of its
    time. ``grid``: a variational grid along ``phi0`` (built if None); ``workers`` threads."""
    check_cycle(cycle)
    phi_on, w = window_axes(cycle, phi_on, w)
    choice(controller, "controller", ("SMC", "LCC"))
    workers = count(workers, "workers")
    P, D, P_plus, D_plus, _, _ = check_window(P, D, P_plus, D_plus, 0.0, 1.0)
    for i, p in enumerate(phi_on):
        checks.phase(float(p), f"phi_on[{i}]")
    base = TrackingLaw(model, cycle, P, D, phi0)
    grid = grid if grid is not None else _core.variational_grid(model, cycle, phi0, VARIATIONAL_GRID_STEPS)
    target = "stable_manifold" if controller == "SMC" else "limit_cycle"
    values, interrupted = _core.intermittent_window_map(model, grid, base, target, P_plus, D_plus, phi_on, w, basis,
                                                        sub_windows, steps, int(workers))
    if interrupted:
        err = KeyboardInterrupt(f"linear window map interrupted: {int(np.isfinite(values).sum())} of {values.size} cells "
                                "computed; the partial map (NaN where not computed) is this exception's .partial")
        err.partial = values
        raise err
    return values
