"""The curves the optimiser tracks: targets from joint-angle samples (checked finite, one cycle
and periodic), read at the problem's phases, and blended between two gaits for continuation."""

from __future__ import annotations

import numpy as np

from ...core.checks import count, number
from ...gait import JointReference, fit_fourier, fit_reference

__all__ = ["target_from_samples", "target_values", "blend", "TRACKING_SAMPLES", "DEG"]

DEG = np.pi / 180.0
# Samples per period at which the tracking term compares the joints with the target curves.
TRACKING_SAMPLES = 200
# Wrap-around test of target_from_samples: the jump from the last sample to the first may be
# at most this many times the largest step between neighbouring samples, plus _WRAP_SLACK rad.
_WRAP_FACTOR, _WRAP_SLACK = 3.0, 2.0 * DEG


def target_from_samples(phase, angles: dict, period: float, order: int = 12, name: str = "", source: str = ""):
    """Target curves for ``optimize`` from joint-angle samples (rad) at ``phase`` (cycles in
    [0, 1)), period in s: checks that they are finite, one cycle and periodic (the jump from the
    last sample back to the first no larger than 3 times the curve's own largest step + 2 deg),
    then ``gait.fit_reference`` at ``order``."""
    if not isinstance(angles, dict):
        raise TypeError(f"angles must be a dict of joint name -> samples (rad), got {type(angles).__name__}")
    try:
        ph = np.asarray(phase, float)
    except (TypeError, ValueError):
        raise TypeError("phase must be an array of numbers") from None
    order = count(order, "order", 0)
    if ph.ndim != 1 or len(ph) < 2 * order + 1:
        raise ValueError(f"phase: need at least {2 * order + 1} samples for order {order}, got shape {ph.shape}")
    if not np.all(np.isfinite(ph)) or np.any(ph < 0) or np.any(ph >= 1) or np.any(np.diff(ph) <= 0):
        raise ValueError("phase must be finite, increasing and in [0, 1) (one cycle, without the closing sample)")
    number(period, "period", 0.0, strict=True)
    for j, y in angles.items():
        y = np.asarray(y, float)
        if y.shape != ph.shape:
            raise ValueError(f"angles['{j}'] has shape {y.shape}, phase {ph.shape}: one angle per phase")
        if not np.all(np.isfinite(y)):
            raise ValueError(f"angles['{j}'] has a non-finite sample at phase {ph[~np.isfinite(y)][0]:.3f}")
        step = np.abs(np.diff(y)).max()
        wrap = abs(y[0] - y[-1])
        if wrap > _WRAP_FACTOR * step + _WRAP_SLACK:
            raise ValueError(f"angles['{j}'] is not periodic: it jumps {wrap / DEG:.1f} deg from the last sample "
                             f"(phase {ph[-1]:.3f}) back to the first, its largest step is {step / DEG:.1f} deg")
    return fit_reference(ph, angles, period, order, name, source)


def target_values(target: JointReference, period: float, t: np.ndarray) -> np.ndarray:
    """The target's joint angles (rad, (N, 6)) at times t (s) of a problem of period T: a
    target of another period is read at the same phases."""
    return np.asarray(target.evaluate(t / period * target.period)[0])


def blend(a: JointReference, b: JointReference, s: float, period: float, order: int) -> JointReference:
    """Joint curves (1 - s) a + s b (each read at the same phases), fitted at ``order``."""
    u = np.arange(TRACKING_SAMPLES) / TRACKING_SAMPLES
    qa = np.asarray(a.evaluate(u * a.period)[0])
    qb = np.asarray(b.evaluate(u * b.period)[0])
    q = (1.0 - s) * qa + s * qb
    return JointReference(period, [fit_fourier(u * period, q[:, j], period, order) for j in range(6)])
