// Body, foot and ground-contact parameters of the seven-link biped (paper table 1).
// One name and one SI unit per quantity; the same names are the JSON keys, the Python
// attributes and the rows of the parameter table in docs/model.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace flexgait {

// X(name, default, unit, paper symbol, rule, description)
// rule: positive (> 0), nonnegative (>= 0).
#define FLEXGAIT_PARAMETER_LIST(X)                                                              \
  X(gravity, 9.8, "m/s^2", "g", nonnegative, "gravitational acceleration")                      \
  X(mass_hat, 40.548, "kg", "m0", positive, "head-arms-trunk (HAT) mass")                       \
  X(mass_thigh, 6.882, "kg", "m3", positive, "mass of one thigh")                               \
  X(mass_shank, 3.162, "kg", "m2", positive, "mass of one shank")                               \
  X(mass_foot, 0.682, "kg", "m1", positive, "mass of one foot")                                 \
  X(length_hat, 0.536, "m", "L0", positive, "hip to top of the HAT")                            \
  X(length_thigh, 0.420, "m", "L3", positive, "hip to knee")                                    \
  X(length_shank, 0.379, "m", "L2", positive, "knee to ankle")                                  \
  X(length_foot, 0.122, "m", "L1", positive, "ankle to toe contact point (straight line)")       \
  X(com_hat, 0.332, "m", "l0", nonnegative, "hip to HAT centre of mass, along the HAT")         \
  X(com_thigh, 0.200, "m", "l3", nonnegative, "hip to thigh centre of mass")                    \
  X(com_shank, 0.154, "m", "l2", nonnegative, "knee to shank centre of mass")                   \
  X(com_foot, 0.050, "m", "l1", nonnegative, "ankle to foot centre of mass, on the ankle-toe line") \
  X(inertia_hat, 1.09933, "kg m^2", "I0", positive, "HAT moment of inertia about its CoM")      \
  X(inertia_thigh, 0.09485, "kg m^2", "I3", positive, "thigh moment of inertia about its CoM")  \
  X(inertia_shank, 0.03001, "kg m^2", "I2", positive, "shank moment of inertia about its CoM")  \
  X(inertia_foot, 0.00014, "kg m^2", "I1", positive, "foot moment of inertia about its CoM")    \
  X(foot_height, 0.06, "m", "-", positive, "depth of the sole (heel and toe points) below the ankle") \
  X(heel_offset, 0.05, "m", "-", nonnegative, "heel point behind the ankle, along the sole")    \
  X(contact_stiffness, 1.0e9, "N/m^3", "-", positive, "k of the cubic vertical law F = k d^3 (1 - c v)") \
  X(contact_damping, 5.0, "s/m", "-", nonnegative, "Hunt-Crossley damping c of the vertical law") \
  X(contact_smoothing, 0.01, "1", "-", positive, "width of the smooth positive part of (1 - c v)") \
  X(friction_coefficient, 1.0, "1", "-", nonnegative, "Coulomb friction coefficient mu")        \
  X(friction_velocity, 0.02, "m/s", "-", positive, "slip speed v0 of the smooth friction law")

struct Parameters {
#define FLEXGAIT_DECLARE_FIELD(name, def, unit, sym, rule, doc) double name = def;
  FLEXGAIT_PARAMETER_LIST(FLEXGAIT_DECLARE_FIELD)
#undef FLEXGAIT_DECLARE_FIELD

  // Every field equal (==).
  bool operator==(const Parameters& o) const {
#define FLEXGAIT_EQUAL_FIELD(name, def, unit, sym, rule, doc) if (!(name == o.name)) return false;
    FLEXGAIT_PARAMETER_LIST(FLEXGAIT_EQUAL_FIELD)
#undef FLEXGAIT_EQUAL_FIELD
    return true;
  }
  bool operator!=(const Parameters& o) const { return !(*this == o); }

  // Throws std::invalid_argument naming the first offending parameter.
  void validate() const;

  // Access by name; an unknown name throws std::invalid_argument (with the closest known name).
  void set(const std::string& name, double value);
  double get(const std::string& name) const;
};

struct ParameterInfo {
  std::string name;
  double default_value;
  std::string unit;
  std::string paper_symbol;
  std::string rule;
  std::string description;
};

// The parameter table, in declaration order.
const std::vector<ParameterInfo>& parameter_info();

// Reads a JSON object of {name: number}; keys not given keep their defaults.
// Unknown keys, non-numbers and invalid values throw std::invalid_argument; a missing or
// unreadable file throws std::runtime_error.
Parameters parameters_from_json(const std::string& json_text, const std::string& origin = "<string>");
// The same from (name, value) pairs (a TOML file read by Python, keyword arguments): unknown
// names and invalid values throw std::invalid_argument prefixed by origin.
Parameters parameters_from_values(const std::vector<std::pair<std::string, double>>& values,
                                  const std::string& origin = "<values>");
Parameters load_parameters(const std::string& path);
std::string parameters_to_json(const Parameters& p);

}  // namespace flexgait
