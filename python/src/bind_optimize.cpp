// Exact derivatives for flexgait.optimize: the inverse dynamics U = J qdd + B + K + G of eq. (2.6)
// and the contact forces and contact-point kinematics, each with its Jacobian by forward-mode
// automatic differentiation of the same templated code the simulator runs (no second,
// hand-derived model), vectorised over the collocation samples with the GIL released.
#include "common.hpp"

#include "flexgait/floquet/sampled.hpp"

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
  mod.def("sampled_monodromies", [](const Model& m, double period, const Array& samples, const py::object& gains,
                                    const Array& directions, const std::vector<int>& coordinate, double step, int threads) {
    if (!(samples.ndim() == 2 && samples.shape(1) == 3 * kNq))
      throw py::value_error("samples must have shape (steps + 1, 27) (q, omega, qdd per row), got " + shape_of(samples));
    const py::ssize_t rows = samples.shape(0);
    MotionSamples s(rows, 3 * kNq);
    std::copy(samples.data(), samples.data() + rows * 3 * kNq, s.data());
    std::vector<GainSet> gs;
    for (const py::handle g : gains) {
      const py::tuple t = py::cast<py::tuple>(g);
      if (t.size() != 2) throw py::value_error("gains: each entry must be a pair (P, D)");
      gs.push_back({gains_arg(t[0], "P"), gains_arg(t[1], "D")});
    }
    if (!(directions.ndim() == 3 && directions.shape(1) == rows && directions.shape(2) == 3))
      throw py::value_error("directions must have shape (n, " + std::to_string(rows) + ", 3), got " + shape_of(directions));
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> dirs(static_cast<std::size_t>(directions.shape(0)));
    for (std::size_t j = 0; j < dirs.size(); ++j) {
      dirs[j].resize(rows, 3);
      const double* d = directions.data() + static_cast<py::ssize_t>(j) * rows * 3;
      for (py::ssize_t k = 0; k < rows; ++k)
        for (int c = 0; c < 3; ++c) dirs[j](k, c) = d[k * 3 + c];
    }
    std::vector<Mat18> out;
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      out = sampled_monodromies(m, period, s, gs, dirs, coordinate, step, threads, python_interrupt(), &interrupted);
    }
    if (interrupted) throw py::error_already_set();
    Array a = new_array({static_cast<py::ssize_t>(dirs.size()) + 1, static_cast<py::ssize_t>(gs.size()), kNx, kNx});
    double* o = a.mutable_data();
    for (const Mat18& phi : out)
      for (int i = 0; i < kNx; ++i)
        for (int j = 0; j < kNx; ++j) *o++ = phi(i, j);
    return a;
  }, py::arg("model"), py::arg("period"), py::arg("samples"), py::arg("gains"), py::arg("directions"),
     py::arg("coordinate"), py::arg("step") = 1e-6, py::arg("threads") = 0,
     "Monodromies, shape (1 + n, len(gains), 18, 18), of the motion sampled at t = k period / steps (samples: "
     "(steps + 1, 27), q, omega, qdd) under its own inverse dynamics as feed-forward plus PD gains (P, D) by the "
     "gain-affine fast path, and of the motion with coordinate[j] moved by step * directions[j] (columns: q, "
     "omega, qdd) for each j: finite-difference columns (flexgait.optimize's stability terms).");
  mod.def("sampled_grid_jet", [](const Model& m, double period, const Array& samples, double step, int threads) {
    if (!(samples.ndim() == 2 && samples.shape(1) == 3 * kNq))
      throw py::value_error("samples must have shape (steps + 1, 27) (q, omega, qdd per row), got " + shape_of(samples));
    const py::ssize_t rows = samples.shape(0);
    MotionSamples s(rows, 3 * kNq);
    std::copy(samples.data(), samples.data() + rows * 3 * kNq, s.data());
    SampledGridJet jet;
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      jet = sampled_grid_jet(m, period, s, step, threads, python_interrupt(), &interrupted);
    }
    if (interrupted) throw py::error_already_set();
    constexpr int kS = 3 * kNq;
    Array D0 = new_array({rows, kNx, kNx}), Ji = new_array({rows, kNq, kNq});
    Array dB = new_array({rows, kS, kNq, kNx}), dJ = new_array({rows, kS, kNq, kNq});
    double *o0 = D0.mutable_data(), *o1 = Ji.mutable_data(), *o2 = dB.mutable_data(), *o3 = dJ.mutable_data();
    for (py::ssize_t k = 0; k < rows; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      for (int r = 0; r < kNx; ++r)
        for (int c = 0; c < kNx; ++c) *o0++ = jet.grid.D0[i](r, c);
      for (int r = 0; r < kNq; ++r)
        for (int c = 0; c < kNq; ++c) *o1++ = jet.grid.J_inv[i](r, c);
      for (int b = 0; b < kS; ++b)
        for (int r = 0; r < kNq; ++r)
          for (int c = 0; c < kNx; ++c) *o2++ = jet.dB0[i](r, kNx * b + c);
      for (int b = 0; b < kS; ++b)
        for (int r = 0; r < kNq; ++r)
          for (int c = 0; c < kNq; ++c) *o3++ = jet.dJ_inv[i](r, kNq * b + c);
    }
    return py::make_tuple(D0, Ji, dB, dJ);
  }, py::arg("model"), py::arg("period"), py::arg("samples"), py::arg("step") = 1e-6, py::arg("threads") = 0,
     "The fast path's grid along the sampled motion (samples: (steps + 1, 27), q, omega, qdd) and its derivative "
     "in each sample's 27 values by forward differences of step: (D0 (N, 18, 18), J_inv (N, 9, 9), dB0 (N, 27, 9, "
     "18) the bottom rows of D0, dJ_inv (N, 27, 9, 9)); sample value c = 9 * (0 q, 1 omega, 2 qdd) + coordinate. "
     "What flexgait.optimize's adjoint stability gradient needs.");
  mod.def("multiplier_moduli", [](const Array& monodromies) {
    if (!(monodromies.ndim() >= 2 && monodromies.shape(monodromies.ndim() - 1) == kNx &&
          monodromies.shape(monodromies.ndim() - 2) == kNx))
      throw py::value_error("monodromies must have shape (..., 18, 18), got " + shape_of(monodromies));
    std::vector<py::ssize_t> shape(monodromies.shape(), monodromies.shape() + monodromies.ndim() - 1);
    shape.back() = kNx - 1;
    const py::ssize_t n = monodromies.size() / (kNx * kNx);
    Array a = new_array(shape);
    const double* in = monodromies.data();
    double* o = a.mutable_data();
    for (py::ssize_t k = 0; k < n; ++k) {
      const Mat18 phi = Eigen::Map<const Eigen::Matrix<double, kNx, kNx, Eigen::RowMajor>>(in + k * kNx * kNx);
      const Moduli17 mod17 = multiplier_moduli(phi);
      std::copy(mod17.data(), mod17.data() + kNx - 1, o + k * (kNx - 1));
    }
    return a;
  }, py::arg("monodromies"),
     "Moduli of the 17 multipliers other than the x translation's, decreasing, of each monodromy (..., 18, 18) -> "
     "(..., 17) (RuntimeError when a matrix's x column is not e_x or is not finite).");
}

}  // namespace flexgait_py
