#include "engine/core/memory_ceiling.h"

#include "engine/core/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sys/resource.h>
#include <unistd.h>

namespace pomeseg::core {
namespace {

std::mutex& ceilingMutex() {
  static std::mutex m;
  return m;
}

std::optional<MemoryCeiling>& explicitCeiling() {
  static std::optional<MemoryCeiling> c;
  return c;
}

/// The least of physical memory, the cgroup's memory.max (containers, Slurm jobs) and RLIMIT_AS.
std::uint64_t usableMemory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  std::uint64_t least = pages > 0 && pageSize > 0
                            ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize)
                            : std::uint64_t{0};
  const auto lower = [&least](std::uint64_t candidate) {
    if (candidate > 0 && (least == 0 || candidate < least)) {
      least = candidate;
    }
  };
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::string text;
  if (cgroup >> text && text != "max") {
    lower(std::strtoull(text.c_str(), nullptr, 10));
  }
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    lower(static_cast<std::uint64_t>(limit.rlim_cur));
  }
  return least;
}

MemoryCeiling automaticCeiling() {
  if (const char* env = std::getenv("POMESEG_MEMORY_LIMIT"); env != nullptr && *env != '\0') {
    if (const auto bytes = parseByteSize(env)) {
      return {*bytes, "POMESEG_MEMORY_LIMIT=" + std::string(env)};
    }
  }
  const std::uint64_t usable = usableMemory();
  return {usable / 10 * 8, "80 % of the " + formatBytes(usable) +
                               " this process may use; set --memory-limit or "
                               "POMESEG_MEMORY_LIMIT to change it"};
}

}  // namespace

MemoryCeiling memoryCeiling() {
  {
    const std::lock_guard lock(ceilingMutex());
    if (explicitCeiling()) {
      return *explicitCeiling();
    }
  }
  return automaticCeiling();
}

void setMemoryCeiling(std::uint64_t bytes, std::string source) {
  const std::lock_guard lock(ceilingMutex());
  explicitCeiling() = MemoryCeiling{bytes, std::move(source)};
}

std::uint64_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0;
  std::uint64_t resident = 0;
  if (!(statm >> size >> resident)) {
    return 0;
  }
  return resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

void refuseAboveMemoryCeiling(std::uint64_t needed, const std::string& subject, const std::string& what,
                              const MemoryCeiling& ceiling) {
  if (ceiling.bytes == 0) {
    return;
  }
  // What the process holds already counts: the program itself, and in the GUI the clouds it has open.
  const std::uint64_t held = residentBytes();
  if (needed > ceiling.bytes || held + needed > ceiling.bytes) {
    throw InputError(subject, what + " needs about " + formatBytes(needed) + " more than the " + formatBytes(held) +
                                  " in use, above the memory ceiling of " + formatBytes(ceiling.bytes) + " (" +
                                  ceiling.source + ")");
  }
}

std::optional<std::uint64_t> parseByteSize(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!std::isfinite(value) || value < 0.0 || text.find_first_of("eExXnN") < used) {
    return std::nullopt;  // no exponents, hex or NaN: sizes are written plainly
  }
  std::string unit = text.substr(used);
  unit.erase(std::remove_if(unit.begin(), unit.end(), [](unsigned char c) { return std::isspace(c) != 0; }),
             unit.end());
  std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return std::toupper(c); });
  double scale = 1.0;
  if (unit.empty() || unit == "B") {
    scale = 1.0;
  } else if (unit == "K" || unit == "KB" || unit == "KIB") {
    scale = 1024.0;
  } else if (unit == "M" || unit == "MB" || unit == "MIB") {
    scale = 1024.0 * 1024.0;
  } else if (unit == "G" || unit == "GB" || unit == "GIB") {
    scale = 1024.0 * 1024.0 * 1024.0;
  } else if (unit == "T" || unit == "TB" || unit == "TIB") {
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  } else {
    return std::nullopt;
  }
  const double bytes = value * scale;
  if (bytes >= 1.8e19) {
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(bytes);
}

std::string formatBytes(std::uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 || value >= 100.0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
  return text;
}

}  // namespace pomeseg::core
