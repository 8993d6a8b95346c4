"""Where and how much perturbations grow: along the cycle (per piece of a period), on the
dominant Floquet vectors against the section's phase (figure 5), as coefficients of a run's
error (figure 6), and transiently over several cycles (||S^n||_2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, monodromy_affine, variational_grid
from ..core.checks import count, finite, gains, instance, vector
from ..core.names import NOT_X
from ..core.simulate import simulate
from ..protocol.paper import papers_start
from .analysis import analyze_monodromy, floquet, monodromy

__all__ = ["CycleGrowth", "growth_along_cycle", "eigenvector_phase_scan", "coefficient_traces", "transient_growth",
           "TRANSIENT_GROWTH_MAX_CYCLES"]


@dataclass
class CycleGrowth:
    """Where along the cycle a Floquet mode grows: ``phase`` (start of each piece), ``growth``
    (factor by which the piece's transition matrix stretches the mode carried from the start
    of the cycle; their product is |lambda|), ``stretch`` (the piece's largest singular value),
    and the multiplier followed."""

    phase: np.ndarray
    growth: np.ndarray
    stretch: np.ndarray
    multiplier: complex


def growth_along_cycle(model, cycle, P, D=PAPER_D, pieces: int = 40, mode: int = 0, phi0: float = 0.0) -> CycleGrowth:
    """Splits one period into ``pieces`` and follows the Floquet vector of the ``mode``-th largest
    multiplier (unit one excluded; real part of a complex vector) through each piece's
    transition matrix (variational route): the pieces with the large factors are where the
    cycle loses (or gains) its stability, e.g. a heel strike."""
    pieces = count(pieces, "pieces", 1)
    mode = count(mode, "mode", 0, 16)
    law = _core.TrackingLaw(model, cycle, gains(P, "P"), gains(D, "D"), phi0)
    T = cycle.period
    f = floquet(model, cycle, P, D, phi0)
    order = [i for i in np.argsort(-np.abs(f.multipliers)) if i != f.unit_index]
    lam = f.multipliers[order[mode]]
    w, V = np.linalg.eig(f.monodromy)
    v = V[:, np.argmin(np.abs(w - lam))].real
    v /= np.linalg.norm(v)
    phase, growth, stretch = np.arange(pieces) / pieces, np.empty(pieces), np.empty(pieces)
    for i in range(pieces):
        t0 = T * i / pieces
        Phi, _ = monodromy(model, law, cycle.state(t0, phi0), t0, T / pieces)
        nv = Phi @ v
        growth[i] = np.linalg.norm(nv)
        stretch[i] = np.linalg.svd(Phi, compute_uv=False)[0]
        v = nv / growth[i]
    return CycleGrowth(phase, growth, stretch, complex(lam))


def eigenvector_phase_scan(model, cycle, P, D=PAPER_D, phases=None, n_modes: int = 3, steps: int = VARIATIONAL_GRID_STEPS):
    """Real Jordan basis vectors of the dominant (non-unit) multipliers against phi0 (figure 5):
    returns (phases, vectors (len(phases), n_modes, 18), multipliers at phi0 = 0)."""
    phases = np.linspace(0.0, 1.0, 41, endpoint=False) if phases is None else vector(phases, "phases")
    n_modes = count(n_modes, "n_modes", 1, 17)
    P, D = gains(P, "P"), gains(D, "D")
    out, mult = [], None
    for ph in phases:
        grid = variational_grid(model, cycle, ph, steps)
        a = analyze_monodromy(monodromy_affine(grid, P, D))  # P, D checked above
        cols = [j for j in range(18) if j != a.unit_index][:n_modes]
        basis = np.asarray(a.basis)[:, cols].T
        if out:  # eigenvectors have a free sign: keep it continuous
            for k in range(n_modes):
                if np.dot(basis[k], out[-1][k]) < 0:
                    basis[k] = -basis[k]
        out.append(basis)
        if mult is None:
            mult = np.asarray(a.multipliers)[cols]
    return phases, np.array(out), mult


def coefficient_traces(model, cycle, P, D=PAPER_D, perturbation=None, cycles: int = 6, method: str = "cvode"):
    """c-coefficients of the error of a perturbed run on the basis of the dominant multipliers
    (figure 6): simulates from x_r(0) + perturbation (default: theta + 0.001 rad, the paper's
    §4), returns (t, c (len(t), 18), stroboscopic indices every T, the Floquet object)."""
    cycles = count(cycles, "cycles", 1)
    instance(cycle, _core.ReferenceCycle, "cycle", "a flexgait.gait.ReferenceCycle")
    x0 = papers_start(cycle) if perturbation is None else cycle.state(0.0) + vector(perturbation, "perturbation", 18)
    fl = floquet(model, cycle, P, D)
    law = _core.TrackingLaw(model, cycle, gains(P, "P"), gains(D, "D"), 0.0)
    T = cycle.period
    t_eval = np.linspace(0.0, cycles * T, cycles * 100 + 1)
    r = simulate(model, x0, (0.0, cycles * T), law, method, t_eval=t_eval)
    err = r.x - cycle.state(r.t)
    c = np.array([fl.coefficients(e) for e in err])
    strobe = np.arange(0, len(r.t), 100)
    return r.t, c, strobe, fl


# Most cycles transient_growth (and optimize's growth_bounds) takes: a perturbation's transient
# rise ends within a few cycles where the multipliers are within the unit circle; the cap keeps a
# typo (cycles=10**6) from a long loop of 17 x 17 products.
TRANSIENT_GROWTH_MAX_CYCLES = 1000


def transient_growth(monodromy, cycles: int = 10) -> np.ndarray:
    """The largest amplification of a perturbation after n = 1..cycles cycles, ||S^n||_2, S the
    monodromy without the x translation's row and column (states in SI units as they are):
    shape (cycles,), or (..., cycles) for a stack of monodromies (..., 18, 18). Multipliers
    within the unit circle bound its decay, not its rise: a non-normal S can amplify a
    perturbation many times over several cycles first (docs/optimize.md, "Transient growth and
    the basin"; optimize's growth_bounds bound it)."""
    try:
        a = np.asarray(getattr(monodromy, "monodromy", monodromy), dtype=float)
    except (TypeError, ValueError):
        raise TypeError("monodromy must be an array (..., 18, 18) of numbers or a FloquetAnalysis") from None
    if a.ndim < 2 or a.shape[-2:] != (18, 18):
        raise ValueError(f"monodromy must have shape (..., 18, 18), got {a.shape}")
    finite(a, "monodromy")
    cycles = count(cycles, "cycles", 1, TRANSIENT_GROWTH_MAX_CYCLES)
    S = a[..., NOT_X, :][..., NOT_X]
    out, A = np.empty(S.shape[:-2] + (cycles,)), S
    for n in range(cycles):
        out[..., n] = np.linalg.norm(A, 2, axis=(-2, -1))
        A = S @ A
    return out
