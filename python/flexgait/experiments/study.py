"""The experiments of the paper's §5 on a flexgait gait (docs/intermittent.md): each a function
with its parameters, returning data that flexgait.plots draws and ``flexgait intermittent``
and ``flexgait reproduce`` print. A run "ends near x_r" when it walks every cycle and its
mean distance over the last (flexgait.protocol.distance) is below NEAR_DISTANCE.

- ``trace``: one run from the paper's start with its error, c-coefficients, GRF and on-periods
  (figures 8 and 9);
- ``window_study``: N_fall / cycles over (phi_on, w) for SMC (both bases) and LCC with the
  linear prediction and the double-support phases (figure 10);
- ``gain_study``: which unstable (Pa, Pk, Ph) each controller stabilizes, with dist classes and
  the linear prediction (figure 11);
- ``energetics``: feedback effort and joint power of continuous high-gain PD, LCC and SMC;
- ``agreement``: the linear prediction against the simulations, cell by cell.

Controller names: "PD" (continuous PD alone), "LCC", "SMC-onset" (the paper's basis frozen at
the window's onset, eq. 5.1), "SMC-phase" (the basis following the phase inside the window).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS
from ..core.checks import choice, choices, count, float_array, is_number, number, vector
from ..floquet.analysis import analyze_monodromy
from ..floquet.maps import stability_map
from ..gait.measures import feet_loaded, mask_intervals
from ..intermittent.controllers import CONTROLLERS, LAWS, check_cycle, check_settings, make_law
from ..intermittent.linear import linear_monodromy
from ..intermittent.runs import WindowMap, run, window_map
from ..protocol.distance import DIST_CLASSES, NEAR_DISTANCE
from ..protocol.paper import PAPER_SETTINGS, STABLE_P

__all__ = ["double_support", "Trace", "trace", "WindowStudy", "window_study", "GainStudy", "unstable_cells",
           "gain_study", "gain_run", "energetics", "Agreement", "agreement"]


# the C++ SMC's refusal of a cycle with no unstable mode at the window's phases (src/intermittent.cpp)
_REFUSED = "no unstable Floquet mode"


def _studied(name, results: dict) -> str:
    """``name`` if it is one of the controllers of a study's ``results``."""
    if not isinstance(name, str):
        raise TypeError(f"name must be a controller of the study ({', '.join(results)}), got {type(name).__name__}")
    if name not in results:
        raise ValueError(f"name must be a controller of the study ({', '.join(results)}), got {name!r}")
    return name


def _both_loaded(model, cycle, phases):
    x = cycle.state(np.asarray(phases, float) * cycle.period)
    return feet_loaded(model, x[:, :9], x[:, 9:]).all(axis=1)


def double_support(model, cycle, samples: int = 2000):
    """The double-support phases of x_r: (mask function, intervals, share per step). ``mask(phases)``
    says whether both feet carry load on x_r at each phase (cycles); ``intervals``: (start, end)
    phases in [0, 1] (an interval through phase 0 appears as two); share: their total / 2."""
    check_cycle(cycle)
    samples = count(samples, "samples", 2)
    ph = np.arange(samples) / samples
    both = _both_loaded(model, cycle, ph)
    intervals = mask_intervals(ph, both, end=1.0)
    share = float(both.mean() / 2.0)
    return (lambda phases: _both_loaded(model, cycle, np.mod(phases, 1.0))), intervals, share


def _dominant(model, cycle, P, D):
    grid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS)
    fl = analyze_monodromy(_core.monodromy_affine(grid, P, D))
    return fl, [j for j in range(18) if j != fl.unit_index][:3]


@dataclass
class Trace:
    """One run of a controller from the paper's start (figures 8 and 9). ``err`` = x - x_r,
    ``c``: its first three coefficients on the continuous-PD Floquet basis at phase 0 (the
    cycle's dominant non-unit modes, ``multipliers``); ``strobe``: sample indices at t = kT;
    ``grf``: vertical GRF of the left and right foot (N); ``on``: U_int acting; ``fall_time``:
    t of the fall (s), NaN if it walked all ``cycles``."""

    name: str
    P: float
    settings: dict
    t: np.ndarray
    x: np.ndarray
    err: np.ndarray
    c: np.ndarray
    multipliers: np.ndarray
    strobe: np.ndarray
    grf: np.ndarray
    on: np.ndarray
    fall_time: float
    run: object
    period: float
    double_support: list = field(default_factory=list)

    @property
    def fell(self) -> bool:
        return bool(np.isfinite(self.fall_time))

    @property
    def ends_near(self) -> bool:
        """Walked every cycle and ended near x_r (dist < NEAR_DISTANCE), not on another cycle."""
        return not self.fell and float(self.run.dist) < NEAR_DISTANCE

    def outcome(self) -> str:
        if self.fell:
            return f"falls at {self.fall_time / self.period:.2f} T"
        return f"walks {self.run.cycles} cycles (dist {self.run.dist:.1e})"


def trace(model, cycle, name: str, P, D=PAPER_D, cycles: int = 10, settings: dict | None = None,
          method: str = "cvode", samples_per_cycle: int = 200) -> Trace:
    """Runs ``name`` (make_law) from the paper's start for ``cycles`` cycles and collects the
    traces of figures 8 and 9."""
    samples_per_cycle = count(samples_per_cycle, "samples_per_cycle", 2)
    law = make_law(name, model, cycle, P, D, settings)
    r = run(model, cycle, law, cycles, method, samples_per_cycle=samples_per_cycle)
    t, x = r.result.t, r.result.x
    err = x - cycle.state(t)
    fl, cols = _dominant(model, cycle, P, D)
    c = np.array([fl.coefficients(e) for e in err])[:, cols]
    F = _core.contact_forces(model, x[:, :9], x[:, 9:])
    grf = np.stack([F[:, 0, 1] + F[:, 1, 1], F[:, 2, 1] + F[:, 3, 1]], axis=1)
    on = np.asarray(law.in_window(t), bool) if hasattr(law, "in_window") else np.zeros(len(t), bool)
    strobe = np.arange(0, len(t), samples_per_cycle)
    _, iv, _ = double_support(model, cycle)
    fall = float(r.result.t_final) if not r.survived else float("nan")
    s = check_settings(settings)
    return Trace(name, float(np.ravel(P)[0]), s, t, x, err, c, fl.multipliers[cols], strobe, grf, on, fall, r,
                 cycle.period, iv)


@dataclass
class WindowStudy:
    """Figure 10: ``map`` (WindowMap with one entry per controller name), the double-support
    phases of x_r (``ds_intervals``, ``ds_share`` per step, ``ds_mask(phases)``) and T."""

    map: WindowMap
    ds_intervals: list
    ds_share: float
    period: float
    ds_mask: object = None

    def _name(self, name):
        return _studied(name, self.map.ratio)

    def min_w_fraction(self, name: str) -> float:
        """The smallest w (as a fraction of T) at which some phi_on survives every cycle (NaN if none)."""
        return self.map.min_stabilizing_w(self._name(name)) / self.period

    def ends_near(self, name: str) -> np.ndarray:
        """Cells that walk every cycle and end near x_r (dist < NEAR_DISTANCE): stabilized x_r
        itself rather than walking on another cycle."""
        name = self._name(name)
        return (self.map.ratio[name] >= 1.0) & (np.nan_to_num(self.map.dist[name], nan=np.inf) < NEAR_DISTANCE)

    def min_w_fraction_near(self, name: str) -> float:
        """The smallest w (as a fraction of T) at which some phi_on ends near x_r (NaN if none)."""
        ok = np.where(self.ends_near(name).any(axis=0))[0]
        return float(self.map.w[ok[0]] / self.period) if len(ok) else float("nan")

    def onsets_in_double_support(self, name: str, tol: float = 0.01) -> tuple[int, int]:
        """(stabilizing cells whose phi_on lies in double support of x_r, or up to ``tol``
        cycles before it, all stabilizing cells). A window is applied every half cycle, so
        either double support counts."""
        name = self._name(name)
        tol = number(tol, "tol (cycles)", 0.0)
        ok = self.map.ratio[name] >= 1.0
        ph = self.map.phi_on
        inside = np.asarray(self.ds_mask(ph), bool) | np.asarray(self.ds_mask(ph + tol), bool)
        return int(ok[inside].sum()), int(ok.sum())

    def stabilizing_onsets(self, name: str) -> np.ndarray:
        """The phi_on at which some w walks every cycle."""
        return self.map.phi_on[(self.map.ratio[self._name(name)] >= 1.0).any(axis=1)]


def window_study(model, cycle, P, D=PAPER_D, phi_on=None, w=None, controllers=CONTROLLERS, cycles: int = 100,
                 P_plus=PAPER_SETTINGS["P_plus"], D_plus=PAPER_SETTINGS["D_plus"], method: str = "cvode",
                 workers: int = 2) -> WindowStudy:
    """Figure 10 for each controller: window_map (one run per cell from the paper's single
    perturbed start, as the paper) with the linear prediction, plus the double support."""
    check_cycle(cycle)
    controllers = choices(controllers, "controllers", CONTROLLERS, item="controller")
    cycles, workers = count(cycles, "cycles"), count(workers, "workers")
    out = None
    for name in controllers:
        kind, _, basis = name.partition("-")
        wm = window_map(model, cycle, P, D, phi_on, w, (kind,), cycles, P_plus, D_plus, basis or "onset", method,
                        workers)
        if out is None:
            out = WindowMap(wm.phi_on, wm.w, settings=dict(wm.settings, basis=None))
        out.ratio[name], out.predicted[name], out.dist[name] = wm.ratio[kind], wm.predicted[kind], wm.dist[kind]
    mask, iv, share = double_support(model, cycle)
    return WindowStudy(out, iv, share, cycle.period, mask)


@dataclass
class GainStudy:
    """Figure 11: the (Pa, Pk, Ph) cells of a grid where continuous PD is unstable (``gains``,
    ``pd_max`` their max multiplier; ``reach``: distance in gain space to the nearest stable
    cell of the grid, N m/rad) and, per controller, arrays over those cells: ``survived``,
    ``n_fall``, ``dist``, ``effort``, ``power``, ``predicted`` (linear max multiplier) and
    ``refused`` (SMC with no unstable mode at the window phases), ``solver_stopped`` (CVODE gave
    up on the run, e.g. repeated right-hand-side failures deep in a fall: not stabilized)."""

    gains: np.ndarray
    pd_max: np.ndarray
    reach: np.ndarray
    axes: tuple
    settings: dict
    cycles: int
    results: dict = field(default_factory=dict)

    def _column(self, name: str, key: str, dtype) -> np.ndarray:
        """results[name][key], empty when the grid had no unstable cell to run."""
        return np.asarray(self.results[_studied(name, self.results)].get(key, np.zeros(0, dtype)), dtype)

    def stabilized(self, name: str) -> np.ndarray:
        """Cells the run walks every cycle (the paper's criterion: no fall)."""
        return self._column(name, "survived", bool)

    def ends_near(self, name: str) -> np.ndarray:
        """Cells the run walks and ends near x_r (dist < NEAR_DISTANCE)."""
        walked = self.stabilized(name)
        return walked & (np.nan_to_num(self._column(name, "dist", float), nan=np.inf) < NEAR_DISTANCE)

    def dist_classes(self, name: str) -> tuple[int, int, int]:
        """Stabilized cells with dist < 0.05, in [0.05, 0.1), >= 0.1."""
        walked = self.stabilized(name)
        d = self._column(name, "dist", float)[walked]
        lo, hi = DIST_CLASSES
        return int((d < lo).sum()), int(((d >= lo) & (d < hi)).sum()), int((d >= hi).sum())


def unstable_cells(model, cycle, Pa, Pk, Ph, D, grid, settings: dict, cycles: int) -> GainStudy:
    """The GainStudy of figure 11 before any run: the cells of the Pa x Pk x Ph grid where
    continuous PD is unstable (floquet.stability_map on ``grid``), their max multiplier and
    their distance to the nearest stable cell (inf if the grid has none)."""
    settings, cycles = check_settings(settings), count(cycles, "cycles")
    smap = stability_map(model, cycle, Pa, Pk, Ph, D, grid=grid)
    G = np.array(np.meshgrid(smap.Pa, smap.Pk, smap.Ph, indexing="ij")).reshape(3, -1).T
    M = smap.max_multiplier.reshape(-1)
    bad = M >= 1.0
    stable_pts = G[~bad]
    reach = (np.array([np.linalg.norm(stable_pts - g, axis=1).min() for g in G[bad]]) if len(stable_pts)
             else np.full(bad.sum(), np.inf))
    return GainStudy(G[bad], M[bad], reach, (smap.Pa, smap.Pk, smap.Ph), settings, cycles)


def gain_study(model, cycle, Pa, Pk, Ph, D=PAPER_D, controllers=("PD",) + CONTROLLERS, settings: dict | None = None,
               cycles: int = 100, method: str = "cvode", workers: int = 2) -> GainStudy:
    """Figure 11: floquet.stability_map over Pa x Pk x Ph picks the cells where continuous PD is
    unstable; each controller (fixed ``settings``, default PAPER_SETTINGS) runs there from the
    paper's start for ``cycles`` cycles, with its linear prediction. "PD" (continuous PD alone)
    is the baseline: where it walks too, x_r is unstable but the start does not fall (it settles
    on another cycle)."""
    check_cycle(cycle)
    controllers = choices(controllers, "controllers", LAWS, item="controller")
    s = check_settings(settings)
    cycles, workers = count(cycles, "cycles"), count(workers, "workers")
    grid = _core.variational_grid(model, cycle, 0.0, VARIATIONAL_GRID_STEPS)
    out = unstable_cells(model, cycle, Pa, Pk, Ph, D, grid, s, cycles)

    def one(args):
        name, g = args
        pd_max = float(out.pd_max[np.flatnonzero((out.gains == g).all(axis=1))[0]])
        return gain_run(model, cycle, grid, name, g, D, s, cycles, method, pd_max)

    for name in controllers:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(one, [(name, g) for g in out.gains]))
        out.results[name] = {k: np.array([row[k] for row in rows]) for k in rows[0]} if rows else {}
    return out


def gain_run(model, cycle, grid, name: str, gains, D, settings: dict, cycles: int, method: str = "cvode",
             pd_max: float = float("nan")) -> dict:
    """One cell of figure 11: controller ``name`` (make_law) at ``gains`` from the paper's start,
    with its linear prediction (continuous PD: ``pd_max``, its max multiplier): survived,
    n_fall, dist, effort, power, predicted, refused, solver_stopped (see GainStudy); ``pd_max``
    NaN: not known."""
    check_cycle(cycle)
    choice(name, "name", LAWS)
    settings, cycles = check_settings(settings), count(cycles, "cycles")
    vector(gains, "gains (P)")  # types and finiteness here; sizes and signs: the law's, as "P"
    if grid is not None and not isinstance(grid, _core.VariationalGrid):
        raise TypeError(f"grid must be a flexgait.floquet.VariationalGrid or None, got {type(grid).__name__}")
    if not is_number(pd_max):
        raise TypeError(f"pd_max must be a number (NaN: not known), got {type(pd_max).__name__}")
    if pd_max < 0:
        raise ValueError(f"pd_max must be a multiplier's modulus, >= 0 (NaN: not known), got {pd_max!r}")
    try:
        law = make_law(name, model, cycle, gains, D, settings)
    except ValueError as err:
        if not (name.startswith("SMC") and _REFUSED in str(err)):
            raise
        return dict(survived=False, n_fall=-1, dist=np.nan, effort=np.nan, power=np.nan, predicted=np.nan,
                    refused=True, solver_stopped=False)
    pred = linear_monodromy(model, cycle, law, grid=grid).max_multiplier if name != "PD" else float(pd_max)
    try:
        r = run(model, cycle, law, cycles, method, samples_per_cycle=50)
    except RuntimeError:  # the integrator gave up (counted as not stabilized, in ``solver_stopped``)
        return dict(survived=False, n_fall=-2, dist=np.nan, effort=np.nan, power=np.nan, predicted=pred,
                    refused=False, solver_stopped=True)
    return dict(survived=r.survived, n_fall=r.n_fall, dist=r.dist, effort=r.effort, power=r.power,
                predicted=pred, refused=False, solver_stopped=False)


def energetics(model, cycle, P, D=PAPER_D, cycles: int = 20, settings: dict | None = None,
               controllers=CONTROLLERS, high_gain: float = STABLE_P, method: str = "cvode") -> list[dict]:
    """For continuous PD at ``high_gain`` and at ``P`` and for each controller at ``P``, one run
    from the paper's start: whether it survives ``cycles``, int ||U_fb + U_int||^2 dt per cycle
    (effort, N^2 m^2 s) and the mean joint power (W) (IntermittentRun)."""
    check_cycle(cycle)
    controllers = choices(controllers, "controllers", LAWS, empty=True, item="controller")
    cycles = count(cycles, "cycles")
    vector(high_gain, "high_gain (P of the high-gain PD)")  # types and finiteness; sizes and signs: the law's
    check_settings(settings)
    rows = []
    for name, gains in [("PD", high_gain), ("PD", P)] + [(c, P) for c in controllers]:
        r = run(model, cycle, make_law(name, model, cycle, gains, D, settings), cycles, method, samples_per_cycle=100)
        rows.append(dict(name=name, P=float(np.ravel(gains)[0]), survived=r.survived, n_fall=r.n_fall, dist=r.dist,
                         effort=r.effort, power=r.power))
    return rows


@dataclass
class Agreement:
    """The linear prediction (x_r stable: max multiplier < 1) against the runs (back to x_r:
    walked every cycle and ended with dist < NEAR_DISTANCE), cell by cell: ``fraction``
    agreeing; ``stable_but_fell``: predicted stable, not back (the start left the linear basin:
    fell, or settled on another cycle); ``unstable_but_walked``: predicted unstable, back, and of
    these ``too_short``: a run of ``cycles`` too short to show the growth (the 0.001 rad start
    grown by the predicted multiplier stays below 0.05)."""

    n: int
    agree: int
    stable_but_fell: int
    unstable_but_walked: int
    too_short: int

    @property
    def fraction(self) -> float:
        return self.agree / self.n if self.n else float("nan")

    def line(self) -> str:
        return (f"{self.agree}/{self.n} agree ({100 * self.fraction:.0f} %); predicted stable, not back: "
                f"{self.stable_but_fell}; predicted unstable, back: {self.unstable_but_walked} "
                f"({self.too_short} of them too short a run to show the growth)")


def agreement(predicted, survived, cycles: int) -> Agreement:
    """Agreement of predicted max multipliers with the runs' return to x_r (``survived``: bool
    arrays of one shape; NaN predictions, e.g. refused cells, are left out)."""
    p = float_array(predicted, "predicted must be an array of max multipliers (NaN: none)")
    s = np.asarray(survived)
    if s.dtype != bool:
        raise TypeError(f"survived must be an array of bools, got {type(survived).__name__} of {s.dtype}")
    if p.shape != s.shape:
        raise ValueError(f"predicted {p.shape} and survived {s.shape} must have one shape")
    if np.any(p < 0):
        raise ValueError("predicted must be max multipliers, >= 0 (NaN: none)")
    cycles = count(cycles, "cycles")
    p, s = p.ravel(), s.ravel()
    keep = np.isfinite(p)
    p, s = p[keep], s[keep]
    ps = p < 1.0
    walked = ~ps & s
    with np.errstate(over="ignore"):  # a large multiplier to the 100th power is inf: not "too short"
        short = walked & (1e-3 * p ** cycles < NEAR_DISTANCE)
    return Agreement(int(len(p)), int((ps == s).sum()), int((ps & ~s).sum()), int(walked.sum()), int(short.sum()))
