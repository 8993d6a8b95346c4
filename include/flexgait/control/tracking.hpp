// Impedance control about the reference limit cycle: feed-forward inverse dynamics of the
// desired gait plus PD feedback on the joints (paper eq. 2.6-2.7).
#pragma once

#include "flexgait/control/pd.hpp"
#include "flexgait/gait/reference_cycle.hpp"

namespace flexgait {

// Eq. (2.6)-(2.7): U = U_ff(t + T phi0) + P (qbar - q) + D (qbar' - omega), with P, D diagonal
// and zero on the HAT rows; x_r(t; phi0) solves the full model for any gains (eq. 2.8).
//
// The time-only part (U_ff and qbar, qbar' of the joints) is read from the cycle's
// FeedforwardTable when the cycle has one built for this model (reference_cycle builds it):
// 3.6x cheaper per walking Euler step, U_ff within 7e-11 of its largest value of the direct
// evaluation, 10-cycle runs as close to the direct ones as one ulp of theta(0) moves them
// (docs/model.md, "The walking loop's time-only part"; tests/cpp/test_speed_equivalence.cpp).
// use_direct() (Python: table=False) evaluates it at every call instead: Fourier series, HAT
// tables, inverse dynamics — the reference the table is checked against.
struct TrackingLaw {
  const Model* model;
  const ReferenceCycle* cycle;
  double phi0 = 0.0;
  Vec9 P = Vec9::Zero(), D = Vec9::Zero();
  const FeedforwardTable* table = nullptr;  // owned by *cycle; nullptr: direct evaluation

  // Throws std::invalid_argument for a non-finite phi0 or a gain that is not finite and >= 0.
  TrackingLaw(const Model& m, const ReferenceCycle& c, const JointGains& p, const JointGains& d, double phase0 = 0.0)
      : model(&m), cycle(&c), phi0(phase0), P(gain_diagonal(p)), D(gain_diagonal(d)) {
    validate();
    use_table();
  }
  // The same from the 9-vector diagonals; a non-zero HAT entry (0..2) is refused as well.
  static TrackingLaw from_diagonals(const Model& m, const ReferenceCycle& c, const Vec9& p, const Vec9& d,
                                    double phase0 = 0.0) {
    TrackingLaw law(m, c, JointGains{}, JointGains{}, phase0);
    law.P = p;
    law.D = d;
    law.validate();
    return law;
  }

  void validate() const {
    detail::require_finite_value(phi0, "phi0");
    detail::require_gains(P, "P", true);
    detail::require_gains(D, "D", true);
  }

  double period() const { return cycle->period; }
  // Reads the time-only part from the cycle's table when it has one for this model; returns
  // whether it does (else the law stays direct).
  bool use_table() {
    table = cycle->feedforward_table && cycle->feedforward_table->built_for(*model) ? cycle->feedforward_table.get() : nullptr;
    return table != nullptr;
  }
  void use_direct() { table = nullptr; }
  bool tabulated() const { return table != nullptr; }

  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    Vector9<S> U;
    for (int i = 0; i < 3; ++i) U(i) = S(0.0);
    if (table) {
      Vec6 q, qd, uff;
      table->evaluate(t + cycle->period * phi0, q, qd, uff);
      for (int i = 3; i < kNq; ++i) U(i) = uff(i - 3) + P(i) * (q(i - 3) - x(i)) + D(i) * (qd(i - 3) - x(kNq + i));
      return U;
    }
    Vec9 q, qd, qdd;
    cycle->evaluate(t + cycle->period * phi0, q, qd, qdd);
    const Vec9 uff = inverse_dynamics<double>(*model, q, qd, qdd);
    // The HAT is unactuated (eq. 2.8: U_ff vanishes there on x_r, up to the table's error).
    for (int i = 3; i < kNq; ++i) U(i) = uff(i) + P(i) * (q(i) - x(i)) + D(i) * (qd(i) - x(kNq + i));
    return U;
  }
};

}  // namespace flexgait
