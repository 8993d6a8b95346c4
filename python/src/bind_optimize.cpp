// Exact derivatives for flexgait.optimize: the inverse dynamics U = J qdd + B + K + G of eq. (2.6)
// and the contact forces and contact-point kinematics, each with its Jacobian by forward-mode
// automatic differentiation of the same templated code the simulator runs (no second,
// hand-derived model), vectorised over the collocation samples with the GIL released.
#include "common.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace flexgait_py {

namespace {

constexpr int kNid = 3 * kNq;  // derivatives of U in (q, omega, qdd)
constexpr int kNct = 2 * kNq;  // derivatives of contact quantities in (q, omega)
using IdScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNid, 1>>;
using CtScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNct, 1>>;

py::ssize_t same_batch(const Array& q, const Array& w, const Array* a) {
  if (!(q.ndim() == 2 && q.shape(1) == kNq))
    throw py::value_error("q must have shape (N, 9), got " + shape_of(q));
  const py::ssize_t n = q.shape(0);
  if (!(w.ndim() == 2 && w.shape(0) == n && w.shape(1) == kNq))
    throw py::value_error("omega must have the shape of q, (" + std::to_string(n) + ", 9), got " + shape_of(w));
  if (a && !(a->ndim() == 2 && a->shape(0) == n && a->shape(1) == kNq))
    throw py::value_error("qdd must have the shape of q, (" + std::to_string(n) + ", 9), got " + shape_of(*a));
  return n;
}

}  // namespace

void bind_optimize(py::module_& mod) {
  mod.def("inverse_dynamics_jacobian", [](const Model& m, const Array& q, const Array& w, const Array& qdd) {
    const py::ssize_t n = same_batch(q, w, &qdd);
    Array U = new_array({n, kNq}), dU = new_array({n, kNq, kNid});
    double* u = U.mutable_data();
    double* du = dU.mutable_data();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < n; ++i) {
        Vector9<IdScalar> qa, wa, aa;
        for (int j = 0; j < kNq; ++j) {
          qa(j) = IdScalar(q.data()[kNq * i + j], kNid, j);
          wa(j) = IdScalar(w.data()[kNq * i + j], kNid, kNq + j);
          aa(j) = IdScalar(qdd.data()[kNq * i + j], kNid, 2 * kNq + j);
        }
        const Vector9<IdScalar> Ua = inverse_dynamics<IdScalar>(m, qa, wa, aa);
        for (int r = 0; r < kNq; ++r) {
          u[kNq * i + r] = Ua(r).value();
          const auto& d = Ua(r).derivatives();
          for (int c = 0; c < kNid; ++c) du[(kNq * i + r) * kNid + c] = d.size() ? d(c) : 0.0;
        }
      }
    }
    return py::make_tuple(U, dU);
  }, py::arg("model"), py::arg("q"), py::arg("omega"), py::arg("qdd"),
     "U = J qdd + B + K + G (eq. 2.6) at N samples, shape (N, 9), and its exact Jacobian in (q, omega, qdd), "
     "shape (N, 9, 27), by forward-mode AD of the templated inverse dynamics.");

  mod.def("contact_jacobian", [](const Model& m, const Array& q, const Array& w) {
    const py::ssize_t n = same_batch(q, w, nullptr);
    Array F = new_array({n, kNumContacts, 2}), dF = new_array({n, kNumContacts, 2, kNct});
    Array P = new_array({n, kNumContacts, 2}), dP = new_array({n, kNumContacts, 2, kNct});
    Array V = new_array({n, kNumContacts, 2}), dV = new_array({n, kNumContacts, 2, kNct});
    Array* vals[3] = {&F, &P, &V};
    Array* ders[3] = {&dF, &dP, &dV};
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < n; ++i) {
        Vector9<CtScalar> qa, wa;
        for (int j = 0; j < kNq; ++j) {
          qa(j) = CtScalar(q.data()[kNq * i + j], kNct, j);
          wa(j) = CtScalar(w.data()[kNq * i + j], kNct, kNq + j);
        }
        Eigen::Matrix<CtScalar, kNumContacts, 2> out[3];
        out[0] = contact_forces<CtScalar>(m, qa, wa);
        contact_points<CtScalar>(m, qa, wa, out[1], out[2]);
        for (int k = 0; k < 3; ++k) {
          double* v = vals[k]->mutable_data();
          double* d = ders[k]->mutable_data();
          for (int c = 0; c < kNumContacts; ++c)
            for (int a = 0; a < 2; ++a) {
              const py::ssize_t idx = (i * kNumContacts + c) * 2 + a;
              v[idx] = out[k](c, a).value();
              const auto& g = out[k](c, a).derivatives();
              for (int s = 0; s < kNct; ++s) d[idx * kNct + s] = g.size() ? g(s) : 0.0;
            }
        }
      }
    }
    return py::make_tuple(F, dF, P, dP, V, dV);
  }, py::arg("model"), py::arg("q"), py::arg("omega"),
     "Contact forces (N, 4, 2), positions and velocities of the contact points (N, 4, 2), each with its exact "
     "Jacobian in (q, omega), shape (N, 4, 2, 18), by forward-mode AD.");
}

}  // namespace flexgait_py
