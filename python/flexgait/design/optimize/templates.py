"""Typical ground reactions of one foot over the gait cycle, shaped like measured walking: the
templates the GRF terms pull the optimised gait's forces towards (``grf_template``,
``fore_aft_template``). Templates, not data: the shipped normative curves are joint angles only."""

from __future__ import annotations

import numpy as np

__all__ = ["typical_grf", "typical_fore_aft_grf"]

# Vertical (phase, BW): loading to 1.15 BW at 12 %, valley 0.75 BW at 30 %, push-off 1.15 BW at
# 48 %, toe-off at 60 %.
_TYPICAL_GRF = (np.array([0.0, 0.02, 0.06, 0.12, 0.20, 0.30, 0.40, 0.48, 0.54, 0.58, 0.60, 1.0]),
                np.array([0.0, 0.15, 0.75, 1.15, 0.95, 0.75, 0.90, 1.15, 0.70, 0.15, 0.0, 0.0]))
# Fore-aft (phase, BW; + forward): braking to -0.2 BW at 10 %, one crossing at mid-stance (30 %),
# propulsion to +0.2 BW at 50 %, toe-off at 60 %.
_TYPICAL_FORE_AFT = (np.array([0.0, 0.02, 0.10, 0.20, 0.30, 0.40, 0.50, 0.56, 0.60, 1.0]),
                     np.array([0.0, -0.05, -0.20, -0.12, 0.0, 0.12, 0.20, 0.10, 0.0, 0.0]))


def typical_grf(phase) -> np.ndarray:
    """A typical vertical ground reaction of the left foot (body weights) at ``phase`` (cycles):
    two humps of 1.15 BW with a 0.75 BW valley, heel contact at 0 and toe-off at 0.6. A template
    for the ``grf_template`` term, not data."""
    phase = np.mod(np.asarray(phase, float), 1.0)
    return np.interp(phase, *_TYPICAL_GRF)


def typical_fore_aft_grf(phase) -> np.ndarray:
    """A typical fore-aft ground reaction of the left foot (body weights, + forward) at ``phase``
    (cycles): braking to -0.2 BW at 0.10, one crossing at mid-stance (0.30), propulsion to
    +0.2 BW at 0.50, toe-off at 0.6. A template for the ``fore_aft_template`` term, not data."""
    phase = np.mod(np.asarray(phase, float), 1.0)
    return np.interp(phase, *_TYPICAL_FORE_AFT)
