"""Floquet analysis of the reference limit cycle (paper §3-4): the monodromy matrix by the
variational equations or finite differences, its multipliers and vectors (``analysis``), the
gain-affine fast path's stability maps (``maps``, figure 3) and root loci with every crossing
classified (``locus``, figure 4; its events are LocusEvent records), the leg-swap symmetry
(``symmetry``), where perturbations grow (``growth``: along the cycle, figures 5 and 6,
transient growth), and the full model's periodic orbits followed in the gains with their
bifurcations (``continuation``)."""

from __future__ import annotations

from .._core import VARIATIONAL_GRID_STEPS, VariationalGrid, monodromy_affine, variational_grid
from .analysis import FloquetAnalysis, analyze_monodromy, floquet, impedance_split, monodromy
from .continuation import (BRANCH_EVENT_KINDS, Branch, BranchEvent, Continuation, ContinuationInterrupted, continuation,
                           periodic_orbit)
from .growth import (TRANSIENT_GROWTH_MAX_CYCLES, CycleGrowth, coefficient_traces, eigenvector_phase_scan,
                     growth_along_cycle, transient_growth)
from .locus import EVENT_KINDS, UNIT_KINDS, LocusEvent, RootLocus, root_locus
from .maps import StabilityMap, stability_map
from .symmetry import LEG_SWAP, asymmetry, classify_unit_crossing, leg_swap_matrix, symmetry_shift

__all__ = ["floquet", "monodromy", "analyze_monodromy", "impedance_split", "FloquetAnalysis", "VARIATIONAL_GRID_STEPS",
           "VariationalGrid", "variational_grid", "monodromy_affine", "StabilityMap", "stability_map", "RootLocus",
           "root_locus", "LocusEvent", "EVENT_KINDS", "UNIT_KINDS", "LEG_SWAP", "leg_swap_matrix", "symmetry_shift",
           "asymmetry", "classify_unit_crossing", "CycleGrowth", "growth_along_cycle", "eigenvector_phase_scan",
           "coefficient_traces", "transient_growth", "TRANSIENT_GROWTH_MAX_CYCLES", "continuation", "periodic_orbit",
           "Continuation", "ContinuationInterrupted", "Branch", "BranchEvent", "BRANCH_EVENT_KINDS"]
