"""Every setting of the gait optimiser, declared once: its name, default, unit, rule and meaning
(``OPTIONS``). The declaration drives ``optimize``'s keywords and their checks (``Options``),
the flags and help of ``flexgait fit-gait`` (each rule knows how the command line writes a
value) and the table in docs/optimize.md (``markdown_table``) — in the spirit of the study
settings of flexgait.cli.study and the core's X-macro option lists.

A wrong type is a TypeError and a wrong value a ValueError, each naming the setting
(flexgait.core.checks). A weight multiplies a mean square; its unit is that of the square, so
that every term is in the tracking term's deg^2: "per BW^2" means the term costs the weight
times its mean squared force in BW^2."""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ... import _core
from ...core.checks import count, flag, number, vector
from ...core.names import JOINTS
from ...floquet.growth import TRANSIENT_GROWTH_MAX_CYCLES
from ...protocol.paper import PAPER_D, STABLE_P
from .basis import unknowns
from .stability import GROWTH_CYCLES, STABILITY_GRADIENTS, STABILITY_STEPS
from .templates import typical_fore_aft_grf, typical_grf

__all__ = ["Option", "OPTIONS", "BY_NAME", "Options", "markdown_table", "with_flags", "METHODS", "Rule", "Real",
           "Count", "Choice", "Flag", "Weights", "Speed", "Clearance", "Template", "Bounds"]

# The solvers (the option method; the first is the default): docs/optimize.md, "Solvers".
METHODS = ("gauss-newton", "ipopt")


def _real_token(s: str, name: str, optional: bool = False):
    if optional and s.lower() in ("none", "-"):
        return None
    try:
        return float(s)
    except ValueError:
        raise ValueError(f"{name} must be a number{' or none' if optional else ''}, got {s!r}") from None


def _g(v) -> str:
    return "none" if v is None else f"{v:g}"


class Rule:
    """What a setting accepts (``check``: the value normalised, or TypeError / ValueError naming
    it), in words (``text``), and on the command line: ``nargs`` and ``metavar`` of its flag,
    ``parse`` of the flag's words, ``show`` of a value as the flag writes it."""

    text = ""
    words = None  # the command line's form, when not the rule's text
    nargs = None
    metavar = None
    choices = None
    append = False

    def check(self, v, name: str):
        raise NotImplementedError

    def parse(self, words, name: str):
        return self.check(words, name)

    def show(self, v) -> str:
        return str(v)

    def python(self, v) -> str:
        return repr(v)


class Real(Rule):
    """A finite number, >= low (> low when ``strict``), <= high (< high when ``open_high``); None
    too when ``optional`` (the term unset)."""

    def __init__(self, low=None, high=None, strict=False, open_high=False, optional=False, metavar="X"):
        self.low, self.high, self.strict, self.open_high, self.optional = low, high, strict, open_high, optional
        self.metavar = metavar
        if low is not None and high is not None:
            self.text = f"number in {'(' if strict else '['}{low:g}, {high:g}{')' if open_high else ']'}"
        elif low is not None:
            self.text = f"number {'>' if strict else '>='} {low:g}"
        else:
            self.text = "number"
        if optional:
            self.text += ", or none"

    def check(self, v, name):
        if v is None and self.optional:
            return None
        v = number(v, name, self.low, None if self.open_high else self.high, strict=self.strict)
        if self.open_high and v >= self.high:
            raise ValueError(f"{name} must be < {self.high:g}, got {v!r}")
        return v

    def parse(self, words, name):
        return self.check(_real_token(words, name, self.optional), name)

    def show(self, v):
        return _g(v)


class Count(Rule):
    """An integer in [low, high]; None too when ``optional``."""

    def __init__(self, low, high=None, optional=False, metavar="N"):
        self.low, self.high, self.optional, self.metavar = low, high, optional, metavar
        self.text = f"integer >= {low}" if high is None else f"integer in [{low}, {high}]"
        if optional:
            self.text += ", or none"

    def check(self, v, name):
        if v is None and self.optional:
            return None
        return count(v, name, self.low, self.high)

    def show(self, v):
        return "none" if v is None else str(v)

    def parse(self, words, name):
        if self.optional and words.lower() in ("none", "-"):
            return None
        try:
            v = int(words)
        except ValueError:
            raise ValueError(f"{name} must be an integer, got {words!r}") from None
        return self.check(v, name)


class Choice(Rule):
    def __init__(self, *values):
        self.values = self.choices = values
        self.text = "one of " + ", ".join(values)
        self.words = ""
        self.metavar = "{" + ",".join(values) + "}"

    def check(self, v, name):
        if not isinstance(v, str):
            raise TypeError(f"{name} must be a string, one of {self.values}, got {type(v).__name__}")
        if v not in self.values:
            raise ValueError(f"{name} must be one of {self.values}, got {v!r}")
        return v


class Flag(Rule):
    text, words = "true or false", ""

    def check(self, v, name):
        return flag(v, name)

    def show(self, v):
        return "yes" if v else "no"


class Weights(Rule):
    """Per joint: a dict joint -> weight (missing joints 1) or six numbers in JOINTS order; on the
    command line ankle, knee, hip (both limbs) or all six."""

    text = "number >= 0 per joint: a dict or 6 numbers (JOINTS order)"
    words = "3 numbers >= 0 (ankle knee hip, both limbs) or 6 (JOINTS order)"
    nargs, metavar = "+", "W"

    def check(self, v, name):
        if isinstance(v, dict):
            unknown = set(v) - set(JOINTS)
            if unknown:
                raise ValueError(f"{name}: unknown joint(s) {sorted(unknown)}; joints are {JOINTS}")
            return tuple(number(v.get(j, 1.0), f"{name}['{j}']", 0.0) for j in JOINTS)
        w = vector(v, name, 6)
        if np.any(w < 0):
            raise ValueError(f"{name} must be 6 numbers >= 0 (JOINTS order), got {v!r}")
        return tuple(map(float, w))

    def parse(self, words, name):
        w = [_real_token(s, name) for s in words]
        if len(w) not in (3, 6):
            raise ValueError(f"{name} takes 3 numbers (ankle knee hip, both limbs) or 6 (JOINTS order), got {len(w)}")
        return self.check(w * 2 if len(w) == 3 else w, name)

    def show(self, v):
        return " ".join(_g(x) for x in (v[:3] if v[:3] == v[3:] else v))


class Speed(Rule):
    text = "number > 0 (fixed) or (low, high) with 0 <= low <= high, high > 0, or none"
    words = "V (fixed) or LOW HIGH, or none"
    nargs, metavar = "+", "V"

    def check(self, v, name):
        if v is None:
            return None
        if isinstance(v, (str, bytes)):
            raise TypeError(f"{name} must be a number or (low, high), got {type(v).__name__}")
        if np.isscalar(v):
            v = number(v, name, 0.0, strict=True)  # walking forward: a speed of 0 or less is no walk
            return (v, v)
        try:
            lo, hi = v
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a number or (low, high), got {v!r}") from None
        lo, hi = number(lo, f"{name} low", 0.0), number(hi, f"{name} high", 0.0, strict=True)
        if lo > hi:
            raise ValueError(f"{name} must be (low, high) with low <= high, got {v!r}")
        return (lo, hi)

    def parse(self, words, name):
        if len(words) == 1 and words[0].lower() in ("none", "-"):
            return None
        if len(words) not in (1, 2):
            raise ValueError(f"{name} takes one speed or LOW HIGH, got {len(words)} values")
        return self.check([_real_token(s, name) for s in words], name)

    def show(self, v):
        return "none" if v is None else " ".join(_g(x) for x in v)


class Clearance(Rule):
    text = "(height > 0, phase_low, phase_high) with 0 <= low < high <= 1, or none"
    words = "HEIGHT PHASE_LOW PHASE_HIGH with height > 0, 0 <= low < high <= 1, or none"
    nargs, metavar = "+", "X"

    def check(self, v, name):
        if v is None:
            return None
        if isinstance(v, (str, bytes)) or np.isscalar(v):
            raise TypeError(f"{name} must be (height m, phase_low, phase_high), got {type(v).__name__}")
        if len(v) != 3:
            raise ValueError(f"{name} must be (height m, phase_low, phase_high), got {v!r}")
        h, c0, c1 = (number(c, name) for c in v)
        if not h > 0:  # a clearance of 0 m or less asks nothing of a foot on or above the ground
            raise ValueError(f"{name} height must be > 0 (m), got {h!r}")
        if not 0.0 <= c0 < c1 <= 1.0:
            raise ValueError(f"{name} phases must satisfy 0 <= low < high <= 1, got {v!r}")
        return (h, c0, c1)

    def parse(self, words, name):
        if len(words) == 1 and words[0].lower() in ("none", "-"):
            return None
        return self.check([_real_token(s, name) for s in words], name)

    def show(self, v):
        return "none" if v is None else " ".join(_g(x) for x in v)


class Template(Rule):
    """None or a callable phase (cycles) -> force of the left foot (BW); on the command line
    ``typical`` (``typical``'s function) or ``none``."""

    choices = ("typical", "none")
    metavar = "{typical,none}"

    def __init__(self, typical):
        self.typical = typical
        self.text = f"callable phase -> BW (typical: {typical.__name__}), or none"
        self.words = f"typical: flexgait.design.optimize.{typical.__name__}"

    def check(self, v, name):
        if v is not None and not callable(v):
            raise TypeError(f"{name} must be a callable phase -> force (BW) or None, e.g. "
                            f"flexgait.design.optimize.{self.typical.__name__}, got {type(v).__name__}")
        return v

    def parse(self, words, name):
        return self.typical if words == "typical" else None

    def show(self, v):
        return "none" if v is None else ("typical" if v is self.typical else getattr(v, "__name__", repr(v)))

    def python(self, v):
        return "None" if v is None else getattr(v, "__name__", repr(v))


class Bounds(Rule):
    """A gain-set bound list: per entry (P, D, third, high) with P a number or (ankle, knee, hip)
    (N m/rad) and D (N m s/rad) >= 0; the third is the multipliers' low bound or the growth's
    cycles. On the command line one flag per entry, 4 words, or its height alone at P = STABLE_P,
    D = PAPER_D (and GROWTH_CYCLES); none or - for an unset side."""

    nargs, append, metavar = "+", True, "X"

    def __init__(self, growth: bool):
        self.growth = growth
        self.fields = "P, D, cycles, high" if growth else "P, D, low, high"
        self.form = "P D CYCLES HIGH" if growth else "P D LOW HIGH"
        self.words = (f"one bound per use: HIGH (at P = {STABLE_P:g}, D = {PAPER_D:g}"
                      + (f", over {GROWTH_CYCLES} cycles" if growth else "") + f") or {self.form}, P one gain or "
                      "ankle,knee,hip" + ("" if growth else ", - for no side") + "; none: no bounds")
        self.text = (f"(P, D, cycles in [1, {TRANSIENT_GROWTH_MAX_CYCLES}], high > 0) per gain set, or none" if growth
                     else "(P, D, low > 0 or none, high > 0 or none) per gain set, or none")

    def check(self, v, name):
        if v is None:
            return None
        if isinstance(v, (str, bytes)):
            raise TypeError(f"{name} must be a sequence of ({self.fields}), got {type(v).__name__}")
        try:
            items = list(v)
        except TypeError:
            raise TypeError(f"{name} must be a sequence of ({self.fields}), got {v!r}") from None
        if not items:
            raise ValueError(f"{name} must not be empty (None: no such term)")
        return tuple(self._entry(b, f"{name}[{i}]") for i, b in enumerate(items))

    def _entry(self, b, name):
        if np.isscalar(b) or len(b) != 4:
            raise ValueError(f"{name} must be ({self.fields}), got {b!r}")
        P, D, third, hi = b
        try:
            P = np.full(3, P, float) if np.isscalar(P) else np.asarray(P, float)
        except (TypeError, ValueError):
            raise TypeError(f"{name}: P must be a number or (ankle, knee, hip) (N m/rad), got {b[0]!r}") from None
        if P.shape != (3,) or not np.all(np.isfinite(P)) or np.any(P < 0):
            raise ValueError(f"{name}: P must be a number or (ankle, knee, hip), finite and >= 0 (N m/rad), "
                             f"got {b[0]!r}")
        P, D = tuple(map(float, P)), number(D, f"{name} D", 0.0)
        if self.growth:
            return (P, D, count(third, f"{name} cycles", 1, TRANSIENT_GROWTH_MAX_CYCLES),
                    number(hi, f"{name} high", 0.0, strict=True))
        lo = None if third is None else number(third, f"{name} low", 0.0, strict=True)
        hi = None if hi is None else number(hi, f"{name} high", 0.0, strict=True)
        if lo is None and hi is None:
            raise ValueError(f"{name}: give low, high or both, got {(lo, hi)!r}")
        if lo is not None and hi is not None and lo > hi:
            raise ValueError(f"{name}: low {lo:g} > high {hi:g}")
        return (P, D, lo, hi)

    def parse(self, words, name):
        """``words``: one list of words per use of the flag."""
        if any(len(w) == 1 and w[0].lower() == "none" for w in words):
            return None
        entries = []
        for w in words:
            if len(w) == 1:
                entries.append((STABLE_P, PAPER_D, GROWTH_CYCLES if self.growth else None, _real_token(w[0], name)))
            elif len(w) == 4:
                P = tuple(_real_token(s, name) for s in w[0].split(",")) if "," in w[0] else _real_token(w[0], name)
                D, third, hi = (_real_token(s, name, optional=True) for s in w[1:])
                if self.growth and third is not None and float(third).is_integer():
                    third = int(third)
                entries.append((P, D, third, hi))
            else:
                raise ValueError(f"{name} takes HIGH or {self.form}, got {len(w)} values")
        return self.check(entries, name)

    def show(self, v):
        if v is None:
            return "none"
        return "; ".join(" ".join([_gains(P), _g(D), _g(third), _g(hi)]) for P, D, third, hi in v)


def _gains(P) -> str:
    return _g(P[0]) if len(set(P)) == 1 else ",".join(map(_g, P))


@dataclass(frozen=True)
class Option:
    name: str
    default: Any
    unit: str
    rule: Rule
    doc: str
    group: str
    flag_name: str = ""  # the fit-gait flag when not --name-with-dashes

    @property
    def flag(self) -> str:
        return self.flag_name or "--" + self.name.replace("_", "-")


_W = Real(0.0, metavar="W")
_CAP = Real(0.0, strict=True, optional=True, metavar="BW")

OPTIONS: tuple[Option, ...] = (
    # the problem
    Option("period", None, "s", Real(0.0, strict=True, optional=True, metavar="T"),
           "the gait period T; none: the target's (its curves are read at the same phases)", "problem"),
    Option("order", 12, "", Count(1), "Fourier order of the six joints' series", "problem"),
    Option("hat_order", 30, "", Count(1), "Fourier order of the HAT's theta, x and y", "problem"),
    Option("collocation", None, "", Count(3, optional=True, metavar="M"),
           "M, the equally spaced times where eq. (2.8) holds; none: 2 hat_order + 1 (3 M must stay below the "
           "number of unknowns)", "problem"),
    # tracking and regularity
    Option("weights", (1.0,) * 6, "per deg²", Weights(),
           "weight of each joint's mean squared departure from the target", "tracking"),
    Option("hat_tilt_weight", 0.0, "per deg²", _W,
           "weight of the HAT's mean squared tilt (upright 0, the normative curves' convention): keeps the HAT "
           "from pitching to keep the feet down", "tracking"),
    Option("smoothness", 1e-6, "per deg²", _W,
           "weight of sum k⁴ (a_k² + b_k²) over the joints' series: keeps unasked-for harmonics small", "tracking"),
    Option("between_weight", 1e4, "per BW²", _W,
           "weight of the mean squared HAT rows midway between the collocation times (1e4: 0.01 BW there costs "
           "1 deg² of tracking)", "tracking"),
    Option("effort", 0.0, "per (BW m)²", _W, "weight of the mean squared joint torques", "tracking"),
    # ground reaction
    Option("grf_template", None, "BW", Template(typical_grf),
           "the vertical GRF template of the left foot over phase (the right half a cycle later)", "ground reaction"),
    Option("grf_weight", 0.0, "per BW²", _W,
           "weight of each foot's mean squared departure from grf_template, at the collocation times and midway",
           "ground reaction"),
    Option("fore_aft_template", None, "BW", Template(typical_fore_aft_grf),
           "the fore-aft GRF template (+ forward) of the left foot over phase", "ground reaction"),
    Option("fore_aft_weight", 0.0, "per BW²", _W, "weight of each foot's mean squared departure from fore_aft_template",
           "ground reaction"),
    Option("total_grf_max", None, "BW", _CAP, "cap on the total vertical GRF of both feet", "ground reaction"),
    Option("total_grf_weight", 0.0, "per BW²", _W, "weight of the mean squared excess over total_grf_max",
           "ground reaction"),
    Option("foot_grf_max", None, "BW", _CAP, "cap on each foot's vertical GRF", "ground reaction"),
    Option("foot_grf_weight", 0.0, "per BW²", _W, "weight of the mean squared excess over foot_grf_max",
           "ground reaction"),
    Option("fore_aft_peak_min", None, "BW", _CAP,
           "floor on each foot's braking and propulsion force where fore_aft_template is within 0.75 of its extremes",
           "ground reaction"),
    Option("fore_aft_peak_weight", 0.0, "per BW²", _W, "weight of the mean squared shortfall under fore_aft_peak_min",
           "ground reaction"),
    # the feet
    Option("touchdown_weight", 0.0, "per mm²", _W,
           "weight of a foot's mean squared height where grf_template loads it (> 0.05 BW)", "feet"),
    Option("liftoff_weight", 0.0, "per (0.01 m/s)²", _W,
           "weight of a foot's mean squared rise speed beyond liftoff_share / c (c the contact damping) where "
           "grf_template loads it", "feet"),
    Option("liftoff_share", 1.0, "", Real(0.0, 1.0, strict=True, metavar="S"),
           "the lift-off term's speed limit as a share of 1/c, where the contact law lets go of a rising point",
           "feet"),
    Option("slip_weight", 0.0, "per (BW 0.01 m/s)²", _W,
           "weight of the mean over points of (F_y v_x)², the no-slip term", "feet"),
    Option("double_support", None, "", Real(0.0, 0.5, strict=True, open_high=True, optional=True, metavar="SHARE"),
           "target share of the cycle per step with both feet loaded (a smooth indicator)", "feet"),
    Option("double_support_weight", 0.0, "", _W, "weight of (share / double_support - 1)²", "feet"),
    Option("clearance", None, "m, cycles", Clearance(),
           "left heel and toe at least this height above the ground between these phases (the right foot half a "
           "cycle later): IPOPT's inequalities, Gauss-Newton's hinge", "feet"),
    Option("clearance_weight", 100.0, "per mm²", Real(0.0, strict=True, metavar="W"),
           "Gauss-Newton: weight of the mean squared clearance shortfall", "feet"),
    Option("speed", None, "m/s", Speed(),
           "the walking speed, fixed or within (low, high): Gauss-Newton's hinge (1 per mm/s), IPOPT's bounds", "feet"),
    # stability
    Option("multiplier_bounds", None, "N m/rad, N m s/rad", Bounds(growth=False),
           "at gains P, D the full model's non-unit multipliers within high and the largest beyond low, along the "
           "candidate's own motion (Gauss-Newton only)", "stability", "--multiplier-bound"),
    Option("growth_bounds", None, "N m/rad, N m s/rad, cycles", Bounds(growth=True),
           "at gains P, D the largest amplification ||S^n||_2 of a perturbation after n = 1..cycles within high "
           "(states in SI units; Gauss-Newton only)", "stability", "--growth-bound"),
    Option("stability_weight", 1e4, "", Real(0.0, strict=True, metavar="W"),
           "weight of the stability hinges' squared excess (smoothed over 0.002; 1e4: 0.01 costs 1)", "stability"),
    Option("stability_steps", STABILITY_STEPS, "intervals", Count(2),
           "intervals of the stability terms' grid over one period (even)", "stability"),
    Option("stability_gradient", STABILITY_GRADIENTS[0], "", Choice(*STABILITY_GRADIENTS),
           "the stability terms' gradient: the adjoint of the fast path, or forward differences in every "
           "coefficient (2.5-5 times slower)", "stability"),
    # the solver
    Option("method", METHODS[0], "", Choice(*METHODS),
           "the solver: constrained Gauss-Newton (every term), or IPOPT with a limited-memory Hessian (no "
           "stability terms)", "solver"),
    Option("max_iter", 1000, "iterations", Count(0),
           "the solver's iterations at most; 0 (no step: the start's objective only) needs find_orbit off", "solver"),
    Option("tol", 1e-8, "", Real(0.0, strict=True, metavar="TOL"),
           "Gauss-Newton: relative change of the objective at convergence; IPOPT's tol", "solver"),
    Option("max_wall_time", 600.0, "s", Real(0.0, strict=True, metavar="S"),
           "the solver's wall-time limit (either solver's; with continuation, all stages')", "solver", "--max-time"),
    Option("print_level", 0, "", Count(0), "the solver's output: 0 none; Gauss-Newton prints every iteration at >= 1",
           "solver"),
    Option("continuation", 1, "stages", Count(1),
           "solves whose targets move from the warm start's curves to the target in equal steps", "solver"),
    Option("find_orbit", True, "", Flag(),
           "search the constraint-model orbit of the result from the series' HAT state at phase 0 and store its "
           "state as hat_start", "solver"),
)

BY_NAME = {o.name: o for o in OPTIONS}


def _relations(o: "Options") -> None:
    """The rules between settings: a term's companions, and the solver that has the term."""
    for nm in ("touchdown_weight", "liftoff_weight"):
        if getattr(o, nm) > 0 and o.grf_template is None:
            raise ValueError(f"{nm} needs grf_template: the term wants a foot down where the template loads it")
    if o.fore_aft_peak_min is not None and o.fore_aft_peak_weight > 0 and o.fore_aft_template is None:
        raise ValueError("fore_aft_peak_min needs fore_aft_template: the term holds the force where the template peaks")
    for nm in ("multiplier_bounds", "growth_bounds"):
        if getattr(o, nm) is not None and o.method != "gauss-newton":
            raise ValueError(f"{nm} needs method='gauss-newton' (the IPOPT route has no stability terms)")
    if o.max_iter == 0 and o.find_orbit:
        raise ValueError("max_iter must be >= 1 (0 takes no step: the result would be the warm start, not an optimised "
                         "gait); 0 only evaluates the start's objective, and needs find_orbit off")
    try:
        _core._require_grid_steps(o.stability_steps)
    except ValueError as err:
        raise ValueError(f"stability_steps: {err}") from None
    n = unknowns(o.order, o.hat_order)
    M = 2 * o.hat_order + 1 if o.collocation is None else o.collocation
    if 3 * M >= n:
        raise ValueError(f"collocation: 3 M = {3 * M} HAT constraints need fewer than the {n} unknowns; "
                         f"use M <= {(n - 1) // 3} or a higher order")


class Options:
    """The optimiser's settings, checked: ``Options(order=16, grf_weight=300.0, ...)``; an
    unknown name is a TypeError, a wrong type a TypeError and a wrong value a ValueError, each
    naming the setting. Immutable: ``replace(**changes)`` gives a changed copy; ``changed()``
    the settings that differ from their defaults."""

    __slots__ = tuple(BY_NAME)

    def __init__(self, **values):
        unknown = [k for k in values if k not in BY_NAME]
        if unknown:
            close = difflib.get_close_matches(unknown[0], BY_NAME, 1)
            raise TypeError(f"unknown optimiser option {unknown[0]!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
                            + "; options are " + ", ".join(BY_NAME))
        for o in OPTIONS:
            object.__setattr__(self, o.name, o.rule.check(values[o.name], o.name) if o.name in values else o.default)
        _relations(self)

    @classmethod
    def of(cls, options=None, settings: dict | None = None) -> "Options":
        """``options`` (an Options, a dict of settings or None) with ``settings`` on top."""
        settings = settings or {}
        if options is None:
            return cls(**settings)
        if isinstance(options, Options):
            return options.replace(**settings) if settings else options
        if isinstance(options, dict):
            return cls(**{**options, **settings})
        raise TypeError(f"options must be an optimize.Options, a dict of settings or None, got {type(options).__name__}")

    def __setattr__(self, name, value):
        raise AttributeError("Options are immutable: use replace(**changes)")

    def replace(self, **changes) -> "Options":
        return Options(**{**self.to_dict(), **changes})

    def to_dict(self) -> dict:
        return {o.name: getattr(self, o.name) for o in OPTIONS}

    def changed(self) -> dict:
        return {o.name: getattr(self, o.name) for o in OPTIONS if getattr(self, o.name) != o.default}

    def __eq__(self, other):
        return isinstance(other, Options) and self.to_dict() == other.to_dict()

    def __hash__(self):
        return hash(tuple(self.to_dict().items()))

    def __repr__(self):
        return "Options(" + ", ".join(f"{k}={BY_NAME[k].rule.python(v)}" for k, v in self.changed().items()) + ")"

    def __reduce__(self):
        return (_restore, (self.changed(),))


def _restore(values):
    return Options(**values)


def with_flags(message: str) -> str:
    """An error message with every setting's name replaced by its fit-gait flag."""
    names = sorted(BY_NAME, key=len, reverse=True)
    return re.sub(r"\b(" + "|".join(names) + r")\b", lambda m: BY_NAME[m.group(1)].flag, message)


def markdown_table(command: Options) -> str:
    """Every setting as a Markdown table: name, fit-gait flag, optimize's default and the
    command's (``command``, where it differs), unit, rule and meaning (docs/optimize.md carries it;
    a test compares)."""
    rows = ["| setting | `fit-gait` flag | default | `fit-gait` default | unit | rule | meaning |",
            "|---|---|---|---|---|---|---|"]
    for o in OPTIONS:
        mine = getattr(command, o.name)
        cells = [f"`{o.name}`", f"`{o.flag}`", f"`{o.rule.python(o.default)}`",
                 "" if mine == o.default else f"`{o.rule.show(mine)}`", o.unit, o.rule.text, o.doc]
        rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows)
