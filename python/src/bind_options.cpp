// Option structs, bound once from their X-macro lists: fields with units and rules, keyword
// construction (unknown keys refused), repr and pickling. Their defaults live in the C++ structs.
#include "common.hpp"

namespace flexgait_py {

namespace {

template <class Opt> py::dict options_dict(const Opt& o, const std::vector<OptionInfo>& info) {
  py::dict d;
  py::object self = py::cast(o);
  for (const OptionInfo& i : info) d[i.name] = self.attr(i.name);
  return d;
}

template <class Opt> std::string options_repr(const char* cls, const Opt& o, const std::vector<OptionInfo>& info) {
  std::string s = std::string(cls) + "(";
  py::object self = py::cast(o);
  bool first = true;
  for (const OptionInfo& i : info) {
    s += (first ? "" : ", ") + std::string(i.name) + "=" + std::string(py::repr(self.attr(i.name)));
    first = false;
  }
  return s + ")";
}

}  // namespace

void bind_options(py::module_& mod) {
  {
    using Opt = SimulationOptions;
    py::class_<Opt> cls(mod, "SimulationOptions",
                        "Options of flexgait.simulate; every field has its unit and default in "
                        "SimulationOptions.info() (docs/model.md).");
    auto extra = [](Opt& o, const std::string& key, const py::handle& v) {
      if (key == "method") {
        o.method = method_from_name(option_string(v, "method"));
      } else if (key == "t_eval") {
        o.t_eval = times_arg(v, "t_eval");
      } else if (key == "fall") {
        if (!py::isinstance<FallCriteria>(v)) throw py::type_error("fall must be a FallCriteria or None");
        o.fall = v.cast<FallCriteria>();
      } else {
        return false;
      }
      return true;
    };
    cls.def(py::init([extra](const py::kwargs& kw) {
          Opt o;
          std::function<bool(Opt&, const std::string&, const py::handle&)> f = extra;
          py::dict rest;
          for (auto item : kw) {
            // fall=None keeps the default criteria; t_eval=None, no sample times.
            if (item.second.is_none() && (std::string(py::str(item.first)) == "fall" || std::string(py::str(item.first)) == "t_eval"))
              continue;
            rest[item.first] = item.second;
          }
          set_options(o, rest.cast<py::kwargs>(), simulation_option_info(), "simulation option", f);
          return o;
        }))
        .def_property("method", [](const Opt& o) { return std::string(method_name(o.method)); },
                      [](Opt& o, const py::handle& v) { o.method = method_from_name(option_string(v, "method")); },
                      "'euler' (the paper's, fixed dt), 'rk4' (fixed dt) or 'cvode' (BDF, exact Jacobian)")
        .def_property("t_eval", [](const Opt& o) { return o.t_eval; },
                      [](Opt& o, const py::handle& v) { o.t_eval = v.is_none() ? std::vector<double>{} : times_arg(v, "t_eval"); },
                      "sample times, sorted, inside t_span [s]; empty: every sample_dt")
        .def_readwrite("fall", &Opt::fall, "fall criteria (FallCriteria)")
        .def_static("info", []() { return option_info_list(simulation_option_info()); },
                    "name, type, unit, rule, default and description of each scalar option")
        .def("__repr__", [](const Opt& o) {
          std::string r = options_repr("SimulationOptions", o, simulation_option_info());
          return "SimulationOptions(method='" + std::string(method_name(o.method)) + "', " + r.substr(std::string("SimulationOptions(").size());
        })
        .def(py::pickle(
            [](const Opt& o) {
              py::dict d = options_dict(o, simulation_option_info());
              d["method"] = method_name(o.method);
              d["t_eval"] = o.t_eval;
              d["fall"] = py::make_tuple(o.fall.min_hat_height, o.fall.max_tilt, o.fall.knee_or_hip_contact, o.fall.enabled);
              return d;
            },
            [](const py::dict& d) {
              Opt o;
              py::tuple f = d["fall"];
              o.fall = {f[0].cast<double>(), f[1].cast<double>(), f[2].cast<bool>(), f[3].cast<bool>()};
              py::dict rest;
              for (auto item : d)
                if (std::string(py::str(item.first)) != "fall") rest[item.first] = item.second;
              std::function<bool(Opt&, const std::string&, const py::handle&)> ex = [](Opt& o, const std::string& key,
                                                                                         const py::handle& v) {
                if (key == "method") o.method = method_from_name(v.cast<std::string>());
                else if (key == "t_eval") o.t_eval = v.cast<std::vector<double>>();
                else return false;
                return true;
              };
              set_options(o, rest.cast<py::kwargs>(), simulation_option_info(), "simulation option", ex);
              return o;
            }));
    FLEXGAIT_SIMULATION_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
  {
    using Opt = MonodromyOptions;
    py::class_<Opt> cls(mod, "MonodromyOptions", "Options of the monodromy routes (flexgait.floquet.monodromy).");
    cls.def(py::init([](const py::kwargs& kw) {
          Opt o;
          set_options(o, kw, monodromy_option_info(), "monodromy option");
          return o;
        }))
        .def_static("info", []() { return option_info_list(monodromy_option_info()); })
        .def("__repr__", [](const Opt& o) { return options_repr("MonodromyOptions", o, monodromy_option_info()); })
        .def(py::pickle([](const Opt& o) { return options_dict(o, monodromy_option_info()); },
                        [](const py::dict& d) {
                          Opt o;
                          set_options(o, d.cast<py::kwargs>(), monodromy_option_info(), "monodromy option");
                          return o;
                        }));
    FLEXGAIT_MONODROMY_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
  {
    using Opt = OrbitOptions;
    py::class_<Opt> cls(mod, "OrbitOptions", "Options of the constraint-model orbit search (flexgait.gait.constraint_orbit).");
    auto extra = [](Opt& o, const std::string& key, const py::handle& v) {
      if (key != "fall") return false;
      if (!v.is_none()) {
        if (!py::isinstance<FallCriteria>(v)) throw py::type_error("fall must be a FallCriteria or None");
        o.fall = v.cast<FallCriteria>();
      }
      return true;
    };
    cls.def(py::init([extra](const py::kwargs& kw) {
          Opt o;
          set_options(o, kw, orbit_option_info(), "orbit option", std::function<bool(Opt&, const std::string&, const py::handle&)>(extra));
          return o;
        }))
        .def_readwrite("fall", &Opt::fall, "fall criteria of every period simulated (FallCriteria)")
        .def_static("info", []() { return option_info_list(orbit_option_info()); })
        .def("__repr__", [](const Opt& o) { return options_repr("OrbitOptions", o, orbit_option_info()); })
        .def(py::pickle(
            [](const Opt& o) {
              py::dict d = options_dict(o, orbit_option_info());
              d["fall"] = py::make_tuple(o.fall.min_hat_height, o.fall.max_tilt, o.fall.knee_or_hip_contact, o.fall.enabled);
              return d;
            },
            [](const py::dict& d) {
              Opt o;
              py::tuple f = d["fall"];
              o.fall = {f[0].cast<double>(), f[1].cast<double>(), f[2].cast<bool>(), f[3].cast<bool>()};
              py::dict rest;
              for (auto item : d)
                if (std::string(py::str(item.first)) != "fall") rest[item.first] = item.second;
              set_options(o, rest.cast<py::kwargs>(), orbit_option_info(), "orbit option");
              return o;
            }));
    FLEXGAIT_ORBIT_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
}

}  // namespace flexgait_py
