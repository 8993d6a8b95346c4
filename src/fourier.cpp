#include "flexgait/gait/fourier.hpp"

#include <Eigen/QR>

#include <sstream>
#include <stdexcept>

namespace flexgait {

void FourierSeries::validate(const char* name) const {
  std::ostringstream s;
  if (!(std::isfinite(period) && period > 0.0)) {
    s << name << ": period must be finite and > 0, got " << period;
    throw std::invalid_argument(s.str());
  }
  if (a.size() != b.size()) {
    s << name << ": " << a.size() << " cosine and " << b.size() << " sine coefficients (must be equal)";
    throw std::invalid_argument(s.str());
  }
  if (!std::isfinite(a0)) throw std::invalid_argument(std::string(name) + ": a0 is not finite");
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k])) {
      s << name << ": " << (std::isfinite(a[k]) ? "b[" : "a[") << k << "] (harmonic " << k + 1 << ") is not finite, got "
        << (std::isfinite(a[k]) ? b[k] : a[k]);
      throw std::invalid_argument(s.str());
    }
  }
}

FourierSeries FourierSeries::shifted(double dt) const {
  detail::require_finite_value(dt, "dt");
  FourierSeries out = *this;
  const double w = 2.0 * M_PI / period;
  for (std::size_t k = 0; k < a.size(); ++k) {
    // a cos(kw(t - dt)) + b sin(kw(t - dt)) expanded in cos(kwt), sin(kwt)
    const double c = std::cos((k + 1) * w * dt), s = std::sin((k + 1) * w * dt);
    out.a[k] = a[k] * c - b[k] * s;
    out.b[k] = a[k] * s + b[k] * c;
  }
  return out;
}

FourierSeries fit_fourier(const std::vector<double>& t, const std::vector<double>& y, double period, int order) {
  if (t.size() != y.size()) throw std::invalid_argument("fit_fourier: t and y must have the same length");
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("fit_fourier: period must be finite and > 0");
  if (order < 0) throw std::invalid_argument("fit_fourier: order must be >= 0");
  const long n = static_cast<long>(t.size()), m = 2 * order + 1;
  if (n < m) {
    std::ostringstream s;
    s << "fit_fourier: order " << order << " needs at least " << m << " samples, got " << n;
    throw std::invalid_argument(s.str());
  }
  const double w = 2.0 * M_PI / period;
  Eigen::MatrixXd A(n, m);
  Eigen::VectorXd rhs(n);
  for (long i = 0; i < n; ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i])) {
      std::ostringstream s;
      s << "fit_fourier: sample " << i << " is not finite (t[" << i << "] = " << t[i] << ", y[" << i << "] = " << y[i] << ")";
      throw std::invalid_argument(s.str());
    }
    A(i, 0) = 1.0;
    for (int k = 1; k <= order; ++k) {
      A(i, 2 * k - 1) = std::cos(k * w * t[i]);
      A(i, 2 * k) = std::sin(k * w * t[i]);
    }
    rhs(i) = y[i];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < m) {
    std::ostringstream s;
    s << "fit_fourier: the samples do not determine an order-" << order << " series (rank " << qr.rank() << " < " << m
      << "); give more distinct times within one period";
    throw std::invalid_argument(s.str());
  }
  const Eigen::VectorXd c = qr.solve(rhs);
  FourierSeries f;
  f.period = period;
  f.a0 = c(0);
  f.a.resize(order);
  f.b.resize(order);
  for (int k = 1; k <= order; ++k) {
    f.a[k - 1] = c(2 * k - 1);
    f.b[k - 1] = c(2 * k);
  }
  return f;
}

}  // namespace flexgait
