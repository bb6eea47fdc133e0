/// @brief The memory ceiling: how much memory one input may take before pomeseg refuses it (instead of the kernel's
/// out-of-memory kill), and how it is set.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pomeseg::core {

/// A number of bytes and where it came from ("--memory-limit", "POMESEG_MEMORY_LIMIT", "80 % of the 24 GiB this
/// process may use").
struct MemoryCeiling {
  std::uint64_t bytes = 0;  ///< 0: no ceiling
  std::string source;
};

/// The ceiling in force: the one set by setMemoryCeiling, else POMESEG_MEMORY_LIMIT, else 80 % of the least of the
/// machine's physical memory, the cgroup's memory.max and RLIMIT_AS.
/// Threading: safe from any thread.
[[nodiscard]] MemoryCeiling memoryCeiling();

/// Sets the process's ceiling (a command-line option); `source` names it in refusals.
void setMemoryCeiling(std::uint64_t bytes, std::string source);

/// The process's resident memory now (bytes; 0 when /proc cannot tell).
[[nodiscard]] std::uint64_t residentBytes();

/// Throws core::InputError naming `subject` when `needed` more bytes, on top of what the process holds already, would
/// pass `ceiling` (none: never). `what` says what needs them, e.g. "reading its 20000000 points".
void refuseAboveMemoryCeiling(std::uint64_t needed, const std::string& subject, const std::string& what,
                              const MemoryCeiling& ceiling = memoryCeiling());

/// "512M", "8G", "1.5GiB", "2000000000", "0" (no ceiling): bytes; nullopt when not a size.
[[nodiscard]] std::optional<std::uint64_t> parseByteSize(const std::string& text);

/// Bytes for people: "1.5 GiB", "320 MiB", "12 KiB", "512 B".
[[nodiscard]] std::string formatBytes(std::uint64_t bytes);

}  // namespace pomeseg::core
