// Shared test fixtures: reproducible random states near walking postures.
#pragma once

#include <flexgait/flexgait.hpp>

#include <random>

namespace flexgait::test {

// A posture with joints within gait ranges and the HAT near upright, velocities of walking size.
inline Vec18 random_state(std::mt19937& rng, double speed_scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec18 x;
  x(kTheta) = 0.2 * u(rng);
  x(kX) = 3.0 * u(rng);
  x(kY) = 0.9 + 0.05 * u(rng);
  for (int side = 0; side < 2; ++side) {
    const int o = 3 * side;
    x(kAnkleLeft + o) = 0.3 * u(rng);
    x(kKneeLeft + o) = 0.5 + 0.5 * u(rng);
    x(kHipLeft + o) = 0.5 * u(rng);
  }
  for (int i = kNq; i < kNx; ++i) x(i) = speed_scale * 2.0 * u(rng);
  return x;
}

// Standing on both feet, lowered by `extra` (m) so that all four points are in contact, with
// random joint offsets and velocities small enough that the contacts stay in.
inline Vec18 random_contact_state(const Model& model, std::mt19937& rng, double extra = 0.002) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec18 x = standing_state(model);
  x(kY) -= extra;
  x(kX) = u(rng);
  for (int i = kNq; i < kNx; ++i) x(i) = 0.05 * u(rng);
  return x;
}

// The provisional knee-bend reference with its constraint-model orbit and x_r, built once.
struct KneeBend {
  Model model;
  JointReference ref;
  PeriodicOrbit orbit;
  ReferenceCycle cycle;
  KneeBend() : ref(knee_bend_reference(model)) {
    orbit = find_periodic_orbit(model, ref, default_hat_guess(model, ref));
    cycle = make_reference_cycle(model, ref, orbit);
  }
};

inline const KneeBend& knee_bend() {
  static const KneeBend kb;
  return kb;
}

}  // namespace flexgait::test
