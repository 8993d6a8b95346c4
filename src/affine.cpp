#include "flexgait/floquet/affine.hpp"

#include "flexgait/floquet/block_trapezoid.hpp"

#include "flexgait/floquet/analysis.hpp"
#include "flexgait/integrators/simulation.hpp"
#include "flexgait/model/state_derivative.hpp"

#include <Eigen/LU>

#include <atomic>
#include <limits>
#include <exception>
#include <mutex>
#include <string>
#include <stdexcept>
#include <thread>

namespace flexgait {

void require_grid_steps(int steps) {
  if (steps < 2 || steps % 2) throw std::invalid_argument("steps must be even and >= 2, got " + std::to_string(steps));
}

VariationalGrid variational_grid(const Model& model, const ReferenceCycle& cycle, double phi0, int steps,
                                 const std::function<bool()>& interrupt) {
  require_grid_steps(steps);
  detail::InterruptPoll poll(interrupt, 16);
  VariationalGrid g;
  g.t0 = 0.0;
  g.period = cycle.period;
  g.phi0 = phi0;
  g.steps = steps;
  g.D0.resize(steps + 1);
  g.J_inv.resize(steps + 1);
  TrackingLaw zero_gains(model, cycle, {}, {}, phi0);
  zero_gains.use_direct();  // the grid is built once per gait
  for (int k = 0; k <= steps; ++k) {
    poll.check("variational_grid");
    const double t = g.period * k / steps;
    const Vec18 x = cycle.state(t, phi0);
    g.D0[k] = rhs_jacobian(model, zero_gains, x, t);
    g.J_inv[k] = mass_matrix<double>(model, Vec9(x.head<9>())).inverse();
    // monodromy_affine solves on the blocks of D = [[0, I], [A21, A22]].
    if (!g.D0[k].topLeftCorner<9, 9>().isZero(0.0) || !g.D0[k].topRightCorner<9, 9>().isIdentity(0.0))
      throw std::logic_error("variational_grid: the Jacobian's top rows are not [0, I]");
  }
  return g;
}

namespace {

void require_built(const VariationalGrid& g) {
  if (g.steps < 2 || g.D0.size() != static_cast<std::size_t>(g.steps) + 1 || g.J_inv.size() != g.D0.size())
    throw std::invalid_argument("grid is empty or incomplete (build it with variational_grid)");
}

}  // namespace

namespace detail {

bool parallel_cells(std::size_t n, int threads, const std::function<bool()>& interrupt,
                    const std::function<void(std::size_t)>& cell) {
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(threads), n)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  // The first exception of any worker stops the others and is rethrown to the caller.
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool caller) {
    InterruptPoll poll(interrupt, 1);
    try {
      for (std::size_t i; (i = next++) < n;) {
        if (caller && poll()) {
          stop = true;
          next = n;
          break;
        }
        cell(i);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, false);
  work(true);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return stop;
}

}  // namespace detail

Mat18 monodromy_affine(const VariationalGrid& g, const Vec9& P, const Vec9& D, const std::function<bool()>& interrupt) {
  detail::require_gains(P, "P", true);
  detail::require_gains(D, "D", true);
  require_built(g);
  // The trapezoidal rule on every grid point and on every other one, in one pass over the grid
  // (each point's bottom rows formed once); the error is even in h: (4 X_h - X_2h) / 3
  // cancels its leading term. D is continuous along the grid, so each step takes B0 X from
  // the one before (BlockTrapezoid::step_continued).
  const double a = 0.5 * g.period / g.steps;
  detail::BlockTrapezoid fine, coarse;
  Mat9x18 B_prev2, B_prev, B;
  detail::bottom_rows(g, 0, 0.0, P, D, nullptr, B_prev);
  B_prev2 = B_prev;
  detail::InterruptPoll poll(interrupt, 256);
  for (int k = 1; k <= g.steps; ++k) {
    poll.check("monodromy_affine");
    detail::bottom_rows(g, k, 0.0, P, D, nullptr, B);
    fine.step_continued(a, B_prev, B);
    if (k % 2 == 0) {
      coarse.step_continued(2.0 * a, B_prev2, B);
      B_prev2 = B;
    }
    B_prev = B;
  }
  return (4.0 * fine.matrix() - coarse.matrix()) / 3.0;
}

std::vector<double> max_multiplier_map(const VariationalGrid& g, const std::vector<double>& Pa, const std::vector<double>& Pk,
                                       const std::vector<double>& Ph, double D, int threads,
                                       const std::function<bool()>& interrupt, bool* interrupted) {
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
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  // A cell of a long grid takes seconds: it is asked too. Only the calling thread may ask
  // `interrupt` (Python's signals reach the main thread alone); the others follow its answer.
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> asked_to_stop{false};
  const std::function<bool()> in_cell = [&]() {
    if (asked_to_stop) return true;
    if (std::this_thread::get_id() != caller || !interrupt()) return false;
    asked_to_stop = true;
    return true;
  };
  const std::function<bool()> none;
  bool stopped = false;
  try {
    stopped = detail::parallel_cells(n, threads, interrupt, [&](std::size_t i) {
      const std::size_t ih = i % Ph.size(), ik = (i / Ph.size()) % Pk.size(), ia = i / (Ph.size() * Pk.size());
      const Mat18 Phi = monodromy_affine(g, gain_diagonal({Pa[ia], Pk[ik], Ph[ih]}), gain_diagonal({D, D, D}),
                                         interrupt ? in_cell : none);
      out[i] = analyze_monodromy(Phi).max_multiplier;
    });
  } catch (const Interrupted&) {
    stopped = true;
  }
  stopped = stopped || asked_to_stop;
  if (interrupted) *interrupted = stopped;
  return out;
}

}  // namespace flexgait
