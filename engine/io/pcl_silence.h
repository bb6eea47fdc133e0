/// @brief Turns PCL's console chatter off once per process (the engine reports errors itself).
#pragma once

namespace pomeseg::io::detail {
void silencePclConsole();
}  // namespace pomeseg::io::detail
