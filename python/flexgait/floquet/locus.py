"""The root locus of figure 4: the multipliers along a line of gains, tracked by continuity,
with every crossing of the unit circle classified (flip, Neimark-Sacker, transcritical or
pitchfork) and every complex pair that turns real. Its events are data (LocusEvent): what they
are travels as fields, and their words are rendered from the fields (LocusEvent.describe)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, VariationalGrid, monodromy_affine, variational_grid
from ..core import checks
from ..core.checks import vector
from ..protocol.paper import DIAGONAL, DIAGONAL_START, STABLE_P
from .analysis import analyze_monodromy, monodromy
from .symmetry import classify_unit_crossing, leg_swap_matrix, symmetry_shift

__all__ = ["LocusEvent", "RootLocus", "root_locus", "EVENT_KINDS", "UNIT_KINDS"]

# What an event can be: a complex pair through the unit circle, a real multiplier through -1 or
# through +1 (UNIT_KINDS: x_r cannot vanish, so no fold), or a complex pair turning real.
EVENT_KINDS = ("neimark_sacker", "flip", "transcritical", "pitchfork", "collision")
UNIT_KINDS = ("transcritical", "pitchfork")

# Below this modulus a pair turning real is not an event: near the origin the multipliers of
# strongly damped modes meet and part again at every step without a bearing on stability.
_COLLISION_MIN_MODULUS = 0.05


@dataclass(frozen=True)
class LocusEvent:
    """One event of a root locus (figure 4): a tracked multiplier crossing the unit circle, or
    a complex pair turning real. It is classified once, here (RootLocus.find_events, then
    root_locus for a +1 crossing's mode); the figure, the claims and the command line read its
    fields, and describe() renders them in the words flexgait prints. Gains in N m/rad."""

    # The path parameter: interpolated to where the multiplier's modulus is 1; a collision's is
    # the first sample where the pair is real. gains: (Pa, Pk, Ph) there.
    p: float
    gains: tuple
    kind: str                         # one of EVENT_KINDS
    direction: str | None             # "out": leaves the unit circle; "in": returns inside; None for a collision
    # A crossing: where it crosses, on the unit circle (a pair's upper member: its conjugate
    # crosses with it; a real crossing at -1 or +1). A collision: the real multiplier the pair's
    # upper member has become.
    multiplier: complex
    samples: tuple                    # (i - 1, i): the indices of RootLocus.p either side
    partner: complex | None = None    # a collision: the pair's other member, real too (else None)
    collided: bool = False            # a real crossing right after a complex pair turned real within the same step
    # A +1 crossing of a cycle with the left-right symmetry (symmetry_shift): its mode's
    # multiplier mu under the symmetry, "symmetric" (transcritical) or "antisymmetric"
    # (pitchfork), and classify_unit_crossing's residual; all None without the symmetry.
    parity: complex | None = None
    mode: str | None = None
    residual: float | None = None
    symmetry_phase: float | None = None  # the symmetry's time shift in periods: 0 the leg swap alone, 0.5 with T/2
    # A +1 crossing: the gains of the first sample past it and the tracked multiplier lambda
    # there, where its mode is classified (at the interpolated gains the tracked multiplier may
    # have jumped between branches).
    past_gains: tuple | None = None
    past_multiplier: complex | None = None

    def detail(self) -> str:
        """What the multiplier does, in words: "leaves the unit circle", "returns inside", or
        for a collision "complex pair turns real near +0.123"."""
        if self.kind == "collision":
            return f"complex pair turns real near {self.multiplier.real:+.3f}"
        return "leaves the unit circle" if self.direction == "out" else "returns inside"

    def mode_text(self) -> str | None:
        """A +1 crossing's mode in words (None for any other event)."""
        if self.kind not in UNIT_KINDS:
            return None
        if self.mode is None:
            return "no left-right symmetry"
        shift = "leg swap" if self.symmetry_phase == 0.0 else "leg swap + half-period shift"
        at = ", ".join(f"{g:g}" for g in self.past_gains)
        return (f"{self.mode} mode ({shift}: mu = {self.parity.real:+.3f}; lambda = {self.past_multiplier.real:.3f} "
                f"at P = ({at}); residual {self.residual:.1e})")

    def describe(self) -> str:
        """The event in words, as `flexgait root-locus` prints it: "kind, detail" and, for a +1
        crossing, "; mode"."""
        mode = self.mode_text()
        return f"{self.kind}, {self.detail()}" + (f"; {mode}" if mode else "")

    # Read-only access by the keys of the dicts root_locus returned before events were records,
    # for callers not yet moved to the fields (bench/optimize_band.py); deprecated.
    def __contains__(self, key) -> bool:
        return key in ("p", "gains", "kind", "detail") or (key in ("mode", "parity") and self.kind in UNIT_KINDS) \
            or (key == "collided" and self.collided)

    def __getitem__(self, key):
        warnings.warn(f"root-locus events are LocusEvent records: read event[{key!r}] as a field "
                      "(event.kind, event.direction, ...) or in words (event.describe())", DeprecationWarning,
                      stacklevel=2)
        if key not in self:
            raise KeyError(key)
        if key == "detail":
            return self.detail()
        if key == "mode":
            return self.mode_text()
        return np.asarray(self.gains) if key == "gains" else getattr(self, key)

    __iter__ = None  # not a sequence, though it has __getitem__


@dataclass
class RootLocus:
    """Multipliers along a line of gains, tracked by continuity (figure 4)."""

    p: np.ndarray             # the path parameter
    gains: np.ndarray         # (n, 3) (Pa, Pk, Ph) at each p
    multipliers: np.ndarray   # (n, 18) complex; column j follows one multiplier
    unit_column: int
    events: list              # LocusEvent, in the order of p

    def max_multiplier(self) -> np.ndarray:
        m = np.abs(self.multipliers).copy()
        m[:, self.unit_column] = 0.0
        return m.max(axis=1)

    def first_loss(self):
        """The first LocusEvent past p = 0 — going down from the start's gains, as the paper's
        figure 4 reads from P = 1500 — that leaves the unit circle; None if none does."""
        return next((e for e in self.events if e.p > 0 and e.direction == "out"), None)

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

    def find_events(self) -> list:
        """The events of the tracked multipliers by root_locus's rule (LocusEvent, in the order
        of p): every crossing of the unit circle and every complex pair that turns real (modulus
        above 0.05). A +1 crossing comes as "transcritical" with no mode, as for a cycle without
        the left-right symmetry; root_locus classifies it further, which takes the model."""
        p = np.asarray(self.p, dtype=float)
        g = np.asarray(self.gains, dtype=float)
        M = np.asarray(self.multipliers)
        others = [j for j in range(M.shape[1]) if j != self.unit_column]
        events = []
        for i in range(1, len(p)):
            for j in others:
                a, b = M[i - 1, j], M[i, j]
                if (abs(a) - 1) * (abs(b) - 1) < 0:
                    partner = M[i, _conjugate_column(M[i - 1], a, others, j)] if _is_complex(a) else None
                    kind = _crossing_kind(a, b, partner)
                    if kind is not None:
                        s = (1 - abs(a)) / (abs(b) - abs(a))
                        events.append(_crossing_event(kind, p, g, i, s, a, b, partner is not None))
                if abs(a.imag) > 1e-9 and abs(b.imag) <= 1e-9 and a.imag > 0 and abs(b) > _COLLISION_MIN_MODULUS:
                    other = M[i, _conjugate_column(M[i - 1], a, others, j)]
                    events.append(LocusEvent(float(p[i]), _gains(g[i]), "collision", None, complex(b), (i - 1, i),
                                             partner=complex(other) if abs(other.imag) <= 1e-9 else None))
        events.sort(key=lambda e: e.p)
        return events


def _gains(g) -> tuple:
    return tuple(float(v) for v in g)


def _conjugate_column(row: np.ndarray, a: complex, others: list, j: int) -> int:
    """The column of ``row`` nearest a's conjugate but j itself: where the other member of a's
    complex pair is tracked."""
    return min(others, key=lambda k: abs(row[k] - np.conj(a)) if k != j else np.inf)


def _crossing_event(kind: str, p, g, i: int, s: float, a: complex, b: complex, collided: bool) -> LocusEvent:
    """The event of a tracked multiplier crossing the unit circle from ``a`` (sample i - 1) to
    ``b`` (sample i), a fraction ``s`` of the step along (where its modulus is 1)."""
    if kind == "neimark_sacker":
        z = a + s * (b - a)
        mu = complex(z / abs(z))
    else:  # a real multiplier crosses at -1 or +1 (a pair that collided first turned real before it crossed)
        mu = complex(-1.0 if kind == "flip" else 1.0)
    unit = kind == "unit"
    return LocusEvent(float(p[i - 1] + s * (p[i] - p[i - 1])), _gains(g[i - 1] + s * (g[i] - g[i - 1])),
                      "transcritical" if unit else kind, "out" if abs(b) > 1 else "in", mu, (i - 1, i),
                      collided=collided and kind != "neimark_sacker",
                      past_gains=_gains(g[i]) if unit else None, past_multiplier=complex(b) if unit else None)


def _track(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Order ``new`` to follow ``prev`` (greedy nearest matching)."""
    out = np.empty_like(new)
    free = list(range(len(new)))
    for j in np.argsort(-np.abs(prev)):
        k = min(free, key=lambda i: abs(new[i] - prev[j]))
        out[j] = new[k]
        free.remove(k)
    return out


def root_locus(model, cycle, start=DIAGONAL_START, direction=DIAGONAL, p=None, D: float = PAPER_D,
               phi0: float = 0.0, steps: int = VARIATIONAL_GRID_STEPS, grid: VariationalGrid | None = None) -> RootLocus:
    """Multipliers along gains = start - p * direction (the paper's P = 1500 - p(1, 1, 1)),
    tracked by continuity, with where stability is lost or regained and where a complex pair
    collides into two real multipliers (RootLocus.events: LocusEvent).

    Crossing kinds: a complex pair through the unit circle, "neimark_sacker" (one event per pair);
    a real multiplier
    through -1, "flip"; through +1, "transcritical" or "pitchfork". x_r is the same cycle at
    every gain set (eq. 2.8), so it cannot vanish at a +1 crossing (no fold): with no left-right
    symmetry the crossing is transcritical; for a symmetric cycle (symmetry_shift) its mode is
    classified by classify_unit_crossing at the first gain set past the crossing — symmetric
    (transcritical) or antisymmetric (pitchfork: symmetry-breaking). For a walking gait (shift
    T/2) that takes the half-period map by the variational route (CVODES, ~2 s per crossing)."""
    p = np.linspace(0.0, STABLE_P, 151) if p is None else vector(p, "p")
    start, direction = vector(start, "start", 3), vector(direction, "direction", 3)
    grid = grid or variational_grid(model, cycle, phi0, steps)
    gains = checks.gain_path(start, direction, p, "root_locus")
    D = checks.gain(D, "D")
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
    locus = RootLocus(p, gains, np.array(rows), unit, [])
    tau, tau_known = None, False  # the cycle's symmetry, looked up at the first +1 crossing
    for e in locus.find_events():
        if e.kind in UNIT_KINDS:
            if not tau_known:
                tau, tau_known = symmetry_shift(cycle, phi0), True
            e = _unit_crossing(model, cycle, grid, e, D, phi0, tau)
        locus.events.append(e)
    return locus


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


def _unit_crossing(model, cycle, grid, event: LocusEvent, D, phi0, tau) -> LocusEvent:
    """The real +1 crossing ``event`` classified (classify_unit_crossing) at the first sample
    past it: its past_multiplier is a multiplier at its past_gains."""
    if tau is None:
        return event  # transcritical, with no mode: no left-right symmetry
    S = leg_swap_matrix()
    if tau == 0.0:
        Phi, G = monodromy_affine(grid, event.past_gains, D), S
    else:
        law = _core.TrackingLaw(model, cycle, event.past_gains, D, phi0)
        half, _ = monodromy(model, law, cycle.state(0.0, phi0), 0.0, tau)
        G = S @ half
        Phi = G @ G
    kind, mu, residual = classify_unit_crossing(Phi, G, event.past_multiplier)
    return replace(event, kind=kind, parity=complex(mu), mode="antisymmetric" if kind == "pitchfork" else "symmetric",
                   residual=float(residual), symmetry_phase=float(tau / cycle.period))
