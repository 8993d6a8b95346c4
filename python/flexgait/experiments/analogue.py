"""The rule behind the P analogue (flexgait.protocol.analogue): continuous PD down the diagonal
from the paper's start; the analogue is the largest P whose run falls within a few periods."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, TrackingLaw
from ..core.checks import count, gain, grid
from ..floquet.analysis import analyze_monodromy
from ..intermittent.controllers import check_cycle
from ..intermittent.runs import run
from ..protocol.analogue import P_ANALOGUE_STEP, P_ANALOGUE_WITHIN

__all__ = ["AnalogueScan", "scan_p_analogue"]


@dataclass
class AnalogueScan:
    """Continuous PD on the diagonal from the paper's start, P from high to low (N m/rad).

    ``max_multiplier``: of the linearised cycle at each P; ``fall_time``: t_fall / T, or
    ``cycles`` if the run walked them all (``fell`` says which); ``analogue``: the largest P whose
    run falls before ``within`` periods (None if none); ``settled``: the P where x_r is unstable (max multiplier > 1) yet the
    run does not fall in ``cycles`` (it settles on, or drifts toward, another cycle)."""

    P: np.ndarray
    max_multiplier: np.ndarray
    fall_time: np.ndarray
    cycles: int
    within: int
    analogue: float | None

    @property
    def fell(self) -> np.ndarray:
        return self.fall_time < self.cycles

    @property
    def settled(self) -> np.ndarray:
        return self.P[(self.max_multiplier > 1.0) & ~self.fell]

    def lines(self) -> list[str]:
        out = []
        for P, m, f, fell in zip(self.P, self.max_multiplier, self.fall_time, self.fell):
            what = f"falls at {f:.2f} T" if fell else f"walks {self.cycles} cycles"
            out.append(f"P = {P:g}: max |multiplier| {m:.3f}, {what}")
        return out


def scan_p_analogue(model, cycle, P=None, within: int = P_ANALOGUE_WITHIN, cycles: int = 15, D: float = PAPER_D,
                    workers: int = 2) -> AnalogueScan:
    """The rule behind P_ANALOGUE: runs continuous PD (gait.TrackingLaw) from the paper's start at
    each P of ``P`` (default: the diagonal from 350 down to 150 in steps of P_ANALOGUE_STEP) for
    ``cycles`` cycles; the analogue is the largest P whose run falls before ``within`` periods."""
    check_cycle(cycle)
    P = np.arange(350.0, 149.0, -P_ANALOGUE_STEP) if P is None else np.sort(grid(P, "P"))[::-1]
    for i, p in enumerate(P):
        gain(float(p), f"P[{i}]")
    D = gain(D, "D")
    within, cycles, workers = count(within, "within"), count(cycles, "cycles"), count(workers, "workers")
    if cycles < within:
        raise ValueError(f"cycles ({cycles}) must be >= within ({within})")
    vgrid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS)
    mult = np.array([analyze_monodromy(_core.monodromy_affine(vgrid, p, D)).max_multiplier for p in P])

    def one(p):
        r = run(model, cycle, TrackingLaw(model, cycle, float(p), D), cycles, samples_per_cycle=20)
        return float(r.result.t_final / cycle.period) if not r.survived else float(cycles)

    with ThreadPoolExecutor(max_workers=int(workers)) as pool:
        fall = np.array(list(pool.map(one, P)))
    quick = P[fall < within]
    return AnalogueScan(P, mult, fall, cycles, within, float(quick.max()) if len(quick) else None)
