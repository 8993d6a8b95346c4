// Quiet standing: the height at which the feet carry the body weight.
#pragma once

#include "flexgait/model/model.hpp"
#include "flexgait/model/types.hpp"

namespace flexgait {

// The state with the posture of q (theta, x and the joint angles; its y is ignored), zero
// velocity, and the HAT height y at which the vertical contact forces sum to body weight.
// Throws std::invalid_argument when the posture has no contact point low enough to touch
// the ground (a foot lifted) or is not finite.
Vec18 standing_state(const Model& model, const Vec9& q = Vec9::Zero());

}  // namespace flexgait
