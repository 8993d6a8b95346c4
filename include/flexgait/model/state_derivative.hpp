// The state equation dx/dt = f(x, t) of eq. (2.9)-(2.10) and its exact Jacobian (eq. 3.2)
// by forward-mode automatic differentiation of the templated dynamics.
#pragma once

#include "flexgait/model/dynamics.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace flexgait {

// Scalar carrying the derivative with respect to the 18 states.
using ADScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;

// f(x, U) = (omega, J^-1 (U - H)): the state derivative for a given generalized force U.
// What an integrator watches at each evaluation of f, for free: the contact forces (a point is
// in contact exactly when its Fy > 0) and the heights of the hip and knees (falls).
struct Monitor {
  Vec2 force[kNumContacts];
  double hip_y;
  double knee_y[2];
};

namespace detail {
template <class S, class Dx, class Du>
Vector18<S> state_derivative_unchecked(const Model& model, const Eigen::MatrixBase<Dx>& x, const Eigen::MatrixBase<Du>& U,
                                       Monitor* monitor = nullptr) {
  const auto q = x.template head<kNq>();
  const auto w = x.template tail<kNq>();
  const ChainState<S> cs = chain_state<S>(model, q, w);
  S rhs[9], zdd[9];
  Vector2<S> force[kNumContacts];
  detail::chain_rhs<S>(model, cs, U, rhs, force);
  if constexpr (std::is_same_v<S, double>) {
    if (monitor) {
      const auto& p = model.parameters();
      for (int i = 0; i < kNumContacts; ++i) monitor->force[i] = force[i];
      monitor->hip_y = cs.z[1] - p.com_hat * cs.c[2];
      for (int side = 0; side < 2; ++side)
        monitor->knee_y[side] = monitor->hip_y - p.length_thigh * cs.c[chain::leg(side, 0)];
    }
  }
  detail::chain_solve(detail::chain_mass(model, cs), rhs, zdd);
  Vector18<S> xd;
  xd.template head<kNq>() = w.template cast<S>();
  xd.template tail<kNq>() = chain_acc_to_q<S>(zdd);
  return xd;
}
}  // namespace detail

template <class S, class Dx, class Du>
Vector18<S> state_derivative(const Model& model, const Eigen::MatrixBase<Dx>& x, const Eigen::MatrixBase<Du>& U) {
  detail::require_finite(x, "state x", detail::state_name);
  detail::require_finite(U, "U", coordinate_name);
  return detail::state_derivative_unchecked<S>(model, x, U);
}

namespace detail {
template <class Law, class = void> struct law_has_model : std::false_type {};
template <class Law>
struct law_has_model<Law, std::void_t<decltype(std::declval<const Law&>().model)>> : std::true_type {};

// A law that holds the model it was built for (TrackingLaw, ConstraintModelLaw) must be run on
// that model, or on one with the same parameters.
template <class Law> void require_same_model(const Model& model, const Law& law) {
  if constexpr (law_has_model<Law>::value) {
    if (law.model != &model && !(law.model->parameters() == model.parameters()))
      throw std::invalid_argument("law was built for another model (different parameters) than the model argument");
  }
}
}  // namespace detail

// A torque law is any type with
//   template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const;
// templated on the scalar so that its derivative in x enters the exact Jacobian.
template <class S, class Law, class Dx>
Vector18<S> rhs(const Model& model, const Law& law, const Eigen::MatrixBase<Dx>& x, double t) {
  detail::require_finite(x, "state x", detail::state_name);
  detail::require_finite_value(t, "t");
  detail::require_same_model(model, law);
  const Vector9<S> U = law.template torque<S>(x, t);
  detail::require_finite(U, "U (from the torque law)", coordinate_name);
  return detail::state_derivative_unchecked<S>(model, x, U);
}

namespace detail {
inline Vector18<ADScalar> seed_state(const Vec18& x) {
  Vector18<ADScalar> xa;
  for (int i = 0; i < kNx; ++i) xa(i) = ADScalar(x(i), kNx, i);
  return xa;
}
inline Mat18 extract_jacobian(const Vector18<ADScalar>& fa, Vec18* f) {
  Mat18 J;
  for (int i = 0; i < kNx; ++i) {
    J.row(i) = fa(i).derivatives().transpose();
    if (f) (*f)(i) = fa(i).value();
  }
  return J;
}
}  // namespace detail

// df/dx of f(x, t) = state_derivative(x, law(x, t)), exact; optionally also f.
template <class Law>
Mat18 rhs_jacobian(const Model& model, const Law& law, const Vec18& x, double t, Vec18* f = nullptr) {
  detail::require_finite(x, "state x", detail::state_name);
  const Vector18<ADScalar> xa = detail::seed_state(x);
  return detail::extract_jacobian(rhs<ADScalar>(model, law, xa, t), f);
}

// df/dx for a generalized force U(x) whose value and Jacobian dU/dx (9x18) are given;
// dU_dx = 0 holds U fixed.
inline Mat18 state_jacobian(const Model& model, const Vec18& x, const Vec9& U, const Mat9x18& dU_dx,
                            Vec18* f = nullptr) {
  detail::require_finite(x, "state x", detail::state_name);
  detail::require_finite(U, "U", coordinate_name);
  detail::require_finite(dU_dx.reshaped(), "dU_dx");
  const Vector18<ADScalar> xa = detail::seed_state(x);
  Vector9<ADScalar> Ua;
  for (int i = 0; i < kNq; ++i) Ua(i) = ADScalar(U(i), dU_dx.row(i).transpose());
  return detail::extract_jacobian(state_derivative<ADScalar>(model, xa, Ua), f);
}

}  // namespace flexgait
