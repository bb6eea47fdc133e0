#include "engine/core/host_name.h"

#include <array>
#include <unistd.h>

namespace pomeseg::core {

std::string hostName() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0 || name[0] == '\0') {
    return "unknown";
  }
  return name.data();
}

}  // namespace pomeseg::core
