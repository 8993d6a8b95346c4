"""Floquet analysis of the reference limit cycle (paper §3-4): the monodromy matrix of the
variational equation along x_r(t; phi0), its multipliers and vectors, and the total joint
impedance of eq. (3.6)-(3.8)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import FloquetAnalysis, VariationalGrid, analyze_monodromy, impedance_split, monodromy_affine, variational_grid

__all__ = ["Floquet", "floquet", "monodromy", "analyze_monodromy", "impedance_split", "FloquetAnalysis",
           "VariationalGrid", "variational_grid", "monodromy_affine", "StabilityMap", "stability_map", "RootLocus",
           "root_locus", "CycleGrowth", "growth_along_cycle", "eigenvector_phase_scan", "coefficient_traces"]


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
        return self.analysis.coefficients(x_err)


def floquet(model, cycle, P, D=10.0, phi0: float = 0.0, method: str = "variational", rtol: float = 1e-10,
            atol: float = 1e-12) -> Floquet:
    """Floquet analysis of x_r(t; phi0) of ``cycle`` (a flexgait.gait.ReferenceCycle) under
    U_ff + PD feedback with gains ``P`` (N m/rad) and ``D`` (N m s/rad): a number, (ankle, knee,
    hip), or a 9-vector diagonal."""
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
    x0 = cycle.state(0.0, phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, method, rtol, atol)
    return Floquet(Phi, analyze_monodromy(Phi), np.asarray(law.P), np.asarray(law.D), phi0, info)


def _vector(v, name: str, size: int | None = None) -> np.ndarray:
    """v as a 1-D float array (a number: one entry); TypeError/ValueError naming ``name``. Its
    values are checked where they are used."""
    if v is None or isinstance(v, (str, bytes, bool)):
        raise TypeError(f"{name} must be a number or a 1-D sequence of numbers, got {type(v).__name__}")
    try:
        a = np.atleast_1d(np.asarray(v, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number or a 1-D sequence of numbers, got {type(v).__name__}") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    if size is not None and a.shape != (size,):
        raise ValueError(f"{name} must have {size} entries, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a}")
    return a


def _count(v, name: str, low: int, high: int | None = None) -> int:
    """An int in [low, high]; TypeError/ValueError naming ``name``."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"{name} must be an int, got {type(v).__name__}")
    if v < low or (high is not None and v > high):
        bounds = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be {bounds}, got {v}")
    return int(v)


@dataclass
class StabilityMap:
    """Maximum Floquet multiplier (unit one excluded) over a (Pa, Pk, Ph) grid (figure 3)."""

    Pa: np.ndarray
    Pk: np.ndarray
    Ph: np.ndarray
    max_multiplier: np.ndarray  # shape (len(Pa), len(Pk), len(Ph))
    D: float
    phi0: float

    @property
    def stable(self) -> np.ndarray:
        return self.max_multiplier < 1.0

    def most_stable(self) -> tuple[float, float, float, float]:
        """(Pa, Pk, Ph, max multiplier) of the smallest maximum multiplier on the grid."""
        if np.size(self.max_multiplier) == 0:
            raise ValueError("most_stable: the stability map is empty")
        if not np.all(np.isfinite(self.max_multiplier)):
            raise ValueError("most_stable: the stability map has non-finite values")
        i = np.unravel_index(np.argmin(self.max_multiplier), self.max_multiplier.shape)
        return float(self.Pa[i[0]]), float(self.Pk[i[1]]), float(self.Ph[i[2]]), float(self.max_multiplier[i])

    def save(self, path) -> None:
        """NumPy .npz with the coordinates (N m/rad), the values and D, phi0."""
        np.savez(path, Pa=self.Pa, Pk=self.Pk, Ph=self.Ph, max_multiplier=self.max_multiplier, D=self.D, phi0=self.phi0)

    @classmethod
    def load(cls, path) -> "StabilityMap":
        try:
            with np.load(path) as z:
                out = cls(z["Pa"], z["Pk"], z["Ph"], z["max_multiplier"], float(z["D"]), float(z["phi0"]))
        except (OSError, ValueError, EOFError, KeyError, TypeError) as err:
            if isinstance(err, FileNotFoundError):
                raise
            raise ValueError(f"{path!r} is not a stability map file (.npz from StabilityMap.save): {err}") from None
        if out.max_multiplier.shape != (len(out.Pa), len(out.Pk), len(out.Ph)):
            raise ValueError(f"{path!r}: max_multiplier's shape does not match the axes")
        return out


def stability_map(model, cycle, Pa, Pk, Ph, D: float = 10.0, phi0: float = 0.0, steps: int = 2000,
                  threads: int = 0, grid: VariationalGrid | None = None) -> StabilityMap:
    """The maximum multiplier over the grid of gains (N m/rad), in parallel over the cores,
    by the gain-affine fast path (docs/floquet.md)."""
    Pa, Pk, Ph = (_vector(v, name) for v, name in ((Pa, "Pa"), (Pk, "Pk"), (Ph, "Ph")))
    grid = grid or variational_grid(model, cycle, phi0, steps)
    values = _core.max_multiplier_map(grid, Pa, Pk, Ph, D, threads)
    return StabilityMap(Pa, Pk, Ph, values, D, phi0)


@dataclass
class RootLocus:
    """Multipliers along a line of gains, tracked by continuity (figure 4)."""

    p: np.ndarray             # the path parameter
    gains: np.ndarray         # (n, 3) (Pa, Pk, Ph) at each p
    multipliers: np.ndarray   # (n, 18) complex; column j follows one multiplier
    unit_column: int
    events: list              # dicts: p, gains, kind ("neimark_sacker", "fold", "flip", "collision"), detail

    def max_multiplier(self) -> np.ndarray:
        m = np.abs(self.multipliers).copy()
        m[:, self.unit_column] = 0.0
        return m.max(axis=1)


def _track(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Order ``new`` to follow ``prev`` (greedy nearest matching)."""
    out = np.empty_like(new)
    free = list(range(len(new)))
    for j in np.argsort(-np.abs(prev)):
        k = min(free, key=lambda i: abs(new[i] - prev[j]))
        out[j] = new[k]
        free.remove(k)
    return out


def root_locus(model, cycle, start=(1500.0, 1500.0, 1500.0), direction=(1.0, 1.0, 1.0), p=None, D: float = 10.0,
               phi0: float = 0.0, steps: int = 2000, grid: VariationalGrid | None = None) -> RootLocus:
    """Multipliers along gains = start - p * direction (the paper's P = 1500 - p(1, 1, 1)),
    tracked by continuity, with where stability is lost or regained (a complex pair through the
    unit circle: Neimark-Sacker; a real multiplier through +1: fold, through -1: flip) and where
    a complex pair collides into two real multipliers."""
    p = np.linspace(0.0, 1500.0, 151) if p is None else _vector(p, "p")
    start, direction = _vector(start, "start", 3), _vector(direction, "direction", 3)
    grid = grid or variational_grid(model, cycle, phi0, steps)
    gains = start[None, :] - p[:, None] * direction[None, :]
    rows, unit = [], None
    for g in gains:
        a = analyze_monodromy(monodromy_affine(grid, tuple(g), D))
        m = np.asarray(a.multipliers)
        if not rows:
            unit = a.unit_index
            rows.append(m)
            continue
        # The unit multiplier is known by its vector (x translation); track the others.
        row = np.empty_like(m)
        row[unit] = m[a.unit_index]
        rest_prev = np.delete(rows[-1], unit)
        rest_new = np.delete(m, a.unit_index)
        row[np.arange(len(m)) != unit] = _track(rest_prev, rest_new)
        rows.append(row)
    M = np.array(rows)
    events = []
    others = [j for j in range(M.shape[1]) if j != unit]
    for i in range(1, len(p)):
        for j in others:
            a, b = M[i - 1, j], M[i, j]
            if (abs(a) - 1) * (abs(b) - 1) < 0:
                s = (1 - abs(a)) / (abs(b) - abs(a))
                pc = p[i - 1] + s * (p[i] - p[i - 1])
                if abs(b.imag) > 1e-6 or abs(a.imag) > 1e-6:
                    kind = "neimark_sacker"
                else:
                    kind = "fold" if b.real > 0 else "flip"
                events.append({"p": pc, "gains": start - pc * direction, "kind": kind,
                               "detail": "leaves the unit circle" if abs(b) > 1 else "returns inside"})
            if abs(a.imag) > 1e-9 and abs(b.imag) <= 1e-9 and a.imag > 0 and abs(b) > 0.05:
                events.append({"p": p[i], "gains": gains[i], "kind": "collision",
                               "detail": f"complex pair turns real near {b.real:+.3f}"})
    events.sort(key=lambda e: e["p"])
    return RootLocus(p, gains, M, unit, events)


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


def growth_along_cycle(model, cycle, P, D=10.0, pieces: int = 40, mode: int = 0, phi0: float = 0.0) -> CycleGrowth:
    """Splits one period into ``pieces`` and follows the Floquet vector of the ``mode``-th largest
    multiplier (unit one excluded; real part of a complex vector) through each piece's
    transition matrix (variational route): the pieces with the large factors are where the
    cycle loses (or gains) its stability, e.g. a heel strike."""
    pieces = _count(pieces, "pieces", 1)
    mode = _count(mode, "mode", 0, 16)
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
    T = cycle.period
    f = floquet(model, cycle, P, D, phi0)
    order = [i for i in np.argsort(-np.abs(f.multipliers)) if i != f.analysis.unit_index]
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


def eigenvector_phase_scan(model, cycle, P, D=10.0, phases=None, n_modes: int = 3, steps: int = 2000):
    """Real Jordan basis vectors of the dominant (non-unit) multipliers against phi0 (figure 5):
    returns (phases, vectors (len(phases), n_modes, 18), multipliers at phi0 = 0)."""
    phases = np.linspace(0.0, 1.0, 41, endpoint=False) if phases is None else _vector(phases, "phases")
    n_modes = _count(n_modes, "n_modes", 1, 17)
    out, mult = [], None
    for ph in phases:
        grid = variational_grid(model, cycle, ph, steps)
        a = analyze_monodromy(monodromy_affine(grid, P, D))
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


def coefficient_traces(model, cycle, P, D=10.0, perturbation=None, cycles: int = 6, method: str = "cvode"):
    """c-coefficients of the error of a perturbed run on the basis of the dominant multipliers
    (figure 6): simulates from x_r(0) + perturbation (default: theta + 0.001 rad, the paper's
    §4), returns (t, c (len(t), 18), stroboscopic indices every T, the Floquet object)."""
    from . import simulate

    cycles = _count(cycles, "cycles", 1)
    dx = np.zeros(18)
    dx[0] = 0.001
    if perturbation is not None:
        dx = _vector(perturbation, "perturbation", 18)
    fl = floquet(model, cycle, P, D)
    law = _core.TrackingLaw(model, cycle, P, D, 0.0)
    x0 = cycle.state(0.0)
    T = cycle.period
    t_eval = np.linspace(0.0, cycles * T, cycles * 100 + 1)
    r = simulate(model, x0 + dx, (0.0, cycles * T), law, method, t_eval=t_eval)
    err = r.x - cycle.state(r.t)
    c = np.array([fl.coefficients(e) for e in err])
    strobe = np.arange(0, len(r.t), 100)
    return r.t, c, strobe, fl
