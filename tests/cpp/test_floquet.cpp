#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <Eigen/LU>

using namespace flexgait;

namespace {

MonodromyResult variational(const test::KneeBend& c, double P, double phi0 = 0.0, double rtol = 1e-10) {
  const TrackingLaw law(c.model, c.cycle, {P, P, P}, {10, 10, 10}, phi0);
  MonodromyOptions o;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  return monodromy_variational(c.model, law, c.cycle.state(0.0, phi0), 0.0, c.cycle.period, o);
}

}  // namespace

TEST_CASE("the two monodromy routes agree", "[floquet]") {
  const test::KneeBend& c = test::knee_bend();
  const TrackingLaw law(c.model, c.cycle, {1500, 1500, 1500}, {10, 10, 10});
  const MonodromyResult a = variational(c, 1500);
  MonodromyOptions fo;
  fo.rtol = 1e-12;
  fo.atol = 1e-14;
  fo.fd_step = 1e-5;
  const MonodromyResult b = monodromy_finite_difference(c.model, law, c.cycle.state(0.0), 0.0, c.cycle.period, fo);
  REQUIRE(a.success);
  REQUIRE(b.success);
  const double rel = (a.monodromy - b.monodromy).cwiseAbs().maxCoeff() / b.monodromy.cwiseAbs().maxCoeff();
  INFO("relative max-norm difference " << rel);
  CHECK(rel <= 1e-5);
  // One period on the cycle returns to it (x advanced by the stride).
  Vec18 d = a.x_end - c.cycle.state(c.cycle.period);
  CHECK(d.cwiseAbs().maxCoeff() < 1e-7);
}

TEST_CASE("the unit multiplier is the x translation", "[floquet]") {
  const test::KneeBend& c = test::knee_bend();
  const FloquetAnalysis f = analyze_monodromy(variational(c, 1500).monodromy);
  REQUIRE(f.unit_index >= 0);
  CHECK(std::abs(f.multipliers(f.unit_index) - 1.0) < 1e-8);
  const ComplexVec18 v = f.vectors.col(f.unit_index);
  CHECK(std::abs(v(kX)) > 1.0 - 1e-8);  // unit norm, all of it along x
  // The real Jordan basis reproduces the monodromy: Phi basis = basis block, column by column.
  const Mat18 Phi = variational(c, 1500).monodromy;
  CHECK((Phi * f.basis - f.basis * f.block).cwiseAbs().maxCoeff() < 1e-8 * Phi.cwiseAbs().maxCoeff());
  // Coefficients of an error state on that basis (eq. 4.5): a known mix of the dominant modes.
  const Vec18 e = 0.3 * f.basis.col(0) - 0.2 * f.basis.col(1) + 0.1 * f.basis.col(2);
  const Vec18 cf = floquet_coefficients(f, e);
  CHECK(cf(0) == Approx(0.3).margin(1e-8));
  CHECK(cf(1) == Approx(-0.2).margin(1e-8));
  CHECK(cf(2) == Approx(0.1).margin(1e-8));
  CHECK(cf.tail<15>().cwiseAbs().maxCoeff() < 1e-7);
  // One period maps the coefficients by the real Jordan block (eq. 4.6-4.7).
  const Vec18 c1 = floquet_coefficients(f, Phi * e);
  CHECK((c1.head<3>() - (f.block * cf).head<3>()).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("Liouville: det X(t) = exp(int tr D) along the cycle", "[floquet]") {
  // Over a whole period det(Phi) underflows (tr D ~ -1e4 /s: the light feet's damping), so the
  // identity is checked over short spans of the cycle, in and out of the knee-bend's motion.
  const test::KneeBend& c = test::knee_bend();
  const TrackingLaw law(c.model, c.cycle, {1500, 1500, 1500}, {10, 10, 10});
  for (double t0 : {0.0, 0.4}) {
    const double tau = 1e-4;
    MonodromyOptions o;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    const MonodromyResult r = monodromy_variational(c.model, law, c.cycle.state(t0), t0, tau, o);
    REQUIRE(r.success);
    // int_0^tau tr D dt by composite Simpson along x_r.
    const int n = 400;
    double integral = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double t = t0 + tau * i / n;
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      integral += w * rhs_jacobian(c.model, law, c.cycle.state(t), t).trace();
    }
    integral *= tau / n / 3.0;
    const double det = r.monodromy.determinant();
    INFO("t0 " << t0 << " det " << det << " exp(int tr D) " << std::exp(integral));
    CHECK(std::abs(det / std::exp(integral) - 1.0) < 1e-8);
  }
}

TEST_CASE("multipliers do not depend on the phase, and stable and unstable gains are told apart", "[floquet]") {
  const test::KneeBend& c = test::knee_bend();
  const FloquetAnalysis f0 = analyze_monodromy(variational(c, 1500, 0.0).monodromy);
  const FloquetAnalysis f1 = analyze_monodromy(variational(c, 1500, 0.37).monodromy);
  for (int i = 0; i < 4; ++i) CHECK(std::abs(f0.multipliers(i) - f1.multipliers(i)) < 1e-6);
  CHECK(f0.stable());
  CHECK(f0.max_multiplier < 0.97);
  // Nearly limp joints cannot hold the knee bends: the paper's kind of instability.
  const FloquetAnalysis weak = analyze_monodromy(variational(c, 50).monodromy);
  INFO("max multiplier at P = 50: " << weak.max_multiplier);
  CHECK(!weak.stable());
  CHECK(weak.n_unstable >= 1);
}

TEST_CASE("impedance split of eq. (3.8)", "[floquet]") {
  const test::KneeBend& c = test::knee_bend();
  const TrackingLaw stiff(c.model, c.cycle, {1500, 1500, 1500}, {10, 10, 10});
  const TrackingLaw soft(c.model, c.cycle, {700, 700, 700}, {10, 10, 10});
  const double t = 0.3;
  const Vec18 x = c.cycle.state(t);
  const Mat9 J = mass_matrix<double>(c.model, Vec9(x.head<9>()));
  Mat9 K1, B1, K2, B2;
  impedance_split(rhs_jacobian(c.model, stiff, x, t), J, K1, B1);
  impedance_split(rhs_jacobian(c.model, soft, x, t), J, K2, B2);
  // K_total = P + (gain-independent terms): the difference is exactly the gain difference.
  Mat9 dP = Mat9::Zero();
  dP.diagonal() = gain_diagonal({800, 800, 800});
  CHECK((K1 - K2 - dP).cwiseAbs().maxCoeff() < 1e-6 * K1.cwiseAbs().maxCoeff());
  CHECK((B1 - B2).cwiseAbs().maxCoeff() < 1e-6 * B1.cwiseAbs().maxCoeff());
}

TEST_CASE("the gain-affine fast path agrees with the variational route", "[floquet][affine]") {
  const test::KneeBend& c = test::knee_bend();
  const VariationalGrid grid = variational_grid(c.model, c.cycle, 0.25, 1000);
  for (double P : {1500.0, 600.0}) {
    const TrackingLaw law(c.model, c.cycle, {P, 0.8 * P, P}, {10, 10, 10}, 0.25);
    const Mat18 ref = monodromy_variational(c.model, law, c.cycle.state(0.0, 0.25), 0.0, c.cycle.period).monodromy;
    const Mat18 fast = monodromy_affine(grid, gain_diagonal({P, 0.8 * P, P}), gain_diagonal({10, 10, 10}));
    INFO("P " << P << " relative difference " << (fast - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
    CHECK((fast - ref).cwiseAbs().maxCoeff() <= 1e-5 * ref.cwiseAbs().maxCoeff());
  }
  const std::vector<double> map = max_multiplier_map(grid, {50.0, 1500.0}, {1500.0}, {1500.0}, 10.0, 2);
  REQUIRE(map.size() == 2);
  CHECK(map[0] > 1.0);
  CHECK(map[1] < 1.0);
  CHECK_THROWS_WITH(variational_grid(c.model, c.cycle, 0.0, 7), Catch::Contains("even"));
}
