#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace flexgait;

TEST_CASE("contact law: zero above ground, pushes up only, friction opposes slip", "[contact]") {
  const Parameters p;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(-3.0, 3.0), depth(0.0, 0.03);
  for (int i = 0; i < 2000; ++i) {
    const double vx = v(rng), vy = v(rng);
    const Vec2 above = contact_force<double>(p, depth(rng), vx, vy);
    CHECK(above.x() == 0.0);
    CHECK(above.y() == 0.0);
    const Vec2 below = contact_force<double>(p, -depth(rng) - 1e-6, vx, vy);
    CHECK(below.y() > 0.0);                 // never pulls the foot down, even lifting off fast
    CHECK(below.x() * vx <= 0.0);           // friction opposes the slip velocity
    CHECK(std::abs(below.x()) <= p.friction_coefficient * below.y() * (1 + 1e-15));
  }
  // Static value: k d^3 (times s(1) = (1 + sqrt(1 + eps^2)) / 2).
  const double d = 0.005;
  const double s1 = 0.5 * (1.0 + std::sqrt(1.0 + p.contact_smoothing * p.contact_smoothing));
  CHECK(contact_force<double>(p, -d, 0.0, 0.0).y() == Approx(p.contact_stiffness * d * d * d * s1).epsilon(1e-14));
  // Penetrating (vy < 0) is damped harder than rebounding.
  CHECK(contact_force<double>(p, -d, 0.0, -0.1).y() > contact_force<double>(p, -d, 0.0, 0.1).y());
}

TEST_CASE("contact law is C2 at touchdown", "[contact]") {
  const Parameters p;
  // Force and both partial derivatives go to zero as the penetration does, from either side.
  for (double vy : {-1.0, 0.0, 0.5}) {
    for (double vx : {-0.3, 0.0, 0.2}) {
      const ADScalar y(-1e-5, kNx, 0), ax(vx, kNx, 1), ay(vy, kNx, 2);
      const auto f = contact_force<ADScalar>(p, y, ax, ay);
      CHECK(f.y().value() < 1e-4);
      CHECK(f.y().derivatives().cwiseAbs().maxCoeff() < 1e2 * 1e-5 * 1e-5 * p.contact_stiffness * 3);
      const ADScalar y_up(1e-9, kNx, 0);
      const auto g = contact_force<ADScalar>(p, y_up, ax, ay);
      CHECK(g.y().derivatives().cwiseAbs().maxCoeff() == 0.0);
    }
  }
  // One-sided slopes of Fy(y) at y = 0 agree (both zero).
  const double h = 1e-7;
  const double slope_in = (contact_force<double>(p, 0.0, 0, 0).y() - contact_force<double>(p, -h, 0, 0).y()) / h;
  CHECK(std::abs(slope_in) < 1e-3);
  // The second derivative: from inside, the cubic's 6 k d s(1), which vanishes linearly as d
  // does (halving d halves it); from outside, zero. So Fy'' is continuous through touchdown.
  const double s1 = 0.5 * (1.0 + std::sqrt(1.0 + p.contact_smoothing * p.contact_smoothing));
  auto second_inside = [&](double d) {
    const double f0 = contact_force<double>(p, 0.0, 0, 0).y(), f1 = contact_force<double>(p, -d, 0, 0).y(),
                 f2 = contact_force<double>(p, -2 * d, 0, 0).y();
    return (f2 - 2 * f1 + f0) / (d * d);
  };
  for (double d : {1e-4, 5e-5, 2.5e-5}) CHECK(second_inside(d) == Approx(6 * p.contact_stiffness * d * s1).epsilon(1e-6));
  CHECK(second_inside(5e-5) / second_inside(1e-4) == Approx(0.5).epsilon(1e-6));
  const double above = (contact_force<double>(p, 2 * h, 0, 0).y() - 2 * contact_force<double>(p, h, 0, 0).y() +
                        contact_force<double>(p, 0.0, 0, 0).y()) / (h * h);
  CHECK(above == 0.0);
}

TEST_CASE("quiet standing: forces carry the body weight, penetration under 1 cm", "[contact]") {
  const Model m;
  const Vec18 x = standing_state(m);
  const Vec9 q = x.head<9>(), w = x.tail<9>();
  const ContactForces F = contact_forces<double>(m, q, w);
  CHECK(F.col(1).sum() == Approx(m.body_weight()).epsilon(1e-9));
  CHECK(F.col(0).cwiseAbs().maxCoeff() == 0.0);  // no slip velocity, no friction
  Eigen::Matrix<double, 4, 2> pos, vel;
  contact_points<double>(m, q, w, pos, vel);
  // Both feet alike; the centre of pressure under the centre of mass (the moment balances).
  CHECK(F(kHeelLeft, 1) == Approx(F(kHeelRight, 1)).epsilon(1e-9));
  CHECK(F(kToeLeft, 1) == Approx(F(kToeRight, 1)).epsilon(1e-9));
  const double cop = (F.col(1).array() * pos.col(0).array()).sum() / F.col(1).sum();
  CHECK(std::abs(cop - center_of_mass<double>(m, q).x()) < 1e-9);
  CHECK(pos.col(1).maxCoeff() < 0.0);
  CHECK(-pos.col(1).minCoeff() < 0.01);
  // The whole weight on one heel still sinks it less than 1 cm: the law's own depth for that
  // load, by bisection on the force.
  double lo = 0.0, hi = 0.05;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (contact_force<double>(m.parameters(), -mid, 0.0, 0.0).y() < m.body_weight() ? lo : hi) = mid;
  }
  CHECK(lo > 0.008);  // not a stiff ground either: the cubic law's 1e9 N/m^3 (docs/model.md)
  CHECK(lo < 0.0095);
}

TEST_CASE("the model is invariant under a shift of x", "[contact][dynamics]") {
  const Model m;
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec18 x = test::random_contact_state(m, rng);
    Vec9 U = Vec9::Random() * 50;
    const Vec18 f0 = state_derivative<double>(m, x, U);
    for (double s : {-3.7, 0.25, 12.0}) {
      Vec18 xs = x;
      xs(kX) += s;
      const Vec18 fs = state_derivative<double>(m, xs, U);
      // Exact up to the rounding of x + s itself.
      CHECK((fs - f0).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + f0.cwiseAbs().maxCoeff()));
    }
  }
}
