"""Measures of any walking reference on its constraint-model orbit: speed, stride, contact
timing, double support, swing clearance, stance slip, ground reaction forces and the RMS from
normative curves (the designed gait's criteria, docs/designed_gait.md, and the realism targets of
docs/optimize.md). They read only the reference and its orbit, however the gait was made
(designed by flexgait.design, fitted to data, optimised, or from a file).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core

__all__ = ["WalkingMeasures", "measure_walking", "feet_loaded", "mask_intervals", "REALISM_TARGETS", "realism_checks", "realism_lines"]

_DEG = np.pi / 180.0
# of body weight: a contact point carrying less is unloaded (the compliant contact never gives
# exactly zero while a point grazes the ground)
_LOADED_SHARE = 1e-3


def feet_loaded(model, q, qd) -> np.ndarray:
    """Whether each foot carries load, (N, 2) booleans (left, right) for N states (q, qd in rows):
    a foot is loaded when one of its contact points carries more than _LOADED_SHARE of body
    weight. The one rule for double support: measure_walking's share, the intermittent study's
    double-support phases and the figures' grey bands all read it."""
    try:
        q, qd = np.atleast_2d(np.asarray(q, float)), np.atleast_2d(np.asarray(qd, float))
    except (TypeError, ValueError):
        raise TypeError("q and qd must be arrays of numbers, (9,) or (N, 9)") from None
    F = _core.contact_forces(model, q, qd)[:, :, 1]
    return _feet(_points_loaded(F, model.body_weight))


def mask_intervals(t, mask, end=None) -> list[tuple[float, float]]:
    """(start, end) of each run of True in ``mask`` over the samples ``t``: a run starts at its
    first sample and ends at the first sample after it; one still open at the last sample ends
    at ``end`` (default t[-1]). The one rule for turning sampled contact into intervals (the
    figures' grey bands, the intermittent study's double-support phases)."""
    t, mask = np.asarray(t, float), np.asarray(mask, bool)
    edges = np.flatnonzero(np.diff(np.r_[False, mask, False].astype(np.int8)))
    ends = np.append(t, t[-1] if end is None else end)
    return [(float(t[a]), float(ends[b])) for a, b in zip(edges[::2], edges[1::2])]


def _points_loaded(F_vertical: np.ndarray, body_weight: float) -> np.ndarray:
    """(N, 4) vertical forces (heel_left, toe_left, heel_right, toe_right) -> which carry load."""
    return F_vertical > _LOADED_SHARE * body_weight


def _feet(points: np.ndarray) -> np.ndarray:
    """(N, 4) loaded points -> (N, 2) loaded feet (left, right): a foot by any of its points."""
    return np.stack([points[:, :2].any(axis=1), points[:, 2:].any(axis=1)], axis=1)


# the part of the swing over which clearance counts: the middle 80 %, leaving out toe-off and
# the approach to heel contact, where the foot is meant to be at the ground
_SWING_MIDDLE = (0.1, 0.9)
# phase windows of the stance foot's two GRF humps: loading response before 0.25, push-off
# from 0.25 to 0.6 (toe-off is near 0.6 at 10 % double support per step)
_FIRST_HUMP_END, _SECOND_HUMP_END = 0.25, 0.6
# Perry's mid-stance to heel-off, where the stance knee is measured (phase, cycles)
_STANCE_KNEE_WINDOW = (0.12, 0.31)

# The realism targets of a walking gait (issue 15; docs/optimize.md), each (low, high)
# in the unit of its measure (None: no bound on that side). One table: the bench, the tests and
# the docs read it.
REALISM_TARGETS = {
    "rms_deg": (None, 5.0),                 # RMS from the normative curves, each of ankle, knee, hip
    "stance_knee_deg": (None, 20.0),        # largest stance knee flexion, mid-stance to heel-off
    "grf_hump_bw": (1.05, 1.25),            # each of the stance foot's two vertical GRF humps
    "grf_valley_bw": (0.65, 0.85),          # the valley between them
    "max_grf_bw": (None, 1.5),              # largest total vertical GRF (no spike)
    "fore_aft_peak_bw": (0.1, 0.25),        # braking and propulsion peaks of the fore-aft GRF
    "fore_aft_crossings": (1, 1),           # sign changes of the fore-aft GRF in single support
    "com_excursion_m": (0.025, 0.05),       # HAT CoM vertical excursion, peak to peak
    "speed_m_s": (1.1, 1.4),
    "double_support": (0.08, 0.12),         # share of the cycle per step
    "stance_slip_m": (None, 2e-3),
    "swing_clearance_m": (1e-2, None),
}


@dataclass
class WalkingMeasures:
    """What the default-gait criteria ask of a walking reference, measured on one period of
    its constraint-model orbit (docs/designed_gait.md). Phases in cycles, lengths in m."""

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
    stance_knee_deg: tuple = ()  # (least, largest) left knee flexion from mid-stance to heel-off
    com_excursion: float = float("nan")  # HAT CoM vertical excursion, peak to peak (m)
    fore_aft_peaks: tuple = ()  # (braking, propulsion) peaks of the left foot's fore-aft GRF / BW
    fore_aft_crossings: int = -1  # its sign changes while the right foot is off the ground
    # share of the cycle each contact point (CONTACT_POINTS' order) carries load
    loaded_share: tuple = ()

    def warnings(self) -> list[str]:
        """What a walking gait should not do, in words: a contact point that never carries load
        (a toe walk, or a heel walk: most often an ankle angle's offset or sign)."""
        out = []
        for name, share in zip(_core.CONTACT_POINTS, self.loaded_share):
            if share == 0.0:
                other = "toe" if name.startswith("heel") else "heel"
                out.append(f"the {name.replace('_', ' ')} never carries load over the cycle (a walk on the {other} "
                           "alone): check the ankle angles' sign and offset (docs/model.md, 'Coordinates and sign "
                           "conventions')")
        return out

    def lines(self) -> list[str]:
        p = self.grf_peaks
        out = [f"speed {self.speed:.3f} m/s (stride {self.stride:.3f} m)",
               f"left heel contact at phase {self.left_heel_contact_phase:+.4f}",
               f"double support {100 * self.double_support:.1f} % of the cycle per step",
               f"swing clearance (middle 80 % of swing) {1e3 * self.min_swing_clearance:.1f} mm",
               f"stance slip (largest travel of a loaded point) {1e3 * self.stance_slip:.1f} mm",
               f"vertical GRF of the stance foot: peaks {p[0]:.2f} and {p[2]:.2f} BW, valley {p[1]:.2f} BW; "
               f"largest total {self.max_grf:.2f} BW"]
        if self.stance_knee_deg:
            out.append(f"stance knee (phase {_STANCE_KNEE_WINDOW[0]}-{_STANCE_KNEE_WINDOW[1]}) "
                       f"{self.stance_knee_deg[0]:.1f} to {self.stance_knee_deg[1]:.1f} deg; HAT CoM vertical "
                       f"excursion {100 * self.com_excursion:.2f} cm peak to peak")
        if self.fore_aft_peaks:
            out.append(f"fore-aft GRF of the stance foot: braking peak {self.fore_aft_peaks[0]:.3f} BW, propulsion "
                       f"peak {self.fore_aft_peaks[1]:.3f} BW, {self.fore_aft_crossings} sign change(s) in single "
                       "support")
        if self.rms_vs_normative_deg:
            out.append("RMS from the normative curves: " + ", ".join(
                f"{k} {v:.1f} deg" for k, v in self.rms_vs_normative_deg.items()))
        if self.constraint_multipliers:
            out.append("constraint-model |multipliers|: " + ", ".join(f"{m:.3g}" for m in self.constraint_multipliers))
        return out


def measure_walking(model, reference, orbit, normative: str | None = None, samples: int = 2000) -> WalkingMeasures:
    """Measures a walking reference on its constraint-model orbit (``orbit`` from
    flexgait.gait.constraint_orbit); ``normative``: path of the shared normative CSV."""
    from ..core import simulate
    from .._core import ConstraintModelLaw
    from .files import read_normative_csv

    if not orbit.converged:
        raise ValueError(f"measure_walking needs a converged orbit: {orbit.message}")
    T = reference.period
    t = np.linspace(0.0, T, samples, endpoint=False)
    r = simulate(model, orbit.x0, (0.0, T), ConstraintModelLaw(model, reference), "cvode", rtol=1e-10, atol=1e-12,
                 t_eval=t)
    if r.status != "success":
        raise RuntimeError(f"the constraint model did not complete its period: {r.message}")
    F2 = np.array([_core.contact_forces(model, x[:9], x[9:]) for x in r.x])  # (N, 4, 2)
    F = F2[:, :, 1]  # (N, 4) vertical
    pts = np.array([_core.contact_points(model, x[:9], x[9:])[0] for x in r.x])  # (N, 4, 2)
    bw = model.body_weight
    loaded = _points_loaded(F, bw)
    feet = _feet(loaded)
    left, right = feet[:, 0], feet[:, 1]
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
    q = np.asarray(r.x)[:, :9]
    knee = np.degrees(q[(u >= _STANCE_KNEE_WINDOW[0]) & (u <= _STANCE_KNEE_WINDOW[1]), 4])
    fx = F2[:, :2, 0].sum(axis=1) / bw
    sign = np.sign(fx[left & ~right])
    crossings = int(np.count_nonzero(np.diff(sign[sign != 0]) != 0))
    return WalkingMeasures(float(orbit.speed), float(orbit.stride), heel_phase, ds, clearance, slip,
                           (float(first), float(valley), float(second)), float(F.sum(axis=1).max() / bw), rms, mult,
                           (float(knee.min()), float(knee.max())), float(np.ptp(q[:, 2])),
                           (float(-fx.min()), float(fx.max())), crossings, tuple(float(s) for s in loaded.mean(axis=0)))


def realism_checks(m: WalkingMeasures) -> list[tuple[str, str, bool]]:
    """Each REALISM_TARGETS entry on measures ``m``: (target, measured value, met)."""

    def inside(v, key):
        lo, hi = REALISM_TARGETS[key]
        return bool(np.isfinite(v) and (lo is None or v >= lo) and (hi is None or v <= hi))

    def bounds(key, scale=1.0, unit=""):
        lo, hi = REALISM_TARGETS[key]
        if lo is not None and hi is not None:
            return f"{lo * scale:g}-{hi * scale:g}{unit}" if lo != hi else f"{lo * scale:g}{unit}"
        return (f"<= {hi * scale:g}{unit}" if lo is None else f">= {lo * scale:g}{unit}")

    p = m.grf_peaks
    out = []
    if m.rms_vs_normative_deg:
        out.append((f"RMS from the normative curves {bounds('rms_deg', unit=' deg')}",
                    ", ".join(f"{v:.1f}" for v in m.rms_vs_normative_deg.values()) + " deg",
                    all(inside(v, "rms_deg") for v in m.rms_vs_normative_deg.values())))
    out += [(f"stance knee {bounds('stance_knee_deg', unit=' deg')}", f"{m.stance_knee_deg[1]:.1f} deg",
             inside(m.stance_knee_deg[1], "stance_knee_deg")),
            (f"vertical GRF humps {bounds('grf_hump_bw', unit=' BW')}", f"{p[0]:.2f}, {p[2]:.2f} BW",
             inside(p[0], "grf_hump_bw") and inside(p[2], "grf_hump_bw")),
            (f"vertical GRF valley {bounds('grf_valley_bw', unit=' BW')}", f"{p[1]:.2f} BW", inside(p[1], "grf_valley_bw")),
            (f"largest total vertical GRF {bounds('max_grf_bw', unit=' BW')}", f"{m.max_grf:.2f} BW",
             inside(m.max_grf, "max_grf_bw")),
            (f"fore-aft GRF peaks {bounds('fore_aft_peak_bw', unit=' BW')}",
             f"{m.fore_aft_peaks[0]:.2f}, {m.fore_aft_peaks[1]:.2f} BW",
             all(inside(v, "fore_aft_peak_bw") for v in m.fore_aft_peaks)),
            (f"fore-aft sign changes in single support {bounds('fore_aft_crossings')}", f"{m.fore_aft_crossings}",
             inside(m.fore_aft_crossings, "fore_aft_crossings")),
            (f"HAT CoM excursion {bounds('com_excursion_m', 100, ' cm')}", f"{100 * m.com_excursion:.2f} cm",
             inside(m.com_excursion, "com_excursion_m")),
            (f"speed {bounds('speed_m_s', unit=' m/s')}", f"{m.speed:.3f} m/s", inside(m.speed, "speed_m_s")),
            (f"double support {bounds('double_support', 100, ' %')}", f"{100 * m.double_support:.1f} %",
             inside(m.double_support, "double_support")),
            (f"stance slip {bounds('stance_slip_m', 1e3, ' mm')}", f"{1e3 * m.stance_slip:.1f} mm",
             inside(m.stance_slip, "stance_slip_m")),
            (f"swing clearance {bounds('swing_clearance_m', 1e3, ' mm')}", f"{1e3 * m.min_swing_clearance:.1f} mm",
             inside(m.min_swing_clearance, "swing_clearance_m"))]
    return out


def realism_lines(m: WalkingMeasures) -> list[str]:
    """realism_checks as printed lines ("met " or "MISS", target: value), and the count met."""
    checks = realism_checks(m)
    return ([f"{'met ' if met else 'MISS'}  {target}: {value}" for target, value, met in checks]
            + [f"{sum(met for _, _, met in checks)} of {len(checks)} realism targets met"])
