// What a simulation is asked (options) and what it hands back (a solve_ivp-like result).
#pragma once

#include "flexgait/model/state_derivative.hpp"

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace flexgait {

enum class Method { kEuler, kRK4, kCVODE };
const char* method_name(Method m);
Method method_from_name(const std::string& name);  // "euler", "rk4", "cvode"; else invalid_argument

enum class Status : int {
  kSuccess = 0,        // reached t_end
  kFall = 1,           // a fall criterion was met (see FallCriteria); the run stops there
  kDiverged = 2,       // the state became non-finite or left the bounds of a physical motion
  kSolverFailure = 3,  // CVODE gave up (too many steps, repeated test failures, ...)
  kInterrupted = 4,    // SimulationOptions::interrupt asked to stop (Ctrl-C from Python)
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

// Every fall criterion as a margin, positive while the body has not fallen by it and crossing
// zero downward at the fall: the fixed-step integrators locate that crossing, CVODE's root
// functions are these margins, the messages are their names.
constexpr int kFallMargins = 6;
// Margins in use: the first 3 (HAT height, tilt forward, tilt backward), all 6 with the hip and
// knee contacts, none when disabled.
int active_fall_margins(const FallCriteria& c);
const char* fall_margin_name(int i);
// hip_y, knee_y: heights of the hip and of the left and right knee (m).
std::array<double, kFallMargins> fall_margins(const Vec18& x, double hip_y, const double knee_y[2], const FallCriteria& c);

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
  int cycle;  // gait-cycle index floor(phase0 + (t - t_start) / T); -1 when there is no T
  std::string detail;  // for a fall: which criterion
};

// The scalar options, X(type, name, default, unit, rule, description): one list drives the
// fields, their validation, the Python class and keyword arguments, and the docs. rule:
// positive (finite, > 0), nonnegative (finite, >= 0), finite, any.
#define FLEXGAIT_SIMULATION_OPTION_LIST(X)                                                                    \
  X(double, dt, 1e-5, "s", positive, "fixed step of euler and rk4 (the paper's 1e-5 s)")                      \
  X(double, rtol, 1e-8, "1", positive, "CVODE relative tolerance")                                            \
  X(double, atol, 1e-10, "1", positive, "CVODE absolute tolerance")                                           \
  X(double, newton_convergence, 0.003, "1", positive, "CVODE Newton convergence coefficient: the corrector stops below this fraction of the local error tolerance (SUNDIALS' default 0.1; docs/model.md)") \
  X(long, max_steps, 0, "1", nonnegative, "euler/rk4: a run needing more steps ((t_end - t_start) / dt) is refused before it starts (0: no limit); cvode: internal steps between outputs (0: 100000)") \
  X(double, max_step, 0.0, "s", nonnegative, "CVODE largest step (0: unlimited)")                             \
  X(double, sample_dt, 1e-3, "s", finite, "without t_eval: a sample every sample_dt from t_start (<= 0: none; t_final/x_final are always set)") \
  X(bool, record_events, true, "-", any, "record contact events and the fall")                                \
  X(double, cycle_period, 0.0, "s", nonnegative, "gait period T for the cycle index of events (0: the torque law's own period; a law without one gives -1)") \
  X(double, phase0, 0.0, "cycles", finite, "phase of t_start, for the cycle index floor(phase0 + (t - t_start) / T)")

#define FLEXGAIT_DECLARE_OPTION(type, name, def, unit, rule, doc) type name = def;

struct SimulationOptions {
  Method method = Method::kEuler;
  FLEXGAIT_SIMULATION_OPTION_LIST(FLEXGAIT_DECLARE_OPTION)
  // Sample times, sorted, within [t_start, t_end]; empty: every sample_dt.
  std::vector<double> t_eval;
  FallCriteria fall;
  // Asked about every ~10 ms of wall time; returning true stops the run with kInterrupted
  // (Python: Ctrl-C). Empty: never asked.
  std::function<bool()> interrupt;
};

// Name, type, unit, rule, description and default of each scalar option, in list order.
struct OptionInfo {
  const char* name;
  const char* type;
  const char* unit;
  const char* rule;
  const char* description;
  double default_value;
};

namespace detail {
// Throws std::invalid_argument "NAME must be finite and > 0, got V" (etc.) unless v obeys rule.
void check_option(const char* name, double v, const char* rule);
}  // namespace detail
#define FLEXGAIT_OPTION_INFO(type, name, def, unit, rule, doc) {#name, #type, unit, #rule, doc, static_cast<double>(def)},
#define FLEXGAIT_CHECK_OPTION(type, name, def, unit, rule, doc) ::flexgait::detail::check_option(#name, static_cast<double>(o.name), #rule);
const std::vector<OptionInfo>& simulation_option_info();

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
  long n_switches = 0;     // switching times of the law landed on (and, CVODE, restarted at)
  long n_linear_setups = 0;      // CVODE: LU factorisations of I - gamma J
  long n_root_evaluations = 0;   // CVODE: evaluations of the event (root) functions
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

// A torque law that follows a gait cycle gives its period T (s): cycle indices then count its
// cycles.
template <class Law, class = void> struct has_period : std::false_type {};
template <class Law>
struct has_period<Law, std::void_t<decltype(std::declval<const Law&>().period())>> : std::true_type {};

template <class Law> double law_period(const Law& law) {
  if constexpr (has_period<Law>::value) return law.period();
  else return 0.0;
}

// Thrown by a computation that has no partial result to hand back (a grid, a table, an orbit,
// a monodromy matrix) when its interrupt callback asks it to stop. Python: KeyboardInterrupt.
struct Interrupted : std::runtime_error {
  explicit Interrupted(const std::string& what) : std::runtime_error(what + ": interrupted") {}
};

namespace detail {
// Gait-cycle index of a time: floor(phase0 + (t - t0) / period); -1 without a period.
struct CycleClock {
  double t0 = 0.0, period = 0.0, phase0 = 0.0;
  int index(double t) const;
};
// The clock of a run: the options' cycle_period, else the law's.
template <class Law> CycleClock cycle_clock(const Law& law, const SimulationOptions& opt, double t0) {
  return {t0, opt.cycle_period > 0.0 ? opt.cycle_period : law_period(law), opt.phase0};
}

void validate_simulation(const Vec18& x0, double t0, double t1, const SimulationOptions& opt);
std::vector<double> sample_times(double t0, double t1, const SimulationOptions& opt);
// std::invalid_argument, with the numbers, when n samples (t and x, 152 bytes each) would take
// more than half the physical memory; `what`: "t_eval" or "sample_dt", the option that asked.
void require_sample_memory(double n, const char* what);
// The first fall criterion met by x (with the monitor's knee/hip heights), or nullptr.
const char* fall_reason(const Vec18& x, const Monitor& m, const FallCriteria& c);
bool diverged(const Vec18& x);
// The switching times inside (t0, t1), sorted, then t1: where an integrator must land.
std::vector<double> stop_times(std::vector<double> switches, double t0, double t1);
// Records the fall (event, cycle) in res and returns its message.
std::string record_fall(SimulationResult& res, double t, const CycleClock& clock, bool record_events, const char* why);
// Toggles point's contact state at time t and records touchdown/liftoff and, when the foot's
// state changes with it, foot strike/off.
void record_contact_change(bool* in_contact, int point, double t, const CycleClock& clock, bool record_events,
                           std::vector<Event>& events);
// Ends a run: status, message, the last time and state reached, wall time since wall0.
SimulationResult finish(SimulationResult& res, Status st, std::string msg, double t, const Vec18& x, double wall_seconds);
// CVODE options of a quiet inner run (no samples, no events, given tolerances).
SimulationOptions quiet_cvode(double rtol, double atol, const FallCriteria& fall);

// Asks opt.interrupt at most every ~10 ms of wall time, reading the clock every `every`-th call
// (a power of two: cheap enough for a loop of sub-microsecond steps).
class InterruptPoll {
 public:
  InterruptPoll(const std::function<bool()>& f, unsigned every) : f_(f), mask_(every - 1) {}
  bool operator()();
  // For a computation with nothing partial to return: throws Interrupted when asked to stop.
  void check(const char* what) {
    if ((*this)()) throw Interrupted(what);
  }

 private:
  const std::function<bool()>& f_;
  unsigned mask_;
  unsigned calls_ = 0;
  double next_ = 0.0;
};
}  // namespace detail

}  // namespace flexgait
