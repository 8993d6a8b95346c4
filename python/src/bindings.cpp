// pybind11 bindings: a thin layer over the C++ core. Shapes are checked here so that a wrong
// array gets an error naming the argument; loops over batches release the GIL.
#include "common.hpp"
#include "python_law.hpp"

namespace flexgait_py {
namespace {

Parameters parameters_from_kwargs(const Parameters& base, const py::kwargs& kw) {
  Parameters p = base;
  for (auto item : kw) {
    const std::string name = py::cast<std::string>(item.first);
    p.get(name);  // an unknown name first (with the closest known one)
    p.set(name, number_arg(item.second, name));
  }
  p.validate();
  return p;
}

py::tuple event_state(const Event& e) { return py::make_tuple(e.t, static_cast<int>(e.kind), e.point, e.foot, e.cycle, e.detail); }

Event event_from(const py::tuple& t) {
  if (t.size() != 6) throw py::value_error("Event: bad pickle state");
  const int kind = t[1].cast<int>();
  if (kind < 0 || kind > static_cast<int>(EventKind::kFall)) throw py::value_error("Event: bad pickle state (kind)");
  return Event{t[0].cast<double>(), static_cast<EventKind>(kind), t[2].cast<int>(), t[3].cast<int>(), t[4].cast<int>(),
               t[5].cast<std::string>()};
}


py::dict body_points_dict(const Model& m, const Array& q_in) {
  const py::ssize_t n = batch_rows(q_in, 9, "q");
  const py::ssize_t rows = n == 0 ? 1 : n;
  const char* names[] = {"hat_com", "hip",        "hat_top",    "knee_left",       "knee_right",      "ankle_left",
                         "ankle_right", "heel_left", "heel_right", "toe_left",   "toe_right",       "thigh_com_left",
                         "thigh_com_right", "shank_com_left", "shank_com_right", "foot_com_left", "foot_com_right"};
  constexpr int kPoints = 17;
  std::vector<Array> out;
  std::vector<double*> ptr;
  for (int k = 0; k < kPoints; ++k) {
    out.push_back(n == 0 ? new_array({2}) : new_array({n, 2}));
    ptr.push_back(out.back().mutable_data());
  }
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < rows; ++i) {
      const BodyPoints<double> b = body_points<double>(m, row<9>(q_in, i));
      const Vec2 pts[kPoints] = {b.hat_com,      b.hip,           b.hat_top,      b.knee[0],     b.knee[1],
                                 b.ankle[0],     b.ankle[1],      b.heel[0],      b.heel[1],     b.toe[0],
                                 b.toe[1],       b.thigh_com[0],  b.thigh_com[1], b.shank_com[0], b.shank_com[1],
                                 b.foot_com[0],  b.foot_com[1]};
      for (int k = 0; k < kPoints; ++k) {
        ptr[k][2 * i] = pts[k].x();
        ptr[k][2 * i + 1] = pts[k].y();
      }
    }
  }
  py::dict d;
  for (int k = 0; k < kPoints; ++k) d[names[k]] = out[k];
  return d;
}


}  // namespace
}  // namespace flexgait_py

using namespace flexgait_py;

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "flexgait C++ core (see the flexgait package for documentation)";
  mod.attr("__version__") = kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileError& e) {
      PyErr_SetString(e.writing() ? PyExc_OSError : PyExc_FileNotFoundError, e.what());
    } catch (const Interrupted& e) {
      // python_interrupt() asked to stop: the signal handler's exception (KeyboardInterrupt)
      // is already set and is what the caller sees; no half-built object is returned.
      if (!PyErr_Occurred()) PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  mod.def("sundials_version", &sundials_version, "Version of the linked SUNDIALS (CVODE/CVODES).");

  py::class_<Parameters> params(mod, "Parameters");
  params.def(py::init([](const py::kwargs& kw) { return parameters_from_kwargs(Parameters{}, kw); }))
      .def("validate", &Parameters::validate)
      .def("get", &Parameters::get, py::arg("name"))
      .def("set", [](Parameters& p, const std::string& name, const py::handle& v) {
        p.get(name);  // an unknown name first (with the closest known one)
        p.set(name, number_arg(v, name));
      }, py::arg("name"), py::arg("value"))
      .def("replace", [](const Parameters& p, const py::kwargs& kw) { return parameters_from_kwargs(p, kw); })
      .def("to_json", &parameters_to_json)
      .def_static("from_json_text", &parameters_from_json, py::arg("text"), py::arg("origin") = "<string>")
      .def_static("load_json", &load_parameters, py::arg("path"))
      .def_static("from_values", &parameters_from_values, py::arg("values"), py::arg("origin") = "<values>")
      .def("__eq__", [](const Parameters& a, const Parameters& b) { return a == b; })
      .def(py::pickle([](const Parameters& p) { return parameters_to_json(p); },
                      [](const std::string& s) { return parameters_from_json(s); }));
#define FLEXGAIT_BIND_FIELD(name, def, unit, sym, rule, doc) \
  params.def_readwrite(#name, &Parameters::name, doc " [" unit "]");
  FLEXGAIT_PARAMETER_LIST(FLEXGAIT_BIND_FIELD)
#undef FLEXGAIT_BIND_FIELD

  mod.def("parameter_info", []() {
    py::list out;
    for (const auto& i : parameter_info()) {
      py::dict d;
      d["name"] = i.name;
      d["default"] = i.default_value;
      d["unit"] = i.unit;
      d["paper_symbol"] = i.paper_symbol;
      d["rule"] = i.rule;
      d["description"] = i.description;
      out.append(d);
    }
    return out;
  });

  py::class_<Model>(mod, "Model")
      .def(py::init([](const Parameters& p) { return Model(p); }), py::arg("parameters"))
      .def_property_readonly("parameters", &Model::parameters)
      .def_property_readonly("total_mass", &Model::total_mass)
      .def_property_readonly("body_weight", &Model::body_weight)
      .def_property_readonly("toe_forward", [](const Model& m) { return m.toe_forward_; })
      .def(py::pickle([](const Model& m) { return parameters_to_json(m.parameters()); },
                      [](const std::string& s) { return Model(parameters_from_json(s)); }));

  mod.def("mass_matrix", [](const Model& m, const Array& q) { return mass_matrix<double>(m, vec<9>(q, "q")); },
          py::arg("model"), py::arg("q"));
  mod.def("coriolis", [](const Model& m, const Array& q, const Array& w) {
    return coriolis<double>(m, vec<9>(q, "q"), vec<9>(w, "omega"));
  }, py::arg("model"), py::arg("q"), py::arg("omega"));
  mod.def("gravity", [](const Model& m, const Array& q) { return gravity<double>(m, vec<9>(q, "q")); },
          py::arg("model"), py::arg("q"));
  mod.def("ground_reaction", [](const Model& m, const Array& q, const Array& w) {
    return ground_reaction<double>(m, vec<9>(q, "q"), vec<9>(w, "omega"));
  }, py::arg("model"), py::arg("q"), py::arg("omega"));
  mod.def("forward_dynamics", [](const Model& m, const Array& q, const Array& w, const Array& U) {
    return forward_dynamics<double>(m, vec<9>(q, "q"), vec<9>(w, "omega"), vec<9>(U, "U"));
  }, py::arg("model"), py::arg("q"), py::arg("omega"), py::arg("U"));
  mod.def("inverse_dynamics", [](const Model& m, const Array& q, const Array& w, const Array& qdd) {
    return inverse_dynamics<double>(m, vec<9>(q, "q"), vec<9>(w, "omega"), vec<9>(qdd, "qdd"));
  }, py::arg("model"), py::arg("q"), py::arg("omega"), py::arg("qdd"));
  mod.def("center_of_mass", [](const Model& m, const Array& q) { return center_of_mass<double>(m, vec<9>(q, "q")); },
          py::arg("model"), py::arg("q"));
  mod.def("standing_state", [](const Model& m, const py::object& q) {
    return standing_state(m, q.is_none() ? Vec9(Vec9::Zero()) : vec<9>(array_arg(q, "q"), "q"));
  }, py::arg("model"), py::arg("q") = py::none());
  mod.def("standing_control", [](const Model& m, const Array& x, const py::object& P, const py::object& D) {
    const Vec9 p = gains_arg(P, "P"), d = gains_arg(D, "D");
    const JointGains gp{p(kAnkleLeft), p(kKneeLeft), p(kHipLeft)}, gd{d(kAnkleLeft), d(kKneeLeft), d(kHipLeft)};
    if (gain_diagonal(gp) != p || gain_diagonal(gd) != d)
      throw py::value_error("standing_control: P and D must be a number or (ankle, knee, hip), the same on both legs");
    return standing_control(m, vec<18>(x, "x"), gp, gd);
  }, py::arg("model"), py::arg("x"), py::arg("P") = 1500.0, py::arg("D") = 10.0);
  mod.def("body_points", &body_points_dict, py::arg("model"), py::arg("q"));

  mod.def("contact_points", [](const Model& m, const Array& q, const Array& w) {
    Eigen::Matrix<double, kNumContacts, 2> pos, vel;
    const Vec9 qv = vec<9>(q, "q"), wv = vec<9>(w, "omega");
    contact_points<double>(m, qv, wv, pos, vel);
    return py::make_tuple(pos, vel);
  }, py::arg("model"), py::arg("q"), py::arg("omega"));

  mod.def("contact_forces", [](const Model& m, const Array& q, const Array& w) {
    const py::ssize_t n = batch_rows(q, 9, "q");
    if (batch_rows(w, 9, "omega") != n) throw py::value_error("q and omega must have the same shape");
    const py::ssize_t rows = n == 0 ? 1 : n;
    Array out = n == 0 ? new_array({kNumContacts, 2}) : new_array({n, kNumContacts, 2});
    double* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < rows; ++i) {
        const ContactForces F = contact_forces<double>(m, row<9>(q, i), row<9>(w, i));
        for (int c = 0; c < kNumContacts; ++c) {
          o[2 * kNumContacts * i + 2 * c] = F(c, 0);
          o[2 * kNumContacts * i + 2 * c + 1] = F(c, 1);
        }
      }
    }
    return out;
  }, py::arg("model"), py::arg("q"), py::arg("omega"));

  mod.def("state_derivative", [](const Model& m, const Array& x, const Array& U) {
    const py::ssize_t n = batch_rows(x, 18, "x");
    if (batch_rows(U, 9, "U") != n) throw py::value_error("x and U must both be single or both batches of the same length");
    const py::ssize_t rows = n == 0 ? 1 : n;
    Array out = n == 0 ? new_array({18}) : new_array({n, 18});
    double* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < rows; ++i)
        Eigen::Map<Vec18>(o + 18 * i) = state_derivative<double>(m, row<18>(x, i), row<9>(U, i));
    }
    return out;
  }, py::arg("model"), py::arg("x"), py::arg("U"));

  mod.def("state_jacobian", [](const Model& m, const Array& x, const Array& U, const py::object& dU) {
    Mat9x18 dUdx = Mat9x18::Zero();
    if (!dU.is_none()) {
      Array a = array_arg(dU, "dU_dx");
      if (!(a.ndim() == 2 && a.shape(0) == 9 && a.shape(1) == 18))
        throw py::value_error("dU_dx must have shape (9, 18), got " + shape_of(a));
      dUdx = Eigen::Map<const Eigen::Matrix<double, 9, 18, Eigen::RowMajor>>(a.data());
    }
    return state_jacobian(m, vec<18>(x, "x"), vec<9>(U, "U"), dUdx);
  }, py::arg("model"), py::arg("x"), py::arg("U"), py::arg("dU_dx") = py::none());

  py::class_<PDControl>(mod, "PDControl")
      .def(py::init([](const Array& q_ref, const py::object& P, const py::object& D, const py::object& u_ff,
                       const py::object& omega_ref) {
             PDControl law;
             law.q_ref = vec<9>(q_ref, "q_ref");
             law.P = gains_arg(P, "P");
             law.D = gains_arg(D, "D");
             if (!u_ff.is_none()) law.u_ff = vec<9>(array_arg(u_ff, "u_ff"), "u_ff");
             if (!omega_ref.is_none()) law.omega_ref = vec<9>(array_arg(omega_ref, "omega_ref"), "omega_ref");
             law.validate();
             return law;
           }),
           py::arg("q_ref"), py::arg("P"), py::arg("D"), py::arg("u_ff") = py::none(), py::arg("omega_ref") = py::none())
      .def_readonly("q_ref", &PDControl::q_ref)
      .def_readonly("omega_ref", &PDControl::omega_ref)
      .def_readonly("u_ff", &PDControl::u_ff)
      .def_readonly("P", &PDControl::P)
      .def_readonly("D", &PDControl::D)
      .def("torque", [](const PDControl& law, const Array& x, double t) { return law_torque(law, x, t); },
           py::arg("x"), py::arg("t") = 0.0);

  py::class_<FallCriteria>(mod, "FallCriteria")
      .def(py::init([](double min_hat_height, double max_tilt, bool knee_or_hip_contact, bool enabled) {
             const FallCriteria c{min_hat_height, max_tilt, knee_or_hip_contact, enabled};
             c.validate();
             return c;
           }),
           py::arg("min_hat_height") = FallCriteria{}.min_hat_height, py::arg("max_tilt") = FallCriteria{}.max_tilt,
           py::arg("knee_or_hip_contact") = FallCriteria{}.knee_or_hip_contact, py::arg("enabled") = FallCriteria{}.enabled)
      .def_readwrite("min_hat_height", &FallCriteria::min_hat_height, "HAT CoM height below which the body has fallen [m]")
      .def_readwrite("max_tilt", &FallCriteria::max_tilt, "|theta| beyond which the body has fallen [rad]")
      .def_readwrite("knee_or_hip_contact", &FallCriteria::knee_or_hip_contact, "a knee or the hip at the ground is a fall")
      .def_readwrite("enabled", &FallCriteria::enabled)
      .def(py::pickle([](const FallCriteria& c) { return py::make_tuple(c.min_hat_height, c.max_tilt, c.knee_or_hip_contact, c.enabled); },
                      [](const py::tuple& t) {
                        return FallCriteria{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<bool>(), t[3].cast<bool>()};
                      }))
      .def("__repr__", [](const FallCriteria& c) {
        std::ostringstream s;
        s << "FallCriteria(min_hat_height=" << c.min_hat_height << ", max_tilt=" << c.max_tilt
          << ", knee_or_hip_contact=" << (c.knee_or_hip_contact ? "True" : "False") << ", enabled=" << (c.enabled ? "True" : "False") << ")";
        return s.str();
      });

  py::class_<Event>(mod, "Event")
      .def(py::pickle([](const Event& e) { return event_state(e); }, [](const py::tuple& t) { return event_from(t); }))
      .def_readonly("t", &Event::t, "time [s]")
      .def_property_readonly("kind", [](const Event& e) { return std::string(event_kind_name(e.kind)); })
      .def_property_readonly("point", [](const Event& e) { return e.point < 0 ? py::object(py::none()) : py::object(py::str(contact_name(e.point))); })
      .def_property_readonly("foot", [](const Event& e) {
        return e.foot < 0 ? py::object(py::none()) : py::object(py::str(e.foot == kLeft ? "left" : "right"));
      })
      .def_readonly("cycle", &Event::cycle, "gait-cycle index")
      .def_readonly("detail", &Event::detail)
      .def("__repr__", [](const Event& e) {
        std::ostringstream s;
        s << "Event(t=" << e.t << ", kind='" << event_kind_name(e.kind) << "'";
        if (e.point >= 0) s << ", point='" << contact_name(e.point) << "'";
        s << ", cycle=" << e.cycle;
        if (!e.detail.empty()) s << ", detail='" << e.detail << "'";
        s << ")";
        return s.str();
      });

  py::class_<SimulationResult>(mod, "SimulationResult")
      .def_property_readonly("t", [](const SimulationResult& r) {
        Array a = new_array({static_cast<py::ssize_t>(r.t.size())});
        std::copy(r.t.begin(), r.t.end(), a.mutable_data());
        return a;
      }, "sample times [s], shape (N,)")
      .def_property_readonly("x", [](const SimulationResult& r) {
        Array a = new_array({static_cast<py::ssize_t>(r.x.size()), 18});
        for (std::size_t i = 0; i < r.x.size(); ++i) Eigen::Map<Vec18>(a.mutable_data() + 18 * i) = r.x[i];
        return a;
      }, "sampled states, shape (N, 18)")
      .def_readonly("events", &SimulationResult::events)
      .def_readonly("t_final", &SimulationResult::t_final)
      .def_readonly("x_final", &SimulationResult::x_final)
      .def_property_readonly("status", [](const SimulationResult& r) { return std::string(status_name(r.status)); })
      .def_property_readonly("status_code", [](const SimulationResult& r) { return static_cast<int>(r.status); })
      .def_readonly("message", &SimulationResult::message)
      .def_readonly("fall_cycle", &SimulationResult::fall_cycle)
      .def_readonly("n_steps", &SimulationResult::n_steps)
      .def_readonly("n_rhs", &SimulationResult::n_rhs)
      .def_readonly("n_jacobian", &SimulationResult::n_jacobian)
      .def_readonly("n_error_test_failures", &SimulationResult::n_error_test_failures)
      .def_readonly("n_nonlinear_iterations", &SimulationResult::n_nonlinear_iterations)
      .def_readonly("n_switches", &SimulationResult::n_switches, "switching times of the law landed on")
      .def_readonly("n_linear_setups", &SimulationResult::n_linear_setups)
      .def_readonly("n_root_evaluations", &SimulationResult::n_root_evaluations)
      .def_readonly("wall_time", &SimulationResult::wall_time)
      .def_property_readonly("success", &SimulationResult::success)
      .def(py::pickle(
          [](const SimulationResult& r) {
            py::list events;
            for (const Event& e : r.events) events.append(event_state(e));
            Array x = new_array({static_cast<py::ssize_t>(r.x.size()), 18});
            for (std::size_t i = 0; i < r.x.size(); ++i) Eigen::Map<Vec18>(x.mutable_data() + 18 * i) = r.x[i];
            return py::make_tuple(r.t, x, events, r.t_final, r.x_final, static_cast<int>(r.status), r.message, r.fall_cycle,
                                  py::make_tuple(r.n_steps, r.n_rhs, r.n_jacobian, r.n_error_test_failures,
                                                 r.n_nonlinear_iterations),
                                  r.wall_time);
          },
          [](const py::tuple& s) {
            if (s.size() != 10) throw py::value_error("SimulationResult: bad pickle state");
            SimulationResult r;
            r.t = s[0].cast<std::vector<double>>();
            const Array x = s[1].cast<Array>();
            if (x.ndim() != 2 || x.shape(1) != 18 || static_cast<std::size_t>(x.shape(0)) != r.t.size())
              throw py::value_error("SimulationResult: bad pickle state (x)");
            for (py::ssize_t i = 0; i < x.shape(0); ++i) r.x.push_back(row<18>(x, i));
            for (auto e : s[2].cast<py::list>()) r.events.push_back(event_from(e.cast<py::tuple>()));
            r.t_final = s[3].cast<double>();
            r.x_final = s[4].cast<Vec18>();
            const int status = s[5].cast<int>();
            if (status < 0 || status > static_cast<int>(Status::kSolverFailure))
              throw py::value_error("SimulationResult: bad pickle state (status)");
            r.status = static_cast<Status>(status);
            r.message = s[6].cast<std::string>();
            r.fall_cycle = s[7].cast<int>();
            const py::tuple n = s[8].cast<py::tuple>();
            r.n_steps = n[0].cast<long>();
            r.n_rhs = n[1].cast<long>();
            r.n_jacobian = n[2].cast<long>();
            r.n_error_test_failures = n[3].cast<long>();
            r.n_nonlinear_iterations = n[4].cast<long>();
            r.wall_time = s[9].cast<double>();
            return r;
          }));

  py::class_<FloquetAnalysis>(mod, "FloquetAnalysis")
      .def_readonly("multipliers", &FloquetAnalysis::multipliers)
      .def_readonly("vectors", &FloquetAnalysis::vectors)
      .def_readonly("left_vectors", &FloquetAnalysis::left_vectors)
      .def_readonly("unit_index", &FloquetAnalysis::unit_index)
      .def_readonly("max_multiplier", &FloquetAnalysis::max_multiplier)
      .def_readonly("n_unstable", &FloquetAnalysis::n_unstable)
      .def_readonly("basis", &FloquetAnalysis::basis)
      .def_readonly("block", &FloquetAnalysis::block)
      .def_property_readonly("stable", &FloquetAnalysis::stable)
      .def("coefficients", [](const FloquetAnalysis& a, const Array& x) { return floquet_coefficients(a, vec<18>(x, "x_err")); },
           py::arg("x_err"));
  mod.def("analyze_monodromy", [](const Eigen::Matrix<double, 18, 18>& Phi) { return analyze_monodromy(Phi); }, py::arg("monodromy"));
  mod.def("impedance_split", [](const Eigen::Matrix<double, 18, 18>& D, const Eigen::Matrix<double, 9, 9>& J) {
    Mat9 K, B;
    impedance_split(D, J, K, B);
    return py::make_tuple(K, B);
  }, py::arg("jacobian"), py::arg("mass_matrix"));
  py::class_<VariationalGrid>(mod, "VariationalGrid")
      .def_readonly("period", &VariationalGrid::period)
      .def_readonly("phi0", &VariationalGrid::phi0)
      .def_readonly("steps", &VariationalGrid::steps);
  mod.def("_require_grid_steps", &require_grid_steps, py::arg("steps"));
  mod.def("_require_table_samples", &detail::require_table_samples, py::arg("samples"));
  mod.def("variational_grid", [](const Model& m, const ReferenceCycle& c, double phi0, int steps) {
    py::gil_scoped_release release;
    return variational_grid(m, c, phi0, steps, python_interrupt());
  }, py::arg("model"), py::arg("cycle"), py::arg("phi0") = 0.0, py::arg("steps") = kVariationalGridSteps);
  mod.def("monodromy_affine", [](const VariationalGrid& g, const py::object& P, const py::object& D) {
    const Vec9 p = gains_arg(P, "P"), d = gains_arg(D, "D");
    py::gil_scoped_release release;
    return monodromy_affine(g, p, d, python_interrupt());
  }, py::arg("grid"), py::arg("P"), py::arg("D"));
  mod.def("max_multiplier_map", [](const VariationalGrid& g, std::vector<double> Pa, std::vector<double> Pk, std::vector<double> Ph,
                                   double D, int threads) {
    std::vector<double> out;
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      out = max_multiplier_map(g, Pa, Pk, Ph, D, threads, python_interrupt(), &interrupted);
    }
    // Ctrl-C: the caller raises KeyboardInterrupt with the cells that were finished.
    if (interrupted) PyErr_Clear();
    Array a = new_array({static_cast<py::ssize_t>(Pa.size()), static_cast<py::ssize_t>(Pk.size()), static_cast<py::ssize_t>(Ph.size())});
    std::copy(out.begin(), out.end(), a.mutable_data());
    return py::make_tuple(a, interrupted);
  }, py::arg("grid"), py::arg("Pa"), py::arg("Pk"), py::arg("Ph"), py::arg("D") = kPaperD, py::arg("threads") = 0);
  bind_law<PDControl>(mod);

  py::class_<PythonLaw>(mod, "PythonLaw",
                        "A torque law written in Python, for prototyping (slow: every evaluation calls into Python).")
      .def(py::init([](const py::object& torque, const py::object& jacobian, double period) {
             if (!PyCallable_Check(torque.ptr())) throw py::type_error("PythonLaw: torque must be callable as torque(q, omega, t)");
             if (!jacobian.is_none() && !PyCallable_Check(jacobian.ptr()))
               throw py::type_error("PythonLaw: jacobian must be None or callable as jacobian(q, omega, t)");
             detail::check_option("PythonLaw period", period, "nonnegative");
             return PythonLaw{torque, jacobian, period};
           }),
           py::arg("torque"), py::arg("jacobian") = py::none(), py::arg("period") = 0.0)
      .def_readonly("torque_function", &PythonLaw::torque_fn)
      .def_readonly("jacobian_function", &PythonLaw::jacobian_fn)
      .def_property_readonly("period", &PythonLaw::period, "gait period T for cycle indices [s] (0: none)");
  bind_law<PythonLaw>(mod);

  // One name per quantity (MuJoCo's rule): the core's own names, the same in C++, Python and the docs.
  py::list coordinates, states, contacts;
  for (int i = 0; i < kNq; ++i) coordinates.append(coordinate_name(i));
  for (int i = 0; i < kNx; ++i) states.append(detail::state_name(i));
  for (int i = 0; i < kNumContacts; ++i) contacts.append(contact_name(i));
  mod.attr("COORDINATES") = py::tuple(coordinates);
  mod.attr("STATES") = py::tuple(states);
  mod.attr("JOINTS") = py::tuple(coordinates)[py::slice(3, kNq, 1)];
  mod.attr("CONTACT_POINTS") = py::tuple(contacts);
  mod.attr("PAPER_PERIOD") = kPaperPeriod;
  mod.attr("PAPER_D") = kPaperD;
  mod.attr("VARIATIONAL_GRID_STEPS") = kVariationalGridSteps;
  bind_options(mod);
  bind_gait(mod);
  bind_intermittent(mod);
  bind_optimize(mod);
}
