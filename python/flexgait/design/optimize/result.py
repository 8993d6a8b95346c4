"""What an optimisation returns: ``OptimizedGait`` (the gait file, the solver's report, the
checks of eq. 2.8 on the series, the stability terms' values), built from the solver's unknowns
by ``finish``; ``combine_stages`` for a sequence of solves each started from the one before."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ... import _core
from ...gait import FourierSeries, JointReference, constraint_orbit

__all__ = ["OptimizedGait", "finish", "combine_stages"]


@dataclass
class OptimizedGait:
    """What ``optimize`` found: the gait file (``reference``, with ``hat_start`` on its converged
    constraint-model orbit when ``orbit.converged``), the solver's report and the checks."""

    reference: JointReference
    coefficients: np.ndarray  # the NLP's unknowns (see ``layout``)
    layout: dict  # coordinate -> slice of coefficients; "v": index of the speed
    period: float
    order: int
    hat_order: int
    collocation: int  # M
    n_variables: int
    n_constraints: int
    method: str  # "gauss-newton" or "ipopt"
    status: str  # the solver's return status (IPOPT's names)
    success: bool
    iterations: int
    solve_time: float  # s, the solver alone
    objective: float
    max_hat_residual: float  # max |U_HAT| / BW at the collocation times
    max_hat_residual_fine: float  # max |U_HAT| / BW on a grid 8x finer (between collocation times)
    kkt_residual: float  # Gauss-Newton: |grad f + Jg' lambda|_inf / max(1, |grad f|_inf) (least-squares lambda)
    speed: float  # v, m/s
    orbit: object = None  # PeriodicOrbit of the result (None if not computed)
    orbit_time: float = 0.0
    log: list = field(default_factory=list)
    # the stability term (``multiplier_bounds``): per bound the series' largest multiplier modulus at the
    # end, the evaluations (values) and finite-difference gradients it took, and their time (s)
    stability: list = field(default_factory=list)
    # the growth term (``growth_bounds``): per bound the series' largest ||S^n||_2 over its cycles at the end
    growth: list = field(default_factory=list)
    stability_evaluations: int = 0
    stability_gradients: int = 0
    stability_time: float = 0.0
    # normative_gait: the stages' solves before this one, in order (each with its own gait and counts)
    earlier_stages: list = field(default_factory=list, repr=False)
    # the settings it was found with (an Options)
    options: object = field(default=None, repr=False)

    def lines(self) -> list[str]:
        o = self.orbit
        out = [f"NLP: {self.n_variables} unknowns (joints order {self.order}, HAT order {self.hat_order}), "
               f"{self.n_constraints} constraints (HAT rows at M = {self.collocation} times)",
               f"{self.method}: {self.status} after {self.iterations} iterations, {self.solve_time:.1f} s; "
               f"objective {self.objective:.4g}, KKT residual {self.kkt_residual:.1e}",
               f"eq. (2.8) on the series: max |U_HAT| / BW {self.max_hat_residual:.2e} at the collocation times, "
               f"{self.max_hat_residual_fine:.2e} between them; speed {self.speed:.3f} m/s"]
        if self.stability or self.growth:
            terms = []
            if self.stability:
                terms.append("max |multiplier| " + ", ".join(
                    f"P = {gain_text(P)}, D = {D:g}: {m:.3f} ({bound_text(lo, hi)})" for (P, D, lo, hi), m in self.stability))
            if self.growth:
                terms.append("max growth ||S^n||_2 " + ", ".join(
                    f"P = {gain_text(P)}, D = {D:g}, n <= {n}: {g:.3g} (<= {hi:g})" for (P, D, n, hi), g in self.growth))
            out.append(f"stability terms on the series (fast path): {'; '.join(terms)}; {self.stability_evaluations} "
                       f"evaluations, {self.stability_gradients} gradients, {self.stability_time:.1f} s")
        if o is not None:
            out.append(f"constraint-model orbit: {o.message} ({self.orbit_time:.1f} s)")
        return out


def gain_text(P) -> str:
    P = np.atleast_1d(P)
    return f"{P[0]:g}" if np.all(P == P[0]) else "(" + ", ".join(f"{v:g}" for v in P) + ")"


def bound_text(lo, hi) -> str:
    return " and ".join(t for t in ((f">= {lo:g}" if lo is not None else ""), (f"<= {hi:g}" if hi is not None else "")) if t)


def finish(model, basis, dyn, popt, stats, solve_time, f_opt, T, order, hat_order, M, n, n_g, name, source,
            find_orbit) -> OptimizedGait:
    """The OptimizedGait of the unknowns ``popt``: the joints' series as a gait file, eq. (2.8)
    checked on the series at the collocation times and 8x finer, ``hat_start`` from the series at
    phase 0 or, with ``find_orbit``, from the constraint-model orbit searched from there."""
    bw = model.body_weight

    # the HAT residual on the series, at the collocation times and 8x finer
    res_c = np.abs(dyn.evaluate(popt)[0][: 9 * M].reshape(M, 9)[:, :3]).max() / bw
    tf = np.arange(8 * M) * (T / (8 * M))
    Af, Afd, Afdd = basis.matrices(tf)
    Uf = _core.inverse_dynamics_jacobian(model, Af @ popt, Afd @ popt, Afdd @ popt)[0]
    res_f = np.abs(Uf[:, :3]).max() / bw

    series = []
    for c in range(3, 9):
        s = popt[basis.layout[c]]
        series.append(FourierSeries(T, float(s[0]), list(map(float, s[1:order + 1])), list(map(float, s[order + 1:]))))
    ref = JointReference(T, series, name or "optimised", source or
                         f"flexgait.design.optimize: joints order {order}, HAT order {hat_order}, M = {M}")
    A0, Ad0, _ = basis.matrices(np.array([0.0]))
    q0, qd0 = A0[0] @ popt, Ad0[0] @ popt
    ref.hat_start = np.array([q0[0], 0.0, q0[2], qd0[0], qd0[1], qd0[2]])
    result = OptimizedGait(ref, popt, dict(basis.layout), T, order, hat_order, M, n, n_g, stats["method"],
                           stats["return_status"], bool(stats["success"]), int(stats["iter_count"]), solve_time,
                           f_opt, float(res_c), float(res_f), float(stats["kkt"]), float(popt[basis.layout["v"]]))
    if find_orbit:
        t1 = time.perf_counter()
        orbit = constraint_orbit(model, ref)
        result.orbit_time = time.perf_counter() - t1
        result.orbit = orbit
        if orbit.converged:
            x0 = np.asarray(orbit.x0)
            ref.hat_start = np.array([x0[0], x0[1], x0[2], x0[9], x0[10], x0[11]])
    return result


def combine_stages(done: list, stages: int) -> OptimizedGait:
    """The last of a sequence of solves, each started from the one before, with the totals:
    iterations and solver time summed, ``log`` each stage's report."""
    last = done[-1]
    last.earlier_stages = done[:-1]
    last.log = [f"stage {k}/{stages}: " + line for k, r in enumerate(done, 1) for line in r.lines()]
    last.iterations, last.solve_time = sum(r.iterations for r in done), sum(r.solve_time for r in done)
    return last


