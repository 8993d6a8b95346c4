"""The monodromy matrix of the variational equation along x_r(t; phi0) and its Floquet
decomposition (paper §3-4, eq. 4.1-4.7): multipliers, vectors, the real Jordan basis and the
coefficients of an error on it; the total joint impedance of eq. (3.6)-(3.8)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .._core import PAPER_D, MonodromyOptions, impedance_split
from ..core.checks import gains, number, phase, vector
from ..core.options import with_options

__all__ = ["monodromy", "FloquetAnalysis", "analyze_monodromy", "floquet", "impedance_split"]


def monodromy(model, law, x0, t0: float, period: float, method: str = "variational",
              options: MonodromyOptions | None = None, **option_values):
    """Phi = X(t0 + T) of dX/dt = D(t) X, X(t0) = I, from x0 (on the cycle). ``method``:
    "variational" (CVODES forward sensitivities with the exact Jacobian; stops and restarts at
    each switching time of the law) or "finite_difference" (central differences of the
    one-period flow map, 36 runs). ``options`` (MonodromyOptions) or its fields as keywords:
    rtol, atol, fd_step, max_steps. Returns (Phi (18, 18), info dict with n_steps, n_jacobian,
    n_segments, wall_time, x_end)."""
    return _core.monodromy(model, law, x0, t0, period, method, with_options(MonodromyOptions, options, option_values, "monodromy"))


class FloquetAnalysis:
    """Floquet multipliers and vectors of a monodromy matrix (paper §3.1, §4.1, eq. 4.1-4.7): the
    C++ ``flexgait::FloquetAnalysis`` with the monodromy it decomposes and, from ``floquet``, the
    gains (N m/rad, N m s/rad), the phase and the integration's counters (``info``)."""

    def __init__(self, monodromy, P=None, D=None, phi0: float | None = None, info: dict | None = None):
        self._core = _core.analyze_monodromy(monodromy)  # checks shape and finiteness
        self.monodromy = np.array(monodromy, dtype=float)
        self.P = None if P is None else vector(P, "P", 9)
        self.D = None if D is None else vector(D, "D", 9)
        phi0 = number(phi0, "phi0", allow_none=True)
        if info is not None and not isinstance(info, dict):
            raise TypeError(f"info must be a dict or None, got {type(info).__name__}")
        self.phi0 = phi0
        self.info = info or {}


    @property
    def multipliers(self) -> np.ndarray:
        """All 18 multipliers, by decreasing modulus (complex pairs adjacent)."""
        return np.asarray(self._core.multipliers)

    @property
    def vectors(self) -> np.ndarray:
        """Eigenvector of each multiplier (columns, unit 2-norm)."""
        return np.asarray(self._core.vectors)

    @property
    def left_vectors(self) -> np.ndarray:
        """Left eigenvectors (of Phi^T), for the coefficients of eq. (4.5)."""
        return np.asarray(self._core.left_vectors)

    @property
    def unit_index(self) -> int:
        """Index of the unit multiplier of the x translation."""
        return self._core.unit_index

    @property
    def max_multiplier(self) -> float:
        """Largest |lambda| apart from the unit multiplier of the x translation (paper §4)."""
        return self._core.max_multiplier

    @property
    def n_unstable(self) -> int:
        """Multipliers (the unit one aside) with modulus > 1."""
        return self._core.n_unstable

    @property
    def basis(self) -> np.ndarray:
        """Real Jordan basis (eq. 4.3): columns; (Im v, Re v) for a complex pair."""
        return np.asarray(self._core.basis)

    @property
    def block(self) -> np.ndarray:
        """Real Jordan form: basis @ block @ inv(basis) = monodromy."""
        return np.asarray(self._core.block)

    @property
    def stable(self) -> bool:
        return self._core.stable

    def coefficients(self, x_err) -> np.ndarray:
        """c of eq. (4.5): x_err on the real Jordan basis (Im v, Re v for complex pairs)."""
        return self._core.coefficients(x_err)

    def __repr__(self) -> str:
        return (f"FloquetAnalysis(max_multiplier={self.max_multiplier:.6g}, stable={self.stable}, "
                f"n_unstable={self.n_unstable})")


def analyze_monodromy(monodromy) -> FloquetAnalysis:
    """The Floquet decomposition of a monodromy matrix (18, 18)."""
    return FloquetAnalysis(monodromy)


def floquet(model, cycle, P, D=PAPER_D, phi0: float = 0.0, method: str = "variational",
            options: MonodromyOptions | None = None, **option_values) -> FloquetAnalysis:
    """Floquet analysis of x_r(t; phi0) of ``cycle`` (a flexgait.gait.ReferenceCycle) under
    U_ff + PD feedback with gains ``P`` (N m/rad) and ``D`` (N m s/rad): a number, (ankle, knee,
    hip), or a 9-vector diagonal, each in [0, MAX_GAIN] (flexgait.core.checks); ``phi0`` a phase in
    [0, 1). ``method``, ``options`` and keywords as for monodromy."""
    P, D, phi0 = gains(P, "P"), gains(D, "D"), phase(phi0, "phi0")
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
    x0 = cycle.state(0.0, phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, method, options, **option_values)
    return FloquetAnalysis(Phi, law.P, law.D, phi0, info)
