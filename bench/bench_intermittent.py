"""Wall time of the intermittent-control experiments (not a test):

    PYTHONPATH=python python3 bench/bench_intermittent.py [--cells N] [--cycles 100] [--workers 2] [--repeat 3]

1. figure 10's grid, 20 phi_on x 20 w x 2 controllers (SMC phase basis, the headline's; LCC) x 100 cycles, CVODE,
   through flexgait.intermittent.window_map's threads; target <= 10 min on 2 cores. ``--cells N``
   runs N cells per controller spread over the grid (every k-th cell) and extrapolates to 400,
   labelled as such;
2. the linear prediction of the same 800 cells (target <= 10 s): flexgait.intermittent.
   linear_window_map, the route window_map takes (all cells of a controller at once, sharing
   projectors and step products), beside the cell-by-cell route (an SMC/LCC law and
   linear_monodromy per cell) timed on every 20th cell and extrapolated, and their agreement;
3. one 100-cycle SMC run (phase basis, walks all cycles) with CVODE and with Euler dt = 1e-5,
   side by side (medians of --repeat; Euler's is extrapolated from 10 cycles), with the base
   law as SMC() builds it (on the feed-forward table) and evaluated directly, and figure 10
   projected at that cost.
"""

from __future__ import annotations

import argparse
import statistics
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import flexgait as fg
from flexgait import floquet, gait, protocol
from flexgait import intermittent as it

TARGET_MAP_S = 600.0
TARGET_PREDICTION_S = 10.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench_intermittent.py")
    ap.add_argument("--cells", type=int, default=400, help="cells per controller (of 400) to run")
    ap.add_argument("--cycles", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    model = fg.make_model()
    cycle = gait.reference_cycle(model, gait.default_gait())
    T, P = cycle.period, protocol.p_analogue()
    phi = protocol.PAPER_SETTINGS["phi_on"] + np.linspace(0.0, 1.0, 20, endpoint=False)
    w = np.linspace(0.01 * T, 0.15 * T, 20)
    cells = [(p, ww) for p in phi for ww in w]
    n = max(1, min(a.cells, len(cells)))
    pick = [cells[i] for i in np.linspace(0, len(cells) - 1, n).round().astype(int)]
    print(f"P = {P:g} (flexgait.protocol.p_analogue), D = 10, paper's P+ D+; {a.workers} workers; CVODE")

    ratios, wm_time = [], 0.0
    for name in ("SMC", "LCC"):
        t1 = time.perf_counter()

        def one(c):  # one-cell maps, threaded here, run exactly the chosen cells
            m = it.window_map(model, cycle, P, phi_on=[c[0]], w=[c[1]], controllers=(name,), cycles=a.cycles,
                              workers=1, predict=False, basis="phase")
            return m.ratio[name][0, 0]

        with ThreadPoolExecutor(max_workers=a.workers) as pool:
            ratios += list(pool.map(one, pick))
        wm_time += time.perf_counter() - t1
    full = wm_time * len(cells) / n
    label = "measured" if n == len(cells) else f"EXTRAPOLATED from {n} cells per controller"
    print(f"1. figure-10 grid 20 x 20 x 2 x {a.cycles} cycles: {full:.0f} s ({label}; ran {wm_time:.0f} s; "
          f"{100 * np.mean(np.array(ratios) >= 1):.0f} % of the cells run walked every cycle); "
          f"target <= {TARGET_MAP_S:.0f} s: {'met' if full <= TARGET_MAP_S else 'NOT met'}")

    grid = floquet.variational_grid(model, cycle, 0.0, floquet.VARIATIONAL_GRID_STEPS)
    times, maps = [], {}
    for _ in range(a.repeat):
        t1 = time.perf_counter()
        for name in ("SMC", "LCC"):
            maps[name] = it.linear_window_map(model, cycle, P, 10.0, phi, w, name, 500.0, 10.0, grid=grid,
                                              workers=a.workers)
        times.append(time.perf_counter() - t1)
    med = statistics.median(times)
    print(f"2. linear prediction of the 800 cells (linear_window_map, grid built once, {a.workers} workers): median "
          f"{med:.2f} s of {a.repeat}; target <= {TARGET_PREDICTION_S:.0f} s: "
          f"{'met' if med <= TARGET_PREDICTION_S else 'NOT met'}")
    t1, worst = time.perf_counter(), 0.0
    sample = range(0, len(cells), 20)
    for name in ("SMC", "LCC"):
        for i in sample:
            (p, ww), make = cells[i], (it.SMC if name == "SMC" else it.LCC)
            m = it.linear_monodromy(model, cycle, make(model, cycle, P, 10.0, 500.0, 10.0, p, ww), grid=grid).max_multiplier
            worst = max(worst, abs(maps[name].flat[i] - m) / m)
    cell_route = (time.perf_counter() - t1) * len(cells) / len(sample)
    print(f"   cell by cell (law + linear_monodromy, one thread): {cell_route:.1f} s EXTRAPOLATED from {len(sample)} cells "
          f"per controller; max relative difference of max |multiplier| to the map {worst:.1e}")

    x0 = cycle.state(0.0)
    x0[0] += 0.001
    # The base law as SMC() builds it (the time-only part from the cycle's feed-forward table),
    # and the same law evaluating it directly (TrackingLaw table=False), the peer.
    for label, base in (("on the table, the default", gait.TrackingLaw(model, cycle, P, 10.0)),
                        ("direct, table=False", gait.TrackingLaw(model, cycle, P, 10.0, 0.0, table=False))):
        law = it.IntermittentLaw(model, base, "stable_manifold", 500.0, 10.0, 0.003, 0.10, "phase")
        cv, eu, steps = [], [], 0
        for _ in range(a.repeat):
            r = fg.simulate(model, x0, (0.0, a.cycles * T), law, "cvode", sample_dt=0)
            cv.append(r.wall_time)
            steps = r.n_steps / a.cycles
            r = fg.simulate(model, x0, (0.0, 10 * T), law, "euler", sample_dt=0, dt=1e-5)
            eu.append(r.wall_time * a.cycles / 10)
        c, e = statistics.median(cv), statistics.median(eu)
        print(f"3. one {a.cycles}-cycle SMC run (phase basis, walks; base law {label}): CVODE median {c:.2f} s "
              f"({steps:.0f} steps per cycle), Euler dt = 1e-5 median {e:.1f} s (extrapolated from 10 cycles); "
              f"ratio {e / c:.0f}x; figure 10 at this cost per cell (800 cells, {a.workers} workers, every cell "
              f"walking all cycles: an upper bound) CVODE {800 * c / a.workers:.0f} s, Euler {800 * e / a.workers:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
