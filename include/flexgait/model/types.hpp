// Fixed-size types and index names of the 9-coordinate, 18-state model (paper eq. 2.1).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexgait {

constexpr int kNq = 9;   // generalized coordinates q
constexpr int kNx = 18;  // state x = (q, omega)
constexpr int kNumContacts = 4;

// The period of the paper's gait T (s): the default wherever a period must be chosen before a
// gait gives one (a new joint reference, the knee bends, the designer, fit_gait).
constexpr double kPaperPeriod = 1.135;

template <class S> using Vector9 = Eigen::Matrix<S, 9, 1>;
template <class S> using Vector18 = Eigen::Matrix<S, 18, 1>;
template <class S> using Matrix9 = Eigen::Matrix<S, 9, 9>;
template <class S> using Vector2 = Eigen::Matrix<S, 2, 1>;
using Vec2 = Vector2<double>;
using Vec9 = Vector9<double>;
using Vec18 = Vector18<double>;
using Mat9 = Matrix9<double>;
using Mat18 = Eigen::Matrix<double, 18, 18>;
using Mat9x18 = Eigen::Matrix<double, 9, 18>;
// One row per contact point (kHeelLeft, kToeLeft, kHeelRight, kToeRight), columns (Fx, Fy) in N.
using ContactForces = Eigen::Matrix<double, kNumContacts, 2>;

// q = (theta, x, y, ankle_l, knee_l, hip_l, ankle_r, knee_r, hip_r), eq. (2.1).
enum Coordinate : int {
  kTheta = 0,
  kX = 1,
  kY = 2,
  kAnkleLeft = 3,
  kKneeLeft = 4,
  kHipLeft = 5,
  kAnkleRight = 6,
  kKneeRight = 7,
  kHipRight = 8,
};

enum Side : int { kLeft = 0, kRight = 1 };
enum ContactPoint : int { kHeelLeft = 0, kToeLeft = 1, kHeelRight = 2, kToeRight = 3 };

inline const char* coordinate_name(int i) {
  static const char* names[] = {"theta",      "x",         "y",           "ankle_left", "knee_left",
                                "hip_left",   "ankle_right", "knee_right", "hip_right"};
  return (i >= 0 && i < kNq) ? names[i] : "?";
}

inline const char* contact_name(int i) {
  static const char* names[] = {"heel_left", "toe_left", "heel_right", "toe_right"};
  return (i >= 0 && i < kNumContacts) ? names[i] : "?";
}

// A file that cannot be opened for reading (Python: FileNotFoundError) or written (OSError).
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& what, bool writing) : std::runtime_error(what), writing_(writing) {}
  bool writing() const { return writing_; }

 private:
  bool writing_;
};

namespace detail {
template <class S> double value_of(const S& s) {
  if constexpr (std::is_arithmetic_v<S>) return static_cast<double>(s);
  else return static_cast<double>(s.value());
}

// Throws std::invalid_argument naming the first non-finite entry of v.
template <class Derived>
void require_finite(const Eigen::MatrixBase<Derived>& v, const char* what, const char* (*entry_name)(int) = nullptr) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double vi = value_of(v(i));
    if (!std::isfinite(vi)) {
      std::ostringstream s;
      s << what << " has a non-finite entry " << i;
      if (entry_name) s << " (" << entry_name(static_cast<int>(i)) << ")";
      s << ": " << vi;
      throw std::invalid_argument(s.str());
    }
  }
}

inline const char* state_name(int i) {
  static const char* names[] = {"theta",          "x",           "y",            "ankle_left",
                                "knee_left",      "hip_left",    "ankle_right",  "knee_right",
                                "hip_right",      "dtheta",      "dx",           "dy",
                                "dankle_left",    "dknee_left",  "dhip_left",    "dankle_right",
                                "dknee_right",    "dhip_right"};
  return (i >= 0 && i < kNx) ? names[i] : "?";
}

// Names of the entries of omega (the rates of q): "dtheta", "dx", ..., as in state_name.
inline const char* rate_name(int i) { return (i >= 0 && i < kNq) ? state_name(i + kNq) : "?"; }

// Scalar arguments: std::invalid_argument "<what> must be finite[ and > 0 | and >= 0], got <v>".
inline void require_finite_value(double v, const char* what) {
  if (!std::isfinite(v)) {
    std::ostringstream s;
    s << what << " must be finite, got " << v;
    throw std::invalid_argument(s.str());
  }
}
inline void require_positive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    std::ostringstream s;
    s << what << " must be finite and > 0, got " << v;
    throw std::invalid_argument(s.str());
  }
}
inline void require_nonnegative(double v, const char* what) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    std::ostringstream s;
    s << what << " must be finite and >= 0, got " << v;
    throw std::invalid_argument(s.str());
  }
}
}  // namespace detail

}  // namespace flexgait
