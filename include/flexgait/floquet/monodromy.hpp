// The monodromy matrix Phi = X(T) of the variational equation dX/dt = D(t) X, X(0) = I
// (paper eq. 3.1-3.3), by two independent routes: (a) the variational equations integrated
// along the cycle with CVODES forward sensitivities, D(t) the exact (AD) Jacobian; (b) central
// finite differences of the nonlinear flow map over one period (the paper's supplementary B).
#pragma once

#include "flexgait/integrators/cvode.hpp"
#include "flexgait/integrators/simulate.hpp"

#include <cvodes/cvodes.h>

namespace flexgait {

// X(type, name, default, unit, rule, description), as FLEXGAIT_SIMULATION_OPTION_LIST.
#define FLEXGAIT_MONODROMY_OPTION_LIST(X)                                                             \
  X(double, rtol, 1e-10, "1", positive, "CVODE(S) relative tolerance of the state and the sensitivities") \
  X(double, atol, 1e-12, "1", positive, "CVODE(S) absolute tolerance")                                \
  X(double, fd_step, 1e-6, "1", positive, "finite_difference route: central-difference step")          \
  X(long, max_steps, 200000, "1", positive, "CVODE(S) internal steps per segment")

struct MonodromyOptions {
  FLEXGAIT_MONODROMY_OPTION_LIST(FLEXGAIT_DECLARE_OPTION)
  // Asked about every ~10 ms of wall time; returning true makes either route throw Interrupted
  // (Python: Ctrl-C). Empty: never asked.
  std::function<bool()> interrupt;
  void validate() const;  // std::invalid_argument naming the option
};
const std::vector<OptionInfo>& monodromy_option_info();

struct MonodromyResult {
  Mat18 monodromy = Mat18::Zero();
  bool success = false;
  std::string message;
  long n_steps = 0;
  long n_jacobian = 0;  // exact Jacobians evaluated for the sensitivity right-hand side
  int n_segments = 0;   // variational route: integration segments (switching times + 1)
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
  return guarded(d, [&]() {
    const Vec18 x = Eigen::Map<const Vec18>(N_VGetArrayPointer(y));
    if (diverged(x)) return 1;
    const Mat18 A = rhs_jacobian(*d->model, *d->law, x, t);  // D(t) of eq. (3.2)
    ++d->n_jacobian;
    for (int i = 0; i < ns; ++i)
      Eigen::Map<Vec18>(N_VGetArrayPointer(ySdot[i])) = A * Eigen::Map<const Vec18>(N_VGetArrayPointer(yS[i]));
    return 0;
  });
}
}  // namespace detail

// Route (a): Phi over [t0, t0 + T] from x0 (on the cycle), by CVODES forward sensitivities.
// At each switching time of the law the integration stops there and restarts, the state and
// the sensitivities carried over: a switch at a fixed time leaves X continuous, but the
// multistep history must not straddle the jump of the Jacobian.
template <class Law>
MonodromyResult monodromy_variational(const Model& model, const Law& law, const Vec18& x0, double t0, double T,
                                      const MonodromyOptions& opt = {}) {
  detail::validate_monodromy(model, law, x0, t0, T, opt);
  const auto wall0 = std::chrono::steady_clock::now();
  MonodromyResult res;
  SimulationOptions no_falls;
  no_falls.fall.enabled = false;
  detail::CvodeData<Law> data{&model, &law, &no_falls, {}, 0, nullptr};
  detail::CvodeSession cv;
  cv.state() = x0;
  void* mem = cv.mem();
  detail::cvode_setup(cv, data, t0, opt.rtol, opt.atol, opt.max_steps, no_falls.newton_convergence);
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
  const std::vector<double> stops = detail::stop_times(switching_times(law, t0, t0 + T), t0, t0 + T);
  // With an interrupt to ask, CVODES also returns every kPollInterval of the cycle: an output
  // only interpolates, so the steps, and Phi, are the same.
  constexpr double kPollInterval = 0.01;  // s
  const bool poll = static_cast<bool>(opt.interrupt);
  detail::InterruptPoll interrupted(opt.interrupt, 1);
  realtype t = t0;
  for (std::size_t k = 0; k < stops.size(); ++k) {
    if (k > 0) {
      detail::check_cv(CVodeGetSens(mem, &t, yS), "CVodeGetSens");
      detail::check_cv(CVodeReInit(mem, t, cv.y()), "CVodeReInit");
      detail::check_cv(CVodeSensReInit(mem, CV_STAGGERED, yS), "CVodeSensReInit");
    }
    detail::check_cv(CVodeSetStopTime(mem, stops[k]), "CVodeSetStopTime");
    int flag = 0;
    do {
      interrupted.check("monodromy");
      const double tout = poll ? std::min<double>(stops[k], t + kPollInterval) : stops[k];
      flag = CVode(mem, tout, cv.y(), &t, CV_NORMAL);
      if (data.exception) std::rethrow_exception(data.exception);
    } while (flag >= 0 && t < stops[k]);
    long steps = 0;
    CVodeGetNumSteps(mem, &steps);
    res.n_steps += steps;
    if (flag < 0) {
      res.message = std::string("CVODES failed: ") + CVodeGetReturnFlagName(flag) + (data.error.empty() ? "" : " (" + data.error + ")");
      res.n_jacobian = data.n_jacobian;
      return res;
    }
    ++res.n_segments;
  }
  res.n_jacobian = data.n_jacobian;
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
  o.interrupt = opt.interrupt;
  for (int j = 0; j < kNx; ++j) {
    Vec18 xp = x0, xm = x0;
    xp(j) += opt.fd_step;
    xm(j) -= opt.fd_step;
    const SimulationResult rp = integrate_cvode(model, law, xp, t0, t0 + T, o);
    const SimulationResult rm = rp.status == Status::kInterrupted ? rp : integrate_cvode(model, law, xm, t0, t0 + T, o);
    if (rm.status == Status::kInterrupted) throw Interrupted("monodromy");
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
