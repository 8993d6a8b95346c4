"""The desired gait's machinery: joint-angle references fitted from samples, the constraint
model's periodic orbit (eq. 2.3) and the reference limit cycle x_r (eq. 2.12) with its
feed-forward torque U_ff (eq. 2.6).

Joint names and order follow q[3:9] (flexgait.JOINTS): ankle_left, knee_left, hip_left,
ankle_right, knee_right, hip_right (rad; ankle dorsiflexion, knee flexion, hip flexion positive).
"""

from __future__ import annotations

import numpy as np

from .. import _core
from .._core import (JOINTS, PAPER_PERIOD, REFERENCE_SAMPLES, JointReference, OrbitOptions, PeriodicOrbit,
                     ReferenceCycle, fit_fourier)
from ..core.checks import number, vector
from ..core.options import with_options

__all__ = ["fit_reference", "constraint_orbit", "reference_cycle"]


def fit_reference(phase: np.ndarray, angles: dict[str, np.ndarray], period: float = PAPER_PERIOD, order: int = 8,
                  name: str = "", source: str = "") -> JointReference:
    """Fit periodic series of ``order`` to joint angles (rad) sampled at ``phase`` (cycle
    fractions in [0, 1), phase 0 = left heel contact). ``angles`` has the three left joints
    (the right limb is then the left one half a period later) or all six; ``period`` in s. A fit
    whose RMS error is not finite (samples too large) is a ValueError naming the joint."""
    if not isinstance(angles, dict):
        raise TypeError(f"angles must be a dict of joint name -> samples (rad), got {type(angles).__name__}")
    phase = vector(phase, "phase")
    period = number(period, "period (s)", 0.0, strict=True)
    t = phase * period
    given = [j for j in JOINTS if j in angles]
    unknown = set(angles) - set(JOINTS)
    if unknown:
        raise ValueError(f"unknown joint(s) {sorted(unknown)}; joints are {JOINTS}")
    for j in JOINTS[:3]:
        if j not in angles:
            raise ValueError(f"missing joint '{j}'")
    if len(given) not in (3, 6):
        raise ValueError("give the three left-limb joints, or all six")
    series, ys = [], {}
    for j in given:
        y = vector(angles[j], f"angles['{j}']")
        if y.shape != phase.shape:
            raise ValueError(f"angles['{j}'] has shape {y.shape}, phase {phase.shape}: one angle per phase")
        series.append(fit_fourier(t, y, period, order))
        ys[j] = y
    ref = JointReference(period, series, name, source)
    q = np.atleast_2d(ref.evaluate(t)[0])
    for j in given:
        with np.errstate(over="ignore", invalid="ignore"):
            rms = float(np.sqrt(np.mean((q[:, JOINTS.index(j)] - ys[j]) ** 2)))
        if not np.isfinite(rms):
            raise ValueError(f"the fit of '{j}' has a non-finite RMS error ({rms} rad): its samples are too large to "
                             "fit (angles in rad)")
    return ref


def constraint_orbit(model, reference: JointReference, hat_guess=None, options: OrbitOptions | None = None,
                     **option_values) -> PeriodicOrbit:
    """The constraint model's periodic gait qbar(t) of eq. (2.3) by simulation and Newton shooting.

    hat_guess: (theta, x, y, dtheta, dx, dy) at phase 0 (rad, m, rad/s, m/s); default the gait
    file's ``hat_start``, else upright at the height where the reference posture of phase 0
    stands, moving forward at ``start_speed``. ``options`` (OrbitOptions) or its fields as
    keywords; ``transient_cycles`` left at -1 runs none from ``hat_start`` (a point of the
    orbit) and 10 otherwise."""
    opt = with_options(OrbitOptions, options, option_values, "constraint_orbit")
    if hat_guess is not None:
        hat_guess = np.asarray(hat_guess, float)
    return _core.constraint_orbit(model, reference, hat_guess, opt)


def reference_cycle(model, reference: JointReference, orbit: PeriodicOrbit | None = None,
                    samples: int = REFERENCE_SAMPLES, options: OrbitOptions | None = None) -> ReferenceCycle:
    """x_r (eq. 2.12) of a reference: its constraint-model orbit (found with ``options`` when not
    given), the HAT motion tabulated over ``samples`` knot intervals per period with its rate,
    acceleration and jerk and read back by septic Hermite interpolation (``fit_residual``: its
    largest error midway between knots, rad and m)."""
    if orbit is not None and not isinstance(orbit, PeriodicOrbit):
        raise TypeError(f"orbit must be a PeriodicOrbit or None, got {type(orbit).__name__}")
    options = options if options is not None else OrbitOptions()
    orbit = orbit or constraint_orbit(model, reference, options=options)
    if not orbit.converged:
        raise RuntimeError(f"no periodic orbit: {orbit.message}")
    return _core.reference_cycle(model, reference, orbit, samples, options)

