// Links flexgait::flexgait from an installed tree: builds the default model, stands it still,
// and checks that the feet carry the body weight; given an installed gait
// (<prefix>/share/flexgait/gaits/normative.json), loads it and finds its constraint-model orbit.
#include <flexgait/flexgait.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  using namespace flexgait;
  const Model model;
  const Vec18 x = standing_state(model);
  const Vec9 q = x.head<kNq>(), w = x.tail<kNq>();
  const ContactForces F = contact_forces<double>(model, q, w);
  const double total = F.col(1).sum();
  std::printf("flexgait %s: total mass %.3f kg, standing GRF %.3f N (%.6f %% of body weight)\n", kVersion,
              model.total_mass(), total, 100.0 * total / model.body_weight());
  const PDControl hold(q, {1500, 1500, 1500}, {10, 10, 10});
  const Mat18 A = rhs_jacobian(model, hold, x, 0.0);
  std::printf("df/dx at standing: max |entry| %.3g\n", A.cwiseAbs().maxCoeff());
  if (std::abs(total - model.body_weight()) >= 1e-6 * model.body_weight()) return 1;
  if (argc > 1) {
    const JointReference gait = load_gait(argv[1]);
    if (gait.hat_start.size() != 6) return 1;
    const PeriodicOrbit orbit = constraint_orbit(model, gait);
    if (orbit.newton_iterations != 0) return 1;  // hat_start is a point of the orbit
    std::printf("%s: %s, speed %.3f m/s\n", gait.name.c_str(), orbit.message.c_str(), orbit.speed);
    if (!orbit.converged) return 1;
  }
  return 0;
}
