// Everything TrackingLaw needs from the time alone — the joint rows of U_ff (eq. 2.6) and the
// joint reference qbar, qbar' (eq. 2.2) — as one periodic table of polynomials, so that a step
// of the walking loop does not evaluate six Fourier series, three septic Hermite tables and the
// inverse dynamics. The pieces lie on the HAT table's own knot grid (`per_interval` pieces per
// knot interval): inside a knot interval the HAT motion is one polynomial and the joints are
// entire functions, and the last piece ends on the HAT table's knot at T as the direct
// evaluation does (the seam, docs/gait.md). Evaluation: one fmod, one index, one Horner pass
// of degree kDegree over 18 outputs (vectorised, no allocation).
//
// Accuracy (measured at build time, max_error): qbar to 4e-15 rad, qbar' to 5e-14 rad/s, U_ff
// to 7e-9 N m (7e-11 of its largest value) on the designed walking gait, largest just after the
// heel strikes (1.4e-7 N m, 9e-10, on the optimised normative gait, whose HAT series is of order 60) — not round-off, and not the HAT accelerations' round-off either (taking those
// from the HAT tables' own arithmetic changed nothing); degree 13 or two pieces per interval gain
// one decade only. The cause is not pinned down (a candidate: U_ff's terms quadratic in the HAT
// rates, of degree 12 within an interval). A walking run under it stays as close to the direct
// evaluation's as one ulp of the start moves that one, so TrackingLaw reads it by default
// (tracking.hpp; docs/model.md).
#pragma once

#include "flexgait/model/model.hpp"
#include "flexgait/model/types.hpp"

#include <cmath>
#include <functional>
#include <vector>

namespace flexgait {

struct ReferenceCycle;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct FeedforwardTable {
  static constexpr int kDegree = 9;  // per piece, in sigma in [-1, 1]
  static constexpr int kOutputs = 18;
  // Rows 0-5: qbar of joints 3..8; rows 6-11: qbar'; rows 12-17: U_ff. Column k: sigma^k.
  using Coeffs = Eigen::Matrix<double, kOutputs, kDegree + 1>;
  using Values = Eigen::Matrix<double, kOutputs, 1>;

  double period = 0.0;
  int pieces = 0;
  double piece_length = 0.0;
  std::vector<Coeffs> coeffs;
  Parameters parameters;  // of the model whose inverse dynamics gave U_ff
  // Largest |table - direct evaluation| over 3 interior points per piece, per block (rad,
  // rad/s, N m), and its relative size against each block's largest magnitude.
  double max_error[3] = {0, 0, 0};
  double max_relative_error = 0.0;

  // The values at u = fmod(tau, period) in [0, period] (tau already shifted by T phi0).
  Values evaluate_reduced(double u) const {
    const double r = u / piece_length;
    int p = static_cast<int>(r);
    if (p >= pieces) p = pieces - 1;
    if (p < 0) p = 0;
    const double s = 2.0 * (r - p) - 1.0;
    const Coeffs& c = coeffs[static_cast<std::size_t>(p)];
    Values v = c.col(kDegree);
    for (int k = kDegree - 1; k >= 0; --k) v = v * s + c.col(k);
    return v;
  }
  static double reduce(double tau, double period) {
    double u = std::fmod(tau, period);
    if (u < 0) u += period;
    return u;
  }
  // qbar, qbar' and U_ff of the joints (3..8) at tau.
  void evaluate(double tau, Vec6& q, Vec6& qd, Vec6& uff) const {
    const Values g = evaluate_reduced(reduce(tau, period));
    q = g.segment<6>(0);
    qd = g.segment<6>(6);
    uff = g.segment<6>(12);
  }

  // True when the table was built with the inverse dynamics of this model.
  bool built_for(const Model& model) const;
};

// Builds the table of `cycle` under `model` (10 direct evaluations per piece, ~60 ms for the
// 4096-knot cycle) and measures its error against the direct evaluation.
// `interrupt` is asked every ~10 ms; asking to stop throws Interrupted.
FeedforwardTable feedforward_table(const Model& model, const ReferenceCycle& cycle, int per_interval = 1,
                                   const std::function<bool()>& interrupt = {});

}  // namespace flexgait
