// What a simulation is asked (options) and what it hands back (a solve_ivp-like result).
#pragma once

#include "flexgait/model/state_derivative.hpp"

#include <string>
#include <type_traits>
#include <vector>

namespace flexgait {

enum class Method { kEuler, kRK4, kCVODE };

enum class Status : int {
  kSuccess = 0,        // reached t_end
  kFall = 1,           // a fall criterion was met (see FallCriteria); the run stops there
  kDiverged = 2,       // the state became non-finite or left the bounds of a physical motion
  kSolverFailure = 3,  // CVODE gave up (too many steps, repeated test failures, ...)
};

const char* status_name(Status s);

// A fall, defined once (docs/model.md "Falls"): the run ends at the first time any holds.
struct FallCriteria {
  double min_hat_height = 0.7;  // HAT CoM height y below this (m); standing: 1.19 m
  double max_tilt = 1.0;        // |theta| above this (rad, 57 deg)
  bool knee_or_hip_contact = true;  // a knee or the hip at or below the ground
  bool enabled = true;

  // min_hat_height finite, max_tilt finite and > 0 (std::invalid_argument naming them).
  void validate() const {
    detail::require_finite_value(min_hat_height, "fall.min_hat_height");
    detail::require_positive(max_tilt, "fall.max_tilt");
  }
};

// Numerical divergence: a state entry non-finite, or a speed beyond any motion of the body.
constexpr double kDivergenceSpeed = 1e3;  // |omega_i| in m/s or rad/s

enum class EventKind : int {
  kTouchdown = 0,   // a contact point reaches the ground (its force becomes positive)
  kLiftoff = 1,     // a contact point leaves the ground (its force returns to zero)
  kFootStrike = 2,  // a foot's first point touches: heel contact in normal gait
  kFootOff = 3,     // a foot's last point leaves: toe-off in normal gait
  kFall = 4,        // a fall criterion was met
};

const char* event_kind_name(EventKind k);

struct Event {
  double t;
  EventKind kind;
  int point;  // contact point (kHeelLeft..kToeRight) for contact events; -1 for a fall
  int foot;   // kLeft / kRight for contact events; -1 for a fall
  int cycle;  // gait-cycle index floor(phase0 + (t - t_start) / cycle_period)
  std::string detail;  // for a fall: which criterion
};

struct SimulationOptions {
  Method method = Method::kEuler;
  double dt = 1e-5;        // fixed step (s), the paper's value
  double rtol = 1e-8;      // CVODE relative tolerance
  double atol = 1e-10;     // CVODE absolute tolerance
  long max_steps = 0;      // 0: no limit for fixed step; CVODE: internal steps per output (0 -> 100000)
  double max_step = 0.0;   // CVODE largest step (s), 0: unlimited
  // Sample times, sorted, within [t_start, t_end]. Empty and sample_dt > 0: every sample_dt from
  // t_start. Empty and sample_dt <= 0: no samples (t_final/x_final are always returned).
  std::vector<double> t_eval;
  double sample_dt = 1e-3;
  bool record_events = true;
  FallCriteria fall;
  double cycle_period = 1.135;  // T of the paper (s), for cycle indices
  double phase0 = 0.0;          // phase of t_start in cycles (phi_0)
};

struct SimulationResult {
  std::vector<double> t;   // sample times
  std::vector<Vec18> x;    // states at those times
  std::vector<Event> events;
  double t_final = 0.0;    // last time reached (the fall or divergence time if the run stopped)
  Vec18 x_final = Vec18::Zero();  // last finite state
  Status status = Status::kSuccess;
  std::string message;
  int fall_cycle = -1;
  long n_steps = 0;        // integrator steps
  long n_rhs = 0;          // evaluations of f
  long n_jacobian = 0;     // evaluations of df/dx
  long n_error_test_failures = 0;
  long n_nonlinear_iterations = 0;
  double wall_time = 0.0;  // s
  bool success() const { return status == Status::kSuccess; }
};

// A torque law may declare the times in (t0, t1] where it is discontinuous (an intermittent
// controller switching on and off); integrators then stop exactly there.
template <class Law, class = void> struct has_switching_times : std::false_type {};
template <class Law>
struct has_switching_times<Law, std::void_t<decltype(std::declval<const Law&>().switching_times(0.0, 1.0))>>
    : std::true_type {};

template <class Law> std::vector<double> switching_times(const Law& law, double t0, double t1) {
  if constexpr (has_switching_times<Law>::value) return law.switching_times(t0, t1);
  else return {};
}

namespace detail {
void validate_simulation(const Vec18& x0, double t0, double t1, const SimulationOptions& opt);
std::vector<double> sample_times(double t0, double t1, const SimulationOptions& opt);
int cycle_index(double t, double t0, const SimulationOptions& opt);
// Returns the name of the fall criterion met by x (with the monitor's knee/hip heights), or nullptr.
const char* fall_reason(const Vec18& x, const Monitor& m, const FallCriteria& c);
bool diverged(const Vec18& x);
// The switching times inside (t0, t1), sorted, then t1: where an integrator must land.
std::vector<double> stop_times(std::vector<double> switches, double t0, double t1);
// Records the fall (event, cycle) in res and returns its message.
std::string record_fall(SimulationResult& res, double t, double t_start, const SimulationOptions& opt, const char* why);
// Toggles point's contact state at time t and records touchdown/liftoff and, when the foot's
// state changes with it, foot strike/off.
void record_contact_change(bool* in_contact, int point, double t, double t_start, const SimulationOptions& opt,
                           std::vector<Event>& events);
// Ends a run: status, message, the last time and state reached, wall time since wall0.
SimulationResult finish(SimulationResult& res, Status st, std::string msg, double t, const Vec18& x, double wall_seconds);
// CVODE options of a quiet inner run (no samples, no events, given tolerances).
SimulationOptions quiet_cvode(double rtol, double atol, const FallCriteria& fall);
}  // namespace detail

}  // namespace flexgait
