/// @brief An item's provenance record (provenance.json): what ran, on what, with which build and settings, and how it
/// ended; and the rule that decides whether a finished item still holds.
#pragma once

#include "engine/batch/file_digest.h"
#include "engine/batch/item_plan.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// Threading: a plain value.
struct Provenance {
  std::string id;
  bool succeeded = false;
  int exitStatus = 0;      ///< of the step that failed (128 + signal when a signal ended it)
  std::string failedStep;  ///< "" when it succeeded
  std::string error;       ///< the failure's one line
  std::string version;     ///< pomeseg's version and commit that ran it
  std::string commit;
  std::string kind;
  nlohmann::json config;  ///< the full effective configuration
  std::string configSha256;
  std::string settingsSha256;
  std::vector<InputDigest> inputs;
  std::vector<std::vector<std::string>> commands;
  std::string start;  ///< UTC, ISO 8601
  std::string end;
  std::string host;
  std::string shard;         ///< "I/N"
  std::string slurmJob;      ///< "JOB_TASK" under Slurm, else ""
  double seconds = 0.0;      ///< the item's wall time
  double stepSeconds = 0.0;  ///< the steps' child processes, start to exit
  std::map<std::string, double> stepTimes;
};

[[nodiscard]] nlohmann::json provenanceToJson(const Provenance& provenance);
/// Throws core::InputError naming `origin` when the document is not a provenance record.
[[nodiscard]] Provenance provenanceFromJson(const nlohmann::json& document, const std::string& origin);
/// Reads FOLDER/provenance.json; nullopt when the folder has none; core::InputError when it is malformed.
[[nodiscard]] std::optional<Provenance> readProvenance(const std::filesystem::path& itemFolder);

/// Why a finished item no longer holds for `plan` and `inputs` under this build ("" = it holds): another pomeseg
/// version or commit, other settings, or a changed input.
[[nodiscard]] std::string staleReason(const Provenance& done, const ItemPlan& plan,
                                      const std::vector<InputDigest>& inputs);

}  // namespace pomeseg::batch
