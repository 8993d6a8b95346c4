// Bindings of the desired-gait machinery: Fourier series, joint references and gait files, the
// constraint model, its periodic orbit, the reference cycle x_r and the tracking law.
#include "common.hpp"

#include <cstring>

namespace flexgait_py {

namespace {

std::vector<double> times_of(const Array& t) {
  if (t.ndim() > 1) throw py::value_error("t must be a number or a 1-D array, got shape " + shape_of(t));
  return std::vector<double>(t.data(), t.data() + t.size());
}

// Evaluates f(t, q, qd, qdd) at each time into three (N, n) arrays (or (n,) for a scalar t).
template <class F> py::tuple eval_many(const Array& t, int n, F&& f, int first = 0) {
  const std::vector<double> ts = times_of(t);
  const bool scalar = t.ndim() == 0;
  const auto N = static_cast<py::ssize_t>(ts.size());
  Array q = scalar ? new_array({n}) : new_array({N, n}), qd = scalar ? new_array({n}) : new_array({N, n}),
        qdd = scalar ? new_array({n}) : new_array({N, n});
  double *pq = q.mutable_data(), *pqd = qd.mutable_data(), *pqdd = qdd.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < N; ++i) {
      Vec9 a = Vec9::Zero(), b = Vec9::Zero(), c = Vec9::Zero();
      f(ts[i], a, b, c);
      for (int k = 0; k < n; ++k) {
        pq[i * n + k] = a(first + k);
        pqd[i * n + k] = b(first + k);
        pqdd[i * n + k] = c(first + k);
      }
    }
  }
  return py::tuple(py::make_tuple(q, qd, qdd));
}

}  // namespace

void bind_gait(py::module_& mod) {
  py::class_<FourierSeries>(mod, "FourierSeries")
      .def(py::init([](double period, double a0, std::vector<double> a, std::vector<double> b) {
             FourierSeries f{period, a0, std::move(a), std::move(b)};
             f.validate();
             return f;
           }),
           py::arg("period"), py::arg("a0") = 0.0, py::arg("a") = std::vector<double>{}, py::arg("b") = std::vector<double>{})
      .def_readonly("period", &FourierSeries::period)
      .def_readonly("a0", &FourierSeries::a0)
      .def_readonly("a", &FourierSeries::a)
      .def_readonly("b", &FourierSeries::b)
      .def_property_readonly("order", &FourierSeries::order)
      .def("shifted", &FourierSeries::shifted, py::arg("dt"))
      .def("evaluate", [](const FourierSeries& f, const Array& t) {
        const std::vector<double> ts = times_of(t);
        Array y = new_array({static_cast<py::ssize_t>(ts.size())}), dy = new_array({static_cast<py::ssize_t>(ts.size())}),
              ddy = new_array({static_cast<py::ssize_t>(ts.size())});
        for (std::size_t i = 0; i < ts.size(); ++i) f.evaluate(ts[i], y.mutable_data()[i], dy.mutable_data()[i], ddy.mutable_data()[i]);
        if (t.ndim() == 0) return py::tuple(py::make_tuple(y.at(0), dy.at(0), ddy.at(0)));
        return py::tuple(py::make_tuple(y, dy, ddy));
      }, py::arg("t"));
  mod.def("fit_fourier", [](const Array& t, const Array& y, double period, int order) {
    return fit_fourier(times_of(t), times_of(y), period, order);
  }, py::arg("t"), py::arg("y"), py::arg("period"), py::arg("order") = 8);

  py::class_<JointReference>(mod, "JointReference")
      .def(py::init([](double period, std::vector<FourierSeries> joints, std::string name, std::string source) {
             JointReference r;
             r.period = period;
             if (joints.size() == 3) {
               r = JointReference::symmetric(joints[0], joints[1], joints[2]);
             } else if (joints.size() == 6) {
               for (int j = 0; j < 6; ++j) r.joint[j] = joints[j];
             } else {
               throw py::value_error("joints must be 3 series (ankle, knee, hip of the left limb) or 6 (left, then right)");
             }
             r.name = std::move(name);
             r.source = std::move(source);
             r.validate();
             return r;
           }),
           py::arg("period"), py::arg("joints"), py::arg("name") = "", py::arg("source") = "")
      .def_readonly("period", &JointReference::period)
      .def_readwrite("name", &JointReference::name)
      .def_readwrite("source", &JointReference::source)
      .def_property("hat_start",
          [](const JointReference& r) -> py::object {
            if (r.hat_start.empty()) return py::none();
            return py::cast(Eigen::Matrix<double, 6, 1>(r.hat_start.data()));
          },
          [](JointReference& r, const py::object& v) {
            r.hat_start.clear();
            if (v.is_none()) return;
            const Eigen::Matrix<double, 6, 1> h = vec<6>(array_arg(v, "hat_start"), "hat_start");
            detail::require_finite(h, "hat_start");
            r.hat_start.assign(h.data(), h.data() + 6);
          },
          "the constraint model's HAT state (theta, x, y, theta', x', y') at phase 0 on its orbit, or None")
      .def_property_readonly("joints", [](const JointReference& r) { return std::vector<FourierSeries>(r.joint, r.joint + 6); })
      .def("evaluate", [](const JointReference& r, const Array& t) {
        return eval_many(t, 6, [&](double ti, Vec9& a, Vec9& b, Vec9& c) { r.evaluate(ti, a, b, c); }, 3);
      }, py::arg("t"))
      .def("to_json", &gait_to_json)
      .def("save", [](const JointReference& r, const std::string& path) { save_gait(path, r); }, py::arg("path"))
      .def_static("from_json_text", &gait_from_json, py::arg("text"), py::arg("origin") = "<string>")
      .def_static("load", &load_gait, py::arg("path"))
      .def(py::pickle([](const JointReference& r) { return gait_to_json(r); },
                      [](const std::string& s) { return gait_from_json(s, "<pickle>"); }));
  mod.def("knee_bend_reference", &knee_bend_reference, py::arg("model"), py::arg("period") = kPaperPeriod,
          py::arg("mean_knee") = 0.35, py::arg("amplitude") = 0.15, py::arg("order") = 8);

  py::class_<ConstraintModelLaw>(mod, "ConstraintModelLaw")
      .def(py::init([](const Model& m, const JointReference& r, double kp, double kd) {
             ConstraintModelLaw law(m, r);
             law.kp = kp;
             law.kd = kd;
             law.validate();
             return law;
           }),
           py::arg("model"), py::arg("reference"), py::arg("kp") = ConstraintModelLaw::kDefaultKp,
           py::arg("kd") = ConstraintModelLaw::kDefaultKd, py::keep_alive<1, 2>(), py::keep_alive<1, 3>())
      .def_property_readonly("period", &ConstraintModelLaw::period, "the reference's period T [s]");
  bind_law<ConstraintModelLaw>(mod);

  py::class_<PeriodicOrbit>(mod, "PeriodicOrbit")
      .def_readonly("x0", &PeriodicOrbit::x0)
      .def_readonly("stride", &PeriodicOrbit::stride)
      .def_readonly("speed", &PeriodicOrbit::speed)
      .def_readonly("residual", &PeriodicOrbit::residual)
      .def_readonly("newton_iterations", &PeriodicOrbit::newton_iterations)
      .def_readonly("converged", &PeriodicOrbit::converged)
      .def_readonly("message", &PeriodicOrbit::message)
      .def_readonly("monodromy", &PeriodicOrbit::monodromy)
      .def_readonly("multipliers", &PeriodicOrbit::multipliers)
      .def("__repr__", [](const PeriodicOrbit& o) { return "PeriodicOrbit(" + o.message + ")"; });
  mod.def("default_hat_guess", &default_hat_guess, py::arg("model"), py::arg("reference"), py::arg("speed") = 0.0);
  mod.def("constraint_orbit", [](const Model& m, const JointReference& r, const py::object& hat_guess, const OrbitOptions& opt) {
    OrbitOptions o = opt;
    o.interrupt = python_interrupt();
    if (hat_guess.is_none()) {
      py::gil_scoped_release release;
      return constraint_orbit(m, r, o);
    }
    const Eigen::Matrix<double, 6, 1> g = vec<6>(py::cast<Array>(hat_guess), "hat_guess");
    py::gil_scoped_release release;
    return constraint_orbit(m, r, g, o);
  }, py::arg("model"), py::arg("reference"), py::arg("hat_guess"), py::arg("options"));

  py::class_<ReferenceCycle>(mod, "ReferenceCycle")
      .def_readonly("joints", &ReferenceCycle::joints)
      .def_readonly("period", &ReferenceCycle::period)
      .def_readonly("speed", &ReferenceCycle::speed)
      .def_readonly("x_start", &ReferenceCycle::x_start)
      .def_property_readonly("samples", [](const ReferenceCycle& c) { return c.theta.intervals(); })
      .def_property_readonly("feedforward_table_error", [](const ReferenceCycle& c) -> py::object {
        if (!c.feedforward_table) return py::none();
        const FeedforwardTable& t = *c.feedforward_table;
        return py::dict(py::arg("q") = t.max_error[0], py::arg("qd") = t.max_error[1], py::arg("u_ff") = t.max_error[2],
                        py::arg("relative") = t.max_relative_error);
      }, "the feed-forward table's largest error against the direct evaluation (rad, rad/s, N m, relative), or None")
      .def_property_readonly("fit_residual", [](const ReferenceCycle& c) {
        return py::dict(py::arg("theta") = c.fit_residual[0], py::arg("x") = c.fit_residual[1], py::arg("y") = c.fit_residual[2]);
      })
      .def("evaluate", [](const ReferenceCycle& c, const Array& t) {
        return eval_many(t, 9, [&](double ti, Vec9& a, Vec9& b, Vec9& d) { c.evaluate(ti, a, b, d); });
      }, py::arg("t"))
      .def("state", [](const ReferenceCycle& c, const Array& t, double phi0) {
        const py::tuple r = eval_many(t, 9, [&](double ti, Vec9& a, Vec9& b, Vec9&) {
          const Vec18 x = c.state(ti, phi0);
          a = x.head<9>();
          b = x.tail<9>();
        });
        return py::object(py::module_::import("numpy").attr("concatenate")(py::make_tuple(r[0], r[1]), -1));
      }, py::arg("t"), py::arg("phi0") = 0.0)
      .def("feedforward", [](const ReferenceCycle& c, const Model& m, const Array& t) {
        const py::tuple r = eval_many(t, 9, [&](double ti, Vec9& a, Vec9&, Vec9&) { a = feedforward(m, c, ti); });
        return py::object(r[0]);
      }, py::arg("model"), py::arg("t"))
      .def(py::pickle(
          [](const ReferenceCycle& c) {
            auto table = [](const PeriodicTable& p) { return py::make_tuple(p.period, p.y, p.dy, p.ddy, p.dddy); };
            // The feed-forward table travels too (5.9 MB for 4096 knots): a worker process would
            // otherwise run TrackingLaw's direct evaluation, 3.6x slower per walking step.
            py::object ff = py::none();
            if (const FeedforwardTable* f = c.feedforward_table.get()) {
              const py::bytes coeffs(reinterpret_cast<const char*>(f->coeffs.data()),
                                     f->coeffs.size() * sizeof(FeedforwardTable::Coeffs));
              ff = py::make_tuple(f->period, f->pieces, f->piece_length, coeffs, parameters_to_json(f->parameters),
                                  py::make_tuple(f->max_error[0], f->max_error[1], f->max_error[2]),
                                  f->max_relative_error);
            }
            return py::make_tuple(gait_to_json(c.joints), c.period, c.speed, c.x_start,
                                  py::make_tuple(c.fit_residual[0], c.fit_residual[1], c.fit_residual[2]), table(c.theta),
                                  table(c.y), table(c.x_wave), ff);
          },
          [](const py::tuple& s) {
            if (s.size() != 9) throw py::value_error("ReferenceCycle: bad pickle state");
            ReferenceCycle c;
            c.joints = gait_from_json(s[0].cast<std::string>(), "<pickle>");
            c.period = s[1].cast<double>();
            c.speed = s[2].cast<double>();
            c.x_start = s[3].cast<double>();
            const py::tuple res = s[4].cast<py::tuple>();
            for (int k = 0; k < 3; ++k) c.fit_residual[k] = res[k].cast<double>();
            PeriodicTable* tab[3] = {&c.theta, &c.y, &c.x_wave};
            for (int k = 0; k < 3; ++k) {
              const py::tuple t = s[5 + k].cast<py::tuple>();
              tab[k]->period = t[0].cast<double>();
              tab[k]->y = t[1].cast<std::vector<double>>();
              tab[k]->dy = t[2].cast<std::vector<double>>();
              tab[k]->ddy = t[3].cast<std::vector<double>>();
              tab[k]->dddy = t[4].cast<std::vector<double>>();
            }
            if (!s[8].is_none()) {
              const py::tuple t = s[8].cast<py::tuple>();
              auto f = std::make_shared<FeedforwardTable>();
              f->period = t[0].cast<double>();
              f->pieces = t[1].cast<int>();
              f->piece_length = t[2].cast<double>();
              const std::string bytes = t[3].cast<std::string>();
              if (f->pieces < 1 || bytes.size() != static_cast<std::size_t>(f->pieces) * sizeof(FeedforwardTable::Coeffs))
                throw py::value_error("ReferenceCycle: bad pickle state (feed-forward table)");
              f->coeffs.resize(static_cast<std::size_t>(f->pieces));
              std::memcpy(f->coeffs.data(), bytes.data(), bytes.size());
              f->parameters = parameters_from_json(t[4].cast<std::string>(), "<pickle>");
              const py::tuple e = t[5].cast<py::tuple>();
              for (int k = 0; k < 3; ++k) f->max_error[k] = e[k].cast<double>();
              f->max_relative_error = t[6].cast<double>();
              for (const auto& k : f->coeffs)
                if (!k.allFinite()) throw py::value_error("ReferenceCycle: bad pickle state (feed-forward table)");
              if (f->period != c.period || std::abs(f->pieces * f->piece_length - f->period) > 1e-9 * f->period)
                throw py::value_error("ReferenceCycle: bad pickle state (feed-forward table of another period)");
              c.feedforward_table = std::move(f);
            }
            c.validate();
            return c;
          }));
  mod.attr("REFERENCE_SAMPLES") = kReferenceSamples;
  mod.attr("GAIT_FORMAT_VERSION") = kGaitFormatVersion;
  mod.def("reference_cycle", [](const Model& m, const JointReference& r, const PeriodicOrbit& o, int samples,
                                const OrbitOptions& opt) {
    OrbitOptions with_interrupt = opt;
    with_interrupt.interrupt = python_interrupt();
    py::gil_scoped_release release;
    return reference_cycle(m, r, o, samples, with_interrupt);
  }, py::arg("model"), py::arg("reference"), py::arg("orbit"), py::arg("samples"), py::arg("options"));

  py::class_<TrackingLaw>(mod, "TrackingLaw")
      .def(py::init([](const Model& m, const ReferenceCycle& c, const py::object& P, const py::object& D, double phi0,
                       const py::object& table) {
             TrackingLaw law = TrackingLaw::from_diagonals(m, c, gains_arg(P, "P"), gains_arg(D, "D"), phi0);
             if (!table.is_none() && !py::isinstance<py::bool_>(table))
               throw py::type_error("TrackingLaw: table must be True, False or None, got " +
                                    py::repr(table).cast<std::string>());
             if (table.is_none()) return law;  // the table when the cycle has one
             if (!table.cast<bool>()) {
               law.use_direct();
             } else if (!law.tabulated()) {
               throw py::value_error("TrackingLaw: table=True but the cycle has no feed-forward table for this model");
             }
             return law;
           }),
           py::arg("model"), py::arg("cycle"), py::arg("P"), py::arg("D"), py::arg("phi0") = 0.0, py::kw_only(),
           py::arg("table") = py::none(), py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           "U = U_ff(t + T phi0) + P (qbar - q) + D (qbar' - omega), eq. (2.6)-(2.7), HAT rows 0. The time-only part "
           "is read from the cycle's feed-forward table when it has one for this model (table=None, the default; "
           "reference_cycle builds it): 3.6x cheaper per walking step, U_ff within 7e-11 of its largest value of the "
           "direct evaluation (docs/model.md). table=True requires the table, table=False evaluates the series and "
           "the inverse dynamics at every call.")
      .def_property_readonly("tabulated", &TrackingLaw::tabulated, "True when the time-only part is read from the table")
      .def_readonly("P", &TrackingLaw::P)
      .def_readonly("D", &TrackingLaw::D)
      .def_readonly("phi0", &TrackingLaw::phi0)
      .def_property_readonly("period", &TrackingLaw::period, "the cycle's period T [s]");
  bind_law<TrackingLaw>(mod);
}

}  // namespace flexgait_py
