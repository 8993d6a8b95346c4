// The fast path for many gain sets: along the gain-independent reference x_r the Jacobian is
// affine in the gains, D(t) = D0(t) - [[0, 0], [J^-1 P, J^-1 D]] (D0: zero gains), so D0 and
// J^-1 are computed once per gait and phase on a grid, and each gain set costs only the linear
// integration: the trapezoidal rule (A-stable, for the stiff light-foot modes) on the grid and
// on every other grid point, combined by Richardson extrapolation (fourth order).
#pragma once

#include "flexgait/control/tracking.hpp"

#include <functional>
#include <vector>

namespace flexgait {

struct VariationalGrid {
  double t0 = 0.0, period = 0.0;
  double phi0 = 0.0;         // phase of x_r at t0
  int steps = 0;             // even; the coarse pass uses every other point
  std::vector<Mat18> D0;     // df/dx at zero gains, at t0 + k period / steps
  std::vector<Mat9> J_inv;   // inverse mass matrix along x_r
};

// steps: even and >= 2 (std::invalid_argument otherwise).
void require_grid_steps(int steps);

// Grid along x_r(t; phi0) of `cycle`, `steps` intervals over one period.
// 2000 steps: the fast path agrees with the CVODES route to 1e-5 on a walking cycle (docs/floquet.md).
// `interrupt` is asked every ~10 ms; when it returns true the build throws Interrupted.
constexpr int kVariationalGridSteps = 2000;
VariationalGrid variational_grid(const Model& model, const ReferenceCycle& cycle, double phi0 = 0.0,
                                 int steps = kVariationalGridSteps, const std::function<bool()>& interrupt = {});

// Monodromy for gains P, D (9-vector diagonals, finite and >= 0, zero on the HAT rows).
// `interrupt` as for variational_grid (a grid of a million steps takes seconds).
Mat18 monodromy_affine(const VariationalGrid& grid, const Vec9& P, const Vec9& D, const std::function<bool()>& interrupt = {});

// Largest multiplier modulus (unit one excluded) over a grid of (Pa, Pk, Ph), D the same on
// every joint; values[(ia * nk + ik) * nh + ih]. Runs on `threads` threads (0: all cores); an
// exception in any of them (e.g. a failed eigen-decomposition) reaches the caller. The axes must
// be non-empty, their gains and D finite and >= 0. `interrupt` is asked on the calling thread
// (every ~10 ms, inside a cell too); when it returns true the map stops, *interrupted is set
// and the cells not finished are NaN (the finished ones are kept).
std::vector<double> max_multiplier_map(const VariationalGrid& grid, const std::vector<double>& Pa, const std::vector<double>& Pk,
                                       const std::vector<double>& Ph, double D = kPaperD, int threads = 0,
                                       const std::function<bool()>& interrupt = {}, bool* interrupted = nullptr);

namespace detail {
// The maps' worker pool: cell(i) for every i in [0, n) on `threads` threads (0: all cores; < 0:
// std::invalid_argument), handed out in order. The first exception of any worker stops the
// others and reaches the caller. `interrupt` is asked before each cell on the calling thread;
// when it returns true no further cell starts and the result is true (the finished cells stay).
bool parallel_cells(std::size_t n, int threads, const std::function<bool()>& interrupt,
                    const std::function<void(std::size_t)>& cell);
}  // namespace detail

}  // namespace flexgait
