/// @brief Batch tests' shared pieces: simulated sessions for a manifest, and folder comparison that ignores only the
/// measured timings (the one thing two runs of the same input and seed may differ in).
#pragma once

#include "tests/app/cli/cli_test_helpers.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace pomeseg::test {

/// One simulated session for a batch manifest.
struct SessionSpec {
  std::string id;
  std::string preset;
  int views = 2;
  int seed = 1;
};

/// Simulates every session into DIR/sessions/<id> and writes DIR/manifest.csv (steps scan;evaluate, the seed of
/// each scan = its session's). Returns false (with a test failure) when a simulation fails.
inline bool writeSessionManifest(const std::filesystem::path& dir, const std::vector<SessionSpec>& specs,
                                 const std::string& steps = "scan;evaluate") {
  std::string manifest = "id,kind,input,steps,seed\n";
  for (const SessionSpec& s : specs) {
    const std::filesystem::path session = dir / "sessions" / s.id;
    const ProcessResult r = runCli({"simulate", "--preset", s.preset, "--views", std::to_string(s.views), "--seed",
                                    std::to_string(s.seed), "--out", session.string(), "--quiet"});
    if (r.exitCode != 0) {
      ADD_FAILURE() << "simulate " << s.id << ": " << r.err;
      return false;
    }
    manifest += s.id + ",session,sessions/" + s.id + "," + steps + "," + std::to_string(s.seed) + "\n";
  }
  std::ofstream(dir / "manifest.csv") << manifest;
  return true;
}

inline std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The document without the keys that hold measured times (timings_ms, seconds, seconds_per_sweep, …).
inline nlohmann::json withoutTimings(nlohmann::json document) {
  if (document.is_object()) {
    for (auto it = document.begin(); it != document.end();) {
      const std::string& key = it.key();
      if (key == "timings_ms" || key == "seconds" || key == "seconds_per_sweep" || key == "new_fruit_table_seconds") {
        it = document.erase(it);
      } else {
        it.value() = withoutTimings(it.value());
        ++it;
      }
    }
  } else if (document.is_array()) {
    for (auto& element : document) {
      element = withoutTimings(element);
    }
  }
  return document;
}

/// Every file of `a` against the same file of `b` (and the file lists): bytes, except JSON files, which are compared
/// as documents without their timings. Returns the differences ("" when equal).
inline std::string compareFolders(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  std::string differences;
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (entry.is_regular_file()) {
      files.push_back(fs::relative(entry.path(), a));
    }
  }
  std::size_t inB = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) {
    inB += entry.is_regular_file() ? 1 : 0;
  }
  if (inB != files.size()) {
    differences += a.string() + " has " + std::to_string(files.size()) + " files, " + b.string() + " " +
                   std::to_string(inB) + "\n";
  }
  for (const fs::path& file : files) {
    if (!fs::exists(b / file)) {
      differences += file.string() + " missing in " + b.string() + "\n";
      continue;
    }
    const std::string left = readBytes(a / file);
    const std::string right = readBytes(b / file);
    if (file.extension() == ".json") {
      const auto l = nlohmann::json::parse(left, nullptr, false);
      const auto r = nlohmann::json::parse(right, nullptr, false);
      if (l.is_discarded() || r.is_discarded() || withoutTimings(l) != withoutTimings(r)) {
        differences += file.string() + " differs (beyond timings)\n";
      }
    } else if (left != right) {
      differences += file.string() + " differs\n";
    }
  }
  return differences;
}

/// Polls `done` every 100 ms until it holds or `timeout` passes; returns whether it held.
inline bool waitUntil(const std::function<bool()>& done, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return done();
}

}  // namespace pomeseg::test
