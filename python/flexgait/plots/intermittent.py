"""The intermittent-control figures: a controller's run with its on-periods (figures 8 and 9),
the (phi_on, w) map (figure 10) and the unstable gains each controller stabilizes (figure 11)."""

from __future__ import annotations

import math
import os

import numpy as np

from .style import fmt_number, gains_text, pyplot, round_ticks, set_round_ticks, shade_phases

__all__ = ["intermittent_trace_figure", "figure8_smc", "figure9_lcc", "figure10_window_map", "figure11_gain_map"]


def intermittent_trace_figure(trace, title=None):
    """One intermittent-control run from the paper's start (figures 8 and 9): HAT tilt and rate
    errors, the c1..c3 coefficients on the continuous-PD Floquet basis (line: continuous; dots:
    stroboscopic, t = kT), the vertical GRF of each foot, and the on-periods of U_int (bottom
    trace). Grey bands: double support of x_r; a fall ends the traces at a red cross."""
    plt = pyplot()
    tr = trace
    fig, axes = plt.subplots(7, 1, figsize=(8, 11), sharex=True, layout="constrained",
                             gridspec_kw={"height_ratios": [1, 1, 1, 1, 1, 1.2, 0.4]})
    T, t = tr.period, tr.t
    rows = [(tr.err[:, 0], "θ̃ (rad)"), (tr.err[:, 9], "θ̃' (rad/s)")]
    rows += [(tr.c[:, k], f"c{k + 1} (λ={abs(tr.multipliers[k]):.2f})") for k in range(tr.c.shape[1])]
    for ax, (y, label) in zip(axes[:5], rows):
        shade_phases(ax, tr.double_support, t[-1], T)
        ax.plot(t, y, lw=0.8, color="k")
        ax.set_ylabel(label, fontsize=8)
    for k, ax in enumerate(axes[2:5]):
        ax.plot(t[tr.strobe], tr.c[tr.strobe, k], "o", color="tab:red", ms=3)
    ax = axes[5]
    shade_phases(ax, tr.double_support, t[-1], T)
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
    """Figure 8 (SMC) from an flexgait.experiments.trace of "SMC-onset" or "SMC-phase"."""
    return intermittent_trace_figure(trace, title or f"figure 8 ({trace.name})")


def figure9_lcc(trace, title=None):
    """Figure 9 (LCC) from an flexgait.experiments.trace of "LCC"."""
    return intermittent_trace_figure(trace, title or "figure 9 (LCC)")


def figure10_window_map(study, title="figure 10: N_fall / cycles over (φ_on, w)"):
    """One panel per controller of a WindowStudy: N_fall / cycles (red 0 to blue 1), dots on the
    cells that walk but end off x_r (dist >= 0.05: on another cycle), the linear prediction's
    stability boundary (max multiplier = 1, black contour) and the double-support phases of x_r
    (dotted boxes; the windows repeat every half cycle, so both count)."""
    plt = pyplot()
    wm = study.map
    names = list(wm.ratio)
    fig, axes = plt.subplots(1, len(names), figsize=(4.0 * len(names) + 1.6, 4.4), squeeze=False, sharey=True,
                             layout="constrained")
    im = None
    for ax, name in zip(axes[0], names):
        im = ax.pcolormesh(wm.phi_on, wm.w, wm.ratio[name].T, vmin=0, vmax=1, cmap="RdBu", shading="nearest")
        off = (wm.ratio[name] >= 1.0) & ~study.ends_near(name)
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
        set_round_ticks(ax, "x", max(lo, 0.0), min(hi, 1.0), 5)
        w_min = study.min_w_fraction(name)
        ax.set_title(f"{name}: min w " + (f"{100 * w_min:.1f} % T" if np.isfinite(w_min) else "none on this grid"), fontsize=9)
        ax.set_xlabel("φ_on (cycles)")
    axes[0][0].set_ylabel("w (s)")
    set_round_ticks(axes[0][0], "y", wm.w.min(), wm.w.max(), 5)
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
    plt = pyplot()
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


