// The rules written once (the orbit's start, the cycle period, the table's seam, switching
// times in the variational route), each checked where its copies used to disagree.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace flexgait;

TEST_CASE("the orbit search starts from hat_start with no transients, whatever the options", "[rules][gait]") {
  const test::DesignedGait& g = test::designed_gait();
  REQUIRE(g.ref.hat_start.size() == 6);
  CHECK(g.orbit.converged);
  CHECK(g.orbit.newton_iterations == 0);
  // Options that say nothing about transient cycles keep the rule (they used to disable it).
  OrbitOptions o;
  o.tolerance = 1e-9;
  o.rtol = 1e-12;
  const PeriodicOrbit again = constraint_orbit(g.model, g.ref, o);
  INFO(again.message);
  CHECK(again.converged);
  CHECK(again.newton_iterations == 0);
  // A gait without hat_start runs kTransientCycles first, from upright.
  const test::KneeBend& kb = test::knee_bend();
  REQUIRE(kb.ref.hat_start.empty());
  CHECK(kb.orbit.converged);
}

TEST_CASE("cycle indices count the law's own period", "[rules][integrators]") {
  const Model model;
  const JointReference ref = knee_bend_reference(model, 0.8);
  const PeriodicOrbit orbit = constraint_orbit(model, ref);
  REQUIRE(orbit.converged);
  const ReferenceCycle cycle = reference_cycle(model, ref, orbit);
  const TrackingLaw law(model, cycle, {100, 100, 100}, {10, 10, 10});
  CHECK(law.period() == 0.8);
  for (Method method : {Method::kCVODE, Method::kEuler}) {
    SimulationOptions o;
    o.method = method;
    o.sample_dt = 0.0;
    Vec18 x0 = cycle.state(0.0);
    x0(kTheta) += 0.001;  // the paper's start
    const SimulationResult r = simulate(model, law, x0, 0.0, 5.0, o);
    INFO(r.message);
    REQUIRE(r.status == Status::kFall);
    CHECK(r.t_final > 2.4);  // falls in its fourth cycle of 0.8 s (at 2.80 s; cycle 2 of 1.135 s)
    CHECK(r.t_final < 3.2);
    CHECK(r.fall_cycle == static_cast<int>(std::floor(r.t_final / 0.8)));
    CHECK(r.fall_cycle == 3);
    for (const Event& e : r.events) CHECK(e.cycle == static_cast<int>(std::floor(e.t / 0.8 + 1e-12)));
    // An explicit period still wins.
    o.cycle_period = 0.5;
    const SimulationResult r2 = simulate(model, law, x0, 0.0, 5.0, o);
    CHECK(r2.fall_cycle == static_cast<int>(std::floor(r2.t_final / 0.5)));
  }
}

TEST_CASE("eq. (2.8) holds through the period seam, and more knots do not make it worse", "[rules][reference]") {
  const test::DesignedGait& g = test::designed_gait();
  const double W = g.model.body_weight(), T = g.cycle.period;
  for (int samples : {4096, 8192}) {
    const ReferenceCycle c = samples == 4096 ? g.cycle : reference_cycle(g.model, g.ref, g.orbit, samples);
    double worst = 0.0, worst_t = 0.0;
    // Dense through the seam (the last and first 0.2 % of the cycle), then the whole cycle.
    auto scan = [&](double a, double b, int n) {
      for (int i = 0; i <= n; ++i) {
        const double t = a + (b - a) * i / n;
        const double u = feedforward(g.model, c, t).head<3>().cwiseAbs().maxCoeff();
        if (u > worst) {
          worst = u;
          worst_t = t;
        }
      }
    };
    scan(0.998 * T, 1.002 * T, 40000);
    scan(0.0, T, 20000);
    INFO(samples << " knot intervals: max |U_ff HAT| " << worst / W << " BW at phase " << worst_t / T);
    CHECK(worst < 1e-6 * W);
    // Continuity of x_r across the seam (a jump of the orbit's residual size at most).
    CHECK((c.state(T - 1e-12) - c.state(T)).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("state(t, phi0) is the constraint model's orbit at t + phi0 T, through the seam", "[rules][reference]") {
  const test::KneeBend& kb = test::knee_bend();
  const double T = kb.cycle.period;
  const ConstraintModelLaw law(kb.model, kb.ref);
  SimulationOptions o;
  o.method = Method::kCVODE;
  o.rtol = 1e-12;
  o.atol = 1e-13;
  o.sample_dt = 0.0;
  for (double phi0 : {0.25, 0.9}) {
    const double t = 0.2 * T;  // 0.9 + 0.2: past the seam
    o.t_eval = {t + phi0 * T};
    const SimulationResult r = simulate(kb.model, law, kb.orbit.x0, 0.0, 2 * T, o);
    REQUIRE(r.x.size() == 1);
    const Vec18 want = r.x[0], got = kb.cycle.state(t, phi0);
    INFO("phi0 " << phi0);
    CHECK((want - got).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("the variational monodromy stops at a switched law's switching times", "[rules][floquet]") {
  const test::KneeBend& kb = test::knee_bend();
  const double T = kb.cycle.period;
  const TrackingLaw base(kb.model, kb.cycle, {1500, 1500, 1500}, {10, 10, 10});
  const test::WindowedGains law{base, gain_diagonal({3000, 3000, 3000}), gain_diagonal({60, 60, 60}), 0.3, 0.004};
  REQUIRE(law.switching_times(0.0, T).size() == 2);
  MonodromyOptions vo;
  const MonodromyResult a = monodromy_variational(kb.model, law, kb.cycle.state(0.0), 0.0, T, vo);
  MonodromyOptions fo;  // looser than the variational route's: 36 runs, and 1e-4 is what is checked
  fo.rtol = 1e-10;
  fo.atol = 1e-12;
  fo.fd_step = 1e-4;
  const MonodromyResult b = monodromy_finite_difference(kb.model, law, kb.cycle.state(0.0), 0.0, T, fo);
  REQUIRE(a.success);
  REQUIRE(b.success);
  CHECK(a.n_segments == 3);
  const double rel = (a.monodromy - b.monodromy).cwiseAbs().maxCoeff() / b.monodromy.cwiseAbs().maxCoeff();
  INFO("relative max-norm difference " << rel);
  CHECK(rel <= 1e-4);
  // The window matters: without it the monodromy is another one.
  const MonodromyResult plain = monodromy_variational(kb.model, base, kb.cycle.state(0.0), 0.0, T, vo);
  CHECK((plain.monodromy - b.monodromy).cwiseAbs().maxCoeff() > 1e-3 * b.monodromy.cwiseAbs().maxCoeff());
}
