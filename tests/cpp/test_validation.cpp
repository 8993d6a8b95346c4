// Every public function refuses non-finite and out-of-range arguments with
// std::invalid_argument naming the argument (run under ASan/UBSan too: no out-of-bounds read on
// the way to the error).
#include <catch2/catch.hpp>

#include <flexgait/flexgait.hpp>

#include "helpers.hpp"

#include <limits>

using namespace flexgait;

namespace {
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const double kBad[] = {kNan, kInf, -kInf};
}  // namespace

TEST_CASE("kinematics and dynamics refuse non-finite q and omega, omega named by rate", "[validation]") {
  const Model m;
  const Vec18 x = standing_state(m);
  const Vec9 q = x.head<9>(), w = Vec9::Zero();
  for (double b : kBad) {
    Vec9 qb = q, wb = w;
    qb(kKneeLeft) = b;
    wb(kTheta) = b;
    CHECK_THROWS_WITH(center_of_mass<double>(m, qb), Catch::Contains("q has a non-finite entry 4 (knee_left)"));
    CHECK_THROWS_AS(body_points<double>(m, qb), std::invalid_argument);
    CHECK_THROWS_AS(mass_matrix<double>(m, qb), std::invalid_argument);
    CHECK_THROWS_AS(gravity<double>(m, qb), std::invalid_argument);
    Eigen::Matrix<double, 4, 2> pos, vel;
    CHECK_THROWS_AS(contact_points<double>(m, qb, w, pos, vel), std::invalid_argument);
    CHECK_THROWS_WITH(contact_points<double>(m, q, wb, pos, vel), Catch::Contains("omega has a non-finite entry 0 (dtheta)"));
    CHECK_THROWS_WITH(coriolis<double>(m, q, wb), Catch::Contains("(dtheta)"));
    CHECK_THROWS_WITH(contact_forces<double>(m, q, wb), Catch::Contains("(dtheta)"));
    CHECK_THROWS_WITH(ground_reaction<double>(m, q, wb), Catch::Contains("(dtheta)"));
    CHECK_THROWS_WITH(forward_dynamics<double>(m, q, wb, Vec9::Zero()), Catch::Contains("(dtheta)"));
    CHECK_THROWS_WITH(inverse_dynamics<double>(m, q, wb, Vec9::Zero()), Catch::Contains("(dtheta)"));
    CHECK_THROWS_AS(standing_state(m, qb), std::invalid_argument);
    CHECK_THROWS_AS(standing_height(m, qb), std::invalid_argument);
  }
}

TEST_CASE("standing_state is an equilibrium held by standing_control", "[validation][standing]") {
  const Model m;
  const Vec18 x = standing_state(m);
  const PDControl law = standing_control(m, x, {1500, 1500, 1500}, {10, 10, 10});
  const Vec18 f = rhs<double>(m, law, x, 0.0);
  CHECK(f.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(std::abs(x(kTheta)) < 0.05);
  CHECK(law.u_ff.head<3>().isZero());
  SimulationOptions o;
  o.method = Method::kCVODE;
  const SimulationResult r = simulate(m, law, x, 0.0, 2.0, o);
  REQUIRE(r.success());
  CHECK((r.x_final - x).cwiseAbs().maxCoeff() < 1e-9);
  Vec18 moving = x;
  moving(kNq + kX) = 0.1;
  CHECK_THROWS_AS(standing_control(m, moving, {1500, 1500, 1500}, {10, 10, 10}), std::invalid_argument);
  CHECK_THROWS_WITH(standing_control(m, x, {-1, 1500, 1500}, {10, 10, 10}), Catch::Contains("P[3] (ankle_left)"));
}

TEST_CASE("gait signals refuse non-finite times", "[validation]") {
  const auto& kb = test::knee_bend();
  for (double b : kBad) {
    double v, d1, d2;
    CHECK_THROWS_WITH(kb.cycle.theta.evaluate(b, v, d1, d2), Catch::Contains("t must be finite"));
    CHECK_THROWS_WITH(kb.ref.joint[0].evaluate(b, v, d1, d2), Catch::Contains("t must be finite"));
    CHECK_THROWS_AS(kb.ref.joint[0].shifted(b), std::invalid_argument);
    Vec9 q, qd, qdd;
    CHECK_THROWS_AS(kb.ref.evaluate(b, q, qd, qdd), std::invalid_argument);
    CHECK_THROWS_AS(kb.cycle.evaluate(b, q, qd, qdd), std::invalid_argument);
    CHECK_THROWS_WITH(kb.cycle.state(b), Catch::Contains("t must be finite"));
    CHECK_THROWS_WITH(kb.cycle.state(0.0, b), Catch::Contains("phi0 must be finite"));
    CHECK_THROWS_AS(feedforward(kb.model, kb.cycle, b), std::invalid_argument);
  }
  PeriodicTable empty;
  double v, d1, d2;
  CHECK_THROWS_AS(empty.evaluate(0.0, v, d1, d2), std::invalid_argument);
  CHECK_NOTHROW(kb.cycle.validate());
  ReferenceCycle broken = kb.cycle;
  broken.y.dy.pop_back();
  CHECK_THROWS_WITH(broken.validate(), Catch::Contains("table y"));
  CHECK_THROWS_WITH(detail::require_table_samples(15), Catch::Contains("samples must be >= 16"));
  CHECK_THROWS_WITH(reference_cycle(kb.model, kb.ref, kb.orbit, 4), Catch::Contains("samples"));
}

TEST_CASE("TrackingLaw validates phi0 and gains in its constructor", "[validation]") {
  const auto& kb = test::knee_bend();
  const Model& m = kb.model;
  for (double b : kBad) {
    CHECK_THROWS_WITH(TrackingLaw(m, kb.cycle, {1500, 1500, 1500}, {10, 10, 10}, b), Catch::Contains("phi0 must be finite"));
    CHECK_THROWS_WITH(TrackingLaw(m, kb.cycle, {1500, b, 1500}, {10, 10, 10}), Catch::Contains("P[4] (knee_left)"));
    CHECK_THROWS_WITH(TrackingLaw(m, kb.cycle, {1500, 1500, 1500}, {10, 10, b}), Catch::Contains("D[5] (hip_left)"));
  }
  CHECK_THROWS_WITH(TrackingLaw(m, kb.cycle, {-1, 1500, 1500}, {10, 10, 10}), Catch::Contains("must be finite and >= 0"));
  Vec9 P = gain_diagonal({1500, 1500, 1500});
  P(kY) = 1.0;
  CHECK_THROWS_WITH(TrackingLaw::from_diagonals(m, kb.cycle, P, Vec9::Zero()), Catch::Contains("P[2] (y) must be 0"));
  CHECK_NOTHROW(TrackingLaw(m, kb.cycle, {}, {}));
  CHECK_THROWS_AS(PDControl(Vec9::Constant(kNan), {1500, 1500, 1500}, {10, 10, 10}), std::invalid_argument);
  CHECK_THROWS_WITH(PDControl(Vec9::Zero(), {1500, 1500, 1500}, {10, -10, 10}), Catch::Contains("D[4]"));
}

TEST_CASE("rhs, rhs_jacobian, simulate and monodromy refuse bad times and a law of another model", "[validation]") {
  const auto& kb = test::knee_bend();
  const TrackingLaw law(kb.model, kb.cycle, {1500, 1500, 1500}, {10, 10, 10});
  const Vec18 x0 = kb.cycle.state(0.0);
  for (double b : kBad) {
    CHECK_THROWS_WITH(rhs<double>(kb.model, law, x0, b), Catch::Contains("t must be finite"));
    CHECK_THROWS_WITH(rhs_jacobian(kb.model, law, x0, b), Catch::Contains("t must be finite"));
    CHECK_THROWS_WITH(monodromy_variational(kb.model, law, x0, b, 1.0), Catch::Contains("t0 must be finite"));
    CHECK_THROWS_WITH(monodromy_finite_difference(kb.model, law, x0, b, 1.0), Catch::Contains("t0 must be finite"));
    CHECK_THROWS_WITH(monodromy_variational(kb.model, law, x0, 0.0, b), Catch::Contains("period"));
  }
  Parameters p;
  p.mass_hat = 45.0;
  const Model other(p);
  const Model same;  // another object, equal parameters: accepted
  CHECK_THROWS_WITH(rhs<double>(other, law, x0, 0.0), Catch::Contains("another model"));
  CHECK_THROWS_WITH(simulate(other, law, x0, 0.0, 0.01), Catch::Contains("another model"));
  CHECK_THROWS_WITH(monodromy_variational(other, law, x0, 0.0, 0.01), Catch::Contains("another model"));
  CHECK_NOTHROW(rhs<double>(same, law, x0, 0.0));
  const ConstraintModelLaw cml(kb.model, kb.ref);
  CHECK_THROWS_WITH(rhs<double>(other, cml, x0, 0.0), Catch::Contains("another model"));
  ConstraintModelLaw bad_gain = cml;
  bad_gain.kd = -1;
  CHECK_THROWS_WITH(bad_gain.validate(), Catch::Contains("kd"));
}

TEST_CASE("MonodromyOptions and OrbitOptions: one validate() for every route", "[validation]") {
  const auto& kb = test::knee_bend();
  const TrackingLaw law(kb.model, kb.cycle, {1500, 1500, 1500}, {10, 10, 10});
  const Vec18 x0 = kb.cycle.state(0.0);
  for (double b : {0.0, -1.0, kNan, kInf}) {
    MonodromyOptions o;
    o.fd_step = b;
    CHECK_THROWS_WITH(monodromy_finite_difference(kb.model, law, x0, 0.0, 0.01, o), Catch::Contains("fd_step"));
    o = {};
    o.rtol = b;
    CHECK_THROWS_WITH(monodromy_variational(kb.model, law, x0, 0.0, 0.01, o), Catch::Contains("rtol"));
    CHECK_THROWS_WITH(monodromy_finite_difference(kb.model, law, x0, 0.0, 0.01, o), Catch::Contains("rtol"));
    o = {};
    o.atol = b;
    CHECK_THROWS_WITH(o.validate(), Catch::Contains("atol"));
    OrbitOptions oo;
    oo.fd_step = b;
    CHECK_THROWS_WITH(constraint_orbit(kb.model, kb.ref, default_hat_guess(kb.model, kb.ref), oo), Catch::Contains("fd_step"));
  }
  MonodromyOptions o;
  o.max_steps = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("max_steps"));
  FallCriteria f;
  f.max_tilt = kNan;
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("max_tilt"));
  SimulationOptions so;
  so.method = Method::kCVODE;
  so.rtol = 0.0;
  CHECK_THROWS_WITH(simulate(kb.model, law, x0, 0.0, 0.01, so), Catch::Contains("rtol must be finite and > 0"));
}

TEST_CASE("the gain-affine path validates gains, grids and D, and a worker's exception reaches the caller", "[validation]") {
  const auto& kb = test::knee_bend();
  for (double b : kBad)
    CHECK_THROWS_WITH(variational_grid(kb.model, kb.cycle, b, 20), Catch::Contains("phi0"));
  CHECK_THROWS_WITH(variational_grid(kb.model, kb.cycle, 0.0, 3), Catch::Contains("steps must be even"));
  const VariationalGrid g = variational_grid(kb.model, kb.cycle, 0.0, 20);
  CHECK_THROWS_WITH(monodromy_affine(g, gain_diagonal({1500, 1500, 1500}), gain_diagonal({-10, 10, 10})),
                    Catch::Contains("D[3] (ankle_left) must be finite and >= 0"));
  CHECK_THROWS_WITH(monodromy_affine(VariationalGrid{}, Vec9::Zero(), Vec9::Zero()), Catch::Contains("grid"));
  for (double b : {kNan, kInf, -10.0})
    CHECK_THROWS_WITH(max_multiplier_map(g, {1500}, {1500}, {1500}, b, 2), Catch::Contains("D must be finite"));
  CHECK_THROWS_WITH(max_multiplier_map(g, {}, {1500}, {1500}, 10.0), Catch::Contains("Pa must not be empty"));
  CHECK_THROWS_WITH(max_multiplier_map(g, {1500}, {1500, kNan}, {1500}, 10.0), Catch::Contains("Pk[1]"));
  CHECK_THROWS_WITH(max_multiplier_map(g, {1500}, {1500}, {1500}, 10.0, -1), Catch::Contains("threads"));
  // A grid whose Jacobians are not finite makes analyze_monodromy throw inside the workers.
  VariationalGrid poisoned = g;
  for (auto& D0 : poisoned.D0) D0(9, 0) = kNan;  // a gain-dependent row: the top rows are [0, I] by construction
  const std::vector<double> axis = {0, 500, 1000, 1500};
  CHECK_THROWS_WITH(max_multiplier_map(poisoned, axis, axis, axis, 10.0, 4), Catch::Contains("monodromy has a non-finite entry"));
  CHECK_THROWS_WITH(max_multiplier_map(poisoned, axis, axis, axis, 10.0, 0), Catch::Contains("monodromy"));
}

TEST_CASE("Floquet coefficients and the impedance split refuse non-finite input", "[validation]") {
  const FloquetAnalysis a = analyze_monodromy(Mat18::Identity() * 0.5);
  Vec18 e = Vec18::Zero();
  e(kNq) = kNan;
  CHECK_THROWS_WITH(floquet_coefficients(a, e), Catch::Contains("x_err has a non-finite entry 9 (dtheta)"));
  Mat18 D = Mat18::Zero();
  D(3, 3) = kInf;
  Mat9 K, B;
  CHECK_THROWS_WITH(impedance_split(D, Mat9::Identity(), K, B), Catch::Contains("jacobian"));
  CHECK_THROWS_WITH(impedance_split(Mat18::Zero(), Mat9::Constant(kNan), K, B), Catch::Contains("mass_matrix"));
}

TEST_CASE("parameter and gait files: duplicate keys, overflow, wrong types, binary content", "[validation][files]") {
  CHECK_THROWS_WITH(parameters_from_json(R"({"mass_hat": 41, "mass_hat": 42})", "p.json"),
                    Catch::Contains("p.json") && Catch::Contains("duplicate key 'mass_hat'"));
  CHECK_THROWS_WITH(parameters_from_json(R"({"mass_hat": 1e400})", "p.json"),
                    Catch::Contains("p.json: 'mass_hat': the number 1e400 is beyond the range of a double"));
  CHECK_THROWS_WITH(parameters_from_values({{"mass_hat", kNan}}, "p.toml"), Catch::Contains("p.toml: parameter 'mass_hat'"));
  CHECK_THROWS_WITH(parameters_from_values({{"mass_hat", 1.0}, {"mass_hat", 2.0}}, "p.toml"), Catch::Contains("twice"));
  const std::string binary("\x7f\xff\xfe{\x80", 5);
  try {
    parameters_from_json(binary, "bin.json");
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    for (const char* c = e.what(); *c; ++c) CHECK((*c >= 0x20 && *c < 0x7f));
  }
  const auto& kb = test::knee_bend();
  std::string text = gait_to_json(kb.ref);
  std::string named = text;
  named.replace(named.find("\"name\": \""), 9, "\"name\": 5, \"notes\": \"");
  CHECK_THROWS_WITH(gait_from_json(named, "g.json"), Catch::Contains("'name' must be a string"));
  std::string dup = text;
  dup.replace(dup.find("\"period\""), 8, "\"period\": 2, \"period\"");
  CHECK_THROWS_WITH(gait_from_json(dup, "g.json"), Catch::Contains("duplicate key 'period'"));
  std::string big = text;
  big.replace(big.find("\"a0\": "), 6, "\"a0\": 1e999, \"z\": ");
  CHECK_THROWS_WITH(gait_from_json(big, "g.json"), Catch::Contains("'joints.ankle_left.a0': the number 1e999"));
  CHECK_THROWS_AS(load_gait("/nonexistent/g.json"), FileError);
  CHECK_THROWS_AS(save_gait("/nonexistent/dir/g.json", kb.ref), FileError);
}
