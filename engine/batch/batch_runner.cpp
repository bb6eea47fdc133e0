#include "engine/batch/batch_runner.h"

#include "engine/batch/child_process.h"
#include "engine/batch/item_plan.h"
#include "engine/core/build_info.h"
#include "engine/core/error.h"
#include "engine/core/host_name.h"
#include "engine/core/utc_time.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The line a failed step leaves: its last "pomeseg-cli: …" line on stderr, else its last non-empty line.
std::string lastErrorLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  std::string last;
  std::string lastCli;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    last = line;
    if (line.rfind("pomeseg-cli: ", 0) == 0 && line.find("warning:") == std::string::npos) {
      lastCli = line.substr(13);
    }
  }
  return lastCli.empty() ? last : lastCli;
}

std::string signalLine(int signal) {
  const char* name = ::strsignal(signal);
  return "killed by signal " + std::to_string(signal) + (name != nullptr ? std::string(" (") + name + ")" : "");
}

/// Runs one item that this process holds the lock of.
ItemOutcome runItem(const BatchItem& item, const RunOptions& options, const std::stop_token& stop) {
  const auto started = Clock::now();
  ItemOutcome outcome{item.id, ItemOutcome::Kind::Done, {}, 0.0, 0.0};
  Provenance record;
  record.id = item.id;
  record.version = core::buildVersion();
  record.commit = core::buildCommit();
  record.kind = kindName(item.kind);
  record.start = core::utcTimestamp();
  record.host = core::hostName();
  record.shard = std::to_string(options.shardIndex) + "/" + std::to_string(options.shardCount);
  record.slurmJob = options.slurmJob;

  std::optional<ItemPlan> plan;
  std::string planError;
  try {
    plan = planItem(item, options.baseConfig);
    record.inputs = digestInputs(item);
    record.config = plan->config;
    record.configSha256 = plan->configSha256;
    record.settingsSha256 = plan->settingsSha256;
    for (const StepCommand& command : plan->commands) {
      record.commands.push_back(command.args);
    }
  } catch (const core::InputError& e) {
    planError = e.what();
  }

  if (plan && !options.force) {
    if (const auto previous = [&]() -> std::optional<Provenance> {
          try {
            return readProvenance(itemFolder(options.out, item.id));
          } catch (const core::InputError&) {
            return std::nullopt;  // unreadable: re-done
          }
        }();
        previous && previous->succeeded) {
      const std::string reason = staleReason(*previous, *plan, record.inputs);
      if (reason.empty()) {
        removeLeftovers(options.out, item.id);  // a killed re-run's partial folder (the item stayed as it was)
        outcome.kind = ItemOutcome::Kind::Skipped;
        outcome.message = "done (same inputs, settings and build)";
        outcome.seconds = secondsSince(started);
        outcome.overheadSeconds = outcome.seconds;
        return outcome;
      }
      outcome.message = "re-run: " + reason;
    }
  }

  removeLeftovers(options.out, item.id);
  const fs::path work = partialFolder(options.out, item.id);
  fs::create_directories(work / item_files::kLogs);
  const auto fail = [&](const std::string& step, int status, const std::string& line) {
    record.succeeded = false;
    record.failedStep = step;
    record.exitStatus = status;
    record.error = line;
    outcome.kind = ItemOutcome::Kind::Failed;
    outcome.message = (step.empty() ? std::string() : step + ": ") + line;
  };

  if (!plan) {
    fail("", 1, planError);
  } else {
    io::writeTextFile(work / item_files::kConfig, plan->config.dump(2) + "\n");
    record.succeeded = true;
    for (const StepCommand& command : plan->commands) {
      const fs::path log = work / item_files::kLogs / (command.step.substr(0, command.step.find(':')) + ".log");
      const fs::path stdoutFile = command.stdoutFile.empty() ? log : work / command.stdoutFile;
      if (!command.folder.empty()) {
        fs::create_directories(work / command.folder);
      }
      ChildExit exit;
      try {
        exit = runChild(options.program, command.args, work, stdoutFile, log, stop);
      } catch (const std::system_error& e) {
        fail(command.step, 127, e.what());
        break;
      }
      record.stepSeconds += exit.seconds;
      record.stepTimes[command.step] += exit.seconds;
      if (exit.stopped || stop.stop_requested()) {
        fs::remove_all(work);
        outcome.kind = ItemOutcome::Kind::Cancelled;
        outcome.message = "stopped";
        outcome.seconds = secondsSince(started);
        return outcome;
      }
      if (exit.status != 0) {
        const std::string line = lastErrorLine(log);
        fail(command.step, exit.status,
             exit.signal != 0 ? signalLine(exit.signal) + (line.empty() ? "" : "; last line: " + line)
                              : (line.empty() ? "exit status " + std::to_string(exit.status) : line));
        break;
      }
    }
  }
  record.end = core::utcTimestamp();
  record.seconds = secondsSince(started);
  writeSyncedFile(work / item_files::kProvenance, provenanceToJson(record).dump(2) + "\n");
  publishItem(options.out, item.id);
  outcome.seconds = secondsSince(started);
  outcome.overheadSeconds = std::max(0.0, outcome.seconds - record.stepSeconds);
  return outcome;
}

}  // namespace

std::string outcomeName(ItemOutcome::Kind kind) {
  switch (kind) {
    case ItemOutcome::Kind::Done:
      return "done";
    case ItemOutcome::Kind::Skipped:
      return "skipped";
    case ItemOutcome::Kind::Failed:
      return "failed";
    case ItemOutcome::Kind::Busy:
      return "busy";
    case ItemOutcome::Kind::Invalid:
      return "invalid";
    case ItemOutcome::Kind::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

std::size_t BatchResult::count(ItemOutcome::Kind kind) const {
  return static_cast<std::size_t>(
      std::count_if(outcomes.begin(), outcomes.end(), [kind](const ItemOutcome& o) { return o.kind == kind; }));
}

std::size_t BatchResult::failures() const {
  return count(ItemOutcome::Kind::Failed) + count(ItemOutcome::Kind::Invalid);
}

std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t index = 0;
  std::size_t count = 0;
  const auto parse = [](std::string_view part, std::size_t& value) {
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc{} && ptr == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), index) ||
      !parse(std::string_view(text).substr(slash + 1), count) || count == 0 || index >= count) {
    throw core::InputError("--shard '" + text + "'", "expected I/N with 0 <= I < N (e.g. 3/10)");
  }
  return {index, count};
}

BatchResult runBatch(const Manifest& manifest, const RunOptions& options, core::Progress progress,
                     const std::stop_token& stop, const std::function<void(const ItemOutcome&)>& onItem) {
  if (options.program.empty()) {
    throw core::InputError("batch", "no pomeseg-cli to run the steps with");
  }
  std::error_code error;
  fs::create_directories(itemsFolder(options.out), error);
  if (error) {
    throw core::InputError(options.out.string(), "cannot create the batch folder: " + error.message());
  }

  // This shard's rows, in manifest order: items to run, and invalid rows reported as they are.
  struct Row {
    std::size_t index;
    const BatchItem* item;
    const ManifestProblem* problem;
  };
  std::vector<Row> rows;
  for (const BatchItem& item : manifest.items) {
    if (item.index % options.shardCount == options.shardIndex) {
      rows.push_back({item.index, &item, nullptr});
    }
  }
  for (const ManifestProblem& problem : manifest.problems) {
    if (problem.index % options.shardCount == options.shardIndex) {
      rows.push_back({problem.index, nullptr, &problem});
    }
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.index < b.index; });

  BatchResult result;
  result.outcomes.resize(rows.size());
  std::mutex reportMutex;
  std::size_t finished = 0;
  const auto report = [&](std::size_t slot, ItemOutcome outcome) {
    const std::lock_guard lock(reportMutex);
    result.outcomes[slot] = std::move(outcome);
    ++finished;
    progress.report(static_cast<double>(finished) / static_cast<double>(std::max<std::size_t>(1, rows.size())),
                    result.outcomes[slot].id + " " + outcomeName(result.outcomes[slot].kind));
    if (onItem) {
      onItem(result.outcomes[slot]);
    }
  };

  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t slot = next++; slot < rows.size(); slot = next++) {
      const Row& row = rows[slot];
      if (row.problem != nullptr) {
        report(slot, {row.problem->id, ItemOutcome::Kind::Invalid, row.problem->line(), 0.0, 0.0});
        continue;
      }
      const BatchItem& item = *row.item;
      if (stop.stop_requested()) {
        report(slot, {item.id, ItemOutcome::Kind::Cancelled, "not started", 0.0, 0.0});
        continue;
      }
      std::optional<ItemLock> lock = ItemLock::tryAcquire(options.out, item.id);
      if (!lock) {
        report(slot, {item.id, ItemOutcome::Kind::Busy, "another run holds its lock (running elsewhere)", 0.0, 0.0});
        continue;
      }
      ItemOutcome outcome;
      try {
        outcome = runItem(item, options, stop);
      } catch (const std::exception& e) {
        // The batch folder itself failed (disk full, permissions): this item fails, the others still try.
        outcome = {item.id, ItemOutcome::Kind::Failed, std::string("batch folder: ") + e.what(), 0.0, 0.0};
        std::error_code ignored;
        fs::remove_all(partialFolder(options.out, item.id), ignored);
      }
      report(slot, std::move(outcome));
    }
  };
  const int threads = std::clamp(options.jobs, 1, 64);
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) {
      pool.emplace_back(worker);
    }
    worker();
  }
  return result;
}

}  // namespace pomeseg::batch
