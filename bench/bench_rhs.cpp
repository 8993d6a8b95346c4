// Micro-benchmarks of the hot path: f(x, t) with contact and a PD torque law, and one
// forward-Euler step of the 18-state model (the paper's integrator, dt = 1e-5 s), standing;
// the same walking on the default gait under TrackingLaw (its time-only part from the cycle's
// table, and directly evaluated), the time-only part alone, and the exact Jacobian.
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

// The designed walking gait (python/flexgait/gaits/designed.json), built once.
struct Walking {
  Model m;
  JointReference ref;
  PeriodicOrbit orbit;
  ReferenceCycle cycle;
  Walking() : ref(load_gait(FLEXGAIT_DESIGNED_GAIT)) {
    orbit = constraint_orbit(m, ref);
    cycle = reference_cycle(m, ref, orbit);
  }
  TrackingLaw law(bool table) const {
    TrackingLaw l(m, cycle, {1500, 1500, 1500}, {10, 10, 10});
    if (!table) l.use_direct();
    return l;
  }
  // x_r at phase 0.3 (single stance), theta + 0.001 rad.
  Vec18 state() const {
    Vec18 x = cycle.state(0.3 * cycle.period);
    x(kTheta) += 0.001;
    return x;
  }
};
const Walking& walking() {
  static const Walking w;
  return w;
}

void rhs_tracking(benchmark::State& st, bool table) {
  const Walking& w = walking();
  const TrackingLaw law = w.law(table);
  const Vec18 x = w.state();
  double t = 0.3 * w.cycle.period;
  for (auto _ : st) {
    Vec18 f = rhs<double>(w.m, law, x, t);
    t += 1e-5;  // the time-only part changes every step
    benchmark::DoNotOptimize(f);
  }
}
void BM_rhs_tracking_walk(benchmark::State& st) { rhs_tracking(st, true); }
void BM_rhs_tracking_walk_direct(benchmark::State& st) { rhs_tracking(st, false); }
BENCHMARK(BM_rhs_tracking_walk);
BENCHMARK(BM_rhs_tracking_walk_direct);

// Euler steps walking from x_r(0) + 0.001 rad on theta (stays on the cycle).
void euler_tracking(benchmark::State& st, bool table) {
  const Walking& w = walking();
  const TrackingLaw law = w.law(table);
  Vec18 x = w.cycle.state(0.0);
  x(kTheta) += 0.001;
  const double dt = 1e-5;
  double t = 0.0;
  for (auto _ : st) {
    x += dt * rhs<double>(w.m, law, x, t);
    t += dt;
    benchmark::DoNotOptimize(x);
  }
}
void BM_euler_step_tracking_walk(benchmark::State& st) { euler_tracking(st, true); }
void BM_euler_step_tracking_walk_direct(benchmark::State& st) { euler_tracking(st, false); }
BENCHMARK(BM_euler_step_tracking_walk);
BENCHMARK(BM_euler_step_tracking_walk_direct);

// The time-only part alone: the table, and the direct evaluation (reference + inverse dynamics).
void BM_tracking_time_part_table(benchmark::State& st) {
  const Walking& w = walking();
  const FeedforwardTable& tab = *w.cycle.feedforward_table;
  double t = 0.0;
  for (auto _ : st) {
    Vec6 q, qd, u;
    tab.evaluate(t, q, qd, u);
    t += 1e-5;
    benchmark::DoNotOptimize(u);
    benchmark::DoNotOptimize(qd);
  }
}
void BM_tracking_time_part_direct(benchmark::State& st) {
  const Walking& w = walking();
  double t = 0.0;
  for (auto _ : st) {
    Vec9 q, qd, qdd;
    w.cycle.evaluate(t, q, qd, qdd);
    Vec9 u = inverse_dynamics<double>(w.m, q, qd, qdd);
    t += 1e-5;
    benchmark::DoNotOptimize(u);
    benchmark::DoNotOptimize(qd);
  }
}
BENCHMARK(BM_tracking_time_part_table);
BENCHMARK(BM_tracking_time_part_direct);

void BM_rhs_jacobian_tracking_walk(benchmark::State& st) {
  const Walking& w = walking();
  const TrackingLaw law = w.law(true);
  const Vec18 x = w.state();
  double t = 0.3 * w.cycle.period;
  for (auto _ : st) {
    Mat18 J = rhs_jacobian(w.m, law, x, t);
    t += 1e-5;
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_rhs_jacobian_tracking_walk);

}  // namespace

BENCHMARK_MAIN();
