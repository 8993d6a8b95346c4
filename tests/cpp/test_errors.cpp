#include <catch2/catch.hpp>

#include <flexgait/flexgait.hpp>

#include <limits>

using namespace flexgait;

TEST_CASE("bad parameters get errors naming them", "[errors]") {
  Parameters p;
  p.mass_thigh = -6.0;
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'mass_thigh' must be finite and > 0") && Catch::Contains("-6"));
  p = Parameters{};
  p.length_shank = 0.0;
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'length_shank'"));
  p = Parameters{};
  p.inertia_foot = 0.0;
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'inertia_foot' must be finite and > 0"));
  p = Parameters{};
  p.com_hat = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'com_hat'"));
  p = Parameters{};
  p.friction_velocity = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'friction_velocity'"));
  p = Parameters{};
  p.foot_height = 0.2;
  CHECK_THROWS_WITH(Model(p), Catch::Contains("'foot_height'"));
}

TEST_CASE("non-finite states and torques are rejected with the entry named", "[errors]") {
  const Model m;
  Vec18 x = standing_state(m);
  const Vec9 U = Vec9::Zero();
  x(kNq + kKneeRight) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(state_derivative<double>(m, x, U), Catch::Contains("state x") && Catch::Contains("dknee_right"));
  x = standing_state(m);
  Vec9 Ubad = U;
  Ubad(kHipLeft) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(state_derivative<double>(m, x, Ubad), Catch::Contains("U") && Catch::Contains("hip_left"));
  Vec9 q = x.head<9>();
  q(kTheta) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(mass_matrix<double>(m, q), Catch::Contains("theta"));
  CHECK_THROWS_AS(standing_state(m, q), std::invalid_argument);
  CHECK_THROWS_AS(forward_dynamics<double>(m, q, Vec9::Zero(), U), std::invalid_argument);
  PDControl law;
  x(kY) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(rhs_jacobian(m, law, x, 0.0), Catch::Contains("'y'") || Catch::Contains("(y)"));
}
