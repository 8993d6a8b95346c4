#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <cstdio>
#include <fstream>

using namespace flexgait;

namespace {

FourierSeries random_series(std::mt19937& rng, int order, double period) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FourierSeries f;
  f.period = period;
  f.a0 = u(rng);
  for (int k = 0; k < order; ++k) {
    f.a.push_back(u(rng) / (k + 1));
    f.b.push_back(u(rng) / (k + 1));
  }
  return f;
}

}  // namespace

TEST_CASE("Fourier series: exact derivatives, shifts", "[gait][fourier]") {
  std::mt19937 rng(31);
  const FourierSeries f = random_series(rng, 8, 1.135);
  for (double t : {0.0, 0.1, 0.77, 3.4, -2.0}) {
    double y, dy, ddy, yp, dyp, ddyp, ym, dym, ddym;
    const double h = 1e-5;
    f.evaluate(t, y, dy, ddy);
    f.evaluate(t + h, yp, dyp, ddyp);
    f.evaluate(t - h, ym, dym, ddym);
    CHECK(dy == Approx((yp - ym) / (2 * h)).margin(1e-7));
    CHECK(ddy == Approx((dyp - dym) / (2 * h)).margin(1e-5));
    CHECK(f(t + 1.135) == Approx(y).margin(1e-12));  // periodic
    CHECK(f.shifted(0.3)(t) == Approx(f(t - 0.3)).margin(1e-12));
  }
}

TEST_CASE("the least-squares fitter recovers known coefficients", "[gait][fourier]") {
  std::mt19937 rng(32);
  const FourierSeries f = random_series(rng, 6, 2.0);
  std::vector<double> t, y;
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (int i = 0; i < 40; ++i) {  // irregular samples
    t.push_back(u(rng));
    y.push_back(f(t.back()));
  }
  const FourierSeries g = fit_fourier(t, y, 2.0, 6);
  CHECK(g.a0 == Approx(f.a0).margin(1e-12));
  for (int k = 0; k < 6; ++k) {
    CHECK(g.a[k] == Approx(f.a[k]).margin(1e-11));
    CHECK(g.b[k] == Approx(f.b[k]).margin(1e-11));
  }
  CHECK_THROWS_WITH(fit_fourier(std::vector<double>(5, 0.1), std::vector<double>(5, 0.0), 2.0, 6), Catch::Contains("needs at least 13 samples"));
  CHECK_THROWS_WITH(fit_fourier(std::vector<double>(20, 0.1), std::vector<double>(20, 0.0), 2.0, 6), Catch::Contains("do not determine"));
}

TEST_CASE("gait files round-trip, and malformed ones get clear errors", "[gait][files]") {
  const Model m;
  const JointReference r = knee_bend_reference(m);
  const std::string path = "flexgait_test_gait.json";
  save_gait(path, r);
  const JointReference s = load_gait(path);
  std::remove(path.c_str());
  CHECK(s.period == r.period);
  for (int j = 0; j < 6; ++j) {
    CHECK(s.joint[j].a0 == r.joint[j].a0);
    CHECK(s.joint[j].a == r.joint[j].a);
    CHECK(s.joint[j].b == r.joint[j].b);
  }
  // Right limb omitted: the left one shifted by T/2, in degrees.
  const JointReference h = gait_from_json(R"({"period": 1.0, "angle_unit": "deg", "joints": {
      "ankle_left": {"a0": 1, "a": [10], "b": [0]}, "knee_left": {"a0": 20, "a": [0], "b": [5]},
      "hip_left": {"a0": 0, "a": [15], "b": [0]}}})");
  CHECK(h.joint[3](0.5) == Approx(h.joint[0](0.0)));
  CHECK(h.joint[1](0.25) == Approx((20 + 5) * M_PI / 180));
  const char* three = R"("ankle_left": {"a0": 0, "a": [1], "b": [0]}, "knee_left": {"a0": 0, "a": [1], "b": [0]}, "hip_left": {"a0": 0, "a": [1], "b": [0]})";
  auto doc = [&](const std::string& period, const std::string& joints) { return "{\"period\": " + period + ", \"joints\": {" + joints + "}}"; };
  CHECK_THROWS_WITH(gait_from_json(doc("-1.0", three)), Catch::Contains("'period' must be > 0"));
  CHECK_THROWS_WITH(gait_from_json(doc("\"long\"", three)), Catch::Contains("'period' must be a number"));
  CHECK_THROWS_WITH(gait_from_json(doc("1.0", R"("ankle_left": {"a0": 0, "a": [1], "b": [0]}, "knee_left": {"a0": 0, "a": [1], "b": [0]})")),
                    Catch::Contains("missing joint 'hip_left'"));
  CHECK_THROWS_WITH(gait_from_json(doc("1.0", std::string(three) + R"(, "knee_right": {"a0": 0, "a": [1], "b": [0]})")),
                    Catch::Contains("all three right-limb joints or none"));
  CHECK_THROWS_WITH(gait_from_json(doc("1.0", R"("ankle_left": {"a0": "nan", "a": [1], "b": [0]}, "knee_left": {"a0": 0, "a": [1], "b": [0]}, "hip_left": {"a0": 0, "a": [1], "b": [0]})")),
                    Catch::Contains("joint 'ankle_left' a0 must be a number"));
  CHECK_THROWS_WITH(gait_from_json(doc("1.0", std::string(three) + R"(, "elbow": {"a0": 0, "a": [], "b": []})")), Catch::Contains("unknown joint 'elbow'"));
  CHECK_THROWS_WITH(gait_from_json(R"({"period": 1.0, "joints": {}, "speed": 2})"), Catch::Contains("unknown key 'speed'"));
  CHECK_THROWS_WITH(gait_from_json(doc("1.0", R"("ankle_left": {"a0": 0, "a": [1, 2], "b": [0]}, "knee_left": {"a0": 0, "a": [1], "b": [0]}, "hip_left": {"a0": 0, "a": [1], "b": [0]})")),
                    Catch::Contains("same length"));
  CHECK_THROWS_WITH(load_gait("no/such/gait.json"), Catch::Contains("cannot open gait file"));
  // The format version: the one this flexgait writes, else refused (a newer writer's rules are not ours).
  const auto versioned = [&](const std::string& v) {
    return "{\"flexgait_gait\": " + v + ", \"period\": 1.0, \"joints\": {" + three + "}}";
  };
  CHECK(gait_from_json(versioned(std::to_string(kGaitFormatVersion))).period == 1.0);
  CHECK_THROWS_WITH(gait_from_json(versioned("99")), Catch::Contains("format version 99") && Catch::Contains("reads version 1"));
  // hat_start: optional, six numbers, kept through a round trip (in SI whatever angle_unit says).
  CHECK(h.hat_start.empty());
  const auto with_hat = [&](const std::string& hat) {
    return "{\"period\": 1.0, \"angle_unit\": \"deg\", \"hat_start\": " + hat + ", \"joints\": {" + three + "}}";
  };
  JointReference w = gait_from_json(with_hat("[0.01, 0, 1.1, 0, 1.2, 0.03]"));
  REQUIRE(w.hat_start.size() == 6);
  CHECK(w.hat_start[0] == 0.01);
  CHECK(w.hat_start[4] == 1.2);
  CHECK(gait_from_json(gait_to_json(w)).hat_start == w.hat_start);
  CHECK_THROWS_WITH(gait_from_json(with_hat("[0, 1]")), Catch::Contains("'hat_start' must be 6 numbers"));
  CHECK_THROWS_WITH(gait_from_json(with_hat("[0, 0, \"high\", 0, 1, 0]")), Catch::Contains("'hat_start'[2] must be a number"));
  w.hat_start[1] = std::nan("");
  CHECK_THROWS_WITH(gait_to_json(w), Catch::Contains("hat_start is not finite"));
}

TEST_CASE("the constraint model: joints follow the reference, the HAT is unactuated", "[gait][constraint]") {
  const test::KneeBend& kb = test::knee_bend();
  const ConstraintModelLaw law(kb.model, kb.ref);
  for (double t : {0.0, 0.3, 0.8}) {
    Vec18 x = kb.cycle.state(t);
    const Vec9 U = law.torque<double>(x, t);
    CHECK(U.head<3>().cwiseAbs().maxCoeff() < 1e-9 * kb.model.body_weight());
    const Vec18 f = rhs<double>(kb.model, law, x, t);
    Vec9 q, qd, qdd;
    kb.ref.evaluate(t, q, qd, qdd);
    CHECK((f.tail<6>() - qdd.tail<6>()).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("periodic orbit of the constraint model by Newton shooting", "[gait][orbit]") {
  const test::KneeBend& kb = test::knee_bend();
  INFO(kb.orbit.message);
  REQUIRE(kb.orbit.converged);
  CHECK(kb.orbit.residual <= 1e-10);
  // The period map returns the state (x advances by the stride).
  const SimulationResult r = constraint_model_period(kb.model, kb.ref, kb.orbit.x0, OrbitOptions{});
  Vec18 d = r.x_final - kb.orbit.x0;
  d(kX) -= kb.orbit.stride;
  CHECK(d.cwiseAbs().maxCoeff() < 1e-9);
  // Multipliers: one at 1 (x translation), the rest inside the unit circle (a stable cycle).
  int unit = 0;
  for (int i = 0; i < 6; ++i) {
    const double a = std::abs(kb.orbit.multipliers(i));
    if (std::abs(kb.orbit.multipliers(i) - 1.0) < 1e-6) ++unit;
    else CHECK(a < 0.95);
  }
  CHECK(unit == 1);
}

TEST_CASE("x_r: eq. (2.8) holds and the full model stays on it for any gains", "[gait][reference]") {
  const test::KneeBend& kb = test::knee_bend();
  const double W = kb.model.body_weight();
  double max_hat = 0.0, max_res = 0.0, max_xd = 0.0;
  const TrackingLaw law(kb.model, kb.cycle, {1500, 1500, 1500}, {10, 10, 10});
  for (int i = 0; i < 500; ++i) {
    const double t = kb.cycle.period * i / 500;
    max_hat = std::max(max_hat, feedforward(kb.model, kb.cycle, t).head<3>().cwiseAbs().maxCoeff());
    Vec9 q, qd, qdd;
    kb.cycle.evaluate(t, q, qd, qdd);
    Vec18 xd;
    xd << qd, qdd;
    max_res = std::max(max_res, (rhs<double>(kb.model, law, kb.cycle.state(t), t) - xd).norm());
    max_xd = std::max(max_xd, xd.norm());
  }
  CHECK(max_hat < 1e-6 * W);
  // The HAT is unactuated: what is left of U_ff there (the table's round-off) shows in f.
  INFO("max |f(x_r) - x_r'| / max |x_r'| = " << max_res / max_xd);
  CHECK(max_res < 1e-4 * max_xd);
  CHECK(kb.cycle.fit_residual[0] < 1e-9);
  CHECK(kb.cycle.fit_residual[2] < 1e-9);
  // Started on x_r, the full model stays there (10 cycles, CVODE at tight tolerance).
  SimulationOptions o;
  o.method = Method::kCVODE;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.sample_dt = 0.01;
  for (double P : {1500.0, 700.0}) {
    const TrackingLaw lp(kb.model, kb.cycle, {P, P, P}, {10, 10, 10});
    const SimulationResult r = simulate(kb.model, lp, kb.cycle.state(0.0), 0.0, 10 * kb.cycle.period, o);
    REQUIRE(r.success());
    double dev = 0.0;
    for (std::size_t i = 0; i < r.t.size(); ++i) dev = std::max(dev, (r.x[i] - kb.cycle.state(r.t[i])).cwiseAbs().maxCoeff());
    INFO("P " << P << " max deviation " << dev);
    CHECK(dev < 1e-6);
  }
}
