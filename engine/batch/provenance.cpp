#include "engine/batch/provenance.h"

#include "engine/core/build_info.h"
#include "engine/core/error.h"
#include "engine/io/json_file.h"

namespace pomeseg::batch {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "pomeseg-batch-item";
constexpr int kVersion = 1;

}  // namespace

json provenanceToJson(const Provenance& p) {
  json inputs = json::array();
  for (const InputDigest& input : p.inputs) {
    inputs.push_back(
        {{"path", input.path.string()}, {"sha256", input.sha256}, {"bytes", input.bytes}, {"files", input.files}});
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"id", p.id},
          {"status", p.succeeded ? "done" : "failed"},
          {"exit_status", p.exitStatus},
          {"failed_step", p.failedStep},
          {"error", p.error},
          {"pomeseg", {{"version", p.version}, {"commit", p.commit}}},
          {"kind", p.kind},
          {"config_sha256", p.configSha256},
          {"settings_sha256", p.settingsSha256},
          {"config", p.config},
          {"inputs", inputs},
          {"commands", p.commands},
          {"start", p.start},
          {"end", p.end},
          {"host", p.host},
          {"shard", p.shard},
          {"slurm_job", p.slurmJob},
          {"seconds", p.seconds},
          {"step_seconds", p.stepSeconds},
          {"overhead_seconds", std::max(0.0, p.seconds - p.stepSeconds)},
          {"step_times", p.stepTimes}};
}

Provenance provenanceFromJson(const json& d, const std::string& origin) {
  if (!d.is_object() || !d.contains("format") || d["format"] != kFormat) {
    throw core::InputError(origin, "not a batch item's provenance record");
  }
  if (const auto version = d.find("version"); version == d.end() || !version->is_number_integer()) {
    throw core::InputError(origin, "a provenance record needs a whole-number version");
  } else if (version->get<long long>() > kVersion) {
    throw core::InputError(origin, "written by a newer pomeseg (record version " + d.at("version").dump() + ")");
  }
  try {
    Provenance p;
    p.id = d.at("id").get<std::string>();
    p.succeeded = d.at("status").get<std::string>() == "done";
    p.exitStatus = d.value("exit_status", 0);
    p.failedStep = d.value("failed_step", std::string());
    p.error = d.value("error", std::string());
    p.version = d.at("pomeseg").at("version").get<std::string>();
    p.commit = d.at("pomeseg").at("commit").get<std::string>();
    p.kind = d.value("kind", std::string());
    p.configSha256 = d.at("config_sha256").get<std::string>();
    p.settingsSha256 = d.at("settings_sha256").get<std::string>();
    p.config = d.value("config", json::object());
    for (const json& input : d.at("inputs")) {
      p.inputs.push_back({input.at("path").get<std::string>(), input.at("sha256").get<std::string>(),
                          input.at("bytes").get<std::uintmax_t>(), input.at("files").get<std::size_t>()});
    }
    p.commands = d.value("commands", std::vector<std::vector<std::string>>{});
    p.start = d.value("start", std::string());
    p.end = d.value("end", std::string());
    p.host = d.value("host", std::string());
    p.shard = d.value("shard", std::string());
    p.slurmJob = d.value("slurm_job", std::string());
    p.seconds = d.value("seconds", 0.0);
    p.stepSeconds = d.value("step_seconds", 0.0);
    p.stepTimes = d.value("step_times", std::map<std::string, double>{});
    return p;
  } catch (const json::exception& e) {
    throw core::InputError(origin, std::string("malformed provenance record: ") + e.what());
  }
}

std::optional<Provenance> readProvenance(const std::filesystem::path& itemFolder) {
  const std::filesystem::path file = itemFolder / item_files::kProvenance;
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    return std::nullopt;
  }
  return provenanceFromJson(io::readJsonFile(file), file.string());
}

std::string staleReason(const Provenance& done, const ItemPlan& plan, const std::vector<InputDigest>& inputs) {
  if (done.version != core::buildVersion() || done.commit != core::buildCommit()) {
    return "made by pomeseg " + done.version + " (" + done.commit.substr(0, 12) + "), this is " +
           std::string(core::buildVersion()) + " (" + std::string(core::buildCommit().substr(0, 12)) + ")";
  }
  if (done.configSha256 != plan.configSha256) {
    return "the configuration changed";
  }
  if (done.settingsSha256 != plan.settingsSha256) {
    return "the steps or their options changed";
  }
  if (done.inputs.size() != inputs.size()) {
    return "the inputs changed";
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (done.inputs[i].path != inputs[i].path || done.inputs[i].sha256 != inputs[i].sha256) {
      return "input " + inputs[i].path.string() + " changed";
    }
  }
  return {};
}

}  // namespace pomeseg::batch
