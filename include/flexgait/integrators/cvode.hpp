// CVODE (SUNDIALS) integration of the 18-state model: BDF on fixed-length vectors
// (fixed_nvector.hpp) with a fixed-size direct linear solver (fixed_lu.hpp) and the exact
// Jacobian of the core, root finding for contact events and falls, and exact stops (with
// re-initialisation) at the torque law's switching times.
#pragma once

#include "flexgait/integrators/detail.hpp"
#include "flexgait/integrators/fixed_lu.hpp"
#include "flexgait/integrators/fixed_nvector.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <memory>

namespace flexgait {

namespace detail {

// Owns the SUNDIALS objects of one run.
class CvodeSession {
 public:
  CvodeSession() {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(kNx, ctx_);
    if (y_) use_fixed_length_ops(y_);
    A_ = SUNDenseMatrix(kNx, kNx, ctx_);
    ls_ = fixed_lu_solver(ctx_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (!y_ || !A_ || !ls_ || !mem_) throw std::runtime_error("could not allocate the CVODE solver");
  }
  ~CvodeSession() {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeSession(const CvodeSession&) = delete;
  CvodeSession& operator=(const CvodeSession&) = delete;

  void* mem() const { return mem_; }
  N_Vector y() const { return y_; }
  SUNMatrix A() const { return A_; }
  SUNLinearSolver ls() const { return ls_; }
  Eigen::Map<Vec18> state() { return Eigen::Map<Vec18>(N_VGetArrayPointer(y_)); }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
};

inline void check_cv(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string(what) + " failed: " + CVodeGetReturnFlagName(flag));
}

// Root functions: the contact heights, then the active fall margins (FallCriteria).
constexpr int kContactRoots = kNumContacts;
inline int root_count(const FallCriteria& c) { return kContactRoots + active_fall_margins(c); }

template <class Law> struct CvodeData {
  const Model* model;
  const Law* law;
  const SimulationOptions* opt;
  std::string error;
  long n_jacobian = 0;  // sensitivity right-hand sides (floquet/monodromy.hpp)
  // An exception of the torque law (a law written in Python, a check that failed): C++
  // exceptions must not cross CVODE's C frames, so the callback keeps it and fails, and the
  // run rethrows it once CVODE has returned.
  std::exception_ptr exception;
};

// Runs a callback body, keeping its exception for the caller of CVode (returns -1: fatal).
template <class Data, class F> int guarded(Data* d, F&& body) {
  try {
    return body();
  } catch (...) {
    d->exception = std::current_exception();
    return -1;
  }
}

template <class Law> int cvode_rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CvodeData<Law>*>(user);
  return guarded(d, [&]() {
    const Eigen::Map<const Vec18> x(N_VGetArrayPointer(y));
    Eigen::Map<Vec18> xd(N_VGetArrayPointer(ydot));
    if (diverged(x)) return 1;  // recoverable: CVODE retries with a smaller step
    xd = rhs_monitored(*d->model, *d->law, Vec18(x), t, nullptr);
    for (int i = 0; i < kNx; ++i)
      if (!std::isfinite(xd(i))) return 1;
    return 0;
  });
}

template <class Law>
int cvode_jacobian(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<CvodeData<Law>*>(user);
  return guarded(d, [&]() {
    const Eigen::Map<const Vec18> x(N_VGetArrayPointer(y));
    if (diverged(x)) return 1;
    const Mat18 A = rhs_jacobian(*d->model, *d->law, Vec18(x), t);
    std::memcpy(SM_DATA_D(J), A.data(), sizeof(double) * kNx * kNx);  // both column-major
    return 0;
  });
}

template <class Law> int cvode_roots(realtype, N_Vector y, realtype* g, void* user) {
  auto* d = static_cast<CvodeData<Law>*>(user);
  return guarded(d, [&]() {
    const Vec18 x = Eigen::Map<const Vec18>(N_VGetArrayPointer(y));
    const std::array<double, kNumContacts> h = contact_heights(*d->model, x);
    for (int i = 0; i < kContactRoots; ++i) g[i] = h[i];
    const FallCriteria& c = d->opt->fall;
    const int n = active_fall_margins(c);
    if (n == 0) return 0;
    const std::array<double, kFallMargins> m = fall_margins(*d->model, x, c);
    for (int i = 0; i < n; ++i) g[kContactRoots + i] = m[i];
    return 0;
  });
}

inline void cvode_silent_errors(int, const char*, const char*, char* msg, void* user) {
  *static_cast<std::string*>(user) = msg;
}

// The common setup of a run: BDF from (t0, the session's state), errors kept in data.error,
// the exact Jacobian, tolerances, the Newton convergence coefficient and the step limit.
template <class Law>
void cvode_setup(CvodeSession& cv, CvodeData<Law>& data, double t0, double rtol, double atol, long max_steps,
                 double newton_convergence) {
  void* mem = cv.mem();
  check_cv(CVodeInit(mem, cvode_rhs<Law>, t0, cv.y()), "CVodeInit");
  check_cv(CVodeSetErrHandlerFn(mem, cvode_silent_errors, &data.error), "CVodeSetErrHandlerFn");
  check_cv(CVodeSetUserData(mem, &data), "CVodeSetUserData");
  check_cv(CVodeSStolerances(mem, rtol, atol), "CVodeSStolerances");
  check_cv(CVodeSetLinearSolver(mem, cv.ls(), cv.A()), "CVodeSetLinearSolver");
  check_cv(CVodeSetJacFn(mem, cvode_jacobian<Law>), "CVodeSetJacFn");
  check_cv(CVodeSetMaxNumSteps(mem, max_steps), "CVodeSetMaxNumSteps");
  check_cv(CVodeSetNonlinConvCoef(mem, newton_convergence), "CVodeSetNonlinConvCoef");
}

}  // namespace detail

template <class Law>
SimulationResult integrate_cvode(const Model& model, const Law& law, const Vec18& x0, double t0, double t1,
                                 const SimulationOptions& opt) {
  SimulationResult res;
  std::vector<double> samples, stops;
  detail::begin_run(model, law, x0, t0, t1, opt, res, samples, stops);
  const auto wall0 = std::chrono::steady_clock::now();

  detail::CvodeData<Law> data{&model, &law, &opt, {}, 0, nullptr};
  detail::CvodeSession cv;
  cv.state() = x0;
  void* mem = cv.mem();
  detail::cvode_setup(cv, data, t0, opt.rtol, opt.atol, opt.max_steps > 0 ? opt.max_steps : 100000,
                      opt.newton_convergence);
  if (opt.max_step > 0) detail::check_cv(CVodeSetMaxStep(mem, opt.max_step), "CVodeSetMaxStep");
  const int n_roots = detail::root_count(opt.fall);
  detail::check_cv(CVodeRootInit(mem, n_roots, detail::cvode_roots<Law>), "CVodeRootInit");
  detail::check_cv(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  detail::check_cv(CVodeSetStopTime(mem, stops[0]), "CVodeSetStopTime");

  auto add_counters = [&]() {
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    res.n_steps += v;
    CVodeGetNumRhsEvals(mem, &v);
    res.n_rhs += v;
    CVodeGetNumJacEvals(mem, &v);
    res.n_jacobian += v;
    CVodeGetNumErrTestFails(mem, &v);
    res.n_error_test_failures += v;
    CVodeGetNumNonlinSolvIters(mem, &v);
    res.n_nonlinear_iterations += v;
    CVodeGetNumLinSolvSetups(mem, &v);
    res.n_linear_setups += v;
    CVodeGetNumGEvals(mem, &v);
    res.n_root_evaluations += v;
  };
  double t = t0;
  Vec18 x = x0;
  auto finish = [&](Status st, std::string msg) {
    add_counters();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return detail::finish(res, st, std::move(msg), t, x, wall);
  };
  const detail::CycleClock clock = detail::cycle_clock(law, opt, t0);
  auto record_fall = [&](double tf, const char* why) { return detail::record_fall(res, tf, clock, opt.record_events, why); };
  detail::InterruptPoll interrupted(opt.interrupt, 1);

  Monitor mon;
  detail::rhs_monitored(model, law, x0, t0, &mon);
  if (const char* why = detail::fall_reason(x0, mon, opt.fall)) {
    const std::string msg = record_fall(t0, why);
    return finish(Status::kFall, msg);
  }
  bool in_contact[kNumContacts];
  for (int i = 0; i < kNumContacts; ++i) in_contact[i] = mon.force[i].y() > 0.0;

  std::size_t k = 0, stop = 0;
  while (k < samples.size() && samples[k] <= t0) {
    res.t.push_back(samples[k++]);
    res.x.push_back(x0);
  }
  // At a stop: the torque law is discontinuous here, restart the multistep history from this
  // state (the last stop is t1 itself).
  auto land_on_stop = [&]() {
    t = stops[stop];
    if (++stop < stops.size()) {
      ++res.n_switches;
      add_counters();
      detail::check_cv(CVodeReInit(mem, t, cv.y()), "CVodeReInit");
      detail::check_cv(CVodeSetStopTime(mem, stops[stop]), "CVodeSetStopTime");
    }
  };
  int roots[detail::kContactRoots + kFallMargins];
  bool at_root = false;  // the last return was a root, at t
  int grazing_restarts = 0;
  // With an interrupt to ask, CVODE also returns every kPollInterval of simulated time: an
  // output only interpolates, so the steps, and the trajectory, are the same.
  constexpr double kPollInterval = 0.01;  // s
  const bool poll = static_cast<bool>(opt.interrupt);
  while (t < t1) {
    if (interrupted()) return finish(Status::kInterrupted, detail::interrupted_message());
    double tout = (k < samples.size() && samples[k] < stops[stop]) ? samples[k] : stops[stop];
    if (poll) tout = std::min(tout, t + kPollInterval);
    if (tout - t <= 1e-12 * std::max(1.0, std::abs(t))) {
      // A sample or switch within round-off of t (a sample grid through a switching time):
      // closer than CVODE can step (CV_TOO_CLOSE); it is here.
      if (tout < stops[stop]) {
        res.t.push_back(samples[k++]);
        res.x.push_back(x);
      } else {
        land_on_stop();
      }
      continue;
    }
    realtype tret = t;
    const int flag = CVode(mem, tout, cv.y(), &tret, CV_NORMAL);
    if (data.exception) std::rethrow_exception(data.exception);
    if (flag == CV_ILL_INPUT && at_root && ++grazing_restarts <= 100) {
      // A contact point grazing the ground: the only ill input CVODE reports on the call after
      // a root return is its check for close roots (cvRcheck2): a root function zero again at
      // the root, touchdown and liftoff closer than it can separate. Restart from the root's state, where CVODE sets a root function that
      // is zero aside until it moves away, and take the contact flags from the forces.
      data.error.clear();
      add_counters();
      cv.state() = x;
      detail::check_cv(CVodeReInit(mem, t, cv.y()), "CVodeReInit");
      detail::check_cv(CVodeSetStopTime(mem, stops[stop]), "CVodeSetStopTime");
      detail::rhs_monitored(model, law, x, t, &mon);
      for (int i = 0; i < kNumContacts; ++i) {
        const bool now = mon.force[i].y() > 0.0;
        if (now != in_contact[i]) detail::record_contact_change(in_contact, i, t, clock, opt.record_events, res.events);
      }
      at_root = false;
      continue;
    }
    at_root = flag == CV_ROOT_RETURN;
    if (flag < 0) {
      // y holds the last successful state; CVODE's message says why it stopped.
      CVodeGetCurrentTime(mem, &tret);
      const bool bad = detail::diverged(Vec18(cv.state()));
      std::ostringstream s;
      s << "CVODE stopped at t = " << t << " s: " << CVodeGetReturnFlagName(flag);
      if (!data.error.empty()) s << " (" << data.error << ")";
      return finish(flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR || bad
                        ? Status::kDiverged
                        : Status::kSolverFailure,
                    s.str());
    }
    t = tret;
    x = cv.state();
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(mem, roots);
      for (int i = 0; i < detail::kContactRoots; ++i) {
        if (roots[i] == 0) continue;
        const bool touch = roots[i] < 0;  // height decreasing through zero
        if (touch != in_contact[i]) detail::record_contact_change(in_contact, i, t, clock, opt.record_events, res.events);
      }
      for (int r = detail::kContactRoots; r < n_roots; ++r) {
        if (roots[r] >= 0) continue;  // a fall margin crossing downward
        const std::string msg = record_fall(t, fall_margin_name(r - detail::kContactRoots));
        return finish(Status::kFall, msg);
      }
      continue;
    }
    if (detail::diverged(x)) return finish(Status::kDiverged, detail::divergence_message(x, t));
    while (k < samples.size() && samples[k] <= t) {
      res.t.push_back(samples[k++]);
      res.x.push_back(x);
    }
    if (t >= stops[stop]) land_on_stop();
  }
  return finish(Status::kSuccess, "reached t_end");
}

}  // namespace flexgait
