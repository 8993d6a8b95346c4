// The immutable model: parameters plus the constants of the planar chain derived from them once.
#pragma once

#include "flexgait/model/parameters.hpp"

namespace flexgait {

// Internally the dynamics use absolute segment coordinates
//   z = (x, y, psi_hat, psi_thigh_l, psi_shank_l, psi_foot_l, psi_thigh_r, psi_shank_r, psi_foot_r),
// a constant affine map of q (docs/model.md, "Internal coordinates"). Every segment vector is
// rho * u(psi) with u(a) = (sin a, -cos a), which makes J, B, K, G sums of cos/sin of single angles.
class Model {
 public:
  explicit Model(const Parameters& p = Parameters{});

  const Parameters& parameters() const { return p_; }
  double total_mass() const { return m_total_; }
  double body_weight() const { return m_total_ * p_.gravity; }

  // Leg segment s = 0 thigh, 1 shank, 2 foot. C_[s]: first mass moment about the segment's
  // proximal joint of everything from s down; D_[s][t]: second moments coupling s and t.
  double m_total_, m_leg_;
  double C_hat_, D_hat_hat_;   // hip offset l0 times the two legs' mass (and l0^2 times it)
  double C_[3], D_[3][3], D_hat_[3];
  double I_hat_, I_[3];
  // Foot: psi_foot = phi_foot + foot_com_angle_ is the direction of the ankle-toe line
  // (phi_foot = sole angle, 0 = sole perpendicular to the shank at neutral ankle).
  double foot_com_angle_;
  double toe_radius_, heel_radius_;  // ankle to toe / heel distance
  double heel_angle_;                // heel direction relative to psi_foot
  double cos_heel_, sin_heel_;
  double toe_forward_;               // toe position along the sole, ahead of the ankle

 private:
  Parameters p_;
};

}  // namespace flexgait
