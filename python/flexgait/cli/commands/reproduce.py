"""``flexgait reproduce``: every figure of the paper flexgait can make (2-6, 8-11) on the
study's model and gait, the result files they are drawn from, and the report (Markdown and one
self-contained HTML page) whose table lists the paper's claims 1-7 (docs/claims.md), each read
from those files."""

from __future__ import annotations

import copy
import json
import os
import sys
import time

import numpy as np

from ... import results
from ...intermittent.runs import run as intermittent_run
from ...protocol.paper import GAIN_BOX, STABLE_P, UNSTABLE_P
from ...report import animate_result, save_figures, write_report
from .. import experiments as ex
from .. import study
from ..errors import check_writable_dir
from ..output import hold, provenance
from ..presets import PRESETS

HELP = "every figure of the paper we can and the report of its claims 1-7"
SECTIONS = ("body", "gait", "gains", "intermittent", "sweep", "reproduce", "output")


def add_arguments(p) -> None:
    size = p.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="coarse grids, CVODE (within 3 minutes on 2 cores)")
    size.add_argument("--full", action="store_true", help="the paper's grid sizes (long; the time is printed)")
    p.add_argument("--fresh", action="store_true",
                   help="recompute every step (default: reuse the result files of an earlier run of the "
                        "same study and sizes in --out, so an interrupted reproduction resumes)")


ANIMATION_SECONDS = 2.0


def _with(config: dict, **sections) -> dict:
    c = copy.deepcopy(config)
    for sec, values in sections.items():
        c[sec].update(values)
    return c


def _estimate(config: dict, p: dict, workers: int) -> float:
    """Expected wall time (s) of the intermittent grids, from one short timed run here."""
    ctx = ex.context(config)
    law = ex.make_law(config, ctx, "SMC-phase", ex.intermittent_P(config))
    t0 = time.time()
    intermittent_run(ctx.model, ctx.cycle, law, 3, "cvode", samples_per_cycle=20)
    per_cycle = (time.time() - t0) / 3
    runs = p["phi_points"] * p["w_points"] * 3 * p["window_cycles"] + 0.5 * p["gain_points"] ** 3 * 4 * p["gain_cycles"]
    return 1.3 * runs * per_cycle / max(1, workers) + 60.0


def _across(config: dict, p_star: float, span: float) -> dict:
    """The continuation settings of the bifurcation diagram: the root locus's line, from
    p_star - span to p_star + span (ending where a gain would turn negative), switching."""
    r = config["root_locus"]
    d = np.asarray(r["direction"], float)
    p_max = min((s / di for s, di in zip(r["start"], d) if di > 0), default=np.inf)
    return _with(config, continuation={"start": r["start"], "direction": r["direction"], "p_from": p_star - span,
                                       "p_to": min(p_star + span, p_max), "step": 5.0, "max_step": 10.0,
                                       "switch": True})


def run(args, config: dict) -> int:
    preset = "full" if args.full else "quick"
    p = dict(PRESETS[preset], **{k: v for k, v in config["reproduce"].items() if v is not None})
    top = config["output"]["folder"] if not args.out else args.out
    res_dir, fig_dir = os.path.join(top, "results"), os.path.join(top, "figures")
    hold(top, "--out", "reproduce")
    for d in (res_dir, fig_dir):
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
             "figure 4: root locus", "beside figure 4: the bifurcation diagram across its first loss",
             "figure 3: stability map", "figure 5: eigenvectors at P = 700",
             "figure 6: coefficients at P = 1500", "figures 8-9: SMC and LCC from the paper's start",
             "figure 10: (phi_on, w) map", "figure 11: gain map", "animation", "report"]
    toml = study.to_toml(config)
    inputs = json.dumps(ex.input_files(config), sort_keys=True)

    def step(k):
        print(f"[{k + 1}/{len(steps)}] {steps[k]} ({time.time() - t_start:.0f} s)", flush=True)

    sizes = json.dumps(p, sort_keys=True)

    def result(name, compute, draw=True):
        """The step's result file: reused when a previous run of the same study, sizes and
        input files' contents wrote it (an interrupted reproduction resumes), else computed and
        saved; a damaged file is said and computed again."""
        path = os.path.join(res_dir, f"{name}.nc")
        ds = None
        if os.path.isfile(path) and not getattr(args, "fresh", False):
            try:
                old = results.load(path)
            except ValueError as err:
                print(f"  {name}: not reused: {err}", file=sys.stderr, flush=True)
            else:
                same_inputs = json.dumps(results.json_attr(old, "inputs", None), sort_keys=True) == inputs
                if old.attrs.get("config") == toml and old.attrs.get("sizes") == sizes and same_inputs:
                    ds = old
                    print(f"  {name}: reusing {path}", flush=True)
                elif old.attrs.get("config") == toml and old.attrs.get("sizes") == sizes:
                    print(f"  {name}: not reused: an input file's contents changed since it was computed", flush=True)
        if ds is None:
            out = compute()
            ds, store = out if isinstance(out, tuple) else (out, None)
            ds.attrs.update(preset=preset, workers=int(workers), sizes=sizes)
            results.save(ds, path, **provenance(config, toml, time.time() - t_start, f"flexgait reproduce --{preset}"))
            if store is not None:
                store.remove()
            ds = results.load(path)
        saved[name] = ds
        if draw and config["output"]["figures"]:
            figures.extend(save_figures(ds, fig_dir, name, config["output"]["svg"]))

    quiet = getattr(args, "quiet", False)
    sim = dict(cycles=p["sim_cycles"], controller="PD")
    cells = lambda name: os.path.join(res_dir, f"{name}.cells")  # noqa: E731
    step(0)
    analogue = ex.intermittent_P(config)
    for name, P in (("sim_P1500", STABLE_P), ("sim_P700", UNSTABLE_P), ("sim_analogue", analogue)):
        gains = [P] * 3 if np.isscalar(P) else P
        result(name, lambda: ex.simulation(_with(config, simulate=sim, integrator={"method": "cvode"}), gains))
    step(1)
    result("floquet", lambda: ex.floquet_at(config, {"P1500": STABLE_P, "P700": UNSTABLE_P}), draw=False)
    step(2)
    result("root_locus", lambda: ex.root_locus(_with(config, root_locus={"points": p["locus_points"]})))
    step(3)
    loss = results.root_locus_from(saved["root_locus"]).first_loss()
    if loss is None:
        print("  x_r does not lose stability on the root locus's path: no bifurcation diagram", flush=True)
    else:
        result("continuation", lambda: ex.continuation(_across(config, loss.p, p["bif_span"]), p["bif_points"]))
    step(4)
    c3 = _with(config, stability_map={"points": p["map_points"], "lower": GAIN_BOX[0], "upper": GAIN_BOX[1]})
    result("stability_map", lambda: ex.stability_map(c3, cells("stability_map"), not quiet))
    step(5)
    result("eigenvectors", lambda: ex.eigenvectors(config, UNSTABLE_P, p["eig_phases"]))
    step(6)
    result("coefficients", lambda: ex.coefficients(config, STABLE_P, p["coef_cycles"]))
    cint = _with(config, integrator={"method": "cvode"})
    step(7)
    result("traces", lambda: ex.traces(_with(cint, intermittent={"cycles": p["trace_cycles"]})))
    step(8)
    c10 = _with(cint, intermittent={"cycles": p["window_cycles"]},
                window_map={"phi_points": p["phi_points"], "w_points": p["w_points"]})
    result("window_map", lambda: ex.window_map(c10, cells("window_map"), not quiet))
    step(9)
    c11 = _with(cint, intermittent={"cycles": p["gain_cycles"]}, gain_map={"points": p["gain_points"]})
    result("gain_map", lambda: ex.gain_map(c11, cells("gain_map"), not quiet))
    step(10)
    anim = None
    try:
        anim = animate_result(saved["sim_P1500"], os.path.join(fig_dir, "walk_P1500.gif"), fps=20.0,
                               t_end=ANIMATION_SECONDS)
    except Exception as err:  # noqa: BLE001 - the report is still written without it
        print(f"  no animation: {err}", file=sys.stderr)
    step(11)
    header = {"version": saved["floquet"].attrs["flexgait_version"], "commit": saved["floquet"].attrs["git_commit"],
              "preset": preset, "wall": time.time() - t_start, "workers": workers,
              "created": saved["floquet"].attrs["created_utc"]}
    md, html_path, rows = write_report(top, saved, figures, header, anim)
    for r in rows:
        print(f"  [{r['item']}] holds: {r['holds']:13s} ours: {r['ours'][:110]}")
    print(f"reproduce --{preset}: {time.time() - t_start:.0f} s; {len(saved)} result files in {res_dir}, "
          f"{len(figures)} figures in {fig_dir}")
    print(f"report: {os.path.abspath(md)}\nreport: {os.path.abspath(html_path)}")
    return 0
