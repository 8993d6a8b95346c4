// Joint impedance: feed-forward plus PD feedback about a target state (paper eq. 2.6-2.7).
#pragma once

#include "flexgait/model/types.hpp"

namespace flexgait {

// The paper's D on every joint (N m s/rad), held fixed while P is swept (§3).
constexpr double kPaperD = 10.0;

// Gains per joint (ankle, knee, hip), the same on both legs as in the paper: P in N m/rad,
// D in N m s/rad.
struct JointGains {
  double ankle = 0.0, knee = 0.0, hip = 0.0;
};

// Diagonal gain matrix diag(0, 0, 0, a, k, h, a, k, h) of eq. (2.7), as its diagonal.
inline Vec9 gain_diagonal(const JointGains& g) {
  Vec9 d;
  d << 0, 0, 0, g.ankle, g.knee, g.hip, g.ankle, g.knee, g.hip;
  return d;
}

namespace detail {
// Gains (a 9-vector diagonal) must be finite and >= 0; hat_unactuated: the first three (theta,
// x, y) must be 0 as well (the HAT has no actuator, eq. 2.7). Throws std::invalid_argument
// naming the entry and its value.
inline void require_gains(const Vec9& g, const char* what, bool hat_unactuated) {
  for (int i = 0; i < kNq; ++i) {
    std::ostringstream s;
    s << what << "[" << i << "] (" << coordinate_name(i) << ")";
    if (hat_unactuated && i < 3 && g(i) != 0.0) {
      s << " must be 0: the HAT is unactuated (eq. 2.7), only the joint entries 3..8 may be set; got " << g(i);
      throw std::invalid_argument(s.str());
    }
    require_nonnegative(g(i), s.str().c_str());
  }
}
}  // namespace detail

// U = u_ff + P (q_ref - q) + D (omega_ref - omega), with constant targets: holds a posture
// (standing, a drop test). Time-varying references (eq. 2.7 with qbar(t)) are built on the same form.
struct PDControl {
  Vec9 q_ref = Vec9::Zero();
  Vec9 omega_ref = Vec9::Zero();
  Vec9 u_ff = Vec9::Zero();
  Vec9 P = Vec9::Zero();  // diagonal; HAT rows are zero in the paper's model
  Vec9 D = Vec9::Zero();

  PDControl() = default;
  PDControl(const Vec9& q_target, const JointGains& p, const JointGains& d)
      : q_ref(q_target), P(gain_diagonal(p)), D(gain_diagonal(d)) {
    validate();
  }

  // Targets and feed-forward finite, gains finite and >= 0; std::invalid_argument naming the member.
  void validate() const {
    detail::require_finite(q_ref, "q_ref", coordinate_name);
    detail::require_finite(omega_ref, "omega_ref", detail::rate_name);
    detail::require_finite(u_ff, "u_ff", coordinate_name);
    detail::require_gains(P, "P", false);
    detail::require_gains(D, "D", false);
  }

  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double /*t*/) const {
    Vector9<S> U;
    for (int i = 0; i < kNq; ++i)
      U(i) = u_ff(i) + P(i) * (q_ref(i) - x(i)) + D(i) * (omega_ref(i) - x(kNq + i));
    return U;
  }
};

}  // namespace flexgait
