// Internal: the whole of a text file, or FileError "cannot open <what> file '<path>'".
#pragma once

#include "flexgait/model/types.hpp"
#include "json_text.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexgait::detail {

inline std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw FileError(printable(std::string("cannot open ") + what + " file '" + path + "'"), false);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace flexgait::detail
