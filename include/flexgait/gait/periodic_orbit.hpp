// The periodic gait of the constraint model, qbar(t) of eq. (2.3), by simulation to convergence
// and Newton shooting on the stroboscopic map.
#pragma once

#include "flexgait/gait/constraint_model.hpp"
#include "flexgait/integrators/simulation.hpp"

#include <complex>

namespace flexgait {

// X(type, name, default, unit, rule, description), as FLEXGAIT_SIMULATION_OPTION_LIST.
// transient_cycles < 0 is the start rule written once here: none when the search starts from
// the gait file's hat_start (a point of its orbit, which may be unstable for the constraint
// model: a walking orbit's HAT mode grows, e.g. 13x per cycle on the default gait), else 10.
#define FLEXGAIT_ORBIT_OPTION_LIST(X)                                                                        \
  X(int, transient_cycles, -1, "cycles", any, "simulated before shooting (< 0: 0 from the gait's hat_start, else 10)") \
  X(int, max_newton_iterations, 20, "1", nonnegative, "Newton steps at most")                                \
  X(double, tolerance, 1e-10, "1", positive, "max-norm of the periodicity residual to reach")                \
  X(double, rtol, 1e-12, "1", positive, "CVODE relative tolerance of every period simulated")                \
  X(double, atol, 1e-13, "1", positive, "CVODE absolute tolerance of every period simulated")                \
  X(double, fd_step, 1e-6, "1", positive, "central-difference step of the shooting Jacobian")                \
  X(double, start_speed, 0.0, "m/s", finite, "forward speed of the upright start, for a gait without hat_start")

struct OrbitOptions {
  FLEXGAIT_ORBIT_OPTION_LIST(FLEXGAIT_DECLARE_OPTION)
  FallCriteria fall;
  // Asked about every ~10 ms by the orbit search and the reference cycle's sampling and
  // tables; returning true makes them throw Interrupted (Python: Ctrl-C). Empty: never asked.
  std::function<bool()> interrupt;
  void validate() const;  // std::invalid_argument naming the option
};
const std::vector<OptionInfo>& orbit_option_info();

// Transient cycles without a guess: kTransientCycles unless the gait has a hat_start.
constexpr int kTransientCycles = 10;

struct PeriodicOrbit {
  Vec18 x0 = Vec18::Zero();  // full state at t = 0 (phase 0), x = 0
  double stride = 0.0;       // x(T) - x(0), m
  double speed = 0.0;        // stride / T, m/s
  double residual = 0.0;     // max |P(z) - z - stride e_x| over (theta, y, velocities)
  int newton_iterations = 0;
  bool converged = false;
  std::string message;
  // Monodromy of the constraint model's HAT state (theta, x, y, dtheta, dx, dy) and its Floquet
  // multipliers (one is 1: the x translation), by central differences of the one-period map.
  Eigen::Matrix<double, 6, 6> monodromy = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<std::complex<double>, 6, 1> multipliers;
};

// Where the orbit search starts when no guess is given: the gait file's hat_start (a point of
// its orbit), else upright at the height where the reference posture of phase 0 stands, moving
// forward at `speed` (m/s).
Eigen::Matrix<double, 6, 1> default_hat_guess(const Model& model, const JointReference& ref, double speed = 0.0);

// The constraint model's periodic gait qbar(t) of eq. (2.3), from default_hat_guess (with
// opt.start_speed); transient cycles as OrbitOptions says.
PeriodicOrbit constraint_orbit(const Model& model, const JointReference& ref, const OrbitOptions& opt = {});
// The same from hat_guess: (theta, x, y, dtheta, dx, dy) at t = 0; the joints start on the
// reference (transient_cycles < 0: kTransientCycles).
PeriodicOrbit constraint_orbit(const Model& model, const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat_guess,
                               const OrbitOptions& opt = {});

// One period of the constraint model from a full state at t = 0 (CVODE), with its result;
// opt.interrupt asking to stop throws Interrupted.
SimulationResult constraint_model_period(const Model& model, const JointReference& ref, const Vec18& x0, const OrbitOptions& opt,
                                         int cycles = 1);

}  // namespace flexgait
