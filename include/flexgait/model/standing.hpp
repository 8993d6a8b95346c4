// Quiet standing: an equilibrium of the model on both feet, and the law that holds it.
#pragma once

#include "flexgait/control/pd.hpp"
#include "flexgait/model/model.hpp"
#include "flexgait/model/types.hpp"

namespace flexgait {

// An equilibrium at rest: the joint angles and x of q, zero velocity, and the HAT tilt theta and
// height y solved so that the ground carries the body weight and the contact forces' moment
// balances gravity's (the centre of pressure under the centre of mass). theta starts from q's
// and moves little (the feet rotate with the body until the pressure shifts between heel and
// toe). Held by standing_control, f(x, t) = 0 up to round-off.
// Throws std::invalid_argument when q is not finite, no point of the posture can carry the
// weight, or no tilt within 0.5 rad of q's balances it.
Vec18 standing_state(const Model& model, const Vec9& q = Vec9::Zero());

// The HAT height at which posture q (its y ignored) carries the body weight, tilt as given.
double standing_height(const Model& model, const Vec9& q);

// PD control about the posture of a standing state x with the feed-forward that holds it at
// rest: u_ff = K(q) + G(q, 0) on the joints (gravity and ground compensation), zero on the HAT.
PDControl standing_control(const Model& model, const Vec18& x, const JointGains& P, const JointGains& D);

}  // namespace flexgait
