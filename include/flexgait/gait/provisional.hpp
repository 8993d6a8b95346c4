// A provisional reference for exercising the gait machinery, older than flexgait's default
// walking gait: rhythmic knee bends with both feet planted (the smooth, fast case of the tests).
#pragma once

#include "flexgait/gait/joint_reference.hpp"
#include "flexgait/model/model.hpp"

namespace flexgait {

// Both limbs in phase: knee flexion k(t) = mean_knee - amplitude cos(2 pi t / period), the
// ankle kept straight below the hip and the sole flat (for an upright HAT), so the hip and
// ankle angles follow from k by the leg's geometry; each fitted by a series of `order`.
JointReference knee_bend_reference(const Model& model, double period = kPaperPeriod, double mean_knee = 0.35,
                                   double amplitude = 0.15, int order = 8);

}  // namespace flexgait
