"""The one table of study sizes: ``flexgait reproduce --quick`` and ``--full`` (and what each
size means, which the settings table and --help print)."""

from __future__ import annotations

__all__ = ["PRESETS", "PRESET_DOCS"]

# The two sizes. quick: coarse grids, CVODE, within 3 minutes on 2 cores (the README's main job);
# full: the paper's grid sizes (figure 3: 16^3; figure 10: 20 x 20 cells x 100 cycles). Map axes over
# [0, 1500] with 7 or 16 points fall on round gains (250 or 100 N m/rad apart).
PRESETS = {
    "quick": dict(sim_cycles=10, map_points=7, locus_points=301, eig_phases=20, coef_cycles=6, trace_cycles=10,
                  phi_points=8, w_points=5, window_cycles=15, gain_points=4, gain_cycles=10, bif_span=60,
                  bif_points=25),
    "full": dict(sim_cycles=100, map_points=16, locus_points=301, eig_phases=50, coef_cycles=6, trace_cycles=20,
                 phi_points=20, w_points=20, window_cycles=100, gain_points=8, gain_cycles=100, bif_span=200,
                 bif_points=200),
}
# What each preset size means; a study's [reproduce] section (or --set reproduce.KEY=N) overrides one.
PRESET_DOCS = {
    "sim_cycles": "cycles of the runs at P = 1500, 700 and the analogue (figure 2, claim 1)",
    "map_points": "points per axis of the figure-3 stability map over [0, 1500]",
    "locus_points": "gain sets along the figure-4 root locus",
    "eig_phases": "phases phi0 of the figure-5 eigenvector scan",
    "coef_cycles": "cycles of the figure-6 coefficient run",
    "trace_cycles": "cycles of the figure 8-9 runs",
    "phi_points": "phi_on cells of figure 10",
    "w_points": "w cells of figure 10",
    "window_cycles": "cycles per figure-10 run",
    "gain_points": "points per axis of the figure-11 gain grid",
    "gain_cycles": "cycles per figure-11 run",
    "bif_span": "N m/rad of the bifurcation diagram either side of the root locus's first loss",
    "bif_points": "most points per branch of the bifurcation diagram",
}
