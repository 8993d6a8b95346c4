#include "flexgait/integrators/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

namespace flexgait {

const char* status_name(Status s) {
  switch (s) {
    case Status::kSuccess: return "success";
    case Status::kFall: return "fall";
    case Status::kDiverged: return "diverged";
    case Status::kSolverFailure: return "solver_failure";
    case Status::kInterrupted: return "interrupted";
  }
  return "?";
}

const char* method_name(Method m) {
  switch (m) {
    case Method::kEuler: return "euler";
    case Method::kRK4: return "rk4";
    case Method::kCVODE: return "cvode";
  }
  return "?";
}

Method method_from_name(const std::string& name) {
  for (Method m : {Method::kEuler, Method::kRK4, Method::kCVODE})
    if (name == method_name(m)) return m;
  throw std::invalid_argument("method must be 'euler', 'rk4' or 'cvode', got '" + name + "'");
}

const std::vector<OptionInfo>& simulation_option_info() {
  static const std::vector<OptionInfo> info = {FLEXGAIT_SIMULATION_OPTION_LIST(FLEXGAIT_OPTION_INFO)};
  return info;
}

int active_fall_margins(const FallCriteria& c) { return !c.enabled ? 0 : (c.knee_or_hip_contact ? kFallMargins : 3); }

const char* fall_margin_name(int i) {
  static const char* names[kFallMargins] = {"HAT centre of mass below min_hat_height", "HAT tilt beyond max_tilt",
                                            "HAT tilt beyond max_tilt", "hip touched the ground",
                                            "left knee touched the ground", "right knee touched the ground"};
  return (i >= 0 && i < kFallMargins) ? names[i] : "?";
}

std::array<double, kFallMargins> fall_margins(const Vec18& x, double hip_y, const double knee_y[2], const FallCriteria& c) {
  return {x(kY) - c.min_hat_height, c.max_tilt - x(kTheta), c.max_tilt + x(kTheta), hip_y, knee_y[0], knee_y[1]};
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

void check_option(const char* name, double v, const char* rule) {
  const std::string r = rule;
  const char* need = nullptr;
  if (r == "positive" && !(std::isfinite(v) && v > 0.0)) need = "finite and > 0";
  else if (r == "nonnegative" && !(std::isfinite(v) && v >= 0.0)) need = "finite and >= 0";
  else if (r == "finite" && !std::isfinite(v)) need = "finite";
  if (!need) return;
  std::ostringstream s;
  s << name << " must be " << need << ", got " << v;
  throw std::invalid_argument(s.str());
}

void validate_simulation(const Vec18& x0, double t0, double t1, const SimulationOptions& opt) {
  require_finite(x0, "initial state x0", state_name);
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  std::ostringstream s;
  if (!std::isfinite(t0) || !std::isfinite(t1)) fail("t_span must be finite");
  if (!(t1 >= t0)) {
    s << "t_end (" << t1 << ") must not be before t_start (" << t0 << ")";
    fail(s.str());
  }
  const SimulationOptions& o = opt;
  FLEXGAIT_SIMULATION_OPTION_LIST(FLEXGAIT_CHECK_OPTION)
  for (std::size_t i = 0; i < opt.t_eval.size(); ++i) {
    const double te = opt.t_eval[i];
    if (!std::isfinite(te) || te < t0 || te > t1) {
      s << "t_eval[" << i << "] = " << te << " is outside t_span [" << t0 << ", " << t1 << "]";
      fail(s.str());
    }
    if (i > 0 && te < opt.t_eval[i - 1]) fail("t_eval must be sorted in increasing order");
  }
  opt.fall.validate();
  if (opt.method != Method::kCVODE && opt.max_steps > 0) {
    // A fixed-step run that cannot finish within max_steps is refused up front rather than
    // stopped after hours of work; the loop lands on t_end within 1e-9 of a step.
    const double n = (t1 - t0) / opt.dt;
    if (std::ceil(n - 1e-9) > static_cast<double>(opt.max_steps)) {
      s << method_name(opt.method) << ": (t_end - t_start) / dt = " << n << " steps exceeds max_steps = " << opt.max_steps
        << "; use a larger dt or max_steps";
      fail(s.str());
    }
  }
}

void require_sample_memory(double n, const char* what) {
  // A run reserves t and x for every sample up front: refuse before the allocation swaps the
  // machine or fails halfway.
  constexpr double kBytes = sizeof(double) + sizeof(Vec18);
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;  // unknown: no cap rather than a wrong one
  const double limit = 0.5 * static_cast<double>(pages) * static_cast<double>(page);
  if (n * kBytes <= limit) return;
  std::ostringstream s;
  s << what << " gives " << n << " samples, " << n * kBytes / 1e9 << " GB (" << kBytes
    << " bytes each), more than half the physical memory (" << limit / 1e9 << " GB); ";
  s << (std::string(what) == "t_eval" ? "pass fewer sample times" : "pass t_eval or a larger sample_dt");
  throw std::invalid_argument(s.str());
}

std::vector<double> sample_times(double t0, double t1, const SimulationOptions& opt) {
  if (!opt.t_eval.empty()) {
    require_sample_memory(static_cast<double>(opt.t_eval.size()), "t_eval");
    return opt.t_eval;
  }
  std::vector<double> out;
  if (opt.sample_dt <= 0.0) return out;
  const double n = std::floor((t1 - t0) / opt.sample_dt * (1.0 + 1e-12));
  require_sample_memory(n + 1.0, "sample_dt");
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(std::min(t1, t0 + i * opt.sample_dt));
  return out;
}

int CycleClock::index(double t) const {
  if (!(period > 0.0)) return -1;
  return static_cast<int>(std::floor(phase0 + (t - t0) / period + 1e-12));
}

const char* fall_reason(const Vec18& x, const Monitor& m, const FallCriteria& c) {
  const std::array<double, kFallMargins> g = fall_margins(x, m.hip_y, m.knee_y, c);
  for (int i = 0; i < active_fall_margins(c); ++i)
    if (g[i] < 0.0) return fall_margin_name(i);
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

std::string record_fall(SimulationResult& res, double t, const CycleClock& clock, bool record_events, const char* why) {
  res.fall_cycle = clock.index(t);
  if (record_events) res.events.push_back({t, EventKind::kFall, -1, -1, res.fall_cycle, why});
  std::ostringstream s;
  s << "fall at t = " << t << " s";
  if (res.fall_cycle >= 0) s << " (gait cycle " << res.fall_cycle << ")";
  s << ": " << why;
  return s.str();
}

void record_contact_change(bool* in_contact, int point, double t, const CycleClock& clock, bool record_events,
                           std::vector<Event>& events) {
  const int foot = point / 2, other = 2 * foot + (1 - point % 2);
  const bool foot_before = in_contact[point] || in_contact[other];
  in_contact[point] = !in_contact[point];
  const bool foot_after = in_contact[point] || in_contact[other];
  if (!record_events) return;
  const int cycle = clock.index(t);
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
  // Every caller returns this at once: moved, not copied (a copy of millions of samples took
  // ~0.5 s after a Ctrl-C, and as long again at the end of every long run).
  return std::move(res);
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

bool InterruptPoll::operator()() {
  if (!f_ || (++calls_ & mask_) != 0) return false;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (now < next_) return false;
  next_ = now + 0.01;
  return f_();
}

}  // namespace detail
}  // namespace flexgait
