"""Floquet analysis of the reference limit cycle (paper §3-4): the monodromy matrix of the
variational equation along x_r(t; phi0), its multipliers and vectors, and the total joint
impedance of eq. (3.6)-(3.8)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import FloquetAnalysis, analyze_monodromy, impedance_split

__all__ = ["Floquet", "floquet", "monodromy", "analyze_monodromy", "impedance_split", "FloquetAnalysis"]


def monodromy(model, law, x0, t0: float, period: float, method: str = "variational", rtol: float = 1e-10,
              atol: float = 1e-12, fd_step: float = 1e-6):
    """Phi = X(t0 + T) of dX/dt = D(t) X, X(t0) = I, from x0 (on the cycle). ``method``:
    "variational" (CVODES forward sensitivities with the exact Jacobian) or
    "finite_difference" (central differences of the one-period flow map, 36 runs).
    Returns (Phi (18, 18), info dict with n_steps, n_jacobian, wall_time, x_end)."""
    return _core.monodromy(model, law, x0, t0, period, method, rtol, atol, fd_step)


@dataclass
class Floquet:
    """Monodromy and its Floquet decomposition for one gain set and phase."""

    monodromy: np.ndarray
    analysis: FloquetAnalysis
    P: np.ndarray
    D: np.ndarray
    phi0: float
    info: dict

    @property
    def multipliers(self) -> np.ndarray:
        """All 18 multipliers, by decreasing modulus."""
        return np.asarray(self.analysis.multipliers)

    @property
    def max_multiplier(self) -> float:
        """Largest |lambda| apart from the unit multiplier of the x translation (paper §4)."""
        return self.analysis.max_multiplier

    @property
    def stable(self) -> bool:
        return self.analysis.stable

    @property
    def vectors(self) -> np.ndarray:
        return np.asarray(self.analysis.vectors)

    def coefficients(self, x_err) -> np.ndarray:
        """c of eq. (4.5): x_err on the real Jordan basis (Im v, Re v for complex pairs)."""
        return self.analysis.coefficients(np.asarray(x_err, float))


def floquet(model, cycle, P, D=10.0, phi0: float = 0.0, method: str = "variational", rtol: float = 1e-10,
            atol: float = 1e-12) -> Floquet:
    """Floquet analysis of x_r(t; phi0) of ``cycle`` (a flexgait.gait.ReferenceCycle) under
    U_ff + PD feedback with gains ``P`` (N m/rad) and ``D`` (N m s/rad): a number, (ankle, knee,
    hip), or a 9-vector diagonal."""
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
    x0 = cycle.state(0.0, phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, method, rtol, atol)
    return Floquet(Phi, analyze_monodromy(Phi), np.asarray(law.P), np.asarray(law.D), phi0, info)
