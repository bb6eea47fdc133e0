// The planner names, on their own so that the armd protocol (and its fuzzer) need no planner code.
#include "engine/planning/planner.h"

namespace pomeseg::planning {

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names{"trajopt", "gpmp2", "chomp", "rrtconnect", "ranked", "ranked+rrt"};
  return names;
}

}  // namespace pomeseg::planning
