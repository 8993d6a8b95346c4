#include "flexgait/model/standing.hpp"

#include "flexgait/contact/contact.hpp"

namespace flexgait {

Vec18 standing_state(const Model& model, const Vec9& q_in) {
  detail::require_finite(q_in, "q", coordinate_name);
  Vec9 q = q_in;
  const Vec9 w = Vec9::Zero();
  q(kY) = 0.0;
  Eigen::Matrix<double, 4, 2> pos, vel;
  contact_points<double>(model, q, w, pos, vel);
  // y shifts every contact point by the same amount: put the lowest one at the ground, then
  // lower the body until the vertical force (monotone in the shift) carries the weight.
  const double lowest = pos.col(1).minCoeff();
  auto vertical = [&](double y) {
    q(kY) = y;
    return contact_forces<double>(model, q, w).col(1).sum();
  };
  const double weight = model.body_weight();
  double hi = -lowest;  // touching, no force
  double lo = hi - 0.01;
  while (vertical(lo) < weight) {
    lo -= 0.01;
    if (hi - lo > 1.0)
      throw std::invalid_argument("standing_state: the contact cannot carry the body weight within 1 m of penetration");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (vertical(mid) < weight ? hi : lo) = mid;
  }
  Vec18 x = Vec18::Zero();
  x.head<kNq>() = q;
  x(kY) = 0.5 * (lo + hi);
  return x;
}

}  // namespace flexgait
