// Intermittent control (paper §5): U = U_ff + U_fb (TrackingLaw, eq. 2.6-2.7) + U_int, where
// U_int = P+ (q_s - q) + D+ (q_s' - omega) acts only in a window of w seconds from phase phi_on
// and again from phi_on + 1/2 (once per step, eq. 5.5).
//   SMC (eq. 5.1-5.4): x_s = x_r + x~_s, x~_s the error x~ = x - x_r with the coefficients of
//     its unstable Floquet modes set to zero. With Pi_u the oblique projector on the unstable
//     modes (left/right eigenvectors), x_s - x = -Pi_u x~, so U_int = -K+ Pi_u x~.
//   LCC (eq. 5.6): x_s = x_r, U_int = -K+ x~.
// K+ = [P+ D+] on the joint rows. Both are linear in x, so the exact AD Jacobian covers them.
#pragma once

#include "flexgait/control/tracking.hpp"
#include "flexgait/floquet/affine.hpp"

#include <cmath>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace flexgait {

enum class IntermittentTarget { kStableManifold, kLimitCycle };  // SMC, LCC
// Where SMC's projector comes from: the paper's eq. (5.1) freezes the Floquet basis at the
// window's onset for the whole window; kPhase follows the cycle, using the basis at the phase
// of each of `sub_windows` pieces of the window.
enum class IntermittentBasis { kOnset, kPhase };

struct IntermittentLaw {
  TrackingLaw base;            // U_ff + P, D about x_r
  Vec9 P_plus = Vec9::Zero();  // N m/rad, zero on the HAT rows
  Vec9 D_plus = Vec9::Zero();  // N m s/rad
  double phi_on = 0.0;         // onset phase of the first window (cycles, [0, 1))
  double w = 0.0;              // window length (s), 0 < w < T/2
  IntermittentTarget target = IntermittentTarget::kLimitCycle;
  IntermittentBasis basis = IntermittentBasis::kOnset;
  int sub_windows = 1;         // pieces per window, each with its own projector (kPhase)
  // SMC: Pi_u per piece, windows 0 (phi_on) and 1 (phi_on + 1/2): projector[h * sub_windows + j].
  std::vector<Mat18> projector;
  // Multipliers' moduli of the continuous-PD cycle at each piece's phase, the largest first, and
  // the number of unstable ones (the unit multiplier aside).
  std::vector<double> max_multiplier;
  std::vector<int> n_unstable;

  IntermittentLaw(const TrackingLaw& b) : base(b) {}

  double period() const { return base.period(); }
  bool active() const { return P_plus.any() || D_plus.any(); }

  // Start of window h (0, 1) of cycle k: the time at which the desired trajectory's phase is
  // phi_on + h/2 (eq. 5.5's mod(t + T phi0, T) = T phi_on). One formula for the switching
  // times and the torque.
  double window_start(int h, long k) const { return (k + phi_on + 0.5 * h - base.phi0) * period(); }
  double piece_start(double s, int j) const { return s + j * (w / sub_windows); }
  // The window and piece that t lies in: returns false outside the windows.
  bool locate(double t, int& h, int& piece) const {
    const double T = period();
    for (h = 0; h < 2; ++h) {
      const long k0 = static_cast<long>(std::floor(t / T - (phi_on + 0.5 * h - base.phi0)));
      for (long k = k0 - 1; k <= k0 + 1; ++k) {
        const double s = window_start(h, k);
        if (t >= s && t < s + w) {
          piece = 0;
          for (int j = 1; j < sub_windows; ++j)
            if (t >= piece_start(s, j)) piece = j;
          return true;
        }
      }
    }
    return false;
  }
  // Window starts, piece boundaries and ends in (t0, t1]. None when U_int is zero (P+ = D+ = 0):
  // the law is then TrackingLaw to the bit.
  std::vector<double> switching_times(double t0, double t1) const;

  template <class S, class Dx> Vector9<S> torque(const Eigen::MatrixBase<Dx>& x, double t) const {
    Vector9<S> U = base.torque<S>(x, t);
    int h = 0, piece = 0;
    if (!active() || !locate(t, h, piece)) return U;
    Vec9 q, qd, qdd;
    base.cycle->evaluate(t + period() * base.phi0, q, qd, qdd);
    Vector18<S> err;  // x~ = x - x_r(t; phi0)
    for (int i = 0; i < kNq; ++i) {
      err(i) = x(i) - q(i);
      err(kNq + i) = x(kNq + i) - qd(i);
    }
    if (target == IntermittentTarget::kStableManifold) {
      const Mat18& Pi = projector[static_cast<std::size_t>(h * sub_windows + piece)];
      Vector18<S> e;
      for (int r = 0; r < kNx; ++r) {
        S acc = S(0.0);
        for (int c = 0; c < kNx; ++c) acc += Pi(r, c) * err(c);
        e(r) = acc;
      }
      err = e;
    }
    for (int i = 3; i < kNq; ++i) U(i) -= P_plus(i) * err(i) + D_plus(i) * err(kNq + i);
    return U;
  }
};

// Pi_u of the continuous-PD cycle of `base` (its gains, its phi0) at phase `phase` of the
// desired trajectory: sum over the unstable multipliers (unit one aside) of v w^T / (w^T v),
// real (a complex pair contributes both members). Via the gain-affine fast path on `steps`
// grid steps. n_unstable and max_multiplier report the spectrum.
Mat18 unstable_projector(const Model& model, const TrackingLaw& base, double phase, int steps, int* n_unstable = nullptr,
                         double* max_multiplier = nullptr);

// unstable_projector memoised by phase, for one model, base law (its gains and phi0) and step
// count: SMC laws whose windows share phases share their projectors. Figure 10's onset basis
// depends on phi_on (and the gains), not on w, so a 20 x 20 grid needs 20 projectors, not 800.
// Thread-safe; a phase asked for by two threads at once is computed once (the second waits).
class ProjectorCache {
 public:
  struct Entry {
    Mat18 projector;
    int n_unstable = 0;
    double max_multiplier = 0.0;
  };
  ProjectorCache(const Model& model, const TrackingLaw& base, int steps = kVariationalGridSteps);
  // unstable_projector(model, base, phase, steps), computed on the first request for `phase`.
  Entry get(double phase);
  // Whether this cache holds projectors of `base`'s continuous-PD cycle on `model` with `steps`.
  bool serves(const Model& model, const TrackingLaw& base, int steps) const;

 private:
  const Model* model_;
  TrackingLaw base_;
  int steps_;
  std::mutex mutex_;
  std::map<double, std::shared_future<Entry>> entries_;
};

// The two controllers. Gains P+, D+ as 9-vector diagonals (zero on the HAT rows), phi_on in
// [0, 1), 0 < w < T/2. SMC computes its projectors here (sub_windows pieces per window for
// kPhase, 1 for kOnset), or takes them from `cache` (which must serve model, base and steps),
// and refuses a cycle with no unstable mode at any of their phases.
IntermittentLaw smc(const Model& model, const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w,
                    IntermittentBasis basis = IntermittentBasis::kOnset, int sub_windows = 8,
                    int steps = kVariationalGridSteps, ProjectorCache* cache = nullptr);
IntermittentLaw lcc(const TrackingLaw& base, const Vec9& P_plus, const Vec9& D_plus, double phi_on, double w);

// The monodromy of the intermittently controlled cycle, linearised about x_r (beyond the
// paper, which judged SMC and LCC by simulation only): along x_r, D(t) = D0 - [[0, 0], [J^-1 P,
// J^-1 D]] and, in the windows, also - [[0, 0], [J^-1 K+ M(t)]] (M = Pi_u for SMC, I for LCC).
// The fast path's block trapezoid with Richardson extrapolation, each grid interval split at
// the switching times (D0 and J^-1 linear between grid points there). The grid must be along
// the law's own phase (grid.phi0 == law.base.phi0).
Mat18 monodromy_intermittent(const VariationalGrid& grid, const IntermittentLaw& law);

// What the intermittent monodromies of many laws on one grid have in common (figure 10's
// prediction: one base law, many phi_on and w): outside the windows every such law steps with
// the base gains, and an LCC window with the gains P + P+, D + D+, whatever phi_on and w are.
// So the trapezoid's step matrices on the clean grid intervals (no switch inside) of both
// passes are formed once, in segment trees: the product over any run of them costs
// O(log steps) 18 x 18 products, and a cell costs its SMC window steps, its cut intervals and
// a few products instead of a period of steps. Same result as monodromy_intermittent up to
// the products' association (round-off).
namespace detail {
// The trapezoid's step matrices M(k) on the clean intervals k of both passes (pass 0: every
// grid point, pass 1: every other) under one pair of gains, with their products in a segment
// tree: node[p][size[p] + k] = M(k) (identity past the last interval) and node[p][i] =
// node[p][2i + 1] node[p][2i], so a run of intervals is O(log steps) of these nodes.
struct StepTree {
  Vec9 P = Vec9::Zero(), D = Vec9::Zero();
  int size[2] = {0, 0};
  std::vector<Mat18> node[2];
};
}  // namespace detail

class SharedSteps {
 public:
  // `lcc_window` (may be null): also the window products of LCC laws with its P+, D+. Keeps a
  // pointer to `grid`, which must outlive it. About 16 MB per tree on the default 2000 steps.
  SharedSteps(const VariationalGrid& grid, const TrackingLaw& base, const IntermittentLaw* lcc_window = nullptr);
  // The law's monodromy_intermittent, with the shared products where they apply (the law's
  // base gains, phase and period must be this one's: std::invalid_argument otherwise).
  Mat18 monodromy(const IntermittentLaw& law) const;
  // The tree serving window state `state` of `law` (-1: outside the windows; else the piece
  // index h * sub_windows + j), or null where the law's steps there are its own (SMC windows).
  const detail::StepTree* tree_for(const IntermittentLaw& law, int state) const;

 private:
  const VariationalGrid* grid_;
  double phi0_;
  detail::StepTree off_, on_;
  bool has_on_ = false;
};

// Figure 10's linear prediction: the largest multiplier modulus (unit one aside) of the
// linearised controlled cycle for each (phi_on[i], w[j]), out[i * w.size() + j], of the SMC
// (with `basis`, `sub_windows`, projectors on `steps` grid steps) or LCC laws with gains
// P+, D+ about `base`, on `grid` (along base.phi0). Shares what the cells have in common: the
// projectors by phase (ProjectorCache) and the off-window (and LCC window) step products
// (SharedSteps); each value equals analyze_monodromy(monodromy_intermittent(grid, law)) to
// round-off. Runs on `threads` threads (0: all cores); `interrupt` and *interrupted as for
// max_multiplier_map (cells not computed are NaN). Bad settings throw as smc()/lcc() do.
std::vector<double> intermittent_window_map(const Model& model, const VariationalGrid& grid, const TrackingLaw& base,
                                            IntermittentTarget target, const Vec9& P_plus, const Vec9& D_plus,
                                            const std::vector<double>& phi_on, const std::vector<double>& w,
                                            IntermittentBasis basis = IntermittentBasis::kOnset, int sub_windows = 8,
                                            int steps = kVariationalGridSteps, int threads = 0,
                                            const std::function<bool()>& interrupt = {}, bool* interrupted = nullptr);

}  // namespace flexgait
