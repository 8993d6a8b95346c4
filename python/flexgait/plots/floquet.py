"""The Floquet figures: the stability map's sections (figure 3), the root locus with its
crossings marked (figure 4), the dominant Floquet vectors against phi0 (figure 5) and a run's
error on the Floquet basis (figure 6), and the bifurcation diagram of a continuation."""

from __future__ import annotations

import math
import os

import numpy as np

from ..core.names import STATES
from .style import fmt_number, gains_text, pyplot, round_ticks, set_round_ticks

__all__ = ["stability_map_sections", "locus_marks", "root_locus_plot", "eigenvector_phase_plot",
           "coefficient_trace_plot", "bifurcation_diagram"]


def _default_sections(n: int, k: int = 4) -> list[int]:
    """Up to ``k`` indices spread over 0..n-1, both ends included."""
    return sorted({int(round(v)) for v in np.linspace(0, n - 1, min(k, n))})


def stability_map_sections(smap, pk_indices=None, title="figure 3: maximum Floquet multiplier over (Pa, Ph)"):
    """Pa-Ph cross-sections of a StabilityMap at several Pk (figure 3): colour = max |lambda|
    inside the stable region, white where unstable. Default sections: four Pk spread over the
    grid, its ends included."""
    plt = pyplot()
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
        set_round_ticks(ax, "x", smap.Pa.min(), smap.Pa.max(), 4)
        if vals[:, k, :].mask.all():
            ax.text(0.5, 0.5, "no stable cell", transform=ax.transAxes, ha="center", va="center", fontsize=9,
                    color="0.4")
    set_round_ticks(axes[0][0], "y", smap.Ph.min(), smap.Ph.max(), 5)
    axes[0][0].set_ylabel("Ph (N m/rad)")
    fig.colorbar(im, ax=axes[0].tolist(), label="max |multiplier|\n(white: unstable)", shrink=0.9)
    fig.suptitle(title, fontsize=11)
    return fig


_EVENT_KIND = {"neimark_sacker": ("Neimark–Sacker", "s"), "transcritical": ("transcritical (+1)", "^"),
               "pitchfork": ("pitchfork (+1)", "v"), "flip": ("flip (−1)", "P"), "collision": ("collision", "X"),
               "stability": ("unit circle", "*")}


def locus_marks(locus) -> list[dict]:
    """The events of a RootLocus as they are marked on figure 4, placed by their fields
    (floquet.LocusEvent: the crossing multiplier and its direction; the classification is
    root_locus's, not redone here). Each mark has the ``event`` (None for a mark of its own,
    below), its p, gains, kind and direction, ``points`` (where in the complex plane: a pair's
    two crossing multipliers on the unit circle, a real crossing's -1 or +1, a collision's two
    real multipliers), ``stability`` ("lost" or "regained" where the largest multiplier crosses
    1 along the path, in the order of p; else None) and ``label`` (the text on the figure). A
    change of stability no event accounts for gets a mark of its own, kind "stability"."""
    p = np.asarray(locus.p, dtype=float)
    M = np.asarray(locus.multipliers)
    others = [j for j in range(M.shape[1]) if j != locus.unit_column]
    mm = locus.max_multiplier()
    changes = []  # (interval index, "lost" | "regained")
    for i in range(1, len(p)):
        if (mm[i - 1] < 1.0) != (mm[i] < 1.0):
            changes.append((i, "lost" if mm[i - 1] < 1.0 else "regained"))
    out = []
    for e in locus.events:
        i = e.samples[1]
        pts = [e.multiplier]
        if e.kind == "neimark_sacker":  # a real matrix's multipliers cross in conjugate pairs
            pts.append(e.multiplier.conjugate())
        elif e.partner is not None:
            pts.append(e.partner)
        mark = {"event": e, "p": e.p, "gains": np.asarray(e.gains), "kind": e.kind, "direction": e.direction,
                "points": np.array(pts, dtype=complex), "stability": None}
        for ci, what in changes:
            if ci == i and e.direction == ("out" if what == "lost" else "in"):
                mark["stability"] = what
                changes.remove((ci, what))
                break
        # where along the path, in steps of the grid: the order of the marks with those below
        mark["_at"] = i - 1 + ((e.p - p[i - 1]) / (p[i] - p[i - 1]) if p[i] != p[i - 1] else 0.0)
        out.append(mark)
    for i, what in changes:
        # no event of the locus explains this change (a crossing lost in the tracking): mark it anyway
        s = (1.0 - mm[i - 1]) / (mm[i] - mm[i - 1])
        j = max(others, key=lambda c: abs(M[i if what == "lost" else i - 1, c]))
        z = M[i if what == "lost" else i - 1, j]
        out.append({"event": None, "p": p[i - 1] + s * (p[i] - p[i - 1]), "kind": "stability", "direction": None,
                    "gains": locus.gains[i - 1] + s * (locus.gains[i] - locus.gains[i - 1]),
                    "points": np.array([z / abs(z)], dtype=complex), "stability": what, "_at": i - 1 + s})
    out.sort(key=lambda m: m["_at"])
    for k, m in enumerate(out, 1):
        del m["_at"]
        e = m["event"]
        text = f"{k}. {gains_text(m['gains'])}: "
        if e is None:
            text += "the largest multiplier crosses 1"
        else:
            text += f"{_EVENT_KIND.get(e.kind, (e.kind, 'o'))[0]}, {e.detail()}"
            text += f", {e.mode} mode" if e.mode else ""
        if m["stability"]:
            text += f" — stability {m['stability']}"
        m["label"] = text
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
    plt = pyplot()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 6.2), layout="constrained", gridspec_kw={"width_ratios": [1, 1.15]})
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(th), np.sin(th), "k-", lw=0.6)
    M = np.asarray(locus.multipliers)
    for j in range(M.shape[1]):
        ax.plot(M[:, j].real, M[:, j].imag, lw=0.8, color="0.55" if j == locus.unit_column else None)
    ax.plot(M[0].real, M[0].imag, "o", mfc="none", mec="k", label=f"start: {gains_text(locus.gains[0])}")
    ax.plot(M[-1].real, M[-1].imag, "D", mfc="none", mec="tab:red", label=f"end: {gains_text(locus.gains[-1])}")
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
    set_round_ticks(ax2, "x", xs.min(), xs.max(), 7)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", fontsize=7.5, ncols=1 if len(labels) <= 10 else 2,
               frameon=False)
    fig.suptitle(title, fontsize=11)
    return fig


def eigenvector_phase_plot(phases, vectors, title="figure 5: dominant Floquet vectors against φ0"):
    """Components of the dominant real-basis vectors against the initial phase (figure 5)."""
    plt = pyplot()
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
        set_round_ticks(ax, "x", phases[0], phases[-1] + step, 5)
    axes[0][0].set_yticks(range(18), STATES, fontsize=6.5)
    fig.colorbar(im, ax=axes[0].tolist(), label="component", shrink=0.9)
    fig.suptitle(title, fontsize=11)
    return fig


def coefficient_trace_plot(t, c, strobe, n_modes=3, title="figure 6: error on the Floquet basis"):
    """c-coefficients of a perturbed run with the stroboscopic samples every T (figure 6)."""
    plt = pyplot()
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




_BRANCH_MARK = {"flip": ("flip (−1)", "P"), "neimark_sacker": ("Neimark–Sacker", "s"),
                "branch_point": ("branch point (+1)", "^"), "fold": ("fold (+1)", "X")}


def bifurcation_diagram(cont, title="bifurcation diagram: periodic orbits along the gain path"):
    """The branches of a Continuation (floquet.continuation) against the gain path: left, each
    orbit's largest stroboscopic distance from x_r (x excluded); right, its largest multiplier
    (log scale). Stable stretches solid, unstable dashed; one colour per branch, its period in
    the legend; each crossing marked by kind, its words (and criticality) in the legend below."""
    plt = pyplot()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 5.6), layout="constrained")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    label = _path_axis(cont.branches[0])[1]
    diagonal = label.startswith("P =")
    lo, hi = np.inf, -np.inf
    for i, b in enumerate(cont.branches):
        xs = np.asarray(b.gains[:, 0] if diagonal else b.p, float)
        lo, hi = min(lo, xs.min()), max(hi, xs.max())
        c = "k" if i == 0 else colors[(i - 1) % len(colors)]
        stable, mm = b.stable, b.max_multiplier
        for yv, a in ((b.distance, ax), (mm, ax2)):
            for flag, ls in ((True, "-"), (False, "--")):
                y = np.where(stable == flag, yv, np.nan)
                # a stretch joins its neighbours so a change of stability leaves no gap
                edge = np.zeros(len(y), bool)
                edge[:-1] |= (stable[:-1] == flag) != (stable[1:] == flag)
                edge[1:] |= (stable[1:] == flag) != (stable[:-1] == flag)
                y = np.where(edge, yv, y)
                a.plot(xs, y, ls, color=c, lw=1.3 if flag else 1.0,
                       label=(f"branch {i}: period {b.period}T ({b.origin})" if flag and a is ax else None))
        for e in b.events:
            name, marker = _BRANCH_MARK[e.kind]
            xe = e.gains[0] if diagonal else e.p
            j = int(np.argmin(np.abs(b.p - e.p)))
            words = f"{name} at {fmt_number(xe)}" + (f", {e.criticality}" if e.criticality else "")
            if e.rotation is not None:
                words += f", rotation {e.rotation:.3f}"
            ax.plot([xe], [b.distance[j]], marker, ms=9, mec=c, mfc=c if e.direction == "out" else "none", mew=1.4,
                    label=f"branch {i}: {words}", zorder=5)
            ax2.axvline(xe, color=c, lw=0.6, ls=":")
    ax2.axhline(1.0, color="0.3", lw=0.6, ls="--")
    ax2.set_yscale("log")
    x0 = np.asarray(cont.branches[0].gains[:, 0] if diagonal else cont.branches[0].p, float)
    for a in (ax, ax2):
        a.set_xlabel(label)
        if x0[0] > x0[-1]:
            a.invert_xaxis()  # the path runs from left to right, as on figure 4
        set_round_ticks(a, "x", lo, hi, 7)
    ax.set_ylabel("max |x(t0 + jT) − x_r(t0)| (x excluded)")
    ax2.set_ylabel("max |λ| (unit multiplier of x excluded)")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", fontsize=7.5, ncols=1 if len(labels) <= 8 else 2,
               frameon=False)
    fig.suptitle(title + f" (solid: stable, dashed: unstable; D = {fmt_number(cont.D)})", fontsize=11)
    return fig


# The first loss's kind on a structure map: marker and words; "none" for x_r unstable at
# STABLE_P, stable all the way down, or a configuration that could not be measured.
_LOSS_MARK = {"neimark_sacker": ("o", "Neimark-Sacker"), "flip": ("s", "flip"), "transcritical": ("^", "transcritical"),
              "pitchfork": ("v", "pitchfork"), None: ("x", "no loss below 1500 (unstable there, or none)")}


def structure_map_plot(smap, title="where the first loss of stability on the diagonal comes from"):
    """A StructureMap (experiments.structure_map): one panel per gait over its one or two
    parameters; each configuration marked by its first loss's kind, coloured by the loss's P
    (N m/rad), ringed where PD falls just below it, boxed in red where it has the paper's
    structure. A log axis where the values span more than a factor of ten."""
    plt = pyplot()
    from .._core import parameter_info

    units = {r["name"]: r["unit"] for r in parameter_info()}
    names = [n for n, _ in smap.axes]
    n = len(smap.gaits)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n + 1.2, 4.4), layout="constrained", squeeze=False)
    cmap, norm = plt.get_cmap("viridis"), plt.Normalize(0.0, 1500.0)
    seen = set()
    for ax, g in zip(axes[0], smap.gaits):
        pts = [p for p in smap.points if p.gait == g]
        for p in pts:
            x = p.parameters[names[0]]
            y = p.parameters[names[1]] if len(names) > 1 else 0.0
            marker, words = _LOSS_MARK.get(p.loss_kind, _LOSS_MARK[None])
            color = "0.5" if np.isnan(p.loss_p) else cmap(norm(p.loss_p))
            ax.plot([x], [y], marker, ms=10, color=color, mec="k" if marker != "x" else color, mew=0.8,
                    label=words if words not in seen else None)
            seen.add(words)
            if np.isfinite(p.fall_below):
                ax.plot([x], [y], "o", ms=16, mfc="none", mec="tab:red", mew=1.0,
                        label="PD falls just below the loss" if "fall" not in seen else None)
                seen.add("fall")
            if p.paper_structure:
                ax.plot([x], [y], "s", ms=20, mfc="none", mec="red", mew=2.0, label="the paper's structure")
            if p.error is None:  # how near the paper's structure: its criteria met
                crit = p.checks()
                ax.annotate(f"{sum(m for _, m in crit)}/{len(crit)}", (x, y), textcoords="offset points",
                            xytext=(0, 9), ha="center", fontsize=7)
        for axis, name, values in (("x", names[0], smap.axes[0][1]),) + \
                ((("y", names[1], smap.axes[1][1]),) if len(names) > 1 else ()):
            v = np.asarray(values, float)
            if v.min() > 0 and v.max() / v.min() > 10:
                getattr(ax, f"set_{axis}scale")("log")
            getattr(ax, f"set_{axis}label")(f"{name} ({units[name]})")
        if len(names) == 1:
            ax.set_yticks([])
        ax.margins(0.12)  # room for the counts above the top row
        ax.set_title(g, fontsize=10)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes[0].tolist(), label="P of the first loss (N m/rad)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    for ax in axes[0][1:]:
        h, lab = ax.get_legend_handles_labels()
        handles, labels = handles + h, labels + lab
    fig.legend(handles, labels, loc="outside lower center", fontsize=8, ncols=3, frameon=False)
    fig.suptitle(title + "\n(above each: how many criteria of the paper's structure it meets)", fontsize=10)
    return fig
