#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <limits>

using namespace flexgait;

namespace {

// Far above the ground, joints held softly about a bent posture: a smooth problem.
struct SmoothProblem {
  Model model;
  PDControl law;
  Vec18 x0;
  SmoothProblem() {
    Vec9 q = Vec9::Zero();
    q(kY) = 5.0;
    q << 0.05, 0.0, 5.0, 0.1, 0.4, 0.3, -0.1, 0.2, -0.2;
    law = PDControl(q, {5, 50, 50}, {0.05, 0.5, 0.5});
    x0 = Vec18::Zero();
    x0.head<9>() = q;
    x0(kAnkleLeft) += 0.1;
    x0(kKneeRight) += 0.2;
    x0(kNq + kHipLeft) = 1.0;
    x0(kNq + kX) = 1.2;
  }
};

SimulationOptions fixed(Method m, double dt) {
  SimulationOptions o;
  o.method = m;
  o.dt = dt;
  o.sample_dt = 0.0;
  o.fall.enabled = false;
  return o;
}

double final_error(const SimulationResult& a, const Vec18& ref) { return (a.x_final - ref).cwiseAbs().maxCoeff(); }

// Joints held stiffly (the paper's largest gains) about the upright posture.
PDControl stiff_hold(const Vec18& x) { return PDControl(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10}); }

double mechanical_energy(const Model& m, const PDControl& law, const Vec18& x) {
  const Vec9 q = x.head<9>(), w = x.tail<9>();
  double E = 0.5 * w.dot(mass_matrix<double>(m, q) * w) + m.body_weight() * center_of_mass<double>(m, q).y();
  const Vec9 dq = q - law.q_ref;
  E += 0.5 * (law.P.array() * dq.array().square()).sum() - law.u_ff.dot(dq);  // u_ff: a constant torque
  Eigen::Matrix<double, 4, 2> pos, vel;
  contact_points<double>(m, q, w, pos, vel);
  for (int c = 0; c < 4; ++c) {
    const double d = std::max(0.0, -pos(c, 1));
    E += 0.25 * m.parameters().contact_stiffness * d * d * d * d;
  }
  return E;
}

// Records every time it is evaluated; P doubles at t_switch (a discontinuous law).
struct SwitchingPD {
  PDControl before, after;
  double t_switch;
  mutable std::vector<double> calls;
  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    calls.push_back(t);
    return t < t_switch ? before.torque<S>(x, t) : after.torque<S>(x, t);
  }
  std::vector<double> switching_times(double, double) const { return {t_switch}; }
};

}  // namespace

TEST_CASE("orders of accuracy: Euler first, RK4 fourth, CVODE agrees with fine RK4", "[integrators]") {
  const SmoothProblem pb;
  const double T = 0.2;
  const Vec18 ref = simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kRK4, 1e-5)).x_final;
  const double e3 = final_error(simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kEuler, 1e-3)), ref);
  const double e4 = final_error(simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kEuler, 1e-4)), ref);
  const double e5 = final_error(simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kEuler, 1e-5)), ref);
  INFO("Euler errors " << e3 << " " << e4 << " " << e5);
  CHECK(e3 / e4 == Approx(10.0).epsilon(0.2));
  CHECK(e4 / e5 == Approx(10.0).epsilon(0.2));
  const double r2 = final_error(simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kRK4, 4e-3)), ref);
  const double r3 = final_error(simulate(pb.model, pb.law, pb.x0, 0.0, T, fixed(Method::kRK4, 4e-4)), ref);
  INFO("RK4 errors " << r2 << " " << r3);
  CHECK(r2 / r3 > 0.5e4);
  CHECK(r2 / r3 < 2e4);
  SimulationOptions cv;
  cv.method = Method::kCVODE;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  cv.sample_dt = 0.0;
  cv.fall.enabled = false;
  const SimulationResult c = simulate(pb.model, pb.law, pb.x0, 0.0, T, cv);
  REQUIRE(c.success());
  INFO("CVODE error " << final_error(c, ref) << " steps " << c.n_steps << " jac " << c.n_jacobian);
  CHECK(final_error(c, ref) < 1e-8);
  CHECK(c.n_jacobian > 0);
  CHECK(c.n_rhs > c.n_steps);
}

TEST_CASE("samples: at the requested times, interpolated within steps", "[integrators]") {
  const SmoothProblem pb;
  SimulationOptions o = fixed(Method::kRK4, 1e-3);
  o.t_eval = {0.0, 0.0125, 0.05, 0.1003};
  const SimulationResult r = simulate(pb.model, pb.law, pb.x0, 0.0, 0.11, o);
  REQUIRE(r.t == o.t_eval);
  REQUIRE(r.x.size() == 4);
  CHECK(r.x[0] == pb.x0);
  // Against a run that steps exactly onto 0.0125: Hermite interpolation is O(h^4).
  const SimulationResult exact = simulate(pb.model, pb.law, pb.x0, 0.0, 0.0125, fixed(Method::kRK4, 1e-3 * 0.0125 / 0.013));
  CHECK((r.x[1] - exact.x_final).cwiseAbs().maxCoeff() < 1e-7);
  SimulationOptions cv = o;
  cv.method = Method::kCVODE;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  const SimulationResult c = simulate(pb.model, pb.law, pb.x0, 0.0, 0.11, cv);
  REQUIRE(c.t == o.t_eval);
  CHECK((c.x[3] - r.x[3]).cwiseAbs().maxCoeff() < 1e-6);
  // Default sampling: every sample_dt.
  SimulationOptions d = fixed(Method::kEuler, 1e-4);
  d.sample_dt = 0.01;
  CHECK(simulate(pb.model, pb.law, pb.x0, 0.0, 0.1, d).t.size() == 11);
}

TEST_CASE("touchdown events are located on a drop with a known answer", "[integrators][events]") {
  const Model m;
  const auto& p = m.parameters();
  const double h0 = 0.02;
  Vec18 x0 = Vec18::Zero();
  x0(kY) = p.com_hat + p.length_thigh + p.length_shank + p.foot_height + h0;  // soles h0 above ground
  const PDControl law = stiff_hold(x0);
  const double t_star = std::sqrt(2 * h0 / p.gravity);  // free fall: the joints do not move
  for (Method method : {Method::kEuler, Method::kRK4, Method::kCVODE}) {
    SimulationOptions o;
    o.method = method;
    o.dt = 1e-4;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.sample_dt = 0.0;
    const SimulationResult r = simulate(m, law, x0, 0.0, 0.1, o);
    REQUIRE(r.success());
    int touchdowns = 0, strikes = 0;
    for (const Event& e : r.events) {
      if (e.kind == EventKind::kTouchdown && e.t < 0.08) {
        ++touchdowns;
        const double tol = method == Method::kCVODE ? 1e-9 : (method == Method::kRK4 ? 1e-9 : o.dt);
        INFO("method " << int(method) << " point " << e.point << " t " << e.t << " t* " << t_star);
        CHECK(std::abs(e.t - t_star) < tol);
        CHECK(e.cycle == -1);  // a PDControl follows no gait cycle
      }
      if (e.kind == EventKind::kFootStrike && e.t < 0.08) ++strikes;
    }
    CHECK(touchdowns == 4);
    CHECK(strikes == 2);
  }
}

TEST_CASE("drop test: the body settles, energy decays, the feet carry its weight", "[integrators]") {
  const Model m;
  Vec18 x0 = Vec18::Zero();  // upright, 3 cm above the height that carries the weight
  x0(kY) = standing_height(m, Vec9::Zero()) + 0.03;
  const PDControl law = stiff_hold(x0);
  for (Method method : {Method::kEuler, Method::kCVODE}) {
    SimulationOptions o;
    o.method = method;
    o.dt = 1e-5;
    o.sample_dt = 1e-3;
    const SimulationResult r = simulate(m, law, x0, 0.0, 3.0, o);
    REQUIRE(r.success());
    double E_prev = mechanical_energy(m, law, r.x.front());
    double max_rise = 0.0;
    for (const Vec18& x : r.x) {
      const double E = mechanical_energy(m, law, x);
      max_rise = std::max(max_rise, E - E_prev);
      E_prev = E;
    }
    const double E0 = mechanical_energy(m, law, r.x.front()), E1 = mechanical_energy(m, law, r.x_final);
    INFO("method " << int(method) << " E0 " << E0 << " E1 " << E1 << " max rise " << max_rise);
    CHECK(E0 - E1 > 0.9 * m.body_weight() * 0.03);  // the drop height's energy is gone
    CHECK(max_rise < 1e-3);                          // and it never came back
    CHECK(r.x_final.tail<9>().cwiseAbs().maxCoeff() < 1e-3);
    const ContactForces F = contact_forces<double>(m, Vec9(r.x_final.head<9>()), Vec9(r.x_final.tail<9>()));
    CHECK(F.col(1).sum() == Approx(m.body_weight()).epsilon(1e-3));
    if (method == Method::kCVODE) CHECK(r.n_steps < 20000);
  }
}

TEST_CASE("a fall ends the run with its time and gait-cycle index", "[integrators][fall]") {
  const Model m;
  Vec18 x0 = standing_state(m);
  x0(kKneeLeft) = x0(kKneeRight) = 0.2;  // knees bent, and no joint torque at all: it collapses
  const PDControl limp(Vec9(x0.head<9>()), {0, 0, 0}, {0, 0, 0});
  double t_fall[2];
  int i = 0;
  for (Method method : {Method::kEuler, Method::kCVODE}) {
    SimulationOptions o;
    o.method = method;
    o.phase0 = 0.5;
    o.cycle_period = 0.2;  // a PDControl has no period of its own: count cycles of 0.2 s
    o.sample_dt = 0.01;
    const SimulationResult r = simulate(m, limp, x0, 0.0, 5.0, o);
    INFO(r.message);
    REQUIRE(r.status == Status::kFall);
    CHECK(r.t_final < 5.0);
    CHECK(r.fall_cycle == static_cast<int>(std::floor(0.5 + r.t_final / 0.2)));
    CHECK(r.fall_cycle >= 1);
    REQUIRE(!r.events.empty());
    CHECK(r.events.back().kind == EventKind::kFall);
    CHECK(r.events.back().t == r.t_final);
    CHECK(r.message.find("fall at t =") != std::string::npos);
    CHECK(r.t.back() <= r.t_final);
    const bool fallen = r.x_final(kY) <= o.fall.min_hat_height + 1e-6 || std::abs(r.x_final(kTheta)) >= o.fall.max_tilt - 1e-6 ||
                        body_points<double>(m, Vec9(r.x_final.head<9>())).knee[0].y() <= 1e-6 ||
                        body_points<double>(m, Vec9(r.x_final.head<9>())).knee[1].y() <= 1e-6;
    CHECK(fallen);
    t_fall[i++] = r.t_final;
  }
  // A limp collapse (heel and toe chattering) is sensitive: agree to 1 % of the time.
  CHECK(std::abs(t_fall[0] - t_fall[1]) < 0.01 * t_fall[1]);
}

TEST_CASE("the integrators stop exactly at the torque law's switching times", "[integrators]") {
  const Model m;
  const Vec18 x0 = standing_state(m);
  SwitchingPD law{stiff_hold(x0), stiff_hold(x0), 0.012345, {}};
  law.after.P *= 0.5;
  for (Method method : {Method::kEuler, Method::kRK4, Method::kCVODE}) {
    law.calls.clear();
    SimulationOptions o;
    o.method = method;
    o.dt = 1e-5;
    o.sample_dt = 0.0;
    const SimulationResult r = simulate(m, law, x0, 0.0, 0.02, o);
    REQUIRE(r.success());
    const auto& c = law.calls;
    const auto first_after = std::find_if(c.begin(), c.end(), [&](double t) { return t > law.t_switch; });
    REQUIRE(first_after != c.end());
    // Nothing beyond the switch was evaluated before the switch itself.
    CHECK(std::find(c.begin(), first_after, law.t_switch) != first_after);
    CHECK(*std::max_element(c.begin(), first_after) == law.t_switch);
  }
}

TEST_CASE("bad simulation input gets clear errors, and a diverging run gets its status", "[integrators][errors]") {
  const Model m;
  Vec18 x0 = Vec18::Zero();  // upright, at the height that carries the weight
  x0(kY) = standing_height(m, Vec9::Zero());
  const PDControl law = stiff_hold(x0);
  SimulationOptions o;
  o.dt = 0.0;
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("dt must be finite and > 0"));
  o.dt = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("dt must be finite"));
  o = SimulationOptions{};
  CHECK_THROWS_WITH(simulate(m, law, x0, 1.0, 0.5, o), Catch::Contains("t_end (0.5) must not be before t_start (1)"));
  o.method = Method::kCVODE;
  o.rtol = 0.0;
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("rtol must be finite and > 0"));
  o.rtol = 1e-6;
  o.atol = -1.0;
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("atol must be finite and > 0"));
  o = SimulationOptions{};
  o.t_eval = {0.5, 2.0};
  CHECK_THROWS_WITH(simulate(m, law, x0, 0.0, 1.0, o), Catch::Contains("t_eval[1] = 2 is outside t_span"));
  Vec18 bad = x0;
  bad(kNq + kTheta) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(simulate(m, law, bad, 0.0, 1.0, SimulationOptions{}), Catch::Contains("initial state x0") && Catch::Contains("dtheta"));

  // Forward Euler far beyond its stability limit (stiff ankles on light feet): diverges.
  SimulationOptions big;
  big.dt = 5e-3;
  big.fall.enabled = false;
  const SimulationResult r = simulate(m, law, x0, 0.0, 2.0, big);
  CHECK(r.status == Status::kDiverged);
  CHECK(r.message.find("diverged at t =") != std::string::npos);
  CHECK(r.t_final < 2.0);
  CHECK(!detail::diverged(r.x_final));
  for (const Vec18& x : r.x) CHECK(!detail::diverged(x));
}
