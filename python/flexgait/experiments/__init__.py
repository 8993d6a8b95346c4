"""The paper's experiments on a flexgait gait, each a function returning data: the run from the
paper's start and the reference checks (``returns``), the P analogue's scan (``analogue``), what
the model does below the stability edge (``below_edge``) and §5's intermittent-control study
(``study``: traces, window and gain maps, energetics, the linear prediction's agreement). The
rules they apply are flexgait.protocol's; the claims they decide are flexgait.report.claims."""

from __future__ import annotations

from .analogue import AnalogueScan, scan_p_analogue
from .below_edge import DEFAULT_GAINS, BelowEdgeRun, below_edge_run
from .returns import GaitChecks, check_reference, return_from_papers_start
from .structure import (StructureMap, StructurePoint, fall_cycle, point_from_record, point_record, structure_configurations,
                        structure_map, structure_point)
from .study import (Agreement, GainStudy, Trace, WindowStudy, agreement, double_support, energetics, gain_run,
                    gain_study, trace, unstable_cells, window_study)

__all__ = ["AnalogueScan", "scan_p_analogue", "DEFAULT_GAINS", "BelowEdgeRun", "below_edge_run", "GaitChecks",
           "check_reference", "return_from_papers_start", "Agreement", "GainStudy", "Trace", "WindowStudy",
           "agreement", "double_support", "energetics", "gain_run", "gain_study", "trace", "unstable_cells",
           "window_study", "StructurePoint", "StructureMap", "structure_point", "structure_map",
           "structure_configurations", "point_record", "point_from_record", "fall_cycle"]
