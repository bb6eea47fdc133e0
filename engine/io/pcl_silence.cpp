#include "engine/io/pcl_silence.h"

#include <pcl/console/print.h>

#include <mutex>

namespace pomeseg::io::detail {
void silencePclConsole() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}
}  // namespace pomeseg::io::detail
