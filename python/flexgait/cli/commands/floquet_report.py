"""Floquet analysis of a reference cycle (paper §3-4, figures 3-6): multipliers at the paper's
gain pair, the root locus along P = 1500 - p(1, 1, 1) (continued up to P = 3000) with where
stability is lost, a stability map over (Pa, Pk, Ph) in [0, 1500]^3, eigenvectors against phi0,
c-coefficient traces.

    python -m flexgait.floquet_report [--gait FILE.json | knee-bend] [--grid 8] [--figures DIR]

With no gait file it uses flexgait's default walking gait (docs/optimize.md; --gait designed for docs/designed_gait.md's).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from ... import _core, floquet, gait, plots
from ..oldargs import (ArgumentParser, InputError, add_reference_arguments, check_reference_arguments, check_writable_dir,
                   checked, reference_orbit, run)


def main(argv=None) -> int:
    ap = ArgumentParser(prog="python -m flexgait.floquet_report")
    add_reference_arguments(ap)
    ap.add_argument("--grid", type=int, default=8, help="points per gain axis of the stability map (paper-like: 16)")
    ap.add_argument("--steps", type=int, default=2000, help="grid steps per period of the fast monodromy path")
    ap.add_argument("--figures", default="figures/floquet")
    return run(_report, argv, ap)


def _report(args) -> int:
    # Every input first: nothing is computed with one that cannot be used.
    model, ref = check_reference_arguments(args)
    if not 1 <= args.grid <= 200:
        raise InputError(f"--grid must be between 1 and 200 points per axis, got {args.grid}")
    checked(_core._require_grid_steps, args.steps, option="--steps")
    check_writable_dir(args.figures, "--figures")
    orbit = reference_orbit(model, ref, args)
    if isinstance(orbit, int):
        return orbit
    cycle = gait.reference_cycle(model, ref, orbit)
    shift = floquet.symmetry_shift(cycle)
    if shift is None:  # what "not symmetric" amounts to: the +1 crossings below are then transcritical
        a = np.degrees(floquet.asymmetry(cycle))
        print("left-right symmetry: none; max |x_r(t + T/2) - S x_r(t)| ankle {:.2f}, knee {:.2f}, hip {:.2f}, "
              "HAT tilt {:.2f} deg; joint rates up to {:.2f} rad/s".format(
                  *(max(a[i], a[i + 3]) for i in (3, 4, 5)), a[0], np.radians(a[12:18]).max()))
    else:
        print(f"left-right symmetry: x_r(t + {shift / cycle.period:g} T) = S x_r(t)")
    print("D = 10 N m s/rad on every joint")
    for P in (1500.0, 700.0):
        fl = floquet.floquet(model, cycle, P)
        dom = [m for i, m in enumerate(fl.multipliers) if i != fl.unit_index][:4]
        print(f"P = {P:g}: {'stable' if fl.stable else 'unstable'}, max |multiplier| {fl.max_multiplier:.4f}, "
              f"{fl.n_unstable} unstable; dominant " + ", ".join(f"{m:.4f}" for m in dom))
    grid = floquet.variational_grid(model, cycle, 0.0, args.steps)
    t0 = time.time()
    locus = floquet.root_locus(model, cycle, p=np.linspace(-1500.0, 1500.0, 301), grid=grid)
    print(f"root locus along (1500, 1500, 1500) - p (1, 1, 1), p in [-1500, 1500], 301 gain sets in "
          f"{time.time() - t0:.1f} s:")
    for e in locus.events:
        mode = f"; {e['mode']}" if "mode" in e else ""
        print(f"  P = {e['gains'][0]:7.1f}: {e['kind']}, {e['detail']}{mode}")
    band = locus.stable_band()
    if band is not None:
        P = locus.gains[:, 0]
        islands = (locus.max_multiplier() < 1.0) & ((P < band[0]) | (P > band[1]))
        print(f"  stable on the diagonal for P in [{band[0]:g}, {band[1]:g}] (grid step {abs(P[1] - P[0]):g})"
              + (f", and again for P in [{P[islands].min():g}, {P[islands].max():g}]" if islands.any() else "")
              + f"; most stable at P = {P[np.argmin(locus.max_multiplier())]:g}")
    dims = []
    for P in (300.0, 100.0, 0.0):
        a = floquet.analyze_monodromy(floquet.monodromy_affine(grid, P, floquet.PAPER_D))
        dims.append(f"P = {P:g}: {a.n_unstable}")
    print("  unstable multipliers (dimension of the unstable manifold): " + ", ".join(dims))
    axis = np.linspace(0.0, 1500.0, args.grid)
    t0 = time.time()
    smap = floquet.stability_map(model, cycle, axis, axis, axis, grid=grid)
    pa, pk, ph, mm = smap.most_stable()
    print(f"stability map {args.grid}^3 over [0, 1500]^3 in {time.time() - t0:.1f} s: {smap.stable.mean() * 100:.1f} % stable; "
          f"most stable at (Pa, Pk, Ph) = ({pa:g}, {pk:g}, {ph:g}) with max |multiplier| {mm:.4f}")
    share = smap.stable.mean(axis=(0, 1))
    print("  stable share of (Pa, Pk) at each Ph: " + ", ".join(f"{h:g}: {100 * s:.0f} %" for h, s in zip(axis, share)))
    share = smap.stable.mean(axis=(0, 2))
    print("  stable share of (Pa, Ph) at each Pk: " + ", ".join(f"{k:g}: {100 * s:.0f} %" for k, s in zip(axis, share)))
    os.makedirs(args.figures, exist_ok=True)
    smap.save(os.path.join(args.figures, "stability_map.npz"))
    phases, vecs, _ = floquet.eigenvector_phase_scan(model, cycle, 700.0, phases=np.linspace(0, 1, 21, endpoint=False),
                                                     steps=args.steps)
    t, c, strobe, _ = floquet.coefficient_traces(model, cycle, 1500.0, cycles=6)
    figs = {"fig3_stability_map.png": plots.stability_map_sections(smap),
            "fig4_root_locus.png": plots.root_locus_plot(locus),
            "fig5_eigenvectors_P700.png": plots.eigenvector_phase_plot(phases, vecs),
            "fig6_coefficients_P1500.png": plots.coefficient_trace_plot(t, c, strobe)}
    for name, fig in figs.items():
        path = os.path.join(args.figures, name)
        fig.savefig(path, dpi=110)
        print(f"figure: {path}")
    print(f"map: {os.path.join(args.figures, 'stability_map.npz')}")
    return 0


