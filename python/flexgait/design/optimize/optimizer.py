"""``optimize``: the nearest dynamically consistent gait to target joint curves (docs/optimize.md).
The settings are an ``Options`` (options.py, one declaration each); this module checks the
inputs, runs the continuation when asked, and hands one transcribed problem to its solver."""

from __future__ import annotations

import time

import numpy as np

from ...core.checks import number
from ...gait import JointReference, designed_gait
from .options import Options
from .result import OptimizedGait, combine_stages, finish
from .solver import OneBlasThread, callback, gauss_newton, ipopt
from .target import blend
from .transcription import Problem

__all__ = ["optimize", "CASADI_MISSING"]

CASADI_MISSING = "flexgait.design.optimize needs CasADi (pip install casadi; it bundles IPOPT)"


def optimize(model, target: JointReference, options: Options | None = None, *, warm_start=None, name: str = "",
             source: str = "", **settings) -> OptimizedGait:
    """The nearest dynamically consistent gait to ``target`` (docs/optimize.md): the joint
    reference (six Fourier series of period T) and HAT motion closest to the target's joints
    with the HAT unactuated along the cycle (the HAT rows of eq. 2.8 zero at the collocation
    times), every contact force from the model's own law, periodic up to the forward shift.

    target: a JointReference of the curves to track (e.g. ``target_from_samples`` of data); its
        period is T unless the option ``period`` (s) is given (the target is then read at the
        same phases).
    options, settings: the optimiser's settings, an ``Options`` and/or its keywords (each
        setting's default, unit, rule and meaning: ``OPTIONS``, the table in docs/optimize.md);
        keywords override ``options``. A wrong type is a TypeError, a wrong value a ValueError,
        each naming the setting.
    warm_start: the motion to start from, a JointReference (its constraint-model orbit gives the
        HAT) or an OptimizedGait (its series); default: the designed gait (gait.designed_gait), a
        hand-made motion the model walks.
    name, source: the gait file's.

    With ``continuation`` = k > 1 it solves k problems whose targets move from the warm start's
    joint curves to ``target`` in equal steps, each started from the one before (a far target in
    one step leaves IPOPT infeasible: the contact forces are stiff in the feet's depth);
    iterations and solve time are then the totals and ``log`` has each stage's report.
    """
    try:
        import casadi as ca
    except ImportError:
        raise ImportError(CASADI_MISSING) from None
    if not isinstance(target, JointReference):
        raise TypeError(f"target must be a JointReference (e.g. optimize.target_from_samples of the data), "
                        f"got {type(target).__name__}")
    o = Options.of(options, settings)
    T = number(target.period if o.period is None else o.period, "period", 0.0, strict=True)
    if o.continuation > 1:
        return _continuation(model, target, o.replace(period=T), warm_start, name, source)
    problem = Problem(ca, model, target, o, warm_start, T)
    if o.method == "gauss-newton":
        with OneBlasThread():
            popt, stats, solve_time = gauss_newton(problem.dyn, problem.L, problem.l0, problem.r_terms,
                                                   problem.g_terms, problem.p0, problem.lbx, problem.ubx, problem.lbg,
                                                   problem.ubg, o.max_iter, o.tol, o.max_wall_time, o.print_level,
                                                   problem.extras)
        f_opt = float(problem.at(popt)["f"]) + sum(float(np.sum(e.values(popt) ** 2)) for e in problem.extras)
    else:
        n, n_g = problem.n, problem.n_g
        fcb = callback("flexgait_objective", n, 1, lambda p: np.array([problem.at(p)["f"]]),
                       lambda p: problem.at(p)["df"])
        gcb = callback("flexgait_constraints", n, n_g, lambda p: problem.at(p)["g"], lambda p: problem.at(p)["dg"])
        with OneBlasThread():
            popt, stats, solve_time, f_opt = ipopt(ca, fcb, gcb, n, problem.p0, problem.lbx, problem.ubx, problem.lbg,
                                                   problem.ubg, o.max_iter, o.tol, o.max_wall_time, o.print_level)
    result = finish(model, problem.basis, problem.dyn, popt, stats, solve_time, f_opt, T, o.order, o.hat_order,
                    problem.M, problem.n, problem.n_g, name, source, o.find_orbit)
    result.options = o
    stab = problem.stability
    if stab is not None:
        result.stability, result.growth = stab.report(popt)
        result.stability_evaluations, result.stability_gradients = stab.evaluations, stab.gradients
        result.stability_time = stab.time
    return result


def _continuation(model, target, o: Options, warm_start, name, source) -> OptimizedGait:
    """``o.continuation`` solves towards ``target`` from the warm start's curves, each from the
    one before, within the one wall-time budget; only the last searches the orbit."""
    stages = o.continuation
    start = designed_gait() if warm_start is None else warm_start
    start_ref = start.reference if isinstance(start, OptimizedGait) else start
    prev, done = start, []
    t_begin = time.perf_counter()
    for k in range(1, stages + 1):
        tgt = target if k == stages else blend(start_ref, target, k / stages, o.period, o.order)
        left = o.max_wall_time - (time.perf_counter() - t_begin)
        if left <= 0:
            break
        prev = optimize(model, tgt, o.replace(continuation=1, find_orbit=k == stages, max_wall_time=left),
                        warm_start=prev, name=name, source=source)
        done.append(prev)
        if not prev.success and k < stages:
            break
    return combine_stages(done, stages) if done else prev
