#include "flexgait/gait/reference_cycle.hpp"

#include "flexgait/integrators/cvode.hpp"

#include <stdexcept>

namespace flexgait {

ReferenceCycle make_reference_cycle(const Model& model, const JointReference& ref, const PeriodicOrbit& orbit, int hat_order,
                                    int samples, const OrbitOptions& opt) {
  if (!orbit.converged) throw std::invalid_argument("make_reference_cycle: the periodic orbit did not converge: " + orbit.message);
  if (samples < 2 * hat_order + 1) throw std::invalid_argument("make_reference_cycle: samples must be >= 2 hat_order + 1");
  const double T = ref.period;
  const ConstraintModelLaw law(model, ref);
  SimulationOptions o = detail::quiet_cvode(opt.rtol, opt.atol, opt.fall);
  for (int i = 0; i < samples; ++i) o.t_eval.push_back(T * i / samples);
  const SimulationResult r = integrate_cvode(model, law, orbit.x0, 0.0, T, o);
  if (!r.success()) throw std::runtime_error("make_reference_cycle: sampling the orbit failed: " + r.message);
  ReferenceCycle c;
  c.joints = ref;
  c.period = T;
  c.speed = orbit.stride / T;
  c.x_start = orbit.x0(kX);
  std::vector<double> th(samples), y(samples), xw(samples);
  for (int i = 0; i < samples; ++i) {
    th[i] = r.x[i](kTheta);
    y[i] = r.x[i](kY);
    xw[i] = r.x[i](kX) - c.x_start - c.speed * r.t[i];
  }
  c.theta = fit_fourier(r.t, th, T, hat_order);
  c.y = fit_fourier(r.t, y, T, hat_order);
  c.x_wave = fit_fourier(r.t, xw, T, hat_order);
  for (int i = 0; i < samples; ++i) {
    c.fit_residual[0] = std::max(c.fit_residual[0], std::abs(c.theta(r.t[i]) - th[i]));
    c.fit_residual[1] = std::max(c.fit_residual[1], std::abs(c.x_wave(r.t[i]) - xw[i]));
    c.fit_residual[2] = std::max(c.fit_residual[2], std::abs(c.y(r.t[i]) - y[i]));
  }
  return c;
}

}  // namespace flexgait
