#include "flexgait/floquet/monodromy.hpp"

namespace flexgait {

void MonodromyOptions::validate() const {
  const MonodromyOptions& o = *this;
  FLEXGAIT_MONODROMY_OPTION_LIST(FLEXGAIT_CHECK_OPTION)
}

const std::vector<OptionInfo>& monodromy_option_info() {
  static const std::vector<OptionInfo> info = {FLEXGAIT_MONODROMY_OPTION_LIST(FLEXGAIT_OPTION_INFO)};
  return info;
}


}  // namespace flexgait
