/// @brief A batch on a Slurm cluster: the sbatch script of a job array over the shards, its submission, the jobs
/// submitted for a batch folder and their tasks' states from squeue.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// Threading: a plain value.
struct SlurmOptions {
  std::filesystem::path program;     ///< the pomeseg-cli every task runs (absolute)
  std::filesystem::path manifest;    ///< absolute
  std::filesystem::path out;         ///< the batch folder (absolute, on a file system every node sees)
  std::filesystem::path configFile;  ///< "" = the defaults; a copy in OUT/slurm is what the tasks read
  std::size_t shards = 1;            ///< array tasks 0 … shards − 1, each `batch run --shard I/shards`
  std::vector<std::size_t> tasks;    ///< the tasks to submit (empty: all)
  std::size_t arrayLimit = 0;        ///< at most this many tasks at once (%K); 0 = Slurm's default
  int cpusPerTask = 1;               ///< also the task's --jobs
  std::string time;                  ///< --time, "" = the partition's default
  std::string mem;                   ///< --mem
  std::string partition;             ///< --partition
  std::string jobName = "pomeseg-batch";
};

/// "0-5%2", "1,3-4%2": the task list compressed into ranges with the throttle.
[[nodiscard]] std::string arraySpec(const std::vector<std::size_t>& tasks, std::size_t limit);

/// The sbatch script's text.
[[nodiscard]] std::string sbatchScript(const SlurmOptions& options);

/// Writes OUT/slurm/pomeseg-batch.sbatch (and the logs folder); returns its path.
[[nodiscard]] std::filesystem::path writeSbatchScript(const SlurmOptions& options);

/// A job array submitted for a batch folder.
struct SubmittedJob {
  std::string id;
  std::size_t shards = 0;
  std::vector<std::size_t> tasks;
  std::string submitted;  ///< UTC
};

/// Runs `sbatch --parsable SCRIPT`, records the job in OUT/slurm/jobs.json and returns it. core::InputError with
/// sbatch's own message when it fails (or is not installed).
[[nodiscard]] SubmittedJob submitSbatch(const std::filesystem::path& out, const std::filesystem::path& script,
                                        const SlurmOptions& options);

/// The jobs recorded in OUT/slurm/jobs.json (none when there is no such file).
[[nodiscard]] std::vector<SubmittedJob> readSubmittedJobs(const std::filesystem::path& out);

/// One array task squeue still lists.
struct QueuedTask {
  std::string job;
  std::size_t task = 0;    ///< the shard index
  std::size_t shards = 1;  ///< of the job that runs it
  std::string state;       ///< PENDING, RUNNING, COMPLETING, …
  /// True when the task would run the manifest row `index`.
  [[nodiscard]] bool covers(std::size_t index) const { return index % shards == task; }
};

/// The queue's view of a batch's tasks.
struct QueueState {
  bool available = false;  ///< squeue ran
  std::string message;     ///< why it did not
  std::vector<QueuedTask> tasks;
};

/// Asks squeue about the recorded jobs' tasks (those it no longer lists have ended).
[[nodiscard]] QueueState queryQueue(const std::filesystem::path& out, const std::vector<SubmittedJob>& jobs);

}  // namespace pomeseg::batch
