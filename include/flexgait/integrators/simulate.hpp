// One call for every method: forward Euler, RK4 or CVODE, by SimulationOptions::method.
#pragma once

#include "flexgait/integrators/cvode.hpp"
#include "flexgait/integrators/fixed_step.hpp"

namespace flexgait {

template <class Law>
SimulationResult simulate(const Model& model, const Law& law, const Vec18& x0, double t0, double t1,
                          const SimulationOptions& opt = {}) {
  if (opt.method == Method::kCVODE) return integrate_cvode(model, law, x0, t0, t1, opt);
  return integrate_fixed_step(model, law, x0, t0, t1, opt);
}

}  // namespace flexgait
