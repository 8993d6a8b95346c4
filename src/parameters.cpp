#include "flexgait/model/parameters.hpp"

#include "json_text.hpp"
#include "text_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flexgait {
namespace {

struct Entry {
  const char* name;
  double Parameters::*field;
};

const Entry kEntries[] = {
#define FLEXGAIT_ENTRY(name, def, unit, sym, rule, doc) {#name, &Parameters::name},
    FLEXGAIT_PARAMETER_LIST(FLEXGAIT_ENTRY)
#undef FLEXGAIT_ENTRY
};

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void unknown_key(const std::string& key) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& e : kEntries) {
    const std::size_t d = edit_distance(key, e.name);
    if (d < best_d) {
      best_d = d;
      best = e.name;
    }
  }
  std::string msg = "unknown parameter '" + key + "'";
  if (best_d <= 3) msg += " (did you mean '" + best + "'?)";
  throw std::invalid_argument(msg);
}

const Entry& find(const std::string& key) {
  for (const auto& e : kEntries)
    if (key == e.name) return e;
  unknown_key(key);
}

void check(bool ok, const char* name, double v, const char* what) {
  if (!ok) {
    std::ostringstream s;
    s << "parameter '" << name << "' must be " << what << ", got " << v;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void Parameters::validate() const {
#define FLEXGAIT_CHECK_positive(name) check(std::isfinite(name) && name > 0.0, #name, name, "finite and > 0");
#define FLEXGAIT_CHECK_nonnegative(name) check(std::isfinite(name) && name >= 0.0, #name, name, "finite and >= 0");
#define FLEXGAIT_CHECK(name, def, unit, sym, rule, doc) FLEXGAIT_CHECK_##rule(name)
  FLEXGAIT_PARAMETER_LIST(FLEXGAIT_CHECK)
#undef FLEXGAIT_CHECK
#undef FLEXGAIT_CHECK_positive
#undef FLEXGAIT_CHECK_nonnegative
  check(com_hat <= length_hat, "com_hat", com_hat, "<= length_hat");
  check(com_thigh <= length_thigh, "com_thigh", com_thigh, "<= length_thigh");
  check(com_shank <= length_shank, "com_shank", com_shank, "<= length_shank");
  check(com_foot <= length_foot, "com_foot", com_foot, "<= length_foot");
  // The toe sits on the sole, so the straight ankle-toe line must be longer than the sole depth.
  check(foot_height < length_foot, "foot_height", foot_height, "< length_foot (the toe is on the sole)");
}

void Parameters::set(const std::string& name, double value) { this->*(find(name).field) = value; }

double Parameters::get(const std::string& name) const { return this->*(find(name).field); }

const std::vector<ParameterInfo>& parameter_info() {
  static const std::vector<ParameterInfo> info = {
#define FLEXGAIT_INFO(name, def, unit, sym, rule, doc) {#name, def, unit, sym, #rule, doc},
      FLEXGAIT_PARAMETER_LIST(FLEXGAIT_INFO)
#undef FLEXGAIT_INFO
  };
  return info;
}

Parameters parameters_from_values(const std::vector<std::pair<std::string, double>>& values, const std::string& origin) {
  Parameters p;
  std::set<std::string> seen;
  try {
    for (const auto& [key, value] : values) {
      if (!seen.insert(key).second) throw std::invalid_argument("parameter '" + key + "' is given twice");
      p.*(find(key).field) = value;
    }
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
  return p;
}

Parameters parameters_from_json(const std::string& json_text, const std::string& origin) {
  const nlohmann::json j = detail::parse_json_strictly(json_text, origin);
  if (!j.is_object()) throw std::invalid_argument(origin + ": expected a JSON object of {parameter: number}");
  std::vector<std::pair<std::string, double>> values;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_number())
      throw std::invalid_argument(origin + ": parameter '" + it.key() + "' must be a number, got " + it.value().dump());
    values.emplace_back(it.key(), it.value().get<double>());
  }
  return parameters_from_values(values, origin);
}

Parameters load_parameters(const std::string& path) {
  return parameters_from_json(detail::read_text_file(path, "parameter"), path);
}

std::string parameters_to_json(const Parameters& p) {
  nlohmann::ordered_json j;
  for (const auto& e : kEntries) j[e.name] = p.*(e.field);
  return j.dump(2);
}

}  // namespace flexgait
