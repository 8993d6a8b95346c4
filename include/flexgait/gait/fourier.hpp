// Periodic Fourier series with exact derivatives (paper eq. 2.2: the joint angles are 8th-order
// series with period T), and their least-squares fit from samples.
#pragma once

#include "flexgait/model/types.hpp"

#include <vector>

namespace flexgait {

// y(t) = a0 + sum_{k=1..K} a_k cos(k w t) + b_k sin(k w t),  w = 2 pi / period.
struct FourierSeries {
  double period = kPaperPeriod;
  double a0 = 0.0;
  std::vector<double> a, b;  // a[k-1], b[k-1] for k = 1..K

  int order() const { return static_cast<int>(a.size()); }
  void validate(const char* name = "Fourier series") const;

  // Value and first and second time derivatives at t; one sincos per call, the harmonics by
  // the angle-addition recurrence.
  void evaluate(double t, double& y, double& dy, double& ddy) const {
    detail::require_finite_value(t, "t");
    const double w = 2.0 * M_PI / period;
    const double c1 = std::cos(w * t), s1 = std::sin(w * t);
    double ck = 1.0, sk = 0.0;
    y = a0;
    dy = 0.0;
    ddy = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double cn = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = cn;
      const double kw = static_cast<double>(k + 1) * w;
      const double ac = a[k] * ck, bs = b[k] * sk;
      y += ac + bs;
      dy += kw * (b[k] * ck - a[k] * sk);
      ddy -= kw * kw * (ac + bs);
    }
  }
  double operator()(double t) const {
    double y, dy, ddy;
    evaluate(t, y, dy, ddy);
    return y;
  }
  // The same curve delayed by dt: y_shifted(t) = y(t - dt).
  FourierSeries shifted(double dt) const;
};

// Least-squares fit of a series of the given order to samples (t_i, y_i); needs at least
// 2 order + 1 distinct samples within the period. Throws std::invalid_argument otherwise.
FourierSeries fit_fourier(const std::vector<double>& t, const std::vector<double>& y, double period, int order);

}  // namespace flexgait
