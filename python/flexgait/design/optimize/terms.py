"""The cost terms and constraints of the transcribed problem, one class each (docs/optimize.md,
"Formulation"). A term is built from the options when they ask for it (``build``: None when its
weight is 0 or its setting unset) and gives the problem its part through one or more hooks:

- ``rows``: rows of the linear residual L p - l0 (tracking, HAT tilt, smoothness: a quadratic
  form in the unknowns, kept in NumPy — as CasADi expressions they were most of an evaluation);
- ``residuals``: CasADi SX columns in the collocation outputs y whose squares enter the objective;
- ``constraints``: (SX column, low, high) rows — the HAT rows of eq. (2.8), IPOPT's clearance;
- ``unknowns``: bounds on the unknowns, and residuals computed outside CasADi (``extras``: the
  Gauss-Newton speed hinge, the stability terms).

``TERMS`` is the order in which the problem asks them; within each hook it is the order of the
rows, which the solvers' sums follow, so reordering it changes the result's last bits."""

from __future__ import annotations

import numpy as np

from .stability import Stability
from .target import DEG, TRACKING_SAMPLES

__all__ = ["Term", "TERMS", "build_terms", "SpeedRange", "PEAK_WINDOW", "LOADED_FORCE", "LOADED_TEMPLATE",
           "SLIP_SPEED", "SPEED_SCALE"]

# Force (share of body weight) above which a contact point counts as loaded in the smooth
# double-support indicator s(F) = F^2 / (F^2 + F0^2): the measure's own threshold is 1e-3 BW,
# but a smooth surrogate needs a width; 0.02 BW switches within a few ms of touchdown.
LOADED_FORCE = 0.02
# Speed scale of the no-slip and lift-off penalties (m/s): the friction law's smoothing speed is 0.02 m/s.
SLIP_SPEED = 0.01
# Template force (BW) above which the touchdown and lift-off terms want the foot on the ground.
LOADED_TEMPLATE = 0.05
# Share of the fore-aft template's braking (propulsion) extreme beyond which the peak floor
# (fore_aft_peak_min) holds: 0.75 of typical_fore_aft_grf's 0.2 BW, 0.09 of a cycle per peak
# (braking 0.074-0.162, propulsion 0.438-0.530).
PEAK_WINDOW = 0.75
# Speed by which the Gauss-Newton route's speed-range hinge is scaled (m/s): a range missed by
# 1 mm/s costs 1.
SPEED_SCALE = 1e-3
_MM = 1e-3


class Term:
    """A part of the problem; ``contact``: it needs the contact forces, positions and velocities
    at the collocation times (the outputs are computed only when a term does)."""

    contact = False

    def rows(self, basis, As, target_q) -> list:
        return []

    def residuals(self, at) -> list:
        return []

    def constraints(self, at) -> list:
        return []

    def unknowns(self, problem) -> list:
        return []


def _template(fn, name: str, at) -> list:
    """A template at the 2M times, per foot: the left foot on it, the right half a cycle later."""
    out = []
    for shift in (0.0, 0.5):
        templ = np.asarray(fn(np.mod(at.t_all / at.T - shift, 1.0)), float)
        if templ.shape != (at.Mt,) or not np.all(np.isfinite(templ)):
            raise ValueError(f"{name} must return one finite number (BW) per phase")
        out.append(templ)
    return out


class HatRows(Term):
    """Eq. (2.8): U_HAT(t_i) / BW = 0 at the M collocation times."""

    @classmethod
    def build(cls, o):
        return cls()

    def constraints(self, at):
        return [(at.ca.vec(at.U[:, :3].T) / at.bw, np.zeros(3 * at.M), np.zeros(3 * at.M))]


class Tracking(Term):
    """Sum over joints of w_j mean (q_j - q*_j)^2, deg^2 (``weights``)."""

    def __init__(self, weights):
        self.w = weights

    @classmethod
    def build(cls, o):
        return cls(o.weights)

    def rows(self, basis, As, target_q):
        out = []
        for j in range(6):
            sc = np.sqrt(self.w[j] / TRACKING_SAMPLES) / DEG
            out.append((sc * As[:, 3 + j, :], sc * target_q[:, j]))
        return out


class HatTilt(Term):
    """``hat_tilt_weight`` mean theta^2 (deg^2; upright is 0, the normative curves' convention,
    whose hip is relative to an upright HAT): without it the HAT pitches to keep the feet on the
    ground for joint curves that do not."""

    def __init__(self, weight):
        self.weight = weight

    @classmethod
    def build(cls, o):
        return cls(o.hat_tilt_weight) if o.hat_tilt_weight > 0 else None

    def rows(self, basis, As, target_q):
        return [(np.sqrt(self.weight / TRACKING_SAMPLES) / DEG * As[:, 0, :], np.zeros(TRACKING_SAMPLES))]


class Smoothness(Term):
    """``smoothness`` sum k^4 (a_k^2 + b_k^2) over the joints' series (deg^2): keeps the harmonics
    the target does not ask for small."""

    def __init__(self, weight):
        self.weight = weight

    @classmethod
    def build(cls, o):
        return cls(o.smoothness) if o.smoothness > 0 else None

    def rows(self, basis, As, target_q):
        out = []
        for c in range(3, 9):
            s = basis.layout[c]
            k = np.arange(1, basis.orders[c] + 1, dtype=float)
            rows = np.zeros((2 * len(k), basis.n))
            rows[np.arange(2 * len(k)), np.arange(s.start + 1, s.stop)] = np.sqrt(self.weight) / DEG * np.r_[k, k] ** 2
            out.append((rows, np.zeros(2 * len(k))))
        return out


class Between(Term):
    """``between_weight`` mean |U_HAT|^2 / BW^2 midway between the collocation times: without it
    the optimiser found motions whose contact forces spike between them (aliasing), 1 BW off
    there while exact at the collocation times."""

    def __init__(self, weight):
        self.weight = weight

    @classmethod
    def build(cls, o):
        return cls(o.between_weight) if o.between_weight > 0 else None

    def residuals(self, at):
        return [np.sqrt(self.weight / at.M) / at.bw * at.ca.vec(at.U_mid[:, :3])]


class Effort(Term):
    """``effort`` mean ||U_joints||^2 / (BW m)^2."""

    def __init__(self, weight):
        self.weight = weight

    @classmethod
    def build(cls, o):
        return cls(o.effort) if o.effort > 0 else None

    def residuals(self, at):
        return [np.sqrt(self.weight / at.M) / at.bw * at.ca.vec(at.U[:, 3:])]


class _GrfTemplate(Term):
    """Weight times the mean squared departure of each foot's GRF (BW) from the template, at the
    2M times (a heel strike's spike lasts a few ms: midway too)."""

    contact = True
    name, template, weight, component = "", "", "", 0

    def __init__(self, fn, weight):
        self.fn, self.w = fn, weight

    @classmethod
    def build(cls, o):
        fn, w = getattr(o, cls.template), getattr(o, cls.weight)
        return cls(fn, w) if w > 0 and fn is not None else None

    def residuals(self, at):
        F = at.Fy_all if self.component else at.Fx_all
        return [np.sqrt(self.w / (2 * at.Mt)) * (F[:, 2 * foot] + F[:, 2 * foot + 1] - at.ca.DM(templ))
                for foot, templ in enumerate(_template(self.fn, self.template, at))]


class VerticalGrf(_GrfTemplate):
    """The vertical GRF template (``grf_template``, ``grf_weight``)."""

    template, weight, component = "grf_template", "grf_weight", 1


class ForeAftGrf(_GrfTemplate):
    """The fore-aft GRF template (``fore_aft_template``, ``fore_aft_weight``)."""

    template, weight, component = "fore_aft_template", "fore_aft_weight", 0


class Landing(Term):
    """Touchdown and lift-off where ``grf_template`` loads a foot (> LOADED_TEMPLATE): the mean
    squared height (mm) of its lowest point (``touchdown_weight``) and its rise speed beyond
    ``liftoff_share`` / c (0.01 m/s, c the contact damping; ``liftoff_weight``). The template's
    force has no gradient while the foot is in the air (the contact law is zero above the
    ground), nor while its lowest point rises faster than 1/c (the law, Fy = k d^3 s(1 - c vy),
    lets go of it: the toe at toe-off, still mm deep): without them a late touchdown stays late
    and an early lift-off early. One term, because the two share the loaded times and their rows
    alternate foot by foot."""

    contact = True

    def __init__(self, fn, touchdown, liftoff, share):
        self.fn, self.touchdown, self.liftoff, self.share = fn, touchdown, liftoff, share

    @classmethod
    def build(cls, o):
        if (o.touchdown_weight > 0 or o.liftoff_weight > 0) and o.grf_template is not None:
            return cls(o.grf_template, o.touchdown_weight, o.liftoff_weight, o.liftoff_share)
        return None

    def residuals(self, at):
        ca, out = at.ca, []
        c = at.model.parameters.contact_damping
        for foot, templ in enumerate(_template(self.fn, "grf_template", at)):
            loaded = np.flatnonzero(templ > LOADED_TEMPLATE)
            if not len(loaded):
                continue
            hy, ty = at.pos_y_all[loaded, 2 * foot], at.pos_y_all[loaded, 2 * foot + 1]
            if self.touchdown > 0:
                out.append(np.sqrt(self.touchdown / at.Mt) * ca.fmax(0, ca.fmin(hy, ty)) / _MM)
            if self.liftoff > 0 and c > 0:
                rise = ca.if_else(hy < ty, at.vel_y_all[loaded, 2 * foot], at.vel_y_all[loaded, 2 * foot + 1])
                out.append(np.sqrt(self.liftoff / at.Mt) * ca.fmax(0, rise - self.share / c) / SLIP_SPEED)
        return out


class TotalGrfCap(Term):
    """A hinge on the total vertical GRF of both feet above ``total_grf_max`` (BW) at the 2M
    times: a per-foot template leaves the sum free where the feet's loading and unloading overlap."""

    contact = True

    def __init__(self, cap, weight):
        self.cap, self.weight = cap, weight

    @classmethod
    def build(cls, o):
        return cls(o.total_grf_max, o.total_grf_weight) if o.total_grf_max is not None and o.total_grf_weight > 0 else None

    def residuals(self, at):
        return [np.sqrt(self.weight / at.Mt) * at.ca.fmax(0, at.ca.sum2(at.Fy_all) - self.cap)]


class FootGrfCap(Term):
    """A hinge on each foot's vertical GRF above ``foot_grf_max`` (BW) at the 2M times: the
    template's humps are a mean-square pull, which a short push-off peak pays little for."""

    contact = True

    def __init__(self, cap, weight):
        self.cap, self.weight = cap, weight

    @classmethod
    def build(cls, o):
        return cls(o.foot_grf_max, o.foot_grf_weight) if o.foot_grf_max is not None and o.foot_grf_weight > 0 else None

    def residuals(self, at):
        F = at.Fy_all
        return [np.sqrt(self.weight / (2 * at.Mt)) * at.ca.fmax(0, F[:, 2 * foot] + F[:, 2 * foot + 1] - self.cap)
                for foot in range(2)]


class ForeAftPeaks(Term):
    """A floor (``fore_aft_peak_min``, BW) on each foot's braking and propulsion force where
    ``fore_aft_template`` is within PEAK_WINDOW of its braking (propulsion) extreme, a hinge on
    the shortfall: the template's mean square is what the stability terms bend first; this
    holds the peaks broad and high."""

    contact = True

    def __init__(self, fn, floor, weight):
        self.fn, self.floor, self.weight = fn, floor, weight

    @classmethod
    def build(cls, o):
        if o.fore_aft_peak_min is not None and o.fore_aft_peak_weight > 0 and o.fore_aft_template is not None:
            return cls(o.fore_aft_template, o.fore_aft_peak_min, o.fore_aft_peak_weight)
        return None

    def residuals(self, at):
        out = []
        for foot, templ in enumerate(_template(self.fn, "fore_aft_template", at)):
            Fx_foot = at.Fx_all[:, 2 * foot] + at.Fx_all[:, 2 * foot + 1]
            for sign in (-1.0, 1.0):  # braking, propulsion
                extreme = max(float((sign * templ).max()), 0.0)
                near = np.flatnonzero(sign * templ >= PEAK_WINDOW * extreme) if extreme > 0 else []
                if len(near):
                    out.append(np.sqrt(self.weight / (2 * at.Mt)) * at.ca.fmax(0, self.floor - sign * Fx_foot[near]))
        return out


class NoSlip(Term):
    """``slip_weight`` mean over the points of ((F_y / BW) (v_x / 0.01 m/s))^2 at the collocation
    times: a loaded point sliding at 0.01 m/s under 1 BW costs slip_weight."""

    contact = True

    def __init__(self, weight):
        self.weight = weight

    @classmethod
    def build(cls, o):
        return cls(o.slip_weight) if o.slip_weight > 0 else None

    def residuals(self, at):
        return [np.sqrt(self.weight / at.M) * at.ca.vec(at.Fy * at.vel_x / SLIP_SPEED)]


class DoubleSupport(Term):
    """``double_support_weight`` (share / ``double_support`` - 1)^2, the share of the cycle per
    step with both feet loaded by the smooth indicator F^2 / (F^2 + LOADED_FORCE^2) per foot."""

    contact = True

    def __init__(self, share, weight):
        self.share, self.weight = share, weight

    @classmethod
    def build(cls, o):
        return cls(o.double_support, o.double_support_weight) if (
            o.double_support is not None and o.double_support_weight > 0) else None

    def residuals(self, at):
        s2 = LOADED_FORCE ** 2
        fl, fr = at.Fy[:, 0] + at.Fy[:, 1], at.Fy[:, 2] + at.Fy[:, 3]
        ind = (fl ** 2 / (fl ** 2 + s2)) * (fr ** 2 / (fr ** 2 + s2))
        share = at.ca.sum1(ind) / (2 * at.M)
        return [np.sqrt(self.weight) * (share / max(self.share, 1e-3) - 1.0)]


class Clearance(Term):
    """Swing clearance (``clearance`` = (height m, phase_low, phase_high)): the left heel and toe
    at least ``height`` above the ground at the collocation times in that phase window, the right
    foot half a cycle later; inequalities with IPOPT, with Gauss-Newton a hinge on the shortfall
    (mm) with weight ``clearance_weight`` on its mean square."""

    contact = True

    def __init__(self, clearance, weight, method):
        (self.height, self.low, self.high), self.weight, self.method = clearance, weight, method

    @classmethod
    def build(cls, o):
        return cls(o.clearance, o.clearance_weight, o.method) if o.clearance is not None else None

    def _points(self, at):
        ph = at.tc / at.T
        left = np.flatnonzero((ph >= self.low) & (ph <= self.high))
        right = np.flatnonzero((np.mod(ph - 0.5, 1.0) >= self.low) & (np.mod(ph - 0.5, 1.0) <= self.high))
        return [(int(i), c) for idx, pts in ((left, (0, 1)), (right, (2, 3))) for i in idx for c in pts]

    def residuals(self, at):
        if self.method == "ipopt":
            return []
        short = [at.ca.fmax(0, self.height - at.pos_y[i, c]) / _MM for i, c in self._points(at)]
        return [np.sqrt(self.weight / len(short)) * at.ca.vertcat(*short)] if short else []

    def constraints(self, at):
        if self.method != "ipopt":
            return []
        return [(at.pos_y[i, c], [self.height], [np.inf]) for i, c in self._points(at)]


class SpeedRange:
    """Speed bounds as a hinge residual for the Gauss-Newton route: max(0, low - v, v - high)
    with v in units of SPEED_SCALE."""

    rows = 1

    def __init__(self, index: int, low: float, high: float):
        self.i, self.lo, self.hi = index, low, high

    def values(self, p: np.ndarray) -> np.ndarray:
        v = p[self.i]
        return np.array([max(0.0, self.lo - v, v - self.hi) / SPEED_SCALE])

    def jacobian(self, p: np.ndarray, n: int) -> np.ndarray:
        J = np.zeros((1, n))
        v = p[self.i]
        J[0, self.i] = -1.0 / SPEED_SCALE if v < self.lo else (1.0 / SPEED_SCALE if v > self.hi else 0.0)
        return J


class Speed(Term):
    """The walking speed v (m/s) within ``speed`` = (low, high): with Gauss-Newton a hinge
    (SpeedRange), not a projection — clipping a warm start's speed into the range made its feet
    slide (the HAT rows ~1 BW off) where the hinge lets the gait change its stride; IPOPT's
    bounds, and a fixed unknown when low = high."""

    def __init__(self, speed, method):
        (self.lo, self.hi), self.method = speed, method

    @classmethod
    def build(cls, o):
        return cls(o.speed, o.method) if o.speed is not None else None

    def unknowns(self, problem):
        i = problem.basis.layout["v"]
        if self.method == "gauss-newton" and self.lo < self.hi:
            return [SpeedRange(i, self.lo, self.hi)]
        problem.lbx[i], problem.ubx[i] = self.lo, self.hi
        problem.p0[i] = np.clip(problem.p0[i], self.lo, self.hi)
        return []


class StabilityBounds(Term):
    """The multiplier and growth bounds (``multiplier_bounds``, ``growth_bounds``): hinge
    residuals computed on the candidate's own motion (stability.Stability), in the free unknowns."""

    def __init__(self, o):
        self.o = o

    @classmethod
    def build(cls, o):
        return cls(o) if o.multiplier_bounds is not None or o.growth_bounds is not None else None

    def unknowns(self, problem):
        o = self.o
        return [Stability(problem.model, problem.basis, list(o.multiplier_bounds or ()), o.stability_weight,
                          o.stability_steps, np.flatnonzero(problem.lbx != problem.ubx),
                          growth=list(o.growth_bounds or ()), gradient=o.stability_gradient)]


# The order of the problem's rows (module docstring).
TERMS = (HatRows, Tracking, HatTilt, Smoothness, Between, Effort, VerticalGrf, ForeAftGrf, Landing, TotalGrfCap,
         FootGrfCap, ForeAftPeaks, NoSlip, DoubleSupport, Clearance, Speed, StabilityBounds)


def build_terms(o) -> list:
    """The terms the options ask for, in the order of TERMS."""
    return [t for t in (cls.build(o) for cls in TERMS) if t is not None]
