"""Study files: the one list of every setting a ``flexgait`` command reads, with its default,
unit, rule and meaning (``settings()``), and the resolution of a TOML study file plus ``--set``
overrides into a checked configuration.

A study file is TOML with the sections of settings()::

    [gait]
    name = "impact-landing"
    [gains]
    P = [700, 700, 700]
    [stability_map]
    points = 16

Defaults that exist elsewhere in flexgait (the paper's D, the intermittent settings, the
variational grid, the reference samples, the integrator options) are read from there, never
retyped. ``--set section.key=value`` takes a TOML value (``--set gains.P=700``,
``--set gait.name=knee-bend``); a bare word is a string.
"""

from __future__ import annotations

import difflib
import inspect
import math
import os
import textwrap
import typing
from dataclasses import dataclass, fields
from typing import Any, Callable

from .. import _core
from ..core import toml
from ..core.checks import MAX_GAIN
from ..core.toml import tomllib
from ..design.ground_frame import GaitDesign
from ..experiments.analogue import scan_p_analogue
from ..experiments.below_edge import DEFAULT_GAINS, MIN_CYCLES, below_edge_run
from ..experiments.returns import check_reference
from ..experiments.study import trace
from ..floquet.continuation import continuation
from ..experiments.structure import STRUCTURE_PARAMETERS as STRUCTURE
from ..gait.registry import NAMED_GAITS
from ..intermittent.controllers import CONTROLLERS, LAWS
from ..plots.reference import MAX_GAITS
from ..protocol.analogue import P_ANALOGUE_WITHIN
from ..protocol.paper import (DIAGONAL, DIAGONAL_START, GAIN_BOX, PAPER_SETTINGS, PAPERS_START_TILT,
                              STABILITY_MAP_POINTS, STABLE_P, WINDOW_GRID)
from .errors import InputError
from .presets import PRESET_DOCS


@dataclass(frozen=True)
class Setting:
    key: str            # "section.name"
    default: Any
    unit: str
    doc: str
    check: Callable     # value -> normalised value, ValueError naming the rule if not
    layout: str = ""    # a file input's accepted layouts and sign conventions (--help prints them)


# --- rules -----------------------------------------------------------------------------------

def _number(v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"must be a number, got {_kind(v)}")
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"must be finite, got {v}")
    return v


def _kind(v) -> str:
    if isinstance(v, str):  # the text itself: a bare word given to --set is read as one
        return f"the string {v if len(v) <= 40 else v[:37] + '...'!r}"
    return {bool: "a boolean", list: "a list", dict: "a table"}.get(type(v), type(v).__name__)


def real(low: float | None = None, high: float | None = None, open_low=False, open_high=False):
    def check(v):
        v = _number(v)
        if low is not None and (v < low or (open_low and v == low)):
            raise ValueError(f"must be {'>' if open_low else '>='} {low:g}, got {v:g}")
        if high is not None and (v > high or (open_high and v == high)):
            raise ValueError(f"must be {'<' if open_high else '<='} {high:g}, got {v:g}")
        return v
    check.rule = ("number" + (f" {'>' if open_low else '>='} {low:g}" if low is not None else "")
                  + (f", {'<' if open_high else '<='} {high:g}" if high is not None else ""))
    return check


def integer(low: int, high: int | None = None):
    def check(v):
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"must be an integer, got {_kind(v) if not isinstance(v, float) else v}")
        if v < low or (high is not None and v > high):
            raise ValueError(f"must be between {low} and {high}, got {v}" if high is not None else
                             f"must be >= {low}, got {v}")
        return v
    check.rule = f"integer >= {low}" + (f", <= {high}" if high is not None else "")
    return check


def _of_type(kind, rule: str):
    def check(v):
        if not isinstance(v, kind):
            raise ValueError(f"must be {rule}, got {_kind(v)}")
        return v
    check.rule = rule
    return check


text = _of_type(str, "a string")


def _nonempty(v):
    if text(v) == "":
        raise ValueError("must not be empty (\"\" has no meaning here), got \"\"")
    return v


_nonempty.rule = "a non-empty string"
boolean = _of_type(bool, "true or false")


def choice(*options):
    def check(v):
        v = text(v)
        if v not in options:
            close = difflib.get_close_matches(v, options, 1)
            raise ValueError(f"must be one of {', '.join(options)}, got {v!r}"
                             + (f" (did you mean {close[0]!r}?)" if close else ""))
        return v
    check.rule = "one of " + ", ".join(options)
    return check


def gain(v):
    """A gain (P, D, P+, D+, a map's axis): one rule, flexgait.core.checks.MAX_GAIN's bound."""
    v = _number(v)
    if v < 0.0:
        raise ValueError(f"must be >= 0 (a gain), got {v:g}")
    if v > MAX_GAIN:
        raise ValueError(f"must be <= {MAX_GAIN:g} (the largest gain the integrators resolve: "
                         f"flexgait.core.checks.MAX_GAIN), got {v:g}")
    return v


gain.rule = f"number >= 0, <= {MAX_GAIN:g}"


def _each(values: list, one, label=lambda i: f"entry {i}") -> list:
    """``one`` of each entry; its ValueError prefixed with the entry's label."""
    out = []
    for i, x in enumerate(values):
        try:
            out.append(one(x))
        except ValueError as err:
            raise ValueError(f"{label(i)}: {err}") from None
    return out


def triple():
    """A gain for all three joints or [ankle, knee, hip]."""
    one = gain

    def check(v):
        if isinstance(v, list):
            if len(v) != 3:
                raise ValueError(f"must be a number or [ankle, knee, hip], got a list of {len(v)}")
            return _each(v, one, lambda i: f"entry {i} ({('ankle', 'knee', 'hip')[i]})")
        x = one(v)
        return [x, x, x]
    check.rule = f"{gain.rule} or [ankle, knee, hip]"
    return check


def numbers(length: int | None = None, one=None, empty: bool = False, single: bool = False):
    """A list of numbers: ``length`` of them (else one or more; none too with ``empty``), each
    checked by ``one`` if given (e.g. ``gain``); with ``single`` a bare number too, for a list of one."""
    one = one or _number

    def check(v):
        if single and isinstance(v, (int, float)) and not isinstance(v, bool):
            v = [v]
        if not isinstance(v, list) or (not v and not empty) or (length is not None and len(v) != length):
            raise ValueError(f"must be a list of {length or ('numbers' if empty else 'one or more numbers')}"
                             + (" numbers" if length else "") + f", got {_kind(v)}"
                             + (f" of {len(v)}" if isinstance(v, list) else ""))
        return _each(v, one)
    check.rule = ("a number or " if single else "") \
        + (f"list of {length} numbers" if length else "list of numbers" + ("" if empty or single else " (one or more)")) \
        + (f", each a {one.rule}" if hasattr(one, "rule") else "")
    return check


def strings(most: int):
    """A list of at most ``most`` strings, possibly none."""
    def check(v):
        if not isinstance(v, list) or len(v) > most or not all(isinstance(x, str) and x for x in v):
            raise ValueError(f"must be a list of at most {most} non-empty strings, got {_kind(v)}"
                             + (f" of {len(v)}" if isinstance(v, list) else ""))
        return list(v)
    check.rule = f"list of at most {most} non-empty strings"
    return check


def with_core(rule, core_check):
    """``rule``, then the C++ core's own check of the value: the core owns that rule, so a value
    it would refuse is refused here, before any work."""
    def check(v):
        v = rule(v)
        try:
            core_check(v)
        except ValueError as err:
            raise ValueError(f"is refused by the core: {err}") from None
        return v
    check.rule = f"{rule.rule}, as the core accepts"
    return check


def names(options):
    one = choice(*options)

    def check(v):
        if not isinstance(v, list) or not v:
            raise ValueError(f"must be a non-empty list of {', '.join(options)}, got {_kind(v)}")
        return [one(x) for x in v]
    check.rule = "list of " + ", ".join(options)
    return check


def _below_one(kind: str):
    """A tolerance: > 0 and < 1 (a relative or absolute error of 1 or more asks for nothing)."""
    rule = real(0.0, 1.0, open_low=True, open_high=True)

    def check(v):
        try:
            return rule(v)
        except ValueError as err:
            raise ValueError(f"{err} ({kind} tolerance: > 0 and < 1)") from None
    check.rule = rule.rule
    return check


def p_value(v):
    """The intermittent experiments' P: "analogue" (flexgait.intermittent.p_analogue) or a gain."""
    if v == "analogue":
        return v
    return triple()(v)


p_value.rule = "\"analogue\", " + triple().rule


def _keyword(function, name: str):
    """The default of a library function's keyword: where that default lives."""
    return inspect.signature(function).parameters[name].default


def _design_settings():
    """``design.<name>`` for every input of GaitDesign, from its fields (default, unit and
    meaning are declared there); GaitDesign itself checks their combinations (_cross_checks)."""
    kinds = typing.get_type_hints(GaitDesign)
    for f in fields(GaitDesign):
        rule = integer(0) if kinds[f.name] is int else real()
        yield Setting(f"design.{f.name}", f.default, f.metadata["unit"], f.metadata["doc"], rule)


# The file inputs' layouts and sign conventions, printed under their keys by --help.
_PARAMETER_FILE = ("JSON or TOML, one table {name: number} of body and contact parameters (names, units and rules: "
                   "docs/model.md); a name not given keeps table 1's")
_GAIT_FILE = ("a gait file is JSON (docs/gait.md): period (s), angle_unit (\"rad\" or \"deg\"), Fourier coefficients "
              "a0, a, b of ankle_left, knee_left, hip_left (the right joints all or none: none is left shifted by T/2), "
              "optional hat_start; angles are ankle dorsiflexion, knee flexion and hip flexion relative to the HAT, "
              "positive; phase 0 = left heel contact")
_NORMATIVE_FILE = ("CSV, one row per sample of the cycle: percent_cycle (0-100 from left heel contact) and, in degrees, "
                   "hip_flexion_mean_deg, knee_flexion_mean_deg, ankle_dorsiflexion_mean_deg, "
                   "pelvic_tilt_anterior_mean_deg (with compare.gaits also the *_sd_deg of each); the left limb, flexion "
                   "and dorsiflexion positive, the hip taken relative to the HAT as hip flexion minus anterior pelvic "
                   "tilt (flexgait.gait.NORMATIVE_DATA is in this layout)")


# --- the list ---------------------------------------------------------------------------------

def _settings() -> tuple[Setting, ...]:
    S, W = PAPER_SETTINGS, WINDOW_GRID
    laws = LAWS
    sim = _core.SimulationOptions()  # the integrator defaults live in the core's option list
    return (
        Setting("body.parameters", "", "", "body/contact parameter file (JSON or TOML); \"\": table 1 of the paper", text,
                _PARAMETER_FILE),
        Setting("gait.name", "default", "", "a shipped gait (" + ", ".join(NAMED_GAITS) + ") or a gait file", _nonempty,
                _GAIT_FILE),
        Setting("gait.speed", 0.0, "m/s", "initial forward speed of the constraint-orbit guess", real()),
        Setting("gait.hat_samples", _core.REFERENCE_SAMPLES, "1", "knots of the HAT table per period",
                integer(16, 1 << 20)),
        Setting("gains.P", [STABLE_P] * 3, "N m/rad", "proportional gains (ankle, knee, hip)", triple()),
        Setting("gains.D", _core.PAPER_D, "N m s/rad", "derivative gain on every joint", gain),
        Setting("integrator.method", "cvode", "", "euler (the paper's), rk4 or cvode", choice("euler", "rk4", "cvode")),
        Setting("integrator.dt", sim.dt, "s", "fixed step of euler and rk4", real(0.0, open_low=True)),
        Setting("integrator.rtol", sim.rtol, "1", "CVODE relative tolerance", _below_one("a relative")),
        Setting("integrator.atol", sim.atol, "1", "CVODE absolute tolerance", _below_one("an absolute")),
        Setting("integrator.max_steps", 1_000_000_000, "1", "euler/rk4: most steps a run may take — a run that needs "
                "more is refused before it starts (0: no limit)", integer(0)),
        Setting("simulate.controller", "PD", "", "torque law: PD (U_ff + PD about x_r) or an intermittent one",
                choice(*laws)),
        Setting("simulate.cycles", 10, "cycles", "gait cycles to simulate", integer(1, 100000)),
        Setting("simulate.perturbation", PAPERS_START_TILT, "rad", "added to theta of x_r(0) at the start (the paper's)",
                real(-0.5, 0.5)),
        Setting("simulate.samples_per_cycle", 200, "1", "samples stored per cycle", integer(2, 100000)),
        Setting("floquet.phi0", 0.0, "1", "phase of the Poincare section", real(0.0, 1.0, open_high=True)),
        Setting("floquet.steps", _core.VARIATIONAL_GRID_STEPS, "1", "grid steps per period of the fast monodromy path",
                with_core(integer(100, 1_000_000), _core._require_grid_steps)),
        Setting("stability_map.lower", GAIN_BOX[0], "N m/rad", "lowest P of each axis", gain),
        Setting("stability_map.upper", GAIN_BOX[1], "N m/rad", "highest P of each axis", gain),
        Setting("stability_map.points", STABILITY_MAP_POINTS, "1", "points per axis (the paper's 16: 100 N m/rad apart on [0, 1500])",
                integer(1, 200)),
        Setting("root_locus.start", list(DIAGONAL_START), "N m/rad", "gains at p = 0", numbers(3)),
        Setting("root_locus.direction", list(DIAGONAL), "1", "gains = start - p * direction", numbers(3)),
        Setting("root_locus.p_from", -STABLE_P, "N m/rad", "first p", real()),
        Setting("root_locus.p_to", STABLE_P, "N m/rad", "last p", real()),
        Setting("root_locus.points", 301, "1", "gain sets along the line", integer(2, 100000)),
        Setting("continuation.start", list(DIAGONAL_START), "N m/rad", "gains at p = 0", numbers(3)),
        Setting("continuation.direction", list(DIAGONAL), "1", "gains = start - p * direction", numbers(3)),
        Setting("continuation.p_from", _keyword(continuation, "p_from"), "N m/rad", "first p (the branch starts on x_r)",
                real()),
        Setting("continuation.p_to", _keyword(continuation, "p_to"), "N m/rad", "last p", real()),
        Setting("continuation.step", _keyword(continuation, "step"), "N m/rad", "first step in p (adapted)",
                real(0.0, open_low=True)),
        Setting("continuation.max_step", _keyword(continuation, "max_step"), "N m/rad", "largest step in p",
                real(0.0, open_low=True)),
        Setting("continuation.max_points", _keyword(continuation, "max_points"), "1", "most points per branch",
                integer(2, 100000)),
        Setting("continuation.switch", _keyword(continuation, "switch"), "",
                "follow the branches leaving each flip and branch point of x_r's branch", boolean),
        Setting("structure.gaits", ["normative", "impact-landing"], "", "gaits of the map (names or files)", strings(8)),
        Setting("structure.x", "contact_damping", "", "parameter of the first axis (docs/model.md)", choice(*STRUCTURE)),
        Setting("structure.x_values", [3.0, 5.0, 8.0, 12.0], "structure.x's", "its values", numbers()),
        Setting("structure.y", "friction_velocity", "", "parameter of the second axis; \"\": one", choice("", *STRUCTURE)),
        Setting("structure.y_values", [0.006, 0.01, 0.02, 0.04], "structure.y's", "its values ([] for one axis)",
                numbers(empty=True)),
        Setting("structure.criticality", False, "", "each loss's criticality too (a continuation across it, ~30 s)",
                boolean),
        Setting("intermittent.P", "analogue", "N m/rad",
                "low stiffness the controllers act at; \"analogue\": the gait's analogue of the paper's 700",
                p_value),
        Setting("intermittent.P_plus", S["P_plus"], "N m/rad", "P+ of U_int (eq. 5.5)", gain),
        Setting("intermittent.D_plus", S["D_plus"], "N m s/rad", "D+ of U_int (eq. 5.5)", gain),
        Setting("intermittent.phi_on", S["phi_on"], "1", "phase the window opens", real(0.0, 1.0, open_high=True)),
        Setting("intermittent.w", S["w"], "s", "window length", real(0.0, open_low=True)),
        Setting("intermittent.controllers", list(CONTROLLERS), "", "controllers compared", names(laws)),
        Setting("intermittent.cycles", 100, "cycles", "cycles per run (the paper's 100)", integer(1, 100000)),
        Setting("window_map.phi_points", W["phi_points"], "1", "phi_on cells (from intermittent.phi_on over the cycle)",
                integer(1, 1000)),
        Setting("window_map.w_points", W["w_points"], "1", "w cells", integer(1, 1000)),
        Setting("window_map.w_from", W["w_from"], "T", "shortest w, as a fraction of T", real(0.0, 0.5, open_low=True)),
        Setting("window_map.w_to", W["w_to"], "T", "longest w, as a fraction of T",
                real(0.0, 0.5, open_low=True, open_high=True)),
        Setting("gain_map.lower", GAIN_BOX[0], "N m/rad", "lowest P of each axis", gain),
        Setting("gain_map.upper", GAIN_BOX[1], "N m/rad", "highest P of each axis", gain),
        Setting("gain_map.points", 8, "1", "points per axis", integer(1, 100)),
        Setting("analogue.P", None, "N m/rad",
                "P on every joint of the P analogue's scan, high to low (unset: a shipped gait's documented analogue "
                "and the P one step above it, the rule's check; any other gait scan_p_analogue's own scan)",
                numbers(one=gain, single=True)),
        Setting("analogue.cycles", _keyword(scan_p_analogue, "cycles"), "cycles",
                "cycles per run of the scan (the rule needs the first few; the settled band more)",
                integer(P_ANALOGUE_WITHIN, 100000)),
        Setting("check_reference.P", list(_keyword(check_reference, "gains")), "N m/rad",
                "P on every joint of the runs started on x_r and from the paper's start", numbers(one=gain, single=True)),
        Setting("check_reference.methods", list(_keyword(check_reference, "methods")), "",
                "integrators of the runs from the paper's start (euler: the paper's, the slow one)",
                names(("euler", "rk4", "cvode"))),
        Setting("compare.normative", "", "", "normative joint-angle curves (CSV) to draw and measure the gait "
                "against; \"\": none", text, _NORMATIVE_FILE),
        Setting("compare.gaits", [], "", "gaits drawn beside this one against the normative curves (compare.png)",
                strings(MAX_GAITS - 1), "each a shipped gait's name or a gait file (as gait.name)"),
        Setting("below_edge.P", list(DEFAULT_GAINS), "N m/rad", "P on every joint, one run each (the designed "
                "gait's edge, where x_r loses stability, is at 336: docs/floquet.md)", numbers(one=gain, single=True)),
        Setting("below_edge.cycles", _keyword(below_edge_run, "cycles"), "cycles", "cycles per run (CVODE)",
                integer(MIN_CYCLES, 100000)),
        *_design_settings(),
        Setting("design_gait.P", [], "N m/rad", "P on every joint at which to print the designed gait's full-model "
                "Floquet multipliers (D = gains.D); []: none", numbers(one=gain, empty=True, single=True)),
        Setting("sweep.workers", 0, "1", "local worker processes (0: every core)", integer(0, 1024)),
        Setting("sweep.scheduler", "", "", "address of a Dask scheduler to run the cells on (tcp://host:8786)", text),
        Setting("sweep.dask", "", "", "\"local\": a Dask LocalCluster of sweep.workers processes", choice("", "local")),
        *(Setting(f"reproduce.{k}", None, "1", f"{doc} (default: the preset's)", integer(1, 100000))
          for k, doc in PRESET_DOCS.items()),
        Setting("output.folder", "results", "", "folder of the result files and figures", _nonempty),
        Setting("output.figures", True, "", "draw the figures of each result (flexgait report draws them later)",
                boolean),
        Setting("output.svg", False, "", "also write SVG figures", boolean),
    )


_CACHE: dict = {}


def settings() -> tuple[Setting, ...]:
    if "s" not in _CACHE:
        _CACHE["s"] = _settings()
    return _CACHE["s"]


def defaults() -> dict:
    """The default configuration as nested sections."""
    out: dict = {}
    for s in settings():
        sec, name = s.key.split(".")
        out.setdefault(sec, {})[name] = s.default
    return out


def parse_value(text_value: str):
    """A ``--set`` value: TOML (numbers, lists, booleans, quoted strings), else the bare string."""
    try:
        return tomllib.loads(f"v = {text_value}")["v"]
    except tomllib.TOMLDecodeError:
        return text_value


def _flatten(data: dict, origin: str, prefix: str = "") -> dict:
    out = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and not prefix:
            out.update(_flatten(v, origin, key + "."))
        elif not prefix:
            raise InputError(f"{origin}: '{key}' must be a section ([{key}]), got {_kind(v)}")
        else:
            out[key] = v
    return out


def resolve(study: str | os.PathLike | None = None, overrides: list[str] = ()) -> dict:
    """The configuration: defaults, then the study file, then ``--set`` items, each checked.
    InputError names the file, the key and the rule."""
    known = {s.key: s for s in settings()}
    given: dict = {}
    if study is not None:
        path = os.fspath(study)
        if os.path.isdir(path):
            raise InputError(f"study file {path!r} is a directory, not a TOML file")
        if not os.path.isfile(path):
            raise InputError(f"study file not found: {path!r}")
        try:
            data = toml.read(path)
        except ValueError as err:
            raise InputError(str(err)) from None
        for key, value in _flatten(data, path).items():
            given[key] = (value, path)
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--set {item!r}: expected section.key=value")
        given[key.strip()] = (parse_value(value.strip()), "--set")
    config = defaults()
    for key, (value, origin) in given.items():
        if key not in known:
            close = difflib.get_close_matches(key, known, 1)
            raise InputError(f"{origin}: unknown study key '{key}'" + (f" (did you mean '{close[0]}'?)" if close else
                                                                     "; see --help for the keys"))
        try:
            v = known[key].check(value)
        except ValueError as err:
            raise InputError(f"{origin}: {key} {err}") from None
        sec, name = key.split(".")
        config[sec][name] = v
    _cross_checks(config, given)
    return config


def _design_check(c: dict, given: dict) -> None:
    """GaitDesign's own rules on the combination of design.* keys: an InputError naming the key
    given that breaks a rule on its own (with the other keys at their defaults), else every
    design key given, together."""
    try:
        GaitDesign(**c["design"])
        return
    except ValueError as err:
        message = str(err)
    mine = [k for k in given if k.startswith("design.")]
    base = defaults()["design"]
    alone = []
    for key in mine:
        try:
            GaitDesign(**dict(base, **{key.split(".")[1]: c["design"][key.split(".")[1]]}))
        except ValueError:
            alone.append(key)
    named = alone or mine
    origins = ", ".join(dict.fromkeys(given[k][1] for k in named))
    values = ", ".join(f"{k} = {toml_value(c['design'][k.split('.')[1]])}" for k in named)
    raise InputError(f"{origins}: {values}{' (together)' if not alone and len(named) > 1 else ''}: {message}")


# Memory a run takes per stored sample (bytes), measured (simulate, 100001 samples): the
# simulation dataset stores 297 (state and x_r 144 each, time 8, "on" 1); the run's peak, with the
# integrator's result, the torques and the feedback it measures, is about 1470.
SAMPLE_BYTES = 1500


def memory_bound() -> int:
    """The most memory (bytes) a study's stored samples may take: half the machine's physical memory."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2
    except (ValueError, OSError, AttributeError):  # no sysconf: 8 GB
        return 8 << 30


def _memory_check(c: dict, given: dict) -> None:
    """cycles x samples per cycle of a run's stored samples, refused above memory_bound()."""
    bound = memory_bound()
    runs = (("simulate.cycles", "simulate.samples_per_cycle", c["simulate"]["samples_per_cycle"]),
            ("intermittent.cycles", "intermittent's traces (flexgait.experiments.trace)",
             _keyword(trace, "samples_per_cycle")))
    for cycles_key, per_key, per in runs:
        sec, name = cycles_key.split(".")
        cycles = c[sec][name]
        need = (cycles * per + 1) * SAMPLE_BYTES
        if need > bound:
            keys = f"{cycles_key} or {per_key}" if per_key.startswith("simulate.") else cycles_key
            raise InputError(f"{cycles_key} = {cycles} x {per} samples per cycle ({per_key}) = {cycles * per + 1} "
                             f"samples of about {SAMPLE_BYTES} bytes each: {need / 1e9:.3g} GB, more than half this "
                             f"machine's memory ({bound / 1e9:.3g} GB); lower {keys}")


def _path_check(c: dict, sec: str) -> None:
    """gains = start - p * direction of section ``sec`` (root_locus, continuation) within [0,
    MAX_GAIN] over [p_from, p_to] (linear in p: the ends decide), refused up front naming the
    keys and the p where a gain leaves the range."""
    r = c[sec]
    for end in ("p_from", "p_to"):
        p = r[end]
        g = [s - p * d for s, d in zip(r["start"], r["direction"])]
        bad = [j for j, x in enumerate(g) if not 0.0 <= x <= MAX_GAIN]
        if not bad:
            continue
        j = bad[0]
        s, d = r["start"][j], r["direction"][j]
        edge = 0.0 if g[j] < 0 else MAX_GAIN
        where = f"; it reaches {edge:g} at p = {(s - edge) / d:g}" if d else ""
        raise InputError(f"{sec}: gains = {sec}.start - p * {sec}.direction must stay in [0, {MAX_GAIN:g}] "
                         f"for p in [{sec}.p_from, {sec}.p_to] = [{r['p_from']:g}, {r['p_to']:g}]; at p = "
                         f"{p:g} ({sec}.{end}) they are [{', '.join(f'{x:g}' for x in g)}]: joint {j} "
                         f"({('ankle', 'knee', 'hip')[j]}) is {g[j]:g}{where}")


def _continuation_check(c: dict) -> None:
    r = c["continuation"]
    if r["max_step"] < r["step"]:
        raise InputError(f"continuation.max_step ({r['max_step']:g}) must be >= continuation.step ({r['step']:g})")
    if r["p_to"] == r["p_from"]:
        raise InputError(f"continuation.p_to must differ from continuation.p_from (both {r['p_from']:g})")
    _path_check(c, "continuation")


def _structure_check(c: dict) -> None:
    from ..core import make_model

    r = c["structure"]
    for bad, why in ((not r["gaits"], "structure.gaits must name at least one gait"),
                     (r["x"] == r["y"], f"structure.x and structure.y must differ (both {r['x']!r})"),
                     (bool(r["y"]) != bool(r["y_values"]), 'structure.y_values must be [] exactly when structure.y = ""')):
        if bad:
            raise InputError(why)
    for axis in ("x", "y"):
        for v in r[f"{axis}_values"]:
            try:
                make_model(None, **{r[axis]: v})
            except ValueError as err:
                raise InputError(f"structure.{axis}_values: {v:g} is refused by the core: {err}") from None


def _cross_checks(c: dict, given: dict) -> None:
    for sec in ("stability_map", "gain_map"):
        if c[sec]["upper"] < c[sec]["lower"]:
            raise InputError(f"{sec}.upper ({c[sec]['upper']:g}) must be >= {sec}.lower ({c[sec]['lower']:g})")
    if c["window_map"]["w_to"] < c["window_map"]["w_from"]:
        raise InputError("window_map.w_to must be >= window_map.w_from")
    if c["sweep"]["scheduler"] and c["sweep"]["dask"]:
        raise InputError("sweep.scheduler and sweep.dask: give one (a scheduler address, or \"local\")")
    _memory_check(c, given)
    _path_check(c, "root_locus")
    _continuation_check(c)
    _structure_check(c)
    _design_check(c, given)


def to_toml(config: dict) -> str:
    """The configuration as a TOML study file (every key, None ones commented out)."""
    doc = {s.key: s for s in settings()}
    lines = []
    for sec, values in config.items():
        lines.append(f"[{sec}]")
        for name, v in values.items():
            s = doc.get(f"{sec}.{name}")
            note = f"  # {s.doc}" + (f" [{s.unit}]" if s and s.unit else "") if s else ""
            lines.append(f"# {name} = (the library's default){note}" if v is None else f"{name} = {toml_value(v)}{note}")
        lines.append("")
    return "\n".join(lines)


def toml_value(v) -> str:
    """A value as TOML text (for --set items and the printed configuration)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def of(sections) -> tuple[Setting, ...]:
    """The settings a command reads: ``sections`` names whole sections ("gait") or single keys
    ("gains.D") of settings()."""
    return tuple(s for s in settings() if s.key in sections or s.key.split(".")[0] in sections)


def help_table(sections) -> str:
    """The keys of ``sections`` (as ``of``) with unit, default, rule and, for a file, its
    layout, for --help."""
    rows = []
    for s in of(sections):
        unit = f" [{s.unit}]" if s.unit and s.unit != "1" else ""
        default = "unset" if s.default is None else toml_value(s.default)
        rows.append(f"  {s.key}{unit} = {default}\n      {s.doc} ({getattr(s.check, 'rule', '')})"
                    + ("\n" + textwrap.fill(s.layout, 100, initial_indent="      file: ", subsequent_indent=" " * 12)
                       if s.layout else ""))
    return "\n".join(rows)


def markdown_table() -> str:
    """Every study key as a Markdown table (docs/cli/README.md carries it; a test compares)."""
    rows = ["| key | default | unit | rule | meaning |", "|---|---|---|---|---|"]
    for s in settings():
        default = "unset" if s.default is None else toml_value(s.default)
        rows.append(f"| `{s.key}` | `{default}` | {s.unit if s.unit not in ('', '1') else ''} | "
                    f"{getattr(s.check, 'rule', '')} | {s.doc} |")
    return "\n".join(rows)


def markdown_layouts() -> str:
    """The file inputs' layouts as a Markdown list (docs/cli/README.md carries it; a test compares)."""
    return "\n".join(f"- `{s.key}`: {s.layout}" for s in settings() if s.layout)
