// Shared by the binding files: argument checking with errors that name the argument, and the
// functions bound once per torque-law type.
#pragma once

#include <flexgait/flexgait.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <sstream>
#include <type_traits>

namespace flexgait_py {

namespace py = pybind11;
using namespace flexgait;


using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string shape_of(const Array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// Number of rows of a batch of n-vectors: shape (n,) -> 0 (single), (N, n) -> N.
inline py::ssize_t batch_rows(const Array& a, py::ssize_t n, const char* name) {
  if (a.ndim() == 1 && a.shape(0) == n) return 0;
  if (a.ndim() == 2 && a.shape(1) == n) return a.shape(0);
  std::ostringstream s;
  s << name << " must have shape (" << n << ",) or (N, " << n << "), got " << shape_of(a);
  throw py::value_error(s.str());
}

template <int N> Eigen::Matrix<double, N, 1> vec(const Array& a, const char* name) {
  if (!(a.ndim() == 1 && a.shape(0) == N)) {
    std::ostringstream s;
    s << name << " must have shape (" << N << ",), got " << shape_of(a);
    throw py::value_error(s.str());
  }
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

template <int N> Eigen::Map<const Eigen::Matrix<double, N, 1>> row(const Array& a, py::ssize_t i) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data() + i * N);
}

inline Array new_array(std::vector<py::ssize_t> shape) { return Array(shape); }

inline std::string type_name(const py::handle& h) { return Py_TYPE(h.ptr())->tp_name; }

inline bool is_number(const py::handle& v) {
  if (PyBool_Check(v.ptr())) return false;
  if (PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr())) return true;
  // Kept for the life of the process (no destructor after the interpreter is gone).
  static const py::object* np_number = new py::object(py::module_::import("numpy").attr("number"));
  static const py::object* np_complex = new py::object(py::module_::import("numpy").attr("complexfloating"));
  return py::isinstance(v, *np_number) && !py::isinstance(v, *np_complex);
}

// A real number (int or float, not bool): TypeError "<name> must be a number, got <type>".
inline double number_arg(const py::handle& v, const std::string& name) {
  if (!is_number(v)) throw py::type_error(name + " must be a number, got " + type_name(v));
  const double d = PyFloat_AsDouble(v.ptr());
  if (d == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(name + " is beyond the range of a double");
  }
  return d;
}

// An array of numbers: TypeError "<name> must be an array of numbers, got <type>".
inline Array array_arg(const py::handle& v, const std::string& name) {
  if (v.is_none() || PyBool_Check(v.ptr()) || PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr()))
    throw py::type_error(name + " must be an array of numbers, got " + type_name(v));
  try {
    return py::cast<Array>(v);
  } catch (const py::error_already_set&) {
  } catch (const py::cast_error&) {
  }
  throw py::type_error(name + " must be an array of numbers, got " + type_name(v));
}

inline Vec9 gains_arg(const py::object& g, const char* name) {
  if (is_number(g)) {
    const double v = number_arg(g, name);
    return gain_diagonal({v, v, v});
  }
  Array a = array_arg(g, name);
  if (a.ndim() == 1 && a.shape(0) == 3) return gain_diagonal({a.at(0), a.at(1), a.at(2)});
  if (a.ndim() == 1 && a.shape(0) == 9) return vec<9>(a, name);
  throw py::value_error(std::string(name) + " must be a number, (ankle, knee, hip) or a 9-vector diagonal, got shape " + shape_of(a));
}

// A Python value as an option of the given C++ type, or a TypeError naming the option.
template <class T> T option_value(const py::handle& v, const char* name) {
  const std::string got = py::str(py::type::handle_of(v).attr("__name__"));
  if constexpr (std::is_same_v<T, bool>) {
    if (!py::isinstance<py::bool_>(v)) throw py::type_error(std::string(name) + " must be True or False, got " + got);
    return v.cast<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__"))
      throw py::type_error(std::string(name) + " must be an integer, got " + got);
    return static_cast<T>(v.attr("__index__")().cast<long long>());
  } else {
    const bool number = !py::isinstance<py::bool_>(v) && !py::isinstance<py::str>(v) && py::hasattr(v, "__float__");
    if (!number) throw py::type_error(std::string(name) + " must be a number, got " + got);
    return v.cast<double>();
  }
}

inline std::string option_string(const py::handle& v, const char* name) {
  if (!py::isinstance<py::str>(v))
    throw py::type_error(std::string(name) + " must be a string, got " + std::string(py::str(py::type::handle_of(v).attr("__name__"))));
  return v.cast<std::string>();
}

inline std::vector<double> times_arg(const py::handle& v, const char* name) {
  Array a = array_arg(v, name);
  if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be a 1-D array of times, got shape " + shape_of(a));
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

// Sets the fields of an option struct from keyword arguments: an unknown name is an error
// listing the known ones.
template <class Opt>
void set_options(Opt& o, const py::kwargs& kw, const std::vector<OptionInfo>& info, const char* what,
                 const std::function<bool(Opt&, const std::string&, const py::handle&)>& extra = {}) {
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    bool known = extra && extra(o, key, item.second);
    for (const OptionInfo& i : info) {
      if (known || key != i.name) continue;
      py::setattr(py::cast(&o, py::return_value_policy::reference), i.name, item.second);
      known = true;
    }
    if (!known) {
      std::string names;
      for (const OptionInfo& i : info) names += std::string(names.empty() ? "" : ", ") + i.name;
      throw py::type_error(std::string("unknown ") + what + " '" + key + "'; known: " + names);
    }
  }
}

inline py::list option_info_list(const std::vector<OptionInfo>& info) {
  py::list out;
  for (const OptionInfo& i : info)
    out.append(py::dict(py::arg("name") = i.name, py::arg("type") = i.type, py::arg("unit") = i.unit, py::arg("rule") = i.rule,
                        py::arg("default") = i.default_value, py::arg("description") = i.description));
  return out;
}

#define FLEXGAIT_PY_OPTION(type, name, def, unit, rule, doc)                                                        \
  cls.def_property(                                                                                                 \
      #name, [](const Opt& o) { return o.name; },                                                                   \
      [](Opt& o, const py::handle& v) {                                                                             \
        const type value = option_value<type>(v, #name);                                                            \
        ::flexgait::detail::check_option(#name, static_cast<double>(value), #rule);                                \
        o.name = value;                                                                                             \
      },                                                                                                            \
      doc " [" unit "]");

// The Python Ctrl-C, asked from a run whose GIL is released: the handler's KeyboardInterrupt
// stays set for the caller to raise.
inline std::function<bool()> python_interrupt() {
  return []() {
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
}

// U = law(x, t) for finite x and t.
template <class Law> Vec9 law_torque(const Law& law, const Array& x, double t) {
  const Vec18 xv = vec<18>(x, "x");
  detail::require_finite(xv, "x", detail::state_name);
  detail::require_finite_value(t, "t");
  return law.template torque<double>(xv, t);
}

template <class Law> void bind_law(py::module_& mod) {
  mod.def("simulate", [](const Model& m, const Array& x0, const py::object& t_span, const Law& law, const SimulationOptions& opt) {
    std::vector<double> span;
    if (py::isinstance<py::sequence>(t_span) && !py::isinstance<py::str>(t_span))
      for (auto v : t_span) span.push_back(number_arg(v, "t_span entry"));
    if (span.size() != 2) throw py::value_error("t_span must be (t_start, t_end), got " + std::string(py::repr(t_span)));
    const Vec18 x = vec<18>(x0, "x0");
    SimulationOptions o = opt;
    o.interrupt = python_interrupt();
    SimulationResult r;
    {
      py::gil_scoped_release release;
      r = simulate(m, law, x, span[0], span[1], o);
    }
    // Ctrl-C: the partial result is returned (status "interrupted") for the caller to raise
    // SimulationInterrupted with it; any other exception a signal handler raised goes on.
    if (r.status == Status::kInterrupted && PyErr_Occurred()) {
      if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) throw py::error_already_set();
      PyErr_Clear();
    }
    return r;
  }, py::arg("model"), py::arg("x0"), py::arg("t_span"), py::arg("law"), py::arg("options"));

  mod.def("rhs", [](const Model& m, const Law& law, const Array& x, double t) {
    return rhs<double>(m, law, vec<18>(x, "x"), t);
  }, py::arg("model"), py::arg("law"), py::arg("x"), py::arg("t") = 0.0);
  mod.def("rhs_jacobian", [](const Model& m, const Law& law, const Array& x, double t) {
    return rhs_jacobian(m, law, vec<18>(x, "x"), t);
  }, py::arg("model"), py::arg("law"), py::arg("x"), py::arg("t") = 0.0);
  mod.def("monodromy", [](const Model& m, const Law& law, const Array& x0, double t0, double period, const std::string& method,
                          const MonodromyOptions& o) {
    const Vec18 x = vec<18>(x0, "x0");
    if (method != "variational" && method != "finite_difference")
      throw py::value_error("method must be 'variational' or 'finite_difference', got '" + method + "'");
    MonodromyOptions opt = o;
    opt.interrupt = python_interrupt();
    MonodromyResult r;
    {
      py::gil_scoped_release release;
      r = method == "variational" ? monodromy_variational(m, law, x, t0, period, opt)
                                  : monodromy_finite_difference(m, law, x, t0, period, opt);
    }
    if (!r.success) throw std::runtime_error("monodromy: " + r.message);
    return py::make_tuple(r.monodromy, py::dict(py::arg("n_steps") = r.n_steps, py::arg("n_jacobian") = r.n_jacobian,
                                                py::arg("n_segments") = r.n_segments, py::arg("wall_time") = r.wall_time,
                                                py::arg("x_end") = r.x_end));
  }, py::arg("model"), py::arg("law"), py::arg("x0"), py::arg("t0"), py::arg("period"), py::arg("method"), py::arg("options"));
  mod.def("torque", [](const Law& law, const Array& x, double t) { return law_torque(law, x, t); },
          py::arg("law"), py::arg("x"), py::arg("t") = 0.0);
}

void bind_options(py::module_& mod);
void bind_intermittent(py::module_& mod);
void bind_gait(py::module_& mod);
void bind_optimize(py::module_& mod);

}  // namespace flexgait_py
