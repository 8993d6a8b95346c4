// Ground contact at heel and toe of each foot: a cubic Hunt-Crossley vertical law and a
// smooth Coulomb friction law, functions of the point's height and velocity only, so the
// state stays 18-dimensional and the model is invariant under a shift of x (docs/model.md).
#pragma once

#include "flexgait/model/kinematics.hpp"

namespace flexgait {

// Position (m) and velocity (m/s) of each contact point, and the data needed to map a force at
// the point to generalized forces.
template <class S> struct ContactKinematics {
  Vector2<S> position[kNumContacts], velocity[kNumContacts];
  S cf[kNumContacts], sf[kNumContacts];  // cos, sin of the point's direction from the ankle
};

template <class S> ContactKinematics<S> contact_kinematics(const Model& model, const ChainState<S>& cs) {
  const auto& p = model.parameters();
  ContactKinematics<S> k;
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0);
    const double rho[3] = {p.length_thigh, p.length_shank, 0.0};
    // ankle = (x, y) + l0 u(psi_hat) + L3 u(psi_thigh) + L2 u(psi_shank), u(a) = (sin a, -cos a)
    S ax = cs.z[0] + p.com_hat * cs.s[2];
    S ay = cs.z[1] - p.com_hat * cs.c[2];
    S avx = cs.zd[0] + p.com_hat * cs.c[2] * cs.zd[2];
    S avy = cs.zd[1] + p.com_hat * cs.s[2] * cs.zd[2];
    for (int s = 0; s < 2; ++s) {
      ax += rho[s] * cs.s[t + s];
      ay -= rho[s] * cs.c[t + s];
      avx += rho[s] * cs.c[t + s] * cs.zd[t + s];
      avy += rho[s] * cs.s[t + s] * cs.zd[t + s];
    }
    const int f = t + 2;
    const S ch = cs.c[f] * model.cos_heel_ - cs.s[f] * model.sin_heel_;
    const S sh = cs.s[f] * model.cos_heel_ + cs.c[f] * model.sin_heel_;
    const int ih = 2 * side, it = 2 * side + 1;
    k.cf[ih] = ch;
    k.sf[ih] = sh;
    k.cf[it] = cs.c[f];
    k.sf[it] = cs.s[f];
    const double r[2] = {model.heel_radius_, model.toe_radius_};
    for (int j = 0; j < 2; ++j) {
      const int i = 2 * side + j;
      k.position[i] = Vector2<S>(ax + r[j] * k.sf[i], ay - r[j] * k.cf[i]);
      k.velocity[i] = Vector2<S>(avx + r[j] * k.cf[i] * cs.zd[f], avy + r[j] * k.sf[i] * cs.zd[f]);
    }
  }
  return k;
}

// Force (Fx, Fy) in N on a point at height y (m) moving at (vx, vy) (m/s); ground at y = 0.
//   d = max(0, -y),  Fy = k d^3 s(1 - c vy),  s(z) = (z + sqrt(z^2 + eps^2)) / 2,
//   Fx = -mu Fy sigma(vx / v0),  sigma(r) = r / sqrt(1 + r^2).
// d^3 makes Fy and its first two derivatives vanish at touchdown (C^2); s() keeps Fy >= 0
// when the point lifts off faster than 1/c, without the kink of max(0, .). sigma is a smooth
// Coulomb law with the slope at zero slip and the bound of a tanh law, without its exponential.
template <class S> Vector2<S> contact_force(const Parameters& p, const S& y, const S& vx, const S& vy) {
  using std::sqrt;
  if (!(detail::value_of(y) < 0.0)) return Vector2<S>(S(0.0), S(0.0));
  const S d = -y;
  const S zc = 1.0 - p.contact_damping * vy;
  const double eps = p.contact_smoothing;
  const S fy = p.contact_stiffness * d * d * d * (0.5 * (zc + sqrt(zc * zc + eps * eps)));
  const S r = vx / p.friction_velocity;
  const S fx = -p.friction_coefficient * fy * r / sqrt(1.0 + r * r);
  return Vector2<S>(fx, fy);
}

// Contact forces at the four points and their generalized force in z (added to wz).
template <class S>
void contact_forces_chain(const Model& model, const ChainState<S>& cs, Vector2<S>* force, S* wz) {
  const auto& p = model.parameters();
  const ContactKinematics<S> k = contact_kinematics(model, cs);
  const double rho[2] = {p.length_thigh, p.length_shank};
  const double r[2] = {model.heel_radius_, model.toe_radius_};
  for (int i = 0; i < kNumContacts; ++i) {
    force[i] = contact_force<S>(p, k.position[i](1), k.velocity[i](0), k.velocity[i](1));
    if (!wz) continue;
    const S& fx = force[i](0);
    const S& fy = force[i](1);
    if (detail::value_of(k.position[i](1)) >= 0.0) continue;  // exact zero above ground
    const int side = i / 2, t = chain::leg(side, 0);
    // Q_psi = rho (Fx cos psi + Fy sin psi) for every segment vector between the HAT CoM and the point.
    wz[0] += fx;
    wz[1] += fy;
    wz[2] += p.com_hat * (fx * cs.c[2] + fy * cs.s[2]);
    for (int s = 0; s < 2; ++s) wz[t + s] += rho[s] * (fx * cs.c[t + s] + fy * cs.s[t + s]);
    wz[t + 2] += r[i % 2] * (fx * k.cf[i] + fy * k.sf[i]);
  }
}

// Contact forces (N), one row per point (heel_left, toe_left, heel_right, toe_right).
template <class S, class Dq, class Dw>
Eigen::Matrix<S, kNumContacts, 2> contact_forces(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  Vector2<S> f[kNumContacts];
  contact_forces_chain<S>(model, cs, f, nullptr);
  Eigen::Matrix<S, kNumContacts, 2> out;
  for (int i = 0; i < kNumContacts; ++i) out.row(i) = f[i].transpose();
  return out;
}

// Positions (m) and velocities (m/s) of the four contact points, rows as contact_forces.
template <class S, class Dq, class Dw>
void contact_points(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w,
                    Eigen::Matrix<S, kNumContacts, 2>& position, Eigen::Matrix<S, kNumContacts, 2>& velocity) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  const ContactKinematics<S> k = contact_kinematics(model, cs);
  for (int i = 0; i < kNumContacts; ++i) {
    position.row(i) = k.position[i].transpose();
    velocity.row(i) = k.velocity[i].transpose();
  }
}

// G of eq. (2.5): the ground reaction as a generalized force on the left-hand side,
// G = -sum_c J_c^T F_c (so J qdd + B + K + G = U).
template <class S, class Dq, class Dw>
Vector9<S> ground_reaction(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  S wz[9];
  for (auto& v : wz) v = S(0.0);
  Vector2<S> f[kNumContacts];
  contact_forces_chain<S>(model, cs, f, wz);
  return -chain_force_to_q<S>(wz);
}

}  // namespace flexgait
