"""The cycle's left-right symmetry: the leg swap S, the time shift of x_r(t + tau) = S x_r(t),
how far a cycle is from it, and the kind of a +1 crossing it decides (transcritical or
symmetry-breaking pitchfork)."""

from __future__ import annotations

import numpy as np

from ..core.checks import complex_number, count, matrix18, number
from ..core.names import LEG_SWAP, NOT_X, X_INDEX

__all__ = ["LEG_SWAP", "leg_swap_matrix", "symmetry_shift", "asymmetry", "classify_unit_crossing"]


def leg_swap_matrix() -> np.ndarray:
    """S, the (18, 18) permutation of LEG_SWAP (S x swaps the legs of x; S = S^T = S^-1)."""
    return np.eye(18)[LEG_SWAP]


def symmetry_shift(cycle, phi0: float = 0.0, samples: int = 64, tol: float = 1e-6):
    """The time shift tau of the cycle's left-right symmetry, x_r(t + tau) = S x_r(t) up to a
    translation in x (x itself is not compared; tol in rad, m, rad/s, m/s): T/2 for a walking
    gait whose right limb is the left one half a period later, 0 for a motion with both limbs
    alike (the knee-bend reference), None for a cycle with neither. T/2 is tried first."""
    if not (hasattr(cycle, "period") and hasattr(cycle, "state")):
        raise TypeError(f"cycle must be a ReferenceCycle (with period and state), got {type(cycle).__name__}")
    number(phi0, "phi0")
    samples = count(samples, "samples", 1, 100000)
    tol = number(tol, "tol", 0.0, strict=True)
    for tau in (0.5 * cycle.period, 0.0):
        if asymmetry(cycle, tau, phi0, samples).max() <= tol:
            return tau
    return None


def asymmetry(cycle, tau=None, phi0: float = 0.0, samples: int = 64) -> np.ndarray:
    """How far the cycle is from its left-right symmetry with shift ``tau`` (default T/2): per
    state (18,), the largest abs(x_r(t + tau) - S x_r(t)) over ``samples`` times of one period
    (rad, m, rad/s, m/s; x's entry 0: x translates). symmetry_shift's test."""
    if not (hasattr(cycle, "period") and hasattr(cycle, "state")):
        raise TypeError(f"cycle must be a ReferenceCycle (with period and state), got {type(cycle).__name__}")
    number(phi0, "phi0")
    samples = count(samples, "samples", 1, 100000)
    T = cycle.period
    tau = 0.5 * T if tau is None else number(tau, "tau")
    t = np.arange(samples) * T / samples
    err = np.max([np.abs(cycle.state(ti + tau, phi0) - cycle.state(ti, phi0)[LEG_SWAP]) for ti in t], axis=0)
    err[X_INDEX] = 0.0
    return err


def classify_unit_crossing(monodromy, symmetry_map, multiplier: complex = 1.0):
    """Kind of a real multiplier crossing +1 of a cycle that persists through it (x_r solves the
    full model at every gain set, eq. 2.8, so a +1 crossing is never a fold).

    ``monodromy`` is Phi_T; ``symmetry_map`` is the linearised symmetry over its time shift tau:
    G = S Phi(t0 + tau, t0) (for tau = T/2, the half-period map composed with the leg swap, so
    that Phi_T = G^2; for tau = 0, G = S, which then commutes with Phi_T). The critical Floquet
    vector v (Phi_T v = lambda v, lambda the multiplier nearest ``multiplier`` apart from the x
    translation) is also an eigenvector of G, G v = mu v, with mu = +1 or -1 at the crossing
    (mu^2 = lambda for tau = T/2): the symmetry maps the perturbation after tau to itself
    (mu = +1, a symmetric mode: the cycles that branch off are themselves symmetric, the
    crossing is transcritical) or to its negative (mu = -1, an antisymmetric mode: the branches
    x_r + e v and x_r - e v are each other's mirror images, a symmetry-breaking pitchfork; for
    tau = T/2 a period doubling of the half-period map).

    Returns (kind, mu, residual), kind "pitchfork" if Re mu < 0 else "transcritical";
    residual = |G v - mu v| / |v| says how well v is an eigenvector of G (~1e-6 and below
    unless lambda is nearly degenerate). x is left out: x translates, and nothing depends on it."""
    Phi = matrix18(monodromy, "monodromy")[np.ix_(NOT_X, NOT_X)]
    G = matrix18(symmetry_map, "symmetry_map")[np.ix_(NOT_X, NOT_X)]
    multiplier = complex_number(multiplier, "multiplier")
    w, V = np.linalg.eig(Phi)
    v = V[:, np.argmin(np.abs(w - multiplier))]
    Gv = G @ v
    mu = complex(np.vdot(v, Gv) / np.vdot(v, v))
    residual = float(np.linalg.norm(Gv - mu * v) / np.linalg.norm(v))
    return ("pitchfork" if mu.real < 0 else "transcritical"), mu, residual
