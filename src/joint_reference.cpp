#include "flexgait/gait/joint_reference.hpp"

#include "json_text.hpp"
#include "text_file.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flexgait {

namespace {
const char* kJointNames[6] = {"ankle_left", "knee_left", "hip_left", "ankle_right", "knee_right", "hip_right"};

[[noreturn]] void bad(const std::string& origin, const std::string& what) {
  throw std::invalid_argument(origin + ": " + what);
}

double number(const nlohmann::json& v, const std::string& origin, const std::string& where) {
  if (!v.is_number()) bad(origin, where + " must be a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) bad(origin, where + " is not finite");
  return d;
}
}  // namespace

JointReference JointReference::symmetric(const FourierSeries& ankle, const FourierSeries& knee, const FourierSeries& hip) {
  JointReference r;
  r.period = ankle.period;
  r.joint[0] = ankle;
  r.joint[1] = knee;
  r.joint[2] = hip;
  for (int j = 0; j < 3; ++j) r.joint[3 + j] = r.joint[j].shifted(0.5 * r.period);
  r.validate();
  return r;
}

void JointReference::validate() const {
  if (!(std::isfinite(period) && period > 0.0)) {
    std::ostringstream s;
    s << "gait period must be finite and > 0, got " << period;
    throw std::invalid_argument(s.str());
  }
  for (int j = 0; j < 6; ++j) {
    joint[j].validate(kJointNames[j]);
    if (std::abs(joint[j].period - period) > 1e-12 * period) {
      std::ostringstream s;
      s << kJointNames[j] << ": period " << joint[j].period << " differs from the gait period " << period;
      throw std::invalid_argument(s.str());
    }
  }
  if (!hat_start.empty() && hat_start.size() != 6) throw std::invalid_argument("hat_start must have 6 entries or none");
  for (double h : hat_start)
    if (!std::isfinite(h)) throw std::invalid_argument("hat_start is not finite");
}

JointReference gait_from_json(const std::string& text, const std::string& origin) {
  nlohmann::json j = detail::parse_json_strictly(text, origin);
  if (!j.is_object()) bad(origin, "expected a JSON object");
  static const std::set<std::string> top = {"flexgait_gait", "name", "source", "notes", "period", "angle_unit", "joints", "hat_start"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!top.count(it.key())) bad(origin, "unknown key '" + it.key() + "'");
  if (!j.contains("period")) bad(origin, "missing 'period' (s)");
  if (!j.contains("joints") || !j["joints"].is_object()) bad(origin, "missing 'joints' object");
  JointReference r;
  r.period = number(j["period"], origin, "'period'");
  if (!(r.period > 0.0)) bad(origin, "'period' must be > 0, got " + j["period"].dump());
  double scale = 1.0;
  if (j.contains("angle_unit")) {
    const auto u = j["angle_unit"];
    if (u == "rad") scale = 1.0;
    else if (u == "deg") scale = M_PI / 180.0;
    else bad(origin, "'angle_unit' must be \"rad\" or \"deg\", got " + u.dump());
  }
  for (const char* key : {"name", "source", "notes"})
    if (j.contains(key) && !j[key].is_string()) bad(origin, std::string("'") + key + "' must be a string, got " + j[key].dump());
  if (j.contains("flexgait_gait") && !j["flexgait_gait"].is_number())
    bad(origin, "'flexgait_gait' (the format version) must be a number, got " + j["flexgait_gait"].dump());
  if (j.contains("flexgait_gait") && j["flexgait_gait"].get<double>() != kGaitFormatVersion)
    bad(origin, "gait file format version " + j["flexgait_gait"].dump() + " ('flexgait_gait'); this flexgait reads version " +
                    std::to_string(kGaitFormatVersion) + " (a newer flexgait may have written it)");
  if (j.contains("name")) r.name = j["name"].get<std::string>();
  if (j.contains("source")) r.source = j["source"].get<std::string>();
  if (j.contains("hat_start")) {
    const auto& h = j["hat_start"];
    if (!h.is_array() || h.size() != 6)
      bad(origin, "'hat_start' must be 6 numbers (theta, x, y, theta', x', y'), got " + h.dump());
    for (std::size_t i = 0; i < 6; ++i) r.hat_start.push_back(number(h[i], origin, "'hat_start'[" + std::to_string(i) + "]"));
  }
  const auto& joints = j["joints"];
  for (auto it = joints.begin(); it != joints.end(); ++it) {
    bool known = false;
    for (const char* n : kJointNames) known |= it.key() == n;
    if (!known) bad(origin, "unknown joint '" + it.key() + "' (joints: ankle_left, knee_left, hip_left, ankle_right, knee_right, hip_right)");
  }
  int right_given = 0;
  for (int k = 0; k < 6; ++k) {
    const std::string name = kJointNames[k];
    if (!joints.contains(name)) {
      if (k < 3) bad(origin, "missing joint '" + name + "'");
      continue;
    }
    if (k >= 3) ++right_given;
    const auto& c = joints[name];
    if (!c.is_object()) bad(origin, "joint '" + name + "' must be an object {a0, a, b}");
    for (auto it = c.begin(); it != c.end(); ++it)
      if (it.key() != "a0" && it.key() != "a" && it.key() != "b") bad(origin, "joint '" + name + "': unknown key '" + it.key() + "'");
    if (!c.contains("a0") || !c.contains("a") || !c.contains("b")) bad(origin, "joint '" + name + "' needs a0, a and b");
    if (!c["a"].is_array() || !c["b"].is_array() || c["a"].size() != c["b"].size())
      bad(origin, "joint '" + name + "': a and b must be arrays of the same length");
    FourierSeries f;
    f.period = r.period;
    f.a0 = scale * number(c["a0"], origin, "joint '" + name + "' a0");
    for (std::size_t i = 0; i < c["a"].size(); ++i) {
      f.a.push_back(scale * number(c["a"][i], origin, "joint '" + name + "' a[" + std::to_string(i) + "]"));
      f.b.push_back(scale * number(c["b"][i], origin, "joint '" + name + "' b[" + std::to_string(i) + "]"));
    }
    r.joint[k] = f;
  }
  if (right_given != 0 && right_given != 3) bad(origin, "give all three right-limb joints or none (then right = left shifted by T/2)");
  if (right_given == 0)
    for (int k = 0; k < 3; ++k) r.joint[3 + k] = r.joint[k].shifted(0.5 * r.period);
  try {
    r.validate();
  } catch (const std::invalid_argument& e) {
    bad(origin, e.what());
  }
  return r;
}

JointReference load_gait(const std::string& path) {
  return gait_from_json(detail::read_text_file(path, "gait"), path);
}

std::string gait_to_json(const JointReference& r) {
  r.validate();
  nlohmann::ordered_json j;
  j["flexgait_gait"] = kGaitFormatVersion;
  j["name"] = r.name;
  j["source"] = r.source;
  j["period"] = r.period;
  j["angle_unit"] = "rad";
  nlohmann::ordered_json joints;
  for (int k = 0; k < 6; ++k) {
    nlohmann::ordered_json c;
    c["a0"] = r.joint[k].a0;
    c["a"] = r.joint[k].a;
    c["b"] = r.joint[k].b;
    joints[kJointNames[k]] = c;
  }
  j["joints"] = joints;
  if (!r.hat_start.empty()) j["hat_start"] = r.hat_start;
  return j.dump(2);
}

void save_gait(const std::string& path, const JointReference& r) {
  std::ofstream out(path);
  if (!out) throw FileError(detail::printable("cannot write gait file '" + path + "'"), true);
  out << gait_to_json(r) << "\n";
}

}  // namespace flexgait
