// Equations of motion J(q) qdd + B(q, w) + K(q) + G(q, w) = U (paper eq. 2.4-2.5),
// templated on the scalar type so that forward-mode AD gives their exact derivatives.
#pragma once

#include "flexgait/contact/contact.hpp"

namespace flexgait {

namespace detail {

// Mass matrix in z: base block (x, y, psi_hat) couples with each leg block; the legs do not
// couple with each other. Stored as the blocks that the forward solve needs.
template <class S> struct ChainMass {
  S bb[3][3];
  S bl[2][3][3];  // rows x, y, psi_hat; columns thigh, shank, foot
  S ll[2][3][3];
};

template <class S> ChainMass<S> chain_mass(const Model& m, const ChainState<S>& cs) {
  ChainMass<S> M;
  const S& c0 = cs.c[2];
  const S& s0 = cs.s[2];
  M.bb[0][0] = S(m.m_total_);
  M.bb[1][1] = S(m.m_total_);
  M.bb[0][1] = M.bb[1][0] = S(0.0);
  M.bb[0][2] = M.bb[2][0] = m.C_hat_ * c0;
  M.bb[1][2] = M.bb[2][1] = m.C_hat_ * s0;
  M.bb[2][2] = S(m.D_hat_hat_ + m.I_hat_);
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0);
    for (int a = 0; a < 3; ++a) {
      const S& ca = cs.c[t + a];
      const S& sa = cs.s[t + a];
      M.bl[side][0][a] = m.C_[a] * ca;
      M.bl[side][1][a] = m.C_[a] * sa;
      M.bl[side][2][a] = m.D_hat_[a] * (c0 * ca + s0 * sa);
      M.ll[side][a][a] = S(m.D_[a][a] + m.I_[a]);
      for (int b = a + 1; b < 3; ++b) {
        M.ll[side][a][b] = M.ll[side][b][a] = m.D_[a][b] * (ca * cs.c[t + b] + sa * cs.s[t + b]);
      }
    }
  }
  return M;
}

// Velocity-product (Coriolis/centrifugal) terms b_z, in z.
template <class S> void chain_coriolis(const Model& m, const ChainState<S>& cs, S* bz) {
  S w2[9];
  for (int i = 2; i < 9; ++i) w2[i] = cs.zd[i] * cs.zd[i];
  // x, y rows: -sum C_k sin(psi_k) psi_k'^2, +sum C_k cos(psi_k) psi_k'^2
  bz[0] = -m.C_hat_ * cs.s[2] * w2[2];
  bz[1] = m.C_hat_ * cs.c[2] * w2[2];
  bz[2] = S(0.0);
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0);
    for (int a = 0; a < 3; ++a) {
      bz[0] -= m.C_[a] * cs.s[t + a] * w2[t + a];
      bz[1] += m.C_[a] * cs.c[t + a] * w2[t + a];
      // sin(psi_j - psi_k) = s_j c_k - c_j s_k
      const S s0a = cs.s[2] * cs.c[t + a] - cs.c[2] * cs.s[t + a];
      bz[2] += m.D_hat_[a] * s0a * w2[t + a];
    }
    for (int a = 0; a < 3; ++a) {
      const S sa0 = cs.s[t + a] * cs.c[2] - cs.c[t + a] * cs.s[2];
      S acc = m.D_hat_[a] * sa0 * w2[2];
      for (int b = 0; b < 3; ++b) {
        if (b == a) continue;
        const S sab = cs.s[t + a] * cs.c[t + b] - cs.c[t + a] * cs.s[t + b];
        acc += m.D_[a][b] * sab * w2[t + b];
      }
      bz[t + a] = acc;
    }
  }
}

// Gravity k_z = dV/dz, V = g sum m_b y_b.
template <class S> void chain_gravity(const Model& m, const ChainState<S>& cs, S* kz) {
  const double g = m.parameters().gravity;
  kz[0] = S(0.0);
  kz[1] = S(m.m_total_ * g);
  kz[2] = g * m.C_hat_ * cs.s[2];
  for (int side = 0; side < 2; ++side) {
    const int t = chain::leg(side, 0);
    for (int a = 0; a < 3; ++a) kz[t + a] = g * m.C_[a] * cs.s[t + a];
  }
}

// Inverse of a symmetric positive definite 3x3 by its adjugate: one division and no square
// root, which keeps the latency-bound 9x9 solve short. The blocks are well conditioned
// (a leg's inertia about its own joints; the base Schur complement), so this loses nothing
// against a factorization.
template <class S> void inverse3_sym(const S A[3][3], S out[3][3]) {
  const S c00 = A[1][1] * A[2][2] - A[1][2] * A[1][2];
  const S c01 = A[0][2] * A[1][2] - A[0][1] * A[2][2];
  const S c02 = A[0][1] * A[1][2] - A[0][2] * A[1][1];
  const S c11 = A[0][0] * A[2][2] - A[0][2] * A[0][2];
  const S c12 = A[0][2] * A[0][1] - A[0][0] * A[1][2];
  const S c22 = A[0][0] * A[1][1] - A[0][1] * A[0][1];
  const S inv_det = 1.0 / (A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02);
  out[0][0] = c00 * inv_det;
  out[0][1] = out[1][0] = c01 * inv_det;
  out[0][2] = out[2][0] = c02 * inv_det;
  out[1][1] = c11 * inv_det;
  out[1][2] = out[2][1] = c12 * inv_det;
  out[2][2] = c22 * inv_det;
}

// Solve M_z zdd = rhs by eliminating the two legs onto the base (Schur complement): the legs
// are decoupled given the base, so the 9x9 solve is three 3x3 inversions.
template <class S> void chain_solve(const ChainMass<S>& M, const S* rhs, S* zdd) {
  S schur[3][3];
  S rb[3] = {rhs[0], rhs[1], rhs[2]};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) schur[i][j] = M.bb[i][j];
  S W[2][3][3], r[2][3];  // W = M_ll^-1 M_lb (leg row a, base column j), r = M_ll^-1 rhs_l
  for (int side = 0; side < 2; ++side) {
    S Minv[3][3];
    inverse3_sym(M.ll[side], Minv);
    const S* rl = rhs + 3 + 3 * side;
    for (int a = 0; a < 3; ++a) {
      r[side][a] = Minv[a][0] * rl[0] + Minv[a][1] * rl[1] + Minv[a][2] * rl[2];
      for (int j = 0; j < 3; ++j)
        W[side][a][j] = Minv[a][0] * M.bl[side][j][0] + Minv[a][1] * M.bl[side][j][1] + Minv[a][2] * M.bl[side][j][2];
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j)
        schur[i][j] -= M.bl[side][i][0] * W[side][0][j] + M.bl[side][i][1] * W[side][1][j] + M.bl[side][i][2] * W[side][2][j];
      rb[i] -= M.bl[side][i][0] * r[side][0] + M.bl[side][i][1] * r[side][1] + M.bl[side][i][2] * r[side][2];
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < i; ++j) schur[i][j] = schur[j][i];
  S Sinv[3][3];
  inverse3_sym(schur, Sinv);
  for (int i = 0; i < 3; ++i) zdd[i] = Sinv[i][0] * rb[0] + Sinv[i][1] * rb[1] + Sinv[i][2] * rb[2];
  for (int side = 0; side < 2; ++side)
    for (int a = 0; a < 3; ++a)
      zdd[3 + 3 * side + a] = r[side][a] - (W[side][a][0] * zdd[0] + W[side][a][1] * zdd[1] + W[side][a][2] * zdd[2]);
}

template <class S> void chain_mass_times(const ChainMass<S>& M, const S* v, S* out) {
  for (int i = 0; i < 3; ++i) {
    out[i] = M.bb[i][0] * v[0] + M.bb[i][1] * v[1] + M.bb[i][2] * v[2];
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < 3; ++a) out[i] += M.bl[side][i][a] * v[3 + 3 * side + a];
  }
  for (int side = 0; side < 2; ++side)
    for (int a = 0; a < 3; ++a) {
      S acc = M.bl[side][0][a] * v[0] + M.bl[side][1][a] * v[1] + M.bl[side][2][a] * v[2];
      for (int b = 0; b < 3; ++b) acc += M.ll[side][a][b] * v[3 + 3 * side + b];
      out[3 + 3 * side + a] = acc;
    }
}

// z-space form of the right-hand side: rhs_z = A^-T U - b_z - k_z + Q_contact.
template <class S, class Du>
void chain_rhs(const Model& m, const ChainState<S>& cs, const Eigen::MatrixBase<Du>& U, S* rhs, Vector2<S>* force) {
  S bz[9], kz[9];
  chain_coriolis(m, cs, bz);
  chain_gravity(m, cs, kz);
  q_force_to_chain<S>(U, rhs);
  for (int i = 0; i < 9; ++i) rhs[i] -= bz[i] + kz[i];
  Vector2<S> f_local[kNumContacts];
  contact_forces_chain<S>(m, cs, force ? force : f_local, rhs);
}

}  // namespace detail

// J(q): the 9x9 inertia matrix of eq. (2.4), J = Aᵀ M_z A.
template <class S, class Dq> Matrix9<S> mass_matrix(const Model& model, const Eigen::MatrixBase<Dq>& q) {
  detail::require_finite(q, "q", coordinate_name);
  const ChainState<S> cs = chain_state<S>(model, q, Vector9<S>::Zero());
  const detail::ChainMass<S> M = detail::chain_mass(model, cs);
  Matrix9<S> J;
  for (int j = 0; j < kNq; ++j) {  // column j: J e_j = Aᵀ (M_z (A e_j))
    Vector9<S> e = Vector9<S>::Zero();
    e(j) = S(1.0);
    S ze[9], mz[9];
    q_to_chain_rate<S>(e, ze);
    detail::chain_mass_times(M, ze, mz);
    J.col(j) = chain_force_to_q<S>(mz);
  }
  return J;
}

// B(q, w): centrifugal and Coriolis terms (N or N m per coordinate).
template <class S, class Dq, class Dw>
Vector9<S> coriolis(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  S bz[9];
  detail::chain_coriolis(model, cs, bz);
  return chain_force_to_q<S>(bz);
}

// K(q): gravitational generalized force dV/dq.
template <class S, class Dq> Vector9<S> gravity(const Model& model, const Eigen::MatrixBase<Dq>& q) {
  detail::require_finite(q, "q", coordinate_name);
  const ChainState<S> cs = chain_state<S>(model, q, Vector9<S>::Zero());
  S kz[9];
  detail::chain_gravity(model, cs, kz);
  return chain_force_to_q<S>(kz);
}

// qdd = J^-1 (U - B - K - G). U is a full 9-vector; its first three rows (HAT) are zero in the
// physical model but accepted, since the feed-forward of eq. (2.6) is written that way.
template <class S, class Dq, class Dw, class Du>
Vector9<S> forward_dynamics(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w,
                            const Eigen::MatrixBase<Du>& U) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  detail::require_finite(U, "U", coordinate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  S rhs[9], zdd[9];
  detail::chain_rhs<S>(model, cs, U, rhs, nullptr);
  detail::chain_solve(detail::chain_mass(model, cs), rhs, zdd);
  return chain_acc_to_q<S>(zdd);
}

// U = J qdd + B + K + G (the generalized force that produces qdd), eq. (2.6).
template <class S, class Dq, class Dw, class Da>
Vector9<S> inverse_dynamics(const Model& model, const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dw>& w,
                            const Eigen::MatrixBase<Da>& qdd) {
  detail::require_finite(q, "q", coordinate_name);
  detail::require_finite(w, "omega", detail::rate_name);
  detail::require_finite(qdd, "qdd", coordinate_name);
  const ChainState<S> cs = chain_state<S>(model, q, w);
  S zdd[9], mz[9], rhs0[9];
  q_to_chain_rate<S>(qdd, zdd);
  detail::chain_mass_times(detail::chain_mass(model, cs), zdd, mz);
  detail::chain_rhs<S>(model, cs, Vector9<S>::Zero(), rhs0, nullptr);  // -b - k + Q_c
  for (int i = 0; i < 9; ++i) mz[i] -= rhs0[i];
  return chain_force_to_q<S>(mz);
}

}  // namespace flexgait
