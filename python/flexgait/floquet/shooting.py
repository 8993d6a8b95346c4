"""Shooting for periodic orbits of the full model under U_ff + PD (docs/floquet.md,
"Continuation"): the kT stroboscopic map from the section t0 = phi0 T with the forward
position x dropped (the model is translation-invariant in x: its multiplier is exactly 1),
leaving the 17 unknowns z = x[NOT_X]; its monodromy as Newton's Jacobian; the points of a
branch in the scaled coordinates y = (z, p / P_SCALE) of pseudo-arclength continuation
(flexgait.floquet.continuation). Single shooting over kT is the k-fold map.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import PAPER_D, ReferenceCycle, TrackingLaw
from ..core import checks
from ..core.names import NOT_X
from ..core.simulate import simulate
from .analysis import monodromy

__all__ = ["StroboscopicMap", "OrbitPoint", "ShootingFailed", "orbit_point", "branch_tangent", "correct",
           "solve_constrained", "periodic_orbit", "multipliers_by_modulus", "scaled", "FLOW_TOLERANCES",
           "COARSE_FLOW_TOLERANCES", "COARSE_NEWTON", "MONODROMY_TOLERANCES", "NEWTON_TOLERANCE", "NEWTON_ITERATIONS",
           "P_SCALE"]

# CVODE's tolerances (rtol, atol) for the stroboscopic map: its error sets the Newton floor, and
# the orbit's error sets the multipliers' (at 1e-9 a point ~4e-8 off x_r moves a multiplier by
# 1.5e-6; at 1e-10, 2e-7). The corrector's first iterations run at COARSE_FLOW_TOLERANCES (a
# third of the cost: 0.04 s a period against 0.13 s) until the mismatch is below COARSE_NEWTON.
FLOW_TOLERANCES = (1e-10, 1e-12)
COARSE_FLOW_TOLERANCES = (1e-9, 1e-11)
COARSE_NEWTON = 1e-7
# ... and for its Jacobian: multipliers to ~4e-8 (against rtol 1e-12) at a fifth of the cost of
# 1e-10 (0.3 s a period against 1.4 s).
MONODROMY_TOLERANCES = (1e-7, 1e-9)
# The path parameter's scale in the arclength (N m/rad): one unit of z (rad, m, rad/s, m/s) weighs
# as much as P_SCALE of p, so a step of `step` N m/rad moves p by about that on a flat branch.
P_SCALE = 1000.0
# Newton: |G| (the stroboscopic map's mismatch, x excluded) below this is converged; the map's own
# error at FLOW_TOLERANCES is ~1e-9.
NEWTON_TOLERANCE = 1e-8
NEWTON_ITERATIONS = 8
# forward difference in p for dG/dp (N m/rad): G is near-linear in p over it (error ~1e-9 / _DP)
_DP = 0.05

class StroboscopicMap:
    """The kT stroboscopic map of one (model, cycle, path, D, phi0) and its Jacobians."""

    def __init__(self, model, cycle, start, direction, D, phi0):
        self.model, self.cycle = model, cycle
        self.start, self.direction = np.asarray(start, float), np.asarray(direction, float)
        self.D, self.T = D, cycle.period
        self.t0 = phi0 * self.T
        self.x_pos = float(cycle.state(np.array(self.t0))[1])
        self.n_flows = self.n_monodromies = 0
        self._flows: dict = {}  # the last few flows: a corrected point's is asked for again

    def gains(self, p: float) -> np.ndarray:
        return self.start - p * self.direction

    def law(self, p: float):
        g = self.gains(p)
        if not np.all((g >= 0.0) & (g <= checks.MAX_GAIN)):  # a Newton iterate, not the caller's path
            raise ShootingFailed(f"Newton left the gains' range [0, {checks.MAX_GAIN:g}] (p = {p:.6g})")
        return TrackingLaw(self.model, self.cycle, tuple(g), self.D)

    def full(self, z: np.ndarray) -> np.ndarray:
        x = np.empty(18)
        x[NOT_X], x[1] = z, self.x_pos
        return x

    def flow(self, z, p, k, coarse: bool = False) -> np.ndarray | None:
        """x(t0 + jT), j = 1..k, from full(z) at t0 (k, 18); None if the run falls or fails."""
        key = (k, float(p), np.asarray(z, float).tobytes(), coarse)
        if key in self._flows:
            return self._flows[key]
        self.n_flows += 1
        t = self.t0 + self.T * np.arange(1, k + 1)
        rtol, atol = COARSE_FLOW_TOLERANCES if coarse else FLOW_TOLERANCES
        r = simulate(self.model, self.full(z), (self.t0, t[-1]), self.law(p), "cvode", rtol=rtol, atol=atol, t_eval=t)
        x = r.x if r.status == "success" and len(r.t) == k else None
        if len(self._flows) >= 8:
            self._flows.pop(next(iter(self._flows)))
        self._flows[key] = x
        return x

    def residual(self, z, p, k, coarse: bool = False) -> np.ndarray | None:
        x = self.flow(z, p, k, coarse)
        return None if x is None else x[-1][NOT_X] - z

    def dG_dp(self, z, p, k) -> np.ndarray | None:
        """Forward difference on the coarse flows: it enters only Newton's Jacobian and the
        tangent, not where the corrector converges (its error ~1e-9 / _DP)."""
        a, b = self.residual(z, p + _DP, k, True), self.residual(z, p, k, True)
        return None if a is None or b is None else (a - b) / _DP

    def jacobian(self, z, p, k) -> np.ndarray:
        """The kT monodromy from full(z), reduced to z (17, 17)."""
        self.n_monodromies += 1
        Phi, _ = monodromy(self.model, self.law(p), self.full(z), self.t0, k * self.T, "variational",
                           rtol=MONODROMY_TOLERANCES[0], atol=MONODROMY_TOLERANCES[1])
        return Phi[np.ix_(NOT_X, NOT_X)]


@dataclass
class OrbitPoint:
    z: np.ndarray
    p: float
    A: np.ndarray        # reduced monodromy
    Gp: np.ndarray       # dG/dp
    tangent: np.ndarray  # (18,) in scaled coordinates (z, p / P_SCALE), unit
    mu: np.ndarray       # multipliers, by modulus


def multipliers_by_modulus(A: np.ndarray) -> np.ndarray:
    mu = np.linalg.eigvals(A)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def _bordered(A, Gp, row: np.ndarray | None) -> np.ndarray:
    """[A - I, P_SCALE dG/dp] (17, 18), the Jacobian of G in scaled coordinates, with ``row``
    below it (18, 18) when given: Newton's matrix on a branch and the tangent's."""
    M = np.hstack([A - np.eye(17), (P_SCALE * Gp)[:, None]])
    return M if row is None else np.vstack([M, row[None, :]])


def branch_tangent(A, Gp, previous: np.ndarray | None) -> np.ndarray:
    """The branch's unit tangent (scaled coordinates): the null vector of [A - I, dG/dp], from
    the system bordered by the previous tangent when there is one (MatCont's way: it stays
    well-posed next to a branch point, where the null space turns two-dimensional)."""
    if previous is None:
        return np.linalg.svd(_bordered(A, Gp, None))[2][-1]
    v = np.linalg.solve(_bordered(A, Gp, previous), np.eye(18)[17])
    return v / np.linalg.norm(v)


def orbit_point(f: StroboscopicMap, z, p, k, previous_tangent) -> OrbitPoint:
    # the monodromy on a second thread while this one runs dG/dp's flow (both release the GIL)
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool:
        jacobian = pool.submit(f.jacobian, z, p, k)
        Gp = f.dG_dp(z, p, k)
        A = jacobian.result()
    if Gp is None:
        raise ShootingFailed(f"the orbit falls when p changes by {_DP:g} N m/rad")
    return OrbitPoint(z, p, A, Gp, branch_tangent(A, Gp, previous_tangent), multipliers_by_modulus(A))


class ShootingFailed(Exception):
    """A corrector step or a point that cannot be computed (the run falls, Newton diverges)."""


def correct(f: StroboscopicMap, base: OrbitPoint, y_pred: np.ndarray, k: int, normal: np.ndarray) -> tuple[np.ndarray, int]:
    """Newton (chord: base's Jacobian) on G(z, p) = 0 and normal . (y - y_pred) = 0, y in scaled
    coordinates; returns (y, iterations) or raises ShootingFailed."""
    J = _bordered(base.A, base.Gp, normal)
    y = y_pred.copy()
    coarse = True
    for it in range(1, NEWTON_ITERATIONS + 1):
        G = _mismatch(f, y, k, coarse)
        if not np.all(np.isfinite(G)):
            raise ShootingFailed("the map is not finite")
        r = np.concatenate([G, [normal @ (y - y_pred)]])
        if coarse and np.linalg.norm(r) < COARSE_NEWTON:
            coarse = False
            r = np.concatenate([_mismatch(f, y, k), [normal @ (y - y_pred)]])
        if not coarse and np.linalg.norm(r) < NEWTON_TOLERANCE:
            return y, it
        dy = np.linalg.solve(J, -r)
        y = y + dy
        if np.linalg.norm(dy) > 0.5:
            raise ShootingFailed("Newton diverges")
    raise ShootingFailed(f"Newton did not converge in {NEWTON_ITERATIONS} iterations")


def periodic_orbit(model, cycle: ReferenceCycle, P, D: float = PAPER_D, x0=None, period: int = 1, phi0: float = 0.0):
    """A periodic orbit of period ``period`` T of the full model under U_ff + PD (gains P, D;
    N m/rad, N m s/rad) by Newton shooting on the stroboscopic map from the guess ``x0`` (18,)
    at t0 = phi0 T (default x_r(t0)), the monodromy as Jacobian. Returns (x at t0 (18,), its 17
    non-trivial multipliers by modulus). ValueError, naming the guess, when Newton does not
    converge (the guess is not near a periodic orbit) or the runs from it fall."""
    checks.instance(cycle, ReferenceCycle, "cycle", "a ReferenceCycle")
    P3 = np.asarray(checks.gains(P, "P", (3,)), float) * np.ones(3)
    D = checks.gain(D, "D (N m s/rad)")
    k = checks.count(period, "period (cycles of T)")
    phi0 = checks.phase(phi0, "phi0")
    f = StroboscopicMap(model, cycle, P3, np.zeros(3), D, phi0)
    x = cycle.state(np.array(f.t0)) if x0 is None else checks.states(x0, "x0")
    if x.shape != (18,):
        raise ValueError(f"periodic_orbit: x0 must be one state (18,), got shape {x.shape}")
    z = np.asarray(x, float)[NOT_X].copy()
    for _ in range(3 * NEWTON_ITERATIONS):
        G = f.residual(z, 0.0, k)
        if G is None:
            raise ValueError(f"periodic_orbit: the run from x0 falls within {k} T: x0 is not near a periodic orbit "
                             f"that walks at P = {P3.tolist()}")
        if np.linalg.norm(G) < NEWTON_TOLERANCE:
            A = f.jacobian(z, 0.0, k)
            return f.full(z), multipliers_by_modulus(A)
        A = f.jacobian(z, 0.0, k)
        dz = np.linalg.solve(A - np.eye(17), -G)
        z = z + dz
        if not np.all(np.isfinite(z)) or np.linalg.norm(dz) > 1.0:
            break
    raise ValueError(f"periodic_orbit: Newton from x0 did not converge to a period-{k}T orbit at P = {P3.tolist()} "
                     f"(last mismatch {np.linalg.norm(G):.3g}): x0 is not near a periodic orbit")


def _mismatch(f: StroboscopicMap, y: np.ndarray, k: int, coarse: bool = False) -> np.ndarray:
    """G at the scaled point y; ShootingFailed if its run falls."""
    G = f.residual(y[:17], y[17] * P_SCALE, k, coarse)
    if G is None:
        raise ShootingFailed("the shooting run falls")
    return G


def scaled(pt: OrbitPoint) -> np.ndarray:
    return np.concatenate([pt.z, [pt.p / P_SCALE]])


def solve_constrained(f: StroboscopicMap, y_pred: np.ndarray, normal: np.ndarray, k: int, reach: float = np.inf) -> OrbitPoint:
    """Full Newton (the Jacobian at every iterate) on G = 0, normal . (y - y_pred) = 0: near a
    bifurcation the chord's Jacobian is singular. An iterate farther than ``reach`` (scaled)
    from y_pred fails: a branch switch must land on the branch it starts, not on another."""
    y = y_pred.copy()
    for _ in range(NEWTON_ITERATIONS):
        if np.linalg.norm(y - y_pred) > reach:
            raise ShootingFailed(f"Newton left the crossing's neighbourhood (reached p = {y[17] * P_SCALE:.6g})")
        z, p = y[:17], y[17] * P_SCALE
        G = _mismatch(f, y, k)
        pt = orbit_point(f, z, p, k, normal)
        if np.linalg.norm(G) < NEWTON_TOLERANCE:
            return pt
        y = y + np.linalg.solve(_bordered(pt.A, pt.Gp, normal), -np.concatenate([G, [normal @ (y - y_pred)]]))
        if not np.all(np.isfinite(y)):
            break
    raise ShootingFailed(f"Newton did not converge in {NEWTON_ITERATIONS} iterations")
