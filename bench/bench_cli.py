"""Benchmarks of the flexgait command (issue: the tool), printed with their targets:

- the 16^3 stability map through `flexgait stability-map` on 2 local worker processes against
  the library call (flexgait.floquet.stability_map, 2 threads) in the same run: the framework's
  overhead (target: within 10 %), and on a 2-worker Dask LocalCluster (reported);
- `flexgait reproduce --quick` wall time (target <= 3 min on the 2-core machine).

    python3 bench/bench_cli.py [--repeat 3] [--points 16] [--skip-reproduce]

Medians over --repeat runs; each command run includes its process start, the constraint orbit,
the workers' start and the result file (figures off: drawing is not the framework) — what a user
waits for; the library call includes its orbit.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import flexgait as fg
from flexgait import floquet, gait

CMD = [sys.executable, "-m", "flexgait"]


def _command(args) -> float:
    t0 = time.perf_counter()
    r = subprocess.run(CMD + args, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed: {r.stderr}")
    return dt


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--points", type=int, default=16)
    ap.add_argument("--skip-reproduce", action="store_true")
    a = ap.parse_args(argv)
    n = a.points

    def library() -> float:
        t0 = time.perf_counter()
        model = fg.make_model()
        ref = gait.default_gait()
        cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref))
        axis = np.linspace(0.0, 1500.0, n)
        floquet.stability_map(model, cycle, axis, axis, axis, threads=2)
        return time.perf_counter() - t0

    rows = {"library (2 threads)": [], "command, 2 local processes": [], "command, 2-worker LocalCluster": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeat):
            rows["library (2 threads)"].append(library())
            for label, extra in (("command, 2 local processes", ["--workers", "2"]),
                                 ("command, 2-worker LocalCluster", ["--dask", "local", "--workers", "2"])):
                out = f"{tmp}/{k}-{len(extra)}"
                rows[label].append(_command(["stability-map", "--set", f"stability_map.points={n}", "--out", out,
                                             "--set", "output.figures=false", "--quiet", *extra]))
    lib = statistics.median(rows["library (2 threads)"])
    print(f"{n}^3 stability map of the default gait, medians of {a.repeat} (orbit and grid included):")
    for label, times in rows.items():
        med = statistics.median(times)
        target = " (target <= 1.10)" if label == "command, 2 local processes" else ""
        print(f"  {label:32s} {med:7.2f} s   {med / lib:5.2f} x the library call{target}")
    if not a.skip_reproduce:
        with tempfile.TemporaryDirectory() as tmp:
            dt = _command(["reproduce", "--quick", "--out", f"{tmp}/r", "--quiet"])
        print(f"flexgait reproduce --quick: {dt:.0f} s (target <= 180 s on 2 cores; one run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
