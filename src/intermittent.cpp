#include "flexgait/intermittent/intermittent.hpp"

#include "flexgait/floquet/analysis.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace flexgait {

std::vector<double> IntermittentLaw::switching_times(double t0, double t1) const {
  std::vector<double> out;
  if (!active()) return out;
  const double T = period();
  for (int h = 0; h < 2; ++h) {
    const long k0 = static_cast<long>(std::floor(t0 / T - (phi_on + 0.5 * h - base.phi0))) - 1;
    for (long k = k0; window_start(h, k) <= t1; ++k) {
      const double s = window_start(h, k);
      for (int j = 0; j <= sub_windows; ++j) {
        const double ts = j == sub_windows ? s + w : piece_start(s, j);
        if (ts > t0 && ts <= t1) out.push_back(ts);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Mat18 unstable_projector(const Model& model, const TrackingLaw& base, double phase, int steps, int* n_unstable,
                         double* max_multiplier) {
  const VariationalGrid grid = variational_grid(model, *base.cycle, phase, steps);
  const FloquetAnalysis a = analyze_monodromy(monodromy_affine(grid, base.P, base.D));
  Eigen::Matrix<Complex, 18, 18> Pi = Eigen::Matrix<Complex, 18, 18>::Zero();
  for (int i = 0; i < kNx; ++i) {
    if (i == a.unit_index || std::abs(a.multipliers(i)) <= 1.0) continue;
    const ComplexVec18 v = a.vectors.col(i), wl = a.left_vectors.col(i);
    Pi += v * wl.transpose() / Complex(wl.transpose() * v);
  }
  if (n_unstable) *n_unstable = a.n_unstable;
  if (max_multiplier) *max_multiplier = a.max_multiplier;
  return Pi.real();
}

namespace {

void check_window(const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w) {
  std::ostringstream s;
  detail::require_finite(P_plus, "P_plus", coordinate_name);
  detail::require_finite(D_plus, "D_plus", coordinate_name);
  for (int i = 0; i < kNq; ++i) {
    if ((i < 3 && (P_plus(i) != 0.0 || D_plus(i) != 0.0)) || P_plus(i) < 0.0 || D_plus(i) < 0.0) {
      s << "P_plus and D_plus must be >= 0 on the joints and 0 on the HAT rows (the HAT is unactuated); entry " << i << " ("
        << coordinate_name(i) << ") is " << P_plus(i) << ", " << D_plus(i);
      throw std::invalid_argument(s.str());
    }
  }
  if (!(std::isfinite(phi_on) && phi_on >= 0.0 && phi_on < 1.0)) {
    s << "phi_on must lie in [0, 1) (a phase of the cycle), got " << phi_on;
    throw std::invalid_argument(s.str());
  }
  const double T = base.period();
  if (!(std::isfinite(w) && w > 0.0 && w < 0.5 * T)) {
    s << "w must lie in (0, T/2) = (0, " << 0.5 * T << ") s (two windows per cycle must not overlap), got " << w;
    throw std::invalid_argument(s.str());
  }
}

IntermittentLaw make(const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w,
                     IntermittentTarget target, IntermittentBasis basis, int sub_windows) {
  check_window(base, P_plus, D_plus, phi_on, w);
  IntermittentLaw law(base);
  law.P_plus = P_plus;
  law.D_plus = D_plus;
  law.phi_on = phi_on;
  law.w = w;
  law.target = target;
  law.basis = basis;
  law.sub_windows = sub_windows;
  return law;
}

}  // namespace

IntermittentLaw smc(const Model& model, const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w,
                    IntermittentBasis basis, int sub_windows, int steps) {
  if (basis == IntermittentBasis::kOnset) sub_windows = 1;
  if (sub_windows < 1 || sub_windows > 256) throw std::invalid_argument("sub_windows must lie in [1, 256], got " + std::to_string(sub_windows));
  IntermittentLaw law = make(base, P_plus, D_plus, phi_on, w, IntermittentTarget::kStableManifold, basis, sub_windows);
  const double T = base.period();
  for (int h = 0; h < 2; ++h) {
    for (int j = 0; j < sub_windows; ++j) {
      // The onset's basis (eq. 5.1), or each piece's at its middle.
      const double offset = basis == IntermittentBasis::kOnset ? 0.0 : (j + 0.5) * w / sub_windows / T;
      double phase = phi_on + 0.5 * h + offset;
      phase -= std::floor(phase);
      int n = 0;
      double m = 0.0;
      law.projector.push_back(unstable_projector(model, base, phase, steps, &n, &m));
      law.n_unstable.push_back(n);
      law.max_multiplier.push_back(m);
      if (n == 0) {
        std::ostringstream s;
        s << "SMC: the cycle has no unstable Floquet mode at phase " << phase << " (max |multiplier| " << m
          << " at these P, D): there is no stable manifold to steer to; the continuous PD cycle is stable already (use "
             "LCC or TrackingLaw)";
        throw std::invalid_argument(s.str());
      }
    }
  }
  return law;
}

IntermittentLaw lcc(const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w) {
  return make(base, P_plus, D_plus, phi_on, w, IntermittentTarget::kLimitCycle, IntermittentBasis::kOnset, 1);
}

}  // namespace flexgait

namespace flexgait {

namespace {

// The Jacobian of f along x_r at time t of the grid's period, with the law's gains and, inside a
// window, its U_int; `inside` says which side of a switch to take (the piece's midpoint).
Mat18 switched_jacobian(const VariationalGrid& g, const IntermittentLaw& law, double t, double inside) {
  const double u = t / g.period * g.steps;
  int k = static_cast<int>(std::floor(u));
  k = std::max(0, std::min(g.steps - 1, k));
  const double s = u - k;
  Mat18 A = (1.0 - s) * g.D0[k] + s * g.D0[k + 1];
  const Mat9 Jinv = (1.0 - s) * g.J_inv[k] + s * g.J_inv[k + 1];
  A.bottomLeftCorner<9, 9>() -= Jinv * law.base.P.asDiagonal();
  A.bottomRightCorner<9, 9>() -= Jinv * law.base.D.asDiagonal();
  int h = 0, piece = 0;
  if (law.active() && law.locate(inside, h, piece)) {
    Mat9x18 K = Mat9x18::Zero();
    K.leftCols<9>() = law.P_plus.asDiagonal();
    K.rightCols<9>() = law.D_plus.asDiagonal();
    if (law.target == IntermittentTarget::kStableManifold) K = K * law.projector[static_cast<std::size_t>(h * law.sub_windows + piece)];
    A.bottomRows<9>() -= Jinv * K;
  }
  return A;
}

Mat18 switched_trapezoid(const VariationalGrid& g, const IntermittentLaw& law, int stride, const std::vector<double>& switches) {
  std::vector<double> nodes;
  for (int k = 0; k <= g.steps; k += stride) nodes.push_back(g.period * k / g.steps);
  nodes.insert(nodes.end(), switches.begin(), switches.end());
  std::sort(nodes.begin(), nodes.end());
  const Mat18 I = Mat18::Identity();
  Mat18 X = I;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const double a = nodes[i], b = nodes[i + 1], h = b - a;
    if (h <= 0.0) continue;
    const double mid = 0.5 * (a + b);
    const Mat18 Aa = switched_jacobian(g, law, a, mid), Ab = switched_jacobian(g, law, b, mid);
    X = Eigen::PartialPivLU<Mat18>(I - 0.5 * h * Ab).solve((I + 0.5 * h * Aa) * X);
  }
  return X;
}

}  // namespace

Mat18 monodromy_intermittent(const VariationalGrid& g, const IntermittentLaw& law) {
  if (g.steps == 0) throw std::invalid_argument("monodromy_intermittent: empty grid");
  if (g.phi0 != law.base.phi0 || g.period != law.period()) {
    std::ostringstream s;
    s << "monodromy_intermittent: the grid is along phase " << g.phi0 << " and period " << g.period
      << " s, the law's x_r along phase " << law.base.phi0 << " and period " << law.period() << " s";
    throw std::invalid_argument(s.str());
  }
  std::vector<double> switches;
  for (double t : law.switching_times(0.0, g.period))
    if (t < g.period) switches.push_back(t);
  // The trapezoidal error is even in h on every piece: Richardson as in monodromy_affine.
  return (4.0 * switched_trapezoid(g, law, 1, switches) - switched_trapezoid(g, law, 2, switches)) / 3.0;
}

}  // namespace flexgait
