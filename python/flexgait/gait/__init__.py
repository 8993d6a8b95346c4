"""The desired gait: joint-angle references (Fourier series), gait files and CSV samples, the
named gaits and the default, the constraint model's periodic orbit, the reference limit cycle
x_r (eq. 2.12), the feed-forward torque U_ff (eq. 2.6), and the walking measures of any gait
(``flexgait.gait.measures``)."""

from __future__ import annotations

from .._core import (JOINTS, REFERENCE_SAMPLES, ConstraintModelLaw, FourierSeries, JointReference, OrbitOptions,
                     PeriodicOrbit, ReferenceCycle, TrackingLaw, fit_fourier, knee_bend_reference)
from . import measures
from .files import gait_csv_period, read_gait_csv, read_normative_csv, read_normative_sd
from .reference import constraint_orbit, fit_reference, reference_cycle
from .registry import (DEFAULT_GAIT, DEFAULT_GAIT_NAME, DESIGNED_GAIT, GAIT_FILES, IMPACT_LANDING_GAIT, NAMED_GAITS,
                       NORMATIVE_DATA, NORMATIVE_GAIT, default_gait, designed_gait, gait_file, gait_from_argument,
                       gait_name, impact_landing_gait, load_gait)

__all__ = [
    "JOINTS", "REFERENCE_SAMPLES", "FourierSeries", "JointReference", "ConstraintModelLaw", "OrbitOptions",
    "PeriodicOrbit", "ReferenceCycle", "TrackingLaw", "fit_fourier", "knee_bend_reference", "fit_reference",
    "read_gait_csv", "gait_csv_period", "read_normative_csv", "read_normative_sd", "load_gait", "default_gait",
    "designed_gait", "impact_landing_gait", "gait_from_argument", "gait_name", "gait_file", "DEFAULT_GAIT", "DEFAULT_GAIT_NAME",
    "DESIGNED_GAIT", "GAIT_FILES", "IMPACT_LANDING_GAIT", "NORMATIVE_GAIT", "NORMATIVE_DATA", "NAMED_GAITS",
    "constraint_orbit", "reference_cycle", "measures",
]
