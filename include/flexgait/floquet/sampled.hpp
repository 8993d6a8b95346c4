// The gain-affine fast path along a sampled motion instead of a ReferenceCycle: what
// flexgait.optimize's stability term evaluates on a candidate cycle, whose motion is a truncated
// Fourier series (joints and HAT) rather than a constraint-model orbit, so that the full model's
// multipliers enter the optimisation without an orbit search per evaluation.
#pragma once

#include "flexgait/floquet/affine.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace flexgait {

// One sample per row: q, omega, qdd (27 columns).
using MotionSamples = Eigen::Matrix<double, Eigen::Dynamic, 3 * kNq, Eigen::RowMajor>;
// Moduli of the 17 multipliers other than the x translation's, in decreasing order.
using Moduli17 = Eigen::Matrix<double, kNx - 1, 1>;

// Grid along the motion sampled at t = k period / steps, k = 0..steps (steps + 1 rows, steps
// even >= 2). The feed-forward there is the motion's inverse dynamics U = J qdd + B + K + G
// (eq. 2.6, contact forces from the model's law), so the samples solve the model under it with
// zero gains, and D0 = df/dx at that U, held fixed (U_ff depends on t only). For samples of x_r
// this is variational_grid's grid up to the HAT rows of U (zero on x_r, eq. 2.8).
VariationalGrid variational_grid_from_samples(const Model& model, double period, const MotionSamples& samples);

// The grid above and its derivative in each sample's 27 values (q, omega, qdd; grid point k
// depends on sample k alone) by forward differences of `step`: d(bottom rows of D0)/ds and
// d(J^-1)/ds, what an adjoint gradient of the fast path's monodromy in the samples needs (the
// monodromy is a product of steps, each of two neighbouring points: its derivative in all
// samples costs these 27 perturbed grids and a backward pass, not one grid per direction as
// sampled_monodromies' differences). Runs on `threads` threads (0: all cores).
struct SampledGridJet {
  VariationalGrid grid;
  // per grid point: 27 blocks side by side, block c = d/ds_c (c = 9 * {0 q, 1 omega, 2 qdd} + coordinate)
  std::vector<Eigen::Matrix<double, kNq, kNx * 3 * kNq>> dB0;
  std::vector<Eigen::Matrix<double, kNq, kNq * 3 * kNq>> dJ_inv;
};
SampledGridJet sampled_grid_jet(const Model& model, double period, const MotionSamples& samples, double step,
                                int threads = 0, const std::function<bool()>& interrupt = {},
                                bool* interrupted = nullptr);

// Phi's column x is e_x exactly (shift invariance: nothing depends on x), so its other 17
// multipliers are the eigenvalues of Phi without row and column x (std::runtime_error if that
// column is not e_x to 1e-9, or when the eigen-decomposition fails).
Moduli17 multiplier_moduli(const Mat18& monodromy);

// A gain set of the fast path: 9-vector diagonals (HAT entries 0).
struct GainSet {
  Vec9 P, D;
};

// Monodromies of the sampled motion (result entries 0 .. n_gains - 1) and of the motion perturbed
// along each direction (entries (1 + j) n_gains ..), one per gain set, directions as below; NaN
// where not computed (interrupted). What the moduli below are taken of, and what the transient
// growth term of flexgait.optimize powers.
std::vector<Mat18> sampled_monodromies(const Model& model, double period, const MotionSamples& samples,
                                       const std::vector<GainSet>& gains,
                                       const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& directions,
                                       const std::vector<int>& coordinate, double step, int threads = 0,
                                       const std::function<bool()>& interrupt = {}, bool* interrupted = nullptr);

// Moduli of the sampled motion (result row 0) and of the motion perturbed along each direction
// (row 1 + j), for each gain set: row r holds n_gains blocks of 17. Direction j changes
// coordinate coordinate[j] (0..8) of q, omega and qdd at every sample by step times
// columns 0, 1, 2 of directions[j] ((steps + 1) x 3) — a finite-difference column of the
// moduli's derivative in one Fourier coefficient. Runs on `threads` threads (0: all cores);
// `interrupt` as for max_multiplier_map (*interrupted set; rows not computed are NaN).
Eigen::MatrixXd sampled_moduli(const Model& model, double period, const MotionSamples& samples,
                               const std::vector<GainSet>& gains,
                               const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& directions,
                               const std::vector<int>& coordinate, double step, int threads = 0,
                               const std::function<bool()>& interrupt = {}, bool* interrupted = nullptr);

}  // namespace flexgait
