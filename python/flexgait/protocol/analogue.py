"""The P analogue: the diagonal gain that plays the role of the paper's 700 on a flexgait gait
(the gain at which continuous PD falls from the paper's start, so that an intermittent
controller has something to rescue). The rule and the values per shipped gait are here;
flexgait.experiments.analogue.scan_p_analogue computes them."""

from __future__ import annotations

from ..gait.registry import gait_name

__all__ = ["P_ANALOGUE", "P_ANALOGUE_WITHIN", "P_ANALOGUE_STEP", "p_analogue"]

# The analogue of the paper's P = (700, 700, 700). That gain plays one role in §5: continuous PD
# is unstable there and, from the paper's start (theta + 0.001 rad on x_r(0)), falls within a
# few steps (figure 6b), so that the intermittent controller has something to rescue. Its ratio
# to the paper's stability edge (700 / 890 = 0.79) does not carry over: on flexgait's gaits PD
# just below the edge settles onto another nearby cycle instead of falling (docs/floquet.md,
# "Below the edge"). So the analogue is chosen by the role: the largest P on a grid of step
# P_ANALOGUE_STEP down the diagonal (D = 10) whose run from the paper's start falls before
# t = P_ANALOGUE_WITHIN periods (scan_p_analogue computes it). Values per named gait
# (docs/intermittent.md, "The P analogue"):
#   designed:       edge P = 336; 240-330 do not fall (settle near x_r); 230 falls at 7.56 T,
#                   220 at 5.96 T, 210 at 5.20 T, 200 at 4.72 T  ->  200 (0.60 of the edge)
#   impact-landing: edge P = 771; 760 down to 250 do not fall in 15 cycles (the paper's 700
#                   among them); 240 falls at 14.84 T, 230 at 14.32 T, 220 at 4.98 T  ->  220
#   normative:      edge P = 1010 (a flip); 1010 down to 230 do not fall in 15 cycles (the
#                   paper's 700 among them; stable again for 260-300); 220 falls at 8.19 T,
#                   210 at 6.17 T, 200 at 5.17 T, 190 at 4.63 T  ->  190
P_ANALOGUE_WITHIN = 5
P_ANALOGUE_STEP = 10.0
P_ANALOGUE = {"designed": 200.0, "impact-landing": 220.0, "normative": 190.0}


def p_analogue(gait: str | None = "default") -> float:
    """The P (every joint, N m/rad; D = 10) standing in for the paper's 700 on a named gait
    (P_ANALOGUE, chosen by scan_p_analogue's rule; None and "default" name the default gait)."""
    key = gait_name(gait)
    if key not in P_ANALOGUE:
        raise ValueError(f"no documented P analogue for gait {gait!r}; known: {', '.join(P_ANALOGUE)} "
                         "(compute one with scan_p_analogue)")
    return P_ANALOGUE[key]
