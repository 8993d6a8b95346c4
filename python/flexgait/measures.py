"""Measures of any walking reference on its constraint-model orbit: speed, stride, contact
timing, double support, swing clearance, stance slip, ground reaction forces and the RMS from
normative curves (the default-gait criteria of docs/default_gait.md). They read only the
reference and its orbit, however the gait was made (designed by flexgait.design, fitted to
data, or from a file).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core

__all__ = ["WalkingMeasures", "measure_walking"]

_DEG = np.pi / 180.0
# of body weight: a contact point carrying less is unloaded (the compliant contact never gives
# exactly zero while a point grazes the ground)
_LOADED_SHARE = 1e-3
# the part of the swing over which clearance counts: the middle 80 %, leaving out toe-off and
# the approach to heel contact, where the foot is meant to be at the ground
_SWING_MIDDLE = (0.1, 0.9)
# phase windows of the stance foot's two GRF humps: loading response before 0.25, push-off
# from 0.25 to 0.6 (toe-off is near 0.6 at 10 % double support per step)
_FIRST_HUMP_END, _SECOND_HUMP_END = 0.25, 0.6


@dataclass
class WalkingMeasures:
    """What the default-gait criteria ask of a walking reference, measured on one period of
    its constraint-model orbit (docs/default_gait.md). Phases in cycles, lengths in m."""

    speed: float  # m/s
    stride: float  # m
    left_heel_contact_phase: float  # of the touchdown nearest phase 0 (want 0)
    double_support: float  # share of the cycle per step with both feet loaded
    min_swing_clearance: float  # lowest heel or toe over the middle 80 % of the left swing
    stance_slip: float  # largest horizontal travel of a loaded left contact point
    grf_peaks: tuple  # (first peak, valley, second peak) of the vertical GRF of the left foot / BW
    max_grf: float  # largest total vertical GRF / BW
    rms_vs_normative_deg: dict = None  # per joint, if normative curves were given
    constraint_multipliers: tuple = ()

    def lines(self) -> list[str]:
        p = self.grf_peaks
        out = [f"speed {self.speed:.3f} m/s (stride {self.stride:.3f} m)",
               f"left heel contact at phase {self.left_heel_contact_phase:+.4f}",
               f"double support {100 * self.double_support:.1f} % of the cycle per step",
               f"swing clearance (middle 80 % of swing) {1e3 * self.min_swing_clearance:.1f} mm",
               f"stance slip (largest travel of a loaded point) {1e3 * self.stance_slip:.1f} mm",
               f"vertical GRF of the stance foot: peaks {p[0]:.2f} and {p[2]:.2f} BW, valley {p[1]:.2f} BW; "
               f"largest total {self.max_grf:.2f} BW"]
        if self.rms_vs_normative_deg:
            out.append("RMS from the normative curves: " + ", ".join(
                f"{k} {v:.1f} deg" for k, v in self.rms_vs_normative_deg.items()))
        if self.constraint_multipliers:
            out.append("constraint-model |multipliers|: " + ", ".join(f"{m:.3g}" for m in self.constraint_multipliers))
        return out


def measure_walking(model, reference, orbit, normative: str | None = None, samples: int = 2000) -> WalkingMeasures:
    """Measures a walking reference on its constraint-model orbit (``orbit`` from
    flexgait.gait.constraint_orbit); ``normative``: path of the shared normative CSV."""
    from . import simulate
    from .gait import ConstraintModelLaw, read_normative_csv

    if not orbit.converged:
        raise ValueError(f"measure_walking needs a converged orbit: {orbit.message}")
    T = reference.period
    t = np.linspace(0.0, T, samples, endpoint=False)
    r = simulate(model, orbit.x0, (0.0, T), ConstraintModelLaw(model, reference), "cvode", rtol=1e-10, atol=1e-12,
                 t_eval=t)
    if r.status != "success":
        raise RuntimeError(f"the constraint model did not complete its period: {r.message}")
    F = np.array([_core.contact_forces(model, x[:9], x[9:]) for x in r.x])[:, :, 1]  # (N, 4) vertical
    pts = np.array([_core.contact_points(model, x[:9], x[9:])[0] for x in r.x])  # (N, 4, 2)
    bw = model.body_weight
    loaded = F > _LOADED_SHARE * bw
    left, right = loaded[:, :2].any(axis=1), loaded[:, 2:].any(axis=1)
    ds = float(np.mean(left & right)) / 2.0
    hs = r.event_times("touchdown", point="heel_left")
    ph = ((hs / T + 0.5) % 1.0) - 0.5
    heel_phase = float(ph[np.argmin(np.abs(ph))]) if len(ph) else float("nan")
    # Left swing: the longest run (around the cycle) of samples where the left foot carries
    # nothing; its middle 80 %.
    clearance = float("nan")
    free = ~left
    if free.any() and not free.all():
        k0 = int(np.argmax(~free))  # a loaded sample: start the scan there, so no run wraps
        roll = np.roll(free, -k0)
        edges = np.flatnonzero(np.diff(np.r_[0, roll.astype(int), 0]))
        starts, ends = edges[::2], edges[1::2]
        j = int(np.argmax(ends - starts))
        lo = starts[j] + int(_SWING_MIDDLE[0] * (ends[j] - starts[j]))
        hi = starts[j] + int(_SWING_MIDDLE[1] * (ends[j] - starts[j]))
        idx = (np.arange(lo, hi) + k0) % samples
        clearance = float(pts[idx][:, :2, 1].min())
    slip = 0.0
    for i in range(2):
        on = loaded[:, i]
        if on.any():
            # each loaded run's horizontal travel of the point
            runs = np.split(np.flatnonzero(on), np.flatnonzero(np.diff(np.flatnonzero(on)) > 1) + 1)
            for run in runs:
                slip = max(slip, float(np.ptp(pts[run, i, 0])))
    fl = F[:, :2].sum(axis=1) / bw
    u = t / T
    early, late = u < _FIRST_HUMP_END, (u >= _FIRST_HUMP_END) & (u < _SECOND_HUMP_END)
    first, second = fl[early].max(), fl[late].max()
    i1, i2 = np.argmax(np.where(early, fl, -1)), np.argmax(np.where(late, fl, -1))
    valley = fl[min(i1, i2):max(i1, i2) + 1].min()
    rms = None
    if normative:
        phase, ang = read_normative_csv(normative)
        q, _, _ = reference.evaluate(phase * T)
        rms = {j: float(np.sqrt(np.mean((q[:, k] - ang[j]) ** 2)) / _DEG)
               for k, j in enumerate(("ankle_left", "knee_left", "hip_left"))}
    mult = tuple(sorted((abs(m) for m in orbit.multipliers), reverse=True))
    return WalkingMeasures(float(orbit.speed), float(orbit.stride), heel_phase, ds, clearance, slip,
                           (float(first), float(valley), float(second)), float(F.sum(axis=1).max() / bw), rms, mult)
