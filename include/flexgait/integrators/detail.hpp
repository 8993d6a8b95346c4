// Helpers shared by the fixed-step and CVODE integrators: f with its monitor, the Hermite
// interpolant between steps, contact heights, fall margins and root location.
#pragma once

#include "flexgait/integrators/simulation.hpp"

#include <algorithm>
#include <array>
#include <sstream>

namespace flexgait {
namespace detail {

template <class Law> Vec18 rhs_monitored(const Model& model, const Law& law, const Vec18& x, double t, Monitor* mon) {
  const Vec9 U = law.template torque<double>(x, t);
  return state_derivative_unchecked<double>(model, x, U, mon);
}

// Cubic Hermite interpolant on [t0, t0 + h] from the states and derivatives at both ends.
inline Vec18 hermite(const Vec18& x0, const Vec18& f0, const Vec18& x1, const Vec18& f1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * f0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * h * f1;
}

inline std::array<double, kNumContacts> contact_heights(const Model& model, const Vec18& x) {
  const ChainState<double> cs = chain_state<double>(model, x.head<kNq>(), x.tail<kNq>());
  const ContactKinematics<double> k = contact_kinematics(model, cs);
  std::array<double, kNumContacts> h;
  for (int i = 0; i < kNumContacts; ++i) h[i] = k.position[i].y();
  return h;
}

// The fall margins of x (FallCriteria), the hip and knee heights from its posture.
inline std::array<double, kFallMargins> fall_margins(const Model& model, const Vec18& x, const FallCriteria& c) {
  const BodyPoints<double> b = body_points<double>(model, x.head<kNq>());
  const double knee_y[2] = {b.knee[0].y(), b.knee[1].y()};
  return fall_margins(x, b.hip.y(), knee_y, c);
}

// Signed distance to the nearest fall criterion (negative once one holds), continuous in x.
inline double fall_margin(const Model& model, const Vec18& x, const FallCriteria& c) {
  const std::array<double, kFallMargins> g = fall_margins(model, x, c);
  return *std::min_element(g.begin(), g.begin() + active_fall_margins(c));
}

// Root of g(interp(s)) with a sign change on [0, 1], by bisection on the Hermite interpolant.
template <class G> double locate(G&& g, double g0) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double gm = g(mid);
    if ((gm < 0.0) == (g0 < 0.0)) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// Records touchdown/liftoff of each point and foot strike/off of each foot between two steps.
struct ContactTracker {
  bool in_contact[kNumContacts] = {false, false, false, false};

  void reset(const Monitor& m) {
    for (int i = 0; i < kNumContacts; ++i) in_contact[i] = m.force[i].y() > 0.0;
  }

  template <class Interp>
  void update(const Model& model, const Monitor& m, double t, double h, const Interp& interp, const CycleClock& clock,
              bool record_events, std::vector<Event>& events) {
    bool now[kNumContacts];
    bool any_change = false;
    for (int i = 0; i < kNumContacts; ++i) {
      now[i] = m.force[i].y() > 0.0;
      any_change |= now[i] != in_contact[i];
    }
    if (!any_change) return;
    const std::array<double, kNumContacts> y0 = contact_heights(model, interp(0.0));
    struct Hit { double t; int point; };
    Hit hits[kNumContacts];
    int n = 0;
    for (int i = 0; i < kNumContacts; ++i) {
      if (now[i] == in_contact[i]) continue;
      const double g0 = y0[i] == 0.0 ? (now[i] ? 1e-300 : -1e-300) : y0[i];
      const double s = locate([&](double s) { return contact_heights(model, interp(s))[i]; }, g0);
      hits[n++] = {t + s * h, i};
    }
    std::sort(hits, hits + n, [](const Hit& a, const Hit& b) { return a.t < b.t; });
    for (int k = 0; k < n; ++k) record_contact_change(in_contact, hits[k].point, hits[k].t, clock, record_events, events);
  }
};

inline std::string divergence_message(const Vec18& x, double t) {
  std::ostringstream s;
  for (int i = 0; i < kNx; ++i) {
    if (!std::isfinite(x(i)) || (i >= kNq && std::abs(x(i)) > kDivergenceSpeed)) {
      s << "the simulation diverged at t = " << t << " s: " << state_name(i) << " = " << x(i);
      return s.str();
    }
  }
  return "the simulation diverged";
}

inline const char* interrupted_message() { return "interrupted"; }

// What every integrator does first: check the arguments, then the sample times (storage
// reserved in res) and the stop times (the law's switches, then t1).
template <class Law>
void begin_run(const Model& model, const Law& law, const Vec18& x0, double t0, double t1, const SimulationOptions& opt,
               SimulationResult& res, std::vector<double>& samples, std::vector<double>& stops) {
  validate_simulation(x0, t0, t1, opt);
  require_same_model(model, law);
  samples = sample_times(t0, t1, opt);
  res.t.reserve(samples.size());
  res.x.reserve(samples.size());
  stops = stop_times(switching_times(law, t0, t1), t0, t1);
}

}  // namespace detail
}  // namespace flexgait
