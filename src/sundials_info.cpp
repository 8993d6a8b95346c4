#include "flexgait/version.hpp"

#include <sundials/sundials_version.h>

namespace flexgait {

std::string sundials_version() {
  char buf[64];
  if (SUNDIALSGetVersion(buf, sizeof(buf)) != 0) return "unknown";
  return buf;
}

}  // namespace flexgait
