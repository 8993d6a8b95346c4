// A torque law written in Python: U = torque(q, omega, t), optionally with its Jacobian
// jacobian(q, omega, t) -> dU/dx (9, 18); without one, central differences of torque. For
// prototyping: every evaluation takes the GIL and calls into Python (about 10 µs), so a run
// is two orders of magnitude slower than with a C++ law.
#pragma once

#include "common.hpp"

namespace flexgait_py {

struct PythonLaw {
  py::object torque_fn;
  py::object jacobian_fn;  // None: central differences of torque_fn
  double cycle_period = 0.0;
  static constexpr double kFdStep = 1e-7;  // relative central-difference step of the Jacobian

  double period() const { return cycle_period; }

  Vec9 call(const Vec18& x, double t) const {
    py::gil_scoped_acquire gil;
    const Vec9 q = x.head<kNq>(), w = x.tail<kNq>();
    py::object out = torque_fn(q, w, t);
    Array a = py::cast<Array>(out);
    if (!(a.ndim() == 1 && a.shape(0) == kNq))
      throw py::value_error("PythonLaw: torque(q, omega, t) must return shape (9,), got " + shape_of(a));
    const Vec9 U = Eigen::Map<const Vec9>(a.data());
    detail::require_finite(U, "PythonLaw: torque(q, omega, t)", coordinate_name);
    return U;
  }

  Mat9x18 jacobian(const Vec18& x, double t) const {
    if (!jacobian_fn.is_none()) {
      py::gil_scoped_acquire gil;
      const Vec9 q = x.head<kNq>(), w = x.tail<kNq>();
      Array a = py::cast<Array>(jacobian_fn(q, w, t));
      if (!(a.ndim() == 2 && a.shape(0) == kNq && a.shape(1) == kNx))
        throw py::value_error("PythonLaw: jacobian(q, omega, t) must return shape (9, 18), got " + shape_of(a));
      const Mat9x18 J = Eigen::Map<const Eigen::Matrix<double, 9, 18, Eigen::RowMajor>>(a.data());
      detail::require_finite(J.reshaped(), "PythonLaw: jacobian(q, omega, t)");
      return J;
    }
    Mat9x18 J;
    for (int j = 0; j < kNx; ++j) {
      const double h = kFdStep * (1.0 + std::abs(x(j)));
      Vec18 xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      J.col(j) = (call(xp, t) - call(xm, t)) / (2 * h);
    }
    return J;
  }

  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    Vec18 xv;
    for (int i = 0; i < kNx; ++i) xv(i) = detail::value_of(x(i));
    const Vec9 U = call(xv, t);
    if constexpr (std::is_same_v<S, double>) {
      return U;
    } else {
      // dU/dseed = dU/dx dx/dseed: the chain rule through the law's Jacobian.
      const Mat9x18 J = jacobian(xv, t);
      Vector9<S> Ua;
      for (int i = 0; i < kNq; ++i) {
        typename S::DerType d = S::DerType::Zero(x(0).derivatives().size());
        for (int j = 0; j < kNx; ++j) d += J(i, j) * x(j).derivatives();
        Ua(i) = S(U(i), d);
      }
      return Ua;
    }
  }
};

}  // namespace flexgait_py
