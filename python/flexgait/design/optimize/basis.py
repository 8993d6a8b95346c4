"""The spectral basis of the transcription: every coordinate a Fourier series of period T, x
with a linear drift v t (the walking speed), so the motion is periodic up to the forward shift
by construction. The unknowns p are the series' coefficients (per coordinate: constant, cosines,
sines) and v, in the order of ``layout``."""

from __future__ import annotations

import numpy as np

__all__ = ["Basis"]


class Basis:
    """The linear map from the unknowns to q, q', q'' at given times: the HAT theta, x, y of
    order ``hat_order``, the six joints of order ``order``, then v (m/s)."""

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
        """Coordinate c's own columns of the basis at times t (s): value, rate and acceleration,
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


def unknowns(order: int, hat_order: int) -> int:
    """The number of unknowns of a basis of these orders (x's constant, fixed at 0, included)."""
    return 3 * (2 * hat_order + 1) + 6 * (2 * order + 1) + 1
