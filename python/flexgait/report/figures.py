"""Figures of result files: each result kind draws the paper's figure it belongs to, read from
the dataset alone (so ``flexgait report`` redraws a finished study without recomputing)."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np

from .. import plots, results
from ..core import make_model, toml
from ..gait.files import read_normative_csv
from ..gait.registry import NORMATIVE_DATA
from ..plots.style import pyplot

__all__ = ["FIGURES", "model_of", "figures_of", "save_figures", "animate_result"]

# The paper's figure each result kind draws (its file stem: plots.FIGURE_FILES).
FIGURES = {"stability_map": 3, "root_locus": 4, "eigenvectors": 5, "coefficients": 6, "window_map": 10,
           "gain_map": 11}


def model_of(ds):
    """The model a result was computed with: its ``body`` attribute (the parameter values, so
    the file redraws anywhere), else — a file from before it was written — its configuration's
    body.parameters file. ValueError naming the file if neither can be read."""
    source = ds.encoding.get("source") or "the result"
    body = results.json_attr(ds, "body", None)
    if body is not None:
        if not isinstance(body, dict):
            raise ValueError(f"{source}: its 'body' attribute is not a table of parameters")
        try:
            return make_model(None, **body)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{source}: its body parameters cannot be used: {err}") from None
    try:
        cfg = toml.loads(ds.attrs.get("config", "")) if ds.attrs.get("config") else {}
    except ValueError as err:
        raise ValueError(f"{source}: its 'config' attribute is not TOML ({err})") from None
    return make_model(cfg.get("body", {}).get("parameters") or None)


def figures_of(ds, name: str = "") -> dict:
    """{paper's figure number or file stem: matplotlib Figure} for one result dataset."""
    kind = ds.attrs["kind"]
    if kind == "stability_map":
        return {FIGURES[kind]: plots.stability_map_sections(results.stability_map_from(ds))}
    if kind == "root_locus":
        return {FIGURES[kind]: plots.root_locus_plot(results.root_locus_from(ds))}
    if kind == "continuation":
        return {"bifurcation_diagram": plots.bifurcation_diagram(results.continuation_from(ds))}
    if kind == "structure":
        return {"structure_map": plots.structure_map_plot(results.structure_from(ds))}
    if kind == "eigenvectors":
        return {FIGURES[kind]: plots.eigenvector_phase_plot(ds["phi0"].values, ds["vector"].values,
                                                            title=f"figure 5: dominant Floquet vectors against phi0, "
                                                                  f"P = {ds.attrs['P']:g}")}
    if kind == "coefficients":
        c = ds["c_real"].values + 1j * ds["c_imag"].values
        return {FIGURES[kind]: plots.coefficient_trace_plot(ds["time"].values, np.real(c), ds["strobe"].values,
                                                            title=f"figure 6: error on the Floquet basis, "
                                                                  f"P = {ds.attrs['P']:g}")}
    if kind == "window_map":
        return {FIGURES[kind]: plots.figure10_window_map(results.window_study_from(ds))}
    if kind == "gain_map":
        return {FIGURES[kind]: plots.figure11_gain_map(results.gain_study_from(ds))}
    if kind == "traces":
        out = {}
        for n, tr in results.traces_from(ds).items():
            if n == "LCC":
                out[9] = plots.figure9_lcc(tr)
            elif n.startswith("SMC"):
                out[f"{plots.FIGURE_FILES[8]}_{n.split('-')[1]}"] = plots.figure8_smc(tr)
            else:
                out[f"fig6b_{n.lower()}"] = plots.intermittent_trace_figure(tr, f"continuous {n}")
        return out
    if kind == "simulation":
        model = model_of(ds)
        t, x = ds["time"].values, ds["x"].values
        T = float(ds.attrs.get("period", t[-1] - t[0]))
        one = t <= t[0] + T
        stem = name or "simulation"
        P = json.loads(ds.attrs["P"]) if "P" in ds.attrs else None
        label = f"P = {P[0]:g}" if P and len(set(P)) == 1 else (f"P = {tuple(P)}" if P else "")
        iv = plots.double_support_intervals(model, t[one], x[one])
        return {f"{plots.FIGURE_FILES[2]}_{stem}": plots.stick_figure(model, t[one], x[one], every=max(1, one.sum() // 20),
                                                         title=f"figure 2: one cycle, {label} (blue: left, red: right)"),
                f"fig2_joint_angles_{stem}": plots.joint_angles(t[one] - t[0], x[one, :9], read_normative_csv(NORMATIVE_DATA),
                                                                [(a - t[0], b - t[0]) for a, b in iv],
                                                                title=f"joint angles, {label} (dotted: normative)"),
                f"fig2_grf_{stem}": plots.ground_reaction(model, t, x, title=f"ground reaction forces, {label}")}
    return {}


def save_figures(ds, folder: str, name: str = "", svg: bool = False) -> list[str]:
    plt = pyplot()
    paths = []
    for figure, fig in figures_of(ds, name).items():
        paths += plots.save_figure(fig, folder, figure, ("png", "svg") if svg else ("png",), dpi=120)
        plt.close(fig)
    return paths


class _Windows:
    """The on-periods of an intermittent controller as recorded in a result file (its ``on``
    samples), in the form plots.animate reads from a law."""

    def __init__(self, t, on):
        self.t, self.on = np.asarray(t, float), np.asarray(on, float)

    def in_window(self, t):
        i = np.clip(np.searchsorted(self.t, np.asarray(t, float), side="right") - 1, 0, len(self.t) - 1)
        return self.on[i] > 0.5


def animate_result(ds, path: str, fps: float = 25.0, t_end: float | None = None) -> str:
    """A simulation result file's animation (flexgait.plots.animate), with the controller's
    on-periods when it recorded any; its path. ValueError for what plots.animate refuses."""
    t, x = ds["time"].values, ds["x"].values
    on = ds["on"].values if "on" in ds else np.zeros(len(t))
    law = _Windows(t, on) if on.any() else None
    t_range = None if t_end is None else (float(t[0]), float(min(t[-1], t[0] + t_end)))
    title = f"{ds.attrs.get('law', '')} at P = {json.loads(ds.attrs['P'])[0]:g}" if "P" in ds.attrs else ""
    return plots.animate(model_of(ds), SimpleNamespace(t=t, x=x), path, fps=fps, law=law, t_range=t_range,
                         title=title).path
