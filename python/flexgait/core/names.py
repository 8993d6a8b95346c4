"""One name per quantity, read from the core (include/flexgait/model/types.hpp): the
coordinates q, the states x = (q, omega), the joints q[3:9], the contact points; and the two
facts of the state space every layer uses — x translates (the flow does not depend on it), and
the leg swap that maps the left limb's states to the right's."""

from __future__ import annotations

import numpy as np

from .._core import CONTACT_POINTS, COORDINATES, JOINTS, STATES

__all__ = ["COORDINATES", "STATES", "JOINTS", "CONTACT_POINTS", "X_INDEX", "NOT_X", "LEG_SWAP", "STATE_UNITS"]

# The state index of the HAT's horizontal position: the flow is translation-invariant in it, so
# multipliers, growth and distances from x_r leave it out.
X_INDEX = COORDINATES.index("x")
NOT_X = np.arange(len(STATES)) != X_INDEX  # every state but x
# The left-right swap of the state: (theta, x, y) and their rates stay, the three joints of the
# left limb trade places with the right's, and likewise their rates.
LEG_SWAP = np.array([STATES.index(s.replace("_left", "_R").replace("_right", "_left").replace("_R", "_right"))
                     for s in STATES])
# SI unit of each state (rad, m; their rates per second)
STATE_UNITS = tuple(("m" if c in ("x", "y") else "rad") for c in COORDINATES) + tuple(
    ("m/s" if c in ("x", "y") else "rad/s") for c in COORDINATES)
