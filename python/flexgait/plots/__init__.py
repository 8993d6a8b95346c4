"""Figures like the paper's, fit to print, by family: one gait cycle (``reference``: figure 2,
joint angles, GRF, HAT motion, gaits compared), the Floquet figures 3-6 (``floquet``), the
intermittent-control figures 8-11 (``intermittent``), the stick-figure animation
(``animation``) and what they share (``style``: figure names, ticks, saving). Each figure
function returns its matplotlib Figure; ``save_figure`` writes one as PNG (and SVG on request)
under the name of the paper's figure (FIGURE_FILES)."""

from __future__ import annotations

from .animation import Animation, animate
from .floquet import bifurcation_diagram, coefficient_trace_plot, eigenvector_phase_plot, locus_marks, root_locus_plot, stability_map_sections, structure_map_plot
from .intermittent import (figure8_smc, figure9_lcc, figure10_window_map, figure11_gain_map,
                           intermittent_trace_figure)
from .reference import (compare_gaits, double_support_intervals, ground_reaction, hat_motion, joint_angles,
                        save_reference_figures, stick_figure)
from .style import FIGURE_FILES, fmt_number, round_ticks, save_figure

__all__ = ["double_support_intervals", "stick_figure", "joint_angles", "ground_reaction", "hat_motion",
           "save_reference_figures", "compare_gaits", "stability_map_sections", "root_locus_plot", "bifurcation_diagram", "structure_map_plot", "locus_marks",
           "eigenvector_phase_plot", "coefficient_trace_plot", "intermittent_trace_figure", "figure8_smc",
           "figure9_lcc", "figure10_window_map", "figure11_gain_map", "round_ticks", "fmt_number", "FIGURE_FILES",
           "save_figure", "animate", "Animation"]
