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

namespace detail {
void validate_period_span(double t0, double T) {
  std::ostringstream s;
  if (!std::isfinite(t0)) {
    s << "monodromy: t0 must be finite, got " << t0;
    throw std::invalid_argument(s.str());
  }
  if (!(std::isfinite(T) && T > 0)) {
    s << "monodromy: period must be finite and > 0, got " << T;
    throw std::invalid_argument(s.str());
  }
}
}  // namespace detail

}  // namespace flexgait
