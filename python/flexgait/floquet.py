"""Floquet analysis of the reference limit cycle (paper §3-4): the monodromy matrix of the
variational equation along x_r(t; phi0), its multipliers and vectors, and the total joint
impedance of eq. (3.6)-(3.8)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core, _count, _options
from ._core import PAPER_D, VARIATIONAL_GRID_STEPS, MonodromyOptions, VariationalGrid, impedance_split, monodromy_affine, variational_grid

__all__ = ["floquet", "monodromy", "analyze_monodromy", "impedance_split", "FloquetAnalysis",
           "VariationalGrid", "variational_grid", "monodromy_affine", "StabilityMap", "stability_map", "RootLocus",
           "root_locus", "LEG_SWAP", "leg_swap_matrix", "symmetry_shift", "asymmetry", "classify_unit_crossing", "CycleGrowth",
           "growth_along_cycle", "eigenvector_phase_scan", "coefficient_traces", "transient_growth",
           "TRANSIENT_GROWTH_MAX_CYCLES"]


def monodromy(model, law, x0, t0: float, period: float, method: str = "variational",
              options: MonodromyOptions | None = None, **option_values):
    """Phi = X(t0 + T) of dX/dt = D(t) X, X(t0) = I, from x0 (on the cycle). ``method``:
    "variational" (CVODES forward sensitivities with the exact Jacobian; stops and restarts at
    each switching time of the law) or "finite_difference" (central differences of the
    one-period flow map, 36 runs). ``options`` (MonodromyOptions) or its fields as keywords:
    rtol, atol, fd_step, max_steps. Returns (Phi (18, 18), info dict with n_steps, n_jacobian,
    n_segments, wall_time, x_end)."""
    return _core.monodromy(model, law, x0, t0, period, method, _options(MonodromyOptions, options, option_values, "monodromy"))


class FloquetAnalysis:
    """Floquet multipliers and vectors of a monodromy matrix (paper §3.1, §4.1, eq. 4.1-4.7): the
    C++ ``flexgait::FloquetAnalysis`` with the monodromy it decomposes and, from ``floquet``, the
    gains (N m/rad, N m s/rad), the phase and the integration's counters (``info``)."""

    def __init__(self, monodromy, P=None, D=None, phi0: float | None = None, info: dict | None = None):
        self._core = _core.analyze_monodromy(monodromy)  # checks shape and finiteness
        self.monodromy = np.array(monodromy, dtype=float)
        self.P = None if P is None else _finite(_vector(P, "P", 9), "P")
        self.D = None if D is None else _finite(_vector(D, "D", 9), "D")
        if phi0 is not None and not (isinstance(phi0, (int, float, np.floating, np.integer)) and not isinstance(phi0, bool)
                                     and np.isfinite(phi0)):
            raise ValueError(f"phi0 must be a finite number or None, got {phi0!r}")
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
    hip), or a 9-vector diagonal. ``method``, ``options`` and keywords as for monodromy."""
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
    x0 = cycle.state(0.0, phi0)
    Phi, info = monodromy(model, law, x0, 0.0, cycle.period, method, options, **option_values)
    return FloquetAnalysis(Phi, law.P, law.D, phi0, info)


def _number(v, name: str) -> float:
    """v as a finite float; TypeError/ValueError naming ``name``."""
    if isinstance(v, (str, bytes, bool)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {type(v).__name__}")
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return float(v)


def _complex(v):
    try:
        return complex(v)
    except (TypeError, ValueError):
        raise TypeError(f"multiplier must be a number, got {type(v).__name__}") from None


def _matrix18(m, name: str) -> np.ndarray:
    try:
        a = np.asarray(m, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an (18, 18) array of numbers") from None
    if a.shape != (18, 18):
        raise ValueError(f"{name} must have shape (18, 18), got {a.shape}")
    return _finite(a, name)


def _finite(a: np.ndarray, name: str) -> np.ndarray:
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a}")
    return a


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


def stability_map(model, cycle, Pa, Pk, Ph, D: float = PAPER_D, phi0: float = 0.0, steps: int = VARIATIONAL_GRID_STEPS,
                  threads: int = 0, grid: VariationalGrid | None = None) -> StabilityMap:
    """The maximum multiplier over the grid of gains (N m/rad), in parallel over the cores,
    by the gain-affine fast path (docs/floquet.md). Ctrl-C stops it within about 10 ms and
    raises KeyboardInterrupt whose ``partial`` attribute is the StabilityMap of the cells
    finished so far (NaN where not computed)."""
    Pa, Pk, Ph = (_vector(v, name) for v, name in ((Pa, "Pa"), (Pk, "Pk"), (Ph, "Ph")))
    grid = grid or variational_grid(model, cycle, phi0, steps)
    values, interrupted = _core.max_multiplier_map(grid, Pa, Pk, Ph, D, threads)
    smap = StabilityMap(Pa, Pk, Ph, values, D, phi0)
    if interrupted:
        done = int(np.isfinite(values).sum())
        err = KeyboardInterrupt(f"stability map interrupted: {done} of {values.size} cells computed; the partial map "
                                "(NaN where not computed) is this exception's .partial")
        err.partial = smap
        raise err
    return smap


@dataclass
class RootLocus:
    """Multipliers along a line of gains, tracked by continuity (figure 4)."""

    p: np.ndarray             # the path parameter
    gains: np.ndarray         # (n, 3) (Pa, Pk, Ph) at each p
    multipliers: np.ndarray   # (n, 18) complex; column j follows one multiplier
    unit_column: int
    # dicts: p, gains, kind ("neimark_sacker", "transcritical", "pitchfork", "flip", "collision"),
    # detail ("leaves the unit circle" / "returns inside" for a crossing); a +1 crossing also has
    # "parity" (its mode's multiplier under the left-right symmetry, see root_locus; None for a
    # gait without that symmetry) and "mode" (in words); a real crossing right after a complex
    # pair turned real within the same step has "collided": True
    events: list

    def max_multiplier(self) -> np.ndarray:
        m = np.abs(self.multipliers).copy()
        m[:, self.unit_column] = 0.0
        return m.max(axis=1)

    def stable_band(self) -> tuple[float, float] | None:
        """(low, high) of the first joint's gain (the diagonal's P) over the unbroken run of
        stable samples that holds the path's start (the sample nearest p = 0), or None when the
        start is unstable. A stable island further along is not part of it."""
        ok = self.max_multiplier() < 1.0
        i = int(np.argmin(np.abs(self.p)))
        if not ok[i]:
            return None
        lo = hi = i
        while lo > 0 and ok[lo - 1]:
            lo -= 1
        while hi < len(ok) - 1 and ok[hi + 1]:
            hi += 1
        P = self.gains[[lo, hi], 0]
        return float(P.min()), float(P.max())


def _track(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Order ``new`` to follow ``prev`` (greedy nearest matching)."""
    out = np.empty_like(new)
    free = list(range(len(new)))
    for j in np.argsort(-np.abs(prev)):
        k = min(free, key=lambda i: abs(new[i] - prev[j]))
        out[j] = new[k]
        free.remove(k)
    return out


# The left-right swap of the state: (theta, x, y) and their rates stay, the three joints of the
# left limb (q[3:6]) trade places with the right's (q[6:9]), and likewise their rates.
LEG_SWAP = np.array([0, 1, 2, 6, 7, 8, 3, 4, 5, 9, 10, 11, 15, 16, 17, 12, 13, 14])
_X = 1  # the state index of the HAT's horizontal position: the flow is translation-invariant in it
_NOT_X = np.arange(18) != _X  # every state but x: what the multipliers, growth and distances compare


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
    _number(phi0, "phi0")
    samples = _count(samples, "samples", 1, 100000)
    if not (_number(tol, "tol") > 0):
        raise ValueError(f"tol must be > 0, got {tol!r}")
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
    _number(phi0, "phi0")
    samples = _count(samples, "samples", 1, 100000)
    T = cycle.period
    tau = 0.5 * T if tau is None else _number(tau, "tau")
    t = np.arange(samples) * T / samples
    err = np.max([np.abs(cycle.state(ti + tau, phi0) - cycle.state(ti, phi0)[LEG_SWAP]) for ti in t], axis=0)
    err[_X] = 0.0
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
    Phi = _matrix18(monodromy, "monodromy")[np.ix_(_NOT_X, _NOT_X)]
    G = _matrix18(symmetry_map, "symmetry_map")[np.ix_(_NOT_X, _NOT_X)]
    if isinstance(multiplier, (str, bytes, bool)) or not np.isfinite(complex(_complex(multiplier))):
        raise ValueError(f"multiplier must be a finite number, got {multiplier!r}")
    w, V = np.linalg.eig(Phi)
    v = V[:, np.argmin(np.abs(w - multiplier))]
    Gv = G @ v
    mu = complex(np.vdot(v, Gv) / np.vdot(v, v))
    residual = float(np.linalg.norm(Gv - mu * v) / np.linalg.norm(v))
    return ("pitchfork" if mu.real < 0 else "transcritical"), mu, residual


def root_locus(model, cycle, start=(1500.0, 1500.0, 1500.0), direction=(1.0, 1.0, 1.0), p=None, D: float = PAPER_D,
               phi0: float = 0.0, steps: int = VARIATIONAL_GRID_STEPS, grid: VariationalGrid | None = None) -> RootLocus:
    """Multipliers along gains = start - p * direction (the paper's P = 1500 - p(1, 1, 1)),
    tracked by continuity, with where stability is lost or regained and where a complex pair
    collides into two real multipliers.

    Crossing kinds: a complex pair through the unit circle, "neimark_sacker" (one event per pair);
    a real multiplier
    through -1, "flip"; through +1, "transcritical" or "pitchfork". x_r is the same cycle at
    every gain set (eq. 2.8), so it cannot vanish at a +1 crossing (no fold): with no left-right
    symmetry the crossing is transcritical; for a symmetric cycle (symmetry_shift) its mode is
    classified by classify_unit_crossing at the first gain set past the crossing — symmetric
    (transcritical) or antisymmetric (pitchfork: symmetry-breaking). For a walking gait (shift
    T/2) that takes the half-period map by the variational route (CVODES, ~2 s per crossing)."""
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
    tau, tau_known = None, False  # the cycle's symmetry, looked up at the first +1 crossing
    for i in range(1, len(p)):
        for j in others:
            a, b = M[i - 1, j], M[i, j]
            if (abs(a) - 1) * (abs(b) - 1) < 0:
                s = (1 - abs(a)) / (abs(b) - abs(a))
                pc = p[i - 1] + s * (p[i] - p[i - 1])
                gc = start - pc * direction
                detail = "leaves the unit circle" if abs(b) > 1 else "returns inside"
                partner = None
                if _is_complex(a):  # where a's conjugate went
                    k = min(others, key=lambda jj: abs(M[i - 1, jj] - np.conj(a)) if jj != j else np.inf)
                    partner = M[i, k]
                kind = _crossing_kind(a, b, partner)
                if kind is None:
                    continue
                event = {"p": pc, "gains": gc, "kind": kind, "detail": detail}
                if kind != "neimark_sacker" and partner is not None:
                    event["collided"] = True  # a complex pair that turned real within the step
                if kind == "unit":
                    if not tau_known:
                        tau, tau_known = symmetry_shift(cycle, phi0), True
                    # at the sample past the crossing, where b is a multiplier (at the
                    # interpolated gains the tracked one may have jumped between branches)
                    event.update(_unit_crossing(model, cycle, grid, tuple(gains[i]), b, D, phi0, tau))
                events.append(event)
            if abs(a.imag) > 1e-9 and abs(b.imag) <= 1e-9 and a.imag > 0 and abs(b) > 0.05:
                events.append({"p": p[i], "gains": gains[i], "kind": "collision",
                               "detail": f"complex pair turns real near {b.real:+.3f}"})
    events.sort(key=lambda e: e["p"])
    return RootLocus(p, gains, M, unit, events)


def _is_complex(mu: complex) -> bool:
    """A multiplier off the real axis, for classifying a crossing (a real matrix's real
    multipliers carry rounding-level imaginary parts)."""
    return abs(mu.imag) > 1e-6


def _crossing_kind(a: complex, b: complex, partner: complex | None = None) -> str | None:
    """The kind of a tracked multiplier's crossing of the unit circle from ``a`` to ``b`` (the
    samples either side; ``partner``: where a complex ``a``'s conjugate went): "neimark_sacker"
    for a complex pair (counted once: its upper member's; None for the lower), "flip" through -1,
    "unit" through +1 (classified further). A pair that turns real within the step and of which
    only this member crossed collided first and crossed on the real axis — on the normative
    gait's diagonal a pair near -0.947 turns real at P ~ 1011.9 and one of the two passes -1 at
    ~ 1010.1, which a step of 5 N m/rad spans: a flip, not the pair's crossing."""
    if _is_complex(b):
        return "neimark_sacker" if b.imag > 0 else None
    if _is_complex(a) and not (partner is not None and (abs(partner) - 1) * (abs(b) - 1) < 0):
        return "neimark_sacker" if a.imag > 0 else None  # both crossed: the pair, colliding after
    return "flip" if b.real < 0 else "unit"


def _unit_crossing(model, cycle, grid, gains, multiplier, D, phi0, tau) -> dict:
    """kind, parity and detail of the real +1 crossing of ``multiplier``, a multiplier at
    ``gains`` (classify_unit_crossing)."""
    if tau is None:
        return {"kind": "transcritical", "parity": None, "mode": "no left-right symmetry"}
    S = leg_swap_matrix()
    if tau == 0.0:
        Phi, G = monodromy_affine(grid, gains, D), S
    else:
        law = _core.TrackingLaw(model, cycle, gains, D, phi0)
        half, _ = monodromy(model, law, cycle.state(0.0, phi0), 0.0, tau)
        G = S @ half
        Phi = G @ G
    kind, mu, residual = classify_unit_crossing(Phi, G, multiplier)
    mode = "antisymmetric" if kind == "pitchfork" else "symmetric"
    shift = "leg swap" if tau == 0.0 else "leg swap + half-period shift"
    at = ", ".join(f"{g:g}" for g in gains)
    return {"kind": kind, "parity": mu,
            "mode": f"{mode} mode ({shift}: mu = {mu.real:+.3f}; lambda = {complex(multiplier).real:.3f} at P = ({at}); "
                    f"residual {residual:.1e})"}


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
    pieces = _count(pieces, "pieces", 1)
    mode = _count(mode, "mode", 0, 16)
    law = _core.TrackingLaw(model, cycle, P, D, phi0)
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


def coefficient_traces(model, cycle, P, D=PAPER_D, perturbation=None, cycles: int = 6, method: str = "cvode"):
    """c-coefficients of the error of a perturbed run on the basis of the dominant multipliers
    (figure 6): simulates from x_r(0) + perturbation (default: theta + 0.001 rad, the paper's
    §4), returns (t, c (len(t), 18), stroboscopic indices every T, the Floquet object)."""
    from . import simulate
    from .gait import PAPERS_START_TILT

    cycles = _count(cycles, "cycles", 1)
    dx = np.zeros(18)
    dx[0] = PAPERS_START_TILT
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
    _finite(a, "monodromy")
    cycles = _count(cycles, "cycles", 1, TRANSIENT_GROWTH_MAX_CYCLES)
    S = a[..., _NOT_X, :][..., _NOT_X]
    out, A = np.empty(S.shape[:-2] + (cycles,)), S
    for n in range(cycles):
        out[..., n] = np.linalg.norm(A, 2, axis=(-2, -1))
        A = S @ A
    return out
