"""Runs under a torque law that follows a cycle (continuous PD, SMC, LCC), measured as §5
measures them, and figure 10's map of runs over the window's onset and length."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS
from ..core.checks import choice, choices, count, flag, vector
from ..core.simulate import simulate
from ..protocol.distance import mean_distance
from ..protocol.paper import PAPER_SETTINGS, papers_start
from .controllers import CONTROLLERS, check_cycle, check_law, law_name, make_law, phi0_of
from .linear import linear_window_map, window_axes

__all__ = ["IntermittentRun", "run", "WindowMap", "window_map", "window_run"]

_trapezoid = getattr(np, "trapezoid", None) or getattr(np, "trapz")  # renamed in NumPy 2


@dataclass
class IntermittentRun:
    """A run (from the paper's start unless given another) for ``cycles`` cycles.

    ``n_fall``: cycles completed before the fall, ``cycles`` if it walks on (the paper's N_fall);
    ``dist``: (1/T) int ||x - x_r|| dt over the last cycle, x excluded (the translation settles
    anywhere), NaN if it fell; ``effort``: int ||U_fb + U_int||^2 dt per cycle over the run up
    to its end or fall (N^2 m^2 s), the cost of rejecting the perturbation; ``power``: mean
    absolute joint power over the same span, (1/T_run) int sum_j |U_j qdot_j| dt (W)."""

    result: object
    cycles: int
    n_fall: int
    dist: float
    effort: float
    power: float

    @property
    def survived(self) -> bool:
        return self.n_fall >= self.cycles


def run(model, cycle, law, cycles: int = 100, method: str = "cvode", x0=None, samples_per_cycle: int = 200,
        **simulate_options) -> IntermittentRun:
    """Simulates ``law`` (any torque law following ``cycle``: TrackingLaw, SMC, LCC) from ``x0``
    (18,) (default the paper's start, flexgait.protocol.papers_start at the law's phase) for
    ``cycles`` cycles, sampled ``samples_per_cycle`` times a cycle, and measures it
    (IntermittentRun)."""
    cycles, samples_per_cycle = count(cycles, "cycles"), count(samples_per_cycle, "samples_per_cycle", 2)
    check_cycle(cycle)
    check_law(law)
    phi0 = phi0_of(law)
    T = cycle.period
    x0 = papers_start(cycle, phi0) if x0 is None else vector(x0, "x0", 18)
    t_eval = np.linspace(0.0, cycles * T, cycles * samples_per_cycle + 1)
    r = simulate(model, x0, (0.0, cycles * T), law, method, t_eval=t_eval, **simulate_options)
    if r.status not in ("success", "fall"):
        raise RuntimeError(f"run of {law_name(law)}: {r.message}")
    t, x = r.t, r.x
    U = np.array([_core.torque(law, xi, ti) for xi, ti in zip(x, t)])
    fb = (U - cycle.feedforward(model, t + T * phi0))[:, 3:]
    span = max(t[-1] - t[0], 1e-300) if len(t) > 1 else 1e-300
    effort = float(_trapezoid((fb ** 2).sum(axis=1), t) / (span / T)) if len(t) > 1 else float("nan")
    power = float(_trapezoid(np.abs(U[:, 3:] * x[:, 12:]).sum(axis=1), t) / span) if len(t) > 1 else float("nan")
    if r.status == "fall":
        return IntermittentRun(r, cycles, int(np.floor(r.t_final / T)), float("nan"), effort, power)
    last = t >= (cycles - 1) * T - 1e-12
    dist = mean_distance(t[last], x[last], cycle.state(t[last], phi0), T)
    return IntermittentRun(r, cycles, cycles, dist, effort, power)


@dataclass
class WindowMap:
    """N_fall / cycles over (phi_on, w) for each controller (figure 10), with the linear
    prediction (max multiplier of the linearised controlled cycle) in the same layout."""

    phi_on: np.ndarray
    w: np.ndarray
    ratio: dict = field(default_factory=dict)        # controller -> (len(phi_on), len(w))
    predicted: dict = field(default_factory=dict)    # controller -> max multiplier, same shape
    dist: dict = field(default_factory=dict)         # controller -> IntermittentRun.dist (NaN: fell)
    settings: dict = field(default_factory=dict)

    def min_stabilizing_w(self, controller: str) -> float:
        """The smallest w (s) at which some phi_on survives every cycle (NaN if none)."""
        if not isinstance(controller, str) or controller not in self.ratio:
            raise ValueError(f"controller must be one of {sorted(self.ratio)}, got {controller!r}")
        ok = np.where((self.ratio[controller] >= 1.0).any(axis=0))[0]
        return float(self.w[ok[0]]) if len(ok) else float("nan")


def window_map(model, cycle, P, D=PAPER_D, phi_on=None, w=None, controllers=("SMC", "LCC"), cycles: int = 100,
               P_plus=PAPER_SETTINGS["P_plus"], D_plus=PAPER_SETTINGS["D_plus"], basis: str = "onset",
               method: str = "cvode", workers: int = 2, predict: bool = True) -> WindowMap:
    """Figure 10: for each (phi_on, w) and controller, one run of ``cycles`` cycles from the
    paper's single perturbed start (as the paper does), N_fall / cycles; runs in ``workers``
    threads (the simulations release the GIL); a run the integrator gives up on counts as
    N_fall = 0. Default grid: phi_on over the whole cycle (20),
    w from 0.01 T to 0.15 T (20)."""
    check_cycle(cycle)
    phi_on, w = window_axes(cycle, phi_on, w)
    controllers = choices(controllers, "controllers", ("SMC", "LCC"), item="controller")
    cycles, workers = count(cycles, "cycles"), count(workers, "workers")
    flag(predict, "predict")
    grid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS) if predict else None
    out = WindowMap(phi_on, w, settings={"P": P, "D": D, "P_plus": P_plus, "D_plus": D_plus, "cycles": cycles,
                                         "basis": basis, "method": method})
    for name in controllers:
        cells = [(p, ww) for p in phi_on for ww in w]

        def one(cell):
            # building an SMC (its projectors) and the runs release the GIL: both go to the threads
            return window_run(model, cycle, name if name == "LCC" else f"SMC-{basis}", P, D, P_plus, D_plus, cell[0],
                              cell[1], cycles, method)

        with ThreadPoolExecutor(max_workers=workers) as pool:
            res = list(pool.map(one, cells))
        shape = (len(phi_on), len(w))
        out.ratio[name] = np.array([a for a, _ in res]).reshape(shape)
        out.dist[name] = np.array([d for _, d in res]).reshape(shape)
        if predict:  # all cells at once: they share projectors and step products
            out.predicted[name] = linear_window_map(model, cycle, P, D, phi_on, w, name, P_plus, D_plus, basis, grid=grid,
                                                    workers=workers)
    return out


def window_run(model, cycle, controller: str, P, D, P_plus, D_plus, phi_on: float, w: float, cycles: int,
               method: str = "cvode") -> tuple[float, float]:
    """One run of figure 10: (N_fall / cycles, dist) of ``controller`` ("LCC", "SMC-onset",
    "SMC-phase") from the paper's start; a run the integrator gives up on (deep in a fall) does
    not walk. Its linear prediction: linear_window_map."""
    choice(controller, "controller", CONTROLLERS)
    cycles = count(cycles, "cycles")
    law = make_law(controller, model, cycle, P, D, {"P_plus": P_plus, "D_plus": D_plus, "phi_on": phi_on, "w": w})
    try:
        r = run(model, cycle, law, cycles, method, samples_per_cycle=20)
    except RuntimeError:
        return 0.0, float("nan")
    return r.n_fall / cycles, r.dist
