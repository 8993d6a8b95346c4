// Planar forward kinematics of the seven-link biped, templated on the scalar type.
#pragma once

#include "flexgait/model/model.hpp"
#include "flexgait/model/types.hpp"

namespace flexgait {

// Absolute segment coordinates of a posture (see Model). Index map:
// 0 x, 1 y, 2 psi_hat, 3+3*side+s with s = 0 thigh, 1 shank, 2 foot.
template <class S> struct ChainState {
  S z[9], zd[9];
  S c[9], s[9];  // cos, sin of z[2..8]
};

namespace chain {
inline constexpr int leg(int side, int seg) { return 3 + 3 * side + seg; }
}  // namespace chain

// q -> z is the affine map z = A q + a (docs/model.md): the angle of each segment follows from
// the HAT tilt and the joint angles (hip and knee flexion positive, ankle dorsiflexion positive).
template <class S, class Dq, class Dw>
ChainState<S> chain_state(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w) {
  using std::cos;
  using std::sin;
  ChainState<S> cs;
  cs.z[0] = q(kX);
  cs.z[1] = q(kY);
  cs.zd[0] = w(kX);
  cs.zd[1] = w(kY);
  cs.z[2] = -q(kTheta);
  cs.zd[2] = -w(kTheta);
  for (int side = 0; side < 2; ++side) {
    const int o = 3 * side;
    const int t = chain::leg(side, 0);
    cs.z[t] = q(kHipLeft + o) - q(kTheta);
    cs.zd[t] = w(kHipLeft + o) - w(kTheta);
    cs.z[t + 1] = cs.z[t] - q(kKneeLeft + o);
    cs.zd[t + 1] = cs.zd[t] - w(kKneeLeft + o);
    cs.z[t + 2] = cs.z[t + 1] + q(kAnkleLeft + o) + model.foot_com_angle_;
    cs.zd[t + 2] = cs.zd[t + 1] + w(kAnkleLeft + o);
  }
  for (int i = 2; i < 9; ++i) {
    cs.c[i] = cos(cs.z[i]);
    cs.s[i] = sin(cs.z[i]);
  }
  return cs;
}

// Aᵀ: a generalized force expressed in z (per segment) -> in q (per joint), eq. (2.4) rows.
template <class S> Vector9<S> chain_force_to_q(const S* wz) {
  Vector9<S> out;
  out(kX) = wz[0];
  out(kY) = wz[1];
  S theta = -wz[2];
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0), o = 3 * side;
    const S foot = wz[t + 2];
    const S shank_down = wz[t + 1] + foot;
    const S thigh_down = wz[t] + shank_down;
    out(kHipLeft + o) = thigh_down;
    out(kKneeLeft + o) = -shank_down;
    out(kAnkleLeft + o) = foot;
    theta -= thigh_down;
  }
  out(kTheta) = theta;
  return out;
}

// A⁻ᵀ: joint-space generalized force U -> per-segment force in z.
template <class S, class Du> void q_force_to_chain(const Eigen::MatrixBase<Du>& U, S* wz) {
  wz[0] = U(kX);
  wz[1] = U(kY);
  wz[2] = -U(kTheta) - U(kHipLeft) - U(kHipRight);
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0), o = 3 * side;
    wz[t + 2] = U(kAnkleLeft + o);
    wz[t + 1] = -U(kKneeLeft + o) - U(kAnkleLeft + o);
    wz[t] = U(kHipLeft + o) + U(kKneeLeft + o);
  }
}

// A⁻¹: z accelerations -> q accelerations.
template <class S> Vector9<S> chain_acc_to_q(const S* zdd) {
  Vector9<S> out;
  out(kTheta) = -zdd[2];
  out(kX) = zdd[0];
  out(kY) = zdd[1];
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0), o = 3 * side;
    out(kHipLeft + o) = zdd[t] - zdd[2];
    out(kKneeLeft + o) = zdd[t] - zdd[t + 1];
    out(kAnkleLeft + o) = zdd[t + 2] - zdd[t + 1];
  }
  return out;
}

// A: q velocities (or accelerations) -> z.
template <class S, class Dv> void q_to_chain_rate(const Eigen::MatrixBase<Dv>& v, S* zd) {
  zd[0] = v(kX);
  zd[1] = v(kY);
  zd[2] = -v(kTheta);
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0), o = 3 * side;
    zd[t] = v(kHipLeft + o) - v(kTheta);
    zd[t + 1] = zd[t] - v(kKneeLeft + o);
    zd[t + 2] = zd[t + 1] + v(kAnkleLeft + o);
  }
}

// Landmarks for stick figures and contact (m, world frame: x forward, y up).
template <class S> struct BodyPoints {
  Vector2<S> hat_com, hip, hat_top;
  Vector2<S> knee[2], ankle[2], heel[2], toe[2];
  Vector2<S> thigh_com[2], shank_com[2], foot_com[2];
};

template <class S, class Dq> BodyPoints<S> body_points(const Model& model, const Eigen::MatrixBase<Dq>& q) {
  detail::require_finite(q, "q", coordinate_name);
  const auto& p = model.parameters();
  const Vector9<S> zero = Vector9<S>::Zero();
  const ChainState<S> cs = chain_state<S>(model, q, zero);
  auto u = [&](int i) { return Vector2<S>(cs.s[i], -cs.c[i]); };
  BodyPoints<S> b;
  b.hat_com = Vector2<S>(cs.z[0], cs.z[1]);
  b.hip = b.hat_com + p.com_hat * u(2);
  b.hat_top = b.hip - p.length_hat * u(2);
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0);
    b.thigh_com[side] = b.hip + p.com_thigh * u(t);
    b.knee[side] = b.hip + p.length_thigh * u(t);
    b.shank_com[side] = b.knee[side] + p.com_shank * u(t + 1);
    b.ankle[side] = b.knee[side] + p.length_shank * u(t + 1);
    b.foot_com[side] = b.ankle[side] + p.com_foot * u(t + 2);
    b.toe[side] = b.ankle[side] + model.toe_radius_ * u(t + 2);
    const S ch = cs.c[t + 2] * model.cos_heel_ - cs.s[t + 2] * model.sin_heel_;
    const S sh = cs.s[t + 2] * model.cos_heel_ + cs.c[t + 2] * model.sin_heel_;
    b.heel[side] = b.ankle[side] + model.heel_radius_ * Vector2<S>(sh, -ch);
  }
  return b;
}

// Whole-body centre of mass (m).
template <class S, class Dq> Vector2<S> center_of_mass(const Model& model, const Eigen::MatrixBase<Dq>& q) {
  const auto& p = model.parameters();
  const BodyPoints<S> b = body_points<S>(model, q);
  Vector2<S> sum = p.mass_hat * b.hat_com;
  for (int side = 0; side < 2; ++side)
    sum += p.mass_thigh * b.thigh_com[side] + p.mass_shank * b.shank_com[side] + p.mass_foot * b.foot_com[side];
  return sum / model.total_mass();
}

}  // namespace flexgait
