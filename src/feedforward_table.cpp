#include "flexgait/gait/feedforward_table.hpp"

#include "flexgait/gait/reference_cycle.hpp"
#include "flexgait/integrators/simulation.hpp"
#include "flexgait/model/dynamics.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace flexgait {

namespace {

// The 18 values of the direct evaluation at u (no phase shift), in the table's row order.
FeedforwardTable::Values direct(const Model& model, const ReferenceCycle& cycle, double u) {
  Vec9 q, qd, qdd;
  cycle.evaluate(u, q, qd, qdd);
  const Vec9 uff = inverse_dynamics<double>(model, q, qd, qdd);
  FeedforwardTable::Values v;
  v << q.tail<6>(), qd.tail<6>(), uff.tail<6>();
  return v;
}

// The joint rows of U_ff of the direct evaluation at u.
Vec6 direct_feedforward(const Model& model, const ReferenceCycle& cycle, double u) {
  Vec9 q, qd, qdd;
  cycle.evaluate(u, q, qd, qdd);
  return inverse_dynamics<double>(model, q, qd, qdd).tail<6>();
}

}  // namespace

bool FeedforwardTable::built_for(const Model& model) const {
  const Parameters& p = model.parameters();
#define FLEXGAIT_SAME_FIELD(name, def, unit, sym, rule, doc) \
  if (!(p.name == parameters.name)) return false;
  FLEXGAIT_PARAMETER_LIST(FLEXGAIT_SAME_FIELD)
#undef FLEXGAIT_SAME_FIELD
  return true;
}

FeedforwardTable feedforward_table(const Model& model, const ReferenceCycle& cycle, int per_interval,
                                   const std::function<bool()>& interrupt) {
  if (per_interval < 1) throw std::invalid_argument("feedforward_table: per_interval must be >= 1, got " + std::to_string(per_interval));
  const int n = cycle.theta.intervals();
  if (n < 1 || !(cycle.period > 0.0)) throw std::invalid_argument("feedforward_table: the cycle has no HAT table");
  constexpr int N = FeedforwardTable::kDegree + 1;
  FeedforwardTable tab;
  tab.period = cycle.period;
  tab.pieces = n * per_interval;
  tab.piece_length = cycle.period / tab.pieces;
  tab.parameters = model.parameters();
  tab.coeffs.resize(static_cast<std::size_t>(tab.pieces));
  // Chebyshev nodes of the first kind (interior: a piece's ends belong to no other knot
  // interval's polynomial) and the monomial coefficients of T_0..T_{N-1} in sigma.
  double node[N], cheb[N][N], mono[N][N] = {};
  for (int j = 0; j < N; ++j) node[j] = std::cos(M_PI * (j + 0.5) / N);
  for (int n_ = 0; n_ < N; ++n_)
    for (int j = 0; j < N; ++j) cheb[n_][j] = std::cos(M_PI * n_ * (j + 0.5) / N) * (n_ == 0 ? 1.0 : 2.0) / N;
  mono[0][0] = 1.0;
  if (N > 1) mono[1][1] = 1.0;
  for (int n_ = 2; n_ < N; ++n_)
    for (int k = 0; k < N; ++k) mono[n_][k] = (k > 0 ? 2.0 * mono[n_ - 1][k - 1] : 0.0) - mono[n_ - 2][k];
  FeedforwardTable::Values scale = FeedforwardTable::Values::Zero();
  Eigen::Matrix<double, FeedforwardTable::kOutputs, N> F;
  detail::InterruptPoll poll(interrupt, 16);
  for (int p = 0; p < tab.pieces; ++p) {
    poll.check("feedforward_table");
    const double a = tab.piece_length * p;
    for (int j = 0; j < N; ++j) F.col(j) = direct(model, cycle, a + 0.5 * tab.piece_length * (1.0 + node[j]));
    scale = scale.cwiseMax(F.cwiseAbs().rowwise().maxCoeff());
    FeedforwardTable::Coeffs& c = tab.coeffs[static_cast<std::size_t>(p)];
    c.setZero();
    for (int n_ = 0; n_ < N; ++n_) {
      FeedforwardTable::Values an = FeedforwardTable::Values::Zero();
      for (int j = 0; j < N; ++j) an += cheb[n_][j] * F.col(j);
      for (int k = 0; k <= n_; ++k)
        if (mono[n_][k] != 0.0) c.col(k) += mono[n_][k] * an;
    }
  }
  // The error between nodes (where an interpolant errs most) of what the law uses: qbar,
  // qbar' and the whole U_ff of the joints, against the direct evaluation.
  double rel = 0.0;
  double u_max = 0.0;
  for (int p = 0; p < tab.pieces; ++p) {
    poll.check("feedforward_table");
    for (double s : {-0.95, -0.31, 0.5, 0.99}) {
      const double u = tab.piece_length * (p + 0.5 * (1.0 + s));
      Vec6 q, qd, uff;
      tab.evaluate(u, q, qd, uff);
      const FeedforwardTable::Values d = direct(model, cycle, u);
      const Vec6 ud = direct_feedforward(model, cycle, u);
      u_max = std::max(u_max, ud.cwiseAbs().maxCoeff());
      const double e[3] = {(q - d.segment<6>(0)).cwiseAbs().maxCoeff(), (qd - d.segment<6>(6)).cwiseAbs().maxCoeff(),
                           (uff - ud).cwiseAbs().maxCoeff()};
      for (int b = 0; b < 3; ++b) tab.max_error[b] = std::max(tab.max_error[b], e[b]);
    }
  }
  rel = std::max({tab.max_error[0] / scale.segment<6>(0).maxCoeff(), tab.max_error[1] / scale.segment<6>(6).maxCoeff(),
                  tab.max_error[2] / u_max});
  tab.max_relative_error = rel;
  return tab;
}

}  // namespace flexgait
