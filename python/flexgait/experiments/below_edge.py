"""What the full model does just below the stability edge (docs/floquet.md, "Below the edge"):
from the paper's start, x_r(0) with the HAT tilted 0.001 rad more (§4), under U_ff + PD
feedback at gains where x_r is unstable, it either falls or settles onto another cycle. For each
P this reports which, when, and for a settled run how far that cycle is from x_r, whether it is
itself left-right symmetric and how its HAT tilt differs at heel contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import PAPER_D, TrackingLaw
from ..core.checks import count, gain, gains, number
from ..core.names import LEG_SWAP, NOT_X
from ..core.simulate import simulate
from ..floquet.symmetry import symmetry_shift
from ..intermittent.controllers import check_cycle
from ..protocol.distance import strobe_distance
from ..protocol.paper import PAPERS_START_TILT, papers_start

__all__ = ["BelowEdgeRun", "below_edge_run", "DEFAULT_GAINS", "MIN_CYCLES"]

# Below the designed gait's edge (P = 336; docs/floquet.md): the gait the study was made on. The
# default gait's edge is at 1010 and PD holds it down to 230 (docs/optimize.md), so set below_edge.P.
DEFAULT_GAINS = (320.0, 300.0, 280.0, 250.0, 220.0, 200.0, 180.0, 150.0)
# samples per cycle of the run: the symmetry check pairs samples half a cycle apart, so even
_SAMPLES_PER_CYCLE = 200
# largest change between consecutive stroboscopic samples (x excluded; rad, m, rad/s, m/s) for
# the run to count as settled on a period-T cycle: 1e-4 is ~1/500 of the distances found
_SETTLED_STEP = 1e-4
# settled: the steps stay below _SETTLED_STEP over at least this many final cycles
_SETTLED_CYCLES = 3
# fewest cycles a run can be classified in: a period-2 cycle shows only over twice _SETTLED_CYCLES
MIN_CYCLES = 2 * _SETTLED_CYCLES


@dataclass
class BelowEdgeRun:
    """One run from x_r(0) + dtheta on theta at gains P, D (N m/rad, N m s/rad).

    ``outcome``: "fall", "settled" (onto a period-T cycle), "period-2" (onto a cycle of period
    2T, its stroboscopic samples alternating: what a flip crossing, a multiplier through -1,
    leaves), or "moving" (none of them by the end).
    ``fall_cycle``: t_final / T of a fall (the fall is in cycle ceil of it), else None.
    ``strobe_distance``: |x(kT) - x_r(0)| (x excluded) at every stroboscopic sample k = 0, 1, ...
    ``settled_cycle``: first k from which the steps |x(kT) - x((k-1)T)| (|x(kT) - x((k-2)T)|
    for period-2) stay below _SETTLED_STEP; ``distance``: the last stroboscopic distance from
    x_r (for period-2 also ``other_distance``, the one a cycle before). For a settled run:
    ``asymmetry``, the largest |x(t + T/2) - S x(t)| (x excluded, S the leg swap) over the last
    cycle, against ``offset_range``, the largest |x(t) - x_r(t)| there (a symmetric cycle has
    an asymmetry far below it; None when x_r itself is not symmetric, floquet.symmetry_shift,
    as the optimised gaits'); ``heel_contact_phase``, the phase (cycles) of its last left
    heel touchdown, ``tilt_offset`` theta - theta_r there (rad)."""

    P: float
    D: float
    dtheta: float
    cycles: int
    outcome: str
    fall_cycle: float | None
    message: str
    strobe_distance: np.ndarray
    settled_cycle: int | None = None
    distance: float | None = None
    asymmetry: float | None = None
    offset_range: float | None = None
    heel_contact_phase: float | None = None
    tilt_offset: float | None = None
    other_distance: float | None = None

    def line(self) -> str:
        head = f"P = {self.P:g}: "
        if self.outcome == "fall":
            reason = self.message.rsplit(": ", 1)[-1]  # the message starts with its own (0-based) cycle index
            return head + f"falls at t = {self.fall_cycle:.2f} T, in cycle {int(np.ceil(self.fall_cycle))} ({reason})"
        if self.outcome == "period-2":
            return head + (f"settles by cycle {self.settled_cycle} onto a period-2T cycle, {self.other_distance:.4f} "
                           f"and {self.distance:.4f} from x_r at alternate t = kT (x excluded): a flip's")
        if self.outcome == "moving":
            return head + (f"neither falls nor settles in {self.cycles} cycles; last stroboscopic distance "
                           f"{self.strobe_distance[-1]:.4f}, last step "
                           f"{abs(self.strobe_distance[-1] - self.strobe_distance[-2]):.2e}")
        symmetry = ("x_r itself is not left-right symmetric" if self.asymmetry is None else
                    f"asymmetry {self.asymmetry:.1e} against {self.offset_range:.4f} off x_r "
                    f"({'symmetric' if self.symmetric else 'not symmetric'})")
        return head + (f"settles by cycle {self.settled_cycle} onto a period-T cycle {self.distance:.4f} from x_r "
                       f"(x excluded); {symmetry}; at its left heel contact (phase "
                       f"{self.heel_contact_phase:+.4f}) the HAT tilt is {self.tilt_offset:+.5f} rad off x_r")

    @property
    def symmetric(self) -> bool | None:
        """Left-right symmetric (swap legs + shift T/2) to 1e-3 of its distance from x_r."""
        if self.asymmetry is None:
            return None
        return self.asymmetry <= 1e-3 * self.offset_range


def below_edge_run(model, cycle, P, D: float = PAPER_D, cycles: int = 30, dtheta: float = PAPERS_START_TILT) -> BelowEdgeRun:
    """Simulates (CVODE) ``cycles`` periods from x_r(0) + dtheta on theta under
    TrackingLaw(model, cycle, P, D) and classifies the outcome (BelowEdgeRun)."""
    check_cycle(cycle)
    cycles, dtheta = count(cycles, "cycles"), number(dtheta, "dtheta (rad)")
    P, D = gains(P, "P"), gain(D, "D (N m s/rad)")
    T = cycle.period
    n = _SAMPLES_PER_CYCLE
    law = TrackingLaw(model, cycle, P, D)
    x0 = papers_start(cycle, 0.0, dtheta)
    t_eval = np.linspace(0.0, cycles * T, cycles * n + 1)
    r = simulate(model, x0, (0.0, cycles * T), law, "cvode", t_eval=t_eval)
    strobe = np.arange(0, len(r.t), n)
    dist = strobe_distance(r.x[strobe], cycle.state(r.t[strobe]))
    P_ = float(np.atleast_1d(P)[0]) if np.ndim(P) else float(P)
    out = BelowEdgeRun(P_, float(D), float(dtheta), int(cycles), "moving", None, r.message, dist)
    if r.status == "fall":
        out.outcome, out.fall_cycle = "fall", float(r.t_final / T)
        return out
    if r.status != "success":
        raise RuntimeError(f"below_edge_run at P = {P}: the simulation stopped: {r.message}")
    xs = r.x[strobe][:, NOT_X]
    first = _settled_from(np.linalg.norm(xs[1:] - xs[:-1], axis=1), 1)
    if cycles - first + 1 < _SETTLED_CYCLES:
        first = _settled_from(np.linalg.norm(xs[2:] - xs[:-2], axis=1), 2)
        if cycles - first + 1 >= 2 * _SETTLED_CYCLES:
            out.outcome, out.settled_cycle = "period-2", first
            out.distance, out.other_distance = float(dist[-1]), float(dist[-2])
        return out
    out.outcome, out.settled_cycle, out.distance = "settled", first, float(dist[-1])
    last = slice(len(r.t) - 1 - n, len(r.t))  # the last cycle, both ends
    x, t = r.x[last], r.t[last]
    half = n // 2
    out.offset_range = float(np.abs((x - cycle.state(t))[:, NOT_X]).max())
    if symmetry_shift(cycle) is not None:
        out.asymmetry = float(np.abs((x[half:] - x[:half + 1][:, LEG_SWAP])[:, NOT_X]).max())
    hc = np.asarray(r.event_times("touchdown", point="heel_left"))
    hc = hc[hc >= t[0] - 0.25 * T]
    if len(hc):
        th = hc[-1]
        k = int(np.argmin(np.abs(r.t - th)))
        # theta of the run at the touchdown, by the sample's rate (samples are T/200 apart)
        theta = r.x[k, 0] + r.x[k, 9] * (th - r.t[k])
        out.heel_contact_phase = float(((th / T + 0.5) % 1.0) - 0.5)
        out.tilt_offset = float(theta - cycle.state(th)[0])
    return out


def _settled_from(steps: np.ndarray, lag: int) -> int:
    """First sample k from which every step (steps[j]: from sample j to j + lag) into it or
    later is below _SETTLED_STEP."""
    big = np.flatnonzero(steps >= _SETTLED_STEP)
    return int(big[-1]) + lag + 1 if len(big) else lag
