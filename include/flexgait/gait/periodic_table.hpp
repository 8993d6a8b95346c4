// A periodic signal tabulated with its first three derivatives on a uniform grid and read back
// by septic Hermite interpolation: C3, exact at the knots, error O(h^8). It carries the HAT
// motion of x_r: a walking cycle's heel strikes put sharp transients in the HAT's acceleration
// that no Fourier fit of modest order follows (eq. 2.8 then fails by a body weight), while the
// constraint model itself gives value, rate, acceleration and jerk at every knot. The order is
// high so that the knots can be few: the second derivative between knots amplifies the knot
// values' round-off by 1/h^2 — and so would any mismatch of the last interval's end: a signal
// periodic only up to its orbit's residual (1e-12) would err by residual / h^2 there if the
// interval closed on knot 0. So the table keeps a knot at t = period too, the left limit of the
// same run, and the seam is a jump of the residual's size instead.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexgait {

struct PeriodicTable {
  double period = 1.0;
  std::vector<double> y, dy, ddy, dddy;  // at t_k = k period / n, k = 0..n (n intervals)

  int intervals() const { return static_cast<int>(y.size()) - 1; }

  void evaluate(double t, double& v, double& d1, double& d2) const {
    if (!std::isfinite(t) || y.empty())
      throw std::invalid_argument(y.empty() ? "PeriodicTable: empty table" : "t must be finite, got " + std::to_string(t));
    const int n = intervals();
    const double h = period / n;
    double u = std::fmod(t, period);
    if (u < 0) u += period;
    int i = static_cast<int>(u / h);
    if (i >= n) i = n - 1;
    if (i < 0) i = 0;
    const int j = i + 1;
    const double s = u / h - i;
    // p(s) = sum c_k s^k on [0, 1] with value, h y', h^2 y'', h^3 y''' matched at both ends.
    const double y0 = y[i], y1 = y[j], V0 = dy[i] * h, V1 = dy[j] * h, A0 = ddy[i] * h * h, A1 = ddy[j] * h * h,
                 J0 = dddy[i] * h * h * h, J1 = dddy[j] * h * h * h, dy01 = y1 - y0;
    double c[8];
    c[0] = y0;
    c[1] = V0;
    c[2] = 0.5 * A0;
    c[3] = J0 / 6.0;
    c[4] = -5 * A0 + 2.5 * A1 - 2 * J0 / 3 - J1 / 6 - 20 * V0 - 15 * V1 + 35 * dy01;
    c[5] = 10 * A0 - 7 * A1 + J0 + 0.5 * J1 + 45 * V0 + 39 * V1 - 84 * dy01;
    c[6] = -7.5 * A0 + 6.5 * A1 - 2 * J0 / 3 - 0.5 * J1 - 36 * V0 - 34 * V1 + 70 * dy01;
    c[7] = 2 * A0 - 2 * A1 + J0 / 6 + J1 / 6 + 10 * V0 + 10 * V1 - 20 * dy01;
    double p = c[7], dp = 7 * c[7], ddp = 42 * c[7];
    for (int k = 6; k >= 0; --k) {
      p = p * s + c[k];
      if (k >= 1) dp = dp * s + k * c[k];
      if (k >= 2) ddp = ddp * s + k * (k - 1) * c[k];
    }
    v = p;
    d1 = dp / h;
    d2 = ddp / (h * h);
  }
  double operator()(double t) const {
    double v, d1, d2;
    evaluate(t, v, d1, d2);
    return v;
  }
};

}  // namespace flexgait
