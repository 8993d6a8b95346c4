// Micro-benchmarks of the hot path: f(x, t) with contact and a PD torque law, and one
// forward-Euler step of the 18-state model (the paper's integrator, dt = 1e-5 s).
#include <benchmark/benchmark.h>
#include <flexgait/flexgait.hpp>

using namespace flexgait;

namespace {

// Standing, slightly perturbed so that every branch of the contact law is exercised.
Vec18 bench_state(const Model& m) {
  Vec18 x = standing_state(m);
  x(kY) -= 0.001;
  for (int i = kNq; i < kNx; ++i) x(i) = 0.01 * ((i * 7) % 5 - 2);
  return x;
}

void BM_rhs_pd_contact(benchmark::State& st) {
  const Model m;
  const Vec18 x = bench_state(m);
  const PDControl law(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10});
  for (auto _ : st) {
    Vec18 f = rhs<double>(m, law, x, 0.0);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_rhs_pd_contact);

void BM_euler_step(benchmark::State& st) {
  const Model m;
  Vec18 x = bench_state(m);
  const PDControl law(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10});
  const double dt = 1e-5;
  double t = 0.0;
  for (auto _ : st) {
    x += dt * rhs<double>(m, law, x, t);
    t += dt;
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_euler_step);

void BM_rhs_jacobian(benchmark::State& st) {
  const Model m;
  const Vec18 x = bench_state(m);
  const PDControl law(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10});
  for (auto _ : st) {
    Mat18 J = rhs_jacobian(m, law, x, 0.0);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_rhs_jacobian);

void BM_mass_matrix(benchmark::State& st) {
  const Model m;
  const Vec9 q = bench_state(m).head<9>();
  for (auto _ : st) {
    Mat9 J = mass_matrix<double>(m, q);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_mass_matrix);

}  // namespace

BENCHMARK_MAIN();
