"""Intermittent control (paper §5, figures 8-11) on a flexgait gait, with CLAIMS.md items 5-7:

    python -m flexgait.intermittent_report [--gait NAME|FILE] [--quick | --full] [--figures DIR]
                                           [--P P] [--workers 2] [--phi N] [--w N] [--cycles N]
                                           [--gain-axis N] [--gain-cycles N] [--trace-cycles N]

--quick: coarse grids and few cycles (about 2-3 minutes on 2 cores); --full: the paper's sizes
(figure 10: 20 x 20 cells x 100 cycles; figure 11: 8^3 gain grid x 100 cycles), its expected
time printed first; neither: in between. The size options override the preset. Every number
printed is computed here (docs/intermittent.md).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from ... import gait, intermittent, plots
from ...experiments import study
from ..oldargs import (ArgumentParser, InputError, add_reference_arguments, check_reference_arguments, check_writable_dir,
                   reference_orbit, run)

# preset: (phi_on cells, w cells, figure-10 cycles, gain cells per axis, figure-11 cycles, trace/energetics cycles)
PRESETS = {"quick": (8, 5, 15, 4, 10, 10), "medium": (10, 8, 50, 5, 30, 30), "full": (20, 20, 100, 8, 100, 100)}
PAPER_P = 700.0  # the paper's (700, 700, 700)


def _g(v) -> str:
    return "none" if v is None else f"{v:g}"


def _estimate(cells, cycles, per_cycle, workers):
    return cells * cycles * per_cycle / max(1, workers)


def main(argv=None) -> int:
    ap = ArgumentParser(prog="python -m flexgait.intermittent_report", description=__doc__.split("\n\n")[0])
    add_reference_arguments(ap)
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="coarse grids, few cycles (~3 min on 2 cores)")
    size.add_argument("--full", action="store_true", help="the paper's sizes (long; the expected time is printed)")
    ap.add_argument("--figures", default="figures/intermittent", help="folder for the figures ('' for none)")
    ap.add_argument("--P", type=float, help="P on every joint (default: flexgait.intermittent.p_analogue of the gait)")
    ap.add_argument("--workers", type=int, default=2)
    for name, what in (("phi", "phi_on cells of figure 10"), ("w", "w cells of figure 10"),
                       ("cycles", "cycles per figure-10 run"), ("gain-axis", "gain cells per axis of figure 11"),
                       ("gain-cycles", "cycles per figure-11 run"), ("trace-cycles", "cycles of figures 8-9 runs")):
        ap.add_argument("--" + name, type=int, help=what + " (overrides the preset)")
    return run(_report, argv, ap)


def _report(args) -> int:
    # Every input first: nothing is computed with one that cannot be used.
    model, ref = check_reference_arguments(args)
    if args.P is not None and not (np.isfinite(args.P) and args.P >= 0):
        raise InputError(f"--P must be finite and >= 0, got {args.P}")
    if args.workers < 1:
        raise InputError(f"--workers must be >= 1, got {args.workers}")
    if args.figures:
        check_writable_dir(args.figures, "--figures")
    preset = "quick" if args.quick else "full" if args.full else "medium"
    n_phi, n_w, cycles, n_axis, g_cycles, tr_cycles = PRESETS[preset]
    n_phi, n_w, cycles = args.phi or n_phi, args.w or n_w, args.cycles or cycles
    n_axis, g_cycles, tr_cycles = args.gain_axis or n_axis, args.gain_cycles or g_cycles, args.trace_cycles or tr_cycles
    if min(n_phi, n_w, cycles, n_axis, g_cycles, tr_cycles) < 1:
        raise InputError("sizes (--phi, --w, --cycles, --gain-axis, --gain-cycles, --trace-cycles) must be >= 1")
    orbit = reference_orbit(model, ref, args)
    if isinstance(orbit, int):
        return orbit
    cycle = gait.reference_cycle(model, ref, orbit)
    T = cycle.period
    t_start = time.time()
    gname = gait.gait_name(args.gait) or args.gait
    s = intermittent.PAPER_SETTINGS
    print(f"preset {preset}; settings: P+ = {s['P_plus']:g}, D+ = {s['D_plus']:g}, phi_on = {s['phi_on']:g}, "
          f"w = {s['w']:g} s, D = 10 (every joint); CVODE; start x_r(0) + 0.001 rad on theta")

    # --- the P analogue
    print("\n== The P analogue (flexgait.intermittent.P_ANALOGUE) ==")
    if args.P is not None:
        P = args.P
        print(f"P = {P:g} given")
    elif gname in intermittent.P_ANALOGUE:  # a shipped gait: check the documented value
        P = intermittent.p_analogue(gname)
        scan = intermittent.scan_p_analogue(model, cycle, [P + intermittent.P_ANALOGUE_STEP, P],
                                            cycles=intermittent.P_ANALOGUE_WITHIN + 1, workers=args.workers)
        print(f"documented P = {P:g} for gait '{gname}': the largest P (step {intermittent.P_ANALOGUE_STEP:g}) whose "
              f"continuous-PD run falls before {intermittent.P_ANALOGUE_WITHIN} T; check here:")
        for line in scan.lines():
            print("  " + line)
        print(f"  -> analogue by the rule: {_g(scan.analogue)} ({'matches' if scan.analogue == P else 'DIFFERS'})")
    else:
        scan = intermittent.scan_p_analogue(model, cycle, workers=args.workers)
        P = scan.analogue
        for line in scan.lines():
            print("  " + line)
        if P is None:
            print("error: no P in the scan falls within the limit; give --P", file=sys.stderr)
            return 1
        print(f"  -> analogue P = {P:g}; unstable but not falling in {scan.cycles} cycles: "
              + (f"{scan.settled.min():g}-{scan.settled.max():g}" if len(scan.settled) else "none"))
    if preset == "full" and args.P is None and gname in intermittent.P_ANALOGUE:
        scan = intermittent.scan_p_analogue(model, cycle, workers=args.workers)
        print(f"  full scan, 350 down to 150: analogue {_g(scan.analogue)}; unstable but not falling in {scan.cycles} "
              "cycles (the settled band): " + (f"{scan.settled.min():g}-{scan.settled.max():g}" if len(scan.settled)
                                               else "none"))

    # --- figures 8, 9
    print(f"\n== Figures 8-9: from the paper's start, P = {P:g}, {tr_cycles} cycles ==")
    traces, t0 = {}, time.time()
    for name in ("PD",) + study.CONTROLLERS:
        traces[name] = study.trace(model, cycle, name, P, cycles=tr_cycles)
        tr = traces[name]
        lm = "" if name == "PD" else \
            f"; linear max |multiplier| {intermittent.linear_monodromy(model, cycle, study.make_law(name, model, cycle, P)).max_multiplier:.3f}"
        print(f"  {name:9s}: {tr.outcome()}; effort {tr.run.effort:.3g} N^2 m^2 s/cycle, power {tr.run.power:.1f} W{lm}")
    per_cycle = (time.time() - t0) / max(1.0, sum(tr.t[-1] / T for tr in traces.values()))
    print(f"  (cost {per_cycle * 1e3:.0f} ms of wall per simulated cycle, with the sampling)")

    print(f"\n== The paper's exact numbers: P = {PAPER_P:g} ==")
    for name in ("PD",) + study.CONTROLLERS:
        try:
            law = study.make_law(name, model, cycle, PAPER_P)
        except ValueError as err:
            print(f"  {name:9s}: refused ({err})")
            continue
        r = intermittent.run(model, cycle, law, tr_cycles, samples_per_cycle=50)
        lm = "" if name == "PD" else f"; linear {intermittent.linear_monodromy(model, cycle, law).max_multiplier:.3f}"
        what = f"falls at {r.result.t_final / T:.2f} T" if not r.survived else f"walks {tr_cycles} cycles, dist {r.dist:.3g}"
        print(f"  {name:9s}: {what}; effort {r.effort:.3g}, power {r.power:.1f} W{lm}")

    # --- figure 10
    # the grid starts at the paper's onset (0.003, right after heel contact) and covers the cycle
    phi_on = s["phi_on"] + np.linspace(0.0, 1.0, n_phi, endpoint=False)
    w = np.linspace(intermittent.WINDOW_GRID["w_from"] * T, intermittent.WINDOW_GRID["w_to"] * T, n_w)
    est = _estimate(n_phi * n_w * 3, cycles, per_cycle, args.workers)
    print(f"\n== Figure 10: {n_phi} phi_on x {n_w} w x {cycles} cycles, one perturbed start per cell (as the paper) ==")
    print(f"  expected at most {est / 60:.1f} min (every cell walking; falling cells end early)")
    t0 = time.time()
    ws = study.window_study(model, cycle, P, phi_on=phi_on, w=w, cycles=cycles, workers=args.workers)
    print(f"  took {time.time() - t0:.0f} s; double support of x_r {100 * ws.ds_share:.1f} % T per step, at phases "
          + ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in ws.ds_intervals))
    for name in ws.map.ratio:
        i, n = ws.onsets_in_double_support(name)
        ag = study.agreement(ws.map.predicted[name], ws.returns(name), cycles)
        mw = ws.min_w_fraction(name)
        print(f"  {name:9s}: min stabilizing w {100 * mw:.1f} % T ({ws.map.min_stabilizing_w(name):.3f} s); "
              f"{int((ws.map.ratio[name] >= 1).sum())}/{ws.map.ratio[name].size} cells walk, "
              f"{int(ws.returns(name).sum())} of them back to x_r (dist < 0.05; min w "
              f"{100 * ws.min_w_fraction_returning(name):.1f} % T); {i}/{n} walking cells with "
              f"phi_on in double support (onsets " + ", ".join(f"{p:.3f}" for p in ws.stabilizing_onsets(name))
              + f"); linear prediction: {ag.line()}")
        pm = ws.map.predicted[name]
        lin_ok = np.where((pm < 1.0).any(axis=0))[0]
        print(f"             linear prediction's min w {100 * w[lin_ok[0]] / T:.1f} % T" if len(lin_ok) else
              "             linear prediction: no stable cell")

    # --- figure 11
    axis = np.linspace(0.0, 1500.0, n_axis)
    print(f"\n== Figure 11: (Pa, Pk, Ph) on {n_axis}^3 over [0, 1500]^3 where continuous PD is unstable; "
          f"phi_on {s['phi_on']:g}, w {s['w']:g} s, P+ {s['P_plus']:g}, D+ {s['D_plus']:g}; {g_cycles} cycles ==")
    t0 = time.time()
    gs = study.gain_study(model, cycle, axis, axis, axis, cycles=g_cycles, workers=args.workers)
    print(f"  {len(gs.gains)} unstable cells of {n_axis ** 3}; took {time.time() - t0:.0f} s")
    for name, res in gs.results.items():
        a, b, c = gs.dist_classes(name)
        st = gs.stabilized(name)
        ag = study.agreement(res["predicted"], gs.returns(name), g_cycles)
        reach = f"farthest {gs.reach[st].max():.0f} N m/rad from the stable region" if st.any() else "none"
        print(f"  {name:9s}: walks {int(st.sum())}/{len(gs.gains)} ({reach}); back to x_r {int(gs.returns(name).sum())}; dist < 0.05: {a}, 0.05-0.1: {b}, "
              f"> 0.1: {c}; refused {int(res['refused'].sum())}; integrator stopped {int(res['solver_stopped'].sum())}; "
              f"linear: {ag.line()}")

    # --- energetics
    print(f"\n== Energetics: from the paper's start, {tr_cycles} cycles ==")
    print(f"  {'law':9s} {'P':>6s} {'outcome':>22s} {'effort (N^2 m^2 s/cycle)':>26s} {'mean |power| (W)':>17s}")
    rows = study.energetics(model, cycle, P, cycles=tr_cycles)
    for r in rows:
        out = "walks" if r["survived"] else f"falls in cycle {r['n_fall'] + 1}"
        print(f"  {r['name']:9s} {r['P']:6g} {out:>22s} {r['effort']:26.4g} {r['power']:17.1f}")
    print("  over every stabilized figure-11 run (medians):")
    for name, res in gs.results.items():
        st = gs.stabilized(name)
        if st.any() and name != "PD":
            print(f"  {name:9s}: effort {np.median(res['effort'][st]):.4g}, power {np.median(res['power'][st]):.1f} W "
                  f"({int(st.sum())} runs)")

    # --- claims
    print("\n== CLAIMS.md items 5-7 (headline SMC: the phase-following basis; the paper's onset basis beside it) ==")
    for c in study.claims({k: v for k, v in traces.items() if k != "PD"}, ws, gs):
        print(f"  [{c['item']}] {c['claim']}\n      paper: {c['paper']}\n      ours:  {c['ours']}\n"
              f"      holds: {c['holds']} — {c['why']}")

    if args.figures:
        os.makedirs(args.figures, exist_ok=True)
        plt = plots._plt()
        figs = {"fig8_smc_onset.png": plots.figure8_smc(traces["SMC-onset"]),
                "fig8_smc_phase.png": plots.figure8_smc(traces["SMC-phase"]),
                "fig9_lcc.png": plots.figure9_lcc(traces["LCC"]),
                "fig6b_pd.png": plots.intermittent_trace_figure(traces["PD"], "continuous PD"),
                "fig10_window_map.png": plots.figure10_window_map(ws),
                "fig11_gain_map.png": plots.figure11_gain_map(gs)}
        for fname, fig in figs.items():
            path = os.path.join(args.figures, fname)
            fig.savefig(path, dpi=100)
            plt.close(fig)
            print(f"figure: {path}")
    print(f"\ntotal {time.time() - t_start:.0f} s")
    return 0


