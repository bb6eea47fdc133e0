/// @brief What every reader fuzzer demands of a read: a value, or one core::InputError of one line.
#pragma once

#include "engine/core/error.h"

#include <cstdlib>
#include <functional>
#include <string>

namespace pomeseg::fuzz {

/// Runs `read`; an InputError must be one non-empty line, any other exception is a finding (it propagates to
/// libFuzzer, which reports it).
inline void expectValueOrInputError(const std::function<void()>& read) {
  try {
    read();
  } catch (const core::InputError& e) {
    const std::string line = e.what();
    if (line.empty() || line.find('\n') != std::string::npos) {
      std::abort();
    }
  }
}

}  // namespace pomeseg::fuzz
