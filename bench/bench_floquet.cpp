// One monodromy matrix at a new gain set (variational equations, CVODES, and the gain-affine fast
// path) on a gait: the provisional knee-bend reference, or the gait file given as the argument
// (the designed walking gait in bench/run_benchmarks.sh, which then also gets the gait's stability
// check: stable at P = 1500, and what it is at 700); medians over gain sets,
// with the step count per period.
#include <flexgait/flexgait.hpp>

#include <algorithm>
#include <chrono>
#include <thread>
#include <cstdio>
#include <utility>
#include <vector>

using namespace flexgait;

int main(int argc, char** argv) {
  const Model m;
  const JointReference ref = argc > 1 ? load_gait(argv[1]) : knee_bend_reference(m);
  const PeriodicOrbit orbit = constraint_orbit(m, ref);
  if (!orbit.converged) {
    std::printf("no periodic orbit of the constraint model: %s\n", orbit.message.c_str());
    return 1;
  }
  const ReferenceCycle cycle = reference_cycle(m, ref, orbit);
  std::printf("gait: %s\n", ref.name.c_str());
  std::vector<double> wall, fd_wall;
  std::vector<long> steps;
  std::vector<std::pair<double, FloquetAnalysis>> checked;  // the gait's checked gain sets
  for (double P : {1500.0, 1300.0, 1100.0, 900.0, 700.0}) {
    const TrackingLaw law(m, cycle, {P, P, P}, {10, 10, 10});
    const MonodromyResult r = monodromy_variational(m, law, cycle.state(0.0), 0.0, cycle.period);
    wall.push_back(r.wall_time);
    steps.push_back(r.n_steps);
    if (P == 1500.0 || P == 700.0) checked.emplace_back(P, analyze_monodromy(r.monodromy));
    if (P == 1500.0) {
      MonodromyOptions fo;
      fo.rtol = 1e-12;
      fo.atol = 1e-14;
      fo.fd_step = 1e-5;
      fd_wall.push_back(monodromy_finite_difference(m, law, cycle.state(0.0), 0.0, cycle.period, fo).wall_time);
    }
  }
  // The gain-affine fast path: the grid once, then each gain set.
  const auto g0 = std::chrono::steady_clock::now();
  const VariationalGrid grid = variational_grid(m, cycle, 0.0, 2000);
  const double grid_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
  std::vector<double> fast;
  double max_rel = 0.0;
  for (double P : {1500.0, 1300.0, 1100.0, 900.0, 700.0}) {
    const auto t1 = std::chrono::steady_clock::now();
    const Mat18 Phi = monodromy_affine(grid, gain_diagonal({P, P, P}), gain_diagonal({10, 10, 10}));
    fast.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    const TrackingLaw law(m, cycle, {P, P, P}, {10, 10, 10});
    const Mat18 ref_phi = monodromy_variational(m, law, cycle.state(0.0), 0.0, cycle.period).monodromy;
    max_rel = std::max(max_rel, (Phi - ref_phi).cwiseAbs().maxCoeff() / ref_phi.cwiseAbs().maxCoeff());
  }
  std::sort(fast.begin(), fast.end());
  const double fmed = fast[fast.size() / 2];
  std::printf("gain-affine fast path (grid of 2000 steps built once in %.0f ms): median %.1f ms per gain set "
              "(target <= 5 ms, the speed issue: %s); max relative difference to the variational route %.1e\n",
              1e3 * grid_s, 1e3 * fmed, fmed <= 0.005 ? "met" : "NOT met", max_rel);
  std::vector<double> axis(16);
  for (int i = 0; i < 16; ++i) axis[i] = 1500.0 * i / 15.0;
  const auto s0 = std::chrono::steady_clock::now();
  const std::vector<double> map = max_multiplier_map(grid, axis, axis, axis, 10.0);
  const double map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  std::printf("16^3 stability map over [0, 1500]^3, D = 10: %.1f s on %u threads (target <= 60 s: %s)\n", map_s,
              std::max(1u, std::thread::hardware_concurrency()), map_s <= 60 ? "met" : "NOT met");
  std::sort(wall.begin(), wall.end());
  std::sort(steps.begin(), steps.end());
  const double med = wall[wall.size() / 2];
  std::printf("reference route, variational equations (CVODES rtol 1e-10): median %.1f ms per gain set over %zu, "
              "median %ld steps per period\n",
              1e3 * med, wall.size(), steps[steps.size() / 2]);
  std::printf("finite-difference route (36 CVODE runs, rtol 1e-12): %.1f ms; ratio FD / variational = %.2f\n", 1e3 * fd_wall[0],
              fd_wall[0] / med);
  for (const auto& [P, a] : checked)
    std::printf("stability at P = %g, D = 10 (variational route): max |multiplier| %.4f, %s\n", P, a.max_multiplier,
                a.stable() ? "stable" : "unstable");
  return 0;
}
