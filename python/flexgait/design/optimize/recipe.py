"""Recipes as data: a ``Stage`` is one solve's settings (an ``Options``), the order of its target
fit, and where it starts (the stage before's series, or its gait refitted from its orbit); a
recipe is a sequence of stages, each started from the one before. ``NORMATIVE_STAGES`` is the
recipe of the shipped normative gait (gaits/normative.json, docs/optimize.md), each stage built
from an earlier one by ``replace`` so that it says only what it adds; ``run_recipe`` runs one on
samples, ``normative_gait`` on the normative curves. How the recipe was found, and what was
tried and not kept: docs/notes/2026-12-21-optimiser-recipe-history.md."""

from __future__ import annotations

import os
from dataclasses import dataclass

from ...core.checks import count, flag
from ...protocol.paper import PAPER_D, PAPER_PERIOD, STABLE_P, UNSTABLE_P
from .optimizer import optimize
from .options import Options
from .result import combine_stages
from .stability import GROWTH_CYCLES
from .target import target_from_samples
from .templates import typical_fore_aft_grf, typical_grf

__all__ = ["Stage", "NORMATIVE_RECIPE", "NORMATIVE_STAGES", "REALISM_TERMS", "RECIPE_GRADIENT", "LAST_ITERATIONS",
           "ONE_STAGE", "RECIPES", "normative_stages", "run_recipe", "normative_gait"]

_STAGE_FIELDS = ("target_order", "from_orbit")


@dataclass(frozen=True)
class Stage:
    """One solve of a recipe: its settings, the Fourier order of the fit of the samples it
    tracks, and ``from_orbit``: start from the stage before's gait (its constraint-model orbit
    and x_r refitted) rather than its series."""

    options: Options
    target_order: int = 12
    from_orbit: bool = False

    def __post_init__(self):
        if not isinstance(self.options, Options):
            raise TypeError(f"Stage.options must be an optimize.Options, got {type(self.options).__name__}")
        count(self.target_order, "target_order", 0)
        flag(self.from_orbit, "from_orbit")

    def replace(self, **changes) -> "Stage":
        """A copy with ``changes``: target_order, from_orbit, or any optimiser setting."""
        own = {k: changes.pop(k) for k in _STAGE_FIELDS if k in changes}
        return Stage(self.options.replace(**changes) if changes else self.options,
                     **{"target_order": self.target_order, "from_orbit": self.from_orbit, **own})

    def text(self) -> str:
        """The stage as key=value, its settings that differ from the defaults included."""
        items = dict(self.options.changed(), target_order=self.target_order)
        if self.from_orbit:
            items["from_orbit"] = True
        return ", ".join(f"{k}={getattr(v, '__name__', None) or repr(v)}" for k, v in sorted(items.items()))


# Stage 1: the normative curves tracked at orders the HAT's heel-strike transients need (HAT 60),
# the HAT kept upright and the feet loaded like measured walking without sliding. Converged, it is
# also the start for any user's curves (ONE_STAGE).
NORMATIVE_RECIPE = Stage(Options(order=16, hat_order=60, hat_tilt_weight=1.0, grf_template=typical_grf, grf_weight=300.0,
                                 slip_weight=10.0, max_iter=300), target_order=12)
# The realism targets stage 1 misses, as terms: a speed range, touchdown where the GRF template
# loads a foot, the fore-aft template, a cap on the total vertical GRF, the vertical template at
# twice the weight, swing clearance over the middle 80 % of swing with a 1 mm margin.
REALISM_TERMS = {"speed": (1.12, 1.4), "touchdown_weight": 100.0, "fore_aft_template": typical_fore_aft_grf,
                 "fore_aft_weight": 1000.0, "total_grf_max": 1.35, "total_grf_weight": 1000.0, "grf_weight": 600.0,
                 "clearance": (0.011, 0.64, 0.96)}
# Pinned, so that the recipe does not move with the option's default: the adjoint (forward
# differences take 25 min for the same nine stages, the adjoint 7).
RECIPE_GRADIENT = "adjoint"
# Stages 8-9 need more than 60 iterations with the adjoint gradient: at 60 they stop on a gait
# missing propulsion and slip that does not return from the paper's start.
LAST_ITERATIONS = 150


def normative_stages(gradient: str = RECIPE_GRADIENT, last_iterations: int = LAST_ITERATIONS) -> tuple:
    """The nine stages of the normative recipe with the stability terms' gradient ``gradient``
    and stages 8-9 allowed ``last_iterations``: the defaults are NORMATIVE_STAGES;
    ("differences", 60) the recipe of the gait shipped before (bench/optimize_recipe.py)."""
    stability = {"stability_weight": 1000.0, "stability_gradient": gradient}
    # 3: stability inside the optimisation, within 0.86 at P = 1500 — a margin under the issue's
    # 0.9 for the series' difference from the gait's own orbit (up to 0.02).
    stable = NORMATIVE_RECIPE.replace(max_iter=80, multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86),),
                                      **stability, **REALISM_TERMS)
    # 4: a band around 1500 (within 0.9 at 1700 too) and the paper's instability at 700 (largest
    # modulus beyond 1.02): one stage after 3, not with it, or the steps stall before 1700 is met.
    band = stable.replace(max_iter=60, multiplier_bounds=((STABLE_P, PAPER_D, None, 0.86), (1700.0, PAPER_D, None, 0.9),
                                                          (UNSTABLE_P, PAPER_D, 1.02, None)))
    # 5-9, each from the stage before's gait, in small steps (together, the humps rose and the
    # gait no longer returned from the paper's start). 5-6: a cap on each foot's vertical GRF
    # (the template's mean square pays little for a short push-off peak); 7: the lift-off limit
    # (the toe let go deep, rising faster than 1/c: double support short);
    toe_off = band.replace(foot_grf_max=1.18, foot_grf_weight=30000.0, liftoff_weight=1000.0, from_orbit=True)
    # 8: a slower lift-off with the double-support term, more no-slip (the slower lift-off slid
    # the toe), the bound at 1500 tightened and the transient growth bounded (multipliers within
    # 0.9 allowed a 1570-fold growth out of the basin); 9: more no-slip still.
    double_support = toe_off.replace(liftoff_share=0.8, slip_weight=100.0, double_support=0.10,
                                     double_support_weight=100.0,
                                     multiplier_bounds=((STABLE_P, PAPER_D, None, 0.8), (1700.0, PAPER_D, None, 0.9),
                                                        (UNSTABLE_P, PAPER_D, 1.02, None)),
                                     growth_bounds=((STABLE_P, PAPER_D, GROWTH_CYCLES, 60.0),))
    return (NORMATIVE_RECIPE,
            NORMATIVE_RECIPE.replace(max_iter=60, **REALISM_TERMS),
            stable,
            band,
            band.replace(foot_grf_max=1.22, foot_grf_weight=3000.0, from_orbit=True),
            band.replace(foot_grf_max=1.18, foot_grf_weight=30000.0, from_orbit=True),
            toe_off.replace(liftoff_share=0.85),
            double_support.replace(max_iter=last_iterations),
            double_support.replace(slip_weight=1000.0, max_iter=last_iterations))


NORMATIVE_STAGES = normative_stages()
# The recipes by name (flexgait fit-gait --recipe NAME).
RECIPES = {"normative": NORMATIVE_STAGES}
# One optimisation of a user's curves (flexgait fit-gait --optimize): the recipe's first stage,
# with the fore-aft template at hand — inert at weight 0 — so that its terms' flags need no other.
ONE_STAGE = NORMATIVE_RECIPE.options.replace(fore_aft_template=typical_fore_aft_grf)


def run_recipe(model, phase, angles: dict, stages, period: float = PAPER_PERIOD, *, warm_start=None,
               name: str = "normative", source: str = "", **changes):
    """A recipe on joint-angle samples (rad at ``phase``, cycles; period in s): each stage's
    target fitted at its order, each stage started from the one before (the first from
    ``warm_start``, default the designed gait). ``changes`` (settings, target_order or
    from_orbit) apply to every stage; every stage is checked before the first solve. Returns the
    OptimizedGait of the last stage — iterations and solve time summed, ``log`` each stage's
    report, ``earlier_stages`` the solves before it."""
    stages = tuple(stages)
    if not stages or not all(isinstance(st, Stage) for st in stages):
        raise ValueError("stages must be a non-empty sequence of recipe stages (optimize.Stage)")
    stages = tuple(st.replace(**changes) if changes else st for st in stages)
    source = (f"{source or 'flexgait.design.optimize.run_recipe'}, {len(stages)} stage(s); "
              + "; ".join(f"stage {j}: {st.text()}" for j, st in enumerate(stages, 1)))
    done = []
    for st in stages:
        target = target_from_samples(phase, angles, period, st.target_order, name, source)
        start = (done[-1].reference if st.from_orbit else done[-1]) if done else warm_start
        done.append(optimize(model, target, st.options, warm_start=start, name=name, source=source))
    return combine_stages(done, len(stages))


def normative_gait(model, path, stages=NORMATIVE_STAGES, *, warm_start=None, **changes):
    """The gait nearest to the normative curves of ``path`` (the layout of
    flexgait.gait.NORMATIVE_DATA, gait.read_normative_csv; period the paper's) by a recipe, by
    default the shipped gait's (``(NORMATIVE_RECIPE,)`` is its first stage alone), from the
    designed gait or ``warm_start``; ``changes`` apply to every stage (run_recipe). Returns
    (OptimizedGait, phase, angles) — the samples for departure_table."""
    from ...gait import read_normative_csv

    phase, angles = read_normative_csv(path)
    result = run_recipe(model, phase, angles, stages, PAPER_PERIOD, warm_start=warm_start,
                        source=f"flexgait.design.optimize.normative_gait from {os.path.basename(str(path))}", **changes)
    return result, phase, angles
