"""Figures and the reproduction report from result files: nothing here computes a model run;
every number is read from the datasets of flexgait.results (so ``flexgait report`` re-plots and
re-tabulates a finished study without recomputing)."""

from __future__ import annotations

import base64
import html
import json
import os
import re

import numpy as np

from .. import plots, results

# The paper's figure each result kind draws (its file stem: plots.FIGURE_FILES).
FIGURES = {"stability_map": 3, "root_locus": 4, "eigenvectors": 5, "coefficients": 6, "window_map": 10,
           "gain_map": 11}

CLAIM_TITLES = {
    1: "P = 1500 stable; P = 700 falls within a few steps (fig. 2, 6)",
    2: "Root locus along 1500 - p(1,1,1): unit multiplier kept; stability lost near P = 890 by a complex pair "
       "(Neimark-Sacker); collision near 645; one real unstable multiplier below (fig. 4)",
    3: "Stability region: needs high Ph (> 750), Pk > 450; a thin second region near Ph = 100; most stable "
       "near (300, 1400, 1300), not at (1500, 1500, 1500) (fig. 3)",
    4: "At P = 700 the dominant multipliers are a complex pair outside the unit circle and a real one inside; "
       "the vectors change continuously with phi0 except jumps at heel contact and toe-off (fig. 5)",
    5: "SMC at P = 700, P+ = 500, D+ = 10, phi_on = 0.003, w = 0.10 s stabilizes; LCC fails (fig. 8, 9)",
    6: "phi_on must lie in double support; min w ~3.5 % T (SMC) < ~7 % T (LCC); double support ~10 % T (fig. 10)",
    7: "SMC stabilizes a much wider part of the unstable P space than LCC; LCC only near the stable region; "
       "SMC's far orbits distorted (fig. 11)",
}


def _model(ds):
    """The model a result was computed with (its configuration's body.parameters)."""
    from .. import make_model
    from . import study

    cfg = study.tomllib.loads(ds.attrs.get("config", "")) if ds.attrs.get("config") else {}
    return make_model(cfg.get("body", {}).get("parameters") or None)


def figures_of(ds, name: str = "") -> dict:
    """{paper's figure number or file stem: matplotlib Figure} for one result dataset."""
    kind = ds.attrs["kind"]
    if kind == "stability_map":
        return {FIGURES[kind]: plots.stability_map_sections(results.stability_map_from(ds))}
    if kind == "root_locus":
        return {FIGURES[kind]: plots.root_locus_plot(results.root_locus_from(ds))}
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
        model = _model(ds)
        t, x = ds["time"].values, ds["x"].values
        T = float(ds.attrs.get("period", t[-1] - t[0]))
        one = t <= t[0] + T
        from ..gait import NORMATIVE_DATA, read_normative_csv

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
    plt = plots._plt()
    paths = []
    for figure, fig in figures_of(ds, name).items():
        paths += plots.save_figure(fig, folder, figure, ("png", "svg") if svg else ("png",), dpi=120)
        plt.close(fig)
    return paths


# --- the claims, read from result files -------------------------------------------------------------

def _mult(ds, label):
    i = list(ds["gain_set"].values).index(label)
    m = ds["multiplier_real"].values[i] + 1j * ds["multiplier_imag"].values[i]
    unit = int(ds["unit_index"].values[i])
    others = np.delete(m, unit)
    return others[np.argsort(-np.abs(others))], float(ds["max_multiplier"].values[i])


def _sim_outcome(ds) -> str:
    T = float(ds.attrs["period"])
    if ds.attrs["status"] == "fall":
        return f"falls at {float(ds.attrs['t_final']) / T:.2f} T"
    return f"walks {int(ds.attrs['cycles'])} cycles (dist {float(ds.attrs['dist']):.1e})"


def _through(event) -> str:
    return "-1" if event["kind"] == "flip" else "+1"


def claim_rows(res: dict) -> list[dict]:
    """CLAIMS.md items 1-7: {item, claim, paper, ours, holds, why} from the loaded result datasets
    ``res`` (name -> Dataset, as written by flexgait reproduce); "not yet built" where missing."""
    rows = {}
    fq, loc = res.get("floquet"), res.get("root_locus")
    stable_band, loss = None, None
    if loc is not None:
        lr = results.root_locus_from(loc)
        stable_band = lr.stable_band()
        # going down from P = 1500 (p > 0): the first crossing out of the unit circle
        loss = next((e for e in lr.events if e["p"] > 0 and e["detail"] == "leaves the unit circle"), None)
    if fq is not None and "sim_P1500" in res and "sim_P700" in res:
        m15, x15 = _mult(fq, "P1500")
        m7, x7 = _mult(fq, "P700")
        s15, s7 = res["sim_P1500"], res["sim_P700"]
        falls7 = s7.attrs["status"] == "fall"
        ours = (f"P = 1500: max |mu| {x15:.3f}, {_sim_outcome(s15)}; P = 700: max |mu| {x7:.3f}, {_sim_outcome(s7)}")
        why = "as the paper"
        if "sim_analogue" in res:
            a = res["sim_analogue"]
            Pa = json.loads(a.attrs["P"])[0]
            ours += f"; the analogue P = {Pa:g}: {_sim_outcome(a)}"
        band = (f" (stable on the diagonal for P in [{stable_band[0]:g}, {stable_band[1]:g}])"
                if stable_band else "")
        if not falls7 and x7 < 1:
            why = (f"our default gait is stable at 700{band}; the paper's role of 700 is played by the analogue "
                   "(docs/intermittent.md)")
        elif not falls7:
            why = (f"x_r is unstable at 700 as the paper's{band}, but PD from the paper's start does not fall: it "
                   "settles on another cycle near x_r (docs/floquet.md, 'Below the edge'); the paper's role of 700 "
                   "is played by the analogue (docs/intermittent.md)")
        holds = "yes" if (x15 < 1 and s15.attrs["status"] != "fall" and falls7) else \
            "partly" if (x15 < 1 and s15.attrs["status"] != "fall") else "no"
        rows[1] = dict(paper="1500 stable; 700 falls within a few steps", ours=ours, holds=holds, why=why)
    if loc is not None:
        lr = results.root_locus_from(loc)
        unit = lr.multipliers[:, lr.unit_column]
        unit_err = float(np.abs(unit - 1.0).max())
        below = [e for e in lr.events if e["p"] > 0]
        coll = [e for e in below if e["kind"] == "collision"]
        ev = "; ".join(f"P = {e['gains'][0]:.0f}: {e['kind'] or ''} ({e['detail']})" for e in below[:4])
        ours = (f"unit multiplier within {unit_err:.1e} of 1; " +
                (f"stability lost at P = {loss['gains'][0]:.0f} by a {loss['kind']} crossing" if loss else
                 "stability not lost on the path") + (f"; events: {ev}" if ev else ""))
        ns = loss is not None and loss["kind"] == "neimark_sacker"
        holds = "yes" if ns and coll and unit_err < 1e-3 else "partly" if unit_err < 1e-3 and loss else "no"
        why = "as the paper" if holds == "yes" else (
            (f"our cycle loses stability by one real multiplier through {_through(loss)} ({loss['kind']}), not a "
             "complex pair; the contact law and gait differ from the paper's" if loss and not ns else "") or
            "no collision of a complex pair on the path")
        rows[2] = dict(paper="unit multiplier; NS at ~890; collision ~645; real unstable below", ours=ours,
                       holds=holds, why=why)
    sm = res.get("stability_map")
    if sm is not None:
        smap = results.stability_map_from(sm)
        st = smap.stable
        G = np.array(np.meshgrid(smap.Pa, smap.Pk, smap.Ph, indexing="ij"))
        if st.any():
            pa, pk, ph, mmin = smap.most_stable()
            min_ph, min_pk = float(G[2][st].min()), float(G[1][st].min())
            low_ph = bool((st & (G[2] <= 200)).any())
            corner = (pa, pk, ph) == (smap.Pa.max(), smap.Pk.max(), smap.Ph.max())
            ours = (f"{100 * st.mean():.0f} % of {st.size} cells stable; lowest stable Ph {min_ph:g}, lowest stable "
                    f"Pk {min_pk:g}; stable cells with Ph <= 200: {'yes' if low_ph else 'none'}; most stable at "
                    f"({pa:g}, {pk:g}, {ph:g}) with max |mu| {mmin:.3f}")
            checks = {"needs Ph > 750": min_ph > 750, "most stable not at the corner": not corner,
                      "second region near Ph = 100": low_ph}
            n_ok = sum(checks.values())
            holds = "yes" if n_ok == len(checks) else "partly" if n_ok else "no"
            why = "; ".join(f"{k}: {'yes' if v else 'no'}" for k, v in checks.items()) + \
                f" (grid {len(smap.Pa)}^3: a coarse grid can miss the thin second region)"
        else:
            ours, holds, why = "no stable cell on the grid", "no", "the grid holds no stable gain set"
        rows[3] = dict(paper="Ph > 750, Pk > 450; second region at Ph ~ 100; most stable ~(300, 1400, 1300)",
                       ours=ours, holds=holds, why=why)
    if fq is not None:
        m7, x7 = _mult(fq, "P700")
        top = ", ".join(f"{z.real:.3f}{z.imag:+.3f}i" if abs(z.imag) > 1e-9 else f"{z.real:.3f}" for z in m7[:3])
        pair_out = abs(m7[0].imag) > 1e-9 and abs(m7[0]) > 1
        ours = f"P = 700: dominant {top}"
        ev = res.get("eigenvectors")
        if ev is not None:
            v = ev["vector"].values[:, 0, :]
            jumps = np.linalg.norm(np.diff(v, axis=0), axis=1)
            big = ev["phi0"].values[1:][jumps > 4 * np.median(jumps)] if len(jumps) else []
            ours += (f"; mode-1 vector jumps (> 4x the median step) at phi0 = " +
                     (", ".join(f"{p:.3f}" for p in big) if len(big) else "none"))
        holds = "yes" if pair_out else "no"
        why = "as the paper" if pair_out else (
            f"our cycle is stable at 700 (max |mu| {x7:.3f}); where it is unstable (below the loss of stability) a "
            "single real multiplier leaves, not a pair" if x7 < 1 else
            f"the dominant multiplier at 700 is real ({m7[0].real:.3f}), not a complex pair" +
            (f": the cycle lost stability at P = {loss['gains'][0]:.0f} by one real multiplier through "
             f"{_through(loss)} ({loss['kind']})" if loss else ""))
        rows[4] = dict(paper="complex pair |lambda| > 1 and a real lambda_3 < 1", ours=ours, holds=holds, why=why)
    tr, wm, gm = res.get("traces"), res.get("window_map"), res.get("gain_map")
    if tr is not None or wm is not None or gm is not None:
        from ..intermittent_study import claims

        traces = {k: v for k, v in results.traces_from(tr).items() if k != "PD"} if tr is not None else {}
        headline = "SMC-phase" if "SMC-phase" in traces or tr is None else next(
            (k for k in traces if k.startswith("SMC")), "SMC-phase")
        ws = results.window_study_from(wm) if wm is not None else None
        gs = results.gain_study_from(gm) if gm is not None else None
        if ws is not None and headline not in ws.map.ratio:
            ws = None
        for c in claims(traces, ws, gs, headline=headline):
            rows[c["item"]] = dict(paper=c["paper"], ours=c["ours"], holds=c["holds"], why=c["why"])
    out = []
    for item in range(1, 8):
        r = rows.get(item, dict(paper="", ours="not yet built", holds="not yet built", why="its experiment has not run"))
        out.append(dict(item=item, claim=CLAIM_TITLES[item], **r))
    return out


def energetics_rows(res: dict) -> list[dict]:
    """The paper's future work 6.2 from the files: feedback effort (int ||U_fb + U_int||^2 dt per
    cycle, N^2 m^2 s) and mean absolute joint power (W) of stiff continuous PD (sim_P1500), of
    each controller from the paper's start at the low P (traces), and the medians over the
    figure-11 runs each stabilized (gain_map)."""
    rows = []
    if "sim_P1500" in res:
        a = res["sim_P1500"].attrs
        rows.append(dict(law="PD", P=json.loads(a["P"])[0], what=_sim_outcome(res["sim_P1500"]),
                         effort=float(a["effort"]), power=float(a["power"])))
    tr = res.get("traces")
    if tr is not None:
        for n, t in results.traces_from(tr).items():
            rows.append(dict(law=n, P=t.P, what=t.outcome(), effort=float(t.run.effort), power=float(t.run.power)))
    gm = res.get("gain_map")
    if gm is not None:
        gs = results.gain_study_from(gm)
        for n, r in gs.results.items():
            st = gs.stabilized(n)
            if st.any():
                rows.append(dict(law=n, P="figure 11", what=f"median of the {int(st.sum())} runs it stabilized",
                                 effort=float(np.median(r["effort"][st])), power=float(np.median(r["power"][st]))))
    return rows


# --- the report -----------------------------------------------------------------------------------------

def _figure_order(path: str):
    """Figures in the paper's order (fig2 ... fig11, then the rest by name)."""
    m = re.match(r"fig(\d+)", os.path.basename(path))
    return (int(m.group(1)) if m else 99, os.path.basename(path))


def _md_cell(s: str) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_report(folder: str, res: dict, figures: list[str], header: dict, animation: str | None = None) -> tuple:
    """report.md and report.html (the same content, images embedded) in ``folder``."""
    rows = claim_rows(res)
    md = [f"# flexgait reproduction of Fu et al. (2014)", "",
          f"flexgait {header.get('version', '')} (commit {header.get('commit', 'unknown')}), preset "
          f"**{header.get('preset', '')}**, {header.get('wall', float('nan')):.0f} s on {header.get('workers', '')} "
          f"workers, {header.get('created', '')}.", "",
          "Every number below is read from the result files in `results/` (reload one with `flexgait.load(path)`; "
          "`flexgait report " + "results/` redraws the figures and this table from them).", "",
          "## CLAIMS.md, item by item", "",
          "| # | claim | paper | ours | holds | why (where it does not) |", "|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['item']} | {_md_cell(r['claim'])} | {_md_cell(r['paper'])} | {_md_cell(r['ours'])} | "
                  f"{r['holds']} | {_md_cell(r['why'])} |")
    en = energetics_rows(res)
    if en:
        md += ["", "## Energetics (the paper's future work 6.2)", "",
               "Feedback effort = ∫‖U_fb + U_int‖² dt per cycle, power = mean Σ|U_j q̇_j| over the run (from the "
               "paper's start; a fall ends the run).", "",
               "| law | P (N m/rad) | run | effort (N² m² s / cycle) | power (W) |", "|---|---|---|---|---|"]
        for r in en:
            P = f"{r['P']:g}" if isinstance(r["P"], float) else r["P"]
            md.append(f"| {r['law']} | {P} | {_md_cell(r['what'])} | {r['effort']:.4g} | {r['power']:.1f} |")
    md += ["", "## Figures", ""]
    if animation:
        md += [f"![the default gait, animated]({os.path.relpath(animation, folder)})", ""]
    for f in sorted(set(figures), key=_figure_order):
        if f.endswith(".png"):
            stem = os.path.splitext(os.path.basename(f))[0]
            md += [f"### {stem.replace('_', ' ')}", "", f"![{stem}]({os.path.relpath(f, folder)})", ""]
    md += ["## Result files", ""] + [f"- `results/{k}.nc`: {v.attrs['kind']}" for k, v in sorted(res.items())] + [""]
    md_text = "\n".join(md)
    md_path = os.path.join(folder, "report.md")
    with open(md_path, "w") as fh:
        fh.write(md_text)
    html_path = os.path.join(folder, "report.html")
    with open(html_path, "w") as fh:
        fh.write(_html(md_text, folder))
    return md_path, html_path, rows


def _embed(path: str) -> str:
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    mime = {"png": "image/png", "gif": "image/gif", "svg": "image/svg+xml"}.get(ext, "application/octet-stream")
    with open(path, "rb") as fh:
        return f"data:{mime};base64," + base64.b64encode(fh.read()).decode()


def _html(md_text: str, folder: str) -> str:
    """The Markdown above as one self-contained page (tables, headings, images inline)."""
    out = ["<!doctype html><html><head><meta charset='utf-8'><title>flexgait reproduction</title><style>"
           "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
           "table{border-collapse:collapse;font-size:0.85em}td,th{border:1px solid #bbb;padding:4px;vertical-align:top}"
           "img{max-width:100%}code{background:#f3f3f3}</style></head><body>"]
    table = []

    def inline(s):
        s = html.escape(s)
        s = re.sub(r"`([^`]*)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]*)\*\*", r"<b>\1</b>", s)

    def flush():
        if table:
            head, body = table[0], table[2:]
            out.append("<table><tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>")
            for r in body:
                out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>")
            out.append("</table>")
            table.clear()

    for line in md_text.splitlines():
        if line.startswith("|"):
            table.append([c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]])
            continue
        flush()
        m = re.match(r"!\[(.*)\]\((.*)\)", line)
        if line.startswith("#"):
            n = len(line) - len(line.lstrip("#"))
            out.append(f"<h{n}>{inline(line[n:].strip())}</h{n}>")
        elif m:
            path = os.path.join(folder, m.group(2))
            src = _embed(path) if os.path.isfile(path) else m.group(2)
            out.append(f"<p><img alt='{html.escape(m.group(1))}' src='{src}'></p>")
        elif line.startswith("- "):
            out.append(f"<li>{inline(line[2:])}</li>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
    flush()
    out.append("</body></html>")
    return "\n".join(out)


def load_folder(folder: str) -> dict:
    """{stem: Dataset} of every result file in ``folder``."""
    out = {}
    for f in sorted(os.listdir(folder)):
        if f.endswith(".nc"):
            out[f[:-3]] = results.load(os.path.join(folder, f))
    return out
