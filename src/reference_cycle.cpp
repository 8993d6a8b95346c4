#include "flexgait/gait/reference_cycle.hpp"

#include "flexgait/integrators/cvode.hpp"

#include <stdexcept>

namespace flexgait {

ReferenceCycle reference_cycle(const Model& model, const JointReference& ref, const PeriodicOrbit& orbit, int samples,
                               const OrbitOptions& opt) {
  if (!orbit.converged) throw std::invalid_argument("reference_cycle: the periodic orbit did not converge: " + orbit.message);
  detail::require_table_samples(samples);
  opt.validate();
  const double T = ref.period;
  const ConstraintModelLaw law(model, ref);
  // Knots (the last at T) and the midpoints between them in one run.
  SimulationOptions o = detail::quiet_cvode(opt.rtol, opt.atol, opt.fall);
  for (int i = 0; i <= 2 * samples; ++i) o.t_eval.push_back(i == 2 * samples ? T : T * i / (2.0 * samples));
  o.interrupt = opt.interrupt;
  const SimulationResult r = integrate_cvode(model, law, orbit.x0, 0.0, T, o);
  if (r.status == Status::kInterrupted) throw Interrupted("reference_cycle");
  if (!r.success() || static_cast<int>(r.x.size()) != 2 * samples + 1)
    throw std::runtime_error("reference_cycle: sampling the orbit failed: " + r.message);
  ReferenceCycle c;
  c.joints = ref;
  c.period = T;
  c.speed = orbit.stride / T;
  c.x_start = orbit.x0(kX);
  PeriodicTable* tab[3] = {&c.theta, &c.x_wave, &c.y};
  const int idx[3] = {kTheta, kX, kY};
  for (PeriodicTable* p : tab) {
    p->period = T;
    p->y.resize(samples + 1);
    p->dy.resize(samples + 1);
    p->ddy.resize(samples + 1);
    p->dddy.resize(samples + 1);
  }
  detail::InterruptPoll poll(opt.interrupt, 64);
  for (int i = 0; i <= samples; ++i) {
    poll.check("reference_cycle");
    const Vec18& x = r.x[2 * i];
    const double t = r.t[2 * i];
    const auto f = [&](const Vec18& xs, double ts) {
      return detail::state_derivative_unchecked<double>(model, xs, law.torque<double>(xs, ts));
    };
    const Vec18 xd = f(x, t);
    // The jerk: the derivative of f along the orbit's own tangent, by a central difference.
    const double dt = 1e-6;
    const Vec18 jerk = (f(x + dt * xd, t + dt) - f(x - dt * xd, t - dt)) / (2 * dt);
    for (int k = 0; k < 3; ++k) {
      tab[k]->y[i] = x(idx[k]);
      tab[k]->dy[i] = xd(idx[k]);
      tab[k]->ddy[i] = xd(kNq + idx[k]);
      tab[k]->dddy[i] = jerk(kNq + idx[k]);
    }
    tab[1]->y[i] -= c.x_start + c.speed * t;
    tab[1]->dy[i] -= c.speed;
  }
  for (int i = 0; i < samples; ++i) {
    const Vec18& x = r.x[2 * i + 1];
    const double t = r.t[2 * i + 1];
    const double wave = x(kX) - c.x_start - c.speed * t;
    c.fit_residual[0] = std::max(c.fit_residual[0], std::abs(c.theta(t) - x(kTheta)));
    c.fit_residual[1] = std::max(c.fit_residual[1], std::abs(c.x_wave(t) - wave));
    c.fit_residual[2] = std::max(c.fit_residual[2], std::abs(c.y(t) - x(kY)));
  }
  c.feedforward_table = std::make_shared<const FeedforwardTable>(feedforward_table(model, c, 1, opt.interrupt));
  return c;
}

}  // namespace flexgait
