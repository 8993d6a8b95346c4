// Fixed-step integration of the 18-state model: forward Euler (the paper's, dt = 1e-5 s) and
// classical RK4. The loop is templated on the torque law, uses fixed-size types only and
// allocates nothing per step; samples, events and falls come from what f computes anyway.
#pragma once

#include "flexgait/integrators/detail.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace flexgait {


template <class Law>
SimulationResult integrate_fixed_step(const Model& model, const Law& law, const Vec18& x0, double t0, double t1,
                                      const SimulationOptions& opt) {
  SimulationResult res;
  std::vector<double> samples, stops;
  detail::begin_run(model, law, x0, t0, t1, opt, res, samples, stops);
  const auto wall0 = std::chrono::steady_clock::now();
  const bool rk4 = opt.method == Method::kRK4;

  Monitor mon, mon_new;
  Vec18 x = x0;
  double t = t0;
  Vec18 f = detail::rhs_monitored(model, law, x, t, &mon);
  ++res.n_rhs;
  detail::ContactTracker contacts;
  contacts.reset(mon);
  std::size_t k = 0;
  auto finish = [&](Status st, std::string msg) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return detail::finish(res, st, std::move(msg), t, x, wall);
  };
  const detail::CycleClock clock = detail::cycle_clock(law, opt, t0);
  auto record_fall = [&](double tf, const char* why) { return detail::record_fall(res, tf, clock, opt.record_events, why); };
  detail::InterruptPoll interrupted(opt.interrupt, 256);
  if (const char* why = detail::fall_reason(x, mon, opt.fall)) {
    const std::string msg = record_fall(t, why);
    return finish(Status::kFall, msg);
  }
  while (k < samples.size() && samples[k] <= t) {
    res.t.push_back(samples[k++]);
    res.x.push_back(x);
  }

  std::size_t stop = 0;
  double seg_start = t0;
  long seg_steps = 0;
  Vec18 x_new, f_new, f_end;
  const double h_nominal = opt.dt;
  while (t < t1) {
    if (opt.max_steps > 0 && res.n_steps >= opt.max_steps) {
      std::ostringstream s;
      s << "max_steps (" << opt.max_steps << ") reached at t = " << t << " s";
      return finish(Status::kSolverFailure, s.str());
    }
    if (interrupted()) return finish(Status::kInterrupted, detail::interrupted_message());
    const double next_stop = stops[stop];
    const bool landing = next_stop - t <= h_nominal * (1.0 + 1e-9);
    const double t_new = landing ? next_stop : seg_start + (seg_steps + 1) * h_nominal;
    const double h = t_new - t;
    // A switching time is approached from the left: evaluate the law just before it.
    const bool at_switch = landing && next_stop < t1;
    const double t_left = at_switch ? std::nextafter(t_new, -std::numeric_limits<double>::infinity()) : t_new;
    if (rk4) {
      const Vec18 k2 = detail::rhs_monitored(model, law, Vec18(x + 0.5 * h * f), t + 0.5 * h, nullptr);
      const Vec18 k3 = detail::rhs_monitored(model, law, Vec18(x + 0.5 * h * k2), t + 0.5 * h, nullptr);
      const Vec18 k4 = detail::rhs_monitored(model, law, Vec18(x + h * k3), t_left, nullptr);
      x_new = x + (h / 6.0) * (f + 2.0 * (k2 + k3) + k4);
      res.n_rhs += 3;
    } else {
      x_new = x + h * f;
    }
    ++res.n_steps;
    if (detail::diverged(x_new)) return finish(Status::kDiverged, detail::divergence_message(x_new, t_new));
    f_new = detail::rhs_monitored(model, law, x_new, t_new, &mon_new);
    ++res.n_rhs;
    f_end = f_new;
    if (at_switch) {
      f_end = detail::rhs_monitored(model, law, x_new, t_left, nullptr);
      ++res.n_rhs;
    }
    auto interp = [&](double s) { return detail::hermite(x, f, x_new, f_end, h, s); };
    const char* why = detail::fall_reason(x_new, mon_new, opt.fall);
    double s_end = 1.0;  // the part of this step that happened: up to the fall, if one
    if (why) {
      const double g0 = detail::fall_margin(model, x, opt.fall);
      if (g0 > 0.0) s_end = detail::locate([&](double s) { return detail::fall_margin(model, interp(s), opt.fall); }, g0);
    }
    const double t_cut = why ? t + s_end * h : t_new;
    while (k < samples.size() && samples[k] <= t_cut) {
      res.t.push_back(samples[k]);
      res.x.push_back(samples[k] == t_new ? x_new : interp((samples[k] - t) / h));
      ++k;
    }
    const std::size_t n_events = res.events.size();
    contacts.update(model, mon_new, t, h, interp, clock, opt.record_events, res.events);
    if (why) {
      res.events.erase(std::remove_if(res.events.begin() + static_cast<long>(n_events), res.events.end(),
                                      [&](const Event& e) { return e.t > t_cut; }),
                       res.events.end());
      x = s_end == 1.0 ? x_new : interp(s_end);
      t = t_cut;
      const std::string msg = record_fall(t, why);
      return finish(Status::kFall, msg);
    }
    x = x_new;
    f = f_new;
    t = t_new;
    if (landing) {
      if (at_switch) ++res.n_switches;
      ++stop;
      seg_start = t;
      seg_steps = 0;
    } else {
      ++seg_steps;
    }
  }
  return finish(Status::kSuccess, "reached t_end");
}

}  // namespace flexgait
