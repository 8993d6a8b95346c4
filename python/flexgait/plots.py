"""Figures like the paper's, fit to print: stick pictures of a cycle (figure 2), joint angles,
ground reaction forces with the double-support phases shaded, the HAT motion, the Floquet
figures 3-6, the intermittent-control figures 8-11, and ``animate``, a stick-figure animation
of a simulation (GIF, or MP4 with ffmpeg). Each figure function returns its matplotlib Figure;
``save_reference_figures`` writes the figures of one cycle to a folder, ``save_figure`` one
figure as PNG (and SVG on request) under the name of the paper's figure (FIGURE_FILES)."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from dataclasses import dataclass

import numpy as np

from . import _core, _count

__all__ = ["double_support_intervals", "stick_figure", "joint_angles", "ground_reaction", "hat_motion",
           "save_reference_figures", "stability_map_sections", "root_locus_plot", "locus_marks", "eigenvector_phase_plot",
           "coefficient_trace_plot", "intermittent_trace_figure", "figure8_smc", "figure9_lcc", "figure10_window_map",
           "figure11_gain_map", "round_ticks", "fmt_number", "FIGURE_FILES", "save_figure", "animate", "Animation"]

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

_LIMB = {"left": ("ankle_left", "knee_left", "hip_left", "heel_left", "toe_left"),
         "right": ("ankle_right", "knee_right", "hip_right", "heel_right", "toe_right")}
_LIMB_COLOR = {"left": "tab:blue", "right": "tab:red"}
_GRF_COLOR = "tab:orange"


def _plt():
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


def _gains_text(g) -> str:
    g = np.atleast_1d(np.asarray(g, dtype=float))
    if g.size > 1 and np.allclose(g, g[0], rtol=1e-9, atol=1e-9):
        return f"P = {fmt_number(g[0])}"
    return "(Pa, Pk, Ph) = (" + ", ".join(fmt_number(v) for v in g) + ")"


def round_ticks(lo: float, hi: float, max_ticks: int = 5) -> np.ndarray:
    """Round values (multiples of 1, 2, 2.5 or 5 x 10^k) inside [lo, hi], at most ``max_ticks``
    of them and at least two when lo < hi: ticks a grid's axis can carry without showing values
    like 428.571 or running past the grid."""
    lo, hi = float(min(lo, hi)), float(max(lo, hi))
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"round_ticks: the range must be finite, got [{lo}, {hi}]")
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


def _set_round_ticks(ax, axis: str, lo: float, hi: float, max_ticks: int = 5):
    ticks = round_ticks(lo, hi, max_ticks)
    labels = [fmt_number(v) for v in ticks]
    (ax.set_xticks if axis == "x" else ax.set_yticks)(ticks, labels)


def save_figure(fig, folder, figure: int | str, formats=("png",), dpi: int = 150) -> list[str]:
    """Writes ``fig`` to ``folder`` as FIGURE_FILES[figure] (a figure number of the paper) or
    ``figure`` itself (a file stem), once per format ("png", "svg"); returns the paths."""
    if isinstance(figure, (int, np.integer)) and not isinstance(figure, bool):
        if int(figure) not in FIGURE_FILES:
            raise ValueError(f"figure must be one of the paper's figures {sorted(FIGURE_FILES)} or a file stem, got {figure}")
        stem = FIGURE_FILES[int(figure)]
    elif isinstance(figure, str) and figure and os.sep not in figure:
        stem = figure
    else:
        raise ValueError(f"figure must be a figure number or a file stem without folders, got {figure!r}")
    if isinstance(formats, str):
        formats = (formats,)
    for f in formats:
        if f not in ("png", "svg"):
            raise ValueError(f"formats must be 'png' and/or 'svg', got {f!r}")
    os.makedirs(folder, exist_ok=True)
    paths = []
    for f in formats:
        path = os.path.join(folder, f"{stem}.{f}")
        fig.savefig(path, dpi=dpi)
        paths.append(path)
    return paths


def double_support_intervals(model, t, x):
    """(start, end) times where both feet carry load (measures.feet_loaded), from sampled states."""
    from .measures import _intervals, feet_loaded

    return _intervals(t, feet_loaded(model, x[:, :9], x[:, 9:]).all(axis=1))


def _limb_chain(p, side):
    return [p["hip"], p["knee_" + side], p["ankle_" + side], p["heel_" + side], p["toe_" + side], p["ankle_" + side]]


def stick_figure(model, t, x, every: int = 1, ax=None, title: str = ""):
    """Stick pictures of the body at the sampled states (figure 2 of the paper)."""
    plt = _plt()
    pts = _core.body_points(model, x[::every, :9])
    if ax is None:
        xs = np.concatenate([v[:, 0] for v in pts.values()])
        ys = np.concatenate([v[:, 1] for v in pts.values()])
        # the figure takes the pictures' shape (equal axes), so a wide cycle fills the page
        width = float(np.clip((xs.max() - xs.min() + 0.2) / (max(ys.max(), 0.0) - min(ys.min(), 0.0) + 0.2), 1.0, 5.0))
        fig, ax = plt.subplots(figsize=(1.2 + 2.6 * width, 3.4), layout="constrained")
    else:
        fig = ax.figure
    for i in range(len(pts["hip"])):
        p = {k: v[i] for k, v in pts.items()}
        ax.plot(*np.array([p["hat_top"], p["hip"]]).T, color="0.2", lw=1.2)
        for side, color in _LIMB_COLOR.items():
            ax.plot(*np.array(_limb_chain(p, side)).T, color=color, lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or "figure 2: stick pictures (blue: left limb, red: right)")
    return fig


def _shade(ax, intervals):
    for a, b in intervals:
        ax.axvspan(a, b, color="0.85", lw=0)


def joint_angles(t, q, normative=None, intervals=(), title="joint angles"):
    """Ankle, knee and hip angles of both limbs (deg); ``normative`` = (phase, {joint: rad})
    overlays samples (e.g. the shared normative curves) at phase * T."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True, layout="constrained")
    names = ("ankle dorsiflexion", "knee flexion", "hip flexion (re HAT)")
    T = t[-1] - t[0] if len(t) > 1 else 1.0
    for k, ax in enumerate(axes):
        _shade(ax, intervals)
        ax.plot(t, np.degrees(q[:, 3 + k]), color="tab:blue", label="left")
        ax.plot(t, np.degrees(q[:, 6 + k]), color="tab:red", label="right")
        if normative is not None:
            phase, ang = normative
            j = ("ankle_left", "knee_left", "hip_left")[k]
            if j in ang:
                ax.plot(t[0] + phase * T, np.degrees(ang[j]), "k:", label="normative (left)")
        ax.set_ylabel(names[k] + " (deg)")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title + (" (grey: double support)" if len(intervals) else ""))
    return fig


def ground_reaction(model, t, x, title="ground reaction forces"):
    """Vertical and horizontal GRF of each foot (N), double-support phases shaded."""
    plt = _plt()
    F = _core.contact_forces(model, x[:, :9], x[:, 9:])
    iv = double_support_intervals(model, t, x)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True, layout="constrained")
    for ax, comp, label in ((axes[0], 1, "vertical"), (axes[1], 0, "horizontal")):
        _shade(ax, iv)
        ax.plot(t, F[:, 0, comp] + F[:, 1, comp], color="tab:blue", label="left foot")
        ax.plot(t, F[:, 2, comp] + F[:, 3, comp], color="tab:red", label="right foot")
        ax.set_ylabel(f"{label} GRF (N)")
    axes[0].axhline(model.body_weight, color="k", lw=0.6, ls="--")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title + " (grey: double support; dashed: body weight)")
    return fig


def hat_motion(t, q, title="HAT motion"):
    """HAT tilt theta (deg), x and y of its centre of mass (m)."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True, layout="constrained")
    axes[0].plot(t, np.degrees(q[:, 0]))
    axes[0].set_ylabel("θ (deg)")
    axes[1].plot(t, q[:, 1])
    axes[1].set_ylabel("x (m)")
    axes[2].plot(t, q[:, 2])
    axes[2].set_ylabel("y (m)")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    return fig


def save_reference_figures(model, cycle, folder, normative=None, samples: int = 400) -> list[str]:
    """Writes the four figures of one cycle of x_r to ``folder``; returns the file paths. (The
    names are those docs/designed_gait.md shows; the stick pictures are the paper's figure 2.)"""
    plt = _plt()
    os.makedirs(folder, exist_ok=True)
    t = np.linspace(0.0, cycle.period, samples)
    x = cycle.state(t)
    q = x[:, :9]
    iv = double_support_intervals(model, t, x)
    figs = {
        "stick_pictures.png": stick_figure(model, t, x, every=max(1, samples // 20)),
        "joint_angles.png": joint_angles(t, q, normative, iv),
        "ground_reaction_forces.png": ground_reaction(model, t, x),
        "hat_motion.png": hat_motion(t, q),
    }
    paths = []
    for name, fig in figs.items():
        path = os.path.join(folder, name)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


_GAIT_COLORS = ("tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:cyan")


def compare_gaits(model, cycles: dict, normative=None, samples: int = 400,
                  title: str = "gaits side by side: one cycle of x_r, left limb"):
    """One figure comparing reference cycles x_r (``{name: ReferenceCycle}``) against measured
    walking: ankle, knee and hip of the left limb over the normative mean ± 1 SD (``normative``:
    a CSV in the layout of ``gait.NORMATIVE_DATA``, which is the default; the hip's SD combines
    hip flexion's and pelvic tilt's as independent), the left foot's
    vertical and fore–aft GRF (BW) over the typical two-hump pattern of
    ``flexgait.optimize.typical_grf`` (a template, not data) and the realism targets' bands, the
    HAT centre of mass's height about its mean (cm), and stick pictures of each gait."""
    from .gait import NORMATIVE_DATA, _normative
    from .optimize import typical_grf

    plt = _plt()
    if not cycles:
        raise ValueError("cycles must name at least one reference cycle")
    if len(cycles) > len(_GAIT_COLORS):
        raise ValueError(f"at most {len(_GAIT_COLORS)} gaits fit one figure, got {len(cycles)}")
    samples = _count(samples, "samples", 2)
    phase_n, mean = _normative(normative or NORMATIVE_DATA, "mean")
    _, sd = _normative(normative or NORMATIVE_DATA, "sd")
    n = len(cycles)
    fig = plt.figure(figsize=(7.2, 11.5), layout="constrained")
    grid = fig.add_gridspec(7, n, height_ratios=[1, 1, 1, 1, 1, 0.8, 1.1])
    curve_axes = [fig.add_subplot(grid[r, :]) for r in range(6)]
    u = np.linspace(0.0, 1.0, samples)
    W = model.body_weight
    ax = curve_axes
    for k, j in enumerate(("ankle_left", "knee_left", "hip_left")):
        ax[k].fill_between(100 * phase_n, np.degrees(mean[j] - sd[j]), np.degrees(mean[j] + sd[j]), color="0.85",
                           lw=0, label="normative ±1 SD")
        ax[k].plot(100 * phase_n, np.degrees(mean[j]), color="0.4", lw=0.8, label="normative mean")
        ax[k].set_ylabel(("ankle dorsiflexion", "knee flexion", "hip flexion re HAT")[k] + " (deg)", fontsize=8)
    ax[3].plot(100 * u, typical_grf(u), color="0.4", lw=0.8, ls="--", label="typical pattern (template)")
    ax[3].axhspan(1.05, 1.25, color="0.92", lw=0)
    ax[3].axhspan(0.65, 0.85, color="0.92", lw=0)
    ax[3].set_ylabel("vertical GRF, left (BW)", fontsize=8)
    ax[4].axhspan(0.10, 0.25, color="0.92", lw=0)
    ax[4].axhspan(-0.25, -0.10, color="0.92", lw=0)
    ax[4].axhline(0.0, color="0.4", lw=0.6)
    ax[4].set_ylabel("fore–aft GRF, left (BW)", fontsize=8)
    ax[5].axhspan(1.25, 2.5, color="0.92", lw=0)  # where a 2.5-5 cm peak-to-peak excursion peaks
    ax[5].axhspan(-2.5, -1.25, color="0.92", lw=0)
    ax[5].set_ylabel("HAT CoM − mean (cm)", fontsize=8)
    for i, (name, cycle) in enumerate(cycles.items()):
        c = _GAIT_COLORS[i]
        t = u * cycle.period
        x = cycle.state(t)
        for k in range(3):
            ax[k].plot(100 * u, np.degrees(x[:, 3 + k]), color=c, lw=1.2, label=name)
        F = _core.contact_forces(model, x[:, :9], x[:, 9:])
        ax[3].plot(100 * u, (F[:, 0, 1] + F[:, 1, 1]) / W, color=c, lw=1.2, label=name)
        ax[4].plot(100 * u, (F[:, 0, 0] + F[:, 1, 0]) / W, color=c, lw=1.2, label=name)
        y = _core.body_points(model, x[:, :9])["hat_com"][:, 1]
        ax[5].plot(100 * u, 100 * (y - y.mean()), color=c, lw=1.2,
                   label=f"{name}: {100 * (y.max() - y.min()):.1f} cm peak to peak")
        sax = fig.add_subplot(grid[6, i])
        stick_figure(model, t, x, every=max(1, samples // 12), ax=sax, title=name)
        sax.title.set_fontsize(8)
        sax.tick_params(labelsize=7)
        sax.set_xlabel("x (m)", fontsize=7)
        sax.set_ylabel("y (m)" if i == 0 else "", fontsize=7)
    for a in ax:
        a.set_xlim(0, 100)
        a.tick_params(labelsize=7)
    for a in ax[:5]:
        a.tick_params(labelbottom=False)
    ax[5].set_xlabel("gait cycle (%)", fontsize=8)
    ax[0].legend(loc="upper left", fontsize=6, ncol=2)
    ax[3].legend(loc="upper right", fontsize=6)
    ax[5].legend(loc="upper right", fontsize=6)
    ax[0].set_title(title + "\n(light grey: the realism targets' bands)", fontsize=9)
    return fig


def _default_sections(n: int, k: int = 4) -> list[int]:
    """Up to ``k`` indices spread over 0..n-1, both ends included."""
    return sorted({int(round(v)) for v in np.linspace(0, n - 1, min(k, n))})


def stability_map_sections(smap, pk_indices=None, title="figure 3: maximum Floquet multiplier over (Pa, Ph)"):
    """Pa-Ph cross-sections of a StabilityMap at several Pk (figure 3): colour = max |lambda|
    inside the stable region, white where unstable. Default sections: four Pk spread over the
    grid, its ends included."""
    plt = _plt()
    nk = len(smap.Pk)
    ks = _default_sections(nk) if pk_indices is None else [int(k) for k in pk_indices]
    for k in ks:
        if not 0 <= k < nk:
            raise ValueError(f"pk_indices must be in [0, {nk - 1}] (the map's Pk grid), got {k}")
    if not ks:
        raise ValueError("pk_indices must not be empty")
    fig, axes = plt.subplots(1, len(ks), figsize=(2.9 * len(ks) + 1.4, 3.5), squeeze=False, sharey=True,
                             layout="constrained")
    mm = np.asarray(smap.max_multiplier, dtype=float)
    vals = np.ma.masked_where(~(mm < 1.0), mm)  # NaN (not computed) counts as not stable
    lo = min(0.5, float(np.nanmin(mm))) if np.isfinite(mm).any() else 0.5
    im = None
    for ax, k in zip(axes[0], ks):
        im = ax.pcolormesh(smap.Pa, smap.Ph, vals[:, k, :].T, vmin=lo, vmax=1.0, cmap="RdYlBu_r", shading="nearest")
        ax.set_title(f"Pk = {fmt_number(smap.Pk[k])}", fontsize=10)
        ax.set_xlabel("Pa (N m/rad)")
        _set_round_ticks(ax, "x", smap.Pa.min(), smap.Pa.max(), 4)
        if vals[:, k, :].mask.all():
            ax.text(0.5, 0.5, "no stable cell", transform=ax.transAxes, ha="center", va="center", fontsize=9,
                    color="0.4")
    _set_round_ticks(axes[0][0], "y", smap.Ph.min(), smap.Ph.max(), 5)
    axes[0][0].set_ylabel("Ph (N m/rad)")
    fig.colorbar(im, ax=axes[0].tolist(), label="max |multiplier|\n(white: unstable)", shrink=0.9)
    fig.suptitle(title, fontsize=11)
    return fig


_EVENT_KIND = {"neimark_sacker": ("Neimark–Sacker", "s"), "transcritical": ("transcritical (+1)", "^"),
               "pitchfork": ("pitchfork (+1)", "v"), "flip": ("flip (−1)", "P"), "collision": ("collision", "X"),
               "stability": ("unit circle", "*")}


def _between(p, value):
    """Index i >= 1 with value between p[i-1] and p[i] (p monotonic either way)."""
    lo, hi = np.minimum(p[:-1], p[1:]), np.maximum(p[:-1], p[1:])
    hit = np.nonzero((lo - 1e-12 <= value) & (value <= hi + 1e-12))[0]
    return int(hit[0]) + 1 if len(hit) else None


def _crossing_of(event, a, b) -> bool:
    """Whether the multiplier going from a to b across the unit circle makes this event's
    crossing (another may cross in the same step of the path)."""
    if (abs(b) > 1.0) != (event["detail"] == "leaves the unit circle"):
        return False
    complex_ = abs(a.imag) > 1e-6 or abs(b.imag) > 1e-6
    if event["kind"] == "neimark_sacker":
        return complex_
    if event["kind"] == "flip":
        return not complex_ and b.real < 0
    return not complex_ and b.real > 0


def locus_marks(locus) -> list[dict]:
    """The events of a RootLocus as they are marked on figure 4: a complex pair's two crossings
    become one mark; each mark has the event's p, gains, kind, detail (and mode), ``points``
    (where in the complex plane: the crossing multipliers on the unit circle, or the pair just
    turned real), ``stability`` ("lost" or "regained" where the largest multiplier crosses 1
    along the path, in the order of p; else None) and ``label`` (the text on the figure). A
    change of stability no event accounts for gets a mark of its own, kind "stability"."""
    p = np.asarray(locus.p, dtype=float)
    M = np.asarray(locus.multipliers)
    others = [j for j in range(M.shape[1]) if j != locus.unit_column]
    merged = []
    for e in locus.events:
        last = merged[-1] if merged else None
        if (last is not None and last["kind"] == e["kind"] == "neimark_sacker" and last["detail"] == e["detail"]
                and abs(float(last["p"]) - float(e["p"])) <= 1e-6 * (1.0 + abs(float(e["p"])))):
            continue  # the conjugate of the pair just kept (result files written before root_locus listed a pair once)
        merged.append(dict(e))
    mm = locus.max_multiplier()
    changes = []  # (interval index, "lost" | "regained")
    for i in range(1, len(p)):
        if (mm[i - 1] < 1.0) != (mm[i] < 1.0):
            changes.append((i, "lost" if mm[i - 1] < 1.0 else "regained"))
    out = []
    for e in merged:
        pe = float(e["p"])
        i = _between(p, pe)
        pts = []
        if i is not None:
            for j in others:
                a, b = M[i - 1, j], M[i, j]
                if e["kind"] == "collision":
                    if abs(a.imag) > 1e-9 and abs(b.imag) <= 1e-9:
                        pts.append(complex(b))
                elif (abs(a) - 1.0) * (abs(b) - 1.0) < 0 and _crossing_of(e, a, b):
                    s = (1.0 - abs(a)) / (abs(b) - abs(a))
                    z = a + s * (b - a)
                    pts.append(complex(z / abs(z)) if abs(z) > 0 else complex(z))
        if e["kind"] == "neimark_sacker":  # a real matrix's multipliers cross in conjugate pairs
            pts = pts + [np.conj(z) for z in pts if not any(abs(np.conj(z) - w) < 1e-9 for w in pts)]
        e["points"] = np.array(pts, dtype=complex)
        e["stability"] = None
        for ci, what in changes:
            want = "leaves the unit circle" if what == "lost" else "returns inside"
            if ci == i and e["detail"] == want:
                e["stability"] = what
                changes.remove((ci, what))
                break
        # where along the path, in steps of the grid: the order of the marks with those below
        e["_at"] = float(len(p)) if i is None else i - 1 + ((pe - p[i - 1]) / (p[i] - p[i - 1]) if p[i] != p[i - 1] else 0.0)
        out.append(e)
    for i, what in changes:
        # no event of the locus explains this change (a crossing lost in the tracking): mark it anyway
        s = (1.0 - mm[i - 1]) / (mm[i] - mm[i - 1])
        j = max(others, key=lambda c: abs(M[i if what == "lost" else i - 1, c]))
        z = M[i if what == "lost" else i - 1, j]
        out.append({"p": p[i - 1] + s * (p[i] - p[i - 1]), "kind": "stability", "mode": None,
                    "gains": locus.gains[i - 1] + s * (locus.gains[i] - locus.gains[i - 1]),
                    "detail": "the largest multiplier crosses 1", "points": np.array([z / abs(z)], dtype=complex),
                    "stability": what, "_at": i - 1 + s})
    out.sort(key=lambda e: e["_at"])
    for e in out:
        del e["_at"]
    for k, e in enumerate(out, 1):
        words = _EVENT_KIND.get(e["kind"], (str(e["kind"]), "o"))[0]
        mode = e.get("mode") or ""
        sym = next((s for s in ("antisymmetric", "symmetric") if mode.startswith(s)), "")
        text = f"{k}. {_gains_text(e['gains'])}: " + (f"{words}, " if e["kind"] != "stability" else "") + e["detail"]
        text += f", {sym} mode" if sym else ""
        if e["stability"]:
            text += f" — stability {e['stability']}"
        e["label"] = text
    return out


def _path_axis(locus):
    """(values, label) of the axis along the gain path: P itself on the diagonal, else p."""
    g = np.asarray(locus.gains, dtype=float)
    if np.allclose(g, g[:, :1], rtol=1e-9, atol=1e-9):
        return g[:, 0], "P = Pa = Pk = Ph (N m/rad)"
    return np.asarray(locus.p, dtype=float), "path parameter p"


def root_locus_plot(locus, title="figure 4: root locus of the Floquet multipliers"):
    """Multipliers in the complex plane along the gain path (figure 4, left): circles at the
    start, diamonds at the end, the unit circle, and the locus's events numbered (locus_marks;
    filled where stability is lost or regained). Right: the largest multiplier along the path
    (log scale; green band: stable) with the same numbers. Legend below: the events in words."""
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 6.2), layout="constrained", gridspec_kw={"width_ratios": [1, 1.15]})
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(th), np.sin(th), "k-", lw=0.6)
    M = np.asarray(locus.multipliers)
    for j in range(M.shape[1]):
        ax.plot(M[:, j].real, M[:, j].imag, lw=0.8, color="0.55" if j == locus.unit_column else None)
    ax.plot(M[0].real, M[0].imag, "o", mfc="none", mec="k", label=f"start: {_gains_text(locus.gains[0])}")
    ax.plot(M[-1].real, M[-1].imag, "D", mfc="none", mec="tab:red", label=f"end: {_gains_text(locus.gains[-1])}")
    marks = locus_marks(locus)
    extent = np.abs(M[:, [j for j in range(M.shape[1]) if j != locus.unit_column]]).max()
    lim = min(3.0, max(1.5, extent * 1.05))
    xs, label = _path_axis(locus)
    diagonal = label.startswith("P =")
    mm = locus.max_multiplier()
    ax2.semilogy(xs, mm, color="k", lw=1.0)
    ax2.axhline(1.0, color="0.3", lw=0.6, ls="--")
    ax2.fill_between(xs, 0, 1, where=mm < 1.0, color="tab:green", alpha=0.15, lw=0, transform=ax2.get_xaxis_transform(),
                     label="stable")
    for k, e in enumerate(marks, 1):
        kind_marker = _EVENT_KIND.get(e["kind"], ("", "o"))[1]
        strong = e["stability"] is not None
        color = "tab:red" if e["stability"] == "lost" else ("tab:green" if strong else "tab:purple")
        z = e["points"]
        line, = ax.plot(z.real, z.imag, kind_marker, ms=9 if strong else 6, mec=color, mfc=color if strong else "none",
                        mew=1.4, label=e["label"], zorder=5)
        line.set_gid(f"locus-event-{k}")
        if len(z):
            top = z[np.argmax(z.imag)]
            # events often sit together (at +1, say): their numbers go round the marker by turns
            off = ((5, 4), (5, -11), (-11, 4), (-11, -11))[(k - 1) % 4]
            ax.annotate(str(k), (top.real, top.imag), xytext=off, textcoords="offset points", fontsize=8, color=color)
        xe = float(e["gains"][0]) if diagonal else float(e["p"])
        ax2.axvline(xe, color=color, lw=1.2 if strong else 0.6, ls="-" if strong else ":")
        ax2.annotate(str(k), (xe, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -10 - 9 * ((k - 1) % 3)),
                     textcoords="offset points", fontsize=8, color=color)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("Re λ")
    ax.set_ylabel("Im λ")
    ax2.set_xlabel(label)
    ax2.set_ylabel("max |λ| (unit multiplier of x excluded)")
    if xs[0] > xs[-1]:
        ax2.invert_xaxis()  # the path runs from left to right, as on the complex-plane panel
    _set_round_ticks(ax2, "x", xs.min(), xs.max(), 7)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", fontsize=7.5, ncols=1 if len(labels) <= 10 else 2,
               frameon=False)
    fig.suptitle(title, fontsize=11)
    return fig


def eigenvector_phase_plot(phases, vectors, title="figure 5: dominant Floquet vectors against φ0"):
    """Components of the dominant real-basis vectors against the initial phase (figure 5)."""
    plt = _plt()
    from . import STATES

    phases = np.asarray(phases, dtype=float)
    n = vectors.shape[1]
    fig, axes = plt.subplots(1, n, figsize=(2.6 * n + 2.0, 4.6), squeeze=False, sharey=True, layout="constrained")
    step = phases[1] - phases[0] if len(phases) > 1 else 1.0
    im = None
    for k, ax in enumerate(axes[0]):
        im = ax.imshow(vectors[:, k, :].T, aspect="auto", origin="lower", cmap="coolwarm", vmin=-1, vmax=1,
                       extent=(phases[0], phases[-1] + step, -0.5, 17.5), interpolation="nearest")
        ax.set_xlabel("φ0 (cycles)")
        ax.set_title(f"mode {k + 1}", fontsize=10)
        _set_round_ticks(ax, "x", phases[0], phases[-1] + step, 5)
    axes[0][0].set_yticks(range(18), STATES, fontsize=6.5)
    fig.colorbar(im, ax=axes[0].tolist(), label="component", shrink=0.9)
    fig.suptitle(title, fontsize=11)
    return fig


def coefficient_trace_plot(t, c, strobe, n_modes=3, title="figure 6: error on the Floquet basis"):
    """c-coefficients of a perturbed run with the stroboscopic samples every T (figure 6)."""
    plt = _plt()
    fig, axes = plt.subplots(n_modes, 1, figsize=(7, 1.9 * n_modes + 0.6), sharex=True, layout="constrained",
                             squeeze=False)
    axes = axes[:, 0]
    for k, ax in enumerate(axes):
        ax.plot(t, c[:, k], lw=0.8, color="k", label="c(t)")
        ax.plot(t[strobe], c[strobe, k], "o", color="tab:red", ms=4, label="t = kT")
        ax.set_ylabel(f"c{k + 1}")
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    return fig


def _shade_phases(ax, intervals, t_end, period, color="0.88"):
    """Shades phase intervals (cycles, in [0, 1]) repeated over [0, t_end]."""
    for k in range(int(np.ceil(t_end / period)) + 1):
        for a, b in intervals:
            if (k + a) * period < t_end:
                ax.axvspan((k + a) * period, min((k + b) * period, t_end), color=color, lw=0)


def intermittent_trace_figure(trace, title=None):
    """One intermittent-control run from the paper's start (figures 8 and 9): HAT tilt and rate
    errors, the c1..c3 coefficients on the continuous-PD Floquet basis (line: continuous; dots:
    stroboscopic, t = kT), the vertical GRF of each foot, and the on-periods of U_int (bottom
    trace). Grey bands: double support of x_r; a fall ends the traces at a red cross."""
    plt = _plt()
    tr = trace
    fig, axes = plt.subplots(7, 1, figsize=(8, 11), sharex=True, layout="constrained",
                             gridspec_kw={"height_ratios": [1, 1, 1, 1, 1, 1.2, 0.4]})
    T, t = tr.period, tr.t
    rows = [(tr.err[:, 0], "θ̃ (rad)"), (tr.err[:, 9], "θ̃' (rad/s)")]
    rows += [(tr.c[:, k], f"c{k + 1} (λ={abs(tr.multipliers[k]):.2f})") for k in range(tr.c.shape[1])]
    for ax, (y, label) in zip(axes[:5], rows):
        _shade_phases(ax, tr.double_support, t[-1], T)
        ax.plot(t, y, lw=0.8, color="k")
        ax.set_ylabel(label, fontsize=8)
    for k, ax in enumerate(axes[2:5]):
        ax.plot(t[tr.strobe], tr.c[tr.strobe, k], "o", color="tab:red", ms=3)
    ax = axes[5]
    _shade_phases(ax, tr.double_support, t[-1], T)
    ax.plot(t, tr.grf[:, 0], color="tab:blue", lw=0.8, label="left")
    ax.plot(t, tr.grf[:, 1], color="tab:red", lw=0.8, label="right")
    ax.set_ylabel("vertical GRF (N)", fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[6]
    ax.fill_between(t, 0, tr.on.astype(float), step="post", color="tab:green", lw=0)
    ax.set_ylim(0, 1.2)
    ax.set_yticks([])
    ax.set_ylabel("on", fontsize=8)
    ax.set_xlabel("t (s)")
    if tr.fell:
        for a in axes[:6]:
            a.axvline(tr.fall_time, color="tab:red", lw=0.8, ls="--")
        axes[0].plot([tr.fall_time], [tr.err[-1, 0]], "x", color="tab:red", ms=10, mew=2)
    s = tr.settings
    head = title or f"{tr.name}"
    fig.suptitle(f"{head}: P = {_value_text(tr.P)}, P+ = {_value_text(s['P_plus'])}, D+ = {_value_text(s['D_plus'])}, "
                 f"φ_on = {_value_text(s['phi_on'])}, w = {_value_text(s['w'])} s — {tr.outcome()}", fontsize=9)
    return fig


def _value_text(v) -> str:
    a = np.atleast_1d(np.asarray(v, dtype=float)).ravel()
    if a.size == 1 or np.allclose(a, a[0]):
        return fmt_number(a[0])
    return "(" + ", ".join(fmt_number(x) for x in a) + ")"


def figure8_smc(trace, title=None):
    """Figure 8 (SMC) from an intermittent_study.trace of "SMC-onset" or "SMC-phase"."""
    return intermittent_trace_figure(trace, title or f"figure 8 ({trace.name})")


def figure9_lcc(trace, title=None):
    """Figure 9 (LCC) from an intermittent_study.trace of "LCC"."""
    return intermittent_trace_figure(trace, title or "figure 9 (LCC)")


def figure10_window_map(study, title="figure 10: N_fall / cycles over (φ_on, w)"):
    """One panel per controller of a WindowStudy: N_fall / cycles (red 0 to blue 1), dots on the
    cells that walk but end off x_r (dist >= 0.05: on another cycle), the linear prediction's
    stability boundary (max multiplier = 1, black contour) and the double-support phases of x_r
    (dotted boxes; the windows repeat every half cycle, so both count)."""
    plt = _plt()
    wm = study.map
    names = list(wm.ratio)
    fig, axes = plt.subplots(1, len(names), figsize=(4.0 * len(names) + 1.6, 4.4), squeeze=False, sharey=True,
                             layout="constrained")
    im = None
    for ax, name in zip(axes[0], names):
        im = ax.pcolormesh(wm.phi_on, wm.w, wm.ratio[name].T, vmin=0, vmax=1, cmap="RdBu", shading="nearest")
        off = (wm.ratio[name] >= 1.0) & ~study.returns(name)
        if off.any():
            P_, W_ = np.meshgrid(wm.phi_on, wm.w, indexing="ij")
            ax.plot(P_[off], W_[off], ".", color="w", ms=4)
        if name in wm.predicted and len(wm.phi_on) > 1 and len(wm.w) > 1:
            ax.contour(wm.phi_on, wm.w, wm.predicted[name].T, levels=[1.0], colors="k", linewidths=1.2)
        for a, b in study.ds_intervals:
            ax.add_patch(plt.Rectangle((a, wm.w[0]), b - a, wm.w[-1] - wm.w[0], fill=False, ls=":", lw=1.2,
                                       ec="k"))
        ax.set_xlim(wm.phi_on[0] - 0.5 * _step(wm.phi_on), wm.phi_on[-1] + 0.5 * _step(wm.phi_on))
        # phases: round ticks anywhere on the cells drawn, within one cycle (0 for a grid from 0.003)
        lo, hi = ax.get_xlim()
        _set_round_ticks(ax, "x", max(lo, 0.0), min(hi, 1.0), 5)
        w_min = study.min_w_fraction(name)
        ax.set_title(f"{name}: min w " + (f"{100 * w_min:.1f} % T" if np.isfinite(w_min) else "none on this grid"), fontsize=9)
        ax.set_xlabel("φ_on (cycles)")
    axes[0][0].set_ylabel("w (s)")
    _set_round_ticks(axes[0][0], "y", wm.w.min(), wm.w.max(), 5)
    fig.colorbar(im, ax=axes[0].tolist(), label="N_fall / cycles", shrink=0.9)
    from matplotlib.lines import Line2D

    keys = [Line2D([], [], color="k", lw=1.2, label="linear prediction |λ| = 1"),
            Line2D([], [], color="k", lw=1.2, ls=":", label="double support of x_r"),
            Line2D([], [], ls="none", marker="o", mfc="w", mec="0.5", ms=5, label="walks, but off x_r (dist ≥ 0.05)")]
    fig.legend(handles=keys, loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10)
    return fig


def _step(a):
    return float(a[1] - a[0]) if len(a) > 1 else 1.0


def figure11_gain_map(study, title="figure 11: unstable (Pa, Pk, Ph) stabilized"):
    """One 3-D panel per controller of a GainStudy: grey dots, the cells where continuous PD is
    unstable; coloured circles, those the controller stabilized, by dist(x, x_r) (blue < 0.05,
    green 0.05-0.1, red > 0.1); black crosses, cells the linear prediction calls stable."""
    plt = _plt()
    names = list(study.results)
    # no constrained layout: it clips the z labels of 3-D axes
    fig = plt.figure(figsize=(4.4 * len(names), 4.8))
    G = study.gains
    for i, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), i + 1, projection="3d")
        ax.set_box_aspect(None, zoom=0.85)
        res = study.results[name]
        ax.scatter(*G.T, s=4, c="0.75", depthshade=False)
        st = res["survived"]
        d = res["dist"]
        lo, hi = study.settings.get("dist_classes", (0.05, 0.1))
        for mask, color in ((st & (d < lo), "tab:blue"), (st & (d >= lo) & (d < hi), "tab:green"),
                            (st & (d >= hi), "tab:red")):
            if mask.any():
                ax.scatter(*G[mask].T, s=30, c=color, depthshade=False)
        pred = np.nan_to_num(res["predicted"], nan=np.inf) < 1.0
        if pred.any():
            ax.scatter(*G[pred].T, s=14, c="k", marker="x", depthshade=False)
        for axis, col, name_ in (("x", 0, "Pa"), ("y", 1, "Pk"), ("z", 2, "Ph")):
            ticks = round_ticks(G[:, col].min(), G[:, col].max(), 4)
            getattr(ax, f"set_{axis}ticks")(ticks, [fmt_number(v) for v in ticks], fontsize=7)
            getattr(ax, f"set_{axis}label")(name_, fontsize=8)
        ax.set_title(f"{name}: {int(st.sum())}/{len(G)} stabilized", fontsize=9)
    from matplotlib.lines import Line2D

    lo, hi = study.settings.get("dist_classes", (0.05, 0.1))
    keys = [Line2D([], [], ls="none", marker="o", color="0.75", ms=3, label="continuous PD unstable"),
            Line2D([], [], ls="none", marker="o", color="tab:blue", ms=6, label=f"stabilized, dist < {fmt_number(lo)}"),
            Line2D([], [], ls="none", marker="o", color="tab:green", ms=6,
                   label=f"stabilized, {fmt_number(lo)} ≤ dist < {fmt_number(hi)}"),
            Line2D([], [], ls="none", marker="o", color="tab:red", ms=6, label=f"stabilized, dist ≥ {fmt_number(hi)}"),
            Line2D([], [], ls="none", marker="x", color="k", ms=6, label="linear prediction: stable")]
    fig.legend(handles=keys, loc="lower center", ncols=5, fontsize=8, frameon=False)
    fig.subplots_adjust(left=0.01, right=0.97, bottom=0.1, top=0.88, wspace=0.12)
    fig.suptitle(title, fontsize=10)
    return fig


# --- animation ---------------------------------------------------------------------------

@dataclass
class Animation:
    """What ``animate`` wrote: ``path``; ``t``, the time (s) of each frame; ``on``, whether the
    intermittent controller acts in each frame (None without a law); ``size``, (width, height)
    in pixels; ``indicator_box``, (left, top, right, bottom) pixels of the inside of the
    "controller on" lamp (green while on, white while off; None without a law)."""

    path: str
    t: np.ndarray
    on: np.ndarray | None
    size: tuple
    indicator_box: tuple | None

    @property
    def n_frames(self) -> int:
        return len(self.t)


_MAX_FRAMES = 20000


def _positive(v, name: str) -> float:
    if isinstance(v, (bool, str, bytes)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a positive number, got {v!r}")
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a positive finite number, got {v!r}")
    return float(v)


def _samples(result):
    """(t, x) of a SimulationResult, an IntermittentRun (its .result) or anything with t and x."""
    if hasattr(result, "result") and not hasattr(result, "x"):
        result = result.result
    if not (hasattr(result, "t") and hasattr(result, "x")):
        raise ValueError(f"result must be a SimulationResult (flexgait.simulate) or an IntermittentRun, got "
                         f"{type(result).__name__}")
    try:
        t = np.asarray(result.t, dtype=float)
        x = np.asarray(result.x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("result: t and x must be arrays of numbers") from None
    if t.ndim != 1 or len(t) == 0:
        raise ValueError(f"result has no samples (t has shape {t.shape})")
    if x.shape != (len(t), 18):
        raise ValueError(f"result.x must have shape ({len(t)}, 18) to match result.t, got {x.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("result.t has non-finite times")
    if np.any(np.diff(t) < 0):
        raise ValueError("result.t must be sorted")
    bad = ~np.all(np.isfinite(x), axis=1)
    if bad.any():
        raise ValueError(f"result.x has non-finite states (NaN or inf), first at t = {t[np.argmax(bad)]:.6g} s")
    return t, x


def _output(path):
    """(path, kind "gif" | "mp4", ffmpeg executable or None), checked before any frame is drawn."""
    try:
        path = os.fspath(path)
    except TypeError:
        raise ValueError(f"path must be a file path, got {type(path).__name__}") from None
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"path {path!r}: the animation is written as .gif (Pillow) or .mp4 (ffmpeg); got suffix "
                         f"{suffix or 'none'!r}")
    ffmpeg = None
    if suffix == ".mp4":
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg is None:
            raise ValueError(f"path {path!r}: writing MP4 needs ffmpeg on PATH, and there is none; install ffmpeg or "
                             "write a .gif")
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"path {path!r} is a folder, not a file")
    if not os.path.isdir(folder):
        raise ValueError(f"path {path!r}: its folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise ValueError(f"path {path!r} is not writable")
    return path, suffix[1:], ffmpeg


def animate(model, result, path, *, fps: float = 25.0, law=None, speed: float = 1.0, t_range=None,
            size=(640, 360), grf_scale: float | None = None, title: str = "", progress=None) -> Animation:
    """Writes a stick-figure animation of ``result`` (a SimulationResult from flexgait.simulate,
    or an IntermittentRun) to ``path``: .gif through Pillow, .mp4 through ffmpeg (on PATH).

    Frames every ``speed / fps`` seconds of simulated time (``speed`` 1: real time, 0.5: slow
    motion) over ``t_range`` (default: the whole result), the states interpolated linearly from
    the result's time grid (CVODE's need not be uniform). Each frame: the body (blue: left limb,
    red: right), the ground with marks every 0.1 m (labels every metre), the ground reaction
    force at each loaded contact point as an arrow (``grf_scale`` m per N; default: the body
    weight as 0.4 m), the time, and the camera centred on the hip. With ``law`` (an
    IntermittentLaw, flexgait.intermittent.SMC or LCC, or any law with ``in_window``), a lamp
    at the top right is green while U_int acts and a strip at the bottom shows the on-periods
    with the frame's time. ``size``: (width, height) of the frames in pixels (an MP4 pads odd
    sides by one: H.264 wants even ones). ``progress``: None or a callable, called as
    progress(frames done, frames) after each frame (a progress bar). Returns an Animation.

    A bad argument (empty result, non-finite states, fps or speed not > 0, a path not .gif or
    .mp4, .mp4 without ffmpeg, a folder that does not exist or cannot be written) is a
    ValueError naming it, raised before any frame is drawn."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyArrowPatch, Rectangle

    t_all, x_all = _samples(result)
    fps = _positive(fps, "fps")
    speed = _positive(speed, "speed")
    if progress is not None and not callable(progress):
        raise ValueError(f"progress must be None or a callable, got {type(progress).__name__}")
    if law is not None and not callable(getattr(law, "in_window", None)):
        raise ValueError(f"law must be an intermittent law with in_window (flexgait.intermittent.SMC or LCC), got "
                         f"{type(law).__name__}")
    try:
        w_px, h_px = (int(v) for v in size)
    except (TypeError, ValueError):
        raise ValueError(f"size must be (width, height) in pixels, got {size!r}") from None
    if not (32 <= w_px <= 4096 and 32 <= h_px <= 4096):
        raise ValueError(f"size must be between 32 and 4096 pixels each way, got {size!r}")
    if t_range is None:
        t0, t1 = float(t_all[0]), float(t_all[-1])
    else:
        try:
            t0, t1 = (float(v) for v in t_range)
        except (TypeError, ValueError):
            raise ValueError(f"t_range must be (start, end) in seconds, got {t_range!r}") from None
        if not (t_all[0] <= t0 <= t1 <= t_all[-1]):
            raise ValueError(f"t_range must lie inside the result's times [{t_all[0]:g}, {t_all[-1]:g}] s with start <= "
                             f"end, got {t_range!r}")
    if grf_scale is None:
        grf_scale = 0.4 / float(model.body_weight)
    grf_scale = _positive(grf_scale, "grf_scale")
    dt = speed / fps
    n = int(math.floor((t1 - t0) / dt + 1e-9)) + 1
    if n > _MAX_FRAMES:
        raise ValueError(f"{n} frames is more than {_MAX_FRAMES}: lower fps, raise speed or animate a t_range")
    path, kind, ffmpeg = _output(path)
    if kind == "gif" and fps > 100:
        raise ValueError(f"fps must be <= 100 for a GIF (its frame delay counts hundredths of a second), got {fps:g}")

    tf = t0 + dt * np.arange(n)
    xf = np.column_stack([np.interp(tf, t_all, x_all[:, k]) for k in range(18)])
    pts = _core.body_points(model, xf[:, :9])
    F = _core.contact_forces(model, xf[:, :9], xf[:, 9:])  # (n, 4, 2)
    contact = ("heel_left", "toe_left", "heel_right", "toe_right")  # the order of contact_forces
    on = np.asarray(law.in_window(tf), dtype=bool) if law is not None else None

    dpi = 100
    k = max(0.5, min(w_px / 640, h_px / 360))  # text and lines keep their share of a smaller frame
    fig = Figure(figsize=(w_px / dpi, h_px / dpi), dpi=dpi)  # not pyplot's: nothing to close, no global state
    canvas = FigureCanvasAgg(fig)
    strip = 0.07 if law is not None else 0.0
    ax = fig.add_axes((0.0, strip, 1.0, 1.0 - strip))
    ax.set_axis_off()
    y_lo, y_hi = -0.18, 1.55
    # equal scales in x and y: the view's width follows from the axes' shape in pixels
    half_width = 0.5 * (y_hi - y_lo) * w_px / (h_px * (1.0 - strip))
    ax.set_ylim(y_lo, y_hi)
    xs_all = np.concatenate([v[:, 0] for v in pts.values()])
    g0, g1 = math.floor(xs_all.min() - half_width) - 1, math.ceil(xs_all.max() + half_width) + 1
    ax.plot([g0, g1], [0.0, 0.0], color="k", lw=1.0 * k)
    marks = np.arange(math.floor(g0 * 10), math.ceil(g1 * 10) + 1) / 10.0
    ax.add_collection(LineCollection([((m, 0.0), (m, -0.03 if round(m * 10) % 10 else -0.06)) for m in marks],
                                     colors="0.4", linewidths=0.6))
    for m in range(g0, g1 + 1):
        ax.text(m, -0.08, f"{m} m", ha="center", va="top", fontsize=7 * k, color="0.4", clip_on=True)
    hat, = ax.plot([], [], color="0.15", lw=3.0 * k, solid_capstyle="round")
    limbs = {side: ax.plot([], [], color=c, lw=2.0 * k, solid_joinstyle="round")[0] for side, c in _LIMB_COLOR.items()}
    arrows = []
    for _ in contact:
        a = FancyArrowPatch((0, 0), (0, 0), arrowstyle="-|>", mutation_scale=10 * k, color=_GRF_COLOR, lw=1.6 * k)
        ax.add_patch(a)
        arrows.append(a)
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, ha="left", va="top", fontsize=10 * k, family="monospace")
    ax.text(0.02, 0.87, f"arrows: GRF ({fmt_number(round(100 * grf_scale * float(model.body_weight)))} cm = body weight)",
            transform=ax.transAxes, ha="left", va="top", fontsize=7 * k, color=_GRF_COLOR)
    if title:
        ax.text(0.5, 0.96, title, transform=ax.transAxes, ha="center", va="top", fontsize=9 * k)
    lamp = cursor = None
    if law is not None:
        lamp = Rectangle((0.93, 0.86), 0.045, 0.08, transform=ax.transAxes, facecolor="w", edgecolor="0.3", lw=1.0 * k)
        ax.add_patch(lamp)
        ax.text(0.92, 0.90, "U_int", transform=ax.transAxes, ha="right", va="center", fontsize=9 * k)
        tl = fig.add_axes((0.02, 0.015, 0.96, strip - 0.025))
        tl.set_xlim(t0, t1 if t1 > t0 else t0 + dt)
        tl.set_ylim(0, 1)
        tl.set_xticks([])
        tl.set_yticks([])
        ts = np.linspace(t0, max(t1, t0 + dt), 4000)
        tl.fill_between(ts, 0, 1, where=np.asarray(law.in_window(ts), dtype=bool), color="tab:green", lw=0, step="mid")
        cursor = tl.axvline(t0, color="k", lw=1.5 * k)
    ax.set_xlim(-half_width, half_width)

    frames, proc, box = [], None, None
    if kind == "mp4":
        even_w, even_h = w_px + w_px % 2, h_px + h_px % 2  # H.264 in yuv420p wants even sides
        cmd = [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w_px}x{h_px}",
               "-r", f"{fps:g}", "-i", "-", "-vf", f"pad={even_w}:{even_h}", "-pix_fmt", "yuv420p", "-vcodec",
               "libx264", path]
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for i in range(n):
            p = {k: v[i] for k, v in pts.items()}
            hat.set_data(*np.array([p["hat_top"], p["hip"]]).T)
            for side, line in limbs.items():
                line.set_data(*np.array(_limb_chain(p, side)).T)
            for a, name, f in zip(arrows, contact, F[i]):
                a.set_visible(bool(np.hypot(*f) > 1.0))
                a.set_positions(tuple(p[name]), tuple(p[name] + grf_scale * f))
            cx = float(p["hip"][0])
            ax.set_xlim(cx - half_width, cx + half_width)
            clock.set_text(f"t = {tf[i]:.3f} s")
            if lamp is not None:
                lamp.set_facecolor("tab:green" if on[i] else "w")
                cursor.set_xdata([tf[i], tf[i]])
            canvas.draw()
            rgb = np.asarray(canvas.buffer_rgba())[:, :, :3]
            if box is None and lamp is not None:
                bb = lamp.get_window_extent()
                H = rgb.shape[0]
                inset = 3  # pixels: stay off the lamp's edge line and its antialiasing
                box = (int(math.ceil(bb.x0)) + inset, int(math.ceil(H - bb.y1)) + inset,
                       int(math.floor(bb.x1)) - inset, int(math.floor(H - bb.y0)) - inset)
            if proc is not None:
                try:
                    proc.stdin.write(np.ascontiguousarray(rgb).tobytes())
                except BrokenPipeError:  # ffmpeg stopped early; its own message says why
                    break
            else:
                from PIL import Image

                # the fast octree palette: Pillow's default median cut takes most of the time
                frames.append(Image.fromarray(np.array(rgb)).quantize(256, method=Image.Quantize.FASTOCTREE))
            if progress is not None:
                progress(i + 1, n)
        size_px = (rgb.shape[1], rgb.shape[0])
        if proc is not None:
            try:
                proc.stdin.close()
            except BrokenPipeError:
                pass
            err = proc.stderr.read().decode(errors="replace")
            if proc.wait() != 0:
                raise ValueError(f"ffmpeg could not write {path!r}: {err.strip()}")
        else:
            try:
                frames[0].save(path, save_all=True, append_images=frames[1:], duration=1000.0 / fps, loop=0)
            except OSError as err:
                raise ValueError(f"cannot write the animation to {path!r}: {err}") from None
    finally:
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()
    return Animation(path, tf, on, size_px, box)
