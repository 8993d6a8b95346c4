// The stepping shared by the gain-affine fast path (monodromy_affine) and the intermittent
// monodromy (monodromy_intermittent): the trapezoidal rule for dX/dt = D(t) X on the blocks of
// D = [[0, I], [A21, A22]] (dq/dt = omega, so the top rows never depend on gains or law;
// variational_grid checks it), and the bottom rows of D along x_r from the grid.
#pragma once

#include "flexgait/floquet/affine.hpp"

#include <cmath>

namespace flexgait::detail {

// Solves S Y = R for the 18 right-hand sides of R in place: Gaussian elimination with partial
// pivoting (the algorithm of PartialPivLU) on rows of R stored contiguously. Eigen's general
// LU and triangular solves pack and block for these 9 x 9 and 9 x 18 sizes and were half the
// fast path's time (bench/bench_floquet.cpp).
inline void solve9x18(Mat9 S, Mat9x18& R) {
  using RowMajor9x18 = Eigen::Matrix<double, 9, 18, Eigen::RowMajor>;
  RowMajor9x18 Y = R;
  for (int k = 0; k < 9; ++k) {
    int p = k;
    double best = std::abs(S(k, k));
    for (int i = k + 1; i < 9; ++i)
      if (std::abs(S(i, k)) > best) {
        best = std::abs(S(i, k));
        p = i;
      }
    if (p != k) {
      S.row(k).swap(S.row(p));
      Y.row(k).swap(Y.row(p));
    }
    const double inv = 1.0 / S(k, k);
    for (int i = k + 1; i < 9; ++i) {
      const double l = S(i, k) * inv;
      for (int j = k + 1; j < 9; ++j) S(i, j) -= l * S(k, j);
      Y.row(i) -= l * Y.row(k);
    }
  }
  for (int k = 8; k >= 0; --k) {
    Y.row(k) /= S(k, k);
    for (int i = 0; i < k; ++i) Y.row(i) -= S(i, k) * Y.row(k);
  }
  R = Y;
}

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
    const Mat9x18 BX = B0.leftCols<9>().lazyProduct(X1) + B0.rightCols<9>().lazyProduct(X2);
    advance(a, BX, B1);
  }
  // The same step when the previous one ended with these B0 (D continuous across the step
  // boundary, as on the fast path's grid): B0 X, two of the step's three 9 x 9 by 9 x 18
  // products, is taken from the previous step's implicit relation instead (bx_ below), which
  // holds it to round-off. Falls back to step() after apply() or at the start.
  void step_continued(double a, const Mat9x18& B0, const Mat9x18& B1) {
    if (!has_bx_) return step(a, B0, B1);
    const Mat9x18 BX = bx_;
    advance(a, BX, B1);
  }
  // X <- M X, for a product of steps formed elsewhere (the shared stretches of many laws).
  void apply(const Mat18& M) {
    has_bx_ = false;
    const Mat9x18 Y1 = X1;
    X1 = M.topLeftCorner<9, 9>() * Y1 + M.topRightCorner<9, 9>() * X2;
    X2 = M.bottomLeftCorner<9, 9>() * Y1 + M.bottomRightCorner<9, 9>() * X2;
  }
  Mat18 matrix() const {
    Mat18 X;
    X << X1, X2;
    return X;
  }

 private:
  // bx_ = B1 X_new at the end of the last step: the second block row of the step reads
  // (I - a A22 - a^2 A21) Y2 = R2 + a A21 R1, i.e. a (A22 + a A21) Y2 = Y2 - R2 - a A21 R1, so
  // B1 Y = A21 Y1 + A22 Y2 = A21 R1 + (Y2 - R2) / a — no product with Y.
  Mat9x18 bx_;
  bool has_bx_ = false;

  void advance(double a, const Mat9x18& BX, const Mat9x18& B1) {
    const Mat9x18 R1 = X1 + a * X2;
    const Mat9x18 P = B1.leftCols<9>().lazyProduct(R1);  // A21 R1
    Mat9x18 R2 = X2 + a * BX + a * P;
    Mat9 S = -a * B1.rightCols<9>() - (a * a) * B1.leftCols<9>();
    S.diagonal().array() += 1.0;
    X2 = R2;
    solve9x18(S, X2);
    X1 = R1 + a * X2;
    bx_ = P + (X2 - R2) / a;
    has_bx_ = true;
  }
};

}  // namespace flexgait::detail
