"""flexgait: the seven-link heel-toe biped of Fu et al. (2014), its dynamics and ground contact.

Conventions (docs/model.md): SI units, angles in radians. x forward, y up. The state is
x = (q, omega) with q = (theta, x, y, ankle_l, knee_l, hip_l, ankle_r, knee_r, hip_r), eq. (2.1):
HAT tilt (forward lean +), HAT centre-of-mass position, then ankle dorsiflexion (+), knee
flexion (+), hip flexion (+) of the left and right limb. Equations of motion
J(q) qdd + B(q, omega) + K(q) + G(q, omega) = U, eq. (2.4)-(2.5).

Every function takes the model first and NumPy arrays; the same names exist in C++
(namespace ``flexgait``).
"""

from __future__ import annotations

import json
import pickle
import os
from typing import Any, Mapping

import numpy as np

from . import _core
from ._core import (PAPER_D, PAPER_PERIOD, Event, FallCriteria, Model, MonodromyOptions, OrbitOptions, Parameters, PDControl,
                    PythonLaw, SimulationOptions, SimulationResult, parameter_info, sundials_version)

__version__ = _core.__version__

COORDINATES = ("theta", "x", "y", "ankle_left", "knee_left", "hip_left", "ankle_right", "knee_right", "hip_right")
STATES = COORDINATES + tuple("d" + c for c in COORDINATES)
CONTACT_POINTS = ("heel_left", "toe_left", "heel_right", "toe_right")

__all__ = [
    "COORDINATES", "STATES", "CONTACT_POINTS", "Model", "Parameters", "PDControl", "parameter_info",
    "sundials_version", "load_parameters", "make_model", "mass_matrix", "coriolis", "gravity",
    "ground_reaction", "contact_forces", "contact_points", "forward_dynamics", "inverse_dynamics",
    "state_derivative", "state_jacobian", "rhs", "rhs_jacobian", "body_points", "center_of_mass",
    "standing_state", "standing_control", "simulate", "FallCriteria", "Event", "SimulationResult", "SimulationOptions", "MonodromyOptions",
    "OrbitOptions", "PythonLaw", "PAPER_PERIOD", "load",
]


def _fspath(path, name: str = "path") -> str:
    """os.fspath of a file path argument, TypeError naming it otherwise."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError(f"{name} must be a file path, got {type(path).__name__}")
    path = os.fspath(path)
    return os.fsdecode(path) if isinstance(path, bytes) else path


def _count(v, name: str, low: int = 1, high: int | None = None) -> int:
    """An integer argument (a count, a number of samples or workers) in [low, high], as int: the
    one check of the package's Python layer. TypeError for a non-integer (bool, float, str),
    ValueError out of range, each naming ``name``."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(v).__name__}")
    if v < low or (high is not None and v > high):
        bounds = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be an integer {bounds}, got {v}")
    return int(v)


def load_parameters(path: str | os.PathLike) -> Parameters:
    """Read body and contact parameters from a JSON or TOML file of ``{name: number}``.

    Keys not given keep their defaults (table 1 of the paper); an unknown key, a non-number or
    an invalid value (e.g. a negative mass) raises ``ValueError`` naming it; a missing file
    raises ``FileNotFoundError``.
    """
    path = _fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"parameter file not found: {path!r}")
    if path.lower().endswith(".toml"):
        import tomllib

        with open(path, "rb") as fh:
            try:
                data = tomllib.load(fh)
            except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
                raise ValueError(f"{path}: not valid TOML: {err}") from None
        return Parameters.from_values(_toml_numbers(data, path), path)
    return Parameters.load_json(path)


def _toml_numbers(data: Mapping[str, Any], origin: str) -> list[tuple[str, float]]:
    out = []
    for key, value in data.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "a table" if isinstance(value, Mapping) else type(value).__name__
            raise ValueError(f"{origin}: parameter '{key}' must be a number, got {kind}")
        try:
            out.append((key, float(value)))
        except OverflowError:
            raise ValueError(f"{origin}: parameter '{key}' is beyond the range of a double") from None
    return out


def _parameters_to_dict(self: Parameters) -> dict[str, float]:
    return {info["name"]: self.get(info["name"]) for info in parameter_info()}


def _parameters_repr(self: Parameters) -> str:
    changed = {k: v for k, v in self.to_dict().items() if v != _DEFAULTS[k]}
    inner = ", ".join(f"{k}={v!r}" for k, v in changed.items())
    return f"Parameters({inner})"


Parameters.from_file = staticmethod(load_parameters)
Parameters.to_dict = _parameters_to_dict
Parameters.__repr__ = _parameters_repr
_DEFAULTS = {info["name"]: info["default"] for info in parameter_info()}


def make_model(parameters: Parameters | str | os.PathLike | None = None, **overrides: float) -> Model:
    """Build a model from parameters (a Parameters, a JSON/TOML path, or None for table 1),
    with keyword overrides, e.g. ``make_model(mass_hat=45.0)``."""
    if parameters is None:
        p = Parameters()
    elif isinstance(parameters, Parameters):
        p = parameters
    else:
        p = load_parameters(_fspath(parameters, "parameters"))
    if overrides:
        p = p.replace(**overrides)
    return Model(p)


def mass_matrix(model: Model, q) -> np.ndarray:
    """Inertia matrix J(q) of eq. (2.4), shape (9, 9), in kg, kg m and kg m^2."""
    return _core.mass_matrix(model, q)


def coriolis(model: Model, q, omega) -> np.ndarray:
    """Centrifugal and Coriolis vector B(q, omega), shape (9,), N for x, y and N m for angles."""
    return _core.coriolis(model, q, omega)


def gravity(model: Model, q) -> np.ndarray:
    """Gravitational generalized force K(q) = dV/dq, shape (9,), N or N m."""
    return _core.gravity(model, q)


def ground_reaction(model: Model, q, omega) -> np.ndarray:
    """Ground reaction as a left-hand-side generalized force G = -sum_c J_c^T F_c, shape (9,)."""
    return _core.ground_reaction(model, q, omega)


def contact_forces(model: Model, q, omega) -> np.ndarray:
    """Contact force (Fx, Fy) in N at each point, shape (4, 2), rows CONTACT_POINTS.

    ``q`` and ``omega`` may be batches of shape (N, 9); the result is then (N, 4, 2).
    """
    return _core.contact_forces(model, q, omega)


def contact_points(model: Model, q, omega) -> tuple[np.ndarray, np.ndarray]:
    """Positions (m) and velocities (m/s) of the four contact points, each shape (4, 2)."""
    return _core.contact_points(model, q, omega)


def forward_dynamics(model: Model, q, omega, U) -> np.ndarray:
    """Accelerations qdd = J^-1 (U - B - K - G), shape (9,). U is the full 9-vector of
    generalized forces (N m on joints; its HAT rows are zero in the physical model)."""
    return _core.forward_dynamics(model, q, omega, U)


def inverse_dynamics(model: Model, q, omega, qdd) -> np.ndarray:
    """Generalized force U = J qdd + B + K + G that produces qdd, shape (9,), eq. (2.6)."""
    return _core.inverse_dynamics(model, q, omega, qdd)


def state_derivative(model: Model, x, U) -> np.ndarray:
    """State derivative f = (omega, qdd) of eq. (2.9) for generalized force U.

    ``x`` (18,) and ``U`` (9,), or batches (N, 18) and (N, 9) evaluated without the GIL.
    """
    return _core.state_derivative(model, x, U)


def state_jacobian(model: Model, x, U, dU_dx=None) -> np.ndarray:
    """Exact Jacobian df/dx (18, 18) by forward-mode automatic differentiation, for a
    generalized force U(x) with value U and Jacobian dU_dx (9, 18); None holds U fixed."""
    return _core.state_jacobian(model, x, U, dU_dx)


def rhs(model: Model, law, x, t: float = 0.0) -> np.ndarray:
    """f(x, t) = state_derivative(x, law.torque(x, t)), shape (18,)."""
    return _core.rhs(model, law, x, t)


def rhs_jacobian(model: Model, law, x, t: float = 0.0) -> np.ndarray:
    """Exact df/dx of f(x, t) including the torque law's own dependence on x, (18, 18)."""
    return _core.rhs_jacobian(model, law, x, t)


def body_points(model: Model, q) -> dict[str, np.ndarray]:
    """Landmarks for stick figures (m): HAT CoM, hip, HAT top, knees, ankles, heels, toes and
    segment CoMs, each (2,) for q of shape (9,), or (N, 2) for a batch (N, 9)."""
    return _core.body_points(model, q)


def center_of_mass(model: Model, q) -> np.ndarray:
    """Whole-body centre of mass (x, y) in m."""
    return _core.center_of_mass(model, q)


def standing_state(model: Model, q=None) -> np.ndarray:
    """Quiet standing, an equilibrium at rest, shape (18,): the joint angles and x of ``q``
    (default: joints at 0), zero velocity, and the HAT tilt and height solved so that the ground
    carries the body weight under the centre of mass (theta starts from q's and moves a few
    mrad). Held by ``standing_control(model, x)``, f(x, t) = 0 up to round-off."""
    return _core.standing_state(model, q)


def standing_control(model: Model, x, P=1500.0, D=PAPER_D) -> PDControl:
    """The PDControl that holds a standing state ``x`` (from standing_state) at rest: the
    posture as target, gains P, D (a number or (ankle, knee, hip)) and the feed-forward
    u_ff = K(q) + G(q, 0) on the joints (gravity and ground compensation)."""
    return _core.standing_control(model, x, P, D)


def simulate(model: Model, x0, t_span, law, method: str | None = None, *, options: SimulationOptions | None = None,
             **option_values) -> SimulationResult:
    """Integrate dx/dt = f(x, t) with the torque law ``law`` from ``x0`` over ``t_span`` (s).

    ``law``: PDControl (a posture), flexgait.gait.TrackingLaw (U_ff + PD about x_r, eq. 2.6-2.7),
    flexgait.gait.ConstraintModelLaw (the constraint model) or PythonLaw (a Python callable).

    ``method``: "euler" (the paper's, fixed ``dt``), "rk4" (fixed ``dt``) or "cvode" (BDF with
    the exact Jacobian). ``options``: a SimulationOptions; keyword arguments set its fields:

    {options_table}
    t_eval : sample times (s), sorted, inside ``t_span``; None: every ``sample_dt``. Samples
        between steps are cubic Hermite interpolants (CVODE: its own interpolant).
    fall : FallCriteria (HAT CoM height, HAT tilt, knee or hip at the ground); a fall ends the
        run with status "fall", its time and gait-cycle index (the law's period T unless
        ``cycle_period`` is given; -1 for a law without one).

    Returns a SimulationResult: ``t`` (N,), ``x`` (N, 18), ``y`` (18, N) as in
    scipy.integrate.solve_ivp, ``events`` (touchdown / liftoff of each point, foot_strike /
    foot_off of each foot, fall), ``t_final``, ``x_final``, ``status`` ("success", "fall",
    "diverged", "solver_failure"), ``message``, ``success``, ``fall_cycle`` and counters
    ``n_steps``, ``n_rhs``, ``n_jacobian``, ``wall_time`` (s). The GIL is released while it
    runs; Ctrl-C stops it within about 10 ms and raises KeyboardInterrupt.
    """
    if method is not None:
        option_values["method"] = method
    opt = _options(SimulationOptions, options, option_values, "simulate")
    return _core.simulate(model, x0, t_span, law, opt)


def load(path: str | os.PathLike):
    """A flexgait result file (NetCDF written by a ``flexgait`` command or flexgait.results.save)
    as an xarray Dataset, in memory: named coordinates with units, the study configuration and
    provenance in ``.attrs`` (flexgait.results). FileNotFoundError if missing, ValueError if
    it is not a flexgait result file."""
    from . import results

    return results.load(_fspath(path, "path"))


def _options(cls, options, values: dict, caller: str):
    """A copy of ``options`` (an instance of the option class ``cls``, or None for its defaults)
    with ``values`` set; an unknown name is a TypeError naming ``caller`` and the known ones. The
    option classes' own setters check types and ranges."""
    if options is not None and not isinstance(options, cls):
        raise TypeError(f"{caller}: options must be a {cls.__name__} or None, got {type(options).__name__}")
    opt = cls() if options is None else pickle.loads(pickle.dumps(options))
    names = {n for n, v in vars(cls).items() if isinstance(v, property)}  # every field is a property
    for key, value in values.items():
        if key not in names:
            raise TypeError(f"{caller}: unknown option '{key}'; options are {', '.join(sorted(names))}")
        setattr(opt, key, value)
    return opt


def _options_table(info) -> str:
    lines = []
    for i in info:
        default = bool(i["default"]) if i["type"] == "bool" else (int(i["default"]) if i["type"] in ("int", "long") else i["default"])
        lines.append(f"{i['name']} : {i['description']} [{i['unit']}], default {default!r}")
    return "\n    ".join(lines)


simulate.__doc__ = simulate.__doc__.replace("{options_table}", _options_table(SimulationOptions.info()))


SimulationResult.y = property(lambda self: self.x.T, doc="sampled states, shape (18, N), as solve_ivp's y")
SimulationResult.__repr__ = lambda self: (
    f"SimulationResult(status='{self.status}', t_final={self.t_final:.6g}, samples={len(self.t)}, "
    f"events={len(self.events)}, n_steps={self.n_steps}, n_rhs={self.n_rhs}, wall_time={self.wall_time:.3g} s, "
    f"message='{self.message}')")


def _event_times(self: SimulationResult, kind: str, point: str | None = None, foot: str | None = None) -> np.ndarray:
    """Times (s) of the events of one kind, optionally of one contact point or foot."""
    return np.array([e.t for e in self.events if e.kind == kind and (point is None or e.point == point)
                     and (foot is None or e.foot == foot)])


SimulationResult.event_times = _event_times


from . import floquet, gait  # noqa: E402  (flexgait.gait: the desired gait; flexgait.floquet: stability)
