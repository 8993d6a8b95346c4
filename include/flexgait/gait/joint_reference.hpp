// The desired joint angles of eq. (2.2): six periodic Fourier series (ankle, knee, hip of the
// left and right limb) with one period T, and the gait file that stores them.
#pragma once

#include "flexgait/gait/fourier.hpp"

#include <string>
#include <vector>

namespace flexgait {

// The gait file format ("flexgait_gait", docs/gait.md) this flexgait writes and the only one it
// reads: a file of another version is refused rather than read by rules it was not written for.
constexpr int kGaitFormatVersion = 1;

struct JointReference {
  double period = kPaperPeriod;
  // In q order: ankle_left, knee_left, hip_left, ankle_right, knee_right, hip_right (q[3..8]).
  FourierSeries joint[6];
  std::string name;
  std::string source;
  // Optional: the constraint model's HAT state (theta, x, y, theta', x', y'; rad, m, rad/s,
  // m/s) at phase 0 on its periodic orbit, a ready start for the orbit search of a walking
  // gait (empty when the file gives none).
  std::vector<double> hat_start;

  // A right limb that follows the left one half a period later (a symmetric gait).
  static JointReference symmetric(const FourierSeries& ankle, const FourierSeries& knee, const FourierSeries& hip);

  void validate() const;  // std::invalid_argument naming the joint

  // Joint angles (rad), rates and accelerations at t into entries 3..8; entries 0..2 untouched.
  void evaluate(double t, Vec9& q, Vec9& qd, Vec9& qdd) const {
    for (int j = 0; j < 6; ++j) joint[j].evaluate(t, q(3 + j), qd(3 + j), qdd(3 + j));
  }
};

// Gait files (JSON, docs/gait.md): period, angle unit, and per joint {a0, a, b}; the right limb
// may be omitted (then it is the left one shifted by T/2); optionally hat_start (6 numbers, SI,
// angles in rad whatever angle_unit says). Unknown keys, a missing joint, a
// non-positive period or a non-finite coefficient are errors naming what is wrong.
JointReference gait_from_json(const std::string& text, const std::string& origin = "<string>");
JointReference load_gait(const std::string& path);
std::string gait_to_json(const JointReference& ref);
void save_gait(const std::string& path, const JointReference& ref);

}  // namespace flexgait
