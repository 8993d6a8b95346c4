"""``flexgait intermittent``: §5 (docs/intermittent.md): figures 8-9 (SMC and LCC from the
paper's start, with effort, power and the linear prediction), figure 10 (the (phi_on, w) map,
with where the stabilizing onsets lie and how the linear prediction agrees), figure 11 (the gain
map, with its energetics), and the P analogue's scan (the rule behind intermittent.P =
"analogue")."""

from __future__ import annotations

import numpy as np

from ... import results
from ...experiments.analogue import scan_p_analogue
from ...experiments.study import agreement
from ...intermittent.linear import linear_monodromy
from ...protocol.analogue import P_ANALOGUE_STEP, P_ANALOGUE_WITHIN, p_analogue
from ...protocol.distance import DIST_CLASSES, NEAR_DISTANCE
from ...protocol.paper import PAPERS_START_TILT
from .. import experiments as ex
from ..output import Output

HELP = "figures 8-11: SMC and LCC runs, the (phi_on, w) map and the gain map; the P analogue's scan"
SECTIONS = ("body", "gait", "gains.D", "integrator", "intermittent", "window_map", "gain_map", "analogue", "sweep",
            "output")


def add_arguments(p) -> None:
    p.add_argument("--experiment", choices=["traces", "window-map", "gain-map", "analogue"], default="traces",
                   help="traces: figures 8-9 (default); window-map: figure 10; gain-map: figure 11; analogue: the "
                        "scan behind intermittent.P = \"analogue\" (printed, no file)")


def run(args, config) -> int:
    if args.experiment == "analogue":
        return _analogue(config)
    out = Output(config, args, "intermittent")
    ctx = ex.context(config)
    ex.check_intermittent_sizes(config, ctx)
    P = ex.intermittent_P(config)
    s = ex.settings(config)
    print(f"P = {P}, D = {config['gains']['D']:g}; U_int: P+ = {s['P_plus']:g}, D+ = {s['D_plus']:g}, phi_on = "
          f"{s['phi_on']:g}, w = {s['w']:g} s; {config['integrator']['method']}; from x_r(0) + {PAPERS_START_TILT:g} "
          f"rad on theta; {config['intermittent']['cycles']} cycles")
    if args.experiment == "traces":
        _traces(config, ctx, P, out)
    elif args.experiment == "window-map":
        _window_map(config, out)
    else:
        _gain_map(config, out)
    return 0


def _traces(config, ctx, P, out) -> None:
    ds = ex.traces(config)
    for name, tr in results.traces_from(ds).items():
        linear = ""
        if name != "PD":  # the linearised controlled cycle: what the runs are compared with
            law = ex.make_law(config, ctx, name, P)
            linear = f"; linear max |multiplier| {linear_monodromy(ctx.model, ctx.cycle, law).max_multiplier:.3f}"
        print(f"  {name:9s}: {tr.outcome()}; effort {tr.run.effort:.3g} N^2 m^2 s/cycle, power {tr.run.power:.1f} W"
              + linear)
    out.save(ds, "traces")


def _window_map(config, out) -> None:
    ds, store = ex.window_map(config, out.cells("window_map"), not out.quiet)
    ws = results.window_study_from(ds)
    T, cycles = ws.period, config["intermittent"]["cycles"]
    print(f"  double support of x_r {100 * ws.ds_share:.1f} % T per step, at phases "
          + ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in ws.ds_intervals))
    for n in ws.map.ratio:
        inside, walking = ws.onsets_in_double_support(n)
        ag = agreement(ws.map.predicted[n], ws.ends_near(n), cycles)
        lin = np.where((ws.map.predicted[n] < 1.0).any(axis=0))[0]
        print(f"  {n:9s}: min stabilizing w {100 * ws.min_w_fraction(n):.1f} % T ({ws.map.min_stabilizing_w(n):.3f} s); "
              f"{int((ws.map.ratio[n] >= 1).sum())}/{ws.map.ratio[n].size} cells walk, {int(ws.ends_near(n).sum())} "
              f"of them end near x_r (dist < {NEAR_DISTANCE:g}; min w {100 * ws.min_w_fraction_near(n):.1f} % T); "
              f"{inside}/{walking} walking cells with phi_on in double support (onsets "
              + ", ".join(f"{p:.3f}" for p in ws.stabilizing_onsets(n)) + ")")
        print(f"  {'':9s}  linear prediction: {ag.line()}; "
              + (f"its min w {100 * ws.map.w[lin[0]] / T:.1f} % T" if len(lin) else "no stable cell"))
    out.save(ds, "window_map")
    store.remove()


def _gain_map(config, out) -> None:
    ds, store = ex.gain_map(config, out.cells("gain_map"), not out.quiet)
    gs = results.gain_study_from(ds)
    lo, hi = DIST_CLASSES
    print(f"  {len(gs.gains)} cells of {config['gain_map']['points']}^3 where continuous PD is unstable")
    for n, res in gs.results.items():
        st = gs.stabilized(n)
        a, b, c = gs.dist_classes(n)
        ag = agreement(res["predicted"], gs.ends_near(n), gs.cycles)
        reach = f"farthest {gs.reach[st].max():.0f} N m/rad from the stable region" if st.any() else "none"
        print(f"  {n:9s}: walks {int(st.sum())}/{len(gs.gains)} ({reach}); near x_r {int(gs.ends_near(n).sum())}; "
              f"dist < {lo:g}: {a}, {lo:g}-{hi:g}: {b}, > {hi:g}: {c}; refused {int(res['refused'].sum())}; "
              f"integrator stopped {int(res['solver_stopped'].sum())}; linear: {ag.line()}")
        if st.any() and n != "PD":  # the energetics over every stabilized run
            print(f"  {'':9s}  medians over the {int(st.sum())} walking runs: effort {np.median(res['effort'][st]):.4g} "
                  f"N^2 m^2 s/cycle, power {np.median(res['power'][st]):.1f} W")
    out.save(ds, "gain_map")
    store.remove()


def _analogue(config) -> int:
    """The rule behind P_ANALOGUE on the study's gait: a shipped gait's documented value checked
    against the P a step above it, or (analogue.P given, or any other gait) a scan."""
    ctx = ex.context(config)
    a, name = config["analogue"], config["gait"]["name"]
    workers = ex.executor(config, preload=False).workers
    try:
        documented = p_analogue(name)
    except ValueError:
        documented = None
    check = a["P"] is None and documented is not None
    P = [documented + P_ANALOGUE_STEP, documented] if check else a["P"]
    if check:
        print(f"documented P = {documented:g} for gait {name!r} (flexgait.protocol.P_ANALOGUE): the largest P (step "
              f"{P_ANALOGUE_STEP:g}) whose continuous-PD run from the paper's start falls before {P_ANALOGUE_WITHIN} T; "
              "checked here:")
    scan = scan_p_analogue(ctx.model, ctx.cycle, P, cycles=a["cycles"], D=config["gains"]["D"], workers=workers)
    for line in scan.lines():
        print("  " + line)
    verdict = "" if not check else " (matches)" if scan.analogue == documented else f" (DIFFERS from {documented:g})"
    band = f"{scan.settled.min():g}-{scan.settled.max():g}" if len(scan.settled) else "none"
    print(f"  -> analogue by the rule: {'none' if scan.analogue is None else f'{scan.analogue:g}'}{verdict}; unstable "
          f"but not falling in {scan.cycles} cycles: {band}")
    if scan.analogue is None:
        print(f"  no P of the scan falls within {P_ANALOGUE_WITHIN} T: scan lower P (analogue.P)")
    return 0
