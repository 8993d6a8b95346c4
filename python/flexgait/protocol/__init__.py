"""The paper's protocol, written once: its gains, D, period and start (``paper``), the distance of
a run from x_r under its three named summaries (``distance``), the one "returns to x_r" rule
(``returns``) and the P analogue (``analogue``). Pure data and rules: the runs that apply them
are in flexgait.experiments."""

from __future__ import annotations

from . import analogue, distance, paper, returns
from .analogue import P_ANALOGUE, P_ANALOGUE_STEP, P_ANALOGUE_WITHIN, p_analogue
from .distance import DIST_CLASSES, NEAR_DISTANCE, cycle_max_distance, deviation, mean_distance, strobe_distance
from .paper import (DIAGONAL, DIAGONAL_START, GAIN_BOX, PAPER_D, PAPER_PERIOD, PAPER_SETTINGS, PAPERS_START_TILT,
                    STABILITY_MAP_POINTS, STABLE_P, UNSTABLE_P, PAPER_LOSS_P, WINDOW_GRID, papers_start)
from .returns import LINEAR_SCALE, RETURN_LINEAR_SLACK, RETURN_SHARE, ReturnRun

__all__ = [
    "PAPER_D", "PAPER_PERIOD", "STABLE_P", "UNSTABLE_P", "PAPER_LOSS_P", "GAIN_BOX", "STABILITY_MAP_POINTS", "DIAGONAL_START",
    "DIAGONAL", "PAPERS_START_TILT", "papers_start", "PAPER_SETTINGS", "WINDOW_GRID", "deviation",
    "cycle_max_distance", "mean_distance", "strobe_distance", "DIST_CLASSES", "NEAR_DISTANCE", "RETURN_SHARE",
    "RETURN_LINEAR_SLACK", "LINEAR_SCALE", "ReturnRun", "P_ANALOGUE", "P_ANALOGUE_WITHIN", "P_ANALOGUE_STEP",
    "p_analogue",
]
