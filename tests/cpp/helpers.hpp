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

// A reference with its constraint-model orbit and x_r, built once per kind.
struct CycleFixture {
  Model model;
  JointReference ref;
  PeriodicOrbit orbit;
  ReferenceCycle cycle;
  explicit CycleFixture(JointReference (*make)(const Model&)) : ref(make(model)) {
    orbit = constraint_orbit(model, ref);
    cycle = reference_cycle(model, ref, orbit);
  }
};
using KneeBend = CycleFixture;
using DesignedGait = CycleFixture;

// The provisional knee-bend reference.
inline const KneeBend& knee_bend() {
  static const CycleFixture kb([](const Model& m) { return knee_bend_reference(m); });
  return kb;
}

// flexgait.design's walking gait (python/flexgait/gaits/designed.json): the C++ tests' walking
// cycle (their tolerances were set on it; the Python layer's default gait is another).
inline const DesignedGait& designed_gait() {
  static const CycleFixture g([](const Model&) { return load_gait(FLEXGAIT_DESIGNED_GAIT); });
  return g;
}

// A switched law for testing the switching-time machinery: TrackingLaw plus extra PD gains
// toward x_r in a window [on, on + width) of every cycle (on a phase, width in s), so that
// the torque and its Jacobian jump at the window's ends.
struct WindowedGains {
  TrackingLaw base;
  Vec9 P_extra, D_extra;
  double on, width;

  double period() const { return base.period(); }
  double window_start(long k) const { return (k + on) * base.period(); }
  bool in_window(double t) const {
    const double T = base.period();
    const double start = window_start(static_cast<long>(std::floor(t / T - on)));
    return t >= start && t < start + width;
  }
  std::vector<double> switching_times(double t0, double t1) const {
    std::vector<double> out;
    for (long k = static_cast<long>(std::floor(t0 / base.period() - on)) - 1; window_start(k) <= t1; ++k)
      for (double ts : {window_start(k), window_start(k) + width})
        if (ts > t0 && ts <= t1) out.push_back(ts);
    return out;
  }
  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    Vector9<S> U = base.torque<S>(x, t);
    if (!in_window(t)) return U;
    Vec9 q, qd, qdd;
    base.cycle->evaluate(t + base.period() * base.phi0, q, qd, qdd);
    for (int i = 3; i < kNq; ++i) U(i) += P_extra(i) * (q(i) - x(i)) + D_extra(i) * (qd(i) - x(kNq + i));
    return U;
  }
};

}  // namespace flexgait::test
