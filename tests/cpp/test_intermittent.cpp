// The intermittent controllers (paper §5) on the default walking gait.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace flexgait;

namespace {

constexpr double kPLow = 200.0;  // continuous PD is unstable here on the default gait (|lambda| 6.7)

const Vec9 kPPlus = gain_diagonal({500, 500, 500}), kDPlus = gain_diagonal({10, 10, 10});

TrackingLaw low_gains(const test::DesignedGait& g) { return TrackingLaw(g.model, g.cycle, {kPLow, kPLow, kPLow}, {10, 10, 10}); }

// The leg swap on the 18 states (left and right joints, angles and rates).
Mat18 leg_swap() {
  Mat18 S = Mat18::Identity();
  for (int off : {0, kNq}) {
    for (int j = 0; j < 3; ++j) {
      S(off + 3 + j, off + 3 + j) = S(off + 6 + j, off + 6 + j) = 0.0;
      S(off + 3 + j, off + 6 + j) = S(off + 6 + j, off + 3 + j) = 1.0;
    }
  }
  return S;
}

}  // namespace

TEST_CASE("U_int acts only in its windows, and the integrators land on every switch", "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const IntermittentLaw law = lcc(base, kPPlus, kDPlus, 0.003, 0.10);
  const double T = g.cycle.period;
  const std::vector<double> sw = law.switching_times(0.0, T);
  REQUIRE(sw.size() == 4);
  CHECK(sw[0] == Approx(0.003 * T));
  CHECK(sw[1] == Approx(0.003 * T + 0.10));
  CHECK(sw[2] == Approx(0.503 * T));
  CHECK(sw[3] == Approx(0.503 * T + 0.10));
  Vec18 xoff = Vec18::Zero();
  xoff(kKneeLeft) = 0.01;
  xoff(kNq + kHipRight) = -0.05;
  for (int i = 0; i <= 2000; ++i) {
    const double t = T * i / 2000.0;
    const Vec18 x = g.cycle.state(t) + xoff;
    const Vec9 d = law.torque<double>(x, t) - base.torque<double>(x, t);
    const bool inside = (t >= sw[0] && t < sw[1]) || (t >= sw[2] && t < sw[3]);
    if (inside) {
      CHECK(d(kKneeLeft) == Approx(-500 * 0.01));
      CHECK(d(kHipRight) == Approx(10 * 0.05));
      CHECK(d.head<3>().cwiseAbs().maxCoeff() == 0.0);
    } else {
      CHECK(d.cwiseAbs().maxCoeff() == 0.0);
    }
  }
  // Two cycles: 8 switches, each landed on.
  for (Method method : {Method::kEuler, Method::kCVODE}) {
    SimulationOptions o;
    o.method = method;
    o.dt = 1e-4;
    o.sample_dt = 0.0;
    const SimulationResult r = simulate(g.model, law, g.cycle.state(0.0), 0.0, 2 * T, o);
    INFO(r.message);
    REQUIRE(r.success());
    CHECK(r.n_switches == 8);
  }
}

TEST_CASE("with P+ = D+ = 0 both controllers are TrackingLaw to the bit", "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const IntermittentLaw zero = lcc(base, Vec9::Zero(), Vec9::Zero(), 0.003, 0.10);
  CHECK(zero.switching_times(0.0, 10.0).empty());
  Vec18 x0 = g.cycle.state(0.0);
  x0(kTheta) += 0.001;
  for (Method method : {Method::kEuler, Method::kCVODE}) {
    SimulationOptions o;
    o.method = method;
    o.sample_dt = 0.01;
    const SimulationResult a = simulate(g.model, base, x0, 0.0, 0.3, o), b = simulate(g.model, zero, x0, 0.0, 0.3, o);
    REQUIRE(a.x.size() == b.x.size());
    CHECK((a.x_final - b.x_final).cwiseAbs().maxCoeff() == 0.0);
    for (std::size_t i = 0; i < a.x.size(); ++i) CHECK((a.x[i] - b.x[i]).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("SMC's target has no unstable coefficient and keeps the stable ones", "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const IntermittentLaw law = smc(g.model, base, kPPlus, kDPlus, 0.003, 0.10);
  REQUIRE(law.projector.size() == 2);
  CHECK(law.n_unstable[0] == 1);
  CHECK(law.max_multiplier[0] == Approx(6.658).margin(0.01));
  const Mat18& Pi = law.projector[0];
  CHECK((Pi * Pi - Pi).cwiseAbs().maxCoeff() < 1e-8 * Pi.cwiseAbs().maxCoeff());  // a projector
  const VariationalGrid grid = variational_grid(g.model, g.cycle, 0.003);
  const FloquetAnalysis a = analyze_monodromy(monodromy_affine(grid, base.P, base.D));
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int trial = 0; trial < 5; ++trial) {
    Vec18 err;
    for (int i = 0; i < kNx; ++i) err(i) = n(rng);
    const Vec18 target = err - Pi * err;  // x~_s (eq. 5.2)
    const Vec18 c = floquet_coefficients(a, err), cs = floquet_coefficients(a, target);
    for (int i = 0; i < kNx; ++i) {
      const bool unstable = i != a.unit_index && std::abs(a.multipliers(i)) > 1.0;
      INFO("mode " << i << " |lambda| " << std::abs(a.multipliers(i)));
      if (unstable) CHECK(std::abs(cs(i)) < 1e-12 * c.cwiseAbs().maxCoeff());
      else CHECK(cs(i) == Approx(c(i)).margin(1e-10 * c.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("the second window's basis is the first one's mirror on a symmetric gait", "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const IntermittentLaw law = smc(g.model, low_gains(g), kPPlus, kDPlus, 0.003, 0.10);
  const Mat18 S = leg_swap();
  const Mat18 mirrored = S * law.projector[0] * S;
  INFO("max |Pi(phi + 1/2) - S Pi(phi) S| " << (law.projector[1] - mirrored).cwiseAbs().maxCoeff());
  CHECK((law.projector[1] - mirrored).cwiseAbs().maxCoeff() < 1e-6 * law.projector[0].cwiseAbs().maxCoeff());
  // ... and not the first window's own projector: the stance leg has changed.
  CHECK((law.projector[1] - law.projector[0]).cwiseAbs().maxCoeff() > 1e-2 * law.projector[0].cwiseAbs().maxCoeff());
}

TEST_CASE("the controlled cycle's linear monodromy: fast path, variational and finite differences agree", "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const double T = g.cycle.period;
  const VariationalGrid grid = variational_grid(g.model, g.cycle, 0.0);
  for (const IntermittentLaw& law : {lcc(base, kPPlus, kDPlus, 0.003, 0.10),
                                     smc(g.model, base, kPPlus, kDPlus, 0.003, 0.10, IntermittentBasis::kPhase, 4)}) {
    const Mat18 fast = monodromy_intermittent(grid, law);
    const MonodromyResult var = monodromy_variational(g.model, law, g.cycle.state(0.0), 0.0, T);
    REQUIRE(var.success);
    CHECK(var.n_segments == static_cast<int>(law.switching_times(0.0, T).size()) + 1);
    const double scale = var.monodromy.cwiseAbs().maxCoeff();
    // The fast path is 1e-5 on the smooth cycle; at the switches D0 is linear between grid
    // points, one more O(h^2) term.
    INFO("fast vs variational " << (fast - var.monodromy).cwiseAbs().maxCoeff() / scale);
    CHECK((fast - var.monodromy).cwiseAbs().maxCoeff() < 5e-4 * scale);
    const double mf = analyze_monodromy(fast).max_multiplier, mv = analyze_monodromy(var.monodromy).max_multiplier;
    CHECK(mf == Approx(mv).epsilon(1e-4));
    if (law.target == IntermittentTarget::kLimitCycle) {
      MonodromyOptions fo;
      fo.rtol = 1e-11;
      fo.atol = 1e-13;
      fo.fd_step = 1e-5;
      const MonodromyResult fd = monodromy_finite_difference(g.model, law, g.cycle.state(0.0), 0.0, T, fo);
      REQUIRE(fd.success);
      INFO("variational vs finite differences " << (fd.monodromy - var.monodromy).cwiseAbs().maxCoeff() / scale);
      CHECK((fd.monodromy - var.monodromy).cwiseAbs().maxCoeff() < 1e-4 * scale);
    }
  }
}

TEST_CASE("intermittent controllers refuse bad settings", "[intermittent][errors]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const double T = g.cycle.period;
  CHECK_THROWS_WITH(lcc(base, kPPlus, kDPlus, 0.003, 0.0), Catch::Contains("w must lie in (0, T/2)"));
  CHECK_THROWS_WITH(lcc(base, kPPlus, kDPlus, 0.003, 0.5 * T), Catch::Contains("w must lie in (0, T/2)"));
  CHECK_THROWS_WITH(lcc(base, kPPlus, kDPlus, 0.003, std::nan("")), Catch::Contains("w must lie"));
  CHECK_THROWS_WITH(lcc(base, kPPlus, kDPlus, 1.0, 0.1), Catch::Contains("phi_on must lie in [0, 1)"));
  CHECK_THROWS_WITH(lcc(base, kPPlus, kDPlus, -0.1, 0.1), Catch::Contains("phi_on must lie in [0, 1)"));
  CHECK_THROWS_WITH(lcc(base, -kPPlus, kDPlus, 0.1, 0.1), Catch::Contains("P_plus and D_plus must be >= 0"));
  Vec9 hat = kPPlus;
  hat(kTheta) = 100;
  CHECK_THROWS_WITH(lcc(base, hat, kDPlus, 0.1, 0.1), Catch::Contains("0 on the HAT rows"));
  Vec9 nan = kPPlus;
  nan(kKneeLeft) = std::nan("");
  CHECK_THROWS_WITH(lcc(base, nan, kDPlus, 0.1, 0.1), Catch::Contains("P_plus has a non-finite entry 4 (knee_left)"));
  const TrackingLaw stiff(g.model, g.cycle, {1500, 1500, 1500}, {10, 10, 10});
  CHECK_THROWS_WITH(smc(g.model, stiff, kPPlus, kDPlus, 0.003, 0.1), Catch::Contains("no unstable Floquet mode"));
  CHECK_THROWS_WITH(smc(g.model, base, kPPlus, kDPlus, 0.003, 0.1, IntermittentBasis::kPhase, 0),
                    Catch::Contains("sub_windows must lie in [1, 256]"));
  const VariationalGrid other = variational_grid(g.model, g.cycle, 0.25, 200);
  CHECK_THROWS_WITH(monodromy_intermittent(other, lcc(base, kPPlus, kDPlus, 0.1, 0.1)), Catch::Contains("the grid is along phase 0.25"));
}

TEST_CASE("the intermittent monodromy: the block steps keep the dense route's numbers, the shared products the block steps'",
          "[intermittent]") {
  const test::DesignedGait& g = test::designed_gait();
  const TrackingLaw base = low_gains(g);
  const double T = g.cycle.period;
  const VariationalGrid grid = variational_grid(g.model, g.cycle, 0.0);
  // Cells of bench/bench_intermittent.py's figure-10 grid (phi_on = 0.003 + i/20, w from 0.01 T
  // to 0.15 T in 20), spanning short and long windows, both stance legs, a window across the
  // period's end (the last); max |multiplier| of the dense 18 x 18 trapezoid this replaced (commit
  // ed9975f), printed to 17 digits.
  struct Cell {
    double phi_on, w, smc_onset, lcc, smc_phase;
  };
  const Cell cells[] = {{0.003, 0.15 * T, 4.963999138445094, 0.7765712360936111, 0.38466913315469625},
                        {0.15300000000000002, 0.01 * T + 5 * 0.14 * T / 19, 4.704213825576019, 4.833532902318783, 4.755034579276791},
                        {0.503, 0.01 * T + 12 * 0.14 * T / 19, 4.991867964410195, 0.6956390993394977, 0.5777707956275655},
                        {0.8530000000000001, 0.01 * T, 6.0867268516911635, 6.0708980797467165, 6.088204370264777},
                        {0.9530000000000001, 0.15 * T, 4.792239938607528, 0.6760773546910912, 0.4490172168477293}};
  const SharedSteps shared_smc(grid, base);
  const IntermittentLaw lcc_like = lcc(base, kPPlus, kDPlus, 0.003, 0.1);
  const SharedSteps shared_lcc(grid, base, &lcc_like);
  double worst_old = 0.0, worst_shared = 0.0;
  for (const Cell& c : cells) {
    const IntermittentLaw laws[] = {smc(g.model, base, kPPlus, kDPlus, c.phi_on, c.w),
                                    lcc(base, kPPlus, kDPlus, c.phi_on, c.w),
                                    smc(g.model, base, kPPlus, kDPlus, c.phi_on, c.w, IntermittentBasis::kPhase)};
    const double old[] = {c.smc_onset, c.lcc, c.smc_phase};
    for (int k = 0; k < 3; ++k) {
      const Mat18 Phi = monodromy_intermittent(grid, laws[k]);
      const double m = analyze_monodromy(Phi).max_multiplier;
      INFO("phi_on " << c.phi_on << ", w " << c.w << ", law " << k << ": " << m << " vs the dense route's " << old[k]);
      // Only the association of the products changed: round-off, amplified by the unstable
      // mode's growth over the period (|lambda| up to 6).
      CHECK(std::abs(m - old[k]) < 1e-9 * old[k]);
      worst_old = std::max(worst_old, std::abs(m - old[k]) / old[k]);
      const Mat18 S = (k == 1 ? shared_lcc : shared_smc).monodromy(laws[k]);
      const double d = (S - Phi).cwiseAbs().maxCoeff() / Phi.cwiseAbs().maxCoeff();
      CHECK(d < 5e-11);  // measured 9e-12
      worst_shared = std::max(worst_shared, d);
    }
  }
  WARN("max |multiplier|: largest relative change from the dense route " << worst_old
       << "; shared products vs block steps, max relative entry difference " << worst_shared);
  // The map is the cells' values: SMC and LCC on a 3 x 2 grid, against each cell's own route.
  const std::vector<double> phi = {0.003, 0.4, 0.98}, w = {0.02, 0.12};
  for (IntermittentTarget target : {IntermittentTarget::kStableManifold, IntermittentTarget::kLimitCycle}) {
    const std::vector<double> map = intermittent_window_map(g.model, grid, base, target, kPPlus, kDPlus, phi, w);
    REQUIRE(map.size() == 6);
    for (std::size_t i = 0; i < phi.size(); ++i) {
      for (std::size_t j = 0; j < w.size(); ++j) {
        const IntermittentLaw law = target == IntermittentTarget::kLimitCycle ? lcc(base, kPPlus, kDPlus, phi[i], w[j])
                                                                              : smc(g.model, base, kPPlus, kDPlus, phi[i], w[j]);
        const double m = analyze_monodromy(monodromy_intermittent(grid, law)).max_multiplier;
        CHECK(map[i * w.size() + j] == Approx(m).epsilon(1e-10));
      }
    }
  }
  // Bad input: the cells' own checks; a law about other gains is refused by the shared products.
  CHECK_THROWS_WITH(intermittent_window_map(g.model, grid, base, IntermittentTarget::kLimitCycle, kPPlus, kDPlus, {0.1}, {0.6 * T}),
                    Catch::Contains("w must lie in (0, T/2)"));
  CHECK_THROWS_WITH(intermittent_window_map(g.model, grid, base, IntermittentTarget::kLimitCycle, kPPlus, kDPlus, {}, {0.1}),
                    Catch::Contains("must not be empty"));
  const TrackingLaw other(g.model, g.cycle, {210, 200, 200}, {10, 10, 10});
  CHECK_THROWS_WITH(shared_smc.monodromy(lcc(other, kPPlus, kDPlus, 0.1, 0.1)), Catch::Contains("base gains or phase"));
  // The cache hands out unstable_projector's own matrices: a law built from it is the law.
  ProjectorCache shared_bases(g.model, base);
  const IntermittentLaw cached = smc(g.model, base, kPPlus, kDPlus, 0.2, 0.05, IntermittentBasis::kOnset, 1,
                                     kVariationalGridSteps, &shared_bases),
                        again = smc(g.model, base, kPPlus, kDPlus, 0.2, 0.12, IntermittentBasis::kOnset, 1,
                                    kVariationalGridSteps, &shared_bases),
                        own = smc(g.model, base, kPPlus, kDPlus, 0.2, 0.05);
  for (int h = 0; h < 2; ++h) {
    CHECK((cached.projector[h] - own.projector[h]).cwiseAbs().maxCoeff() == 0.0);
    CHECK((again.projector[h] - own.projector[h]).cwiseAbs().maxCoeff() == 0.0);
    CHECK(cached.max_multiplier[h] == own.max_multiplier[h]);
  }
  ProjectorCache cache(g.model, other);
  CHECK_THROWS_WITH(smc(g.model, base, kPPlus, kDPlus, 0.1, 0.1, IntermittentBasis::kOnset, 1, kVariationalGridSteps, &cache),
                    Catch::Contains("projector cache is for another"));
}
