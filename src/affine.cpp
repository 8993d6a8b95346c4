#include "flexgait/floquet/affine.hpp"

#include "flexgait/floquet/analysis.hpp"
#include "flexgait/model/state_derivative.hpp"

#include <Eigen/LU>

#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <stdexcept>
#include <thread>

namespace flexgait {

void require_grid_steps(int steps) {
  if (steps < 2 || steps % 2) throw std::invalid_argument("steps must be even and >= 2, got " + std::to_string(steps));
}

VariationalGrid variational_grid(const Model& model, const ReferenceCycle& cycle, double phi0, int steps) {
  require_grid_steps(steps);
  VariationalGrid g;
  g.t0 = 0.0;
  g.period = cycle.period;
  g.phi0 = phi0;
  g.steps = steps;
  g.D0.resize(steps + 1);
  g.J_inv.resize(steps + 1);
  const TrackingLaw zero_gains(model, cycle, {}, {}, phi0);
  for (int k = 0; k <= steps; ++k) {
    const double t = g.period * k / steps;
    const Vec18 x = cycle.state(t, phi0);
    g.D0[k] = rhs_jacobian(model, zero_gains, x, t);
    g.J_inv[k] = mass_matrix<double>(model, Vec9(x.head<9>())).inverse();
  }
  return g;
}

namespace {

void require_built(const VariationalGrid& g) {
  if (g.steps < 2 || g.D0.size() != static_cast<std::size_t>(g.steps) + 1 || g.J_inv.size() != g.D0.size())
    throw std::invalid_argument("grid is empty or incomplete (build it with variational_grid)");
}

Mat18 jacobian_at(const VariationalGrid& g, int k, const Vec9& P, const Vec9& D) {
  Mat18 A = g.D0[k];
  A.bottomLeftCorner<9, 9>() -= g.J_inv[k] * P.asDiagonal();
  A.bottomRightCorner<9, 9>() -= g.J_inv[k] * D.asDiagonal();
  return A;
}

// Trapezoidal rule over the grid points 0, stride, 2 stride, ...
Mat18 trapezoid(const VariationalGrid& g, const Vec9& P, const Vec9& D, int stride) {
  const double h = g.period * stride / g.steps;
  const Mat18 I = Mat18::Identity();
  Mat18 X = I;
  Mat18 A0 = jacobian_at(g, 0, P, D);
  for (int k = stride; k <= g.steps; k += stride) {
    const Mat18 A1 = jacobian_at(g, k, P, D);
    const Mat18 rhs = (I + 0.5 * h * A0) * X;
    X = Eigen::PartialPivLU<Mat18>(I - 0.5 * h * A1).solve(rhs);
    A0 = A1;
  }
  return X;
}

}  // namespace

Mat18 monodromy_affine(const VariationalGrid& g, const Vec9& P, const Vec9& D) {
  detail::require_gains(P, "P", true);
  detail::require_gains(D, "D", true);
  require_built(g);
  // The trapezoidal error is even in h: (4 X_h - X_2h) / 3 cancels its leading term.
  return (4.0 * trapezoid(g, P, D, 1) - trapezoid(g, P, D, 2)) / 3.0;
}

std::vector<double> max_multiplier_map(const VariationalGrid& g, const std::vector<double>& Pa, const std::vector<double>& Pk,
                                       const std::vector<double>& Ph, double D, int threads) {
  const std::pair<const char*, const std::vector<double>*> axes[3] = {{"Pa", &Pa}, {"Pk", &Pk}, {"Ph", &Ph}};
  for (const auto& [name, axis] : axes) {
    if (axis->empty()) throw std::invalid_argument(std::string(name) + " must not be empty");
    for (std::size_t i = 0; i < axis->size(); ++i)
      detail::require_nonnegative((*axis)[i], (std::string(name) + "[" + std::to_string(i) + "]").c_str());
  }
  detail::require_nonnegative(D, "D");
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  require_built(g);
  const std::size_t n = Pa.size() * Pk.size() * Ph.size();
  std::vector<double> out(n, 0.0);
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), n));
  std::atomic<std::size_t> next{0};
  // The first exception of any worker stops the others and is rethrown to the caller.
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    try {
      for (std::size_t i; (i = next++) < n;) {
        const std::size_t ih = i % Ph.size(), ik = (i / Ph.size()) % Pk.size(), ia = i / (Ph.size() * Pk.size());
        const Mat18 Phi = monodromy_affine(g, gain_diagonal({Pa[ia], Pk[ik], Ph[ih]}), gain_diagonal({D, D, D}));
        out[i] = analyze_monodromy(Phi).max_multiplier;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace flexgait
