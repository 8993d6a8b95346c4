"""Figures of one gait cycle: stick pictures (figure 2), joint angles against the normative
curves, ground reaction forces with double support shaded, the HAT motion, and gaits compared."""

from __future__ import annotations

import math
import os

import numpy as np

from .. import _core
from ..gait.measures import feet_loaded, mask_intervals
from ..core.checks import count
from .style import GRF_COLOR, LIMB, LIMB_COLOR, limb_chain, pyplot, round_ticks, save_figure, set_round_ticks, shade

__all__ = ["double_support_intervals", "stick_figure", "joint_angles", "ground_reaction", "hat_motion",
           "save_reference_figures", "compare_gaits"]


def double_support_intervals(model, t, x):
    """(start, end) times where both feet carry load (flexgait.gait.measures.feet_loaded), from sampled states."""
    return mask_intervals(t, feet_loaded(model, x[:, :9], x[:, 9:]).all(axis=1))


def stick_figure(model, t, x, every: int = 1, ax=None, title: str = ""):
    """Stick pictures of the body at the sampled states (figure 2 of the paper)."""
    plt = pyplot()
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
        for side, color in LIMB_COLOR.items():
            ax.plot(*np.array(limb_chain(p, side)).T, color=color, lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or "figure 2: stick pictures (blue: left limb, red: right)")
    return fig




def joint_angles(t, q, normative=None, intervals=(), title="joint angles"):
    """Ankle, knee and hip angles of both limbs (deg); ``normative`` = (phase, {joint: rad})
    overlays samples (e.g. the shared normative curves) at phase * T."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True, layout="constrained")
    names = ("ankle dorsiflexion", "knee flexion", "hip flexion (re HAT)")
    T = t[-1] - t[0] if len(t) > 1 else 1.0
    for k, ax in enumerate(axes):
        shade(ax, intervals)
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
    plt = pyplot()
    F = _core.contact_forces(model, x[:, :9], x[:, 9:])
    iv = double_support_intervals(model, t, x)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True, layout="constrained")
    for ax, comp, label in ((axes[0], 1, "vertical"), (axes[1], 0, "horizontal")):
        shade(ax, iv)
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
    plt = pyplot()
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
    plt = pyplot()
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
# gaits one compare_gaits figure holds (a command checks its list against it before any work)
MAX_GAITS = len(_GAIT_COLORS)


def compare_gaits(model, cycles: dict, normative=None, samples: int = 400,
                  title: str = "gaits side by side: one cycle of x_r, left limb"):
    """One figure comparing reference cycles x_r (``{name: ReferenceCycle}``) against measured
    walking: ankle, knee and hip of the left limb over the normative mean ± 1 SD (``normative``:
    a CSV in the layout of ``gait.NORMATIVE_DATA``, which is the default; the hip's SD combines
    hip flexion's and pelvic tilt's as independent), the left foot's
    vertical and fore–aft GRF (BW) over the typical two-hump pattern of
    ``flexgait.design.optimize.typical_grf`` (a template, not data) and the realism targets' bands, the
    HAT centre of mass's height about its mean (cm), and stick pictures of each gait."""
    from ..design.optimize import typical_grf
    from ..gait.files import read_normative_csv, read_normative_sd
    from ..gait.registry import NORMATIVE_DATA

    plt = pyplot()
    if not cycles:
        raise ValueError("cycles must name at least one reference cycle")
    if len(cycles) > len(_GAIT_COLORS):
        raise ValueError(f"at most {len(_GAIT_COLORS)} gaits fit one figure, got {len(cycles)}")
    samples = count(samples, "samples", 2)
    phase_n, mean = read_normative_csv(normative or NORMATIVE_DATA)
    _, sd = read_normative_sd(normative or NORMATIVE_DATA)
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


