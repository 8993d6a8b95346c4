"""Fit a gait file from sampled joint angles.

    python -m flexgait.fit_gait SAMPLES.csv -o GAIT.json [--order 8] [--period T] [--normative]

SAMPLES.csv has a ``phase`` (0-1) or ``percent_cycle`` (0-100) column and joint columns
``<joint>_deg`` / ``<joint>_rad`` (joints ankle_left, knee_left, hip_left and optionally the
right ones). ``--normative`` reads the layout of shared/data/normative-sagittal-gait.csv (hip
taken relative to the HAT as hip flexion minus pelvic tilt).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from . import gait
from ._core import PAPER_PERIOD


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexgait.fit_gait", description="Fit a flexgait gait file from samples.")
    ap.add_argument("samples")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--order", type=int, default=8)
    ap.add_argument("--period", type=float, default=PAPER_PERIOD, help=f"gait period T in s (default {PAPER_PERIOD}, the paper's)")
    ap.add_argument("--normative", action="store_true", help="input in the layout of the shared normative data")
    ap.add_argument("--name", default="")
    args = ap.parse_args(argv)
    try:
        phase, angles = (gait.read_normative_csv if args.normative else gait.read_gait_csv)(args.samples)
        ref = gait.fit_reference(phase, angles, args.period, args.order, args.name or args.samples,
                                 f"fitted by flexgait.fit_gait (order {args.order}) from {args.samples}")
        ref.save(args.output)
    except (ValueError, FileNotFoundError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    q, _, _ = ref.evaluate(phase * args.period)
    for k, j in enumerate(gait.JOINTS):
        if j in angles:
            rms = np.sqrt(np.mean((q[:, k] - angles[j]) ** 2))
            print(f"{j:>12}: RMS fit error {np.degrees(rms):.3f} deg")
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
