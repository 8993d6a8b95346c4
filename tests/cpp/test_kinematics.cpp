#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace flexgait;

TEST_CASE("upright posture: segment positions from table 1 and the foot geometry", "[kinematics]") {
  const Model m;
  const auto& p = m.parameters();
  Vec9 q = Vec9::Zero();
  q(kX) = 0.3;
  q(kY) = 1.0;
  const BodyPoints<double> b = body_points<double>(m, q);
  const double y_ankle = 1.0 - p.com_hat - p.length_thigh - p.length_shank;
  CHECK(b.hip.x() == Approx(0.3));
  CHECK(b.hip.y() == Approx(1.0 - p.com_hat));
  CHECK(b.hat_top.y() == Approx(1.0 - p.com_hat + p.length_hat));
  for (int side = 0; side < 2; ++side) {
    CHECK(b.knee[side].y() == Approx(1.0 - p.com_hat - p.length_thigh));
    CHECK(b.ankle[side].x() == Approx(0.3));
    CHECK(b.ankle[side].y() == Approx(y_ankle));
    // Neutral ankle: sole perpendicular to the shank, heel and toe on the sole.
    CHECK(b.heel[side].x() == Approx(0.3 - p.heel_offset));
    CHECK(b.heel[side].y() == Approx(y_ankle - p.foot_height));
    CHECK(b.toe[side].y() == Approx(y_ankle - p.foot_height));
    CHECK((b.toe[side] - b.ankle[side]).norm() == Approx(p.length_foot));
    CHECK((b.foot_com[side] - b.ankle[side]).norm() == Approx(p.com_foot));
    CHECK((b.thigh_com[side] - b.hip).norm() == Approx(p.com_thigh));
    CHECK((b.shank_com[side] - b.knee[side]).norm() == Approx(p.com_shank));
  }
}

TEST_CASE("sign conventions a gait lab would recognise", "[kinematics]") {
  const Model m;
  const Vec9 q0 = Vec9::Zero();
  const BodyPoints<double> b0 = body_points<double>(m, q0);
  auto with = [&](int i, double v) {
    Vec9 q = q0;
    q(i) = v;
    return body_points<double>(m, q);
  };
  // HAT tilt positive = forward lean: the top of the HAT moves forward (+x).
  CHECK(with(kTheta, 0.2).hat_top.x() > b0.hat_top.x() + 0.03);
  CHECK(with(kTheta, 0.2).hip.x() < b0.hip.x() - 0.03);  // about the HAT CoM
  // Hip flexion positive: the knee moves forward.
  CHECK(with(kHipLeft, 0.3).knee[kLeft].x() > 0.1);
  CHECK(with(kHipLeft, 0.3).knee[kRight].x() == Approx(0.0).margin(1e-15));
  // Knee flexion positive: the ankle moves backward and up.
  const auto bk = with(kKneeRight, 0.5);
  CHECK(bk.ankle[kRight].x() < -0.1);
  CHECK(bk.ankle[kRight].y() > b0.ankle[kRight].y());
  // Ankle dorsiflexion positive: the toe rises.
  CHECK(with(kAnkleLeft, 0.2).toe[kLeft].y() > b0.toe[kLeft].y() + 0.01);
  // ... and the heel drops.
  CHECK(with(kAnkleLeft, 0.2).heel[kLeft].y() < b0.heel[kLeft].y());
}

TEST_CASE("contact point velocities are the time derivative of their positions", "[kinematics]") {
  const Model m;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec18 x = test::random_state(rng);
    const Vec9 q = x.head<9>(), w = x.tail<9>();
    Eigen::Matrix<double, 4, 2> p0, v0, pp, pm, tmp;
    contact_points<double>(m, q, w, p0, v0);
    const double h = 1e-6;
    contact_points<double>(m, Vec9(q + h * w), w, pp, tmp);
    contact_points<double>(m, Vec9(q - h * w), w, pm, tmp);
    const Eigen::Matrix<double, 4, 2> fd = (pp - pm) / (2 * h);
    CHECK((fd - v0).cwiseAbs().maxCoeff() < 1e-8);
    // Same points as body_points.
    const BodyPoints<double> b = body_points<double>(m, q);
    CHECK((p0.row(kHeelLeft).transpose() - b.heel[kLeft]).norm() < 1e-14);
    CHECK((p0.row(kToeRight).transpose() - b.toe[kRight]).norm() < 1e-14);
  }
}
