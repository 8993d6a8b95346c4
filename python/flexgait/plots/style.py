"""What every figure shares: matplotlib without a display, numbers and ticks as a reader writes
them, the limbs' colours, shaded phases, and saving under the paper's figure names."""

from __future__ import annotations

import math
import os

import numpy as np

from ..core.checks import choices, count, number

__all__ = ["pyplot", "FIGURE_FILES", "LIMB", "LIMB_COLOR", "GRF_COLOR", "fmt_number", "gains_text", "round_ticks",
           "set_round_ticks", "save_figure", "shade", "shade_phases", "limb_chain"]

# File stems of the paper's figures, for reports that write them (save_figure).
FIGURE_FILES = {
    2: "fig2_stick_pictures",
    3: "fig3_stability_map",
    4: "fig4_root_locus",
    5: "fig5_eigenvectors",
    6: "fig6_coefficients",
    8: "fig8_smc",
    9: "fig9_lcc",
    10: "fig10_window_map",
    11: "fig11_gain_map",
}

LIMB = {"left": ("ankle_left", "knee_left", "hip_left", "heel_left", "toe_left"),
         "right": ("ankle_right", "knee_right", "hip_right", "heel_right", "toe_right")}
LIMB_COLOR = {"left": "tab:blue", "right": "tab:red"}
GRF_COLOR = "tab:orange"


def pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def fmt_number(v) -> str:
    """A number as a reader writes it: 3000, 428.6 -> 429, 0.25, 1.5e-05 (never np.float64(...))."""
    v = float(v)
    if not math.isfinite(v):
        return str(v)
    if v == round(v) and abs(v) < 1e15:
        return str(int(round(v)))
    if abs(v) >= 100:
        return f"{v:.0f}"
    return f"{v:.3g}"


def gains_text(g) -> str:
    g = np.atleast_1d(np.asarray(g, dtype=float))
    if g.size > 1 and np.allclose(g, g[0], rtol=1e-9, atol=1e-9):
        return f"P = {fmt_number(g[0])}"
    return "(Pa, Pk, Ph) = (" + ", ".join(fmt_number(v) for v in g) + ")"


def round_ticks(lo: float, hi: float, max_ticks: int = 5) -> np.ndarray:
    """Round values (multiples of 1, 2, 2.5 or 5 x 10^k) inside [lo, hi], at most ``max_ticks``
    of them and at least two when lo < hi: ticks a grid's axis can carry without showing values
    like 428.571 or running past the grid."""
    lo, hi = number(lo, "round_ticks: lo"), number(hi, "round_ticks: hi")
    lo, hi = min(lo, hi), max(lo, hi)
    if hi - lo <= 1e-12 * max(1.0, abs(lo)):
        return np.array([lo])
    max_ticks = max(2, int(max_ticks))
    mag = 10.0 ** math.floor(math.log10((hi - lo) / (max_ticks - 1)))
    best = None
    for scale in (0.1, 1.0, 10.0):
        for m in (1.0, 2.0, 2.5, 5.0):
            step = m * mag * scale
            k0, k1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
            count = k1 - k0 + 1
            if not 2 <= count <= max_ticks:
                continue
            # more ticks, ticks on the grid's ends, and steps of 1, 2, 5 (0.075 reads worse than 0.05, 0.1)
            ends = sum(abs(v / step - round(v / step)) < 1e-9 for v in (lo, hi))
            score = count + 2 * ends - (1.5 if m == 2.5 else 0)
            if best is None or score > best[0]:
                best = (score, step, k0, k1)
    if best is None:  # no two round values inside (a range narrower than its magnitude): the ends
        return np.array([lo, hi])
    _, step, k0, k1 = best
    return np.array([k * step for k in range(k0, k1 + 1)])


def set_round_ticks(ax, axis: str, lo: float, hi: float, max_ticks: int = 5):
    ticks = round_ticks(lo, hi, max_ticks)
    labels = [fmt_number(v) for v in ticks]
    (ax.set_xticks if axis == "x" else ax.set_yticks)(ticks, labels)


def save_figure(fig, folder, figure: int | str, formats=("png",), dpi: int = 150) -> list[str]:
    """Writes ``fig`` to ``folder`` as FIGURE_FILES[figure] (a figure number of the paper) or
    ``figure`` itself (a file stem), once per format ("png", "svg"); returns the paths."""
    if isinstance(figure, str):
        if not figure or os.sep in figure:
            raise ValueError(f"figure must be a figure number or a file stem without folders, got {figure!r}")
        stem = figure
    else:
        n = count(figure, "figure (a figure number or a file stem)", 0)
        if n not in FIGURE_FILES:
            raise ValueError(f"figure must be one of the paper's figures {sorted(FIGURE_FILES)} or a file stem, got {n}")
        stem = FIGURE_FILES[n]
    formats = choices((formats,) if isinstance(formats, str) else formats, "formats", ("png", "svg"))
    dpi = count(dpi, "dpi")
    os.makedirs(folder, exist_ok=True)
    paths = []
    for f in formats:
        path = os.path.join(folder, f"{stem}.{f}")
        fig.savefig(path, dpi=dpi)
        paths.append(path)
    return paths



def limb_chain(p, side):
    return [p["hip"], p["knee_" + side], p["ankle_" + side], p["heel_" + side], p["toe_" + side], p["ankle_" + side]]




def shade(ax, intervals):
    for a, b in intervals:
        ax.axvspan(a, b, color="0.85", lw=0)




def shade_phases(ax, intervals, t_end, period, color="0.88"):
    """Shades phase intervals (cycles, in [0, 1]) repeated over [0, t_end]."""
    for k in range(int(np.ceil(t_end / period)) + 1):
        for a, b in intervals:
            if (k + a) * period < t_end:
                ax.axvspan((k + a) * period, min((k + b) * period, t_end), color=color, lw=0)


