#include "flexgait/intermittent/intermittent.hpp"

#include "flexgait/floquet/analysis.hpp"
#include "flexgait/floquet/block_trapezoid.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <limits>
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

ProjectorCache::ProjectorCache(const Model& model, const TrackingLaw& base, int steps) : model_(&model), base_(base), steps_(steps) {
  require_grid_steps(steps);
}

bool ProjectorCache::serves(const Model& model, const TrackingLaw& base, int steps) const {
  return &model == model_ && base.cycle == base_.cycle && base.phi0 == base_.phi0 && base.P == base_.P && base.D == base_.D &&
         steps == steps_;
}

ProjectorCache::Entry ProjectorCache::get(double phase) {
  std::promise<Entry> made;
  std::shared_future<Entry> entry;
  bool mine = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(phase);
    if (it == entries_.end()) {
      entry = made.get_future().share();
      entries_.emplace(phase, entry);
      mine = true;
    } else {
      entry = it->second;
    }
  }
  // Computed outside the lock, so that other phases proceed; a second request for this phase
  // waits on the future instead of computing it again.
  if (mine) {
    try {
      Entry e;
      e.projector = unstable_projector(*model_, base_, phase, steps_, &e.n_unstable, &e.max_multiplier);
      made.set_value(e);
    } catch (...) {
      made.set_exception(std::current_exception());
    }
  }
  return entry.get();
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
                    IntermittentBasis basis, int sub_windows, int steps, ProjectorCache* cache) {
  if (cache && !cache->serves(model, base, steps))
    throw std::invalid_argument("smc: the projector cache is for another model, base law or step count");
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
      ProjectorCache::Entry e;
      if (cache)
        e = cache->get(phase);
      else
        e.projector = unstable_projector(model, base, phase, steps, &e.n_unstable, &e.max_multiplier);
      const int n = e.n_unstable;
      const double m = e.max_multiplier;
      law.projector.push_back(e.projector);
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

// What the trapezoid needs of a law in one state (-1: outside the windows, else window piece
// h * sub_windows + j): its gains and SMC's window feedback K+ Pi_u (U_int = -K+ Pi_u x~).
// An LCC window is PD with the summed gains (eq. 5.6), hence shareable across phi_on and w.
struct StateLaw {
  Vec9 P, D;
  bool has_km = false;
  Mat9x18 KM = Mat9x18::Zero();
};

std::vector<StateLaw> state_laws(const IntermittentLaw& law) {
  const int pieces = law.active() ? 2 * law.sub_windows : 0;
  std::vector<StateLaw> out(static_cast<std::size_t>(pieces) + 1);
  out[0].P = law.base.P;
  out[0].D = law.base.D;
  for (int i = 0; i < pieces; ++i) {
    StateLaw& s = out[static_cast<std::size_t>(i) + 1];
    if (law.target == IntermittentTarget::kLimitCycle) {
      s.P = law.base.P + law.P_plus;
      s.D = law.base.D + law.D_plus;
    } else {
      s.P = law.base.P;
      s.D = law.base.D;
      Mat9x18 K = Mat9x18::Zero();
      K.leftCols<9>() = law.P_plus.asDiagonal();
      K.rightCols<9>() = law.D_plus.asDiagonal();
      s.KM = K * law.projector[static_cast<std::size_t>(i)];
      s.has_km = true;
    }
  }
  return out;
}

int state_at(const IntermittentLaw& law, double t) {
  int h = 0, piece = 0;
  return law.active() && law.locate(t, h, piece) ? h * law.sub_windows + piece : -1;
}

// A stretch of one pass of the switched trapezoid under one state: the clean intervals
// k0 .. k1-1 of the pass (no switch inside; k0 >= 0), or one piece [a, b] of an interval cut
// by switches (k0 = -1).
struct Stretch {
  int k0 = -1, k1 = -1;
  double a = 0.0, b = 0.0;
  int state = -1;
};

// The pass with stride 1 or 2 over [0, T]: the switches cut the period into segments of one
// state (its midpoint's); each segment is its whole intervals plus the cut pieces at its ends,
// the same nodes as the grid points merged with the switching times.
std::vector<Stretch> stretches(const VariationalGrid& g, const IntermittentLaw& law, int stride, const std::vector<double>& switches) {
  const int n = g.steps / stride;
  auto node = [&](int k) { return g.period * (k * stride) / g.steps; };
  std::vector<double> cuts;
  cuts.reserve(switches.size() + 2);
  cuts.push_back(0.0);
  cuts.insert(cuts.end(), switches.begin(), switches.end());
  cuts.push_back(g.period);
  std::vector<Stretch> out;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double u = cuts[i], v = cuts[i + 1];
    if (!(v > u)) continue;
    const int state = state_at(law, 0.5 * (u + v));
    // ku: the first node >= u, kv: the last node <= v.
    int ku = std::max(0, std::min(n, static_cast<int>(std::floor(u / g.period * n))));
    while (ku < n && node(ku) < u) ++ku;
    while (ku > 0 && node(ku - 1) >= u) --ku;
    int kv = std::max(0, std::min(n, static_cast<int>(std::floor(v / g.period * n))));
    while (kv < n && node(kv + 1) <= v) ++kv;
    while (kv > 0 && node(kv) > v) --kv;
    if (ku > kv) {
      out.push_back({-1, -1, u, v, state});
      continue;
    }
    if (u < node(ku)) out.push_back({-1, -1, u, node(ku), state});
    if (ku < kv) out.push_back({ku, kv, 0.0, 0.0, state});
    if (node(kv) < v) out.push_back({-1, -1, node(kv), v, state});
  }
  return out;
}

// The bottom rows of D at time t in [0, T] (between grid points: linear in D0 and J^-1).
void rows_at(const VariationalGrid& g, const StateLaw& L, double t, Mat9x18& B) {
  const double u = t / g.period * g.steps;
  const int k = std::max(0, std::min(g.steps - 1, static_cast<int>(std::floor(u))));
  detail::bottom_rows(g, k, u - k, L.P, L.D, L.has_km ? &L.KM : nullptr, B);
}

// The clean intervals k0 .. k1-1 of the pass with this stride, stepped one by one (each grid
// point's rows formed once).
void step_run(const VariationalGrid& g, const StateLaw& L, int stride, int k0, int k1, detail::BlockTrapezoid& X) {
  const double a = 0.5 * stride * g.period / g.steps;
  const Mat9x18* KM = L.has_km ? &L.KM : nullptr;
  Mat9x18 B0, B1;
  detail::bottom_rows(g, k0 * stride, 0.0, L.P, L.D, KM, B0);
  for (int k = k0; k < k1; ++k) {
    detail::bottom_rows(g, (k + 1) * stride, 0.0, L.P, L.D, KM, B1);
    X.step(a, B0, B1);
    B0 = B1;
  }
}

// X <- M(k1-1) ... M(k0) X from the tree's nodes (left ones in order, right ones reversed).
void apply_run(const detail::StepTree& t, int pass, int k0, int k1, detail::BlockTrapezoid& X) {
  const std::vector<Mat18>& node = t.node[pass];
  const Mat18* right[64];
  int nr = 0;
  for (int l = k0 + t.size[pass], r = k1 + t.size[pass]; l < r; l >>= 1, r >>= 1) {
    if (l & 1) X.apply(node[static_cast<std::size_t>(l++)]);
    if (r & 1) right[nr++] = &node[static_cast<std::size_t>(--r)];
  }
  while (nr > 0) X.apply(*right[--nr]);
}

void check_grid(const VariationalGrid& g, const IntermittentLaw& law) {
  if (g.steps < 2 || g.D0.size() != static_cast<std::size_t>(g.steps) + 1 || g.J_inv.size() != g.D0.size())
    throw std::invalid_argument("monodromy_intermittent: empty grid (build it with variational_grid)");
  if (g.phi0 != law.base.phi0 || g.period != law.period()) {
    std::ostringstream s;
    s << "monodromy_intermittent: the grid is along phase " << g.phi0 << " and period " << g.period
      << " s, the law's x_r along phase " << law.base.phi0 << " and period " << law.period() << " s";
    throw std::invalid_argument(s.str());
  }
}

// The one rule for both entries: the trapezoid on every grid point and on every other one,
// each split at the switching times, Richardson-combined ((4 X_h - X_2h) / 3: the error is
// even in h on every piece, as in monodromy_affine). `tree(state)` gives the shared products
// for a state's clean runs, or null to step them.
template <class TreeFor>
Mat18 switched_monodromy(const VariationalGrid& g, const IntermittentLaw& law, const TreeFor& tree) {
  check_grid(g, law);
  std::vector<double> switches;
  for (double t : law.switching_times(0.0, g.period))
    if (t < g.period) switches.push_back(t);
  const std::vector<StateLaw> laws = state_laws(law);
  detail::BlockTrapezoid X[2];
  for (int pass = 0; pass < 2; ++pass) {
    const int stride = 1 << pass;
    for (const Stretch& s : stretches(g, law, stride, switches)) {
      const StateLaw& L = laws[static_cast<std::size_t>(s.state + 1)];
      if (s.k0 < 0) {
        Mat9x18 B0, B1;
        rows_at(g, L, s.a, B0);
        rows_at(g, L, s.b, B1);
        X[pass].step(0.5 * (s.b - s.a), B0, B1);
      } else if (const detail::StepTree* t = tree(s.state)) {
        apply_run(*t, pass, s.k0, s.k1, X[pass]);
      } else {
        step_run(g, L, stride, s.k0, s.k1, X[pass]);
      }
    }
  }
  return (4.0 * X[0].matrix() - X[1].matrix()) / 3.0;
}

// Fills t's nodes for its gains t.P, t.D: every clean interval's step from X = I, then the products.
void build_tree(const VariationalGrid& g, detail::StepTree& t) {
  StateLaw L;
  L.P = t.P;
  L.D = t.D;
  for (int pass = 0; pass < 2; ++pass) {
    const int stride = 1 << pass, n = g.steps / stride;
    int size = 1;
    while (size < n) size *= 2;
    t.size[pass] = size;
    std::vector<Mat18>& node = t.node[pass];
    node.assign(2 * static_cast<std::size_t>(size), Mat18::Identity());
    for (int k = 0; k < n; ++k) {
      detail::BlockTrapezoid M;  // from X = I: the step matrix itself
      step_run(g, L, stride, k, k + 1, M);
      node[static_cast<std::size_t>(size + k)] = M.matrix();
    }
    for (int i = size - 1; i >= 1; --i)
      node[static_cast<std::size_t>(i)].noalias() = node[static_cast<std::size_t>(2 * i + 1)] * node[static_cast<std::size_t>(2 * i)];
  }
}

}  // namespace

Mat18 monodromy_intermittent(const VariationalGrid& g, const IntermittentLaw& law) {
  return switched_monodromy(g, law, [](int) -> const detail::StepTree* { return nullptr; });
}

SharedSteps::SharedSteps(const VariationalGrid& grid, const TrackingLaw& base, const IntermittentLaw* lcc_window)
    : grid_(&grid), phi0_(base.phi0) {
  IntermittentLaw plain(base);  // no windows: the off state only, for the grid checks
  check_grid(grid, plain);
  off_.P = base.P;
  off_.D = base.D;
  build_tree(grid, off_);
  if (lcc_window && lcc_window->active()) {
    if (lcc_window->target != IntermittentTarget::kLimitCycle || lcc_window->base.P != base.P || lcc_window->base.D != base.D)
      throw std::invalid_argument("SharedSteps: lcc_window must be an LCC law about the same base gains");
    const StateLaw on = state_laws(*lcc_window)[1];
    on_.P = on.P;
    on_.D = on.D;
    build_tree(grid, on_);
    has_on_ = true;
  }
}

const detail::StepTree* SharedSteps::tree_for(const IntermittentLaw& law, int state) const {
  if (state < 0) return &off_;
  if (has_on_ && law.target == IntermittentTarget::kLimitCycle && law.base.P + law.P_plus == on_.P &&
      law.base.D + law.D_plus == on_.D)
    return &on_;
  return nullptr;
}

Mat18 SharedSteps::monodromy(const IntermittentLaw& law) const {
  if (law.base.P != off_.P || law.base.D != off_.D || law.base.phi0 != phi0_)
    throw std::invalid_argument("SharedSteps::monodromy: the law's base gains or phase are not the ones these products were built for");
  return switched_monodromy(*grid_, law, [&](int state) { return tree_for(law, state); });
}

std::vector<double> intermittent_window_map(const Model& model, const VariationalGrid& grid, const TrackingLaw& base,
                                            IntermittentTarget target, const Vec9& P_plus, const Vec9& D_plus,
                                            const std::vector<double>& phi_on, const std::vector<double>& w,
                                            IntermittentBasis basis, int sub_windows, int steps, int threads,
                                            const std::function<bool()>& interrupt, bool* interrupted) {
  if (phi_on.empty() || w.empty()) throw std::invalid_argument("intermittent_window_map: phi_on and w must not be empty");
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  const bool is_smc = target == IntermittentTarget::kStableManifold;
  auto make_law = [&](double p, double ww, ProjectorCache* cache) {
    return is_smc ? smc(model, base, P_plus, D_plus, p, ww, basis, sub_windows, steps, cache) : lcc(base, P_plus, D_plus, p, ww);
  };
  // An LCC law of the first cell carries the window gains (and is checked as every cell is).
  std::unique_ptr<IntermittentLaw> first;
  if (!is_smc) first = std::make_unique<IntermittentLaw>(make_law(phi_on[0], w[0], nullptr));
  const SharedSteps shared(grid, base, first.get());
  ProjectorCache cache(model, base, steps);
  const std::size_t nphi = phi_on.size(), nw = w.size();
  std::vector<double> out(nphi * nw, std::numeric_limits<double>::quiet_NaN());
  // Cells handed out w-major: consecutive cells have different phi_on, so the threads compute
  // different projectors at the start instead of waiting on the same one.
  const bool stopped = detail::parallel_cells(nphi * nw, threads, interrupt, [&](std::size_t c) {
    const std::size_t i = c % nphi, j = c / nphi;
    const IntermittentLaw law = make_law(phi_on[i], w[j], &cache);
    out[i * nw + j] = analyze_monodromy(shared.monodromy(law)).max_multiplier;
  });
  if (interrupted) *interrupted = stopped;
  return out;
}

}  // namespace flexgait
