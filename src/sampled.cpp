#include "flexgait/floquet/sampled.hpp"

#include "flexgait/model/state_derivative.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace flexgait {

namespace {

void require_samples(const MotionSamples& s) {
  const Eigen::Index rows = s.rows();
  if (rows < 3 || (rows - 1) % 2)
    throw std::invalid_argument("samples: need steps + 1 rows with steps even and >= 2, got " + std::to_string(rows) +
                                " rows");
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int c = 0; c < 3 * kNq; ++c)
      if (!std::isfinite(s(i, c)))
        throw std::invalid_argument("samples[" + std::to_string(i) + ", " + std::to_string(c) + "] (" +
                                    std::string(c < kNq ? "q " : c < 2 * kNq ? "omega " : "qdd ") +
                                    coordinate_name(c % kNq) + ") is not finite");
}

// One grid point: D0 at the sample's inverse-dynamics U, and J^-1.
void grid_point(const Model& model, const Vec9& q, const Vec9& w, const Vec9& a, Mat18& D0, Mat9& J_inv) {
  const Vec9 U = inverse_dynamics<double>(model, q, w, a);
  Vec18 x;
  x << q, w;
  D0 = state_jacobian(model, x, U, Mat9x18::Zero());
  J_inv = mass_matrix<double>(model, q).inverse();
}

void fill_grid(const Model& model, double period, const MotionSamples& s, const Eigen::Matrix<double, Eigen::Dynamic, 3>* dir,
               int coord, double step, VariationalGrid& g) {
  g.t0 = 0.0;
  g.period = period;
  g.phi0 = 0.0;
  g.steps = static_cast<int>(s.rows()) - 1;
  g.D0.resize(s.rows());
  g.J_inv.resize(s.rows());
  for (Eigen::Index k = 0; k < s.rows(); ++k) {
    Vec9 q = s.row(k).segment<kNq>(0).transpose(), w = s.row(k).segment<kNq>(kNq).transpose(),
         a = s.row(k).segment<kNq>(2 * kNq).transpose();
    if (dir) {
      q(coord) += step * (*dir)(k, 0);
      w(coord) += step * (*dir)(k, 1);
      a(coord) += step * (*dir)(k, 2);
    }
    grid_point(model, q, w, a, g.D0[k], g.J_inv[k]);
  }
}

}  // namespace

VariationalGrid variational_grid_from_samples(const Model& model, double period, const MotionSamples& samples) {
  detail::require_positive(period, "period");
  require_samples(samples);
  VariationalGrid g;
  fill_grid(model, period, samples, nullptr, 0, 0.0, g);
  return g;
}

SampledGridJet sampled_grid_jet(const Model& model, double period, const MotionSamples& samples, double step,
                                int threads, const std::function<bool()>& interrupt, bool* interrupted) {
  detail::require_positive(period, "period");
  detail::require_positive(step, "step");
  require_samples(samples);
  SampledGridJet jet;
  fill_grid(model, period, samples, nullptr, 0, 0.0, jet.grid);
  const std::size_t n = static_cast<std::size_t>(samples.rows());
  jet.dB0.resize(n);
  jet.dJ_inv.resize(n);
  const VariationalGrid& g = jet.grid;
  const bool stopped = detail::parallel_cells(n, threads, interrupt, [&](std::size_t k) {
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    for (int c = 0; c < 3 * kNq; ++c) {
      Vec9 q = samples.row(r).segment<kNq>(0).transpose(), w = samples.row(r).segment<kNq>(kNq).transpose(),
           a = samples.row(r).segment<kNq>(2 * kNq).transpose();
      (c < kNq ? q : c < 2 * kNq ? w : a)(c % kNq) += step;
      Mat18 D0;
      Mat9 J_inv;
      grid_point(model, q, w, a, D0, J_inv);
      jet.dB0[k].middleCols<kNx>(kNx * c) = (D0.bottomRows<kNq>() - g.D0[k].bottomRows<kNq>()) / step;
      jet.dJ_inv[k].middleCols<kNq>(kNq * c) = (J_inv - g.J_inv[k]) / step;
    }
  });
  if (interrupted) *interrupted = stopped;
  return jet;
}

Moduli17 multiplier_moduli(const Mat18& Phi) {
  Vec18 ex = Vec18::Zero();
  ex(kX) = 1.0;
  if (!Phi.allFinite() || (Phi.col(kX) - ex).cwiseAbs().maxCoeff() > 1e-9)
    throw std::runtime_error("multiplier_moduli: the monodromy's x column is not e_x (is the motion shift invariant?)");
  Eigen::Matrix<double, kNx - 1, kNx - 1> R;
  for (int i = 0, ri = 0; i < kNx; ++i) {
    if (i == kX) continue;
    for (int j = 0, rj = 0; j < kNx; ++j) {
      if (j == kX) continue;
      R(ri, rj++) = Phi(i, j);
    }
    ++ri;
  }
  Eigen::EigenSolver<Eigen::Matrix<double, kNx - 1, kNx - 1>> es(R, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("multiplier_moduli: the eigen-decomposition failed");
  Moduli17 m = es.eigenvalues().cwiseAbs();
  std::sort(m.data(), m.data() + m.size(), std::greater<double>());
  return m;
}

std::vector<Mat18> sampled_monodromies(const Model& model, double period, const MotionSamples& samples,
                                       const std::vector<GainSet>& gains,
                                       const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& directions,
                                       const std::vector<int>& coordinate, double step, int threads,
                                       const std::function<bool()>& interrupt, bool* interrupted) {
  detail::require_positive(period, "period");
  require_samples(samples);
  if (gains.empty()) throw std::invalid_argument("gains must not be empty");
  for (std::size_t i = 0; i < gains.size(); ++i) {
    detail::require_gains(gains[i].P, ("gains[" + std::to_string(i) + "].P").c_str(), true);
    detail::require_gains(gains[i].D, ("gains[" + std::to_string(i) + "].D").c_str(), true);
  }
  if (directions.size() != coordinate.size())
    throw std::invalid_argument("directions and coordinate must have the same length, got " +
                                std::to_string(directions.size()) + " and " + std::to_string(coordinate.size()));
  for (std::size_t j = 0; j < directions.size(); ++j) {
    if (coordinate[j] < 0 || coordinate[j] >= kNq)
      throw std::invalid_argument("coordinate[" + std::to_string(j) + "] must be in 0..8, got " +
                                  std::to_string(coordinate[j]));
    if (directions[j].rows() != samples.rows())
      throw std::invalid_argument("directions[" + std::to_string(j) + "] must have " + std::to_string(samples.rows()) +
                                  " rows (one per sample), got " + std::to_string(directions[j].rows()));
    if (!directions[j].allFinite())
      throw std::invalid_argument("directions[" + std::to_string(j) + "] is not finite");
  }
  if (!directions.empty()) detail::require_positive(step, "step");
  const std::size_t ng = gains.size();
  std::vector<Mat18> out((directions.size() + 1) * ng, Mat18::Constant(std::numeric_limits<double>::quiet_NaN()));
  const bool stopped = detail::parallel_cells(directions.size() + 1, threads, interrupt, [&](std::size_t r) {
    VariationalGrid g;
    if (r == 0)
      fill_grid(model, period, samples, nullptr, 0, 0.0, g);
    else
      fill_grid(model, period, samples, &directions[r - 1], coordinate[r - 1], step, g);
    for (std::size_t i = 0; i < ng; ++i) out[r * ng + i] = monodromy_affine(g, gains[i].P, gains[i].D);
  });
  if (interrupted) *interrupted = stopped;
  return out;
}

Eigen::MatrixXd sampled_moduli(const Model& model, double period, const MotionSamples& samples,
                               const std::vector<GainSet>& gains,
                               const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& directions,
                               const std::vector<int>& coordinate, double step, int threads,
                               const std::function<bool()>& interrupt, bool* interrupted) {
  bool stopped = false;
  const std::vector<Mat18> phi =
      sampled_monodromies(model, period, samples, gains, directions, coordinate, step, threads, interrupt, &stopped);
  if (interrupted) *interrupted = stopped;
  const Eigen::Index ng = static_cast<Eigen::Index>(gains.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(directions.size()) + 1, ng * (kNx - 1),
                                                  std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index r = 0; r < out.rows(); ++r)
    for (Eigen::Index i = 0; i < ng; ++i)
      if (phi[static_cast<std::size_t>(r * ng + i)].allFinite())  // not computed when interrupted
        out.block<1, kNx - 1>(r, i * (kNx - 1)) = multiplier_moduli(phi[static_cast<std::size_t>(r * ng + i)]).transpose();
  return out;
}

}  // namespace flexgait
