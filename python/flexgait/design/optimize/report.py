"""What an optimised gait is worth, as text: how far it moved from the data (``departure_table``,
``departure_lines``, with the gait-cycle phase of the largest departure), its walking measured
against the realism targets with the full model's stability and its return from the paper's start
(``walking_report``), and the end of every optimisation command (``report_and_save``)."""

from __future__ import annotations

import sys

import numpy as np

from ...core.names import JOINTS
from ...gait import JointReference, reference_cycle
from ...protocol.paper import PAPER_D, PAPERS_START_TILT, STABLE_P, UNSTABLE_P
from .result import OptimizedGait
from .stability import GROWTH_CYCLES
from .target import DEG

__all__ = ["departure_table", "departure_lines", "gait_phase_name", "walking_report", "report_and_save"]

# The phases of the gait cycle (Perry's, for the limb whose heel contact is phase 0), to say
# where a departure from the data lies.
_GAIT_PHASES = ((0.12, "loading response"), (0.31, "mid-stance"), (0.50, "terminal stance"), (0.62, "pre-swing"),
                (0.75, "initial swing"), (0.87, "mid-swing"), (1.0, "terminal swing"))


def departure_table(reference: JointReference, phase, angles: dict) -> list[tuple[str, float, float, float]]:
    """How far a gait moved from data: per joint in ``angles`` (rad samples at ``phase``, cycles), the RMS
    departure (deg), the largest departure (deg, signed: gait minus data) and its phase."""
    phase = np.asarray(phase, float)
    q = np.asarray(reference.evaluate(phase * reference.period)[0])
    out = []
    for k, j in enumerate(JOINTS):
        if j in angles:
            d = (q[:, k] - np.asarray(angles[j], float)) / DEG
            i = int(np.argmax(np.abs(d)))
            out.append((j, float(np.sqrt(np.mean(d ** 2))), float(d[i]), float(phase[i])))
    return out


def gait_phase_name(phase: float) -> str:
    """The gait-cycle phase (Perry) of ``phase`` (cycles, 0 = heel contact of the limb)."""
    u = float(np.mod(phase, 1.0))
    return next(name for end, name in _GAIT_PHASES if u < end)


def departure_lines(table) -> list[str]:
    """The departure table of ``departure_table`` as text."""
    out = [f"{'joint':>12}  {'RMS deg':>8}  {'largest deg':>11}  {'at phase':>8}  where"]
    for j, rms, big, ph in table:
        out.append(f"{j:>12}  {rms:8.2f}  {big:+11.2f}  {ph:8.3f}  {gait_phase_name(ph)}")
    return out


def walking_report(model, result: OptimizedGait, normative) -> list[str]:
    """An optimised gait with a converged orbit measured: measure_walking's lines, the realism
    targets met and missed, the full model's largest multiplier at P = STABLE_P and UNSTABLE_P
    (D = 10) on its own x_r, its transient growth at STABLE_P over GROWTH_CYCLES cycles, and
    whether it returns to x_r from the paper's start at STABLE_P
    (experiments.return_from_papers_start, 10 cycles: a multiplier within 0.9 does not guarantee
    it, docs/optimize.md)."""
    from ... import floquet
    from ...experiments.returns import return_from_papers_start
    from ...gait.measures import measure_walking, realism_lines

    m = measure_walking(model, result.reference, result.orbit, normative)
    cycle = reference_cycle(model, result.reference, result.orbit)
    warned = [f"warning: {w}" for w in m.warnings()]
    back = return_from_papers_start(model, cycle, STABLE_P)
    fl = {P: floquet.floquet(model, cycle, P) for P in (STABLE_P, UNSTABLE_P)}
    growth = floquet.transient_growth(fl[STABLE_P], GROWTH_CYCLES)
    return warned + m.lines() + realism_lines(m) + [
        f"full model, P = {P:g}, D = {PAPER_D:g}: max |multiplier| (x translation excluded) "
        f"{f.max_multiplier:.3f}" for P, f in fl.items()] + [
        f"full model, P = {STABLE_P:g}, D = {PAPER_D:g}: largest growth ||S^n||_2 over n = 1..{GROWTH_CYCLES} "
        f"{growth.max():.3g} (cycle {int(growth.argmax()) + 1}; floquet.transient_growth)",
        f"from the paper's start (theta + {PAPERS_START_TILT:g} rad), P = {STABLE_P:g}: {back.summary()}"]


def report_and_save(model, result: OptimizedGait, normative, output=None, indent: str = "") -> int:
    """Prints walking_report (each line after ``indent``) and writes the gait file to ``output``
    if given: 0; without a converged constraint-model orbit an error on stderr, nothing
    written: 1. What flexgait fit-gait and the optimisation benches end with."""
    if result.orbit is None or not result.orbit.converged:
        print("error: no constraint-model orbit: nothing measured or written", file=sys.stderr)
        return 1
    for line in walking_report(model, result, normative):
        print(indent + line)
        if line.startswith("warning: "):  # said where a script looks for trouble too
            print(f"flexgait: {line}", file=sys.stderr)
    if output:
        result.reference.save(output)
        print(f"{indent}wrote {output}")
    return 0


