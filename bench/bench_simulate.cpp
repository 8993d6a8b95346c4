// 113.5 s of simulated time (100 gait cycles of T = 1.135 s, the protocol of the paper's
// figure 10): the model standing under PD torques, then walking on the default gait under
// TrackingLaw (P = 1500, D = 10, from x_r(0) with theta + 0.001 rad, the paper's start), with
// the law's time-only part from the cycle's table and, as the peer, directly evaluated;
// forward Euler at dt = 1e-5 s and CVODE, and where CVODE's time goes. Medians of repeated runs.
#include <flexgait/flexgait.hpp>


#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace flexgait;

namespace {

struct Run {
  double wall;
  SimulationResult result;
};

template <class Law>
Run median_run(const Model& m, const Law& law, const Vec18& x0, const SimulationOptions& o, int reps, double t_end = 113.5) {
  std::vector<Run> runs;
  for (int i = 0; i < reps; ++i) {
    SimulationResult r = simulate(m, law, x0, 0.0, t_end, o);
    runs.push_back({r.wall_time, std::move(r)});
  }
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.wall < b.wall; });
  return runs[runs.size() / 2];
}

void report(const char* name, const Run& r, double target) {
  const auto& s = r.result;
  std::printf("%-28s wall %8.3f s (target <= %.1f s: %s)  steps %10ld  %10.3g steps/s  %5.2f f/step  jac %ld  status %s\n",
              name, r.wall, target, r.wall <= target ? "met" : "NOT met", s.n_steps, s.n_steps / r.wall,
              static_cast<double>(s.n_rhs) / static_cast<double>(std::max(1L, s.n_steps)), s.n_jacobian,
              status_name(s.status));
}

// Median over 7 batches of the time per call of body(i), in seconds.
template <class F> double per_call(F&& body, int n) {
  std::vector<double> batches;
  for (int b = 0; b < 7; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) body(i);
    batches.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n);
  }
  std::sort(batches.begin(), batches.end());
  return batches[batches.size() / 2];
}

volatile double sink = 0.0;

// Where a CVODE run's wall time goes: the counts of its callbacks times their cost per call,
// measured here on the run's own samples; the rest is CVODE itself (vector operations, step
// and order control, interpolation, root finding, the copies of J and M).
template <class Law> void cvode_breakdown(const Model& m, const Law& law, const Run& run) {
  const SimulationResult& r = run.result;
  const std::vector<Vec18>& xs = r.x;
  const std::size_t n = xs.size();
  const double t_f = per_call([&](int i) { sink += rhs<double>(m, law, xs[i % n], r.t[i % n])(12); }, 20000);
  const double t_j = per_call([&](int i) { sink += rhs_jacobian(m, law, xs[i % n], r.t[i % n])(12, 3); }, 2000);
  const double t_g = per_call([&](int i) { sink += detail::contact_heights(m, xs[i % n])[0] + detail::fall_margins(m, xs[i % n], FallCriteria{})[0]; }, 20000);
  // CVODE's linear solver (integrators/fixed_lu.hpp): M = I - gamma J, factored by a fixed-size
  // LU; each Newton iteration one solve with it.
  const Mat18 J = rhs_jacobian(m, law, xs[n / 2], r.t[n / 2]);
  Mat18 M;
  Eigen::PartialPivLU<Mat18> lu(kNx);
  Vec18 b;
  const double t_lu = per_call([&](int) {
    M = Mat18::Identity() - 1e-4 * J;
    lu.compute(M);
    sink += lu.matrixLU()(3, 3);
  }, 20000);
  const double t_bs = per_call([&](int) {
    b.setConstant(1.0);
    b = lu.solve(b);
    sink += b(3);
  }, 20000);
  const double w = run.wall;
  const double parts[5] = {r.n_rhs * t_f, r.n_jacobian * t_j, r.n_linear_setups * t_lu, r.n_nonlinear_iterations * t_bs,
                           r.n_root_evaluations * t_g};
  const char* names[5] = {"f(x, t)", "exact Jacobian (AD)", "LU of I - gamma J", "Newton solves with the LU",
                          "event (root) functions"};
  const long counts[5] = {r.n_rhs, r.n_jacobian, r.n_linear_setups, r.n_nonlinear_iterations, r.n_root_evaluations};
  const double costs[5] = {t_f, t_j, t_lu, t_bs, t_g};
  double sum = 0.0;
  std::printf("  where CVODE's %.3f s go (%ld steps, %ld error-test failures):\n", w, r.n_steps, r.n_error_test_failures);
  for (int i = 0; i < 5; ++i) {
    std::printf("    %-28s %9ld calls x %8.2f us = %7.3f s (%4.1f %%)\n", names[i], counts[i], costs[i] * 1e6, parts[i],
                100 * parts[i] / w);
    sum += parts[i];
  }
  std::printf("    %-28s %43.3f s (%4.1f %%)\n", "the rest (CVODE itself)", w - sum, 100 * (w - sum) / w);
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 3;
  const Model m;
  Vec18 x0 = standing_state(m);
  x0(kY) += 0.005;  // dropped from 5 mm so that the run starts with contact dynamics
  const PDControl law(Vec9(x0.head<9>()), {1500, 1500, 1500}, {10, 10, 10});
  SimulationOptions euler;
  euler.method = Method::kEuler;
  euler.dt = 1e-5;
  euler.sample_dt = 0.01;
  SimulationOptions cvode = euler;
  cvode.method = Method::kCVODE;
  cvode.rtol = 1e-8;
  cvode.atol = 1e-10;
  std::printf("113.5 s (100 cycles) standing under PD (1500 N m/rad, 10 N m s/rad), median of %d runs\n", reps);
  const Run e = median_run(m, law, x0, euler, reps);
  report("forward Euler dt = 1e-5 s", e, 6.0);
  const Run c = median_run(m, law, x0, cvode, reps);
  report("CVODE BDF rtol 1e-8", c, 0.3);
  const double dx = (e.result.x_final - c.result.x_final).cwiseAbs().maxCoeff();
  std::printf("ratio Euler / CVODE wall = %.1f; final states differ by %.2e (max abs)\n", e.wall / c.wall, dx);

  // Walking: the designed gait under TrackingLaw.
  const JointReference ref = load_gait(FLEXGAIT_DESIGNED_GAIT);
  const PeriodicOrbit orbit = constraint_orbit(m, ref);
  const ReferenceCycle cycle = reference_cycle(m, ref, orbit);
  const TrackingLaw walk(m, cycle, {1500, 1500, 1500}, {10, 10, 10});  // on the cycle's table: the default
  TrackingLaw walk_direct = walk;
  walk_direct.use_direct();
  Vec18 xw = cycle.state(0.0);
  xw(kTheta) += 0.001;
  const double t_walk = 100 * cycle.period;
  std::printf("\n100 walking cycles (%.1f s) on the default gait under TrackingLaw (P = 1500, D = 10) from x_r(0) + 0.001 rad "
              "on theta; table built by reference_cycle: max relative error %.2g; median of %d runs (direct: 1 run)\n",
              t_walk, cycle.feedforward_table ? cycle.feedforward_table->max_relative_error : -1.0, reps);
  const Run ew = median_run(m, walk, xw, euler, reps, t_walk);
  report("walk Euler, table", ew, 4.0);
  const Run ewd = median_run(m, walk_direct, xw, euler, 1, t_walk);
  report("walk Euler, direct", ewd, 4.0);
  std::printf("  per Euler step: table %.0f ns, direct %.0f ns, standing PD %.0f ns (same run); table / standing = %.2f\n",
              1e9 * ew.wall / ew.result.n_steps, 1e9 * ewd.wall / ewd.result.n_steps, 1e9 * e.wall / e.result.n_steps,
              (ew.wall / ew.result.n_steps) / (e.wall / e.result.n_steps));
  std::printf("cvode tolerances: rtol %g, atol %g, Newton convergence coefficient %g, fixed-size LU, exact (AD) Jacobian\n",
              cvode.rtol, cvode.atol, cvode.newton_convergence);
  const Run cw = median_run(m, walk, xw, cvode, reps, t_walk);
  report("walk CVODE, table", cw, 0.8);
  cvode_breakdown(m, walk, cw);
  const Run cwd = median_run(m, walk_direct, xw, cvode, 1, t_walk);
  report("walk CVODE, direct", cwd, 0.8);
  cvode_breakdown(m, walk_direct, cwd);
  std::printf("final states, table vs direct: Euler %.2e, CVODE %.2e (max abs); Euler vs CVODE %.2e\n",
              (ew.result.x_final - ewd.result.x_final).cwiseAbs().maxCoeff(),
              (cw.result.x_final - cwd.result.x_final).cwiseAbs().maxCoeff(),
              (ew.result.x_final - cw.result.x_final).cwiseAbs().maxCoeff());
  // The Newton coefficient (docs/model.md): SUNDIALS' default against ours, 10 walking cycles,
  // each final state against a run at rtol 1e-12, atol 1e-14.
  {
    SimulationOptions tight = cvode;
    tight.rtol = 1e-12;
    tight.atol = 1e-14;
    const double t10 = 10 * cycle.period;
    const SimulationResult ref10 = simulate(m, walk, xw, 0.0, t10, tight);
    std::printf("Newton convergence coefficient, 10 walking cycles at rtol %g (error: max abs against rtol 1e-12):\n", cvode.rtol);
    for (const double coef : {0.1, cvode.newton_convergence}) {
      SimulationOptions o = cvode;
      o.newton_convergence = coef;
      const Run r = median_run(m, walk, xw, o, reps, t10);
      std::printf("  %-6g wall %7.3f s  steps %7ld  error-test failures %6ld  Newton iterations %7ld  error %.2e\n", coef,
                  r.wall, r.result.n_steps, r.result.n_error_test_failures, r.result.n_nonlinear_iterations,
                  (r.result.x_final - ref10.x_final).cwiseAbs().maxCoeff());
    }
  }
  return e.result.success() && c.result.success() && ew.result.success() && cw.result.success() ? 0 : 1;
}
