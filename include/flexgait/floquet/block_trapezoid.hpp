// The stepping shared by the gain-affine fast path (monodromy_affine) and the intermittent
// monodromy (monodromy_intermittent): the trapezoidal rule for dX/dt = D(t) X on the blocks of
// D = [[0, I], [A21, A22]] (dq/dt = omega, so the top rows never depend on gains or law;
// variational_grid checks it), and the bottom rows of D along x_r from the grid.
#pragma once

#include "flexgait/floquet/affine.hpp"

#include <Eigen/LU>

namespace flexgait::detail {

// The bottom rows [A21, A22] of D at grid point k + s (s in [0, 1]: D0 and J^-1 linear between
// grid points) under gains P, D: D0 - [[0, 0], [J^-1 P, J^-1 D]]. At s = 0 the grid's own
// values, bit for bit (what monodromy_affine uses). `KM` (9 x 18, or null) adds a feedback
// U = -KM x~ on top: -J^-1 KM (SMC's window term K+ Pi_u).
inline void bottom_rows(const VariationalGrid& g, int k, double s, const Vec9& P, const Vec9& D, const Mat9x18* KM,
                        Mat9x18& B) {
  const std::size_t i = static_cast<std::size_t>(k);
  Mat9 Ji;
  if (s == 0.0) {
    B = g.D0[i].bottomRows<9>();
    Ji = g.J_inv[i];
  } else {
    B = (1.0 - s) * g.D0[i].bottomRows<9>() + s * g.D0[i + 1].bottomRows<9>();
    Ji = (1.0 - s) * g.J_inv[i] + s * g.J_inv[i + 1];
  }
  for (int j = 0; j < 9; ++j) {
    B.col(j) -= P(j) * Ji.col(j);
    B.col(9 + j) -= D(j) * Ji.col(j);
  }
  if (KM) B.noalias() -= Ji * *KM;
}

// X = [X1; X2] advanced by trapezoidal steps (I - a A1) X_new = (I + a A0) X, a = h/2, on the
// blocks: with R = (I + a A0) X, i.e. R1 = X1 + a X2 and R2 = X2 + a B0 X, the first block row
// gives Y1 = R1 + a Y2 and the second (I - a A22 - a^2 A21) Y2 = R2 + a A21 R1: a 9x9 solve
// instead of the 18x18 one. Starts at X = I.
struct BlockTrapezoid {
  Mat9x18 X1, X2;
  BlockTrapezoid() {
    X1.setZero();
    X2.setZero();
    X1.leftCols<9>().setIdentity();
    X2.rightCols<9>().setIdentity();
  }
  // B0, B1: the bottom rows of D at the step's two ends.
  void step(double a, const Mat9x18& B0, const Mat9x18& B1) {
    Mat9x18 R1 = X1 + a * X2;
    Mat9x18 R2 = X2;
    R2.noalias() += a * (B0.leftCols<9>().lazyProduct(X1) + B0.rightCols<9>().lazyProduct(X2));
    R2.noalias() += a * B1.leftCols<9>().lazyProduct(R1);
    Mat9 S = -a * B1.rightCols<9>() - (a * a) * B1.leftCols<9>();
    S.diagonal().array() += 1.0;
    X2 = Eigen::PartialPivLU<Mat9>(S).solve(R2);
    X1 = R1 + a * X2;
  }
  // X <- M X, for a product of steps formed elsewhere (the shared stretches of many laws).
  void apply(const Mat18& M) {
    const Mat9x18 Y1 = X1;
    X1 = M.topLeftCorner<9, 9>() * Y1 + M.topRightCorner<9, 9>() * X2;
    X2 = M.bottomLeftCorner<9, 9>() * Y1 + M.bottomRightCorner<9, 9>() * X2;
  }
  Mat18 matrix() const {
    Mat18 X;
    X << X1, X2;
    return X;
  }
};

}  // namespace flexgait::detail
