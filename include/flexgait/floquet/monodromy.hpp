// The monodromy matrix Phi = X(T) of the variational equation dX/dt = D(t) X, X(0) = I
// (paper eq. 3.1-3.3), by two independent routes: (a) the variational equations integrated
// along the cycle with CVODES forward sensitivities, D(t) the exact (AD) Jacobian; (b) central
// finite differences of the nonlinear flow map over one period (the paper's supplementary B).
#pragma once

#include "flexgait/integrators/cvode.hpp"

#include <cvodes/cvodes.h>

namespace flexgait {

struct MonodromyOptions {
  double rtol = 1e-10;     // CVODE(S) tolerances of the state and the sensitivities
  double atol = 1e-12;
  double fd_step = 1e-6;   // route (b): central-difference step
  long max_steps = 200000;

  // Tolerances and fd_step finite and > 0, max_steps > 0: std::invalid_argument naming the field.
  void validate() const {
    detail::require_positive(rtol, "rtol");
    detail::require_positive(atol, "atol");
    detail::require_positive(fd_step, "fd_step");
    if (max_steps <= 0) throw std::invalid_argument("max_steps must be > 0, got " + std::to_string(max_steps));
  }
};

struct MonodromyResult {
  Mat18 monodromy = Mat18::Zero();
  bool success = false;
  std::string message;
  long n_steps = 0;
  long n_jacobian = 0;  // exact Jacobians evaluated for the sensitivity right-hand side
  double wall_time = 0.0;
  Vec18 x_end = Vec18::Zero();  // the state after one period (= x0 on the cycle, x advanced)
};

namespace detail {
// The arguments of either route.
template <class Law>
void validate_monodromy(const Model& model, const Law& law, const Vec18& x0, double t0, double T, const MonodromyOptions& opt) {
  require_finite(x0, "x0", state_name);
  require_finite_value(t0, "t0");
  if (!(std::isfinite(T) && T > 0)) throw std::invalid_argument("monodromy: period must be finite and > 0, got " + std::to_string(T));
  require_same_model(model, law);
  opt.validate();
}

template <class Law>
int cvodes_sens_rhs(int ns, realtype t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* user, N_Vector, N_Vector) {
  auto* d = static_cast<CvodeData<Law>*>(user);
  const Vec18 x = Eigen::Map<const Vec18>(N_VGetArrayPointer(y));
  if (diverged(x)) return 1;
  const Mat18 A = rhs_jacobian(*d->model, *d->law, x, t);  // D(t) of eq. (3.2)
  ++d->n_jacobian;
  for (int i = 0; i < ns; ++i)
    Eigen::Map<Vec18>(N_VGetArrayPointer(ySdot[i])) = A * Eigen::Map<const Vec18>(N_VGetArrayPointer(yS[i]));
  return 0;
}
}  // namespace detail

// Route (a): Phi over [t0, t0 + T] from x0 (on the cycle), by CVODES forward sensitivities.
template <class Law>
MonodromyResult monodromy_variational(const Model& model, const Law& law, const Vec18& x0, double t0, double T,
                                      const MonodromyOptions& opt = {}) {
  detail::validate_monodromy(model, law, x0, t0, T, opt);
  const auto wall0 = std::chrono::steady_clock::now();
  MonodromyResult res;
  SimulationOptions no_falls;
  no_falls.fall.enabled = false;
  detail::CvodeData<Law> data{&model, &law, &no_falls, {}};
  detail::CvodeSession cv;
  cv.state() = x0;
  void* mem = cv.mem();
  detail::cvode_setup(cv, data, t0, opt.rtol, opt.atol, opt.max_steps);
  N_Vector* yS = N_VCloneVectorArray(kNx, cv.y());
  for (int i = 0; i < kNx; ++i) {
    N_VConst(0.0, yS[i]);
    N_VGetArrayPointer(yS[i])[i] = 1.0;  // X(0) = I
  }
  struct Free {
    N_Vector* v;
    ~Free() { N_VDestroyVectorArray(v, kNx); }
  } free_yS{yS};
  detail::check_cv(CVodeSensInit(mem, kNx, CV_STAGGERED, detail::cvodes_sens_rhs<Law>, yS), "CVodeSensInit");
  detail::check_cv(CVodeSensEEtolerances(mem), "CVodeSensEEtolerances");
  detail::check_cv(CVodeSetSensErrCon(mem, SUNTRUE), "CVodeSetSensErrCon");
  detail::check_cv(CVodeSetStopTime(mem, t0 + T), "CVodeSetStopTime");
  realtype t = t0;
  const int flag = CVode(mem, t0 + T, cv.y(), &t, CV_NORMAL);
  CVodeGetNumSteps(mem, &res.n_steps);
  res.n_jacobian = data.n_jacobian;
  if (flag < 0) {
    res.message = std::string("CVODES failed: ") + CVodeGetReturnFlagName(flag) + (data.error.empty() ? "" : " (" + data.error + ")");
    return res;
  }
  detail::check_cv(CVodeGetSens(mem, &t, yS), "CVodeGetSens");
  for (int j = 0; j < kNx; ++j) res.monodromy.col(j) = Eigen::Map<const Vec18>(N_VGetArrayPointer(yS[j]));
  res.x_end = cv.state();
  res.success = true;
  res.message = "ok";
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

// Route (b): central differences of the one-period flow map (36 runs of CVODE).
template <class Law>
MonodromyResult monodromy_finite_difference(const Model& model, const Law& law, const Vec18& x0, double t0, double T,
                                            const MonodromyOptions& opt = {}) {
  detail::validate_monodromy(model, law, x0, t0, T, opt);
  const auto wall0 = std::chrono::steady_clock::now();
  MonodromyResult res;
  FallCriteria no_falls;
  no_falls.enabled = false;
  SimulationOptions o = detail::quiet_cvode(opt.rtol, opt.atol, no_falls);
  o.max_steps = opt.max_steps;
  for (int j = 0; j < kNx; ++j) {
    Vec18 xp = x0, xm = x0;
    xp(j) += opt.fd_step;
    xm(j) -= opt.fd_step;
    const SimulationResult rp = integrate_cvode(model, law, xp, t0, t0 + T, o);
    const SimulationResult rm = integrate_cvode(model, law, xm, t0, t0 + T, o);
    res.n_steps += rp.n_steps + rm.n_steps;
    if (!rp.success() || !rm.success()) {
      res.message = "a perturbed period failed: " + (rp.success() ? rm.message : rp.message);
      return res;
    }
    res.monodromy.col(j) = (rp.x_final - rm.x_final) / (2 * opt.fd_step);
  }
  res.success = true;
  res.message = "ok";
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace flexgait
