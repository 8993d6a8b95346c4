// Internal: JSON parsing for the parameter and gait files, stricter than nlohmann's default:
// a key given twice in one object and a number beyond the range of a double are errors that
// name the key, and every message is printable ASCII (the text of a binary file included).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexgait::detail {

// Bytes outside printable ASCII as \xNN.
inline std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

// A SAX pass that builds nothing and stops at the first duplicate key or out-of-range number,
// remembering where it was (e.g. joints.ankle_left.a[3]).
class StrictJsonCheck : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::string error;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    stack_.push_back({true, {}, {}, 0});
    return true;
  }
  bool key(string_t& k) override {
    Level& l = stack_.back();
    l.key = k;
    if (!l.keys.insert(k).second) {
      error = "duplicate key '" + path() + "'";
      return false;
    }
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    stack_.push_back({false, {}, {}, 0});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    return value();
  }
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) override {
    if (e.id == 406)
      error = (stack_.empty() ? std::string("the number ") : "'" + path() + "': the number ") + token +
              " is beyond the range of a double";
    else
      error = std::string("not valid JSON: ") + e.what();
    return false;
  }

 private:
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };
  std::vector<Level> stack_;

  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Level& l : stack_) {
      if (l.object) p += (p.empty() ? "" : ".") + l.key;
      else p += "[" + std::to_string(l.index) + "]";
    }
    return p;
  }
};

// Parses text; std::invalid_argument "<origin>: <what is wrong>" otherwise.
inline nlohmann::json parse_json_strictly(const std::string& text, const std::string& origin) {
  StrictJsonCheck check;
  if (!nlohmann::json::sax_parse(text, &check)) throw std::invalid_argument(printable(origin + ": " + check.error));
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(printable(origin + ": not valid JSON: " + e.what()));
  }
}

}  // namespace flexgait::detail
