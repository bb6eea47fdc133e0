// formatNumber and positionsOf (declared in ros_client.h): plain C++ without ROS, so the bag reader's users (and its
// fuzzer) need not link roscpp.
#include "engine/rosbridge/ros_client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pomeseg::rosbridge {

std::string formatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

bool positionsOf(const std::vector<std::string>& names, const std::vector<double>& positions,
                 const std::vector<std::string>& wanted, std::vector<double>& out) {
  out.assign(wanted.size(), 0.0);
  for (std::size_t j = 0; j < wanted.size(); ++j) {
    const auto it = std::find(names.begin(), names.end(), wanted[j]);
    const auto at = static_cast<std::size_t>(it - names.begin());
    if (it == names.end() || at >= positions.size() || !std::isfinite(positions[at])) {
      return false;
    }
    out[j] = positions[at];
  }
  return true;
}

}  // namespace pomeseg::rosbridge
