// Internal: the whole of a text file, or std::runtime_error "cannot open <what> file '<path>'".
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexgait::detail {

inline std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot open ") + what + " file '" + path + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace flexgait::detail
