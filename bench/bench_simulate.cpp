// 113.5 s of simulated time (100 gait cycles of T = 1.135 s, the protocol of the paper's
// figure 10) of the model under PD torques, standing (the reference gait is not there yet):
// forward Euler at dt = 1e-5 s against CVODE. Medians of repeated runs.
#include <flexgait/flexgait.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace flexgait;

namespace {

struct Run {
  double wall;
  SimulationResult result;
};

Run median_run(const Model& m, const PDControl& law, const Vec18& x0, const SimulationOptions& o, int reps) {
  std::vector<Run> runs;
  for (int i = 0; i < reps; ++i) {
    SimulationResult r = simulate(m, law, x0, 0.0, 113.5, o);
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
  return e.result.success() && c.result.success() ? 0 : 1;
}
