"""The desired gait: joint-angle references, gait files, the constraint model's periodic orbit,
the reference limit cycle x_r (eq. 2.12) and the feed-forward torque U_ff (eq. 2.6).

Joint names and order follow q[3:9]: ankle_left, knee_left, hip_left, ankle_right, knee_right,
hip_right (rad; ankle dorsiflexion, knee flexion, hip flexion positive).
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass, field

import numpy as np

from . import _core, _count, _fspath, _options
from .floquet import _NOT_X
from ._core import (PAPER_PERIOD, REFERENCE_SAMPLES, ConstraintModelLaw, FourierSeries, JointReference, OrbitOptions,
                    PeriodicOrbit, ReferenceCycle, TrackingLaw, fit_fourier, knee_bend_reference)

JOINTS = ("ankle_left", "knee_left", "hip_left", "ankle_right", "knee_right", "hip_right")

__all__ = [
    "JOINTS", "FourierSeries", "JointReference", "ConstraintModelLaw", "OrbitOptions", "PeriodicOrbit",
    "ReferenceCycle", "TrackingLaw", "fit_fourier", "knee_bend_reference", "fit_reference", "read_gait_csv",
    "gait_csv_period",
    "read_normative_csv", "load_gait", "default_gait", "designed_gait", "impact_landing_gait", "gait_from_argument",
    "gait_name", "DEFAULT_GAIT", "DEFAULT_GAIT_NAME", "DESIGNED_GAIT", "GAIT_FILES",
    "IMPACT_LANDING_GAIT", "NORMATIVE_GAIT", "NAMED_GAITS", "constraint_orbit",
    "reference_cycle", "GaitChecks", "check_reference", "PAPERS_START_TILT", "RETURN_SHARE", "RETURN_LINEAR_SLACK", "papers_start", "ReturnRun",
    "return_from_papers_start",
]


_GAITS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gaits")
# flexgait.design's gait (docs/designed_gait.md), the default until the optimised one met every
# realism target of docs/optimize.md: python -m flexgait.design -o designed.json
DESIGNED_GAIT = os.path.join(_GAITS, "designed.json")
# The designed gait landing each heel with a spike (docs/gait.md, "Named gaits"):
#   python -m flexgait.design --set heel_strike_pitch_deg=12 --set foot_flat=0.10 -o impact_landing.json
# It has the paper's stability pattern on the diagonal (stable at P = 1500, unstable at 700) but a
# 2.79 BW heel-strike peak and 3.1 % double support.
IMPACT_LANDING_GAIT = os.path.join(_GAITS, "impact_landing.json")
# The gait nearest to the normative curves that the model walks, by flexgait.optimize
# (docs/optimize.md): python -m flexgait.optimize python/flexgait/data/normative-sagittal-gait.csv -o normative.json
NORMATIVE_GAIT = os.path.join(_GAITS, "normative.json")
# The shipped gaits by the name a command takes (--gait NAME).
GAIT_FILES = {"designed": DESIGNED_GAIT, "impact-landing": IMPACT_LANDING_GAIT, "normative": NORMATIVE_GAIT}
# Which of them every command uses unless given another: the one rule. The optimised gait since it
# met all twelve realism targets and stays stable at P = 1500 (docs/optimize.md, "The default").
DEFAULT_GAIT_NAME = "normative"
DEFAULT_GAIT = GAIT_FILES[DEFAULT_GAIT_NAME]


# Normative joint-angle curves of measured walking shipped with the package (data/README.md:
# source and licence), read by read_normative_csv; what the reports overlay.
NORMATIVE_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "normative-sagittal-gait.csv")


def default_gait() -> JointReference:
    """flexgait's default walking gait (DEFAULT_GAIT_NAME: the gait optimised from the normative
    curves, docs/optimize.md): the gait every command uses unless given another."""
    return load_gait(DEFAULT_GAIT)


def designed_gait() -> JointReference:
    """The gait of flexgait.design (DESIGNED_GAIT, docs/designed_gait.md): stable at P = 1500 and
    at 700 (D = 10), the default before the optimised one."""
    return load_gait(DESIGNED_GAIT)


def impact_landing_gait() -> JointReference:
    """The impact-landing variant of the designed gait (IMPACT_LANDING_GAIT): heel strike with the
    sole pitched 12 deg, foot flat at phase 0.10; stable at P = 1500, unstable at 700 (D = 10)."""
    return load_gait(IMPACT_LANDING_GAIT)


# Gaits a command accepts by name (--gait NAME) besides a file path: "default" (whichever
# DEFAULT_GAIT_NAME names), the shipped files, and the provisional knee-bend reference.
NAMED_GAITS = ("default",) + tuple(GAIT_FILES) + ("knee-bend",)


def gait_name(name: str | None) -> str | None:
    """The shipped gait a --gait value names (None and "default" -> DEFAULT_GAIT_NAME), or
    None for a file path or the knee-bend reference: the key for per-gait tables such as
    flexgait.intermittent.P_ANALOGUE."""
    if name is not None and not isinstance(name, (str, os.PathLike)):
        raise TypeError(f"gait must be None, one of {NAMED_GAITS} or the path of a gait file, got {type(name).__name__}")
    key = DEFAULT_GAIT_NAME if name is None or str(name) == "default" else str(name)
    return key if key in GAIT_FILES else None


def gait_from_argument(model, name: str | os.PathLike | None) -> JointReference:
    """The gait a command was given: None or "default" for the default walking gait
    (DEFAULT_GAIT_NAME), "designed" for flexgait.design's gait, "impact-landing" for
    impact_landing_gait, "normative" for NORMATIVE_GAIT (optimised from the normative curves,
    docs/optimize.md), "knee-bend" for the provisional knee-bend reference
    (knee_bend_reference), else the path of a gait file."""
    if name is not None and not isinstance(name, (str, os.PathLike)):
        raise TypeError(f"name must be None, one of {NAMED_GAITS} or the path of a gait file, got {type(name).__name__}")
    if gait_name(name) is not None:
        return load_gait(GAIT_FILES[gait_name(name)])
    if str(name) == "knee-bend":
        return knee_bend_reference(model)
    return load_gait(name)


def load_gait(path: str | os.PathLike) -> JointReference:
    """Read a gait file (JSON, docs/gait.md). A missing file raises FileNotFoundError; a
    malformed one (unknown key, missing joint, bad period, non-finite coefficient) ValueError."""
    path = _fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"gait file not found: {path!r}")
    return JointReference.load(path)


def fit_reference(phase: np.ndarray, angles: dict[str, np.ndarray], period: float = PAPER_PERIOD, order: int = 8,
                  name: str = "", source: str = "") -> JointReference:
    """Fit periodic series of ``order`` to joint angles (rad) sampled at ``phase`` (cycle
    fractions in [0, 1), phase 0 = left heel contact). ``angles`` has the three left joints
    (the right limb is then the left one half a period later) or all six."""
    if not isinstance(angles, dict):
        raise TypeError(f"angles must be a dict of joint name -> samples (rad), got {type(angles).__name__}")
    try:
        phase = np.asarray(phase, float)
    except (TypeError, ValueError):
        raise TypeError(f"phase must be an array of numbers, got {type(phase).__name__}") from None
    if isinstance(period, bool) or not isinstance(period, (int, float, np.number)) or not np.isfinite(period) \
            or period <= 0:
        raise ValueError(f"period must be a finite number > 0 (s), got {period!r}")
    t = phase * period
    given = [j for j in JOINTS if j in angles]
    unknown = set(angles) - set(JOINTS)
    if unknown:
        raise ValueError(f"unknown joint(s) {sorted(unknown)}; joints are {JOINTS}")
    for j in JOINTS[:3]:
        if j not in angles:
            raise ValueError(f"missing joint '{j}'")
    if len(given) not in (3, 6):
        raise ValueError("give the three left-limb joints, or all six")
    series = []
    for j in given:
        try:
            y = np.asarray(angles[j], float)
        except (TypeError, ValueError):
            raise TypeError(f"angles['{j}'] must be an array of numbers") from None
        if y.shape != phase.shape:
            raise ValueError(f"angles['{j}'] has shape {y.shape}, phase {phase.shape}: one angle per phase")
        series.append(fit_fourier(t, y, period, order))
    return JointReference(period, series, name, source)


def read_gait_csv(path: str | os.PathLike, period: float | None = None) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Samples of a gait cycle from a CSV: a ``phase`` (0-1), ``percent_cycle`` (0-100) or
    ``time_s`` column, and joint columns named ``<joint>_deg`` or ``<joint>_rad``. With
    ``time_s`` the phase is time_s / ``period`` (s); without a period the last row closes the
    cycle (its time is the period, its sample repeats the first). Pass the same period to
    fit_reference (gait_csv_period gives it)."""
    phase, angles, _ = _read_gait_csv(path, period)
    return phase, angles


def gait_csv_period(path: str | os.PathLike, period: float | None = None) -> float | None:
    """The period a gait CSV implies: ``period`` if given, else for a ``time_s`` file the time of
    its last row (the closing sample), else None (phase files carry no period)."""
    return _read_gait_csv(path, period)[2]


def _read_gait_csv(path, period):
    rows = _read_rows(path)
    cols = list(rows[0].keys())
    if period is not None:
        if isinstance(period, bool) or not isinstance(period, (int, float, np.number)) or not np.isfinite(period) \
                or period <= 0:
            raise ValueError(f"period must be a finite number > 0 (s), got {period!r}")
        period = float(period)
    if "phase" in cols:
        phase = np.array([_number(r, "phase", path, i) for i, r in enumerate(rows)])
    elif "percent_cycle" in cols:
        phase = np.array([_number(r, "percent_cycle", path, i) for i, r in enumerate(rows)]) / 100.0
    elif "time_s" in cols:
        t = np.array([_number(r, "time_s", path, i) for i, r in enumerate(rows)])
        if period is None:
            period = float(t[-1] - t[0])
            if not period > 0:
                raise ValueError(f"{path}: column 'time_s' must increase to the last row (the period) when no period "
                                 "is given")
        phase = (t - t[0]) / period
    else:
        raise ValueError(f"{path}: needs a 'phase', 'percent_cycle' or 'time_s' column")
    angles = {}
    for c in cols:
        for unit, scale in (("_deg", np.pi / 180.0), ("_rad", 1.0)):
            if c is not None and c.endswith(unit):
                joint = c[: -len(unit)]
                if joint not in JOINTS:
                    raise ValueError(f"{path}: column '{c}' is not a joint; joints are {JOINTS}")
                angles[joint] = scale * np.array([_number(r, c, path, i) for i, r in enumerate(rows)])
    phase, angles = _one_cycle(phase, angles, path)
    return phase, angles, period


def read_normative_csv(path: str | os.PathLike) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The normative curves of ``NORMATIVE_DATA`` (or a file in its layout) as left-limb samples
    in flexgait's convention: hip relative to the HAT = hip flexion − anterior pelvic tilt
    (its README), knee flexion and ankle dorsiflexion as they are, in radians."""
    return _normative(path, "mean")


def _normative(path, stat: str):
    """read_normative_csv's curves (``stat="mean"``) or their standard deviations (``"sd"``; the
    hip's is sqrt(sd_hip² + sd_tilt²): the two taken as independent, the file gives no covariance)."""
    rows = _read_rows(path)
    need = ("percent_cycle", f"hip_flexion_{stat}_deg", f"knee_flexion_{stat}_deg", f"ankle_dorsiflexion_{stat}_deg",
            f"pelvic_tilt_anterior_{stat}_deg")
    for c in need:
        if c not in rows[0]:
            raise ValueError(f"{path}: missing column '{c}'")
    get = {c: np.array([_number(r, c, path, i) for i, r in enumerate(rows)]) for c in need}
    d = np.pi / 180.0
    hip, tilt = get[f"hip_flexion_{stat}_deg"], get[f"pelvic_tilt_anterior_{stat}_deg"]
    angles = {
        "ankle_left": d * get[f"ankle_dorsiflexion_{stat}_deg"],
        "knee_left": d * get[f"knee_flexion_{stat}_deg"],
        "hip_left": d * (hip - tilt if stat == "mean" else np.hypot(hip, tilt)),
    }
    return _one_cycle(get["percent_cycle"] / 100.0, angles, path)


def _read_rows(path):
    path = _fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"gait samples not found: {path!r}")
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except UnicodeDecodeError as err:
        raise ValueError(f"{path}: not a UTF-8 text file ({err.reason} at byte {err.start})") from None
    except csv.Error as err:
        raise ValueError(f"{path}: not a valid CSV file: {err}") from None
    if not rows:
        raise ValueError(f"{path}: no samples")
    return rows


def _number(row, column, path, index):
    """The number in ``column`` of data row ``index`` (line index + 2 of the file)."""
    text = row.get(column)
    where = f"{path}: line {index + 2}, column '{column}'"
    if text is None:
        raise ValueError(f"{where}: missing (the row is short)")
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{where}: non-number {text!r}") from None
    if not np.isfinite(v):
        raise ValueError(f"{where}: not finite: {text!r}")
    return v


def _one_cycle(phase, angles, path):
    if np.any(phase < 0) or np.any(phase > 1.0 + 1e-12):
        raise ValueError(f"{path}: phase must lie in [0, 1] (percent_cycle in [0, 100], time_s in [0, period])")
    # A closing sample at 100 % repeats 0 %: keep one of them.
    keep = phase < 1.0 - 1e-12
    return phase[keep], {k: v[keep] for k, v in angles.items()}


def constraint_orbit(model, reference: JointReference, hat_guess=None, options: OrbitOptions | None = None,
                     **option_values) -> PeriodicOrbit:
    """The constraint model's periodic gait qbar(t) of eq. (2.3) by simulation and Newton shooting.

    hat_guess: (theta, x, y, dtheta, dx, dy) at phase 0 (rad, m, rad/s, m/s); default the gait
    file's ``hat_start``, else upright at the height where the reference posture of phase 0
    stands, moving forward at ``start_speed``. ``options`` (OrbitOptions) or its fields as
    keywords; ``transient_cycles`` left at -1 runs none from ``hat_start`` (a point of the
    orbit) and 10 otherwise."""
    opt = _options(OrbitOptions, options, option_values, "constraint_orbit")
    if hat_guess is not None:
        hat_guess = np.asarray(hat_guess, float)
    return _core.constraint_orbit(model, reference, hat_guess, opt)


def reference_cycle(model, reference: JointReference, orbit: PeriodicOrbit | None = None,
                    samples: int = REFERENCE_SAMPLES, options: OrbitOptions | None = None) -> ReferenceCycle:
    """x_r (eq. 2.12) of a reference: its constraint-model orbit (found with ``options`` when not
    given), the HAT motion tabulated over ``samples`` knot intervals per period with its rate,
    acceleration and jerk and read back by septic Hermite interpolation (``fit_residual``: its
    largest error midway between knots, rad and m)."""
    if orbit is not None and not isinstance(orbit, PeriodicOrbit):
        raise TypeError(f"orbit must be a PeriodicOrbit or None, got {type(orbit).__name__}")
    options = options if options is not None else OrbitOptions()
    orbit = orbit or constraint_orbit(model, reference, options=options)
    if not orbit.converged:
        raise RuntimeError(f"no periodic orbit: {orbit.message}")
    return _core.reference_cycle(model, reference, orbit, samples, options)


# The paper's §4 initial condition: x_r(0) with the HAT pitched this much more (theta, state 0).
PAPERS_START_TILT = 0.001  # rad
# A run "returns to x_r" when its last cycle's distance is below RETURN_SHARE of its first's and
# within RETURN_LINEAR_SLACK times the linearised run's (the same start scaled by
# _LINEAR_SCALE, its distances divided by it), with x_r stable at the run's gains: a run that
# only halves its distance while its linearisation has decayed far more is still out in the
# nonlinear regime, not back; one that stays near an unstable x_r is not back either, however
# near it is after a few cycles (docs/gait.md).
RETURN_SHARE = 0.5
RETURN_LINEAR_SLACK = 2.0
_LINEAR_SCALE = 1e-3


def papers_start(cycle: ReferenceCycle, phi0: float = 0.0, tilt: float = PAPERS_START_TILT) -> np.ndarray:
    """Where the paper's runs start (§4): x_r(0; phi0) with theta + tilt (rad; the paper's
    PAPERS_START_TILT unless given), shape (18,)."""
    if not isinstance(cycle, ReferenceCycle):
        raise TypeError(f"cycle must be a ReferenceCycle, got {type(cycle).__name__}")
    if isinstance(tilt, bool) or not isinstance(tilt, (int, float, np.number)) or not np.isfinite(tilt):
        raise ValueError(f"tilt must be a finite number (rad), got {tilt!r}")
    x0 = np.array(cycle.state(0.0, phi0), dtype=float)
    x0[0] += tilt
    return x0


@dataclass
class ReturnRun:
    """A run from the paper's start under U_ff + PD (``return_from_papers_start``).

    ``distances``: per cycle the largest |x - x_r| over the 17 states other than x (the
    translation settles anywhere; rad, m, rad/s, m/s mixed as in the state), one entry per
    cycle completed (fewer after a fall); ``linear``: per cycle the linearised run's distance
    from the same method's run started on x_r (the start's offset scaled down, the distances
    scaled back up) and ``from_on_cycle`` this run's from that run, None if not run (the
    integrator's own departure from x_r, Euler's at 1e-5 s, cancels in both)."""

    result: object  # the SimulationResult
    period: float  # T of the cycle, s
    distances: np.ndarray
    linear: np.ndarray | None = None
    from_on_cycle: np.ndarray | None = None
    # x_r's largest multiplier modulus at these gains (x translation excluded; the fast path),
    # None if not computed: a run cannot return to an unstable x_r, however near it stays
    max_multiplier: float | None = None

    @property
    def fell(self) -> bool:
        return self.result.status == "fall"

    @property
    def returns(self) -> bool:
        """Walked every cycle, the last cycle's distance below RETURN_SHARE of the first's, x_r
        stable at these gains (when ``max_multiplier`` is known) and, when the linearised run was
        made, within RETURN_LINEAR_SLACK times its last."""
        d, lin, on = self.distances, self.linear, self.from_on_cycle
        if not (self.result.status == "success" and len(d) >= 2 and d[-1] < RETURN_SHARE * d[0]):
            return False
        if self.max_multiplier is not None and not self.max_multiplier < 1.0:
            return False
        if lin is None or on is None:
            return True
        return len(lin) == len(on) == len(d) and bool(on[-1] <= RETURN_LINEAR_SLACK * lin[-1])

    def summary(self) -> str:
        r = self.result
        if self.fell:
            return f"falls at t = {r.t_final:.3f} s (cycle {r.fall_cycle})"
        if r.status != "success":
            return f"{r.status}: {r.message}"
        d = self.distances
        verdict = ("one cycle, no verdict" if len(d) < 2 else "returns to x_r" if self.returns else
                   "does not return")
        if self.max_multiplier is not None and not self.max_multiplier < 1.0:
            verdict += f" (x_r unstable here: max |multiplier| {self.max_multiplier:.3f})"
        lin = ("" if self.linear is None or not len(self.linear) else
               f" (from the run started on x_r {self.from_on_cycle[-1]:.2e}, linearised {self.linear[-1]:.2e})")
        return (f"{r.status}, {verdict}: max |x - x_r| (x excluded) {d[0]:.2e} in the first cycle, "
                f"{d[-1]:.2e} in the last{lin}; {r.wall_time:.2f} s wall")


def return_from_papers_start(model, cycle: ReferenceCycle, P, D: float = _core.PAPER_D, cycles: int = 10,
                             method: str = "cvode", samples_per_cycle: int = 100, tilt: float = PAPERS_START_TILT,
                             linear: bool = True, **simulate_options) -> ReturnRun:
    """The paper's experiment on a reference cycle: from ``papers_start`` (theta + ``tilt``
    rad) under U_ff + PD (P, D; N m/rad, N m s/rad) for ``cycles`` cycles with ``method``
    (keywords to simulate), and its distance from x_r per cycle on ``samples_per_cycle``
    samples a cycle; with ``linear``, the same run from a tilt 1000 times smaller too, its
    distances from the same method's run started on x_r scaled back up (the linearisation's
    answer, which ``ReturnRun.returns`` compares)."""
    from . import simulate

    if not isinstance(cycle, ReferenceCycle):
        raise TypeError(f"cycle must be a ReferenceCycle, got {type(cycle).__name__}")
    cycles, samples_per_cycle = _count(cycles, "cycles"), _count(samples_per_cycle, "samples_per_cycle", 2)
    if not isinstance(linear, (bool, np.bool_)):
        raise TypeError(f"linear must be True or False, got {type(linear).__name__} {linear!r}")
    T = cycle.period
    t_eval = np.linspace(0.0, cycles * T, cycles * samples_per_cycle + 1)
    law = TrackingLaw(model, cycle, P, D)

    def run(offset):
        return simulate(model, papers_start(cycle, 0.0, offset), (0.0, cycles * T), law, method, t_eval=t_eval,
                        **simulate_options)

    def per_cycle(r, x_ref):
        d = (np.abs(r.x - x_ref) if len(r.t) else np.zeros((0, 18)))[:, _NOT_X]  # x may settle shifted
        done = (len(r.t) - 1) // samples_per_cycle
        return np.array([d[k * samples_per_cycle:(k + 1) * samples_per_cycle + 1].max() for k in range(done)])

    r = run(tilt)
    lin = from_on = mu = None
    if linear and tilt != 0:
        from .floquet import analyze_monodromy, monodromy_affine

        mu = float(analyze_monodromy(monodromy_affine(_core.variational_grid(model, cycle, 0.0, _core.VARIATIONAL_GRID_STEPS),
                                                      P, D)).max_multiplier)
        # from the same method's run started on x_r, not from x_r itself: the integrator's own
        # departure (Euler's, a tolerance's) would be scaled up with the distances
        on, near = run(0.0), run(tilt * _LINEAR_SCALE)
        if len(on.t) == len(near.t) == len(t_eval):
            lin = per_cycle(near, on.x) / _LINEAR_SCALE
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


def check_reference(model, cycle: ReferenceCycle, orbit: PeriodicOrbit, gains=(1500.0, 700.0), cycles: int = 10,
                    methods=("cvode", "euler")) -> GaitChecks:
    """Runs the machinery's checks on a reference cycle (docs/gait.md)."""
    from . import simulate

    if not isinstance(cycle, ReferenceCycle):
        raise TypeError(f"cycle must be a ReferenceCycle, got {type(cycle).__name__}")
    if not isinstance(orbit, PeriodicOrbit):
        raise TypeError(f"orbit must be a PeriodicOrbit, got {type(orbit).__name__}")
    cycles = _count(cycles, "cycles")
    if isinstance(gains, (str, bytes)) or not np.iterable(gains) or len(gains) == 0 or not all(
            isinstance(P, (int, float, np.number)) and not isinstance(P, bool) for P in gains):
        raise ValueError(f"gains must be a non-empty sequence of P values (N m/rad), got {gains!r}")
    if isinstance(methods, (str, bytes)) or not np.iterable(methods) or not all(
            m in ("euler", "rk4", "cvode") for m in methods):
        raise ValueError(f"methods must be a sequence of 'euler', 'rk4', 'cvode', got {methods!r}")

    T = cycle.period
    t = np.linspace(0.0, T, 2000, endpoint=False)
    uff = cycle.feedforward(model, t)
    max_hat = np.abs(uff[:, :3]).max() / model.body_weight
    x = cycle.state(t)
    law = TrackingLaw(model, cycle, 1500.0, _core.PAPER_D)
    q, qd, qdd = cycle.evaluate(t)
    xdot = np.hstack([qd, qdd])
    f = np.array([_core.rhs(model, law, xi, ti) for xi, ti in zip(x, t)])
    resid = np.linalg.norm(f - xdot, axis=1).max() / np.linalg.norm(xdot, axis=1).max()
    checks = GaitChecks(orbit, cycle, float(max_hat), float(resid))
    x0 = cycle.state(np.array(0.0))
    t_eval = np.linspace(0.0, cycles * T, cycles * 100 + 1)
    for P in gains:
        law = TrackingLaw(model, cycle, P, _core.PAPER_D)
        r = simulate(model, x0, (0.0, cycles * T), law, "cvode", rtol=1e-10, atol=1e-12, t_eval=t_eval)
        n = len(r.t)
        checks.on_cycle_deviation[P] = float(np.abs(r.x - cycle.state(r.t)).max()) if n else float("nan")
        for method in methods:
            checks.perturbed[(P, method)] = return_from_papers_start(model, cycle, P, _core.PAPER_D, cycles,
                                                                     method).summary()
    return checks
