#include "engine/core/build_info.h"

namespace pomeseg::core {

std::string_view buildVersion() {
  return POMESEG_PROJECT_VERSION;
}

}  // namespace pomeseg::core
