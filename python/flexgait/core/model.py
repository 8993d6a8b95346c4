"""The seven-link heel-toe biped of Fu et al. (2014): parameters, the model and its dynamics.

Conventions (docs/model.md): SI units, angles in radians. x forward, y up. The state is
x = (q, omega) with q = COORDINATES = (theta, x, y, ankle_l, knee_l, hip_l, ankle_r, knee_r,
hip_r), eq. (2.1): HAT tilt (forward lean +), HAT centre-of-mass position, then ankle
dorsiflexion (+), knee flexion (+), hip flexion (+) of the left and right limb. Equations of
motion J(q) qdd + B(q, omega) + K(q) + G(q, omega) = U, eq. (2.4)-(2.5).

Every function takes the model first and NumPy arrays; the same names exist in C++
(namespace ``flexgait``).
"""

from __future__ import annotations

import os
from typing import Any, Mapping

import numpy as np

from .. import _core
from .._core import PAPER_D, Model, Parameters, PDControl, parameter_info
from . import toml
from .checks import file_path, gains, is_number

__all__ = ["load_parameters", "make_model", "mass_matrix", "coriolis", "gravity", "ground_reaction", "contact_forces",
           "contact_points", "forward_dynamics", "inverse_dynamics", "state_derivative", "state_jacobian", "rhs",
           "rhs_jacobian", "body_points", "center_of_mass", "standing_state", "standing_control"]


def load_parameters(path: str | os.PathLike) -> Parameters:
    """Read body and contact parameters from a JSON or TOML file of ``{name: number}``.

    Keys not given keep their defaults (table 1 of the paper); an unknown key, a non-number or
    an invalid value (e.g. a negative mass) raises ``ValueError`` naming it; a missing file
    raises ``FileNotFoundError``.
    """
    path = file_path(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"parameter file not found: {path!r}")
    if path.lower().endswith(".toml"):
        return Parameters.from_values(_toml_numbers(toml.read(path), path), path)
    return Parameters.load_json(path)


def _toml_numbers(data: Mapping[str, Any], origin: str) -> list[tuple[str, float]]:
    out = []
    for key, value in data.items():
        if not is_number(value):  # a value in the file, not an argument: ValueError naming the file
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
        p = load_parameters(file_path(parameters, "parameters"))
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
    u_ff = K(q) + G(q, 0) on the joints (gravity and ground compensation). P and D: gains
    (checks.gains: finite, in [0, checks.MAX_GAIN]), checked before the core's rule that they are
    the same on both legs."""
    return _core.standing_control(model, x, gains(P, "P"), gains(D, "D"))

