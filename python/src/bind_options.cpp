// Option structs, bound once from their X-macro lists: fields with units and rules, keyword
// construction (unknown keys refused), repr and pickling. Their defaults live in the C++ structs.
#include "common.hpp"

namespace flexgait_py {

namespace {

template <class Opt> using Extra = std::function<bool(Opt&, const std::string&, const py::handle&)>;

// The class of an option struct: keyword construction, info(), repr and pickling over the
// X-macro fields plus the non-scalar ones (`extra` sets them from a key, `extra_names` lists
// them for the state and the repr).
template <class Opt>
py::class_<Opt> option_class(py::module_& mod, const char* name, const char* doc, const std::vector<OptionInfo>& info,
                             const char* what, Extra<Opt> extra, std::vector<const char*> extra_names) {
  py::class_<Opt> cls(mod, name, doc);
  const std::vector<OptionInfo>* fields = &info;  // a static list: outlives the class
  auto state = [fields, extra_names](const Opt& o) {
    py::object self = py::cast(o);
    py::dict d;
    for (const char* n : extra_names) d[n] = self.attr(n);
    for (const OptionInfo& i : *fields) d[i.name] = self.attr(i.name);
    return d;
  };
  auto from_kwargs = [fields, what, extra](const py::dict& kw) {
    Opt o;
    set_options(o, kw.cast<py::kwargs>(), *fields, what, extra);
    return o;
  };
  cls.def(py::init([from_kwargs](const py::kwargs& kw) { return from_kwargs(kw); }))
      .def_static("info", [fields]() { return option_info_list(*fields); },
                  "name, type, unit, rule, default and description of each scalar option")
      .def("__repr__", [state, name](const Opt& o) {
        std::string s = std::string(name) + "(";
        bool first = true;
        for (auto item : state(o)) {
          s += (first ? "" : ", ") + std::string(py::str(item.first)) + "=" + std::string(py::repr(item.second));
          first = false;
        }
        return s + ")";
      })
      .def(py::pickle([state](const Opt& o) { return state(o); }, [from_kwargs](const py::dict& d) { return from_kwargs(d); }));
  return cls;
}

bool set_fall(FallCriteria& fall, const py::handle& v) {
  if (v.is_none()) return true;  // None: the default criteria
  if (!py::isinstance<FallCriteria>(v)) throw py::type_error("fall must be a FallCriteria or None, got " + type_name(v));
  fall = v.cast<FallCriteria>();
  return true;
}

}  // namespace

void bind_options(py::module_& mod) {
  {
    using Opt = SimulationOptions;
    Extra<Opt> extra = [](Opt& o, const std::string& key, const py::handle& v) {
      if (key == "method") o.method = method_from_name(option_string(v, "method"));
      else if (key == "t_eval") o.t_eval = v.is_none() ? std::vector<double>{} : times_arg(v, "t_eval");
      else if (key == "fall") return set_fall(o.fall, v);
      else return false;
      return true;
    };
    py::class_<Opt> cls = option_class<Opt>(
        mod, "SimulationOptions", "Options of flexgait.simulate; each field's unit and default: SimulationOptions.info().",
        simulation_option_info(), "simulation option", extra, {"method", "t_eval", "fall"});
    cls.def_property("method", [](const Opt& o) { return std::string(method_name(o.method)); },
                     [extra](Opt& o, const py::handle& v) { extra(o, "method", v); },
                     "'euler' (the paper's, fixed dt), 'rk4' (fixed dt) or 'cvode' (BDF, exact Jacobian)")
        .def_property("t_eval", [](const Opt& o) { return o.t_eval; }, [extra](Opt& o, const py::handle& v) { extra(o, "t_eval", v); },
                      "sample times, sorted, inside t_span [s]; empty: every sample_dt")
        .def_property("fall", [](const Opt& o) { return o.fall; }, [extra](Opt& o, const py::handle& v) { extra(o, "fall", v); },
                      "fall criteria (FallCriteria)");
    FLEXGAIT_SIMULATION_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
  {
    using Opt = MonodromyOptions;
    py::class_<Opt> cls = option_class<Opt>(mod, "MonodromyOptions", "Options of the monodromy routes (flexgait.floquet.monodromy).",
                                            monodromy_option_info(), "monodromy option", {}, {});
    FLEXGAIT_MONODROMY_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
  {
    using Opt = OrbitOptions;
    Extra<Opt> extra = [](Opt& o, const std::string& key, const py::handle& v) { return key == "fall" && set_fall(o.fall, v); };
    py::class_<Opt> cls = option_class<Opt>(mod, "OrbitOptions",
                                            "Options of the constraint-model orbit search (flexgait.gait.constraint_orbit).",
                                            orbit_option_info(), "orbit option", extra, {"fall"});
    cls.def_property("fall", [](const Opt& o) { return o.fall; }, [extra](Opt& o, const py::handle& v) { extra(o, "fall", v); },
                     "fall criteria of every period simulated (FallCriteria)");
    FLEXGAIT_ORBIT_OPTION_LIST(FLEXGAIT_PY_OPTION)
  }
}

}  // namespace flexgait_py
