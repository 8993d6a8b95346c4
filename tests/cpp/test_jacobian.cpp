#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <Eigen/LU>

using namespace flexgait;

namespace {

Mat18 central_difference(const Model& m, const PDControl& law, const Vec18& x, double h) {
  Mat18 J;
  for (int j = 0; j < kNx; ++j) {
    Vec18 xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    J.col(j) = (rhs<double>(m, law, xp, 0.0) - rhs<double>(m, law, xm, 0.0)) / (2 * h);
  }
  return J;
}

PDControl stiff_pd(const Vec18& x) {
  PDControl law(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10});
  law.u_ff << 0, 0, 0, 5, -3, 2, -4, 1, 6;
  return law;
}

void check_against_fd(const Model& m, const Vec18& x) {
  const PDControl law = stiff_pd(x);
  Vec18 f;
  const Mat18 J = rhs_jacobian(m, law, x, 0.0, &f);
  CHECK((f - rhs<double>(m, law, x, 0.0)).norm() == 0.0);
  const Mat18 Jfd = central_difference(m, law, x, 1e-6);
  const double scale = Jfd.cwiseAbs().maxCoeff();
  INFO("max |J - J_fd| / max|J| = " << (J - Jfd).cwiseAbs().maxCoeff() / scale);
  CHECK((J - Jfd).cwiseAbs().maxCoeff() <= 1e-6 * scale);
  // Top half: d(omega)/dx = [0 I].
  CHECK((J.topLeftCorner<9, 9>()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((J.topRightCorner<9, 9>() - Mat9::Identity()).cwiseAbs().maxCoeff() == 0.0);
  // x does not enter f (translation invariance): its column is zero.
  CHECK(J.col(kX).cwiseAbs().maxCoeff() <= 1e-9 * scale);
}

}  // namespace

TEST_CASE("exact Jacobian agrees with central differences, out of contact", "[jacobian]") {
  const Model m;
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    Vec18 x = test::random_state(rng);
    x(kY) = 2.0;
    check_against_fd(m, x);
  }
}

TEST_CASE("exact Jacobian agrees with central differences, in contact", "[jacobian]") {
  const Model m;
  std::mt19937 rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec18 x = test::random_contact_state(m, rng, 0.004);
    check_against_fd(m, x);
  }
}

TEST_CASE("state_jacobian with a given dU/dx matches the PD law's own Jacobian", "[jacobian]") {
  const Model m;
  std::mt19937 rng(23);
  const Vec18 x = test::random_contact_state(m, rng);
  const PDControl law = stiff_pd(x);
  const Vec9 U = law.torque<double>(x, 0.0);
  Mat9x18 dU = Mat9x18::Zero();
  dU.leftCols<9>().diagonal() = -law.P;
  dU.rightCols<9>().diagonal() = -law.D;
  const Mat18 J1 = state_jacobian(m, x, U, dU);
  const Mat18 J2 = rhs_jacobian(m, law, x, 0.0);
  CHECK((J1 - J2).cwiseAbs().maxCoeff() <= 1e-12 * J2.cwiseAbs().maxCoeff());
  // Holding U fixed changes the joint rows by exactly J^-1 P and J^-1 D.
  const Mat18 J0 = state_jacobian(m, x, U, Mat9x18::Zero());
  const Mat9 Minv = mass_matrix<double>(m, Vec9(x.head<9>())).inverse();
  const Mat9 diffP = (J0 - J1).bottomLeftCorner<9, 9>();
  CHECK((diffP - Minv * law.P.asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff() <= 1e-9 * diffP.cwiseAbs().maxCoeff());
}
