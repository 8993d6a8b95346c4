"""Dynamically consistent gaits by optimisation (docs/optimize.md).

Finds the joint-angle reference qbar(t) (six joints, period T) and the HAT motion such that the
HAT is unactuated along the cycle — the HAT rows of U = J qdd + B + K + G (eq. 2.6) vanish at M
collocation times (eq. 2.8) — with every contact force from the model's own contact law, the
motion periodic up to the forward shift, and the joints as close as possible to target curves.

Formulation (direct collocation on a spectral basis):

- all nine coordinates are Fourier series of period T, x with a linear drift v t (the walking
  speed): periodicity up to the forward shift holds by construction;
- unknowns: the coefficients of the six joints (order ``order``), of the HAT theta, x, y (order
  ``hat_order``) and v; x's constant term is fixed at 0 (the model is invariant under a shift
  of x);
- equality constraints: U_HAT(t_i) / body weight = 0 at M equally spaced times;
- objective: weighted mean squared departure of the joints from the target curves (deg^2),
  plus optional effort, GRF-template (vertical, fore-aft), total-GRF cap, touchdown,
  double-support, no-slip and smoothness terms, speed range and swing clearance, and the full
  model's multipliers and transient growth at given gains (stability inside the optimisation,
  ``multiplier_bounds``, ``growth_bounds``);
- derivatives exact: the inverse dynamics and contact quantities with their Jacobians come
  from the C++ core by forward-mode AD (``_core.inverse_dynamics_jacobian``,
  ``_core.contact_jacobian``), chained through the linear Fourier map (the multipliers' by
  the adjoint of the fast path, or its finite differences); a constrained Gauss-Newton method solves (default), or
  IPOPT (bundled with CasADi) with a limited-memory Hessian.

The result is an ordinary gait file (``OptimizedGait.reference``, a JointReference with
``hat_start`` on its constraint-model orbit), so constraint_orbit, reference_cycle, Floquet and
the intermittent controllers work on it unchanged.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._core import JOINTS, PAPER_D, PAPER_PERIOD
from ..core.checks import count as _count
from ..core.names import NOT_X as _NOT_X
from ..floquet.growth import TRANSIENT_GROWTH_MAX_CYCLES, transient_growth
from ..gait import FourierSeries, JointReference, constraint_orbit, designed_gait, reference_cycle
from ..protocol.paper import STABLE_P, UNSTABLE_P

__all__ = ["OptimizedGait", "optimize", "target_from_samples", "departure_table", "gait_phase_name", "departure_lines", "typical_grf", "typical_fore_aft_grf", "normative_gait",
           "walking_report", "report_and_save", "NORMATIVE_RECIPE", "NORMATIVE_STAGES", "STABLE_P", "UNSTABLE_P", "GROWTH_CYCLES", "STABLE_AT_1500", "STABILITY_STEPS", "STABILITY_GRADIENTS",
           "CASADI_MISSING"]

_DEG = np.pi / 180.0
# Samples per period at which the tracking term compares the joints with the target curves.
_TRACKING_SAMPLES = 200
# Force (share of body weight) above which a contact point counts as loaded in the smooth
# double-support indicator s(F) = F^2 / (F^2 + F0^2): the measure's own threshold is 1e-3 BW,
# but a smooth surrogate needs a width; 0.02 BW switches within a few ms of touchdown.
_LOADED_FORCE = 0.02
# Speed scale of the no-slip penalty (m/s): the friction law's smoothing speed is 0.02 m/s.
_SLIP_SPEED = 0.01
# Intervals of the stability term's grid over one period: its largest multiplier is within ~1e-3 of
# the 2000-interval grid's on the normative gait (bench/bench_optimize.py --stability), at half the cost.
STABILITY_STEPS = 1000
# How the stability terms' gradient is formed (optimize's stability_gradient; the first is the default).
STABILITY_GRADIENTS = ("adjoint", "differences")
# The paper's stable gains (P on every joint, N m/rad; with PAPER_D) and the stability
# criterion there: every non-unit multiplier within 0.9.
STABLE_AT_1500 = ((STABLE_P, PAPER_D, None, 0.9),)
# Cycles over which fit_gait --growth bounds the amplification of a perturbation (growth_bounds)
# and walking_report measures it: the realism recipe's linear response from the paper's start
# peaked at the sixth
# (docs/optimize.md, "Transient growth and the basin").
GROWTH_CYCLES = 10
# Template force (BW) above which the touchdown term wants the foot on the ground.
_LOADED_TEMPLATE = 0.05
# Share of the fore-aft template's braking (propulsion) extreme beyond which the peak floor
# (fore_aft_peak_min) holds: 0.75 of typical_fore_aft_grf's 0.2 BW, 0.09 of a cycle per peak
# (braking 0.074-0.162, propulsion 0.438-0.530).
_PEAK_WINDOW = 0.75
# Speed by which the Gauss-Newton route's speed-range hinge is scaled (m/s).
_SPEED_SCALE = 1e-3
# Width eps of the stability term's smoothed hinge s(c) = (c + sqrt(c^2 + eps^2)) / 2 (modulus):
# at the bound s = eps / 2, 0.01 below it s = 4e-4.
_STABILITY_SMOOTHING = 0.002
# Samples used to fit the warm start's HAT motion (per period).
_WARM_SAMPLES = 512
# A typical vertical GRF of one foot over the cycle (phase, BW), shaped like measured walking:
# loading to 1.15 BW at 12 %, valley 0.75 BW at 30 %, push-off 1.15 BW at 48 %, toe-off at 60 %.
_TYPICAL_GRF = (np.array([0.0, 0.02, 0.06, 0.12, 0.20, 0.30, 0.40, 0.48, 0.54, 0.58, 0.60, 1.0]),
                np.array([0.0, 0.15, 0.75, 1.15, 0.95, 0.75, 0.90, 1.15, 0.70, 0.15, 0.0, 0.0]))
# A typical fore-aft GRF of one foot (phase, BW; + forward): braking to -0.2 BW at 10 %, one
# crossing at mid-stance (30 %), propulsion to +0.2 BW at 50 %, toe-off at 60 %.
_TYPICAL_FORE_AFT = (np.array([0.0, 0.02, 0.10, 0.20, 0.30, 0.40, 0.50, 0.56, 0.60, 1.0]),
                     np.array([0.0, -0.05, -0.20, -0.12, 0.0, 0.12, 0.20, 0.10, 0.0, 0.0]))
CASADI_MISSING = "flexgait.optimize needs CasADi (pip install casadi; it bundles IPOPT)"


def typical_grf(phase) -> np.ndarray:
    """A typical vertical ground reaction of the left foot (body weights) at ``phase`` (cycles):
    two humps of 1.15 BW with a 0.75 BW valley, heel contact at 0 and toe-off at 0.6. A template
    for the ``grf_template`` term, not data."""
    phase = np.mod(np.asarray(phase, float), 1.0)
    return np.interp(phase, *_TYPICAL_GRF)


def typical_fore_aft_grf(phase) -> np.ndarray:
    """A typical fore-aft ground reaction of the left foot (body weights, + forward) at ``phase``
    (cycles): braking to -0.2 BW at 0.10, one crossing at mid-stance (0.30), propulsion to
    +0.2 BW at 0.50, toe-off at 0.6. A template for the ``fore_aft_template`` term, not data."""
    phase = np.mod(np.asarray(phase, float), 1.0)
    return np.interp(phase, *_TYPICAL_FORE_AFT)


@dataclass
class OptimizedGait:
    """What ``optimize`` found: the gait file (``reference``, with ``hat_start`` on its converged
    constraint-model orbit when ``orbit.converged``), the solver's report and the checks."""

    reference: JointReference
    coefficients: np.ndarray  # the NLP's unknowns (see ``layout``)
    layout: dict  # coordinate -> slice of coefficients; "v": index of the speed
    period: float
    order: int
    hat_order: int
    collocation: int  # M
    n_variables: int
    n_constraints: int
    method: str  # "gauss-newton" or "ipopt"
    status: str  # the solver's return status (IPOPT's names)
    success: bool
    iterations: int
    solve_time: float  # s, the solver alone
    objective: float
    max_hat_residual: float  # max |U_HAT| / BW at the collocation times
    max_hat_residual_fine: float  # max |U_HAT| / BW on a grid 8x finer (between collocation times)
    kkt_residual: float  # Gauss-Newton: |grad f + Jg' lambda|_inf / max(1, |grad f|_inf) (least-squares lambda)
    speed: float  # v, m/s
    orbit: object = None  # PeriodicOrbit of the result (None if not computed)
    orbit_time: float = 0.0
    log: list = field(default_factory=list)
    # the stability term (``multiplier_bounds``): per bound the series' largest multiplier modulus at the
    # end, the evaluations (values) and finite-difference gradients it took, and their time (s)
    stability: list = field(default_factory=list)
    # the growth term (``growth_bounds``): per bound the series' largest ||S^n||_2 over its cycles at the end
    growth: list = field(default_factory=list)
    stability_evaluations: int = 0
    stability_gradients: int = 0
    stability_time: float = 0.0
    # normative_gait: the stages' solves before this one, in order (each with its own gait and counts)
    earlier_stages: list = field(default_factory=list, repr=False)

    def lines(self) -> list[str]:
        o = self.orbit
        out = [f"NLP: {self.n_variables} unknowns (joints order {self.order}, HAT order {self.hat_order}), "
               f"{self.n_constraints} constraints (HAT rows at M = {self.collocation} times)",
               f"{self.method}: {self.status} after {self.iterations} iterations, {self.solve_time:.1f} s; "
               f"objective {self.objective:.4g}, KKT residual {self.kkt_residual:.1e}",
               f"eq. (2.8) on the series: max |U_HAT| / BW {self.max_hat_residual:.2e} at the collocation times, "
               f"{self.max_hat_residual_fine:.2e} between them; speed {self.speed:.3f} m/s"]
        if self.stability or self.growth:
            terms = []
            if self.stability:
                terms.append("max |multiplier| " + ", ".join(
                    f"P = {_gain_text(P)}, D = {D:g}: {m:.3f} ({_bound_text(lo, hi)})" for (P, D, lo, hi), m in self.stability))
            if self.growth:
                terms.append("max growth ||S^n||_2 " + ", ".join(
                    f"P = {_gain_text(P)}, D = {D:g}, n <= {n}: {g:.3g} (<= {hi:g})" for (P, D, n, hi), g in self.growth))
            out.append(f"stability terms on the series (fast path): {'; '.join(terms)}; {self.stability_evaluations} "
                       f"evaluations, {self.stability_gradients} gradients, {self.stability_time:.1f} s")
        if o is not None:
            out.append(f"constraint-model orbit: {o.message} ({self.orbit_time:.1f} s)")
        return out


class _Basis:
    """The linear map from the unknowns to q, q', q'' at given times."""

    def __init__(self, period: float, order: int, hat_order: int):
        self.period = period
        self.orders = [hat_order] * 3 + [order] * 6
        self.layout = {}
        k = 0
        for c, K in enumerate(self.orders):
            self.layout[c] = slice(k, k + 2 * K + 1)
            k += 2 * K + 1
        self.layout["v"] = k
        self.n = k + 1

    def columns(self, t: np.ndarray, c: int) -> np.ndarray:
        """Coordinate c's own columns of the basis at times t: value, rate and acceleration,
        shape (3, N, 2K + 1) (constant, cosines, sines; without x's drift)."""
        t = np.asarray(t, float)
        w = 2.0 * np.pi / self.period
        k = np.arange(1, self.orders[c] + 1)
        ph = np.outer(t, k) * w
        cos, sin = np.cos(ph), np.sin(ph)
        kw = k * w
        return np.stack([np.hstack([np.ones((len(t), 1)), cos, sin]),
                         np.hstack([np.zeros((len(t), 1)), -sin * kw, cos * kw]),
                         np.hstack([np.zeros((len(t), 1)), -cos * kw ** 2, -sin * kw ** 2])])

    def matrices(self, t: np.ndarray):
        """A, A', A'' of shape (N, 9, n): q(t_i) = A[i] p (with x's drift v t)."""
        t = np.asarray(t, float)
        A = np.zeros((3, len(t), 9, self.n))
        for c in range(9):
            A[:, :, c, self.layout[c]] = self.columns(t, c)
        A[0, :, 1, self.layout["v"]] = t
        A[1, :, 1, self.layout["v"]] = 1.0
        return A[0], A[1], A[2]

    def fit(self, t: np.ndarray, q: np.ndarray, v: float) -> np.ndarray:
        """Least-squares coefficients of samples q (N, 9) at times t (x without its drift v t)."""
        A, _, _ = self.matrices(t)
        p = np.zeros(self.n)
        p[self.layout["v"]] = v
        for c in range(9):
            s = self.layout[c]
            y = q[:, c] - (v * t if c == 1 else 0.0)
            p[s] = np.linalg.lstsq(A[:, c, s], y, rcond=None)[0]
        return p


class _Dynamics:
    """U (M, 9) and the contact forces, positions and velocities (M, 4, 2) at the collocation
    times as functions of the unknowns, with their exact Jacobians; the last point is cached
    (IPOPT asks for values and Jacobian at the same point)."""

    def __init__(self, model, basis: _Basis, t: np.ndarray, contact: bool):
        self.model = model
        self.A, self.Ad, self.Add = basis.matrices(t)
        self.m = len(t)
        self.contact = contact  # the contact outputs only when a term needs them
        self.rows = (33 if contact else 9) * self.m
        self._p = None

    def evaluate(self, p: np.ndarray):
        if self._p is not None and np.array_equal(p, self._p):
            return self._out
        q, qd, qdd = self.A @ p, self.Ad @ p, self.Add @ p
        U, dU = _core.inverse_dynamics_jacobian(self.model, q, qd, qdd)
        Aq = np.concatenate([self.A, self.Ad], axis=1)  # (M, 18, n)
        JU = np.einsum("irc,icn->irn", dU, np.concatenate([Aq, self.Add], axis=1))
        values, jac = [U.ravel()], [JU.reshape(self.m * 9, -1)]
        if self.contact:
            F, dF, P, dP, V, dV = _core.contact_jacobian(self.model, q, qd)
            values += [F.ravel(), P.ravel(), V.ravel()]
            jac += [np.einsum("iabc,icn->iabn", d, Aq).reshape(self.m * 8, -1) for d in (dF, dP, dV)]
        self._out = (np.concatenate(values), np.vstack(jac))
        self._p = p.copy()
        return self._out


def _gain_text(P) -> str:
    P = np.atleast_1d(P)
    return f"{P[0]:g}" if np.all(P == P[0]) else "(" + ", ".join(f"{v:g}" for v in P) + ")"


def _bound_text(lo, hi) -> str:
    return " and ".join(t for t in ((f">= {lo:g}" if lo is not None else ""), (f"<= {hi:g}" if hi is not None else "")) if t)


def _bound_entries(bounds, keyword: str, fields: str) -> list:
    """The entries of a gain-set bound keyword (``multiplier_bounds``, ``growth_bounds``) as
    (i, P (3,), D, third, fourth), P and D checked; ``fields`` names the tuple, e.g. "P, D, low, high"."""
    try:
        items = list(bounds)
    except TypeError:
        raise TypeError(f"{keyword} must be a sequence of ({fields}), got {bounds!r}") from None
    if not items:
        raise ValueError(f"{keyword} must not be empty (None: no such term)")
    out = []
    for i, b in enumerate(items):
        if np.isscalar(b) or len(b) != 4:
            raise ValueError(f"{keyword}[{i}] must be ({fields}), got {b!r}")
        P, D, third, fourth = b
        P = np.full(3, P, float) if np.isscalar(P) else np.asarray(P, float)
        if P.shape != (3,) or not np.all(np.isfinite(P)) or np.any(P < 0):
            raise ValueError(f"{keyword}[{i}]: P must be a number or (ankle, knee, hip), finite and >= 0 "
                             f"(N m/rad), got {b[0]!r}")
        out.append((i, P, _check_number(D, f"{keyword}[{i}] D", 0.0, strict=False), third, fourth))
    return out


def _check_multiplier_bounds(bounds) -> list:
    """``multiplier_bounds`` as a list of (P (3,), D, low | None, high | None)."""
    out = []
    for i, P, D, lo, hi in _bound_entries(bounds, "multiplier_bounds", "P, D, low, high"):
        lo = None if lo is None else _check_number(lo, f"multiplier_bounds[{i}] low", 0.0)
        hi = None if hi is None else _check_number(hi, f"multiplier_bounds[{i}] high", 0.0)
        if lo is None and hi is None:
            raise ValueError(f"multiplier_bounds[{i}]: give low, high or both, got {(lo, hi)!r}")
        if lo is not None and hi is not None and lo > hi:
            raise ValueError(f"multiplier_bounds[{i}]: low {lo:g} > high {hi:g}")
        out.append((P, D, lo, hi))
    return out


def _check_growth_bounds(bounds) -> list:
    """``growth_bounds`` as a list of (P (3,), D, cycles, high)."""
    out = []
    for i, P, D, n, hi in _bound_entries(bounds, "growth_bounds", "P, D, cycles, high"):
        n = _count(n, f"growth_bounds[{i}] cycles", 1, TRANSIENT_GROWTH_MAX_CYCLES)
        out.append((P, D, n, _check_number(hi, f"growth_bounds[{i}] high", 0.0)))
    return out


class _SpeedRange:
    """Speed bounds as a hinge residual for the Gauss-Newton route: sqrt(w) max(0, low - v, v - high)
    with v in units of _SPEED_SCALE (a range missed by 1 mm/s costs 1)."""

    rows = 1

    def __init__(self, index: int, low: float, high: float):
        self.i, self.lo, self.hi = index, low, high

    def values(self, p: np.ndarray) -> np.ndarray:
        v = p[self.i]
        return np.array([max(0.0, self.lo - v, v - self.hi) / _SPEED_SCALE])

    def jacobian(self, p: np.ndarray, n: int) -> np.ndarray:
        J = np.zeros((1, n))
        v = p[self.i]
        J[0, self.i] = -1.0 / _SPEED_SCALE if v < self.lo else (1.0 / _SPEED_SCALE if v > self.hi else 0.0)
        return J


def _steps(A: np.ndarray, a: float):
    """The trapezoidal steps of dX/dt = A(t) X over the points of A (n, 18, 18), half-step a:
    M_k = L_k^-1 R_k with L_k = I - a A_{k+1}, R_k = I + a A_k; returns (M, L^-1, prefix, suffix)
    with prefix[k] = M_{k-1} ... M_0 and suffix[k] = M_{K-1} ... M_{k+1} (K steps)."""
    eye = np.eye(18)
    Linv = np.linalg.inv(eye - a * A[1:])
    M = Linv @ (eye + a * A[:-1])
    K = len(M)
    pre, suf = np.empty_like(M), np.empty_like(M)
    pre[0] = suf[K - 1] = eye
    for k in range(1, K):
        pre[k] = M[k - 1] @ pre[k - 1]
        suf[K - 1 - k] = suf[K - k] @ M[K - k]
    return M, Linv, pre, suf


def _trace_weights(Q: np.ndarray, M, Linv, pre, suf, a: float) -> np.ndarray:
    """W (K + 1, 18, 18) with tr(Q dPhi) = sum_j tr(W_j dA_j) (Q a matrix, or a pair (b, c) for
    the rank-one outer(b, c)) for Phi = M_{K-1} ... M_0, the
    trapezoidal product of _steps: dM_k = L_k^-1 a (dA_k + dA_{k+1} M_k), so grid point j
    collects Y_j from the step it starts and M_{j-1} Y_{j-1} from the one it ends, Y_k = a
    (prefix_k Q suffix_k) L_k^-1."""
    if isinstance(Q, tuple):  # Q = outer(b, c): Y_k = a outer(prefix_k b, L_k^-T suffix_k^T c)
        bv, cv = Q
        beta = np.concatenate([pre @ bv, (M[-1] @ pre[-1] @ bv)[None]])  # prefix_j b, j = 0..K
        gam = np.einsum("kji,kj->ki", Linv, np.einsum("kji,j->ki", suf, cv))
        eta = np.zeros_like(beta)
        eta[:-1] += gam
        eta[1:] += gam
        return a * np.einsum("ki,kj->kij", beta, eta)
    Y = a * (pre @ Q @ suf) @ Linv
    W = np.zeros((len(M) + 1, 18, 18), dtype=Y.dtype)
    W[:-1] += Y
    W[1:] += M @ Y
    return W


def _fast_path_monodromy_and_weights(D0b, Ji, P, D, period, Qs):
    """The gain-affine fast path's monodromy along the grid (D0's bottom rows D0b (n, 9, 18), J^-1
    (n, 9, 9); Richardson on the steps h and 2h as monodromy_affine) under gains P, D (9,), and
    for each Q of Qs (callable Phi -> list of 18 x 18) the weights G_j (9 x 18) with
    Re tr(Q dPhi) = Re sum_j <G_j, dB_j>, B_j the bottom rows of D at point j."""
    n = len(D0b)
    A = np.zeros((n, 18, 18))
    A[:, :9, 9:] = np.eye(9)
    A[:, 9:, :9] = D0b[:, :, :9] - Ji * P[None, None, :]
    A[:, 9:, 9:] = D0b[:, :, 9:] - Ji * D[None, None, :]
    a = 0.5 * period / (n - 1)
    fine, coarse = _steps(A, a), _steps(A[::2], 2.0 * a)
    phi = (4.0 * fine[0][-1] @ fine[2][-1] - coarse[0][-1] @ coarse[2][-1]) / 3.0
    out = []
    for Q in Qs(phi):
        W = 4.0 * _trace_weights(Q, *fine, a) / 3.0
        W[::2] -= _trace_weights(Q, *coarse, 2.0 * a) / 3.0
        out.append(np.swapaxes(W[:, :, 9:], 1, 2))  # G_j[m, c] = W_j[c, 9 + m]
    return phi, out


def _reduced(Phi: np.ndarray) -> np.ndarray:
    return Phi[np.ix_(_NOT_X, _NOT_X)]


def _embed(M17: np.ndarray) -> np.ndarray:
    Q = np.zeros((18, 18), dtype=M17.dtype)
    Q[np.ix_(_NOT_X, _NOT_X)] = M17
    return Q


def _modulus_weights(Phi: np.ndarray, which) -> list:
    """Q = outer(b, c), as the pair (b, c), with d|mu_i| = Re tr(Q dPhi) for the i-th largest modulus (i in which) of the
    multipliers other than the x translation's (a simple eigenvalue of the reduced monodromy:
    d mu = w^H dR v with w^H v = 1)."""
    mu, V = np.linalg.eig(_reduced(Phi))
    order = np.argsort(-np.abs(mu), kind="stable")
    Vinv = np.linalg.inv(V)
    out = []
    for i in which:
        j = order[i]
        bv, cv = np.zeros(18, complex), np.zeros(18, complex)
        bv[_NOT_X], cv[_NOT_X] = V[:, j] * (np.conj(mu[j]) / abs(mu[j])), Vinv[j]
        out.append((bv, cv))  # Q = outer(bv, cv), rank one
    return out


def _growth_weights(Phi: np.ndarray, n: int) -> np.ndarray:
    """Q with d||S^n||_2 = tr(Q dPhi), S the reduced monodromy (d sigma = u^T d(S^n) v)."""
    S = _reduced(Phi)
    powers = [np.eye(17)]
    for _ in range(n):
        powers.append(S @ powers[-1])
    U, _, Vt = np.linalg.svd(powers[n])
    u, v = U[:, 0], Vt[0]
    M = sum(np.outer(powers[n - 1 - i] @ v, powers[i].T @ u) for i in range(n))
    return _embed(M)


class _Stability:
    """The full model's Floquet quantities along the candidate's own motion as smoothed hinge
    residuals sqrt(w) s(c(p)), s(c) = (c + sqrt(c^2 + eps^2)) / 2, of the constraints c <= 0:
    for a multiplier bound |mu_k| - high for every non-unit multiplier of its gain set and
    low - max |mu| for a lower bound; for a growth bound ||S^n||_2 - high for n = 1..cycles,
    S the monodromy without the x translation's row and column (the largest amplification of a
    perturbation after n cycles, states in SI units). The candidate's x_r is its series (joints
    and HAT) sampled at ``steps`` + 1 times, fed forward its own inverse dynamics
    (``_core.sampled_monodromies``: the gain-affine fast path on that grid), so no orbit search
    is needed per evaluation. The Jacobian, formed only while a constraint is within 10 eps of
    its bound, is by the adjoint (``gradient="adjoint"``, adjoint_jacobian) or by forward
    differences in every free coefficient in parallel over the cores ("differences").
    Smoothed: with max(0, c) the iterates zigzagged across the kink. A penalty, not a
    constraint: as an SQP inequality the step that satisfied its linearisation left the range
    where the moduli are near linear, and the line search failed."""

    def __init__(self, model, basis: _Basis, bounds: list, weight: float, steps: int, free: np.ndarray,
                 step: float = 1e-6, growth: list = (), gradient: str = STABILITY_GRADIENTS[0]):
        self.model, self.bounds, self.growth, self.h, self.sw = model, bounds, list(growth), step, np.sqrt(weight)
        self.gradient = gradient
        self.period = basis.period
        t = np.arange(steps + 1) * (basis.period / steps)
        # per coordinate: its own columns of the basis (value, rate, acceleration) at the samples
        self.cols = {c: (basis.layout[c], basis.columns(t, c)) for c in range(9)}
        self.t, self.iv = t, basis.layout["v"]
        coord = np.empty(basis.n, int)
        for c in range(9):
            coord[basis.layout[c]] = c
        coord[self.iv] = 1
        self.free = np.asarray(free)
        self.coord = coord[self.free]
        dirs = np.empty((len(self.free), len(t), 3))
        for a, j in enumerate(self.free):
            if j == self.iv:
                dirs[a] = np.stack([t, np.ones_like(t), np.zeros_like(t)], axis=1)
            else:
                sl, B = self.cols[coord[j]]
                dirs[a] = B[:, :, j - sl.start].T
        self.directions = dirs
        # one fast path per distinct gain set, shared by its multiplier and growth bounds
        keys = [(tuple(np.asarray(P, float)), float(D)) for P, D, _, _ in self.bounds + self.growth]
        distinct = list(dict.fromkeys(keys))
        self.gains = [(np.asarray(P), np.full(3, D)) for P, D in distinct]
        of = [distinct.index(k) for k in keys]
        self._mi, self._gi = of[:len(self.bounds)], of[len(self.bounds):]
        self.rows = (sum(17 if hi is not None else 0 for _, _, _, hi in bounds) + sum(lo is not None for _, _, lo, _ in bounds)
                     + sum(n for _, _, n, _ in self.growth))
        self.evaluations = self.gradients = 0
        self.time = 0.0
        self._values = (None, None)

    def samples(self, p: np.ndarray) -> np.ndarray:
        s = np.empty((len(self.t), 27))
        for c in range(9):
            sl, B = self.cols[c]
            s[:, [c, 9 + c, 18 + c]] = (B @ p[sl]).T
        s[:, 1] += p[self.iv] * self.t
        s[:, 10] += p[self.iv]
        return s

    def _measures(self, phi: np.ndarray):
        """monodromies (..., n_gains, 18, 18) -> the multiplier bounds' moduli (..., n_bounds, 17)
        and the growth bounds' ||S^n||_2 (..., n_growth, max cycles)."""
        moduli = _core.multiplier_moduli(phi[..., self._mi, :, :]) if self._mi else None
        if not self.growth:
            return moduli, None
        return moduli, transient_growth(phi[..., self._gi, :, :], max(n for _, _, n, _ in self.growth))

    def _constraints(self, phi: np.ndarray) -> np.ndarray:
        """monodromies (..., n_gains, 18, 18) -> c (..., rows)."""
        moduli, growth = self._measures(phi)
        parts = []
        for i, (_, _, lo, hi) in enumerate(self.bounds):
            if hi is not None:
                parts.append(moduli[..., i, :] - hi)
            if lo is not None:
                parts.append(lo - moduli[..., i, :1])
        for i, (_, _, n, hi) in enumerate(self.growth):
            parts.append(growth[..., i, :n] - hi)
        return np.concatenate(parts, axis=-1)

    def _monodromies(self, p: np.ndarray, directions=None) -> np.ndarray:
        t0 = time.perf_counter()
        d = np.empty((0, len(self.t), 3)) if directions is None else directions
        out = _core.sampled_monodromies(self.model, self.period, self.samples(p), self.gains, d,
                                        [] if directions is None else list(map(int, self.coord)), self.h)
        self.time += time.perf_counter() - t0
        return out

    def _c(self, p: np.ndarray) -> np.ndarray:
        if self._values[0] is None or not np.array_equal(self._values[0], p):
            self.evaluations += 1
            self._values = (p.copy(), self._constraints(self._monodromies(p)[0]))
        return self._values[1]

    def values(self, p: np.ndarray) -> np.ndarray:
        c, e = self._c(p), _STABILITY_SMOOTHING
        return self.sw * 0.5 * (c + np.sqrt(c * c + e * e))

    def jacobian(self, p: np.ndarray, n: int) -> np.ndarray:
        """The hinges' Jacobian (rows, n): s'(c) times the constraints' (by the adjoint or
        forward differences, ``gradient``), for the constraints above -10 eps (below, s' <
        0.0025: taken as 0)."""
        c, e = self._c(p), _STABILITY_SMOOTHING
        J = np.zeros((self.rows, n))
        near = c > -10.0 * e
        if not np.any(near):
            return J  # every hinge far below its bound: no differences needed
        self.gradients += 1
        ds = 0.5 * (1.0 + c / np.sqrt(c * c + e * e))
        if self.gradient == "adjoint":
            dc = self.adjoint_jacobian(p, near)
        else:
            cc = self._constraints(self._monodromies(p, self.directions))
            dc = ((cc[1:] - cc[:1]) / self.h).T
        J[:, self.free] = np.where(near[:, None], ds[:, None] * dc, 0.0)
        return self.sw * J

    def _rows(self):
        """Per constraint row (the order of _constraints): (gain set index, kind, k, sign) with
        kind "modulus" (the k-th largest) or "growth" (n = k)."""
        rows = []
        for i, (_, _, lo, hi) in enumerate(self.bounds):
            if hi is not None:
                rows += [(self._mi[i], "modulus", k, 1.0) for k in range(17)]
            if lo is not None:
                rows.append((self._mi[i], "modulus", 0, -1.0))
        for i, (_, _, n, _) in enumerate(self.growth):
            rows += [(self._gi[i], "growth", k, 1.0) for k in range(1, n + 1)]
        return rows

    def adjoint_jacobian(self, p: np.ndarray, rows=None) -> np.ndarray:
        """dc/d(free coefficients), (rows, n_free), by the adjoint of the fast path: the 27
        perturbed grids of _core.sampled_grid_jet (forward differences of step h in each
        sample's values) and one backward pass per row, where the differences build a grid and a
        monodromy per free coefficient. ``rows``: a mask of the rows wanted (others 0)."""
        t0 = time.perf_counter()
        D0, Ji, dB0, dJ = _core.sampled_grid_jet(self.model, self.period, self.samples(p), self.h)
        D0b = D0[:, 9:, :]
        table = self._rows()
        want = np.ones(len(table), bool) if rows is None else np.asarray(rows, bool)
        out = np.zeros((len(table), len(self.free)))
        g_all = np.zeros((len(table), len(D0), 27))  # dc/d(sample value) per row
        for gi, (P, D) in enumerate(self.gains):
            mine = [r for r, (g, _, _, _) in enumerate(table) if g == gi and want[r]]
            if not mine:
                continue

            def weights(phi, mine=mine):
                # one eigen-decomposition for every modulus row of this gain set
                ks = [table[r][2] for r in mine if table[r][1] == "modulus"]
                moduli = iter(_modulus_weights(phi, ks))
                Qs = []
                for r in mine:
                    _, kind, k, sign = table[r]
                    Q = next(moduli) if kind == "modulus" else _growth_weights(phi, k)
                    Qs.append((sign * Q[0], Q[1]) if isinstance(Q, tuple) else sign * Q)
                return Qs

            P9, D9 = (np.concatenate([np.zeros(3), g, g]) for g in (P, D))  # (Pa, Pk, Ph) on both limbs
            _, Gs = _fast_path_monodromy_and_weights(D0b, Ji, P9, D9, self.period, weights)
            for r, G in zip(mine, Gs):
                H = G[:, :, :9] * P9[None, None, :] + G[:, :, 9:] * D9[None, None, :]
                g_all[r] = (np.einsum("jmc,jkmc->jk", G, dB0) - np.einsum("jmc,jkmc->jk", H, dJ)).real
        idx = np.flatnonzero(want)
        g4 = g_all[idx].reshape(len(idx), len(D0), 3, 9)  # (rows, point, q/omega/qdd, coordinate)
        for c in range(9):
            sel = np.flatnonzero(self.coord == c)
            if len(sel):
                out[np.ix_(idx, sel)] = np.einsum("rjk,ajk->ra", g4[:, :, :, c], self.directions[sel])
        self.time += time.perf_counter() - t0
        return out

    def report(self, p: np.ndarray) -> tuple[list, list]:
        """Per multiplier bound its largest modulus, per growth bound its largest ||S^n||_2."""
        moduli, growth = self._measures(self._monodromies(p)[0])
        return ([((P, D, lo, hi), float(moduli[i, 0])) for i, (P, D, lo, hi) in enumerate(self.bounds)],
                [((P, D, n, hi), float(growth[i, :n].max())) for i, (P, D, n, hi) in enumerate(self.growth)])


def _callback(name: str, n: int, rows: int, value, jacobian):
    """A CasADi Function of p (n,) with ``rows`` outputs, computed by ``value(p)`` and with the
    Jacobian ``jacobian(p)`` (rows, n) — both numeric, so that IPOPT's derivative requests cost
    one NumPy product each (an MX graph around a dense Jacobian was 100x slower)."""
    import casadi as ca

    class Jacobian(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct(name + "_jac", {})

        def get_n_in(self):
            return 2

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1) if i == 0 else ca.Sparsity(rows, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(rows, n)

        def eval(self, arg):
            return [jacobian(np.array(arg[0]).ravel())]

    class Values(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct(name, {})

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(rows, 1)

        def eval(self, arg):
            return [value(np.array(arg[0]).ravel())]

        def has_jacobian(self):
            return True

        def get_jacobian(self, fname, inames, onames, opts):
            self._jac = Jacobian()  # kept: CasADi holds only a weak reference to a Callback
            x = ca.MX.sym(inames[0], n)
            o = ca.MX.sym(inames[1], ca.Sparsity(rows, 1))
            return ca.Function(fname, [x, o], [self._jac(x, o)], inames, onames, opts)

    return Values()


def _sparse_times(m, dense: np.ndarray) -> np.ndarray:
    """A CasADi sparse matrix times a dense one, by its nonzeros (the derivatives of the terms in
    the callback's outputs are very sparse; a dense product was most of a Jacobian's cost)."""
    sp = m.sparsity()
    rows = np.asarray(sp.row(), int)
    values = np.asarray(m.nonzeros(), float)
    try:  # SciPy's sparse product when it is there (10x faster than np.add.at)
        from scipy.sparse import csc_matrix
    except ImportError:
        cols = np.repeat(np.arange(m.shape[1]), np.diff(np.asarray(sp.colind(), int)))
        out = np.zeros((m.shape[0], dense.shape[1]))
        np.add.at(out, rows, values[:, None] * dense[cols])
        return out
    return np.asarray(csc_matrix((values, rows, np.asarray(sp.colind(), int)), shape=m.shape) @ dense)


class _OneBlasThread:
    """Runs NumPy's OpenBLAS on one thread while the solver runs, if it can find it (ctypes on
    the loaded library; otherwise nothing changes). Why: the KKT solves are ~1000 x 1000, where
    OpenBLAS's threads only contend — on the 2-core machine under load a solve took 0.40 s with
    its threads and 0.04 s with one (OPENBLAS_NUM_THREADS=1 does the same from outside)."""

    _NAMES = (("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
              ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
              ("openblas_get_num_threads", "openblas_set_num_threads"))

    def __enter__(self):
        self._set, self._old = None, None
        try:
            import ctypes

            with open("/proc/self/maps") as fh:
                libs = sorted({ln.split()[-1] for ln in fh if "openblas" in ln.lower() and ln.rstrip().endswith(".so")
                               or "openblas" in ln.lower() and ".so" in ln.split()[-1]})
            for path in libs:
                lib = ctypes.CDLL(path)
                for get, set_ in self._NAMES:
                    if hasattr(lib, get) and hasattr(lib, set_):
                        self._old, self._set = getattr(lib, get)(), getattr(lib, set_)
                        self._set(1)
                        return self
        except (OSError, AttributeError, ValueError):
            pass
        return self

    def __exit__(self, *exc):
        if self._set is not None and self._old:
            self._set(int(self._old))
        return False


def _check_number(v, name, low=None, allow_none=False, strict=True):
    if v is None and allow_none:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not np.isfinite(v):
        raise ValueError(f"{name} must be a finite number, got {v!r}")
    if low is not None and (v <= low if strict else v < low):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low}, got {v!r}")
    return float(v)


def _warm_samples(model, warm, period: float):
    """Samples (t, q (N, 9)) of one period of a warm start and its speed: a JointReference (its
    constraint-model orbit and x_r give the HAT) or an OptimizedGait (its series). Time is scaled
    by phase when the warm start's period differs from T."""
    u = np.arange(_WARM_SAMPLES) / _WARM_SAMPLES
    if isinstance(warm, OptimizedGait):
        basis = _Basis(warm.period, warm.order, warm.hat_order)
        A, _, _ = basis.matrices(u * warm.period)
        q = A @ warm.coefficients
        v = warm.coefficients[basis.layout["v"]] * warm.period
    elif isinstance(warm, JointReference):
        orbit = constraint_orbit(model, warm)
        if not orbit.converged:
            raise ValueError(f"warm_start: its constraint-model orbit was not found ({orbit.message})")
        cycle = reference_cycle(model, warm, orbit)
        q = np.asarray(cycle.evaluate(u * warm.period)[0])
        v = orbit.stride
    else:
        raise TypeError(f"warm_start must be a JointReference, an OptimizedGait or None, got {type(warm).__name__}")
    # stride v (m per cycle) -> speed at the new period
    return u * period, q, v / period


def _target_values(target, period: float, t: np.ndarray) -> np.ndarray:
    if not isinstance(target, JointReference):
        raise TypeError(f"target must be a JointReference (e.g. gait.fit_reference of the data), "
                        f"got {type(target).__name__}")
    # phase-wise: a target of another period is read at the same phases
    return np.asarray(target.evaluate(t / period * target.period)[0])


def optimize(model, target: JointReference, *, period: float | None = None, weights=None, order: int = 12,
             hat_order: int = 30, collocation: int | None = None, warm_start=None, effort: float = 0.0,
             speed=None, grf_template=None, grf_weight: float = 0.0, double_support: float | None = None,
             double_support_weight: float = 0.0, clearance: tuple | None = None, clearance_weight: float = 100.0,
             slip_weight: float = 0.0,
             smoothness: float = 1e-6, between_weight: float = 1e4, hat_tilt_weight: float = 0.0, max_iter: int = 1000, tol: float = 1e-8, max_wall_time: float = 600.0,
             print_level: int = 0, method: str = "gauss-newton", find_orbit: bool = True, stages: int = 1, name: str = "",
             source: str = "", fore_aft_template=None, fore_aft_weight: float = 0.0,
             total_grf_max: float | None = None, total_grf_weight: float = 0.0, touchdown_weight: float = 0.0,
             liftoff_weight: float = 0.0, liftoff_share: float = 1.0, foot_grf_max: float | None = None, foot_grf_weight: float = 0.0,
             fore_aft_peak_min: float | None = None, fore_aft_peak_weight: float = 0.0,
             multiplier_bounds=None, growth_bounds=None,
             stability_weight: float = 1e4, stability_steps: int = STABILITY_STEPS,
             stability_gradient: str = STABILITY_GRADIENTS[0]) -> OptimizedGait:
    """The nearest dynamically consistent gait to ``target`` (module docstring, docs/optimize.md).

    target: a JointReference of the curves to track (e.g. ``gait.fit_reference`` of data); its
        period is T unless ``period`` (s) is given (the target is then read at the same phases).
    weights: per joint (dict name -> weight, or 6 numbers in JOINTS order; default 1 each) of the
        mean squared departure in deg^2.
    order, hat_order: Fourier orders of the joints and of the HAT theta, x, y.
    collocation: M, the number of equally spaced times where U_HAT = 0 (default 2 hat_order + 1).
    warm_start: a JointReference (default: the designed gait, gait.designed_gait: a hand-made motion the model walks) or an OptimizedGait to start from.
    effort: weight of mean ||U_joints||^2 / (BW m)^2.
    speed: (low, high) bounds on the walking speed v (m/s), or a number to fix it.
    grf_template: a callable phase -> vertical GRF of the left foot in BW (e.g. ``typical_grf``)
        with weight ``grf_weight`` on its mean squared departure.
    fore_aft_template, fore_aft_weight: the same for the fore-aft GRF (BW, + forward; e.g.
        ``typical_fore_aft_grf``: braking, one crossing, propulsion).
    total_grf_max: a cap on the total vertical GRF of both feet (BW) at the collocation times and
        midway, a hinge with weight ``total_grf_weight`` on the squared excess (a per-foot template
        leaves the sum free where the feet's loading and unloading overlap).
    touchdown_weight: weight of the mean squared height (mm) of a foot's lowest contact point
        where ``grf_template`` loads it (> 0.05 BW): the template's force has no gradient while
        the foot is in the air, so without it a late touchdown stays late.
    liftoff_weight: weight of the mean squared rise speed (in 0.01 m/s) of a foot's lowest point
        beyond ``liftoff_share``/c (c: contact_damping) where ``grf_template`` loads it: the
        contact law lets go of a point rising faster than 1/c and its force then has almost no
        gradient, so without it a foot lifted early stays lifted early (the touchdown term's
        counterpart at toe-off). At ``liftoff_share`` s < 1 a point rising at the limit keeps
        the share 1 - s of its static force.
    foot_grf_max: a cap on each foot's vertical GRF (BW), a hinge with weight ``foot_grf_weight``
        on the squared excess at the collocation times and midway (the template's humps are a
        mean-square pull, which a short push-off peak pays little for).
    fore_aft_peak_min: a floor on the braking and propulsion force (BW) of each foot where
        ``fore_aft_template`` is within _PEAK_WINDOW of its braking or propulsion extreme: a
        hinge with weight ``fore_aft_peak_weight`` on the squared shortfall (the template's mean
        square gives way to the stability terms first; this holds the peaks broad and high).
    double_support: target share of the cycle per step with both feet loaded (smooth indicator),
        with weight ``double_support_weight`` on the squared departure.
    clearance: (height m, phase_low, phase_high): left heel and toe at least ``height`` above the
        ground at the collocation times in that phase window (the right foot half a cycle later):
        inequalities with IPOPT; with Gauss-Newton a hinge on the shortfall (mm) with weight
        ``clearance_weight`` on its mean square.
    slip_weight: weight of the no-slip term, mean over points of ((F_y/BW) (v_x / 0.01 m/s))^2.
    between_weight: weight of the mean squared HAT rows (BW^2) midway between the collocation
        times (1e4: a residual of 0.01 BW there costs as much as 1 deg RMS of tracking).
    hat_tilt_weight: weight of the HAT's mean squared tilt (deg^2; upright is 0, the convention of
        the normative curves, whose hip is taken relative to an upright HAT): keeps the HAT from
        pitching to keep the feet on the ground for joint curves that do not.
    smoothness: weight of sum k^4 (a_k^2 + b_k^2) over the joint series (deg^2), which keeps the
        harmonics the target does not ask for small.
    multiplier_bounds: stability inside the optimisation — a sequence of (P, D, low, high): at
        gains P (N m/rad; a number or (ankle, knee, hip)) and D (N m s/rad) the full model's
        multipliers along the candidate's own motion (the series, fed forward its inverse
        dynamics; the gain-affine fast path on ``stability_steps`` intervals) must have moduli
        <= high (every non-unit one) and a largest modulus >= low (None: no such side), as hinge
        penalties with weight ``stability_weight`` on the squared excess (1e4: an excess of 0.01
        costs 1, as 1 deg RMS of tracking; the hinge smoothed over 0.002), their gradient
        (``stability_gradient``) formed only near a bound: "adjoint" (default) by one backward
        pass through the fast path's steps and the grid's derivative in the samples; or
        "differences", forward differences in every free coefficient (step 1e-6: within about
        1 % of the adjoint's, which agrees with differences of step 1e-8 to 1e-4; 2.5-5 times
        slower).
        ``STABLE_AT_1500`` is the issue's criterion (<= 0.9 at P = 1500, D = 10). Gauss-Newton
        only.
    growth_bounds: transient growth inside the optimisation — a sequence of (P, D, cycles, high):
        at those gains the largest amplification of a perturbation after n = 1..cycles cycles,
        ||S^n||_2 (``floquet.transient_growth`` of the same fast path's monodromy: S without the
        x translation's row and column, states in SI units), must be <= high; hinges as for ``multiplier_bounds`` (same weight,
        steps and gradient). Why: multipliers within 0.9 allow a non-normal monodromy whose
        perturbations grow for several cycles before they decay, out of the basin from the
        paper's start (docs/optimize.md). Gauss-Newton only.
    method: "gauss-newton" (default): constrained Gauss-Newton with Levenberg-Marquardt damping,
        exact KKT step per iteration, for every term (all are least squares; a speed range and
        the clearance are hinges on their excess, a fixed speed a fixed unknown); "ipopt": IPOPT
        with a limited-memory Hessian, for every term but ``multiplier_bounds``, with the
        clearance as inequalities and the speed range as bounds.
    max_iter, tol, max_wall_time, print_level: the solver's.
    find_orbit: search the constraint-model orbit of the result from the series' HAT state at
        phase 0 and store its converged state as ``hat_start``.
    stages: continuation: solve ``stages`` problems whose targets move from the warm start's
        joint curves to ``target`` in equal steps, each started from the one before (a far
        target in one step leaves IPOPT infeasible: the contact forces are stiff in the feet's
        depth). Iterations and solve time are the totals; ``log`` has each stage's report.
    """
    try:
        import casadi as ca
    except ImportError:
        raise ImportError(CASADI_MISSING) from None
    if not isinstance(target, JointReference):
        raise TypeError(f"target must be a JointReference (e.g. gait.fit_reference of the data), "
                        f"got {type(target).__name__}")
    T = _check_number(target.period if period is None else period, "period", 0.0)
    order = _count(order, "order", 1)
    hat_order = _count(hat_order, "hat_order", 1)
    M = 2 * hat_order + 1 if collocation is None else _count(collocation, "collocation", 3)
    for v, nm in ((effort, "effort"), (grf_weight, "grf_weight"), (double_support_weight, "double_support_weight"),
                  (slip_weight, "slip_weight"), (smoothness, "smoothness"), (hat_tilt_weight, "hat_tilt_weight"),
                  (between_weight, "between_weight")):
        _check_number(v, nm, 0.0, strict=False)
    max_iter = _count(max_iter, "max_iter", 0)
    tol = _check_number(tol, "tol", 0.0)
    max_wall_time = _check_number(max_wall_time, "max_wall_time", 0.0)
    if weights is None:
        w = np.ones(6)
    elif isinstance(weights, dict):
        unknown = set(weights) - set(JOINTS)
        if unknown:
            raise ValueError(f"weights: unknown joint(s) {sorted(unknown)}; joints are {JOINTS}")
        w = np.array([_check_number(weights.get(j, 1.0), f"weights['{j}']", 0.0, strict=False) for j in JOINTS])
    else:
        w = np.asarray(weights, float)
        if w.shape != (6,) or not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError(f"weights must be a dict or 6 finite numbers >= 0 (JOINTS order), got {weights!r}")
    if grf_template is not None and not callable(grf_template):
        raise TypeError("grf_template must be a callable phase -> GRF (BW), e.g. flexgait.optimize.typical_grf")
    if fore_aft_template is not None and not callable(fore_aft_template):
        raise TypeError("fore_aft_template must be a callable phase -> fore-aft GRF (BW), e.g. "
                        "flexgait.optimize.typical_fore_aft_grf")
    _check_number(fore_aft_weight, "fore_aft_weight", 0.0, strict=False)
    _check_number(total_grf_weight, "total_grf_weight", 0.0, strict=False)
    _check_number(touchdown_weight, "touchdown_weight", 0.0, strict=False)
    _check_number(liftoff_weight, "liftoff_weight", 0.0, strict=False)
    _check_number(liftoff_share, "liftoff_share", 0.0)
    if liftoff_share > 1.0:
        raise ValueError(f"liftoff_share is a share of 1/c, in (0, 1], got {liftoff_share!r}")
    for v, nm in ((touchdown_weight, "touchdown_weight"), (liftoff_weight, "liftoff_weight")):
        if v > 0 and grf_template is None:
            raise ValueError(f"{nm} needs grf_template: the term wants a foot down where the template loads it")
    if total_grf_max is not None:
        _check_number(total_grf_max, "total_grf_max", 0.0)
    _check_number(foot_grf_weight, "foot_grf_weight", 0.0, strict=False)
    if foot_grf_max is not None:
        _check_number(foot_grf_max, "foot_grf_max", 0.0)
    _check_number(fore_aft_peak_weight, "fore_aft_peak_weight", 0.0, strict=False)
    if fore_aft_peak_min is not None:
        _check_number(fore_aft_peak_min, "fore_aft_peak_min", 0.0)
        if fore_aft_peak_weight > 0 and fore_aft_template is None:
            raise ValueError("fore_aft_peak_min needs fore_aft_template: the term holds the force where the template peaks")
    if double_support is not None:
        _check_number(double_support, "double_support", 0.0, strict=False)
        if double_support >= 0.5:
            raise ValueError(f"double_support is a share per step, in [0, 0.5), got {double_support!r}")
    if speed is not None:
        lo, hi = (speed, speed) if np.isscalar(speed) else tuple(speed)
        lo, hi = _check_number(lo, "speed"), _check_number(hi, "speed")
        if lo > hi:
            raise ValueError(f"speed must be (low, high) with low <= high, got {speed!r}")
    if clearance is not None:
        if np.isscalar(clearance) or len(clearance) != 3:
            raise ValueError(f"clearance must be (height m, phase_low, phase_high), got {clearance!r}")
        h, c0, c1 = (_check_number(c, "clearance") for c in clearance)
        if not 0.0 <= c0 < c1 <= 1.0:
            raise ValueError(f"clearance phases must satisfy 0 <= low < high <= 1, got {clearance!r}")

    if method not in ("gauss-newton", "ipopt"):
        raise ValueError(f"method must be 'gauss-newton' or 'ipopt', got {method!r}")
    if multiplier_bounds is not None:
        multiplier_bounds = _check_multiplier_bounds(multiplier_bounds)
    if growth_bounds is not None:
        growth_bounds = _check_growth_bounds(growth_bounds)
    for keyword, bounds in (("multiplier_bounds", multiplier_bounds), ("growth_bounds", growth_bounds)):
        if bounds is not None and method != "gauss-newton":
            raise ValueError(f"{keyword} needs method='gauss-newton' (the IPOPT route has no stability terms)")
    if multiplier_bounds is not None or growth_bounds is not None:  # the stability terms' shared settings
        _check_number(stability_weight, "stability_weight", 0.0)
        stability_steps = _count(stability_steps, "stability_steps", 2)
        _core._require_grid_steps(stability_steps)
        if stability_gradient not in STABILITY_GRADIENTS:
            raise ValueError(f"stability_gradient must be one of {STABILITY_GRADIENTS}, got {stability_gradient!r}")
    _check_number(clearance_weight, "clearance_weight", 0.0)
    stages = _count(stages, "stages", 1)
    if stages > 1:
        kw = dict(period=T, weights=w, order=order, hat_order=hat_order, collocation=collocation, effort=effort,
                  speed=speed, grf_template=grf_template, grf_weight=grf_weight, double_support=double_support,
                  double_support_weight=double_support_weight, clearance=clearance, clearance_weight=clearance_weight,
                  slip_weight=slip_weight,
                  method=method, smoothness=smoothness, between_weight=between_weight, hat_tilt_weight=hat_tilt_weight, max_iter=max_iter, tol=tol, print_level=print_level, name=name,
                  source=source, fore_aft_template=fore_aft_template, fore_aft_weight=fore_aft_weight,
                  total_grf_max=total_grf_max, total_grf_weight=total_grf_weight, touchdown_weight=touchdown_weight,
                  liftoff_weight=liftoff_weight, liftoff_share=liftoff_share, foot_grf_max=foot_grf_max, foot_grf_weight=foot_grf_weight,
                  fore_aft_peak_min=fore_aft_peak_min, fore_aft_peak_weight=fore_aft_peak_weight,
                  multiplier_bounds=multiplier_bounds, growth_bounds=growth_bounds,
                  stability_weight=stability_weight, stability_steps=stability_steps,
                  stability_gradient=stability_gradient)
        start = designed_gait() if warm_start is None else warm_start
        start_ref = start.reference if isinstance(start, OptimizedGait) else start
        prev, done = start, []
        t_begin = time.perf_counter()
        for k in range(1, stages + 1):
            tgt = target if k == stages else _blend(start_ref, target, k / stages, T, order)
            left = max_wall_time - (time.perf_counter() - t_begin)
            if left <= 0:
                break
            prev = optimize(model, tgt, warm_start=prev, find_orbit=k == stages, max_wall_time=left, **kw)
            done.append(prev)
            if not prev.success and k < stages:
                break
        return _combine_stages(done, stages) if done else prev
    basis = _Basis(T, order, hat_order)
    n = basis.n
    if 3 * M >= n:
        raise ValueError(f"collocation: 3 M = {3 * M} HAT constraints need fewer than the {n} unknowns; "
                         f"use M <= {(n - 1) // 3} or a higher order")
    bw = model.body_weight
    tc = np.arange(M) * (T / M)
    contact = (grf_weight > 0 and grf_template is not None) or slip_weight > 0 or clearance is not None or (
        double_support is not None and double_support_weight > 0) or (
        fore_aft_weight > 0 and fore_aft_template is not None) or (total_grf_max is not None and total_grf_weight > 0) or (
        foot_grf_max is not None and foot_grf_weight > 0) or (
        fore_aft_peak_min is not None and fore_aft_peak_weight > 0 and fore_aft_template is not None) or (
        (touchdown_weight > 0 or liftoff_weight > 0) and grf_template is not None)
    # U and the contact quantities at the collocation times and midway between them: eq. (2.8)
    # holds exactly at the first, and its squared residual at the second is a penalty
    # (``between_weight``) — without it the optimiser found motions whose contact forces spike
    # between collocation times (aliasing), 1 BW off there while exact at the collocation times.
    t_all = np.concatenate([tc, tc + 0.5 * T / M])
    Mt = 2 * M
    dyn = _Dynamics(model, basis, t_all, contact)

    # warm start
    tw, qw, vw = _warm_samples(model, designed_gait() if warm_start is None else warm_start, T)
    with _OneBlasThread():
        p0 = basis.fit(tw, qw, vw)
    p0[basis.layout[1].start] = 0.0  # x's constant: the model is invariant under x shifts

    # The objective and constraints as an SX function of the unknowns and of the callback's
    # outputs y (U, contact forces, positions, velocities): CasADi then chains its sparse
    # derivative in y with the callback's dense Jacobian in one product, instead of carrying the
    # dense Jacobian through every reshape and slice of an MX graph.
    ps = ca.SX.sym("p", n)
    ys = ca.SX.sym("y", dyn.rows)
    U_all = ca.reshape(ys[: 9 * Mt], 9, Mt).T  # row i = U(t_i)
    U, U_mid = U_all[:M, :], U_all[M:, :]
    obj, g, lbg, ubg = ca.SX(0), [ca.vec(U[:, :3].T) / bw], [np.zeros(3 * M)], [np.zeros(3 * M)]  # HAT rows, eq. (2.8)
    if dyn.contact:
        off = 9 * Mt
        C = [ca.reshape(ys[off + k * 8 * Mt: off + (k + 1) * 8 * Mt], 8, Mt).T[:M, :] for k in range(3)]  # (M, 8)
        Fy = C[0][:, 1::2] / bw  # (M, 4) vertical force per point, BW
        # the GRF template also midway: a heel strike's spike lasts a few ms
        F_all = ca.reshape(ys[off: off + 8 * Mt], 8, Mt).T / bw
        Fy_all, Fx_all = F_all[:, 1::2], F_all[:, 0::2]  # (2M, 4)
        pos_y, vel_x = C[1][:, 1::2], C[2][:, 0::2]
        pos_y_all = ca.reshape(ys[off + 8 * Mt: off + 16 * Mt], 8, Mt).T[:, 1::2]  # (2M, 4), m
        vel_y_all = ca.reshape(ys[off + 16 * Mt: off + 24 * Mt], 8, Mt).T[:, 1::2]  # (2M, 4), m/s

    # tracking and smoothness: a quadratic form in the unknowns, 0.5 p'Hp + b'p + c, in NumPy
    # (as SX expressions they were most of the cost of every evaluation)
    ts = np.arange(_TRACKING_SAMPLES) * (T / _TRACKING_SAMPLES)
    As, _, _ = basis.matrices(ts)
    target_q = _target_values(target, T, ts)  # (N, 6)
    # as the residual L p - l0 (the Gauss-Newton method uses the rows themselves)
    L, l0 = [], []
    for j in range(6):  # mean squared departure, deg^2
        sc = np.sqrt(w[j] / _TRACKING_SAMPLES) / _DEG
        L.append(sc * As[:, 3 + j, :])
        l0.append(sc * target_q[:, j])
    if hat_tilt_weight > 0:
        L.append(np.sqrt(hat_tilt_weight / _TRACKING_SAMPLES) / _DEG * As[:, 0, :])
        l0.append(np.zeros(_TRACKING_SAMPLES))
    if smoothness > 0:
        for c in range(3, 9):
            s = basis.layout[c]
            k = np.arange(1, basis.orders[c] + 1, dtype=float)
            rows = np.zeros((2 * len(k), n))
            rows[np.arange(2 * len(k)), np.arange(s.start + 1, s.stop)] = np.sqrt(smoothness) / _DEG * np.r_[k, k] ** 2
            L.append(rows)
            l0.append(np.zeros(2 * len(k)))
    L, l0 = np.vstack(L), np.concatenate(l0)
    H, bq, cq = 2 * L.T @ L, -2 * L.T @ l0, float(l0 @ l0)
    # least-squares terms in y (their squares enter the objective)
    r_nl = [ca.SX(0, 1)]
    if between_weight > 0:
        r_nl.append(np.sqrt(between_weight / M) / bw * ca.vec(U_mid[:, :3]))
    if effort > 0:
        r_nl.append(np.sqrt(effort / M) / bw * ca.vec(U[:, 3:]))
    def template_values(fn, nm):
        """The template at the 2M times, per foot: the left foot on it, the right half a cycle later."""
        out = []
        for shift in (0.0, 0.5):
            templ = np.asarray(fn(np.mod(t_all / T - shift, 1.0)), float)
            if templ.shape != (Mt,) or not np.all(np.isfinite(templ)):
                raise ValueError(f"{nm} must return one finite number (BW) per phase")
            out.append(templ)
        return out

    vertical = template_values(grf_template, "grf_template") if dyn.contact and grf_template is not None else None
    for templ_feet, weight, F_c in ((vertical, grf_weight, Fy_all if dyn.contact else None),
                                    (template_values(fore_aft_template, "fore_aft_template")
                                     if fore_aft_weight > 0 and fore_aft_template is not None else None,
                                     fore_aft_weight, Fx_all if dyn.contact else None)):
        if weight > 0 and templ_feet is not None:
            for foot, templ in enumerate(templ_feet):
                r_nl.append(np.sqrt(weight / (2 * Mt)) * (F_c[:, 2 * foot] + F_c[:, 2 * foot + 1] - ca.DM(templ)))
    if (touchdown_weight > 0 or liftoff_weight > 0) and vertical is not None:
        # The template's force has no gradient while the foot is in the air (the contact law is
        # zero above the ground), nor while its lowest point rises faster than 1/c (the law,
        # Fy = k d^3 s(1 - c vy), lets go of it: the toe at toe-off, still mm deep). So wherever
        # the template loads the foot, that point's height (mm: a late touchdown stays late
        # without it) and its rise speed beyond liftoff_share / c (0.01 m/s: so does an early
        # lift-off).
        c = model.parameters.contact_damping
        for foot, templ in enumerate(vertical):
            loaded = np.flatnonzero(templ > _LOADED_TEMPLATE)
            if not len(loaded):
                continue
            hy, ty = pos_y_all[loaded, 2 * foot], pos_y_all[loaded, 2 * foot + 1]
            if touchdown_weight > 0:
                r_nl.append(np.sqrt(touchdown_weight / Mt) * ca.fmax(0, ca.fmin(hy, ty)) / 1e-3)
            if liftoff_weight > 0 and c > 0:
                rise = ca.if_else(hy < ty, vel_y_all[loaded, 2 * foot], vel_y_all[loaded, 2 * foot + 1])
                r_nl.append(np.sqrt(liftoff_weight / Mt) * ca.fmax(0, rise - liftoff_share / c) / _SLIP_SPEED)
    if total_grf_max is not None and total_grf_weight > 0:
        r_nl.append(np.sqrt(total_grf_weight / Mt) * ca.fmax(0, ca.sum2(Fy_all) - total_grf_max))
    if foot_grf_max is not None and foot_grf_weight > 0:
        for foot in range(2):
            r_nl.append(np.sqrt(foot_grf_weight / (2 * Mt))
                        * ca.fmax(0, Fy_all[:, 2 * foot] + Fy_all[:, 2 * foot + 1] - foot_grf_max))
    if fore_aft_peak_min is not None and fore_aft_peak_weight > 0 and fore_aft_template is not None:
        for foot, templ in enumerate(template_values(fore_aft_template, "fore_aft_template")):
            Fx_foot = Fx_all[:, 2 * foot] + Fx_all[:, 2 * foot + 1]
            for sign in (-1.0, 1.0):  # braking, propulsion
                extreme = max(float((sign * templ).max()), 0.0)
                near = np.flatnonzero(sign * templ >= _PEAK_WINDOW * extreme) if extreme > 0 else []
                if len(near):
                    r_nl.append(np.sqrt(fore_aft_peak_weight / (2 * Mt))
                                * ca.fmax(0, fore_aft_peak_min - sign * Fx_foot[near]))
    if slip_weight > 0:
        # force-weighted slip speed of each point, a least-squares residual (a loaded point
        # sliding at 0.01 m/s under 1 BW costs slip_weight)
        r_nl.append(np.sqrt(slip_weight / M) * ca.vec(Fy * vel_x / _SLIP_SPEED))
    if double_support is not None and double_support_weight > 0:
        s2 = _LOADED_FORCE ** 2
        fl, fr = Fy[:, 0] + Fy[:, 1], Fy[:, 2] + Fy[:, 3]
        ind = (fl ** 2 / (fl ** 2 + s2)) * (fr ** 2 / (fr ** 2 + s2))
        share = ca.sum1(ind) / (2 * M)
        # a least-squares residual: its square is the term
        r_nl.append(np.sqrt(double_support_weight) * (share / max(double_support, 1e-3) - 1.0))
    if clearance is not None:
        ph = tc / T
        left = np.flatnonzero((ph >= c0) & (ph <= c1))
        right = np.flatnonzero((np.mod(ph - 0.5, 1.0) >= c0) & (np.mod(ph - 0.5, 1.0) <= c1))
        short = []
        for idx, pts in ((left, (0, 1)), (right, (2, 3))):
            for i in idx:
                for c in pts:
                    if method == "ipopt":
                        g.append(pos_y[int(i), c])
                        lbg.append([h])
                        ubg.append([np.inf])
                    else:  # Gauss-Newton: a hinge on the shortfall, in mm
                        short.append(ca.fmax(0, h - pos_y[int(i), c]) / 1e-3)
        if short:
            r_nl.append(np.sqrt(clearance_weight / len(short)) * ca.vertcat(*short))
    r_nl = ca.vertcat(*r_nl)
    obj += ca.sumsqr(r_nl)
    gs = ca.vertcat(*g)
    n_g = int(gs.shape[0])
    # f(p, y(p)) and g(p, y(p)) with their derivatives in p and y: sparse SX, evaluated
    # numerically and chained with the dense dy/dp of _Dynamics
    f_terms = ca.Function("flexgait_objective_terms", [ys], [obj, ca.jacobian(obj, ys)])
    g_terms = ca.Function("flexgait_constraint_terms", [ys], [gs, ca.jacobian(gs, ys)])
    last = {}

    def at(pv):
        if last.get("p") is None or not np.array_equal(last["p"], pv):
            y, Jy = dyn.evaluate(pv)
            fo, dfo = f_terms(y)
            go, dgo = g_terms(y)
            f = 0.5 * pv @ H @ pv + bq @ pv + cq + float(fo)
            df = H @ pv + bq + np.asarray(dfo.full()).ravel() @ Jy
            last.update(p=pv.copy(), f=f, df=df.reshape(1, -1), g=np.asarray(go.full()).ravel(),
                        dg=_sparse_times(dgo, Jy))
        return last

    def f_value(pv):
        return np.array([at(pv)["f"]])

    def f_jac(pv):
        return at(pv)["df"]

    def g_value(pv):
        return at(pv)["g"]

    def g_jac(pv):
        return at(pv)["dg"]

    fcb = _callback("flexgait_objective", n, 1, f_value, f_jac)
    gcb = _callback("flexgait_constraints", n, n_g, g_value, g_jac)
    lbx, ubx = -np.inf * np.ones(n), np.inf * np.ones(n)
    lbx[basis.layout[1].start] = ubx[basis.layout[1].start] = 0.0
    extras = []
    if speed is not None and method == "gauss-newton" and lo < hi:
        # a hinge, not a projection: clipping a warm start's speed into the range would make its
        # feet slide (the HAT rows ~1 BW off) where the hinge lets the gait change its stride
        extras.append(_SpeedRange(basis.layout["v"], lo, hi))
    elif speed is not None:
        lbx[basis.layout["v"]], ubx[basis.layout["v"]] = lo, hi
        p0[basis.layout["v"]] = np.clip(p0[basis.layout["v"]], lo, hi)
    lbg, ubg = np.concatenate([np.ravel(a) for a in lbg]), np.concatenate([np.ravel(a) for a in ubg])
    stab = None
    if multiplier_bounds is not None or growth_bounds is not None:
        stab = _Stability(model, basis, multiplier_bounds or [], stability_weight, stability_steps,
                          np.flatnonzero(lbx != ubx), growth=growth_bounds or [], gradient=stability_gradient)
        extras.append(stab)
    if method == "gauss-newton":
        r_terms = ca.Function("flexgait_residual_terms", [ys], [r_nl, ca.jacobian(r_nl, ys)])
        with _OneBlasThread():
            popt, stats, solve_time = _gauss_newton(dyn, L, l0, r_terms, g_terms, p0, lbx, ubx, lbg, ubg, max_iter,
                                                    tol, max_wall_time, print_level, extras)
        f_opt = float(at(popt)["f"]) + sum(float(np.sum(e.values(popt) ** 2)) for e in extras)
    else:
        with _OneBlasThread():
            popt, stats, solve_time, f_opt = _ipopt(ca, fcb, gcb, n, p0, lbx, ubx, lbg, ubg, max_iter, tol,
                                                   max_wall_time, print_level)
    result = _finish(model, basis, dyn, popt, stats, solve_time, f_opt, T, order, hat_order, M, n, n_g, name, source,
                     find_orbit)
    if stab is not None:
        result.stability, result.growth = stab.report(popt)
        result.stability_evaluations, result.stability_gradients = stab.evaluations, stab.gradients
        result.stability_time = stab.time
    return result


def _ipopt(ca, fcb, gcb, n, p0, lbx, ubx, lbg, ubg, max_iter, tol, max_wall_time, print_level):
    p = ca.MX.sym("p", n)
    obj, G = fcb(p), gcb(p)
    opts = {"ipopt.hessian_approximation": "limited-memory", "ipopt.max_iter": max_iter, "ipopt.tol": tol,
            "ipopt.constr_viol_tol": 1e-9, "ipopt.print_level": print_level, "print_time": print_level > 0,
            "ipopt.max_wall_time": max_wall_time, "ipopt.limited_memory_max_history": 30,
            "ipopt.mu_strategy": "adaptive", "ipopt.sb": "yes"}
    solver = ca.nlpsol("flexgait_gait", "ipopt", {"x": p, "f": obj, "g": G}, opts)
    t0 = time.perf_counter()
    sol = solver(x0=p0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    solve_time = time.perf_counter() - t0
    stats = solver.stats()
    return np.array(sol["x"]).ravel(), {"method": "ipopt", "return_status": stats["return_status"],
                                        "success": bool(stats["success"]), "iter_count": int(stats["iter_count"]),
                                        "kkt": float("nan")}, solve_time, float(sol["f"])


def _gauss_newton(dyn, L, l0, r_terms, g_terms, p0, lbx, ubx, lbg, ubg, max_iter, tol, max_wall_time, print_level,
                  extras=()):
    """Constrained Gauss-Newton (Levenberg-Marquardt damped) for min ||r(p)||^2 s.t. g(p) = 0:
    each step solves the KKT system of the linearised problem exactly, so the HAT rows are
    driven to zero with the exact Jacobian and the Hessian of the least-squares objective is
    J'J — exact for the tracking terms, which are linear. Equality constraints only; bounds that
    fix a variable (lbx == ubx) remove it, other bounds are projected. ``extras`` (_Stability,
    _SpeedRange) add residual rows whose Jacobians are formed only at accepted iterates (trial
    points need values only; the stability term's Jacobian costs 27 grids or more)."""
    t0 = time.perf_counter()
    if np.any(lbg != ubg):
        raise ValueError("method 'gauss-newton' takes equality constraints only")
    fixed = lbx == ubx
    free = np.flatnonzero(~fixed)
    p = np.where(fixed, lbx, np.clip(p0, lbx, ubx))

    def evaluate(pv):
        y, Jy = dyn.evaluate(pv)
        rn, drn = r_terms(y)
        gv, dgv = g_terms(y)
        r = np.concatenate([L @ pv - l0, np.asarray(rn.full()).ravel()])
        J = np.vstack([L, _sparse_times(drn, Jy)]) if rn.shape[0] else L
        for e in extras:
            r = np.concatenate([r, e.values(pv)])
            J = np.vstack([J, np.zeros((e.rows, len(pv)))])
        return r, J, np.asarray(gv.full()).ravel() - lbg, _sparse_times(dgv, Jy)

    def with_gradient(pv, J):
        end = J.shape[0]
        for e in reversed(extras):
            J[end - e.rows:end] = e.jacobian(pv, len(pv))
            end -= e.rows
        return J

    def merit(r, g, rho):
        return 0.5 * r @ r + rho * np.abs(g).sum()

    r, J, g, Jg = evaluate(p)
    J = with_gradient(p, J)
    mu, rho, status, it = 1e-4, 1.0, "Maximum_Iterations_Exceeded", 0
    # Ctrl-C ends the solve at the last accepted iterate, which is returned (status
    # "User_Interrupt"), not lost
    try:
        for it in range(1, max_iter + 1):
            if time.perf_counter() - t0 > max_wall_time:
                status = "Maximum_WallTime_Exceeded"
                it -= 1
                break
            # scaled: unit columns of [J; Jg] and unit constraint rows, or the KKT solve loses the
            # digits the contact's stiffness puts between the HAT's and the joints' columns
            Jf, Jgf = J[:, free], Jg[:, free]
            S = 1.0 / np.sqrt((Jf ** 2).sum(axis=0) + (Jgf ** 2).sum(axis=0) + 1e-300)
            Rg = 1.0 / np.sqrt(((Jgf * S) ** 2).sum(axis=1) + 1e-300)
            Js, Jgs = Jf * S, (Jgf * S) * Rg[:, None]
            A = Js.T @ Js
            grad = Js.T @ r
            m = len(g)
            accepted = False
            while mu < 1e12:
                K = np.block([[A + mu * np.eye(len(free)), Jgs.T], [Jgs, np.zeros((m, m))]])
                try:
                    sol = np.linalg.solve(K, -np.concatenate([grad, Rg * g]))
                except np.linalg.LinAlgError:
                    mu *= 10.0
                    continue
                z, lam = sol[:len(free)], sol[len(free):] * Rg
                d = S * z
                rho = max(rho, 1.1 * np.abs(lam).max())
                trial = p.copy()
                trial[free] += d
                trial = np.clip(trial, lbx, ubx)
                try:
                    r2, J2, g2, Jg2 = evaluate(trial)
                except ValueError:  # a non-finite motion
                    mu *= 10.0
                    continue
                # the predicted decrease of the l1 merit function of the linearised problem
                pred = -(grad @ z + 0.5 * z @ (A @ z)) + rho * np.abs(g).sum()
                actual = merit(r, g, rho) - merit(r2, g2, rho)
                if actual > 1e-4 * pred or (pred <= 0 and actual >= 0):
                    accepted = True
                    break
                # second-order correction: the least-norm step back onto the linearised constraints
                # from the trial (the constraints' curvature can make the l1 merit reject a good step,
                # the Maratos effect; without it the damping stayed high and convergence was linear)
                try:
                    zc = -Jgs.T @ np.linalg.solve(Jgs @ Jgs.T, Rg * g2)
                except np.linalg.LinAlgError:
                    zc = np.zeros(len(free))
                soc = trial.copy()
                soc[free] += S * zc
                soc = np.clip(soc, lbx, ubx)
                try:
                    r3, J3, g3, Jg3 = evaluate(soc)
                    if merit(r, g, rho) - merit(r3, g3, rho) > 1e-4 * pred:
                        d, trial, r2, J2, g2, Jg2 = d + S * zc, soc, r3, J3, g3, Jg3
                        accepted = True
                        break
                except ValueError:
                    pass
                mu *= 10.0
            if not accepted:
                status = "Search_Direction_Becomes_Too_Small"
                break
            step = np.abs(d).max()
            f_old = 0.5 * r @ r
            p, r, J, g, Jg = trial, r2, with_gradient(trial, J2), g2, Jg2
            mu = max(mu / 10.0, 1e-12)
            if print_level:
                print(f"{it:4d}  f {0.5 * r @ r:.6e}  |g| {np.abs(g).max():.2e}  step {step:.2e}  mu {mu:.1e}")
            if np.abs(g).max() < 1e-10 and (abs(f_old - 0.5 * r @ r) <= tol * max(1.0, f_old) or step < 1e-12):
                status = "Solve_Succeeded"
                break
    except KeyboardInterrupt:
        status = "User_Interrupt"
    success = status == "Solve_Succeeded"
    # first-order optimality at the last iterate: the objective's gradient less its best
    # combination of the constraint gradients (least-squares multipliers), relative to the gradient
    grad = J[:, free].T @ r
    Jgf = Jg[:, free]
    lam = np.linalg.lstsq(Jgf.T, -grad, rcond=None)[0]
    kkt = float(np.abs(grad + Jgf.T @ lam).max() / max(1.0, np.abs(grad).max()))
    return p, {"method": "gauss-newton", "return_status": status, "success": success, "iter_count": it,
               "kkt": kkt}, time.perf_counter() - t0


def _finish(model, basis, dyn, popt, stats, solve_time, f_opt, T, order, hat_order, M, n, n_g, name, source,
            find_orbit):
    bw = model.body_weight

    # the HAT residual on the series, at the collocation times and 8x finer
    res_c = np.abs(dyn.evaluate(popt)[0][: 9 * M].reshape(M, 9)[:, :3]).max() / bw
    tf = np.arange(8 * M) * (T / (8 * M))
    Af, Afd, Afdd = basis.matrices(tf)
    Uf = _core.inverse_dynamics_jacobian(model, Af @ popt, Afd @ popt, Afdd @ popt)[0]
    res_f = np.abs(Uf[:, :3]).max() / bw

    series = []
    for c in range(3, 9):
        s = popt[basis.layout[c]]
        series.append(FourierSeries(T, float(s[0]), list(map(float, s[1:order + 1])), list(map(float, s[order + 1:]))))
    ref = JointReference(T, series, name or "optimised", source or
                         f"flexgait.optimize: joints order {order}, HAT order {hat_order}, M = {M}")
    A0, Ad0, _ = basis.matrices(np.array([0.0]))
    q0, qd0 = A0[0] @ popt, Ad0[0] @ popt
    ref.hat_start = np.array([q0[0], 0.0, q0[2], qd0[0], qd0[1], qd0[2]])
    result = OptimizedGait(ref, popt, dict(basis.layout), T, order, hat_order, M, n, n_g, stats["method"],
                           stats["return_status"], bool(stats["success"]), int(stats["iter_count"]), solve_time,
                           f_opt, float(res_c), float(res_f), float(stats["kkt"]), float(popt[basis.layout["v"]]))
    if find_orbit:
        t1 = time.perf_counter()
        orbit = constraint_orbit(model, ref)
        result.orbit_time = time.perf_counter() - t1
        result.orbit = orbit
        if orbit.converged:
            x0 = np.asarray(orbit.x0)
            ref.hat_start = np.array([x0[0], x0[1], x0[2], x0[9], x0[10], x0[11]])
    return result


def _blend(a: JointReference, b: JointReference, s: float, period: float, order: int) -> JointReference:
    """Joint curves (1 - s) a + s b (each read at the same phases), fitted at ``order``."""
    from ..gait import fit_fourier

    u = np.arange(_TRACKING_SAMPLES) / _TRACKING_SAMPLES
    qa = np.asarray(a.evaluate(u * a.period)[0])
    qb = np.asarray(b.evaluate(u * b.period)[0])
    q = (1.0 - s) * qa + s * qb
    return JointReference(period, [fit_fourier(u * period, q[:, j], period, order) for j in range(6)])


def departure_table(reference: JointReference, phase, angles: dict) -> list[tuple[str, float, float, float]]:
    """How far a gait moved from data: per joint in ``angles`` (rad samples at ``phase``), the RMS
    departure (deg), the largest departure (deg, signed: gait minus data) and its phase."""
    phase = np.asarray(phase, float)
    q = np.asarray(reference.evaluate(phase * reference.period)[0])
    out = []
    for k, j in enumerate(JOINTS):
        if j in angles:
            d = (q[:, k] - np.asarray(angles[j], float)) / _DEG
            i = int(np.argmax(np.abs(d)))
            out.append((j, float(np.sqrt(np.mean(d ** 2))), float(d[i]), float(phase[i])))
    return out


# The phases of the gait cycle (Perry's, for the limb whose heel contact is phase 0), to say
# where a departure from the data lies.
_GAIT_PHASES = ((0.12, "loading response"), (0.31, "mid-stance"), (0.50, "terminal stance"), (0.62, "pre-swing"),
                (0.75, "initial swing"), (0.87, "mid-swing"), (1.0, "terminal swing"))
# Wrap-around test of target_from_samples: the jump from the last sample to the first may be
# at most this many times the largest step between neighbouring samples, plus _WRAP_SLACK rad.
_WRAP_FACTOR, _WRAP_SLACK = 3.0, 2.0 * _DEG


def gait_phase_name(phase: float) -> str:
    """The gait-cycle phase (Perry) of ``phase`` (cycles, 0 = heel contact of the limb)."""
    u = float(np.mod(phase, 1.0))
    return next(name for end, name in _GAIT_PHASES if u < end)


def target_from_samples(phase, angles: dict, period: float, order: int = 12, name: str = "", source: str = ""):
    """Target curves for ``optimize`` from joint-angle samples (rad) at ``phase`` (cycles in
    [0, 1)): checks that they are finite, one cycle and periodic (the jump from the last sample
    back to the first no larger than the curve's own steps), then ``gait.fit_reference``."""
    from ..gait import fit_reference

    if not isinstance(angles, dict):
        raise TypeError(f"angles must be a dict of joint name -> samples (rad), got {type(angles).__name__}")
    try:
        ph = np.asarray(phase, float)
    except (TypeError, ValueError):
        raise TypeError("phase must be an array of numbers") from None
    if ph.ndim != 1 or len(ph) < 2 * order + 1:
        raise ValueError(f"phase: need at least {2 * order + 1} samples for order {order}, got shape {ph.shape}")
    if not np.all(np.isfinite(ph)) or np.any(ph < 0) or np.any(ph >= 1) or np.any(np.diff(ph) <= 0):
        raise ValueError("phase must be finite, increasing and in [0, 1) (one cycle, without the closing sample)")
    _check_number(period, "period", 0.0)
    for j, y in angles.items():
        y = np.asarray(y, float)
        if y.shape != ph.shape:
            raise ValueError(f"angles['{j}'] has shape {y.shape}, phase {ph.shape}: one angle per phase")
        if not np.all(np.isfinite(y)):
            raise ValueError(f"angles['{j}'] has a non-finite sample at phase {ph[~np.isfinite(y)][0]:.3f}")
        step = np.abs(np.diff(y)).max()
        wrap = abs(y[0] - y[-1])
        if wrap > _WRAP_FACTOR * step + _WRAP_SLACK:
            raise ValueError(f"angles['{j}'] is not periodic: it jumps {wrap / _DEG:.1f} deg from the last sample "
                             f"(phase {ph[-1]:.3f}) back to the first, its largest step is {step / _DEG:.1f} deg")
    return fit_reference(ph, angles, period, order, name, source)


def departure_lines(table) -> list[str]:
    """The departure table of ``departure_table`` as text."""
    out = [f"{'joint':>12}  {'RMS deg':>8}  {'largest deg':>11}  {'at phase':>8}  where"]
    for j, rms, big, ph in table:
        out.append(f"{j:>12}  {rms:8.2f}  {big:+11.2f}  {ph:8.3f}  {gait_phase_name(ph)}")
    return out


# The recipe of the gait optimised from the normative curves (docs/optimize.md): target order,
# period and the optimiser's settings. bench/bench_optimize.py runs it.
NORMATIVE_RECIPE = {"target_order": 12, "period": PAPER_PERIOD, "order": 16, "hat_order": 60, "hat_tilt_weight": 1.0,
                    "grf_template": typical_grf, "grf_weight": 300.0, "slip_weight": 10.0, "max_iter": 300}


# Stages 2 to 4 of the shipped normative gait, each started from the one before: 2 adds the
# realism terms stage 1 misses (a speed range, touchdown where the GRF template loads a foot, the
# fore-aft GRF template, a cap on the total vertical GRF, the vertical template at twice the
# weight, swing clearance over the middle 80 % of swing with a 1 mm margin); 3 adds stability
# inside the optimisation: every non-unit multiplier within 0.86 at P = 1500, D = 10 (a margin
# under the issue's 0.9 for the series' difference from the gait's own orbit, up to 0.02 at 1500
# in the runs of docs/optimize.md); 4 widens it into a band around 1500 — within 0.9 at 1700 too — and
# asks for the paper's instability at 700 (largest modulus beyond 1.02). Asked for all three at
# once from stage 2 (an exploratory run), the steps stalled before the bound at 1700 was met.
_REALISM_TERMS = {"speed": (1.12, 1.4), "touchdown_weight": 100.0, "fore_aft_template": typical_fore_aft_grf,
                  "fore_aft_weight": 1000.0, "total_grf_max": 1.35, "total_grf_weight": 1000.0, "grf_weight": 600.0,
                  "clearance": (0.011, 0.64, 0.96)}
# The shipped recipe's stability gradient, pinned so the recipe does not move with optimize's
# default: the adjoint (forward differences, the route the first shipped gait was found with,
# take 25 min for the same nine stages: docs/optimize.md, "Time").
_RECIPE_GRADIENT = "adjoint"
# Stages 8-9 need more than 60 iterations with the adjoint gradient (at 60 they stop on a gait
# missing propulsion and slip that does not return from the paper's start: docs/optimize.md).
_LAST_ITERATIONS = 150


def _normative_stages(gradient: str = _RECIPE_GRADIENT, last_iterations: int = _LAST_ITERATIONS) -> tuple:
    """The nine stages of the normative recipe with the stability terms' gradient ``gradient``
    and stages 8-9 allowed ``last_iterations``: the defaults are NORMATIVE_STAGES;
    ("differences", 60) the recipe the gait shipped before was found with
    (bench/optimize_recipe.py)."""
    band = dict(NORMATIVE_RECIPE, max_iter=60, multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86), (1700.0, PAPER_D, None, 0.9),
                                                                 (UNSTABLE_P, PAPER_D, 1.02, None)),
                stability_weight=1000.0, stability_gradient=gradient, **_REALISM_TERMS)
    # Stages 5 to 9, each from the stage before's gait (its orbit refitted), with stage 4's terms and
    # bounds: the two targets stage 4 misses, in small steps (asked for at once from stage 4, an
    # exploratory run, the humps rose to 1.56 BW and the cycle no longer returned from the paper's
    # start). 5-6: a cap on each foot's vertical GRF (1.22 BW at weight 3000, then 1.18 at 30000:
    # the template's mean square pays little for a short push-off peak); 7: the lift-off limit at
    # 0.85/c (the toe let go 3 mm deep, rising faster than 1/c: double support 6.4 %); 8: the limit
    # at 0.8/c with the double-support term (share 0.10), no slip at ten times the weight (the slower
    # lift-off slid the toe 4 mm), the bound at 1500 tightened to 0.8 and the transient growth at
    # 1500 bounded by 60 (the linear response of the twelve-target recipe of bench/optimize_realism.py
    # grew 1570-fold: docs/optimize.md); 9: no slip at 100 times (3.7 mm left).
    toe_off = dict(band, foot_grf_max=1.18, foot_grf_weight=30000.0, liftoff_weight=1000.0, from_orbit=True)
    double_support = dict(toe_off, liftoff_share=0.8, slip_weight=100.0, double_support=0.10, double_support_weight=100.0,
                          multiplier_bounds=((STABLE_P, PAPER_D, None, 0.8), (1700.0, PAPER_D, None, 0.9),
                                             (UNSTABLE_P, PAPER_D, 1.02, None)),
                          growth_bounds=((STABLE_P, PAPER_D, GROWTH_CYCLES, 60.0),))
    return (NORMATIVE_RECIPE,
            dict(NORMATIVE_RECIPE, max_iter=60, **_REALISM_TERMS),
            dict(NORMATIVE_RECIPE, max_iter=80, multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86),),
                 stability_weight=1000.0, stability_gradient=gradient, **_REALISM_TERMS),
            band,
            dict(band, foot_grf_max=1.22, foot_grf_weight=3000.0, from_orbit=True),
            dict(band, foot_grf_max=1.18, foot_grf_weight=30000.0, from_orbit=True),
            dict(toe_off, liftoff_share=0.85),
            dict(double_support, max_iter=last_iterations),
            dict(double_support, slip_weight=1000.0, max_iter=last_iterations))


NORMATIVE_STAGES = _normative_stages()


def normative_gait(model, path, stages=NORMATIVE_STAGES, **changes):
    """Optimise the gait nearest to the normative curves of ``path`` (the layout of
    flexgait.gait.NORMATIVE_DATA, gait.read_normative_csv) from the designed gait (or
    ``warm_start``), in ``stages`` (each a recipe of optimize's keywords plus ``period`` and
    ``target_order``, and ``from_orbit``: True to start from the stage before's gait — its
    constraint-model orbit refitted — rather than its series; each started from the one before;
    default NORMATIVE_STAGES, the shipped
    gait's; ``(NORMATIVE_RECIPE,)`` is its first stage alone). ``changes`` override or add
    optimize's keywords in every stage. Returns (OptimizedGait of the last stage — iterations
    and solve time summed, ``log`` each stage's report —, phase, angles) — the samples for
    departure_table."""
    from ..gait import read_normative_csv

    stages = tuple(stages)
    if not stages or not all(isinstance(st, dict) for st in stages):
        raise ValueError("stages must be a non-empty sequence of recipes (dicts of optimize's keywords)")
    phase, angles = read_normative_csv(path)
    warm = changes.pop("warm_start", None)
    source = (f"flexgait.optimize.normative_gait from {os.path.basename(str(path))}, {len(stages)} stage(s); "
              + "; ".join(f"stage {j}: " + ", ".join(f"{key}={_recipe_text(v)}" for key, v in sorted(dict(st, **changes).items()))
                          for j, st in enumerate(stages, 1)))
    done = []
    for stage in stages:
        recipe = dict(stage, **changes)
        target = target_from_samples(phase, angles, recipe.pop("period"), recipe.pop("target_order"), "normative",
                                     str(path))
        # the stage before: its series, or its gait (constraint-model orbit and x_r) refitted
        from_orbit = recipe.pop("from_orbit", False)
        start = (done[-1].reference if from_orbit else done[-1]) if done else warm
        done.append(optimize(model, target, name="normative", source=source, warm_start=start, **recipe))
    return _combine_stages(done, len(stages)), phase, angles


def _combine_stages(done: list, stages: int) -> OptimizedGait:
    """The last of a sequence of solves, each started from the one before, with the totals:
    iterations and solver time summed, ``log`` each stage's report."""
    last = done[-1]
    last.earlier_stages = done[:-1]
    last.log = [f"stage {k}/{stages}: " + line for k, r in enumerate(done, 1) for line in r.lines()]
    last.iterations, last.solve_time = sum(r.iterations for r in done), sum(r.solve_time for r in done)
    return last


def _recipe_text(v) -> str:
    return getattr(v, "__name__", None) or repr(v)


def walking_report(model, result: OptimizedGait, normative) -> list[str]:
    """An optimised gait with a converged orbit measured: measure_walking's lines, the realism
    targets met and missed, the full model's largest multiplier at P = STABLE_P and UNSTABLE_P
    (D = 10) on its own x_r, its transient growth at STABLE_P over GROWTH_CYCLES cycles, and
    whether it returns to x_r from the paper's start at STABLE_P
    (gait.return_from_papers_start, 10 cycles: a multiplier within 0.9 does not guarantee it,
    docs/optimize.md)."""
    from .. import floquet
    from ..experiments.returns import return_from_papers_start
    from ..gait.measures import measure_walking, realism_lines
    from ..protocol.paper import PAPERS_START_TILT

    m = measure_walking(model, result.reference, result.orbit, normative)
    cycle = reference_cycle(model, result.reference, result.orbit)
    back = return_from_papers_start(model, cycle, STABLE_P)
    fl = {P: floquet.floquet(model, cycle, P) for P in (STABLE_P, UNSTABLE_P)}
    growth = floquet.transient_growth(fl[STABLE_P], GROWTH_CYCLES)
    return m.lines() + realism_lines(m) + [
        f"full model, P = {P:g}, D = {PAPER_D:g}: max |multiplier| (x translation excluded) "
        f"{f.max_multiplier:.3f}" for P, f in fl.items()] + [
        f"full model, P = {STABLE_P:g}, D = {PAPER_D:g}: largest growth ||S^n||_2 over n = 1..{GROWTH_CYCLES} "
        f"{growth.max():.3g} (cycle {int(growth.argmax()) + 1}; floquet.transient_growth)",
        f"from the paper's start (theta + {PAPERS_START_TILT:g} rad), P = {STABLE_P:g}: {back.summary()}"]


def report_and_save(model, result: OptimizedGait, normative, output=None, indent: str = "") -> int:
    """Prints walking_report (each line after ``indent``) and writes the gait file to ``output``
    if given: 0; without a converged constraint-model orbit an error on stderr, nothing
    written: 1. What python -m flexgait.optimize and the optimisation benches end with."""
    import sys

    if result.orbit is None or not result.orbit.converged:
        print("error: no constraint-model orbit: nothing measured or written", file=sys.stderr)
        return 1
    for line in walking_report(model, result, normative):
        print(indent + line)
    if output:
        result.reference.save(output)
        print(f"{indent}wrote {output}")
    return 0


def main(argv=None) -> int:
    """python -m flexgait.optimize NORMATIVE.csv -o GAIT.json: the shipped normative gait's recipe
    (NORMATIVE_STAGES), each stage's report, the departure table, the measures against the
    realism targets and the full model's largest multiplier at P = 1500 and 700 (D = 10)."""
    import argparse
    import sys

    from ..core import make_model

    ap = argparse.ArgumentParser(prog="python -m flexgait.optimize",
                                 description="Optimise the gait nearest to the normative curves (NORMATIVE_STAGES).")
    ap.add_argument("normative", help="the normative CSV (the shipped one: python/flexgait/data/normative-sagittal-gait.csv, flexgait.gait.NORMATIVE_DATA)")
    ap.add_argument("-o", "--output", help="write the gait file here")
    ap.add_argument("--stages", type=int, default=len(NORMATIVE_STAGES),
                    help=f"run the first N of the {len(NORMATIVE_STAGES)} stages (1: tracking, GRF template, no slip)")
    ap.add_argument("--stability-gradient", choices=STABILITY_GRADIENTS, default=None,
                    help=f"the stability terms' gradient in every stage (default: the recipe's, {_RECIPE_GRADIENT!r})")
    args = ap.parse_args(argv)
    if not 1 <= args.stages <= len(NORMATIVE_STAGES):
        print(f"error: --stages must be in 1..{len(NORMATIVE_STAGES)}, got {args.stages}", file=sys.stderr)
        return 2
    model = make_model()
    try:
        t0 = time.perf_counter()
        changes = {} if args.stability_gradient is None else {"stability_gradient": args.stability_gradient}
        result, phase, angles = normative_gait(model, args.normative, NORMATIVE_STAGES[:args.stages], **changes)
    except (ValueError, FileNotFoundError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"{time.perf_counter() - t0:.1f} s in all")
    for line in result.log + departure_lines(departure_table(result.reference, phase, angles)):
        print(line)
    return report_and_save(model, result, args.normative, args.output)


if __name__ == "__main__":
    raise SystemExit(main())
