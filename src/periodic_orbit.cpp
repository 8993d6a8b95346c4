#include "flexgait/gait/periodic_orbit.hpp"

#include "flexgait/integrators/cvode.hpp"
#include "flexgait/model/standing.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <sstream>

namespace flexgait {

namespace {
constexpr int kHat[6] = {kTheta, kX, kY, kNq + kTheta, kNq + kX, kNq + kY};
// The shooting unknowns: everything of the HAT but x (the model is invariant under a shift of x).
constexpr int kShoot[5] = {kTheta, kY, kNq + kTheta, kNq + kX, kNq + kY};

Vec18 on_reference(const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat) {
  Vec9 q = Vec9::Zero(), qd = Vec9::Zero(), qdd = Vec9::Zero();
  ref.evaluate(0.0, q, qd, qdd);
  Vec18 x;
  x << q, qd;
  for (int i = 0; i < 6; ++i) x(kHat[i]) = hat(i);
  return x;
}
}  // namespace

void OrbitOptions::validate() const {
  const OrbitOptions& o = *this;
  FLEXGAIT_ORBIT_OPTION_LIST(FLEXGAIT_CHECK_OPTION)
  if (!std::isfinite(fall.min_hat_height) || !(std::isfinite(fall.max_tilt) && fall.max_tilt > 0.0))
    throw std::invalid_argument("fall criteria must be finite (max_tilt > 0)");
}

const std::vector<OptionInfo>& orbit_option_info() {
  static const std::vector<OptionInfo> info = {FLEXGAIT_ORBIT_OPTION_LIST(FLEXGAIT_OPTION_INFO)};
  return info;
}

namespace {
PeriodicOrbit shoot(const Model& model, const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat_guess,
                    const OrbitOptions& opt, int transient_cycles);
}  // namespace

PeriodicOrbit constraint_orbit(const Model& model, const JointReference& ref, const OrbitOptions& opt) {
  opt.validate();
  const int transients = opt.transient_cycles >= 0 ? opt.transient_cycles : (ref.hat_start.size() == 6 ? 0 : kTransientCycles);
  return shoot(model, ref, default_hat_guess(model, ref, opt.start_speed), opt, transients);
}

PeriodicOrbit constraint_orbit(const Model& model, const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat_guess,
                               const OrbitOptions& opt) {
  opt.validate();
  detail::require_finite(hat_guess, "hat_guess");
  return shoot(model, ref, hat_guess, opt, opt.transient_cycles >= 0 ? opt.transient_cycles : kTransientCycles);
}

SimulationResult constraint_model_period(const Model& model, const JointReference& ref, const Vec18& x0, const OrbitOptions& opt,
                                         int cycles) {
  const ConstraintModelLaw law(model, ref);
  SimulationOptions o = detail::quiet_cvode(opt.rtol, opt.atol, opt.fall);
  o.interrupt = opt.interrupt;
  SimulationResult r = integrate_cvode(model, law, x0, 0.0, cycles * ref.period, o);
  if (r.status == Status::kInterrupted) throw Interrupted("constraint_model_period");
  return r;
}

Eigen::Matrix<double, 6, 1> default_hat_guess(const Model& model, const JointReference& ref, double speed) {
  ref.validate();
  if (ref.hat_start.size() == 6) return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(ref.hat_start.data());
  Vec9 q = Vec9::Zero(), qd = q, qdd = q;
  ref.evaluate(0.0, q, qd, qdd);
  Eigen::Matrix<double, 6, 1> guess;
  guess << 0, 0, standing_height(model, q), 0, speed, 0;
  return guess;
}

namespace {
PeriodicOrbit shoot(const Model& model, const JointReference& ref, const Eigen::Matrix<double, 6, 1>& hat_guess,
                    const OrbitOptions& opt, int transient_cycles) {
  ref.validate();
  opt.validate();
  detail::require_finite(hat_guess, "hat_guess");
  PeriodicOrbit orbit;
  Vec18 x = on_reference(ref, hat_guess);
  auto period_map = [&](const Vec18& xs, Vec18& out) {
    const SimulationResult r = constraint_model_period(model, ref, xs, opt);
    if (!r.success()) return std::string(r.message);
    out = r.x_final;
    return std::string();
  };
  if (transient_cycles > 0) {
    const SimulationResult r = constraint_model_period(model, ref, x, opt, transient_cycles);
    if (!r.success()) {
      orbit.message = "the constraint model did not walk from the guess: " + r.message;
      orbit.x0 = x;
      return orbit;
    }
    x = r.x_final;
  }
  x(kX) = 0.0;
  Vec18 xT;
  auto residual = [&](const Vec18& xs, const Vec18& xe) {
    Eigen::Matrix<double, 5, 1> r;
    for (int i = 0; i < 5; ++i) r(i) = xe(kShoot[i]) - xs(kShoot[i]);
    return r;
  };
  if (const std::string err = period_map(x, xT); !err.empty()) {
    orbit.message = "shooting: the constraint model fell within one period: " + err;
    orbit.x0 = x;
    return orbit;
  }
  Eigen::Matrix<double, 5, 1> r = residual(x, xT);
  for (int it = 0;; ++it) {
    orbit.residual = r.cwiseAbs().maxCoeff();
    orbit.stride = xT(kX) - x(kX);
    orbit.newton_iterations = it;
    if (orbit.residual <= opt.tolerance) {
      orbit.converged = true;
      break;
    }
    if (it == opt.max_newton_iterations) break;
    Eigen::Matrix<double, 5, 5> A;
    for (int j = 0; j < 5; ++j) {
      Vec18 xp = x, xm = x, fp, fm;
      xp(kShoot[j]) += opt.fd_step;
      xm(kShoot[j]) -= opt.fd_step;
      const std::string ep = period_map(xp, fp), em = period_map(xm, fm);
      if (!ep.empty() || !em.empty()) {
        orbit.message = "shooting: a perturbed period fell: " + ep + em;
        orbit.x0 = x;
        return orbit;
      }
      for (int i = 0; i < 5; ++i) A(i, j) = (fp(kShoot[i]) - fm(kShoot[i])) / (2 * opt.fd_step) - (i == j ? 1.0 : 0.0);
    }
    const Eigen::Matrix<double, 5, 1> du = A.fullPivLu().solve(-r);
    // Damped Newton: far from the orbit a full step can make the model fall (the period map
    // is only piecewise smooth across contact events); halve it until the residual drops.
    bool accepted = false;
    double lambda = 1.0;
    for (int k = 0; k < 10 && !accepted; ++k, lambda *= 0.5) {
      Vec18 xc = x, xcT;
      for (int i = 0; i < 5; ++i) xc(kShoot[i]) += lambda * du(i);
      if (!period_map(xc, xcT).empty()) continue;
      const Eigen::Matrix<double, 5, 1> rc = residual(xc, xcT);
      if (rc.cwiseAbs().maxCoeff() < orbit.residual) {
        x = xc;
        xT = xcT;
        r = rc;
        accepted = true;
      }
    }
    if (!accepted) {
      orbit.message = "shooting: no damped Newton step reduced the residual";
      break;
    }
  }
  orbit.x0 = x;
  orbit.speed = orbit.stride / ref.period;
  std::ostringstream s;
  if (!orbit.message.empty()) s << orbit.message << "; ";
  s << (orbit.converged ? "converged" : "did not converge") << ": residual " << orbit.residual << " after "
    << orbit.newton_iterations << " Newton iterations, stride " << orbit.stride << " m";
  orbit.message = s.str();
  // Monodromy of the HAT state by central differences (the joints stay on the reference).
  for (int j = 0; j < 6; ++j) {
    Vec18 xp = x, xm = x, fp, fm;
    xp(kHat[j]) += opt.fd_step;
    xm(kHat[j]) -= opt.fd_step;
    if (!period_map(xp, fp).empty() || !period_map(xm, fm).empty()) break;
    for (int i = 0; i < 6; ++i) orbit.monodromy(i, j) = (fp(kHat[i]) - fm(kHat[i])) / (2 * opt.fd_step);
  }
  orbit.multipliers = Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(orbit.monodromy).eigenvalues();
  return orbit;
}
}  // namespace

}  // namespace flexgait
