"""Stability inside the optimisation: the full model's Floquet multipliers and transient growth
along a candidate's own motion, as hinge residuals of the Gauss-Newton solver, with their
gradient by the adjoint of the gain-affine fast path (or forward differences).

The candidate's x_r is its series (joints and HAT) sampled on a grid and fed forward its own
inverse dynamics (``_core.sampled_monodromies``), so no orbit search is needed per evaluation;
docs/optimize.md, "Stability inside the optimisation", derives the adjoint."""

from __future__ import annotations

import time

import numpy as np

from ... import _core
from ...core.names import NOT_X
from ...floquet.growth import transient_growth
from ...protocol.paper import PAPER_D, STABLE_P

__all__ = ["Stability", "STABILITY_STEPS", "STABILITY_GRADIENTS", "STABLE_AT_1500", "GROWTH_CYCLES", "SMOOTHING",
           "trapezoidal_steps", "trace_weights"]

# Intervals of the stability term's grid over one period: its largest multiplier is within ~1e-3 of
# the 2000-interval grid's on the normative gait (bench/bench_optimize.py --stability), at half the cost.
STABILITY_STEPS = 1000
# How the stability terms' gradient is formed (the option stability_gradient; the first is the default).
STABILITY_GRADIENTS = ("adjoint", "differences")
# The stability criterion at the paper's stable gains: every non-unit multiplier within 0.9.
STABLE_AT_1500 = ((STABLE_P, PAPER_D, None, 0.9),)
# Cycles over which a growth bound given by its height alone (fit-gait --growth-bound HIGH) bounds
# the amplification of a perturbation, and over which walking_report measures it: the realism
# recipe's linear response from the paper's start peaked at the sixth (docs/optimize.md,
# "Transient growth and the basin").
GROWTH_CYCLES = 10
# Width eps of the stability term's smoothed hinge s(c) = (c + sqrt(c^2 + eps^2)) / 2 (modulus):
# at the bound s = eps / 2, 0.01 below it s = 4e-4.
SMOOTHING = 0.002


def trapezoidal_steps(A: np.ndarray, a: float):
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


def trace_weights(Q: np.ndarray, M, Linv, pre, suf, a: float) -> np.ndarray:
    """W (K + 1, 18, 18) with tr(Q dPhi) = sum_j tr(W_j dA_j) (Q a matrix, or a pair (b, c) for
    the rank-one outer(b, c)) for Phi = M_{K-1} ... M_0, the
    trapezoidal product of trapezoidal_steps: dM_k = L_k^-1 a (dA_k + dA_{k+1} M_k), so grid point j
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
    fine, coarse = trapezoidal_steps(A, a), trapezoidal_steps(A[::2], 2.0 * a)
    phi = (4.0 * fine[0][-1] @ fine[2][-1] - coarse[0][-1] @ coarse[2][-1]) / 3.0
    out = []
    for Q in Qs(phi):
        W = 4.0 * trace_weights(Q, *fine, a) / 3.0
        W[::2] -= trace_weights(Q, *coarse, 2.0 * a) / 3.0
        out.append(np.swapaxes(W[:, :, 9:], 1, 2))  # G_j[m, c] = W_j[c, 9 + m]
    return phi, out


def _reduced(Phi: np.ndarray) -> np.ndarray:
    return Phi[np.ix_(NOT_X, NOT_X)]


def _embed(M17: np.ndarray) -> np.ndarray:
    Q = np.zeros((18, 18), dtype=M17.dtype)
    Q[np.ix_(NOT_X, NOT_X)] = M17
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
        bv[NOT_X], cv[NOT_X] = V[:, j] * (np.conj(mu[j]) / abs(mu[j])), Vinv[j]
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


class Stability:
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

    def __init__(self, model, basis, bounds: list, weight: float, steps: int, free: np.ndarray,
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

    def constraints(self, phi: np.ndarray) -> np.ndarray:
        """The constraints c <= 0 of the bounds: monodromies (..., n_gains, 18, 18) -> c (..., rows)."""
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

    def forget(self) -> None:
        """Drop the kept constraint values (a benchmark's repeated gradients at one point)."""
        self._values = (None, None)

    def monodromies(self, p: np.ndarray, directions=None) -> np.ndarray:
        """The fast path's monodromies (1 + len(directions), n_gains, 18, 18) of the series at p
        and, with ``directions``, at p plus step h along each free coefficient's column."""
        t0 = time.perf_counter()
        d = np.empty((0, len(self.t), 3)) if directions is None else directions
        out = _core.sampled_monodromies(self.model, self.period, self.samples(p), self.gains, d,
                                        [] if directions is None else list(map(int, self.coord)), self.h)
        self.time += time.perf_counter() - t0
        return out

    def constraint_values(self, p: np.ndarray) -> np.ndarray:
        """c (rows,) at the unknowns p, the last point's kept."""
        if self._values[0] is None or not np.array_equal(self._values[0], p):
            self.evaluations += 1
            self._values = (p.copy(), self.constraints(self.monodromies(p)[0]))
        return self._values[1]

    def values(self, p: np.ndarray) -> np.ndarray:
        c, e = self.constraint_values(p), SMOOTHING
        return self.sw * 0.5 * (c + np.sqrt(c * c + e * e))

    def jacobian(self, p: np.ndarray, n: int) -> np.ndarray:
        """The hinges' Jacobian (rows, n): s'(c) times the constraints' (by the adjoint or
        forward differences, ``gradient``), for the constraints above -10 eps (below, s' <
        0.0025: taken as 0)."""
        c, e = self.constraint_values(p), SMOOTHING
        J = np.zeros((self.rows, n))
        near = c > -10.0 * e
        if not np.any(near):
            return J  # every hinge far below its bound: no differences needed
        self.gradients += 1
        ds = 0.5 * (1.0 + c / np.sqrt(c * c + e * e))
        if self.gradient == "adjoint":
            dc = self.adjoint_jacobian(p, near)
        else:
            cc = self.constraints(self.monodromies(p, self.directions))
            dc = ((cc[1:] - cc[:1]) / self.h).T
        J[:, self.free] = np.where(near[:, None], ds[:, None] * dc, 0.0)
        return self.sw * J

    def _rows(self):
        """Per constraint row (the order of constraints): (gain set index, kind, k, sign) with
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
        moduli, growth = self._measures(self.monodromies(p)[0])
        return ([((P, D, lo, hi), float(moduli[i, 0])) for i, (P, D, lo, hi) in enumerate(self.bounds)],
                [((P, D, n, hi), float(growth[i, :n].max())) for i, (P, D, n, hi) in enumerate(self.growth)])


