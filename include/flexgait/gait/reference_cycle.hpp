// The reference limit cycle x_r(t; phi0) of eq. (2.12) and the feed-forward torque U_ff of
// eq. (2.6): the joints from the reference series, the HAT from the constraint model's periodic
// motion tabulated with its rates and accelerations (PeriodicTable).
#pragma once

#include "flexgait/gait/periodic_orbit.hpp"
#include "flexgait/gait/feedforward_table.hpp"
#include "flexgait/gait/periodic_table.hpp"

#include <memory>

namespace flexgait {

struct ReferenceCycle {
  JointReference joints;
  double period = 0.0;   // T (s), the joint reference's
  double speed = 0.0;    // mean forward speed (m/s): x advances by one stride per period
  double x_start = 0.0;  // x at t = 0
  // HAT: theta(t), y(t), and x(t) = x_start + speed t + x_wave(t).
  PeriodicTable theta, y, x_wave;
  // Largest |table - orbit| of theta (rad), x, y (m), measured midway between the knots.
  double fit_residual[3] = {0, 0, 0};
  // The time-only part of TrackingLaw as one table (feedforward_table.hpp), built by
  // reference_cycle() for its model; TrackingLaw reads it on request (use_table()).
  // Code that edits the fields above afterwards rebuilds it (or resets it: direct evaluation).
  std::shared_ptr<const FeedforwardTable> feedforward_table;

  // qbar, qbar', qbar'' at time t (eq. 2.3); x_r(t; phi0) uses t + T phi0.
  void evaluate(double t, Vec9& q, Vec9& qd, Vec9& qdd) const {
    joints.evaluate(t, q, qd, qdd);
    theta.evaluate(t, q(kTheta), qd(kTheta), qdd(kTheta));
    y.evaluate(t, q(kY), qd(kY), qdd(kY));
    x_wave.evaluate(t, q(kX), qd(kX), qdd(kX));
    q(kX) += x_start + speed * t;
    qd(kX) += speed;
  }

  // x_r(t; phi0) = (qbar(t + T phi0), qbar'(t + T phi0)), eq. (2.12).
  Vec18 state(double t, double phi0 = 0.0) const {
    Vec9 q, qd, qdd;
    evaluate(t + period * phi0, q, qd, qdd);
    Vec18 x;
    x << q, qd;
    return x;
  }
};

// Samples the orbit at `samples` intervals over one period (CVODE at the orbit's tolerances; the
// HAT accelerations and jerks from the constraint model at each knot) and tabulates the HAT
// motion; fit_residual compares the table with the orbit midway between the knots.
constexpr int kReferenceSamples = 4096;  // knot intervals per period (docs/gait.md)
ReferenceCycle reference_cycle(const Model& model, const JointReference& ref, const PeriodicOrbit& orbit,
                               int samples = kReferenceSamples, const OrbitOptions& opt = {});

// U_ff(t) = J(qbar) qbar'' + H(qbar, qbar'), eq. (2.6), at t (no phase shift).
inline Vec9 feedforward(const Model& model, const ReferenceCycle& cycle, double t) {
  Vec9 q, qd, qdd;
  cycle.evaluate(t, q, qd, qdd);
  return inverse_dynamics<double>(model, q, qd, qdd);
}

}  // namespace flexgait
