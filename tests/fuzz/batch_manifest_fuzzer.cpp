// libFuzzer target: batch manifests (CSV and JSON) and the CSV config cell on arbitrary bytes. Whatever the input,
// reading either gives items and per-row problems — every problem one line, every item valid — or throws
// core::InputError; never anything else, never a crash (ASan/UBSan watch the rest). The rows name inputs in a small
// folder the target makes, so both the found and the missing paths are exercised.
#include "engine/batch/manifest.h"
#include "engine/core/error.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

const std::filesystem::path& fuzzFolder() {
  static const std::filesystem::path folder = [] {
    const auto base = std::filesystem::temp_directory_path() / "pomeseg-manifest-fuzz";
    std::filesystem::create_directories(base / "s1");
    std::ofstream(base / "s1" / "session.json") << "{}";
    std::ofstream(base / "s1" / "scene_gt.json") << "{}";
    std::ofstream(base / "c.pcd") << "x";
    return base;
  }();
  return folder;
}

void check(const pomeseg::batch::Manifest& m) {
  if (m.items.size() + m.problems.size() != m.rows) {
    std::abort();
  }
  for (const auto& problem : m.problems) {
    const std::string line = problem.line();
    if (line.find('\n') != std::string::npos || line.find('\r') != std::string::npos) {
      std::abort();  // the one-line contract
    }
  }
  for (const auto& item : m.items) {
    if (item.id.empty() || item.steps.empty() || item.steps.front().kind != pomeseg::batch::BatchStep::Kind::Scan ||
        !item.configOverrides.is_object()) {
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pomeseg;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* name : {"m.csv", "m.json"}) {
    try {
      check(batch::parseManifest(text, fuzzFolder() / name));
    } catch (const core::InputError&) {
    }
  }
  try {
    const nlohmann::json patch = batch::parseConfigCell(text);
    if (!patch.is_object()) {
      std::abort();
    }
  } catch (const core::InputError&) {
  }
  return 0;
}
