"""The distance of a run from x_r: one deviation, three named summaries.

The deviation is x - x_r(t; phi0) with the x translation left out (the flow does not depend on
x, so a run may settle anywhere along it); states in their SI units as they are (rad, m, rad/s,
m/s mixed). What is summarised differs by what a study asks, and each summary has its own name:

- ``cycle_max_distance``: per completed cycle, the largest |deviation| of any state (the
  paper's-start return test, flexgait.protocol.returns);
- ``mean_distance``: the time average over the last cycle of the deviation's 2-norm, the
  ``dist(x, x_r)`` of §5's runs and of figure 11's classes;
- ``strobe_distance``: the deviation's 2-norm at the stroboscopic samples t = kT (what a run
  settles onto below the edge).
"""

from __future__ import annotations

import numpy as np

from ..core.checks import count, number, states, vector
from ..core.names import NOT_X, X_INDEX

__all__ = ["deviation", "cycle_max_distance", "mean_distance", "strobe_distance", "NEAR_DISTANCE", "DIST_CLASSES"]

_trapezoid = getattr(np, "trapezoid", None) or getattr(np, "trapz")  # renamed in NumPy 2

# dist(x, x_r) classes of figure 11 (x excluded); a run whose mean_distance over its last cycle is
# below the first "ends near x_r" (§5's studies), not on another cycle.
DIST_CLASSES = (0.05, 0.1)
NEAR_DISTANCE = DIST_CLASSES[0]


def _pair(x, x_ref, rows: bool = False, empty: bool = False):
    """x and x_ref as states, x_ref of x's shape or one state (18,) for every row."""
    x = states(x, "x", rows=rows, empty=empty)
    x_ref = states(x_ref, "x_ref", empty=empty)
    if x_ref.shape != x.shape and x_ref.shape != (18,):
        raise ValueError(f"x_ref must have the shape of x {x.shape} or (18,), got {x_ref.shape}")
    return x, x_ref


def deviation(x: np.ndarray, x_ref: np.ndarray) -> np.ndarray:
    """x - x_ref with the x translation's column zeroed, shape of x ((N, 18) or (18,)); x_ref of
    the shape of x or one state (18,)."""
    x, x_ref = _pair(x, x_ref, empty=True)
    err = x - x_ref
    err[..., X_INDEX] = 0.0
    return err


def cycle_max_distance(x: np.ndarray, x_ref: np.ndarray, samples_per_cycle: int) -> np.ndarray:
    """Per completed cycle of ``samples_per_cycle`` samples (both ends counted), the largest
    |x - x_ref| over the states other than x: x (N, 18) (no rows: no cycle), x_ref of its shape or (18,)."""
    x, x_ref = _pair(x, x_ref, rows=True, empty=True)
    samples_per_cycle = count(samples_per_cycle, "samples_per_cycle")
    d = np.abs(x - x_ref)[:, NOT_X]
    done = max(len(x) - 1, 0) // samples_per_cycle
    return np.array([d[k * samples_per_cycle:(k + 1) * samples_per_cycle + 1].max() for k in range(done)])


def mean_distance(t: np.ndarray, x: np.ndarray, x_ref: np.ndarray, period: float) -> float:
    """(1/T) int ||x - x_ref|| dt over the samples given (the last cycle's: t (N,), x (N, 18)), x excluded."""
    x, x_ref = _pair(x, x_ref, rows=True)
    t = vector(t, "t")
    if len(t) != len(x):
        raise ValueError(f"t must have one time per row of x ({len(x)}), got {len(t)}")
    period = number(period, "period (s)", 0.0, strict=True)
    return float(_trapezoid(np.linalg.norm(deviation(x, x_ref), axis=1), t) / period)


def strobe_distance(x: np.ndarray, x_ref: np.ndarray) -> np.ndarray:
    """||x - x_ref|| (x excluded) at each of the samples given (the stroboscopic ones, t = kT):
    x (N, 18) (no rows: no distances), x_ref of its shape or (18,)."""
    x, x_ref = _pair(x, x_ref, rows=True, empty=True)
    return np.linalg.norm((x - x_ref)[:, NOT_X], axis=1)
