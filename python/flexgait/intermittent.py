"""Intermittent control (paper §5): a PD feedback that acts for w seconds from phase phi_on and
again from phi_on + 1/2 (once per step, eq. 5.5), on top of U_ff + continuous PD (eq. 2.6-2.7).

- SMC (eq. 5.1-5.4) steers the state to the stable manifold of the (unstable) reference cycle:
  the target is x_r plus the current error with its unstable Floquet modes removed.
- LCC (eq. 5.6) steers it to the cycle itself.

Both are ordinary torque laws (flexgait.simulate, flexgait.floquet.monodromy, rhs, rhs_jacobian).
Beyond the paper, ``linear_monodromy`` gives the monodromy of the intermittently controlled cycle
linearised about x_r, which predicts the simulations' verdict in milliseconds.

Gains: a number, (ankle, knee, hip) or a 9-vector diagonal (zero on the HAT rows); P in N m/rad,
D in N m s/rad; phi_on in cycles of the desired trajectory's phase, w in seconds.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from . import _core, _count
from ._core import PAPER_D, VARIATIONAL_GRID_STEPS, IntermittentLaw, TrackingLaw
from .gait import gait_name, papers_start

_trapezoid = getattr(np, "trapezoid", None) or getattr(np, "trapz")  # renamed in NumPy 2

__all__ = ["SMC", "LCC", "IntermittentLaw", "linear_monodromy", "linear_window_map", "IntermittentRun", "run", "WindowMap",
           "window_map", "window_run", "PAPER_SETTINGS", "WINDOW_GRID", "P_ANALOGUE", "P_ANALOGUE_WITHIN",
           "P_ANALOGUE_STEP", "p_analogue", "AnalogueScan",
           "scan_p_analogue"]

# The paper's settings of figures 8-11: P+ = 500, D+ = 10 on every joint, onset right after heel
# contact, windows of 0.10 s.
PAPER_SETTINGS = {"P_plus": 500.0, "D_plus": 10.0, "phi_on": 0.003, "w": 0.10}

# The analogue of the paper's P = (700, 700, 700). That gain plays one role in §5: continuous PD
# is unstable there and, from the paper's start (theta + 0.001 rad on x_r(0)), falls within a
# few steps (figure 6b), so that the intermittent controller has something to rescue. Its ratio
# to the paper's stability edge (700 / 890 = 0.79) does not carry over: on flexgait's gaits PD
# just below the edge settles onto another nearby cycle instead of falling (docs/floquet.md,
# "Below the edge"). So the analogue is chosen by the role: the largest P on a grid of step
# P_ANALOGUE_STEP down the diagonal (D = 10) whose run from the paper's start falls before
# t = P_ANALOGUE_WITHIN periods (scan_p_analogue computes it). Values per named gait
# (docs/intermittent.md, "The P analogue"):
#   designed:       edge P = 336; 240-330 do not fall (settle near x_r); 230 falls at 7.56 T,
#                   220 at 5.96 T, 210 at 5.20 T, 200 at 4.72 T  ->  200 (0.60 of the edge)
#   impact-landing: edge P = 771; 760 down to 250 do not fall in 15 cycles (the paper's 700
#                   among them); 240 falls at 14.84 T, 230 at 14.32 T, 220 at 4.98 T  ->  220
#   normative:      edge P = 1010 (a flip); 1010 down to 230 do not fall in 15 cycles (the
#                   paper's 700 among them; stable again for 260-300); 220 falls at 8.19 T,
#                   210 at 6.17 T, 200 at 5.17 T, 190 at 4.63 T  ->  190
P_ANALOGUE_WITHIN = 5
P_ANALOGUE_STEP = 10.0
P_ANALOGUE = {"designed": 200.0, "impact-landing": 220.0, "normative": 190.0}


# Figure 10's grid as the paper draws it: phi_on over the whole cycle, w from 1 % to 15 % of T.
WINDOW_GRID = {"phi_points": 20, "w_points": 20, "w_from": 0.01, "w_to": 0.15}


def p_analogue(gait: str | None = "default") -> float:
    """The P (every joint, N m/rad; D = 10) standing in for the paper's 700 on a named gait
    (P_ANALOGUE, chosen by scan_p_analogue's rule; None and "default" name the default gait)."""
    key = gait_name(gait)
    if key not in P_ANALOGUE:
        raise ValueError(f"no documented P analogue for gait {gait!r}; known: {', '.join(P_ANALOGUE)} "
                         "(compute one with scan_p_analogue)")
    return P_ANALOGUE[key]


def _check_cycle(cycle):
    if not isinstance(cycle, _core.ReferenceCycle):
        raise TypeError(f"cycle must be a flexgait.gait.ReferenceCycle, got {type(cycle).__name__}")


def _check_law(law):
    if not hasattr(law, "period") or not (hasattr(law, "phi0") or hasattr(law, "base")):
        raise TypeError(f"law must be a torque law that follows a cycle (TrackingLaw, SMC, LCC), got {type(law).__name__}")


def _grid(v, name: str) -> np.ndarray:
    """A non-empty 1-D grid of finite numbers; TypeError/ValueError naming ``name``."""
    if isinstance(v, (str, bytes)):
        raise TypeError(f"{name} must be a 1-D sequence of numbers, got {type(v).__name__}")
    try:
        a = np.atleast_1d(np.asarray(v, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a 1-D sequence of numbers, got {type(v).__name__}") from None
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a non-empty 1-D grid of finite numbers, got {v!r}")
    return a


def _phi0_of(law) -> float:
    return float(law.phi0 if hasattr(law, "phi0") else law.base.phi0)


def SMC(model, cycle, P, D, P_plus, D_plus, phi_on: float, w: float, basis: str = "onset", phi0: float = 0.0,
        sub_windows: int = 8, steps: int = VARIATIONAL_GRID_STEPS) -> IntermittentLaw:
    """The stable-manifold controller. ``basis="onset"``: the paper's Floquet basis frozen at the
    window's onset phase for the whole window (eq. 5.1); ``"phase"``: the basis at the phase of
    each of ``sub_windows`` pieces of the window (the eigenvectors jump at heel contact and
    toe-off, figure 5, and a window of 0.1 s straddles them). The projectors come from the
    continuous-PD cycle's monodromy (fast path, ``steps`` grid steps) at those phases; a cycle
    with no unstable mode there is refused (ValueError)."""
    base = TrackingLaw(model, cycle, P, D, phi0)
    return IntermittentLaw(model, base, "stable_manifold", P_plus, D_plus, phi_on, w, basis, sub_windows, steps)


def LCC(model, cycle, P, D, P_plus, D_plus, phi_on: float, w: float, phi0: float = 0.0) -> IntermittentLaw:
    """The limit-cycle controller: in the windows, P + P+ and D + D+ toward x_r (eq. 5.6)."""
    return IntermittentLaw(model, TrackingLaw(model, cycle, P, D, phi0), "limit_cycle", P_plus, D_plus, phi_on, w)


def linear_monodromy(model, cycle, law: IntermittentLaw, method: str = "fast", grid=None, **monodromy_options):
    """Floquet analysis of the intermittently controlled cycle linearised about x_r: the product
    of the on- and off-window transition matrices. ``method="fast"``: the gain-affine grid
    (``grid``, or one built along the law's phase) split at the switching times; ``"variational"``:
    CVODES sensitivities through the switched law. Returns a flexgait.floquet.FloquetAnalysis."""
    from .floquet import FloquetAnalysis, monodromy

    _check_cycle(cycle)
    if not isinstance(law, IntermittentLaw):
        raise TypeError(f"law must be an IntermittentLaw (SMC or LCC), got {type(law).__name__}")
    if method == "fast":
        grid = grid if grid is not None else _core.variational_grid(model, cycle, law.base.phi0, VARIATIONAL_GRID_STEPS)
        return FloquetAnalysis(_core.monodromy_intermittent(grid, law), law.base.P, law.base.D, law.base.phi0)
    if method != "variational":
        raise ValueError(f"method must be 'fast' or 'variational', got {method!r}")
    x0 = cycle.state(0.0, law.base.phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, "variational", **monodromy_options)
    return FloquetAnalysis(Phi, law.base.P, law.base.D, law.base.phi0, info)


def _window_axes(cycle, phi_on, w):
    """Figure 10's (phi_on, w) grid: the given axes, or WINDOW_GRID's (phi_on over the whole
    cycle, w from 0.01 T to 0.15 T)."""
    T = cycle.period
    try:
        phi_on = (np.linspace(0.0, 1.0, WINDOW_GRID["phi_points"], endpoint=False) if phi_on is None
                  else np.asarray(phi_on, dtype=float))
        w = (np.linspace(WINDOW_GRID["w_from"] * T, WINDOW_GRID["w_to"] * T, WINDOW_GRID["w_points"]) if w is None
             else np.asarray(w, dtype=float))
    except (TypeError, ValueError):
        raise TypeError("phi_on and w must be 1-D sequences of numbers") from None
    if phi_on.ndim != 1 or w.ndim != 1 or not len(phi_on) or not len(w):
        raise ValueError("phi_on and w must be non-empty 1-D grids")
    return phi_on, w


def linear_window_map(model, cycle, P, D=PAPER_D, phi_on=None, w=None, controller: str = "SMC",
                      P_plus=PAPER_SETTINGS["P_plus"], D_plus=PAPER_SETTINGS["D_plus"], basis: str = "onset",
                      phi0: float = 0.0, grid=None, sub_windows: int = 8, steps: int = VARIATIONAL_GRID_STEPS,
                      workers: int = 2) -> np.ndarray:
    """Figure 10's linear prediction: the max multiplier of ``linear_monodromy`` for every
    (phi_on[i], w[j]) of ``controller`` ("SMC" or "LCC", as built by SMC() / LCC() with these
    arguments), shape (len(phi_on), len(w)); axes as window_map's. One call shares what the
    cells have in common (the SMC projectors by phase, the off-window and LCC-window step
    products): the same values as the cell-by-cell route to round-off, in a fraction of its
    time. ``grid``: a variational grid along ``phi0`` (built if None); ``workers`` threads."""
    _check_cycle(cycle)
    phi_on, w = _window_axes(cycle, phi_on, w)
    if controller not in ("SMC", "LCC"):
        raise ValueError(f"controller must be 'SMC' or 'LCC', got {controller!r}")
    workers = _count(workers, "workers")
    base = TrackingLaw(model, cycle, P, D, phi0)
    grid = grid if grid is not None else _core.variational_grid(model, cycle, phi0, VARIATIONAL_GRID_STEPS)
    target = "stable_manifold" if controller == "SMC" else "limit_cycle"
    values, interrupted = _core.intermittent_window_map(model, grid, base, target, P_plus, D_plus, phi_on, w, basis,
                                                        sub_windows, steps, int(workers))
    if interrupted:
        err = KeyboardInterrupt(f"linear window map interrupted: {int(np.isfinite(values).sum())} of {values.size} cells "
                                "computed; the partial map (NaN where not computed) is this exception's .partial")
        err.partial = values
        raise err
    return values


@dataclass
class IntermittentRun:
    """A run from the paper's start (theta + 0.001 rad on x_r(0; phi0)) for ``cycles`` cycles.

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


def run(model, cycle, law, cycles: int = 100, method: str = "cvode", perturbation=None, samples_per_cycle: int = 200,
        **simulate_options) -> IntermittentRun:
    """Simulates ``law`` (any torque law following ``cycle``: TrackingLaw, SMC, LCC) from
    x_r(0; phi0) + perturbation (default theta + 0.001 rad, the paper's) for ``cycles`` cycles,
    sampled ``samples_per_cycle`` times a cycle, and measures it (IntermittentRun)."""
    from . import simulate

    cycles, samples_per_cycle = _count(cycles, "cycles"), _count(samples_per_cycle, "samples_per_cycle", 2)
    _check_cycle(cycle)
    _check_law(law)
    phi0 = _phi0_of(law)
    T = cycle.period
    if perturbation is None:
        x0 = papers_start(cycle, phi0)
    else:
        try:
            dx = np.asarray(perturbation, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"perturbation must be an (18,) array of numbers, got {type(perturbation).__name__}") from None
        if dx.shape != (18,) or not np.all(np.isfinite(dx)):
            raise ValueError(f"perturbation must be a finite (18,) array, got shape {dx.shape}")
        x0 = cycle.state(0.0, phi0) + dx
    t_eval = np.linspace(0.0, cycles * T, cycles * samples_per_cycle + 1)
    r = simulate(model, x0, (0.0, cycles * T), law, method, t_eval=t_eval, **simulate_options)
    if r.status not in ("success", "fall"):
        raise RuntimeError(f"intermittent run: {r.message}")
    t, x = r.t, r.x
    U = np.array([_core.torque(law, xi, ti) for xi, ti in zip(x, t)])
    fb = (U - cycle.feedforward(model, t + T * phi0))[:, 3:]
    span = max(t[-1] - t[0], 1e-300) if len(t) > 1 else 1e-300
    effort = float(_trapezoid((fb ** 2).sum(axis=1), t) / (span / T)) if len(t) > 1 else float("nan")
    power = float(_trapezoid(np.abs(U[:, 3:] * x[:, 12:]).sum(axis=1), t) / span) if len(t) > 1 else float("nan")
    if r.status == "fall":
        return IntermittentRun(r, cycles, int(np.floor(r.t_final / T)), float("nan"), effort, power)
    last = t >= (cycles - 1) * T - 1e-12
    err = x[last] - cycle.state(t[last], phi0)
    err[:, 1] = 0.0
    dist = float(_trapezoid(np.linalg.norm(err, axis=1), t[last]) / T)
    return IntermittentRun(r, cycles, cycles, dist, effort, power)


@dataclass
class AnalogueScan:
    """Continuous PD on the diagonal from the paper's start, P from high to low (N m/rad).

    ``max_multiplier``: of the linearised cycle at each P; ``fall_time``: t_fall / T, or
    ``cycles`` if the run walked them all (``fell`` says which); ``analogue``: the largest P whose
    run falls before ``within`` periods (None if none); ``settled``: the P where x_r is unstable (max multiplier > 1) yet the
    run does not fall in ``cycles`` (it settles on, or drifts toward, another cycle)."""

    P: np.ndarray
    max_multiplier: np.ndarray
    fall_time: np.ndarray
    cycles: int
    within: int
    analogue: float | None

    @property
    def fell(self) -> np.ndarray:
        return self.fall_time < self.cycles

    @property
    def settled(self) -> np.ndarray:
        return self.P[(self.max_multiplier > 1.0) & ~self.fell]

    def lines(self) -> list[str]:
        out = []
        for P, m, f, fell in zip(self.P, self.max_multiplier, self.fall_time, self.fell):
            what = f"falls at {f:.2f} T" if fell else f"walks {self.cycles} cycles"
            out.append(f"P = {P:g}: max |multiplier| {m:.3f}, {what}")
        return out


def scan_p_analogue(model, cycle, P=None, within: int = P_ANALOGUE_WITHIN, cycles: int = 15, D: float = PAPER_D,
                    workers: int = 2) -> AnalogueScan:
    """The rule behind P_ANALOGUE: runs continuous PD (gait.TrackingLaw) from the paper's start at
    each P of ``P`` (default: the diagonal from 350 down to 150 in steps of P_ANALOGUE_STEP) for
    ``cycles`` cycles; the analogue is the largest P whose run falls before ``within`` periods."""
    from .floquet import analyze_monodromy, monodromy_affine

    _check_cycle(cycle)
    P = np.arange(350.0, 149.0, -P_ANALOGUE_STEP) if P is None else np.sort(_grid(P, "P"))[::-1]
    if not np.all(P >= 0):
        raise ValueError(f"P must be >= 0, got {P}")
    within, cycles, workers = _count(within, "within"), _count(cycles, "cycles"), _count(workers, "workers")
    if cycles < within:
        raise ValueError(f"cycles ({cycles}) must be >= within ({within})")
    grid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS)
    mult = np.array([analyze_monodromy(monodromy_affine(grid, p, D)).max_multiplier for p in P])

    def one(p):
        r = run(model, cycle, TrackingLaw(model, cycle, float(p), D), cycles, samples_per_cycle=20)
        return float(r.result.t_final / cycle.period) if not r.survived else float(cycles)

    with ThreadPoolExecutor(max_workers=int(workers)) as pool:
        fall = np.array(list(pool.map(one, P)))
    quick = P[fall < within]
    return AnalogueScan(P, mult, fall, cycles, within, float(quick.max()) if len(quick) else None)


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
    _check_cycle(cycle)
    phi_on, w = _window_axes(cycle, phi_on, w)
    if isinstance(controllers, str) or not hasattr(controllers, "__iter__"):
        raise TypeError(f"controllers must be a sequence of 'SMC'/'LCC', got {controllers!r}")
    controllers = tuple(controllers)
    for name in controllers:
        if name not in ("SMC", "LCC"):
            raise ValueError(f"controller must be 'SMC' or 'LCC', got {name!r}")
    workers = _count(workers, "workers")
    grid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS) if predict else None
    out = WindowMap(phi_on, w, settings={"P": P, "D": D, "P_plus": P_plus, "D_plus": D_plus, "cycles": cycles,
                                         "basis": basis, "method": method})
    for name in controllers:
        _make(name, None, None, P, D, P_plus, D_plus, 0.0, 0.0, basis, check_only=True)
        cells = [(p, ww) for p in phi_on for ww in w]

        def one(cell):
            # building an SMC (its projectors) and the runs release the GIL: both go to the threads
            return window_run(model, cycle, name if name == "LCC" else f"SMC-{basis}", P, D, P_plus, D_plus, cell[0],
                              cell[1], cycles, method)

        with ThreadPoolExecutor(max_workers=max(1, int(workers))) as pool:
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
    if not isinstance(controller, str):
        raise TypeError(f"controller must be 'LCC', 'SMC-onset' or 'SMC-phase', got {type(controller).__name__}")
    kind, _, basis = controller.partition("-")
    law = _make(kind, model, cycle, P, D, P_plus, D_plus, phi_on, w, basis or "onset")
    try:
        r = run(model, cycle, law, cycles, method, samples_per_cycle=20)
    except RuntimeError:
        return 0.0, float("nan")
    return r.n_fall / cycles, r.dist


def _make(name, model, cycle, P, D, P_plus, D_plus, phi_on, w, basis, check_only=False):
    if name not in ("SMC", "LCC"):
        raise ValueError(f"controller must be 'SMC' or 'LCC', got {name!r}")
    if check_only:
        return None
    if name == "SMC":
        return SMC(model, cycle, P, D, P_plus, D_plus, phi_on, w, basis)
    if name == "LCC":
        return LCC(model, cycle, P, D, P_plus, D_plus, phi_on, w)
    raise ValueError(f"controller must be 'SMC' or 'LCC', got {name!r}")
