// The constraint model (paper §2, after eq. 2.2): the six joints follow the reference exactly
// and the HAT (theta, x, y) moves only under gravity and the ground reaction, i.e. rows 1-3 of
// eq. (2.4) with U_HAT = 0 and the joint accelerations prescribed.
//
// It is simulated as the full 18-state model under the torque that realises exactly those
// accelerations (computed torque), so the simulation engine, its events and falls, serve it
// unchanged: started with its joints on the reference, the joints stay on it, and the HAT rows
// of U are zero. A stiff correction of the joint error (kp, kd) only removes integration drift.
#pragma once

#include "flexgait/gait/joint_reference.hpp"
#include "flexgait/model/dynamics.hpp"

#include <Eigen/LU>

namespace flexgait {

struct ConstraintModelLaw {
  const Model* model;
  const JointReference* reference;
  static constexpr double kDefaultKp = 1e4;  // 1/s^2: a correction 100 times faster than the gait
  static constexpr double kDefaultKd = 200;  // 1/s: critically damped with kDefaultKp
  double kp = kDefaultKp;  // joint-error correction (zero error: no effect)
  double kd = kDefaultKd;

  ConstraintModelLaw(const Model& m, const JointReference& r) : model(&m), reference(&r) {}

  double period() const { return reference->period; }

  // kp, kd finite and >= 0 (std::invalid_argument naming them).
  void validate() const {
    detail::require_nonnegative(kp, "kp");
    detail::require_nonnegative(kd, "kd");
  }

  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    Vec9 qr = Vec9::Zero(), qdr = Vec9::Zero(), qddr = Vec9::Zero();
    reference->evaluate(t, qr, qdr, qddr);
    const Vector9<S> q = x.template head<kNq>().template cast<S>();
    const Vector9<S> w = x.template tail<kNq>().template cast<S>();
    Vector9<S> qdd = Vector9<S>::Zero();
    for (int i = 3; i < kNq; ++i) qdd(i) = qddr(i) + kp * (qr(i) - q(i)) + kd * (qdr(i) - w(i));
    // U(qdd) = J qdd + H is affine in the HAT accelerations: pick them so that U_HAT = 0.
    const Vector9<S> r = inverse_dynamics<S>(*model, q, w, qdd);
    const Matrix9<S> J = mass_matrix<S>(*model, q);
    const Eigen::Matrix<S, 3, 3> Jbb = J.template topLeftCorner<3, 3>();
    const Eigen::Matrix<S, 3, 1> qdd_b = -(Jbb.inverse() * r.template head<3>());
    return r + J.template leftCols<3>() * qdd_b;
  }
};

}  // namespace flexgait
