"""Fit a gait file from sampled joint angles.

    python -m flexgait.fit_gait SAMPLES.csv -o GAIT.json [--order 8] [--period T] [--normative]
    python -m flexgait.fit_gait SAMPLES.csv -o GAIT.json --optimize [--order 16] [--warm-start GAIT] ...

SAMPLES.csv has a ``phase`` (0-1), ``percent_cycle`` (0-100) or ``time_s`` column and joint
columns ``<joint>_deg`` / ``<joint>_rad`` (joints ankle_left, knee_left, hip_left and optionally
the right ones). With ``time_s`` and no ``--period`` the last row closes the cycle: its time is
the period. ``--normative`` reads the layout of the shipped normative data (flexgait.gait.NORMATIVE_DATA) (hip
taken relative to the HAT as hip flexion minus pelvic tilt).

``--optimize`` does not fit the curves as they are (the constraint model topples on measured
curves) but finds the nearest dynamically consistent gait (flexgait.optimize, docs/optimize.md):
its joints are as close as possible to the data while the HAT is unactuated along the cycle. It
prints how far each joint had to move from the data (RMS, the largest departure and the phase
where it lies) and writes a gait file with ``hat_start`` on its constraint-model orbit.
"""

from __future__ import annotations

import sys

import numpy as np

from ... import gait
from ..._core import PAPER_PERIOD
from ...design import optimize
from ...design.optimize import NORMATIVE_RECIPE
from ..errors import check_writable_file
from ..oldargs import ArgumentParser


HELP = "fit a gait file to joint-angle samples (its own flags)"
SECTIONS = None


def _optimize_default(key: str):
    """An --optimize default: the shipped normative gait's first-stage recipe (docs/optimize.md),
    else optimize.optimize's own default for that keyword."""
    import inspect

    from ...design.optimize import optimize

    if key in NORMATIVE_RECIPE:
        return NORMATIVE_RECIPE[key]
    return inspect.signature(optimize).parameters[key].default


def main(argv=None) -> int:
    ap = ArgumentParser(prog="python -m flexgait.fit_gait", description="Fit a flexgait gait file from samples.")
    ap.add_argument("samples")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--order", type=int, default=None,
                    help="Fourier order of the joint series (default 8; with --optimize 16)")
    ap.add_argument("--period", type=float, default=None,
                    help=f"gait period T in s (default: a time_s file's last time, else {PAPER_PERIOD}, the paper's)")
    ap.add_argument("--normative", action="store_true", help="input in the layout of the shared normative data")
    ap.add_argument("--name", default="")
    ap.add_argument("--optimize", action="store_true",
                    help="find the nearest dynamically consistent gait to the data (flexgait.optimize)")
    ap.add_argument("--hat-order", type=int, default=_optimize_default("hat_order"), help="--optimize: Fourier order of the HAT motion")
    ap.add_argument("--collocation", type=int, default=None,
                    help="--optimize: collocation times M (default 2 * hat order + 1)")
    ap.add_argument("--warm-start", default=None,
                    help="--optimize: gait to start from (a file or a named gait; default: the designed gait, as flexgait.optimize)")
    ap.add_argument("--speed-range", type=float, nargs=2, default=None, metavar=("LOW", "HIGH"),
                    help="--optimize: bounds on the walking speed (m/s)")
    ap.add_argument("--effort", type=float, default=0.0, help="--optimize: weight of the effort term")
    ap.add_argument("--weights", type=float, nargs=3, default=None, metavar=("ANKLE", "KNEE", "HIP"),
                    help="--optimize: tracking weights of ankle, knee and hip (both limbs; default 1 1 1)")
    ap.add_argument("--hat-tilt-weight", type=float, default=_optimize_default("hat_tilt_weight"),
                    help="--optimize: weight of the HAT's mean squared tilt (deg^2)")
    ap.add_argument("--grf-weight", type=float, default=_optimize_default("grf_weight"),
                    help="--optimize: weight of the typical vertical GRF template (flexgait.optimize.typical_grf)")
    ap.add_argument("--slip-weight", type=float, default=_optimize_default("slip_weight"),
                    help="--optimize: weight of the no-slip term")
    ap.add_argument("--fore-aft-weight", type=float, default=_optimize_default("fore_aft_weight"),
                    help="--optimize: weight of the typical fore-aft GRF template (flexgait.optimize.typical_fore_aft_grf)")
    ap.add_argument("--touchdown-weight", type=float, default=_optimize_default("touchdown_weight"),
                    help="--optimize: weight of a foot's height (mm) where the vertical GRF template loads it")
    ap.add_argument("--liftoff-weight", type=float, default=_optimize_default("liftoff_weight"),
                    help="--optimize: weight of a foot's rise speed (0.01 m/s) beyond the contact law's 1/c where the "
                         "vertical GRF template loads it")
    ap.add_argument("--liftoff-share", type=float, default=_optimize_default("liftoff_share"),
                    help="--optimize: the lift-off term's speed limit as a share of the contact law's 1/c, in (0, 1]")
    ap.add_argument("--foot-grf-max", type=float, default=_optimize_default("foot_grf_max"),
                    help="--optimize: cap on each foot's vertical GRF (BW), with --foot-grf-weight")
    ap.add_argument("--foot-grf-weight", type=float, default=_optimize_default("foot_grf_weight"),
                    help="--optimize: weight of the squared excess over --foot-grf-max")
    ap.add_argument("--total-grf-max", type=float, default=_optimize_default("total_grf_max"),
                    help="--optimize: cap on the total vertical GRF of both feet (BW), with --total-grf-weight")
    ap.add_argument("--total-grf-weight", type=float, default=_optimize_default("total_grf_weight"),
                    help="--optimize: weight of the squared excess over --total-grf-max")
    ap.add_argument("--double-support", type=float, nargs=2, default=None, metavar=("SHARE", "WEIGHT"),
                    help="--optimize: target double-support share per step and its weight")
    ap.add_argument("--fore-aft-peak", type=float, nargs=2, default=None, metavar=("BW", "WEIGHT"),
                    help="--optimize: floor on the braking and propulsion force near the fore-aft template's "
                         "peaks (BW) and its weight")
    ap.add_argument("--stability", type=float, default=None, metavar="HIGH",
                    help="--optimize: every non-unit multiplier of the full model at P = 1500, D = 10 (optimize.STABLE_AT_1500) within HIGH "
                         "(the issue's 0.9), a penalty inside the optimisation (docs/optimize.md)")
    ap.add_argument("--growth", type=float, default=None, metavar="HIGH",
                    help="--optimize: the full model's largest amplification of a perturbation after n = 1.."
                         "optimize.GROWTH_CYCLES cycles at P = 1500, D = 10 within HIGH (growth_bounds; states in SI "
                         "units), a penalty inside the optimisation (docs/optimize.md)")
    ap.add_argument("--stability-gradient", choices=optimize.STABILITY_GRADIENTS, default=_optimize_default("stability_gradient"),
                    help="--optimize: how --stability and --growth get their gradient: the adjoint of the fast path "
                         "(default) or forward differences in every coefficient (2.5-5 times slower, docs/optimize.md)")
    ap.add_argument("--max-iter", type=int, default=_optimize_default("max_iter"), help="--optimize: solver iterations at most")
    ap.add_argument("--max-time", type=float, default=600.0, help="--optimize: IPOPT's wall-time limit (s)")
    args = ap.parse_args(argv)
    if args.order is None:
        args.order = 16 if args.optimize else 8
    try:
        if args.period is not None and not (np.isfinite(args.period) and args.period > 0):
            raise ValueError(f"--period must be finite and > 0, got {args.period}")
        if args.order < 0:
            raise ValueError(f"--order must be >= 0, got {args.order}")
        check_writable_file(args.output, "-o/--output")
        if args.normative:
            phase, angles = gait.read_normative_csv(args.samples)
            period = args.period or PAPER_PERIOD
        else:
            phase, angles = gait.read_gait_csv(args.samples, args.period)
            period = gait.gait_csv_period(args.samples, args.period) or PAPER_PERIOD
        if args.optimize:
            return _optimize(args, phase, angles, period)
        ref = gait.fit_reference(phase, angles, period, args.order, args.name or args.samples,
                                 f"fitted by flexgait.fit_gait (order {args.order}) from {args.samples}")
        ref.save(args.output)
    except (ValueError, FileNotFoundError, OSError, RuntimeError, ImportError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    q, _, _ = ref.evaluate(phase * period)
    for k, j in enumerate(gait.JOINTS):
        if j in angles:
            rms = np.sqrt(np.mean((q[:, k] - angles[j]) ** 2))
            print(f"{j:>12}: RMS fit error {np.degrees(rms):.3f} deg")
    print(f"wrote {args.output}")
    return 0


# HAT rows (body weights) at the collocation times below which an unconverged solve is still
# written: the orbit search from hat_start then closes the gap (it converges from 1e-4 BW
# in 2 Newton steps on the normative curves) and the file is consistent by its own orbit.
_ACCEPT_HAT_RESIDUAL = 1e-3


def _optimize(args, phase, angles, period) -> int:
    from ...core import make_model
    from ...design import optimize

    for value, option in ((args.hat_order, "--hat-order"), (args.order, "--order")):
        if value < 1:
            raise ValueError(f"{option} must be >= 1 with --optimize, got {value}")
    if not (np.isfinite(args.max_time) and args.max_time > 0):
        raise ValueError(f"--max-time must be finite and > 0, got {args.max_time}")
    if args.max_iter < 1:
        raise ValueError(f"--max-iter must be >= 1, got {args.max_iter}")
    for value, option in ((args.hat_tilt_weight, "--hat-tilt-weight"), (args.grf_weight, "--grf-weight"),
                          (args.effort, "--effort"), (args.slip_weight, "--slip-weight"),
                          (args.fore_aft_weight, "--fore-aft-weight"), (args.touchdown_weight, "--touchdown-weight"),
                          (args.total_grf_weight, "--total-grf-weight"), (args.liftoff_weight, "--liftoff-weight"),
                          (args.foot_grf_weight, "--foot-grf-weight")):
        if not (np.isfinite(value) and value >= 0):
            raise ValueError(f"{option} must be finite and >= 0, got {value}")
    if args.weights is not None and not all(np.isfinite(v) and v >= 0 for v in args.weights):
        raise ValueError(f"--weights must be finite and >= 0, got {args.weights}")
    model = make_model()
    warm = None if args.warm_start is None else gait.gait_from_argument(model, args.warm_start)
    weights = None if args.weights is None else {j: args.weights[k % 3] for k, j in enumerate(gait.JOINTS)}
    # the target: a fit to the data at the order of the gait (at most 12, which fits measured
    # curves to a fraction of a degree and leaves the optimiser the higher harmonics)
    target = optimize.target_from_samples(phase, angles, period, min(args.order, 12))
    result = optimize.optimize(model, target, order=args.order, hat_order=args.hat_order,
                               collocation=args.collocation, warm_start=warm, speed=args.speed_range,
                               effort=args.effort, weights=weights, max_wall_time=args.max_time,
                               hat_tilt_weight=args.hat_tilt_weight, max_iter=args.max_iter,
                               grf_template=optimize.typical_grf if args.grf_weight > 0 else None,
                               grf_weight=args.grf_weight, slip_weight=args.slip_weight,
                               fore_aft_template=optimize.typical_fore_aft_grf
                               if args.fore_aft_weight > 0 or args.fore_aft_peak is not None else None,
                               fore_aft_weight=args.fore_aft_weight, touchdown_weight=args.touchdown_weight,
                               total_grf_max=args.total_grf_max, total_grf_weight=args.total_grf_weight,
                               liftoff_weight=args.liftoff_weight, liftoff_share=args.liftoff_share,
                               foot_grf_max=args.foot_grf_max,
                               foot_grf_weight=args.foot_grf_weight,
                               double_support=None if args.double_support is None else args.double_support[0],
                               double_support_weight=0.0 if args.double_support is None else args.double_support[1],
                               fore_aft_peak_min=None if args.fore_aft_peak is None else args.fore_aft_peak[0],
                               fore_aft_peak_weight=0.0 if args.fore_aft_peak is None else args.fore_aft_peak[1],
                               multiplier_bounds=None if args.stability is None else
                               [(optimize.STABLE_P, optimize.PAPER_D, None, args.stability)],
                               growth_bounds=None if args.growth is None else
                               [(optimize.STABLE_P, optimize.PAPER_D, optimize.GROWTH_CYCLES, args.growth)],
                               stability_gradient=args.stability_gradient,
                               name=args.name or args.samples,
                               source=f"flexgait.fit_gait --optimize (joints order {args.order}, HAT order "
                                      f"{args.hat_order}) from {args.samples}")
    for line in result.lines():
        print(line)
    if result.max_hat_residual > _ACCEPT_HAT_RESIDUAL:
        print(f"error: the optimiser left the HAT rows at {result.max_hat_residual:.2e} BW ({result.status}); "
              "nothing written", file=sys.stderr)
        return 1
    if not result.success:
        print(f"note: {result.status}: the objective may still decrease with more --max-iter; the motion is "
              "consistent (HAT rows below the tolerance and the orbit search decides)")
    if result.orbit is None or not result.orbit.converged:
        print("error: the constraint model has no periodic orbit near the optimised motion; nothing written",
              file=sys.stderr)
        return 1
    result.reference.save(args.output)
    print("departure of the consistent gait from the data:")
    for line in optimize.departure_lines(optimize.departure_table(result.reference, phase, angles)):
        print("  " + line)
    print("the consistent gait measured (the issue's realism targets; RMS from the shipped normative curves):")
    for line in optimize.walking_report(model, result, gait.NORMATIVE_DATA):
        print("  " + line)
    print(f"wrote {args.output}")
    return 0


