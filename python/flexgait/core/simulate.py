"""Simulation: one call like scipy.integrate.solve_ivp, a result with t, y, status, message
and counters (the C++ integrators: forward Euler, RK4, CVODE)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .._core import Model, SimulationOptions, SimulationResult
from .options import options_table, with_options

__all__ = ["simulate", "SimulationInterrupted"]

# The torque laws the core integrates (one binding each, python/src/common.hpp bind_law).
_LAWS = (_core.PDControl, _core.TrackingLaw, _core.ConstraintModelLaw, _core.IntermittentLaw, _core.PythonLaw)
_LAW_NAMES = ("PDControl, flexgait.gait.TrackingLaw, flexgait.gait.ConstraintModelLaw, an intermittent law (SMC, LCC) "
              "or PythonLaw")


class SimulationInterrupted(KeyboardInterrupt):
    """Ctrl-C during ``simulate``: a KeyboardInterrupt (so whatever stops on Ctrl-C still stops)
    that keeps what was computed: ``result``, the partial SimulationResult (status
    "interrupted", its ``t`` / ``x`` up to ``t_final``, where it stopped)."""

    def __init__(self, result: SimulationResult):
        super().__init__(f"simulation interrupted at t = {result.t_final:.6g} s")
        self.result = result

    def __reduce__(self):
        # From a worker process to its parent with the result (the default would pass the message).
        return (type(self), (self.result,))


def simulate(model: Model, x0, t_span, law, method: str | None = None, *, options: SimulationOptions | None = None,
             **option_values) -> SimulationResult:
    """Integrate dx/dt = f(x, t) with the torque law ``law`` from ``x0`` over ``t_span`` (s).

    ``law``: PDControl (a posture), flexgait.gait.TrackingLaw (U_ff + PD about x_r, eq. 2.6-2.7),
    flexgait.gait.ConstraintModelLaw (the constraint model) or PythonLaw (a Python callable).

    ``method``: "euler" (the paper's, fixed ``dt``), "rk4" (fixed ``dt``) or "cvode" (BDF with
    the exact Jacobian). ``options``: a SimulationOptions; keyword arguments set its fields:

    {options_table}
    t_eval : sample times (s), sorted, inside ``t_span``, not empty; None: every ``sample_dt``. Samples
        between steps are cubic Hermite interpolants (CVODE: its own interpolant).
    fall : FallCriteria (HAT CoM height, HAT tilt, knee or hip at the ground); a fall ends the
        run with status "fall", its time and gait-cycle index (the law's period T unless
        ``cycle_period`` is given; -1 for a law without one).

    Returns a SimulationResult: ``t`` (N,), ``x`` (N, 18), ``y`` (18, N) as in
    scipy.integrate.solve_ivp, ``events`` (touchdown / liftoff of each point, foot_strike /
    foot_off of each foot, fall), ``t_final``, ``x_final``, ``status`` ("success", "fall",
    "diverged", "solver_failure"; "interrupted" only on SimulationInterrupted's result),
    ``message``, ``success``, ``fall_cycle`` and counters
    ``n_steps``, ``n_rhs``, ``n_jacobian``, ``wall_time`` (s). The GIL is released while it
    runs; Ctrl-C stops it within about 10 ms and raises SimulationInterrupted (a
    KeyboardInterrupt) whose ``result`` is the partial run.
    """
    if not isinstance(model, Model):
        raise TypeError(f"simulate: model must be a flexgait.Model (flexgait.make_model()), got {type(model).__name__}")
    if not isinstance(law, _LAWS):
        raise TypeError(f"simulate: law must be a torque law ({_LAW_NAMES}), got {type(law).__name__}")
    t_eval = option_values.get("t_eval")
    if t_eval is not None and np.size(t_eval) == 0:
        # The core reads an empty t_eval as "none given" and would sample every sample_dt.
        raise ValueError("simulate: t_eval must not be empty (None: a sample every sample_dt; sample_dt <= 0: none)")
    if method is not None:
        option_values["method"] = method
    opt = with_options(SimulationOptions, options, option_values, "simulate")
    result = _core.simulate(model, x0, t_span, law, opt)
    if result.status == "interrupted":
        raise SimulationInterrupted(result)
    return result


simulate.__doc__ = simulate.__doc__.replace("{options_table}", options_table(SimulationOptions.info()))


SimulationResult.y = property(lambda self: self.x.T, doc="sampled states, shape (18, N), as solve_ivp's y")
SimulationResult.__repr__ = lambda self: (
    f"SimulationResult(status='{self.status}', t_final={self.t_final:.6g}, samples={len(self.t)}, "
    f"events={len(self.events)}, n_steps={self.n_steps}, n_rhs={self.n_rhs}, wall_time={self.wall_time:.3g} s, "
    f"message='{self.message}')")


def _event_times(self: SimulationResult, kind: str, point: str | None = None, foot: str | None = None) -> np.ndarray:
    """Times (s) of the events of one kind, optionally of one contact point or foot."""
    return np.array([e.t for e in self.events if e.kind == kind and (point is None or e.point == point)
                     and (foot is None or e.foot == foot)])


SimulationResult.event_times = _event_times
