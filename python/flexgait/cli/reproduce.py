"""``flexgait reproduce``: every figure of the paper flexgait can make (2-6, 8-11) on the
study's model and gait, the result files they are drawn from, and the report (Markdown and one
self-contained HTML page) whose table lists CLAIMS.md items 1-7, each read from those files."""

from __future__ import annotations

import copy
import json
import os
import sys
import time

import numpy as np

from .. import results
from .._cli import check_writable_dir
from . import experiments as ex
from . import report, study

# The two sizes. quick: coarse grids, CVODE, within 3 minutes on 2 cores (the README's main job);
# full: the paper's grid sizes (figure 3: 16^3; figure 10: 20 x 20 cells x 100 cycles). Map axes over
# [0, 1500] with 7 or 16 points fall on round gains (250 or 100 N m/rad apart).
PRESETS = {
    "quick": dict(sim_cycles=10, map_points=7, locus_points=301, eig_phases=20, coef_cycles=6, trace_cycles=10,
                  phi_points=8, w_points=5, window_cycles=15, gain_points=4, gain_cycles=10),
    "full": dict(sim_cycles=100, map_points=16, locus_points=301, eig_phases=50, coef_cycles=6, trace_cycles=20,
                 phi_points=20, w_points=20, window_cycles=100, gain_points=8, gain_cycles=100),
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
}
PAPER_P = (1500.0, 700.0)  # the paper's stable and falling diagonal gains (CLAIMS.md item 1)
ANIMATION_SECONDS = 2.0


def _with(config: dict, **sections) -> dict:
    c = copy.deepcopy(config)
    for sec, values in sections.items():
        c[sec].update(values)
    return c


def _estimate(config: dict, p: dict, workers: int) -> float:
    """Expected wall time (s) of the intermittent grids, from one short timed run here."""
    from ..intermittent import run

    ctx = ex.context(config)
    law = ex.make_law(config, ctx, "SMC-phase", ex.intermittent_P(config))
    t0 = time.time()
    run(ctx.model, ctx.cycle, law, 3, "cvode", samples_per_cycle=20)
    per_cycle = (time.time() - t0) / 3
    runs = p["phi_points"] * p["w_points"] * 3 * p["window_cycles"] + 0.5 * p["gain_points"] ** 3 * 4 * p["gain_cycles"]
    return 1.3 * runs * per_cycle / max(1, workers) + 60.0


def reproduce(args, config: dict) -> int:
    preset = "full" if args.full else "quick"
    p = dict(PRESETS[preset], **{k: v for k, v in config["reproduce"].items() if v is not None})
    top = config["output"]["folder"] if not args.out else args.out
    res_dir, fig_dir = os.path.join(top, "results"), os.path.join(top, "figures")
    for d in (top, res_dir, fig_dir):
        check_writable_dir(d, "--out")
    workers = ex.executor(config, preload=False).workers
    t_start = time.time()
    ex.context(config)  # the gait and body first: a bad one fails before anything runs
    if preset == "full":
        print(f"reproduce --full: expected about {_estimate(config, p, workers) / 60:.0f} min on {workers} workers "
              "(figure 10 and 11 at the paper's sizes dominate)", flush=True)
    saved: dict = {}
    figures: list = []
    steps = ["figures 2 and 6b: runs at P = 1500, 700 and the analogue", "Floquet multipliers at 1500 and 700",
             "figure 4: root locus", "figure 3: stability map", "figure 5: eigenvectors at P = 700",
             "figure 6: coefficients at P = 1500", "figures 8-9: SMC and LCC from the paper's start",
             "figure 10: (phi_on, w) map", "figure 11: gain map", "animation", "report"]
    toml = study.to_toml(config)

    def step(k):
        print(f"[{k + 1}/{len(steps)}] {steps[k]} ({time.time() - t_start:.0f} s)", flush=True)

    sizes = json.dumps(p, sort_keys=True)

    def result(name, compute, draw=True):
        """The step's result file: reused when a previous run of the same study and sizes wrote
        it (an interrupted reproduction resumes), else computed and saved."""
        path = os.path.join(res_dir, f"{name}.nc")
        ds = None
        if os.path.isfile(path) and not getattr(args, "fresh", False):
            try:
                old = results.load(path)
                if old.attrs.get("config") == toml and old.attrs.get("sizes") == sizes:
                    ds = old
                    print(f"  {name}: reusing {path}", flush=True)
            except ValueError:
                pass
        if ds is None:
            out = compute()
            ds, store = out if isinstance(out, tuple) else (out, None)
            ds.attrs.update(preset=preset, workers=int(workers), sizes=sizes)
            results.save(ds, path, **results.provenance(toml, time.time() - t_start, f"flexgait reproduce --{preset}"))
            if store is not None:
                store.remove()
            ds = results.load(path)
        saved[name] = ds
        if draw and config["output"]["figures"]:
            figures.extend(report.save_figures(ds, fig_dir, name, config["output"]["svg"]))

    quiet = getattr(args, "quiet", False)
    sim = dict(cycles=p["sim_cycles"], controller="PD")
    cells = lambda name: os.path.join(res_dir, f"{name}.cells")  # noqa: E731
    step(0)
    analogue = ex.intermittent_P(config)
    for name, P in (("sim_P1500", PAPER_P[0]), ("sim_P700", PAPER_P[1]), ("sim_analogue", analogue)):
        gains = [P] * 3 if np.isscalar(P) else P
        result(name, lambda: ex.simulation(_with(config, simulate=sim, integrator={"method": "cvode"}), gains))
    step(1)
    result("floquet", lambda: ex.floquet_at(config, {"P1500": PAPER_P[0], "P700": PAPER_P[1]}), draw=False)
    step(2)
    result("root_locus", lambda: ex.root_locus(_with(config, root_locus={"points": p["locus_points"]})))
    step(3)
    c3 = _with(config, stability_map={"points": p["map_points"], "lower": 0.0, "upper": 1500.0})
    result("stability_map", lambda: ex.stability_map(c3, cells("stability_map"), not quiet))
    step(4)
    result("eigenvectors", lambda: ex.eigenvectors(config, PAPER_P[1], p["eig_phases"]))
    step(5)
    result("coefficients", lambda: ex.coefficients(config, PAPER_P[0], p["coef_cycles"]))
    cint = _with(config, integrator={"method": "cvode"})
    step(6)
    result("traces", lambda: ex.traces(_with(cint, intermittent={"cycles": p["trace_cycles"]})))
    step(7)
    c10 = _with(cint, intermittent={"cycles": p["window_cycles"]},
                window_map={"phi_points": p["phi_points"], "w_points": p["w_points"]})
    result("window_map", lambda: ex.window_map(c10, cells("window_map"), not quiet))
    step(8)
    c11 = _with(cint, intermittent={"cycles": p["gain_cycles"]}, gain_map={"points": p["gain_points"]})
    result("gain_map", lambda: ex.gain_map(c11, cells("gain_map"), not quiet))
    step(9)
    anim = None
    from .commands import animate_dataset

    try:
        anim = animate_dataset(saved["sim_P1500"], os.path.join(fig_dir, "walk_P1500.gif"), fps=20.0,
                               t_end=ANIMATION_SECONDS)
    except Exception as err:  # noqa: BLE001 - the report is still written without it
        print(f"  no animation: {err}", file=sys.stderr)
    step(10)
    header = {"version": saved["floquet"].attrs["flexgait_version"], "commit": saved["floquet"].attrs["git_commit"],
              "preset": preset, "wall": time.time() - t_start, "workers": workers,
              "created": saved["floquet"].attrs["created_utc"]}
    md, html_path, rows = report.write_report(top, saved, figures, header, anim)
    for r in rows:
        print(f"  [{r['item']}] holds: {r['holds']:13s} ours: {r['ours'][:110]}")
    print(f"reproduce --{preset}: {time.time() - t_start:.0f} s; {len(saved)} result files in {res_dir}, "
          f"{len(figures)} figures in {fig_dir}")
    print(f"report: {os.path.abspath(md)}\nreport: {os.path.abspath(html_path)}")
    return 0
