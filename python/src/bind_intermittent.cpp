// Bindings of the intermittent controllers (SMC, LCC; paper §5) and the linearised monodromy
// of the intermittently controlled cycle.
#include "common.hpp"

namespace flexgait_py {

namespace {

IntermittentBasis basis_arg(const std::string& b) {
  if (b == "onset") return IntermittentBasis::kOnset;
  if (b == "phase") return IntermittentBasis::kPhase;
  throw py::value_error("basis must be 'onset' (the paper's eq. 5.1) or 'phase', got '" + b + "'");
}

}  // namespace

void bind_intermittent(py::module_& mod) {
  py::class_<IntermittentLaw> cls(mod, "IntermittentLaw",
                                  "U_ff + PD (TrackingLaw) + the intermittent U_int of eq. (5.5): build with "
                                  "flexgait.intermittent.SMC or LCC.");
  cls.def_property_readonly("base", [](const IntermittentLaw& l) { return l.base; })
      .def_readonly("P_plus", &IntermittentLaw::P_plus, "P+ diagonal [N m/rad]")
      .def_readonly("D_plus", &IntermittentLaw::D_plus, "D+ diagonal [N m s/rad]")
      .def_readonly("phi_on", &IntermittentLaw::phi_on, "onset phase of the first window [cycles]")
      .def_readonly("w", &IntermittentLaw::w, "window length [s]")
      .def_property_readonly("target", [](const IntermittentLaw& l) {
        return std::string(l.target == IntermittentTarget::kStableManifold ? "stable_manifold" : "limit_cycle");
      })
      .def_property_readonly("basis", [](const IntermittentLaw& l) { return std::string(l.basis == IntermittentBasis::kOnset ? "onset" : "phase"); })
      .def_readonly("sub_windows", &IntermittentLaw::sub_windows)
      .def_readonly("projector", &IntermittentLaw::projector, "SMC: Pi_u of each piece, window 0 then window 1")
      .def_readonly("n_unstable", &IntermittentLaw::n_unstable)
      .def_readonly("max_multiplier", &IntermittentLaw::max_multiplier)
      .def_property_readonly("period", &IntermittentLaw::period, "T [s]")
      .def("switching_times", &IntermittentLaw::switching_times, py::arg("t0"), py::arg("t1"))
      .def("in_window", [](const IntermittentLaw& l, const Array& t) {
        const Array tt = t;
        py::array_t<bool> out(tt.size());
        for (py::ssize_t i = 0; i < tt.size(); ++i) {
          int h = 0, piece = 0;
          out.mutable_data()[i] = l.active() && l.locate(tt.data()[i], h, piece);
        }
        return out;
      }, py::arg("t"), "whether U_int acts at each time t [s]");
  // As a constructor: the law keeps `base` (and through it the model and the cycle) alive.
  cls.def(py::init([](const Model& m, const TrackingLaw& base, const std::string& target, const py::object& P_plus,
                      const py::object& D_plus, double phi_on, double w, const std::string& basis, int sub_windows, int steps) {
            const Vec9 pp = gains_arg(P_plus, "P_plus"), dp = gains_arg(D_plus, "D_plus");
            if (target == "limit_cycle") return lcc(base, pp, dp, phi_on, w);
            if (target != "stable_manifold")
              throw py::value_error("target must be 'stable_manifold' (SMC) or 'limit_cycle' (LCC), got '" + target + "'");
            const IntermittentBasis b = basis_arg(basis);
            py::gil_scoped_release release;
            return smc(m, base, pp, dp, phi_on, w, b, sub_windows, steps);
          }),
          py::arg("model"), py::arg("base"), py::arg("target"), py::arg("P_plus"), py::arg("D_plus"), py::arg("phi_on"),
          py::arg("w"), py::arg("basis") = "onset", py::arg("sub_windows") = 8, py::arg("steps") = kVariationalGridSteps,
          py::keep_alive<1, 3>());
  mod.def("unstable_projector", [](const Model& m, const TrackingLaw& base, double phase, int steps) {
    int n = 0;
    double mm = 0.0;
    Mat18 Pi;
    {
      py::gil_scoped_release release;
      Pi = unstable_projector(m, base, phase, steps, &n, &mm);
    }
    return py::make_tuple(Pi, n, mm);
  }, py::arg("model"), py::arg("base"), py::arg("phase"), py::arg("steps") = kVariationalGridSteps);
  mod.def("monodromy_intermittent", [](const VariationalGrid& g, const IntermittentLaw& law) {
    py::gil_scoped_release release;
    return monodromy_intermittent(g, law);
  }, py::arg("grid"), py::arg("law"));
  mod.def("intermittent_window_map", [](const Model& m, const VariationalGrid& g, const TrackingLaw& base, const std::string& target,
                                        const py::object& P_plus, const py::object& D_plus, std::vector<double> phi_on,
                                        std::vector<double> w, const std::string& basis, int sub_windows, int steps, int threads) {
    const Vec9 pp = gains_arg(P_plus, "P_plus"), dp = gains_arg(D_plus, "D_plus");
    if (target != "limit_cycle" && target != "stable_manifold")
      throw py::value_error("target must be 'stable_manifold' (SMC) or 'limit_cycle' (LCC), got '" + target + "'");
    const IntermittentTarget t = target == "limit_cycle" ? IntermittentTarget::kLimitCycle : IntermittentTarget::kStableManifold;
    const IntermittentBasis b = basis_arg(basis);
    std::vector<double> out;
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      out = intermittent_window_map(m, g, base, t, pp, dp, phi_on, w, b, sub_windows, steps, threads, python_interrupt(),
                                    &interrupted);
    }
    // Ctrl-C: the caller raises KeyboardInterrupt with the cells that were finished.
    if (interrupted) PyErr_Clear();
    Array a = new_array({static_cast<py::ssize_t>(phi_on.size()), static_cast<py::ssize_t>(w.size())});
    std::copy(out.begin(), out.end(), a.mutable_data());
    return py::make_tuple(a, interrupted);
  }, py::arg("model"), py::arg("grid"), py::arg("base"), py::arg("target"), py::arg("P_plus"), py::arg("D_plus"),
     py::arg("phi_on"), py::arg("w"), py::arg("basis") = "onset", py::arg("sub_windows") = 8,
     py::arg("steps") = kVariationalGridSteps, py::arg("threads") = 0);
  bind_law<IntermittentLaw>(mod);
}

}  // namespace flexgait_py
