"""Where the paper's structure comes from (issue 28; docs/floquet.md, "The paper's structure"):
for one configuration — a gait and the body and contact parameters the paper does not publish —
x_r's first loss of stability on the diagonal (its P and kind, from the root locus), its dominant
multiplier at UNSTABLE_P, whether PD from the paper's start falls within PAPER_FALL_STEPS steps
just below the loss and at UNSTABLE_P, the realism targets met, optionally the loss's criticality
(floquet.continuation), and whether all of it is the paper's structure (PAPER_STRUCTURE)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from .._core import PAPER_D
from ..core import checks
from ..core.model import make_model
from ..gait.measures import measure_walking, realism_checks
from ..gait.reference import constraint_orbit, reference_cycle
from ..gait.registry import NORMATIVE_DATA, gait_from_argument
from ..protocol.paper import DIAGONAL, DIAGONAL_START, PAPER_LOSS_P, STABLE_P, UNSTABLE_P
from .returns import return_from_papers_start

__all__ = ["PAPER_LOSS_P", "PAPER_LOSS_SPAN", "PAPER_FALL_STEPS", "PAPER_REALISM_MIN", "BELOW_SHARE",
           "STRUCTURE_PARAMETERS", "StructurePoint", "StructureMap", "structure_point", "structure_map",
           "structure_configurations", "point_record", "point_from_record", "fall_cycle"]

# The paper's structure (figure 4, §4; claims 1 and 4; issue 28), each written once here:
# x_r loses stability on the diagonal by a complex pair within +-PAPER_LOSS_SPAN of PAPER_LOSS_P;
PAPER_LOSS_SPAN = 0.15
# PD from the paper's start falls "within a few steps" (claim 1): within this many steps, two a cycle;
PAPER_FALL_STEPS = 10
# and the gait stays realistic: at least this many of the realism targets met (gait.measures).
PAPER_REALISM_MIN = 10
# "Just below" the loss, where whether PD falls tells a subcritical loss (nothing nearby to walk
# on) from a supercritical one: this share of the loss's P.
BELOW_SHARE = 0.97
# The parameters the paper does not publish that a map may vary (flexgait._core parameter names):
# the contact law's stiffness, damping and smoothing, its friction and friction smoothing, and
# where the heel and toe points are.
STRUCTURE_PARAMETERS = ("contact_stiffness", "contact_damping", "contact_smoothing", "friction_coefficient",
                        "friction_velocity", "heel_offset", "foot_height", "length_foot")
# How far either side of the loss the continuation that decides its criticality runs (N m/rad).
_CRITICALITY_SPAN = 20.0


@dataclass(frozen=True)
class StructurePoint:
    """One configuration's structure on the diagonal P = STABLE_P - p (D = ``D``; N m/rad).

    ``max_stable``: x_r's largest multiplier modulus at STABLE_P (x translation excluded).
    ``loss_p``: the P of the first crossing out of the unit circle below STABLE_P (NaN when x_r
    is unstable at STABLE_P or never loses stability), ``loss_kind`` its LocusEvent kind
    ("neimark_sacker", "flip", "transcritical", "pitchfork"; None without a loss) and
    ``loss_multiplier`` where it crosses. ``dominant``: x_r's multiplier of largest modulus at
    UNSTABLE_P (x translation excluded). ``fall_below`` / ``fall_unstable``: the cycle (t / T) at
    which PD from the paper's start falls at BELOW_SHARE * loss_p / at UNSTABLE_P, NaN when it
    walks PAPER_FALL_STEPS steps. ``realism``: (target, met) of gait.measures.realism_checks.
    ``criticality``: of the loss, from floquet.continuation ("supercritical", "subcritical"; None
    when not computed or not decidable, as at a Neimark-Sacker crossing, whose torus is not
    followed). ``error``: why the configuration could not be measured (no constraint orbit, a
    failed run), the other fields NaN / None."""

    gait: str
    parameters: dict = field(default_factory=dict)
    D: float = PAPER_D
    max_stable: float = math.nan
    loss_p: float = math.nan
    loss_kind: str | None = None
    loss_multiplier: complex = complex(math.nan, math.nan)
    dominant: complex = complex(math.nan, math.nan)
    fall_below: float = math.nan
    fall_unstable: float = math.nan
    realism: tuple = ()
    criticality: str | None = None
    error: str | None = None

    @property
    def realism_met(self) -> int:
        return sum(met for _, met in self.realism)

    def checks(self) -> list[tuple[str, bool]]:
        """The paper's structure as criteria (PAPER_STRUCTURE's words), each with whether this
        configuration meets it."""
        lo, hi = PAPER_LOSS_P * (1 - PAPER_LOSS_SPAN), PAPER_LOSS_P * (1 + PAPER_LOSS_SPAN)
        dom = self.dominant
        return [(f"stable at {STABLE_P:g}", bool(self.max_stable < 1.0)),
                (f"lost within {lo:g}-{hi:g}", bool(lo <= self.loss_p <= hi)),
                ("by a complex pair", self.loss_kind == "neimark_sacker"),
                (f"dominant pair at {UNSTABLE_P:g} complex, outside", bool(abs(dom) > 1.0 and abs(dom.imag) > 1e-9)),
                (f"PD falls at {UNSTABLE_P:g} within {PAPER_FALL_STEPS} steps", bool(np.isfinite(self.fall_unstable))),
                (f">= {PAPER_REALISM_MIN} realism targets", self.realism_met >= PAPER_REALISM_MIN)]

    @property
    def paper_structure(self) -> bool:
        """Every criterion of checks() met."""
        return self.error is None and all(met for _, met in self.checks())

    def line(self) -> str:
        """One line: the configuration, its loss, 700's dominant multiplier, the falls, realism."""
        where = ", ".join(f"{k} = {v:g}" for k, v in self.parameters.items()) or "shipped parameters"
        head = f"{self.gait} ({where})"
        if self.error is not None:
            return f"{head}: {self.error}"
        if not self.max_stable < 1.0:
            loss = f"unstable at {STABLE_P:g} ({self.max_stable:.3f})"
        elif np.isnan(self.loss_p):
            loss = f"stable down to P = 0 ({self.max_stable:.3f} at {STABLE_P:g})"
        else:
            crit = f", {self.criticality}" if self.criticality else ""
            loss = f"lost at {self.loss_p:.1f} by {self.loss_kind}{crit}"

        def fall(c):
            return f"falls in cycle {math.ceil(c)}" if np.isfinite(c) else f"walks {PAPER_FALL_STEPS} steps"

        below = "" if np.isnan(self.loss_p) else f"; just below: {fall(self.fall_below)}"
        d = self.dominant
        return (f"{head}: {loss}{below}; at {UNSTABLE_P:g}: dominant {d.real:+.3f}{d.imag:+.3f}i "
                f"(|mu| {abs(d):.3f}), {fall(self.fall_unstable)}; {self.realism_met} of {len(self.realism)} "
                f"realism targets{'; THE PAPER' + chr(39) + 'S STRUCTURE' if self.paper_structure else ''}")


def fall_cycle(model, cycle, P: float, D: float) -> float:
    """The cycle t / T at which PD from the paper's start falls, NaN if it walks PAPER_FALL_STEPS steps."""
    run = return_from_papers_start(model, cycle, P, D, cycles=math.ceil(PAPER_FALL_STEPS / 2), linear=False)
    return float(run.result.t[-1] / cycle.period) if run.fell else math.nan


def _criticality(model, cycle, loss_p: float, kind: str, D: float) -> str | None:
    """The loss's criticality from the branches floquet.continuation switches to there."""
    from ..floquet.continuation import continuation

    p_star = STABLE_P - loss_p
    cont = continuation(model, cycle, p_to=p_star + _CRITICALITY_SPAN, p_from=max(p_star - _CRITICALITY_SPAN, 0.0),
                        D=D, max_points=12, step=5.0, max_step=10.0)
    wanted = {"flip": ("flip",), "transcritical": ("branch_point",), "pitchfork": ("branch_point",)}.get(kind, ())
    e = cont.first_loss(wanted)
    return e.criticality if e is not None else None


def structure_point(gait: str = "default", parameters: dict | None = None, D: float = PAPER_D,
                    criticality: bool = False, body=None) -> StructurePoint:
    """The structure of one configuration: the gait ``gait`` (a name of gait.NAMED_GAITS or a
    gait file) on the body of ``body`` (a parameter file, None for table 1's) with
    ``parameters`` ({name: value} of STRUCTURE_PARAMETERS) changed; D in N m s/rad. With
    ``criticality``, the loss's criticality by a short continuation across it (about 30 s).
    A configuration without a constraint orbit, or whose runs fail, is a StructurePoint with
    ``error`` saying why (a map goes on); bad arguments raise ValueError / TypeError naming them."""
    if parameters is not None and not isinstance(parameters, dict):
        raise TypeError(f"structure_point: parameters must be a dict {{name: value}}, got {type(parameters).__name__}")
    if not isinstance(gait, (str, os.PathLike)) or not str(gait):
        raise TypeError(f"structure_point: gait must be a gait's name or a gait file, got {gait!r}")
    parameters = dict(parameters or {})
    for name, value in parameters.items():
        if name not in STRUCTURE_PARAMETERS:
            raise ValueError(f"structure_point: parameters: {name!r} is not one of {STRUCTURE_PARAMETERS}")
        parameters[name] = checks.number(value, f"parameters[{name!r}]")
    D = checks.gain(D, "D (N m s/rad)")
    criticality = checks.flag(criticality, "criticality")
    model = make_model(body, **parameters)  # ValueError naming a value out of its range
    reference = gait_from_argument(model, gait)
    name = str(gait)
    try:
        orbit = constraint_orbit(model, reference)
        if not orbit.converged:
            return StructurePoint(name, parameters, D, error=f"no constraint orbit: {orbit.message}")
        cycle = reference_cycle(model, reference, orbit)
        return _measure(model, reference, orbit, cycle, name, parameters, D, criticality)
    except (RuntimeError, ValueError, np.linalg.LinAlgError) as err:
        return StructurePoint(name, parameters, D, error=f"{type(err).__name__}: {err}")


def _measure(model, reference, orbit, cycle, name, parameters, D, criticality) -> StructurePoint:
    from ..floquet.analysis import floquet
    from ..floquet.locus import root_locus

    locus = root_locus(model, cycle, DIAGONAL_START, DIAGONAL, D=D)
    max_stable = float(locus.max_multiplier()[0])
    loss = locus.first_loss() if max_stable < 1.0 else None
    at = floquet(model, cycle, UNSTABLE_P, D)
    mu = np.delete(np.asarray(at.multipliers), at.unit_index)
    dominant = complex(mu[np.argmax(np.abs(mu))])
    if dominant.imag < 0:
        dominant = dominant.conjugate()  # a pair's upper member
    walking = measure_walking(model, reference, orbit, NORMATIVE_DATA)
    realism = tuple((target, bool(met)) for target, _, met in realism_checks(walking))
    loss_p = STABLE_P - loss.p if loss is not None else math.nan
    return StructurePoint(
        name, parameters, D, max_stable, loss_p, loss.kind if loss else None,
        complex(loss.multiplier) if loss else complex(math.nan, math.nan), dominant,
        fall_cycle(model, cycle, BELOW_SHARE * loss_p, D) if loss else math.nan,
        fall_cycle(model, cycle, UNSTABLE_P, D), realism,
        _criticality(model, cycle, loss_p, loss.kind, D) if loss and criticality else None)


@dataclass(frozen=True)
class StructureMap:
    """structure_point over gaits x the values of one or two parameters: ``points`` in the
    order of structure_configurations; ``axes`` ((name, values), ...) the parameters varied."""

    gaits: tuple
    axes: tuple
    points: tuple

    def found(self) -> list[StructurePoint]:
        """The configurations with the paper's structure."""
        return [p for p in self.points if p.paper_structure]

    def lines(self) -> list[str]:
        """A line per configuration, then which criteria how many configurations meet."""
        out = [p.line() for p in self.points]
        ok = [p for p in self.points if p.error is None]
        if ok:
            names = [name for name, _ in ok[0].checks()]
            met = np.array([[m for _, m in p.checks()] for p in ok])
            out.append("criteria met: " + "; ".join(f"{n}: {int(c)} of {len(ok)}" for n, c in zip(names, met.sum(0))))
        found = self.found()
        out.append(f"{len(found)} of {len(self.points)} configurations have the paper's structure"
                   + (": " + "; ".join(p.line().split(":")[0] for p in found) if found else ""))
        return out


def structure_configurations(gaits, axes) -> list[tuple[str, dict]]:
    """(gait, {name: value}) for every gait and every combination of the axes' values
    (``axes``: ((name, values), ...), names from STRUCTURE_PARAMETERS; the last axis fastest)."""
    import itertools

    if isinstance(gaits, (str, bytes)) or not isinstance(gaits, (list, tuple)):
        raise TypeError(f"structure map: gaits must be a list of gait names or files, got {type(gaits).__name__}")
    if not all(isinstance(g, str) and g for g in gaits):
        raise TypeError("structure map: every entry of gaits must be a gait's name or a gait file (a non-empty string)")
    if not isinstance(axes, (list, tuple)) or not all(isinstance(a, (list, tuple)) and len(a) == 2 for a in axes):
        raise TypeError("structure map: axes must be a list of (parameter name, values)")
    gaits = tuple(gaits)
    if not gaits:
        raise ValueError("structure map: gaits must name at least one gait")
    checked = []
    for name, values in axes:
        if name not in STRUCTURE_PARAMETERS:
            raise ValueError(f"structure map: {name!r} is not one of {STRUCTURE_PARAMETERS}")
        values = checks.vector(values, f"values of {name}")
        if values.size == 0:
            raise ValueError(f"structure map: the values of {name} are empty")
        checked.append((name, values))
    if len({n for n, _ in checked}) != len(checked):
        raise ValueError("structure map: a parameter is varied on two axes")
    return [(g, {n: float(v) for (n, _), v in zip(checked, combo)})
            for g in gaits for combo in itertools.product(*(v for _, v in checked))]


def structure_map(gaits, axes, D: float = PAPER_D, criticality: bool = False, body=None) -> StructureMap:
    """structure_point for every configuration of structure_configurations(gaits, axes), one
    after the other (the command flexgait structure-map runs them as a resumable sweep)."""
    configs = structure_configurations(gaits, axes)
    points = tuple(structure_point(g, p, D, criticality, body) for g, p in configs)
    return StructureMap(tuple(str(g) for g in gaits), tuple((n, tuple(map(float, v))) for n, v in axes), points)


def point_record(p: StructurePoint) -> dict:
    """A StructurePoint as plain JSON values (complex as [re, im], NaN as None): what a sweep
    cell stores and a result file carries."""
    import dataclasses

    checks.instance(p, StructurePoint, "p", "a StructurePoint")

    def plain(v):
        if isinstance(v, complex):
            return [plain(v.real), plain(v.imag)]
        if isinstance(v, float):
            return None if math.isnan(v) else v
        if isinstance(v, (tuple, list)):
            return [plain(x) for x in v]
        return v

    return {f.name: plain(getattr(p, f.name)) for f in dataclasses.fields(p)}


def point_from_record(r: dict) -> StructurePoint:
    """The StructurePoint of point_record's ``r``; ValueError naming ``r`` for a record of
    another layout."""
    if not isinstance(r, dict):
        raise TypeError(f"point_from_record: r must be a dict (a point_record), got {type(r).__name__}")
    num = lambda v: math.nan if v is None else float(v)  # noqa: E731
    z = lambda v: complex(num(v[0]), num(v[1]))  # noqa: E731
    try:
        return _from_record(r, num, z)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as err:
        raise ValueError(f"point_from_record: r is not a StructurePoint's record ({type(err).__name__}: {err})") from None


def _from_record(r, num, z) -> StructurePoint:
    return StructurePoint(str(r["gait"]), {str(k): float(v) for k, v in r["parameters"].items()}, float(r["D"]),
                          num(r["max_stable"]), num(r["loss_p"]), r["loss_kind"], z(r["loss_multiplier"]),
                          z(r["dominant"]), num(r["fall_below"]), num(r["fall_unstable"]),
                          tuple((str(t), bool(m)) for t, m in r["realism"]), r["criticality"], r["error"])
