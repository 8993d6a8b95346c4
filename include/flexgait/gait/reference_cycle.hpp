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

  // Throws std::invalid_argument naming what is inconsistent: the joints (JointReference::
  // validate), a period that is not the joints', or a table that is empty, ragged, of another
  // period or not finite.
  void validate() const;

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
    detail::require_finite_value(t, "t");
    detail::require_finite_value(phi0, "phi0");
    Vec9 q, qd, qdd;
    evaluate(t + period * phi0, q, qd, qdd);
    Vec18 x;
    x << q, qd;
    return x;
  }
};

namespace detail {
// The HAT table's knots per period: at least 16.
inline void require_table_samples(int samples) {
  if (samples < 16) throw std::invalid_argument("samples must be >= 16, got " + std::to_string(samples));
}

inline void check_table(const PeriodicTable& p, double period, const char* name) {
  const std::string n = name;
  if (p.y.empty()) throw std::invalid_argument("ReferenceCycle: table " + n + " is empty");
  if (p.dy.size() != p.y.size() || p.ddy.size() != p.y.size() || p.dddy.size() != p.y.size())
    throw std::invalid_argument("ReferenceCycle: table " + n + " has columns of different lengths");
  if (p.period != period) throw std::invalid_argument("ReferenceCycle: table " + n + " has another period than the cycle");
  for (const auto* col : {&p.y, &p.dy, &p.ddy, &p.dddy})
    for (double v : *col)
      if (!std::isfinite(v)) throw std::invalid_argument("ReferenceCycle: table " + n + " is not finite");
}
}  // namespace detail

inline void ReferenceCycle::validate() const {
  joints.validate();
  detail::require_positive(period, "period");
  if (period != joints.period) throw std::invalid_argument("ReferenceCycle: period differs from the joints' period");
  detail::require_finite_value(speed, "speed");
  detail::require_finite_value(x_start, "x_start");
  for (double r : fit_residual) detail::require_finite_value(r, "fit_residual");
  detail::check_table(theta, period, "theta");
  detail::check_table(y, period, "y");
  detail::check_table(x_wave, period, "x_wave");
  if (y.y.size() != theta.y.size() || x_wave.y.size() != theta.y.size())
    throw std::invalid_argument("ReferenceCycle: the tables have different numbers of knots");
}

// Samples the orbit at `samples` intervals over one period (CVODE at the orbit's tolerances; the
// HAT accelerations and jerks from the constraint model at each knot) and tabulates the HAT
// motion; fit_residual compares the table with the orbit midway between the knots.
// opt.interrupt is asked throughout (the sampling, the tables); asking to stop throws Interrupted.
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
