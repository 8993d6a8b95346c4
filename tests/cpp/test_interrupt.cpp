// Every long loop of the core asks its interrupt callback (Ctrl-C from Python) often enough to
// stop within 0.5 s, and a fixed-step run that cannot finish within max_steps is refused up front.
#include "helpers.hpp"

#include <catch2/catch.hpp>

#include <chrono>

using namespace flexgait;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Says stop once `after` seconds have passed since it was made, and records when it first did.
struct StopAfter {
  double start = now(), after, said = -1.0;
  explicit StopAfter(double a) : after(a) {}
  std::function<bool()> callback() {
    return [this]() {
      if (now() - start < after) return false;
      if (said < 0.0) said = now();
      return true;
    };
  }
  // Seconds from the first "stop" to the moment this is called.
  double latency() const { return said < 0.0 ? 1e9 : now() - said; }
};

const std::function<bool()> kAlways = []() { return true; };

}  // namespace

TEST_CASE("variational_grid stops within 0.5 s of an interrupt on a long grid", "[interrupt]") {
  const auto& kb = test::knee_bend();
  StopAfter stop(0.05);
  CHECK_THROWS_AS(variational_grid(kb.model, kb.cycle, 0.0, 200000, stop.callback()), Interrupted);
  CHECK(stop.latency() < 0.5);
}

TEST_CASE("monodromy_affine and max_multiplier_map stop on an interrupt", "[interrupt]") {
  const auto& kb = test::knee_bend();
  const VariationalGrid g = variational_grid(kb.model, kb.cycle, 0.0, 2000);
  const Vec9 P = gain_diagonal({1500, 1500, 1500}), D = gain_diagonal({10, 10, 10});
  CHECK_THROWS_AS(monodromy_affine(g, P, D, kAlways), Interrupted);
  CHECK_NOTHROW(monodromy_affine(g, P, D, []() { return false; }));
  for (int threads : {1, 2}) {
    bool interrupted = false;
    const std::vector<double> v = max_multiplier_map(g, {1500, 1600}, {1500}, {1500, 1700}, 10.0, threads, kAlways, &interrupted);
    CHECK(interrupted);
    CHECK(v.size() == 4);
  }
}

TEST_CASE("reference_cycle and its feed-forward table stop within 0.5 s of an interrupt", "[interrupt]") {
  const auto& kb = test::knee_bend();
  OrbitOptions o;
  StopAfter stop(0.05);
  o.interrupt = stop.callback();
  CHECK_THROWS_AS(reference_cycle(kb.model, kb.ref, kb.orbit, 1 << 20, o), Interrupted);
  CHECK(stop.latency() < 0.5);
  CHECK_THROWS_AS(feedforward_table(kb.model, kb.cycle, 1, kAlways), Interrupted);
}

TEST_CASE("the orbit search and both monodromy routes stop on an interrupt", "[interrupt]") {
  const auto& kb = test::knee_bend();
  OrbitOptions o;
  o.interrupt = kAlways;
  CHECK_THROWS_AS(constraint_orbit(kb.model, kb.ref, o), Interrupted);
  CHECK_THROWS_AS(constraint_model_period(kb.model, kb.ref, kb.orbit.x0, o), Interrupted);
  const TrackingLaw law = TrackingLaw::from_diagonals(kb.model, kb.cycle, gain_diagonal({1500, 1500, 1500}),
                                                      gain_diagonal({10, 10, 10}), 0.0);
  MonodromyOptions m;
  m.interrupt = kAlways;
  const Vec18 x0 = kb.cycle.state(0.0);
  CHECK_THROWS_AS(monodromy_variational(kb.model, law, x0, 0.0, kb.cycle.period, m), Interrupted);
  CHECK_THROWS_AS(monodromy_finite_difference(kb.model, law, x0, 0.0, kb.cycle.period, m), Interrupted);
}

TEST_CASE("a fixed-step run needing more than max_steps is refused before it starts", "[interrupt][validation]") {
  const Model m;
  const PDControl law(Vec9::Zero(), {1500, 1500, 1500}, {10, 10, 10});
  const Vec18 x0 = standing_state(m);
  SimulationOptions o;
  o.dt = 1e-5;
  o.max_steps = 1000;
  o.sample_dt = 0.0;
  for (Method method : {Method::kEuler, Method::kRK4}) {
    o.method = method;
    const double t0 = now();
    CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o),
                      Catch::Contains(std::string(method_name(method)) + ": (t_end - t_start) / dt = 100000 steps exceeds max_steps = 1000"));
    CHECK(now() - t0 < 0.1);
    // Exactly max_steps steps is allowed.
    const SimulationResult r = simulate(m, law, x0, 0.0, 0.01, o);
    CHECK(r.success());
    CHECK(r.n_steps == 1000);
  }
  o.method = Method::kEuler;
  o.dt = 1e-300;
  o.max_steps = 1000000000;
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("exceeds max_steps = 1000000000"));
}

TEST_CASE("samples beyond half the physical memory are refused with the numbers", "[interrupt][validation]") {
  const Model m;
  const PDControl law(Vec9::Zero(), {1500, 1500, 1500}, {10, 10, 10});
  SimulationOptions o;
  o.sample_dt = 1e-12;
  CHECK_THROWS_WITH(simulate(m, law, standing_state(m), 0.0, 1e3, o),
                    Catch::Contains("sample_dt gives 1e+15 samples") && Catch::Contains("half the physical memory"));
  CHECK_THROWS_WITH(detail::require_sample_memory(1e15, "t_eval"), Catch::Contains("t_eval gives 1e+15 samples"));
  CHECK_NOTHROW(detail::require_sample_memory(1e6, "t_eval"));
}
