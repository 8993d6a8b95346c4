"""Ground-frame design of a walking gait for the seven-link body (docs/designed_gait.md).

Stance is designed where walking is easy to state, in the ground frame, and its joint angles
come out of inverse kinematics; swing, where it is easy to state, in joint space:

1. Stance feet. Each foot lands on its heel with its sole pitched ``heel_strike_pitch_deg``
   toe up, rolls about the heel until its toe touches at ``foot_flat`` (heel rocker), stays
   flat and still, lifts its heel at ``heel_off`` and rolls about the toe (toe rocker) to
   ``toe_off_pitch_deg`` at toe-off. Left heel contact is phase 0; the right foot does the same
   half a period later and one step ahead. Double support lasts ``double_support`` of the
   cycle per step, so toe-off is at 0.5 + double_support. Every loaded point sits at the depth
   at which the contact law carries its share of the load (the lever rule on the designed ZMP
   between the loaded points, ``_Depths``): a point touches down and lifts off unloaded, and
   the load passes from heel to toe and from foot to foot without an impact.
2. HAT. Leaning forward by ``hat_lean_deg``. Its hip bobs by ``hip_bob`` m twice per cycle,
   lowest at ``hip_low_phase``, as high as the stance legs reach with every stance knee at
   least ``min_stance_knee_deg`` flexed. Its horizontal path is solved so that the whole
   body's zero-moment point travels from heel to toe under the stance foot and from the
   trailing toe to the leading heel in double support: a cart-table (linear inverted pendulum)
   correction in the Fourier domain, x_k += dp_k / (1 + (h/g)(k Omega)^2), iterated on the
   multibody ZMP of the whole design (inverse dynamics of all seven links).
3. Swing legs. The ankle's path is planned relative to the moving hip (x) and lifted by
   ``swing_lift`` m at ``swing_lift_phase`` (y), meeting the stance motion in value and rate at
   toe-off and heel contact; inverse kinematics gives hip and knee; the ankle joint goes by a
   quintic in joint space to ``swing_ankle_deg`` at mid-swing.
4. Periodic series of ``order`` fitted to the six angles (fit_reference).

Positions in m, angles of the design in degrees (as written in the docs), phases as fractions
of the cycle, everything else SI. ``design_gait`` returns the designed motion;
``design_reference`` the fitted JointReference and the HAT state at phase 0 for the
constraint model's orbit search. The walking measures of any gait are in
flexgait.gait.measures; the command is ``flexgait design-gait``.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, fields

import numpy as np

from .. import _core
from .._core import JOINTS, PAPER_PERIOD
from ..gait.reference import fit_reference

__all__ = ["GaitDesign", "DesignedGait", "design_gait", "design_reference"]

_DEG = np.pi / 180.0

# Numerical choices of the designer (none is a design input; changing any changes the shipped
# coefficients, which test_design.py pins to 1e-9).
# exponent of the mid-swing ankle bump s^a (1 - s)^b: with a >= 3 it leaves the swing ankle's
# quintic with value, rate and acceleration unchanged at toe-off and heel contact
_BUMP_EXPONENT = 3.0
# samples of a stance foot's phase [0, toe_off] on which its point loads and depths are solved:
# several times the design's 1024 per cycle, so the depths interpolated at the design samples
# follow the load transfer of double support (0.1 cycle) smoothly
_DEPTH_GRID = 4000
# difference step for the depths' one-sided rates, in depth-grid intervals: wider than one so
# the second difference sees the depth's curvature, not the kinks of the linear interpolation
_DEPTH_RATE_INTERVALS = 2.0
# Newton on the contact law k x^3 (1 + c (x - prev)/dt) = F per sample: it converges in a few
# steps from above the root; the tolerance (m) is rounding level on depths of mm
_DEPTH_NEWTON_ITERATIONS = 50
_DEPTH_NEWTON_TOL = 1e-15
# least knee flexion (deg) with which the swing leg (of the previous pass) must reach its ankle
# when the hip height is set: keeps the swing knee off the straight-leg singularity of the
# inverse kinematics, where its angle and rate jump
_SWING_MIN_KNEE_DEG = 2.0
# phase at which the first guess of the hip's path is over the stance ankle (the heel lands at
# x = 0, the ankle heel_offset ahead): mid-stance, between foot flat (0.12) and heel-off (0.40)
_HIP_OVER_ANKLE_PHASE = 0.3
# largest ZMP error (m) corrected in one iteration: the first guess's error is large and the
# cart-table model is linear, so an unclipped first step could move the hip beyond the legs' reach
_ZMP_ERROR_CLIP = 0.05
# share of the cart-table correction applied per iteration: the cart-table (linear inverted
# pendulum) model only approximates the seven-link ZMP, so full steps can overshoot
_ZMP_RELAXATION = 0.6
# height (m) by which the body is lifted for the inverse dynamics of the ZMP: clear of the
# ground (the designed depths are mm), so no contact force enters
_ZMP_LIFT = 0.1
# phase step of the central differences that match the swing's ends to the stance motion
# (value and rate at toe-off and heel contact); the stance motion is smooth across them
_JUNCTION_STEP = 1e-4


def _input(default, unit: str, doc: str):
    """A design input with its unit and meaning: ``flexgait design-gait`` makes its settings
    (``design.<name>``, --help, the docs table) from these, so each input is declared here only."""
    return field(default=default, metadata={"unit": unit, "doc": doc})


@dataclass(frozen=True)
class GaitDesign:
    """The documented inputs of a gait design (lengths m, angles degrees, phases in cycles,
    phase 0 = left heel contact)."""

    period: float = _input(PAPER_PERIOD, "s", "gait period (the paper's)")
    step_length: float = _input(0.63, "m", "heel to heel; stride = 2 steps, speed = stride / period")
    double_support: float = _input(0.10, "cycle", "double support, per step")
    heel_strike_pitch_deg: float = _input(20.0, "deg", "sole to ground at heel contact, toe up")
    heel_strike_pitch_rate_deg_s: float = _input(400.0, "deg/s", "of the sole coming down about the heel")
    foot_flat: float = _input(0.12, "cycle", "phase at which the sole lands flat")
    heel_off: float = _input(0.40, "cycle", "phase at which the heel rises")
    toe_off_pitch_deg: float = _input(35.0, "deg", "sole to ground at toe-off, heel up")
    toe_off_pitch_rate_deg_s: float = _input(400.0, "deg/s", "of the sole rolling over the toe at toe-off")
    swing_lift: float = _input(0.10, "m", "peak rise of the swing ankle above its flat-foot height")
    swing_lift_phase: float = _input(0.72, "cycle", "phase of that peak")
    swing_ankle_deg: float = _input(0.0, "deg", "ankle at mid-swing (dorsiflexion +)")
    hip_bob: float = _input(0.005, "m", "amplitude of the hip's vertical bob (twice per cycle)")
    hip_low_phase: float = _input(-0.02, "cycle", "phase of its lowest point (and 0.5 later)")
    hat_lean_deg: float = _input(0.0, "deg", "HAT lean, forward +")
    min_stance_knee_deg: float = _input(8.0, "deg", "least flexion of every stance knee")
    order: int = _input(24, "1", "order of the fitted series (the paper's 8 ripples: docs/designed_gait.md)")
    samples: int = _input(1024, "1", "samples per cycle, for the design and the fit")
    iterations: int = _input(40, "1", "iterations of the ZMP correction per pass")
    load_passes: int = _input(3, "1", "updates of the stance points' loads from the designed motion")
    load_harmonics: int = _input(6, "1", "harmonics of the total vertical force kept for those updates")

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
                raise ValueError(f"GaitDesign.{f.name} must be a finite number, got {v!r}")
        d = self.double_support
        if not (self.period > 0 and self.step_length > 0 and 0 < d < 0.25):
            raise ValueError("GaitDesign: need period > 0, step_length > 0 and 0 < double_support < 0.25; got "
                             + self._given("period", "step_length", "double_support"))
        # heel_off < 0.5: the heel rises before the other heel lands, so that at most two points
        # are loaded at once and the lever rule fixes their loads
        if not (d <= self.foot_flat < self.heel_off < 0.5 < 0.5 + d < self.swing_lift_phase < 1.0):
            raise ValueError("GaitDesign: phases must satisfy double_support <= foot_flat < heel_off "
                             "< 0.5 < 0.5 + double_support < swing_lift_phase < 1; got "
                             + self._given("double_support", "foot_flat", "heel_off", "swing_lift_phase"))
        if self.order < 1 or self.samples < 4 * self.order + 4 or self.iterations < 1 or self.load_passes < 0 \
                or self.load_harmonics < 0:
            raise ValueError("GaitDesign: need order >= 1, samples >= 4 order + 4, iterations >= 1, "
                             "load_passes >= 0, load_harmonics >= 0; got "
                             + self._given("order", "samples", "iterations", "load_passes", "load_harmonics"))

    def _given(self, *names) -> str:
        return ", ".join(f"{n}={getattr(self, n)!r}" for n in names)

    @classmethod
    def from_dict(cls, data: dict) -> "GaitDesign":
        known = {f.name for f in fields(cls)}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"unknown GaitDesign key(s) {sorted(unknown)}; known: {sorted(known)}")
        return cls(**data)

    def to_dict(self) -> dict:
        return asdict(self)

    @property
    def speed(self) -> float:
        """m/s: one stride (two steps) per period."""
        return 2.0 * self.step_length / self.period

    @property
    def toe_off(self) -> float:
        return 0.5 + self.double_support


def _quintic(t, t0, t1, y0, v0, y1, v1, a0=0.0, a1=0.0):
    """The quintic on [t0, t1] with the given end values, rates and accelerations."""
    h = t1 - t0
    s = (np.asarray(t, float) - t0) / h
    v0, v1, a0, a1 = v0 * h, v1 * h, a0 * h * h, a1 * h * h
    c3 = 10 * (y1 - y0) - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1
    c4 = -15 * (y1 - y0) + 8 * v0 + 7 * v1 + 1.5 * a0 - a1
    c5 = 6 * (y1 - y0) - 3 * v0 - 3 * v1 - 0.5 * a0 + 0.5 * a1
    return y0 + v0 * s + 0.5 * a0 * s * s + c3 * s ** 3 + c4 * s ** 4 + c5 * s ** 5


def _bump(s, peak):
    """s^a (1 - s)^b on [0, 1], zero with two derivatives at both ends, 1 at s = peak."""
    a = _BUMP_EXPONENT
    b = a * (1.0 - peak) / peak
    s = np.clip(s, 0.0, 1.0)
    return (s / peak) ** a * ((1.0 - s) / (1.0 - peak)) ** b


def _rot(a, v):
    """Rotate the 2-vector v counter-clockwise by the angles a (array)."""
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * v[0] - s * v[1], s * v[0] + c * v[1]], axis=-1)


class _Depths:
    """Designed depth in the ground (m) of the heel and toe of a stance foot over its own phase:
    the depth at which the contact law carries the point's share of the load, so that loads pass
    from point to point and foot to foot without impacts (docs/designed_gait.md). Each point's
    share of the vertical force comes from the designed zero-moment point by the lever rule
    between the (at most two) loaded points; the depth solves F = k d^3 (1 + c d') (the contact
    law on a still point)."""

    def __init__(self, design, model, force_total, grid: int = _DEPTH_GRID):
        p = model.parameters
        T = design.period
        L = p.heel_offset + model.toe_forward
        d, ff, ho, to, s = design.double_support, design.foot_flat, design.heel_off, design.toe_off, design.step_length
        u = np.linspace(0.0, to, grid)
        self.u, self.du = u, u[1] - u[0]
        n = len(force_total)
        F = np.interp(u, np.arange(n + 1) / n, np.r_[force_total, force_total[0]])
        z = _desired_zmp(design, model, u)  # the left foot's heel lands at x = 0
        Fh, Ft = np.zeros_like(u), np.zeros_like(u)

        def lever(za, zb):  # share of the point at za when the other is at zb
            return np.clip((zb - z) / (zb - za), 0.0, 1.0)

        ds1 = u < d  # with the trailing toe of the other foot
        Fh[ds1] = (F * lever(0.0, -s + L))[ds1]
        heel_only = (u >= d) & (u < ff)
        Fh[heel_only] = F[heel_only]
        flat = (u >= ff) & (u < ho)
        Fh[flat] = (F * lever(0.0, L))[flat]
        Ft[flat] = F[flat] - Fh[flat]
        toe_only = (u >= ho) & (u < 0.5)
        Ft[toe_only] = F[toe_only]
        ds2 = u >= 0.5  # with the leading heel of the other foot
        Ft[ds2] = (F * lever(L, s))[ds2]
        k, c = p.contact_stiffness, p.contact_damping
        self.force = (Fh, Ft)
        self.depth = [_depth_under(Fi, self.du * T, k, c) for Fi in (Fh, Ft)]

    def at(self, point: int, phase):
        """Depth of point 0 (heel) or 1 (toe) at phases in [0, toe_off], continued linearly
        (negative: above the ground) before and after."""
        d = self.depth[point]
        ph = np.asarray(phase, float)
        out = np.interp(ph, self.u, d)
        lo, hi = ph < self.u[0], ph > self.u[-1]
        out[lo] = d[0] + (d[1] - d[0]) / self.du * (ph[lo] - self.u[0])
        out[hi] = d[-1] + (d[-1] - d[-2]) / self.du * (ph[hi] - self.u[-1])
        return out

    def rates(self, point: int, phase: float, side: int):
        """(value, first, second derivative per cycle) of a depth at a phase, one-sided."""
        h = _DEPTH_RATE_INTERVALS * self.du
        x = phase + side * h * np.arange(3.0)
        y = self.at(point, x)
        return y[0], side * (-3 * y[0] + 4 * y[1] - y[2]) / (2 * h), (y[0] - 2 * y[1] + y[2]) / (h * h)


def _depth_under(F, dt, k, c):
    """Depth d(t) (m) of a still contact point carrying the vertical force F(t) (N, sampled
    every dt s, the point free before the first sample): the contact law k d^3 (1 + c d') = F
    read as an equation for d, integrated by backward Euler from d = 0. Where the force falls
    faster than the ground lets go (d' = -1/c) the point rises unloaded at that rate."""
    d = np.zeros_like(F)
    prev = 0.0
    for i in range(len(F)):
        if F[i] <= 0.0:
            prev = max(prev - dt / c, 0.0)
            d[i] = prev
            continue
        # g(x) = k x^3 (1 + c (x - prev) / dt) - F: increasing for x >= prev * 3/4; start above
        # its root.
        x = max(prev, np.cbrt(F[i] / k))
        for _ in range(_DEPTH_NEWTON_ITERATIONS):
            g = k * x ** 3 * (1 + c * (x - prev) / dt) - F[i]
            dg = 3 * k * x ** 2 * (1 + c * (x - prev) / dt) + k * x ** 3 * c / dt
            step = g / dg
            x -= step
            if abs(step) < _DEPTH_NEWTON_TOL:
                break
        prev = x
        d[i] = x
    return d


def _stance_foot(design: GaitDesign, model, phase, depths: _Depths):
    """Sole pitch (rad, toe up +) and ankle position (N, 2) of the left foot at stance phases
    in [0, toe_off] (continued smoothly outside), in the frame where its heel lands at x = 0.
    Heel rocker: the heel still at its designed depth, the toe coming down by a quintic in
    height to touch (unloaded) at foot_flat; flat: heel and toe at their depths; toe rocker: the
    toe still, the heel rising by a quintic in height."""
    p = model.parameters
    hx, fh, tf = p.heel_offset, p.foot_height, model.toe_forward
    L = hx + tf
    T = design.period
    a, b = design.heel_strike_pitch_deg * _DEG, design.toe_off_pitch_deg * _DEG
    ff, ho, to = design.foot_flat, design.heel_off, design.toe_off
    ph = np.atleast_1d(np.asarray(phase, float))
    yh, yt = -depths.at(0, ph), -depths.at(1, ph)
    heel_rock = ph < ff
    toe_rock = ph >= ho
    # Heel rocker: toe height from the heel-strike pitch and pitch rate to touching at foot_flat.
    d0, r0, _ = depths.rates(0, 0.0, +1)
    wa = -design.heel_strike_pitch_rate_deg_s * _DEG * T  # pitch rate per cycle
    t1 = depths.rates(1, ff, +1)
    yt[heel_rock] = _quintic(ph[heel_rock], 0.0, ff, -d0 + L * np.sin(a), -r0 + L * np.cos(a) * wa,
                             -t1[0], -t1[1], 0.0, -t1[2])
    # Toe rocker: heel height from leaving (unloaded) at heel_off to the toe-off pitch and rate.
    h0 = depths.rates(0, ho, -1)
    te, tr, _ = depths.rates(1, to, -1)
    wb = -design.toe_off_pitch_rate_deg_s * _DEG * T
    yh[toe_rock] = _quintic(ph[toe_rock], ho, to, -h0[0], -h0[1], -te + L * np.sin(b),
                            -tr + L * np.cos(b) * (-wb), -h0[2], 0.0)
    pitch = np.arcsin(np.clip((yt - yh) / L, -1.0, 1.0))
    heel = np.zeros(ph.shape + (2,))
    heel[:, 1] = yh
    # The heel stays at x = 0 until heel_off, the toe where it was then.
    xt_ho = np.sqrt(L ** 2 - (depths.at(0, np.array([ho]))[0] - depths.at(1, np.array([ho]))[0]) ** 2)
    heel[toe_rock, 0] = xt_ho - L * np.cos(pitch[toe_rock])
    ankle = heel + _rot(pitch, (hx, fh))
    return pitch, ankle


def _desired_zmp(design: GaitDesign, model, phase):
    """The zero-moment point the HAT path is designed for (absolute x, m; left heel lands at 0)."""
    hx, tf = model.parameters.heel_offset, model.toe_forward
    d, ff, ho, s = design.double_support, design.foot_flat, design.heel_off, design.step_length
    toe = hx + tf
    ph = np.asarray(phase, float)
    out = np.empty_like(ph)
    for half, x0 in ((0.0, 0.0), (0.5, s)):
        u = ph - half
        ds = (u >= 0) & (u < d)  # from the trailing toe (one step behind) to the leading heel
        out[ds] = _quintic(u[ds], 0.0, d, x0 - s + toe, 0.0, x0, 0.0)
        early = (u >= d) & (u < ff)
        out[early] = x0
        fl = (u >= max(d, ff)) & (u < ho)
        out[fl] = _quintic(u[fl], max(d, ff), ho, x0, 0.0, x0 + toe, 0.0)
        late = (u >= ho) & (u < 0.5)
        out[late] = x0 + toe
    return out


def _leg_ik(model, hip, ankle, pitch):
    """(ankle, knee, hip) joint angles of a leg with its hip, ankle (N, 2) and sole pitch; the
    hip angle relative to the vertical (add the HAT lean). NaN where the leg cannot reach."""
    p = model.parameters
    L3, L2 = p.length_thigh, p.length_shank
    d = ankle - hip
    r = np.hypot(d[..., 0], d[..., 1])
    with np.errstate(invalid="ignore"):
        knee = np.pi - np.arccos((L3 ** 2 + L2 ** 2 - r ** 2) / (2 * L3 * L2))
        thigh = np.arctan2(d[..., 0], -d[..., 1]) + np.arccos((L3 ** 2 + r ** 2 - L2 ** 2) / (2 * L3 * r))
    shank = thigh - knee
    return pitch - shank, knee, thigh


def _periodic_derivatives(y, period):
    """First and second time derivatives of samples of a periodic signal (spectral)."""
    n = y.shape[0]
    k = np.fft.rfftfreq(n, d=period / n) * 2 * np.pi
    Y = np.fft.rfft(y, axis=0)
    ik = (1j * k).reshape((-1,) + (1,) * (y.ndim - 1))
    return np.fft.irfft(ik * Y, n=n, axis=0), np.fft.irfft(ik * ik * Y, n=n, axis=0)


def _fourier_at(samples, phase):
    """Band-limited interpolation of periodic samples (uniform in [0, 1)) at any phases."""
    n = len(samples)
    C = np.fft.rfft(samples) / n
    k = np.arange(len(C))
    w = np.where((k == 0) | ((n % 2 == 0) & (k == n // 2)), 1.0, 2.0)
    e = np.exp(2j * np.pi * np.outer(np.asarray(phase, float), k))
    return (e * (w * C)).real.sum(axis=1)


def _swing(design: GaitDesign, model, leg, depths, xh, yh, per_x, lean):
    """Joint angles (ankle, knee, hip) of a leg over its swing samples. The ankle's path is
    planned relative to the moving hip (x) and lifted to ``swing_lift`` (y); both meet the
    stance motion at toe-off and heel contact in value and rate. The ankle joint itself goes
    by a quintic in joint space to ``swing_ankle_deg`` at mid-swing."""
    T, s, v, to, shift = design.period, design.step_length, design.speed, design.toe_off, leg["shift"]
    dlt = _JUNCTION_STEP
    ends = {}
    for key, uj in (("to", to), ("hs", 1.0)):
        us = uj + dlt * np.array([-1.0, 0.0, 1.0])
        # The stance polynomials continued across the junction (the next heel contact is one
        # stride ahead in this leg's frame).
        pitch, ankle = _stance_foot(design, model, us - (1.0 if key == "hs" else 0.0), depths)
        if key == "hs":
            ankle[:, 0] += 2 * s
        lp = (us + shift) % 1.0
        hip = np.c_[_fourier_at(per_x, lp) + v * T * (us + shift) - shift * 2 * s, _fourier_at(yh, lp)]
        ank = _leg_ik(model, hip, ankle, pitch)[0]
        ends[key] = {name: (val[1], (val[2] - val[0]) / (2 * dlt)) for name, val in
                     (("rel", ankle[:, 0] - hip[:, 0]), ("y", ankle[:, 1]), ("ankle", ank))}
    sw = ~leg["stance"]
    u = leg["u"][sw]
    hip = np.c_[xh[sw] - leg["off"][sw], yh[sw]]

    def quintic(name, uu=u, t0=to, t1=1.0, start=None, end=None):
        a, b = start or ends["to"][name], end or ends["hs"][name]
        return _quintic(uu, t0, t1, a[0], a[1], b[0], b[1])

    lp_ = design.swing_lift_phase
    peak = (design.swing_lift + model.parameters.foot_height, 0.0)
    up = u < lp_
    y = np.where(up, quintic("y", t1=lp_, end=peak), quintic("y", t0=lp_, start=peak))
    ankle = np.c_[hip[:, 0] + quintic("rel"), y]
    _, knee, thigh = _leg_ik(model, hip, ankle, np.zeros(len(u)))
    if not np.all(np.isfinite(knee)):
        raise ValueError(f"gait design: the swing leg cannot reach its ankle (phase {u[~np.isfinite(knee)][0]:.3f} "
                         "of its own cycle); lower swing_lift or the hip")
    mid = 0.5 * (1.0 + to)
    base = quintic("ankle", np.array([mid]))[0]
    ank = quintic("ankle") + (design.swing_ankle_deg * _DEG - base) * _bump((u - to) / (1.0 - to), 0.5)
    return np.c_[ank, knee, thigh + lean], ankle


@dataclass
class DesignedGait:
    """A designed gait sampled over one cycle: ``phase`` (N,), ``q`` (N, 9) with x absolute
    (m), ``qd``, ``qdd``, the desired and achieved zero-moment point (m), the stance flags,
    the largest ZMP error (m), the designed vertical load of the left heel and toe (N, over
    the left foot's own phase ``load_phase``) and their depths in the ground (m)."""

    design: GaitDesign
    phase: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    zmp_desired: np.ndarray
    zmp: np.ndarray
    stance: dict
    zmp_error: float
    load_phase: np.ndarray = None
    loads: tuple = ()
    depths: tuple = ()

    @property
    def angles(self) -> dict:
        return {j: self.q[:, 3 + i] for i, j in enumerate(JOINTS)}


def _zmp(model, q, qd, qdd):
    """Multibody ZMP on the ground of a motion, and the total vertical ground force (N) it
    needs. The body is lifted so that inverse dynamics sees no contact force: nothing else in
    the equations depends on the height."""
    out, fy = np.empty(len(q)), np.empty(len(q))
    up = np.zeros(9)
    up[2] = _ZMP_LIFT
    for i in range(len(q)):
        U = _core.inverse_dynamics(model, q[i] + up, qd[i], qdd[i])
        # theta turns the whole body clockwise about the HAT CoM c: a force F at (p, 0) gives
        # Q_theta = -F_x c_y - F_y (p - c_x).
        out[i] = q[i, 1] - (U[0] + U[1] * q[i, 2]) / U[2]
        fy[i] = U[2]
    return out, fy


def design_gait(model, design: GaitDesign | None = None, verbose: bool = False) -> DesignedGait:
    """The designed motion of ``design`` on ``model`` (its segment lengths and foot geometry)."""
    design = design or GaitDesign()
    p = model.parameters
    T, s, n = design.period, design.step_length, int(design.samples)
    v = design.speed
    to = design.toe_off
    phase = np.arange(n) / n
    t = phase * T
    lean = design.hat_lean_deg * _DEG
    l0 = p.com_hat
    L3, L2 = p.length_thigh, p.length_shank
    reach = np.sqrt(L3 ** 2 + L2 ** 2 + 2 * L3 * L2 * np.cos(design.min_stance_knee_deg * _DEG))
    swing_reach = np.sqrt(L3 ** 2 + L2 ** 2 + 2 * L3 * L2 * np.cos(_SWING_MIN_KNEE_DEG * _DEG))
    g = p.gravity
    k = np.arange(n // 2 + 1)
    Omega = 2 * np.pi / T
    zd = _desired_zmp(design, model, phase)

    # Each leg's own phase and its stance-frame offset (the right foot lands one step ahead,
    # and is one step behind while it finishes the previous cycle).
    legs = []
    for shift in (0.0, 0.5):
        u = (phase - shift) % 1.0
        off = np.where(phase >= shift, shift * 2 * s, shift * 2 * s - 2 * s)
        legs.append(dict(u=u, off=off, stance=u < to, shift=shift))
    xh = v * (t - _HIP_OVER_ANKLE_PHASE * T) + p.heel_offset
    bob = -design.hip_bob * np.cos(4 * np.pi * (phase - design.hip_low_phase))
    fy = np.full(n, model.body_weight)
    # Inner loop: the HAT path for the ZMP, with the loads (and so the depths of the stance
    # points) of the last pass; outer: the loads of the motion found.
    passes = int(design.load_passes)
    total = (passes + 1) * int(design.iterations)
    for it in range(total + 1):
        if it > 0 and it % int(design.iterations) == 0:
            # its slow part only: the fast one is what the depths themselves excite
            Fk = np.fft.rfft(fy_new)
            Fk[int(design.load_harmonics) + 1:] = 0.0
            fy = np.fft.irfft(Fk, n=n)
        # Both feet by the same design, half a period apart: the left foot's loads serve both.
        depths = _Depths(design, model, fy)
        for leg in legs:
            leg["pitch"], leg["ankle"] = _stance_foot(design, model, leg["u"], depths)
            leg["ankle"][:, 0] += leg["off"]
        ymax = np.full(n, np.inf)
        for leg in legs:
            dx = xh - leg["ankle"][:, 0]
            y = leg["ankle"][:, 1] + np.sqrt(np.maximum(reach ** 2 - dx ** 2, 0.0))
            ymax = np.where(leg["stance"], np.minimum(ymax, y), ymax)
            if "swing_ankle" in leg:  # the swing leg of the last iteration must reach too
                dx = xh - leg["swing_ankle"][:, 0]
                y = leg["swing_ankle"][:, 1] + np.sqrt(np.maximum(swing_reach ** 2 - dx ** 2, 0.0))
                ymax = np.where(leg["stance"], ymax, np.minimum(ymax, y))
        yh = bob + np.min(ymax - bob)
        hip = np.c_[xh, yh]
        per_x = xh - v * t
        q = np.empty((n, 9))
        q[:, 0] = lean
        q[:, 1] = xh + l0 * np.sin(lean)
        q[:, 2] = yh + l0 * np.cos(lean)
        for j, leg in enumerate(legs):
            ang = np.stack(_leg_ik(model, hip, leg["ankle"], leg["pitch"]), axis=1)
            ang[:, 2] += lean
            bad = leg["stance"] & ~np.all(np.isfinite(ang), axis=1)
            if np.any(bad):
                raise ValueError(f"gait design: a stance leg cannot reach its ankle at phase {phase[bad][0]:.3f}")
            ang[~leg["stance"]], ankle = _swing(design, model, leg, depths, xh, yh, per_x, lean)
            leg["swing_ankle"] = np.zeros((n, 2))
            leg["swing_ankle"][~leg["stance"]] = ankle + np.c_[leg["off"][~leg["stance"]], 0 * ankle[:, 1]]
            q[:, 3 + 3 * j:6 + 3 * j] = ang
        per = q.copy()
        per[:, 1] -= v * t
        qd, qdd = _periodic_derivatives(per, T)
        qd[:, 1] += v
        zmp, fy_new = _zmp(model, q, qd, qdd)
        zerr = float(np.abs(zd - zmp).max())
        if verbose:
            print(f"iteration {it}: largest ZMP error {zerr * 1e3:.3f} mm")
        if it == total:
            break
        # The ZMP fixes the load shared by the two feet in double support (the depths above):
        # aim at the design there too.
        e = np.clip(zd - zmp, -_ZMP_ERROR_CLIP, _ZMP_ERROR_CLIP)
        h = np.mean(q[:, 2])
        xh = xh + _ZMP_RELAXATION * np.fft.irfft(np.fft.rfft(e) / (1 + (h / g) * (k * Omega) ** 2), n=n)
    return DesignedGait(design, phase, q, qd, qdd, zd, zmp, {"left": legs[0]["stance"], "right": legs[1]["stance"]},
                        zerr, depths.u, depths.force, tuple(depths.depth))


def design_reference(model, design: GaitDesign | None = None, name: str = "", source: str = ""):
    """(JointReference fitted to the design, its HAT state (theta, x, y, theta', x', y') at
    phase 0 with x = 0, the DesignedGait)."""
    g = design_gait(model, design)
    d = g.design
    ref = fit_reference(g.phase, g.angles, d.period, int(d.order), name=name,
                        source=source or "flexgait.design: " + json.dumps(d.to_dict(), sort_keys=True))
    hat = np.array([g.q[0, 0], 0.0, g.q[0, 2], g.qd[0, 0], g.qd[0, 1], g.qd[0, 2]])
    return ref, hat, g

