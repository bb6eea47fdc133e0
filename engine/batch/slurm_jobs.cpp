#include "engine/batch/slurm_jobs.h"

#include "engine/batch/child_process.h"
#include "engine/core/error.h"
#include "engine/core/utc_time.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <unistd.h>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return quoted + "'";
}

fs::path slurmFolder(const fs::path& out) {
  return out / "slurm";
}

/// A program on PATH (or as given when it has a slash); "" when absent.
fs::path findProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    return name;
  }
  const char* path = std::getenv("PATH");
  std::istringstream folders(path != nullptr ? path : "/usr/bin:/bin");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const fs::path candidate = fs::path(folder) / name;
    if (::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return {};
}

/// Runs a Slurm client; its stdout, or core::InputError with its stderr's last line.
std::string runClient(const fs::path& out, const std::string& name, const std::vector<std::string>& args) {
  const fs::path program = findProgram(name);
  if (program.empty()) {
    throw core::InputError(name, "not found on PATH (is Slurm's client installed? Debian: slurm-client)");
  }
  const fs::path folder = slurmFolder(out);
  fs::create_directories(folder);
  const std::string stem = "." + name + "-" + std::to_string(::getpid());
  const fs::path stdoutFile = folder / (stem + ".out");
  const fs::path stderrFile = folder / (stem + ".err");
  fs::remove(stdoutFile);
  fs::remove(stderrFile);
  const ChildExit exit = runChild(program, args, folder, stdoutFile, stderrFile, std::stop_token{});
  const std::string text = io::readTextFile(stdoutFile);
  std::string errors = io::readTextFile(stderrFile);
  fs::remove(stdoutFile);
  fs::remove(stderrFile);
  if (exit.status != 0) {
    while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) {
      errors.pop_back();
    }
    const auto lastBreak = errors.rfind('\n');
    throw core::InputError(name, errors.empty() ? "exit status " + std::to_string(exit.status)
                                                : errors.substr(lastBreak == std::string::npos ? 0 : lastBreak + 1));
  }
  return text;
}

json jobToJson(const SubmittedJob& job) {
  return {{"id", job.id}, {"shards", job.shards}, {"tasks", job.tasks}, {"submitted", job.submitted}};
}

}  // namespace

std::string arraySpec(const std::vector<std::size_t>& tasks, std::size_t limit) {
  std::vector<std::size_t> sorted = tasks;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::string spec;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) {
      ++j;
    }
    spec += (spec.empty() ? "" : ",") + std::to_string(sorted[i]) + (j > i ? "-" + std::to_string(sorted[j]) : "");
    i = j + 1;
  }
  if (limit > 0) {
    spec += "%" + std::to_string(limit);
  }
  return spec;
}

std::string sbatchScript(const SlurmOptions& o) {
  std::vector<std::size_t> tasks = o.tasks;
  if (tasks.empty()) {
    for (std::size_t t = 0; t < o.shards; ++t) {
      tasks.push_back(t);
    }
  }
  const fs::path logs = slurmFolder(o.out) / "logs";
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by pomeseg-cli batch slurm on " << core::utcTimestamp() << ": one array task per shard of\n"
    << "# " << o.manifest.string() << "; every task runs the same binary with the same configuration.\n"
    << "#SBATCH --job-name=" << o.jobName << '\n'
    << "#SBATCH --array=" << arraySpec(tasks, o.arrayLimit) << '\n'
    << "#SBATCH --output=" << (logs / "%A_%a.out").string() << '\n'
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpusPerTask << '\n';
  if (!o.time.empty()) {
    s << "#SBATCH --time=" << o.time << '\n';
  }
  if (!o.mem.empty()) {
    s << "#SBATCH --mem=" << o.mem << '\n';
  }
  if (!o.partition.empty()) {
    s << "#SBATCH --partition=" << o.partition << '\n';
  }
  s << "#SBATCH --signal=B:TERM@60\n"  // a task near its time limit stops cleanly: the item it ran stays pending
    << "set -euo pipefail\n"
    << "exec " << shellQuote(o.program.string()) << " batch run " << shellQuote(o.manifest.string()) << " --out "
    << shellQuote(o.out.string());
  if (!o.configFile.empty()) {
    s << " --config " << shellQuote(o.configFile.string());
  }
  s << " --jobs " << o.cpusPerTask << " --shard \"${SLURM_ARRAY_TASK_ID}/" << o.shards << "\" --quiet\n";
  return s.str();
}

fs::path writeSbatchScript(const SlurmOptions& options) {
  const fs::path folder = slurmFolder(options.out);
  fs::create_directories(folder / "logs");
  const fs::path script = folder / "pomeseg-batch.sbatch";
  io::writeTextFile(script, sbatchScript(options));
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return script;
}

SubmittedJob submitSbatch(const fs::path& out, const fs::path& script, const SlurmOptions& options) {
  std::string text = runClient(out, "sbatch", {"--parsable", script.string()});
  text = text.substr(0, text.find_first_of(";\r\n"));
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); })) {
    throw core::InputError("sbatch", "printed no job id ('" + text + "')");
  }
  SubmittedJob job{text, options.shards, options.tasks, core::utcTimestamp()};
  if (job.tasks.empty()) {
    for (std::size_t t = 0; t < options.shards; ++t) {
      job.tasks.push_back(t);
    }
  }
  json jobs = json::array();
  for (const SubmittedJob& previous : readSubmittedJobs(out)) {
    jobs.push_back(jobToJson(previous));
  }
  jobs.push_back(jobToJson(job));
  io::writeJsonFile(slurmFolder(out) / "jobs.json", jobs);
  return job;
}

std::vector<SubmittedJob> readSubmittedJobs(const fs::path& out) {
  const fs::path file = slurmFolder(out) / "jobs.json";
  std::error_code error;
  if (!fs::exists(file, error)) {
    return {};
  }
  const json document = io::readJsonFile(file);
  std::vector<SubmittedJob> jobs;
  try {
    for (const json& entry : document) {
      jobs.push_back({entry.at("id").get<std::string>(), entry.at("shards").get<std::size_t>(),
                      entry.at("tasks").get<std::vector<std::size_t>>(), entry.value("submitted", std::string())});
    }
  } catch (const json::exception& e) {
    throw core::InputError(file.string(), std::string("malformed job list: ") + e.what());
  }
  return jobs;
}

QueueState queryQueue(const fs::path& out, const std::vector<SubmittedJob>& jobs) {
  QueueState state;
  if (jobs.empty()) {
    state.message = "no Slurm jobs recorded";
    return state;
  }
  std::string ids;
  for (const SubmittedJob& job : jobs) {
    ids += (ids.empty() ? "" : ",") + job.id;
  }
  std::string text;
  try {
    text = runClient(out, "squeue", {"-h", "-r", "-j", ids, "-o", "%F %K %T"});
  } catch (const core::InputError& e) {
    // squeue refuses ids it has forgotten ("Invalid job id specified") once every task has left the queue.
    if (std::string(e.what()).find("Invalid job id") != std::string::npos) {
      state.available = true;
      return state;
    }
    state.message = e.what();
    return state;
  }
  state.available = true;
  std::istringstream lines(text);
  std::string job;
  std::string task;
  std::string status;
  while (lines >> job >> task >> status) {
    char* end = nullptr;
    const unsigned long index = std::strtoul(task.c_str(), &end, 10);
    if (end == task.c_str() || *end != '\0') {
      continue;  // "N/A": not an array task
    }
    const auto submitted = std::find_if(jobs.begin(), jobs.end(), [&](const SubmittedJob& j) { return j.id == job; });
    state.tasks.push_back(
        {job, index, submitted != jobs.end() ? std::max<std::size_t>(1, submitted->shards) : 1, status});
  }
  return state;
}

}  // namespace pomeseg::batch
