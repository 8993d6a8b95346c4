#include "flexgait/gait/provisional.hpp"

#include <cmath>
#include <stdexcept>

namespace flexgait {

JointReference knee_bend_reference(const Model& model, double period, double mean_knee, double amplitude, int order) {
  if (!(std::isfinite(mean_knee) && std::isfinite(amplitude) && amplitude >= 0.0 && mean_knee - amplitude >= 0.0 &&
        mean_knee + amplitude < 2.5))
    throw std::invalid_argument("knee_bend_reference: need 0 <= mean_knee - amplitude and mean_knee + amplitude < 2.5 rad");
  const double L3 = model.parameters().length_thigh, L2 = model.parameters().length_shank;
  const int n = 256;
  std::vector<double> t(n), ankle(n), knee(n), hip(n);
  for (int i = 0; i < n; ++i) {
    t[i] = period * i / n;
    const double k = mean_knee - amplitude * std::cos(2.0 * M_PI * t[i] / period);
    // Ankle straight below the hip: L3 sin(thigh) + L2 sin(thigh - k) = 0.
    const double thigh = std::atan2(L2 * std::sin(k), L3 + L2 * std::cos(k));
    knee[i] = k;
    hip[i] = thigh;       // relative to an upright HAT
    ankle[i] = k - thigh;  // sole flat: foot angle = shank angle + ankle = 0
  }
  JointReference r;
  r.period = period;
  r.name = "knee bends (provisional)";
  r.source = "flexgait knee_bend_reference: both feet planted, both limbs in phase";
  const FourierSeries fa = fit_fourier(t, ankle, period, order), fk = fit_fourier(t, knee, period, order),
                      fh = fit_fourier(t, hip, period, order);
  for (int side = 0; side < 2; ++side) {
    r.joint[3 * side + 0] = fa;
    r.joint[3 * side + 1] = fk;
    r.joint[3 * side + 2] = fh;
  }
  r.validate();
  return r;
}

}  // namespace flexgait
