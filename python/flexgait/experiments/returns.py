"""The paper's-start experiment (§4) and the checks of the reference machinery: a run from the
paper's start under U_ff + PD judged by the one return rule (flexgait.protocol.returns), and
eq. (2.8) and the bridge to the full model (docs/gait.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, PeriodicOrbit, ReferenceCycle, TrackingLaw
from ..core.checks import choices, count, flag, gain, gains, grid, instance
from ..core.simulate import simulate
from ..floquet.analysis import analyze_monodromy
from ..protocol.distance import cycle_max_distance
from ..protocol.paper import PAPERS_START_TILT, STABLE_P, UNSTABLE_P, papers_start
from ..protocol.returns import LINEAR_SCALE, ReturnRun

__all__ = ["return_from_papers_start", "GaitChecks", "check_reference"]


def return_from_papers_start(model, cycle: ReferenceCycle, P, D: float = PAPER_D, cycles: int = 10,
                             method: str = "cvode", samples_per_cycle: int = 100, tilt: float = PAPERS_START_TILT,
                             linear: bool = True, **simulate_options) -> ReturnRun:
    """The paper's experiment on a reference cycle: from ``papers_start`` (theta + ``tilt``
    rad) under U_ff + PD (P, D; N m/rad, N m s/rad) for ``cycles`` cycles with ``method``
    (keywords to simulate), and its distance from x_r per cycle on ``samples_per_cycle``
    samples a cycle; with ``linear``, the same run from a tilt 1000 times smaller too, its
    distances from the same method's run started on x_r scaled back up (the linearisation's
    answer, which ``ReturnRun.returns`` compares)."""
    instance(cycle, ReferenceCycle, "cycle", "a ReferenceCycle")
    cycles, samples_per_cycle = count(cycles, "cycles"), count(samples_per_cycle, "samples_per_cycle", 2)
    flag(linear, "linear")
    T = cycle.period
    t_eval = np.linspace(0.0, cycles * T, cycles * samples_per_cycle + 1)
    P, D = gains(P, "P"), gains(D, "D")
    law = TrackingLaw(model, cycle, P, D)

    def run(offset):
        return simulate(model, papers_start(cycle, 0.0, offset), (0.0, cycles * T), law, method, t_eval=t_eval,
                        **simulate_options)

    def per_cycle(r, x_ref):
        return cycle_max_distance(r.x, x_ref, samples_per_cycle)  # x may settle shifted

    r = run(tilt)
    lin = from_on = mu = None
    if linear and tilt != 0:
        mu = float(analyze_monodromy(_core.monodromy_affine(_core.variational_grid(model, cycle, 0.0,
                                                                                   VARIATIONAL_GRID_STEPS), P, D)).max_multiplier)
        # from the same method's run started on x_r, not from x_r itself: the integrator's own
        # departure (Euler's, a tolerance's) would be scaled up with the distances
        on, near = run(0.0), run(tilt * LINEAR_SCALE)
        if len(on.t) == len(near.t) == len(t_eval):
            lin = per_cycle(near, on.x) / LINEAR_SCALE
            from_on = per_cycle(r, on.x[:len(r.t)])
        else:  # the run on x_r or the linearised one fell: no linear answer to compare with
            lin = from_on = np.zeros(0)
    return ReturnRun(r, T, per_cycle(r, cycle.state(r.t)), lin, from_on, mu)


@dataclass
class GaitChecks:
    """The checks of the reference machinery (eq. 2.8 and the bridge to the full model)."""

    orbit: PeriodicOrbit
    cycle: ReferenceCycle
    max_hat_feedforward_rel: float  # max |U_ff[0:3]| / body weight over the cycle (eq. 2.8)
    max_residual_rel: float  # max ||f(x_r, t) - dx_r/dt|| / max ||dx_r/dt||
    on_cycle_deviation: dict = field(default_factory=dict)  # P -> max |x - x_r| over 10 cycles, CVODE
    perturbed: dict = field(default_factory=dict)  # (P, method) -> ReturnRun.summary() from the paper's start

    def lines(self) -> list[str]:
        o, c = self.orbit, self.cycle
        mult = ", ".join(f"{abs(m):.4g}" for m in sorted(o.multipliers, key=lambda z: -abs(z)))
        out = [
            f"constraint-model orbit: {o.message}",
            f"  speed {o.speed:.4g} m/s, |Floquet multipliers| {mult}",
            "  HAT table residual (midway between knots): " + ", ".join(f"{k} {v:.2e}" for k, v in c.fit_residual.items()),
            f"eq. (2.8): max |U_ff HAT rows| / body weight = {self.max_hat_feedforward_rel:.3e} (target <= 1e-6)",
            f"x_r solves the full model: max ||f(x_r, t) - x_r'|| / max ||x_r'|| = {self.max_residual_rel:.3e}",
        ]
        for P, dev in self.on_cycle_deviation.items():
            out.append(f"started on x_r, P = {P:g}, D = 10, 10 cycles (CVODE rtol 1e-10): max |x - x_r| = {dev:.3e}")
        for (P, method), s in self.perturbed.items():
            out.append(f"theta + {PAPERS_START_TILT:g} rad, P = {P:g}, {method}: {s}")
        return out


def check_reference(model, cycle: ReferenceCycle, orbit: PeriodicOrbit, gains=(STABLE_P, UNSTABLE_P), cycles: int = 10,
                    methods=("cvode", "euler")) -> GaitChecks:
    """Runs the machinery's checks on a reference cycle (docs/gait.md)."""
    instance(cycle, ReferenceCycle, "cycle", "a ReferenceCycle")
    instance(orbit, PeriodicOrbit, "orbit", "a PeriodicOrbit")
    cycles = count(cycles, "cycles")
    gains = [gain(float(P), "gains (P values, N m/rad)") for P in grid(gains, "gains (P values, N m/rad)")]
    methods = choices(methods, "methods", ("euler", "rk4", "cvode"), empty=True, item="method")

    T = cycle.period
    t = np.linspace(0.0, T, 2000, endpoint=False)
    uff = cycle.feedforward(model, t)
    max_hat = np.abs(uff[:, :3]).max() / model.body_weight
    x = cycle.state(t)
    law = TrackingLaw(model, cycle, STABLE_P, PAPER_D)
    q, qd, qdd = cycle.evaluate(t)
    xdot = np.hstack([qd, qdd])
    f = np.array([_core.rhs(model, law, xi, ti) for xi, ti in zip(x, t)])
    resid = np.linalg.norm(f - xdot, axis=1).max() / np.linalg.norm(xdot, axis=1).max()
    checks = GaitChecks(orbit, cycle, float(max_hat), float(resid))
    x0 = cycle.state(np.array(0.0))
    t_eval = np.linspace(0.0, cycles * T, cycles * 100 + 1)
    for P in gains:
        law = TrackingLaw(model, cycle, P, PAPER_D)
        r = simulate(model, x0, (0.0, cycles * T), law, "cvode", rtol=1e-10, atol=1e-12, t_eval=t_eval)
        n = len(r.t)
        checks.on_cycle_deviation[P] = float(np.abs(r.x - cycle.state(r.t)).max()) if n else float("nan")
        for method in methods:
            checks.perturbed[(P, method)] = return_from_papers_start(model, cycle, P, PAPER_D, cycles,
                                                                     method).summary()
    return checks
