// The fast path along a sampled motion (flexgait.optimize's stability term).
#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <algorithm>
#include <limits>

using namespace flexgait;

namespace {

// x_r of the default gait sampled at `steps` + 1 times, with qdd from the full model under U_ff
// (x_r solves it, eq. 2.8).
MotionSamples xr_samples(const test::DesignedGait& c, int steps) {
  TrackingLaw zero_gains(c.model, c.cycle, {}, {});
  MotionSamples s(steps + 1, 27);
  for (int k = 0; k <= steps; ++k) {
    const double t = c.cycle.period * k / steps;
    const Vec18 x = c.cycle.state(t);
    const Vec18 f = rhs<double>(c.model, zero_gains, x, t);
    s.row(k) << x.transpose(), f.tail<9>().transpose();
  }
  return s;
}

}  // namespace

TEST_CASE("the fast path along samples of x_r is the cycle's own", "[floquet][sampled]") {
  const test::DesignedGait& c = test::designed_gait();
  const int steps = 400;
  const MotionSamples s = xr_samples(c, steps);
  const VariationalGrid from_cycle = variational_grid(c.model, c.cycle, 0.0, steps);
  const VariationalGrid from_samples = variational_grid_from_samples(c.model, c.cycle.period, s);
  REQUIRE(from_samples.steps == steps);
  for (double P : {1500.0, 700.0}) {
    const Vec9 Pd = gain_diagonal({P, P, P}), Dd = gain_diagonal({kPaperD, kPaperD, kPaperD});
    const Mat18 a = monodromy_affine(from_cycle, Pd, Dd), b = monodromy_affine(from_samples, Pd, Dd);
    INFO("P " << P << ": relative difference " << (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff());
    CHECK((a - b).cwiseAbs().maxCoeff() <= 1e-8 * a.cwiseAbs().maxCoeff());
    // the deflated moduli are analyze_monodromy's non-unit moduli
    const FloquetAnalysis fa = analyze_monodromy(a);
    std::vector<double> expected;
    for (int i = 0; i < 18; ++i)
      if (i != fa.unit_index) expected.push_back(std::abs(fa.multipliers(i)));
    std::sort(expected.begin(), expected.end(), std::greater<double>());
    const Moduli17 m = multiplier_moduli(a);
    for (int i = 0; i < 17; ++i) CHECK(m(i) == Approx(expected[i]).epsilon(1e-9).margin(1e-12));
    CHECK(m(0) == Approx(fa.max_multiplier).epsilon(1e-12));
  }
}

TEST_CASE("sampled_monodromies and sampled_moduli: the motion's first, then the motion moved along each direction",
          "[floquet][sampled]") {
  const test::DesignedGait& c = test::designed_gait();
  const int steps = 200;
  const MotionSamples s = xr_samples(c, steps);
  const std::vector<GainSet> gains = {{gain_diagonal({1500, 1500, 1500}), gain_diagonal({10, 10, 10})},
                                      {gain_diagonal({700, 700, 700}), gain_diagonal({10, 10, 10})}};
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> dirs(2, Eigen::Matrix<double, Eigen::Dynamic, 3>(steps + 1, 3));
  const double w = 2.0 * EIGEN_PI / c.cycle.period;
  for (int k = 0; k <= steps; ++k) {
    const double t = c.cycle.period * k / steps;
    dirs[0].row(k) << std::cos(w * t), -w * std::sin(w * t), -w * w * std::cos(w * t);  // knee, first harmonic
    dirs[1].row(k) << 1.0, 0.0, 0.0;                                                     // HAT height
  }
  const std::vector<int> coord = {kKneeLeft, kY};
  const double h = 1e-4;
  const Eigen::MatrixXd out = sampled_moduli(c.model, c.cycle.period, s, gains, dirs, coord, h, 2);
  REQUIRE(out.rows() == 3);
  REQUIRE(out.cols() == 34);
  const std::vector<Mat18> phi = sampled_monodromies(c.model, c.cycle.period, s, gains, dirs, coord, h, 2);
  REQUIRE(phi.size() == 6);
  for (int j = 0; j < 3; ++j) {
    MotionSamples moved = s;
    if (j > 0)
      for (int k = 0; k <= steps; ++k)
        for (int m = 0; m < 3; ++m) moved(k, 9 * m + coord[j - 1]) += h * dirs[j - 1](k, m);
    const VariationalGrid g = variational_grid_from_samples(c.model, c.cycle.period, moved);
    for (int i = 0; i < 2; ++i) {
      const Mat18 a = monodromy_affine(g, gains[i].P, gains[i].D);
      CHECK((phi[static_cast<std::size_t>(2 * j + i)] - a).cwiseAbs().maxCoeff() == 0.0);
      const Moduli17 m = multiplier_moduli(a);
      CHECK((out.block<1, 17>(j, 17 * i).transpose() - m).cwiseAbs().maxCoeff() == 0.0);
    }
  }
  // a real change: the height moves the feet's depth, the multipliers follow
  CHECK((out.row(2) - out.row(0)).cwiseAbs().maxCoeff() > 1e-6);
  // one thread gives the same numbers
  CHECK((sampled_moduli(c.model, c.cycle.period, s, gains, dirs, coord, h, 1) - out).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("sampled_moduli and variational_grid_from_samples name bad input", "[floquet][sampled][errors]") {
  const test::DesignedGait& c = test::designed_gait();
  const MotionSamples s = xr_samples(c, 20);
  const std::vector<GainSet> gains = {{gain_diagonal({1500, 1500, 1500}), gain_diagonal({10, 10, 10})}};
  const double T = c.cycle.period;
  MotionSamples odd(20, 27);
  odd.setZero();
  CHECK_THROWS_WITH(variational_grid_from_samples(c.model, T, odd), Catch::Contains("steps even"));
  MotionSamples nan = s;
  nan(3, 20) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(variational_grid_from_samples(c.model, T, nan), Catch::Contains("samples[3, 20] (qdd"));
  CHECK_THROWS_WITH(variational_grid_from_samples(c.model, 0.0, s), Catch::Contains("period"));
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, {}, {}, {}, 1e-6), Catch::Contains("gains must not be empty"));
  std::vector<GainSet> hat = gains;
  hat[0].P(0) = 1.0;
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, hat, {}, {}, 1e-6), Catch::Contains("unactuated"));
  Eigen::Matrix<double, Eigen::Dynamic, 3> d = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(21, 3);
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, gains, {d}, {9}, 1e-6), Catch::Contains("coordinate[0] must be in 0..8"));
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, gains, {d}, {}, 1e-6), Catch::Contains("same length"));
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, gains, {d}, {2}, -1.0), Catch::Contains("step"));
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, gains, {Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(5, 3)}, {2}, 1e-6),
                    Catch::Contains("21 rows"));
  d(4, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(sampled_moduli(c.model, T, s, gains, {d}, {2}, 1e-6), Catch::Contains("directions[0] is not finite"));
  Mat18 not_shift_invariant = Mat18::Identity();
  not_shift_invariant(0, 1) = 0.5;
  CHECK_THROWS_WITH(multiplier_moduli(not_shift_invariant), Catch::Contains("not e_x"));
}

TEST_CASE("sampled_grid_jet: the grid of the samples and its derivative in each sample's values", "[floquet][sampled]") {
  const test::DesignedGait& c = test::designed_gait();
  const int steps = 20;
  const MotionSamples s = xr_samples(c, steps);
  const double h = 1e-6;
  const SampledGridJet jet = sampled_grid_jet(c.model, c.cycle.period, s, h, 2);
  const VariationalGrid g = variational_grid_from_samples(c.model, c.cycle.period, s);
  REQUIRE(jet.grid.steps == steps);
  REQUIRE(jet.dB0.size() == static_cast<std::size_t>(steps + 1));
  CHECK(jet.grid.D0[7] == g.D0[7]);
  // one grid point, one value of each kind (q knee_left, omega theta, qdd hip_right): central
  // differences of the whole grid, where only that point moves
  for (const int col : {4, 9, 26}) {
    const int k = 7;
    MotionSamples up = s, down = s;
    up(k, col) += 1e-5;
    down(k, col) -= 1e-5;
    const VariationalGrid gu = variational_grid_from_samples(c.model, c.cycle.period, up),
                          gd = variational_grid_from_samples(c.model, c.cycle.period, down);
    const Eigen::Matrix<double, 9, 18> dB = (gu.D0[k].bottomRows<9>() - gd.D0[k].bottomRows<9>()) / 2e-5;
    const Mat9 dJ = (gu.J_inv[k] - gd.J_inv[k]) / 2e-5;
    const Eigen::Matrix<double, 9, 18> jB = jet.dB0[k].middleCols<18>(18 * col);
    const Mat9 jJ = jet.dJ_inv[k].middleCols<9>(9 * col);
    INFO("column " << col << ": |dB0| " << dB.cwiseAbs().maxCoeff() << ", off by " << (jB - dB).cwiseAbs().maxCoeff());
    CHECK((jB - dB).cwiseAbs().maxCoeff() <= 1e-4 * (1.0 + dB.cwiseAbs().maxCoeff()));
    CHECK((jJ - dJ).cwiseAbs().maxCoeff() <= 1e-4 * (1.0 + dJ.cwiseAbs().maxCoeff()));
    CHECK((gu.D0[k + 1] - g.D0[k + 1]).cwiseAbs().maxCoeff() == 0.0);  // the neighbours do not move
  }
  CHECK_THROWS_WITH(sampled_grid_jet(c.model, c.cycle.period, s, -1.0), Catch::Contains("step"));
  CHECK_THROWS_WITH(sampled_grid_jet(c.model, 0.0, s, h), Catch::Contains("period"));
  MotionSamples bad = s;
  bad(3, 20) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(sampled_grid_jet(c.model, c.cycle.period, bad, h), Catch::Contains("samples[3, 20]"));
}
