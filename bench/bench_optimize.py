"""Benchmark of flexgait.design.optimize (docs/optimize.md): problem size, iterations and time.

    PYTHONPATH=python python3 bench/bench_optimize.py [--normative CSV] [--quick]
    PYTHONPATH=python python3 bench/bench_optimize.py --measure GAIT     # the issue's targets of a gait
    PYTHONPATH=python python3 bench/bench_optimize.py --stability [GAIT] # the stability term's cost

Two solves, each from the designed gait as the warm start:
1. the designed gait's own curves as the target (how far from consistent its series are at the
   optimiser's orders, and how fast a warm start converges);
2. the normative curves (the shipped "normative" gait's nine stages, optimize.NORMATIVE_STAGES:
   about 7 min; bench/optimize_recipe.py runs them with every check of the shipped gait's test).
Each prints the NLP size, the solver's status, iterations and time, the HAT residual between
collocation times, the constraint-model orbit from the result's hat_start and, for 2, the
departure table and measure_walking. ``--quick`` runs only 1.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import flexgait as fg
from flexgait import _core, floquet, gait
from flexgait.design import optimize
from flexgait.design.optimize import stability, transcription
from flexgait.gait import measures
from flexgait.protocol.paper import PAPER_D, STABLE_P, UNSTABLE_P

NORMATIVE = gait.NORMATIVE_DATA  # shipped with the package


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench/bench_optimize.py")
    ap.add_argument("--normative", default=NORMATIVE)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--measure", metavar="GAIT", help="only measure a gait (file or name), no optimisation")
    ap.add_argument("--stability", metavar="GAIT", nargs="?", const="normative",
                    help="only the stability term's cost and accuracy on a gait's series (default: normative)")
    args = ap.parse_args(argv)
    model = fg.make_model()
    if args.stability:
        stability_cost(model, args.stability)
        return 0
    if args.measure:
        ref = gait.gait_from_argument(model, args.measure)
        orbit = gait.constraint_orbit(model, ref)
        print(orbit.message)
        report(model, ref, orbit, args.normative)
        return 0

    t0 = time.perf_counter()
    r = optimize.optimize(model, gait.designed_gait(), order=16, hat_order=60)
    print(f"1. target = designed gait, warm start = designed gait ({time.perf_counter() - t0:.1f} s in all)")
    for line in r.lines():
        print("   " + line)
    if args.quick:
        return 0

    t0 = time.perf_counter()
    r, phase, angles = optimize.normative_gait(model, args.normative)
    print(f"2. target = normative curves, warm start = designed gait ({time.perf_counter() - t0:.1f} s in all)")
    for line in r.lines():
        print("   " + line)
    for line in optimize.departure_lines(optimize.departure_table(r.reference, phase, angles)):
        print("   " + line)
    if r.orbit is not None and r.orbit.converged:
        report(model, r.reference, r.orbit, args.normative)
    return 0


def stability_cost(model, name: str, repeat: int = 5) -> None:
    """The stability term (the option multiplier_bounds) on the series of a gait — its joints and
    the Fourier fit of its x_r's HAT motion at the optimiser's orders (16, 60): one evaluation (the
    moduli at P = 1500, D = 10) and one gradient (562 unknowns) by the adjoint and by forward
    differences (the peer, in the same run), medians, at several grid sizes, against the fast
    path and the CVODES route on the gait's own x_r."""
    ref = gait.gait_from_argument(model, name)
    orbit = gait.constraint_orbit(model, ref)
    cycle = gait.reference_cycle(model, ref, orbit)
    t1 = time.perf_counter()
    exact = floquet.floquet(model, cycle, 1500.0).max_multiplier
    t_exact = time.perf_counter() - t1
    basis = optimize.Basis(ref.period, 16, 60)
    tw, qw, vw = transcription.warm_samples(model, ref, ref.period)
    p = basis.fit(tw, qw, vw)
    p[basis.layout[1].start] = 0.0
    free = np.flatnonzero(np.arange(basis.n) != basis.layout[1].start)
    print(f"{name}: P = 1500, D = 10, max |multiplier| on x_r by CVODES {exact:.4f} ({t_exact:.1f} s); "
          f"by the fast path on the cycle's grid (2000 steps) "
          f"{floquet.analyze_monodromy(floquet.monodromy_affine(floquet.variational_grid(model, cycle), 1500.0, 10.0)).max_multiplier:.4f}")
    print("stability term on the series (joints order 16, HAT order 60, 562 unknowns), 2 threads:")
    for steps in (500, 1000, 2000):
        st = stability.Stability(model, basis, [(np.full(3, STABLE_P), PAPER_D, None, 0.0)], 1.0, steps, free)
        ev = []
        for _ in range(repeat):
            t1 = time.perf_counter()
            m = _core.multiplier_moduli(st.monodromies(p))
            ev.append(time.perf_counter() - t1)
        times, J = {}, {}
        for how in optimize.STABILITY_GRADIENTS:  # every modulus is near a bound of 0: all 17 rows
            st.gradient = how
            times[how], J[how] = _gradient_times(st, p, basis.n, max(1, repeat // 2))
        ad, fd = np.median(times["adjoint"]), np.median(times["differences"])
        off = np.abs(J["adjoint"] - J["differences"]).max() / np.abs(J["adjoint"]).max()
        print(f"   {steps:5d} steps: max |multiplier| {m[0, 0, 0]:.4f} (x_r {exact:.4f}); one evaluation "
              f"{1e3 * np.median(ev):.1f} ms; one gradient of the 17 moduli: adjoint {ad:.2f} s, differences "
              f"{fd:.2f} s (the peer: {fd / ad:.1f}x the adjoint's), which differ by {off:.1e} of the largest entry "
              f"(medians of {repeat} and {max(1, repeat // 2)})")
    # as in the recipe's stages: a bound just under the largest modulus, so only the rows of the
    # leading pair are near it (the adjoint's cost grows with the rows near, the differences' not)
    near = [(np.full(3, STABLE_P), PAPER_D, None, float(m[0, 0, 0]) - 0.01)]
    st = stability.Stability(model, basis, near, 1.0, optimize.STABILITY_STEPS, free)
    times = {}
    for how in optimize.STABILITY_GRADIENTS:
        st.gradient = how
        times[how], _ = _gradient_times(st, p, basis.n, max(1, repeat // 2))
    c = st.constraint_values(p)
    print(f"   {optimize.STABILITY_STEPS} steps, bound {near[0][3]:.4f} ({int(np.sum(c > -10 * stability.SMOOTHING))} "
          f"rows near it): one gradient, adjoint {np.median(times['adjoint']):.2f} s, differences "
          f"{np.median(times['differences']):.2f} s ({np.median(times['differences']) / np.median(times['adjoint']):.1f}x)")
    # the growth term beside it (growth_bounds, same gain set: the same fast paths, plus the
    # matrix powers and norms), at the default grid
    bound = [(np.full(3, STABLE_P), PAPER_D, None, 0.0)]
    growth = [(np.full(3, STABLE_P), PAPER_D, optimize.GROWTH_CYCLES, 0.0)]
    for name, st in (("multipliers alone", stability.Stability(model, basis, bound, 1.0, optimize.STABILITY_STEPS, free)),
                     (f"with growth over {optimize.GROWTH_CYCLES} cycles",
                      stability.Stability(model, basis, bound, 1.0, optimize.STABILITY_STEPS, free, growth=growth))):
        gr, _ = _gradient_times(st, p, basis.n, max(1, repeat // 2))
        growth_text = f"; largest growth {max(g for _, g in st.report(p)[1]):.3g}" if st.growth else ""
        print(f"   {optimize.STABILITY_STEPS} steps, {name}: one gradient ({st.gradient}) {np.median(gr):.2f} s "
              f"(median of {max(1, repeat // 2)}){growth_text}")


def _gradient_times(st, p, n: int, repeat: int) -> tuple[list, np.ndarray]:
    """Wall times (s) of ``repeat`` gradients of a stability term at p (its own gradient
    route), and the last gradient."""
    out = []
    for _ in range(repeat):
        st.forget()
        t1 = time.perf_counter()
        J = st.jacobian(p, n)
        out.append(time.perf_counter() - t1)
    return out, J


def report(model, ref, orbit, normative) -> None:
    """measure_walking, the extra measures, eq. (2.8) on x_r and the full model's multipliers."""
    m = measures.measure_walking(model, ref, orbit, normative)
    for line in m.lines():
        print("   " + line)
    print("   the issue's realism targets (flexgait.gait.measures.REALISM_TARGETS):")
    for line in measures.realism_lines(m):
        print("     " + line)
    cycle = gait.reference_cycle(model, ref, orbit)
    t = np.linspace(0.0, ref.period, 2000, endpoint=False)
    print(f"   eq. (2.8) on x_r: max |U_ff HAT rows| / BW = "
          f"{np.abs(cycle.feedforward(model, t)[:, :3]).max() / model.body_weight:.2e}")
    for P in (STABLE_P, UNSTABLE_P):
        t1 = time.perf_counter()
        mult = floquet.floquet(model, cycle, P).multipliers
        # the unit multiplier of the x translation is not a stability property
        rest = np.delete(mult, np.argmin(np.abs(mult - 1.0)))
        m = rest[np.argmax(np.abs(rest))]
        print(f"   full model, P = {P:g}, D = 10: max |multiplier| (x translation excluded) {abs(m):.3f} "
              f"({m:.3f}); {time.perf_counter() - t1:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
