// pomeseg-cli batch: many recordings from one manifest, locally or as a Slurm job array (docs/batch.md).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/batch/batch_collect.h"
#include "engine/batch/batch_folder.h"
#include "engine/batch/batch_runner.h"
#include "engine/batch/child_process.h"
#include "engine/batch/slurm_jobs.h"
#include "engine/core/error.h"
#include "engine/eval/plot.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <pthread.h>
#include <set>
#include <signal.h>
#include <stop_token>
#include <thread>

namespace pomeseg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BatchOptions {
  std::string manifest;
  std::string out;
  std::string config;
  std::string shard = "0/1";
  int jobs = 1;
  bool force = false;
  bool json = false;
  bool quiet = false;
  // status
  bool quick = false;
  // collect
  std::vector<std::string> folders;
  std::string reportOut;
  // slurm
  std::size_t arrayLimit = 0;
  std::size_t shards = 0;
  int cpusPerTask = 1;
  std::string time;
  std::string mem;
  std::string partition;
  bool submit = false;
  bool allTasks = false;
};

/// SIGINT / SIGTERM (Ctrl-C, scancel, a time limit) become a stop request: the running steps are stopped and their
/// partial folders removed, so the next run finds only whole items. Blocked in every thread (the children unblock).
class StopOnSignals {
 public:
  StopOnSignals() {
    sigemptyset(&signals_);
    sigaddset(&signals_, SIGINT);
    sigaddset(&signals_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals_, &previous_);
    waiter_ = std::jthread([this](const std::stop_token& done) {
      const timespec tick{0, 100'000'000};
      while (!done.stop_requested()) {
        if (sigtimedwait(&signals_, nullptr, &tick) > 0) {
          source_.request_stop();
        }
      }
    });
  }
  ~StopOnSignals() {
    waiter_.request_stop();
    waiter_.join();
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  [[nodiscard]] std::stop_token token() const { return source_.get_token(); }
  [[nodiscard]] bool stopped() const { return source_.stop_requested(); }

 private:
  sigset_t signals_{};
  sigset_t previous_{};
  std::stop_source source_;
  std::jthread waiter_;
};

json baseConfigFrom(const std::string& file) {
  return file.empty() ? json::object() : io::readJsonFile(file);
}

fs::path absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal();
}

std::string slurmJobFromEnvironment() {
  const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (job == nullptr) {
    job = std::getenv("SLURM_JOB_ID");
  }
  if (job == nullptr) {
    return {};
  }
  return std::string(job) + (task != nullptr ? std::string("_") + task : std::string());
}

json outcomeJson(const batch::ItemOutcome& o) {
  return {{"id", o.id},
          {"outcome", batch::outcomeName(o.kind)},
          {"message", o.message},
          {"seconds", o.seconds},
          {"overhead_seconds", o.overheadSeconds}};
}

int runCommand(const BatchOptions& o) {
  const auto [shardIndex, shardCount] = batch::parseShard(o.shard);
  const batch::Manifest manifest = batch::readManifest(o.manifest);
  batch::RunOptions options;
  options.program = batch::currentExecutable();
  options.out = absolute(o.out);
  options.baseConfig = baseConfigFrom(o.config);
  options.jobs = o.jobs;
  options.shardIndex = shardIndex;
  options.shardCount = shardCount;
  options.force = o.force;
  options.slurmJob = slurmJobFromEnvironment();
  batch::writeBatchRecord(options.out,
                          {manifest.file, options.baseConfig, o.config.empty() ? "" : absolute(o.config).string()});

  const StopOnSignals signals;
  const bool lines = !o.json && !o.quiet;
  std::size_t reported = 0;
  std::size_t shardRows = 0;
  for (std::size_t row = 0; row < manifest.rows; ++row) {
    shardRows += row % shardCount == shardIndex ? 1 : 0;
  }
  const batch::BatchResult result =
      batch::runBatch(manifest, options, core::Progress(), signals.token(), [&](const batch::ItemOutcome& outcome) {
        ++reported;
        const bool bad =
            outcome.kind == batch::ItemOutcome::Kind::Failed || outcome.kind == batch::ItemOutcome::Kind::Invalid;
        if (!lines && !(bad && !o.json)) {
          return;
        }
        std::string text = "[" + std::to_string(reported) + "/" + std::to_string(shardRows) + "] ";
        text += outcome.id.empty() ? std::string("(row)") : outcome.id;
        text += ' ' + batch::outcomeName(outcome.kind);
        if (outcome.kind == batch::ItemOutcome::Kind::Done) {
          text += " in " + eval::formatFixed(outcome.seconds, 1) + " s";
        }
        if (!outcome.message.empty()) {
          text += ": " + outcome.message;
        }
        if (bad) {
          printError("batch: " + text);
        } else {
          std::cout << text << '\n' << std::flush;
        }
      });
  using Kind = batch::ItemOutcome::Kind;
  const std::size_t failures = result.failures();
  if (o.json) {
    json items = json::array();
    for (const batch::ItemOutcome& outcome : result.outcomes) {
      items.push_back(outcomeJson(outcome));
    }
    printJsonLine({{"items", items},
                   {"shard", o.shard},
                   {"done", result.count(Kind::Done)},
                   {"skipped", result.count(Kind::Skipped)},
                   {"failed", result.count(Kind::Failed)},
                   {"invalid", result.count(Kind::Invalid)},
                   {"busy", result.count(Kind::Busy)},
                   {"cancelled", result.count(Kind::Cancelled)}});
  } else if (!o.quiet || failures > 0) {
    std::cout << "batch: " << result.outcomes.size() << " rows in shard " << o.shard << ": " << result.count(Kind::Done)
              << " done, " << result.count(Kind::Skipped) << " already done, " << result.count(Kind::Failed)
              << " failed, " << result.count(Kind::Invalid) << " invalid, " << result.count(Kind::Busy)
              << " running elsewhere"
              << (result.count(Kind::Cancelled) > 0 ? ", " + std::to_string(result.count(Kind::Cancelled)) + " stopped"
                                                    : std::string())
              << '\n';
  }
  if (signals.stopped()) {
    return 130;
  }
  return static_cast<int>(std::min<std::size_t>(failures, 100));
}

/// "queued" / "running" (Slurm) for a row that is not done, when a listed task covers it.
std::string queueStateOf(const batch::QueueState& queue, const batch::ItemState& item) {
  for (const batch::QueuedTask& task : queue.tasks) {
    if (task.covers(item.index)) {
      return task.state + " (" + task.job + "_" + std::to_string(task.task) + ")";
    }
  }
  return {};
}

int statusCommand(const BatchOptions& o) {
  const fs::path out = absolute(o.out);
  const batch::BatchFolderState state = batch::readBatchFolder(out, !o.quick);
  const std::vector<batch::SubmittedJob> jobs = batch::readSubmittedJobs(out);
  const batch::QueueState queue = jobs.empty() ? batch::QueueState{} : batch::queryQueue(out, jobs);
  std::map<std::string, std::size_t> counts;
  for (const char* name : {"done", "failed", "pending", "stale", "running", "invalid"}) {
    counts[name] = 0;
  }
  std::size_t queued = 0;
  json items = json::array();
  for (const batch::ItemState& item : state.items) {
    ++counts[batch::statusName(item.status)];
    const std::string slurm = item.status == batch::ItemStatus::Done ? std::string() : queueStateOf(queue, item);
    queued += slurm.empty() ? 0 : 1;
    items.push_back({{"id", item.id},
                     {"row", item.row},
                     {"status", batch::statusName(item.status)},
                     {"message", item.message},
                     {"slurm", slurm},
                     {"seconds", item.provenance ? item.provenance->seconds : 0.0}});
  }
  if (o.json) {
    json summary = {{"manifest", state.record.manifest.string()}, {"items", items}, {"slurm_queued", queued}};
    for (const auto& [name, n] : counts) {
      summary[name] = n;
    }
    if (!queue.message.empty()) {
      summary["slurm_message"] = queue.message;
    }
    printJsonLine(summary);
  } else {
    std::cout << state.items.size() << " items: " << counts["done"] << " done, " << counts["failed"] << " failed, "
              << counts["pending"] << " pending, " << counts["stale"] << " stale, " << counts["running"] << " running, "
              << counts["invalid"] << " invalid\n";
    for (const json& item : items) {
      const std::string status = item["status"];
      if (status != "done" || !item["slurm"].get<std::string>().empty()) {
        std::cout << "  " << item["id"].get<std::string>() << ' ' << status;
        if (!item["slurm"].get<std::string>().empty()) {
          std::cout << " [slurm " << item["slurm"].get<std::string>() << ']';
        }
        if (!item["message"].get<std::string>().empty()) {
          std::cout << ": " << item["message"].get<std::string>();
        }
        std::cout << '\n';
      }
    }
    if (!queue.tasks.empty()) {
      std::cout << "slurm: " << queue.tasks.size() << " task(s) still in the queue\n";
    } else if (!queue.message.empty()) {
      std::cout << "slurm: " << queue.message << '\n';
    }
  }
  return counts["failed"] + counts["invalid"] > 0 ? 1 : 0;
}

int collectCommand(const BatchOptions& o) {
  std::vector<batch::CollectedBatch> batches;
  std::set<std::string> names;
  for (const std::string& folder : o.folders) {
    const fs::path out = absolute(folder);
    const batch::BatchFolderState state = batch::readBatchFolder(out, false);
    std::string name = out.filename().string();
    for (int n = 2; !names.insert(name).second; ++n) {
      name = out.filename().string() + "-" + std::to_string(n);
    }
    batches.push_back({name, batch::collectFigures(out, state.items)});
  }
  const fs::path report = o.reportOut.empty() ? absolute(o.folders.front()) / "collect" : absolute(o.reportOut);
  fs::create_directories(report);
  for (const batch::CollectedBatch& b : batches) {
    batch::writeFiguresCsv(report / (batches.size() == 1 ? std::string("items.csv") : b.name + "_items.csv"), b.rows);
  }
  batch::writeCollectReport(report, batches);
  if (o.json) {
    json summary = {{"report", (report / "report.md").string()}, {"batches", json::array()}};
    for (const batch::CollectedBatch& b : batches) {
      summary["batches"].push_back({{"name", b.name}, {"items", b.rows.size()}});
    }
    printJsonLine(summary);
  } else {
    std::cout << "wrote " << (report / "report.md").string() << " and the items' CSV over " << batches.size()
              << " batch(es)\n";
  }
  return 0;
}

int slurmCommand(const BatchOptions& o) {
  const batch::Manifest manifest = batch::readManifest(o.manifest);
  const fs::path out = absolute(o.out);
  const json baseConfig = baseConfigFrom(o.config);
  batch::SlurmOptions options;
  options.program = batch::currentExecutable();
  options.manifest = manifest.file;
  options.out = out;
  options.shards = o.shards > 0 ? o.shards : std::max<std::size_t>(1, manifest.rows);
  options.arrayLimit = o.arrayLimit;
  options.cpusPerTask = o.cpusPerTask;
  options.time = o.time;
  options.mem = o.mem;
  options.partition = o.partition;
  fs::create_directories(out / "slurm");
  if (!o.config.empty()) {
    options.configFile = out / "slurm" / "config.json";  // the tasks read this copy: editing the original later
    io::writeJsonFile(options.configFile, baseConfig);   // does not change a submitted job
  }
  batch::writeBatchRecord(out, {manifest.file, baseConfig, options.configFile.string()});

  // Only the shards that still have work: a resubmission completes what is missing.
  std::set<std::size_t> tasks;
  std::size_t rowsToRun = 0;
  for (const batch::ItemState& item : batch::assessBatch(out, manifest, baseConfig)) {
    if (o.allTasks || item.status != batch::ItemStatus::Done) {
      tasks.insert(item.index % options.shards);
      ++rowsToRun;
    }
  }
  options.tasks.assign(tasks.begin(), tasks.end());
  if (options.tasks.empty()) {
    if (o.json) {
      printJsonLine({{"tasks", 0}, {"message", "every item is done"}});
    } else {
      std::cout << "every item is done: nothing to submit\n";
    }
    return 0;
  }
  const fs::path script = batch::writeSbatchScript(options);
  json summary = {{"script", script.string()},
                  {"array", batch::arraySpec(options.tasks, options.arrayLimit)},
                  {"tasks", options.tasks.size()},
                  {"rows", rowsToRun}};
  if (o.submit) {
    const batch::SubmittedJob job = batch::submitSbatch(out, script, options);
    summary["job"] = job.id;
  }
  if (o.json) {
    printJsonLine(summary);
  } else {
    std::cout << "wrote " << script.string() << ": array " << summary["array"].get<std::string>() << " ("
              << options.tasks.size() << " task(s), " << rowsToRun << " row(s) to run)\n";
    if (o.submit) {
      std::cout << "submitted job " << summary["job"].get<std::string>() << '\n';
    } else {
      std::cout << "submit it with: sbatch " << script.string() << '\n';
    }
  }
  return 0;
}

}  // namespace

void addBatchCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* batchApp = app.add_subcommand(
      "batch", "Many recordings from one manifest: run (resumable, N at a time or one shard), status, collect, slurm");
  batchApp->require_subcommand(1);

  CLI::App* run = batchApp->add_subcommand(
      "run", "Run a manifest's items into DIR/items/<id>/ (skips items done with the same inputs, settings and build)");
  run->add_option("manifest", o->manifest, "The manifest (CSV or JSON; docs/batch.md)")->required();
  run->add_option("--out", o->out, "The batch folder")->required();
  run->add_option("--config", o->config,
                  "Base pipeline configuration for every item (JSON; per-item overrides on top)");
  run->add_option("--jobs", o->jobs, "Items at once")->check(CLI::Range(1, 64))->capture_default_str();
  run->add_option("--shard", o->shard, "Run only rows with index % N == I (I/N; for array tasks)")
      ->capture_default_str();
  run->add_flag("--force", o->force, "Re-run items that are done");
  run->add_flag("--json", o->json, "Print one JSON object");
  run->add_flag("--quiet", o->quiet, "Print only the failures (and then the summary line)");
  run->callback([o, &action] { action = [o] { return runCommand(*o); }; });

  CLI::App* status = batchApp->add_subcommand(
      "status",
      "Done / failed / pending / stale / running counts of a batch folder, the failures' messages and the "
      "Slurm queue's view of its tasks");
  status->add_option("dir", o->out, "The batch folder")->required();
  status->add_flag("--quick", o->quick, "Do not re-check the inputs' checksums (build and settings only)");
  status->add_flag("--json", o->json, "Print one JSON object");
  status->callback([o, &action] { action = [o] { return statusCommand(*o); }; });

  CLI::App* collect = batchApp->add_subcommand(
      "collect", "One CSV and a report (markdown + plots) over every item of one or several batch folders");
  collect->add_option("dirs", o->folders, "Batch folders (several: compared side by side)")->required();
  collect->add_option("--out", o->reportOut, "Report folder (default: the first batch's collect/)");
  collect->add_flag("--json", o->json, "Print one JSON object");
  collect->callback([o, &action] { action = [o] { return collectCommand(*o); }; });

  CLI::App* slurm = batchApp->add_subcommand(
      "slurm", "Write an sbatch job array over the shards that still have work, and with --submit submit it");
  slurm->add_option("manifest", o->manifest, "The manifest (CSV or JSON)")->required();
  slurm->add_option("--out", o->out, "The batch folder (on a file system every node sees)")->required();
  slurm->add_option("--config", o->config, "Base pipeline configuration (copied into DIR/slurm/ for the tasks)");
  slurm->add_option("--shards", o->shards, "Array tasks (default: one per row)")->check(CLI::Range(1, 1000000));
  slurm->add_option("--array-limit", o->arrayLimit, "At most K tasks at once (%K)")->check(CLI::Range(1, 100000));
  slurm->add_option("--cpus-per-task", o->cpusPerTask, "CPUs of each task (its items at once)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  slurm->add_option("--time", o->time, "Time limit of each task (sbatch --time, e.g. 00:30:00)");
  slurm->add_option("--mem", o->mem, "Memory of each task (sbatch --mem, e.g. 4G)");
  slurm->add_option("--partition", o->partition, "Partition (sbatch --partition)");
  slurm->add_flag("--all", o->allTasks, "Every shard, also those whose items are done (they are skipped quickly)");
  slurm->add_flag("--submit", o->submit, "Submit with sbatch and print the job id");
  slurm->add_flag("--json", o->json, "Print one JSON object");
  slurm->callback([o, &action] { action = [o] { return slurmCommand(*o); }; });
}

}  // namespace pomeseg::cli
