#include "flexgait/integrators/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexgait {

const char* status_name(Status s) {
  switch (s) {
    case Status::kSuccess: return "success";
    case Status::kFall: return "fall";
    case Status::kDiverged: return "diverged";
    case Status::kSolverFailure: return "solver_failure";
  }
  return "?";
}

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::kTouchdown: return "touchdown";
    case EventKind::kLiftoff: return "liftoff";
    case EventKind::kFootStrike: return "foot_strike";
    case EventKind::kFootOff: return "foot_off";
    case EventKind::kFall: return "fall";
  }
  return "?";
}

namespace detail {

void validate_simulation(const Vec18& x0, double t0, double t1, const SimulationOptions& opt) {
  require_finite(x0, "initial state x0", state_name);
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  std::ostringstream s;
  if (!std::isfinite(t0) || !std::isfinite(t1)) fail("t_span must be finite");
  if (!(t1 >= t0)) {
    s << "t_end (" << t1 << ") must not be before t_start (" << t0 << ")";
    fail(s.str());
  }
  if (opt.method != Method::kCVODE && !(std::isfinite(opt.dt) && opt.dt > 0.0)) {
    s << "dt must be finite and > 0, got " << opt.dt;
    fail(s.str());
  }
  if (opt.method == Method::kCVODE) {
    require_positive(opt.rtol, "rtol");
    require_positive(opt.atol, "atol");
    if (!(std::isfinite(opt.max_step) && opt.max_step >= 0.0)) fail("max_step must be finite and >= 0");
  }
  if (opt.max_steps < 0) fail("max_steps must be >= 0");
  if (!(std::isfinite(opt.cycle_period) && opt.cycle_period > 0.0)) fail("cycle_period must be finite and > 0");
  if (!std::isfinite(opt.phase0)) fail("phase0 must be finite");
  if (!std::isfinite(opt.sample_dt)) fail("sample_dt must be finite");
  for (std::size_t i = 0; i < opt.t_eval.size(); ++i) {
    const double te = opt.t_eval[i];
    if (!std::isfinite(te) || te < t0 || te > t1) {
      s << "t_eval[" << i << "] = " << te << " is outside t_span [" << t0 << ", " << t1 << "]";
      fail(s.str());
    }
    if (i > 0 && te < opt.t_eval[i - 1]) fail("t_eval must be sorted in increasing order");
  }
  opt.fall.validate();
}

std::vector<double> sample_times(double t0, double t1, const SimulationOptions& opt) {
  if (!opt.t_eval.empty()) return opt.t_eval;
  std::vector<double> out;
  if (opt.sample_dt <= 0.0) return out;
  const double n = std::floor((t1 - t0) / opt.sample_dt * (1.0 + 1e-12));
  if (n > 5e8) throw std::invalid_argument("sample_dt gives more than 5e8 samples; pass t_eval or a larger sample_dt");
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(std::min(t1, t0 + i * opt.sample_dt));
  return out;
}

int cycle_index(double t, double t0, const SimulationOptions& opt) {
  return static_cast<int>(std::floor(opt.phase0 + (t - t0) / opt.cycle_period + 1e-12));
}

const char* fall_reason(const Vec18& x, const Monitor& m, const FallCriteria& c) {
  if (!c.enabled) return nullptr;
  if (x(kY) < c.min_hat_height) return "HAT centre of mass below min_hat_height";
  if (std::abs(x(kTheta)) > c.max_tilt) return "HAT tilt beyond max_tilt";
  if (c.knee_or_hip_contact) {
    if (m.hip_y <= 0.0) return "hip touched the ground";
    if (m.knee_y[0] <= 0.0) return "left knee touched the ground";
    if (m.knee_y[1] <= 0.0) return "right knee touched the ground";
  }
  return nullptr;
}

bool diverged(const Vec18& x) {
  for (int i = 0; i < kNx; ++i)
    if (!std::isfinite(x(i))) return true;
  return x.tail<kNq>().cwiseAbs().maxCoeff() > kDivergenceSpeed;
}

std::vector<double> stop_times(std::vector<double> switches, double t0, double t1) {
  std::vector<double> stops;
  for (double ts : switches)
    if (ts > t0 && ts < t1) stops.push_back(ts);
  std::sort(stops.begin(), stops.end());
  stops.push_back(t1);
  return stops;
}

std::string record_fall(SimulationResult& res, double t, double t_start, const SimulationOptions& opt, const char* why) {
  res.fall_cycle = cycle_index(t, t_start, opt);
  if (opt.record_events) res.events.push_back({t, EventKind::kFall, -1, -1, res.fall_cycle, why});
  std::ostringstream s;
  s << "fall at t = " << t << " s (gait cycle " << res.fall_cycle << "): " << why;
  return s.str();
}

void record_contact_change(bool* in_contact, int point, double t, double t_start, const SimulationOptions& opt,
                           std::vector<Event>& events) {
  const int foot = point / 2, other = 2 * foot + (1 - point % 2);
  const bool foot_before = in_contact[point] || in_contact[other];
  in_contact[point] = !in_contact[point];
  const bool foot_after = in_contact[point] || in_contact[other];
  if (!opt.record_events) return;
  const int cycle = cycle_index(t, t_start, opt);
  events.push_back({t, in_contact[point] ? EventKind::kTouchdown : EventKind::kLiftoff, point, foot, cycle, {}});
  if (foot_before != foot_after)
    events.push_back({t, foot_after ? EventKind::kFootStrike : EventKind::kFootOff, point, foot, cycle, {}});
}

SimulationResult finish(SimulationResult& res, Status st, std::string msg, double t, const Vec18& x, double wall_seconds) {
  res.status = st;
  res.message = std::move(msg);
  res.t_final = t;
  res.x_final = x;
  res.wall_time = wall_seconds;
  return res;
}

SimulationOptions quiet_cvode(double rtol, double atol, const FallCriteria& fall) {
  SimulationOptions o;
  o.method = Method::kCVODE;
  o.rtol = rtol;
  o.atol = atol;
  o.sample_dt = 0.0;
  o.record_events = false;
  o.fall = fall;
  return o;
}

}  // namespace detail
}  // namespace flexgait
