"""The root locus of figure 4: the multipliers along a line of gains, tracked by continuity,
with every crossing of the unit circle classified (flip, Neimark-Sacker, transcritical or
pitchfork) and every complex pair that turns real."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import PAPER_D, VARIATIONAL_GRID_STEPS, VariationalGrid, monodromy_affine, variational_grid
from ..core.checks import vector
from ..protocol.paper import DIAGONAL, DIAGONAL_START, STABLE_P
from .analysis import analyze_monodromy, monodromy
from .symmetry import classify_unit_crossing, leg_swap_matrix, symmetry_shift

__all__ = ["RootLocus", "root_locus"]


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


def root_locus(model, cycle, start=DIAGONAL_START, direction=DIAGONAL, p=None, D: float = PAPER_D,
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
    p = np.linspace(0.0, STABLE_P, 151) if p is None else vector(p, "p")
    start, direction = vector(start, "start", 3), vector(direction, "direction", 3)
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
