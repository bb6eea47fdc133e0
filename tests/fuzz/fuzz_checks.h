/// @brief What every reader fuzzer demands of a read (a value, or one core::InputError of one line), and its seed
/// writer.
#pragma once

#include "engine/core/error.h"

#include <cstdlib>
#include <filesystem>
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

/// For LLVMFuzzerInitialize: when POMESEG_FUZZ_WRITE_SEEDS names a folder, writes the fuzzer's seeds there with
/// `writeSeeds` and exits (how the committed seed corpora are made); otherwise does nothing.
inline void writeSeedsIfAsked(const std::function<void(const std::filesystem::path&)>& writeSeeds) {
  if (const char* out = std::getenv("POMESEG_FUZZ_WRITE_SEEDS"); out != nullptr) {
    writeSeeds(out);
    std::exit(0);
  }
}

}  // namespace pomeseg::fuzz
