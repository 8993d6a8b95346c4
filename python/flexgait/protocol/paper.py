"""What the paper fixes, written once: its gains, its period and D, its start, the settings of its
intermittent controllers and the grids of its figures (Fu et al. 2014, §2-5; docs/claims.md)."""

from __future__ import annotations

import numpy as np

from .._core import PAPER_D, PAPER_PERIOD, ReferenceCycle
from ..core.checks import instance, number

__all__ = ["PAPER_D", "PAPER_PERIOD", "STABLE_P", "UNSTABLE_P", "PAPER_LOSS_P", "PAPERS_START_TILT", "papers_start",
           "PAPER_SETTINGS", "WINDOW_GRID", "GAIN_BOX", "STABILITY_MAP_POINTS", "DIAGONAL_START", "DIAGONAL"]

# The paper's stiff, stable diagonal gain and the one at which its model falls (§4, figures 2 and 6;
# claim 1), N m/rad on every joint with D = PAPER_D. 1500 is also §5's high-gain continuous PD.
STABLE_P = 1500.0
UNSTABLE_P = 700.0
# Where the paper's x_r loses stability on the diagonal: a complex pair leaves the unit circle
# near P = 890 (figure 4, §4.1).
PAPER_LOSS_P = 890.0
# Figure 3's box, [0, 1500]^3 N m/rad, on the paper's 16 points per axis (100 N m/rad apart).
GAIN_BOX = (0.0, STABLE_P)
STABILITY_MAP_POINTS = 16
# Figure 4's line: gains = DIAGONAL_START - p * DIAGONAL.
DIAGONAL_START = (STABLE_P, STABLE_P, STABLE_P)
DIAGONAL = (1.0, 1.0, 1.0)

# The paper's §4 initial condition: x_r(0) with the HAT pitched this much more (theta, state 0).
PAPERS_START_TILT = 0.001  # rad

# The paper's settings of figures 8-11: P+ = 500, D+ = 10 on every joint, onset right after heel
# contact, windows of 0.10 s.
PAPER_SETTINGS = {"P_plus": 500.0, "D_plus": 10.0, "phi_on": 0.003, "w": 0.10}
# Figure 10's grid as the paper draws it: phi_on over the whole cycle, w from 1 % to 15 % of T.
WINDOW_GRID = {"phi_points": 20, "w_points": 20, "w_from": 0.01, "w_to": 0.15}


def papers_start(cycle: ReferenceCycle, phi0: float = 0.0, tilt: float = PAPERS_START_TILT) -> np.ndarray:
    """Where the paper's runs start (§4): x_r(0; phi0) with theta + tilt (rad; the paper's
    PAPERS_START_TILT unless given), shape (18,)."""
    instance(cycle, ReferenceCycle, "cycle", "a ReferenceCycle")
    tilt = number(tilt, "tilt (rad)")
    x0 = np.array(cycle.state(0.0, phi0), dtype=float)
    x0[0] += tilt
    return x0
