// pomeseg-cli batch on a real Slurm: a one-node cluster from Debian's packages on loopback runs a job array over six
// items two at a time, and its outputs equal the local run's; scancel of one task, then a resubmission, completes
// only the missing item. Skips (saying why) only where the Slurm packages are absent or this is not root.
#include "tests/app/cli/batch_test_helpers.h"
#include "tests/support/local_slurm.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>

namespace pomeseg::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<SessionSpec>& sessions() {
  static const std::vector<SessionSpec> specs = {{"a11", "single-apple", 2, 11}, {"a12", "single-apple", 2, 12},
                                                 {"d13", "trellis-demo", 2, 13}, {"a14", "single-apple", 2, 14},
                                                 {"d15", "trellis-demo", 2, 15}, {"a16", "single-apple", 2, 16}};
  return specs;
}

json statusOf(const LocalSlurm& slurm, const fs::path& out) {
  const ProcessResult r = slurm.run(program("pomeseg-cli"), {"batch", "status", out.string(), "--json"});
  const json document = json::parse(r.out, nullptr, false);
  return document.is_discarded() ? json::object() : document;
}

/// Waits until squeue lists none of the folder's tasks; returns the last status.
json waitForQueue(const LocalSlurm& slurm, const fs::path& out, std::chrono::seconds timeout) {
  json status;
  waitUntil(
      [&] {
        status = statusOf(slurm, out);
        return status.value("slurm_queued", 1) == 0 && status.value("running", 1) == 0;
      },
      timeout);
  return status;
}

std::map<std::string, std::string> starts(const fs::path& out) {
  std::map<std::string, std::string> result;
  for (const SessionSpec& s : sessions()) {
    const fs::path file = out / "items" / s.id / "provenance.json";
    if (fs::exists(file)) {
      result[s.id] = json::parse(readBytes(file))["start"];
    }
  }
  return result;
}

TEST(SlurmBatch, JobArrayMatchesTheLocalRunAndAResubmitCompletesOnlyTheMissing) {
  const LocalSlurm slurm;
  if (!slurm.available()) {
    GTEST_SKIP() << "no local Slurm: " << slurm.why();
  }
  const TempDir dir;
  ASSERT_TRUE(writeSessionManifest(dir.path(), sessions()));
  const std::string manifest = (dir / "manifest.csv").string();
  const ProcessResult local =
      runCli({"batch", "run", manifest, "--out", (dir / "local").string(), "--jobs", "2", "--quiet"});
  ASSERT_EQ(local.exitCode, 0) << local.err;

  // One array over the six items, two tasks at a time.
  const fs::path cluster = dir / "cluster";
  const ProcessResult submitted =
      slurm.run(program("pomeseg-cli"), {"batch", "slurm", manifest, "--out", cluster.string(), "--array-limit", "2",
                                         "--time", "00:10:00", "--submit", "--json"});
  ASSERT_EQ(submitted.exitCode, 0) << submitted.err << slurm.logs();
  const json job = json::parse(submitted.out);
  EXPECT_EQ(job["array"], "0-5%2");
  const std::string jobId = job["job"];
  const json finished = waitForQueue(slurm, cluster, std::chrono::seconds(240));
  ASSERT_EQ(finished.value("done", 0), 6) << finished.dump() << slurm.logs();
  for (const SessionSpec& s : sessions()) {
    EXPECT_EQ(compareFolders(dir / "local" / "items" / s.id / "run", cluster / "items" / s.id / "run"), "") << s.id;
    EXPECT_EQ(json::parse(readBytes(dir / "local" / "items" / s.id / "evaluation.json")),
              json::parse(readBytes(cluster / "items" / s.id / "evaluation.json")));
    const json provenance = json::parse(readBytes(cluster / "items" / s.id / "provenance.json"));
    EXPECT_EQ(provenance["slurm_job"].get<std::string>().rfind(jobId + "_", 0), 0U) << provenance["slurm_job"];
  }
  EXPECT_TRUE(fs::exists(cluster / "slurm" / "logs" / (jobId + "_0.out")));
  // Nothing left to do: no submission.
  const ProcessResult again =
      slurm.run(program("pomeseg-cli"), {"batch", "slurm", manifest, "--out", cluster.string(), "--submit"});
  EXPECT_EQ(again.exitCode, 0) << again.err;
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;

  // One task at a time; the last is still pending when it is cancelled.
  const fs::path partial = dir / "cancelled";
  const ProcessResult second = slurm.run(program("pomeseg-cli"), {"batch", "slurm", manifest, "--out", partial.string(),
                                                                  "--array-limit", "1", "--submit", "--json"});
  ASSERT_EQ(second.exitCode, 0) << second.err;
  const std::string secondJob = json::parse(second.out)["job"];
  const ProcessResult cancel = slurm.run("/usr/bin/scancel", {secondJob + "_5"});
  ASSERT_EQ(cancel.exitCode, 0) << cancel.err;
  const json afterCancel = waitForQueue(slurm, partial, std::chrono::seconds(240));
  EXPECT_EQ(afterCancel.value("done", 0), 5) << afterCancel.dump() << slurm.logs();
  EXPECT_EQ(afterCancel.value("pending", 0), 1) << afterCancel.dump();
  EXPECT_FALSE(fs::exists(partial / "items" / "a16"));
  const auto before = starts(partial);
  ASSERT_EQ(before.size(), 5U);

  const ProcessResult resubmit =
      slurm.run(program("pomeseg-cli"),
                {"batch", "slurm", manifest, "--out", partial.string(), "--array-limit", "1", "--submit", "--json"});
  ASSERT_EQ(resubmit.exitCode, 0) << resubmit.err;
  EXPECT_EQ(json::parse(resubmit.out)["array"], "5%1");  // only the shard with work
  const json complete = waitForQueue(slurm, partial, std::chrono::seconds(240));
  EXPECT_EQ(complete.value("done", 0), 6) << complete.dump() << slurm.logs();
  const auto after = starts(partial);
  for (const auto& [id, start] : before) {
    EXPECT_EQ(after.at(id), start) << id << " was run again";
  }
  EXPECT_EQ(compareFolders(dir / "local" / "items" / "a16" / "run", partial / "items" / "a16" / "run"), "");
}

}  // namespace
}  // namespace pomeseg::test
