"""The one "returns to x_r" rule of the paper's-start experiment (§4): the run's distance per
cycle (flexgait.protocol.distance.cycle_max_distance) falls, it stays within a factor of its
linearisation's, and x_r is stable at the run's gains (docs/gait.md, "Returns to x_r")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RETURN_SHARE", "RETURN_LINEAR_SLACK", "LINEAR_SCALE", "ReturnRun"]

# A run "returns to x_r" when its last cycle's distance is below RETURN_SHARE of its first's and
# within RETURN_LINEAR_SLACK times the linearised run's (the same start scaled by
# LINEAR_SCALE, its distances divided by it), with x_r stable at the run's gains: a run that
# only halves its distance while its linearisation has decayed far more is still out in the
# nonlinear regime, not back; one that stays near an unstable x_r is not back either, however
# near it is after a few cycles (docs/gait.md).
RETURN_SHARE = 0.5
RETURN_LINEAR_SLACK = 2.0
LINEAR_SCALE = 1e-3


@dataclass
class ReturnRun:
    """A run from the paper's start under U_ff + PD (``return_from_papers_start``).

    ``distances``: per cycle the largest |x - x_r| over the 17 states other than x (the
    translation settles anywhere; rad, m, rad/s, m/s mixed as in the state), one entry per
    cycle completed (fewer after a fall); ``linear``: per cycle the linearised run's distance
    from the same method's run started on x_r (the start's offset scaled down, the distances
    scaled back up) and ``from_on_cycle`` this run's from that run, None if not run (the
    integrator's own departure from x_r, Euler's at 1e-5 s, cancels in both)."""

    result: object  # the SimulationResult
    period: float  # T of the cycle, s
    distances: np.ndarray
    linear: np.ndarray | None = None
    from_on_cycle: np.ndarray | None = None
    # x_r's largest multiplier modulus at these gains (x translation excluded; the fast path),
    # None if not computed: a run cannot return to an unstable x_r, however near it stays
    max_multiplier: float | None = None

    @property
    def fell(self) -> bool:
        return self.result.status == "fall"

    @property
    def returns(self) -> bool:
        """Walked every cycle, the last cycle's distance below RETURN_SHARE of the first's, x_r
        stable at these gains (when ``max_multiplier`` is known) and, when the linearised run was
        made, within RETURN_LINEAR_SLACK times its last."""
        d, lin, on = self.distances, self.linear, self.from_on_cycle
        if not (self.result.status == "success" and len(d) >= 2 and d[-1] < RETURN_SHARE * d[0]):
            return False
        if self.max_multiplier is not None and not self.max_multiplier < 1.0:
            return False
        if lin is None or on is None:
            return True
        return len(lin) == len(on) == len(d) and bool(on[-1] <= RETURN_LINEAR_SLACK * lin[-1])

    def summary(self) -> str:
        r = self.result
        if self.fell:
            return f"falls at t = {r.t_final:.3f} s (cycle {r.fall_cycle})"
        if r.status != "success":
            return f"{r.status}: {r.message}"
        d = self.distances
        verdict = ("one cycle, no verdict" if len(d) < 2 else "returns to x_r" if self.returns else
                   "does not return")
        if self.max_multiplier is not None and not self.max_multiplier < 1.0:
            verdict += f" (x_r unstable here: max |multiplier| {self.max_multiplier:.3f})"
        lin = ("" if self.linear is None or not len(self.linear) else
               f" (from the run started on x_r {self.from_on_cycle[-1]:.2e}, linearised {self.linear[-1]:.2e})")
        return (f"{r.status}, {verdict}: max |x - x_r| (x excluded) {d[0]:.2e} in the first cycle, "
                f"{d[-1]:.2e} in the last{lin}; {r.wall_time:.2f} s wall")
