/// @brief Runs a manifest's items (or one shard of them) into a batch folder, N at a time, each item in child
/// processes of pomeseg-cli: resumable, idempotent, and one failure never stops the others.
#pragma once

#include "engine/batch/batch_folder.h"
#include "engine/batch/manifest.h"
#include "engine/core/progress.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// Threading: a plain value.
struct RunOptions {
  std::filesystem::path program;  ///< the pomeseg-cli that runs the steps (normally this very executable)
  std::filesystem::path out;
  nlohmann::json baseConfig = nlohmann::json::object();
  int jobs = 1;                ///< items at once
  std::size_t shardIndex = 0;  ///< this run takes the rows with index % shardCount == shardIndex
  std::size_t shardCount = 1;
  bool force = false;    ///< re-run items that are done
  std::string slurmJob;  ///< recorded in provenance ("JOB_TASK"), "" outside Slurm
};

/// What happened to one item in this run.
struct ItemOutcome {
  enum class Kind { Done, Skipped, Failed, Busy, Invalid, Cancelled };
  std::string id;
  Kind kind = Kind::Done;
  std::string message;  ///< the failure's line, or why it was re-run (stale) / skipped
  double seconds = 0.0;
  double overheadSeconds = 0.0;  ///< the item's time outside its steps' processes (checksums, bookkeeping)
};

[[nodiscard]] std::string outcomeName(ItemOutcome::Kind kind);

struct BatchResult {
  std::vector<ItemOutcome> outcomes;  ///< this shard's rows, in manifest order
  [[nodiscard]] std::size_t count(ItemOutcome::Kind kind) const;
  /// Failed + invalid rows: what the exit status reports.
  [[nodiscard]] std::size_t failures() const;
};

/// Runs the shard's rows. `onItem` is called (from worker threads, one call at a time) as each ends. A stop request
/// kills the running steps and removes their partial folders; the items not started stay pending. Throws
/// core::InputError when OUT cannot be written.
[[nodiscard]] BatchResult runBatch(const Manifest& manifest, const RunOptions& options, core::Progress progress,
                                   const std::stop_token& stop,
                                   const std::function<void(const ItemOutcome&)>& onItem = {});

/// "I/N" to (I, N); core::InputError unless 0 <= I < N.
[[nodiscard]] std::pair<std::size_t, std::size_t> parseShard(const std::string& text);

}  // namespace pomeseg::batch
