#include "flexgait/model/model.hpp"

#include <cmath>

namespace flexgait {

Model::Model(const Parameters& p) : p_(p) {
  p_.validate();
  const double m[3] = {p.mass_thigh, p.mass_shank, p.mass_foot};
  const double com[3] = {p.com_thigh, p.com_shank, p.com_foot};
  const double len[3] = {p.length_thigh, p.length_shank, 0.0};  // nothing distal to the foot
  m_leg_ = m[0] + m[1] + m[2];
  m_total_ = p.mass_hat + 2.0 * m_leg_;
  for (int s = 0; s < 3; ++s) {
    double distal = 0.0;
    for (int t = s + 1; t < 3; ++t) distal += m[t];
    C_[s] = m[s] * com[s] + distal * len[s];
  }
  for (int s = 0; s < 3; ++s) {
    for (int t = 0; t < 3; ++t) {
      if (s == t) {
        double distal = 0.0;
        for (int u = s + 1; u < 3; ++u) distal += m[u];
        D_[s][t] = m[s] * com[s] * com[s] + distal * len[s] * len[s];
      } else {
        const int a = s < t ? s : t, b = s < t ? t : s;  // a proximal to b
        D_[s][t] = C_[b] * len[a];
      }
    }
    D_hat_[s] = p.com_hat * C_[s];
  }
  C_hat_ = 2.0 * m_leg_ * p.com_hat;
  D_hat_hat_ = 2.0 * m_leg_ * p.com_hat * p.com_hat;
  I_hat_ = p.inertia_hat;
  I_[0] = p.inertia_thigh;
  I_[1] = p.inertia_shank;
  I_[2] = p.inertia_foot;

  // Foot frame: sole direction e = u(phi + pi/2), downward normal u(phi). Toe at
  // (toe_forward, -foot_height), heel at (-heel_offset, -foot_height) in (along-sole, up).
  const double h = p.foot_height;
  toe_forward_ = std::sqrt(p.length_foot * p.length_foot - h * h);
  foot_com_angle_ = std::atan2(toe_forward_, h);
  toe_radius_ = p.length_foot;
  heel_radius_ = std::hypot(p.heel_offset, h);
  heel_angle_ = std::atan2(-p.heel_offset, h) - foot_com_angle_;
  cos_heel_ = std::cos(heel_angle_);
  sin_heel_ = std::sin(heel_angle_);
}

}  // namespace flexgait
