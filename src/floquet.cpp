#include "flexgait/floquet/analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace flexgait {

FloquetAnalysis analyze_monodromy(const Mat18& Phi) {
  detail::require_finite(Phi.reshaped(), "monodromy");
  const Eigen::EigenSolver<Mat18> es(Phi);
  if (es.info() != Eigen::Success) throw std::runtime_error("analyze_monodromy: the eigen-decomposition failed");
  const ComplexVec18 ev = es.eigenvalues();
  const ComplexMat18 V = es.eigenvectors();
  std::array<int, 18> order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(ev(a)) > std::abs(ev(b)); });
  FloquetAnalysis out;
  for (int i = 0; i < 18; ++i) {
    out.multipliers(i) = ev(order[i]);
    out.vectors.col(i) = V.col(order[i]).normalized();
  }
  // Left eigenvectors (of Phi^T), matched to each multiplier.
  const Eigen::EigenSolver<Mat18> left(Phi.transpose());
  std::array<bool, 18> used{};
  for (int i = 0; i < 18; ++i) {
    int best_k = -1;
    double best_d = 0.0;
    for (int k = 0; k < 18; ++k) {
      if (used[k]) continue;
      const double d = std::abs(left.eigenvalues()(k) - out.multipliers(i));
      if (best_k < 0 || d < best_d) {
        best_k = k;
        best_d = d;
      }
    }
    used[best_k] = true;
    out.left_vectors.col(i) = left.eigenvectors().col(best_k);
  }
  // Keep each complex pair adjacent even when another multiplier has the same modulus.
  for (int i = 0; i + 1 < 18; ++i) {
    const Complex l = out.multipliers(i);
    if (std::abs(l.imag()) <= 1e-12 * std::max(1.0, std::abs(l))) continue;
    int k = i + 1;
    while (k < 18 && std::abs(out.multipliers(k) - std::conj(l)) > 1e-9 * std::max(1.0, std::abs(l))) ++k;
    if (k < 18 && k != i + 1) {
      std::swap(out.multipliers(i + 1), out.multipliers(k));
      out.vectors.col(i + 1).swap(out.vectors.col(k));
      out.left_vectors.col(i + 1).swap(out.left_vectors.col(k));
    }
    ++i;
  }
  double best = -1.0;
  for (int i = 0; i < 18; ++i) {
    const double along_x = std::abs(out.vectors(kX, i));
    if (along_x > best && std::abs(out.multipliers(i) - 1.0) < 0.5) {
      best = along_x;
      out.unit_index = i;
    }
  }
  for (int i = 0; i < 18; ++i) {
    if (i == out.unit_index) continue;
    const double m = std::abs(out.multipliers(i));
    out.max_multiplier = std::max(out.max_multiplier, m);
    if (m > 1.0) ++out.n_unstable;
  }
  for (int i = 0; i < 18;) {
    const Complex l = out.multipliers(i);
    if (std::abs(l.imag()) <= 1e-12 * std::max(1.0, std::abs(l)) || i == 17) {
      // The eigenvector of a real multiplier is real up to a complex phase: remove it.
      const ComplexVec18 v = out.vectors.col(i);
      Eigen::Index k;
      v.cwiseAbs().maxCoeff(&k);
      out.basis.col(i) = (v * std::conj(v(k)) / std::abs(v(k))).real().normalized();
      out.block(i, i) = l.real();
      ++i;
      continue;
    }
    // A complex pair (adjacent after sorting by modulus): basis (Im v, Re v) of the member with
    // Im > 0, block [[a, -b], [b, a]] (eq. 4.3).
    const int p = out.multipliers(i).imag() > 0 ? i : i + 1;
    const Complex lp = out.multipliers(p);
    out.basis.col(i) = out.vectors.col(p).imag();
    out.basis.col(i + 1) = out.vectors.col(p).real();
    out.block(i, i) = lp.real();
    out.block(i, i + 1) = -lp.imag();
    out.block(i + 1, i) = lp.imag();
    out.block(i + 1, i + 1) = lp.real();
    i += 2;
  }
  return out;
}

Vec18 floquet_coefficients(const FloquetAnalysis& a, const Vec18& x_err) {
  detail::require_finite(x_err, "x_err", detail::state_name);
  // Oblique projection on each eigenvector with the left eigenvectors (bi-orthogonal to the
  // right ones), so each coefficient is well defined even where the full basis is nearly
  // singular (the many tiny multipliers of the stiff, damped modes).
  Vec18 c = Vec18::Zero();
  for (int i = 0; i < 18;) {
    const ComplexVec18 v = a.vectors.col(i);
    const ComplexVec18 w = a.left_vectors.col(i);
    const Complex ci = w.transpose() * x_err.cast<Complex>();
    const Complex ni = w.transpose() * v;
    const Complex coef = ci / ni;
    const bool pair = a.block(i, i + (i < 17 ? 1 : 0)) != 0.0 && i < 17;
    if (!pair) {
      // basis column = v rotated to be real and normalized: v = basis * s for a complex s.
      const ComplexVec18 b = a.basis.col(i).cast<Complex>();
      const Complex s = (b.adjoint() * v)(0) / b.squaredNorm();
      c(i) = (coef * s).real();
      ++i;
      continue;
    }
    // Pair (v at Im > 0 member p, conj(v)): x = 2 Re(c_p v_p) = 2 Re(c_p) Re v - 2 Im(c_p) Im v.
    const int p = a.multipliers(i).imag() > 0 ? i : i + 1;
    const ComplexVec18 vp = a.vectors.col(p), wp = a.left_vectors.col(p);
    const Complex cp = Complex(wp.transpose() * x_err.cast<Complex>()) / Complex(wp.transpose() * vp);
    c(i) = -2.0 * cp.imag();     // on Im v
    c(i + 1) = 2.0 * cp.real();  // on Re v
    i += 2;
  }
  return c;
}

void impedance_split(const Mat18& D, const Mat9& J, Mat9& K_total, Mat9& B_total) {
  detail::require_finite(D.reshaped(), "jacobian");
  detail::require_finite(J.reshaped(), "mass_matrix");
  K_total = -J * D.bottomLeftCorner<9, 9>();
  B_total = -J * D.bottomRightCorner<9, 9>();
}

}  // namespace flexgait
