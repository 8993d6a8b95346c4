// Floquet multipliers and vectors of a monodromy matrix (paper §3.1, §4.1, eq. 4.1-4.7), and
// the split of the Jacobian into total joint stiffness and viscosity (eq. 3.6-3.8).
#pragma once

#include "flexgait/model/types.hpp"

#include <complex>

namespace flexgait {

using Complex = std::complex<double>;
using ComplexVec18 = Eigen::Matrix<Complex, 18, 1>;
using ComplexMat18 = Eigen::Matrix<Complex, 18, 18>;

struct FloquetAnalysis {
  ComplexVec18 multipliers;   // sorted by decreasing modulus
  ComplexMat18 vectors;       // eigenvector of each multiplier (unit 2-norm)
  ComplexMat18 left_vectors;  // left eigenvectors (of Phi^T), for the coefficients of eq. (4.5)
  int unit_index = -1;        // the multiplier of the x translation (paper: fixed at 1)
  double max_multiplier = 0;  // largest modulus among the others: stable when < 1
  int n_unstable = 0;         // multipliers (not the unit one) with modulus > 1
  // Real Jordan basis (eq. 4.3): a real eigenvector per real multiplier; (Im v, Re v) for a
  // complex pair, taken at the member with positive imaginary part. basis * block * basis^-1
  // = monodromy.
  Mat18 basis = Mat18::Zero();
  Mat18 block = Mat18::Zero();
  bool stable() const { return max_multiplier < 1.0; }
};

// Eigen-decomposition of Phi; the unit multiplier is the one whose eigenvector is most nearly
// the x direction (e_x is an exact eigenvector with multiplier 1 by shift invariance).
FloquetAnalysis analyze_monodromy(const Mat18& monodromy);

// Coefficients c of an error state on the real Jordan basis, x_err = basis c (eq. 4.5), each by
// oblique projection with the left eigenvectors.
Vec18 floquet_coefficients(const FloquetAnalysis& a, const Vec18& x_err);

// Eq. (3.8): D = [[0, I], [-J^-1 K_total, -J^-1 B_total]] -> K_total = -J D21, B_total = -J D22.
void impedance_split(const Mat18& jacobian, const Mat9& mass_matrix, Mat9& K_total, Mat9& B_total);

}  // namespace flexgait
