#include "flexgait/model/standing.hpp"

#include "flexgait/model/dynamics.hpp"

namespace flexgait {

namespace {

// Bisection on [lo, hi] (f(lo), f(hi) of opposite signs) down to adjacent doubles.
template <class F> double bisect(F&& f, double lo, double hi) {
  const bool lo_negative = f(lo) < 0.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    const double fm = f(mid);
    if (fm == 0.0) return mid;
    ((fm < 0.0) == lo_negative ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The HAT height at which the vertical contact forces of posture q (its y ignored) sum to the
// body weight.
double support_height(const Model& model, Vec9 q) {
  const Vec9 w = Vec9::Zero();
  q(kY) = 0.0;
  Eigen::Matrix<double, kNumContacts, 2> pos, vel;
  contact_points<double>(model, q, w, pos, vel);
  // y shifts every contact point by the same amount: put the lowest one at the ground, then
  // lower the body until the vertical force (monotone in the shift) carries the weight.
  const double lowest = pos.col(1).minCoeff();
  const double weight = model.body_weight();
  auto excess = [&](double y) {
    q(kY) = y;
    return contact_forces<double>(model, q, w).col(1).sum() - weight;
  };
  const double hi = -lowest;  // touching, no force
  double lo = hi - 0.01;
  while (excess(lo) < 0.0) {
    lo -= 0.01;
    if (hi - lo > 1.0)
      throw std::invalid_argument("standing_state: the contact cannot carry the body weight within 1 m of penetration");
  }
  return bisect(excess, lo, hi);
}

// Generalized force that holds posture q at rest: K(q) + G(q, 0).
Vec9 holding_force(const Model& model, const Vec9& q) {
  return gravity<double>(model, q) + ground_reaction<double>(model, q, Vec9::Zero());
}

}  // namespace

double standing_height(const Model& model, const Vec9& q) {
  detail::require_finite(q, "q", coordinate_name);
  return support_height(model, q);
}

Vec18 standing_state(const Model& model, const Vec9& q_in) {
  detail::require_finite(q_in, "q", coordinate_name);
  Vec9 q = q_in;
  // The HAT row of K + G (the moment of gravity and the ground about the HAT, joints fixed) as a
  // function of the tilt, the height following the tilt so that the weight stays carried.
  auto moment = [&](double theta) {
    q(kTheta) = theta;
    q(kY) = support_height(model, q);
    return holding_force(model, q)(kTheta);
  };
  const double theta0 = q_in(kTheta);
  double lo = theta0, hi = theta0;
  const double m0 = moment(theta0);
  if (m0 != 0.0) {
    for (double step = 0.01;; step *= 2) {
      if (step > 0.5)
        throw std::invalid_argument(
            "standing_state: no HAT tilt within 0.5 rad of q's balances the body over its support");
      lo = theta0 - step;
      hi = theta0 + step;
      if ((moment(lo) < 0.0) != (m0 < 0.0)) {
        hi = theta0;
        break;
      }
      if ((moment(hi) < 0.0) != (m0 < 0.0)) {
        lo = theta0;
        break;
      }
    }
  }
  const double theta = lo == hi ? theta0 : bisect(moment, lo, hi);
  q(kTheta) = theta;
  q(kY) = support_height(model, q);
  Vec18 x = Vec18::Zero();
  x.head<kNq>() = q;
  return x;
}

PDControl standing_control(const Model& model, const Vec18& x, const JointGains& P, const JointGains& D) {
  detail::require_finite(x, "x", detail::state_name);
  if (x.tail<kNq>().cwiseAbs().maxCoeff() != 0.0)
    throw std::invalid_argument("standing_control: x must be at rest (zero velocities), e.g. from standing_state");
  PDControl law(x.head<kNq>(), P, D);
  law.u_ff = holding_force(model, x.head<kNq>());
  law.u_ff.head<3>().setZero();  // the HAT is unactuated; on a standing state these rows are ~0
  return law;
}

}  // namespace flexgait
