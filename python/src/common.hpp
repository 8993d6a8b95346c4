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

inline Vec9 gains_arg(const py::object& g, const char* name) {
  if (py::isinstance<py::float_>(g) || py::isinstance<py::int_>(g)) {
    const double v = py::cast<double>(g);
    return gain_diagonal({v, v, v});
  }
  Array a = py::cast<Array>(g);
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
  Array a = py::cast<Array>(v);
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

template <class Law> void bind_law(py::module_& mod) {
  mod.def("simulate", [](const Model& m, const Array& x0, const py::object& t_span, const Law& law, const SimulationOptions& opt) {
    const auto span = py::cast<std::vector<double>>(t_span);
    if (span.size() != 2) throw py::value_error("t_span must be (t_start, t_end)");
    const Vec18 x = vec<18>(x0, "x0");
    SimulationOptions o = opt;
    o.interrupt = python_interrupt();
    SimulationResult r;
    {
      py::gil_scoped_release release;
      r = simulate(m, law, x, span[0], span[1], o);
    }
    if (r.status == Status::kInterrupted && PyErr_Occurred()) throw py::error_already_set();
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
    MonodromyResult r;
    {
      py::gil_scoped_release release;
      r = method == "variational" ? monodromy_variational(m, law, x, t0, period, o) : monodromy_finite_difference(m, law, x, t0, period, o);
    }
    if (!r.success) throw std::runtime_error("monodromy: " + r.message);
    return py::make_tuple(r.monodromy, py::dict(py::arg("n_steps") = r.n_steps, py::arg("n_jacobian") = r.n_jacobian,
                                                py::arg("n_segments") = r.n_segments, py::arg("wall_time") = r.wall_time,
                                                py::arg("x_end") = r.x_end));
  }, py::arg("model"), py::arg("law"), py::arg("x0"), py::arg("t0"), py::arg("period"), py::arg("method"), py::arg("options"));
  mod.def("torque", [](const Law& law, const Array& x, double t) { return Vec9(law.template torque<double>(vec<18>(x, "x"), t)); },
          py::arg("law"), py::arg("x"), py::arg("t") = 0.0);
}

void bind_options(py::module_& mod);
void bind_intermittent(py::module_& mod);
void bind_gait(py::module_& mod);

}  // namespace flexgait_py
