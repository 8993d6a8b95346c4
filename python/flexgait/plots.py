"""Figures like the paper's: stick pictures of a cycle (figure 2), joint angles, ground
reaction forces with the double-support phases shaded, and the HAT motion. Each function
returns its matplotlib Figure; ``save_reference_figures`` writes them all to a folder."""

from __future__ import annotations

import os

import numpy as np

from . import _core

_LIMB = {"left": ("ankle_left", "knee_left", "hip_left", "heel_left", "toe_left"),
         "right": ("ankle_right", "knee_right", "hip_right", "heel_right", "toe_right")}


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def double_support_intervals(model, t, x):
    """(start, end) times where both feet carry load, from sampled states."""
    F = _core.contact_forces(model, x[:, :9], x[:, 9:])
    left = F[:, 0, 1] + F[:, 1, 1] > 0
    right = F[:, 2, 1] + F[:, 3, 1] > 0
    both = left & right
    out, start = [], None
    for ti, b in zip(t, both):
        if b and start is None:
            start = ti
        if not b and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def stick_figure(model, t, x, every: int = 1, ax=None, title: str = ""):
    """Stick pictures of the body at the sampled states (figure 2 of the paper)."""
    plt = _plt()
    if ax is None:
        fig, ax = plt.subplots(figsize=(10, 3.2))
    else:
        fig = ax.figure
    pts = _core.body_points(model, x[::every, :9])
    for i in range(len(pts["hip"])):
        p = {k: v[i] for k, v in pts.items()}
        ax.plot(*np.array([p["hat_top"], p["hip"]]).T, color="0.2", lw=1.2)
        for side, color in (("left", "tab:blue"), ("right", "tab:red")):
            chain = [p["hip"], p["knee_" + side], p["ankle_" + side], p["heel_" + side], p["toe_" + side], p["ankle_" + side]]
            ax.plot(*np.array(chain).T, color=color, lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or "stick pictures (blue: left limb, red: right)")
    fig.tight_layout()
    return fig


def _shade(ax, intervals):
    for a, b in intervals:
        ax.axvspan(a, b, color="0.85", lw=0)


def joint_angles(t, q, normative=None, intervals=(), title="joint angles"):
    """Ankle, knee and hip angles of both limbs (deg); ``normative`` = (phase, {joint: rad})
    overlays samples (e.g. the shared normative curves) at phase * T."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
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
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


def ground_reaction(model, t, x, title="ground reaction forces"):
    """Vertical and horizontal GRF of each foot (N), double-support phases shaded."""
    plt = _plt()
    F = _core.contact_forces(model, x[:, :9], x[:, 9:])
    iv = double_support_intervals(model, t, x)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for ax, comp, label in ((axes[0], 1, "vertical"), (axes[1], 0, "horizontal")):
        _shade(ax, iv)
        ax.plot(t, F[:, 0, comp] + F[:, 1, comp], color="tab:blue", label="left foot")
        ax.plot(t, F[:, 2, comp] + F[:, 3, comp], color="tab:red", label="right foot")
        ax.set_ylabel(f"{label} GRF (N)")
    axes[0].axhline(model.body_weight, color="k", lw=0.6, ls="--")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title + " (grey: double support; dashed: body weight)")
    fig.tight_layout()
    return fig


def hat_motion(t, q, title="HAT motion"):
    """HAT tilt theta (deg), x and y of its centre of mass (m)."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    axes[0].plot(t, np.degrees(q[:, 0]))
    axes[0].set_ylabel("theta (deg)")
    axes[1].plot(t, q[:, 1])
    axes[1].set_ylabel("x (m)")
    axes[2].plot(t, q[:, 2])
    axes[2].set_ylabel("y (m)")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


def save_reference_figures(model, cycle, folder, normative=None, samples: int = 400) -> list[str]:
    """Writes the four figures of one cycle of x_r to ``folder``; returns the file paths."""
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


def stability_map_sections(smap, pk_indices=None, title="maximum Floquet multiplier"):
    """Pa-Ph cross-sections of a StabilityMap at several Pk (figure 3): colour = max |lambda|
    inside the stable region, white where unstable."""
    plt = _plt()
    ks = list(range(0, len(smap.Pk), max(1, len(smap.Pk) // 4)))[:4] if pk_indices is None else list(pk_indices)
    fig, axes = plt.subplots(1, len(ks), figsize=(3.2 * len(ks) + 1, 3.4), squeeze=False)
    vals = np.ma.masked_where(smap.max_multiplier >= 1.0, smap.max_multiplier)
    im = None
    for ax, k in zip(axes[0], ks):
        im = ax.pcolormesh(smap.Pa, smap.Ph, vals[:, k, :].T, vmin=0.5, vmax=1.0, cmap="RdYlBu_r", shading="nearest")
        ax.set_title(f"Pk = {smap.Pk[k]:g}")
        ax.set_xlabel("Pa (N m/rad)")
    axes[0][0].set_ylabel("Ph (N m/rad)")
    fig.colorbar(im, ax=axes[0].tolist(), label="max |multiplier| (white: unstable)")
    fig.suptitle(title)
    return fig


def root_locus_plot(locus, title="root locus of the Floquet multipliers"):
    """Multipliers in the complex plane along the gain path (figure 4): circles at the start,
    diamonds at the end, the unit circle."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(th), np.sin(th), "k-", lw=0.6)
    M = locus.multipliers
    for j in range(M.shape[1]):
        ax.plot(M[:, j].real, M[:, j].imag, lw=0.8)
    ax.plot(M[0].real, M[0].imag, "o", mfc="none", mec="k", label=f"P = {tuple(np.round(locus.gains[0]))}")
    ax.plot(M[-1].real, M[-1].imag, "D", mfc="none", mec="tab:red", label=f"P = {tuple(np.round(locus.gains[-1]))}")
    lim = min(3.0, max(1.5, np.abs(M[:, [j for j in range(M.shape[1]) if j != locus.unit_column]]).max() * 1.05))
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("Re")
    ax.set_ylabel("Im")
    ax.legend(fontsize=8)
    ax.set_title(title)
    return fig


def eigenvector_phase_plot(phases, vectors, title="dominant Floquet vectors against phi0"):
    """Components of the dominant real-basis vectors against the initial phase (figure 5)."""
    plt = _plt()
    from . import STATES

    n = vectors.shape[1]
    fig, axes = plt.subplots(1, n, figsize=(3.4 * n, 4.2), squeeze=False)
    for k, ax in enumerate(axes[0]):
        im = ax.imshow(vectors[:, k, :].T, aspect="auto", origin="lower", cmap="coolwarm", vmin=-1, vmax=1,
                       extent=(phases[0], phases[-1] + (phases[1] - phases[0] if len(phases) > 1 else 1), -0.5, 17.5))
        ax.set_yticks(range(18))
        ax.set_yticklabels(STATES, fontsize=6)
        ax.set_xlabel("phi0")
        ax.set_title(f"mode {k + 1}")
    fig.colorbar(im, ax=axes[0].tolist())
    fig.suptitle(title)
    return fig


def coefficient_trace_plot(t, c, strobe, n_modes=3, title="error on the Floquet basis"):
    """c-coefficients of a perturbed run with the stroboscopic samples every T (figure 6)."""
    plt = _plt()
    fig, axes = plt.subplots(n_modes, 1, figsize=(7, 2 * n_modes), sharex=True)
    for k, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(t, c[:, k], lw=0.8)
        ax.plot(t[strobe], c[strobe, k], "o", color="tab:red", ms=4)
        ax.set_ylabel(f"c{k + 1}")
    np.atleast_1d(axes)[-1].set_xlabel("t (s)")
    np.atleast_1d(axes)[0].set_title(title)
    fig.tight_layout()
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
    fig, axes = plt.subplots(7, 1, figsize=(8, 11), sharex=True,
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
    fig.suptitle(f"{head}: P = {tr.P:g}, P+ = {s['P_plus']:g}, D+ = {s['D_plus']:g}, φ_on = {s['phi_on']:g}, "
                 f"w = {s['w']:g} s — {tr.outcome()}", fontsize=9)
    fig.tight_layout()
    return fig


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
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names) + 1, 4), squeeze=False)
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
        w_min = study.min_w_fraction(name)
        ax.set_title(f"{name}: min w " + (f"{100 * w_min:.1f} % T" if np.isfinite(w_min) else "none on this grid"), fontsize=9)
        ax.set_xlabel("φ_on (cycles)")
    axes[0][0].set_ylabel("w (s)")
    fig.colorbar(im, ax=axes[0].tolist(), label="N_fall / cycles (black: linear prediction |λ| = 1)")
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
    fig = plt.figure(figsize=(4.4 * len(names), 4.4))
    G = study.gains
    for i, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), i + 1, projection="3d")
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
        ax.set_xlabel("Pa", fontsize=8)
        ax.set_ylabel("Pk", fontsize=8)
        ax.set_zlabel("Ph", fontsize=8)
        ax.set_title(f"{name}: {int(st.sum())}/{len(G)} stabilized", fontsize=9)
    fig.suptitle(title, fontsize=10)
    return fig
