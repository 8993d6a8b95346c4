#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

using namespace flexgait;

namespace {

// Parameters with gravity and/or contact switched off (contact off: stiffness is kept positive
// but the body is far above the ground).
Model free_model(bool gravity_on) {
  Parameters p;
  p.gravity = gravity_on ? 9.8 : 0.0;
  return Model(p);
}

double kinetic_energy(const Model& m, const Vec18& x) {
  const Vec9 q = x.head<9>(), w = x.tail<9>();
  return 0.5 * w.dot(mass_matrix<double>(m, q) * w);
}

double potential_energy(const Model& m, const Vec18& x) {
  const Vec9 q = x.head<9>();
  return m.total_mass() * m.parameters().gravity * center_of_mass<double>(m, q).y();
}

Vec2 momentum(const Model& m, const Vec18& x) {
  // Linear momentum = total mass times CoM velocity; CoM velocity by exact AD of the CoM.
  Vector9<ADScalar> qa;
  for (int i = 0; i < 9; ++i) qa(i) = ADScalar(x(i), kNx, i);
  const Vector2<ADScalar> c = center_of_mass<ADScalar>(m, qa);
  return m.total_mass() * Vec2(c.x().derivatives().head<9>().dot(x.tail<9>()), c.y().derivatives().head<9>().dot(x.tail<9>()));
}

Vec18 rk4_step(const Model& m, const Vec18& x, double h) {
  const Vec9 U = Vec9::Zero();
  const Vec18 k1 = state_derivative<double>(m, x, U);
  const Vec18 k2 = state_derivative<double>(m, Vec18(x + 0.5 * h * k1), U);
  const Vec18 k3 = state_derivative<double>(m, Vec18(x + 0.5 * h * k2), U);
  const Vec18 k4 = state_derivative<double>(m, Vec18(x + h * k3), U);
  return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

}  // namespace

TEST_CASE("J(q) is symmetric positive definite", "[dynamics]") {
  const Model m;
  std::mt19937 rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec18 x = test::random_state(rng);
    const Mat9 J = mass_matrix<double>(m, Vec9(x.head<9>()));
    CHECK((J - J.transpose()).cwiseAbs().maxCoeff() < 1e-13);
    Eigen::SelfAdjointEigenSolver<Mat9> es(J);
    CHECK(es.eigenvalues().minCoeff() > 1e-5);
    // J does not depend on x (translation invariance of the inertia).
    Vec9 q2 = x.head<9>();
    q2(kX) += 5.0;
    CHECK((mass_matrix<double>(m, q2) - J).cwiseAbs().maxCoeff() < 1e-13);
    // The 2x2 translational block is the total mass.
    CHECK(J(kX, kX) == Approx(m.total_mass()));
    CHECK(J(kY, kY) == Approx(m.total_mass()));
  }
}

TEST_CASE("inverse dynamics undoes forward dynamics, and J qdd + H = U", "[dynamics]") {
  const Model m;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int trial = 0; trial < 100; ++trial) {
    // Mix of airborne and in-contact states.
    const Vec18 x = (trial % 2) ? test::random_state(rng) : test::random_contact_state(m, rng);
    const Vec9 q = x.head<9>(), w = x.tail<9>();
    Vec9 U;
    for (int i = 0; i < 9; ++i) U(i) = u(rng);
    const Vec9 qdd = forward_dynamics<double>(m, q, w, U);
    const Vec9 U2 = inverse_dynamics<double>(m, q, w, qdd);
    const Vec9 H = coriolis<double>(m, q, w) + gravity<double>(m, q) + ground_reaction<double>(m, q, w);
    // Relative to the size of the terms that cancel (contact forces reach ~1e3 N).
    const double scale = 1.0 + U.norm() + H.norm();
    CHECK((U2 - U).norm() <= 1e-12 * scale);
    const Vec9 lhs = mass_matrix<double>(m, q) * qdd + H;
    CHECK((lhs - U).norm() <= 1e-12 * scale);
    const Vec18 f = state_derivative<double>(m, x, U);
    CHECK((f.head<9>() - w).norm() == 0.0);
    CHECK((f.tail<9>() - qdd).norm() <= 1e-12 * (1.0 + qdd.norm()));
  }
}

TEST_CASE("B and K agree with Lagrange's equations built from J and the potential", "[dynamics]") {
  // Independent of the closed forms in dynamics.hpp: dJ/dq and dV/dq by exact AD of mass_matrix
  // and of the centre of mass, then B_i = sum_jk (dJ_ij/dq_k - 1/2 dJ_jk/dq_i) w_j w_k.
  const Model m;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const Vec18 x = test::random_state(rng);
    const Vec9 q = x.head<9>(), w = x.tail<9>();
    Vector9<ADScalar> qa;
    for (int i = 0; i < 9; ++i) qa(i) = ADScalar(q(i), kNx, i);
    const Matrix9<ADScalar> Ja = mass_matrix<ADScalar>(m, qa);
    Vec9 B = Vec9::Zero();
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j)
        for (int k = 0; k < 9; ++k)
          B(i) += (Ja(i, j).derivatives()(k) - 0.5 * Ja(j, k).derivatives()(i)) * w(j) * w(k);
    const Vec9 B_model = coriolis<double>(m, q, w);
    CHECK((B - B_model).norm() <= 1e-10 * (1.0 + B.norm()));

    const ADScalar V = m.total_mass() * m.parameters().gravity * center_of_mass<ADScalar>(m, qa).y();
    const Vec9 K = V.derivatives().head<9>();
    CHECK((K - gravity<double>(m, q)).norm() <= 1e-10 * (1.0 + K.norm()));
  }
}

TEST_CASE("G is minus the sum of J_c^T F_c over the contact points", "[dynamics][contact]") {
  const Model m;
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    const Vec18 x = test::random_contact_state(m, rng);
    const Vec9 q = x.head<9>(), w = x.tail<9>();
    Vector9<ADScalar> qa;
    for (int i = 0; i < 9; ++i) qa(i) = ADScalar(q(i), kNx, i);
    Eigen::Matrix<ADScalar, 4, 2> pa, va;
    contact_points<ADScalar>(m, qa, w, pa, va);
    const ContactForces F = contact_forces<double>(m, q, w);
    Vec9 G = Vec9::Zero();
    for (int c = 0; c < 4; ++c)
      G -= pa(c, 0).derivatives().head<9>() * F(c, 0) + pa(c, 1).derivatives().head<9>() * F(c, 1);
    const Vec9 G_model = ground_reaction<double>(m, q, w);
    CHECK(F.col(1).sum() > 100.0);  // really in contact
    CHECK((G - G_model).norm() <= 1e-10 * (1.0 + G.norm()));
  }
}

TEST_CASE("free flight: energy and horizontal momentum are conserved", "[dynamics]") {
  std::mt19937 rng(5);
  for (int gravity_on = 0; gravity_on < 2; ++gravity_on) {
    const Model m = free_model(gravity_on == 1);
    Vec18 x = test::random_state(rng);
    x(kY) = 100.0;  // far above the ground: no contact
    const double E0 = kinetic_energy(m, x) + potential_energy(m, x);
    const Vec2 p0 = momentum(m, x);
    const double h = 1e-4;
    double max_dE = 0.0, max_dpx = 0.0, max_dpy = 0.0;
    for (int step = 0; step < 5000; ++step) {  // 0.5 s of tumbling
      x = rk4_step(m, x, h);
      max_dE = std::max(max_dE, std::abs(kinetic_energy(m, x) + potential_energy(m, x) - E0));
      const Vec2 p = momentum(m, x);
      max_dpx = std::max(max_dpx, std::abs(p.x() - p0.x()));
      max_dpy = std::max(max_dpy, std::abs(p.y() - (p0.y() - m.total_mass() * m.parameters().gravity * (step + 1) * h)));
    }
    INFO("gravity " << gravity_on << " E0 " << E0 << " max |dE| " << max_dE << " max |dpx| " << max_dpx);
    CHECK(E0 > 10.0);
    CHECK(max_dE < 1e-6 * E0);
    CHECK(max_dpx < 1e-8 * (1.0 + std::abs(p0.x())));
    CHECK(max_dpy < 1e-8 * (1.0 + std::abs(p0.y())));
  }
}
