"""The reproduction report: report.md and a self-contained report.html with the claims table,
the energetics table and the figures, every number read from the result files."""

from __future__ import annotations

import base64
import html
import json
import os
import re

import numpy as np

from .. import results
from .claims import claim_rows, simulation_outcome

__all__ = ["energetics_rows", "write_report", "load_folder"]


def energetics_rows(res: dict) -> list[dict]:
    """The paper's future work 6.2 from the files: feedback effort (int ||U_fb + U_int||^2 dt per
    cycle, N^2 m^2 s) and mean absolute joint power (W) of stiff continuous PD (sim_P1500), of
    each controller from the paper's start at the low P (traces), and the medians over the
    figure-11 runs each stabilized (gain_map)."""
    rows = []
    if "sim_P1500" in res:
        a = res["sim_P1500"].attrs
        rows.append(dict(law="PD", P=json.loads(a["P"])[0], what=simulation_outcome(res["sim_P1500"]),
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

# Figures that are not the paper's but belong beside one of its figures: the bifurcation diagram
# continues figure 4's root locus off x_r.
_BESIDE = {"bifurcation_diagram": 4}


def _figure_order(path: str):
    """Figures in the paper's order (fig2 ... fig11, each followed by those beside it, then the
    rest by name)."""
    name = os.path.basename(path)
    m = re.match(r"fig(\d+)", name)
    beside = next((n for stem, n in _BESIDE.items() if stem in name), None)
    return (int(m.group(1)) if m else beside if beside is not None else 99, m is None, name)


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
          "## The paper's claims (docs/claims.md), item by item", "",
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
