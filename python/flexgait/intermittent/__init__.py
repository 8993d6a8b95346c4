"""Intermittent control (paper §5): a PD feedback that acts for w seconds from phase phi_on and
again from phi_on + 1/2 (once per step, eq. 5.5), on top of U_ff + continuous PD (eq. 2.6-2.7).
The controllers and the one name -> law factory (``controllers``: SMC, LCC, make_law), the
linearised controlled cycle (``linear``), and runs and figure 10's window map (``runs``).

Both controllers are ordinary torque laws (flexgait.simulate, flexgait.floquet.monodromy, rhs,
rhs_jacobian).
"""

from __future__ import annotations

from .controllers import CONTROLLERS, LAWS, LCC, SMC, IntermittentLaw, make_law
from .linear import linear_monodromy, linear_window_map
from .runs import IntermittentRun, WindowMap, run, window_map, window_run

__all__ = ["CONTROLLERS", "LAWS", "SMC", "LCC", "IntermittentLaw", "make_law", "linear_monodromy",
           "linear_window_map", "IntermittentRun", "run", "WindowMap", "window_map", "window_run"]
