// The walking loop's fast path against the direct evaluation: TrackingLaw reading the cycle's
// FeedforwardTable (the default) against the direct evaluation (use_direct(): Fourier series, HAT
// tables, inverse dynamics at every call), eq. (2.8) through the period seam, and the
// block-structured gain-affine monodromy against the dense one.
#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <flexgait/floquet/block_trapezoid.hpp>

#include <Eigen/LU>

#include <cstdio>
#include <random>

using namespace flexgait;

namespace {

// max over components i of max_t |a_i - b_i| / max_t |b_i| (components that stay at 0 in b
// are compared absolutely).
double trajectory_difference(const SimulationResult& a, const SimulationResult& b) {
  REQUIRE(a.x.size() == b.x.size());
  Vec18 diff = Vec18::Zero(), size = Vec18::Zero();
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    REQUIRE(a.t[k] == b.t[k]);
    diff = diff.cwiseMax((a.x[k] - b.x[k]).cwiseAbs());
    size = size.cwiseMax(b.x[k].cwiseAbs());
  }
  double rel = 0.0;
  for (int i = 0; i < kNx; ++i) rel = std::max(rel, diff(i) / (size(i) > 0 ? size(i) : 1.0));
  return rel;
}

TrackingLaw table_law(const TrackingLaw& law) {
  TrackingLaw d = law;
  REQUIRE(d.use_table());
  return d;
}

}  // namespace

TEST_CASE("the feed-forward table agrees with the direct evaluation to round-off, through the seam", "[speed][reference]") {
  const test::DesignedGait& g = test::designed_gait();
  REQUIRE(g.cycle.feedforward_table);
  const FeedforwardTable& tab = *g.cycle.feedforward_table;
  CHECK(tab.built_for(g.model));
  INFO("build-time check: q " << tab.max_error[0] << " rad, qd " << tab.max_error[1] << " rad/s, U_ff "
                              << tab.max_error[2] << " N m, relative " << tab.max_relative_error);
  // The table's accuracy (docs/model.md): joints to round-off, U_ff to 1e-10 of its size.
  CHECK(tab.max_error[0] < 1e-13);
  CHECK(tab.max_error[1] < 1e-12);
  CHECK(tab.max_relative_error < 1e-10);
  const double T = g.cycle.period, W = g.model.body_weight();
  TrackingLaw direct(g.model, g.cycle, {1500, 1500, 1500}, {10, 10, 10});
  CHECK(direct.tabulated());  // the default, when the cycle has a table
  direct.use_direct();
  CHECK_FALSE(direct.tabulated());
  const TrackingLaw fast = table_law(direct);
  double worst_u = 0.0, worst_hat = 0.0;
  auto scan = [&](double a, double b, int n) {
    for (int i = 0; i <= n; ++i) {
      const double t = a + (b - a) * i / n;
      // On x_r the PD part vanishes: the law's torque is U_ff's joint rows, HAT rows zero.
      const Vec18 xr = g.cycle.state(t);
      const Vec9 uf = fast.torque<double>(xr, t), ud = direct.torque<double>(xr, t);
      CHECK(uf.head<3>().isZero(0.0));
      worst_u = std::max(worst_u, (uf - ud).cwiseAbs().maxCoeff());
      // eq. (2.8) on the same grid: the HAT rows of U_ff are an unactuated body's.
      worst_hat = std::max(worst_hat, feedforward(g.model, g.cycle, t).head<3>().cwiseAbs().maxCoeff());
    }
  };
  scan(0.998 * T, 1.002 * T, 20000);  // through the seam
  scan(0.0, T, 20000);
  scan(9.998 * T, 10.002 * T, 2000);  // and ten cycles on
  INFO("max |U_table - U_direct| " << worst_u << " N m; eq. (2.8) " << worst_hat / W << " BW");
  CHECK(worst_u < 2e-11 * W);
  CHECK(worst_hat < 1e-6 * W);
  // A cycle without a table, or a law for another model, evaluates directly.
  Parameters p;
  p.mass_hat += 1.0;
  const Model other(p);
  CHECK_FALSE(TrackingLaw(other, g.cycle, {}, {}).tabulated());
  CHECK_FALSE(TrackingLaw(other, g.cycle, {}, {}).use_table());
  ReferenceCycle bare = g.cycle;
  bare.feedforward_table.reset();
  CHECK_FALSE(TrackingLaw(g.model, bare, {}, {}).tabulated());
  CHECK_FALSE(TrackingLaw(g.model, bare, {}, {}).use_table());
}

TEST_CASE("10 walking cycles under the table give the direct evaluation's trajectory", "[speed][integrators]") {
  const test::DesignedGait& g = test::designed_gait();
  const double T = g.cycle.period;
  TrackingLaw direct(g.model, g.cycle, {1500, 1500, 1500}, {10, 10, 10});
  direct.use_direct();
  const TrackingLaw fast = table_law(direct);
  Vec18 x0 = g.cycle.state(0.0);
  x0(kTheta) += 0.001;  // the paper's start
  SECTION("forward Euler, dt = 1e-5 s") {
    SimulationOptions o;
    o.method = Method::kEuler;
    o.sample_dt = 1e-3;
    const SimulationResult a = simulate(g.model, fast, x0, 0.0, 10 * T, o);
    const SimulationResult b = simulate(g.model, direct, x0, 0.0, 10 * T, o);
    REQUIRE(a.success());
    REQUIRE(b.success());
    CHECK(a.n_steps == b.n_steps);
    CHECK(a.events.size() == b.events.size());
    const double rel = trajectory_difference(a, b);
    // The round-off yardstick: the direct law from a start one ulp away in theta.
    Vec18 x1 = x0;
    x1(kTheta) = std::nextafter(x0(kTheta), 1.0);
    const SimulationResult c = simulate(g.model, direct, x1, 0.0, 10 * T, o);
    const double ulp = trajectory_difference(c, b);
    std::printf("Euler, 10 cycles: table vs direct, max relative difference %.3g (one ulp in theta(0): %.3g)\n", rel, ulp);
    // Measured 6e-12 against 5e-12 for the ulp: the table moves the trajectory as little as the
    // last bit of the start does (docs/model.md), and is the default for that reason.
    CHECK(rel <= 3e-11);
    CHECK(rel <= 10 * ulp);
  }
  SECTION("CVODE") {
    SimulationOptions o;
    o.method = Method::kCVODE;
    o.sample_dt = 1e-3;
    const SimulationResult a = simulate(g.model, fast, x0, 0.0, 10 * T, o);
    const SimulationResult b = simulate(g.model, direct, x0, 0.0, 10 * T, o);
    // CVODE's own error at these tolerances, from the direct law at 100x tighter ones.
    SimulationOptions tight = o;
    tight.rtol *= 1e-2;
    tight.atol *= 1e-2;
    const SimulationResult c = simulate(g.model, direct, x0, 0.0, 10 * T, tight);
    REQUIRE(a.success());
    REQUIRE(b.success());
    REQUIRE(c.success());
    const double rel = trajectory_difference(a, b), own = trajectory_difference(b, c);
    const double fast_own = trajectory_difference(a, c);
    std::printf("CVODE, 10 cycles: table vs direct %.3g; against rtol %g: direct %.3g, table %.3g\n", rel, tight.rtol, own,
                fast_own);
    // Each run is as close to the tight one as the other: the table is inside CVODE's error.
    CHECK(fast_own <= 2 * own);
    CHECK(rel <= 2 * (own + fast_own));
  }
}

namespace {

// The gain-affine monodromy as first written: full 18x18 Jacobians and an 18x18 LU per step,
// one pass per step size.
Mat18 dense_trapezoid(const VariationalGrid& g, const Vec9& P, const Vec9& D, int stride) {
  auto jac = [&](int k) {
    Mat18 A = g.D0[static_cast<std::size_t>(k)];
    A.bottomLeftCorner<9, 9>() -= g.J_inv[static_cast<std::size_t>(k)] * P.asDiagonal();
    A.bottomRightCorner<9, 9>() -= g.J_inv[static_cast<std::size_t>(k)] * D.asDiagonal();
    return A;
  };
  const double h = g.period * stride / g.steps;
  const Mat18 I = Mat18::Identity();
  Mat18 X = I, A0 = jac(0);
  for (int k = stride; k <= g.steps; k += stride) {
    const Mat18 A1 = jac(k);
    const Mat18 rhs = (I + 0.5 * h * A0) * X;
    X = Eigen::PartialPivLU<Mat18>(I - 0.5 * h * A1).solve(rhs);
    A0 = A1;
  }
  return X;
}

}  // namespace

TEST_CASE("the block-structured gain-affine monodromy equals the dense trapezoid + Richardson", "[speed][floquet]") {
  const test::DesignedGait& g = test::designed_gait();
  const VariationalGrid grid = variational_grid(g.model, g.cycle);
  double worst = 0.0, worst_mu = 0.0;
  for (const JointGains& p : {JointGains{1500, 1500, 1500}, JointGains{700, 700, 700}, JointGains{300, 300, 300},
                              JointGains{200, 400, 1200}, JointGains{0, 0, 0}}) {
    const Vec9 P = gain_diagonal(p), D = gain_diagonal({10, 10, 10});
    const Mat18 want = (4.0 * dense_trapezoid(grid, P, D, 1) - dense_trapezoid(grid, P, D, 2)) / 3.0;
    const Mat18 got = monodromy_affine(grid, P, D);
    const double rel = (got - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
    const double mu_want = analyze_monodromy(want).max_multiplier, mu_got = analyze_monodromy(got).max_multiplier;
    INFO("P " << p.ankle << " " << p.knee << " " << p.hip << ": relative max-norm difference " << rel << "; max multiplier "
              << mu_got << " vs " << mu_want);
    // Measured <= 2.4e-12 (P = 300, where the monodromy's entries span 1e-9 to 1e3).
    CHECK(rel <= 5e-12);
    const double dmu = std::abs(mu_got - mu_want) / std::abs(mu_want);
    CHECK(dmu <= 1e-11);
    worst = std::max(worst, rel);
    worst_mu = std::max(worst_mu, dmu);
  }
  std::printf("monodromy_affine: block vs dense, max relative difference %.3g, max multiplier %.3g\n", worst, worst_mu);
}

TEST_CASE("the fast path's 9 x 9 solve and its carried B X are the plain ones to round-off", "[speed][floquet]") {
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Mat9 S;
    for (int i = 0; i < 81; ++i) S.data()[i] = u(g);
    if (trial % 2) S.diagonal().setZero();  // pivoting needed
    Mat9x18 R;
    for (int i = 0; i < 162; ++i) R.data()[i] = u(g);
    Mat9x18 Y = R;
    detail::solve9x18(S, Y);
    const Mat9x18 ref = Eigen::PartialPivLU<Mat9>(S).solve(R);
    CHECK((Y - ref).norm() <= 1e-12 * ref.norm());
    CHECK((S * Y - R).norm() <= 1e-12 * R.norm());
  }
  // 200 continued steps on smooth B(t) against 200 plain ones
  auto B = [](double t) {
    Mat9x18 b;
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 18; ++j) b(i, j) = std::sin(0.3 * i + 0.7 * j + t) * (j < 9 ? 50.0 : 5.0) - (i == j - 9 ? 200.0 : 0.0);
    return b;
  };
  detail::BlockTrapezoid plain, carried;
  const double a = 0.5 * 1e-3;
  for (int k = 0; k < 200; ++k) {
    plain.step(a, B(k * 1e-3), B((k + 1) * 1e-3));
    carried.step_continued(a, B(k * 1e-3), B((k + 1) * 1e-3));
  }
  const Mat18 x = plain.matrix(), y = carried.matrix();
  CHECK((x - y).cwiseAbs().maxCoeff() <= 1e-12 * x.cwiseAbs().maxCoeff());
}
