// The periodic gait of the constraint model, qbar(t) of eq. (2.3), by simulation to convergence
// and Newton shooting on the stroboscopic map.
#pragma once

#include "flexgait/gait/constraint_model.hpp"
#include "flexgait/integrators/simulation.hpp"

#include <complex>

namespace flexgait {

struct OrbitOptions {
  int transient_cycles = 10;   // simulated before shooting (0: shoot from the guess)
  int max_newton_iterations = 20;
  double tolerance = 1e-10;    // on the max-norm of the periodicity residual
  double rtol = 1e-12;         // CVODE tolerances of every period simulated
  double atol = 1e-13;
  double fd_step = 1e-6;       // central-difference step for the shooting Jacobian
  FallCriteria fall;

  // std::invalid_argument naming the first field out of range.
  void validate() const {
    if (transient_cycles < 0) throw std::invalid_argument("transient_cycles must be >= 0, got " + std::to_string(transient_cycles));
    if (max_newton_iterations < 0)
      throw std::invalid_argument("max_newton_iterations must be >= 0, got " + std::to_string(max_newton_iterations));
    detail::require_positive(tolerance, "tolerance");
    detail::require_positive(rtol, "rtol");
    detail::require_positive(atol, "atol");
    detail::require_positive(fd_step, "fd_step");
    fall.validate();
  }
};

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
// its orbit: search it with transient_cycles = 0), else upright at the height where the reference
// posture of phase 0 stands, moving forward at `speed` (m/s).
Eigen::Matrix<double, 6, 1> default_hat_guess(const Model& model, const JointReference& ref, double speed = 0.0);

// hat_guess: (theta, x, y, dtheta, dx, dy) at t = 0; the joints start on the reference.
PeriodicOrbit find_periodic_orbit(const Model& model, const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat_guess,
                                  const OrbitOptions& opt = {});

// One period of the constraint model from a full state at t = 0 (CVODE), with its result.
SimulationResult constraint_model_period(const Model& model, const JointReference& ref, const Vec18& x0, const OrbitOptions& opt,
                                         int cycles = 1);

}  // namespace flexgait
