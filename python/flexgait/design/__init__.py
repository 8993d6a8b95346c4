"""Gait design and optimisation: the ground-frame design of a walking gait (``ground_frame``,
docs/designed_gait.md) and the optimiser that finds the dynamically consistent gait nearest
joint-angle curves (``optimize``, docs/optimize.md)."""

from __future__ import annotations

from .ground_frame import DesignedGait, GaitDesign, design_gait, design_reference

__all__ = ["GaitDesign", "DesignedGait", "design_gait", "design_reference"]
